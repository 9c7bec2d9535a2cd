//! Laser-plane calibration on the recording with our camera calibration and
//! the camera's own stripe profiles.

use weldscan::laser::{JointParams, PlaneCalibrationParams, calibrate_plane, refine_jointly};

use crate::common::{data_dir, recording_camera, recording_laser_views};

#[test]
#[cfg_attr(not(weldscan_data), ignore = "needs WELDSCAN_DATA (kr16-vgroove-2019)")]
fn laser_plane_of_the_recording() {
    let Some(dir) = data_dir("laser_plane_of_the_recording") else {
        return;
    };
    let rec = recording_camera(&dir);
    let cal = &rec.calibration;
    // Rows as the camera recorded them (offset 0): a constant row shift is
    // absorbed by the plane's distance (0.23 mm per pixel) and changes the
    // residual by < 0.01 mm, so the residual cannot settle the row origin.
    let views = recording_laser_views(&dir);
    let params = PlaneCalibrationParams::for_checkerboard(10, 6, 20.0);
    let lc = calibrate_plane(&cal.camera, &views, &params).unwrap();
    let all: Vec<f64> = lc
        .points
        .iter()
        .map(|(_, p)| lc.plane.signed_distance(p).abs())
        .collect();
    let mean_all = all.iter().sum::<f64>() / all.len() as f64;
    let axis_angle = lc.plane.normal.z.abs().asin().to_degrees();
    let used: Vec<usize> = (0..18).filter(|&i| lc.views[i].used).collect();
    let worst_loo = used
        .iter()
        .map(|&i| lc.views[i].held_out_mean_abs_residual_mm)
        .fold(0.0f64, f64::max);
    eprintln!(
        "laser plane: n = ({:.5}, {:.5}, {:.5}), d = {:.3} mm; {} points from {} views (unused: {:?}); \
         mean |r| {mean_all:.4} mm over all points, inliers {} mean {:.4} RMS {:.4} max {:.4} mm; \
         worst leave-one-out {worst_loo:.4} mm; plane-to-optical-axis angle {axis_angle:.2}°; flagged {:?}",
        lc.plane.normal.x,
        lc.plane.normal.y,
        lc.plane.normal.z,
        lc.plane.distance,
        lc.points.len(),
        used.len(),
        (0..18)
            .filter(|&i| !lc.views[i].used)
            .map(|i| i + 1)
            .collect::<Vec<_>>(),
        lc.inlier_stats.count,
        lc.inlier_stats.mean_abs,
        lc.inlier_stats.rms,
        lc.inlier_stats.max_abs,
        lc.outlier_views
    );
    // The README's figures (laser-plane section), with margins of about
    // one unit in their last stated digit (the chain is deterministic).
    let n = lc.plane.normal;
    assert!(
        (n.x - 0.00691).abs() < 5e-5 && (n.y - 0.91618).abs() < 5e-5 && (n.z - 0.40071).abs() < 5e-5,
        "normal {n:?}"
    );
    assert!((lc.plane.distance - 271.645).abs() < 0.01, "d {}", lc.plane.distance);
    assert_eq!((lc.points.len(), used.len()), (7251, 17));
    assert!(!lc.views[0].used, "view 1 is outside the board region");
    assert!((mean_all - 0.0556).abs() < 0.0005, "mean |residual| {mean_all} mm");
    assert!((lc.inlier_stats.rms - 0.069).abs() < 0.0015 && lc.inlier_stats.count == 7243);
    let rms_all = (all.iter().map(|r| r * r).sum::<f64>() / all.len() as f64).sqrt();
    assert!((rms_all - 0.070).abs() < 0.0015, "RMS {rms_all} mm");
    let worst_view = used
        .iter()
        .copied()
        .max_by(|&a, &b| {
            lc.views[a]
                .held_out_mean_abs_residual_mm
                .total_cmp(&lc.views[b].held_out_mean_abs_residual_mm)
        })
        .unwrap();
    assert!(
        (worst_loo - 0.175).abs() < 0.002 && worst_view == 7,
        "leave-one-out {worst_loo} mm at view {}",
        worst_view + 1
    );
    assert!((axis_angle - 23.6).abs() < 0.05, "{axis_angle}°");
    // Where the plane crosses the optical axis, and the calibrated sensor's
    // depth resolution at the image centre (sensor design section).
    let crossing = lc.plane.distance / n.z.abs();
    assert!((crossing - 678.0).abs() < 0.5, "{crossing} mm");
    let sensor = weldscan::laser::LaserSensor::new(cal.camera, lc.plane);
    let (w, h) = cal.camera.image_size;
    let (cu, cv) = (0.5 * (w as f64 - 1.0), 0.5 * (h as f64 - 1.0));
    let (per_px, _) = weldscan::laser::design::depth_per_pixel(&sensor, cu, cv).unwrap();
    let (noise_z, _) = weldscan::laser::design::depth_noise(&sensor, cu, cv, 0.1).unwrap();
    eprintln!(
        "calibrated sensor at the image centre: {per_px:.4} mm per pixel, {noise_z:.4} mm depth noise for 0.1 px"
    );
    assert!(
        (per_px - 0.58).abs() < 0.005 && (noise_z - 0.053).abs() < 0.0005,
        "{per_px} {noise_z}"
    );

    let joint = refine_jointly(
        &cal.camera,
        &rec.views,
        &views,
        &lc.plane,
        &params,
        &JointParams::default(),
    )
    .unwrap();
    let rise = joint.corner_error_px.1 / joint.corner_error_px.0 - 1.0;
    eprintln!(
        "joint: d = {:.3} mm, normal moved {:.4}°, corners {:.4} -> {:.4} px ({:+.2} %), stripe mean |r| {:.4} mm",
        joint.plane.distance,
        joint.plane.normal.dot(&lc.plane.normal).min(1.0).acos().to_degrees(),
        joint.corner_error_px.0,
        joint.corner_error_px.1,
        100.0 * rise,
        joint.stripe_stats.mean_abs
    );
    // README: corner error 0.1822 -> 0.1833 px (+0.6 %), stripe mean |r| 0.038 mm.
    assert!((joint.corner_error_px.0 - 0.1822).abs() < 0.0002 && (joint.corner_error_px.1 - 0.1833).abs() < 0.0005);
    assert!(
        (rise - 0.006).abs() < 0.002,
        "corner error rose by {:.2} %",
        100.0 * rise
    );
    assert!((joint.stripe_stats.mean_abs - 0.038).abs() < 0.001);
}
