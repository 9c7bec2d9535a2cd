//! Gradient-based sub-pixel corner refinement: the corner is the point that
//! every image gradient in a window points away from orthogonally,
//! `q = (Σ w g gᵀ)⁻¹ Σ w g gᵀ p` (Förstner 1987; OpenCV's `cornerSubPix`),
//! iterated with the window following the estimate.

use nalgebra::{Matrix2, Point2, Vector2};

use super::GrayImage;

/// Refines `start` with a window of half-size `half` (pixels); returns the
/// last estimate when the system is singular or the estimate runs away.
///
/// Every window position `q + (i, j)` has the fractional part of `q`, so
/// the bilinear samples the central-difference gradients need are taken
/// once per iteration on the `(2 half + 3)²` lattice around the window
/// (each exactly as [`GrayImage::sample`] gives it) instead of four times
/// per window pixel; near the border, where `sample` clamps, the samples
/// are taken one by one.
pub fn refine(image: &GrayImage<'_>, start: Point2<f64>, half: usize) -> Point2<f64> {
    let mut q = start;
    let h = half as f64;
    let sigma2 = (0.5 * h).powi(2).max(1.0);
    let side = 2 * half + 1;
    let weights: Vec<f64> = (0..side * side)
        .map(|k| {
            let (di, dj) = ((k % side) as f64 - h, (k / side) as f64 - h);
            (-(di * di + dj * dj) / (2.0 * sigma2)).exp()
        })
        .collect();
    // Samples at q + (i, j) for i, j in −half − 1 ..= half + 1.
    let lattice = side + 2;
    let mut samples = vec![0.0; lattice * lattice];
    for _ in 0..30 {
        fill_lattice(image, q, half, &mut samples);
        let s = |i: usize, j: usize| samples[j * lattice + i];
        let mut a = Matrix2::zeros();
        let mut b = Vector2::zeros();
        for j in 0..side {
            for i in 0..side {
                // Leave out the centre, where the gradient is ill-defined.
                if i == half && j == half {
                    continue;
                }
                let (li, lj) = (i + 1, j + 1);
                let gx = 0.5 * (s(li + 1, lj) - s(li - 1, lj));
                let gy = 0.5 * (s(li, lj + 1) - s(li, lj - 1));
                let w = weights[j * side + i];
                let g = Vector2::new(gx, gy);
                let ggt = g * g.transpose() * w;
                let (pu, pv) = (q.x + (i as f64 - h), q.y + (j as f64 - h));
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

/// `samples[(j + half + 1)·n + i + half + 1] = image.sample(q.x + i, q.y + j)`
/// for `i, j` in `−half − 1 ..= half + 1`, `n = 2 half + 3` (to rounding:
/// the fractional part of `q` is used for every sample).
fn fill_lattice(image: &GrayImage<'_>, q: Point2<f64>, half: usize, samples: &mut [f64]) {
    let n = 2 * half + 3;
    let reach = (half + 1) as f64;
    let inside = q.x - reach >= 0.0
        && q.y - reach >= 0.0
        && q.x + reach + 1.0 < image.width() as f64
        && q.y + reach + 1.0 < image.height() as f64;
    if !inside {
        fill_lattice_sampled(image, q, half, samples);
        return;
    }
    let (u0, v0) = (q.x.floor(), q.y.floor());
    let (a, b) = (q.x - u0, q.y - v0);
    let (x0, y0) = (u0 as usize - (half + 1), v0 as usize - (half + 1));
    for (jj, out) in samples.chunks_exact_mut(n).enumerate() {
        let r0 = &image.row(y0 + jj)[x0..x0 + n + 1];
        let r1 = &image.row(y0 + jj + 1)[x0..x0 + n + 1];
        for (ii, s) in out.iter_mut().enumerate() {
            let (p00, p10, p01, p11) = (r0[ii] as f64, r0[ii + 1] as f64, r1[ii] as f64, r1[ii + 1] as f64);
            *s = (1.0 - b) * ((1.0 - a) * p00 + a * p10) + b * ((1.0 - a) * p01 + a * p11);
        }
    }
}

/// [`fill_lattice`] sample by sample (clamped at the border).
fn fill_lattice_sampled(image: &GrayImage<'_>, q: Point2<f64>, half: usize, samples: &mut [f64]) {
    let n = 2 * half + 3;
    let reach = (half + 1) as f64;
    for (k, s) in samples.iter_mut().enumerate() {
        let (i, j) = ((k % n) as f64 - reach, (k / n) as f64 - reach);
        *s = image.sample(q.x + i, q.y + j);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_rows_agree_with_single_samples() {
        let (w, h) = (64, 48);
        let img: Vec<u8> = (0..w * h).map(|k| ((k * 7919) % 251) as u8).collect();
        let gray = GrayImage::new(&img, w, h, w).unwrap();
        let half = 5;
        let n = 2 * half + 3;
        let (mut fast, mut slow) = (vec![0.0; n * n], vec![0.0; n * n]);
        for k in 0..200 {
            let q = Point2::new(6.0 + (k as f64 * 0.618_034) % 50.0, 6.0 + (k as f64 * 0.414_214) % 34.0);
            fill_lattice(&gray, q, half, &mut fast);
            fill_lattice_sampled(&gray, q, half, &mut slow);
            for (f, s) in fast.iter().zip(&slow) {
                assert!((f - s).abs() < 1e-9, "{q}: {f} vs {s}");
            }
        }
    }
}
