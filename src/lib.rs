//! # weldscan
//!
//! Turns a line-laser triangulation sensor on an industrial robot into a
//! calibrated 3-D instrument for robotic multi-pass welding. This facade
//! re-exports the workspace crates and holds what joins them: readers of
//! recorded robot data, and (as the chain grows) calibration files and the
//! end-to-end pipeline.
//!
//! | crate | re-exported as | owns |
//! | --- | --- | --- |
//! | `weldscan-numeric` | [`numeric`] | LM damping and step, finite-difference Jacobian, median |
//! | `weldscan-kinematics` | [`kinematics`] | rotations, Euler / KUKA A-B-C, quaternions, poses, DH chains, KR16-2 |
//! | `weldscan-geometry` | [`geometry`] | lines, planes, fits, RANSAC, plane segmentation |
//! | `weldscan-profile` | [`profile`] | laser-stripe centre per image column |
//! | `weldscan-camera` | [`camera`] | lens model, Zhang calibration, checkerboard detection |
//! | `weldscan-laser` | [`laser`] | laser-plane calibration, `LaserSensor`, sensor design |
//! | `weldscan-handeye` | [`handeye`] | AX = XB solvers, robust view selection |
//! | `weldscan-groove` | [`groove`] | scan assembly, groove parameters |
//! | `weldscan-mesh` | `mesh` (feature `cad`) | STL loading, mesh validation and queries |
//! | `weldscan-sim` | `sim` (feature `sim`) | virtual rig with exact ground truth |
//!
//! Cargo features (both off by default; the examples and tests turn them
//! on): `sim` re-exports the simulator, `cad` the CAD comparison
//! (`groove::compare_with_mesh`) and `mesh`.
//!
//! Conventions (all crates): `f64`, millimetres, radians; transforms are
//! `nalgebra::Isometry3<f64>` named `a_from_b`; pixels have (0, 0) at the
//! centre of the top-left pixel.
//!
//! ```
//! use weldscan::kinematics::KukaKr16_2;
//! let q = [1.056, -1.221, 1.737, 0.146, -0.400, -0.193];
//! let base_from_flange = KukaKr16_2::nominal().base_from_flange(&q)?;
//! assert!(base_from_flange.translation.vector.norm() > 1000.0); // mm
//! # Ok::<(), weldscan::kinematics::KinematicsError>(())
//! ```

pub mod board_stripe;
pub mod calibration_file;
pub mod formats;
pub mod pipeline;
pub mod recording;
pub mod session;

use std::path::PathBuf;

pub use weldscan_camera as camera;
pub use weldscan_geometry as geometry;
pub use weldscan_groove as groove;
pub use weldscan_handeye as handeye;
pub use weldscan_kinematics as kinematics;
pub use weldscan_laser as laser;
#[cfg(feature = "cad")]
pub use weldscan_mesh as mesh;
pub use weldscan_numeric as numeric;
pub use weldscan_passes as passes;
pub use weldscan_profile as profile;
#[cfg(feature = "sim")]
pub use weldscan_sim as sim;

/// Errors of the facade: file access and parsing, and those of the crates.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file or folder could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A file could not be written, or its folder not created.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file or folder.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A folder that should hold images holds no PNG or JPEG file.
    #[error("no PNG or JPEG images in {dir}")]
    NoImages {
        /// The folder.
        dir: PathBuf,
    },
    /// A pose's `quaternion_xyzw` (calibration files) disagrees with its
    /// rotation matrix.
    #[error("pose quaternion_xyzw disagrees with its rotation matrix by {off:.3e} (unit-norm error + angle, rad)")]
    PoseQuaternionMismatch {
        /// `| |q| − 1 |` plus the angle between the two rotations (rad).
        off: f64,
    },
    /// A file's content is malformed.
    #[error("{path}:{line}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A folder holds no file of the expected kind.
    #[error("no {extensions} files in {dir}")]
    NoFiles {
        /// The folder.
        dir: PathBuf,
        /// The extensions looked for.
        extensions: String,
    },
    /// A file to be paired by the number in its stem has none.
    #[error(
        "{file}: no number in the file name (files are paired by the number in their name: 01.png, view 1, 01.csv)"
    )]
    Unnumbered {
        /// The file.
        file: PathBuf,
    },
    /// Two files of one folder carry the same number.
    #[error("{first} and {second} both carry number {number}")]
    DuplicateNumber {
        /// The number.
        number: usize,
        /// One file.
        first: PathBuf,
        /// The other.
        second: PathBuf,
    },
    /// A file has no partner with its number (image ↔ robot row ↔ stripe file).
    #[error("{file}: {what} {number} has no {partner}")]
    MissingPartner {
        /// The file whose entry lacks a partner.
        file: PathBuf,
        /// What the entry is ("image", "robot row", "stripe file", …).
        what: &'static str,
        /// Its number.
        number: usize,
        /// What is missing.
        partner: String,
    },
    /// A robot pose file has another number of rows than there are images.
    #[error(
        "{file}: {rows} robot rows for {images} images in {images_dir} (one row per image, paired by number; numbers without a partner: {unpaired:?})"
    )]
    RowCountMismatch {
        /// The robot pose file.
        file: PathBuf,
        /// Its rows.
        rows: usize,
        /// The image folder.
        images_dir: PathBuf,
        /// Its images.
        images: usize,
        /// Numbers present on one side only.
        unpaired: Vec<usize>,
    },
    /// Flange translations implausible for the declared unit.
    #[error(
        "{file}: flange translations are {median_mm:.3} mm from the base (median) read as {declared}; expected {min_mm}..{max_mm} mm: the file is probably in {likely} (use {flag} {likely}, or units in session.json)"
    )]
    ImplausibleUnits {
        /// The pose file.
        file: PathBuf,
        /// The declared unit (`m`, `mm`).
        declared: &'static str,
        /// The unit the values suggest.
        likely: &'static str,
        /// The flag that sets the unit.
        flag: &'static str,
        /// Median distance of the flange from the base origin as read (mm).
        median_mm: f64,
        /// Plausible range (mm).
        min_mm: f64,
        /// Plausible range (mm).
        max_mm: f64,
    },
    /// A camera model's image size differs from the images'.
    #[error(
        "{file}: camera image size {} × {} but the images are {} × {} ({image_file}); use the calibration of this camera", camera.0, camera.1, image.0, image.1
    )]
    ImageSizeMismatch {
        /// The camera or calibration file.
        file: PathBuf,
        /// Its image size.
        camera: (usize, usize),
        /// An image of the session.
        image_file: PathBuf,
        /// That image's size.
        image: (usize, usize),
    },
    /// The camera that made a scan's camera-frame points has another image
    /// size than the calibrated camera.
    #[error(
        "{points_camera}: the camera that made the scan points has image size {size:?} but the calibration ({calibration}) is for {calibrated:?}; give --profiles-camera the camera file of the sensor that made the points"
    )]
    PointsCameraMismatch {
        /// The points' camera file.
        points_camera: PathBuf,
        /// Its image size.
        size: (usize, usize),
        /// The calibration (file or folder).
        calibration: PathBuf,
        /// The calibrated camera's image size.
        calibrated: (usize, usize),
    },
    /// No profile of a scan gave a groove.
    #[error(
        "no profile measured: {snaps} snaps, none gave a groove (first error: {first_error}); check the scan source, the calibration and the extraction settings"
    )]
    NoProfileMeasured {
        /// Snaps in the scan.
        snaps: usize,
        /// The first snap's error.
        first_error: String,
    },
    /// A setting the run needs is neither in the manifest nor given by a flag.
    #[error("{what} is not known: {hint}")]
    MissingSetting {
        /// What is missing.
        what: &'static str,
        /// What to do.
        hint: &'static str,
    },
    /// A setting has a value outside its range.
    #[error("{name} = {value}: {reason}")]
    InvalidSetting {
        /// The setting.
        name: &'static str,
        /// The value given.
        value: String,
        /// The valid range.
        reason: &'static str,
    },
    /// An image could not be decoded.
    #[error("cannot decode image {path}: {message}")]
    Image {
        /// The file.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// From `weldscan-kinematics`.
    #[error(transparent)]
    Kinematics(#[from] weldscan_kinematics::KinematicsError),
    /// From `weldscan-camera`.
    #[error(transparent)]
    Camera(#[from] weldscan_camera::CameraError),
    /// From `weldscan-laser`.
    #[error(transparent)]
    Laser(#[from] weldscan_laser::LaserError),
    /// From `weldscan-groove`.
    #[error(transparent)]
    Groove(#[from] weldscan_groove::GrooveError),
    /// From `weldscan-handeye`.
    #[error(transparent)]
    HandEye(#[from] weldscan_handeye::HandEyeError),
    /// From `weldscan-profile`.
    #[error(transparent)]
    Profile(#[from] weldscan_profile::ProfileError),
    /// From `weldscan-sim`.
    #[cfg(feature = "sim")]
    #[error(transparent)]
    Sim(#[from] weldscan_sim::SimError),
    /// From `weldscan-geometry`.
    #[error(transparent)]
    Geometry(#[from] weldscan_geometry::GeometryError),
    /// From `weldscan-numeric`.
    #[error(transparent)]
    Numeric(#[from] weldscan_numeric::NumericError),
    /// From `weldscan-report` (feature `report`).
    #[cfg(feature = "report")]
    #[error(transparent)]
    Report(#[from] weldscan_report::ReportError),
}
