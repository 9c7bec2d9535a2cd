//! `Scanner::scan` (snaps assembled and measured on all cores with the
//! `parallel` feature) gives the same cloud and report on one thread and
//! on several.

use nalgebra::{Isometry3, Translation3, Vector3};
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
    let (poses, profiles): (Vec<Isometry3<f64>>, Vec<_>) = (0..100)
        .map(|k| {
            let shift = Translation3::from(seam * (20.0 * (k / 4) as f64));
            (shift * session.snaps[k % 4].base_from_flange, stripes[k % 4].clone())
        })
        .unzip();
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
    assert_eq!(one, three);
}
