//! Checkerboard detection on a 2048 × 1088 image and Levenberg-Marquardt
//! calibration of 18 views × 60 corners (rendered and projected), and the
//! kr16-vgroove-2019 recording's 18 calibration images detected (all cores)
//! and calibrated (`camera_recording`; found through `WELDSCAN_DATA`,
//! skipped with a message when absent; PNG decoding is not timed).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Isometry3, Point2, Point3, Vector3};
use std::hint::black_box;
use weldscan_camera::*;

fn camera() -> Camera {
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
            ..Default::default()
        },
        (2048, 1088),
    )
    .unwrap()
}

fn pose(k: usize) -> Isometry3<f64> {
    let a = k as f64 * 0.7;
    let w = Vector3::new(0.35 * a.cos(), 0.35 * a.sin(), 0.05);
    let r = nalgebra::Rotation3::new(w);
    let t = Vector3::new(0.0, 0.0, 560.0 + 5.0 * k as f64) - r * Vector3::new(90.0, 50.0, 0.0);
    Isometry3::from_parts(t.into(), nalgebra::UnitQuaternion::from_rotation_matrix(&r))
}

/// A 7 × 11-square board seen by the distortion-free camera (1 sample per pixel).
fn render(cam: &Camera, pose: &Isometry3<f64>) -> Vec<u8> {
    let (w, h) = cam.image_size;
    let k_inv = cam.k_matrix().try_inverse().unwrap();
    let r = pose.rotation.to_rotation_matrix();
    let n = r * Vector3::z();
    let t = pose.translation.vector;
    let mut img = vec![90u8; w * h];
    for v in 0..h {
        for u in 0..w {
            let ray = k_inv * Vector3::new(u as f64, v as f64, 1.0);
            let p = r.inverse() * (ray * (n.dot(&t) / n.dot(&ray)) - t);
            let (i, j) = ((p.x / 20.0 + 1.0).floor(), (p.y / 20.0 + 1.0).floor());
            if (-1.0..12.0).contains(&i) && (-1.0..8.0).contains(&j) {
                let dark = (0.0..11.0).contains(&i) && (0.0..7.0).contains(&j) && (i as i64 + j as i64) % 2 == 0;
                img[v * w + u] = if dark { 25 } else { 215 };
            }
        }
    }
    img
}

fn bench(c: &mut Criterion) {
    let cam = camera();
    let flat = Camera {
        distortion: Distortion::default(),
        ..cam
    };
    let img = render(&flat, &pose(3));
    let gray = GrayImage::new(&img, 2048, 1088, 2048).unwrap();
    let params = DetectParams::new(10, 6);
    assert!(detect_checkerboard(&gray, &params).is_ok());
    let mut g = c.benchmark_group("camera");
    g.sample_size(20);
    g.throughput(Throughput::Bytes((2048 * 1088) as u64));
    g.bench_function("detect_checkerboard_2048x1088", |b| {
        b.iter(|| detect_checkerboard(black_box(&gray), &params))
    });
    let board: Vec<Point2<f64>> = (0..60)
        .map(|i| Point2::new((i % 10) as f64 * 20.0, (i / 10) as f64 * 20.0))
        .collect();
    let views: Vec<PlanarView> = (0..18)
        .map(|k| PlanarView {
            object: board.clone(),
            image: board
                .iter()
                .map(|p| cam.project(&(pose(k) * Point3::new(p.x, p.y, 0.0))).unwrap())
                .collect(),
        })
        .collect();
    g.throughput(Throughput::Elements(18 * 60));
    g.bench_function("calibrate_18_views_60_corners", |b| {
        b.iter(|| calibrate(black_box(&views), (2048, 1088), &CalibrationParams::default()))
    });
    g.finish();
}

/// The 18 calibration images of the kr16-vgroove-2019 recording, decoded
/// (`WELDSCAN_DATA`, default `../shared/data` from the workspace root);
/// `None` with a message when the recording is absent.
fn recording_images() -> Option<Vec<(Vec<u8>, usize, usize)>> {
    let root = std::env::var_os("WELDSCAN_DATA")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data"));
    let dir = root.join("kr16-vgroove-2019/calibration/images");
    if !dir.is_dir() {
        eprintln!(
            "camera_recording benches skipped: {} not found (set WELDSCAN_DATA to the folder holding kr16-vgroove-2019)",
            dir.display()
        );
        return None;
    }
    let images = (1..=18)
        .map(|view| {
            let img = image::open(dir.join(format!("{view:02}.png")))
                .unwrap_or_else(|e| panic!("view {view}: {e}"))
                .into_luma8();
            let (w, h) = (img.width() as usize, img.height() as usize);
            (img.into_raw(), w, h)
        })
        .collect();
    Some(images)
}

/// The boards of all images ([`detect_checkerboards`]: on all cores) as
/// calibration views of 20 mm squares.
fn detect_all(images: &[(Vec<u8>, usize, usize)], params: &DetectParams) -> Vec<PlanarView> {
    let grays: Vec<GrayImage<'_>> = images
        .iter()
        .map(|(data, w, h)| GrayImage::new(data, *w, *h, *w).unwrap())
        .collect();
    detect_checkerboards(&grays, params, &[])
        .unwrap()
        .into_iter()
        .map(|board| {
            let (object, image) = board.unwrap().usable(20.0);
            PlanarView { object, image }
        })
        .collect()
}

/// Detection and calibration of the recording's 18 views (images decoded
/// beforehand).
fn bench_recording(c: &mut Criterion) {
    let Some(images) = recording_images() else {
        return;
    };
    let params = DetectParams::new(10, 6);
    let views = detect_all(&images, &params);
    let cal_params = CalibrationParams::default();
    let cal = calibrate(&views, (2048, 1088), &cal_params).unwrap();
    eprintln!(
        "recording: 18/18 boards, {} corners left out, mean reprojection {:.4} px",
        views.iter().map(|v| 60 - v.object.len()).sum::<usize>(),
        cal.mean_error_px
    );
    let mut g = c.benchmark_group("camera_recording");
    g.sample_size(10);
    g.throughput(Throughput::Elements(18));
    g.bench_function("detect_18_views", |b| {
        b.iter(|| detect_all(black_box(&images), &params))
    });
    g.bench_function("calibrate_18_views", |b| {
        b.iter(|| calibrate(black_box(&views), (2048, 1088), &cal_params).unwrap())
    });
    let detect_and_calibrate =
        || calibrate(&detect_all(black_box(&images), &params), (2048, 1088), &cal_params).unwrap();
    g.bench_function("detect_and_calibrate_18_views", |b| b.iter(detect_and_calibrate));
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    g.bench_function("detect_and_calibrate_18_views_1_thread", |b| {
        b.iter(|| one_thread.install(detect_and_calibrate))
    });
    g.finish();
}

criterion_group!(benches, bench, bench_recording);
criterion_main!(benches);
