//! A full profile: extraction from a 2048-column image, triangulation and
//! groove parameters.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::Point2;
use std::hint::black_box;
use weldscan_groove::{GrooveParams, ProfileFrame, measure_profile};
use weldscan_laser::{LaserSensor, ProfileTriangulator};
use weldscan_profile::{ColumnResult, ImageView, ProfileExtractor, stripe_rows};
use weldscan_sim::{JointSpec, Rig, SessionParams, scan_session, stripe_extraction};

fn bench(c: &mut Criterion) {
    let rig = Rig::rig_2019();
    let session = scan_session(
        &rig,
        &JointSpec::v_groove(),
        &SessionParams {
            count: 1,
            distance_mm: 560.0,
            ..Default::default()
        },
    )
    .unwrap();
    let image = session.snaps[0].image.to_u8();
    let (w, h) = (2048, 1088);
    let sensor = LaserSensor::new(rig.camera, rig.laser_plane);
    let fast = ProfileTriangulator::new(sensor).unwrap();
    let frame = ProfileFrame::new(&rig.laser_plane);
    let mut extractor = ProfileExtractor::new(stripe_extraction()).unwrap();
    let params = GrooveParams::default();
    let mut out = vec![ColumnResult::default(); w];
    let mut rows = vec![f64::NAN; w];
    let mut pts = vec![None; w];
    let mut g = c.benchmark_group("groove");
    g.throughput(Throughput::Elements(1));
    g.bench_function("profile_extract_triangulate_measure", |b| {
        b.iter(|| {
            let view = ImageView::new(black_box(&image), w, h, w).unwrap();
            extractor.extract(&view, &mut out).unwrap();
            stripe_rows(&out, &mut rows);
            fast.triangulate(&rows, &mut pts).unwrap();
            let p2: Vec<Point2<f64>> = pts.iter().flatten().map(|p| frame.to_2d(p)).collect();
            measure_profile(&p2, &params)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
