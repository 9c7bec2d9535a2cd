//! `Scanner::scan` (snaps assembled and measured on all cores with the
//! `parallel` feature) gives the same cloud and report on one thread and
//! on several, and `Scanner::measure_profiles` (no cloud kept) the same
//! report.

use nalgebra::{Isometry3, Point2, Translation3, Vector3};
use weldscan::laser::LaserSensor;
use weldscan::pipeline::{Calibration, Scanner};
use weldscan::sim::{JointSpec, Rig, SessionParams, scan_session};

#[test]
fn scanner_gives_the_same_scan_on_one_and_three_threads() {
    let rig = Rig::rig_2019();
    let session = scan_session(
        &rig,
        &JointSpec::v_groove(),
        &SessionParams {
            count: 4,
            distance_mm: 560.0,
            seed: 5,
            ..Default::default()
        },
    )
    .unwrap();
    let stripes = crate::common::sim_profiles(&session.snaps);
    // 100 snaps: the 4 rendered ones repeated along the straight seam (more
    // than pass 1 measures one by one: it goes coarse to fine).
    let seam = session.base_from_workpiece.rotation * Vector3::y();
    let (poses, mut profiles): (Vec<Isometry3<f64>>, Vec<Vec<Point2<f64>>>) = (0..100)
        .map(|k| {
            let shift = Translation3::from(seam * (20.0 * (k / 4) as f64));
            (shift * session.snaps[k % 4].base_from_flange, stripes[k % 4].clone())
        })
        .unzip();
    // Snap 1 also has pixels off the table path: one between columns, a
    // second one in a column already taken (both triangulated exactly) and
    // one outside the image (a dropout).
    let first = profiles[1][0];
    profiles[1].extend([
        Point2::new(first.x + 0.25, first.y),
        Point2::new(first.x, first.y + 0.5),
        Point2::new(-5.0, first.y),
    ]);
    let scanner = Scanner::new(Calibration {
        sensor: LaserSensor::new(rig.camera, rig.laser_plane),
        flange_from_camera: rig.flange_from_camera,
    });
    let run = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| scanner.scan(&poses, &profiles).unwrap())
    };
    let (one, three) = (run(1), run(3));
    assert!(one.1.profiles.iter().all(|p| p.is_ok()));
    assert_eq!(one.0.dropouts.len(), 100);
    assert_eq!(one.0.dropouts[1], one.0.dropouts[5] + 1);
    let sensor = &scanner.calibration.sensor;
    let snap1: Vec<_> = one.0.points.iter().filter(|p| p.snap == 1).collect();
    for px in &profiles[1][profiles[1].len() - 3..profiles[1].len() - 1] {
        let exact = sensor.triangulate(px).unwrap().unwrap();
        assert!(snap1.iter().any(|p| p.column == px.x && p.camera == exact), "{px}");
    }
    assert_eq!(one, three);
    let report_only = |threads| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| scanner.measure_profiles(&poses, &profiles).unwrap())
    };
    assert_eq!(report_only(1), one.1);
    assert_eq!(report_only(3), one.1);
}
