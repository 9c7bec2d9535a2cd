//! Basic rotations and validated conversion from 3 × 3 matrices.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::KinematicsError;

/// Default tolerance of [`rotation_from_matrix`]: the largest element of
/// `|RᵀR − I|` and `|det R − 1|` it accepts. Recorded poses carry 15–17
/// significant digits; 1e-6 accepts matrices printed with 7 digits.
pub const ROTATION_TOLERANCE: f64 = 1e-6;

/// Rotation by `angle` (rad) about the x axis.
///
/// ```
/// use weldscan_kinematics::rot_x;
/// let r = rot_x(std::f64::consts::FRAC_PI_2);
/// let y = r * nalgebra::Vector3::y();
/// assert!((y - nalgebra::Vector3::z()).norm() < 1e-15);
/// ```
pub fn rot_x(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c))
}

/// Rotation by `angle` (rad) about the y axis.
///
/// ```
/// use weldscan_kinematics::rot_y;
/// let r = rot_y(std::f64::consts::FRAC_PI_2);
/// let z = r * nalgebra::Vector3::z();
/// assert!((z - nalgebra::Vector3::x()).norm() < 1e-15);
/// ```
pub fn rot_y(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c))
}

/// Rotation by `angle` (rad) about the z axis.
///
/// ```
/// use weldscan_kinematics::rot_z;
/// let r = rot_z(std::f64::consts::FRAC_PI_2);
/// let x = r * nalgebra::Vector3::x();
/// assert!((x - nalgebra::Vector3::y()).norm() < 1e-15);
/// ```
pub fn rot_z(angle: f64) -> Rotation3<f64> {
    let (s, c) = angle.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0))
}

/// Validates a 3 × 3 matrix as a rotation and returns the nearest exact
/// rotation (the orthogonal polar factor, computed by SVD).
///
/// The matrix is accepted when every element of `|RᵀR − I|` and
/// `|det R − 1|` are at most `tolerance` (see [`ROTATION_TOLERANCE`]).
/// Reflections (`det = −1`) and scaled matrices are rejected.
///
/// ```
/// use weldscan_kinematics::{rotation_from_matrix, ROTATION_TOLERANCE};
/// let m = nalgebra::Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
/// let r = rotation_from_matrix(&m, ROTATION_TOLERANCE)?;
/// assert!((r.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
/// let mirror = nalgebra::Matrix3::new(-1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
/// assert!(rotation_from_matrix(&mirror, ROTATION_TOLERANCE).is_err());
/// # Ok::<(), weldscan_kinematics::KinematicsError>(())
/// ```
pub fn rotation_from_matrix(m: &Matrix3<f64>, tolerance: f64) -> Result<Rotation3<f64>, KinematicsError> {
    if m.iter().any(|v| !v.is_finite()) {
        return Err(KinematicsError::NonFinite {
            what: "rotation matrix",
        });
    }
    let orthogonality_error = (m.transpose() * m - Matrix3::identity()).abs().max();
    let determinant = m.determinant();
    if orthogonality_error > tolerance || (determinant - 1.0).abs() > tolerance {
        return Err(KinematicsError::NotARotation {
            orthogonality_error,
            determinant,
            tolerance,
        });
    }
    Ok(nearest_rotation(m))
}

/// The rotation nearest to `m` in the Frobenius norm (orthogonal Procrustes):
/// `U·diag(1, 1, det(UVᵀ))·Vᵀ` from the SVD `m = U Σ Vᵀ`.
///
/// Used to re-orthogonalise matrices that are rotations up to noise, such as
/// the columns recovered from a homography. For a matrix far from a rotation
/// the result is still a rotation, but the caller should have validated it.
/// A matrix with a NaN or infinite entry gives a matrix of NaN.
///
/// ```
/// use weldscan_kinematics::nearest_rotation;
/// let noisy = nalgebra::Matrix3::new(1.0, 1e-4, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.9999);
/// let r = nearest_rotation(&noisy);
/// let m = r.matrix();
/// assert!((m.transpose() * m - nalgebra::Matrix3::identity()).norm() < 1e-14);
/// ```
pub fn nearest_rotation(m: &Matrix3<f64>) -> Rotation3<f64> {
    // The SVD of a matrix with a NaN or infinite entry does not converge.
    if !m.iter().all(|v| v.is_finite()) {
        return Rotation3::from_matrix_unchecked(Matrix3::from_element(f64::NAN));
    }
    let svd = m.svd(true, true);
    // Both factors are requested above, so both are present.
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return Rotation3::identity();
    };
    let d = (u * v_t).determinant().signum();
    let correction = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d));
    Rotation3::from_matrix_unchecked(u * correction * v_t)
}
