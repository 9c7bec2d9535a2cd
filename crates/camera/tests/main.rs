//! Ground-truth, derivative and bad-input tests of weldscan-camera.

mod never_panics;

use nalgebra::{Isometry3, Point2, Point3, Vector3};
use proptest::prelude::*;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan_camera::*;

fn gauss(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

fn rig_camera() -> Camera {
    Camera::new(
        Intrinsics {
            fx: 3026.0,
            fy: 3030.0,
            cx: 1038.0,
            cy: 569.0,
            skew: 0.0,
        },
        Distortion {
            k1: -0.047,
            k2: 0.37,
            p1: 2e-4,
            p2: -1e-4,
            k3: 0.0,
        },
        (2048, 1088),
    )
    .unwrap()
}

/// The rig camera with radial distortion only (k1, k2): what a K1K2 model
/// can recover exactly.
fn radial_rig_camera() -> Camera {
    Camera {
        distortion: Distortion {
            k1: -0.047,
            k2: 0.37,
            ..Default::default()
        },
        ..rig_camera()
    }
}

fn board() -> Vec<Point2<f64>> {
    (0..60)
        .map(|i| Point2::new((i % 10) as f64 * 20.0, (i / 10) as f64 * 20.0))
        .collect()
}

/// The board seen by `cam` from `pose`, each corner moved by Gaussian noise
/// of `sigma` px per axis.
fn noisy_view(cam: &Camera, pose: &Isometry3<f64>, sigma: f64, rng: &mut Xoshiro256PlusPlus) -> PlanarView {
    let image = board()
        .iter()
        .map(|p| {
            let q = cam.project(&(pose * Point3::new(p.x, p.y, 0.0))).unwrap();
            Point2::new(q.x + sigma * gauss(rng), q.y + sigma * gauss(rng))
        })
        .collect();
    PlanarView { object: board(), image }
}

/// Board poses in front of the camera, tilted by up to ±0.5 rad.
fn poses(n: usize, rng: &mut Xoshiro256PlusPlus) -> Vec<Isometry3<f64>> {
    (0..n)
        .map(|_| {
            let w = Vector3::new(
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.3..0.3),
            );
            let r = weldscan_kinematics::exp_so3(&w);
            // board centre on the optical axis at 500–650 mm
            let centre = r * Vector3::new(90.0, 50.0, 0.0);
            let t = Vector3::new(
                rng.random_range(-30.0..30.0),
                rng.random_range(-20.0..20.0),
                rng.random_range(500.0..650.0),
            ) - centre;
            Isometry3::from_parts(t.into(), weldscan_kinematics::quaternion_from_rotation(&r))
        })
        .collect()
}

#[test]
fn analytic_jacobians_match_finite_differences() {
    let cam = rig_camera();
    let p = Point3::new(40.0, -25.0, 480.0);
    let (_, jx, jc) = cam.project_with_jacobians(&p).unwrap();
    for k in 0..3 {
        let h = 1e-4;
        let mut a = p;
        let mut b = p;
        a[k] += h;
        b[k] -= h;
        let fd = (cam.project(&a).unwrap() - cam.project(&b).unwrap()) / (2.0 * h);
        assert!(
            (fd - jx.column(k)).norm() < 1e-5 * (1.0 + fd.norm()),
            "point {k}: {fd} vs {}",
            jx.column(k)
        );
    }
    let params = cam.params();
    for k in 0..N_CAMERA_PARAMS {
        let h = if k < 5 { 1e-4 } else { 1e-7 };
        let (mut a, mut b) = (params, params);
        a[k] += h;
        b[k] -= h;
        let fd = (cam.with_params(&a).project(&p).unwrap() - cam.with_params(&b).project(&p).unwrap()) / (2.0 * h);
        assert!(
            (fd - jc.column(k)).norm() < 1e-5 * (1.0 + fd.norm()),
            "{}: {fd} vs {}",
            CAMERA_PARAM_NAMES[k],
            jc.column(k)
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn undistort_inverts_project_everywhere_in_the_image(u in 0.0..2047.0f64, v in 0.0..1087.0f64) {
        let cam = rig_camera();
        let pixel = Point2::new(u, v);
        let ray = cam.unproject(&pixel).unwrap();
        let back = cam.project(&Point3::from(ray.into_inner() * 500.0)).unwrap();
        prop_assert!((back - pixel).norm() < 1e-6, "{pixel} -> {back}");
    }
}

#[test]
fn undistortion_outside_the_invertible_region_is_an_error() {
    // Strong barrel distortion folds back beyond a radius.
    let cam = Camera::new(
        Intrinsics {
            fx: 500.0,
            fy: 500.0,
            cx: 320.0,
            cy: 240.0,
            skew: 0.0,
        },
        Distortion {
            k1: -0.6,
            ..Default::default()
        },
        (640, 480),
    )
    .unwrap();
    assert!(matches!(
        cam.undistort_pixel(&Point2::new(5000.0, 4000.0)),
        Err(CameraError::UndistortNoConvergence { .. } | CameraError::UndistortOutsideModel { .. })
    ));
}

/// Board poses as in Zhang's simulation: each tilted by 30°–45° about a
/// random axis in the board plane, board centre on the optical axis.
fn tilted_poses(n: usize, rng: &mut Xoshiro256PlusPlus) -> Vec<Isometry3<f64>> {
    (0..n)
        .map(|_| {
            let phi: f64 = rng.random_range(0.0..std::f64::consts::TAU);
            let tilt = rng.random_range(30f64.to_radians()..45f64.to_radians());
            let r = weldscan_kinematics::exp_so3(&(Vector3::new(phi.cos(), phi.sin(), 0.0) * tilt));
            let centre = r * Vector3::new(90.0, 50.0, 0.0);
            let t = Vector3::new(0.0, 0.0, rng.random_range(500.0..650.0)) - centre;
            Isometry3::from_parts(t.into(), weldscan_kinematics::quaternion_from_rotation(&r))
        })
        .collect()
}

/// Zhang's simulation: corners with σ = 0.5 px noise, 10 views of a 10 × 6
/// board tilted 30°–45°, the rig's k1, k2 distortion estimated with the rest;
/// the RMS relative focal error over 30 seeds (fx and fy) is ≤ 0.35 %, as in
/// Zhang's averaged trials (the worst single seed is printed).
#[test]
fn zhang_simulation_recovers_focal_lengths() {
    const MODEL: DistortionModel = DistortionModel::K1K2;
    let truth = radial_rig_camera();
    let mut worst: f64 = 0.0;
    let mut sum_sq = 0.0;
    for seed in 0..30 {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let views: Vec<PlanarView> = tilted_poses(10, &mut rng)
            .iter()
            .map(|pose| noisy_view(&truth, pose, 0.5, &mut rng))
            .collect();
        let params = CalibrationParams {
            distortion: MODEL,
            ..Default::default()
        };
        let cal = calibrate(&views, (2048, 1088), &params).unwrap();
        let ex = (cal.camera.intrinsics.fx / truth.intrinsics.fx - 1.0).abs();
        let ey = (cal.camera.intrinsics.fy / truth.intrinsics.fy - 1.0).abs();
        worst = worst.max(ex).max(ey);
        sum_sq += ex * ex + ey * ey;
        // the reported error is the noise level: σ·√(π/2) ≈ 0.63 px mean
        assert!((cal.mean_error_px - 0.5 * (std::f64::consts::PI / 2.0).sqrt()).abs() < 0.05);
    }
    let rms = (sum_sq / 60.0).sqrt();
    eprintln!(
        "relative focal error over 30 seeds: RMS {:.4} %, worst {:.4} %",
        100.0 * rms,
        100.0 * worst
    );
    assert!(rms <= 0.0035, "RMS {rms}");
}

#[test]
fn standard_errors_match_the_scatter_of_estimates() {
    let truth = radial_rig_camera();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(99);
    let pose_set = poses(12, &mut rng);
    let (mut fx, mut se) = (Vec::new(), Vec::new());
    for _ in 0..40 {
        let views: Vec<PlanarView> = pose_set
            .iter()
            .map(|pose| noisy_view(&truth, pose, 0.3, &mut rng))
            .collect();
        let cal = calibrate(&views, (2048, 1088), &CalibrationParams::default()).unwrap();
        fx.push(cal.camera.intrinsics.fx);
        se.push(cal.standard_errors[0]);
    }
    let mean = fx.iter().sum::<f64>() / fx.len() as f64;
    let sd = (fx.iter().map(|f| (f - mean).powi(2)).sum::<f64>() / (fx.len() - 1) as f64).sqrt();
    let mean_se = se.iter().sum::<f64>() / se.len() as f64;
    eprintln!("fx scatter {sd:.3} px, mean reported SE {mean_se:.3} px");
    assert!(mean_se > 0.6 * sd && mean_se < 1.6 * sd, "SE {mean_se} vs scatter {sd}");
}

/// Renders a board (7 × 11 squares, 10 × 6 inner corners, 20 mm) seen by a
/// distortion-free camera, 4 × 4 supersampled, with a bright laser line
/// across it and 2 DN noise; returns the image and the true corners.
fn render_board(cam: &Camera, pose: &Isometry3<f64>, laser: bool, seed: u64) -> (Vec<u8>, Vec<Point2<f64>>) {
    let (w, h) = cam.image_size;
    let k_inv = cam.k_matrix().try_inverse().unwrap();
    let r = pose.rotation.to_rotation_matrix();
    let n = r * Vector3::z();
    let t = pose.translation.vector;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut img = vec![0u8; w * h];
    for v in 0..h {
        for u in 0..w {
            let mut acc = 0.0;
            for sy in 0..4 {
                for sx in 0..4 {
                    let (pu, pv) = (u as f64 - 0.375 + 0.25 * sx as f64, v as f64 - 0.375 + 0.25 * sy as f64);
                    let ray = k_inv * Vector3::new(pu, pv, 1.0);
                    let s = n.dot(&t) / n.dot(&ray);
                    let p_board = r.inverse() * (ray * s - t);
                    // board coordinates: corner (0,0) at the origin, squares of 20 mm
                    let (i, j) = ((p_board.x / 20.0 + 1.0).floor(), (p_board.y / 20.0 + 1.0).floor());
                    acc += if (-1.0..12.0).contains(&i) && (-1.0..8.0).contains(&j) {
                        if (0.0..11.0).contains(&i) && (0.0..7.0).contains(&j) && (i as i64 + j as i64) % 2 == 0 {
                            25.0
                        } else {
                            215.0
                        }
                    } else {
                        90.0
                    };
                }
            }
            let mut value = acc / 16.0 + 2.0 * gauss(&mut rng);
            if laser && ((v as f64) - (0.08 * u as f64 + 420.0)).abs() < 2.0 {
                value = 255.0;
            }
            img[v * w + u] = value.round().clamp(0.0, 255.0) as u8;
        }
    }
    let corners = board()
        .iter()
        .map(|p| cam.project(&(pose * Point3::new(p.x, p.y, 0.0))).unwrap())
        .collect();
    (img, corners)
}

/// Orientation and symmetry of boards rendered here without lens blur (the
/// accuracy target on realistically blurred renders is asserted in
/// weldscan-sim's tests: 0.044 px; these sharp 4 × 4 supersampled renders
/// give about 0.063 px, printed).
#[test]
fn rendered_boards_are_ordered_clockwise_and_flagged_symmetric() {
    let cam = Camera {
        distortion: Distortion::default(),
        ..rig_camera()
    };
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
    let mut sq = Vec::new();
    for (k, pose) in poses(4, &mut rng).iter().enumerate() {
        let (img, truth) = render_board(&cam, pose, k % 2 == 1, k as u64);
        let gray = GrayImage::new(&img, 2048, 1088, 2048).unwrap();
        let found = detect_checkerboard(&gray, &DetectParams::new(10, 6)).unwrap();
        // the board is symmetric: compare with whichever ordering matches
        let direct: f64 = found.corners.iter().zip(&truth).map(|(a, b)| (a - b).norm()).sum();
        let turned: f64 = found.turned_180().iter().zip(&truth).map(|(a, b)| (a - b).norm()).sum();
        let corners = if direct <= turned {
            found.corners.clone()
        } else {
            found.turned_180()
        };
        assert!(found.ambiguous_180);
        for ((c, t), s) in corners.iter().zip(&truth).zip(&found.flaws) {
            if s.is_none() {
                sq.push(c - t);
            }
        }
        // board z = x × y points away from the camera: x then y turn clockwise
        let (e1, e2) = (corners[1] - corners[0], corners[10] - corners[0]);
        assert!(e1.x * e2.y - e1.y * e2.x > 0.0);
    }
    let rms = (sq.iter().map(|e| e.norm_squared()).sum::<f64>() / sq.len() as f64).sqrt();
    eprintln!(
        "sharp rendered boards: corner RMS error {rms:.4} px over {} corners",
        sq.len()
    );
    // Sharp edges bias the gradient estimator; it still finds every corner
    // within a tenth of a pixel.
    assert!(rms < 0.1, "corner RMS {rms} px");
}

#[test]
fn bad_input_is_a_typed_error() {
    let cam = rig_camera();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    let make = |pose: &Isometry3<f64>| PlanarView {
        object: board(),
        image: board()
            .iter()
            .map(|p| cam.project(&(pose * Point3::new(p.x, p.y, 0.0))).unwrap())
            .collect(),
    };
    let views: Vec<PlanarView> = poses(4, &mut rng).iter().map(make).collect();
    let p = CalibrationParams::default();
    assert!(matches!(
        calibrate(&views[..2], (2048, 1088), &p),
        Err(CameraError::TooFewViews { got: 2, need: 3 })
    ));
    // all boards parallel (translated only): the conic is undetermined
    let parallel: Vec<PlanarView> = (0..4)
        .map(|i| {
            make(&Isometry3::translation(
                -90.0 + 10.0 * i as f64,
                -50.0,
                600.0 + 20.0 * i as f64,
            ))
        })
        .collect();
    assert!(matches!(
        calibrate(&parallel, (2048, 1088), &p),
        Err(CameraError::Degenerate { .. })
    ));
    let mut mismatched = views.clone();
    mismatched[1].image.pop();
    assert!(matches!(
        calibrate(&mismatched, (2048, 1088), &p),
        Err(CameraError::CountMismatch { view: 1, .. })
    ));
    let mut nan = views.clone();
    nan[2].image[5].x = f64::NAN;
    assert!(matches!(
        calibrate(&nan, (2048, 1088), &p),
        Err(CameraError::NonFinite { .. })
    ));
    assert!(matches!(
        cam.project(&Point3::new(0.0, 0.0, -1.0)),
        Err(CameraError::BehindCamera { .. })
    ));
    // Absurd image sizes: refused by the constructor, and by the per-pixel
    // map built from a camera whose public fields were set by hand.
    assert!(matches!(
        Camera::new(cam.intrinsics, cam.distortion, (usize::MAX, 2)),
        Err(CameraError::ImageTooLarge {
            max: weldscan_camera::MAX_IMAGE_SIDE,
            ..
        })
    ));
    let mut huge = cam;
    huge.image_size = (1 << 40, 1 << 40);
    assert!(matches!(
        UndistortMap::new(&huge),
        Err(CameraError::ImageTooLarge { .. })
    ));
    assert!(
        Camera::new(
            Intrinsics {
                fx: -1.0,
                fy: 1.0,
                cx: 0.0,
                cy: 0.0,
                skew: 0.0
            },
            Distortion::default(),
            (10, 10)
        )
        .is_err()
    );
    // detection: wrong buffer, grid size that does not match
    assert!(matches!(
        GrayImage::new(&[0u8; 10], 5, 3, 5),
        Err(CameraError::BadImage { .. })
    ));
    // sizes whose byte count overflows usize are an error, not a panic
    assert!(matches!(
        GrayImage::new(&[0u8; 10], 5, usize::MAX, usize::MAX / 2),
        Err(CameraError::BadImage { .. })
    ));
    let (img, _) = render_board(
        &Camera {
            distortion: Distortion::default(),
            ..cam
        },
        &poses(1, &mut rng)[0],
        false,
        3,
    );
    let gray = GrayImage::new(&img, 2048, 1088, 2048).unwrap();
    assert!(matches!(
        detect_checkerboard(&gray, &DetectParams::new(12, 6)),
        Err(DetectError::NotFound { .. })
    ));
    let blank = vec![128u8; 640 * 480];
    let gray = GrayImage::new(&blank, 640, 480, 640).unwrap();
    assert!(matches!(
        detect_checkerboard(&gray, &DetectParams::new(10, 6)),
        Err(DetectError::NotFound { .. })
    ));
    assert!(matches!(
        detect_checkerboard(&gray, &DetectParams::new(1, 6)),
        Err(DetectError::Input(_))
    ));
}

#[test]
fn undistortion_map_points_at_the_distorted_pixel() {
    let cam = rig_camera();
    let map = UndistortMap::new(&cam).unwrap();
    for (u, v) in [(0usize, 0usize), (1024, 544), (2047, 1087), (300, 900)] {
        let s = map.source[v * 2048 + u];
        // the source position is where the ideal pixel's ray lands with distortion
        let ideal = Point2::new(u as f64, v as f64);
        let k_inv = cam.k_matrix().try_inverse().unwrap();
        let ray = k_inv * Vector3::new(ideal.x, ideal.y, 1.0);
        let p = cam.project(&Point3::from(ray * 100.0)).unwrap();
        assert!((p.x - s.x as f64).abs() < 1e-3 && (p.y - s.y as f64).abs() < 1e-3);
        // and undistorting that source pixel gives the ideal pixel back
        let back = cam.undistort_pixel(&Point2::new(s.x as f64, s.y as f64)).unwrap();
        assert!((back - ideal).norm() < 1e-2);
    }
    assert!(matches!(map.remap(&[0u8; 10]), Err(CameraError::BadImage { .. })));
}

#[test]
fn huber_loss_resists_a_gross_corner_error() {
    let truth = radial_rig_camera();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(21);
    let mut views: Vec<PlanarView> = tilted_poses(8, &mut rng)
        .iter()
        .map(|pose| noisy_view(&truth, pose, 0.1, &mut rng))
        .collect();
    // a few corners detected 15 px off (a reflection, a laser line)
    for (v, c) in [(0, 5), (2, 33), (5, 58), (7, 12)] {
        views[v].image[c].x += 15.0;
    }
    let plain = calibrate(&views, (2048, 1088), &CalibrationParams::default()).unwrap();
    let huber = calibrate(
        &views,
        (2048, 1088),
        &CalibrationParams {
            huber_px: Some(1.0),
            ..Default::default()
        },
    )
    .unwrap();
    let err = |c: &Calibration| (c.camera.intrinsics.fx / truth.intrinsics.fx - 1.0).abs();
    eprintln!(
        "fx error with 4 gross corners: least squares {:.4} %, Huber {:.4} %",
        100.0 * err(&plain),
        100.0 * err(&huber)
    );
    assert!(err(&huber) < 0.5 * err(&plain));
    assert!(err(&huber) < 0.001);
}

/// The lens model chosen by the data on corner sets with 0.05 px noise
/// (15 views like the recording's): the radial-only lens keeps k1, k2, the
/// rig's lens with tangential terms and a k3 gets the full model, on every
/// seed; the choice names its reason.
#[test]
fn auto_model_keeps_the_simplest_lens_model_the_data_support() {
    let radial = radial_rig_camera();
    let full = Camera {
        distortion: Distortion {
            k1: -0.1,
            k2: 0.3,
            p1: 1e-3,
            p2: -8e-4,
            k3: 0.4,
        },
        ..rig_camera()
    };
    let params = CalibrationParams {
        distortion: DistortionModel::Auto,
        ..Default::default()
    };
    for seed in 0..6 {
        for (truth, want) in [(&radial, DistortionModel::K1K2), (&full, DistortionModel::Full)] {
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(100 + seed);
            let views: Vec<PlanarView> = poses(15, &mut rng)
                .iter()
                .map(|pose| noisy_view(truth, pose, 0.05, &mut rng))
                .collect();
            let cal = calibrate(&views, (2048, 1088), &params).unwrap();
            let choice = cal.model_choice.as_ref().unwrap();
            assert_eq!(cal.model, want, "seed {seed}: {}", choice.reason);
            assert_eq!(choice.chosen, want);
            assert_eq!(choice.candidates.len(), 2);
            let simplest = matches!(choice.reason, ModelReason::SimplestSufficient);
            assert_eq!(simplest, want == DistortionModel::K1K2);
        }
    }
}

/// A view with gross corner errors is named, left out of the final fit and
/// still reported (its pose from the final camera); with too few views left
/// the calibration is an error.
#[test]
fn a_view_that_stands_out_is_left_out() {
    let truth = radial_rig_camera();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(9);
    let mut views: Vec<PlanarView> = poses(8, &mut rng)
        .iter()
        .map(|pose| noisy_view(&truth, pose, 0.05, &mut rng))
        .collect();
    for p in views[5].image.iter_mut() {
        p.x += 1.5 * gauss(&mut rng);
        p.y += 1.5 * gauss(&mut rng);
    }
    let cal = calibrate(&views, (2048, 1088), &CalibrationParams::default()).unwrap();
    assert_eq!(cal.outlier_views, vec![5]);
    assert!(cal.outliers_excluded);
    assert_eq!(cal.views.len(), 8);
    assert_eq!(cal.camera_from_board.len(), 8);
    assert!(cal.views[5].mean_error_px > 1.0 && cal.views[5].pose_standard_errors[0].is_nan());
    assert!(cal.mean_error_px < 0.1, "{}", cal.mean_error_px);
    let all_views = CalibrationParams {
        exclude_outlier_views: false,
        ..Default::default()
    };
    let with_it = calibrate(&views, (2048, 1088), &all_views).unwrap();
    assert!(!with_it.outliers_excluded && with_it.outlier_views == vec![5]);
    let fx_error = |c: &Calibration| (c.camera.intrinsics.fx / truth.intrinsics.fx - 1.0).abs();
    eprintln!(
        "fx error without the bad view {:.4} %, with it {:.4} %",
        100.0 * fx_error(&cal),
        100.0 * fx_error(&with_it)
    );
    assert!(fx_error(&cal) < fx_error(&with_it));
    let strict = CalibrationParams {
        min_views: 8,
        ..Default::default()
    };
    assert_eq!(
        calibrate(&views, (2048, 1088), &strict),
        Err(CameraError::TooFewViews { got: 7, need: 8 })
    );
}

/// A view with three times the others' error but far below any real flaw
/// (corner noise 0.09 px against 0.03 px) stays in under the rule's
/// absolute floor, and stands out without it.
#[test]
fn a_view_only_relatively_worse_is_kept_under_the_floor() {
    let truth = radial_rig_camera();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(10);
    let mut views: Vec<PlanarView> = poses(8, &mut rng)
        .iter()
        .map(|pose| noisy_view(&truth, pose, 0.03, &mut rng))
        .collect();
    for p in views[2].image.iter_mut() {
        p.x += 0.09 * gauss(&mut rng);
        p.y += 0.09 * gauss(&mut rng);
    }
    let cal = calibrate(&views, (2048, 1088), &CalibrationParams::default()).unwrap();
    eprintln!(
        "view errors {:?} px",
        cal.views
            .iter()
            .map(|v| (v.mean_error_px * 1e3).round() / 1e3)
            .collect::<Vec<_>>()
    );
    assert!(cal.outlier_views.is_empty() && !cal.outliers_excluded);
    let no_floor = CalibrationParams {
        outlier_floor_px: 0.0,
        ..Default::default()
    };
    assert_eq!(
        calibrate(&views, (2048, 1088), &no_floor).unwrap().outlier_views,
        vec![2]
    );
    for bad in [-0.1, 11.0, f64::NAN] {
        let params = CalibrationParams {
            outlier_floor_px: bad,
            ..Default::default()
        };
        assert!(matches!(
            calibrate(&views, (2048, 1088), &params),
            Err(CameraError::InvalidParameter {
                name: "outlier_floor_px",
                ..
            })
        ));
    }
}

/// A synthetic board of `sq_cols × sq_rows` squares of 40 px (square (0, 0)
/// dark) on white, turned by 180° when `turned`.
fn synthetic_board(sq_cols: i64, sq_rows: i64, turned: bool) -> (Vec<u8>, usize, usize) {
    let (w, h) = (80 + 40 * sq_cols as usize, 80 + 40 * sq_rows as usize);
    let mut img = vec![200u8; w * h];
    for v in 0..h {
        for u in 0..w {
            let (x, y) = (u as i64 - 40, v as i64 - 40);
            if x < 0 || y < 0 || x >= 40 * sq_cols || y >= 40 * sq_rows {
                continue;
            }
            let (mut i, mut j) = (x / 40, y / 40);
            if turned {
                (i, j) = (sq_cols - 1 - i, sq_rows - 1 - j);
            }
            if (i + j) % 2 == 0 {
                img[v * w + u] = 30;
            }
        }
    }
    (img, w, h)
}

/// Asymmetric boards come out in the same order however they are turned:
/// corner 0 next to the dark outer corner square; symmetric ones are
/// flagged. Asking for a smaller board than the printed one is rejected.
#[test]
fn the_origin_follows_the_square_colours_and_the_size_must_match() {
    for (sq_cols, sq_rows) in [(5i64, 4i64), (8, 5), (5, 5), (6, 4)] {
        let (cols, rows) = (sq_cols as usize - 1, sq_rows as usize - 1);
        for turned in [false, true] {
            let (img, w, h) = synthetic_board(sq_cols, sq_rows, turned);
            let gray = GrayImage::new(&img, w, h, w).unwrap();
            let b = detect_checkerboard(&gray, &DetectParams::new(cols, rows)).unwrap();
            let symmetric = (cols + rows).is_multiple_of(2);
            assert_eq!(b.ambiguous_180, symmetric);
            assert!(b.left_out().is_empty(), "{:?}", b.left_out());
            let first = b.corners[0];
            // Upright, corner 0 is the top-left inner corner (79.5, 79.5);
            // turned, an asymmetric board's corner 0 is at the bottom right.
            let top_left = (first - Point2::new(79.5, 79.5)).norm() < 0.1;
            assert_eq!(
                top_left,
                symmetric || !turned,
                "{sq_cols}x{sq_rows} turned {turned}: {first}"
            );
        }
        let (img, w, h) = synthetic_board(sq_cols, sq_rows, false);
        let gray = GrayImage::new(&img, w, h, w).unwrap();
        let smaller = detect_checkerboard(&gray, &DetectParams::new(cols - 1, rows));
        assert!(
            matches!(smaller, Err(DetectError::Rejected(BoardRejection::LargerBoard { .. }))),
            "{smaller:?}"
        );
    }
}

/// The corner-level check: a line 3 px beside a corner, inside its
/// refinement window, shifts the corner by less than the local-homography
/// limit but makes the window asymmetric; with the line given as an
/// exclusion the corner is flagged as under the stripe instead.
#[test]
fn a_line_beside_a_corner_is_caught_by_the_window_symmetry() {
    let (mut img, w, h) = synthetic_board(8, 5, false);
    // corner (c = 3, r = 2) is at (199.5, 159.5); a bright line at row 163
    for u in 140..260 {
        for v in 162..=164 {
            img[v * w + u] = 255;
        }
    }
    let gray = GrayImage::new(&img, w, h, w).unwrap();
    let b = detect_checkerboard(&gray, &DetectParams::new(7, 4)).unwrap();
    let k = 2 * 7 + 3;
    assert!(
        matches!(b.flaws[k], Some(CornerFlaw::Asymmetric { .. })),
        "{:?}",
        b.left_out()
    );
    let stripe = Exclusion {
        points: (140..260).map(|u| Point2::new(u as f64, 163.0)).collect(),
        half_width_px: 1.5,
    };
    let b = detect_checkerboard_excluding(&gray, &DetectParams::new(7, 4), Some(&stripe)).unwrap();
    assert!(matches!(b.flaws[k], Some(CornerFlaw::UnderStripe { .. })));
    assert!(b.left_out().iter().all(|(j, _)| (j / 7) == 2));
}
