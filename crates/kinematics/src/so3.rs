//! The exponential and logarithm maps of SO(3) (angle-axis / rotation
//! vectors), stable near the identity and near a half turn.

use nalgebra::{Matrix3, Rotation3, Vector3};

/// The skew-symmetric matrix `[v]×` with `[v]× w = v × w`.
///
/// ```
/// use nalgebra::Vector3;
/// let v = Vector3::new(1.0, 2.0, 3.0);
/// let w = Vector3::new(-0.5, 0.25, 4.0);
/// assert!((weldscan_kinematics::hat(&v) * w - v.cross(&w)).norm() < 1e-15);
/// ```
pub fn hat(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The vector of the skew-symmetric part of `m`: `vee([v]×) = v`.
///
/// ```
/// use nalgebra::Vector3;
/// let v = Vector3::new(1.0, 2.0, 3.0);
/// assert_eq!(weldscan_kinematics::vee(&weldscan_kinematics::hat(&v)), v);
/// ```
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// Exponential map: the rotation by `|ω|` (rad) about `ω / |ω|`
/// (Rodrigues' formula). Exact to machine precision for every `ω`, including
/// `ω = 0`; uses `1 − cos θ = 2 sin²(θ/2)` to avoid cancellation.
///
/// ```
/// use nalgebra::Vector3;
/// let r = weldscan_kinematics::exp_so3(&Vector3::new(0.0, 0.0, std::f64::consts::PI));
/// assert!((r * Vector3::x() + Vector3::x()).norm() < 1e-15);
/// ```
pub fn exp_so3(omega: &Vector3<f64>) -> Rotation3<f64> {
    let theta = omega.norm();
    let k = hat(omega);
    let (a, b) = if theta < 1e-12 {
        // Taylor: sin θ/θ = 1 − θ²/6, (1 − cos θ)/θ² = 1/2 − θ²/24.
        let t2 = theta * theta;
        (1.0 - t2 / 6.0, 0.5 - t2 / 24.0)
    } else {
        let half_sin = (0.5 * theta).sin();
        (theta.sin() / theta, 2.0 * half_sin * half_sin / (theta * theta))
    };
    Rotation3::from_matrix_unchecked(Matrix3::identity() + k * a + k * k * b)
}

/// The rotation angle of `r` in `[0, π]`, computed as
/// `atan2(|vee(R − Rᵀ)|, tr R − 1)`, accurate everywhere (unlike `acos`).
///
/// ```
/// let r = weldscan_kinematics::rot_z(1e-9);
/// assert!((weldscan_kinematics::rotation_angle(&r) - 1e-9).abs() < 1e-24);
/// ```
pub fn rotation_angle(r: &Rotation3<f64>) -> f64 {
    let m = r.matrix();
    let sin_part = vee(m).norm(); // sin θ
    let cos_part = 0.5 * (m.trace() - 1.0); // cos θ
    sin_part.atan2(cos_part)
}

/// Logarithm map: the rotation vector `ω = θ k` with `θ ∈ [0, π]`.
///
/// Near `θ = 0` it uses the series of `θ / sin θ`; for `θ > 3π/4` the axis
/// comes from the symmetric part `(R + Rᵀ)/2 − cos θ·I = (1 − cos θ) k kᵀ`,
/// with its sign taken from the skew part. At exactly `θ = π` both `k` and
/// `−k` are valid; the one returned has its largest component positive.
///
/// ```
/// use nalgebra::Vector3;
/// use weldscan_kinematics::{exp_so3, log_so3};
/// let w = Vector3::new(0.3, -2.0, 1.1);
/// assert!((log_so3(&exp_so3(&w)) - w).norm() < 1e-14);
/// ```
pub fn log_so3(r: &Rotation3<f64>) -> Vector3<f64> {
    let m = r.matrix();
    let w = vee(m); // sin θ · k
    let sin_t = w.norm();
    let cos_t = 0.5 * (m.trace() - 1.0);
    let theta = sin_t.atan2(cos_t);
    if theta < 1e-8 {
        // θ / sin θ = 1 + θ²/6 + …
        return w * (1.0 + theta * theta / 6.0);
    }
    if theta < 0.75 * std::f64::consts::PI {
        return w * (theta / sin_t);
    }
    let one_minus_cos = 1.0 - cos_t;
    let sym = (m + m.transpose()) * 0.5;
    // Column with the largest diagonal element gives the best-conditioned axis.
    let i = (0..3).max_by(|&a, &b| sym[(a, a)].total_cmp(&sym[(b, b)])).unwrap_or(0);
    let ki = ((sym[(i, i)] - cos_t) / one_minus_cos).max(0.0).sqrt();
    let mut k = Vector3::zeros();
    for j in 0..3 {
        k[j] = if j == i { ki } else { sym[(i, j)] / (one_minus_cos * ki) };
    }
    k /= k.norm();
    let sign_from_skew = k.dot(&w);
    if sign_from_skew < 0.0 {
        k = -k;
    }
    k * theta
}
