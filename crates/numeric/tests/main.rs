//! Analytic and property tests of weldscan-numeric.

mod never_panics;

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use weldscan_numeric::*;

#[test]
fn jacobian_of_a_known_function_matches_the_analytic_one() {
    // r(p) = (p₀ p₁², exp(p₂), sin(p₀ + p₂)).
    let p = [0.7, -1.3, 0.4];
    let j = jacobian_of(&p, 1e-6, |q| vec![q[0] * q[1] * q[1], q[2].exp(), (q[0] + q[2]).sin()]).unwrap();
    let c = (p[0] + p[2]).cos();
    let exact = DMatrix::from_row_slice(
        3,
        3,
        &[p[1] * p[1], 2.0 * p[0] * p[1], 0.0, 0.0, 0.0, p[2].exp(), c, 0.0, c],
    );
    assert!((j - exact).abs().max() < 1e-8);
}

#[test]
fn jacobian_rejects_bad_input_with_typed_errors() {
    let f = |q: &[f64]| vec![q[0]];
    assert_eq!(jacobian_of(&[1.0], 0.0, f), Err(NumericError::BadStep { step: 0.0 }));
    assert!(matches!(
        jacobian_of(&[1.0], f64::NAN, f),
        Err(NumericError::BadStep { .. })
    ));
    assert_eq!(jacobian_of(&[], 1e-6, f), Err(NumericError::NoParameters));
    assert_eq!(
        jacobian_of(&[1.0, 2.0], 1e-6, |q| vec![0.0; if q[1] != 2.0 { 2 } else { 1 }]),
        Err(NumericError::ResidualLength {
            expected: 1,
            got: 2,
            parameter: 1
        })
    );
    assert_eq!(
        jacobian_of(&[1.0], 1e-6, |q| vec![0.0, q[0].ln() * f64::INFINITY]),
        Err(NumericError::NonFinite { parameter: 0, row: 1 })
    );
}

#[test]
fn marquardt_solves_a_linear_least_squares_problem_exactly_without_damping() {
    // r(p) = A p − b; the Gauss-Newton step from 0 is the least-squares solution.
    let a = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 1.0, 1.0, 1.0, 2.0, 1.0, 3.0]);
    let b = DVector::from_vec(vec![1.0, 3.0, 5.0, 7.0]);
    let jtj = a.transpose() * &a;
    let jtr = a.transpose() * (-&b);
    let step = marquardt_step(&jtj, &jtr, 0.0).unwrap();
    assert!((step[0] - 1.0).abs() < 1e-12 && (step[1] - 2.0).abs() < 1e-12);
    // A singular system is reported, not solved.
    let zero = DMatrix::<f64>::zeros(2, 2);
    assert!(marquardt_step(&(-jtj), &jtr, 0.0).is_none());
    assert!(marquardt_step(&zero, &DVector::zeros(2), 0.0).is_none());
}

#[test]
fn median_and_robust_sigma_by_hand() {
    assert_eq!(median(&mut [5.0]), Some(5.0));
    assert_eq!(median(&mut [5.0, 1.0]), Some(3.0));
    assert_eq!(median(&mut [2.0, 2.0, 9.0, -4.0, 2.0, 3.0]), Some(2.0));
    assert_eq!(median(&mut [f64::INFINITY, 1.0, 2.0]), Some(2.0));
    assert_eq!(robust_sigma(&mut []), None);
    // |x − 2.5| = (1.5, 0.5, 0.5, 1.5): MAD 1.
    let s = robust_sigma(&mut [1.0, 2.0, 3.0, 4.0]).unwrap();
    assert!((s - MAD_TO_SIGMA).abs() < 1e-15);
}

#[test]
fn robust_sigma_of_normal_samples_is_sigma() {
    // Normal quantiles at (i + ½)/n: their MAD is σ / MAD_TO_SIGMA.
    let n = 2001;
    let mut v: Vec<f64> = (0..n)
        .map(|i| 3.0 + 2.0 * inverse_normal((i as f64 + 0.5) / n as f64))
        .collect();
    let s = robust_sigma(&mut v).unwrap();
    assert!((s - 2.0).abs() < 2e-3, "{s}");
}

/// Φ⁻¹ by bisection on erf-free Φ (numerically integrated), enough for a test.
fn inverse_normal(q: f64) -> f64 {
    let cdf = |x: f64| {
        // Simpson integration of the density from −8 to x.
        let (a, n) = (-8.0, 2000);
        let h = (x - a) / n as f64;
        let f = |t: f64| (-0.5 * t * t).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let mut s = f(a) + f(x);
        for i in 1..n {
            s += f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    };
    let (mut lo, mut hi) = (-8.0, 8.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if cdf(mid) < q { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

proptest! {
    #[test]
    fn median_equals_the_sorted_definition(v in prop::collection::vec(-1e6f64..1e6, 1..60)) {
        let mut sorted = v.clone();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        let expected = if n % 2 == 1 { sorted[n / 2] } else { 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]) };
        let mut w = v.clone();
        prop_assert_eq!(median(&mut w), Some(expected));
        // Reordered, not changed.
        w.sort_by(f64::total_cmp);
        prop_assert_eq!(w, sorted);
    }

    #[test]
    fn median_is_shift_and_scale_equivariant(v in prop::collection::vec(-1e3f64..1e3, 1..40), a in -1e3f64..1e3, s in 0.1f64..10.0) {
        let m = median(&mut v.clone()).unwrap();
        let mut moved: Vec<f64> = v.iter().map(|x| a + s * x).collect();
        let mm = median(&mut moved).unwrap();
        prop_assert!((mm - (a + s * m)).abs() < 1e-9 * (1.0 + mm.abs()));
        let sigma = robust_sigma(&mut v.clone()).unwrap();
        let moved_sigma = robust_sigma(&mut v.iter().map(|x| a + s * x).collect::<Vec<_>>()).unwrap();
        prop_assert!(sigma >= 0.0 && (moved_sigma - s * sigma).abs() < 1e-9 * (1.0 + moved_sigma));
    }

    #[test]
    fn jacobian_of_a_linear_map_is_the_matrix(entries in prop::collection::vec(-10f64..10.0, 6), p in prop::collection::vec(-10f64..10.0, 3)) {
        let a = DMatrix::from_row_slice(2, 3, &entries);
        let j = jacobian_of(&p, 1e-3, |q| (&a * DVector::from_column_slice(q)).as_slice().to_vec()).unwrap();
        prop_assert!((j - &a).abs().max() < 1e-9);
    }

    #[test]
    fn jacobian_never_panics(n in 0usize..4, h in prop::num::f64::ANY, m in 0usize..4) {
        let _ = central_difference_jacobian(n, h, |k, d, out| {
            out.clear();
            out.extend((0..m + k).map(|i| d * i as f64));
        });
    }
}
