//! Corner-level checks of the refinement window: the caller's exclusion
//! (the laser stripe) and the point symmetry of an X-junction.

use nalgebra::Point2;

use super::{Exclusion, GrayImage};

/// Distance (px, Chebyshev) from `corner` to the nearest excluded point
/// whose band reaches into the square window of half-size `half`, `None`
/// when the window is clear.
pub fn excluded(corner: Point2<f64>, half: usize, exclusion: &Exclusion) -> Option<f64> {
    let reach = half as f64 + exclusion.half_width_px;
    exclusion
        .points
        .iter()
        .map(|p| (p.x - corner.x).abs().max((p.y - corner.y).abs()))
        .filter(|d| *d <= reach)
        .min_by(f64::total_cmp)
}

/// Point asymmetry of the window about `corner`: an X-junction under any
/// local affine view satisfies `I(c + d) = I(c − d)`. Returns
/// `√(Σ w (I(c+d) − I(c−d))² / (2 Σ w (I − Ī)²))` over the Gaussian-weighted
/// window of half-size `half` (the weights of the sub-pixel refinement): 0
/// for an ideal corner, about 0.7 for noise. A stripe, an edge of the tool or
/// a speck crossing the window off the corner raises it; the homography
/// check sees only the displacement this causes.
pub fn asymmetry(image: &GrayImage<'_>, corner: Point2<f64>, half: usize) -> f64 {
    let h = half as i64;
    let sigma2 = (0.5 * half as f64).powi(2).max(1.0);
    let mut samples = Vec::with_capacity(((2 * h + 1) * (h + 1)) as usize);
    for j in 0..=h {
        for i in -h..=h {
            if j == 0 && i <= 0 {
                continue;
            }
            let (di, dj) = (i as f64, j as f64);
            let w = (-(di * di + dj * dj) / (2.0 * sigma2)).exp();
            let a = image.sample(corner.x + di, corner.y + dj);
            let b = image.sample(corner.x - di, corner.y - dj);
            samples.push((w, a, b));
        }
    }
    let wsum: f64 = samples.iter().map(|s| 2.0 * s.0).sum();
    let mean = samples.iter().map(|s| s.0 * (s.1 + s.2)).sum::<f64>() / wsum;
    let spread: f64 = samples
        .iter()
        .map(|s| s.0 * ((s.1 - mean).powi(2) + (s.2 - mean).powi(2)))
        .sum();
    let odd: f64 = samples.iter().map(|s| s.0 * (s.1 - s.2).powi(2)).sum();
    if spread <= 0.0 {
        return f64::INFINITY;
    }
    (odd / (2.0 * spread)).sqrt()
}
