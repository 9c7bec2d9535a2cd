//! Small helpers on lines and sampled pieces.

use nalgebra::{Point2, Unit, Vector2};
use weldscan_geometry::{Line2, median};

use super::Segment;

/// The angle between two lines (rad, in [0, π/2]).
pub(crate) fn angle_between(a: &Line2, b: &Line2) -> f64 {
    a.direction().dot(&b.direction()).abs().min(1.0).acos()
}

/// Median distance between neighbouring points: the sample spacing.
pub(super) fn sample_spacing(points: &[Point2<f64>]) -> Option<f64> {
    let mut steps: Vec<f64> = points.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    median(&mut steps)
}

/// `last` moved on along `dir` by half the sample spacing `step`: where a
/// sampled piece ends on average. `last` itself without spacing or
/// direction.
pub(super) fn half_step_beyond(last: Point2<f64>, dir: Vector2<f64>, step: Option<f64>) -> Point2<f64> {
    match (step, dir.try_normalize(1e-12)) {
        (Some(step), Some(d)) => last + d * (0.5 * step),
        _ => last,
    }
}

/// The foot of a point on a line.
pub(super) trait Project {
    /// The point of the line nearest `p`.
    fn project(&self, p: &Point2<f64>) -> Point2<f64>;
}

impl Project for Line2 {
    fn project(&self, p: &Point2<f64>) -> Point2<f64> {
        p - self.normal.into_inner() * self.signed_distance(p)
    }
}

/// The line turned by `d_angle` about its point nearest `pivot`, then
/// shifted by `d_offset` along its normal.
pub(super) fn perturbed(line: &Line2, d_angle: f64, d_offset: f64, pivot: &Point2<f64>) -> Line2 {
    let (s, c) = d_angle.sin_cos();
    let n = line.normal.into_inner();
    let n2 = Unit::new_normalize(Vector2::new(c * n.x - s * n.y, s * n.x + c * n.y));
    let p = line.project(pivot);
    Line2 {
        normal: n2,
        distance: n2.dot(&p.coords) + d_offset,
    }
}

/// Mean height `h` of a piece's points.
pub(super) fn mean_height(s: &Segment) -> f64 {
    s.points.iter().map(|p| p.y).sum::<f64>() / s.points.len() as f64
}

/// The unit normal of a plate top pointing up (towards growing `h`).
pub(super) fn upward(top: &Line2) -> Vector2<f64> {
    top.normal.into_inner() * top.normal.y.signum()
}

/// The height of `p` above the plate top `top` (along its upward normal;
/// negative below it).
pub(super) fn height_above(top: &Line2, p: &Point2<f64>) -> f64 {
    top.signed_distance(p) * top.normal.y.signum()
}

/// A line's unit direction towards growing `s`.
pub(super) fn along_s(line: &Line2) -> Vector2<f64> {
    let v = line.direction();
    if v.x < 0.0 { -v } else { v }
}

/// The angle of a plate top's direction towards growing `s`.
pub(super) fn top_angle(top: &Line2) -> f64 {
    let v = along_s(top);
    v.y.atan2(v.x)
}
