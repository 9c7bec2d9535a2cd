//! The end-to-end pipeline: a calibration bundle and a scanner that turns
//! stripe profiles plus flange poses into a point cloud and groove
//! parameters.

use std::path::Path;

use nalgebra::{Isometry3, Point2};
use serde::{Deserialize, Serialize};
use weldscan_groove::{GrooveParams, PointCloud, SeamReport, assemble, measure_scan};
use weldscan_laser::LaserSensor;

use crate::Error;
use crate::calibration_file::{SensorFile, Versioned, load_versioned, save_json};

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
}

impl Calibration {
    /// Writes the bundle as versioned JSON.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        let m = self.flange_from_camera.to_homogeneous();
        let file = BundleFile {
            format: BUNDLE_FORMAT.into(),
            version: BUNDLE_VERSION,
            sensor: SensorFile::from_sensor(&self.sensor, None),
            flange_from_camera: std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
        };
        save_json(&file, path)
    }

    /// Reads a bundle written by [`Calibration::save`].
    pub fn load(path: &Path) -> Result<Self, Error> {
        let file: BundleFile = load_versioned(path)?;
        let m = nalgebra::Matrix4::from_fn(|i, j| file.flange_from_camera[i][j]);
        let flange_from_camera = weldscan_kinematics::pose_from_matrix(&m, 1e-6)?;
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
#[derive(Debug, Clone)]
pub struct Scanner {
    /// The calibration.
    pub calibration: Calibration,
    /// Groove measurement settings.
    pub params: GrooveParams,
}

impl Scanner {
    /// A scanner with default groove settings.
    pub fn new(calibration: Calibration) -> Self {
        Self {
            calibration,
            params: GrooveParams::default(),
        }
    }

    /// Assembles and measures a scan: `profiles[i]` are the stripe pixels of
    /// snap `i`, taken at `base_from_flange[i]`.
    pub fn scan(
        &self,
        base_from_flange: &[Isometry3<f64>],
        profiles: &[Vec<Point2<f64>>],
    ) -> Result<(PointCloud, SeamReport), Error> {
        let c = &self.calibration;
        let cloud = assemble(&c.sensor, &c.flange_from_camera, base_from_flange, profiles)?;
        let cams: Vec<Isometry3<f64>> = base_from_flange.iter().map(|p| p * c.flange_from_camera).collect();
        let report = measure_scan(&cloud, &c.sensor.plane, &cams, &self.params)?;
        Ok((cloud, report))
    }
}
