//! The root region: the floor seen in a narrow gap, a U's rounded bottom.

use nalgebra::{Point2, Unit, Vector2};
use weldscan_geometry::{Line2, fit_line2_tls, median};

use super::circle::fit_circle;
use super::lines::{Project, along_s, angle_between, upward};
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

/// A flank's walked end `end` moved down its line to where the floor
/// seen through the gap begins on its side, when the walk stopped higher
/// (a hole in the flank, a steep flank's samples far apart along it). The
/// floor: the samples between `end` and the other flank's end `other`
/// (along `s`) within twice the line threshold of the lowest of them,
/// flat (`flat_floor`); its outermost sample towards the flank stands
/// beside the root face, which lies within the next sample spacing (half
/// of it on average). The flank line there is the end when it lies lower
/// than `end` by more than the line threshold (the floor's edge places
/// the root face to a column; a steep flank's walk, to a step of a
/// millimetre and more along it, and its last sample may be missed),
/// above the floor by at most `max_root_face_mm` (a root face's height:
/// a table far below, seen through a hole, is no root face's foot), and
/// nothing is seen between the two off the flank line but on the floor.
pub(super) fn end_at_floor_edge(
    points: &[Point2<f64>],
    flank: &Line2,
    end: Point2<f64>,
    other: Point2<f64>,
    top: &Line2,
    params: &GrooveParams,
) -> Option<Point2<f64>> {
    let thr = params.line_threshold_mm;
    let up = upward(top);
    let h = |p: &Point2<f64>| up.dot(&p.coords);
    let (s0, s1) = (end.x.min(other.x), end.x.max(other.x));
    let low = h(&end).min(h(&other)) - thr;
    let below: Vec<Point2<f64>> = points
        .iter()
        .copied()
        .filter(|p| p.x > s0 && p.x < s1 && h(p) < low)
        .collect();
    let lowest = below.iter().map(h).fold(f64::INFINITY, f64::min);
    let band: Vec<Point2<f64>> = below.iter().copied().filter(|p| h(p) < lowest + 2.0 * thr).collect();
    let floor = flat_floor(&band, top, params)?;
    let on: Vec<Point2<f64>> = below
        .iter()
        .copied()
        .filter(|p| floor.signed_distance(p).abs() <= thr)
        .collect();
    let left = end.x < other.x;
    let edge = on
        .iter()
        .copied()
        .reduce(|a, b| if (b.x < a.x) == left { b } else { a })?;
    let mut xs: Vec<f64> = on.iter().map(|p| p.x).collect();
    xs.sort_by(f64::total_cmp);
    let mut gaps: Vec<f64> = xs.windows(2).map(|w| w[1] - w[0]).collect();
    let spacing = median(&mut gaps)?;
    let along = along_s(top);
    let at = edge + along * (if left { -0.5 } else { 0.5 } * spacing);
    let across = Line2 {
        normal: Unit::new_normalize(along),
        distance: along.dot(&at.coords),
    };
    let candidate = flank.intersection(&across)?;
    let level = h(&floor.project(&at));
    let rise = h(&candidate) - level;
    let between = |p: &Point2<f64>| p.x > end.x.min(candidate.x) && p.x < end.x.max(candidate.x);
    let clear = points
        .iter()
        .filter(|p| between(p))
        .all(|p| flank.signed_distance(p).abs() <= thr || floor.signed_distance(p).abs() <= thr);
    (h(&candidate) < h(&end) - thr && rise >= -thr && rise <= params.max_root_face_mm && clear).then_some(candidate)
}

/// Whether the columns between two flank ends `a` and `b` (`a` the
/// lower `s`) went unseen: the samples nearest the ends on either side lie
/// farther apart along `s` than one and a half times the `s` spacing of
/// the samples next to them (a column missed, as a flank walk's step over
/// missed samples in `flank_end`). The rays of
/// those columns passed between the flanks into a gap (a narrow root gap
/// over a hole or over root faces not seen); the flanks of a V without a
/// gap meet, and their columns run on from one flank to the other.
pub(super) fn columns_missed_between(points: &[Point2<f64>], a: Point2<f64>, b: Point2<f64>) -> bool {
    let mut left: Vec<f64> = points.iter().map(|p| p.x).filter(|&x| x <= a.x).collect();
    let mut right: Vec<f64> = points.iter().map(|p| p.x).filter(|&x| x >= b.x).collect();
    left.sort_by(|p, q| q.total_cmp(p));
    right.sort_by(f64::total_cmp);
    let (Some(&xl), Some(&xr)) = (left.first(), right.first()) else {
        return false;
    };
    let mut steps: Vec<f64> = left
        .windows(2)
        .take(5)
        .chain(right.windows(2).take(5))
        .map(|w| (w[1] - w[0]).abs())
        .collect();
    median(&mut steps).is_some_and(|ds| ds > 0.0 && xr - xl > 1.5 * ds)
}

/// Whether `inside`, the samples between two flank ends, show a root gap
/// however narrow: one at least lies lower than the flank lines' crossing
/// by more than the line threshold and off both lines by more than it
/// (the floor, a root face or the support seen through the gap), and
/// each of the others lies on a flank line (a flank's samples past its
/// walked end) or lower than the crossing by more than the threshold. A
/// closed root shows nothing below its flanks' crossing: its flanks
/// (a V's, or a Y's and an X's down to their touching root faces) meet
/// there, and every ray between them comes back from one of them.
/// `up`: the plate top's upward normal.
pub(super) fn seen_below_crossing(
    inside: &[Point2<f64>],
    (flank_l, flank_r): (&Line2, &Line2),
    up: Vector2<f64>,
    params: &GrooveParams,
) -> bool {
    let thr = params.line_threshold_mm;
    let Some(crossing) = flank_l.intersection(flank_r) else {
        return false;
    };
    let below = |p: &Point2<f64>| up.dot(&(p - crossing)) < -thr;
    let on_flank = |p: &Point2<f64>| flank_l.signed_distance(p).abs() <= thr || flank_r.signed_distance(p).abs() <= thr;
    inside.iter().any(|p| below(p) && !on_flank(p)) && inside.iter().all(|p| below(p) || on_flank(p))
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

/// Two flanks' lower ends `(a, b)` (left, right) put at one level where
/// the higher one stopped over a hole. Both plates rest on one support
/// and their root faces are alike (ISO 9692-1), so both flanks end at one
/// height; a steep flank seen from above misses samples, most often
/// near the root, and its last sample seen lies above its end. An end
/// higher than the other by more than the line threshold, the hi-lo
/// `hilo` and its flank's sample spacing (`spacings`: left, right) is
/// moved down its flank line to the other's level, when nothing is seen
/// between the two (along `s`) off its flank line (a sample seen there
/// shows what stops the flank: a root face, a fill, the floor seen
/// through the gap beside it), the flank lines cross below that level
/// and the ends stay apart. `up`: the plate top's upward normal.
pub(super) fn ends_at_one_level(
    points: &[Point2<f64>],
    (flank_l, flank_r): (&Line2, &Line2),
    (a, b): (Point2<f64>, Point2<f64>),
    up: Vector2<f64>,
    hilo: f64,
    spacings: (f64, f64),
    params: &GrooveParams,
) -> (Point2<f64>, Point2<f64>) {
    let thr = params.line_threshold_mm;
    let h = |p: &Point2<f64>| up.dot(&p.coords);
    let left_higher = h(&a) > h(&b);
    let (high, low, flank, spacing) = match left_higher {
        true => (a, b, flank_l, spacings.0),
        false => (b, a, flank_r, spacings.1),
    };
    if h(&high) - h(&low) <= thr + hilo.abs() + spacing {
        return (a, b);
    }
    let level = Line2 {
        normal: Unit::new_normalize(up),
        distance: h(&low),
    };
    let Some(q) = flank.intersection(&level) else {
        return (a, b);
    };
    let crosses_below = flank_l.intersection(flank_r).is_none_or(|c| h(&c) < h(&low));
    let (s0, s1) = (high.x.min(q.x), high.x.max(q.x));
    let clear = points
        .iter()
        .all(|p| p.x <= s0 || p.x >= s1 || flank.signed_distance(p).abs() <= thr);
    let moved = if left_higher { (q, b) } else { (a, q) };
    // (`up` points to growing `h`: its turn clockwise to growing `s`.)
    let apart = (moved.1 - moved.0).dot(&Vector2::new(up.y, -up.x)) > 0.0;
    match crosses_below && clear && apart {
        true => moved,
        false => (a, b),
    }
}

/// Two flanks' ends moved to the floor's edge (`end_at_floor_edge`;
/// `None`: not moved) kept where they lie at one level with the other
/// flank's end (its floor's edge, else its walked end `a` or `b`, each
/// with its walk's step): both plates' root faces are alike (ISO 9692-1),
/// so an edge lower than the other end by more than the line threshold,
/// the longer step and the hi-lo `hilo` is no root face's foot (an X's
/// flank line runs on past its root face down to the table seen through
/// the gap, which lies within a root face's height of it). `up`: the
/// plate top's upward normal.
pub(super) fn floor_edges_at_one_level(
    (edge_l, edge_r): (Option<Point2<f64>>, Option<Point2<f64>>),
    (a, b): ((Point2<f64>, f64), (Point2<f64>, f64)),
    up: Vector2<f64>,
    hilo: f64,
    params: &GrooveParams,
) -> (Option<Point2<f64>>, Option<Point2<f64>>) {
    let h = |p: &Point2<f64>| up.dot(&p.coords);
    let slack = params.line_threshold_mm + a.1.max(b.1) + hilo.abs();
    let (end_l, end_r) = (edge_l.unwrap_or(a.0), edge_r.unwrap_or(b.0));
    (
        edge_l.filter(|e| h(e) >= h(&end_r) - slack),
        edge_r.filter(|e| h(e) >= h(&end_l) - slack),
    )
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point2, Vector2};

    use super::floor_edges_at_one_level;
    use crate::GrooveParams;

    /// An X (sweep seed 1000096, snap 0): the left flank's walk ends at its
    /// root face's top (h −497.7), the right one's at h −497.8; the left
    /// flank line run on meets the table seen through the gap (h −505.2)
    /// 1 mm above it, 6.4 mm below the right end (steps 1 and 0.6 mm, hi-lo
    /// 1.4 mm). That edge is dropped (before, the left end was put there:
    /// depth 3 mm too deep).
    #[test]
    fn an_x_flank_end_is_not_moved_below_the_other_ones_level() {
        let params = GrooveParams::default();
        let (a, b) = ((Point2::new(-3.67, -497.66), 0.97), (Point2::new(0.04, -497.83), 0.60));
        let edge = Point2::new(-1.64, -504.14);
        let up = Vector2::new(0.0, 1.0);
        assert_eq!(
            floor_edges_at_one_level((Some(edge), None), (a, b), up, 1.42, &params),
            (None, None)
        );
    }

    /// A Y's two walks stopped near the plate tops over missed samples,
    /// both moved down to the floor's edges at their root faces' tops (0.3
    /// mm apart): both are kept. One moved alone to 0.4 mm below the
    /// other's walked end is kept too.
    #[test]
    fn floor_edges_at_one_level_are_kept() {
        let params = GrooveParams::default();
        let (a, b) = ((Point2::new(-11.9, -493.8), 0.7), (Point2::new(8.2, -493.6), 2.3));
        let edges = (Some(Point2::new(-3.0, -528.5)), Some(Point2::new(-0.8, -528.8)));
        let up = Vector2::new(0.0, 1.0);
        assert_eq!(floor_edges_at_one_level(edges, (a, b), up, 0.0, &params), edges);
        let (a, b) = ((Point2::new(-3.66, -512.8), 1.37), (Point2::new(-0.1, -512.8), 1.4));
        let edge = Some(Point2::new(-3.56, -513.2));
        assert_eq!(
            floor_edges_at_one_level((edge, None), (a, b), up, 0.0, &params),
            (edge, None)
        );
    }
}
