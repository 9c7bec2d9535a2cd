//! The root region: the floor seen in a narrow gap, a U's rounded bottom.

use nalgebra::{Point2, Vector2};
use weldscan_geometry::{Line2, fit_line2_tls};

use super::circle::fit_circle;
use super::lines::{Project, angle_between, upward};
use super::{GrooveParams, Segment};

/// The floor in a single bevel's narrow gap (too few points for a piece):
/// the points between the flank's end and the square face, off both lines
/// and within `end_hole_mm` of the end's height, fitted by a line within
/// `flat_angle` of the plate top.
pub(super) fn narrow_gap_floor(
    points: &[Point2<f64>],
    flank: &Line2,
    end: Point2<f64>,
    face: &Line2,
    top: &Line2,
    params: &GrooveParams,
) -> Option<Line2> {
    let up = upward(top);
    let b = face.project(&end);
    let (s0, s1) = (end.x.min(b.x), end.x.max(b.x));
    let pts: Vec<Point2<f64>> = points
        .iter()
        .copied()
        .filter(|p| {
            p.x > s0
                && p.x < s1
                && flank.signed_distance(p).abs() > params.line_threshold_mm
                && face.signed_distance(p).abs() > params.line_threshold_mm
                && (p - end).dot(&up).abs() <= params.end_hole_mm
        })
        .collect();
    flat_floor(&pts, top, params)
}

/// The line through floor points: at least three, RMS within the line
/// threshold, within `flat_angle` of the plate top `top`.
pub(super) fn flat_floor(pts: &[Point2<f64>], top: &Line2, params: &GrooveParams) -> Option<Line2> {
    if pts.len() < 3 {
        return None;
    }
    let line = fit_line2_tls(pts).ok()?;
    let rms = (pts.iter().map(|p| line.signed_distance(p).powi(2)).sum::<f64>() / pts.len() as f64).sqrt();
    (rms <= params.line_threshold_mm && angle_between(&line, top) < params.flat_angle).then_some(line)
}

/// A rounded bottom between two flanks (a U): the points between the
/// flanks' lower ends and above where the flank lines cross, on a circle
/// (RMS within the line threshold) tangent to both flanks (within a tenth
/// of its radius, at least twice the threshold) whose lowest point lies
/// above the crossing by twice the threshold. Its flattest part may form a
/// piece of its own; that is then no floor seen through a gap.
pub(super) fn u_bottom(
    points: &[Point2<f64>],
    left: &Segment,
    right: &Segment,
    flank_l: &Line2,
    flank_r: &Line2,
    up: Vector2<f64>,
    params: &GrooveParams,
) -> Option<(Point2<f64>, f64)> {
    let apex = flank_l.intersection(flank_r)?;
    let (from, to) = (left.s_range().1, right.s_range().0);
    let inner: Vec<Point2<f64>> = points
        .iter()
        .copied()
        .filter(|p| p.x > from && p.x < to && (p - apex).dot(&up) > params.line_threshold_mm)
        .collect();
    let (c, r, rms) = fit_circle(&inner)?;
    let tangent = |f: &Line2| (f.signed_distance(&c).abs() - r).abs() <= (0.1 * r).max(2.0 * params.line_threshold_mm);
    let rounded = (c - up * r - apex).dot(&up) > 2.0 * params.line_threshold_mm;
    (inner.len() >= params.min_segment_points
        && rms <= params.line_threshold_mm
        && tangent(flank_l)
        && tangent(flank_r)
        && rounded)
        .then_some((c, r))
}
