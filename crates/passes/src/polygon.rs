//! Regions of the cross-section: boolean operations through `i_overlay`,
//! areas by the shoelace formula, and the area-balancing solves of the
//! planner.
//!
//! The solves need the area of a region on one side of an axis-parallel
//! line many times. That is a half-plane cut of each contour (the
//! Sutherland-Hodgman step against one line: the cut contour has the same
//! winding number as the original inside the half-plane and zero outside,
//! so its signed area is exact for any contour, convex or not), not a
//! general boolean operation: those all go through `i_overlay`.

use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::single::SingleFloatOverlay;
use i_overlay::mesh::float::outline::offset::OutlineOffset;
use i_overlay::mesh::float::style::{LineJoin, OutlineStyle};
use nalgebra::Point2;

/// A region of the cross-section (mm): shapes, each an outer contour
/// (counter-clockwise) followed by its holes (clockwise), as `i_overlay`
/// returns them. Contours are implicitly closed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Region {
    /// The shapes.
    pub shapes: Vec<Vec<Vec<[f64; 2]>>>,
}

/// An axis of the cross-section.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Axis {
    /// Across (x).
    Across = 0,
    /// Up (y).
    Up = 1,
}

/// The half-plane `coordinate(axis) < value` (`below = true`) or `> value`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cut {
    pub axis: Axis,
    pub value: f64,
    pub below: bool,
}

/// Largest coordinate (mm) of a region's points: `i_overlay` panics on
/// non-finite coordinates and on ones beyond about 1e150.
pub const MAX_COORDINATE_MM: f64 = 1e12;

/// Whether every coordinate of `shapes` is within ±[`MAX_COORDINATE_MM`].
fn in_range(shapes: &[Vec<Vec<[f64; 2]>>]) -> bool {
    shapes
        .iter()
        .flatten()
        .flatten()
        .all(|p| p[0].abs() <= MAX_COORDINATE_MM && p[1].abs() <= MAX_COORDINATE_MM)
}

impl Region {
    /// A region bounded by one closed polygon (any orientation; a
    /// self-intersecting polygon is taken with the non-zero rule); empty
    /// when a coordinate is NaN, infinite or beyond [`MAX_COORDINATE_MM`].
    pub fn from_polygon(points: &[Point2<f64>]) -> Self {
        let contour: Vec<[f64; 2]> = points.iter().map(|p| [p.x, p.y]).collect();
        Self::from_contour(contour)
    }

    pub(crate) fn from_contour(contour: Vec<[f64; 2]>) -> Self {
        let shapes = vec![vec![contour]];
        Self::normalised(shapes)
    }

    /// `shapes` through `i_overlay` (orientations and self-crossings
    /// resolved); empty when a coordinate is NaN, infinite or beyond
    /// [`MAX_COORDINATE_MM`] (which `i_overlay` would panic on).
    fn normalised(shapes: Vec<Vec<Vec<[f64; 2]>>>) -> Self {
        if !in_range(&shapes) {
            return Self::default();
        }
        let empty: Vec<Vec<Vec<[f64; 2]>>> = Vec::new();
        Self {
            shapes: shapes.overlay(&empty, OverlayRule::Subject, FillRule::NonZero),
        }
    }

    /// The rectangle `[x0, x1] × [y0, y1]`.
    pub fn rectangle(x0: f64, x1: f64, y0: f64, y1: f64) -> Self {
        Self {
            shapes: vec![vec![vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]]],
        }
    }

    fn overlay(&self, other: &Region, rule: OverlayRule) -> Region {
        if !(in_range(&self.shapes) && in_range(&other.shapes)) {
            return Region::default();
        }
        Region {
            shapes: self.shapes.overlay(&other.shapes, rule, FillRule::NonZero),
        }
    }

    /// The region with every point mapped by `f` (a rigid motion or a
    /// mirror; orientations are restored).
    pub fn mapped(&self, f: impl Fn(Point2<f64>) -> Point2<f64>) -> Region {
        let shapes: Vec<Vec<Vec<[f64; 2]>>> = self
            .shapes
            .iter()
            .map(|s| {
                s.iter()
                    .map(|c| {
                        c.iter()
                            .map(|p| {
                                let q = f(Point2::new(p[0], p[1]));
                                [q.x, q.y]
                            })
                            .collect()
                    })
                    .collect()
            })
            .collect();
        Self::normalised(shapes)
    }

    /// The region grown by `by` mm in every direction (`by` > 0; mitred
    /// corners).
    pub fn grown(&self, by: f64) -> Region {
        if !(by > 0.0 && by <= MAX_COORDINATE_MM) || self.is_empty() {
            return self.clone();
        }
        if !in_range(&self.shapes) {
            return Region::default();
        }
        let style = OutlineStyle::new(by).line_join(LineJoin::Miter(0.1));
        Region {
            shapes: self.shapes.outline(&style),
        }
    }

    /// Points in both regions.
    pub fn intersection(&self, other: &Region) -> Region {
        self.overlay(other, OverlayRule::Intersect)
    }

    /// Points in either region.
    pub fn union(&self, other: &Region) -> Region {
        self.overlay(other, OverlayRule::Union)
    }

    /// Points in `self` but not in `other`.
    pub fn difference(&self, other: &Region) -> Region {
        self.overlay(other, OverlayRule::Difference)
    }

    /// Whether the region has no shape.
    pub fn is_empty(&self) -> bool {
        self.shapes.iter().all(|s| s.is_empty())
    }

    /// The contours of all shapes.
    pub fn contours(&self) -> impl Iterator<Item = &Vec<[f64; 2]>> {
        self.shapes.iter().flatten()
    }

    /// Area (mm²): outer contours count positive, holes negative.
    pub fn area(&self) -> f64 {
        self.contours().map(|c| signed_area(c)).sum()
    }

    /// Centroid, `None` for a region without area.
    pub fn centroid(&self) -> Option<Point2<f64>> {
        centroid_of(self.contours())
    }

    /// Bounding box `(min, max)`, `None` when empty.
    pub fn bounds(&self) -> Option<(Point2<f64>, Point2<f64>)> {
        bounds_of(self.contours())
    }

    /// The lowest and highest crossing of the vertical line `x = x` with the
    /// region's boundary, `None` when the line misses the region.
    pub fn vertical_extent(&self, x: f64) -> Option<(f64, f64)> {
        crossings(self.contours(), Axis::Across, x)
    }

    /// The leftmost and rightmost crossing of the horizontal line `y = y`
    /// with the region's boundary, `None` when the line misses the region.
    pub fn horizontal_extent(&self, y: f64) -> Option<(f64, f64)> {
        crossings(self.contours(), Axis::Up, y)
    }

    /// The contours cut by the half-planes (for repeated area solves).
    pub(crate) fn cut_contours(&self, cuts: &[Cut]) -> Vec<Vec<[f64; 2]>> {
        cut_all(self.contours(), cuts)
    }
}

/// Contours cut by half-planes (contours left with fewer than 3 points drop).
pub(crate) fn cut_all<'a>(contours: impl Iterator<Item = &'a Vec<[f64; 2]>>, cuts: &[Cut]) -> Vec<Vec<[f64; 2]>> {
    contours
        .filter_map(|c| {
            let mut c = c.clone();
            for cut in cuts {
                c = cut_contour(&c, cut);
                if c.len() < 3 {
                    return None;
                }
            }
            Some(c)
        })
        .collect()
}

/// Total signed area of contours.
pub(crate) fn area_of(contours: &[Vec<[f64; 2]>]) -> f64 {
    contours.iter().map(|c| signed_area(c)).sum()
}

/// Centroid of contours, `None` without area.
pub(crate) fn centroid_of<'a>(contours: impl Iterator<Item = &'a Vec<[f64; 2]>>) -> Option<Point2<f64>> {
    let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for c in contours {
        for (p, q) in edges(c) {
            let cross = p[0] * q[1] - q[0] * p[1];
            a += 0.5 * cross;
            cx += (p[0] + q[0]) * cross / 6.0;
            cy += (p[1] + q[1]) * cross / 6.0;
        }
    }
    (a.abs() > 1e-12).then(|| Point2::new(cx / a, cy / a))
}

/// Bounding box of contours.
pub(crate) fn bounds_of<'a>(contours: impl Iterator<Item = &'a Vec<[f64; 2]>>) -> Option<(Point2<f64>, Point2<f64>)> {
    let mut it = contours.flatten();
    let first = it.next()?;
    let (mut lo, mut hi) = (Point2::new(first[0], first[1]), Point2::new(first[0], first[1]));
    for p in it {
        lo.x = lo.x.min(p[0]);
        lo.y = lo.y.min(p[1]);
        hi.x = hi.x.max(p[0]);
        hi.y = hi.y.max(p[1]);
    }
    Some((lo, hi))
}

fn edges(c: &[[f64; 2]]) -> impl Iterator<Item = ([f64; 2], [f64; 2])> + '_ {
    (0..c.len()).map(move |i| (c[i], c[(i + 1) % c.len()]))
}

/// Signed area of a closed contour (positive counter-clockwise).
pub(crate) fn signed_area(c: &[[f64; 2]]) -> f64 {
    0.5 * edges(c).map(|(p, q)| p[0] * q[1] - q[0] * p[1]).sum::<f64>()
}

fn inside(p: &[f64; 2], cut: &Cut) -> bool {
    let v = p[cut.axis as usize];
    if cut.below { v <= cut.value } else { v >= cut.value }
}

/// One Sutherland-Hodgman step: the contour restricted to the half-plane.
fn cut_contour(c: &[[f64; 2]], cut: &Cut) -> Vec<[f64; 2]> {
    let k = cut.axis as usize;
    let mut out = Vec::with_capacity(c.len() + 2);
    for (p, q) in edges(c) {
        let (pin, qin) = (inside(&p, cut), inside(&q, cut));
        if pin {
            out.push(p);
        }
        if pin != qin {
            let t = (cut.value - p[k]) / (q[k] - p[k]);
            let mut x = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
            x[k] = cut.value;
            out.push(x);
        }
    }
    out
}

/// Area of the contours on the low side of `axis = value`.
pub(crate) fn area_below(contours: &[Vec<[f64; 2]>], axis: Axis, value: f64) -> f64 {
    let cut = Cut {
        axis,
        value,
        below: true,
    };
    contours.iter().map(|c| signed_area(&cut_contour(c, &cut))).sum()
}

/// The value `v` of `axis` where the area of `contours` below `v` equals
/// `target`, clamped to the contours' extent. Exact: between consecutive
/// vertex coordinates the cross-width is linear, so the area below is a
/// quadratic, found from three evaluations once a binary search over the
/// vertex coordinates has bracketed the target.
pub(crate) fn level_for_area(contours: &[Vec<[f64; 2]>], axis: Axis, target: f64) -> f64 {
    let k = axis as usize;
    let mut breaks: Vec<f64> = contours.iter().flatten().map(|p| p[k]).collect();
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    let (Some(&first), Some(&last)) = (breaks.first(), breaks.last()) else {
        return 0.0;
    };
    if target <= 0.0 {
        return first;
    }
    let (mut lo, mut hi) = (0usize, breaks.len() - 1);
    if area_below(contours, axis, last) <= target {
        return last;
    }
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if area_below(contours, axis, breaks[mid]) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let (a, b) = (breaks[lo], breaks[hi]);
    let fa = area_below(contours, axis, a);
    let fm = area_below(contours, axis, 0.5 * (a + b));
    let fb = area_below(contours, axis, b);
    // f(t) = fa + p t + q t² on t in [0, 1].
    let q = 2.0 * (fb - 2.0 * fm + fa);
    let p = fb - fa - q;
    let r = target - fa;
    // The increasing root of q t² + p t − r: with p ≥ 0 in the
    // cancellation-free form (also right for q → 0); p < 0 only when
    // f'(0) ≈ 0, and then q > 0.
    let disc = (p * p + 4.0 * q * r).max(0.0).sqrt();
    let t = if p >= 0.0 {
        2.0 * r / (p + disc)
    } else {
        (disc - p) / (2.0 * q)
    };
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.5 };
    a + t * (b - a)
}

/// Lowest and highest crossing of the line `axis = value` with the boundary.
pub(crate) fn crossings<'a>(
    contours: impl Iterator<Item = &'a Vec<[f64; 2]>>,
    axis: Axis,
    value: f64,
) -> Option<(f64, f64)> {
    let k = axis as usize;
    let o = 1 - k;
    let mut range: Option<(f64, f64)> = None;
    for c in contours {
        for (p, q) in edges(c) {
            let (a, b) = (p[k] - value, q[k] - value);
            if (a <= 0.0 && b >= 0.0) || (a >= 0.0 && b <= 0.0) {
                let v = if (q[k] - p[k]).abs() < 1e-300 {
                    p[o].min(q[o])
                } else {
                    p[o] + (value - p[k]) / (q[k] - p[k]) * (q[o] - p[o])
                };
                let w = if (q[k] - p[k]).abs() < 1e-300 {
                    p[o].max(q[o])
                } else {
                    v
                };
                range = Some(match range {
                    None => (v.min(w), v.max(w)),
                    Some((lo, hi)) => (lo.min(v), hi.max(w)),
                });
            }
        }
    }
    range
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangle() -> Region {
        Region::from_polygon(&[Point2::new(-2.0, 2.0), Point2::new(0.0, 0.0), Point2::new(2.0, 2.0)])
    }

    #[test]
    fn area_and_centroid_of_a_triangle() {
        let t = triangle();
        assert!((t.area() - 4.0).abs() < 1e-6);
        let c = t.centroid().unwrap();
        assert!(c.x.abs() < 1e-6 && (c.y - 4.0 / 3.0).abs() < 1e-6);
    }

    #[test]
    fn level_for_area_is_exact_on_a_v() {
        // Area below y in the V: y² (width 2y). Half the area at y = √2.
        let t = triangle();
        let contours = t.cut_contours(&[]);
        let y = level_for_area(&contours, Axis::Up, 2.0);
        assert!((y - 2f64.sqrt()).abs() < 1e-9, "{y}");
        let x = level_for_area(&contours, Axis::Across, 1.0);
        // Left of x = c (c < 0): (2 + c)² / 2 = 1 → c = √2 − 2.
        assert!((x - (2f64.sqrt() - 2.0)).abs() < 1e-9, "{x}");
    }

    #[test]
    fn boolean_operations_keep_areas() {
        let t = triangle();
        let r = Region::rectangle(-5.0, 0.0, -1.0, 5.0);
        let left = t.intersection(&r);
        let right = t.difference(&r);
        assert!((left.area() - 2.0).abs() < 1e-6 && (right.area() - 2.0).abs() < 1e-6);
        assert!((left.union(&right).area() - 4.0).abs() < 1e-6);
        assert_eq!(
            t.horizontal_extent(1.0).map(|(a, b)| (a.round(), b.round())),
            Some((-1.0, 1.0))
        );
        assert_eq!(
            t.vertical_extent(0.0).map(|(a, b)| (a.round(), b.round())),
            Some((0.0, 2.0))
        );
    }
}
