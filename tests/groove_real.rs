//! The recorded scan re-triangulated with this project's own calibration.

use nalgebra::{Point2, Point3};
use weldscan::groove::{GrooveParameter, GrooveParams, assemble, measure_scan};
use weldscan::handeye::{HandEyeParams, board_half_turn, calibrate_hand_eye};
use weldscan::laser::{LaserSensor, PlaneCalibrationParams, calibrate_plane};
use weldscan::recording::{read_profile_pixels, read_robot_poses};

use crate::common::{data_dir, recording_camera, recording_laser_views};

#[test]
#[cfg_attr(not(weldscan_data), ignore = "needs WELDSCAN_DATA (kr16-vgroove-2019)")]
fn recorded_scan_with_our_calibration() {
    let Some(dir) = data_dir("recorded_scan_with_our_calibration") else {
        return;
    };
    let root = dir.join("kr16-vgroove-2019");
    let rec = recording_camera(&dir);
    let cal = &rec.calibration;
    let views = recording_laser_views(&dir);
    let plane = calibrate_plane(
        &cal.camera,
        &views,
        &PlaneCalibrationParams::for_checkerboard(10, 6, 20.0),
    )
    .unwrap()
    .plane;
    let robot = read_robot_poses(&root.join("calibration/robot_poses.csv")).unwrap();
    let a: Vec<_> = robot.iter().map(|r| r.base_from_flange).collect();
    let params = HandEyeParams {
        board_turn: Some(board_half_turn(10, 6, 20.0)),
        ..Default::default()
    };
    let x = calibrate_hand_eye(&a, &cal.camera_from_board, &params, None)
        .unwrap()
        .flange_from_camera;
    // The recorded profiles are camera-frame points triangulated in 2019;
    // projecting them with the MATLAB camera model gives back the camera's
    // own pixels (whole columns, rows in 1/64 px), which we triangulate anew.
    let matlab = weldscan::calibration_file::load_camera(&root.join("calibration/matlab_reference.json"), 0.0).unwrap();
    let profiles: Vec<Vec<Point2<f64>>> = (1..=44)
        .map(|k| read_profile_pixels(&root.join(format!("scan/profiles/{k:02}.csv")), &matlab).unwrap())
        .collect();
    assert!(
        profiles[10].iter().all(|p| (p.x - p.x.round()).abs() < 1e-4),
        "recovered columns are whole pixels"
    );
    let scan = read_robot_poses(&root.join("scan/flange_poses.csv")).unwrap();
    let poses: Vec<_> = scan.iter().map(|r| r.base_from_flange).collect();
    let sensor = LaserSensor::new(cal.camera, plane);
    let cloud = assemble(&sensor, &x, &poses, &profiles).unwrap();
    let cams: Vec<_> = poses.iter().map(|p| p * x).collect();
    let report = measure_scan(&cloud, &plane, &cams, &GrooveParams::default()).unwrap();
    let measured = report.profiles.iter().filter(|p| p.is_ok()).count();
    let stat = |p: GrooveParameter| report.stats[&p].clone();
    // Stats hold angles in degrees (JSON units).
    let (w, d, bl, br, th) = (
        stat(GrooveParameter::TopWidth),
        stat(GrooveParameter::Depth),
        stat(GrooveParameter::LeftBevel),
        stat(GrooveParameter::RightBevel),
        stat(GrooveParameter::Thickness),
    );
    eprintln!(
        "recorded scan: {measured} of 44 profiles with a groove; median top width {:.3} mm (sd {:.3}), depth {:.3} mm, \
         bevels {:.3}° / {:.3}°, thickness {:.3} mm (robust sd {:.3}, caliper 15.01, 2019: 15.71)",
        w.median, w.std_dev, d.median, bl.median, br.median, th.median, th.robust_sigma
    );
    assert!(measured >= 30, "{measured} profiles measured");
    assert!((bl.median - 45.0).abs() < 0.5 && (br.median - 45.0).abs() < 0.5);
    assert!((w.median - 30.0).abs() < 0.3, "top width {}", w.median);
    // Plate top to the rib crests of the rubber mat it rests on: within
    // 0.2 mm of the caliper (2019: 15.71 mm, 0.70 off).
    assert!((th.median - 15.01).abs() < 0.2, "thickness {}", th.median);

    // The independent plane method on the same cloud.
    let up = cams[cams.len() / 2].rotation * -nalgebra::Vector3::z();
    let pm = weldscan::groove::measure_planes(&cloud, &up, &weldscan::groove::PlaneMethodParams::default()).unwrap();
    eprintln!(
        "plane method: top width {:.3} mm, bevels {:.3}° / {:.3}°, thickness {:?} mm",
        pm.top_width,
        pm.bevels.0.to_degrees(),
        pm.bevels.1.to_degrees(),
        pm.thickness
    );
    let pt = pm.thickness.expect("support plane seen");
    assert!((pt - 15.01).abs() < 0.2, "plane-method thickness {pt}");
    // The two methods agree within the per-profile scatter (1 sd).
    assert!((pm.top_width - w.median).abs() < w.std_dev);
    assert!((pm.bevels.0.to_degrees() - bl.median).abs() < bl.std_dev.max(0.1));
    assert!((pm.bevels.1.to_degrees() - br.median).abs() < br.std_dev.max(0.1));
    // Thickness: the plane method (crests of all snaps below the plate-top
    // planes) and the per-profile method (crests beside the plate in each
    // profile) agree within the per-profile scatter (robust sd).
    eprintln!(
        "thickness: plane method {pt:.3} mm, per-profile median {:.3} mm (robust sd {:.3})",
        th.median, th.robust_sigma
    );
    assert!(
        (pt - th.median).abs() < th.robust_sigma,
        "thickness {pt} vs {}",
        th.median
    );

    // The seam path: roots off the seam line flagged, the others smoothed.
    let on: Vec<&weldscan::groove::SeamPoint> = report.seam.iter().filter(|p| !p.off_seam).collect();
    let line = weldscan::geometry::fit_line3_tls(&on.iter().map(|p| p.root).collect::<Vec<_>>()).unwrap();
    let rms = |f: &dyn Fn(&weldscan::groove::SeamPoint) -> Point3<f64>| {
        (on.iter().map(|p| line.distance(&f(p)).powi(2)).sum::<f64>() / on.len() as f64).sqrt()
    };
    let (raw, smooth) = (rms(&|p| p.root), rms(&|p| p.smoothed_root));
    let off: Vec<usize> = report.seam.iter().filter(|p| p.off_seam).map(|p| p.snap + 1).collect();
    eprintln!(
        "seam: {} roots, off the seam line: snaps {off:?}; RMS distance from the seam line {raw:.3} mm raw, {smooth:.3} mm smoothed",
        report.seam.len()
    );
    assert!(smooth < raw && off.len() <= report.seam.len() / 5);

    // Comparison with the CAD mesh: x across (root at 68), y up (root at 0), z along the seam.
    let mesh = weldscan::sim::Mesh::from_stl(&root.join("workpiece/testpiece.stl")).unwrap();
    let mid = &report.seam[report.seam.len() / 2];
    let across = mid.normal.cross(&mid.tangent);
    let r =
        nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[across, mid.normal, mid.tangent]));
    let t = mid.root.coords - r * nalgebra::Vector3::new(68.0, 0.0, 100.0);
    let start = nalgebra::Isometry3::from_parts(t.into(), weldscan::kinematics::quaternion_from_rotation(&r));
    let pts: Vec<Point3<f64>> = cloud.points.iter().map(|p| p.base).collect();
    let cad = weldscan::groove::compare_with_mesh(&pts, &mesh.vertices, &mesh.triangles, &start, &Default::default())
        .unwrap();
    eprintln!(
        "CAD comparison: {} of {} points within 2 mm of the aligned mesh: mean {:.3} mm, RMS {:.3} mm, max {:.3} mm",
        cad.used,
        pts.len(),
        cad.mean_mm,
        cad.rms_mm,
        cad.max_mm
    );
    assert!(cad.used > pts.len() / 2);
}
