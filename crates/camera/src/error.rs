//! The error type of this crate.

/// Everything that can go wrong in `weldscan-camera`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CameraError {
    /// An input contained NaN or an infinite value.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// A point is at or behind the camera (`Z ≤ 0`) and cannot be projected.
    #[error("point has depth Z = {z} mm: it must be in front of the camera")]
    BehindCamera {
        /// Its depth.
        z: f64,
    },
    /// Iterative undistortion did not reach the tolerance.
    #[error("undistortion of pixel ({u:.3}, {v:.3}) did not converge (residual {residual_px:.3e} px)")]
    UndistortNoConvergence {
        /// Pixel column.
        u: f64,
        /// Pixel row.
        v: f64,
        /// Remaining reprojection residual (px).
        residual_px: f64,
    },
    /// The pixel lies where the distortion model folds back (beyond its
    /// invertible region): it has no ray.
    #[error("pixel ({u:.3}, {v:.3}) is outside the region where the distortion model is invertible")]
    UndistortOutsideModel {
        /// Pixel column.
        u: f64,
        /// Pixel row.
        v: f64,
    },
    /// Invalid intrinsics (non-positive focal length, …).
    #[error("invalid intrinsics: {reason}")]
    InvalidIntrinsics {
        /// What is wrong.
        reason: &'static str,
    },
    /// Too few point correspondences.
    #[error("{what} needs at least {need} points, got {got}")]
    TooFewPoints {
        /// The operation.
        what: &'static str,
        /// Points given.
        got: usize,
        /// Points needed.
        need: usize,
    },
    /// Too few usable views for calibration.
    #[error("calibration needs at least {need} views with a detected board, got {got}")]
    TooFewViews {
        /// Views given.
        got: usize,
        /// Views needed.
        need: usize,
    },
    /// [`crate::detect_checkerboards`]: the exclusions are neither empty
    /// nor one per image.
    #[error("{exclusions} exclusions for {images} images (give none or one per image)")]
    ExclusionCount {
        /// Images.
        images: usize,
        /// Exclusions.
        exclusions: usize,
    },
    /// Object and image point lists differ in length.
    #[error("view {}: {object} object points but {image} image points", .view + 1)]
    CountMismatch {
        /// 0-based view index (shown 1-based).
        view: usize,
        /// Object points.
        object: usize,
        /// Image points.
        image: usize,
    },
    /// The geometry does not determine the quantity (collinear points, all
    /// boards parallel, …).
    #[error("degenerate geometry: {what} (measure {measure:.3e})")]
    Degenerate {
        /// What is degenerate.
        what: &'static str,
        /// The measure that fell below its tolerance.
        measure: f64,
    },
    /// The Levenberg-Marquardt refinement failed.
    #[error("refinement failed: {reason}")]
    RefinementFailed {
        /// Why.
        reason: &'static str,
    },
    /// An image buffer does not match its stated size.
    #[error("image buffer has {got} bytes, {width} × {height} needs {need}")]
    BadImage {
        /// Bytes given.
        got: usize,
        /// Bytes needed.
        need: usize,
        /// Width.
        width: usize,
        /// Height.
        height: usize,
    },
    /// An image size beyond what the library handles (per-pixel tables of
    /// it would not fit in memory).
    #[error("image size {width} × {height} is too large (at most {max} px per side)")]
    ImageTooLarge {
        /// Width.
        width: usize,
        /// Height.
        height: usize,
        /// Largest side accepted.
        max: usize,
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
    /// A lens model name that is not one of `none`, `k1k2`, `k1k2k3`,
    /// `k1k2p1p2`, `full`, `auto`.
    #[error("unknown lens model {name:?}: none, k1k2, k1k2k3, k1k2p1p2, full or auto")]
    UnknownModel {
        /// The name given.
        name: String,
    },
}
