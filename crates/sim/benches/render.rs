//! Rendering one 2048 × 1088 stripe image of a V-groove.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use weldscan_sim::*;

fn bench(c: &mut Criterion) {
    let (mut mesh, _) = build_joint(&JointSpec::v_groove()).unwrap();
    mesh.append(&table(500.0).unwrap());
    let scene = Scene::new(mesh).unwrap();
    let rig = Rig::rig_2019();
    let pose = look_down(&rig, 560.0);
    let params = StripeParams::default();
    let mut g = c.benchmark_group("sim");
    g.throughput(Throughput::Elements(1));
    g.bench_function("render_stripe_2048x1088", |b| {
        b.iter(|| render_stripe(black_box(&scene), &rig, &pose, &params))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
