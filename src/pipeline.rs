//! The end-to-end pipeline: a calibration bundle and a scanner that turns
//! stripe profiles plus flange poses into a point cloud and groove
//! parameters.

use std::path::Path;
use std::sync::OnceLock;

use nalgebra::{Isometry3, Point2};
use serde::{Deserialize, Serialize};
use weldscan_groove::{GrooveError, GrooveParams, PointCloud, ScanPoint, SeamReport, measure_scan};
use weldscan_laser::{LaserSensor, ProfileTriangulator};

use crate::Error;
use crate::calibration_file::{SensorFile, Versioned, load_versioned, parse_versioned, save_json};

/// The `format` field of a bundle file.
pub const BUNDLE_FORMAT: &str = "weldscan-calibration";
/// The current bundle version.
pub const BUNDLE_VERSION: u32 = 1;

/// Everything a scan needs: camera, laser plane and hand-eye.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Calibration {
    /// Camera and laser plane.
    pub sensor: LaserSensor,
    /// `flange_from_camera` (mm).
    pub flange_from_camera: Isometry3<f64>,
}

#[derive(Serialize, Deserialize)]
struct BundleFile {
    format: String,
    version: u32,
    sensor: SensorFile,
    /// Row-major 4 × 4, mm.
    flange_from_camera: [[f64; 4]; 4],
    /// Its rotation as the unit quaternion `[x, y, z, w]` (optional: read
    /// back bit for bit; see `calibration_file::with_written_rotation`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    flange_from_camera_quaternion_xyzw: Option<[f64; 4]>,
}

impl Calibration {
    fn file(&self) -> BundleFile {
        let m = self.flange_from_camera.to_homogeneous();
        BundleFile {
            format: BUNDLE_FORMAT.into(),
            version: BUNDLE_VERSION,
            sensor: SensorFile::from_sensor(&self.sensor, None),
            flange_from_camera: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
            flange_from_camera_quaternion_xyzw: Some(self.flange_from_camera.rotation.coords.into()),
        }
    }

    /// Writes the bundle as versioned JSON.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        save_json(&self.file(), path)
    }

    /// The bundle's JSON text (what [`Calibration::save`] writes).
    pub fn to_json_string(&self) -> Result<String, Error> {
        serde_json::to_string_pretty(&self.file()).map_err(|e| Error::Parse {
            path: "calibration bundle".into(),
            line: 0,
            message: e.to_string(),
        })
    }

    /// Reads a bundle written by [`Calibration::save`].
    pub fn load(path: &Path) -> Result<Self, Error> {
        Self::from_file(load_versioned(path)?)
    }

    /// Parses the text of a bundle; `path` is only used in errors.
    pub fn parse(text: &str, path: &Path) -> Result<Self, Error> {
        Self::from_file(parse_versioned(text, path)?)
    }

    fn from_file(file: BundleFile) -> Result<Self, Error> {
        let m = nalgebra::Matrix4::from_fn(|i, j| file.flange_from_camera[i][j]);
        let flange_from_camera = crate::calibration_file::with_written_rotation(
            weldscan_kinematics::pose_from_matrix(&m, 1e-6)?,
            file.flange_from_camera_quaternion_xyzw,
        )?;
        Ok(Self {
            sensor: file.sensor.sensor()?,
            flange_from_camera,
        })
    }
}

impl Versioned for BundleFile {
    const FORMAT: &'static str = BUNDLE_FORMAT;
    const VERSION: u32 = BUNDLE_VERSION;
    fn format_version(&self) -> (&str, u32) {
        (&self.format, self.version)
    }
}

/// Turns stripe profiles and flange poses into a cloud and groove parameters.
///
/// Profiles are triangulated on the table fast path
/// ([`ProfileTriangulator`], built once per scanner on first use: about
/// 18 MB for 2048 × 1088 and a fraction of a second): pixels on whole
/// columns (within 1e-6 px) take the table, any other pixel (and a second
/// pixel in a column already taken) the exact per-pixel path.
#[derive(Clone)]
pub struct Scanner {
    /// The calibration.
    pub calibration: Calibration,
    /// Groove measurement settings.
    pub params: GrooveParams,
    table: OnceLock<ProfileTriangulator>,
}

impl std::fmt::Debug for Scanner {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scanner")
            .field("calibration", &self.calibration)
            .field("params", &self.params)
            .field("table_built", &self.table.get().is_some())
            .finish()
    }
}

/// Largest distance (px) of a pixel's column from a whole column for the
/// table path.
const WHOLE_COLUMN_PX: f64 = 1e-6;

impl Scanner {
    /// A scanner with default groove settings.
    pub fn new(calibration: Calibration) -> Self {
        Self::with_params(calibration, GrooveParams::default())
    }

    /// A scanner with the given groove settings.
    pub fn with_params(calibration: Calibration, params: GrooveParams) -> Self {
        Self {
            calibration,
            params,
            table: OnceLock::new(),
        }
    }

    /// Assembles and measures a scan: `profiles[i]` are the stripe pixels of
    /// snap `i`, taken at `base_from_flange[i]`.
    pub fn scan(
        &self,
        base_from_flange: &[Isometry3<f64>],
        profiles: &[Vec<Point2<f64>>],
    ) -> Result<(PointCloud, SeamReport), Error> {
        let cloud = self.assemble(base_from_flange, profiles)?;
        let report = self.measure(&cloud, base_from_flange)?;
        Ok((cloud, report))
    }

    /// Measures an assembled cloud whose snap `i` was taken at `base_from_flange[i]`.
    pub fn measure(&self, cloud: &PointCloud, base_from_flange: &[Isometry3<f64>]) -> Result<SeamReport, Error> {
        let c = &self.calibration;
        let cams: Vec<Isometry3<f64>> = base_from_flange.iter().map(|p| p * c.flange_from_camera).collect();
        Ok(measure_scan(cloud, &c.sensor.plane, &cams, &self.params)?)
    }

    /// The table of the current calibration (rebuilt, not cached, when
    /// `calibration` was changed after the first scan).
    fn with_table<T>(&self, f: impl FnOnce(&ProfileTriangulator) -> T) -> Result<T, Error> {
        let sensor = self.calibration.sensor;
        if let Some(t) = self.table.get() {
            if *t.sensor() == sensor {
                return Ok(f(t));
            }
            return Ok(f(&ProfileTriangulator::new(sensor)?));
        }
        let built = ProfileTriangulator::new(sensor)?;
        Ok(f(self.table.get_or_init(|| built)))
    }

    /// Profiles → base-frame cloud (the checks of
    /// [`weldscan_groove::assemble`], the table fast path).
    pub fn assemble(
        &self,
        base_from_flange: &[Isometry3<f64>],
        profiles: &[Vec<Point2<f64>>],
    ) -> Result<PointCloud, Error> {
        if base_from_flange.len() != profiles.len() {
            return Err(GrooveError::CountMismatch {
                poses: base_from_flange.len(),
                profiles: profiles.len(),
            }
            .into());
        }
        if profiles.is_empty() {
            return Err(GrooveError::Empty { what: "scan" }.into());
        }
        let width = self.calibration.sensor.camera.image_size.0;
        let snaps: Vec<usize> = (0..profiles.len()).collect();
        self.with_table(|table| {
            // Snaps on all cores with the `parallel` feature (per worker
            // its row and point buffers), joined in snap order: the same
            // cloud, and the first snap's error, as the loop over snaps.
            let per_snap = weldscan_numeric::par::map_with(
                &snaps,
                || (vec![f64::NAN; width], vec![None; width]),
                |(rows, out), &snap| {
                    self.assemble_snap(table, snap, &base_from_flange[snap], &profiles[snap], rows, out)
                },
            );
            let mut parts = Vec::with_capacity(per_snap.len());
            let mut dropouts = Vec::with_capacity(per_snap.len());
            for snap in per_snap {
                let (points, dropped) = snap?;
                parts.push(points);
                dropouts.push(dropped);
            }
            // The join copied on all cores too (a serial copy of the whole
            // cloud would leave the other cores idle).
            Ok(PointCloud {
                points: weldscan_numeric::par::concat(&parts),
                dropouts,
            })
        })?
    }

    /// One snap of [`Scanner::assemble`]: its points and the number of
    /// stripe pixels that gave none. `rows` and `out` are scratch, one entry
    /// per image column.
    fn assemble_snap(
        &self,
        table: &ProfileTriangulator,
        snap: usize,
        pose: &Isometry3<f64>,
        profile: &[Point2<f64>],
        rows: &mut [f64],
        out: &mut [Option<nalgebra::Point3<f64>>],
    ) -> Result<(Vec<ScanPoint>, usize), Error> {
        let c = self.calibration;
        let width = rows.len();
        if pose
            .translation
            .vector
            .iter()
            .chain(pose.rotation.coords.iter())
            .any(|v| !v.is_finite())
        {
            return Err(GrooveError::NonFinite { what: "flange pose" }.into());
        }
        let base_from_camera = pose * c.flange_from_camera;
        rows.fill(f64::NAN);
        // Per pixel: Some(column) when it takes the table.
        let mut on_table = Vec::with_capacity(profile.len());
        for px in profile {
            // The nearest column for a pixel within WHOLE_COLUMN_PX of a
            // column 0 or above (`round` without its library call; any other
            // pixel fails the test below either way).
            let u = ((px.x + 0.5) as i64) as f64;
            let whole = (px.x - u).abs() <= WHOLE_COLUMN_PX && u >= 0.0 && (u as usize) < width;
            if whole && rows[u as usize].is_nan() && px.y.is_finite() {
                rows[u as usize] = px.y;
                on_table.push(Some(u as usize));
            } else {
                on_table.push(None);
            }
        }
        table.triangulate(rows, out)?;
        let mut points = Vec::with_capacity(profile.len());
        let mut dropped = 0;
        for (px, t) in profile.iter().zip(&on_table) {
            let p = match t {
                Some(u) => out[*u],
                None => c.sensor.triangulate(px).ok().flatten(),
            };
            match p {
                Some(p) => points.push(ScanPoint {
                    base: base_from_camera * p,
                    camera: p,
                    snap,
                    column: px.x,
                }),
                None => dropped += 1,
            }
        }
        Ok((points, dropped))
    }
}
