//! The report of the recording: every stage's pictures, parsed as XML with
//! the expected elements counted.
//!
//! The README's pictures come from this test:
//! `WELDSCAN_REPORT_DIR=docs/report cargo test --test main report_of_the_recording`.

use std::collections::HashMap;
use std::path::PathBuf;

use nalgebra::Point2;
use weldscan::calibration_file::load_camera;
use weldscan::formats::report::{
    ReportParams, camera_section, groove_section, hand_eye_section, laser_section, write_report,
};
use weldscan::groove::{GrooveParams, assemble, measure_scan};
use weldscan::handeye::{HandEyeParams, board_half_turn, calibrate_hand_eye};
use weldscan::laser::{LaserSensor, PlaneCalibrationParams, calibrate_plane};
use weldscan::recording::{read_profile_pixels, read_robot_poses};

use crate::common::{data_dir, recording_camera, recording_laser_views};

/// Element counts of an SVG: by `class` attribute and by tag name.
fn census(text: &str, name: &str) -> (HashMap<String, usize>, HashMap<String, usize>, Vec<String>) {
    let doc = roxmltree::Document::parse(text).unwrap_or_else(|e| panic!("{name} is not XML: {e}"));
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg", "{name}");
    assert!(root.attribute("viewBox").is_some(), "{name}");
    let (mut classes, mut tags, mut texts) = (HashMap::new(), HashMap::new(), Vec::new());
    for n in doc.descendants().filter(|n| n.is_element()) {
        *tags.entry(n.tag_name().name().to_string()).or_insert(0) += 1;
        if let Some(c) = n.attribute("class") {
            *classes.entry(c.to_string()).or_insert(0) += 1;
        }
        if n.tag_name().name() == "text" {
            texts.push(n.text().unwrap_or_default().trim().to_string());
        }
    }
    (classes, tags, texts)
}

#[test]
fn report_of_the_recording() {
    let Some(dir) = data_dir("report_of_the_recording") else {
        return;
    };
    let root = dir.join("kr16-vgroove-2019");
    let rec = recording_camera(&dir);
    let cal = &rec.calibration;
    let labels: Vec<String> = (1..=18).map(|v| v.to_string()).collect();
    let lc = calibrate_plane(
        &cal.camera,
        &recording_laser_views(&dir),
        &PlaneCalibrationParams::for_checkerboard(10, 6, 20.0),
    )
    .unwrap();
    let robot = read_robot_poses(&root.join("calibration/robot_poses.csv")).unwrap();
    let a: Vec<_> = robot.iter().map(|r| r.base_from_flange).collect();
    let hp = HandEyeParams {
        board_turn: Some(board_half_turn(10, 6, 20.0)),
        ..Default::default()
    };
    let he = calibrate_hand_eye(&a, &cal.camera_from_board, &hp, None).unwrap();
    // The camera that made the recorded profiles, as they were written (MATLAB's 1-based pixels).
    let matlab = load_camera(&root.join("calibration/matlab_reference.json"), 0.0).unwrap();
    let profiles: Vec<Vec<Point2<f64>>> = (1..=44)
        .map(|k| read_profile_pixels(&root.join(format!("scan/profiles/{k:02}.csv")), &matlab).unwrap())
        .collect();
    let poses: Vec<_> = read_robot_poses(&root.join("scan/flange_poses.csv"))
        .unwrap()
        .iter()
        .map(|r| r.base_from_flange)
        .collect();
    let cloud = assemble(
        &LaserSensor::new(cal.camera, lc.plane),
        &he.flange_from_camera,
        &poses,
        &profiles,
    )
    .unwrap();
    let cams: Vec<_> = poses.iter().map(|p| p * he.flange_from_camera).collect();
    let scan = measure_scan(&cloud, &lc.plane, &cams, &GrooveParams::default()).unwrap();

    let params = ReportParams::default();
    let sections = vec![
        camera_section(cal, &rec.views, &labels, &params).unwrap(),
        laser_section(&lc, &cal.camera, &labels).unwrap(),
        hand_eye_section(&he, &labels).unwrap(),
        groove_section(&scan, &cloud, &params).unwrap(),
    ];
    let out = std::env::var_os("WELDSCAN_REPORT_DIR")
        .map(|d| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(d))
        .unwrap_or_else(|| std::env::temp_dir().join(format!("weldscan-report-{}", std::process::id())));
    let names: Vec<String> = sections
        .iter()
        .flat_map(|s| s.2.iter().map(|f| f.file_name.clone()))
        .collect();
    write_report(&out, "kr16-vgroove-2019", sections).unwrap();

    let index = std::fs::read_to_string(out.join("index.html")).unwrap();
    let svg = |name: &str| {
        assert!(index.contains(&format!("src=\"{name}\"")), "index.html lacks {name}");
        census(&std::fs::read_to_string(out.join(name)).unwrap(), name)
    };
    for name in &names {
        let (classes, _, texts) = svg(name);
        // Axes with units on every picture.
        assert!(classes.get("axes").is_some_and(|&n| n >= 1), "{name}: no axes");
        assert!(
            texts.iter().any(|t| t.contains("(mm)") || t.contains("(px)")),
            "{name}: no unit on an axis"
        );
    }
    let count = |m: &HashMap<String, usize>, k: &str| m.get(k).copied().unwrap_or(0);
    let (c, _, _) = svg("camera_reprojection.svg");
    assert_eq!(count(&c, "bar"), 18);
    let (c, _, texts) = svg("camera_residuals.svg");
    let corners: usize = rec.views.iter().map(|v| v.image.len()).sum();
    assert_eq!(count(&c, "arrow"), corners);
    assert_eq!(count(&c, "scale-bar"), 1);
    assert!(texts.iter().any(|t| t.contains("px (arrows ×")));
    let (c, _, _) = svg("camera_distortion.svg");
    assert_eq!(count(&c, "arrow"), 16 * 9, "16 x round(16 * 1088 / 2048) samples");
    let (c, _, _) = svg("camera_boards.svg");
    assert_eq!(count(&c, "board"), 18);
    let (c, _, texts) = svg("laser_residuals.svg");
    assert_eq!(count(&c, "view"), 18);
    let laser_out = lc
        .views
        .iter()
        .enumerate()
        .filter(|(i, v)| !v.used || lc.outlier_views.contains(i))
        .count();
    assert_eq!(count(&c, "reason"), laser_out);
    assert!(texts.iter().any(|t| t == "view 18"));
    let (c, _, _) = svg("laser_plane.svg");
    assert_eq!(count(&c, "frustum"), 8, "4 corner rays in 2 views");
    assert_eq!(count(&c, "plane"), 2);
    let (c, _, texts) = svg("hand_eye_deviation.svg");
    let left_out = he.views.iter().filter(|v| !v.used).count();
    assert_eq!(count(&c, "bar"), 18);
    assert!(left_out >= 1);
    assert_eq!(count(&c, "reason"), left_out);
    assert!(texts.iter().filter(|t| t.starts_with("view ")).count() >= left_out);
    let (c, _, texts) = svg("groove_profile_000.svg");
    assert!(count(&c, "point") > 100);
    assert!(count(&c, "flank") >= 4, "plate tops and flanks");
    assert_eq!(count(&c, "edge"), 2);
    assert_eq!(count(&c, "root"), 1);
    assert!(count(&c, "parameter") >= 9);
    assert!(texts.iter().any(|t| t.starts_with("top_width_mm = ")));
    let (c, _, _) = svg("groove_seam.svg");
    assert_eq!(count(&c, "seam"), 1);
    assert_eq!(count(&c, "annotated"), 6);
    let (c, _, _) = svg("groove_height_map.svg");
    assert!(count(&c, "cell") > 300, "{} cells", count(&c, "cell"));
    eprintln!("report of the recording: {} pictures in {}", names.len(), out.display());
    if std::env::var_os("WELDSCAN_REPORT_DIR").is_none() {
        std::fs::remove_dir_all(&out).ok();
    }
}
