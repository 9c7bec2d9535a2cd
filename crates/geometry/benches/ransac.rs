//! RANSAC plane on 100 k and 1 M points (40 % outliers, 0.1 mm noise).

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Point3, Vector3};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use std::hint::black_box;
use weldscan_geometry::{Plane, RansacParams, Threshold, fit_plane_tls, ransac};

fn cloud(n: usize) -> Vec<Point3<f64>> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
    let normal = Vector3::new(0.1, -0.2, 1.0).normalize();
    let u = normal.cross(&Vector3::x()).normalize();
    let v = normal.cross(&u);
    (0..n)
        .map(|_| {
            if rng.random::<f64>() < 0.4 {
                Point3::new(
                    rng.random_range(-100.0..100.0),
                    rng.random_range(-100.0..100.0),
                    rng.random_range(400.0..600.0),
                )
            } else {
                let (a, b): (f64, f64) = (rng.random_range(-100.0..100.0), rng.random_range(-100.0..100.0));
                // uniform noise with σ = 0.1 mm
                let e = rng.random_range(-0.173..0.173);
                Point3::from(normal * 500.0 + u * a + v * b + normal * e)
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("ransac_plane");
    g.sample_size(10);
    for n in [100_000usize, 1_000_000] {
        let pts = cloud(n);
        let params = RansacParams {
            threshold: Threshold::Fixed(0.3),
            ..Default::default()
        };
        g.throughput(Throughput::Elements(n as u64));
        g.bench_with_input(BenchmarkId::new("msac_lo", n), &pts, |b, pts| {
            b.iter(|| ransac::<Plane>(black_box(pts), &params))
        });
        g.bench_with_input(BenchmarkId::new("tls_fit", n), &pts, |b, pts| {
            b.iter(|| fit_plane_tls(black_box(pts)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
