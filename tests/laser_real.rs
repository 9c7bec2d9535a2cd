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
    assert!(mean_all <= 0.07, "mean |residual| {mean_all} mm");
    assert!(worst_loo <= 0.25, "worst leave-one-view-out residual {worst_loo} mm");
    assert!(used.len() >= 15, "only {} views usable", used.len());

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
    assert!(rise <= 0.05, "corner error rose by {:.1} %", 100.0 * rise);
    assert!(joint.stripe_stats.mean_abs < lc.inlier_stats.mean_abs);
}
