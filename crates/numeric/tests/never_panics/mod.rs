//! No argument values make the public functions panic (issue #17): NaN,
//! infinite, zero, negative and huge numbers, empty and mismatched sizes.

use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use weldscan_numeric::*;
use weldscan_testkit::wild;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn statistics_never_panic(mut values in prop::collection::vec(wild(), 0..12)) {
        let m = median(&mut values.clone());
        prop_assert_eq!(m.is_none(), values.is_empty());
        let _ = robust_sigma(&mut values);
    }

    /// Residual functions whose length changes, or that return NaN, and any
    /// step and parameter count.
    #[test]
    fn jacobians_never_panic(
        n in 0usize..5,
        h in wild(),
        lengths in prop::collection::vec(0usize..4, 10),
        values in prop::collection::vec(wild(), 4),
    ) {
        let mut calls = 0;
        let _ = central_difference_jacobian(n, h, |_, d, out| {
            out.clear();
            out.extend(values.iter().take(lengths[calls % lengths.len()]).map(|v| v + d));
            calls += 1;
        });
        let p: Vec<f64> = values.iter().take(n).copied().collect();
        let _ = jacobian_of(&p, h, |q| q.to_vec());
    }

    /// Mismatched and non-square systems, NaN entries, any damping.
    #[test]
    fn marquardt_step_never_panics(
        (rows, cols, len) in (0usize..4, 0usize..4, 0usize..4),
        entries in prop::collection::vec(wild(), 16),
        lambda in wild(),
    ) {
        let jtj = DMatrix::from_fn(rows, cols, |i, j| entries[i * 4 + j]);
        let jtr = DVector::from_fn(len, |i, _| entries[i]);
        let _ = marquardt_step(&jtj, &jtr, lambda);
    }

    #[test]
    fn damping_never_panics(
        lambda in wild(),
        floor in wild(),
        tries in 0usize..6,
        outcomes in prop::collection::vec(0u8..3, 6),
    ) {
        let mut d = Damping::new(lambda, floor, tries);
        let mut k = 0;
        let _ = d.step(|_| {
            k += 1;
            match outcomes[(k - 1) % outcomes.len()] {
                0 => Trial::Singular,
                1 => Trial::Worse,
                _ => Trial::Better(()),
            }
        });
        let _ = d.lambda();
    }
}
