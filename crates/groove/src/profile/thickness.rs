//! Plate thickness: the support beside the plates, flat or ribbed.

use nalgebra::{Point2, Vector2};
use weldscan_geometry::{fit_line2_tls, median};

use super::lines::{Project, mean_height};
use super::pairing::Pair;
use super::{GrooveParams, Segment};
use crate::ribs::{RibParams, crests};

/// The support beside a plate (pieces `range`, points on the `outside` of
/// the tops): a plate on a ribbed table rests on the rib crests, which form
/// no piece of their own. The points within `support_band_mm` above the
/// flat pieces lower than the tops by `top_band_mm` are searched for crests:
/// the crests' centroid at the median crest height, or the pieces' centroid
/// on a flat support (fewer than two crests).
pub(super) fn support_beside(
    points: &[Point2<f64>],
    segments: &[Segment],
    pair: &Pair,
    range: std::ops::Range<usize>,
    tops_h: f64,
    outside: &dyn Fn(f64) -> bool,
    params: &GrooveParams,
) -> Option<Point2<f64>> {
    let below = tops_h - params.top_band_mm;
    let piece_points: Vec<Point2<f64>> = range
        .filter(|&k| pair.flat[k] && mean_height(&segments[k]) < below)
        .flat_map(|k| segments[k].points.iter().copied())
        .collect();
    if piece_points.is_empty() {
        return None;
    }
    let line = fit_line2_tls(&piece_points).ok()?;
    let up = if line.normal.y >= 0.0 { 1.0 } else { -1.0 };
    let mut band: Vec<(Point2<f64>, f64)> = points
        .iter()
        .filter_map(|p| {
            let d = up * line.signed_distance(p);
            (outside(p.x) && d >= -params.line_threshold_mm && d <= params.support_band_mm).then_some((*p, d))
        })
        .collect();
    band.sort_by(|a, b| a.0.x.total_cmp(&b.0.x));
    let samples: Vec<(f64, f64)> = band.iter().map(|(p, d)| (p.x, *d)).collect();
    let found = crests(
        &samples,
        &RibParams::new(params.rib_prominence_mm, params.rib_window_mm),
    );
    if found.len() < 2 {
        return Some(Point2::from(
            piece_points.iter().fold(Vector2::zeros(), |a, p| a + p.coords) / piece_points.len() as f64,
        ));
    }
    let mut heights: Vec<f64> = found.iter().map(|&(_, v)| v).collect();
    let crest = median(&mut heights)?;
    let mean = found.iter().fold(Vector2::zeros(), |a, &(i, _)| a + band[i].0.coords) / found.len() as f64;
    Some(line.project(&Point2::from(mean)) + line.normal.into_inner() * (up * crest))
}
