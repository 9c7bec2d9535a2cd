//! The calibration chain against the simulator's exact truth.

use std::sync::OnceLock;

use nalgebra::Point2;
use weldscan::camera::{CalibrationParams, DetectParams, GrayImage, PlanarView, calibrate, detect_checkerboard};
use weldscan::handeye::{HandEyeParams, board_half_turn, calibrate_hand_eye};
use weldscan::kinematics::geodesic_angle;
use weldscan::laser::{LaserView, PlaneCalibrationParams, calibrate_plane};
use weldscan::sim::{BoardParams, BoardTarget, CalibrationSession, Rig, SessionParams, calibration_session};

fn session() -> &'static CalibrationSession {
    static CELL: OnceLock<CalibrationSession> = OnceLock::new();
    CELL.get_or_init(|| {
        let params = SessionParams {
            count: 12,
            seed: 11,
            board: BoardParams {
                supersample: 2,
                ..Default::default()
            },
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
                let board = detect_checkerboard(&gray, &DetectParams::new(10, 6)).unwrap();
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
    assert!((i.fx / truth.fx - 1.0).abs() < 0.002 && (i.fy / truth.fy - 1.0).abs() < 0.002);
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
    assert!(angle < 0.05 && offset < 0.3, "{angle}° {offset} mm");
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
    assert!(rot < 0.05 && t < 1.0, "{rot}° {t} mm");
    let _ = &chain().views;
}
