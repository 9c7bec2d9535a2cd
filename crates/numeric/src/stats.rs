//! Order statistics.

/// The factor from the median absolute deviation to the standard deviation
/// of normally distributed values, `1 / Φ⁻¹(3/4) ≈ 1.4826`.
pub const MAD_TO_SIGMA: f64 = 1.482_602_218_505_602;

/// The median of `values`: the middle value for an odd count, the mean of
/// the two middle values for an even count; `None` when empty. Reorders
/// `values` (selection, O(n)). NaN is ordered by [`f64::total_cmp`]
/// (positive NaN above +∞), so a NaN among the values can be returned:
/// filter it out first when it may occur.
///
/// ```
/// use weldscan_numeric::median;
/// assert_eq!(median(&mut [3.0, -1.0, 7.0]), Some(3.0));
/// assert_eq!(median(&mut [3.0, -1.0, 7.0, 2.0]), Some(2.5));
/// assert_eq!(median(&mut []), None);
/// ```
pub fn median(values: &mut [f64]) -> Option<f64> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let (below, &mut upper, _) = values.select_nth_unstable_by(n / 2, f64::total_cmp);
    if n % 2 == 1 {
        return Some(upper);
    }
    // The lower middle value is the largest of the lower half.
    let lower = below.iter().copied().max_by(f64::total_cmp)?;
    Some(0.5 * (lower + upper))
}

/// Robust standard deviation: [`MAD_TO_SIGMA`] × the median absolute
/// deviation from the [`median`] (equal to σ for normal values, unmoved by
/// a minority of outliers); `None` when empty. Reorders `values` and leaves
/// the absolute deviations in it.
///
/// ```
/// // One wild value does not move it.
/// let s = weldscan_numeric::robust_sigma(&mut [1.0, 2.0, 3.0, 4.0, 1000.0]).unwrap();
/// assert!((s - 1.4826).abs() < 1e-4);
/// ```
pub fn robust_sigma(values: &mut [f64]) -> Option<f64> {
    let centre = median(values)?;
    for v in values.iter_mut() {
        *v = (*v - centre).abs();
    }
    Some(MAD_TO_SIGMA * median(values)?)
}
