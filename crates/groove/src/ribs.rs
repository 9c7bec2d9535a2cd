//! Rib crests of a ribbed support (a rubber table mat, a grating): a plate
//! lying on such a surface rests on the crests, not on the mean surface,
//! so the plate thickness is measured to the crests.

/// Settings of the crest search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct RibParams {
    /// A crest rises at least this much (mm) above the lowest sample within
    /// `window_mm` on each side.
    pub prominence_mm: f64,
    /// Half-width (mm) of the neighbourhood of a crest: about one rib pitch.
    pub window_mm: f64,
    /// Neighbouring samples farther apart (mm) than this do not form a
    /// crest (a hole in the profile).
    pub max_step_mm: f64,
}

impl RibParams {
    /// Crests `prominence_mm` high within `window_mm` (about one rib
    /// pitch); a hole of more than a quarter of the window breaks a crest.
    pub fn new(prominence_mm: f64, window_mm: f64) -> Self {
        Self {
            prominence_mm,
            window_mm,
            max_step_mm: 0.25 * window_mm,
        }
    }
}

/// Crests of a profile of `(s, h)` samples ordered by `s`: the index of
/// each crest's highest sample and the height of the parabola through it
/// and its two neighbours at its vertex (the sample height where the
/// vertex falls outside the three samples).
pub(crate) fn crests(samples: &[(f64, f64)], params: &RibParams) -> Vec<(usize, f64)> {
    let mut out = Vec::new();
    let n = samples.len();
    for i in 1..n.saturating_sub(1) {
        let (s0, h0) = samples[i - 1];
        let (s1, h1) = samples[i];
        let (s2, h2) = samples[i + 1];
        if h1 < h0 || h1 <= h2 || s1 - s0 > params.max_step_mm || s2 - s1 > params.max_step_mm {
            continue;
        }
        // Highest within ±window/2 (most candidates on a noisy flat
        // support fail here, after a sample or two), then prominent on both
        // sides (stopping at the first deep enough sample).
        let near = |s: f64| (s - s1).abs() <= 0.5 * params.window_mm;
        let higher_left = samples[..i]
            .iter()
            .rev()
            .take_while(|(s, _)| near(*s))
            .any(|(_, h)| *h > h1);
        if higher_left
            || samples[i + 1..]
                .iter()
                .take_while(|(s, _)| near(*s))
                .any(|(_, h)| *h >= h1)
        {
            continue;
        }
        let deep = h1 - params.prominence_mm;
        let within = |s: f64| (s - s1).abs() <= params.window_mm;
        let left = samples[..i]
            .iter()
            .rev()
            .take_while(|(s, _)| within(*s))
            .any(|(_, h)| *h <= deep);
        if !left
            || !samples[i + 1..]
                .iter()
                .take_while(|(s, _)| within(*s))
                .any(|(_, h)| *h <= deep)
        {
            continue;
        }
        out.push((i, parabola_peak((s0 - s1, h0), h1, (s2 - s1, h2))));
    }
    out
}

/// The vertex height of the parabola through `(x0, h0)`, `(0, h1)`,
/// `(x2, h2)` (x0 < 0 < x2), or `h1` where the vertex lies beyond the
/// midpoints to the neighbours.
fn parabola_peak((x0, h0): (f64, f64), h1: f64, (x2, h2): (f64, f64)) -> f64 {
    let (d0, d2) = (h0 - h1, h2 - h1);
    let det = x0 * x2 * (x0 - x2);
    let a = (d0 * x2 - d2 * x0) / det;
    let b = (d2 * x0 * x0 - d0 * x2 * x2) / det;
    // Not a maximum (or a degenerate fit: NaN).
    if a.is_nan() || a >= 0.0 {
        return h1;
    }
    let xv = -b / (2.0 * a);
    if xv < 0.5 * x0 || xv > 0.5 * x2 {
        return h1;
    }
    h1 - b * b / (4.0 * a)
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: RibParams = RibParams {
        prominence_mm: 0.3,
        window_mm: 3.0,
        max_step_mm: 0.5,
    };

    #[test]
    fn parabola_vertex_is_exact_for_a_parabola() {
        let f = |x: f64| -2.0 * (x - 0.07) * (x - 0.07) + 1.5;
        let v = parabola_peak((-0.2, f(-0.2)), f(0.0), (0.25, f(0.25)));
        assert!((v - 1.5).abs() < 1e-12, "{v}");
    }

    #[test]
    fn finds_the_crests_of_a_sine_mat_and_nothing_on_a_flat_one() {
        // Ribs 3 mm apart, 1.4 mm high, sampled every 0.2 mm.
        let ribs: Vec<(f64, f64)> = (0..300)
            .map(|i| {
                let s = 0.2 * i as f64;
                (s, 0.7 * (std::f64::consts::TAU * s / 3.0).cos())
            })
            .collect();
        let c = crests(&ribs, &P);
        assert_eq!(c.len(), 19, "{c:?}");
        for (i, v) in &c {
            assert!((v - 0.7).abs() < 0.01, "crest {i}: {v}");
        }
        let flat: Vec<(f64, f64)> = (0..300)
            .map(|i| (0.2 * i as f64, 0.05 * ((i * 7919) % 13) as f64 / 13.0))
            .collect();
        assert!(crests(&flat, &P).is_empty());
    }

    #[test]
    fn a_hole_is_no_crest() {
        let pts = [(0.0, -1.0), (0.2, 0.0), (2.0, -1.0)];
        assert!(crests(&pts, &P).is_empty());
    }
}
