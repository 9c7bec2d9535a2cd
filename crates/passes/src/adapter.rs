//! From the groove crate's measurements to cross-sections: one profile, or
//! every section of a measured seam placed in the robot base frame.

use nalgebra::{Point2, Vector3};
use weldscan_groove::{GrooveMeasurement, Joint, PointCloud, SeamReport};

use crate::PassError;
use crate::seam::SeamSection;
use crate::section::CrossSection;

/// Settings of the groove adapter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectionParams {
    /// Points of the measured surface that lie closer than this to the
    /// polyline through their neighbours are dropped (Douglas-Peucker; mm),
    /// in [0, 5]. 0 keeps every point.
    pub simplify_mm: f64,
    /// A rescan ([`rescan_sections`]) keeps the plate tops this far beyond
    /// the top edges (mm), in [0, 100]: it must reach past a cap's
    /// overhang, so the cap's toes are seen.
    pub plate_margin_mm: f64,
}

impl Default for SectionParams {
    fn default() -> Self {
        Self {
            simplify_mm: 0.05,
            plate_margin_mm: 5.0,
        }
    }
}

impl SectionParams {
    /// Checks the ranges documented on the fields.
    pub fn validate(&self) -> Result<(), PassError> {
        if !(0.0..=5.0).contains(&self.simplify_mm) {
            return Err(PassError::BadParameter {
                name: "simplify_mm",
                value: self.simplify_mm,
                range: "[0, 5] mm",
            });
        }
        if !(0.0..=100.0).contains(&self.plate_margin_mm) {
            return Err(PassError::BadParameter {
                name: "plate_margin_mm",
                value: self.plate_margin_mm,
                range: "[0, 100] mm",
            });
        }
        Ok(())
    }
}

/// The cross-section of a measured groove: the profile `points` (same
/// frame as the measurement, e.g. the true cross-section of
/// [`measure_scan`](weldscan_groove::measure_scan)) between the measured top
/// edges, with the origin moved to the measured root. Returns the section
/// and that origin in the measurement's frame.
///
/// ```
/// use nalgebra::Point2;
/// use weldscan_groove::{measure_profile, GrooveParams};
/// use weldscan_passes::{section_from_groove, SectionParams};
/// let profile: Vec<Point2<f64>> = (0..=600)
///     .map(|i| {
///         let s = -60.0 + 0.2 * i as f64;
///         let h = if s.abs() > 40.0 { -15.0 } else if s.abs() < 10.0 { -10.0 + s.abs() } else { 0.0 };
///         Point2::new(s, h)
///     })
///     .collect();
/// let m = measure_profile(&profile, &GrooveParams::default())?;
/// let (section, origin) = section_from_groove(&m, &profile, &SectionParams::default())?;
/// assert!((origin - Point2::new(0.0, -10.0)).norm() < 1e-9);
/// assert!((section.regions(0.0, 0.0, 4)?.groove.area() - 100.0).abs() < 1e-3);
/// # Ok::<(), weldscan_passes::PassError>(())
/// ```
pub fn section_from_groove(
    m: &GrooveMeasurement,
    points: &[Point2<f64>],
    params: &SectionParams,
) -> Result<(CrossSection, Point2<f64>), PassError> {
    params.validate()?;
    let finite = |p: &Point2<f64>| p.x.is_finite() && p.y.is_finite();
    if ![m.left_edge, m.right_edge, m.root].iter().all(finite) {
        return Err(PassError::NonFinite {
            what: "groove edges or root",
        });
    }
    if !points.iter().all(finite) {
        return Err(PassError::NonFinite { what: "profile point" });
    }
    let mut inner: Vec<Point2<f64>> = points
        .iter()
        .filter(|p| p.x > m.left_edge.x && p.x < m.right_edge.x)
        .copied()
        .collect();
    inner.sort_by(|a, b| a.x.total_cmp(&b.x));
    if inner.is_empty() {
        inner.push(m.root);
    }
    let mut surface = vec![m.left_edge];
    surface.extend(inner);
    surface.push(m.right_edge);
    let surface = simplify(&surface, params.simplify_mm);
    let origin = m.root;
    let shift = |p: &Point2<f64>| Point2::from(p - origin);
    let section = CrossSection::new(
        surface.iter().map(shift).collect(),
        shift(&m.left_edge),
        shift(&m.right_edge),
    )?;
    Ok((section, origin))
}

/// The sections of a measured seam (the on-seam snaps whose joint is a
/// groove), each placed in the base frame at its measured root, with the
/// axes [`measure_scan`](weldscan_groove::measure_scan) measured it in.
pub fn seam_sections(
    cloud: &PointCloud,
    report: &SeamReport,
    params: &SectionParams,
) -> Result<Vec<SeamSection>, PassError> {
    params.validate()?;
    let by_snap = cloud.indices_by_snap();
    let mut out = Vec::new();
    for sp in report.seam.iter().filter(|p| !p.off_seam) {
        let Some(Ok(Joint::Groove(m))) = report.profiles.get(sp.snap) else {
            continue;
        };
        let up = sp.normal;
        // measure_scan's across, up and tangent form a frame; which sign of
        // up × tangent is across shows in where the root lands.
        let a: Vector3<f64> = up.cross(&sp.tangent);
        let across = if (sp.root.coords.dot(&a) - m.root.x).abs() <= (sp.root.coords.dot(&-a) - m.root.x).abs() {
            a
        } else {
            -a
        };
        let pts: Vec<Point2<f64>> = by_snap
            .get(sp.snap)
            .map(|idx| {
                idx.iter()
                    .map(|&i| {
                        let b = cloud.points[i].base.coords;
                        Point2::new(b.dot(&across), b.dot(&up))
                    })
                    .collect()
            })
            .unwrap_or_default();
        let (section, _) = section_from_groove(m, &pts, params)?;
        out.push(SeamSection {
            snap: sp.snap,
            origin: sp.root,
            across,
            up,
            section,
        });
    }
    if out.is_empty() {
        return Err(PassError::TooFewPoints {
            what: "seam sections with a groove",
            got: 0,
            need: 1,
        });
    }
    Ok(out)
}

/// The sections of a later scan of a measured seam, e.g. after a pass: the
/// points of each `reference` section's snap in `cloud` (same robot poses,
/// so snap `k` lies over the same place of the seam) projected into that
/// section's frame, from `plate_margin_mm` left of its left top edge to as
/// far right of its right one. Edges, axes and origin stay the
/// reference's (the joint's top edges do not move when beads cover them),
/// so sections before and after a pass compare directly
/// ([`measure_deposit`](crate::measure_deposit), [`replan`](crate::replan))
/// and no groove measurement of the partly filled joint is needed.
/// Sections whose snap has fewer than three points there are left out; an
/// error when none is left.
///
/// ```
/// use nalgebra::{Point2, Point3, Vector3};
/// use weldscan_groove::{PointCloud, ScanPoint};
/// use weldscan_passes::{CrossSection, SectionParams, SeamSection, rescan_sections};
/// let v = CrossSection::from_surface(vec![Point2::new(-10.0, 10.0), Point2::new(0.0, 0.0), Point2::new(10.0, 10.0)])?;
/// let reference = SeamSection { snap: 0, origin: Point3::new(0.0, 0.0, 5.0), across: Vector3::x(), up: Vector3::z(), section: v };
/// // A rescan: the V filled flat at 4 mm (the base frame's z = 9), plate tops at z = 15.
/// let points = (0..=300)
///     .map(|i| {
///         let x = -15.0 + 0.1 * i as f64;
///         let base = Point3::new(x, 0.0, 5.0 + x.abs().clamp(4.0, 10.0));
///         ScanPoint { base, camera: base, snap: 0, column: i as f64 }
///     })
///     .collect();
/// let cloud = PointCloud { points, dropouts: vec![0] };
/// let after = rescan_sections(&cloud, &[reference], &SectionParams::default())?;
/// assert!((after[0].section.regions(0.0, 0.0, 4)?.groove.area() - 84.0).abs() < 0.05);
/// # Ok::<(), weldscan_passes::PassError>(())
/// ```
pub fn rescan_sections(
    cloud: &PointCloud,
    reference: &[SeamSection],
    params: &SectionParams,
) -> Result<Vec<SeamSection>, PassError> {
    params.validate()?;
    let by_snap = cloud.indices_by_snap();
    let mut out = Vec::new();
    for r in reference {
        let sec = &r.section;
        sec.validate()?;
        let (lo, hi) = (
            sec.left_edge.x - params.plate_margin_mm,
            sec.right_edge.x + params.plate_margin_mm,
        );
        let mut pts: Vec<Point2<f64>> = by_snap
            .get(r.snap)
            .map(|idx| {
                idx.iter()
                    .map(|&i| {
                        let d = cloud.points[i].base - r.origin;
                        Point2::new(d.dot(&r.across), d.dot(&r.up))
                    })
                    .filter(|p| p.x.is_finite() && p.y.is_finite() && (lo..=hi).contains(&p.x))
                    .collect()
            })
            .unwrap_or_default();
        pts.sort_by(|a, b| a.x.total_cmp(&b.x));
        if pts.len() < 3 {
            continue;
        }
        let mut surface = simplify(&pts, params.simplify_mm);
        if surface.len() < 3 {
            // A straight surface (a groove filled flush) keeps a middle point.
            surface.insert(1, pts[pts.len() / 2]);
        }
        out.push(SeamSection {
            section: CrossSection { surface, ..sec.clone() },
            ..r.clone()
        });
    }
    if out.is_empty() {
        return Err(PassError::TooFewPoints {
            what: "rescanned sections with a surface",
            got: 0,
            need: 1,
        });
    }
    Ok(out)
}

/// Douglas-Peucker simplification of a polyline (end points kept).
fn simplify(points: &[Point2<f64>], tolerance: f64) -> Vec<Point2<f64>> {
    if points.len() < 3 || tolerance <= 0.0 {
        return points.to_vec();
    }
    let mut keep = vec![false; points.len()];
    keep[0] = true;
    keep[points.len() - 1] = true;
    let mut stack = vec![(0usize, points.len() - 1)];
    while let Some((a, b)) = stack.pop() {
        let (p, q) = (points[a], points[b]);
        let d = q - p;
        let len = d.norm();
        let dist = |r: &Point2<f64>| {
            if len < 1e-12 {
                (r - p).norm()
            } else {
                (d.x * (r.y - p.y) - d.y * (r.x - p.x)).abs() / len
            }
        };
        let worst = (a + 1..b)
            .map(|i| (i, dist(&points[i])))
            .max_by(|x, y| x.1.total_cmp(&y.1));
        if let Some((i, e)) = worst
            && e > tolerance
        {
            keep[i] = true;
            stack.push((a, i));
            stack.push((i, b));
        }
    }
    points.iter().zip(keep).filter_map(|(p, k)| k.then_some(*p)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simplify_keeps_corners_only() {
        let pts: Vec<Point2<f64>> = (0..=20)
            .map(|i| Point2::new(i as f64, (i as f64 - 10.0).abs()))
            .collect();
        let s = simplify(&pts, 0.01);
        assert_eq!(
            s,
            vec![Point2::new(0.0, 10.0), Point2::new(10.0, 0.0), Point2::new(20.0, 10.0)]
        );
    }
}
