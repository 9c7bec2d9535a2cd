//! Ground-truth and bad-input tests of weldscan-handeye.

mod never_panics;

use nalgebra::{Isometry3, Point2, Point3, Vector3};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan_camera::{Camera, Distortion, Intrinsics, PlanarView};
use weldscan_handeye::*;
use weldscan_kinematics::{exp_so3, geodesic_angle, quaternion_from_rotation};

fn gauss(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

fn pose(r: Vector3<f64>, t: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(t.into(), quaternion_from_rotation(&exp_so3(&r)))
}

/// A random pose error whose rotation angle and translation length have RMS
/// `deg` and `mm` (σ / √3 per axis).
fn noise(rng: &mut Xoshiro256PlusPlus, deg: f64, mm: f64) -> Isometry3<f64> {
    let k = 1.0 / 3f64.sqrt();
    let r = Vector3::new(gauss(rng), gauss(rng), gauss(rng)) * (deg.to_radians() * k);
    let t = Vector3::new(gauss(rng), gauss(rng), gauss(rng)) * (mm * k);
    pose(r, t)
}

/// A rig like the recording: camera 60-140 mm off the flange looking along
/// its z, the board 600 mm away, 15 views with ±20° of wrist motion.
fn scene(n: usize, rng: &mut Xoshiro256PlusPlus) -> (Isometry3<f64>, Isometry3<f64>, Vec<Isometry3<f64>>) {
    let x = pose(
        Vector3::new(0.0, std::f64::consts::FRAC_PI_2, 0.0),
        Vector3::new(63.5, 134.8, 107.1),
    );
    let z = pose(Vector3::new(0.0, 0.0, 0.4), Vector3::new(700.0, -1100.0, 300.0));
    let a = (0..n)
        .map(|_| {
            // flange above the board with the camera looking down at it
            let r = Vector3::new(
                std::f64::consts::PI + rng.random_range(-0.35..0.35),
                rng.random_range(-0.35..0.35),
                rng.random_range(-0.5..0.5),
            );
            let t = Vector3::new(
                rng.random_range(600.0..800.0),
                rng.random_range(-1200.0..-1000.0),
                rng.random_range(850.0..950.0),
            );
            pose(r, t)
        })
        .collect();
    (x, z, a)
}

fn errors(est: &Isometry3<f64>, truth: &Isometry3<f64>) -> (f64, f64) {
    (
        geodesic_angle(&est.rotation.to_rotation_matrix(), &truth.rotation.to_rotation_matrix()).to_degrees(),
        (est.translation.vector - truth.translation.vector).norm(),
    )
}

#[test]
fn every_solver_is_exact_on_exact_motions() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    let (x, z, a) = scene(10, &mut rng);
    let b: Vec<Isometry3<f64>> = a.iter().map(|ai| (ai * x).inverse() * z).collect();
    let views: Vec<usize> = (0..10).collect();
    let (motions, _) = motion_pairs(&a, &b, &views, 0.05, 3.0);
    for method in [
        Method::ParkMartin,
        Method::TsaiLenz,
        Method::Daniilidis,
        Method::Andreff,
    ] {
        let est = solve(&motions, method).unwrap();
        let (r, t) = errors(&est, &x);
        assert!(r < 1e-6 && t < 1e-6, "{method:?}: {r}° {t} mm");
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    weldscan_numeric::median(&mut v).unwrap()
}

/// 15 views, camera noise 0.05° / 0.2 mm, robot noise 0.01° / 0.05 mm:
/// median errors of the refined solver over seeds ≤ 0.05° and ≤ 0.35 mm;
/// with 3 of 15 views corrupted, the same, and the 3 are named.
#[test]
fn refined_solver_meets_the_accuracy_targets_with_and_without_corruption() {
    for corrupt in [false, true] {
        let (mut rot, mut tra) = (Vec::new(), Vec::new());
        for seed in 0..40 {
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(100 + seed);
            let (x, z, a_true) = scene(15, &mut rng);
            let mut b: Vec<Isometry3<f64>> = a_true
                .iter()
                .map(|ai| (ai * x).inverse() * z * noise(&mut rng, 0.05, 0.2))
                .collect();
            let a: Vec<Isometry3<f64>> = a_true.iter().map(|ai| ai * noise(&mut rng, 0.01, 0.05)).collect();
            let bad = [2usize, 7, 11];
            if corrupt {
                // mis-paired robot poses: the camera pose of another view
                b.swap(bad[0], bad[1]);
                b[bad[2]] *= pose(Vector3::new(0.0, 0.05, 0.0), Vector3::new(5.0, 0.0, 0.0));
            }
            let he = calibrate_hand_eye(
                &a,
                &b,
                &HandEyeParams {
                    seed,
                    ..Default::default()
                },
                None,
            )
            .unwrap();
            let (r, t) = errors(&he.flange_from_camera, &x);
            rot.push(r);
            tra.push(t);
            if corrupt {
                let unused: Vec<usize> = (0..15).filter(|&i| !he.views[i].used).collect();
                assert_eq!(unused, bad.to_vec(), "seed {seed}");
                assert!(he.views[bad[0]].reason.is_some());
            }
        }
        let (mr, mt) = (median(rot), median(tra));
        eprintln!("corrupt {corrupt}: median rotation error {mr:.4}°, translation {mt:.4} mm");
        assert!(mr <= 0.05 && mt <= 0.35, "corrupt {corrupt}: {mr}° {mt} mm");
    }
}

#[test]
fn a_turned_board_is_found_and_resolved() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
    let (x, z, a) = scene(10, &mut rng);
    let turn = board_half_turn(10, 6, 20.0);
    let mut b: Vec<Isometry3<f64>> = a.iter().map(|ai| (ai * x).inverse() * z).collect();
    // view 4 detected turned by 180°
    b[4] *= turn.inverse();
    let params = HandEyeParams {
        board_turn: Some(turn),
        ..Default::default()
    };
    let he = calibrate_hand_eye(&a, &b, &params, None).unwrap();
    assert!(he.views[4].turned && he.views[4].used);
    assert!(
        he.views
            .iter()
            .enumerate()
            .all(|(i, v)| v.used && (v.turned == (i == 4)))
    );
    let (r, t) = errors(&he.flange_from_camera, &x);
    assert!(r < 1e-6 && t < 1e-6);
}

#[test]
fn bad_input_is_a_typed_error() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(4);
    let (x, z, a) = scene(6, &mut rng);
    let b: Vec<Isometry3<f64>> = a.iter().map(|ai| (ai * x).inverse() * z).collect();
    let p = HandEyeParams::default();
    assert!(matches!(
        calibrate_hand_eye(&a[..2], &b[..2], &p, None),
        Err(HandEyeError::TooFewViews { got: 2, need: 3 })
    ));
    assert!(matches!(
        calibrate_hand_eye(&a, &b[..5], &p, None),
        Err(HandEyeError::CountMismatch { .. })
    ));
    let mut nan = a.clone();
    nan[1].translation.vector.x = f64::NAN;
    let err = calibrate_hand_eye(&nan, &b, &p, None).unwrap_err();
    assert!(matches!(err, HandEyeError::NonFinite { view: 1 }));
    assert_eq!(err.to_string(), "pose of view 2 is not finite");
    // all rotations about one axis: X is not determined
    let axis: Vec<Isometry3<f64>> = (0..6)
        .map(|i| {
            pose(
                Vector3::new(0.0, 0.0, 0.3 * i as f64),
                Vector3::new(10.0 * i as f64, 0.0, 0.0),
            )
        })
        .collect();
    let bb: Vec<Isometry3<f64>> = axis.iter().map(|ai| (ai * x).inverse() * z).collect();
    let views: Vec<usize> = (0..6).collect();
    let (motions, _) = motion_pairs(&axis, &bb, &views, 0.05, 3.0);
    assert!(matches!(
        solve(&motions, Method::ParkMartin),
        Err(HandEyeError::DegenerateMotion { .. })
    ));
}

/// A pose `d` (rotation vector, translation) away from `p`, composed on the
/// left like the refinements' own perturbation.
fn nudged(p: &Isometry3<f64>, rot: f64, mm: f64) -> Isometry3<f64> {
    pose(
        Vector3::new(rot, -0.5 * rot, 0.7 * rot),
        Vector3::new(mm, -mm, 0.5 * mm),
    ) * p
}

#[test]
fn refine_ax_xb_recovers_x_from_a_perturbed_start_on_exact_motions() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
    let (x, z, a) = scene(10, &mut rng);
    let b: Vec<Isometry3<f64>> = a.iter().map(|ai| (ai * x).inverse() * z).collect();
    let views: Vec<usize> = (0..10).collect();
    let (motions, _) = motion_pairs(&a, &b, &views, 0.05, 3.0);
    let start = nudged(&x, 0.02, 3.0);
    let (r0, t0) = errors(&start, &x);
    let est = refine_ax_xb(&start, &motions, 200.0);
    let (r, t) = errors(&est, &x);
    assert!(r0 > 1.0 && t0 > 3.0);
    assert!(r < 1e-6 && t < 1e-5, "{r}° {t} mm");
}

#[test]
fn refine_ax_zb_recovers_x_and_z_from_a_perturbed_start() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(12);
    let (x, z, a) = scene(8, &mut rng);
    let b: Vec<Isometry3<f64>> = a.iter().map(|ai| (ai * x).inverse() * z).collect();
    let (ex, ez) = refine_ax_zb(&nudged(&x, 0.01, 2.0), &nudged(&z, -0.01, 4.0), &a, &b, 200.0);
    let ((rx, tx), (rz, tz)) = (errors(&ex, &x), errors(&ez, &z));
    assert!(rx < 1e-6 && tx < 1e-5 && rz < 1e-6 && tz < 1e-5, "{rx} {tx} {rz} {tz}");
}

/// A board 600 mm in front of view 0's camera, facing it (the scene's own
/// board need not be in front of the cameras for the pose-only tests).
fn board_in_front(x: &Isometry3<f64>, a: &[Isometry3<f64>]) -> Isometry3<f64> {
    a[0] * x * Isometry3::translation(-90.0, -50.0, 600.0)
}

/// A 3000 px camera and the 10 × 6 corners (20 mm) of the board seen
/// through the exact chain `X⁻¹ A⁻¹ Z`.
fn corner_views(x: &Isometry3<f64>, z: &Isometry3<f64>, a: &[Isometry3<f64>]) -> (Camera, Vec<PlanarView>) {
    let camera = Camera::new(
        Intrinsics {
            fx: 3000.0,
            fy: 3000.0,
            cx: 1024.0,
            cy: 544.0,
            skew: 0.0,
        },
        Distortion::default(),
        (2048, 1088),
    )
    .unwrap();
    let object: Vec<Point2<f64>> = (0..60)
        .map(|k| Point2::new(20.0 * (k % 10) as f64, 20.0 * (k / 10) as f64))
        .collect();
    let views = a
        .iter()
        .map(|ai| {
            let b = x.inverse() * ai.inverse() * z;
            let image = object
                .iter()
                .map(|o| camera.project(&(b * Point3::new(o.x, o.y, 0.0))).unwrap())
                .collect();
            PlanarView {
                object: object.clone(),
                image,
            }
        })
        .collect();
    (camera, views)
}

#[test]
fn refine_reprojection_recovers_x_and_z_from_exact_corners() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(13);
    let (x, _, a) = scene(8, &mut rng);
    let z = board_in_front(&x, &a);
    let (camera, views) = corner_views(&x, &z, &a);
    let (sx, sz) = (nudged(&x, 0.005, 1.0), nudged(&z, 0.005, 2.0));
    let before = chain_reprojection_error(&sx, &sz, &camera, &a[0], &views[0]);
    let (ex, ez) = refine_reprojection(&sx, &sz, &camera, &a, &views);
    let ((rx, tx), (rz, tz)) = (errors(&ex, &x), errors(&ez, &z));
    assert!(before > 1.0, "{before}");
    assert!(rx < 1e-5 && tx < 1e-4 && rz < 1e-5 && tz < 1e-4, "{rx} {tx} {rz} {tz}");
    assert!(chain_reprojection_error(&ex, &ez, &camera, &a[0], &views[0]) < 1e-6);
}

#[test]
fn every_refinement_and_every_method_is_exact_through_calibrate_hand_eye() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(14);
    let (x, _, a) = scene(10, &mut rng);
    let z = board_in_front(&x, &a);
    let b: Vec<Isometry3<f64>> = a.iter().map(|ai| (ai * x).inverse() * z).collect();
    let (camera, views) = corner_views(&x, &z, &a);
    for method in [
        Method::ParkMartin,
        Method::TsaiLenz,
        Method::Daniilidis,
        Method::Andreff,
    ] {
        for refinement in [
            Refinement::None,
            Refinement::AxXb,
            Refinement::AxZb,
            Refinement::Reprojection,
        ] {
            let params = HandEyeParams {
                method,
                refinement,
                iterations: 30,
                ..Default::default()
            };
            let he = calibrate_hand_eye(&a, &b, &params, Some((&camera, &views))).unwrap();
            let (r, t) = errors(&he.flange_from_camera, &x);
            assert!(he.views.iter().all(|v| v.used && v.reason.is_none()));
            assert!(r < 1e-5 && t < 1e-4, "{method:?} {refinement:?}: {r}° {t} mm");
        }
    }
}

#[test]
fn a_left_out_view_says_why_in_a_typed_reason() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(15);
    let (x, z, a) = scene(10, &mut rng);
    let mut b: Vec<Isometry3<f64>> = a.iter().map(|ai| (ai * x).inverse() * z).collect();
    // View 2's board moved 30 mm, view 6's turned by 3° about its origin.
    b[2] *= Isometry3::translation(30.0, 0.0, 0.0);
    b[6] *= pose(Vector3::new(0.0, 0.0, 3f64.to_radians()), Vector3::zeros());
    let params = HandEyeParams::default();
    let he = calibrate_hand_eye(&a, &b, &params, None).unwrap();
    match he.views[2].reason {
        Some(ViewRejection::OriginOff {
            deviation_mm,
            threshold_mm,
        }) => {
            assert!((deviation_mm - 30.0).abs() < 1e-6 && threshold_mm == params.origin_threshold_mm);
        }
        ref other => panic!("view 2: {other:?}"),
    }
    match he.views[6].reason {
        Some(ViewRejection::OrientationOff { deviation, threshold }) => {
            assert!((deviation.to_degrees() - 3.0).abs() < 1e-6 && threshold == params.rotation_threshold);
        }
        ref other => panic!("view 6: {other:?}"),
    }
    let text = he.views[2].reason.unwrap().to_string();
    assert!(
        text.contains("30.00 mm") && text.contains("threshold 2.00 mm"),
        "{text}"
    );
    assert!(he.views.iter().filter(|v| !v.used).count() == 2);
}
