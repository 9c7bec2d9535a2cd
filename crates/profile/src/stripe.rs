//! From per-column results to the stripe as the rest of weldscan takes it.

use nalgebra::Point2;

use crate::ColumnResult;

/// The stripe pixels `(u, v)` of the valid columns, in column order: `u` is
/// the column index (pixel centre), `v` the sub-pixel row; invalid columns
/// are left out.
///
/// ```
/// use weldscan_profile::{ColumnResult, ColumnStatus, stripe_pixels};
/// let mut out = [ColumnResult::default(); 3];
/// out[2] = ColumnResult { status: ColumnStatus::Valid, row: 7.25, ..Default::default() };
/// let px = stripe_pixels(&out);
/// assert_eq!(px.len(), 1);
/// assert_eq!((px[0].x, px[0].y), (2.0, 7.25));
/// ```
pub fn stripe_pixels(columns: &[ColumnResult]) -> Vec<Point2<f64>> {
    columns
        .iter()
        .enumerate()
        .filter(|(_, c)| c.is_valid())
        .map(|(u, c)| Point2::new(u as f64, c.row))
        .collect()
}

/// The stripe as one row per column, NaN where the column is invalid (the
/// input of the laser crate's per-column triangulation); `rows` is resized
/// to `columns.len()`.
///
/// ```
/// use weldscan_profile::{ColumnResult, ColumnStatus, stripe_rows};
/// let mut out = [ColumnResult::default(); 2];
/// out[0] = ColumnResult { status: ColumnStatus::Valid, row: 3.5, ..Default::default() };
/// let mut rows = Vec::new();
/// stripe_rows(&out, &mut rows);
/// assert_eq!(rows[0], 3.5);
/// assert!(rows[1].is_nan());
/// ```
pub fn stripe_rows(columns: &[ColumnResult], rows: &mut Vec<f64>) {
    rows.clear();
    rows.extend(columns.iter().map(|c| if c.is_valid() { c.row } else { f64::NAN }));
}
