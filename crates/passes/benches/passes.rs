//! Planning speed: one cross-section, and a 1 m seam of 200 sections whose
//! groove widens along it.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use nalgebra::{Point3, Vector3};
use weldscan_passes::{IdealJoint, PassParams, SeamSection, plan_seam, plan_section};

fn y_groove(angle_deg: f64) -> weldscan_passes::CrossSection {
    let y = IdealJoint::V {
        thickness: 20.0,
        angle: angle_deg.to_radians(),
        gap: 2.0,
        root_face: 1.5,
    };
    y.sections().expect("valid joint").remove(0).section
}

fn bench(c: &mut Criterion) {
    let params = PassParams::default();
    let section = y_groove(60.0);
    let mut g = c.benchmark_group("passes");
    g.throughput(Throughput::Elements(1));
    g.bench_function("plan_section_y20", |b| {
        b.iter(|| plan_section(&section, &params).expect("plan"))
    });
    // 1 m, a section every 5 mm; the included angle grows from 55° to 65°.
    let seam: Vec<SeamSection> = (0..200)
        .map(|i| SeamSection {
            snap: i,
            origin: Point3::new(5.0 * i as f64, 0.0, 0.0),
            across: Vector3::y(),
            up: Vector3::z(),
            section: y_groove(55.0 + 10.0 * i as f64 / 199.0),
        })
        .collect();
    g.throughput(Throughput::Elements(seam.len() as u64));
    g.bench_function("plan_seam_1m_200_sections", |b| {
        b.iter(|| plan_seam(&seam, &params).expect("plan"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
