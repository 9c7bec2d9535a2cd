//! The error type of this crate.

/// Everything that can go wrong in `weldscan-passes`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PassError {
    /// A parameter is out of its documented range.
    #[error("parameter {name} = {value} is out of range ({range})")]
    BadParameter {
        /// Which parameter.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// A point or value is NaN or infinite.
    #[error("{what} is not finite")]
    NonFinite {
        /// What.
        what: &'static str,
    },
    /// Too few points to describe a cross-section.
    #[error("{what}: {got} points, need at least {need}")]
    TooFewPoints {
        /// What.
        what: &'static str,
        /// Points given.
        got: usize,
        /// Points needed.
        need: usize,
    },
    /// The region to fill has no area (already filled, or a degenerate section).
    #[error("nothing to fill: the region has an area of {area_mm2} mm²")]
    NothingToFill {
        /// Its area (mm²).
        area_mm2: f64,
    },
    /// The cross-section's shape cannot be planned.
    #[error("degenerate cross-section: {reason}")]
    Degenerate {
        /// Why.
        reason: &'static str,
    },
    /// Inputs that must pair up do not.
    #[error("{what}: {got} given, {expected} expected")]
    CountMismatch {
        /// What.
        what: &'static str,
        /// Count given.
        got: usize,
        /// Count expected.
        expected: usize,
    },
    /// From the groove crate.
    #[error(transparent)]
    Groove(#[from] weldscan_groove::GrooveError),
}
