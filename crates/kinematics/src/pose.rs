//! Rigid transforms as `nalgebra::Isometry3<f64>`, named `a_from_b`.
//!
//! `a_from_b` maps a point expressed in frame `b` into frame `a`:
//! `p_a = a_from_b * p_b`. Composition reads right to left and the inner
//! frame names cancel, `base_from_board = base_from_flange * flange_from_camera
//! * camera_from_board`, and the inverse swaps the names,
//! `b_from_a = a_from_b.inverse()`. Translations are in millimetres.
//!
//! ```
//! use nalgebra::{Isometry3, Point3, Vector3};
//! let base_from_flange = Isometry3::new(Vector3::new(600.0, -1050.0, 930.0), Vector3::new(0.0, 3.0, 0.0));
//! let flange_from_camera = Isometry3::new(Vector3::new(63.5, 134.8, 107.1), Vector3::new(0.0, 1.57, 0.0));
//! let base_from_camera = base_from_flange * flange_from_camera;
//! let p_camera = Point3::new(0.0, 0.0, 500.0);
//! let p_base = base_from_camera * p_camera;
//! let camera_from_base = base_from_camera.inverse();
//! assert!((camera_from_base * p_base - p_camera).norm() < 1e-9);
//! ```

use nalgebra::{Isometry3, Matrix3, Matrix4, Translation3, Vector3};

use crate::{KinematicsError, exp_so3, log_so3, quaternion_from_rotation, rotation_from_matrix};

/// A pose from a 4 × 4 homogeneous matrix `[R t; 0 0 0 1]`, validating the
/// rotation block (see [`rotation_from_matrix`]) and the bottom row.
/// The translation keeps the matrix's unit; convert metres to millimetres
/// before calling, at the I/O boundary.
///
/// ```
/// use weldscan_kinematics::{pose_from_matrix, ROTATION_TOLERANCE};
/// let m = nalgebra::Matrix4::new(
///     1.0, 0.0, 0.0, 10.0,
///     0.0, 1.0, 0.0, 20.0,
///     0.0, 0.0, 1.0, 30.0,
///     0.0, 0.0, 0.0, 1.0);
/// let a_from_b = pose_from_matrix(&m, ROTATION_TOLERANCE)?;
/// assert_eq!(a_from_b.translation.vector.z, 30.0);
/// # Ok::<(), weldscan_kinematics::KinematicsError>(())
/// ```
pub fn pose_from_matrix(m: &Matrix4<f64>, tolerance: f64) -> Result<Isometry3<f64>, KinematicsError> {
    if m.iter().any(|v| !v.is_finite()) {
        return Err(KinematicsError::NonFinite {
            what: "homogeneous matrix",
        });
    }
    let row = [m[(3, 0)], m[(3, 1)], m[(3, 2)], m[(3, 3)]];
    let expected = [0.0, 0.0, 0.0, 1.0];
    if row.iter().zip(expected).any(|(v, e)| (v - e).abs() > tolerance) {
        return Err(KinematicsError::NotHomogeneous { row });
    }
    let r: Matrix3<f64> = m.fixed_view::<3, 3>(0, 0).into_owned();
    let t: Vector3<f64> = m.fixed_view::<3, 1>(0, 3).into_owned();
    pose_from_parts(&r, &t, tolerance)
}

/// A pose from a rotation matrix (validated) and a translation.
///
/// ```
/// use weldscan_kinematics::{pose_from_parts, ROTATION_TOLERANCE};
/// let p = pose_from_parts(&nalgebra::Matrix3::identity(), &nalgebra::Vector3::new(1.0, 2.0, 3.0), ROTATION_TOLERANCE)?;
/// assert_eq!(p.translation.vector.x, 1.0);
/// # Ok::<(), weldscan_kinematics::KinematicsError>(())
/// ```
pub fn pose_from_parts(
    rotation: &Matrix3<f64>,
    translation: &Vector3<f64>,
    tolerance: f64,
) -> Result<Isometry3<f64>, KinematicsError> {
    if translation.iter().any(|v| !v.is_finite()) {
        return Err(KinematicsError::NonFinite { what: "translation" });
    }
    let r = rotation_from_matrix(rotation, tolerance)?;
    Ok(Isometry3::from_parts(
        Translation3::from(*translation),
        quaternion_from_rotation(&r),
    ))
}

/// Interpolates between two poses of the same pair of frames: the rotation
/// by slerp (along the geodesic, `R₀·exp(t·log(R₀ᵀR₁))`), the translation
/// linearly. `t = 0` gives `a_from_b0`, `t = 1` gives `a_from_b1`; `t`
/// outside `[0, 1]` extrapolates. Rotations a half turn apart interpolate
/// about the axis [`log_so3`] picks.
///
/// ```
/// use nalgebra::{Isometry3, Vector3};
/// use weldscan_kinematics::interpolate_pose;
/// let p0 = Isometry3::identity();
/// let p1 = Isometry3::new(Vector3::new(10.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 1.0));
/// let mid = interpolate_pose(&p0, &p1, 0.5)?;
/// assert!((mid.translation.vector.x - 5.0).abs() < 1e-12);
/// assert!((mid.rotation.angle() - 0.5).abs() < 1e-12);
/// # Ok::<(), weldscan_kinematics::KinematicsError>(())
/// ```
pub fn interpolate_pose(
    a_from_b0: &Isometry3<f64>,
    a_from_b1: &Isometry3<f64>,
    t: f64,
) -> Result<Isometry3<f64>, KinematicsError> {
    if !t.is_finite() {
        return Err(KinematicsError::NonFinite {
            what: "interpolation parameter",
        });
    }
    let r0 = a_from_b0.rotation.to_rotation_matrix();
    let r1 = a_from_b1.rotation.to_rotation_matrix();
    let delta = log_so3(&(r0.inverse() * r1));
    let r = r0 * exp_so3(&(delta * t));
    let p = a_from_b0.translation.vector.lerp(&a_from_b1.translation.vector, t);
    Ok(Isometry3::from_parts(
        Translation3::from(p),
        quaternion_from_rotation(&r),
    ))
}
