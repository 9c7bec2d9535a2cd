//! Triangulating a 2048-column profile: the exact path and the table path.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Point2, Point3, Vector3};
use std::hint::black_box;
use weldscan_camera::{Camera, Distortion, Intrinsics};
use weldscan_geometry::Plane;
use weldscan_laser::{LaserSensor, ProfileTriangulator};

fn bench(c: &mut Criterion) {
    let camera = Camera::new(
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
    .unwrap();
    let plane = Plane::from_point_normal(&Point3::new(0.0, 0.0, 678.0), &Vector3::new(0.007, 0.916, 0.401)).unwrap();
    let sensor = LaserSensor::new(camera, plane);
    let fast = ProfileTriangulator::new(sensor).unwrap();
    let rows: Vec<f64> = (0..2048).map(|u| 500.0 + 0.05 * u as f64 + 0.3).collect();
    let mut out = vec![None; 2048];
    let mut g = c.benchmark_group("triangulate_2048_columns");
    g.throughput(Throughput::Elements(2048));
    g.bench_function("table", |b| b.iter(|| fast.triangulate(black_box(&rows), &mut out)));
    g.bench_function("exact", |b| {
        b.iter(|| {
            rows.iter()
                .enumerate()
                .filter_map(|(u, v)| sensor.triangulate(&Point2::new(u as f64, *v)).ok().flatten())
                .count()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
