//! Plane-to-image homographies by the normalised direct linear transform
//! (Hartley 1997).

use nalgebra::{DMatrix, Matrix3, Point2, Vector3};

use crate::CameraError;

/// Similarity that moves the centroid to the origin and scales the mean
/// distance to √2, and its inverse.
fn normalisation(points: &[Point2<f64>]) -> Result<Matrix3<f64>, CameraError> {
    let n = points.len() as f64;
    let c = points.iter().fold(nalgebra::Vector2::zeros(), |a, p| a + p.coords) / n;
    let mean_dist = points.iter().map(|p| (p.coords - c).norm()).sum::<f64>() / n;
    if mean_dist <= 1e-12 {
        return Err(CameraError::Degenerate {
            what: "all points coincide",
            measure: mean_dist,
        });
    }
    let s = std::f64::consts::SQRT_2 / mean_dist;
    Ok(Matrix3::new(s, 0.0, -s * c.x, 0.0, s, -s * c.y, 0.0, 0.0, 1.0))
}

/// The homography `H` (scaled so that `H₃₃ = 1` when possible, otherwise
/// `‖H‖ = 1`) mapping plane points `src` to image points `dst`:
/// `dst ~ H · [src; 1]`. Needs 4 or more correspondences, not all on a line.
///
/// ```
/// use nalgebra::{Matrix3, Point2};
/// let h = Matrix3::new(2.0, 0.1, 5.0, -0.2, 1.5, 3.0, 0.001, 0.002, 1.0);
/// let src: Vec<Point2<f64>> = (0..9).map(|i| Point2::new((i % 3) as f64 * 10.0, (i / 3) as f64 * 10.0)).collect();
/// let dst: Vec<Point2<f64>> = src.iter().map(|p| {
///     let q = h * nalgebra::Vector3::new(p.x, p.y, 1.0);
///     Point2::new(q.x / q.z, q.y / q.z)
/// }).collect();
/// let est = weldscan_camera::homography_dlt(&src, &dst)?;
/// assert!((est - h).norm() < 1e-9);
/// # Ok::<(), weldscan_camera::CameraError>(())
/// ```
pub fn homography_dlt(src: &[Point2<f64>], dst: &[Point2<f64>]) -> Result<Matrix3<f64>, CameraError> {
    if src.len() != dst.len() {
        return Err(CameraError::CountMismatch {
            view: 0,
            object: src.len(),
            image: dst.len(),
        });
    }
    if src.len() < 4 {
        return Err(CameraError::TooFewPoints {
            what: "homography",
            got: src.len(),
            need: 4,
        });
    }
    if src.iter().chain(dst).any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(CameraError::NonFinite {
            what: "homography points",
        });
    }
    let ts = normalisation(src)?;
    let td = normalisation(dst)?;
    let n = src.len();
    let mut a = DMatrix::<f64>::zeros(2 * n, 9);
    for (k, (s, d)) in src.iter().zip(dst).enumerate() {
        let s = ts * Vector3::new(s.x, s.y, 1.0);
        let d = td * Vector3::new(d.x, d.y, 1.0);
        let (x, y, u, v) = (s.x, s.y, d.x, d.y);
        let r0 = [-x, -y, -1.0, 0.0, 0.0, 0.0, u * x, u * y, u];
        let r1 = [0.0, 0.0, 0.0, -x, -y, -1.0, v * x, v * y, v];
        for j in 0..9 {
            a[(2 * k, j)] = r0[j];
            a[(2 * k + 1, j)] = r1[j];
        }
    }
    // Null vector of A: eigenvector of AᵀA with the smallest eigenvalue.
    let ata = a.transpose() * &a;
    // The eigen-decomposition of a matrix with a NaN or infinite entry
    // does not converge (points too large to normalise).
    if !ata.iter().all(|v| v.is_finite()) {
        return Err(CameraError::NonFinite {
            what: "homography system",
        });
    }
    let eig = nalgebra::SymmetricEigen::new(ata);
    let mut order: Vec<usize> = (0..9).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let second = eig.eigenvalues[order[1]];
    if second <= 1e-12 * eig.eigenvalues[order[8]].max(1e-300) {
        return Err(CameraError::Degenerate {
            what: "points are collinear, homography undetermined",
            measure: second,
        });
    }
    let h = eig.eigenvectors.column(order[0]);
    let hn = Matrix3::new(h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8]);
    let td_inv = td.try_inverse().ok_or(CameraError::Degenerate {
        what: "normalisation",
        measure: 0.0,
    })?;
    let h = td_inv * hn * ts;
    let scale = if h[(2, 2)].abs() > 1e-12 * h.norm() {
        h[(2, 2)]
    } else {
        h.norm()
    };
    Ok(h / scale)
}
