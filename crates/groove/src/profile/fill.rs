//! A partly filled groove: the surface of earlier passes or tack welds
//! between the flanks, and the area still open above it.

use nalgebra::{Point2, Vector2};
use weldscan_geometry::Line2;

use super::derive::{Derived, Lines};
use super::lines::{Project, height_above};
use super::{GrooveMeasurement, GrooveParams};

/// The fill surface of a partly filled groove (earlier passes, a tack):
/// what the weld-pass planner builds on. Points in the profile's frame:
/// `(s, h)` from [`measure_profile`](crate::measure_profile), the
/// cross-section's `(across, up)` in the reports of
/// [`measure_scan`](crate::measure_scan).
#[derive(Debug, Clone, PartialEq)]
pub struct FillSurface {
    /// The surface left to right: where it meets the left flank, the
    /// profile's samples on it, where it meets the right flank (a single
    /// bevel's square face). Straight between the samples.
    pub points: Vec<Point2<f64>>,
    /// Area (mm²) still open: between the edge chord, the flanks and the
    /// surface.
    pub remaining_area: f64,
    /// Depth of the surface below the left plate top at the groove's
    /// centre line (mm; measured along the top's normal).
    pub depth: f64,
}

impl GrooveMeasurement {
    /// The fill surface of a partly filled groove; `None` when the groove
    /// is empty.
    ///
    /// ```
    /// use nalgebra::Point2;
    /// use weldscan_groove::{measure_profile, GrooveParams};
    /// // A 90° V 10 mm deep, filled flat 6 mm deep (4 mm above its root).
    /// let profile: Vec<Point2<f64>> = (0..=400)
    ///     .map(|i| -40.0 + 0.2 * i as f64)
    ///     .map(|s: f64| Point2::new(s, if s.abs() < 10.0 { (-10.0 + s.abs()).max(-6.0) } else { 0.0 }))
    ///     .collect();
    /// let m = measure_profile(&profile, &GrooveParams::default())?;
    /// let fill = m.fill_surface().unwrap();
    /// assert!((fill.depth - 6.0).abs() < 1e-6);
    /// // open: the trapezoid between the 20 mm chord and the 8 mm surface
    /// assert!((m.remaining_area_mm2() - 84.0).abs() < 1e-6);
    /// assert!((m.area - 100.0).abs() < 1e-6);
    /// # Ok::<(), weldscan_groove::GrooveError>(())
    /// ```
    pub fn fill_surface(&self) -> Option<&FillSurface> {
        self.fill.as_ref()
    }

    /// Area still open (mm²): above the fill surface when there is one,
    /// else the groove's [`area`](Self::area).
    pub fn remaining_area_mm2(&self) -> f64 {
        self.fill.as_ref().map_or(self.area, |f| f.remaining_area)
    }
}

/// The fill surface between the flanks, if any: the profile's points
/// inside the opening (on the groove's side of both flank lines and below
/// the edge chord, each by more than `line_threshold_mm`; off a U's bottom
/// arc by more) that reach from within `end_hole_mm` of one flank line to
/// within it of the other, at least `min_segment_points` of them. The
/// floor seen through a root gap (flank ends at most `max_root_gap_mm`
/// apart, the floor at or below them) is the groove's bottom, not a fill.
/// `ends` are the flanks' lower ends as walked (a square face's end is the
/// other flank's end projected onto it).
pub(super) fn fill_surface(
    points: &[Point2<f64>],
    lines: &Lines,
    d: &Derived,
    ends: (Option<Point2<f64>>, Option<Point2<f64>>),
    up: Vector2<f64>,
    params: &GrooveParams,
) -> Option<FillSurface> {
    let thr = params.line_threshold_mm;
    let chord = Line2::through(&d.left_edge, &d.right_edge).ok()?;
    let inside = Point2::from((d.left_edge.coords + d.right_edge.coords + d.root.coords) / 3.0);
    // Each line with the inside's signed distance to it, taken once.
    let side = |l: Line2| (l, l.signed_distance(&inside));
    let (flank_l, flank_r, chord) = (side(lines.flank_l), side(lines.flank_r), side(chord));
    let within = |(l, b): &(Line2, f64), p: &Point2<f64>| {
        let a = l.signed_distance(p);
        a * b > 0.0 && a.abs() > thr
    };
    let ends = match ends {
        (Some(a), Some(b)) => Some((a, b)),
        (Some(a), None) => Some((a, lines.flank_r.project(&a))),
        (None, Some(b)) => Some((lines.flank_l.project(&b), b)),
        (None, None) => None,
    };
    let gap_floor = ends
        .filter(|(a, b)| (b - a).dot(&lines.top_l.direction()).abs() <= params.max_root_gap_mm)
        .map(|(a, b)| a.coords.dot(&up).max(b.coords.dot(&up)) + thr);
    // A plain loop: the test is inlined (as a filter's closure it was a
    // call per point).
    let mut fill: Vec<Point2<f64>> = Vec::new();
    for p in points {
        if within(&flank_l, p)
            && within(&flank_r, p)
            && within(&chord, p)
            && gap_floor.is_none_or(|h| p.coords.dot(&up) > h)
            && lines.bottom.is_none_or(|(c, r)| ((p - c).norm() - r).abs() > thr)
        {
            fill.push(*p);
        }
    }
    if fill.len() < params.min_segment_points {
        return None;
    }
    fill.sort_by(|a, b| a.x.total_cmp(&b.x));
    let (first, last) = (fill[0], fill[fill.len() - 1]);
    if lines.flank_l.signed_distance(&first).abs() > params.end_hole_mm
        || lines.flank_r.signed_distance(&last).abs() > params.end_hole_mm
    {
        return None;
    }
    // Where the surface meets each flank: along the plate top from the
    // outermost sample.
    let across = |p: &Point2<f64>| Line2 {
        normal: lines.top_l.normal,
        distance: lines.top_l.normal.dot(&p.coords),
    };
    let meet_l = lines.flank_l.intersection(&across(&first))?;
    let meet_r = lines.flank_r.intersection(&across(&last))?;
    let mut surface = vec![meet_l];
    surface.extend(fill);
    surface.push(meet_r);
    let mut poly = vec![d.left_edge];
    poly.extend(surface.iter().copied());
    poly.push(d.right_edge);
    let n = poly.len();
    let remaining_area = 0.5
        * (0..n)
            .map(|i| poly[i].coords.perp(&poly[(i + 1) % n].coords))
            .sum::<f64>()
            .abs();
    let centre = nalgebra::center(&d.left_edge, &d.right_edge);
    let depth = lines
        .top_l
        .signed_distance(&at_centre(&surface, &lines.top_l, centre))
        .abs();
    Some(FillSurface {
        points: surface,
        remaining_area,
        depth,
    })
}

/// The polyline's point on the normal of `top` through `centre` (the
/// polyline crosses it once: it runs from one flank to the other), or
/// its end nearest that normal when it does not cross it (a root pass in
/// a deep single bevel lies beside the centre line, under the flank).
fn at_centre(poly: &[Point2<f64>], top: &Line2, centre: Point2<f64>) -> Point2<f64> {
    let dir = top.direction();
    let t = |p: &Point2<f64>| (p - centre).dot(&dir);
    poly.windows(2)
        .find_map(|w| {
            let (a, b) = (t(&w[0]), t(&w[1]));
            (a * b <= 0.0 && a != b).then(|| w[0] + (w[1] - w[0]) * (a / (a - b)))
        })
        .unwrap_or_else(|| {
            let (first, last) = (poly[0], poly[poly.len() - 1]);
            if t(&first).abs() <= t(&last).abs() { first } else { last }
        })
}

/// The samples of `points` between `end` and the face `face` (nearer the
/// face than `end` on its side), those within `line_threshold_mm` of the
/// plate top the face stands under (`face_top`) left out: that top's own
/// samples beyond its piece's end, where the face is put.
pub(super) fn toward_face<'a>(
    points: &'a [Point2<f64>],
    end: Point2<f64>,
    (face, face_top): (&'a Line2, &'a Line2),
    params: &'a GrooveParams,
) -> impl Iterator<Item = Point2<f64>> + 'a {
    let toward = face.signed_distance(&end);
    points.iter().copied().filter(move |p| {
        let d = face.signed_distance(p);
        d * toward > 0.0 && d.abs() < toward.abs() && face_top.signed_distance(p).abs() > params.line_threshold_mm
    })
}

/// Whether a fill surface joins a single bevel's flank to its square face:
/// the samples from the flank's lower end `end` to the face (`face`, and
/// the plate top it stands under, `face_top`; in `s`) leave no hole wider
/// than `end_hole_mm`, stay below the plate top `top` by more than
/// `top_band_mm`, and the last of them lies within `end_hole_mm` of the
/// face. A partly filled bevel's flank ends on the fill, not at the root.
/// Samples within `line_threshold_mm` of the face's top are that top's
/// own, left out of its piece at the edge (the face is put at the piece's
/// end): no fill. A sample that rises from the one before it (towards
/// the face) by more than the line threshold and more than its step
/// across (steeper than 45°, more wall than fill), off the face's line by
/// more than the threshold, stands on a wall over the fill: the fill
/// meets that wall (a U's), not a square face.
pub(super) fn fill_reaches_face(
    points: &[Point2<f64>],
    end: Point2<f64>,
    (face, face_top): (&Line2, &Line2),
    top: &Line2,
    params: &GrooveParams,
) -> bool {
    let mut between: Vec<Point2<f64>> = toward_face(points, end, (face, face_top), params).collect();
    if between.len() < params.min_wall_points {
        return false;
    }
    between.sort_by(|a, b| (face.signed_distance(b).abs()).total_cmp(&face.signed_distance(a).abs()));
    let below = |p: &Point2<f64>| height_above(top, p) < -params.top_band_mm;
    let joined = std::iter::once(end)
        .chain(between.iter().copied())
        .collect::<Vec<_>>()
        .windows(2)
        .all(|w| (w[1].x - w[0].x).abs() <= params.end_hole_mm);
    // A wall standing over the fill (seen at a sample or two below its
    // edge), not the square face.
    let wall = between.windows(2).any(|w| {
        let run = (face.signed_distance(&w[0]).abs() - face.signed_distance(&w[1]).abs()).abs();
        let rise = (w[1] - w[0]).dot(&top.normal) * top.normal.y.signum();
        rise > params.line_threshold_mm.max(run) && face.signed_distance(&w[1]).abs() > params.line_threshold_mm
    });
    joined
        && !wall
        && between.iter().all(below)
        && between
            .last()
            .is_some_and(|p| face.signed_distance(p).abs() <= params.end_hole_mm)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A partly filled single bevel: its flank ends at (−10, −20) on a fill
    /// reaching to 0.6 mm from the square face, put half a sample spacing
    /// before the right top's piece (s −1.5); two of that top's samples,
    /// at its level, lie beyond the piece's start (the line search left
    /// them out). They are the top's own, not the fill's: the fill reaches
    /// the face (before, they stood between the end and the face above the
    /// band and the flank was taken for one not reaching the face).
    #[test]
    fn the_face_tops_own_samples_beyond_its_piece_are_no_fill() {
        let params = GrooveParams::default();
        let horizontal = |h: f64| Line2::from_point_direction(&Point2::new(0.0, h), &Vector2::new(1.0, 0.0)).unwrap();
        let face = Line2::from_point_direction(&Point2::new(-1.5, 0.0), &Vector2::new(0.0, 1.0)).unwrap();
        let mut points: Vec<Point2<f64>> = (0..42).map(|k| Point2::new(-10.0 + 0.19 * k as f64, -20.0)).collect();
        points.extend([Point2::new(-1.9, 0.5), Point2::new(-1.71, 0.5)]);
        let end = Point2::new(-10.1, -20.0);
        assert!(fill_reaches_face(
            &points,
            end,
            (&face, &horizontal(0.5)),
            &horizontal(0.0),
            &params
        ));
    }
}
