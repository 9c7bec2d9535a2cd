//! The weld-scan-replan loop at the cross-section level: each planned bead
//! is deposited with a random area deviation (±10 %) and a random lateral
//! shift, the section is "rescanned" (the new surface), the deposit is
//! measured and the rest re-planned until the groove is filled.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan_passes::{
    Bead, CrossSection, FillStatus, IdealJoint, PassParams, Region, ReplanParams, plan_section, replan,
};

/// The material of a bead as welded: the air in the planned bead's strip
/// across (shifted by `dx`), from the surface up to the level that holds
/// `factor` × its planned area (a bead that levels out in its strip).
fn deposit(section: &CrossSection, bead: &Bead, factor: f64, dx: f64) -> Region {
    let air = section.regions(0.0, 0.0, 5).unwrap().air;
    let (lo, hi) = bead.polygon.bounds().unwrap();
    let want = factor * bead.area_mm2;
    let strip = |top: f64| air.intersection(&Region::rectangle(lo.x + dx, hi.x + dx, lo.y - 50.0, top));
    let (mut a, mut b) = (lo.y - 50.0, hi.y + 20.0);
    for _ in 0..50 {
        let m = 0.5 * (a + b);
        if strip(m).area() < want { a = m } else { b = m }
    }
    strip(b)
}

struct Outcome {
    planned: usize,
    welded: usize,
    reinforcement: f64,
    flags: usize,
    pockets: f64,
}

fn weld(seed: u64, params: &PassParams) -> Outcome {
    let y = IdealJoint::V {
        thickness: 20.0,
        angle: 60f64.to_radians(),
        gap: 2.0,
        root_face: 1.5,
    };
    let mut section = y.sections().unwrap().remove(0).section;
    let mut plan = plan_section(&section, params).unwrap();
    let planned = plan.passes();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let (mut welded, mut flags, mut pockets) = (0, 0, 0f64);
    let rp = ReplanParams {
        fill_tolerance: 0.08,
        ..Default::default()
    };
    loop {
        let bead = plan.beads_in_order()[0].clone();
        let factor = 1.0 + rng.random_range(-0.1..0.1);
        let dx = rng.random_range(-0.3..0.3);
        let dep = deposit(&section, &bead, factor, dx);
        let after = section.with_material(&dep).unwrap();
        let next = replan(&section, &after, Some(&bead), params, &rp).unwrap();
        // The deposit measured between the scans is the one made.
        let miss = (next.deposit.area_mm2 - dep.area()).abs() / bead.area_mm2;
        assert!(
            miss < 0.01,
            "seed {seed}: measured {} made {}",
            next.deposit.area_mm2,
            dep.area()
        );
        assert!((next.deposit.area_deviation.unwrap() - (dep.area() / bead.area_mm2 - 1.0)).abs() < 0.01);
        pockets = pockets.max(miss);
        flags += usize::from(next.deposit.status != FillStatus::Within);
        welded += 1;
        section = after;
        match next.plan {
            Some(p) => plan = p,
            None => break,
        }
        assert!(welded < 3 * planned, "seed {seed}: no end");
    }
    // The crest of the final surface above the edge chord.
    let crest = section.reinforcement().expect("a surface between the edges");
    Outcome {
        planned,
        welded,
        reinforcement: crest,
        flags,
        pockets,
    }
}

fn percentile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

fn run(seeds: std::ops::Range<u64>) {
    let params = PassParams::default();
    let outcomes: Vec<Outcome> = seeds.clone().map(|s| weld(s, &params)).collect();
    let pass_err: Vec<f64> = outcomes
        .iter()
        .map(|o| (o.welded as f64 - o.planned as f64).abs())
        .collect();
    let cap_err: Vec<f64> = outcomes
        .iter()
        .map(|o| (o.reinforcement - params.reinforcement_mm).abs())
        .collect();
    let signed: Vec<f64> = outcomes
        .iter()
        .map(|o| o.reinforcement - params.reinforcement_mm)
        .collect();
    println!(
        "reinforcement − target, median {:.3} mm; measured − made deposit at most {:.4} of a bead",
        percentile(signed, 0.5),
        outcomes.iter().map(|o| o.pockets).fold(0.0, f64::max)
    );
    println!(
        "seeds {seeds:?}: planned {} passes; |welded − planned| median {} p95 {} max {}; |reinforcement − {}| median {:.3} p95 {:.3} max {:.3} mm; {} flags",
        outcomes[0].planned,
        percentile(pass_err.clone(), 0.5),
        percentile(pass_err.clone(), 0.95),
        percentile(pass_err.clone(), 1.0),
        params.reinforcement_mm,
        percentile(cap_err.clone(), 0.5),
        percentile(cap_err.clone(), 0.95),
        percentile(cap_err.clone(), 1.0),
        outcomes.iter().map(|o| o.flags).sum::<usize>(),
    );
    for (s, o) in seeds.zip(&outcomes) {
        assert!(
            o.welded.abs_diff(o.planned) <= 1,
            "seed {s}: {} welded, {} planned",
            o.welded,
            o.planned
        );
        assert!(
            (o.reinforcement - params.reinforcement_mm).abs() <= 0.5,
            "seed {s}: reinforcement {}",
            o.reinforcement
        );
    }
}

#[test]
fn a_y_groove_fills_in_the_planned_passes() {
    run(0..12);
}

/// The long sweep (`cargo test -p weldscan-passes --release --test closed_loop -- --ignored`).
#[test]
#[ignore]
fn closed_loop_sweep() {
    run(100..300);
}

/// Seeds not looked at while the planner was written.
#[test]
#[ignore]
fn closed_loop_held_out() {
    run(9000..9020);
}
