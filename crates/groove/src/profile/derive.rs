//! Key points and parameters from the groove's fitted lines.

use nalgebra::{Point2, Vector2};
use weldscan_geometry::Line2;

use super::lines::{Project, angle_between};

/// The groove's key lines and what was seen of its root and support.
#[derive(Clone, Copy)]
pub(super) struct Lines {
    pub(super) top_l: Line2,
    pub(super) flank_l: Line2,
    pub(super) flank_r: Line2,
    pub(super) top_r: Line2,
    /// Centroids of the support's upper envelope beside the left and right plates.
    pub(super) support: (Option<Point2<f64>>, Option<Point2<f64>>),
    /// Lower ends of the flanks (last points seen), when they stop apart
    /// (a root gap).
    pub(super) ends: Option<(Point2<f64>, Point2<f64>)>,
    /// The floor seen through the gap.
    pub(super) floor: Option<Line2>,
    /// A U's bottom arc: centre and radius.
    pub(super) bottom: Option<(Point2<f64>, f64)>,
    /// The flanks end on `floor` (a single bevel without root face): the
    /// ends are the lines' intersections with it.
    pub(super) meets_floor: bool,
}

/// The key points and parameters derived from [`Lines`].
#[derive(Clone)]
pub(super) struct Derived {
    /// The flanks' lower ends (on the flank lines), with a root gap.
    pub(super) ends: Option<(Point2<f64>, Point2<f64>)>,
    pub(super) root_gap: f64,
    pub(super) root_face: Option<f64>,
    pub(super) left_edge: Point2<f64>,
    pub(super) right_edge: Point2<f64>,
    pub(super) root: Point2<f64>,
    pub(super) top_width: f64,
    pub(super) depth: f64,
    pub(super) left_bevel: f64,
    pub(super) right_bevel: f64,
    pub(super) included: f64,
    pub(super) misalignment: f64,
    pub(super) area: f64,
    pub(super) thickness: Option<f64>,
}

/// Key points and parameters of the lines; `None` when two lines that
/// must cross are parallel.
pub(super) fn derive(l: &Lines) -> Option<Derived> {
    let left_edge = l.top_l.intersection(&l.flank_l)?;
    let right_edge = l.top_r.intersection(&l.flank_r)?;
    let (root, depth, area, root_gap, root_face, ends) = match l.ends {
        Some((a, b)) => {
            // Flanks ending apart: the root is between their lower ends.
            let on_floor = |flank: &Line2, p: Point2<f64>| match l.floor {
                Some(f) if l.meets_floor => flank.intersection(&f).unwrap_or_else(|| flank.project(&p)),
                _ => flank.project(&p),
            };
            let (a, b) = (on_floor(&l.flank_l, a), on_floor(&l.flank_r, b));
            let root = nalgebra::center(&a, &b);
            let gap = (b - a).dot(&l.top_l.direction()).abs();
            let face = l.floor.map(|f| f.signed_distance(&root).abs());
            let poly = [left_edge, a, b, right_edge];
            let area = 0.5
                * (0..4)
                    .map(|i| poly[i].coords.perp(&poly[(i + 1) % 4].coords))
                    .sum::<f64>()
                    .abs()
                + gap * face.unwrap_or(0.0);
            (
                root,
                l.top_l.signed_distance(&root).abs(),
                area,
                gap,
                face,
                Some((a, b)),
            )
        }
        None => match l.bottom {
            Some((c, r)) => {
                // Edges, down the flanks to their tangent points, along the
                // arc through its lowest point.
                let up = l.top_l.normal.into_inner() * l.top_l.normal.y.signum();
                let root = c - up * r;
                let (tl, tr) = (l.flank_l.project(&c), l.flank_r.project(&c));
                let angle = |p: Point2<f64>| (p - c).y.atan2((p - c).x);
                let (a0, mut a1) = (angle(tl), angle(tr));
                // From the left tangent point the arc runs counter-clockwise
                // (downwards, then up to the right) to the right one.
                while a1 < a0 {
                    a1 += std::f64::consts::TAU;
                }
                let steps = 64;
                let mut poly = vec![left_edge];
                poly.extend((0..=steps).map(|k| {
                    let a = a0 + (a1 - a0) * k as f64 / steps as f64;
                    c + Vector2::new(a.cos(), a.sin()) * r
                }));
                poly.push(right_edge);
                let area = 0.5
                    * (0..poly.len())
                        .map(|i| poly[i].coords.perp(&poly[(i + 1) % poly.len()].coords))
                        .sum::<f64>()
                        .abs();
                (root, l.top_l.signed_distance(&root).abs(), area, 0.0, None, None)
            }
            None => {
                let root = l.flank_l.intersection(&l.flank_r)?;
                let area = 0.5 * ((right_edge - left_edge).perp(&(root - left_edge))).abs();
                (root, l.top_l.signed_distance(&root).abs(), area, 0.0, None, None)
            }
        },
    };
    let left_bevel = std::f64::consts::FRAC_PI_2 - angle_between(&l.top_l, &l.flank_l);
    let right_bevel = std::f64::consts::FRAC_PI_2 - angle_between(&l.top_r, &l.flank_r);
    let centre = nalgebra::center(&left_edge, &right_edge);
    let misalignment = l.top_l.signed_distance(&l.top_r.project(&centre)) * l.top_l.normal.y.signum();
    // The left plate's thickness (t of ISO 9692-1): its top to the support
    // beside it; beside the right plate, that plate's top to the support
    // less the hi-lo (both plates rest on the support). Averaged.
    let left = l.support.0.map(|c| l.top_l.signed_distance(&c).abs());
    let right = l.support.1.map(|c| l.top_r.signed_distance(&c).abs() - misalignment);
    let thickness = match (left, right) {
        (Some(a), Some(b)) => Some(0.5 * (a + b)),
        (a, b) => a.or(b),
    };
    Some(Derived {
        ends,
        left_edge,
        right_edge,
        root,
        top_width: (right_edge - left_edge).dot(&l.top_l.direction()).abs(),
        depth,
        left_bevel,
        right_bevel,
        included: angle_between(&l.flank_l, &l.flank_r),
        misalignment,
        area,
        thickness,
        root_gap,
        root_face,
    })
}
