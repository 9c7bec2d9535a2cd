//! Laser-plane calibration from views of a planar board crossed by the
//! laser line.
//!
//! Per view, each stripe pixel is undistorted and its ray intersected with
//! that view's board plane (`camera_from_board`, board z = 0). Points are kept
//! only when they fall on the board, inside the printed area shrunk by a
//! margin, and on the view's straight stripe (a robust 2-D line fit in the
//! board plane). All views' points are then fitted with RANSAC (MSAC, local
//! optimisation) and the plane refined by total least squares on the
//! inliers.

use nalgebra::{Isometry3, Point2, Point3, Vector3};
use weldscan_camera::Camera;
use weldscan_geometry::{Line2, Plane, RansacParams, ResidualStats, Scoring, Threshold, fit_plane_tls, ransac};
use weldscan_numeric::median;

use crate::LaserError;

/// The board region on which stripe points are accepted, in board
/// coordinates (mm): `[x_min, x_max] × [y_min, y_max]` of the board plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoardRegion {
    /// Smallest x (mm).
    pub x_min: f64,
    /// Largest x (mm).
    pub x_max: f64,
    /// Smallest y (mm).
    pub y_min: f64,
    /// Largest y (mm).
    pub y_max: f64,
}

impl BoardRegion {
    /// The printed area of a checkerboard with `cols × rows` inner corners
    /// and squares of `square_mm` (one square beyond the inner corners on
    /// every side), shrunk by `margin_mm`.
    pub fn checkerboard(cols: usize, rows: usize, square_mm: f64, margin_mm: f64) -> Self {
        Self {
            x_min: -square_mm + margin_mm,
            x_max: cols as f64 * square_mm - margin_mm,
            y_min: -square_mm + margin_mm,
            y_max: rows as f64 * square_mm - margin_mm,
        }
    }

    fn contains(&self, p: &Point3<f64>) -> bool {
        (self.x_min..=self.x_max).contains(&p.x) && (self.y_min..=self.y_max).contains(&p.y)
    }
}

/// One calibration view: the board pose and the stripe pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct LaserView {
    /// The board's pose (from the camera calibration or a planar-pose fit).
    pub camera_from_board: Isometry3<f64>,
    /// Stripe centres (pixels, 0-based), e.g. one per image column.
    pub stripe: Vec<Point2<f64>>,
}

/// Settings of [`calibrate_plane`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneCalibrationParams {
    /// Region of the board plane where stripe points are accepted.
    pub region: BoardRegion,
    /// Distance (mm, in the board plane) beyond which a point is not on the
    /// view's straight stripe.
    pub stripe_line_threshold_mm: f64,
    /// Fewest accepted points for a view to be used.
    pub min_points_per_view: usize,
    /// RANSAC settings of the plane fit (threshold in mm).
    pub ransac: RansacParams,
    /// Fewest usable views.
    pub min_views: usize,
}

impl PlaneCalibrationParams {
    /// Defaults for a `cols × rows` checkerboard with `square_mm` squares:
    /// a 5 mm margin, 0.5 mm stripe-line threshold, 50 points per view,
    /// MSAC with a 0.3 mm threshold, at least 2 views.
    pub fn for_checkerboard(cols: usize, rows: usize, square_mm: f64) -> Self {
        Self {
            region: BoardRegion::checkerboard(cols, rows, square_mm, 5.0),
            stripe_line_threshold_mm: 0.5,
            min_points_per_view: 50,
            ransac: RansacParams {
                threshold: Threshold::Fixed(0.3),
                scoring: Scoring::Msac,
                ..Default::default()
            },
            min_views: 2,
        }
    }

    /// Checks the ranges of the fields: a finite region with `min < max`
    /// on both axes, a finite positive stripe-line threshold (the RANSAC
    /// settings are checked by the fit).
    pub fn validate(&self) -> Result<(), LaserError> {
        let r = &self.region;
        for (name, min, max) in [("region.x", r.x_min, r.x_max), ("region.y", r.y_min, r.y_max)] {
            if !(min.is_finite() && max.is_finite() && min < max) {
                return Err(LaserError::InvalidParameter {
                    name,
                    value: if min.is_finite() { max } else { min },
                    reason: "the region's bounds must be finite with min < max",
                });
            }
        }
        let t = self.stripe_line_threshold_mm;
        if !(t.is_finite() && t > 0.0) {
            return Err(LaserError::InvalidParameter {
                name: "stripe_line_threshold_mm",
                value: t,
                reason: "must be finite and > 0",
            });
        }
        Ok(())
    }
}

/// Per-view outcome of [`calibrate_plane`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneViewReport {
    /// Stripe pixels given.
    pub stripe_pixels: usize,
    /// Points accepted on the board and on the straight stripe.
    pub points: usize,
    /// Of those, inliers of the plane.
    pub inliers: usize,
    /// Mean |distance| of the view's accepted points to the plane (mm).
    pub mean_abs_residual_mm: f64,
    /// Mean |distance| of the view's points to the plane fitted without the
    /// view (leave-one-view-out), mm.
    pub held_out_mean_abs_residual_mm: f64,
    /// Whether the view was used (enough points).
    pub used: bool,
}

/// The outcome of [`calibrate_plane`].
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneCalibration {
    /// The laser plane in the camera frame, `n·x = distance` with
    /// `distance > 0` (the camera centre on the negative side).
    pub plane: Plane,
    /// Statistics of the inliers' signed distances (mm).
    pub inlier_stats: ResidualStats,
    /// Per view, in input order.
    pub views: Vec<PlaneViewReport>,
    /// Views (0-based) whose mean residual stands out (above 3 × the median
    /// view's, and above 0.1 mm).
    pub outlier_views: Vec<usize>,
    /// All accepted 3-D points (camera frame) with their view index.
    pub points: Vec<(usize, Point3<f64>)>,
}

/// The points of one view on its board plane (camera frame) that pass the
/// region and straight-stripe tests.
pub fn view_points(
    camera: &Camera,
    view: &LaserView,
    view_index: usize,
    params: &PlaneCalibrationParams,
) -> Result<Vec<Point3<f64>>, LaserError> {
    params.validate()?;
    let (w, h) = camera.image_size;
    let pose = &view.camera_from_board;
    let n: Vector3<f64> = pose.rotation * Vector3::z();
    let d = n.dot(&pose.translation.vector);
    let board_from_camera = pose.inverse();
    let mut on_board = Vec::new();
    for px in &view.stripe {
        if !(px.x >= -0.5 && px.y >= -0.5 && px.x <= w as f64 - 0.5 && px.y <= h as f64 - 0.5) {
            return Err(LaserError::PixelOutsideImage {
                view: view_index,
                u: px.x,
                v: px.y,
                width: w,
                height: h,
            });
        }
        let Ok(xy) = camera.undistort_normalized(px) else {
            continue;
        };
        let ray = Vector3::new(xy.x, xy.y, 1.0);
        let denom = n.dot(&ray);
        if denom.abs() < 1e-9 {
            continue;
        }
        let p = Point3::from(ray * (d / denom));
        let pb = board_from_camera * p;
        if p.z > 0.0 && params.region.contains(&pb) {
            on_board.push((p, Point2::new(pb.x, pb.y)));
        }
    }
    if on_board.len() < params.min_points_per_view.max(2) {
        return Ok(on_board.into_iter().map(|(p, _)| p).collect());
    }
    // The stripe is a straight line on the board: keep the points on it.
    let in_plane: Vec<Point2<f64>> = on_board.iter().map(|(_, q)| *q).collect();
    let line_params = RansacParams {
        threshold: Threshold::Fixed(params.stripe_line_threshold_mm),
        seed: params.ransac.seed.wrapping_add(view_index as u64),
        ..Default::default()
    };
    let Ok(line) = ransac::<Line2>(&in_plane, &line_params) else {
        return Ok(Vec::new());
    };
    Ok(line.inliers.iter().map(|&i| on_board[i].0).collect())
}

/// The sign of the plane with a positive distance (camera centre on the
/// negative side).
fn orient(plane: Plane) -> Plane {
    if plane.distance < 0.0 { plane.flipped() } else { plane }
}

/// Calibrates the laser plane from views of a board (see the module docs).
///
/// Errors: fewer than `min_views` usable views, stripe pixels outside the
/// image, all points collinear (a single stripe line),
/// invalid parameters.
pub fn calibrate_plane(
    camera: &Camera,
    views: &[LaserView],
    params: &PlaneCalibrationParams,
) -> Result<PlaneCalibration, LaserError> {
    params.validate()?;
    let mut per_view = Vec::with_capacity(views.len());
    for (i, v) in views.iter().enumerate() {
        per_view.push(view_points(camera, v, i, params)?);
    }
    let used: Vec<bool> = per_view.iter().map(|p| p.len() >= params.min_points_per_view).collect();
    let n_used = used.iter().filter(|u| **u).count();
    if n_used < params.min_views.max(2) {
        return Err(LaserError::TooFewViews {
            got: n_used,
            need: params.min_views.max(2),
        });
    }
    let mut points: Vec<(usize, Point3<f64>)> = Vec::new();
    for (i, pts) in per_view.iter().enumerate() {
        if used[i] {
            points.extend(pts.iter().map(|p| (i, *p)));
        }
    }
    let all: Vec<Point3<f64>> = points.iter().map(|(_, p)| *p).collect();
    let fit = ransac::<Plane>(&all, &params.ransac).map_err(|e| match e {
        weldscan_geometry::GeometryError::NoConsensus { .. } | weldscan_geometry::GeometryError::Degenerate { .. } => {
            LaserError::Degenerate {
                reason: "the stripe points are collinear or inconsistent",
            }
        }
        other => LaserError::Geometry(other),
    })?;
    let inlier_points: Vec<Point3<f64>> = fit.inliers.iter().map(|&i| all[i]).collect();
    let plane = orient(fit_plane_tls(&inlier_points).map_err(|_| LaserError::Degenerate {
        reason: "inliers are collinear: all stripes lie on one line",
    })?);
    let inlier_stats = ResidualStats::from_values(inlier_points.iter().map(|p| plane.signed_distance(p)))?;
    let mut is_inlier = vec![false; all.len()];
    for &i in &fit.inliers {
        is_inlier[i] = true;
    }
    let mut reports = Vec::with_capacity(views.len());
    for (i, pts) in per_view.iter().enumerate() {
        let inliers = points
            .iter()
            .zip(&is_inlier)
            .filter(|((v, _), inl)| *v == i && **inl)
            .count();
        let mean_abs = if pts.is_empty() {
            f64::NAN
        } else {
            pts.iter().map(|p| plane.signed_distance(p).abs()).sum::<f64>() / pts.len() as f64
        };
        // Leave this view out: TLS on the other views' inliers.
        let others: Vec<Point3<f64>> = points
            .iter()
            .zip(&is_inlier)
            .filter(|((v, _), inl)| *v != i && **inl)
            .map(|((_, p), _)| *p)
            .collect();
        let held_out = match fit_plane_tls(&others) {
            Ok(pl) if !pts.is_empty() => {
                pts.iter().map(|p| pl.signed_distance(p).abs()).sum::<f64>() / pts.len() as f64
            }
            _ => f64::NAN,
        };
        reports.push(PlaneViewReport {
            stripe_pixels: views[i].stripe.len(),
            points: pts.len(),
            inliers,
            mean_abs_residual_mm: mean_abs,
            held_out_mean_abs_residual_mm: held_out,
            used: used[i],
        });
    }
    let mut used_means: Vec<f64> = reports
        .iter()
        .filter(|r| r.used)
        .map(|r| r.mean_abs_residual_mm)
        .collect();
    // No used view, no outlier (the median is then None).
    let limit = median(&mut used_means).map_or(f64::INFINITY, |m| (3.0 * m).max(0.1));
    let outlier_views = reports
        .iter()
        .enumerate()
        .filter(|(_, r)| r.used && r.mean_abs_residual_mm > limit)
        .map(|(i, _)| i)
        .collect();
    Ok(PlaneCalibration {
        plane,
        inlier_stats,
        views: reports,
        outlier_views,
        points,
    })
}
