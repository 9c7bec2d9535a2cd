//! A 1000-snap scan through `Scanner::scan` (the path users call): stripe
//! pixels and flange poses in, cloud and groove report out, on the table
//! fast path, snaps on all cores; `Scanner::measure_profiles` (the report
//! alone, no cloud kept) and the two halves of `scan` (assembly,
//! measurement) beside it.
//!
//! The stripes are extracted (the simulator's `stripe_extraction`) from 10
//! rendered snaps of the simulator's V-groove, 5 mm apart; snap `k` repeats
//! the stripe of snap `k mod 10` with the sensor moved on by
//! `50 mm · ⌊k / 10⌋` along the straight seam, so the scan covers a 5 m
//! seam of the same cross-section.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Isometry3, Point2, Vector3};
use std::hint::black_box;
use weldscan::laser::LaserSensor;
use weldscan::pipeline::{Calibration, Scanner};
use weldscan::profile::{ImageView, ProfileExtractor, stripe_pixels};
use weldscan::sim::{JointSpec, Rig, SessionParams, scan_session, stripe_extraction};

const RENDERED: usize = 10;
const SNAPS: usize = 1000;
const STEP_MM: f64 = 5.0;

/// The scan: calibration, flange pose and stripe pixels per snap.
struct Scan {
    calibration: Calibration,
    poses: Vec<Isometry3<f64>>,
    profiles: Vec<Vec<Point2<f64>>>,
}

fn scan() -> Scan {
    let rig = Rig::rig_2019();
    let session = scan_session(
        &rig,
        &JointSpec::v_groove(),
        &SessionParams {
            count: RENDERED,
            step_mm: STEP_MM,
            distance_mm: 560.0,
            ..Default::default()
        },
    )
    .unwrap();
    let extractor = ProfileExtractor::new(stripe_extraction()).unwrap();
    let images: Vec<Vec<u8>> = session.snaps.iter().map(|s| s.image.to_u8()).collect();
    let views: Vec<ImageView<'_, u8>> = session
        .snaps
        .iter()
        .zip(&images)
        .map(|(s, data)| ImageView::new(data, s.image.width, s.image.height, s.image.width).unwrap())
        .collect();
    let rendered: Vec<Vec<Point2<f64>>> = extractor
        .extract_frames(&views)
        .unwrap()
        .iter()
        .map(|(out, _)| stripe_pixels(out))
        .collect();
    // The seam runs along the workpiece's y axis.
    let seam = session.base_from_workpiece.rotation * Vector3::y();
    let (poses, profiles) = (0..SNAPS)
        .map(|k| {
            let shift = nalgebra::Translation3::from(seam * (STEP_MM * (RENDERED * (k / RENDERED)) as f64));
            (
                shift * session.snaps[k % RENDERED].base_from_flange,
                rendered[k % RENDERED].clone(),
            )
        })
        .unzip();
    let calibration = Calibration {
        sensor: LaserSensor::new(rig.camera, rig.laser_plane),
        flange_from_camera: rig.flange_from_camera,
    };
    Scan {
        calibration,
        poses,
        profiles,
    }
}

fn bench(c: &mut Criterion) {
    let Scan {
        calibration,
        poses,
        profiles,
    } = scan();
    let scanner = Scanner::new(calibration);
    // Builds the triangulation table (once per scanner) and checks the scan.
    let (_, report) = scanner.scan(&poses, &profiles).unwrap();
    let measured = report.profiles.iter().filter(|p| p.is_ok()).count();
    assert_eq!(measured, SNAPS, "every snap measured");
    assert_eq!(scanner.measure_profiles(&poses, &profiles).unwrap(), report);
    let mut g = c.benchmark_group("scanner");
    g.sample_size(10);
    g.throughput(Throughput::Elements(SNAPS as u64));
    g.bench_function("scan_1000_snaps", |b| {
        b.iter(|| scanner.scan(black_box(&poses), &profiles).unwrap())
    });
    let one_thread = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    g.bench_function("scan_1000_snaps_1_thread", |b| {
        b.iter(|| one_thread.install(|| scanner.scan(black_box(&poses), &profiles).unwrap()))
    });
    // The groove report alone (no cloud kept).
    g.bench_function("measure_profiles_1000_snaps", |b| {
        b.iter(|| scanner.measure_profiles(black_box(&poses), &profiles).unwrap())
    });
    // The scan's two halves: assembly (the cloud, dropped in the loop as
    // in `scan_1000_snaps`) and the groove measurement of that cloud.
    g.bench_function("assemble_1000_snaps", |b| {
        b.iter(|| scanner.assemble(black_box(&poses), &profiles).unwrap())
    });
    let cloud = scanner.assemble(&poses, &profiles).unwrap();
    g.bench_function("measure_1000_snaps", |b| {
        b.iter(|| scanner.measure(black_box(&cloud), &poses).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
