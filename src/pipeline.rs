//! The end-to-end pipeline: a calibration bundle and a scanner that turns
//! stripe profiles plus flange poses into a point cloud and groove
//! parameters.

use std::path::Path;
use std::sync::OnceLock;

use nalgebra::{Isometry3, Point2};
use serde::{Deserialize, Serialize};
use weldscan_groove::{GrooveParams, PointCloud, ScanPoint, SeamReport, measure_scan, measure_snaps};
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
    /// snap `i`, taken at `base_from_flange[i]`. For the report alone,
    /// [`Scanner::measure_profiles`] is faster (no cloud).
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
        let base_from_camera = self.cameras(base_from_flange, profiles)?;
        let snaps: Vec<usize> = (0..profiles.len()).collect();
        self.with_table(|table| {
            // Snaps on all cores with the `parallel` feature, written
            // straight into the cloud in snap order (each snap triangulated
            // twice, to count and to copy: cheaper than keeping a copy of
            // every snap's points, or a serial copy of the whole cloud).
            let (points, counts) = weldscan_numeric::par::flat_map_with(&snaps, Vec::new, |taken, &snap, out| {
                self.snap_points(table, snap, &base_from_camera[snap], &profiles[snap], taken, out);
            })?;
            let dropouts = profiles.iter().zip(counts).map(|(p, n)| p.len() - n).collect();
            Ok(PointCloud { points, dropouts })
        })?
    }

    /// Assembles and measures a scan as [`Scanner::scan`] does, without
    /// keeping the cloud: the same report (bit for bit), at a fraction of
    /// the memory (each snap's points are triangulated again where the
    /// measurement needs them, then dropped; a 1000-snap scan's cloud is
    /// about 130 MB).
    pub fn measure_profiles(
        &self,
        base_from_flange: &[Isometry3<f64>],
        profiles: &[Vec<Point2<f64>>],
    ) -> Result<SeamReport, Error> {
        let base_from_camera = self.cameras(base_from_flange, profiles)?;
        let c = &self.calibration;
        self.with_table(|table| {
            let points = |snap: usize| {
                let mut out = Vec::with_capacity(profiles[snap].len());
                self.snap_points(
                    table,
                    snap,
                    &base_from_camera[snap],
                    &profiles[snap],
                    &mut Vec::new(),
                    &mut out,
                );
                std::borrow::Cow::Owned(out)
            };
            Ok(measure_snaps(
                &points,
                &c.sensor.plane,
                &base_from_camera,
                &self.params,
            )?)
        })?
    }

    /// The camera pose of every snap, after the checks of
    /// [`weldscan_groove::assemble`]: as many poses as profiles, at least
    /// one, and finite poses.
    fn cameras(
        &self,
        base_from_flange: &[Isometry3<f64>],
        profiles: &[Vec<Point2<f64>>],
    ) -> Result<Vec<Isometry3<f64>>, Error> {
        Ok(weldscan_groove::base_from_camera(
            &self.calibration.flange_from_camera,
            base_from_flange,
            profiles.len(),
        )?)
    }

    /// One snap's points (into `out`, cleared first) of [`Scanner::assemble`];
    /// the stripe pixels that give none are the snap's dropouts. `taken`
    /// is scratch (the columns whose table entry a pixel took).
    fn snap_points(
        &self,
        table: &ProfileTriangulator,
        snap: usize,
        base_from_camera: &Isometry3<f64>,
        profile: &[Point2<f64>],
        taken: &mut Vec<bool>,
        out: &mut Vec<ScanPoint>,
    ) {
        let sensor = &self.calibration.sensor;
        let width = sensor.camera.image_size.0;
        taken.clear();
        taken.resize(width, false);
        out.clear();
        for px in profile {
            // The nearest column for a pixel within WHOLE_COLUMN_PX of a
            // column 0 or above (`round` without its library call; any other
            // pixel fails the test below either way; the column kept as an
            // integer, one conversion per pixel). The first such pixel of a
            // column with a finite row takes the table; any other pixel the
            // exact path.
            let u = (px.x + 0.5) as i64;
            let free = usize::try_from(u)
                .ok()
                .filter(|_| (px.x - u as f64).abs() <= WHOLE_COLUMN_PX && px.y.is_finite())
                .and_then(|c| taken.get_mut(c).filter(|t| !**t).map(|t| (c, t)));
            let p = match free {
                Some((column, t)) => {
                    *t = true;
                    table.point(column, px.y)
                }
                None => sensor.triangulate(px).ok().flatten(),
            };
            if let Some(p) = p {
                out.push(ScanPoint {
                    base: base_from_camera * p,
                    camera: p,
                    snap,
                    column: px.x,
                });
            }
        }
    }
}
