//! The parallel paths (`parallel` feature, default) give the same results
//! on one thread and on several, and the same as the plain loop.

use nalgebra::{Isometry3, Point2, Point3, Vector3};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan_camera::*;

fn on_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// An axis-aligned 7 × 5-square board (6 × 4 inner corners) with its
/// top-left square at `(x0, y0)`, squares of `s` px, grey noise.
fn board_image(w: usize, h: usize, x0: f64, y0: f64, s: f64, rng: &mut Xoshiro256PlusPlus) -> Vec<u8> {
    (0..w * h)
        .map(|k| {
            let (u, v) = ((k % w) as f64, (k / w) as f64);
            let (i, j) = (((u - x0) / s).floor(), ((v - y0) / s).floor());
            let on = (0.0..7.0).contains(&i) && (0.0..5.0).contains(&j);
            let base: f64 = if on && (i + j) as i64 % 2 == 0 { 40.0 } else { 200.0 };
            (base + rng.random_range(-6.0..6.0)).round() as u8
        })
        .collect()
}

#[test]
fn detection_of_many_images_is_the_same_on_one_and_three_threads() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(21);
    let (w, h) = (400, 300);
    let images: Vec<Vec<u8>> = (0..6)
        .map(|k| {
            let (x0, y0) = (rng.random_range(20.0..60.0), rng.random_range(20.0..50.0));
            if k == 4 {
                vec![128; w * h] // no board
            } else {
                board_image(w, h, x0, y0, 40.0 + 0.37 * k as f64, &mut rng)
            }
        })
        .collect();
    let grays: Vec<GrayImage<'_>> = images.iter().map(|d| GrayImage::new(d, w, h, w).unwrap()).collect();
    let params = DetectParams::new(6, 4);
    let stripe = Exclusion {
        points: (0..w).map(|u| Point2::new(u as f64, 150.0)).collect(),
        half_width_px: 2.0,
    };
    let exclusions: Vec<Option<Exclusion>> = (0..6).map(|k| (k % 2 == 0).then(|| stripe.clone())).collect();
    let serial: Vec<_> = grays
        .iter()
        .zip(&exclusions)
        .map(|(g, e)| detect_checkerboard_excluding(g, &params, e.as_ref()))
        .collect();
    assert_eq!(serial.iter().filter(|b| b.is_ok()).count(), 5);
    for threads in [1, 3] {
        let got = on_threads(threads, || detect_checkerboards(&grays, &params, &exclusions).unwrap());
        assert_eq!(got, serial, "{threads} threads");
    }
    assert!(matches!(
        detect_checkerboards(&grays, &params, &exclusions[..2]),
        Err(CameraError::ExclusionCount {
            images: 6,
            exclusions: 2
        })
    ));
}

#[test]
fn calibration_is_the_same_on_one_and_three_threads() {
    let truth = Camera::new(
        Intrinsics {
            fx: 3000.0,
            fy: 3004.0,
            cx: 1030.0,
            cy: 560.0,
            skew: 0.0,
        },
        Distortion {
            k1: -0.05,
            k2: 0.3,
            p1: 4e-4,
            ..Default::default()
        },
        (2048, 1088),
    )
    .unwrap();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
    let board: Vec<Point2<f64>> = (0..60)
        .map(|i| Point2::new((i % 10) as f64 * 20.0, (i / 10) as f64 * 20.0))
        .collect();
    let views: Vec<PlanarView> = (0..12)
        .map(|_| {
            let pose = Isometry3::new(
                Vector3::new(
                    rng.random_range(-120.0..-60.0),
                    rng.random_range(-70.0..-30.0),
                    rng.random_range(550.0..650.0),
                ),
                Vector3::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3), 0.05),
            );
            let image = board
                .iter()
                .map(|p| {
                    let q = truth.project(&(pose * Point3::new(p.x, p.y, 0.0))).unwrap();
                    Point2::new(q.x + rng.random_range(-0.2..0.2), q.y + rng.random_range(-0.2..0.2))
                })
                .collect();
            PlanarView {
                object: board.clone(),
                image,
            }
        })
        .collect();
    // Auto: every candidate and its leave-one-view-out refits.
    let params = CalibrationParams {
        distortion: DistortionModel::Auto,
        ..Default::default()
    };
    let one = on_threads(1, || calibrate(&views, (2048, 1088), &params).unwrap());
    let three = on_threads(3, || calibrate(&views, (2048, 1088), &params).unwrap());
    assert_eq!(one, three);
    assert!(one.model_choice.is_some());
}
