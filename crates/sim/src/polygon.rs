//! Cross-section polygons: signed area and the boolean operations the
//! joint, fill and deposition code needs, through `i_overlay` (no
//! hand-written clipping).

use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::single::SingleFloatOverlay;
use nalgebra::Point2;

/// A simple polygon, `(across, up)` in mm; counter-clockwise for a region.
pub type Polygon = Vec<Point2<f64>>;

/// A region: one or more shapes, each an outer contour followed by its holes
/// (the layout of `i_overlay`'s output).
pub(crate) type Region = Vec<Vec<Polygon>>;

/// Signed area (mm², positive for counter-clockwise).
pub(crate) fn signed_area(p: &[Point2<f64>]) -> f64 {
    0.5 * (0..p.len())
        .map(|i| p[i].coords.perp(&p[(i + 1) % p.len()].coords))
        .sum::<f64>()
}

/// Area of a region: outer contours minus holes (mm²).
pub(crate) fn region_area(r: &Region) -> f64 {
    r.iter()
        .map(|shape| {
            let mut a = 0.0;
            for (k, c) in shape.iter().enumerate() {
                let s = signed_area(c).abs();
                a += if k == 0 { s } else { -s };
            }
            a
        })
        .sum()
}

fn to_raw(polys: &[Polygon]) -> Vec<Vec<[f64; 2]>> {
    polys.iter().map(|p| p.iter().map(|q| [q.x, q.y]).collect()).collect()
}

fn from_raw(shapes: Vec<Vec<Vec<[f64; 2]>>>) -> Region {
    shapes
        .into_iter()
        .map(|shape| {
            shape
                .into_iter()
                .map(|c| c.into_iter().map(|[x, y]| Point2::new(x, y)).collect())
                .collect()
        })
        .collect()
}

/// Largest coordinate (mm) the boolean operations take: `i_overlay`
/// panics on non-finite coordinates and on ones beyond about 1e150.
const MAX_COORDINATE_MM: f64 = 1e12;

fn overlay(subject: &[Polygon], clip: &[Polygon], rule: OverlayRule) -> Region {
    let in_range = |polys: &[Polygon]| {
        polys
            .iter()
            .flatten()
            .all(|p| p.x.abs() <= MAX_COORDINATE_MM && p.y.abs() <= MAX_COORDINATE_MM)
    };
    // Out of range or NaN: no region (the callers check their inputs; this
    // keeps a bad value from becoming a panic).
    if !(in_range(subject) && in_range(clip)) {
        return Region::new();
    }
    let (s, c) = (to_raw(subject), to_raw(clip));
    from_raw(s.overlay_as::<i64>(&c, rule, FillRule::NonZero))
}

/// `subject ∖ clip` (each a union of polygons).
pub(crate) fn difference(subject: &[Polygon], clip: &[Polygon]) -> Region {
    overlay(subject, clip, OverlayRule::Difference)
}

/// `subject ∩ clip` (each a union of polygons).
pub(crate) fn intersection(subject: &[Polygon], clip: &[Polygon]) -> Region {
    overlay(subject, clip, OverlayRule::Intersect)
}

/// `a ∪ b` (each a union of polygons).
pub(crate) fn union(a: &[Polygon], b: &[Polygon]) -> Region {
    overlay(a, b, OverlayRule::Union)
}

/// The outer contours of a region (holes dropped), counter-clockwise.
pub(crate) fn outers(r: &Region) -> Vec<Polygon> {
    r.iter()
        .filter_map(|shape| shape.first())
        .map(|c| {
            let mut c = c.clone();
            if signed_area(&c) < 0.0 {
                c.reverse();
            }
            c
        })
        .collect()
}

/// The polygon without spikes and collinear vertices (a vertex whose two
/// edges turn by less than 1e-6 rad or fold back), which polygon overlays
/// leave where regions touch along an edge.
pub(crate) fn clean(p: &[Point2<f64>]) -> Polygon {
    let mut v: Polygon = p.to_vec();
    loop {
        let n = v.len();
        if n < 3 {
            return v;
        }
        let bad = (0..n).find(|&i| {
            let (a, b, c) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
            let (e, f) = (b - a, c - b);
            let (le, lf) = (e.norm(), f.norm());
            le < 1e-9 || lf < 1e-9 || e.perp(&f).abs() < 1e-6 * le * lf
        });
        match bad {
            Some(i) => {
                v.remove(i);
            }
            None => return v,
        }
    }
}

/// Whether a polygon is simple: ≥ 3 finite vertices, nonzero area and no
/// two non-adjacent edges crossing.
pub(crate) fn is_simple(p: &[Point2<f64>]) -> bool {
    let n = p.len();
    if n < 3 || p.iter().any(|q| !(q.x.is_finite() && q.y.is_finite())) || signed_area(p).abs() < 1e-12 {
        return false;
    }
    let cross = |a: Point2<f64>, b: Point2<f64>, c: Point2<f64>| (b - a).perp(&(c - a));
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        if (b - a).norm() == 0.0 {
            return false;
        }
        for j in i + 2..n {
            if i == 0 && j == n - 1 {
                continue;
            }
            let (c, d) = (p[j], p[(j + 1) % n]);
            let (d1, d2) = (cross(a, b, c), cross(a, b, d));
            let (d3, d4) = (cross(c, d, a), cross(c, d, b));
            if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(x0: f64, y0: f64, s: f64) -> Polygon {
        vec![
            Point2::new(x0, y0),
            Point2::new(x0 + s, y0),
            Point2::new(x0 + s, y0 + s),
            Point2::new(x0, y0 + s),
        ]
    }

    #[test]
    fn boolean_areas_of_overlapping_squares() {
        let (a, b) = (square(0.0, 0.0, 4.0), square(2.0, 2.0, 4.0));
        let d = difference(std::slice::from_ref(&a), std::slice::from_ref(&b));
        let i = intersection(std::slice::from_ref(&a), std::slice::from_ref(&b));
        let u = union(std::slice::from_ref(&a), std::slice::from_ref(&b));
        assert!((region_area(&d) - 12.0).abs() < 1e-9);
        assert!((region_area(&i) - 4.0).abs() < 1e-9);
        assert!((region_area(&u) - 28.0).abs() < 1e-9);
        assert!(is_simple(&a));
        let bow = vec![
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(1.0, 0.0),
            Point2::new(0.0, 1.0),
        ];
        assert!(!is_simple(&bow));
    }
}
