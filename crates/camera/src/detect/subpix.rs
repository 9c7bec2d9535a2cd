//! Gradient-based sub-pixel corner refinement: the corner is the point that
//! every image gradient in a window points away from orthogonally,
//! `q = (Σ w g gᵀ)⁻¹ Σ w g gᵀ p` (Förstner 1987; OpenCV's `cornerSubPix`),
//! iterated with the window following the estimate.

use nalgebra::{Matrix2, Point2, Vector2};

use super::GrayImage;

/// Refines `start` with a window of half-size `half` (pixels); returns the
/// last estimate when the system is singular or the estimate runs away.
pub fn refine(image: &GrayImage<'_>, start: Point2<f64>, half: usize) -> Point2<f64> {
    let mut q = start;
    let h = half as f64;
    let sigma2 = (0.5 * h).powi(2).max(1.0);
    for _ in 0..30 {
        let mut a = Matrix2::zeros();
        let mut b = Vector2::zeros();
        for j in -(half as i64)..=(half as i64) {
            for i in -(half as i64)..=(half as i64) {
                let (di, dj) = (i as f64, j as f64);
                // Leave out the centre, where the gradient is ill-defined.
                if i == 0 && j == 0 {
                    continue;
                }
                let (pu, pv) = (q.x + di, q.y + dj);
                let gx = 0.5 * (image.sample(pu + 1.0, pv) - image.sample(pu - 1.0, pv));
                let gy = 0.5 * (image.sample(pu, pv + 1.0) - image.sample(pu, pv - 1.0));
                let w = (-(di * di + dj * dj) / (2.0 * sigma2)).exp();
                let g = Vector2::new(gx, gy);
                let ggt = g * g.transpose() * w;
                a += ggt;
                b += ggt * Vector2::new(pu, pv);
            }
        }
        let Some(inv) = a.try_inverse() else {
            return q;
        };
        let next = Point2::from(inv * b);
        if !(next.x.is_finite() && next.y.is_finite()) || (next - start).norm() > h {
            return q;
        }
        let step = (next - q).norm();
        q = next;
        if step < 1e-3 {
            break;
        }
    }
    q
}
