//! Versioned calibration files (JSON).
//!
//! A camera file holds the intrinsics and distortion in weldscan's 0-based
//! pixel convention:
//!
//! ```json
//! { "format": "weldscan-camera", "version": 1, "image_size": [2048, 1088],
//!   "fx": 3026.4, "fy": 3029.8, "cx": 1038.8, "cy": 569.45, "skew": 0.0,
//!   "distortion": [-0.0468, 0.370, 0.0, 0.0, 0.0],
//!   "mean_reprojection_error_px": 0.19 }
//! ```

use std::path::Path;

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
    std::fs::write(path, text).map_err(|source| Error::Io {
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
