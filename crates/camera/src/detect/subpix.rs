//! Gradient-based sub-pixel corner refinement: the corner is the point that
//! every image gradient in a window points away from orthogonally,
//! `q = (Σ w g gᵀ)⁻¹ Σ w g gᵀ p` (Förstner 1987; the model of OpenCV's
//! `cornerSubPix`), iterated with the Gaussian weights `w` following the
//! estimate.
//!
//! The gradients are central differences at the image's own pixels `p`,
//! never at interpolated positions: sampling the window on a grid shifted
//! by the estimate's fraction (as `cornerSubPix` does, through bilinear
//! interpolation) biases each edge towards the pixel grid by a few
//! hundredths of a pixel for sharp edges, the same along an edge that is
//! nearly parallel to a pixel axis, so it does not average out. At the
//! pixels themselves each edge's squared gradient profile is sampled
//! densely enough (σ ≥ about 0.6 px for any optical blur) that its centroid
//! is unbiased.

use nalgebra::{Matrix2, Point2, Vector2};

use super::GrayImage;

/// Refines `start` with a window of half-size `half` (pixels); returns the
/// last estimate when the system is singular or the estimate runs away.
pub fn refine(image: &GrayImage<'_>, start: Point2<f64>, half: usize) -> Point2<f64> {
    let (w, h) = (image.width() as i64, image.height() as i64);
    let mut q = start;
    let reach = half as i64;
    let sigma2 = (0.5 * half as f64).powi(2).max(1.0);
    for _ in 0..50 {
        let (cu, cv) = (q.x.round() as i64, q.y.round() as i64);
        let mut a = Matrix2::zeros();
        let mut b = Vector2::zeros();
        for v in (cv - reach).max(1)..=(cv + reach).min(h - 2) {
            for u in (cu - reach).max(1)..=(cu + reach).min(w - 2) {
                let at = |x: i64, y: i64| image.at(x as usize, y as usize) as f64;
                let g = Vector2::new(0.5 * (at(u + 1, v) - at(u - 1, v)), 0.5 * (at(u, v + 1) - at(u, v - 1)));
                let (du, dv) = (u as f64 - q.x, v as f64 - q.y);
                let wt = (-(du * du + dv * dv) / (2.0 * sigma2)).exp();
                let ggt = g * g.transpose() * wt;
                a += ggt;
                b += ggt * Vector2::new(u as f64, v as f64);
            }
        }
        let Some(inv) = a.try_inverse() else {
            return q;
        };
        let next = Point2::from(inv * b);
        if !(next.x.is_finite() && next.y.is_finite()) || (next - start).norm() > half as f64 {
            return q;
        }
        let step = (next - q).norm();
        q = next;
        if step < 1e-4 {
            break;
        }
    }
    q
}
