//! Distances between rotations.
//!
//! * [`geodesic_angle`]: the angle `θ ∈ [0, π]` of `R₁ᵀR₂`, the length of the
//!   shortest rotation from one to the other. A true metric on SO(3), invariant
//!   under left and right multiplication.
//! * [`quaternion_distance`]: `d = 1 − |q₁·q₂|`, in `[0, 1]`, cheap and sign
//!   independent (`q` and `−q` give the same value).
//!
//! Since `|q₁·q₂| = cos(θ/2)`, the two are related by
//! `d = 1 − cos(θ/2)` and `θ = 2 acos(1 − d)`: `d ≈ θ²/8` for small angles, and
//! `d = 1` exactly at `θ = π`. `d` is monotonic in `θ` (so it ranks rotations
//! the same way) but does not satisfy the triangle inequality; use the
//! geodesic angle where a metric is required.

use nalgebra::{Rotation3, UnitQuaternion};

use crate::rotation_angle;

/// Geodesic angle (rad) between two rotations, in `[0, π]`.
///
/// ```
/// use weldscan_kinematics::{geodesic_angle, rot_z};
/// assert!((geodesic_angle(&rot_z(0.1), &rot_z(-0.2)) - 0.3).abs() < 1e-15);
/// ```
pub fn geodesic_angle(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    rotation_angle(&(a.inverse() * b))
}

/// Quaternion distance `1 − |q₁·q₂|` in `[0, 1]` (see the module docs for its
/// relation to [`geodesic_angle`]).
///
/// ```
/// use weldscan_kinematics::{quaternion_distance, quaternion_from_rotation, rot_x};
/// let q1 = quaternion_from_rotation(&rot_x(0.0));
/// let q2 = quaternion_from_rotation(&rot_x(std::f64::consts::PI));
/// assert!((quaternion_distance(&q1, &q2) - 1.0).abs() < 1e-15);
/// ```
pub fn quaternion_distance(q1: &UnitQuaternion<f64>, q2: &UnitQuaternion<f64>) -> f64 {
    let dot = q1.coords.dot(&q2.coords).abs().min(1.0);
    1.0 - dot
}
