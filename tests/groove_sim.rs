//! Groove measurement of a simulated V-groove scan against its exact geometry.

use nalgebra::Point2;
use weldscan::groove::{GrooveParams, assemble, measure_scan};
use weldscan::laser::LaserSensor;
use weldscan::profile::{Background, ColumnResult, ImageView, Method, ProfileExtractor, ProfileParams};
use weldscan::sim::{JointSpec, Rig, SessionParams, scan_session};

#[test]
fn simulated_v_groove_is_measured_within_the_targets() {
    let rig = Rig::rig_2019();
    let spec = JointSpec {
        root_gap: 0.0,
        ..JointSpec::v_groove()
    };
    let session = scan_session(
        &rig,
        &spec,
        &SessionParams {
            count: 6,
            seed: 3,
            distance_mm: 560.0,
            ..Default::default()
        },
    )
    .unwrap();
    // Stripe centres from the rendered images, as a real sensor would see them.
    let mut extractor = ProfileExtractor::new(ProfileParams {
        method: Method::Cog {
            background: Background::Threshold,
        },
        threshold: 40,
        min_width: 2,
        ..Default::default()
    })
    .unwrap();
    let mut profiles = Vec::new();
    for snap in &session.snaps {
        let img = snap.image.to_u8();
        let view = ImageView::new(&img, snap.image.width, snap.image.height, snap.image.width).unwrap();
        let mut out = vec![ColumnResult::default(); snap.image.width];
        extractor.extract(&view, &mut out).unwrap();
        profiles.push(
            out.iter()
                .enumerate()
                .filter(|(_, c)| c.is_valid())
                .map(|(u, c)| Point2::new(u as f64, c.row))
                .collect::<Vec<_>>(),
        );
    }
    let sensor = LaserSensor::new(rig.camera, rig.laser_plane);
    let poses: Vec<_> = session.snaps.iter().map(|s| s.base_from_flange).collect();
    let cloud = assemble(&sensor, &rig.flange_from_camera, &poses, &profiles).unwrap();
    let cams: Vec<_> = poses.iter().map(|p| p * rig.flange_from_camera).collect();
    let report = measure_scan(&cloud, &rig.laser_plane, &cams, &GrooveParams::default()).unwrap();
    let t = session.truth;
    let stat = |name: &str| {
        report
            .stats
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, s)| s.median)
            .unwrap()
    };
    let (w, d, bl, br, a, th) = (
        stat("top_width"),
        stat("depth"),
        stat("left_bevel"),
        stat("right_bevel"),
        stat("area"),
        stat("thickness"),
    );
    eprintln!(
        "simulated V: width {w:.3} (true {:.3}), depth {d:.3} ({:.3}), bevels {:.3}° {:.3}° ({:.1}°), area {a:.2} ({:.2}), thickness {th:.3} ({:.3})",
        t.top_width,
        t.depth,
        bl.to_degrees(),
        br.to_degrees(),
        t.bevels.0.to_degrees(),
        t.area,
        t.thickness
    );
    assert!(report.profiles.iter().all(|p| p.is_ok()));
    assert!(
        (w - t.top_width).abs() < 0.05 && (d - t.depth).abs() < 0.05,
        "width {w} depth {d}"
    );
    assert!((bl - t.bevels.0).abs().to_degrees() < 0.1 && (br - t.bevels.1).abs().to_degrees() < 0.1);
    assert!((a / t.area - 1.0).abs() < 0.01, "area {a}");
    assert!((th - t.thickness).abs() < 0.05, "thickness {th}");
    let up = cams[0].rotation * -nalgebra::Vector3::z();
    let pm = weldscan::groove::measure_planes(&cloud, &up, &weldscan::groove::PlaneMethodParams::default()).unwrap();
    eprintln!(
        "simulated V, plane method: width {:.3}, bevels {:.3}° {:.3}°, thickness {:?}",
        pm.top_width,
        pm.bevels.0.to_degrees(),
        pm.bevels.1.to_degrees(),
        pm.thickness
    );
    assert!((pm.top_width - t.top_width).abs() < 0.05);
    assert!((pm.bevels.0 - t.bevels.0).abs().to_degrees() < 0.1 && (pm.bevels.1 - t.bevels.1).abs().to_degrees() < 0.1);
    assert!((pm.thickness.unwrap() - t.thickness).abs() < 0.05);
}
