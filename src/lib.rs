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

pub mod calibration_file;
pub mod pipeline;
pub mod recording;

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
pub use weldscan_profile as profile;
#[cfg(feature = "sim")]
pub use weldscan_sim as sim;

/// Errors of the facade: file access and parsing, and those of the crates.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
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
    /// From `weldscan-geometry`.
    #[error(transparent)]
    Geometry(#[from] weldscan_geometry::GeometryError),
}
