//! Stripe extraction on a 2048 × 1088 8-bit frame with one stripe, per method.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use weldscan_profile::*;

/// A tilted Gaussian stripe (σ 2 px, peak 220 DN) on a 12 DN background.
fn frame(w: usize, h: usize) -> Vec<u8> {
    let mut img = vec![12u8; w * h];
    for u in 0..w {
        let centre = 300.0 + 0.2 * u as f64;
        for v in (centre as usize - 10)..(centre as usize + 10) {
            let d = v as f64 - centre;
            img[v * w + u] = (12.0 + 220.0 * (-0.125 * d * d).exp()).round() as u8;
        }
    }
    img
}

fn bench(c: &mut Criterion) {
    let (w, h) = (2048, 1088);
    let img = frame(w, h);
    let image = ImageView::new(&img, w, h, w).unwrap();
    let mut out = vec![ColumnResult::default(); w];
    let mut g = c.benchmark_group("profile_2048x1088");
    g.throughput(Throughput::Bytes((w * h) as u64));
    let methods = [
        ("max", Method::Max { plateau_centre: false }),
        ("trsh", Method::Threshold),
        (
            "cog",
            Method::Cog {
                background: Background::None,
            },
        ),
        ("gauss3", Method::GaussianThreePoint),
        ("gauss_lsq", Method::GaussianFit { margin: 2 }),
    ];
    for (name, method) in methods {
        let mut ex = ProfileExtractor::new(ProfileParams {
            method,
            threshold: 120,
            ..Default::default()
        })
        .unwrap();
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| ex.extract(black_box(&image), &mut out))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
