//! The calibration chain against the simulator's exact truth.

use std::sync::OnceLock;

use nalgebra::Point2;
use weldscan::board_stripe::{BoardStripeParams, find_board_stripe};
use weldscan::camera::{
    CalibrationParams, DetectParams, GrayImage, PlanarView, calibrate, detect_checkerboard_excluding,
};
use weldscan::handeye::{HandEyeParams, board_half_turn, calibrate_hand_eye};
use weldscan::kinematics::geodesic_angle;
use weldscan::laser::{LaserView, PlaneCalibrationParams, calibrate_plane};
use weldscan::sim::{BoardTarget, CalibrationSession, Rig, SessionParams, calibration_session};

fn session() -> &'static CalibrationSession {
    static CELL: OnceLock<CalibrationSession> = OnceLock::new();
    CELL.get_or_init(|| {
        let params = SessionParams {
            count: 12,
            seed: 11,
            ..Default::default()
        };
        calibration_session(&Rig::rig_2019(), &BoardTarget::board_2019(), &params).unwrap()
    })
}

struct Chain {
    views: Vec<PlanarView>,
    calibration: weldscan::camera::Calibration,
}

fn chain() -> &'static Chain {
    static CELL: OnceLock<Chain> = OnceLock::new();
    CELL.get_or_init(|| {
        let s = session();
        let views: Vec<PlanarView> = s
            .views
            .iter()
            .map(|v| {
                let gray = GrayImage::new(&v.image, 2048, 1088, 2048).unwrap();
                // As calibrate_camera without stripe files: the laser line
                // is found in the board image and the corners it reaches
                // are left out.
                let stripe = find_board_stripe(&v.image, 2048, 1088, &BoardStripeParams::default()).unwrap();
                let board = detect_checkerboard_excluding(&gray, &DetectParams::new(10, 6), Some(&stripe)).unwrap();
                // The truth's ordering resolves the 180° ambiguity here.
                let direct: f64 = board.corners.iter().zip(&v.corners).map(|(a, b)| (a - b).norm()).sum();
                let turned: f64 = board
                    .turned_180()
                    .iter()
                    .zip(&v.corners)
                    .map(|(a, b)| (a - b).norm())
                    .sum();
                let corners = if direct <= turned {
                    board.corners.clone()
                } else {
                    board.turned_180()
                };
                let b2 = weldscan::camera::Checkerboard { corners, ..board };
                let (object, image) = b2.usable(20.0);
                PlanarView { object, image }
            })
            .collect();
        let calibration = calibrate(&views, (2048, 1088), &CalibrationParams::default()).unwrap();
        Chain { views, calibration }
    })
}

#[test]
fn camera_calibration_recovers_the_simulated_camera() {
    let truth = session().rig.camera.intrinsics;
    let cal = &chain().calibration;
    let i = cal.camera.intrinsics;
    eprintln!(
        "simulated camera: fx {:.2} (true {}), fy {:.2} ({}), cx {:.2} ({}), cy {:.2} ({}), k1 {:.4}, k2 {:.4}; mean error {:.4} px",
        i.fx,
        truth.fx,
        i.fy,
        truth.fy,
        i.cx,
        truth.cx,
        i.cy,
        truth.cy,
        cal.camera.distortion.k1,
        cal.camera.distortion.k2,
        cal.mean_error_px
    );
    // README (simulator section): fx within 0.0063 % (asserted with a
    // 0.0012 % margin; this session is seeded, so the margin only absorbs
    // harmless numerical changes). 0.0093 % before the views were spread
    // over the image (ViewSpread) and the outlier rule got its floor.
    assert!((i.fx / truth.fx - 1.0).abs() < 0.000075, "fx {} vs {}", i.fx, truth.fx);
    assert!((i.fy / truth.fy - 1.0).abs() < 0.002);
    assert!((i.cx - truth.cx).abs() < 3.0 && (i.cy - truth.cy).abs() < 3.0);
}

#[test]
fn laser_plane_from_simulated_views_matches_the_rig() {
    let s = session();
    let cal = &chain().calibration;
    // Exact stripe rows: the plane error then comes from the camera and pose
    // estimates only.
    let views: Vec<LaserView> = s
        .views
        .iter()
        .zip(&cal.camera_from_board)
        .map(|(v, pose)| LaserView {
            camera_from_board: *pose,
            stripe: v
                .stripe
                .iter()
                .enumerate()
                .filter_map(|(u, t)| t.map(|t| Point2::new(u as f64, t.row)))
                .collect(),
        })
        .collect();
    let plane = calibrate_plane(
        &cal.camera,
        &views,
        &PlaneCalibrationParams::for_checkerboard(10, 6, 20.0),
    )
    .unwrap();
    let truth = s.rig.laser_plane;
    let angle = plane.plane.normal.dot(&truth.normal).min(1.0).acos().to_degrees();
    let offset = (plane.plane.distance - truth.distance).abs();
    eprintln!(
        "simulated laser plane: normal off by {angle:.4}°, distance off by {offset:.4} mm, mean |r| {:.4} mm",
        plane.inlier_stats.mean_abs
    );
    // README: normal within 0.0054°, distance within 0.042 mm (0.0063° and
    // 0.0063 mm before the views were spread over the image: the distance
    // now carries the camera's scale error, fx 0.0063 % × 600 mm ≈ 0.038 mm).
    assert!(angle < 0.006 && offset < 0.045, "{angle}° {offset} mm");
}

#[test]
fn hand_eye_from_simulated_views_matches_the_rig() {
    let s = session();
    let cal = &chain().calibration;
    let a: Vec<_> = s.views.iter().map(|v| v.base_from_flange).collect();
    let params = HandEyeParams {
        board_turn: Some(board_half_turn(10, 6, 20.0)),
        ..Default::default()
    };
    let he = calibrate_hand_eye(&a, &cal.camera_from_board, &params, None).unwrap();
    let x = s.rig.flange_from_camera;
    let rot = geodesic_angle(
        &he.flange_from_camera.rotation.to_rotation_matrix(),
        &x.rotation.to_rotation_matrix(),
    )
    .to_degrees();
    let t = (he.flange_from_camera.translation.vector - x.translation.vector).norm();
    eprintln!(
        "simulated hand-eye: rotation off by {rot:.4}°, translation off by {t:.3} mm, {} views used",
        he.views.iter().filter(|v| v.used).count()
    );
    assert!(he.views.iter().all(|v| v.used));
    // README: within 0.0051° and 0.046 mm (0.0072° and 0.052 mm before the
    // views were spread over the image).
    assert!(rot < 0.006 && t < 0.05, "{rot}° {t} mm");
    let _ = &chain().views;
}

/// The laser crate's estimator alone: the true camera and board poses,
/// stripe rows extracted from the rendered images (realistic noise).
#[test]
fn laser_plane_estimator_on_rendered_stripes_with_true_poses() {
    use weldscan::profile::{ColumnResult, ImageView, stripe_pixels};
    let s = session();
    let mut extractor = crate::common::sim_extractor();
    let mut views = Vec::new();
    let mut errors = Vec::new();
    let mut measured = Vec::new();
    for (k, v) in s.views.iter().enumerate() {
        let frame = s
            .stripe_image(
                k,
                &weldscan::sim::StripeParams {
                    seed: k as u64,
                    ..Default::default()
                },
            )
            .unwrap();
        let data = frame.to_u8();
        let img = ImageView::new(&data, 2048, 1088, 2048).unwrap();
        let mut out = vec![ColumnResult::default(); 2048];
        extractor.extract(&img, &mut out).unwrap();
        let stripe: Vec<Point2<f64>> = stripe_pixels(&out)
            .into_iter()
            .filter(|p| v.stripe[p.x as usize].is_some_and(|t| (t.row - p.y).abs() < 2.0))
            .collect();
        errors.extend(stripe.iter().map(|p| p.y - v.stripe[p.x as usize].unwrap().row));
        measured.extend(
            stripe
                .iter()
                .map(|p| (*p, v.stripe[p.x as usize].unwrap().point_camera)),
        );
        views.push(LaserView {
            camera_from_board: v.camera_from_board,
            stripe,
        });
    }
    let rms_px = (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    let cal = calibrate_plane(
        &s.rig.camera,
        &views,
        &PlaneCalibrationParams::for_checkerboard(10, 6, 20.0),
    )
    .unwrap();
    let truth = s.rig.laser_plane;
    let angle = cal.plane.normal.dot(&truth.normal).min(1.0).acos().to_degrees();
    let offset = (cal.plane.distance - truth.distance).abs();
    // Triangulation error of the extracted stripes with the true sensor.
    let sensor = weldscan::laser::LaserSensor::new(s.rig.camera, truth);
    let mut tri = Vec::new();
    for v in &s.views {
        for (u, t) in v.stripe.iter().enumerate() {
            if let Some(t) = t
                && let Ok(Some(p)) = sensor.triangulate(&Point2::new(u as f64, t.row))
            {
                tri.push((p - t.point_camera).norm());
            }
        }
    }
    let tri_exact = tri.iter().cloned().fold(0.0f64, f64::max);
    let d: Vec<f64> = measured
        .iter()
        .filter_map(|(px, truth_p)| sensor.triangulate(px).ok().flatten().map(|p| (p - truth_p).norm()))
        .collect();
    let tri_rms = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
    let depth = measured.iter().map(|(_, p)| p.z).sum::<f64>() / measured.len() as f64;
    eprintln!(
        "laser estimator on rendered stripes (row RMS {rms_px:.4} px over {} pixels): normal off by {angle:.5}°, distance off by {offset:.5} mm; exact rows triangulate within {tri_exact:.2e} mm; extracted rows: {tri_rms:.4} mm RMS at {depth:.0} mm",
        errors.len()
    );
    assert!(tri_rms <= 0.02, "{tri_rms} mm");
    // README: within 0.00004° and 0.00036 mm (0.00016° and 0.0015 mm
    // before the views were spread over the image).
    assert!(angle < 0.00006 && offset < 0.0005, "{angle}° {offset} mm");
    assert!(tri_exact < 1e-6);
}
