//! A session: a folder of calibration views and a scan, described by an
//! optional manifest `session.json`, and the whole chain on it.
//!
//! The whole chain in a few lines (`Session::open`, `calibrate_session`,
//! `Scanner::scan_session`) runs as the doc example of
//! `write_simulated_session` (feature `sim`) on a small simulated session
//! written to a temporary folder.
//!
//! The manifest (every field optional except `format` and `version`; paths
//! relative to the session folder; without a manifest every default
//! applies, which is the layout of the kr16-vgroove-2019 recording):
//!
//! ```json
//! { "format": "weldscan-session", "version": 1,
//!   "board": {"cols": 9, "rows": 6, "square_mm": 20.0},
//!   "model": "auto",
//!   "calibration": {
//!     "images": "calibration/images",
//!     "robot": {"file": "calibration/robot_poses.csv", "units": "m", "layout": "matrix"},
//!     "stripes": {"folder": "calibration/laser", "row_origin": 0} },
//!   "scan": {
//!     "robot": {"file": "scan/flange_poses.csv", "units": "m", "layout": "matrix"},
//!     "source": "images",
//!     "images": "scan/images",
//!     "stripes": {"folder": "scan/stripes", "row_origin": 0},
//!     "points": {"folder": "scan/profiles",
//!                "camera": {"file": "calibration/matlab_reference.json", "pixel_origin": 0}} },
//!   "extraction": {"method": "cog", "threshold": 120, "min_width": 1, "max_width": 64, "aoi": null},
//!   "expected": {"thickness_mm": 15.0, "top_width_mm": 30.0} }
//! ```
//!
//! Files are paired by the number in their stem (`01.png` ↔ robot row
//! `view` 1 ↔ `01.csv`), never by sort order. `calibration.stripes: null`
//! extracts the stripes from the board images with `extraction`.

mod calibrate;
mod report;
#[cfg(feature = "sim")]
mod simulated;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point2};
use serde::{Deserialize, Serialize};
use weldscan_camera::Camera;
use weldscan_profile::{Aoi, ColumnResult, ImageView, Method, ProfileExtractor, ProfileParams};

use crate::Error;
use crate::recording::{
    IMAGE_EXTENSIONS, LengthUnit, PoseLayout, RobotPoseRecord, numbered_files, read_pose_file, read_profile_pixels,
    read_stripe_csv_with_origin,
};

pub use calibrate::{
    CalibrateParams, LensModel, ModelChoice, PlausibilityParams, SessionCalibration, ViewData, ViewOutcome,
    calibrate_session, calibrate_views,
};
pub use report::{GrooveRun, Reference, ScanGrooveOptions, SessionScan, scan_groove};
#[cfg(feature = "sim")]
pub use simulated::{
    BOARD_IMAGE_FILL, SNAP_STEP_MM, SimulatedScene, SimulatedSession, calibration_distance_mm, iso_scene,
    run_builtin_simulation, scene_joint, scene_name, write_simulated_session,
};

/// The `format` field of a session manifest.
pub const SESSION_FORMAT: &str = "weldscan-session";
/// The current manifest version.
pub const SESSION_VERSION: u32 = 1;
/// The manifest's file name in a session folder.
pub const MANIFEST_NAME: &str = "session.json";

/// A checkerboard: inner corners and square size.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoardSpec {
    /// Inner corners along the board's x.
    pub cols: usize,
    /// Inner corners along y.
    pub rows: usize,
    /// Square size (mm).
    pub square_mm: f64,
}

impl BoardSpec {
    /// Errors unless both counts are at least 2 and the square is positive.
    pub fn validate(&self) -> Result<(), Error> {
        if self.cols < 2 || self.rows < 2 {
            return Err(Error::InvalidSetting {
                name: "board",
                value: format!("{}x{}", self.cols, self.rows),
                reason: "inner corners: at least 2 × 2",
            });
        }
        if !(self.square_mm.is_finite() && self.square_mm > 0.0) {
            return Err(Error::InvalidSetting {
                name: "square_mm",
                value: self.square_mm.to_string(),
                reason: "a positive square size in mm",
            });
        }
        Ok(())
    }
}

/// A pose file and how to read it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PoseFileSpec {
    /// The file (relative to the session folder).
    pub file: PathBuf,
    /// Unit of the translations.
    #[serde(default)]
    pub units: LengthUnit,
    /// Columns.
    #[serde(default)]
    pub layout: PoseLayout,
}

/// A folder of stripe files `u,v` per image column (`v = 0`: none).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StripeFiles {
    /// The folder.
    pub folder: PathBuf,
    /// What the files' rows count from: 0 or 1 (the flag `--row-offset`
    /// takes any pixel offset).
    #[serde(default)]
    pub row_origin: f64,
}

/// The camera model that made camera-frame scan points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointsCamera {
    /// A camera file, sensor file, bundle, or MATLAB calibration.
    pub file: PathBuf,
    /// For a MATLAB file: what its pixel coordinates count from
    /// (see [`crate::calibration_file::MatlabCameraFile::camera`]).
    #[serde(default)]
    pub pixel_origin: f64,
}

/// Camera-frame scan points and their camera.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointFiles {
    /// Folder of `x,y,z` files (mm, camera frame), one per snap.
    pub folder: PathBuf,
    /// The camera model that made them.
    pub camera: PointsCamera,
}

/// Where a scan's profiles come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ScanSource {
    /// Stripe images, extracted with the session's extraction settings.
    Images,
    /// Stripe files `u,v` per column.
    Stripes,
    /// Camera-frame points, projected back to pixels with their camera.
    Points,
}

impl std::str::FromStr for ScanSource {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "images" => Ok(Self::Images),
            "stripes" => Ok(Self::Stripes),
            "points" => Ok(Self::Points),
            other => Err(format!("unknown scan source {other:?} (images, stripes or points)")),
        }
    }
}

/// The calibration part of a manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationLayout {
    /// Board images.
    #[serde(default = "default_cal_images")]
    pub images: PathBuf,
    /// Flange poses, one row per image (`view` column = the image's number).
    #[serde(default = "default_cal_robot")]
    pub robot: PoseFileSpec,
    /// The camera's stripe files of the board views; `None` extracts the
    /// stripes from the images.
    #[serde(default = "default_cal_stripes")]
    pub stripes: Option<StripeFiles>,
}

/// The scan part of a manifest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScanLayout {
    /// Flange poses, one row per snap (`snap` column = the files' number).
    #[serde(default = "default_scan_robot")]
    pub robot: PoseFileSpec,
    /// The source; `None`: images when the image folder exists, else
    /// stripes when that folder exists, else points.
    #[serde(default)]
    pub source: Option<ScanSource>,
    /// Stripe images.
    #[serde(default = "default_scan_images")]
    pub images: PathBuf,
    /// Stripe files.
    #[serde(default = "default_scan_stripes")]
    pub stripes: StripeFiles,
    /// Camera-frame points.
    #[serde(default = "default_scan_points")]
    pub points: PointFiles,
}

/// Stripe extraction settings (the names of `extract_profile --method`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExtractionSpec {
    /// `max`, `max-plateau`, `trsh`, `cog`, `cog-bg`, `gauss3` or `gauss`.
    #[serde(default = "default_method")]
    pub method: String,
    /// Intensity threshold (grey levels).
    #[serde(default = "default_threshold")]
    pub threshold: u32,
    /// Narrowest accepted run (px).
    #[serde(default = "default_min_width")]
    pub min_width: usize,
    /// Widest accepted run (px).
    #[serde(default = "default_max_width")]
    pub max_width: usize,
    /// Area of interest `[x, y, width, height]` (px); `None`: whole image.
    #[serde(default)]
    pub aoi: Option<[usize; 4]>,
}

impl Default for ExtractionSpec {
    /// [`ProfileParams::default`]'s settings.
    fn default() -> Self {
        Self {
            method: default_method(),
            threshold: default_threshold(),
            min_width: default_min_width(),
            max_width: default_max_width(),
            aoi: None,
        }
    }
}

impl ExtractionSpec {
    /// The extractor settings.
    pub fn params(&self) -> Result<ProfileParams, Error> {
        let method = Method::from_name(&self.method).ok_or_else(|| Error::InvalidSetting {
            name: "extraction.method",
            value: self.method.clone(),
            reason: Method::NAMES,
        })?;
        Ok(ProfileParams {
            method,
            threshold: self.threshold,
            aoi: self.aoi.map(|[x, y, width, height]| Aoi { x, y, width, height }),
            min_width: self.min_width,
            max_width: self.max_width,
            ..ProfileParams::default()
        })
    }
}

fn default_method() -> String {
    "cog".into()
}
fn default_threshold() -> u32 {
    ProfileParams::default().threshold
}
fn default_min_width() -> usize {
    ProfileParams::default().min_width
}
fn default_max_width() -> usize {
    ProfileParams::default().max_width
}
fn default_cal_images() -> PathBuf {
    "calibration/images".into()
}
fn default_cal_robot() -> PoseFileSpec {
    PoseFileSpec {
        file: "calibration/robot_poses.csv".into(),
        units: LengthUnit::Metres,
        layout: PoseLayout::Matrix,
    }
}
fn default_cal_stripes() -> Option<StripeFiles> {
    Some(StripeFiles {
        folder: "calibration/laser".into(),
        row_origin: 0.0,
    })
}
fn default_scan_robot() -> PoseFileSpec {
    PoseFileSpec {
        file: "scan/flange_poses.csv".into(),
        units: LengthUnit::Metres,
        layout: PoseLayout::Matrix,
    }
}
fn default_scan_images() -> PathBuf {
    "scan/images".into()
}
fn default_scan_stripes() -> StripeFiles {
    StripeFiles {
        folder: "scan/stripes".into(),
        row_origin: 0.0,
    }
}
fn default_scan_points() -> PointFiles {
    PointFiles {
        folder: "scan/profiles".into(),
        camera: PointsCamera {
            file: "calibration/matlab_reference.json".into(),
            pixel_origin: 0.0,
        },
    }
}

impl Default for CalibrationLayout {
    fn default() -> Self {
        Self {
            images: default_cal_images(),
            robot: default_cal_robot(),
            stripes: default_cal_stripes(),
        }
    }
}

impl Default for ScanLayout {
    fn default() -> Self {
        Self {
            robot: default_scan_robot(),
            source: None,
            images: default_scan_images(),
            stripes: default_scan_stripes(),
            points: default_scan_points(),
        }
    }
}

/// The content of `session.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Always [`SESSION_FORMAT`].
    pub format: String,
    /// [`SESSION_VERSION`].
    pub version: u32,
    /// The calibration board.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub board: Option<BoardSpec>,
    /// Lens model of the camera calibration.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<LensModel>,
    /// Calibration files.
    #[serde(default)]
    pub calibration: CalibrationLayout,
    /// Scan files.
    #[serde(default)]
    pub scan: ScanLayout,
    /// Stripe extraction from images.
    #[serde(default)]
    pub extraction: ExtractionSpec,
    /// Known groove values (the JSON names of `scan_groove --json`, e.g.
    /// `thickness_mm`, `left_bevel_deg`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub expected: Option<BTreeMap<String, f64>>,
}

impl Default for Manifest {
    /// The recording's layout, no board, no expected values.
    fn default() -> Self {
        Self {
            format: SESSION_FORMAT.into(),
            version: SESSION_VERSION,
            board: None,
            model: None,
            calibration: CalibrationLayout::default(),
            scan: ScanLayout::default(),
            extraction: ExtractionSpec::default(),
            expected: None,
        }
    }
}

impl Manifest {
    /// Parses a manifest and checks its format and version; `path` is only
    /// used in errors.
    ///
    /// ```
    /// use weldscan::session::Manifest;
    /// let m = Manifest::parse(r#"{"format":"weldscan-session","version":1,
    ///     "board":{"cols":9,"rows":6,"square_mm":20}}"#, std::path::Path::new("mem"))?;
    /// assert_eq!(m.board.unwrap().cols, 9);
    /// assert_eq!(m.calibration.images, std::path::PathBuf::from("calibration/images"));
    /// # Ok::<(), weldscan::Error>(())
    /// ```
    pub fn parse(text: &str, path: &Path) -> Result<Self, Error> {
        crate::calibration_file::parse_versioned(text, path)
    }

    /// Writes the manifest as pretty JSON.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        crate::calibration_file::save_json(self, path)
    }
}

impl crate::calibration_file::Versioned for Manifest {
    const FORMAT: &'static str = SESSION_FORMAT;
    const VERSION: u32 = SESSION_VERSION;
    fn format_version(&self) -> (&str, u32) {
        (&self.format, self.version)
    }
}

/// Settings given on the command line; each overrides the manifest.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SessionOverrides {
    /// `--board CxR`: inner corners.
    pub board: Option<(usize, usize)>,
    /// `--square MM`.
    pub square_mm: Option<f64>,
    /// `--row-offset PX`: what the stripe files' rows count from (all stripe files).
    pub row_offset: Option<f64>,
    /// `--robot-units m|mm` (calibration and scan pose files).
    pub robot_units: Option<LengthUnit>,
    /// `--scan-source images|stripes|points`.
    pub scan_source: Option<ScanSource>,
    /// `--profiles-camera FILE`: the camera that made the scan points.
    pub profiles_camera: Option<PathBuf>,
    /// `--model k1k2|full|auto`.
    pub model: Option<LensModel>,
    /// `--method NAME`: the stripe extraction method of the images (an
    /// [`ExtractionSpec::method`] name).
    pub extraction_method: Option<String>,
    /// `--threshold DN`: the stripe extraction threshold of the images, in
    /// the images' own grey levels.
    pub extraction_threshold: Option<u32>,
}

/// A session folder with its settings resolved (manifest, flags, defaults).
#[derive(Debug, Clone, PartialEq)]
pub struct Session {
    /// The folder.
    pub dir: PathBuf,
    /// The manifest read, if the folder has one.
    pub manifest_path: Option<PathBuf>,
    /// The resolved settings (paths still relative to `dir`).
    pub manifest: Manifest,
    /// The scan source resolved.
    pub scan_source: ScanSource,
    /// Lens model resolved (default [`LensModel::Auto`]).
    pub model: LensModel,
}

/// One board view of a session: its image, stripe file and flange pose.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewFiles {
    /// The number pairing the files.
    pub id: usize,
    /// The board image.
    pub image: PathBuf,
    /// The stripe file, when the session has them.
    pub stripe: Option<PathBuf>,
    /// The flange pose (mm).
    pub base_from_flange: Isometry3<f64>,
}

/// One snap of a scan: its profile file (image, stripe or points) and pose.
#[derive(Debug, Clone, PartialEq)]
pub struct SnapFiles {
    /// The number pairing the file and the pose row.
    pub id: usize,
    /// The profile file.
    pub file: PathBuf,
    /// The flange pose (mm).
    pub base_from_flange: Isometry3<f64>,
}

impl Session {
    /// Opens a session folder: reads `session.json` when present, applies
    /// `overrides`, resolves the scan source. Files are read later, by what
    /// needs them.
    pub fn open(dir: &Path, overrides: &SessionOverrides) -> Result<Self, Error> {
        if !dir.is_dir() {
            return Err(Error::Io {
                path: dir.to_path_buf(),
                source: std::io::Error::new(std::io::ErrorKind::NotFound, "not a folder"),
            });
        }
        let manifest_file = dir.join(MANIFEST_NAME);
        let (mut manifest, manifest_path) = if manifest_file.is_file() {
            let text = std::fs::read_to_string(&manifest_file).map_err(|source| Error::Io {
                path: manifest_file.clone(),
                source,
            })?;
            (Manifest::parse(&text, &manifest_file)?, Some(manifest_file))
        } else {
            (Manifest::default(), None)
        };
        if let Some((cols, rows)) = overrides.board {
            let square_mm =
                overrides
                    .square_mm
                    .or(manifest.board.map(|b| b.square_mm))
                    .ok_or(Error::MissingSetting {
                        what: "the board's square size",
                        hint: "give --square MM (or board.square_mm in session.json)",
                    })?;
            manifest.board = Some(BoardSpec { cols, rows, square_mm });
        } else if let Some(square_mm) = overrides.square_mm {
            let b = manifest.board.as_mut().ok_or(Error::MissingSetting {
                what: "the board's inner corners",
                hint: "give --board CxR (or board in session.json)",
            })?;
            b.square_mm = square_mm;
        }
        if let Some(b) = &manifest.board {
            b.validate()?;
        }
        if let Some(r) = overrides.row_offset {
            if let Some(s) = manifest.calibration.stripes.as_mut() {
                s.row_origin = r;
            }
            manifest.scan.stripes.row_origin = r;
        }
        for s in manifest
            .calibration
            .stripes
            .iter()
            .chain(std::iter::once(&manifest.scan.stripes))
        {
            if !s.row_origin.is_finite() {
                return Err(Error::InvalidSetting {
                    name: "row_origin",
                    value: s.row_origin.to_string(),
                    reason: "a finite row offset in pixels (0 or 1)",
                });
            }
        }
        if let Some(u) = overrides.robot_units {
            manifest.calibration.robot.units = u;
            manifest.scan.robot.units = u;
        }
        if let Some(c) = &overrides.profiles_camera {
            // A path given on the command line is taken as given (relative
            // to the working folder), not to the session folder.
            manifest.scan.points.camera.file = std::path::absolute(c).map_err(|source| Error::Io {
                path: c.clone(),
                source,
            })?;
        }
        if let Some(m) = overrides.model {
            manifest.model = Some(m);
        }
        if let Some(m) = &overrides.extraction_method {
            manifest.extraction.method = m.clone();
        }
        if let Some(t) = overrides.extraction_threshold {
            manifest.extraction.threshold = t;
        }
        manifest.extraction.params()?;
        if let Some(k) = manifest
            .expected
            .iter()
            .flat_map(|e| e.keys())
            .find(|k| weldscan_groove::GrooveParameter::from_key(k).is_none())
        {
            return Err(Error::InvalidSetting {
                name: "expected",
                value: k.clone(),
                reason: "keys are the groove parameters' JSON names (thickness_mm, top_width_mm, depth_mm, left_bevel_deg, …)",
            });
        }
        manifest.extraction.params()?;
        let scan_source = match overrides.scan_source.or(manifest.scan.source) {
            Some(s) => s,
            None if has_files(&dir.join(&manifest.scan.images), &IMAGE_EXTENSIONS) => ScanSource::Images,
            None if has_files(&dir.join(&manifest.scan.stripes.folder), &["csv"]) => ScanSource::Stripes,
            None => ScanSource::Points,
        };
        manifest.scan.source = Some(scan_source);
        let model = manifest.model.unwrap_or_default();
        Ok(Self {
            dir: dir.to_path_buf(),
            manifest_path,
            manifest,
            scan_source,
            model,
        })
    }

    /// `path` relative to the session folder (absolute paths as given).
    pub fn path(&self, path: &Path) -> PathBuf {
        self.dir.join(path)
    }

    /// The board, or an error saying how to give it.
    pub fn board(&self) -> Result<BoardSpec, Error> {
        self.manifest.board.ok_or(Error::MissingSetting {
            what: "the calibration board",
            hint: "give --board CxR --square MM (inner corners, square size) or a board block in session.json",
        })
    }

    /// The stripe extraction settings.
    pub fn extraction(&self) -> Result<ProfileParams, Error> {
        self.manifest.extraction.params()
    }

    /// The calibration views, paired by number: image ↔ robot row ↔ stripe
    /// file. A missing partner is an error naming the file.
    pub fn calibration_views(&self, plausibility: &PlausibilityParams) -> Result<Vec<ViewFiles>, Error> {
        let c = &self.manifest.calibration;
        let images_dir = self.path(&c.images);
        let images = numbered_files(&images_dir, &IMAGE_EXTENSIONS)?;
        let robot_file = self.path(&c.robot.file);
        let robot = self.poses(&c.robot, plausibility)?;
        let rows = by_id(&robot, &robot_file)?;
        if rows.len() != images.len() {
            let unpaired = images
                .keys()
                .filter(|k| !rows.contains_key(k))
                .chain(rows.keys().filter(|k| !images.contains_key(k)))
                .copied()
                .collect();
            return Err(Error::RowCountMismatch {
                file: robot_file,
                rows: rows.len(),
                images_dir,
                images: images.len(),
                unpaired,
            });
        }
        let stripes = match &c.stripes {
            Some(s) => Some(numbered_files(&self.path(&s.folder), &["csv"])?),
            None => None,
        };
        if let Some(stripes) = &stripes
            && let Some((n, file)) = stripes.iter().find(|(n, _)| !images.contains_key(n))
        {
            return Err(Error::MissingPartner {
                file: file.clone(),
                what: "stripe file",
                number: *n,
                partner: format!("image in {}", images_dir.display()),
            });
        }
        let mut out = Vec::with_capacity(images.len());
        for (&id, image) in &images {
            let pose = rows.get(&id).ok_or_else(|| Error::MissingPartner {
                file: image.clone(),
                what: "image",
                number: id,
                partner: format!("row in {}", robot_file.display()),
            })?;
            let stripe = match &stripes {
                Some(s) => Some(
                    s.get(&id)
                        .ok_or_else(|| Error::MissingPartner {
                            file: image.clone(),
                            what: "image",
                            number: id,
                            partner: format!(
                                "stripe file in {}",
                                self.path(&c.stripes.as_ref().map_or(PathBuf::new(), |s| s.folder.clone()))
                                    .display()
                            ),
                        })?
                        .clone(),
                ),
                None => None,
            };
            out.push(ViewFiles {
                id,
                image: image.clone(),
                stripe,
                base_from_flange: *pose,
            });
        }
        Ok(out)
    }

    /// The stripe rows' origin of the calibration stripe files.
    pub fn calibration_row_origin(&self) -> f64 {
        self.manifest.calibration.stripes.as_ref().map_or(0.0, |s| s.row_origin)
    }

    /// The scan's snaps, paired by number: profile file ↔ robot row.
    pub fn scan_snaps(&self, plausibility: &PlausibilityParams) -> Result<Vec<SnapFiles>, Error> {
        let s = &self.manifest.scan;
        let (folder, ext): (PathBuf, &[&str]) = match self.scan_source {
            ScanSource::Images => (self.path(&s.images), &IMAGE_EXTENSIONS),
            ScanSource::Stripes => (self.path(&s.stripes.folder), &["csv"]),
            ScanSource::Points => (self.path(&s.points.folder), &["csv"]),
        };
        let files = numbered_files(&folder, ext)?;
        let robot_file = self.path(&s.robot.file);
        let robot = self.poses(&s.robot, plausibility)?;
        let rows = by_id(&robot, &robot_file)?;
        if let Some((n, _)) = rows.iter().find(|(n, _)| !files.contains_key(n)) {
            return Err(Error::MissingPartner {
                file: robot_file,
                what: "robot row",
                number: *n,
                partner: format!("profile file in {}", folder.display()),
            });
        }
        files
            .into_iter()
            .map(|(id, file)| {
                let pose = rows.get(&id).ok_or_else(|| Error::MissingPartner {
                    file: file.clone(),
                    what: "profile file",
                    number: id,
                    partner: format!("row in {}", robot_file.display()),
                })?;
                Ok(SnapFiles {
                    id,
                    file,
                    base_from_flange: *pose,
                })
            })
            .collect()
    }

    /// The camera that made the scan points (source `points`).
    pub fn points_camera(&self) -> Result<Camera, Error> {
        let c = &self.manifest.scan.points.camera;
        let file = self.path(&c.file);
        if !file.is_file() {
            return Err(Error::MissingSetting {
                what: "the camera model that made the scan points",
                hint: "give --profiles-camera FILE (a camera file, bundle or MATLAB calibration) or scan.points.camera in session.json",
            });
        }
        crate::calibration_file::load_camera(&file, c.pixel_origin)
    }

    /// The scan's stripe pixels, one profile per snap, from the session's
    /// source. `camera` is the calibrated camera (its image size must match
    /// the scan images').
    pub fn scan_profiles(
        &self,
        snaps: &[SnapFiles],
        camera: &Camera,
        camera_file: &Path,
    ) -> Result<Vec<Vec<Point2<f64>>>, Error> {
        match self.scan_source {
            ScanSource::Images => {
                let mut extractor = ProfileExtractor::new(self.extraction()?)?;
                snaps
                    .iter()
                    .map(|s| {
                        let (data, w, h) = load_gray(&s.file)?;
                        if (w, h) != camera.image_size {
                            return Err(Error::ImageSizeMismatch {
                                file: camera_file.to_path_buf(),
                                camera: camera.image_size,
                                image_file: s.file.clone(),
                                image: (w, h),
                            });
                        }
                        extract_stripe(&data, w, h, &mut extractor)
                    })
                    .collect()
            }
            ScanSource::Stripes => {
                let origin = self.manifest.scan.stripes.row_origin;
                snaps
                    .iter()
                    .map(|s| read_stripe_csv_with_origin(&s.file, origin))
                    .collect()
            }
            ScanSource::Points => {
                let made_by = self.points_camera()?;
                if made_by.image_size != camera.image_size {
                    return Err(Error::PointsCameraMismatch {
                        points_camera: self.path(&self.manifest.scan.points.camera.file),
                        size: made_by.image_size,
                        calibration: camera_file.to_path_buf(),
                        calibrated: camera.image_size,
                    });
                }
                snaps.iter().map(|s| read_profile_pixels(&s.file, &made_by)).collect()
            }
        }
    }

    /// The reference block: the manifest's `expected` values, else the
    /// `groove` block of the session's `ground_truth.json`, else none.
    pub fn reference(&self) -> Result<Option<Reference>, Error> {
        if let Some(e) = &self.manifest.expected {
            return Ok(Some(Reference {
                source: format!(
                    "expected values of {}",
                    self.manifest_path
                        .as_deref()
                        .unwrap_or(Path::new(MANIFEST_NAME))
                        .display()
                ),
                values: e.clone(),
            }));
        }
        let truth = self.dir.join("ground_truth.json");
        if !truth.is_file() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&truth).map_err(|source| Error::Io {
            path: truth.clone(),
            source,
        })?;
        let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| Error::Parse {
            path: truth.clone(),
            line: e.line(),
            message: e.to_string(),
        })?;
        let Some(groove) = v.get("groove").and_then(|g| g.as_object()) else {
            return Ok(None);
        };
        let mut values: BTreeMap<String, f64> = groove
            .iter()
            .filter_map(|(k, v)| v.as_f64().map(|x| (k.clone(), x)))
            .collect();
        if let (Some(l), Some(r)) = (values.get("left_bevel_deg"), values.get("right_bevel_deg")) {
            let included = l + r;
            values.entry("included_angle_deg".into()).or_insert(included);
        }
        Ok(Some(Reference {
            source: format!("simulator ground truth ({})", truth.display()),
            values,
        }))
    }

    fn poses(&self, spec: &PoseFileSpec, plausibility: &PlausibilityParams) -> Result<Vec<RobotPoseRecord>, Error> {
        let file = self.path(&spec.file);
        let poses = read_pose_file(&file, spec.units, spec.layout)?;
        plausibility.check(&file, spec.units, &poses)?;
        Ok(poses)
    }
}

fn has_files(dir: &Path, ext: &[&str]) -> bool {
    numbered_files(dir, ext).is_ok()
}

fn by_id(poses: &[RobotPoseRecord], file: &Path) -> Result<BTreeMap<usize, Isometry3<f64>>, Error> {
    let mut out = BTreeMap::new();
    for (line, r) in poses.iter().enumerate() {
        if out.insert(r.id, r.base_from_flange).is_some() {
            return Err(Error::Parse {
                path: file.to_path_buf(),
                line: line + 2,
                message: format!("identifier {} appears twice", r.id),
            });
        }
    }
    Ok(out)
}

/// Decodes an image to 8-bit grey: `(pixels, width, height)`.
pub fn load_gray(path: &Path) -> Result<(Vec<u8>, usize, usize), Error> {
    let img = image::open(path)
        .map_err(|e| Error::Image {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?
        .into_luma8();
    let (w, h) = (img.width() as usize, img.height() as usize);
    Ok((img.into_raw(), w, h))
}

/// The stripe pixels `(u, row)` of an 8-bit image, valid columns only.
pub fn extract_stripe(
    data: &[u8],
    width: usize,
    height: usize,
    extractor: &mut ProfileExtractor,
) -> Result<Vec<Point2<f64>>, Error> {
    let view = ImageView::new(data, width, height, width)?;
    let mut out = vec![ColumnResult::default(); width];
    extractor.extract(&view, &mut out)?;
    Ok(weldscan_profile::stripe_pixels(&out))
}
