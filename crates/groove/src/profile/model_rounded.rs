//! Models of the rounded-root grooves of ISO 9692-1 (U, 1.8; J, 1.11),
//! fitted to the profile points ([`template`](super::template)) like the
//! V, gap and bevel models of [`model`](super::model).
//!
//! In the profile frame (`up` the left plate top's normal, `along` its
//! direction towards growing `s`), a rounded side is the plate top ray to
//! its edge, a straight wall from the edge at `β` from its top's normal,
//! and an arc of radius `R` tangent to the wall whose lowest point (the
//! root face's top) lies at the level `h_b` (along the left top's `up`);
//! the arc's centre is `R` above that point, so the arc ends horizontal at
//! the root face, which drops (unseen from above) to the floor. A square
//! face (the J's other side) is normal to its top through its edge; its
//! edge's position along the top is not seen from above (the top stops at
//! it) and stays where the segmentation put it, only its height is fitted.
//!
//! - **U**: `[el.s, el.h, er.s, er.h, φ_l, φ_r, β_l, β_r, R, h_b]`, plus
//!   the floor's level when a floor is seen through the gap.
//! - **J**: the rounded side's edge `(s, h)`, the square edge's height
//!   along its top's normal, `φ_l, φ_r, β, R, h_b`, plus the floor's level.
//!
//! A rounded side whose wall shows no sample (a steep wall in the view's
//! shadow: the top's last sample, then the arc) has its edge held along
//! the top like a square edge ([`HeldEdge`]): only its height is fitted,
//! one parameter instead of two. Nothing seen fixes where such an edge
//! lies between the top's last sample and the next column's ray; free, the
//! fit moved it onto the last sample (half a spacing out, the wall's angle
//! by that over the wall's height).
//!
//! The arcs are the template's arc primitives (exact distances); the
//! derived values (width, depth, wall angles, gap, root face, R, area) have standard
//! errors by first-order propagation of the fit's covariance.

use nalgebra::{Point2, Vector2};

use super::measurement::ParameterValues;
use super::model::{SquareSide, fit_points};
use super::template::{Chains, Extent, FitSettings, Stop, Template, TemplateArc, TemplateFit, fit_template_until};
use super::{GrooveParams, Segment};
use crate::GrooveParameter;

/// Length (mm) of the plate top rays: longer than any profile.
const RAY_MM: f64 = 1.0e3;

/// A rounded model's fit stops once an iteration lowers the cost by less
/// than this fraction of the residual variance ([`Stop::Variance`]): the
/// iterations converge linearly (each lowers the cost by about a quarter
/// of the previous), the rest of the descent then changes the cost by a
/// few thousandths of σ², the parameters by about a tenth of their standard
/// errors or less.
const STOP_VARIANCE: f64 = 1e-2;

/// A rounded side's edge held along its top (its wall shows no sample):
/// the edge's starting position, moved along `normal` (its top's upward
/// normal) only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct HeldEdge {
    /// The edge's starting position.
    pub(super) edge: Point2<f64>,
    /// The edge's top's upward normal.
    pub(super) normal: Vector2<f64>,
}

/// A rounded-root groove model's shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum RoundedShape {
    /// An arc on each side.
    U {
        /// Whether the floor seen through the gap is part of the model.
        floor: bool,
        /// The left and right edges held along their tops, if so.
        held: (Option<HeldEdge>, Option<HeldEdge>),
    },
    /// An arc on one side, a square face on the other (`square`; its edge
    /// at `edge`, moved along `normal` only).
    J {
        /// The square face's side.
        square: SquareSide,
        /// The square edge's starting position.
        edge: Point2<f64>,
        /// The square top's upward normal.
        normal: Vector2<f64>,
        /// Whether the floor seen through the gap is part of the model.
        floor: bool,
        /// The rounded side's edge held along its top, if so.
        held: Option<HeldEdge>,
    },
}

impl RoundedShape {
    /// Parameters of the rounded sides' edges: two each, one each held.
    fn edge_parameters(&self) -> usize {
        let n = |h: &Option<HeldEdge>| if h.is_some() { 1 } else { 2 };
        match self {
            RoundedShape::U { held, .. } => n(&held.0) + n(&held.1),
            RoundedShape::J { held, .. } => n(held),
        }
    }
}

/// One side of a rounded-root groove's geometry.
#[derive(Debug, Clone, Copy)]
enum Face {
    /// A wall tangent to an arc: its tangent point, the arc's centre and
    /// lowest point.
    Arc {
        tangent: Point2<f64>,
        centre: Point2<f64>,
        bottom: Point2<f64>,
    },
    /// A square face: its point at the bottoms' level.
    Square { bottom: Point2<f64> },
}

impl Face {
    fn bottom(&self) -> Point2<f64> {
        match *self {
            Face::Arc { bottom, .. } | Face::Square { bottom } => bottom,
        }
    }
}

/// The geometry of a rounded model's parameters.
#[derive(Debug, Clone, Copy)]
struct Geometry {
    el: Point2<f64>,
    er: Point2<f64>,
    phi_l: f64,
    phi_r: f64,
    bevels: (f64, f64),
    radius: f64,
    /// The bottoms' level along `up`.
    level: f64,
    up: Vector2<f64>,
    left: Face,
    right: Face,
    floor: Option<f64>,
}

/// A rounded shape with the sign of "up" in the frame.
pub(super) struct RoundedModel {
    shape: RoundedShape,
    sign: f64,
}

fn dir(phi: f64) -> Vector2<f64> {
    Vector2::new(phi.cos(), phi.sin())
}

/// The arc of one side (`side` −1 left, +1 right) under the wall from
/// `edge` at `beta` from `up_s` (the side's top normal; `along` its top's
/// direction towards growing `s`), radius `r`, its centre `r` above the
/// level `level` along `up`; `None` when the tangent point is not below
/// the edge.
#[allow(clippy::too_many_arguments)]
fn arc_face(
    edge: Point2<f64>,
    along: Vector2<f64>,
    up_s: Vector2<f64>,
    up: Vector2<f64>,
    beta: f64,
    r: f64,
    level: f64,
    side: f64,
) -> Option<Face> {
    let (sb, cb) = beta.sin_cos();
    let wall = -up_s * cb - along * (side * sb);
    let inward = -along * (side * cb) + up_s * sb;
    let down = up.dot(&wall);
    if down > -1e-6 {
        return None;
    }
    let t = (level + r - up.dot(&edge.coords) - r * up.dot(&inward)) / down;
    if t.is_nan() || t <= 0.0 {
        return None;
    }
    let tangent = edge + wall * t;
    let centre = tangent + inward * r;
    Some(Face::Arc {
        tangent,
        centre,
        bottom: centre - up_s * r,
    })
}

impl RoundedModel {
    /// The model of `shape` in a frame whose `up` has the sign `sign`
    /// along `h`.
    pub(super) fn new(shape: RoundedShape, sign: f64) -> Self {
        Self { shape, sign }
    }

    fn up(&self, phi: f64) -> Vector2<f64> {
        Vector2::new(-phi.sin(), phi.cos()) * self.sign
    }

    fn geometry(&self, p: &[f64]) -> Option<Geometry> {
        if p.len() != Template::len(self) || p.iter().any(|v| !v.is_finite()) {
            return None;
        }
        // A rounded side's edge from the parameters at `i`: a held edge
        // moved along its normal (one), else its `(s, h)` (two); and the
        // index after them.
        let edge_at = |i: usize, held: Option<HeldEdge>| match held {
            Some(h) => (h.edge + h.normal * p[i], i + 1),
            None => (Point2::new(p[i], p[i + 1]), i + 2),
        };
        let (el, er, phi_l, phi_r, bevels, radius, level, floor) = match self.shape {
            RoundedShape::U { floor, held } => {
                let (el, i) = edge_at(0, held.0);
                let (er, i) = edge_at(i, held.1);
                let q = &p[i..];
                (el, er, q[0], q[1], (q[2], q[3]), q[4], q[5], floor.then(|| q[6]))
            }
            RoundedShape::J {
                square,
                edge,
                normal,
                floor,
                held,
            } => {
                let moved = edge + normal * p[0];
                let (rounded, i) = edge_at(1, held);
                let q = &p[i..];
                let (el, er, bevels) = match square {
                    SquareSide::Right => (rounded, moved, (q[2], 0.0)),
                    SquareSide::Left => (moved, rounded, (0.0, q[2])),
                };
                (el, er, q[0], q[1], bevels, q[3], q[4], floor.then(|| q[5]))
            }
        };
        let (rmin, rmax) = (1e-3, 1e4);
        if !(radius > rmin && radius < rmax) || bevels.0.abs() >= 1.5 || bevels.1.abs() >= 1.5 {
            return None;
        }
        let up = self.up(phi_l);
        let (up_l, up_r) = (up, self.up(phi_r));
        let square_at = |edge: Point2<f64>, up_s: Vector2<f64>| {
            let along_up = up.dot(&up_s);
            (along_up > 1e-6).then(|| Face::Square {
                bottom: edge - up_s * ((up.dot(&edge.coords) - level) / along_up),
            })
        };
        let rounded_left = !matches!(
            self.shape,
            RoundedShape::J {
                square: SquareSide::Left,
                ..
            }
        );
        let rounded_right = !matches!(
            self.shape,
            RoundedShape::J {
                square: SquareSide::Right,
                ..
            }
        );
        let left = if rounded_left {
            arc_face(el, dir(phi_l), up_l, up, bevels.0, radius, level, -1.0)?
        } else {
            square_at(el, up_l)?
        };
        let right = if rounded_right {
            arc_face(er, dir(phi_r), up_r, up, bevels.1, radius, level, 1.0)?
        } else {
            square_at(er, up_r)?
        };
        Some(Geometry {
            el,
            er,
            phi_l,
            phi_r,
            bevels,
            radius,
            level,
            up,
            left,
            right,
            floor,
        })
    }

    /// The derived values of parameters `p`, in the order of [`FITTED`].
    fn values(&self, p: &[f64]) -> Option<[f64; FITTED.len()]> {
        let g = self.geometry(p)?;
        let along = dir(g.phi_l);
        let (bl, br) = (g.left.bottom(), g.right.bottom());
        let root = nalgebra::center(&bl, &br);
        let gap = (br - bl).dot(&along);
        let root_face = g.floor.map_or(0.0, |f| g.level - f);
        // The polygon of the edges, tangent points and bottoms, plus the
        // circular segment each arc bulges beyond its chord: r²(θ − sin θ)/2.
        let mut poly = vec![g.el];
        let mut extra = 0.0;
        for face in [&g.left, &g.right] {
            if let Face::Arc {
                tangent,
                centre,
                bottom,
            } = *face
            {
                let theta = (tangent - centre).angle(&(bottom - centre));
                extra += 0.5 * g.radius * g.radius * (theta - theta.sin());
            }
        }
        let mut corners = |face: &Face, reverse: bool| match *face {
            Face::Arc { tangent, bottom, .. } if reverse => poly.extend([bottom, tangent]),
            Face::Arc { tangent, bottom, .. } => poly.extend([tangent, bottom]),
            Face::Square { bottom } => poly.push(bottom),
        };
        corners(&g.left, false);
        corners(&g.right, true);
        poly.push(g.er);
        let area = polygon_area(&poly) + extra + gap.max(0.0) * root_face;
        Some([
            (g.er - g.el).dot(&along),
            g.up.dot(&(g.el - root)),
            g.bevels.0,
            g.bevels.1,
            g.bevels.0 + g.bevels.1,
            gap,
            root_face,
            area,
            g.radius,
        ])
    }
}

/// Area of a closed polygon.
fn polygon_area(poly: &[Point2<f64>]) -> f64 {
    0.5 * (0..poly.len())
        .map(|i| poly[i].coords.perp(&poly[(i + 1) % poly.len()].coords))
        .sum::<f64>()
        .abs()
}

impl Template for RoundedModel {
    fn len(&self) -> usize {
        let floor = match self.shape {
            RoundedShape::U { floor, .. } | RoundedShape::J { floor, .. } => floor,
        };
        6 + self.shape.edge_parameters() + usize::from(floor)
    }

    fn chains(&self, p: &[f64]) -> Option<Chains> {
        Some(self.geometry(p)?.chains())
    }

    fn arcs(&self, p: &[f64]) -> Option<Vec<TemplateArc>> {
        Some(self.geometry(p)?.arcs())
    }

    fn shape(&self, p: &[f64]) -> Option<(Chains, Vec<TemplateArc>)> {
        let g = self.geometry(p)?;
        Some((g.chains(), g.arcs()))
    }
}

impl Geometry {
    /// The polylines of the model (the arcs are [`Self::arcs`]).
    fn chains(&self) -> Chains {
        let g = self;
        let far_l = g.el - dir(g.phi_l) * RAY_MM;
        let far_r = g.er + dir(g.phi_r) * RAY_MM;
        let drop = |a: Point2<f64>, f: f64| a - g.up * (g.up.dot(&a.coords) - f);
        // The polylines between the arcs: top
        // and wall to the tangent point; from the bottom the root faces (or
        // a square face from its foot) down to the floor and across it; a
        // square face without a floor, seen edge-on, is not part of them
        // (it would take floor or fill points in).
        let mut chains = Vec::new();
        let mut cur = vec![far_l, g.el];
        if let Face::Arc { tangent, bottom, .. } = g.left {
            cur.push(tangent);
            chains.push(std::mem::replace(&mut cur, vec![bottom]));
        }
        match g.floor {
            Some(f) => cur.extend([drop(g.left.bottom(), f), drop(g.right.bottom(), f)]),
            None => {
                if cur.len() >= 2 {
                    chains.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
        }
        match g.right {
            Face::Arc { tangent, bottom, .. } => {
                cur.push(bottom);
                if cur.len() >= 2 {
                    chains.push(std::mem::take(&mut cur));
                }
                cur = vec![tangent, g.er, far_r];
            }
            Face::Square { .. } => cur.extend([g.er, far_r]),
        }
        chains.push(cur);
        chains
    }

    /// The arcs (the template's arc primitives).
    fn arcs(&self) -> Vec<TemplateArc> {
        let g = self;
        [g.left, g.right]
            .iter()
            .filter_map(|f| match *f {
                Face::Arc {
                    tangent,
                    centre,
                    bottom,
                } => Some(TemplateArc {
                    centre,
                    radius: g.radius,
                    from: (tangent - centre) / g.radius,
                    to: (bottom - centre) / g.radius,
                }),
                Face::Square { .. } => None,
            })
            .collect()
    }
}

/// The derived values a rounded model gives, in this order.
pub(super) const FITTED: [GrooveParameter; 9] = [
    GrooveParameter::TopWidth,
    GrooveParameter::Depth,
    GrooveParameter::LeftBevel,
    GrooveParameter::RightBevel,
    GrooveParameter::IncludedAngle,
    GrooveParameter::RootGap,
    GrooveParameter::RootFace,
    GrooveParameter::Area,
    GrooveParameter::BottomRadius,
];

/// A fitted rounded model: its values (in the order of [`FITTED`]), their
/// standard errors, the edges, the root and the robust fit.
pub(super) struct RoundedFit {
    pub(super) values: [f64; FITTED.len()],
    pub(super) standard_errors: ParameterValues,
    pub(super) left_edge: Point2<f64>,
    pub(super) right_edge: Point2<f64>,
    pub(super) root: Point2<f64>,
}

/// What [`fit_rounded`] starts from (the arc search's measurement).
pub(super) struct RoundedStart<'a> {
    pub(super) shape: RoundedShape,
    pub(super) tops: (&'a Segment, &'a Segment),
    pub(super) edges: (Point2<f64>, Point2<f64>),
    /// The tops' angles (of their direction towards growing `s`).
    pub(super) phis: (f64, f64),
    pub(super) bevels: (f64, f64),
    pub(super) radius: f64,
    /// The bottoms' level along the left top's upward normal.
    pub(super) level: f64,
    pub(super) floor: Option<f64>,
    pub(super) root: Point2<f64>,
    pub(super) sign: f64,
}

/// Fits the model of `s.shape` to `points` from the arc search's values;
/// `None` when the fit fails, leaves the points' extent, or its radius
/// leaves `bottom_radius_range_mm`.
pub(super) fn fit_rounded(points: &[Point2<f64>], s: &RoundedStart, params: &GrooveParams) -> Option<RoundedFit> {
    let model = RoundedModel::new(s.shape, s.sign);
    let (el, er) = s.edges;
    // A rounded side's edge: held (its offset along the normal, from its
    // starting position), else its `(s, h)`.
    let edge = |e: Point2<f64>, held: Option<HeldEdge>| match held {
        Some(_) => vec![0.0],
        None => vec![e.x, e.y],
    };
    let mut p0 = match s.shape {
        RoundedShape::U { held, .. } => [
            edge(el, held.0),
            edge(er, held.1),
            vec![s.phis.0, s.phis.1, s.bevels.0, s.bevels.1],
        ]
        .concat(),
        RoundedShape::J {
            square: SquareSide::Right,
            held,
            ..
        } => [vec![0.0], edge(el, held), vec![s.phis.0, s.phis.1, s.bevels.0]].concat(),
        RoundedShape::J {
            square: SquareSide::Left,
            held,
            ..
        } => [vec![0.0], edge(er, held), vec![s.phis.0, s.phis.1, s.bevels.1]].concat(),
    };
    p0.extend([s.radius, s.level]);
    let with_floor = match s.shape {
        RoundedShape::U { floor, .. } | RoundedShape::J { floor, .. } => floor,
    };
    if with_floor {
        p0.push(s.floor?);
    }
    let pts = fit_points(
        points,
        s.tops,
        s.edges,
        (s.root, s.radius + params.max_root_gap_mm),
        params.corner_trim_mm,
        params.fit_max_points,
    );
    let settings = FitSettings {
        cauchy_mm: params.fit_cauchy_mm,
        max_iterations: params.fit_max_iterations,
    };
    let fit: TemplateFit = fit_template_until(&model, &p0, &pts, &settings, Stop::Variance(STOP_VARIANCE))?;
    let values = model.values(&fit.p)?;
    let g = model.geometry(&fit.p)?;
    let (rmin, rmax) = params.bottom_radius_range_mm;
    if !(g.radius >= rmin && g.radius <= rmax) {
        return None;
    }
    // A fit whose corners leave the points' extent (by more than the
    // largest root gap) has diverged.
    let extent = Extent::of(&pts, params.max_root_gap_mm)?;
    let root = nalgebra::center(&g.left.bottom(), &g.right.bottom());
    if ![g.el, g.er, root].iter().all(|c| extent.holds(c)) {
        return None;
    }
    let mut standard_errors = ParameterValues::default();
    if let Some(se) = fit.propagate(|p| model.values(p)) {
        for (p, e) in FITTED.into_iter().zip(se) {
            standard_errors.set(p, Some(e));
        }
    }
    Some(RoundedFit {
        values,
        standard_errors,
        left_edge: g.el,
        right_edge: g.er,
        root,
    })
}

#[cfg(test)]
mod tests {
    use super::super::template::fit_template;
    use super::super::template::testing::{normal, ray_profile};
    use super::*;

    /// A U whose edges are both fitted (none held).
    fn free_u(floor: bool) -> RoundedShape {
        RoundedShape::U {
            floor,
            held: (None, None),
        }
    }

    fn settings() -> FitSettings {
        FitSettings {
            cauchy_mm: 0.1,
            max_iterations: 100,
        }
    }

    /// Exact recovery from the model's own noise-free samples every
    /// 0.05 mm, started off the truth: every parameter to 1e-6.
    fn recovers(shape: RoundedShape, truth: &[f64]) {
        let m = RoundedModel::new(shape, 1.0);
        let pts = ray_profile(&m, truth, 0.05);
        let start: Vec<f64> = truth
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.002 * (i % 3) as f64)
            .collect();
        let f = fit_template(&m, &start, &pts, &settings()).unwrap();
        for (a, b) in f.p.iter().zip(truth) {
            assert!((a - b).abs() < 1e-6, "{shape:?}: {:?} vs {truth:?}", f.p);
        }
    }

    // A U: edges 18 mm apart at h 0 (right 0.4 higher), walls 10° and 12°,
    // R 5, bottoms 18 mm below the left top, the floor 1.5 mm lower.
    const U: [f64; 11] = [-9.0, 0.0, 9.0, 0.4, 0.0, 0.0, 0.1745, 0.2094, 5.0, -18.0, -19.5];

    #[test]
    fn u_and_j_models_are_recovered_exactly_from_their_own_samples() {
        recovers(free_u(true), &U);
        recovers(free_u(false), &U[..10]);
        // A J whose square face is the right plate's at s = 1.5 (edge
        // height 0.3), over a hole; its mirror over a floor.
        let right = RoundedShape::J {
            square: SquareSide::Right,
            edge: Point2::new(1.5, 0.0),
            normal: Vector2::y(),
            floor: false,
            held: None,
        };
        recovers(right, &[0.3, -8.0, 0.0, 0.0, 0.0, 0.15, 6.0, -15.0]);
        let left = RoundedShape::J {
            square: SquareSide::Left,
            edge: Point2::new(-1.0, 0.0),
            normal: Vector2::y(),
            floor: true,
            held: None,
        };
        recovers(left, &[-0.2, 9.0, 0.0, 0.0, 0.0, 0.3, 4.0, -12.0, -13.0]);
    }

    #[test]
    fn derived_values_of_a_u_are_its_iso_dimensions() {
        // Symmetric U: walls 10°, R 5, root face 1.5 below the bottoms.
        let m = RoundedModel::new(free_u(true), 1.0);
        let beta = 10f64.to_radians();
        let p = [-9.0, 0.0, 9.0, 0.0, 0.0, 0.0, beta, beta, 5.0, -18.0, -19.5];
        let v = m.values(&p).unwrap();
        let g = m.geometry(&p).unwrap();
        // The bottom is R below the centre, the wall R from it.
        let Face::Arc { centre, bottom, .. } = g.left else {
            panic!("left arc");
        };
        assert!((centre.y - bottom.y - 5.0).abs() < 1e-12 && (bottom.y + 18.0).abs() < 1e-12);
        // Tangency: the wall's horizontal run from the edge to the arc
        // top, then the arc's: the bottom lies at 7 − (18 − R(1 − sin β))
        // tan β − R cos β from the centre line.
        let arc_top = 18.0 - 5.0 * (1.0 - beta.sin());
        let expect = 9.0 - arc_top * beta.tan() - 5.0 * beta.cos();
        assert!((bottom.x + expect).abs() < 1e-9, "{} vs {}", bottom.x, -expect);
        assert!((v[0] - 18.0).abs() < 1e-12 && (v[1] - 18.0).abs() < 1e-12);
        assert!((v[5] - 2.0 * expect).abs() < 1e-9 && (v[6] - 1.5).abs() < 1e-12);
        assert!((v[8] - 5.0).abs() < 1e-12 && (v[4] - 2.0 * beta).abs() < 1e-12);
        // Area: trapezoid of each wall, the arcs, the gap down to the floor.
        let (tx, ty) = (9.0 - arc_top * beta.tan(), -arc_top);
        let half_angle = std::f64::consts::FRAC_PI_2 - beta;
        let side = {
            // Between the top chord (h = 0) and the wall + arc, from the
            // centre line out to the edge: the polygon edge, tangent point,
            // bottom, its foot on the centre line, minus nothing else.
            let poly = [
                Point2::new(0.0, 0.0),
                Point2::new(9.0, 0.0),
                Point2::new(tx, ty),
                Point2::new(centre.x.abs(), centre.y),
                Point2::new(expect, -18.0),
                Point2::new(0.0, -18.0),
            ];
            // The sector between the tangent point and the bottom.
            polygon_area(&poly) + 0.5 * 25.0 * half_angle
        };
        let area = 2.0 * side + 2.0 * expect * 1.5;
        assert!((v[7] - area).abs() < 1e-9 * area, "{} vs {area}", v[7]);
    }

    #[test]
    fn standard_errors_match_the_scatter_of_noisy_draws() {
        // The U sampled every 0.1 mm with isotropic 0.02 mm noise (the
        // fit's one σ² holds for every point: noise along h alone would lie
        // mostly along the steep walls, their residuals far below σ, and
        // the reported errors of the walls' positions would be about four
        // times the scatter), 60 seeded draws: the reported standard errors
        // of width, depth, gap and R are within a factor 1.5 of the draws'
        // standard deviations.
        let m = RoundedModel::new(free_u(true), 1.0);
        let clean = ray_profile(&m, &U, 0.1);
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        let (mut values, mut errors) = (Vec::new(), Vec::new());
        let pick = [0, 1, 5, 8];
        for _ in 0..60 {
            let pts: Vec<Point2<f64>> = clean
                .iter()
                .map(|p| Point2::new(p.x + 0.02 * normal(&mut state), p.y + 0.02 * normal(&mut state)))
                .collect();
            let f = fit_template(&m, &U, &pts, &settings()).unwrap();
            let v = m.values(&f.p).unwrap();
            values.push(pick.map(|k| v[k]));
            let se = f.propagate(|p| m.values(p)).unwrap();
            errors.push(pick.map(|k| se[k]));
        }
        for k in 0..pick.len() {
            let n = values.len() as f64;
            let mean = values.iter().map(|v| v[k]).sum::<f64>() / n;
            let sd = (values.iter().map(|v| (v[k] - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            let se = errors.iter().map(|e| e[k]).sum::<f64>() / n;
            assert!(
                se / sd < 1.5 && sd / se < 1.5,
                "value {}: reported {se}, scatter {sd}",
                pick[k]
            );
        }
    }

    #[test]
    fn parameters_outside_the_domain_give_no_chains() {
        let m = RoundedModel::new(free_u(false), 1.0);
        let mut p = U[..10].to_vec();
        p[8] = -1.0;
        assert!(m.chains(&p).is_none());
        p[8] = f64::NAN;
        assert!(m.chains(&p).is_none());
        // Bottoms above the edges: no wall reaches down to the arc.
        let mut p = U[..10].to_vec();
        p[9] = 5.0;
        assert!(m.chains(&p).is_none());
        assert!(m.chains(&U[..9]).is_none());
    }
}
