//! Per-class groove models of ISO 9692-1, fitted to the profile points
//! ([`template`](super::template)), and the choice among them.
//!
//! The models, in the profile frame (`up` the left plate top's normal):
//!
//! - **V** (1.3): plate top rays from the edges, flanks from the edges to
//!   one root point. Parameters: the two edges, the root, the two tops'
//!   angles.
//! - **Gap** (Y, 1.5; a V with a root gap): flanks from the edges down to
//!   their lower ends (the root faces' tops), root faces dropping from the
//!   ends to the floor seen through the gap when it is seen (a floor
//!   parallel to the left top); parameters as V with two ends for the root,
//!   plus the floor's level.
//! - **Bevel** (1.9): one flank from its edge to its end, the other plate's
//!   square face normal to its top through its edge, the floor when seen.
//!   The square edge's position along its top is not seen from above (the
//!   top stops at it): it stays where the segmentation put it (half a
//!   sample beyond the last top sample) and only its height is fitted.
//!
//! Derived values (width, depth, bevels, gap, root face, area) come from
//! the fitted model's lines through [`derive`], their standard errors from
//! the fit's covariance. Among candidate models the one with the lowest
//! penalised cost ([`TemplateFit::criterion`]) is taken.

use nalgebra::{Point2, Unit, Vector2};
use weldscan_geometry::Line2;

use super::derive::{Derived, Lines, derive};
use super::errors::{PROPAGATED, propagated_values};
use super::lines::{Project, along_s, sample_spacing, top_angle, upward};
use super::measurement::ParameterValues;
use super::pairing::flank_end;
use super::root::ends_at_one_level;
use super::template::{Chains, Extent, FitSettings, Template, TemplateFit, fit_template};
use super::{GrooveParams, Segment};

/// Length (mm) of the plate top rays: longer than any profile.
const RAY_MM: f64 = 1.0e3;

/// Which side's plate has the square face of a single bevel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum SquareSide {
    Left,
    Right,
}

/// A groove model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Shape {
    /// Flanks meeting at a root point.
    V,
    /// Flanks ending apart (root gap), root faces, the floor when seen.
    Gap { floor: bool },
    /// One flank, one square face (its edge's position along the top fixed
    /// at `edge`, its height moved along `normal`), the floor when seen.
    Bevel {
        square: SquareSide,
        edge: Point2<f64>,
        normal: Vector2<f64>,
        floor: bool,
    },
}

/// A shape with the sign of "up" in the frame (`h` grows upwards for
/// `sign > 0`).
struct Model {
    shape: Shape,
    sign: f64,
}

fn dir(phi: f64) -> Vector2<f64> {
    Vector2::new(phi.cos(), phi.sin())
}

/// Geometry of a shape's parameters.
struct Geometry {
    el: Point2<f64>,
    er: Point2<f64>,
    /// Lower ends of the left and right flank (the root twice for a V; the
    /// square face's point at the flank end's level for a bevel).
    al: Point2<f64>,
    ar: Point2<f64>,
    phi_l: f64,
    phi_r: f64,
    floor: Option<f64>,
}

impl Model {
    fn up(&self, phi: f64) -> Vector2<f64> {
        Vector2::new(-phi.sin(), phi.cos()) * self.sign
    }

    fn geometry(&self, p: &[f64]) -> Option<Geometry> {
        if p.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let pt = |i: usize| Point2::new(p[i], p[i + 1]);
        // A flank end below the floor is where its flank meets the floor
        // (no root face): the model cannot reach under what it stands on.
        let on_floor = |edge: Point2<f64>, end: Point2<f64>, floor: Option<f64>, phi_l: f64| -> Point2<f64> {
            let up = self.up(phi_l);
            match floor {
                Some(f) if up.dot(&end.coords) < f => {
                    let along = up.dot(&(end - edge));
                    if along.abs() < 1e-12 {
                        end
                    } else {
                        edge + (end - edge) * ((f - up.dot(&edge.coords)) / along)
                    }
                }
                _ => end,
            }
        };
        let g = match self.shape {
            Shape::V => Geometry {
                el: pt(0),
                al: pt(2),
                ar: pt(2),
                er: pt(4),
                phi_l: p[6],
                phi_r: p[7],
                floor: None,
            },
            Shape::Gap { floor } => {
                let floor = floor.then(|| p[10]);
                Geometry {
                    el: pt(0),
                    al: on_floor(pt(0), pt(2), floor, p[8]),
                    ar: on_floor(pt(6), pt(4), floor, p[8]),
                    er: pt(6),
                    phi_l: p[8],
                    phi_r: p[9],
                    floor,
                }
            }
            Shape::Bevel {
                square,
                edge,
                normal,
                floor,
            } => {
                let (phi_l, phi_r) = (p[5], p[6]);
                let floor = floor.then(|| p[7]);
                // The flank's end and its level on the square face.
                let (el, al, ar, er) = match square {
                    SquareSide::Right => {
                        let (el, er) = (pt(0), edge + normal * p[4]);
                        let al = on_floor(el, pt(2), floor, phi_l);
                        let up_r = self.up(phi_r);
                        (el, al, er - up_r * (up_r.dot(&(er - al))), er)
                    }
                    SquareSide::Left => {
                        let (el, er) = (edge + normal * p[0], pt(3));
                        let ar = on_floor(er, pt(1), floor, phi_l);
                        let up_l = self.up(phi_l);
                        (el, el - up_l * (up_l.dot(&(el - ar))), ar, er)
                    }
                };
                Geometry {
                    el,
                    al,
                    ar,
                    er,
                    phi_l,
                    phi_r,
                    floor,
                }
            }
        };
        Some(g)
    }

    fn len(&self) -> usize {
        match self.shape {
            Shape::V => 8,
            Shape::Gap { floor } => 10 + usize::from(floor),
            Shape::Bevel { floor, .. } => 7 + usize::from(floor),
        }
    }

    /// The model's lines (tops, flanks or square faces), with its ends and
    /// floor, the support and the rest taken from `base`.
    fn lines(&self, p: &[f64], base: &Lines) -> Option<Lines> {
        let g = self.geometry(p)?;
        let top = |at: Point2<f64>, phi: f64| Line2::from_point_direction(&at, &dir(phi)).ok();
        let top_l = top(g.el, g.phi_l)?;
        let top_r = top(g.er, g.phi_r)?;
        let (flank_l, flank_r) = match self.shape {
            Shape::Bevel {
                square: SquareSide::Left,
                ..
            } => (
                Line2::from_point_direction(&g.el, &self.up(g.phi_l)).ok()?,
                Line2::through(&g.ar, &g.er).ok()?,
            ),
            Shape::Bevel {
                square: SquareSide::Right,
                ..
            } => (
                Line2::through(&g.el, &g.al).ok()?,
                Line2::from_point_direction(&g.er, &self.up(g.phi_r)).ok()?,
            ),
            _ => (Line2::through(&g.el, &g.al).ok()?, Line2::through(&g.ar, &g.er).ok()?),
        };
        let up = self.up(g.phi_l);
        let floor = g.floor.map(|f| Line2 {
            normal: Unit::new_unchecked(up),
            distance: f,
        });
        Some(Lines {
            top_l,
            flank_l,
            flank_r,
            top_r,
            ends: (!matches!(self.shape, Shape::V)).then_some((g.al, g.ar)),
            floor,
            bottom: None,
            meets_floor: false,
            ..*base
        })
    }
}

impl Template for Model {
    fn len(&self) -> usize {
        Model::len(self)
    }

    fn chains(&self, p: &[f64]) -> Option<Chains> {
        let g = self.geometry(p)?;
        let far_l = g.el - dir(g.phi_l) * RAY_MM;
        let far_r = g.er + dir(g.phi_r) * RAY_MM;
        let up = self.up(g.phi_l);
        let drop = |a: Point2<f64>, f: f64| a - up * (up.dot(&a.coords) - f);
        Some(match (self.shape, g.floor) {
            (Shape::V, _) => vec![vec![far_l, g.el, g.al, g.er, far_r]],
            (_, Some(f)) => vec![vec![far_l, g.el, g.al, drop(g.al, f), drop(g.ar, f), g.ar, g.er, far_r]],
            // Without a floor the flank ends are the last points seen; a
            // single bevel's square face, not seen from above, is no part
            // of the chains (it would take floor or fill points in).
            (
                Shape::Bevel {
                    square: SquareSide::Right,
                    ..
                },
                None,
            ) => vec![vec![far_l, g.el, g.al], vec![g.er, far_r]],
            (
                Shape::Bevel {
                    square: SquareSide::Left,
                    ..
                },
                None,
            ) => vec![vec![far_l, g.el], vec![g.ar, g.er, far_r]],
            (_, None) => vec![vec![far_l, g.el, g.al], vec![g.ar, g.er, far_r]],
        })
    }
}

/// A fitted model with what it gives.
pub(super) struct ModelFit {
    /// The derived values.
    pub(super) derived: Derived,
    /// Standard errors of the derived values (internal units).
    pub(super) standard_errors: ParameterValues,
    /// The floor seen through the gap, when the model has one.
    pub(super) floor: Option<Line2>,
}

/// The points the models are fitted to: those between the outer ends of
/// the two plate tops; the root region's (within `root_radius` of `root`:
/// root faces, a narrow gap's floor) all, up to half of `max_points`, the
/// rest of the groove's (within `margin` of the edges) thinned to a
/// quarter, the tops' to the rest.
pub(super) fn fit_points(
    points: &[Point2<f64>],
    tops: (&Segment, &Segment),
    edges: (Point2<f64>, Point2<f64>),
    (root, root_radius): (Point2<f64>, f64),
    margin: f64,
    max_points: usize,
) -> Vec<Point2<f64>> {
    let (s0, s1) = (tops.0.s_range().0, tops.1.s_range().1);
    let (g0, g1) = (edges.0.x.min(edges.1.x) - margin, edges.0.x.max(edges.1.x) + margin);
    // Which of the three sets a point belongs to (bottom, groove, tops),
    // if any.
    let set = |p: &Point2<f64>| {
        if p.x >= g0 && p.x <= g1 {
            Some(if (*p - root).norm() <= root_radius { 0 } else { 1 })
        } else {
            (p.x >= s0 && p.x <= s1).then_some(2)
        }
    };
    // Counted first, then every `stride[k]`-th point of set `k` taken, in
    // one pass without growing three copies of the points.
    let mut counts = [0usize; 3];
    for k in points.iter().filter_map(set) {
        counts[k] += 1;
    }
    let caps = [
        max_points / 2,
        max_points / 4,
        max_points - max_points / 2 - max_points / 4,
    ];
    let stride: [usize; 3] = std::array::from_fn(|k| counts[k].div_ceil(caps[k].max(1)).max(1));
    let mut parts: [Vec<Point2<f64>>; 3] = std::array::from_fn(|k| Vec::with_capacity(counts[k].div_ceil(stride[k])));
    // Points of each set still to skip before the next one taken.
    let mut skip = [0usize; 3];
    for p in points {
        if let Some(k) = set(p) {
            if skip[k] == 0 {
                parts[k].push(*p);
                skip[k] = stride[k];
            }
            skip[k] -= 1;
        }
    }
    let [mut out, groove, outer] = parts;
    out.extend(groove);
    out.extend(outer);
    out
}

/// The starting parameters of `shape` from the lines' key points.
fn start(shape: &Shape, d: &Derived, lines: &Lines, floor: Option<f64>) -> Vec<f64> {
    let (phi_l, phi_r) = (top_angle(&lines.top_l), top_angle(&lines.top_r));
    let (al, ar) = d.ends.unwrap_or((d.root, d.root));
    let f = floor.unwrap_or(0.0);
    let mut p = match shape {
        Shape::V => vec![
            d.left_edge.x,
            d.left_edge.y,
            d.root.x,
            d.root.y,
            d.right_edge.x,
            d.right_edge.y,
        ],
        Shape::Gap { .. } => vec![
            d.left_edge.x,
            d.left_edge.y,
            al.x,
            al.y,
            ar.x,
            ar.y,
            d.right_edge.x,
            d.right_edge.y,
        ],
        Shape::Bevel {
            square: SquareSide::Right,
            ..
        } => vec![d.left_edge.x, d.left_edge.y, al.x, al.y, 0.0],
        Shape::Bevel {
            square: SquareSide::Left,
            ..
        } => vec![0.0, ar.x, ar.y, d.right_edge.x, d.right_edge.y],
    };
    p.extend([phi_l, phi_r]);
    let with_floor = match shape {
        Shape::V => false,
        Shape::Gap { floor } | Shape::Bevel { floor, .. } => *floor,
    };
    if with_floor {
        p.push(f);
    }
    p
}

/// The floor's level (along the left top's upward normal) seen between
/// the flank ends: the median of the points between them (along `s`) off
/// both flank lines by more than `off` and not above the higher end by
/// more, when at least `min_points`.
fn floor_level(
    points: &[Point2<f64>],
    lines: &Lines,
    ends: (Point2<f64>, Point2<f64>),
    up: Vector2<f64>,
    off: f64,
    min_points: usize,
) -> Option<f64> {
    let (a, b) = ends;
    let (s0, s1) = (a.x.min(b.x), a.x.max(b.x));
    let highest = up.dot(&a.coords).max(up.dot(&b.coords));
    let mut levels: Vec<f64> = points
        .iter()
        .filter(|p| {
            p.x > s0
                && p.x < s1
                && lines.flank_l.signed_distance(p).abs() > off
                && lines.flank_r.signed_distance(p).abs() > off
        })
        .map(|p| up.dot(&p.coords))
        .filter(|h| *h < highest + off)
        .collect();
    if levels.len() < min_points.max(1) {
        return None;
    }
    weldscan_geometry::median(&mut levels)
}

/// What [`fit_models`] starts from: the lines measurement's lines, values,
/// the segments of the tops and flanks, and its choice of class.
pub(super) struct Start<'a> {
    pub(super) lines: &'a Lines,
    pub(super) derived: &'a Derived,
    pub(super) tops: (&'a Segment, &'a Segment),
    /// Left and right flank pieces (`None`: a square face).
    pub(super) flanks: (Option<&'a Segment>, Option<&'a Segment>),
    /// The flanks' walked lower ends moved down to where the floor seen
    /// through the gap begins (`end_at_floor_edge`), when they were.
    pub(super) floor_edges: (Option<Point2<f64>>, Option<Point2<f64>>),
}

/// Fits the candidate models of the joint the lines show and returns the
/// one with the lowest penalised cost; `None` when no model could be fitted.
///
/// Candidates: a single bevel's bevel model, with the floor when one is
/// seen; for two flanks whose ends the segmentation found apart,
/// the gap model (with the floor when seen); for two flanks meeting, the
/// V model and the gap model started from the flank pieces' lowest points
/// (a Y whose root faces the segmentation did not separate) when a floor
/// shows between them (a narrow gap's floor in one or two samples where
/// both flanks' walked ends reach it) or the V's root is not seen; the V
/// only when a point is seen near its root.
pub(super) fn fit_models(points: &[Point2<f64>], s: &Start, params: &GrooveParams) -> Option<ModelFit> {
    let (lines, d) = (s.lines, s.derived);
    let sign = upward(&lines.top_l).y.signum();
    let up = upward(&lines.top_l);
    let pts = fit_points(
        points,
        s.tops,
        (d.left_edge, d.right_edge),
        (d.root, params.max_root_gap_mm),
        params.corner_trim_mm,
        params.fit_max_points,
    );
    let settings = FitSettings {
        cauchy_mm: params.fit_cauchy_mm,
        max_iterations: params.fit_max_iterations,
    };
    let below = params.line_threshold_mm;
    // A floor line's level along `up` where it lies under the gap (its
    // normal may lean off `up`: its distance from the origin is no level
    // there).
    let floor_of = |ends: (Point2<f64>, Point2<f64>)| {
        lines
            .floor
            .map(|f| up.dot(&f.project(&nalgebra::center(&ends.0, &ends.1)).coords))
            .or_else(|| floor_level(&pts, lines, ends, up, below, 3))
    };
    // A floor farther below a single bevel's flank end than the largest
    // root face (`max_root_face_mm`) is not its root face's foot (a K's
    // other side opening below its root face, a table under bars): the
    // bevel model leaves it out (with it, the flank stretches down to it;
    // the gap model keeps its floor, which explains the points seen
    // through the gap, and its root face is dropped after the fit).
    let near = |f: f64, (a, b): (Point2<f64>, Point2<f64>)| {
        up.dot(&a.coords).min(up.dot(&b.coords)) - f <= params.max_root_face_mm
    };
    let mut candidates: Vec<(Shape, Vec<f64>)> = Vec::new();
    let mut drop_below: Option<f64> = None;
    let mut add = |shape: Shape, derived: &Derived, floor: Option<f64>| {
        candidates.push((shape, start(&shape, derived, lines, floor)));
    };
    // Two flanks' ends at one level where one stopped over a hole
    // (`ends_at_one_level`).
    let one_level = |(a, b): (Point2<f64>, Point2<f64>), fl: &Segment, fr: &Segment| {
        let spacing = |sg: &Segment| sample_spacing(&sg.points).unwrap_or(0.0);
        ends_at_one_level(
            points,
            (&lines.flank_l, &lines.flank_r),
            (a, b),
            up,
            d.misalignment,
            (spacing(fl), spacing(fr)),
            params,
        )
    };
    match s.flanks {
        (Some(fl), Some(fr)) if d.ends.is_some() => {
            let ends = one_level(d.ends?, fl, fr);
            let g = Derived {
                ends: Some(ends),
                ..d.clone()
            };
            let f = floor_of(ends);
            add(Shape::Gap { floor: f.is_some() }, &g, f);
        }
        (Some(fl), Some(fr)) => {
            // Flanks meet only where that is seen: a V whose root has no
            // point within `end_hole_mm` (the hole that ends a flank) has
            // its flanks ending apart over a hole, which the gap model
            // explains as well with nothing predicted where nothing is seen
            // (checked again on the fitted root).
            let root_seen = seen_near(&pts, d.root, params.end_hole_mm);
            if root_seen {
                add(Shape::V, d, None);
            }
            // Each flank's end: its piece's lowest point, or lower where
            // its walk was moved down to the floor's edge (past samples no
            // piece holds: a hole in the flank), at one level.
            let lower = |p: Point2<f64>, edge: Option<Point2<f64>>| match edge {
                Some(e) if up.dot(&e.coords) < up.dot(&p.coords) => e,
                _ => p,
            };
            let ends = one_level(
                (
                    lower(lines.flank_l.project(fl.points.last()?), s.floor_edges.0),
                    lower(lines.flank_r.project(fr.points.first()?), s.floor_edges.1),
                ),
                fl,
                fr,
            );
            let g = Derived {
                ends: Some(ends),
                ..d.clone()
            };
            // The gap model where a gap shows: a floor between the flank
            // pieces' ends, or no point at the V's root.
            let f = floor_of(ends);
            if f.is_some() || !root_seen {
                add(Shape::Gap { floor: f.is_some() }, &g, f);
            } else if let Some(f) = floor_level(&pts, lines, ends, up, below, 1) {
                // A narrow gap's floor in fewer than three samples off the
                // flank lines' bands (as for the single bevel below): the
                // gap model with a floor at their level is tried beside
                // the V, which would put its root below the floor seen,
                // where both flanks reach down to it: each flank's walked
                // end (`flank_end`) within a sample spacing and the line
                // threshold of the floor, as for a single bevel's flank on
                // a narrow floor. A Y's flanks end a root face higher
                // (the walk backs up over the jump to a floor sample in
                // line with the flank); the gap model without root faces
                // would stretch them down to the floor.
                let reaches = |seg: &Segment, pts: &mut dyn Iterator<Item = Point2<f64>>| {
                    flank_end(&seg.line, pts, points, params)
                        .is_some_and(|(e, step)| (up.dot(&e.coords) - f).abs() <= below + step)
                };
                if reaches(fl, &mut fl.points.iter().copied()) && reaches(fr, &mut fr.points.iter().rev().copied()) {
                    add(Shape::Gap { floor: true }, &g, Some(f));
                }
            }
        }
        (fl, _) => {
            let square = if fl.is_none() {
                SquareSide::Left
            } else {
                SquareSide::Right
            };
            let (edge, top) = match square {
                SquareSide::Left => (d.left_edge, &lines.top_l),
                SquareSide::Right => (d.right_edge, &lines.top_r),
            };
            let normal = upward(top);
            let ends = d.ends.unwrap_or((d.root, d.root));
            // With a floor seen in the gap, the model with the floor (the
            // one without would stretch its flank over the floor's points).
            let seen = floor_of(ends);
            let f = seen.filter(|f| near(*f, ends));
            // A far floor's points are no part of the model either (the
            // flank would stretch to them): only points down to the
            // largest root face below the flank end are fitted.
            if seen.is_some() && f.is_none() {
                drop_below = Some(up.dot(&ends.0.coords).min(up.dot(&ends.1.coords)) - params.max_root_face_mm);
            }
            let bevel = |floor: bool| Shape::Bevel {
                square,
                edge,
                normal,
                floor,
            };
            add(bevel(f.is_some()), d, f);
            // A narrow gap shows its floor in few samples: the bands of the
            // line threshold along the flank and the square face leave
            // fewer than three between them (a 1 mm gap sampled every
            // 0.2 mm under a 45° flank leaves two). The model with a floor
            // started at their level is tried too; the criterion chooses,
            // and the fitted floor must keep three points (below).
            if f.is_none()
                && let Some(f) = floor_level(&pts, lines, ends, up, below, 1).filter(|f| near(*f, ends))
            {
                add(bevel(true), d, Some(f));
            }
        }
    }
    let pts: Vec<Point2<f64>> = match drop_below {
        Some(h) => pts.into_iter().filter(|q| up.dot(&q.coords) >= h).collect(),
        None => pts,
    };
    // Simplest first; a model every fitted point lies within the line
    // threshold of leaves a richer one nothing to explain.
    let mut best: Option<(Model, TemplateFit, Derived, f64)> = None;
    let extent = Extent::of(&pts, params.max_root_gap_mm)?;
    for (shape, p0) in candidates {
        if best
            .as_ref()
            .is_some_and(|b| b.1.max_residual <= params.line_threshold_mm)
        {
            break;
        }
        let model = Model { shape, sign };
        let Some(fit) = fit_template(&model, &p0, &pts, &settings) else {
            continue;
        };
        let Some(derived) = model.lines(&fit.p, lines).and_then(|l| derive(&l)) else {
            continue;
        };
        // A fit whose corners leave the points' extent (by more than the
        // largest root gap) has diverged.
        let corners = [derived.left_edge, derived.right_edge, derived.root];
        if !corners
            .iter()
            .chain(derived.ends.iter().flat_map(|(a, b)| [a, b]))
            .all(|c| extent.holds(c))
        {
            continue;
        }
        if shape == Shape::V && !seen_near(&pts, derived.root, params.end_hole_mm) {
            continue;
        }
        // Flank ends that crossed (the left one right of the right one, a
        // flank past the square face) are no groove: two flanks stretched
        // down to a floor past each other explain its points as well as
        // root faces do.
        if let Some((a, b)) = derived.ends
            && (b - a).dot(&along_s(&lines.top_l)) < -params.line_threshold_mm
        {
            continue;
        }
        // A floor must keep the points it was started from (robust
        // losses let a floor they left drift away).
        let floor = model.lines(&fit.p, lines).and_then(|l| l.floor);
        if let (Some(f), Some((a, b))) = (floor, derived.ends) {
            let (s0, s1) = (a.x.min(b.x), a.x.max(b.x));
            let on = pts
                .iter()
                .filter(|q| q.x >= s0 && q.x <= s1 && f.signed_distance(q).abs() <= params.line_threshold_mm)
                .count();
            if on < 3 {
                continue;
            }
        }
        let criterion = fit.criterion(params.model_penalty);
        if best.as_ref().is_none_or(|b| criterion < b.3) {
            best = Some((model, fit, derived, criterion));
        }
    }
    let (model, fit, derived, _) = best?;
    let standard_errors = standard_errors(&model, &fit, s.lines);
    let floor = model.lines(&fit.p, lines).and_then(|l| l.floor);
    Some(ModelFit {
        derived,
        standard_errors,
        floor,
    })
}

/// Whether a point lies within `radius` of `at`.
fn seen_near(points: &[Point2<f64>], at: Point2<f64>, radius: f64) -> bool {
    points.iter().any(|q| (q - at).norm() <= radius)
}

/// The derived values' standard errors from the fit's covariance.
fn standard_errors(model: &Model, fit: &TemplateFit, base: &Lines) -> ParameterValues {
    let se = fit.propagate(|p| {
        let l = model.lines(p, base)?;
        derive(&l).map(|d| propagated_values(&d))
    });
    let mut out = ParameterValues::default();
    if let Some(se) = se {
        for (p, e) in PROPAGATED.into_iter().zip(se) {
            out.set(p, Some(e));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::template::testing::{normal, ray_profile};
    use super::*;

    fn model_profile(shape: Shape, p: &[f64], step: f64) -> Vec<Point2<f64>> {
        ray_profile(&Model { shape, sign: 1.0 }, p, step)
    }

    fn settings() -> FitSettings {
        FitSettings {
            cauchy_mm: 0.1,
            max_iterations: 50,
        }
    }

    /// Exact recovery from noise-free samples every 0.05 mm: every
    /// parameter to 1e-6, but a flank end where the flank meets a root face
    /// or square face seen edge-on (`ends`: its coordinates' indices), which
    /// is known to a sample along its flank (its flank's direction to 1e-6).
    fn recovers(shape: Shape, truth: &[f64], ends: &[usize]) {
        let pts = model_profile(shape, truth, 0.05);
        let m = Model { shape, sign: 1.0 };
        let start: Vec<f64> = truth
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.03 * (i % 3) as f64)
            .collect();
        let f = fit_template(&m, &start, &pts, &settings()).unwrap();
        for (i, (a, b)) in f.p.iter().zip(truth).enumerate() {
            let tol = if ends.contains(&i) { 0.1 } else { 1e-6 };
            assert!((a - b).abs() < tol, "{shape:?}: {:?} vs {truth:?}", f.p);
        }
        let (g, t) = (m.geometry(&f.p).unwrap(), m.geometry(truth).unwrap());
        let slope = |a: Point2<f64>, b: Point2<f64>| (b - a).normalize();
        assert!((slope(g.el, g.al) - slope(t.el, t.al)).norm() < 1e-6);
        assert!((slope(g.ar, g.er) - slope(t.ar, t.er)).norm() < 1e-6);
    }

    #[test]
    fn gap_and_bevel_models_are_recovered_exactly_from_their_own_samples() {
        // A Y: ends 1.5 mm above a floor at −12, 3 mm apart.
        recovers(
            Shape::Gap { floor: true },
            &[-10.0, 0.0, -1.5, -10.5, 1.5, -10.4, 10.0, 0.3, 0.01, 0.02, -12.0],
            &[2, 3, 4, 5],
        );
        // A single bevel with its square face on the right at s = 2.
        recovers(
            Shape::Bevel {
                square: SquareSide::Right,
                edge: Point2::new(2.0, 0.2),
                normal: Vector2::y(),
                floor: true,
            },
            &[-10.0, 0.0, 0.5, -10.0, 0.1, 0.01, 0.0, -11.0],
            &[2, 3],
        );
    }

    /// The measurement of `h(s)` seen by vertical rays every 0.2 mm over
    /// s ∈ [−30, 30), at four column phases (0, 0.05, 0.1, 0.15 mm).
    fn at_column_phases(h: impl Fn(f64) -> f64) -> impl Iterator<Item = (f64, crate::GrooveMeasurement)> {
        [0.0, 0.05, 0.1, 0.15].into_iter().map(move |phase| {
            let pts: Vec<Point2<f64>> = (0..300)
                .map(|i| -30.0 + phase + 0.2 * i as f64)
                .map(|s| Point2::new(s, h(s)))
                .collect();
            (phase, crate::measure_profile(&pts, &GrooveParams::default()).unwrap())
        })
    }

    /// A single bevel (45°, 15 mm deep) with a 1 mm root gap whose floor
    /// is seen in vertical rays every 0.2 mm, at several column phases:
    /// the bands of the line threshold along the flank and the square face
    /// leave two or three floor samples off both. The floor is fitted (depth
    /// 15 within 0.02 mm: without the floor the flank end slid down the
    /// flank's extension by 0.6 mm), the gap within a sample spacing.
    #[test]
    fn a_narrow_single_bevel_gap_keeps_its_floor() {
        let h = |s: f64| {
            if s < -15.5 {
                0.0
            } else if s < -0.5 {
                -(s + 15.5)
            } else if s < 0.5 {
                -15.0
            } else {
                0.0
            }
        };
        for (phase, m) in at_column_phases(h) {
            assert!((m.depth - 15.0).abs() < 0.02, "phase {phase}: depth {}", m.depth);
            assert!((m.root_gap - 1.0).abs() < 0.2, "phase {phase}: gap {}", m.root_gap);
        }
    }

    /// A V through a 15 mm plate on bars (30° bevels, a 2 mm root gap, no
    /// root face: nothing seen below the flanks) in vertical rays every
    /// 0.2 mm, at several column phases, the right flank's last 3 mm not
    /// seen (a steep flank misses samples near the root). Its end is put at
    /// the left one's level: depth 15 within 0.4 mm (the left flank's
    /// sample step in height), the gap 2 within 0.45 mm (each end known to
    /// a column of 0.2 mm; before, the right end stayed at its last
    /// sample: depth 1.5 mm short, the gap 1.7 mm wide).
    #[test]
    fn a_flank_end_over_a_hole_is_put_at_the_other_ones_level() {
        let t = 30f64.to_radians().tan();
        let edge = 1.0 + 15.0 * t;
        let h = |s: f64| -> Option<f64> {
            if s.abs() >= edge {
                Some(0.0)
            } else if s.abs() > 1.0 {
                let v = -(edge - s.abs()) / t;
                (s < 0.0 || v > -12.0).then_some(v)
            } else {
                None
            }
        };
        for phase in [0.0, 0.05, 0.1, 0.15] {
            let pts: Vec<Point2<f64>> = (0..300)
                .map(|i| -30.0 + phase + 0.2 * i as f64)
                .filter_map(|s| Some(Point2::new(s, h(s)?)))
                .collect();
            let m = crate::measure_profile(&pts, &GrooveParams::default()).unwrap();
            assert!((m.depth - 15.0).abs() < 0.4, "phase {phase}: depth {}", m.depth);
            assert!((m.root_gap - 2.0).abs() < 0.45, "phase {phase}: gap {}", m.root_gap);
        }
    }

    /// A V (30° bevels, 10 mm deep) with a 0.7 mm root gap whose floor is
    /// seen in vertical rays every 0.2 mm, at several column phases: the
    /// flanks run down to the floor and the line threshold's bands along
    /// them leave one or two floor samples off both. The gap model with
    /// that floor is tried (the V alone put its root 0.6 mm below the
    /// floor): depth 10 within 0.05 mm, the gap within a sample spacing.
    #[test]
    fn a_narrow_v_gap_keeps_its_floor() {
        let t = 30f64.to_radians().tan();
        let h = |s: f64| {
            let flank = 0.35 + 10.0 * t;
            if s.abs() > flank {
                0.0
            } else if s.abs() > 0.35 {
                -(flank - s.abs()) / t
            } else {
                -10.0
            }
        };
        for (phase, m) in at_column_phases(h) {
            assert!((m.depth - 10.0).abs() < 0.05, "phase {phase}: depth {}", m.depth);
            assert!((m.root_gap - 0.7).abs() < 0.2, "phase {phase}: gap {}", m.root_gap);
        }
    }

    #[test]
    fn standard_errors_match_the_scatter_of_noisy_draws() {
        // A V sampled every 0.1 mm with 0.02 mm noise, 60 seeded draws: the
        // reported standard errors of width, depth and included angle are
        // within a factor 1.5 of the draws' standard deviations.
        let truth = [-10.0, 0.0, 0.0, -12.0, 10.0, 0.0, 0.0, 0.0];
        let clean = model_profile(Shape::V, &truth, 0.1);
        let m = Model {
            shape: Shape::V,
            sign: 1.0,
        };
        let value = |p: &[f64]| -> Option<[f64; 3]> {
            let g = m.geometry(p)?;
            let (a, b) = (g.el - g.al, g.er - g.al);
            let angle = (a.dot(&b) / (a.norm() * b.norm())).acos();
            Some([g.er.x - g.el.x, 0.5 * (g.el.y + g.er.y) - g.al.y, angle])
        };
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let (mut values, mut errors) = (Vec::new(), Vec::new());
        for _ in 0..60 {
            let pts: Vec<Point2<f64>> = clean
                .iter()
                .map(|p| Point2::new(p.x, p.y + 0.02 * normal(&mut state)))
                .collect();
            let f = fit_template(&m, &truth, &pts, &settings()).unwrap();
            values.push(value(&f.p).unwrap());
            errors.push(f.propagate(value).unwrap());
        }
        for k in 0..3 {
            let n = values.len() as f64;
            let mean = values.iter().map(|v| v[k]).sum::<f64>() / n;
            let sd = (values.iter().map(|v| (v[k] - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let se = errors.iter().map(|e| e[k]).sum::<f64>() / n;
            assert!(se / sd < 1.5 && sd / se < 1.5, "value {k}: reported {se}, scatter {sd}");
        }
    }

    #[test]
    fn a_v_model_is_recovered_exactly_from_its_own_samples() {
        let truth = [-10.0, 0.0, 0.3, -12.0, 10.0, 0.5, 0.01, 0.02];
        let pts = model_profile(Shape::V, &truth, 0.05);
        let m = Model {
            shape: Shape::V,
            sign: 1.0,
        };
        let start: Vec<f64> = truth
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.05 * (i % 3) as f64)
            .collect();
        let f = fit_template(
            &m,
            &start,
            &pts,
            &FitSettings {
                cauchy_mm: 0.1,
                max_iterations: 50,
            },
        )
        .unwrap();
        for (a, b) in f.p.iter().zip(&truth) {
            assert!((a - b).abs() < 1e-6, "{:?}", f.p);
        }
    }

    #[test]
    fn plates_on_bars_over_a_root_gap_give_no_thickness() {
        // A V of 20° bevels on plates 30 mm thick on bars, the flanks ending
        // 4 mm apart over a hole (nothing seen through the gap), the right
        // one's last 2 mm in shadow; the table beside the plates 71 mm
        // below their tops, as far below the flank lines' crossing (35.5
        // mm deep, 2 mm in shadow: ends at different levels) as an X's back side would be. The model's root is the
        // flank ends over a hole: the table is no underside (before the
        // supports were checked against the model it counted as an X's
        // back side, the thickness the table's depth). The shadowed end is
        // put at the other one's level (`ends_at_one_level`).
        let tan = 20f64.to_radians().tan();
        let edge = 2.0 + 30.0 * tan;
        let pts: Vec<Point2<f64>> = (0..2400)
            .map(|k| -60.0 + 0.05 * k as f64)
            .filter_map(|s: f64| {
                let h = if s.abs() > 40.0 {
                    -71.0
                } else if s.abs() >= edge {
                    0.0
                } else if s <= -2.0 {
                    -30.0 + (-2.0 - s) / tan
                } else if s >= 2.0 + 2.0 * tan {
                    -30.0 + (s - 2.0) / tan
                } else {
                    return None;
                };
                Some(Point2::new(s, h))
            })
            .collect();
        let m = crate::measure_profile(&pts, &GrooveParams::default()).unwrap();
        // The gap between the flank ends at one level: 4 mm (before, the
        // shadowed end's 2 mm × tan 20° offset was added).
        assert!((m.root_gap - 4.0).abs() < 0.2, "gap {}", m.root_gap);
        assert_eq!(m.thickness, None);
        assert!(matches!(
            m.thickness_unseen,
            Some(crate::ThicknessUnseen::SupportBelowGroove { .. })
        ));
    }

    #[test]
    fn a_floor_far_below_the_root_faces_gives_no_root_face() {
        // A 90° V opening 22 mm wide, its flanks ending 10 mm down 2 mm
        // apart, the floor seen through the gap 10 mm lower still (an X's
        // other side opens below the root face): no root face, and the
        // area is the trapezoid above the root, (22 + 2) / 2 × 10.
        let pts: Vec<Point2<f64>> = (0..1600)
            .map(|k| -40.025 + 0.05 * k as f64)
            .map(|s: f64| {
                let h = if s.abs() < 1.0 {
                    -20.0
                } else if s.abs() < 11.0 {
                    -(11.0 - s.abs())
                } else {
                    0.0
                };
                Point2::new(s, h)
            })
            .collect();
        let m = crate::measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.root_face, None);
        assert!((m.root_gap - 2.0).abs() < 0.1, "gap {}", m.root_gap);
        assert!((m.depth - 10.0).abs() < 0.1, "depth {}", m.depth);
        let trapezoid = 0.5 * (22.0 + 2.0) * 10.0;
        assert!((m.area / trapezoid - 1.0).abs() < 0.01, "area {}", m.area);
    }
}
