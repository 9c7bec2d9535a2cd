//! Hand-eye calibration on all 18 views of the recording.

use weldscan::handeye::{HandEyeParams, board_half_turn, calibrate_hand_eye, chain_reprojection_error, turn_view};
use weldscan::recording::read_robot_poses;

use crate::common::{data_dir, recording_camera};

#[test]
#[cfg_attr(not(weldscan_data), ignore = "needs WELDSCAN_DATA (kr16-vgroove-2019)")]
fn hand_eye_finds_the_inconsistent_views_and_a_consistent_board() {
    let Some(dir) = data_dir("hand_eye_finds_the_inconsistent_views_and_a_consistent_board") else {
        return;
    };
    let rec = recording_camera(&dir);
    let cal = &rec.calibration;
    let robot = read_robot_poses(&dir.join("kr16-vgroove-2019/calibration/robot_poses.csv")).unwrap();
    let a: Vec<_> = robot.iter().map(|r| r.base_from_flange).collect();
    // 7 × 11 squares: the board looks the same turned by 180°.
    let params = HandEyeParams {
        board_turn: Some(board_half_turn(10, 6, 20.0)),
        ..Default::default()
    };
    let he = calibrate_hand_eye(&a, &cal.camera_from_board, &params, None).unwrap();
    let used: Vec<usize> = (0..18).filter(|&i| he.views[i].used).collect();
    let unused: Vec<usize> = (0..18).filter(|&i| !he.views[i].used).map(|i| i + 1).collect();
    let mean_dev = used.iter().map(|&i| he.views[i].board_origin_deviation_mm).sum::<f64>() / used.len() as f64;
    let chain = used
        .iter()
        .map(|&i| {
            let view = turn_view(&rec.views[i], he.views[i].turned, &params);
            chain_reprojection_error(&he.flange_from_camera, &he.base_from_board, &cal.camera, &a[i], &view)
        })
        .sum::<f64>()
        / used.len() as f64;
    let t = he.flange_from_camera.translation.vector;
    eprintln!(
        "hand-eye: flange_from_camera t = ({:.2}, {:.2}, {:.2}) mm; views used {:?}; left out {unused:?} ({}); \
         mean board-origin deviation {mean_dev:.3} mm; chain reprojection {chain:.3} px; pairs {:?}; conditioning {:.3}",
        t.x,
        t.y,
        t.z,
        used.iter().map(|i| i + 1).collect::<Vec<_>>(),
        unused
            .iter()
            .map(|&v| format!("{v}: {:.1} mm", he.views[v - 1].board_origin_deviation_mm))
            .collect::<Vec<_>>()
            .join(", "),
        he.pairs,
        he.conditioning
    );
    // The README's figures (hand-eye section), with margins of about one
    // unit in their last stated digit.
    assert_eq!(unused, vec![12, 15, 16, 17, 18]);
    assert!(
        (mean_dev - 0.283).abs() < 0.002,
        "mean board-origin deviation {mean_dev} mm"
    );
    assert!((chain - 1.213).abs() < 0.005, "chain reprojection {chain} px");
    assert!(
        (t.x - 56.82).abs() < 0.01 && (t.y - 136.42).abs() < 0.01 && (t.z - 104.92).abs() < 0.01,
        "{t:?}"
    );
    // The views left out are far off, not borderline: 43-184 mm and 5-28°.
    for &v in &unused {
        let s = &he.views[v - 1];
        let reason = s.reason.unwrap_or_else(|| panic!("view {v} left out without a reason"));
        eprintln!("view {v}: {reason}");
        assert!(
            s.board_origin_deviation_mm > 42.5 && s.board_origin_deviation_mm < 184.5,
            "view {v}: {reason}"
        );
        let deg = s.board_rotation_deviation.to_degrees();
        assert!(deg > 4.5 && deg < 28.5, "view {v}: {deg}°");
    }
}
