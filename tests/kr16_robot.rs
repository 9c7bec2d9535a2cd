//! The KR16-2 model against the flange poses the controller software recorded.

use weldscan::kinematics::{KukaKr16_2, geodesic_angle};
use weldscan::recording::read_robot_poses;

use crate::common::data_dir;

#[test]
#[cfg_attr(not(weldscan_data), ignore = "needs WELDSCAN_DATA (kr16-vgroove-2019)")]
fn kr16_fk_reproduces_all_18_recorded_flange_poses() {
    let Some(dir) = data_dir("kr16_fk_reproduces_all_18_recorded_flange_poses") else {
        return;
    };
    let poses = read_robot_poses(&dir.join("kr16-vgroove-2019/calibration/robot_poses.csv")).unwrap();
    assert_eq!(poses.len(), 18);
    let robot = KukaKr16_2::nominal();
    let (mut worst_mm, mut worst_rad) = (0.0f64, 0.0f64);
    for rec in &poses {
        let q = rec.joints.expect("robot_poses.csv has q1..q6");
        let fk = robot.base_from_flange(&q).unwrap();
        let dt = (fk.translation.vector - rec.base_from_flange.translation.vector).norm();
        let dr = geodesic_angle(
            &fk.rotation.to_rotation_matrix(),
            &rec.base_from_flange.rotation.to_rotation_matrix(),
        );
        worst_mm = worst_mm.max(dt);
        worst_rad = worst_rad.max(dr);
        // 1e-9 m = 1e-6 mm
        assert!(dt < 1e-6, "view {}: translation off by {dt} mm", rec.id);
        assert!(dr < 1e-9, "view {}: rotation off by {dr} rad", rec.id);
    }
    eprintln!("KR16-2 FK vs recorded poses: worst {worst_mm:.3e} mm, {worst_rad:.3e} rad");
}

#[test]
#[cfg_attr(not(weldscan_data), ignore = "needs WELDSCAN_DATA (kr16-vgroove-2019)")]
fn scan_flange_poses_parse_without_joints() {
    let Some(dir) = data_dir("scan_flange_poses_parse_without_joints") else {
        return;
    };
    let poses = read_robot_poses(&dir.join("kr16-vgroove-2019/scan/flange_poses.csv")).unwrap();
    assert_eq!(poses.len(), 44);
    assert!(poses.iter().all(|p| p.joints.is_none()));
    // 5 mm steps across the groove.
    let step = (poses[1].base_from_flange.translation.vector - poses[0].base_from_flange.translation.vector).norm();
    assert!((step - 5.0).abs() < 0.5, "step {step} mm");
}
