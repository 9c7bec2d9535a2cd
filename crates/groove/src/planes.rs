//! The second, independent method for straight grooves: planes segmented
//! in the base-frame cloud (plate tops, flanks, support), intersected into
//! exact edge lines and measured between (the 2019 study's proposed
//! future work).

use nalgebra::{Point3, Vector3};
use weldscan_geometry::{
    Line3, Plane, PlanePlaneIntersection, RansacParams, SegmentParams, Threshold, fit_plane_tls, intersect_planes,
    median, segment_planes,
};

use crate::ribs::{RibParams, crests};
use crate::{GrooveError, NoGrooveReason, PointCloud, Side};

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
    /// Planes steeper than this (rad from the up direction) are no flanks
    /// (square faces, walls); in (`horizontal_angle`, π/2].
    pub max_flank_angle: f64,
    /// Height band (mm) above the support plane searched for rib crests.
    pub support_band_mm: f64,
    /// Horizontal planes within this height (mm) of the highest are plate
    /// tops; the support lies lower than that.
    pub top_band_mm: f64,
    /// Rib crests rise at least this much (mm) above the support between
    /// them; with fewer than three crests in the scan the support counts as
    /// flat.
    pub rib_prominence_mm: f64,
    /// About one rib pitch (mm) along a profile: the neighbourhood in which
    /// a crest is the highest point and rises by `rib_prominence_mm` on each
    /// side.
    pub rib_window_mm: f64,
}

impl Default for PlaneMethodParams {
    /// 0.3 mm, 200 points, 8 planes, 10°, flanks below 80°, a 2 mm band, tops within 3 mm of
    /// the highest, ribs 0.3 mm high within 3 mm.
    fn default() -> Self {
        Self {
            threshold_mm: 0.3,
            min_points: 200,
            max_planes: 8,
            horizontal_angle: 10f64.to_radians(),
            max_flank_angle: 80f64.to_radians(),
            support_band_mm: 2.0,
            top_band_mm: 3.0,
            rib_prominence_mm: 0.3,
            rib_window_mm: 3.0,
        }
    }
}

/// The outcome of [`measure_planes`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneMethodResult {
    /// Left and right plate tops, left and right flanks (normals oriented up).
    pub planes: [Plane; 4],
    /// The support (table) plane, if seen: parallel to the plate tops,
    /// through the median rib crest on a ribbed support (the plates rest on
    /// the crests), else through the support's median point.
    pub support: Option<Plane>,
    /// Edge lines: left top ∩ left flank, right top ∩ right flank.
    pub edges: (Line3, Line3),
    /// Distance between the edge lines (mm), measured at the cloud's centre.
    pub top_width: f64,
    /// Left and right flank angles from the vertical (rad).
    pub bevels: (f64, f64),
    /// Plate thickness (mm): the median depth of the support points (the
    /// rib crests on a ribbed support) below the plate top on their side.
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
        .ok_or(GrooveError::no(NoGrooveReason::NoPlane))?;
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
        .filter(|(_, i)| height(i) > top_h - params.top_band_mm)
        .collect();
    let flanks: Vec<&(Plane, Vec<usize>)> = oriented
        .iter()
        .filter(|(p, _)| {
            let a = p.normal.dot(&up).min(1.0).acos();
            a > params.horizontal_angle && a < params.max_flank_angle
        })
        .collect();
    let no = GrooveError::no;
    if flanks.len() < 2 {
        return Err(no(NoGrooveReason::TooFewPlanes));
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
        .ok_or_else(|| no(NoGrooveReason::FlankMissing { side: Side::Left }))?;
    let right_flank = flanks
        .iter()
        .copied()
        .max_by(|a, b| side(&a.1).total_cmp(&side(&b.1)))
        .ok_or_else(|| no(NoGrooveReason::FlankMissing { side: Side::Right }))?;
    let centre = 0.5 * (side(&left_flank.1) + side(&right_flank.1));
    // Both tops in one plane (coplanar within the threshold): each side is
    // refit on its own points, plates are rarely exactly coplanar (on the
    // 2019 recording the left top is tilted 0.13° against the pair's plane).
    let top = |left: bool| -> Result<(Plane, Vec<usize>), GrooveError> {
        if let [(plane, idx)] = tops.as_slice() {
            let own: Vec<usize> = idx
                .iter()
                .copied()
                .filter(|&i| (pts[i].coords.dot(&across) < centre) == left)
                .collect();
            if own.len() < params.min_points {
                return Ok((*plane, idx.clone()));
            }
            let fitted = fit_plane_tls(&own.iter().map(|&i| pts[i]).collect::<Vec<_>>())?;
            return Ok((
                if fitted.normal.dot(&up) < 0.0 {
                    fitted.flipped()
                } else {
                    fitted
                },
                own,
            ));
        }
        tops.iter()
            .filter(|t| (side(&t.1) < centre) == left)
            .max_by_key(|t| t.1.len())
            .map(|t| (t.0, t.1.clone()))
            .ok_or_else(|| {
                no(NoGrooveReason::PlateTopMissing {
                    side: if left { Side::Left } else { Side::Right },
                })
            })
    };
    let (left_top, right_top) = (top(true)?, top(false)?);
    let edge = |a: &Plane, b: &Plane| match intersect_planes(a, b) {
        PlanePlaneIntersection::Line(l) => Ok(l),
        _ => Err(no(NoGrooveReason::ParallelLines)),
    };
    let le = edge(&left_top.0, &left_flank.0)?;
    let re = edge(&right_top.0, &right_flank.0)?;
    let mid = Point3::from(pts.iter().fold(Vector3::zeros(), |a, p| a + p.coords) / pts.len() as f64);
    let pl = le.at(le.parameter(&mid));
    let top_width = re.distance(&pl);
    let bevel = |p: &Plane| std::f64::consts::FRAC_PI_2 - p.normal.dot(&up).min(1.0).acos();
    // Support: the lowest horizontal plane (on a ribbed table, the valleys).
    let support = horizontal
        .iter()
        .copied()
        .filter(|(_, i)| height(i) < top_h - params.top_band_mm)
        .min_by(|a, b| height(&a.1).total_cmp(&height(&b.1)));
    // The plates lie flat on the support, so the support plane is taken
    // parallel to the plate tops (crests seen on one side of the plates
    // only, as on the 2019 recording, cannot fix a tilt about the seam).
    // The support points are the rib crests on a ribbed table (the plates
    // rest on them), else the segmented support plane's inliers.
    let top_normal = (left_top.0.normal.into_inner() + right_top.0.normal.into_inner()).normalize();
    let support_points: Option<Vec<Point3<f64>>> = match support {
        Some((_, inliers)) if !inliers.is_empty() => {
            let plane = Plane::from_point_normal(&pts[inliers[0]], &top_normal)?;
            // Points of the plates (tops and flanks, whose lower ends meet
            // the support at the root) are not support.
            let mut plate = vec![false; pts.len()];
            for (_, idx) in [&left_top, &right_top, left_flank, right_flank] {
                for &i in idx {
                    plate[i] = true;
                }
            }
            let mut heights: Vec<f64> = inliers.iter().map(|&i| plane.signed_distance(&pts[i])).collect();
            let base = median(&mut heights).ok_or_else(|| no(NoGrooveReason::NoSupport))?;
            // Crests, snap by snap, among the points within the band above
            // the support's median, in the snaps that see a plate top (the
            // support under the plates, not beyond their ends).
            let mut on_top = vec![false; pts.len()];
            for &i in left_top.1.iter().chain(&right_top.1) {
                on_top[i] = true;
            }
            let ribs = RibParams::new(params.rib_prominence_mm, params.rib_window_mm);
            let mut crest_points = Vec::new();
            for snap in cloud.indices_by_snap() {
                if !snap.iter().any(|&i| on_top[i]) {
                    continue;
                }
                let mut band: Vec<(f64, f64, usize)> = snap
                    .into_iter()
                    .filter_map(|i| {
                        let d = plane.signed_distance(&pts[i]);
                        (!plate[i] && d - base >= -params.threshold_mm && d - base <= params.support_band_mm)
                            .then(|| (pts[i].coords.dot(&across), d, i))
                    })
                    .collect();
                band.sort_by(|a, b| a.0.total_cmp(&b.0));
                let samples: Vec<(f64, f64)> = band.iter().map(|&(s, d, _)| (s, d)).collect();
                for (k, v) in crests(&samples, &ribs) {
                    let (_, d, i) = band[k];
                    crest_points.push(pts[i] + top_normal * (v - d));
                }
            }
            Some(if crest_points.len() >= 3 {
                crest_points
            } else {
                inliers.iter().map(|&i| pts[i]).collect()
            })
        }
        _ => None,
    };
    // Thickness as a caliper beside the plate would see it: each support
    // point's depth below the plate top on its side, the median of them.
    let (support, thickness) = match support_points {
        Some(sp) => {
            let top_of = |p: &Point3<f64>| {
                if p.coords.dot(&across) < centre {
                    &left_top.0
                } else {
                    &right_top.0
                }
            };
            let mut depths: Vec<f64> = sp.iter().map(|p| -top_of(p).signed_distance(p)).collect();
            let mut heights: Vec<f64> = sp.iter().map(|p| p.coords.dot(&top_normal)).collect();
            let empty = || no(NoGrooveReason::NoSupport);
            let (depth, height) = (
                median(&mut depths).ok_or_else(empty)?,
                median(&mut heights).ok_or_else(empty)?,
            );
            let plane = Plane::from_point_normal(&Point3::from(top_normal * height), &top_normal)?;
            (Some(plane), Some(depth))
        }
        None => (None, None),
    };
    Ok(PlaneMethodResult {
        planes: [left_top.0, right_top.0, left_flank.0, right_flank.0],
        support,
        edges: (le, re),
        top_width,
        bevels: (bevel(&left_flank.0), bevel(&right_flank.0)),
        thickness,
    })
}
