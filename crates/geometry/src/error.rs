//! The error type of this crate.

/// Everything that can go wrong in `weldscan-geometry`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// An input contained NaN or an infinite value.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// Not enough points (or other data) for the operation.
    #[error("{what} needs at least {need} points, got {got}")]
    TooFewPoints {
        /// The operation.
        what: &'static str,
        /// Points given.
        got: usize,
        /// Points needed.
        need: usize,
    },
    /// A direction or normal of (near) zero length.
    #[error("{what} has length {length:.3e}, too small to normalise")]
    ZeroLength {
        /// Which vector.
        what: &'static str,
        /// Its length.
        length: f64,
    },
    /// The points do not determine the model (collinear points for a plane,
    /// coincident points for a line, all points on a vertical plane for a
    /// `z = ax + by + d` fit, …).
    #[error("degenerate geometry: {what} (condition measure {measure:.3e})")]
    Degenerate {
        /// What is degenerate.
        what: &'static str,
        /// The measure that fell below its tolerance (e.g. a singular value ratio).
        measure: f64,
    },
    /// A parameter outside its valid range.
    #[error("parameter {name} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Parameter name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The valid range.
        reason: &'static str,
    },
    /// A robust estimator found no model with enough inliers.
    #[error("no model found: best hypothesis had {best_inliers} inliers, {need} needed")]
    NoConsensus {
        /// Inliers of the best hypothesis.
        best_inliers: usize,
        /// Inliers required.
        need: usize,
    },
    /// A linear-algebra routine did not converge.
    #[error("{what} did not converge")]
    NoConvergence {
        /// The routine.
        what: &'static str,
    },
}

/// Checks that every coordinate of every point is finite.
pub(crate) fn check_finite<const D: usize>(
    points: &[nalgebra::Point<f64, D>],
    what: &'static str,
) -> Result<(), GeometryError> {
    if points.iter().all(|p| p.coords.iter().all(|v| v.is_finite())) {
        Ok(())
    } else {
        Err(GeometryError::NonFinite { what })
    }
}

/// Checks that there are at least `need` points.
pub(crate) fn check_count(got: usize, need: usize, what: &'static str) -> Result<(), GeometryError> {
    if got < need {
        Err(GeometryError::TooFewPoints { what, got, need })
    } else {
        Ok(())
    }
}
