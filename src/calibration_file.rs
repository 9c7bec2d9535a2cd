//! Versioned calibration files (JSON).
//!
//! A camera file holds the intrinsics and distortion in weldscan's 0-based
//! pixel convention:
//!
//! ```json
//! { "format": "weldscan-camera", "version": 1, "image_size": [1280, 1024],
//!   "fx": 2400.0, "fy": 2400.5, "cx": 640.2, "cy": 511.7, "skew": 0.0,
//!   "distortion": [-0.05, 0.3, 0.0, 0.0, 0.0],
//!   "mean_reprojection_error_px": 0.19 }
//! ```
//!
//! A sensor file adds the laser plane, a hand-eye file holds
//! `flange_from_camera`, and a calibration bundle
//! ([`crate::pipeline::Calibration`]) holds all three. [`load_camera`],
//! [`load_sensor`] and [`load_hand_eye`] take any file that holds what they
//! need, recognised by its content (a bundle serves all three; a MATLAB
//! calibration in the layout of the recording's `matlab_reference.json`
//! serves as a camera).

use std::path::Path;

use nalgebra::Isometry3;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use weldscan_camera::{Camera, Distortion, Intrinsics};

use crate::Error;

/// A versioned JSON file: its `format` name and `version`.
pub(crate) trait Versioned: Serialize + DeserializeOwned {
    /// The expected format name.
    const FORMAT: &'static str;
    /// The version this build reads and writes.
    const VERSION: u32;
    /// The file's own format name and version.
    fn format_version(&self) -> (&str, u32);
}

/// Writes `value` as pretty JSON.
pub(crate) fn save_json<T: Serialize>(value: &T, path: &Path) -> Result<(), Error> {
    let text = serde_json::to_string_pretty(value).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        line: 0,
        message: e.to_string(),
    })?;
    std::fs::write(path, text).map_err(|source| Error::Write {
        path: path.to_path_buf(),
        source,
    })
}

/// Parses a versioned file and checks its format name and version; `path`
/// is only used in errors.
pub(crate) fn parse_versioned<T: Versioned>(text: &str, path: &Path) -> Result<T, Error> {
    let err = |line: usize, message: String| Error::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let file: T = serde_json::from_str(text).map_err(|e| err(e.line(), e.to_string()))?;
    let (format, version) = file.format_version();
    if format != T::FORMAT || version != T::VERSION {
        return Err(err(
            1,
            format!(
                "{format} version {version}, this build reads {} version {}",
                T::FORMAT,
                T::VERSION
            ),
        ));
    }
    Ok(file)
}

/// Reads a versioned file from disk.
pub(crate) fn load_versioned<T: Versioned>(path: &Path) -> Result<T, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_versioned(&text, path)
}

/// The `format` field of a camera file.
pub const CAMERA_FORMAT: &str = "weldscan-camera";
/// The current camera file version.
pub const CAMERA_VERSION: u32 = 1;

/// The content of a camera calibration file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CameraFile {
    /// Always [`CAMERA_FORMAT`].
    pub format: String,
    /// File version ([`CAMERA_VERSION`]).
    pub version: u32,
    /// `[width, height]` in pixels.
    pub image_size: [usize; 2],
    /// Focal length along u (px).
    pub fx: f64,
    /// Focal length along v (px).
    pub fy: f64,
    /// Principal point column (px, 0-based).
    pub cx: f64,
    /// Principal point row (px, 0-based).
    pub cy: f64,
    /// Skew (px).
    pub skew: f64,
    /// `[k1, k2, p1, p2, k3]`.
    pub distortion: [f64; 5],
    /// Mean reprojection error of the calibration (px), if known.
    pub mean_reprojection_error_px: Option<f64>,
}

impl CameraFile {
    /// The file content for a camera.
    pub fn from_camera(camera: &Camera, mean_reprojection_error_px: Option<f64>) -> Self {
        let i = camera.intrinsics;
        Self {
            format: CAMERA_FORMAT.into(),
            version: CAMERA_VERSION,
            image_size: [camera.image_size.0, camera.image_size.1],
            fx: i.fx,
            fy: i.fy,
            cx: i.cx,
            cy: i.cy,
            skew: i.skew,
            distortion: camera.distortion.to_array(),
            mean_reprojection_error_px,
        }
    }

    /// The camera it describes (validated).
    pub fn camera(&self) -> Result<Camera, Error> {
        Ok(Camera::new(
            Intrinsics {
                fx: self.fx,
                fy: self.fy,
                cx: self.cx,
                cy: self.cy,
                skew: self.skew,
            },
            Distortion::from_array(self.distortion),
            (self.image_size[0], self.image_size[1]),
        )?)
    }

    /// Writes the file as pretty JSON.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        save_json(self, path)
    }

    /// Reads and checks a camera file: weldscan JSON (format name and
    /// version checked), OpenCV FileStorage YAML or ROS `camera_info` YAML,
    /// detected by content ([`crate::formats::parse_camera`]).
    ///
    /// ```
    /// use weldscan::calibration_file::CameraFile;
    /// let text = r#"{"format":"weldscan-camera","version":1,"image_size":[640,480],"fx":500.0,"fy":500.0,
    ///   "cx":319.5,"cy":239.5,"skew":0.0,"distortion":[0.0,0.0,0.0,0.0,0.0],"mean_reprojection_error_px":null}"#;
    /// let file = CameraFile::parse(text, std::path::Path::new("mem"))?;
    /// assert_eq!(file.camera()?.intrinsics.fx, 500.0);
    /// # Ok::<(), weldscan::Error>(())
    /// ```
    pub fn parse(text: &str, path: &Path) -> Result<Self, Error> {
        crate::formats::parse_camera(text, path)
    }

    /// Reads a camera file from disk, any of the formats [`Self::parse`] reads.
    pub fn load(path: &Path) -> Result<Self, Error> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }
}

impl Versioned for CameraFile {
    const FORMAT: &'static str = CAMERA_FORMAT;
    const VERSION: u32 = CAMERA_VERSION;
    fn format_version(&self) -> (&str, u32) {
        (&self.format, self.version)
    }
}

/// The `format` field of a sensor file.
pub const SENSOR_FORMAT: &str = "weldscan-sensor";
/// The current sensor file version.
pub const SENSOR_VERSION: u32 = 1;

/// The content of a laser-sensor file: the camera and the laser plane in
/// its frame (`normal · x = distance_mm`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensorFile {
    /// Always [`SENSOR_FORMAT`].
    pub format: String,
    /// File version ([`SENSOR_VERSION`]).
    pub version: u32,
    /// The camera.
    pub camera: CameraFile,
    /// Unit normal of the laser plane (camera frame).
    pub normal: [f64; 3],
    /// Distance of the plane from the camera centre (mm).
    pub distance_mm: f64,
    /// Mean |point-to-plane residual| of the calibration (mm), if known.
    pub mean_abs_residual_mm: Option<f64>,
}

impl SensorFile {
    /// The file content for a sensor.
    pub fn from_sensor(sensor: &weldscan_laser::LaserSensor, mean_abs_residual_mm: Option<f64>) -> Self {
        let n = sensor.plane.normal;
        Self {
            format: SENSOR_FORMAT.into(),
            version: SENSOR_VERSION,
            camera: CameraFile::from_camera(&sensor.camera, None),
            normal: [n.x, n.y, n.z],
            distance_mm: sensor.plane.distance,
            mean_abs_residual_mm,
        }
    }

    /// The sensor it describes (validated).
    pub fn sensor(&self) -> Result<weldscan_laser::LaserSensor, Error> {
        let camera = self.camera.camera()?;
        let [a, b, c] = self.normal;
        // A normal written unit by `from_sensor` reads back bit for bit
        // (`Plane::from_abcd`): a saved calibration scans as the one in
        // memory did.
        let plane = weldscan_geometry::Plane::from_abcd([a, b, c, -self.distance_mm])?;
        Ok(weldscan_laser::LaserSensor::new(camera, plane))
    }

    /// Writes the file as pretty JSON.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        save_json(self, path)
    }

    /// Reads and checks a sensor file (format name and version).
    pub fn load(path: &Path) -> Result<Self, Error> {
        load_versioned(path)
    }
}

impl Versioned for SensorFile {
    const FORMAT: &'static str = SENSOR_FORMAT;
    const VERSION: u32 = SENSOR_VERSION;
    fn format_version(&self) -> (&str, u32) {
        (&self.format, self.version)
    }
}

/// The `format` field of a hand-eye file (written by `calibrate_hand_eye --out`).
pub const HAND_EYE_FORMAT: &str = "weldscan-handeye";
/// The current hand-eye file version.
pub const HAND_EYE_VERSION: u32 = 1;

/// A rigid transform as written in hand-eye files: rotation matrix rows and
/// translation (mm).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PoseJson {
    /// Rotation matrix, row-major.
    pub rotation: [[f64; 3]; 3],
    /// Translation (mm).
    pub translation_mm: [f64; 3],
    /// The same rotation as a unit quaternion `[x, y, z, w]`, written so
    /// that a pose read back is the one written bit for bit (the matrix
    /// turned back into a quaternion differs in the last bits). Optional
    /// on reading: files without it (and other writers') use the matrix;
    /// with it, it must agree with the matrix within
    /// [`weldscan_kinematics::ROTATION_TOLERANCE`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub quaternion_xyzw: Option<[f64; 4]>,
}

impl PoseJson {
    /// The layout of `pose`.
    pub fn from_pose(pose: &Isometry3<f64>) -> Self {
        let r = pose.rotation.to_rotation_matrix();
        let m = r.matrix();
        let t = pose.translation.vector;
        Self {
            rotation: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
            translation_mm: [t.x, t.y, t.z],
            quaternion_xyzw: Some(pose.rotation.coords.into()),
        }
    }

    /// The pose (rotation checked with [`weldscan_kinematics::ROTATION_TOLERANCE`]).
    pub fn pose(&self) -> Result<Isometry3<f64>, Error> {
        let r = nalgebra::Matrix3::from_fn(|i, j| self.rotation[i][j]);
        let [x, y, z] = self.translation_mm;
        let pose = weldscan_kinematics::pose_from_parts(
            &r,
            &nalgebra::Vector3::new(x, y, z),
            weldscan_kinematics::ROTATION_TOLERANCE,
        )?;
        with_written_rotation(pose, self.quaternion_xyzw)
    }
}

/// `pose` (read from a rotation matrix) with its rotation replaced by the
/// unit quaternion `[x, y, z, w]` written beside the matrix, so that a
/// pose read back is the pose written bit for bit (the matrix turned back
/// into a quaternion differs in its last bits); the quaternion must agree
/// with the matrix within [`weldscan_kinematics::ROTATION_TOLERANCE`]
/// (unit-norm error plus angle). `None`: `pose` as it is.
pub(crate) fn with_written_rotation(pose: Isometry3<f64>, q: Option<[f64; 4]>) -> Result<Isometry3<f64>, Error> {
    let Some(q) = q else {
        return Ok(pose);
    };
    let q = nalgebra::Quaternion::from(nalgebra::Vector4::from(q));
    // Written unit by `from_pose` (renormalising would move its last bits).
    let unit = nalgebra::UnitQuaternion::new_unchecked(q);
    let off = (q.norm() - 1.0).abs() + unit.angle_to(&pose.rotation);
    if !off.is_finite() || off > weldscan_kinematics::ROTATION_TOLERANCE {
        return Err(Error::PoseQuaternionMismatch { off });
    }
    Ok(Isometry3::from_parts(pose.translation, unit))
}

/// The content of a hand-eye file:
/// `{"format": "weldscan-handeye", "version": 1, "flange_from_camera": {"rotation": [[…]], "translation_mm": […]}}`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HandEyeFile {
    /// Always [`HAND_EYE_FORMAT`].
    pub format: String,
    /// File version ([`HAND_EYE_VERSION`]).
    pub version: u32,
    /// The camera in the flange frame.
    pub flange_from_camera: PoseJson,
}

impl HandEyeFile {
    /// The file content for `flange_from_camera`.
    pub fn from_pose(flange_from_camera: &Isometry3<f64>) -> Self {
        Self {
            format: HAND_EYE_FORMAT.into(),
            version: HAND_EYE_VERSION,
            flange_from_camera: PoseJson::from_pose(flange_from_camera),
        }
    }

    /// Writes the file as pretty JSON.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        save_json(self, path)
    }

    /// Reads and checks a hand-eye file (format name and version).
    ///
    /// ```
    /// use weldscan::calibration_file::HandEyeFile;
    /// let text = r#"{"format":"weldscan-handeye","version":1,"flange_from_camera":
    ///   {"rotation":[[1,0,0],[0,1,0],[0,0,1]],"translation_mm":[50.0,130.0,100.0]}}"#;
    /// let x = HandEyeFile::parse(text, std::path::Path::new("mem"))?.flange_from_camera.pose()?;
    /// assert_eq!(x.translation.vector.y, 130.0);
    /// # Ok::<(), weldscan::Error>(())
    /// ```
    pub fn parse(text: &str, path: &Path) -> Result<Self, Error> {
        parse_versioned(text, path)
    }

    /// Reads a hand-eye file from disk.
    pub fn load(path: &Path) -> Result<Self, Error> {
        load_versioned(path)
    }
}

impl Versioned for HandEyeFile {
    const FORMAT: &'static str = HAND_EYE_FORMAT;
    const VERSION: u32 = HAND_EYE_VERSION;
    fn format_version(&self) -> (&str, u32) {
        (&self.format, self.version)
    }
}

/// A MATLAB Camera Calibration Toolbox result in the layout of the
/// recording's `matlab_reference.json`: `image_size`, `camera_matrix`
/// (3 × 3, row-major), `radial_distortion_k1_k2`, optionally
/// `tangential_distortion_p1_p2` and `radial_distortion_k3`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct MatlabCameraFile {
    /// `[width, height]` in pixels.
    pub image_size: [usize; 2],
    /// `K`, row-major, in the file's pixel convention.
    pub camera_matrix: [[f64; 3]; 3],
    /// `[k1, k2]`.
    pub radial_distortion_k1_k2: [f64; 2],
    /// `[p1, p2]` (absent: 0).
    #[serde(default)]
    pub tangential_distortion_p1_p2: [f64; 2],
    /// `k3` (absent: 0).
    #[serde(default)]
    pub radial_distortion_k3: f64,
}

impl MatlabCameraFile {
    /// The camera, with the principal point moved by `-pixel_origin` into
    /// 0-based pixels: `pixel_origin = 1` for MATLAB's own 1-based
    /// convention, 0 when the calibration was fed pixel coordinates that
    /// were already the ones to reproduce (the kr16-vgroove-2019 recording
    /// passed the camera's raw stripe coordinates to MATLAB, so its scan
    /// points project back to the camera's pixels with `pixel_origin = 0`).
    pub fn camera(&self, pixel_origin: f64) -> Result<Camera, Error> {
        let k = self.camera_matrix;
        let [k1, k2] = self.radial_distortion_k1_k2;
        let [p1, p2] = self.tangential_distortion_p1_p2;
        Ok(Camera::new(
            Intrinsics {
                fx: k[0][0],
                fy: k[1][1],
                cx: k[0][2] - pixel_origin,
                cy: k[1][2] - pixel_origin,
                skew: k[0][1],
            },
            Distortion {
                k1,
                k2,
                p1,
                p2,
                k3: self.radial_distortion_k3,
            },
            (self.image_size[0], self.image_size[1]),
        )?)
    }
}

/// A calibration file's kind, recognised by its content.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// [`CameraFile`].
    Camera,
    /// [`SensorFile`].
    Sensor,
    /// [`HandEyeFile`].
    HandEye,
    /// A calibration bundle ([`crate::pipeline::Calibration`]).
    Bundle,
    /// [`MatlabCameraFile`].
    Matlab,
}

/// Reads a file and recognises its kind by content (the `format` field,
/// or a MATLAB `camera_matrix`).
pub fn detect_kind(path: &Path) -> Result<(FileKind, String), Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        line: e.line(),
        message: e.to_string(),
    })?;
    let kind = match value.get("format").and_then(|f| f.as_str()) {
        Some(CAMERA_FORMAT) => FileKind::Camera,
        Some(SENSOR_FORMAT) => FileKind::Sensor,
        Some(HAND_EYE_FORMAT) => FileKind::HandEye,
        Some(crate::pipeline::BUNDLE_FORMAT) => FileKind::Bundle,
        None if value.get("camera_matrix").is_some() => FileKind::Matlab,
        other => {
            return Err(Error::Parse {
                path: path.to_path_buf(),
                line: 1,
                message: format!(
                    "not a calibration file this build reads (format {other:?}; expected {CAMERA_FORMAT}, \
                     {SENSOR_FORMAT}, {HAND_EYE_FORMAT}, {} or a MATLAB camera_matrix)",
                    crate::pipeline::BUNDLE_FORMAT
                ),
            });
        }
    };
    Ok((kind, text))
}

fn wrong_kind(path: &Path, kind: FileKind, need: &str) -> Error {
    Error::Parse {
        path: path.to_path_buf(),
        line: 1,
        message: format!("a {kind:?} file holds no {need}"),
    }
}

/// The camera of any file that holds one: camera, sensor, bundle, or a
/// MATLAB calibration (principal point moved by `-matlab_pixel_origin`, see
/// [`MatlabCameraFile::camera`]).
pub fn load_camera(path: &Path, matlab_pixel_origin: f64) -> Result<Camera, Error> {
    let (kind, text) = detect_kind(path)?;
    match kind {
        FileKind::Camera => CameraFile::parse(&text, path)?.camera(),
        FileKind::Sensor => Ok(parse_versioned::<SensorFile>(&text, path)?.sensor()?.camera),
        FileKind::Bundle => Ok(crate::pipeline::Calibration::parse(&text, path)?.sensor.camera),
        FileKind::Matlab => serde_json::from_str::<MatlabCameraFile>(&text)
            .map_err(|e| Error::Parse {
                path: path.to_path_buf(),
                line: e.line(),
                message: e.to_string(),
            })?
            .camera(matlab_pixel_origin),
        FileKind::HandEye => Err(wrong_kind(path, kind, "camera")),
    }
}

/// The camera and laser plane of a sensor file or a bundle.
pub fn load_sensor(path: &Path) -> Result<weldscan_laser::LaserSensor, Error> {
    let (kind, text) = detect_kind(path)?;
    match kind {
        FileKind::Sensor => parse_versioned::<SensorFile>(&text, path)?.sensor(),
        FileKind::Bundle => Ok(crate::pipeline::Calibration::parse(&text, path)?.sensor),
        _ => Err(wrong_kind(path, kind, "laser plane")),
    }
}

/// `flange_from_camera` of a hand-eye file or a bundle.
pub fn load_hand_eye(path: &Path) -> Result<Isometry3<f64>, Error> {
    let (kind, text) = detect_kind(path)?;
    match kind {
        FileKind::HandEye => HandEyeFile::parse(&text, path)?.flange_from_camera.pose(),
        FileKind::Bundle => Ok(crate::pipeline::Calibration::parse(&text, path)?.flange_from_camera),
        _ => Err(wrong_kind(path, kind, "hand-eye transform")),
    }
}
