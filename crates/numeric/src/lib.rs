//! # weldscan-numeric
//!
//! The numerical mechanisms the weldscan solvers share, written once:
//!
//! * [`Damping`], [`Trial`] and [`marquardt_step`]: the damping schedule and
//!   the dense damped step of a Levenberg-Marquardt minimiser (Marquardt
//!   1963; Nielsen's gentle decrease), used by inverse kinematics, camera
//!   calibration, hand-eye refinement and the laser-plane refinement;
//! * [`central_difference_jacobian`] (and [`jacobian_of`] for plain
//!   parameter vectors): the one finite-difference Jacobian, with the
//!   parameter perturbation left to the caller so that poses can be moved on
//!   their manifold;
//! * [`median`] (averaging the two middle values for an even count) and
//!   [`robust_sigma`] (1.4826 × the median absolute deviation);
//! * [`par`]: per-item work (views, frames, snaps) on all cores with the
//!   `parallel` feature, in input order, the same bits as the serial loop.
//!
//! ## Conventions
//!
//! * Scalars are `f64`; a residual vector `r(p)` has `m` entries, the
//!   Jacobian is `m × n` with `J[(i, k)] = ∂rᵢ/∂pₖ`.
//! * Statistics take `&mut [f64]` and reorder it (no allocation); they
//!   return `None` on an empty slice and order NaN with [`f64::total_cmp`]
//!   (a positive NaN sorts above +∞, a negative one below −∞), so filter
//!   NaN first when it may occur.
//!
//! ## Example
//!
//! ```
//! use weldscan_numeric::{jacobian_of, median, robust_sigma};
//! // r(p) = (p₀², p₀·p₁): J = [[2p₀, 0], [p₁, p₀]].
//! let j = jacobian_of(&[3.0, 2.0], 1e-6, |p| vec![p[0] * p[0], p[0] * p[1]])?;
//! assert!((j[(0, 0)] - 6.0).abs() < 1e-6 && (j[(1, 0)] - 2.0).abs() < 1e-6);
//! assert_eq!(median(&mut [4.0, 1.0, 3.0, 2.0]), Some(2.5));
//! assert_eq!(robust_sigma(&mut [1.0, 1.0, 1.0]), Some(0.0));
//! # Ok::<(), weldscan_numeric::NumericError>(())
//! ```

mod damping;
mod error;
mod jacobian;
pub mod par;
mod stats;

pub use damping::{Damping, Trial, marquardt_step};
pub use error::NumericError;
pub use jacobian::{central_difference_jacobian, jacobian_of};
pub use stats::{MAD_TO_SIGMA, median, robust_sigma};
