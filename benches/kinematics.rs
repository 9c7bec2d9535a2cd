//! Forward kinematics of a 6-axis DH arm (the KR16-2).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use weldscan::kinematics::KukaKr16_2;

fn fk(c: &mut Criterion) {
    let robot = KukaKr16_2::nominal();
    let q = [1.056, -1.221, 1.737, 0.146, -0.400, -0.193];
    let mut g = c.benchmark_group("kinematics");
    g.throughput(Throughput::Elements(1));
    g.bench_function("kr16_2_base_from_flange", |b| {
        b.iter(|| robot.base_from_flange(black_box(&q)))
    });
    g.bench_function("kr16_2_base_from_links", |b| {
        b.iter(|| robot.chain().base_from_links(black_box(&q)))
    });
    g.finish();
}

criterion_group!(benches, fk);
criterion_main!(benches);
