//! The error type of this crate.

/// Everything that can go wrong in `weldscan-kinematics`.
///
/// Every variant carries the offending values so that a caller can report
/// the problem without re-deriving it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// An input contained NaN or an infinite value.
    #[error("{what} is not finite")]
    NonFinite {
        /// Which input was not finite.
        what: &'static str,
    },
    /// A 3 × 3 matrix is not a rotation: `‖RᵀR − I‖_max` or `|det R − 1|`
    /// exceeds the tolerance.
    #[error(
        "matrix is not a rotation: max |RᵀR − I| = {orthogonality_error:.3e}, det = {determinant:.6} (tolerance {tolerance:.1e})"
    )]
    NotARotation {
        /// Largest element of `|RᵀR − I|`.
        orthogonality_error: f64,
        /// Determinant of the matrix.
        determinant: f64,
        /// Tolerance that was applied.
        tolerance: f64,
    },
    /// The bottom row of a homogeneous matrix is not `[0, 0, 0, 1]`.
    #[error("bottom row of a homogeneous transform must be [0, 0, 0, 1], got {row:?}")]
    NotHomogeneous {
        /// The bottom row that was found.
        row: [f64; 4],
    },
    /// A quaternion with (near) zero norm cannot be normalised.
    #[error("quaternion norm {norm:.3e} is too small to normalise")]
    ZeroQuaternion {
        /// Norm of the quaternion.
        norm: f64,
    },
    /// The number of joint values does not match the chain.
    #[error("chain has {expected} joints but {got} joint values were given")]
    JointCount {
        /// Joints in the chain.
        expected: usize,
        /// Joint values given.
        got: usize,
    },
    /// A joint value is outside the joint's limits.
    #[error("joint {joint} value {value} is outside its limits [{min}, {max}]")]
    JointLimit {
        /// 0-based joint index.
        joint: usize,
        /// The joint value (rad for revolute, mm for prismatic joints).
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// Joint limits with `min > max` or non-finite bounds.
    #[error("joint {joint} has invalid limits [{min}, {max}]")]
    InvalidLimits {
        /// 0-based joint index.
        joint: usize,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// Inverse kinematics did not reach the target.
    #[error("inverse kinematics did not converge: {position_error:.3e} mm, {rotation_error:.3e} rad left")]
    IkNoConvergence {
        /// Remaining position error (mm).
        position_error: f64,
        /// Remaining rotation error (rad).
        rotation_error: f64,
    },
    /// A kinematic chain needs at least one joint.
    #[error("a kinematic chain needs at least one joint")]
    EmptyChain,
}
