//! Grooves found by their root's shape rather than by a flank pair: a
//! rounded root (U: an arc on each side; J: an arc on one side, a square
//! face on the other); the square butt (I) is in `square.rs` and shares
//! [`around`]. Steep walls (5°–20° from the plate normal) are often not
//! seen from above at all: a wall is then the tangent from the plate's top
//! edge to its arc.

use std::cell::OnceCell;

use nalgebra::{Point2, Vector2};
use weldscan_geometry::{Line2, fit_line2_tls};

use super::circle::fit_circle;
use super::derive::Lines;
use super::fill::FillSurface;
use super::lines::{Project, half_step_beyond, height_above, sample_spacing, top_angle, upward};
use super::measurement::ParameterValues;
use super::model::SquareSide;
use super::model_rounded::{FITTED, HeldEdge, RoundedShape, RoundedStart, fit_rounded};
use super::pairing::{Pair, tops};
use super::root::flat_floor;
use super::thickness::{Supports, supports_beside};
use super::{GrooveMeasurement, GrooveParams, JointClass, Segment, ThicknessUnseen};
use crate::GrooveParameter;

/// One side's rounded root: the arc's centre and radius, the wall's
/// tangent point on it and the arc's lowest point.
#[derive(Debug, Clone, Copy)]
struct Arc {
    centre: Point2<f64>,
    radius: f64,
    tangent: Point2<f64>,
    bottom: Point2<f64>,
}

/// Whether a partly filled groove read as a flank pair (V, Y, X, K) or a
/// flank and a square face (single bevel) has a rounded root hidden under
/// its fill (U, J): its flank lines, continued down to the plates'
/// underside (`thickness` below each plate's top), stand farther apart
/// there than `max_root_gap_mm` (the square face's line for a one-sided
/// preparation). A V's, Y's, X's, K's or bevel's flanks reach its root
/// (at most a root gap apart at the root; closer together below it); a
/// U's walls end on their arcs, which turn in towards the root, so the
/// walls' lines pass the underside about two radii plus the gap apart.
pub(super) fn rounded_under_fill(lines: &Lines, thickness: f64, params: &GrooveParams) -> bool {
    let up = upward(&lines.top_l);
    let across = Vector2::new(up.y, -up.x); // towards growing s
    // The plate's underside: its top moved down by the thickness.
    let underside = |top: &Line2| Line2 {
        normal: top.normal,
        distance: top.distance - thickness * top.normal.dot(&up),
    };
    let at_bottom = |flank: &Line2, top: &Line2| flank.intersection(&underside(top));
    match (
        at_bottom(&lines.flank_l, &lines.top_l),
        at_bottom(&lines.flank_r, &lines.top_r),
    ) {
        (Some(a), Some(b)) => (b - a).dot(&across) > params.max_root_gap_mm,
        _ => false,
    }
}

/// The plate tops' facing ends: the last sample plus half a spacing (the
/// edge lies between that sample and the next column's ray).
fn edges(top_l: &Segment, top_r: &Segment) -> (Point2<f64>, Point2<f64>) {
    let tail = |pts: &mut dyn Iterator<Item = &Point2<f64>>| -> Point2<f64> {
        let near: Vec<Point2<f64>> = pts.take(11).copied().collect();
        let dir = near.get(1).map_or(Vector2::zeros(), |p| near[0] - p);
        half_step_beyond(near[0], dir, sample_spacing(&near))
    };
    let el = top_l.line.project(&tail(&mut top_l.points.iter().rev()));
    let er = top_r.line.project(&tail(&mut top_r.points.iter()));
    (el, er)
}

/// A plate top's edge `edge` (facing `other`, the other top's edge) moved
/// over the samples next to it that lie on the top's line `top` but in no
/// piece (the piece search sets aside a run too short for a piece, such as
/// a hi-lo's lower top's last samples with a line through them), each
/// within one and a half sample spacings of the last: half a spacing
/// beyond the last of them.
fn edge_over_set_aside(
    points: &[Point2<f64>],
    piece: &Segment,
    top: Line2,
    edge: Point2<f64>,
    other: Point2<f64>,
    params: &GrooveParams,
) -> Point2<f64> {
    let Some(step) = sample_spacing(&piece.points) else {
        return edge;
    };
    let towards = (other.x - edge.x).signum();
    let mut run: Vec<Point2<f64>> = points
        .iter()
        .copied()
        .filter(|p| (p.x - edge.x) * towards > 0.0 && (other.x - p.x) * towards > 0.0)
        .collect();
    run.sort_by(|a, b| ((a.x - edge.x) * towards).total_cmp(&((b.x - edge.x) * towards)));
    // From the piece's last sample (half a spacing before the edge).
    let mut last = edge - Vector2::new(towards * 0.5 * step, 0.0);
    let mut moved = false;
    for p in run {
        if (p.x - last.x).abs() > 1.5 * step || top.signed_distance(&p).abs() > params.line_threshold_mm {
            break;
        }
        last = p;
        moved = true;
    }
    if moved {
        top.project(&(last + Vector2::new(towards * 0.5 * step, 0.0)))
    } else {
        edge
    }
}

/// The circle through three points; `None` when they are (nearly) collinear.
fn circumcircle(a: Point2<f64>, b: Point2<f64>, c: Point2<f64>) -> Option<(Point2<f64>, f64)> {
    let (ab, ac) = (b - a, c - a);
    let d = 2.0 * ab.perp(&ac);
    if d.abs() < 1e-9 {
        return None;
    }
    let (b2, c2) = (ab.norm_squared(), ac.norm_squared());
    let o = Vector2::new(ac.y * b2 - ab.y * c2, ab.x * c2 - ac.x * b2) / d;
    Some((a + o, o.norm()))
}

/// A circle: centre and radius.
type Circle = (Point2<f64>, f64);

/// Most points a rounded root's circle search tries triples of (evenly
/// spaced; every triple of them is tried).
const CIRCLE_CANDIDATES: usize = 40;

/// The circle that best explains `points` (MSAC: each point costs its
/// squared distance, at most the line threshold's square; every triple of
/// up to [`CIRCLE_CANDIDATES`] evenly spaced points is tried, radii outside
/// `bottom_radius_range_mm` are skipped): centre and radius, to be refit
/// on its inliers ([`refit_circle`]). A straight wall tangent to the arc
/// lies near a larger circle too, but costs more.
fn msac_circle(points: &[Point2<f64>], params: &GrooveParams) -> Option<(Point2<f64>, f64)> {
    let thr = params.line_threshold_mm;
    let (rmin, rmax) = params.bottom_radius_range_mm;
    let stride = points.len().div_ceil(CIRCLE_CANDIDATES).max(1);
    let cand: Vec<Point2<f64>> = points.iter().step_by(stride).copied().collect();
    // The cost, or `None` once it reaches `bound` (checked every 16
    // points; the terms are non-negative, so the full sum would too).
    let cost = |c: Point2<f64>, r: f64, bound: f64| {
        let mut sum = 0.0;
        for block in points.chunks(16) {
            for p in block {
                sum += ((p - c).norm() - r).powi(2).min(thr * thr);
            }
            if sum >= bound {
                return None;
            }
        }
        Some(sum)
    };
    let mut best: Option<(f64, Point2<f64>, f64)> = None;
    // Most triples' circles are far outside the radius range: they are
    // screened first without a division or a root (the squared radius
    // times d², against the range's squares times d², with a relative
    // margin far above rounding), and only the others take
    // `circumcircle`: the same circles, in the same order.
    let (lo2, hi2) = (rmin * rmin * (1.0 - 1e-9), rmax * rmax * (1.0 + 1e-9));
    let n = cand.len();
    let (mut acx, mut acy, mut ac2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut maybe = vec![false; n];
    for i in 0..n {
        for k in i + 1..n {
            let ac = cand[k] - cand[i];
            (acx[k], acy[k], ac2[k]) = (ac.x, ac.y, ac.x * ac.x + ac.y * ac.y);
        }
        for j in i + 1..n {
            let (bx, by, b2) = (acx[j], acy[j], ac2[j]);
            let rest = j + 1..n;
            for (((flag, &cx), &cy), &c2) in maybe[rest.clone()]
                .iter_mut()
                .zip(&acx[rest.clone()])
                .zip(&acy[rest.clone()])
                .zip(&ac2[rest.clone()])
            {
                let d = 2.0 * (bx * cy - by * cx);
                let nx = cy * b2 - by * c2;
                let ny = bx * c2 - cx * b2;
                let (m, dd) = (nx * nx + ny * ny, d * d);
                *flag = !(m < lo2 * dd || m > hi2 * dd);
            }
            for k in rest.filter(|&k| maybe[k]) {
                let Some((c, r)) = circumcircle(cand[i], cand[j], cand[k]) else {
                    continue;
                };
                if !(r >= rmin && r <= rmax) {
                    continue;
                }
                if let Some(e) = cost(c, r, best.map_or(f64::INFINITY, |b| b.0)) {
                    best = Some((e, c, r));
                }
            }
        }
    }
    best.map(|b| (b.1, b.2))
}

/// Circle `c`, `r` refit on its inliers among `points` (three rounds);
/// `None` when fewer than `min_segment_points` are left.
fn refit_circle(
    (mut c, mut r): (Point2<f64>, f64),
    points: &[Point2<f64>],
    params: &GrooveParams,
) -> Option<(Point2<f64>, f64)> {
    let thr = params.line_threshold_mm;
    for _ in 0..3 {
        let kept: Vec<Point2<f64>> = points
            .iter()
            .copied()
            .filter(|p| ((p - c).norm() - r).abs() <= thr)
            .collect();
        if kept.len() < params.min_segment_points {
            return None;
        }
        let (c2, r2, _) = fit_circle(&kept)?;
        c = c2;
        r = r2;
    }
    Some((c, r))
}

/// One side's wall: the plate's top edge and, when seen, the wall's
/// straight piece (`side` −1 left, +1 right).
#[derive(Debug, Clone, Copy)]
struct Wall {
    edge: Point2<f64>,
    line: Option<Line2>,
    side: f64,
}

impl Wall {
    /// The arc of circle `c`, `r` under this wall: a seen wall must be
    /// tangent to the circle (within a tenth of the radius, at least twice
    /// the line threshold; else `None`: a flank above a bead in a partly
    /// filled groove is no wall of its arc), the arc then starting at the
    /// wall's foot of the centre; an unseen wall is the tangent from the
    /// edge.
    fn arc(&self, c: Point2<f64>, r: f64, up: Vector2<f64>, params: &GrooveParams) -> Option<Arc> {
        match self.line {
            Some(w) => ((w.signed_distance(&c).abs() - r).abs() <= 2.0 * params.line_threshold_mm).then(|| Arc {
                centre: c,
                radius: r,
                tangent: w.project(&c),
                bottom: c - up * r,
            }),
            None => arc_with_wall(c, r, self.edge, self.side, up),
        }
    }
}

/// The circle of `pts` under `walls` (one, or both for a single arc across
/// the groove), from `circle` (the [`msac_circle`] of `pts`, which does not
/// depend on the walls): its inliers beyond each wall's tangent point
/// (a wall's points near its tangent lie within the threshold of the
/// circle too), refit until they stop changing: centre, radius, RMS, the
/// points kept and the arc under each wall.
fn arc_under(
    pts: &[Point2<f64>],
    circle: (Point2<f64>, f64),
    walls: &[Wall],
    up: Vector2<f64>,
    params: &GrooveParams,
) -> Option<(f64, Vec<Point2<f64>>, Vec<Arc>)> {
    let (mut c, mut r) = circle;
    let mut kept = Vec::new();
    for _ in 0..6 {
        let arcs: Option<Vec<Arc>> = walls.iter().map(|w| w.arc(c, r, up, params)).collect();
        let arcs = arcs?;
        let next: Vec<Point2<f64>> = pts
            .iter()
            .copied()
            .filter(|p| {
                ((p - c).norm() - r).abs() <= params.line_threshold_mm
                    && walls
                        .iter()
                        .zip(&arcs)
                        .all(|(w, a)| (p - a.tangent).dot(&(a.tangent - w.edge)) >= 0.0)
            })
            .collect();
        if next.len() < params.min_segment_points {
            return None;
        }
        let same = next == kept;
        kept = next;
        let (c2, r2, _) = fit_circle(&kept)?;
        (c, r) = (c2, r2);
        if same {
            break;
        }
    }
    let rms = (kept.iter().map(|p| ((p - c).norm() - r).powi(2)).sum::<f64>() / kept.len() as f64).sqrt();
    let arcs: Option<Vec<Arc>> = walls.iter().map(|w| w.arc(c, r, up, params)).collect();
    Some((rms, kept, arcs?))
}

/// The arc of one side in `pts` under its wall, from their
/// [`msac_circle`] `circle`: a circle of radius in
/// `bottom_radius_range_mm` that fits its points within the line
/// threshold, curves clearly (its points lie farther than
/// `min_arc_sagitta_mm` from their chord), fits them better than a corner
/// of two lines does, is concave (its points below the centre), lies below
/// the edge and rises towards it.
fn side_arc(
    pts: &[Point2<f64>],
    circle: Option<(Point2<f64>, f64)>,
    wall: Wall,
    up: Vector2<f64>,
    params: &GrooveParams,
) -> Option<Arc> {
    let (rms, kept, arcs) = arc_under(pts, circle?, &[wall], up, params)?;
    // A corner between two straight pieces (a flank and a floor or fill)
    // lies near a circle too: an arc is the better model of its points.
    if corner_rms(&kept, params).is_some_and(|c| c <= rms) {
        return None;
    }
    let arc = arcs[0];
    let (rmin, rmax) = params.bottom_radius_range_mm;
    if !(rms <= params.line_threshold_mm && arc.radius >= rmin && arc.radius <= rmax) {
        return None;
    }
    // The chord joins the arc's end points (along `s`): a circular arc's
    // points lie up to its sagitta from it (from their least-squares line,
    // only about two thirds of that).
    let by_s = |a: &&Point2<f64>, b: &&Point2<f64>| a.x.total_cmp(&b.x);
    let (first, last) = (kept.iter().min_by(by_s)?, kept.iter().max_by(by_s)?);
    let chord = Line2::through(first, last).ok()?;
    let sagitta = kept.iter().map(|p| chord.signed_distance(p).abs()).fold(0.0, f64::max);
    if sagitta < params.min_arc_sagitta_mm {
        return None;
    }
    // A root is concave: its points lie below the centre (a bead's crown
    // in a partly filled groove bulges up, its centre below).
    let mean = kept.iter().fold(Vector2::zeros(), |m, p| m + p.coords) / kept.len() as f64;
    if (mean - arc.centre.coords).dot(&up) >= 0.0 {
        return None;
    }
    // The arc's points lie on the edge's side of its lowest point.
    let across = Vector2::new(up.y, -up.x); // towards growing s
    let toward_edge = kept
        .iter()
        .filter(|p| (*p - arc.bottom).dot(&across) * wall.side > 0.0)
        .count();
    (toward_edge * 2 >= kept.len()).then_some(arc)
}

/// Whether `points` lie within half of `min_arc_sagitta_mm` of their
/// line (or are fewer than three): they show no curvature an arc of
/// [`side_arc`] needs (its points farther than `min_arc_sagitta_mm` from
/// their chord).
fn straight(points: &[Point2<f64>], params: &GrooveParams) -> bool {
    points.len() < 3
        || fit_line2_tls(points).map_or(true, |l| {
            points
                .iter()
                .all(|p| l.signed_distance(p).abs() <= 0.5 * params.min_arc_sagitta_mm)
        })
}

/// RMS distance of `points` from the best pair of lines through them, split
/// once along `s` (each side at least `min_wall_points` samples): how well
/// a corner explains them; `None` when too few.
fn corner_rms(points: &[Point2<f64>], params: &GrooveParams) -> Option<f64> {
    let mut sorted = points.to_vec();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x));
    let k = params.min_wall_points;
    let sse = |pts: &[Point2<f64>]| -> Option<f64> {
        let l = fit_line2_tls(pts).ok()?;
        Some(pts.iter().map(|p| l.signed_distance(p).powi(2)).sum())
    };
    (k..=sorted.len().checked_sub(k)?)
        .filter_map(|i| Some(sse(&sorted[..i])? + sse(&sorted[i..])?))
        .min_by(f64::total_cmp)
        .map(|e| (e / sorted.len() as f64).sqrt())
}

/// The arc of circle `c`, `r` with the wall from `edge` tangent to it on
/// the plate's side (`side` −1 left, +1 right); `None` when the edge is
/// not above the centre and outside the circle.
fn arc_with_wall(c: Point2<f64>, r: f64, edge: Point2<f64>, side: f64, up: Vector2<f64>) -> Option<Arc> {
    let across = Vector2::new(up.y, -up.x);
    let d = edge - c;
    let dist = d.norm();
    if dist <= r || d.dot(&up) <= 0.0 {
        return None;
    }
    let base = d.y.atan2(d.x);
    let off = (r / dist).acos();
    let candidates = [base + off, base - off].map(|a| c + Vector2::new(a.cos(), a.sin()) * r);
    let tangent = if (candidates[0] - c).dot(&across) * side > (candidates[1] - c).dot(&across) * side {
        candidates[0]
    } else {
        candidates[1]
    };
    Some(Arc {
        centre: c,
        radius: r,
        tangent,
        bottom: c - up * r,
    })
}

/// Whether the wall from `edge` down to the tangent point of `arc` shows
/// no sample: no point lies between the two across the groove and, in
/// height, above the tangent point by more than the line threshold and
/// below the edge by more than twice it (the arc's and the top's own
/// samples lie within those bands).
fn wall_unseen(points: &[Point2<f64>], edge: Point2<f64>, arc: &Arc, up: Vector2<f64>, params: &GrooveParams) -> bool {
    let thr = params.line_threshold_mm;
    let across = Vector2::new(up.y, -up.x);
    let (a0, a1) = (edge.coords.dot(&across), arc.tangent.coords.dot(&across));
    let (lo, hi) = (a0.min(a1), a0.max(a1));
    let (bottom, top) = (arc.tangent.coords.dot(&up) + thr, edge.coords.dot(&up) - 2.0 * thr);
    !points.iter().any(|p| {
        let (x, h) = (p.coords.dot(&across), p.coords.dot(&up));
        x > lo && x < hi && h > bottom && h < top
    })
}

/// The floor seen between `a` and `b` (along `s`), lower than both by more
/// than the line threshold ([`flat_floor`]).
pub(super) fn floor_between(
    points: &[Point2<f64>],
    a: Point2<f64>,
    b: Point2<f64>,
    top: &Line2,
    params: &GrooveParams,
) -> Option<Line2> {
    let up = upward(top);
    let (s0, s1) = (a.x.min(b.x), a.x.max(b.x));
    let lowest = a.coords.dot(&up).min(b.coords.dot(&up));
    let pts: Vec<Point2<f64>> = points
        .iter()
        .copied()
        .filter(|p| p.x > s0 && p.x < s1 && p.coords.dot(&up) < lowest - params.line_threshold_mm)
        .collect();
    flat_floor(&pts, top, params)
}

/// Area of a closed polygon.
fn polygon_area(poly: &[Point2<f64>]) -> f64 {
    0.5 * (0..poly.len())
        .map(|i| poly[i].coords.perp(&poly[(i + 1) % poly.len()].coords))
        .sum::<f64>()
        .abs()
}

/// Points along an arc of `centre`, `radius` from `from` to `to` (both on
/// the circle), the shorter way round.
fn arc_points(centre: Point2<f64>, radius: f64, from: Point2<f64>, to: Point2<f64>) -> Vec<Point2<f64>> {
    let angle = |p: Point2<f64>| (p - centre).y.atan2((p - centre).x);
    let (a0, a1) = (angle(from), angle(to));
    let mut da = a1 - a0;
    while da > std::f64::consts::PI {
        da -= std::f64::consts::TAU;
    }
    while da < -std::f64::consts::PI {
        da += std::f64::consts::TAU;
    }
    (0..=64)
        .map(|k| {
            let a = a0 + da * k as f64 / 64.0;
            centre + Vector2::new(a.cos(), a.sin()) * radius
        })
        .collect()
}

/// What the tops `l`, `r` and the profile around them give every class:
/// edges, hi-lo, depths of the support beside the plates below the left
/// top (beside the right plate: below its top, less the hi-lo).
pub(super) struct Around {
    /// The plate tops refit without their points near the edges.
    pub(super) top_l: Line2,
    pub(super) top_r: Line2,
    pub(super) el: Point2<f64>,
    pub(super) er: Point2<f64>,
    pub(super) up: Vector2<f64>,
    pub(super) misalignment: f64,
    pub(super) support: (Option<f64>, Option<f64>),
}

impl Around {
    /// The thickness to the support beside the plates where they rest on
    /// it (at most `max_unseen_root_mm` below `lowest`, the groove's lowest
    /// seen depth), else to `floor` (a floor depth seen under the groove
    /// within that distance), else none and why (the rule of the groove
    /// measurement's thickness).
    pub(super) fn thickness(
        &self,
        lowest: f64,
        floor: Option<f64>,
        params: &GrooveParams,
    ) -> (Option<f64>, Option<ThicknessUnseen>) {
        let rests = |d: Option<f64>| d.filter(|d| d - lowest <= params.max_unseen_root_mm);
        let t = match (rests(self.support.0), rests(self.support.1)) {
            (Some(a), Some(b)) => Some(0.5 * (a + b)),
            (a, b) => a.or(b),
        };
        let floor = floor.filter(|f| f - lowest <= params.max_unseen_root_mm);
        match (t.or(floor), self.support.0.or(self.support.1)) {
            (Some(t), _) => (Some(t), None),
            (None, Some(d)) => (None, Some(ThicknessUnseen::SupportBelowGroove { below_mm: d - lowest })),
            (None, None) => (None, Some(ThicknessUnseen::NoSupportInView)),
        }
    }
}

pub(super) fn around(segments: &[Segment], l: usize, r: usize, supports: Supports, params: &GrooveParams) -> Around {
    let (el, er) = edges(&segments[l], &segments[r]);
    let trimmed = |k: usize, e: Point2<f64>| {
        let trim = segments[k].corner_trim(params);
        segments[k]
            .refit_keeping(|p| (p - e).norm() > trim, params.min_segment_points)
            .line
    };
    let (top_l, top_r) = (trimmed(l, el), trimmed(r, er));
    let (el, er) = (top_l.project(&el), top_r.project(&er));
    let centre = nalgebra::center(&el, &er);
    let misalignment = top_l.signed_distance(&top_r.project(&centre)) * top_l.normal.y.signum();
    let (left, right) = supports;
    let left = left.map(|c| top_l.signed_distance(&c).abs());
    let right = right.map(|c| top_r.signed_distance(&c).abs() - misalignment);
    Around {
        top_l,
        top_r,
        el,
        er,
        up: upward(&top_l),
        misalignment,
        support: (left, right),
    }
}

/// A U or J groove between the tops `l` and `r` (pieces between them may
/// be anything: walls, parts of the arcs, a floor): `None` when the points
/// between the edges do not show a rounded root. `supports` are the
/// supports beside the two plates (`supports_beside`, computed once by the
/// caller for this pair of tops).
pub(super) fn rounded_groove(
    points: &[Point2<f64>],
    segments: &[Segment],
    flat: &[bool],
    l: usize,
    r: usize,
    supports: Supports,
    params: &GrooveParams,
) -> Option<GrooveMeasurement> {
    let a = around(segments, l, r, supports, params);
    // With hi-lo, the lower plate's top samples next to its edge that are
    // in no piece lie below the higher top's level: left inside the edges,
    // they would rise on that side like a U's other wall.
    let a = Around {
        el: edge_over_set_aside(points, &segments[l], a.top_l, a.el, a.er, params),
        er: edge_over_set_aside(points, &segments[r], a.top_r, a.er, a.el, params),
        ..a
    };
    let top_l = a.top_l;
    let level = |p: &Point2<f64>| height_above(&top_l, p);
    // (Plain loops here: as iterator closures the tests were calls per
    // point.)
    let mut inner: Vec<Point2<f64>> = Vec::new();
    for p in points {
        if p.x > a.el.x && p.x < a.er.x && level(p) < -2.0 * params.line_threshold_mm {
            inner.push(*p);
        }
    }
    if inner.len() < params.min_segment_points {
        return None;
    }
    // Per side, the points between its edge and the lowest points (a
    // floor seen through the gap, the table through a hole, or the arcs'
    // bottoms); where they show no arc, those up to the lowest points'
    // middle (a short arc seen only near its bottom, a U's bottoms over a
    // hole keep their points). The circle is searched among the former.
    let lowest = inner.iter().map(|p| p.coords.dot(&a.up)).fold(f64::INFINITY, f64::min);
    let low: Vec<f64> = inner
        .iter()
        .filter(|p| p.coords.dot(&a.up) < lowest + params.line_threshold_mm)
        .map(|p| p.x)
        .collect();
    let (low_s0, low_s1) = low
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
    let mid = 0.5 * (low_s0 + low_s1);
    // The inner points whose `s` passes `keep` (a plain loop, each test
    // inlined).
    fn pick(inner: &[Point2<f64>], keep: impl Fn(f64) -> bool) -> Vec<Point2<f64>> {
        let mut out = Vec::new();
        for p in inner {
            if keep(p.x) {
                out.push(*p);
            }
        }
        out
    }
    let (left_pts, right_pts) = (pick(&inner, |x| x < low_s0), pick(&inner, |x| x > low_s1));
    let (left_ext, right_ext) = (pick(&inner, |x| x < mid), pick(&inner, |x| x > mid));
    // A wall seen as a straight piece next to its top: the edge is where
    // their lines cross (within `max_gap_mm` of the top's end).
    let wall = |k: usize, top: &Line2, near: f64, fallback: Point2<f64>, side: f64, line: Option<Line2>| {
        let sg = &segments[k];
        let (s0, s1) = sg.s_range();
        let line = line.or_else(|| {
            (k > l && k < r && !flat[k] && (s0 - near).abs().min((s1 - near).abs()) <= params.max_gap_mm)
                .then_some(sg.line)
        });
        let edge = line
            .and_then(|w| w.intersection(top))
            .filter(|e| (e.x - near).abs() <= params.max_gap_mm);
        Wall {
            edge: edge.unwrap_or(fallback),
            line: edge.and(line),
            side,
        }
    };
    let (near_l, near_r) = (segments[l].s_range().1, segments[r].s_range().0);
    let mut wall_l = wall(l + 1, &a.top_l, near_l, a.el, -1.0, None);
    let mut wall_r = wall(r - 1, &a.top_r, near_r, a.er, 1.0, None);
    // Each side's circle search, once (its walls only pick its points),
    // and only where its points curve: not where they and the lowest
    // points up to the middle each lie on a line (a flank and its
    // bottom corner or floor; the search costs most of a plain V's
    // measurement). Fewer points than a piece holds (`min_segment_points`)
    // are too short an arc to show their curvature apart from the lowest
    // points (a J's bottom seen without its wall): searched.
    let (left_rest, right_rest) = (
        pick(&inner, |x| x >= low_s0 && x < mid),
        pick(&inner, |x| x > mid && x <= low_s1),
    );
    let search = |pts: &[Point2<f64>], ext: &[Point2<f64>], rest: &[Point2<f64>]| {
        let curved = pts.len() < params.min_segment_points || !(straight(pts, params) && straight(rest, params));
        curved
            .then(|| msac_circle(if pts.len() >= 3 { pts } else { ext }, params))
            .flatten()
    };
    let (found_l, found_r) = (
        search(&left_pts, &left_ext, &left_rest),
        search(&right_pts, &right_ext, &right_rest),
    );
    // Refit on the side's points, and on its points up to the middle only
    // when those are looked at (once).
    let (circle_l, circle_r) = (
        found_l.and_then(|c| refit_circle(c, &left_pts, params)),
        found_r.and_then(|c| refit_circle(c, &right_pts, params)),
    );
    let (ext_l, ext_r) = (OnceCell::new(), OnceCell::new());
    let ext_arc = |found: Option<Circle>, cell: &OnceCell<Option<Circle>>, ext: &[Point2<f64>], w: Wall| {
        let ce = *cell.get_or_init(|| found.and_then(|f| refit_circle(f, ext, params)));
        side_arc(ext, ce, w, a.up, params)
    };
    let find = |c: Option<Circle>,
                (found, cell): (Option<Circle>, &OnceCell<Option<Circle>>),
                pts: &[Point2<f64>],
                ext: &[Point2<f64>],
                w: Wall| { side_arc(pts, c, w, a.up, params).or_else(|| ext_arc(found, cell, ext, w)) };
    let mut arc_l = find(circle_l, (found_l, &ext_l), &left_pts, &left_ext, wall_l);
    let mut arc_r = find(circle_r, (found_r, &ext_r), &right_pts, &right_ext, wall_r);
    // A seen wall's piece holds arc points near the tangent point and top
    // points near the edge: refit it without them, then the arcs again.
    let refit = |k: usize, w: Wall, arc: Option<Arc>| -> Option<Line2> {
        let (x, _) = (arc?, w.line?);
        let trim = segments[k].corner_trim(params);
        let sg = segments[k].refit_keeping(
            |p| (p - x.tangent).dot(&a.up) > trim && (p - w.edge).norm() > trim,
            params.min_segment_points,
        );
        Some(sg.line)
    };
    if wall_l.line.is_some() || wall_r.line.is_some() {
        let (line_l, line_r) = (refit(l + 1, wall_l, arc_l), refit(r - 1, wall_r, arc_r));
        if line_l.is_some() {
            wall_l = wall(l + 1, &a.top_l, near_l, a.el, -1.0, line_l);
            arc_l = find(circle_l, (found_l, &ext_l), &left_pts, &left_ext, wall_l);
        }
        if line_r.is_some() {
            wall_r = wall(r - 1, &a.top_r, near_r, a.er, 1.0, line_r);
            arc_r = find(circle_r, (found_r, &ext_r), &right_pts, &right_ext, wall_r);
        }
    }
    let a = Around {
        el: wall_l.edge,
        er: wall_r.edge,
        ..a
    };
    // One arc that rises on both sides is a U without root gap; an arc
    // only one side sees, with nothing rising on the other side, a J.
    let rises = |side: f64, from: Point2<f64>| {
        inner
            .iter()
            .filter(|p| {
                (p.x - from.x) * side > params.line_threshold_mm && (*p - from).dot(&a.up) > params.min_arc_sagitta_mm
            })
            .count()
            >= params.min_segment_points / 2
    };
    let across = Vector2::new(a.up.y, -a.up.x);
    let (class, left, right) = match (arc_l, arc_r) {
        // Arcs whose bottoms cross (a gap smaller than their fits can
        // tell): one circle through both sides.
        (Some(x), Some(y)) if (y.bottom - x.bottom).dot(&across) < 0.0 => {
            let both: Vec<Point2<f64>> = inner.clone();
            let (rms, _, arcs) = arc_under(
                &both,
                refit_circle(msac_circle(&both, params)?, &both, params)?,
                &[wall_l, wall_r],
                a.up,
                params,
            )?;
            if rms > params.line_threshold_mm {
                return None;
            }
            (JointClass::U, Some(arcs[0]), Some(arcs[1]))
        }
        (Some(x), Some(y)) => (JointClass::U, Some(x), Some(y)),
        (Some(x), None) if !rises(1.0, x.bottom) => (JointClass::J, Some(x), None),
        (None, Some(y)) if !rises(-1.0, y.bottom) => (JointClass::J, None, Some(y)),
        _ => return None,
    };
    // A square face: normal to its plate top through its edge.
    let square = |edge: Point2<f64>, other: &Arc| edge - a.up * (edge - other.bottom).dot(&a.up);
    // The arcs' bottoms do not cross (within the line threshold). A square
    // face's edge is known to a column only (it lies between the top's last
    // sample and the next column's ray): a J's bottom may cross it by half
    // a sample spacing more.
    let square_top = match (left, right) {
        (Some(_), None) => Some(&segments[r]),
        (None, Some(_)) => Some(&segments[l]),
        _ => None,
    };
    let edge_slack = square_top
        .and_then(|t| sample_spacing(&t.points))
        .map_or(0.0, |step| 0.5 * step);
    let bottoms = |left: Option<Arc>, right: Option<Arc>| {
        let (bl, br) = match (left, right) {
            (Some(x), Some(y)) => (x.bottom, y.bottom),
            (Some(x), None) => (x.bottom, square(a.er, &x)),
            (None, Some(y)) => (square(a.el, &y), y.bottom),
            _ => return None,
        };
        ((br - bl).dot(&across) >= -(params.line_threshold_mm + edge_slack)).then_some((bl, br))
    };
    // A J's arc fitted on its points above the lowest ones continues its
    // circle down to a bottom it does not see: a short arc (its wall not
    // seen) may put that bottom under the square face's edge though its
    // samples end inside. It is fitted again on its points up to the
    // lowest points' middle, which hold its bottom.
    let refit_j = |left: Option<Arc>, right: Option<Arc>| match (left, right) {
        (Some(_), None) => ext_arc(found_l, &ext_l, &left_ext, wall_l).map(|x| (Some(x), None)),
        (None, Some(_)) => ext_arc(found_r, &ext_r, &right_ext, wall_r).map(|y| (None, Some(y))),
        _ => None,
    };
    let ((left, right), (bl, br)) = match bottoms(left, right) {
        Some(b) => ((left, right), b),
        None => {
            let (left, right) = refit_j(left, right)?;
            ((left, right), bottoms(left, right)?)
        }
    };
    let root = nalgebra::center(&bl, &br);
    let depth = top_l.signed_distance(&root).abs();
    let root_gap = (br.x - bl.x).abs();
    let floor = floor_between(points, bl, br, &top_l, params);
    let root_face = floor.map(|f| f.signed_distance(&root).abs());
    let bevel = |arc: Option<Arc>, edge: Point2<f64>| {
        arc.map_or(0.0, |x| {
            let w = (x.tangent - edge).normalize();
            w.dot(&-a.up).clamp(-1.0, 1.0).acos()
        })
    };
    let (left_bevel, right_bevel) = (bevel(left, a.el), bevel(right, a.er));
    let mut poly = vec![a.el];
    match left {
        Some(x) => poly.extend(arc_points(x.centre, x.radius, x.tangent, x.bottom)),
        None => poly.push(bl),
    }
    match right {
        Some(y) => poly.extend(arc_points(y.centre, y.radius, y.bottom, y.tangent)),
        None => poly.push(br),
    }
    poly.push(a.er);
    let area = polygon_area(&poly) + root_gap * root_face.unwrap_or(0.0);
    let (thickness, thickness_unseen) = a.thickness(depth, root_face.map(|f| depth + f), params);
    let radius = match (left, right) {
        (Some(x), Some(y)) => 0.5 * (x.radius + y.radius),
        (Some(x), None) | (None, Some(x)) => x.radius,
        _ => return None,
    };
    let mut m = GrooveMeasurement {
        class,
        left_edge: a.el,
        right_edge: a.er,
        root,
        top_width: (a.er - a.el).dot(&top_l.direction()).abs(),
        depth,
        left_bevel,
        right_bevel,
        included_angle: left_bevel + right_bevel,
        root_gap,
        root_face,
        bottom_radius: Some(radius),
        misalignment: a.misalignment,
        area,
        thickness,
        thickness_unseen,
        fill: None,
        centre: nalgebra::center(&a.el, &a.er),
        standard_errors: ParameterValues::default(),
        depth_seen: true,
        walls_seen: true,
        root_seen: true,
        class_undecided: None,
        segments: segments.to_vec(),
    };
    // The class's model fitted to the points, started from these values.
    // The floor's level at the root (the section frame's coordinates are
    // far from its origin: a slightly tilted floor's offset is not it).
    let floor_level = floor.map(|f| f.project(&root).coords.dot(&a.up));
    // A rounded side whose wall shows no sample keeps its edge along the
    // top (where the top's last sample and the next column's ray put it).
    let held = |arc: Option<Arc>, wall: &Wall, top: &Line2| {
        arc.filter(|x| wall.line.is_none() && wall_unseen(points, wall.edge, x, a.up, params))
            .map(|_| HeldEdge {
                edge: wall.edge,
                normal: upward(top),
            })
    };
    let (held_l, held_r) = (held(left, &wall_l, &a.top_l), held(right, &wall_r, &a.top_r));
    let shape = match (left, right) {
        (Some(_), Some(_)) => RoundedShape::U {
            floor: floor.is_some(),
            held: (held_l, held_r),
        },
        (Some(_), None) => RoundedShape::J {
            square: SquareSide::Right,
            edge: a.er,
            normal: upward(&a.top_r),
            floor: floor.is_some(),
            held: held_l,
        },
        _ => RoundedShape::J {
            square: SquareSide::Left,
            edge: a.el,
            normal: upward(&a.top_l),
            floor: floor.is_some(),
            held: held_r,
        },
    };
    let level = [left, right]
        .iter()
        .flatten()
        .map(|x| x.bottom.coords.dot(&a.up))
        .sum::<f64>()
        / [left, right].iter().flatten().count() as f64;
    let start = RoundedStart {
        shape,
        tops: (&segments[l], &segments[r]),
        edges: (a.el, a.er),
        phis: (top_angle(&a.top_l), top_angle(&a.top_r)),
        bevels: (left_bevel, right_bevel),
        radius,
        level,
        floor: floor_level,
        root,
        sign: a.up.y.signum(),
    };
    if let Some(f) = fit_rounded(points, &start, params) {
        let v = |p: GrooveParameter| FITTED.iter().position(|q| *q == p).map(|i| f.values[i]);
        m.left_edge = f.left_edge;
        m.right_edge = f.right_edge;
        m.root = f.root;
        m.centre = nalgebra::center(&f.left_edge, &f.right_edge);
        m.top_width = v(GrooveParameter::TopWidth)?;
        m.depth = v(GrooveParameter::Depth)?;
        m.left_bevel = v(GrooveParameter::LeftBevel)?;
        m.right_bevel = v(GrooveParameter::RightBevel)?;
        m.included_angle = v(GrooveParameter::IncludedAngle)?;
        // Plates do not overlap: a gap the fit puts below zero is none.
        m.root_gap = v(GrooveParameter::RootGap)?.max(0.0);
        m.root_face = floor.and(v(GrooveParameter::RootFace));
        m.area = v(GrooveParameter::Area)?;
        m.bottom_radius = v(GrooveParameter::BottomRadius);
        m.standard_errors = f.standard_errors;
        if floor.is_none() {
            m.standard_errors.set(GrooveParameter::RootFace, None);
        }
    }
    // A U whose walls both show no sample: each wall's angle is the
    // tangent from its edge, known to a column (`HeldEdge`), so off by up
    // to half a sample spacing over the wall's height, the two sides'
    // errors independent (each edge has its own sampling phase). ISO
    // 9692-1 gives the U one `β`: both walls take the two angles' mean
    // weighted by their walls' squared heights (the inverse of each
    // angle's variance), with its standard error.
    if let (Some(x), Some(y), Some(_), Some(_)) = (left, right, held_l, held_r) {
        let height = |arc: &Arc, edge: Point2<f64>| (edge - arc.tangent).dot(&a.up).max(0.0);
        let (wl, wr) = (height(&x, m.left_edge).powi(2), height(&y, m.right_edge).powi(2));
        if wl + wr > 0.0 {
            let (wl, wr) = (wl / (wl + wr), wr / (wl + wr));
            let beta = wl * m.left_bevel + wr * m.right_bevel;
            let se = |p: GrooveParameter| m.standard_errors.get(p);
            let beta_se = se(GrooveParameter::LeftBevel)
                .zip(se(GrooveParameter::RightBevel))
                .map(|(l, r)| (wl * l).hypot(wr * r));
            (m.left_bevel, m.right_bevel, m.included_angle) = (beta, beta, 2.0 * beta);
            for (p, k) in [
                (GrooveParameter::LeftBevel, 1.0),
                (GrooveParameter::RightBevel, 1.0),
                (GrooveParameter::IncludedAngle, 2.0),
            ] {
                m.standard_errors.set(p, beta_se.map(|e| k * e));
            }
        }
    }
    Some(m)
}

/// A partly filled U or J whose walls are not seen, read last (no other
/// reading of the profile found a groove): between neighbouring plate
/// tops, the fill's surface seen whole (no hole wider than `max_gap_mm`
/// among its samples in the lower half of the opening), wider than
/// `max_root_gap_mm` (a square butt's gap is narrower) and above every
/// support seen beside the plates by more than twice the line threshold
/// (else it is that support seen between two plates). A fill meets each
/// wall; a side whose fill reaches the normal of its plate's edge (within
/// half the top's sample spacing, the edge's uncertainty, plus the line
/// threshold) is a square face: one square face makes a J, none a U, two
/// no groove. The walls are not fitted ([`GrooveMeasurement::walls_seen`]
/// is `false`): each bevel is its bound (the steepest line from the edge
/// with every fill sample on the groove's side), the depth and area are
/// not seen, nor the thickness (the fill hides the bottom the plates'
/// underside is judged from).
pub(super) fn hidden_walls_groove(
    points: &[Point2<f64>],
    segments: &[Segment],
    params: &GrooveParams,
) -> Option<GrooveMeasurement> {
    let (flat, top_list, _) = tops(segments, params).ok()?;
    top_list.windows(2).find_map(|w| {
        let pair = Pair::neighbours(w[0], w[1], &flat);
        let supports = supports_beside(points, segments, &pair, params);
        hidden_walls_between(points, segments, (w[0], w[1]), supports, params)
    })
}

/// [`hidden_walls_groove`] between the tops `l`, `r`.
fn hidden_walls_between(
    points: &[Point2<f64>],
    segments: &[Segment],
    (l, r): (usize, usize),
    supports: Supports,
    params: &GrooveParams,
) -> Option<GrooveMeasurement> {
    let a = around(segments, l, r, supports, params);
    let thr = params.line_threshold_mm;
    let across = Vector2::new(a.up.y, -a.up.x); // towards growing s
    // Per point: offsets from the left and right edges' normals (into the
    // groove) and depths below the left and right tops.
    let offsets = |p: &Point2<f64>| ((p - a.el).dot(&across), (a.er - p).dot(&across));
    let depths = |p: &Point2<f64>| (-(p - a.el).dot(&a.up), -(p - a.er).dot(&a.up));
    let inner: Vec<Point2<f64>> = points
        .iter()
        .copied()
        .filter(|p| {
            let ((ol, or), (dl, dr)) = (offsets(p), depths(p));
            ol > 0.0 && or > 0.0 && dl > 2.0 * thr && dr > 2.0 * thr
        })
        .collect();
    if inner.len() < params.min_segment_points {
        return None;
    }
    let deepest = inner.iter().map(|p| depths(p).0).fold(0.0, f64::max);
    // The fill's surface: its samples in the lower half of the opening.
    let mut fill: Vec<Point2<f64>> = inner.iter().copied().filter(|p| depths(p).0 >= 0.5 * deepest).collect();
    fill.sort_by(|p, q| p.coords.dot(&across).total_cmp(&q.coords.dot(&across)));
    if fill.len() < params.min_segment_points
        || fill.windows(2).any(|w| (w[1] - w[0]).dot(&across) > params.max_gap_mm)
        || (fill[fill.len() - 1] - fill[0]).dot(&across) <= params.max_root_gap_mm
    {
        return None;
    }
    if [a.support.0, a.support.1]
        .iter()
        .flatten()
        .any(|&s| s <= deepest + 2.0 * thr)
    {
        return None;
    }
    // A square face: the fill reaches the edge's normal.
    let slack = |k: usize| 0.5 * sample_spacing(&segments[k].points).unwrap_or(0.0) + thr;
    let nearest_l = fill.iter().map(|p| offsets(p).0).fold(f64::INFINITY, f64::min);
    let nearest_r = fill.iter().map(|p| offsets(p).1).fold(f64::INFINITY, f64::min);
    let (square_l, square_r) = (nearest_l <= slack(l), nearest_r <= slack(r));
    let class = match (square_l, square_r) {
        (false, false) => JointClass::U,
        (true, true) => return None,
        _ => JointClass::J,
    };
    // Each wall's bound: the steepest line from its edge with every fill
    // sample on the groove's side.
    let bound = |square: bool, of: &dyn Fn(&Point2<f64>) -> (f64, f64)| {
        if square {
            0.0
        } else {
            inner
                .iter()
                .map(|p| of(p).0.atan2(of(p).1))
                .fold(std::f64::consts::FRAC_PI_2, f64::min)
        }
    };
    let left_bevel = bound(square_l, &|p| (offsets(p).0, depths(p).0));
    let right_bevel = bound(square_r, &|p| (offsets(p).1, depths(p).1));
    let centre = nalgebra::center(&a.el, &a.er);
    let root = *fill
        .iter()
        .min_by(|p, q| ((*p - centre).dot(&across).abs()).total_cmp(&(*q - centre).dot(&across).abs()))?;
    let depth = depths(&root).0;
    // Where the fill meets each wall: a square face under its edge, a wall
    // between the outermost fill sample and the next column's ray (half a
    // spacing beyond that sample on average).
    let step = sample_spacing(&fill).unwrap_or(0.0);
    let (first, last) = (fill[0], fill[fill.len() - 1]);
    let end_l = if square_l {
        first - across * offsets(&first).0
    } else {
        first - across * (0.5 * step).min(offsets(&first).0)
    };
    let end_r = if square_r {
        last + across * offsets(&last).1
    } else {
        last + across * (0.5 * step).min(offsets(&last).1)
    };
    let mut surface = vec![end_l];
    surface.extend(&fill);
    surface.push(end_r);
    let mut poly = vec![a.el];
    poly.extend(&surface);
    poly.push(a.er);
    let remaining_area = polygon_area(&poly);
    // The fill hides the groove's bottom: whether the plates rest on a
    // support seen beside them is not known (plates on bars, a support a
    // little below their underside), so no thickness.
    let nearest_support = [a.support.0, a.support.1].into_iter().flatten().reduce(f64::min);
    let thickness_unseen = Some(nearest_support.map_or(ThicknessUnseen::NoSupportInView, |s| {
        ThicknessUnseen::SupportBelowGroove { below_mm: s - deepest }
    }));
    Some(GrooveMeasurement {
        class,
        left_edge: a.el,
        right_edge: a.er,
        root,
        top_width: (a.er - a.el).dot(&a.top_l.direction()).abs(),
        depth,
        left_bevel,
        right_bevel,
        included_angle: left_bevel + right_bevel,
        root_gap: 0.0,
        root_face: None,
        bottom_radius: None,
        misalignment: a.misalignment,
        area: remaining_area,
        thickness: None,
        thickness_unseen,
        fill: Some(FillSurface {
            points: surface,
            remaining_area,
            depth,
        }),
        centre,
        standard_errors: ParameterValues::default(),
        depth_seen: false,
        walls_seen: false,
        root_seen: true,
        class_undecided: None,
        segments: segments.to_vec(),
    })
}

#[cfg(test)]
mod tests {
    use nalgebra::Point2;

    use super::{Segment, rounded_groove};
    use crate::profile::template::testing::{normal, sampled, testdata};
    use crate::{GrooveParameter, GrooveParams, JointClass, measure_profile};

    // The J of these tests: t 20 mm, root face 1.5, R 5, wall 10°, gap 2
    // (the J's face at −1, the square face at +1), the support seen
    // through the gap at 0.
    const J_T: f64 = 20.0;
    const J_C: f64 = 1.5;
    const J_R: f64 = 5.0;
    const J_BETA: f64 = 10.0;

    /// The J's height over `s` with the square face's plate `hi_lo` lower,
    /// and the J's top edge.
    fn j_section(hi_lo: f64) -> (impl Fn(f64) -> f64, f64) {
        let (t, c, r, beta, xf) = (J_T, J_C, J_R, J_BETA.to_radians(), -1.0);
        let end = std::f64::consts::FRAC_PI_2 - beta;
        let (ax, ay) = (xf - r * end.sin(), c + r - r * end.cos());
        let edge = ax - (t - ay) * beta.tan();
        let h = move |s: f64| {
            if s <= edge {
                t
            } else if s >= 1.0 {
                t - hi_lo
            } else if s <= ax {
                ay + (ax - s) / beta.tan()
            } else if s <= xf {
                c + r - (r * r - (s - xf).powi(2)).sqrt()
            } else {
                0.0
            }
        };
        (h, edge)
    }

    #[test]
    fn a_j_groove_is_measured_from_its_arc_and_square_face() {
        let (t, c, r, beta) = (J_T, J_C, J_R, J_BETA.to_radians());
        let (h, edge) = j_section(0.0);
        let pts = sampled(|s| Some(h(s) - t));
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::J);
        assert!((m.bottom_radius.unwrap() - r).abs() < 1e-3, "R {:?}", m.bottom_radius);
        assert!(
            (m.left_bevel - beta).abs().to_degrees() < 0.01,
            "β {}",
            m.left_bevel.to_degrees()
        );
        assert!((m.depth - (t - c)).abs() < 1e-3, "depth {}", m.depth);
        assert!((m.root_gap - 2.0).abs() < 1e-3, "gap {}", m.root_gap);
        assert!((m.root_face.unwrap() - c).abs() < 1e-3, "face {:?}", m.root_face);
        assert!((m.top_width - (1.0 - edge)).abs() < 1e-3, "width {}", m.top_width);
    }

    #[test]
    fn a_j_seen_only_near_its_arcs_bottom_is_a_j() {
        // An empty J 15 mm deep whose wall and upper arc are in shadow (seen
        // from the square face's side): only the lowest 2.9 mm (along s) of
        // its arc (R 3.2, bottom at s = 0) is sampled, the square face's
        // plate from s = 0.5. Those samples up to the middle of the lowest
        // ones lie 0.34 mm from their chord (an arc: more than
        // `min_arc_sagitta_mm`) but only 0.26 mm from their least-squares
        // line.
        let (r, depth) = (3.2, 15.0);
        let pts = sampled(|s| {
            if !(-8.0..0.5).contains(&s) {
                Some(0.0)
            } else if s > -2.9 && s < 0.0 {
                Some(-depth + r - (r * r - s * s).sqrt())
            } else {
                None
            }
        });
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::J);
        assert!((m.bottom_radius.unwrap() - r).abs() < 0.05, "R {:?}", m.bottom_radius);
        assert!((m.depth - depth).abs() < 0.05, "depth {}", m.depth);
    }

    #[test]
    fn a_filled_j_beside_a_lower_plate_is_a_j() {
        // A J (wall 17°, 5 mm of it seen: fewer samples than a piece needs)
        // filled 5 mm below its top; the square face's plate lies 2 mm
        // lower, and the fill rises 20° over its last 1.6 mm to that face
        // (fewer samples than a piece too). Plates 12 mm thick on a table
        // seen beyond ±30 mm, sampled every 0.2 mm. The fill's rising end
        // meets the lower plate's top 2 mm below it: no wall of that plate
        // (its line meets the top far inside the top's samples), so the
        // groove is the wall and the square face, and the wall's line
        // passes the underside 6.3 mm from the face (more than a root gap):
        // a J under its fill.
        let beta = 17f64.to_radians();
        let pts: Vec<Point2<f64>> = (0..400)
            .map(|k| -39.9 + 0.2 * k as f64)
            .map(|s: f64| {
                let h = if s.abs() > 30.0 {
                    -12.0
                } else if s < -10.0 {
                    0.0
                } else if s < -10.0 + 5.0 * beta.tan() {
                    -(s + 10.0) / beta.tan()
                } else if s < -1.6 {
                    -5.0
                } else if s < 0.0 {
                    -5.0 + (s + 1.6) * 20f64.to_radians().tan()
                } else {
                    -2.0
                };
                Point2::new(s, h)
            })
            .collect();
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::J);
        assert!(m.fill_surface().is_some());
        assert!(
            (m.left_bevel - beta).abs().to_degrees() < 0.1,
            "β {}",
            m.left_bevel.to_degrees()
        );
    }

    #[test]
    fn a_filled_u_or_j_whose_walls_are_not_seen_is_read_from_where_the_fill_meets_them() {
        // Plates 20 mm thick on a table seen beyond ±30 mm, their edges at
        // ±7; walls 8° from the plate normal not sampled at all (steep
        // walls seen from above), the groove filled flat 10 mm deep. A U:
        // the fill meets both walls 1.4 mm inside the edges' normals; a J:
        // it meets the right plate's square face under its edge. Sampled
        // every 0.2 mm.
        let foot = 7.0 - 10.0 * 8f64.to_radians().tan();
        let profile = |right_face: f64| -> Vec<Point2<f64>> {
            (0..400)
                .map(|k| -39.9 + 0.2 * k as f64)
                .filter_map(|s: f64| {
                    let h = if s.abs() > 30.0 {
                        Some(-20.0)
                    } else if s <= -7.0 || s >= 7.0 {
                        Some(0.0)
                    } else if s > -foot && s < right_face {
                        Some(-10.0)
                    } else {
                        None
                    };
                    h.map(|h| Point2::new(s, h))
                })
                .collect()
        };
        for (right_face, class) in [(foot, JointClass::U), (7.0, JointClass::J)] {
            let m = measure_profile(&profile(right_face), &GrooveParams::default()).unwrap();
            assert_eq!(m.class, class);
            assert!(!m.walls_seen());
            assert!((m.top_width - 14.0).abs() < 0.15, "width {}", m.top_width);
            assert!((m.fill_surface().unwrap().depth - 10.0).abs() < 1e-9);
            // Not seen: the walls' angles, what lies under the fill, and
            // the thickness (the plates' underside is judged from the
            // groove's bottom).
            for p in [
                GrooveParameter::LeftBevel,
                GrooveParameter::IncludedAngle,
                GrooveParameter::RootGap,
                GrooveParameter::Depth,
                GrooveParameter::Thickness,
            ] {
                assert_eq!(m.value(p), None, "{p}");
            }
            // The wall's bound: no steeper than the line from the edge to
            // the fill's first sample (within a sample spacing of its foot).
            let bound = (m.left_bevel - 8f64.to_radians()).to_degrees();
            assert!((0.0..1.2).contains(&bound), "left bound {bound}°");
        }
    }

    /// A U (walls 12°, edges at ±7) filled flat 8 mm deep, plates 20 mm
    /// thick on a table seen beyond ±30 mm, sampled every 0.2 mm: the left
    /// wall shows six samples below its edge (a short wall, fewer than a
    /// piece), the right wall one, 4.2 mm below its edge and 0.9 mm inside
    /// its normal, the fill is seen from 0.2 mm off each wall's foot. Read
    /// from the left wall and a square face under the right edge, the fill
    /// and that one sample reach the face (within `end_hole_mm`): before, a
    /// J (the left wall's line passes the underside 9.8 mm from the face).
    /// The sample rises from the fill's last one by 3.8 mm over 1.0 mm: a
    /// wall over the fill, no square face; a U read from where the fill
    /// meets its walls.
    #[test]
    fn a_wall_sample_over_a_fill_is_no_square_face() {
        let tan = 12f64.to_radians().tan();
        let foot = 7.0 - 8.0 * tan;
        let pts: Vec<Point2<f64>> = (0..400)
            .map(|k| -39.9 + 0.2 * k as f64)
            .filter_map(|s: f64| {
                let wall = (7.0 - s.abs()) / tan;
                let h = if s.abs() > 30.0 {
                    Some(-20.0)
                } else if s.abs() >= 7.0 {
                    Some(0.0)
                } else if (-7.0..-5.8).contains(&s) || (6.0..6.2).contains(&s) {
                    Some(-wall)
                } else if s.abs() < foot - 0.2 {
                    Some(-8.0)
                } else {
                    None
                };
                h.map(|h| Point2::new(s, h))
            })
            .collect();
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::U);
        assert!((m.fill_surface().unwrap().depth - 8.0).abs() < 1e-9);
        assert!((m.top_width - 14.0).abs() < 0.2, "width {}", m.top_width);
    }

    /// An empty U (walls 9°, R 5, its arcs' bottoms 14 mm deep and 1.2 mm
    /// apart over a floor 0.1 mm lower) whose walls show no sample (in the
    /// view's shadow with the arcs' first 0.3 mm: each top's last sample,
    /// then the arc), sampled every 0.185 mm with 0.01 mm of noise, the
    /// left edge 0.6 of a spacing beyond its top's last sample (the right
    /// one's phase as it falls). Nothing seen tells where an edge lies
    /// between that sample and the next column's ray: held half a spacing
    /// beyond it, each wall's angle is within half a spacing over the
    /// wall's height of the truth (0.54°; here 0.32° and 0.49°), the width
    /// within a spacing (+0.07 mm). Before, the fit moved the edges out
    /// onto the last samples (the floor's samples pull the arcs' level
    /// down): bevels 0.85° and 1.02° too wide, the width 0.26 mm.
    #[test]
    fn a_u_whose_walls_show_no_sample_holds_its_edges_beyond_the_last_top_samples() {
        let (u, step) = (UnseenWallsU::new(), 0.185);
        let pts = u.sampled(step, 0.6);
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::U);
        let bound = (0.5 * step / u.wall_height).to_degrees();
        for (side, b) in [("left", m.left_bevel), ("right", m.right_bevel)] {
            let err = (b - u.beta).to_degrees();
            assert!(err.abs() < bound, "{side} bevel error {err}° (bound {bound}°)");
        }
        assert!((m.top_width - 2.0 * u.edge).abs() < step, "width {}", m.top_width);
    }

    /// The empty U of the two tests beside this one: walls 9°, R 5,
    /// bottoms 14 mm deep and 1.2 mm apart over a floor 0.1 mm lower.
    struct UnseenWallsU {
        /// The walls' angle (rad).
        beta: f64,
        /// Each edge's distance from the groove's centre along `s`.
        edge: f64,
        /// Each wall's tangent point on its arc, its distance from the
        /// centre along `s`.
        tangent: f64,
        /// Each wall's height from its tangent point to its edge on the top
        /// (h = 0).
        wall_height: f64,
        /// The arcs' radius, the bottoms' depth and half their distance.
        r: f64,
        depth: f64,
        half_gap: f64,
    }

    impl UnseenWallsU {
        fn new() -> Self {
            let (beta, r, depth, half_gap) = (9f64.to_radians(), 5.0, 14.0, 0.6);
            // The left arc's centre, the wall's tangent point on it and its
            // edge on the top (h = 0); the right side mirrors them.
            let (cx, cy) = (-half_gap, -depth + r);
            let (tx, ty) = (cx - r * beta.cos(), cy - r * beta.sin());
            UnseenWallsU {
                beta,
                edge: -(tx + ty * beta.tan()),
                tangent: -tx,
                wall_height: -ty,
                r,
                depth,
                half_gap,
            }
        }

        /// Its walls showing no sample, sampled with 0.01 mm of noise in
        /// columns every `step` over ±40 mm (in a frame 777 mm out along
        /// `s`), phased so that the left top's last sample lies `phase` of
        /// a spacing beyond its edge.
        fn sampled(&self, step: f64, phase: f64) -> Vec<Point2<f64>> {
            let (r, depth, half_gap) = (self.r, self.depth, self.half_gap);
            let cy = -depth + r;
            let first = -(self.edge + phase * step) - step * (40.0 / step).floor();
            let mut state = 0x2545_F491_4F6C_DD1Du64;
            (0..)
                .map(|k| first + step * k as f64)
                .take_while(|s| *s < 40.0)
                .filter_map(|s: f64| {
                    let a = s.abs();
                    let h = if a >= self.edge - 1e-9 {
                        Some(0.0)
                    } else if a > self.tangent - 0.3 {
                        None
                    } else if a > half_gap {
                        Some(cy - (r * r - (a - half_gap).powi(2)).sqrt())
                    } else {
                        Some(-depth - 0.1)
                    };
                    h.map(|h| Point2::new(777.0 + s, 300.0 + h + 0.01 * normal(&mut state)))
                })
                .collect()
        }
    }

    /// An empty U (walls 9°, R 5, bottoms 14 mm deep and 1.2 mm apart over
    /// a floor 0.1 mm lower) whose walls show no sample, sampled with
    /// 0.01 mm of noise every `step` ≈ 0.185 mm, chosen so that the edges
    /// lie a whole number of spacings apart: the left edge 0.95 of a
    /// spacing beyond its top's last sample, the right top's first sample
    /// 0.05 of a spacing beyond its edge. Held half a spacing beyond
    /// (before) those samples, the left edge lies 0.45 of a spacing
    /// outside its true place and the right one as far inside: each
    /// wall's angle alone is off by about that over the wall's height,
    /// the two in opposite directions (before: +0.61° and −0.35°, the
    /// bound 0.54°). Their mean, weighted by the walls' squared heights, is
    /// the U's one `β` (ISO 9692-1): +0.14° on both walls (within 0.3 of
    /// the bound), the included angle as before (+0.27°, the width right).
    #[test]
    fn a_u_whose_walls_show_no_sample_takes_the_mean_of_its_walls_angles() {
        let u = UnseenWallsU::new();
        let step = 2.0 * u.edge / (2.0 * u.edge / 0.185).round();
        let pts = u.sampled(step, 0.95);
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::U);
        let bound = (0.5 * step / u.wall_height).to_degrees();
        for (side, b) in [("left", m.left_bevel), ("right", m.right_bevel)] {
            let err = (b - u.beta).to_degrees();
            assert!(err.abs() < 0.3 * bound, "{side} bevel error {err}° (bound {bound}°)");
        }
        let inc = (m.included_angle - 2.0 * u.beta).to_degrees();
        assert!(inc.abs() < 0.6 * bound, "included angle error {inc}°");
    }

    /// An empty J (t 20, R 5, wall 10°, J face at −1, square face at +1,
    /// the support seen through the gap) beside a plate 0.55 mm lower, the
    /// lower plate's first 1.3 mm of samples in no piece (the piece search
    /// sets such a run aside when a line through it is too short for a
    /// piece). Those samples lie below the higher top's level but on the
    /// lower top's line: the edge moves over them, the top width is the
    /// groove's (before, left inside the edges, they rose like a U's other
    /// wall: no rounded root).
    #[test]
    fn a_lower_tops_samples_set_aside_are_its_top_not_a_wall() {
        let (t, m) = (J_T, 0.55);
        let (h, edge) = j_section(m);
        let pts = sampled(|s| Some(h(s) - t));
        let piece = |keep: &dyn Fn(f64) -> bool| {
            Segment::from_points(pts.iter().copied().filter(|p| keep(p.x)).collect()).unwrap()
        };
        let segments = [piece(&|s| s <= edge), piece(&|s| s >= 2.3)];
        let params = GrooveParams::default();
        let got = rounded_groove(&pts, &segments, &[true, true], 0, 1, (None, None), &params).unwrap();
        assert_eq!(got.class, JointClass::J);
        assert!((got.top_width - (1.0 - edge)).abs() < 0.05, "width {}", got.top_width);
        assert!((got.misalignment + m).abs() < 0.01, "hi-lo {}", got.misalignment);
    }

    /// A narrow J (seed 695 snap 1 of the groove sweep, its laser-plane
    /// profile: wall 10.1° not seen, R 4.04, root gap 0.17) seen at its
    /// arc's upper 3.8 mm and its bottom next to the square face. The
    /// circle of the arc's samples above the lowest ones (R 4.33) puts its
    /// bottom 0.28 mm under the square face's edge, past the half spacing
    /// a J's bottom may cross it by: refit with its samples up to the
    /// lowest ones' middle, it is a J (main: a 60.6° single bevel from the
    /// arc's samples).
    #[test]
    fn a_short_arc_whose_circle_passes_the_square_face_is_refit_with_its_bottom() {
        let profile = testdata(include_str!("testdata/j_short_arc_at_square_face.txt"));
        let m = measure_profile(&profile, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::J);
        assert!(m.root_gap < 0.5, "gap {}", m.root_gap);
        assert!(
            m.left_bevel.to_degrees() < 12.0,
            "wall {:.3} deg",
            m.left_bevel.to_degrees()
        );
    }
}
