//! Zhang's closed-form initialisation (Zhang 2000, "A flexible new technique
//! for camera calibration", IEEE TPAMI 22(11)): intrinsics from the image of
//! the absolute conic constrained by the homographies of a planar target,
//! and each view's pose from its homography.

use nalgebra::{DMatrix, Isometry3, Matrix3, Translation3, Vector3};
use weldscan_kinematics::{nearest_rotation, quaternion_from_rotation};

use crate::{CameraError, Intrinsics};

fn v_ij(h: &Matrix3<f64>, i: usize, j: usize) -> [f64; 6] {
    let (hi, hj) = (h.column(i), h.column(j));
    [
        hi[0] * hj[0],
        hi[0] * hj[1] + hi[1] * hj[0],
        hi[1] * hj[1],
        hi[2] * hj[0] + hi[0] * hj[2],
        hi[2] * hj[1] + hi[1] * hj[2],
        hi[2] * hj[2],
    ]
}

/// Closed-form intrinsics from the homographies (board plane mm → pixels)
/// of at least three views (two with `zero_skew`). The homographies are
/// first expressed in pixel coordinates centred on the image and scaled by
/// its size, for conditioning.
///
/// Errors: too few views, non-finite or zero homographies, or views whose
/// boards are (nearly) parallel so that the conic is undetermined.
pub fn zhang_intrinsics(
    homographies: &[Matrix3<f64>],
    image_size: (usize, usize),
    zero_skew: bool,
) -> Result<Intrinsics, CameraError> {
    let need = if zero_skew { 2 } else { 3 };
    if homographies.len() < need {
        return Err(CameraError::TooFewViews {
            got: homographies.len(),
            need,
        });
    }
    if homographies.iter().any(|h| !h.iter().all(|v| v.is_finite())) {
        return Err(CameraError::NonFinite { what: "homography" });
    }
    let s = 0.5 * (image_size.0 + image_size.1) as f64;
    let (c0, r0) = (0.5 * image_size.0 as f64, 0.5 * image_size.1 as f64);
    let norm = Matrix3::new(1.0 / s, 0.0, -c0 / s, 0.0, 1.0 / s, -r0 / s, 0.0, 0.0, 1.0);
    let rows = 2 * homographies.len() + usize::from(zero_skew);
    // At least 6 rows (zero rows add no constraint): the thin SVD of fewer
    // rows would not hold the null vector.
    let mut v = DMatrix::<f64>::zeros(rows.max(6), 6);
    for (k, h) in homographies.iter().enumerate() {
        let hn = norm * h;
        let scale = hn.norm();
        if !(scale.is_finite() && scale > 0.0) {
            return Err(CameraError::Degenerate {
                what: "a homography is zero or overflows",
                measure: scale,
            });
        }
        let hn = hn / scale;
        let v12 = v_ij(&hn, 0, 1);
        let v11 = v_ij(&hn, 0, 0);
        let v22 = v_ij(&hn, 1, 1);
        for j in 0..6 {
            v[(2 * k, j)] = v12[j];
            v[(2 * k + 1, j)] = v11[j] - v22[j];
        }
    }
    if zero_skew {
        v[(rows - 1, 1)] = 1.0;
    }
    let svd = v.svd(false, true);
    let v_t = svd.v_t.ok_or(CameraError::Degenerate {
        what: "SVD of Zhang's system",
        measure: 0.0,
    })?;
    let mut order: Vec<usize> = (0..6).collect();
    order.sort_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b]));
    let largest = svd.singular_values[order[5]];
    let measure = svd.singular_values[order[1]] / largest;
    if measure < 1e-9 {
        return Err(CameraError::Degenerate {
            what: "board orientations do not determine the intrinsics (boards parallel?)",
            measure,
        });
    }
    let mut b: Vec<f64> = v_t.row(order[0]).iter().copied().collect();
    if b[0] < 0.0 {
        b.iter_mut().for_each(|x| *x = -*x);
    }
    let (b11, b12, b22, b13, b23, b33) = (b[0], b[1], b[2], b[3], b[4], b[5]);
    let den = b11 * b22 - b12 * b12;
    if den <= 0.0 || b11 <= 0.0 {
        return Err(CameraError::Degenerate {
            what: "image of the absolute conic is not positive definite",
            measure: den,
        });
    }
    let v0 = (b12 * b13 - b11 * b23) / den;
    let lambda = b33 - (b13 * b13 + v0 * (b12 * b13 - b11 * b23)) / b11;
    if lambda / b11 <= 0.0 {
        return Err(CameraError::Degenerate {
            what: "negative focal length from Zhang's solution",
            measure: lambda,
        });
    }
    let alpha = (lambda / b11).sqrt();
    let beta = (lambda * b11 / den).sqrt();
    let gamma = if zero_skew {
        0.0
    } else {
        -b12 * alpha * alpha * beta / lambda
    };
    let u0 = gamma * v0 / beta - b13 * alpha * alpha / lambda;
    // Back from normalised to pixel coordinates: K = norm⁻¹ K_n.
    let kn = Matrix3::new(alpha, gamma, u0, 0.0, beta, v0, 0.0, 0.0, 1.0);
    let k = norm.try_inverse().unwrap_or(Matrix3::identity()) * kn;
    let intr = Intrinsics {
        fx: k[(0, 0)],
        fy: k[(1, 1)],
        cx: k[(0, 2)],
        cy: k[(1, 2)],
        skew: k[(0, 1)],
    };
    if !(intr.fx.is_finite() && intr.fy.is_finite() && intr.fx > 0.0 && intr.fy > 0.0) {
        return Err(CameraError::Degenerate {
            what: "non-finite intrinsics from Zhang's solution",
            measure: intr.fx,
        });
    }
    Ok(intr)
}

/// `camera_from_board` from a homography (board plane mm → pixels) and the
/// camera matrix, re-orthogonalised to the nearest rotation; the board is in
/// front of the camera (`t_z > 0`). Lens distortion is ignored (use
/// undistorted pixels for accuracy).
pub fn pose_from_homography(h: &Matrix3<f64>, k: &Matrix3<f64>) -> Result<Isometry3<f64>, CameraError> {
    let k_inv = k.try_inverse().ok_or(CameraError::InvalidIntrinsics {
        reason: "camera matrix is singular",
    })?;
    let m = k_inv * h;
    if !m.iter().all(|v| v.is_finite()) {
        return Err(CameraError::NonFinite { what: "homography" });
    }
    let (a1, a2, a3): (Vector3<f64>, Vector3<f64>, Vector3<f64>) =
        (m.column(0).into(), m.column(1).into(), m.column(2).into());
    let norm = 0.5 * (a1.norm() + a2.norm());
    if norm <= 1e-300 || !norm.is_finite() {
        return Err(CameraError::Degenerate {
            what: "homography columns vanish",
            measure: norm,
        });
    }
    let mut lambda = 1.0 / norm;
    if a3.z * lambda < 0.0 {
        lambda = -lambda;
    }
    let (r1, r2, t) = (a1 * lambda, a2 * lambda, a3 * lambda);
    let r = nearest_rotation(&Matrix3::from_columns(&[r1, r2, r1.cross(&r2)]));
    Ok(Isometry3::from_parts(
        Translation3::from(t),
        quaternion_from_rotation(&r),
    ))
}
