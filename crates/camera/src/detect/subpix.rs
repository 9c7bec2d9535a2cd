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

/// Saddle-point refinement: the corner is the saddle of a quadratic fitted
/// to the image smoothed with a Gaussian of `sigma` px over a window of
/// radius `radius` px. An X-junction is point-symmetric about its corner, so
/// any symmetric smoothing keeps its saddle there; a wide kernel makes the
/// fit insensitive to pixel sampling (Lucchese & Mitra 2002 fit the
/// smoothed image the same way).
pub fn refine_saddle(image: &GrayImage<'_>, start: Point2<f64>, sigma: f64, radius: usize) -> Point2<f64> {
    let k = (3.0 * sigma).ceil() as i64;
    let r = radius as i64;
    let reach = r + 3; // re-centring room
    let kern: Vec<f64> = (-k..=k).map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp()).collect();
    let norm: f64 = kern.iter().sum();
    let (cx, cy) = (start.x.round() as i64, start.y.round() as i64);
    let (w, h) = (image.width() as i64, image.height() as i64);
    let px = |x: i64, y: i64| image.at(x.clamp(0, w - 1) as usize, y.clamp(0, h - 1) as usize) as f64;
    // Separable smoothing of the patch [c − reach, c + reach]².
    let n = (2 * reach + 1) as usize;
    let m = (2 * (reach + k) + 1) as usize;
    let mut rows = vec![0.0; m * n]; // smoothed along x: m rows (y) × n columns (x)
    for (yi, y) in (cy - reach - k..=cy + reach + k).enumerate() {
        for (xi, x) in (cx - reach..=cx + reach).enumerate() {
            let mut s = 0.0;
            for (j, kv) in kern.iter().enumerate() {
                s += kv * px(x + j as i64 - k, y);
            }
            rows[yi * n + xi] = s / norm;
        }
    }
    let mut smooth = vec![0.0; n * n];
    for yi in 0..n {
        for xi in 0..n {
            let mut s = 0.0;
            for (j, kv) in kern.iter().enumerate() {
                s += kv * rows[(yi + j) * n + xi];
            }
            smooth[yi * n + xi] = s / norm;
        }
    }
    let at = |x: i64, y: i64| smooth[((y - cy + reach) as usize) * n + (x - cx + reach) as usize];
    let mut q = start;
    for _ in 0..10 {
        let (qx, qy) = (q.x.round() as i64, q.y.round() as i64);
        if (qx - cx).abs() > 3 || (qy - cy).abs() > 3 {
            return start;
        }
        let mut a = nalgebra::Matrix6::<f64>::zeros();
        let mut b = nalgebra::Vector6::<f64>::zeros();
        for dy in -r..=r {
            for dx in -r..=r {
                let (x, y) = ((qx + dx) as f64 - q.x, (qy + dy) as f64 - q.y);
                let v = nalgebra::Vector6::new(x * x, x * y, y * y, x, y, 1.0);
                a += v * v.transpose();
                b += v * at(qx + dx, qy + dy);
            }
        }
        let Some(c) = a.try_inverse().map(|inv| inv * b) else {
            return q;
        };
        let hess = Matrix2::new(2.0 * c[0], c[1], c[1], 2.0 * c[2]);
        // A saddle has a negative Hessian determinant.
        if hess.determinant() >= 0.0 {
            return q;
        }
        let Some(hi) = hess.try_inverse() else {
            return q;
        };
        let d = -(hi * Vector2::new(c[3], c[4]));
        if !(d.x.is_finite() && d.y.is_finite()) || d.norm() > 3.0 {
            return q;
        }
        q += d;
        if d.norm() < 1e-4 {
            break;
        }
    }
    q
}
