//! The error type of this crate.

use weldscan_camera::CameraError;
use weldscan_geometry::GeometryError;
use weldscan_numeric::NumericError;

/// Everything that can go wrong in `weldscan-laser`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LaserError {
    /// Fewer usable views than needed.
    #[error("laser-plane calibration needs at least {need} views with stripe points on the board, got {got}")]
    TooFewViews {
        /// Usable views.
        got: usize,
        /// Needed.
        need: usize,
    },
    /// A stripe pixel outside the image.
    #[error("view {}: stripe pixel ({u}, {v}) is outside the {width} × {height} image", .view + 1)]
    PixelOutsideImage {
        /// 0-based view index (shown 1-based).
        view: usize,
        /// Column.
        u: f64,
        /// Row.
        v: f64,
        /// Image width.
        width: usize,
        /// Image height.
        height: usize,
    },
    /// A pixel to triangulate lies outside the image.
    #[error("pixel ({u}, {v}) is outside the {width} × {height} image")]
    PixelOutside {
        /// Column.
        u: f64,
        /// Row.
        v: f64,
        /// Image width.
        width: usize,
        /// Image height.
        height: usize,
    },
    /// The stripes do not determine a plane (all collinear, one view).
    #[error("stripe points do not determine a plane: {reason}")]
    Degenerate {
        /// Why.
        reason: &'static str,
    },
    /// A parameter out of range.
    #[error("parameter {name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Name.
        name: &'static str,
        /// Value.
        value: f64,
        /// Valid range.
        reason: &'static str,
    },
    /// From the camera model.
    #[error(transparent)]
    Camera(#[from] CameraError),
    /// From the geometry crate.
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// From the shared numerics (a non-finite Jacobian of the refinement).
    #[error(transparent)]
    Numeric(#[from] NumericError),
}
