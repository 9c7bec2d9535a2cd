//! Sub-pixel estimators that need the pixels of one column.

/// Largest window (pixels) the Gaussian fit works on.
pub const MAX_FIT_WINDOW: usize = 512;

/// Parabola through `ln I` at the peak row and its neighbours; returns the
/// offset from the centre pixel in `(−1, 1)`, or `None` when the three
/// values are not a peak. Intensities below 1 are taken as 1.
pub fn log_parabola_offset(prev: f64, centre: f64, next: f64) -> Option<f64> {
    let (a, b, c) = (prev.max(1.0).ln(), centre.max(1.0).ln(), next.max(1.0).ln());
    let denom = a - 2.0 * b + c;
    if denom >= -1e-12 {
        return None;
    }
    let delta = 0.5 * (a - c) / denom;
    (delta.abs() < 1.0).then_some(delta)
}

/// Least-squares fit of `A·exp(−(v − μ)²/(2s²)) + B` to samples
/// `values[i]` at rows `first_row + i`, by damped Gauss-Newton
/// (Levenberg-Marquardt) from `mu0`. Returns `(μ, s, A)`.
pub fn gaussian_fit(values: &[f64], first_row: f64, mu0: f64) -> Option<(f64, f64, f64)> {
    let n = values.len();
    if n < 4 {
        return None;
    }
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if max - min <= 0.0 {
        return None;
    }
    // Start: background at the window minimum, width from the second moment.
    let (mut w, mut wv2) = (0.0, 0.0);
    for (i, &y) in values.iter().enumerate() {
        let d = first_row + i as f64 - mu0;
        let y = y - min;
        w += y;
        wv2 += y * d * d;
    }
    let s0 = (wv2 / w).sqrt().clamp(0.5, n as f64);
    let mut p = [max - min, mu0, s0, min]; // A, μ, s, B
    let cost = |p: &[f64; 4]| -> f64 {
        values
            .iter()
            .enumerate()
            .map(|(i, &y)| {
                let d = first_row + i as f64 - p[1];
                let r = p[0] * (-0.5 * d * d / (p[2] * p[2])).exp() + p[3] - y;
                r * r
            })
            .sum()
    };
    let mut current = cost(&p);
    let mut lambda = 1e-3;
    for _ in 0..30 {
        let mut jtj = [[0.0f64; 4]; 4];
        let mut jtr = [0.0f64; 4];
        for (i, &y) in values.iter().enumerate() {
            let d = first_row + i as f64 - p[1];
            let s2 = p[2] * p[2];
            let e = (-0.5 * d * d / s2).exp();
            let r = p[0] * e + p[3] - y;
            let j = [e, p[0] * e * d / s2, p[0] * e * d * d / (s2 * p[2]), 1.0];
            for a in 0..4 {
                jtr[a] += j[a] * r;
                for b in 0..4 {
                    jtj[a][b] += j[a] * j[b];
                }
            }
        }
        let mut accepted = false;
        for _ in 0..8 {
            let mut m = jtj;
            for (a, row) in m.iter_mut().enumerate() {
                row[a] *= 1.0 + lambda;
            }
            let Some(step) = solve4(m, jtr.map(|v| -v)) else {
                lambda *= 10.0;
                continue;
            };
            let trial = [p[0] + step[0], p[1] + step[1], p[2] + step[2], p[3] + step[3]];
            let c = cost(&trial);
            if trial[2] > 0.0 && c <= current {
                let converged = step[1].abs() < 1e-7 && (current - c) <= 1e-12 * current.max(1e-300);
                p = trial;
                current = c;
                lambda = (lambda * 0.3).max(1e-9);
                accepted = true;
                if converged {
                    return finish(p, first_row, n);
                }
                break;
            }
            lambda *= 10.0;
        }
        if !accepted {
            break;
        }
    }
    finish(p, first_row, n)
}

fn finish(p: [f64; 4], first_row: f64, n: usize) -> Option<(f64, f64, f64)> {
    let inside = p[1] >= first_row && p[1] <= first_row + (n - 1) as f64;
    (p.iter().all(|v| v.is_finite()) && inside && p[0] > 0.0 && p[2] > 0.0).then_some((p[1], p[2], p[0]))
}

/// Solves the 4 × 4 system `m x = b` by Gaussian elimination with partial
/// pivoting; `None` when singular.
fn solve4(mut m: [[f64; 4]; 4], mut b: [f64; 4]) -> Option<[f64; 4]> {
    for col in 0..4 {
        let pivot = (col..4).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        if m[pivot][col].abs() < 1e-300 {
            return None;
        }
        m.swap(col, pivot);
        b.swap(col, pivot);
        let pivot_row = m[col];
        for row in col + 1..4 {
            let f = m[row][col] / pivot_row[col];
            for (x, p) in m[row][col..].iter_mut().zip(&pivot_row[col..]) {
                *x -= f * p;
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = [0.0; 4];
    for row in (0..4).rev() {
        let s: f64 = (row + 1..4).map(|k| m[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / m[row][row];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fit_recovers_a_sampled_gaussian() {
        let (mu, s, a, b) = (10.3, 1.7, 200.0, 12.0);
        let vals: Vec<f64> = (4..17)
            .map(|v| a * (-0.5 * ((v as f64 - mu) / s).powi(2)).exp() + b)
            .collect();
        let (m, sf, af) = gaussian_fit(&vals, 4.0, 10.0).unwrap();
        assert!((m - mu).abs() < 1e-6 && (sf - s).abs() < 1e-6 && (af - a).abs() < 1e-4);
        // The log-parabola is exact for a Gaussian without background.
        let off = log_parabola_offset(vals[5] - b, vals[6] - b, vals[7] - b).unwrap();
        assert!((10.0 + off - mu).abs() < 1e-9);
    }

    #[test]
    fn flat_data_fails() {
        assert_eq!(gaussian_fit(&[5.0; 8], 0.0, 3.0), None);
        assert_eq!(log_parabola_offset(5.0, 5.0, 5.0), None);
    }
}
