//! The second, independent method for straight grooves: planes segmented
//! in the base-frame cloud (plate tops, flanks, support), intersected into
//! exact edge lines and measured between (the 2019 study's proposed
//! future work).

use nalgebra::{Point3, Vector3};
use weldscan_geometry::{
    Line3, Plane, PlanePlaneIntersection, RansacParams, SegmentParams, Threshold, fit_plane_tls, intersect_planes,
    segment_planes,
};

use crate::{GrooveError, PointCloud};

/// Settings of [`measure_planes`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneMethodParams {
    /// Inlier distance of a plane (mm).
    pub threshold_mm: f64,
    /// Fewest points of a plane.
    pub min_points: usize,
    /// Most planes extracted.
    pub max_planes: usize,
    /// Planes within this angle (rad) of the up direction are horizontal.
    pub horizontal_angle: f64,
    /// Height band (mm) above the support plane whose points count for its
    /// upper envelope (rib tops).
    pub support_band_mm: f64,
}

impl Default for PlaneMethodParams {
    /// 0.3 mm, 200 points, 8 planes, 10°, 2 mm.
    fn default() -> Self {
        Self {
            threshold_mm: 0.3,
            min_points: 200,
            max_planes: 8,
            horizontal_angle: 10f64.to_radians(),
            support_band_mm: 2.0,
        }
    }
}

/// The outcome of [`measure_planes`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneMethodResult {
    /// Left and right plate tops, left and right flanks (normals oriented up).
    pub planes: [Plane; 4],
    /// The support (table) plane, if seen: the upper envelope the plates rest on.
    pub support: Option<Plane>,
    /// Edge lines: left top ∩ left flank, right top ∩ right flank.
    pub edges: (Line3, Line3),
    /// Distance between the edge lines (mm), measured at the cloud's centre.
    pub top_width: f64,
    /// Left and right flank angles from the vertical (rad).
    pub bevels: (f64, f64),
    /// Mean distance of the top inliers from the support plane (mm).
    pub thickness: Option<f64>,
}

/// Measures a straight groove from its cloud by plane segmentation. `up`
/// only needs to point out of the part roughly (e.g. the sensor's −z in the
/// base frame): the up direction used is the normal of the largest plane.
pub fn measure_planes(
    cloud: &PointCloud,
    up: &Vector3<f64>,
    params: &PlaneMethodParams,
) -> Result<PlaneMethodResult, GrooveError> {
    let pts: Vec<Point3<f64>> = cloud.points.iter().map(|p| p.base).collect();
    if pts.is_empty() {
        return Err(GrooveError::Empty { what: "cloud" });
    }
    let hint = up.normalize();
    let seg = segment_planes(
        &pts,
        &SegmentParams {
            ransac: RansacParams {
                threshold: Threshold::Fixed(params.threshold_mm),
                ..Default::default()
            },
            min_inliers: params.min_points,
            max_planes: params.max_planes,
        },
    )?;
    // Up: the normal of the largest plane (a plate top or the support),
    // oriented like the hint (the hint only needs the right hemisphere).
    let largest = seg
        .planes
        .iter()
        .max_by_key(|s| s.inliers.len())
        .ok_or(GrooveError::NoGroove {
            reason: "no plane in the cloud".into(),
        })?;
    let n0 = largest.plane.normal.into_inner();
    let up = if n0.dot(&hint) < 0.0 { -n0 } else { n0 };
    let oriented: Vec<(Plane, Vec<usize>)> = seg
        .planes
        .into_iter()
        .map(|s| {
            (
                if s.plane.normal.dot(&up) < 0.0 {
                    s.plane.flipped()
                } else {
                    s.plane
                },
                s.inliers,
            )
        })
        .collect();
    let height = |idx: &[usize]| idx.iter().map(|&i| pts[i].coords.dot(&up)).sum::<f64>() / idx.len() as f64;
    let horizontal: Vec<&(Plane, Vec<usize>)> = oriented
        .iter()
        .filter(|(p, _)| p.normal.dot(&up).min(1.0).acos() < params.horizontal_angle)
        .collect();
    let top_h = horizontal
        .iter()
        .map(|(_, i)| height(i))
        .fold(f64::NEG_INFINITY, f64::max);
    let tops: Vec<&(Plane, Vec<usize>)> = horizontal
        .iter()
        .copied()
        .filter(|(_, i)| height(i) > top_h - 3.0)
        .collect();
    let flanks: Vec<&(Plane, Vec<usize>)> = oriented
        .iter()
        .filter(|(p, _)| {
            let a = p.normal.dot(&up).min(1.0).acos();
            a > params.horizontal_angle && a < 80f64.to_radians()
        })
        .collect();
    let no = |r: &str| GrooveError::NoGroove { reason: r.to_string() };
    if flanks.len() < 2 {
        return Err(no("fewer than two flank planes"));
    }
    // Across direction: from one flank's horizontal normal component.
    let across = {
        let n = flanks[0].0.normal.into_inner();
        let h = n - up * n.dot(&up);
        h.normalize()
    };
    let side = |idx: &[usize]| idx.iter().map(|&i| pts[i].coords.dot(&across)).sum::<f64>() / idx.len() as f64;
    // The two flanks facing each other: normals pointing to opposite sides.
    let left_flank = flanks
        .iter()
        .copied()
        .min_by(|a, b| side(&a.1).total_cmp(&side(&b.1)))
        .ok_or_else(|| no("no left flank"))?;
    let right_flank = flanks
        .iter()
        .copied()
        .max_by(|a, b| side(&a.1).total_cmp(&side(&b.1)))
        .ok_or_else(|| no("no right flank"))?;
    let centre = 0.5 * (side(&left_flank.1) + side(&right_flank.1));
    let single_top = tops.len() == 1;
    let left_top = tops
        .iter()
        .copied()
        .filter(|t| single_top || side(&t.1) < centre)
        .max_by_key(|t| t.1.len())
        .ok_or_else(|| no("no left plate top"))?;
    let right_top = tops
        .iter()
        .copied()
        .filter(|t| single_top || side(&t.1) > centre)
        .max_by_key(|t| t.1.len())
        .ok_or_else(|| no("no right plate top"))?;
    let edge = |a: &Plane, b: &Plane| match intersect_planes(a, b) {
        PlanePlaneIntersection::Line(l) => Ok(l),
        _ => Err(no("a flank is parallel to its plate top")),
    };
    let le = edge(&left_top.0, &left_flank.0)?;
    let re = edge(&right_top.0, &right_flank.0)?;
    let mid = Point3::from(pts.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / pts.len() as f64);
    let pl = le.at(le.parameter(&mid));
    let top_width = re.distance(&pl);
    let bevel = |p: &Plane| std::f64::consts::FRAC_PI_2 - p.normal.dot(&up).min(1.0).acos();
    // Support: the lowest horizontal plane, refined to its upper envelope.
    let support = horizontal
        .iter()
        .copied()
        .filter(|(_, i)| height(i) < top_h - 3.0)
        .min_by(|a, b| height(&a.1).total_cmp(&height(&b.1)));
    let support = match support {
        Some((plane, _)) => {
            let mut pl = *plane;
            // Points of the plates (tops and flanks, whose lower ends meet
            // the support at the root) are not support.
            let mut plate = vec![false; pts.len()];
            for (_, idx) in [left_top, right_top, left_flank, right_flank] {
                for &i in idx {
                    plate[i] = true;
                }
            }
            let mut band: Vec<Point3<f64>> = pts
                .iter()
                .zip(&plate)
                .filter(|(p, on_plate)| {
                    let d = pl.signed_distance(p);
                    !**on_plate && d >= -params.threshold_mm && d <= params.support_band_mm
                })
                .map(|(p, _)| *p)
                .collect();
            for _ in 0..2 {
                let upper: Vec<Point3<f64>> = band.iter().copied().filter(|p| pl.signed_distance(p) >= 0.0).collect();
                if upper.len() < params.min_points / 4 {
                    break;
                }
                pl = fit_plane_tls(&upper)?;
                if pl.normal.dot(&up) < 0.0 {
                    pl = pl.flipped();
                }
                band = upper;
            }
            Some(pl)
        }
        None => None,
    };
    let thickness = support.map(|s| {
        let idx: Vec<usize> = left_top.1.iter().chain(&right_top.1).copied().collect();
        idx.iter().map(|&i| s.signed_distance(&pts[i])).sum::<f64>() / idx.len() as f64
    });
    Ok(PlaneMethodResult {
        planes: [left_top.0, right_top.0, left_flank.0, right_flank.0],
        support,
        edges: (le, re),
        top_width,
        bevels: (bevel(&left_flank.0), bevel(&right_flank.0)),
        thickness,
    })
}
