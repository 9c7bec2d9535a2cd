//! Saturated and flat-topped stripes: every method but MAX (first maximum)
//! reports the centre of the plateau.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan_profile::*;

use super::{METHODS, one_column, pixel_integrated};

/// Errors (px) of `method` on `draws` columns of a Gaussian beam of width
/// `sigma` and peak `amp` clipped at 255 (8-bit saturation), at random
/// sub-pixel centres; returns (median |error|, max |error|, valid).
fn clipped_errors(method: Method, sigma: f64, amp: f64, draws: usize, seed: u64) -> (f64, f64, usize) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut errs = Vec::new();
    for _ in 0..draws {
        let centre = rng.random_range(30.0..50.0);
        let col: Vec<u8> = (0..80)
            .map(|v| {
                (10.0 + pixel_integrated(v as f64, centre, sigma, amp))
                    .round()
                    .min(255.0) as u8
            })
            .collect();
        let r = one_column(
            &col,
            ProfileParams {
                method,
                threshold: 40,
                ..Default::default()
            },
        );
        if r.is_valid() {
            errs.push((r.row - centre).abs());
        }
    }
    let valid = errs.len();
    errs.sort_by(f64::total_cmp);
    let median = errs.get(valid / 2).copied().unwrap_or(f64::NAN);
    (median, errs.last().copied().unwrap_or(f64::NAN), valid)
}

/// A flat-topped stripe: `len` rows at `level` from row `start`, no shoulders.
fn flat(start: usize, len: usize, level: u8) -> Vec<u8> {
    let mut col = vec![5u8; 100];
    col[start..start + len].fill(level);
    col
}

/// Largest |error| (px) each method may show on the clipped beams of
/// [`clipped_stripes_give_the_plateau_centre`]: the measured figure (README
/// of the crate docs) plus a margin of about 10 %.
fn clipped_limit(name: &str) -> f64 {
    match name {
        "MAX" => f64::INFINITY, // the first maximum, by definition
        "MAX plateau centre" | "3-point log-parabola" => 0.40,
        _ => 0.07,
    }
}

#[test]
fn clipped_stripes_give_the_plateau_centre() {
    for (name, method) in METHODS {
        let params = ProfileParams {
            method,
            threshold: 40,
            ..Default::default()
        };
        let r = one_column(&flat(20, 30, 255), params);
        if name != "MAX" {
            assert!(
                r.is_valid() && (r.row - 34.5).abs() < 1e-9,
                "{name}: flat 30 rows at {}",
                r.row
            );
        }
        let (median, max, valid) = clipped_errors(method, 3.0, 800.0, 200, 7);
        println!("clipped σ 3, peak 800 DN, 200 draws: {name}: median |error| {median:.4} px, max {max:.4} px");
        assert_eq!(valid, 200, "{name}");
        assert!(max <= clipped_limit(name), "{name}: max |error| {max} px");
    }
}

/// Regression: the 3-point log-parabola on a 3-row plateau reported the
/// first plateau pixel + 0.5.
#[test]
fn three_point_on_a_three_row_plateau() {
    let mut col = vec![5u8; 30];
    col[9..14].copy_from_slice(&[120, 255, 255, 255, 120]);
    let r = one_column(
        &col,
        ProfileParams {
            method: Method::GaussianThreePoint,
            threshold: 40,
            ..Default::default()
        },
    );
    assert!(r.is_valid());
    assert_eq!(r.row, 11.0);
}

/// Regression: `max_width` below `min_width` blamed `min_width`.
#[test]
fn max_width_below_min_width_blames_max_width() {
    let e = ProfileExtractor::new(ProfileParams {
        max_width: 0,
        ..Default::default()
    })
    .unwrap_err();
    assert!(
        matches!(e, ProfileError::InvalidParameter { name: "max_width", .. }),
        "{e}"
    );
}
