//! The error type of this crate.

/// Everything that can go wrong in `weldscan-numeric`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NumericError {
    /// The finite-difference step is not a positive finite number.
    #[error("finite-difference step must be positive and finite, got {step}")]
    BadStep {
        /// The step that was given.
        step: f64,
    },
    /// A Jacobian of a function of no parameters was asked for.
    #[error("a Jacobian needs at least one parameter")]
    NoParameters,
    /// The residual function returned vectors of different lengths for two
    /// perturbations.
    #[error("residual length changed from {expected} to {got} (parameter {parameter})")]
    ResidualLength {
        /// Length seen for the first perturbation.
        expected: usize,
        /// Length seen now.
        got: usize,
        /// Parameter whose perturbation gave it.
        parameter: usize,
    },
    /// A [`par::flat_map_with`](crate::par::flat_map_with) closure gave an
    /// item another number of outputs when it was called again (its
    /// outputs must depend on the item only).
    #[error("item {item} gave {counted} outputs, then {got} when called again")]
    ItemCountChanged {
        /// The item (its index).
        item: usize,
        /// Its outputs on the first call.
        counted: usize,
        /// Its outputs on a later call.
        got: usize,
    },
    /// The residual function returned NaN or an infinite value.
    #[error("residual {row} is not finite when parameter {parameter} is perturbed")]
    NonFinite {
        /// Parameter whose perturbation gave it.
        parameter: usize,
        /// Index of the offending residual.
        row: usize,
    },
}
