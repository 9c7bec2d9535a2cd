//! T (ISO 9692-1 3.1.1) and lap (3.1.3) joints on seeded random scenes:
//! rendered, extracted, assembled with the true calibration and measured
//! by `measure_scan`, as `groove_sweep` does, but scanned densely (9 snaps
//! 5 mm apart) and on bent seams: a T's web and flange seen from the side
//! make two concave corners with the plate's end on its support, and
//! across a bent seam a face in the laser plane is slightly curved and cut
//! into pieces (pass 1 of `measure_scan` sees it so).
//!
//! The longer run prints the class and the included-angle errors:
//!
//! ```text
//! cargo test --release --test main fillet_scenes_40 -- --ignored --nocapture
//! ```

use weldscan::groove::{GrooveParameter, GrooveParams, JointClass, measure_scan};
use weldscan::sim::{IsoClass, Rig, SceneParams, random_workpiece, scan_workpiece, scene_view};

use crate::common::sim_cloud;

/// Per profile of the scene: whether it reads as a fillet, and the
/// included angle's absolute error (°) when it does.
fn fillet_scene(class: IsoClass, seed: u64, scene: &SceneParams) -> Vec<(bool, Option<f64>)> {
    let rig = Rig::rig_2019();
    let w = random_workpiece(class, scene, seed).unwrap();
    let scan = scan_workpiece(&rig, &w, &scene_view(&w, 9, 5.0, seed)).unwrap();
    let (cloud, cams) = sim_cloud(&rig, &scan.snaps);
    let report = measure_scan(&cloud.unwrap(), &rig.laser_plane, &cams, &GrooveParams::default()).unwrap();
    scan.truth
        .iter()
        .zip(&report.profiles)
        .map(|(t, m)| match m {
            Ok(j) if j.class() == JointClass::Fillet => {
                let got = j.value(GrooveParameter::IncludedAngle);
                (true, got.zip(t.included_angle).map(|(g, a)| (g - a.to_degrees()).abs()))
            }
            _ => (false, None),
        })
        .collect()
}

/// Runs `seeds` of T and lap scenes; returns (profiles, fillets, sorted
/// angle errors).
fn fillet_scenes(seeds: std::ops::Range<u64>, scene: &SceneParams) -> (usize, usize, Vec<f64>) {
    let (mut n, mut right, mut errors) = (0, 0, Vec::new());
    for class in [IsoClass::Fillet, IsoClass::Lap] {
        for seed in seeds.clone() {
            for (ok, e) in fillet_scene(class, seed, scene) {
                n += 1;
                if ok {
                    right += 1;
                } else {
                    eprintln!("{class} seed {seed}: not a fillet");
                }
                errors.extend(e);
            }
        }
    }
    errors.sort_by(f64::total_cmp);
    (n, right, errors)
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * q).round() as usize]
}

/// Bent seams only (radius 50–400 mm), three seeds of each class: every
/// profile reads as a fillet (before the legs were counted over their
/// straight runs and square faces stopped reading as single bevels, some
/// of these read as single bevels or found no joint).
#[test]
fn fillet_scenes_bent_fast() {
    let scene = SceneParams {
        bent_probability: 1.0,
        ..SceneParams::default()
    };
    let (n, right, errors) = fillet_scenes(0..3, &scene);
    assert_eq!(right, n, "{right} of {n} profiles read as fillets");
    eprintln!(
        "included angle |error| median {:.3} max {:.3}",
        quantile(&errors, 0.5),
        quantile(&errors, 1.0)
    );
}

/// 20 seeds of each class, the default scene mix.
#[test]
#[ignore = "longer: cargo test --release --test main fillet_scenes_40 -- --ignored --nocapture"]
fn fillet_scenes_40() {
    let (n, right, errors) = fillet_scenes(0..20, &SceneParams::default());
    println!(
        "T and lap, 40 scenes, {n} profiles: {right} fillets ({:.1} %); included angle |error| median {:.3} p95 {:.3} max {:.3} deg",
        100.0 * right as f64 / n as f64,
        quantile(&errors, 0.5),
        quantile(&errors, 0.95),
        quantile(&errors, 1.0)
    );
    assert_eq!(right, n);
}

/// A mildly bent seam (seed 1 of the default scene mix, curvature −0.00274
/// /mm, R = 365 mm, a bow of 0.55 mm over the 40 mm scanned): every
/// profile's included angle within 0.05° of the true 90° (measured max
/// 0.026° for the T, 0.018° for the lap). Before the seam counted as
/// curved once its bow stood out of the roots' scatter (it was taken for
/// straight, its bow being under `seam_threshold_mm`), the sections took
/// the chord's direction: 1.57° at one end falling to 0.33° at the other;
/// before four roots got a quadratic, the second and last-but-one snaps
/// (a line through roots uneven about theirs) were off by 0.73° and 0.50°.
#[test]
fn fillet_scene_mild_bend_angles() {
    let scene = SceneParams::default();
    for class in [IsoClass::Fillet, IsoClass::Lap] {
        let profiles = fillet_scene(class, 1, &scene);
        assert_eq!(profiles.len(), 9);
        let worst = profiles
            .iter()
            .map(|(ok, e)| {
                assert!(ok, "{class}: not a fillet");
                e.expect("an included angle")
            })
            .fold(0.0f64, f64::max);
        eprintln!("{class} seed 1 (R 365 mm): included angle |error| max {worst:.3} deg");
        assert!(worst <= 0.05, "{class}: included angle off by {worst:.3} deg");
    }
}
