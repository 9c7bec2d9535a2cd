//! Groove parameters along the seam.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Point2, Point3, Vector3};
use weldscan_geometry::{Line3, Plane, RansacParams, Threshold, fit_line3_tls, ransac};

use crate::{GrooveError, GrooveParameter, GrooveParams, Joint, PointCloud, ProfileFrame, ScanPoint, classify_profile};

/// Statistics of one parameter over the profiles measured.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterStats {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub std_dev: f64,
    /// Median.
    pub median: f64,
    /// Robust standard deviation: 1.4826 × the median absolute deviation
    /// from the median (the standard deviation for normal values, unmoved by
    /// a few outlying snaps).
    pub robust_sigma: f64,
    /// Smallest and largest.
    pub range: (f64, f64),
    /// Snaps whose value is more than 3 robust σ (1.4826 MAD) from the median.
    pub outliers: Vec<usize>,
}

impl ParameterStats {
    /// Statistics of `(snap, value)` pairs; `None` when empty.
    pub fn from_values(values: &[(usize, f64)]) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        let n = values.len() as f64;
        let mean = values.iter().map(|v| v.1).sum::<f64>() / n;
        let var = if values.len() > 1 {
            values.iter().map(|v| (v.1 - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        let mut sorted: Vec<f64> = values.iter().map(|v| v.1).collect();
        sorted.sort_by(f64::total_cmp);
        let median = weldscan_numeric::median(&mut sorted.clone())?;
        let sigma = weldscan_numeric::robust_sigma(&mut sorted.clone())?;
        let outliers = values
            .iter()
            .filter(|v| (v.1 - median).abs() > 3.0 * sigma.max(1e-9))
            .map(|v| v.0)
            .collect();
        Some(Self {
            mean,
            std_dev: var.sqrt(),
            median,
            robust_sigma: sigma,
            range: (sorted[0], sorted[sorted.len() - 1]),
            outliers,
        })
    }
}

/// A point of the seam path with its local frame (base frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeamPoint {
    /// Snap.
    pub snap: usize,
    /// The groove root (mm).
    pub root: Point3<f64>,
    /// The groove centre between the top edges (mm).
    pub centre: Point3<f64>,
    /// Unit tangent along the seam (the line fitted through all roots).
    pub tangent: Vector3<f64>,
    /// Unit normal of the groove (out of the part, orthogonal to the tangent).
    pub normal: Vector3<f64>,
    /// Unit bisector from the root towards the opening (orthogonal to the tangent).
    pub bisector: Vector3<f64>,
    /// The root smoothed along the seam: projected onto the line fitted
    /// through the on-seam roots within `seam_window_mm` (a local linear
    /// fit, so curved seams keep their shape).
    pub smoothed_root: Point3<f64>,
    /// The root lies farther than `seam_threshold_mm` from the seam line (a
    /// RANSAC line through all roots): a plate end, a tack or a stray piece.
    pub off_seam: bool,
}

/// The outcome of [`measure_scan`].
#[derive(Debug, Clone, PartialEq)]
pub struct SeamReport {
    /// Per snap: the joint measured (groove or fillet) or why there is none.
    pub profiles: Vec<Result<Joint, GrooveError>>,
    /// The seam path (snaps with a measurement).
    pub seam: Vec<SeamPoint>,
    /// Statistics per parameter over the profiles that show it, in the
    /// parameter's JSON unit (mm, mm², degrees; fillet snaps count for the
    /// included angle only). Parameters no profile shows are absent.
    pub stats: BTreeMap<GrooveParameter, ParameterStats>,
}

/// Measures every snap of a scan. `plane` is the laser plane (camera
/// frame) the cloud was triangulated with; `base_from_camera[i]` the camera
/// pose of snap `i`.
pub fn measure_scan(
    cloud: &PointCloud,
    plane: &Plane,
    base_from_camera: &[Isometry3<f64>],
    params: &GrooveParams,
) -> Result<SeamReport, GrooveError> {
    params.validate()?;
    if cloud.snaps() != base_from_camera.len() {
        return Err(GrooveError::CountMismatch {
            poses: base_from_camera.len(),
            profiles: cloud.snaps(),
        });
    }
    let frame = ProfileFrame::new(plane);
    let by_snap: Vec<Vec<&ScanPoint>> = cloud
        .indices_by_snap()
        .into_iter()
        .map(|idx| idx.into_iter().map(|i| &cloud.points[i]).collect())
        .collect();
    // Pass 1, in the laser plane: the roots lie on the seam line whatever
    // the plane's tilt, so they give the seam direction.
    let first: Vec<Result<Joint, GrooveError>> = by_snap
        .iter()
        .map(|snap| {
            let pts: Vec<_> = snap.iter().map(|p| frame.to_2d(&p.camera)).collect();
            if pts.is_empty() {
                return Err(GrooveError::Empty { what: "snap profile" });
            }
            classify_profile(&pts, params)
        })
        .collect();
    let roots: Vec<Point3<f64>> = first
        .iter()
        .enumerate()
        .filter_map(|(s, m)| m.as_ref().ok().map(|m| base_from_camera[s] * frame.to_3d(&m.root())))
        .collect();
    if roots.len() < 2 {
        // Without a seam direction the laser-plane section is all there is.
        return Ok(SeamReport {
            stats: statistics(&first),
            profiles: first,
            seam: Vec::new(),
        });
    }
    // Robustly: snaps at the ends of a plate or with a stray piece put
    // their root millimetres off the seam line.
    let seam_line = ransac::<Line3>(
        &roots,
        &RansacParams {
            threshold: Threshold::Fixed(params.seam_threshold_mm),
            ..Default::default()
        },
    )
    .map(|fit| fit.model)
    .or_else(|_| fit_line3_tls(&roots));
    let mut tangent = seam_line.map(|l| l.direction.into_inner()).unwrap_or(Vector3::x());
    if (roots[roots.len() - 1] - roots[0]).dot(&tangent) < 0.0 {
        tangent = -tangent;
    }
    // Pass 2, in the true cross-section: points projected along the seam
    // onto the plane normal to it (an oblique laser plane stretches heights
    // and angles). Per snap its axes: across (the laser line's direction
    // without its seam component) and up (towards the camera).
    let axes: Vec<(Vector3<f64>, Vector3<f64>)> = base_from_camera
        .iter()
        .map(|pose| {
            let r = pose.rotation;
            let across = r * frame.e_s;
            let across = (across - tangent * across.dot(&tangent)).normalize();
            let up = tangent.cross(&across);
            (across, if up.dot(&(r * frame.e_h)) < 0.0 { -up } else { up })
        })
        .collect();
    let profiles: Vec<Result<Joint, GrooveError>> = by_snap
        .iter()
        .zip(&axes)
        .map(|(snap, (across, up))| {
            let pts: Vec<Point2<f64>> = snap
                .iter()
                .map(|p| Point2::new(p.base.coords.dot(across), p.base.coords.dot(up)))
                .collect();
            if pts.is_empty() {
                return Err(GrooveError::Empty { what: "snap profile" });
            }
            classify_profile(&pts, params)
        })
        .collect();
    let mut seam: Vec<SeamPoint> = profiles
        .iter()
        .enumerate()
        .filter_map(|(snap, m)| {
            let m = m.as_ref().ok()?;
            let (across, up) = axes[snap];
            // The section point nearest the snap's own laser line.
            let pts = &by_snap[snap];
            let along = pts.iter().map(|p| p.base.coords.dot(&tangent)).sum::<f64>() / pts.len().max(1) as f64;
            let to3 = |q: &Point2<f64>| Point3::from(across * q.x + up * q.y + tangent * along);
            let (root, centre) = (to3(&m.root()), to3(&m.centre()));
            let b2 = m.bisector();
            let bis = across * b2.x + up * b2.y;
            let bisector = (bis - tangent * bis.dot(&tangent)).normalize();
            Some(SeamPoint {
                snap,
                root,
                centre,
                tangent,
                normal: up,
                bisector,
                smoothed_root: root,
                off_seam: false,
            })
        })
        .collect();
    smooth_seam(&mut seam, params);
    Ok(SeamReport {
        stats: statistics(&profiles),
        profiles,
        seam,
    })
}

/// Flags the roots off the seam line and smooths the others (see
/// [`SeamPoint::smoothed_root`]).
fn smooth_seam(seam: &mut [SeamPoint], params: &GrooveParams) {
    let roots: Vec<Point3<f64>> = seam.iter().map(|p| p.root).collect();
    let Ok(fit) = ransac::<Line3>(
        &roots,
        &RansacParams {
            threshold: Threshold::Fixed(params.seam_threshold_mm),
            ..Default::default()
        },
    ) else {
        return;
    };
    for p in seam.iter_mut() {
        p.off_seam = fit.model.distance(&p.root) > params.seam_threshold_mm;
    }
    let smoothed: Vec<Point3<f64>> = seam
        .iter()
        .map(|p| {
            let near: Vec<Point3<f64>> = seam
                .iter()
                .filter(|q| !q.off_seam && (q.root - p.root).dot(&p.tangent).abs() <= 0.5 * params.seam_window_mm)
                .map(|q| q.root)
                .collect();
            match fit_line3_tls(&near) {
                Ok(line) if near.len() >= 3 => line.at(line.parameter(&p.root)),
                _ => fit.model.at(fit.model.parameter(&p.root)),
            }
        })
        .collect();
    for (p, s) in seam.iter_mut().zip(smoothed) {
        p.smoothed_root = s;
    }
}

fn statistics(profiles: &[Result<Joint, GrooveError>]) -> BTreeMap<GrooveParameter, ParameterStats> {
    GrooveParameter::ALL
        .into_iter()
        .filter_map(|p| {
            let values: Vec<(usize, f64)> = profiles
                .iter()
                .enumerate()
                .filter_map(|(s, j)| Some((s, j.as_ref().ok()?.value(p)?)))
                .collect();
            Some((p, ParameterStats::from_values(&values)?))
        })
        .collect()
}
