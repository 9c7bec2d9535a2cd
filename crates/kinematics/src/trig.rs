//! `sin` and `cos` together for joint angles: Cody-Waite reduction by π/2
//! and Taylor polynomials on [−π/4, π/4] (evaluated by Estrin's scheme),
//! within a few ulp of the standard library's and inlined into the
//! forward kinematics (six per call).

/// π/2 in three parts of 33, 33 and 53 significant bits: `k · PIO2_1` and
/// `k · PIO2_2` are exact for `|k| < 2²⁰`.
const PIO2_1: f64 = 1.5707963267341256;
const PIO2_2: f64 = 6.077100506303966e-11;
const PIO2_3: f64 = 2.0222662487959506e-21;
/// Beyond this the reduction is not exact: the standard library takes over.
const REDUCTION_LIMIT: f64 = 1.0e6;
/// 1.5 · 2⁵²: adding and subtracting it rounds to the nearest integer.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// `(sin x, cos x)`.
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() >= REDUCTION_LIMIT || x == 0.0 {
        // Beyond exact reduction, non-finite, or ±0 (keeps its sign).
        return x.sin_cos();
    }
    let k = (x * std::f64::consts::FRAC_2_PI + ROUND_MAGIC) - ROUND_MAGIC;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let (s, c) = kernel(r);
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// Taylor series of sin to r¹⁷ and cos to r¹⁶ for |r| ≤ π/4 (truncation
/// below 1e-17), in powers of z = r².
#[inline]
fn kernel(r: f64) -> (f64, f64) {
    const S: [f64; 8] = [
        -1.0 / 6.0,
        1.0 / 120.0,
        -1.0 / 5040.0,
        1.0 / 362_880.0,
        -1.0 / 39_916_800.0,
        1.0 / 6_227_020_800.0,
        -1.0 / 1_307_674_368_000.0,
        1.0 / 355_687_428_096_000.0,
    ];
    const C: [f64; 7] = [
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
        1.0 / 479_001_600.0,
        -1.0 / 87_178_291_200.0,
        1.0 / 20_922_789_888_000.0,
    ];
    let z = r * r;
    let (z2, z4) = (z * z, z * z * z * z);
    // Estrin: independent pairs, then pairs of pairs.
    let s = z * ((S[0] + z * S[1]) + z2 * (S[2] + z * S[3]) + z4 * ((S[4] + z * S[5]) + z2 * (S[6] + z * S[7])));
    let c = z2 * ((C[0] + z * C[1]) + z2 * (C[2] + z * C[3]) + z4 * ((C[4] + z * C[5]) + z2 * C[6]));
    (r + r * s, (1.0 - 0.5 * z) + c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn agrees_with_the_standard_library(x in -100.0..100.0f64) {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            prop_assert!((s - s0).abs() <= 4e-16 && (c - c0).abs() <= 4e-16, "{x}: {s} {s0} {c} {c0}");
        }
    }

    #[test]
    fn quadrant_boundaries_zero_and_the_fallback() {
        for k in -8..=8 {
            let x = k as f64 * std::f64::consts::FRAC_PI_2;
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            assert!((s - s0).abs() < 1e-15 && (c - c0).abs() < 1e-15, "{k}");
        }
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        assert_eq!(sin_cos(-0.0).0.to_bits(), (-0.0f64).to_bits());
        assert_eq!(sin_cos(3.0e7), 3.0e7f64.sin_cos());
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }
}
