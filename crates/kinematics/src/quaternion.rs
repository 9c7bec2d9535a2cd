//! Unit quaternions to and from rotation matrices.
//!
//! Quaternions are `nalgebra::UnitQuaternion<f64>` with components
//! `(w, x, y, z)`, `w` the scalar part. `q` and `−q` are the same rotation;
//! functions here return the representative with `w ≥ 0`.

use nalgebra::{Quaternion, Rotation3, UnitQuaternion};

use crate::KinematicsError;

/// Quaternion of a rotation by Shepperd's method (pivoting on the largest
/// of `tr R, R₀₀, R₁₁, R₂₂`), accurate for every rotation; `w ≥ 0`.
///
/// Shepperd, S. W. (1978). Quaternion from rotation matrix. *Journal of
/// Guidance and Control*, 1(3), 223–224.
///
/// ```
/// use weldscan_kinematics::{quaternion_from_rotation, rot_x};
/// let q = quaternion_from_rotation(&rot_x(std::f64::consts::PI));
/// assert!((q.i - 1.0).abs() < 1e-15 && q.w.abs() < 1e-15);
/// ```
pub fn quaternion_from_rotation(r: &Rotation3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(shepperd(r.matrix()))
}

/// Shepperd's method without the final normalisation (the caller knows `m`
/// is orthonormal to rounding, or normalises): `w ≥ 0`.
pub(crate) fn shepperd(m: &nalgebra::Matrix3<f64>) -> Quaternion<f64> {
    let (m00, m11, m22) = (m[(0, 0)], m[(1, 1)], m[(2, 2)]);
    let tr = m00 + m11 + m22;
    let (w, x, y, z) = if tr >= m00 && tr >= m11 && tr >= m22 {
        let s = 2.0 * (1.0 + tr).sqrt();
        let k = 1.0 / s;
        (
            0.25 * s,
            (m[(2, 1)] - m[(1, 2)]) * k,
            (m[(0, 2)] - m[(2, 0)]) * k,
            (m[(1, 0)] - m[(0, 1)]) * k,
        )
    } else if m00 >= m11 && m00 >= m22 {
        let s = 2.0 * (1.0 + m00 - m11 - m22).sqrt();
        let k = 1.0 / s;
        (
            (m[(2, 1)] - m[(1, 2)]) * k,
            0.25 * s,
            (m[(0, 1)] + m[(1, 0)]) * k,
            (m[(0, 2)] + m[(2, 0)]) * k,
        )
    } else if m11 >= m22 {
        let s = 2.0 * (1.0 + m11 - m00 - m22).sqrt();
        let k = 1.0 / s;
        (
            (m[(0, 2)] - m[(2, 0)]) * k,
            (m[(0, 1)] + m[(1, 0)]) * k,
            0.25 * s,
            (m[(1, 2)] + m[(2, 1)]) * k,
        )
    } else {
        let s = 2.0 * (1.0 + m22 - m00 - m11).sqrt();
        let k = 1.0 / s;
        (
            (m[(1, 0)] - m[(0, 1)]) * k,
            (m[(0, 2)] + m[(2, 0)]) * k,
            (m[(1, 2)] + m[(2, 1)]) * k,
            0.25 * s,
        )
    };
    let q = Quaternion::new(w, x, y, z);
    if w < 0.0 { -q } else { q }
}

/// The rotation matrix of a unit quaternion.
///
/// ```
/// use weldscan_kinematics::{quaternion_from_rotation, rotation_from_quaternion, rot_y};
/// let r = rot_y(0.4);
/// let back = rotation_from_quaternion(&quaternion_from_rotation(&r));
/// assert!((back.matrix() - r.matrix()).norm() < 1e-15);
/// ```
pub fn rotation_from_quaternion(q: &UnitQuaternion<f64>) -> Rotation3<f64> {
    q.to_rotation_matrix()
}

/// A unit quaternion from raw components `(w, x, y, z)`, normalised; errors
/// on non-finite components or a norm below `1e-12`. Returns `w ≥ 0`.
///
/// ```
/// let q = weldscan_kinematics::unit_quaternion(2.0, 0.0, 0.0, 0.0)?;
/// assert_eq!(q.w, 1.0);
/// assert!(weldscan_kinematics::unit_quaternion(0.0, 0.0, 0.0, 0.0).is_err());
/// # Ok::<(), weldscan_kinematics::KinematicsError>(())
/// ```
pub fn unit_quaternion(w: f64, x: f64, y: f64, z: f64) -> Result<UnitQuaternion<f64>, KinematicsError> {
    if ![w, x, y, z].iter().all(|v| v.is_finite()) {
        return Err(KinematicsError::NonFinite { what: "quaternion" });
    }
    let q = Quaternion::new(w, x, y, z);
    let norm = q.norm();
    if norm < 1e-12 {
        return Err(KinematicsError::ZeroQuaternion { norm });
    }
    let q = if w < 0.0 { -q } else { q };
    Ok(UnitQuaternion::new_normalize(q))
}
