//! No argument values make the public functions panic (issue #17): cameras
//! with NaN, infinite, zero, negative or huge parameters; point lists that
//! are empty, of different lengths, collinear or NaN; images of any size
//! with any detection settings.

use nalgebra::{Isometry3, Matrix3, Point2, Point3, Vector3};
use proptest::prelude::*;
use weldscan_camera::*;
use weldscan_testkit::{wild, wild_point2 as p2};

/// A camera straight from its fields (not validated) and its size.
fn wild_camera() -> impl Strategy<Value = Camera> {
    (prop::collection::vec(wild(), 10), (0usize..40, 0usize..40)).prop_map(|(p, size)| {
        let base = Camera {
            intrinsics: Intrinsics {
                fx: 1.0,
                fy: 1.0,
                cx: 0.0,
                cy: 0.0,
                skew: 0.0,
            },
            distortion: Distortion::default(),
            image_size: size,
        };
        base.with_params(&p.try_into().unwrap())
    })
}

/// A plausible small camera with any distortion.
fn small_camera() -> impl Strategy<Value = Camera> {
    (
        50.0..500.0f64,
        prop::collection::vec(-2.0..2.0f64, 5),
        (1usize..48, 1usize..48),
    )
        .prop_map(|(f, k, (w, h))| {
            Camera::new(
                Intrinsics {
                    fx: f,
                    fy: f,
                    cx: 0.5 * (w as f64 - 1.0),
                    cy: 0.5 * (h as f64 - 1.0),
                    skew: 0.0,
                },
                Distortion::from_array(k.try_into().unwrap()),
                (w, h),
            )
            .unwrap()
        })
}

/// Point lists: arbitrary, collinear, or one point repeated.
fn points2(max: usize) -> impl Strategy<Value = Vec<Point2<f64>>> {
    prop_oneof![
        prop::collection::vec(p2(), 0..max),
        (p2(), p2(), 0..max).prop_map(|(a, b, n)| (0..n).map(|i| a + (b - a) * i as f64).collect()),
        (p2(), 0..max).prop_map(|(a, n)| vec![a; n]),
    ]
}

fn view() -> impl Strategy<Value = PlanarView> {
    prop_oneof![
        (points2(10), points2(10)).prop_map(|(object, image)| PlanarView { object, image }),
        // a plausible board seen from a random pose, pixels maybe perturbed
        ((-0.5..0.5f64, -0.5..0.5f64), 100.0..1000.0f64, prop::option::of(p2())).prop_map(|((a, b), z, bad)| {
            let pose = Isometry3::new(Vector3::new(-30.0, -20.0, z), Vector3::new(a, b, 0.0));
            let object: Vec<Point2<f64>> = (0..12)
                .map(|k| Point2::new((k % 4) as f64 * 20.0, (k / 4) as f64 * 20.0))
                .collect();
            let mut image: Vec<Point2<f64>> = object
                .iter()
                .map(|o| {
                    let p = pose * Point3::new(o.x, o.y, 0.0);
                    Point2::new(800.0 * p.x / p.z + 320.0, 800.0 * p.y / p.z + 240.0)
                })
                .collect();
            if let Some(b) = bad {
                image[5] = b;
            }
            PlanarView { object, image }
        }),
    ]
}

fn model() -> impl Strategy<Value = DistortionModel> {
    prop::sample::select(vec![
        DistortionModel::None,
        DistortionModel::K1K2,
        DistortionModel::K1K2K3,
        DistortionModel::K1K2Tangential,
        DistortionModel::Full,
        DistortionModel::Auto,
    ])
}

fn calibration_params() -> impl Strategy<Value = CalibrationParams> {
    (
        model(),
        any::<(bool, bool, bool, bool)>(),
        prop::option::of(wild()),
        0usize..6,
        0usize..5,
        wild(),
    )
        .prop_map(
            |(distortion, (skew, aspect, pp, exclude), huber_px, max_iterations, min_views, auto_z)| {
                CalibrationParams {
                    distortion,
                    estimate_skew: skew,
                    fix_aspect_ratio: aspect,
                    fix_principal_point: pp,
                    huber_px,
                    max_iterations,
                    min_views,
                    exclude_outlier_views: exclude,
                    outlier_floor_px: 0.15,
                    auto_z,
                }
            },
        )
}

fn detect_params() -> impl Strategy<Value = DetectParams> {
    (
        (0usize..8, 0usize..8, 0usize..6, 0usize..12, 0usize..12),
        prop::collection::vec(wild(), 7),
    )
        .prop_map(|((cols, rows, downsample, ring_radius, half), v)| DetectParams {
            downsample,
            ring_radius,
            subpix_half_window: half,
            response_fraction: v[0],
            max_local_error_px: v[1],
            max_asymmetry_ratio: v[2],
            max_step_change: v[3],
            max_homography_residual: v[4],
            min_contrast: v[5],
            max_wrong_squares: v[6],
            ..DetectParams::new(cols, rows)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn camera_model_never_panics(cam in wild_camera(), (x, y, z) in (wild(), wild(), wild()), pixel in p2(), image in prop::collection::vec(any::<u8>(), 0..64)) {
        let _ = Camera::new(cam.intrinsics, cam.distortion, cam.image_size);
        let _ = (cam.pixel_count(), cam.k_matrix(), cam.distort(x, y));
        let p = Point3::new(x, y, z);
        let _ = (cam.project(&p), cam.project_with_jacobians(&p));
        let _ = (cam.undistort_normalized(&pixel), cam.undistort_pixel(&pixel), cam.unproject(&pixel));
        if let Ok(map) = UndistortMap::new(&cam) {
            let _ = map.remap(&image);
        }
    }

    #[test]
    fn homographies_and_poses_never_panic(
        src in points2(8),
        dst in points2(8),
        hs in prop::collection::vec(prop::collection::vec(wild(), 9), 0..4),
        size in (0usize..3000, 0usize..3000),
        zero_skew in any::<bool>(),
    ) {
        let _ = homography_dlt(&src, &dst);
        let hs: Vec<Matrix3<f64>> = hs.iter().map(|v| Matrix3::from_row_slice(v)).collect();
        let _ = zhang_intrinsics(&hs, size, zero_skew);
        let k = Matrix3::new(800.0, 0.0, 320.0, 0.0, 800.0, 240.0, 0.0, 0.0, 1.0);
        for h in &hs {
            let _ = pose_from_homography(h, &k);
            let _ = pose_from_homography(&k, h);
        }
    }

    #[test]
    fn calibration_never_panics(
        views in prop::collection::vec(view(), 0..5),
        size in prop_oneof![Just((640usize, 480usize)), (0usize..100, 0usize..100)],
        params in calibration_params(),
        cam in small_camera(),
    ) {
        let _ = calibrate(&views, size, &params);
        let poses = vec![Isometry3::translation(0.0, 0.0, 500.0); views.len()];
        let _ = refine(&views, cam, poses, &params);
        for v in &views {
            let _ = planar_target_pose(&cam, v);
        }
    }

    #[test]
    fn detection_never_panics(
        (w, h, pad) in (0usize..48, 0usize..48, 0usize..3),
        pixels in prop::collection::vec(any::<u8>(), 0..2500),
        boxes in any::<bool>(),
        params in detect_params(),
        exclusion in prop::option::of((points2(6), wild())),
        corner in p2(),
        half in 0usize..30,
        square in wild(),
    ) {
        let stride = w + pad;
        // random bytes, or a checker pattern of 8 px squares
        let data: Vec<u8> = if boxes {
            (0..stride * h).map(|i| if ((i % stride) / 8 + (i / stride.max(1)) / 8) % 2 == 0 { 30 } else { 220 }).collect()
        } else {
            pixels
        };
        let Ok(image) = GrayImage::new(&data, w, h, stride) else { return Ok(()) };
        let exclusion = exclusion.map(|(points, half_width_px)| Exclusion { points, half_width_px });
        if let Ok(board) = detect_checkerboard_excluding(&image, &params, exclusion.as_ref()) {
            let _ = (board.turned_180(), board.usable(square), board.left_out(), board.object_points(square));
        }
        let _ = detect_checkerboard(&image, &params);
        let _ = corner_asymmetry(&image, corner, half);
    }
}
