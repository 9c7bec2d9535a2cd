//! The error type of this crate.

/// Everything that can go wrong in `weldscan-handeye`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HandEyeError {
    /// Fewer views than needed.
    #[error("hand-eye calibration needs at least {need} views, got {got}")]
    TooFewViews {
        /// Views given.
        got: usize,
        /// Views needed.
        need: usize,
    },
    /// Robot and camera pose lists differ in length.
    #[error("{robot} robot poses but {camera} camera poses")]
    CountMismatch {
        /// Robot poses.
        robot: usize,
        /// Camera poses.
        camera: usize,
    },
    /// The corner views for the reprojection refinement are not one per pose.
    #[error("{poses} poses but {views} corner views: the reprojection refinement needs one corner view per pose")]
    CornerViewCount {
        /// Poses given.
        poses: usize,
        /// Corner views given.
        views: usize,
    },
    /// A pose contains NaN or infinite values.
    #[error("pose of view {} is not finite", .view + 1)]
    NonFinite {
        /// 0-based view index (shown 1-based).
        view: usize,
    },
    /// The motions do not determine X (too few usable pairs, or all
    /// rotation axes parallel).
    #[error("degenerate motions: {reason} (condition {condition:.3e})")]
    DegenerateMotion {
        /// Why.
        reason: &'static str,
        /// The conditioning figure (smallest / largest singular value of the
        /// rotation-axis scatter).
        condition: f64,
    },
    /// No consistent set of views was found.
    #[error("no consensus: the best hypothesis agrees with {best} views, {need} needed")]
    NoConsensus {
        /// Views that agreed.
        best: usize,
        /// Views needed.
        need: usize,
    },
    /// A setting out of range.
    #[error("parameter {name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// The setting.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
    /// A numerical routine failed.
    #[error("numerical failure: {what}")]
    Numerical {
        /// What failed.
        what: &'static str,
    },
}
