//! The weld-scan-replan loop on rendered images: a 20 mm, 60° Y-groove
//! (b 2, c 1.5) on the simulator is scanned (rendered stripes, extracted
//! and assembled as a real sensor would), its empty groove measured once by
//! the groove crate, planned; the first bead of the plan is deposited into
//! the simulated joint with a random area deviation (±10 %) and across
//! shift (±0.3 mm), the joint rendered and scanned again, the deposit
//! measured between the scans and the rest re-planned, until the plan says
//! the joint is full. The rescans are projected into the first scan's
//! section frames ([`rescan_sections`]): no groove measurement of the partly
//! filled joint is needed.
//!
//! The multi-seed sweep (median and 95th percentile of the README's
//! "Pass planning" section):
//!
//! ```text
//! cargo test --release --test main closed_loop_rendered_sweep -- --ignored --nocapture
//! ```

use nalgebra::{Isometry3, Point2};
use weldscan::groove::{GrooveParams, PointCloud, measure_scan};
use weldscan::passes::{
    Bead, FillStatus, PassParams, Region, ReplanParams, SeamSection, SectionParams, plan_seam, replan, rescan_sections,
    seam_sections,
};
use weldscan::sim::{
    DepositionParams, IsoClass, IsoJoint, Rig, SeamPath, SessionParams, Workpiece, WorkpieceScan, scan_workpiece,
};

use crate::common::sim_cloud;

/// The base-frame cloud of a rendered scan (true calibration).
fn cloud_of(rig: &Rig, scan: &WorkpieceScan) -> PointCloud {
    sim_cloud(rig, &scan.snaps).0.unwrap()
}

/// The planned bead's outline (planned in the measured section `at`) in the
/// simulated joint's `(across, up)` frame at that snap's arc length.
fn in_joint(bead: &Bead, at: &SeamSection, scan: &WorkpieceScan) -> Vec<Point2<f64>> {
    let joint_from_base = scan
        .workpiece
        .seam
        .workpiece_from_section(scan.truth[at.snap].s)
        .inverse()
        * scan.base_from_workpiece.inverse();
    let area =
        |c: &Vec<[f64; 2]>| Region::from_polygon(&c.iter().map(|q| Point2::new(q[0], q[1])).collect::<Vec<_>>()).area();
    let outer = bead
        .polygon
        .contours()
        .max_by(|a, b| area(a).total_cmp(&area(b)))
        .expect("a planned bead has an outline");
    outer
        .iter()
        .map(|q| {
            let p = joint_from_base * at.base_from_section(&Point2::new(q[0], q[1]));
            Point2::new(p.x, p.z)
        })
        .collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn percentile(mut v: Vec<f64>, q: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * q).round() as usize]
}

struct Outcome {
    planned: usize,
    welded: usize,
    /// Final reinforcement measured on the last scan (median over its sections).
    reinforcement: f64,
    /// |measured − made| deposit area per pass, as a share of the planned bead.
    area_miss: Vec<f64>,
    /// Drawn area factors − 1.
    drawn: Vec<f64>,
    flags: usize,
}

/// Welds the Y-groove to the cap; `snaps` sections 5 mm apart per scan,
/// bead deviations drawn from `seed`.
fn weld(seed: u64, snaps: usize) -> Outcome {
    let rig = Rig::rig_2019();
    let joint = IsoJoint::nominal(IsoClass::Y);
    assert_eq!(
        (
            joint.thickness,
            joint.bevels.0 + joint.bevels.1,
            joint.root_gap,
            joint.root_face
        ),
        (20.0, 60f64.to_radians(), 2.0, 1.5)
    );
    let mut w = Workpiece::new(joint, SeamPath::Straight { length: 100.0 }).unwrap();
    // The same poses for every scan, new rendering noise each time (the
    // seed of snap k of scan n is `seed · 2²⁰ + n · 2⁸ + k`).
    let view = |n: u64| SessionParams {
        count: snaps,
        seed: (seed << 20) + (n << 8),
        step_mm: 5.0,
        aim: (0.0, joint.thickness),
        distance_mm: 560.0,
        ..Default::default()
    };
    let (sp, params, rp) = (SectionParams::default(), PassParams::default(), ReplanParams::default());
    let mut scan = scan_workpiece(&rig, &w, &view(0)).unwrap();
    let cloud = cloud_of(&rig, &scan);
    let cams: Vec<Isometry3<f64>> = scan
        .snaps
        .iter()
        .map(|s| s.base_from_flange * rig.flange_from_camera)
        .collect();
    let report = measure_scan(&cloud, &rig.laser_plane, &cams, &GrooveParams::default()).unwrap();
    let frames = seam_sections(&cloud, &report, &sp).unwrap();
    assert_eq!(frames.len(), snaps, "seed {seed}: every empty section measured");
    let mut sections = rescan_sections(&cloud, &frames, &sp).unwrap();
    let mut seam = plan_seam(&sections, &params).unwrap();
    let planned = seam.plan.passes();
    let (mut welded, mut flags, mut area_miss, mut drawn) = (0, 0, Vec::new(), Vec::new());
    loop {
        let r = seam.reference;
        let bead = seam.plan.beads_in_order()[0].clone();
        let outline = in_joint(&bead, &sections[r], &scan);
        let made = w
            .deposit(
                &outline,
                &DepositionParams {
                    seed: (seed << 20) + welded as u64,
                    ..Default::default()
                },
            )
            .unwrap();
        welded += 1;
        scan = scan_workpiece(&rig, &w, &view(welded as u64)).unwrap();
        let after = rescan_sections(&cloud_of(&rig, &scan), &frames, &sp).unwrap();
        assert_eq!(
            after.len(),
            snaps,
            "seed {seed} pass {welded}: a section lost its stripe"
        );
        let next = replan(&sections[r].section, &after[r].section, Some(&bead), &params, &rp).unwrap();
        area_miss.push((next.deposit.area_mm2 - made.added_area).abs() / bead.area_mm2);
        drawn.push(made.area_factor - 1.0);
        flags += usize::from(next.deposit.status != FillStatus::Within);
        sections = after;
        if next.plan.is_none() {
            break;
        }
        assert!(welded < 3 * planned, "seed {seed}: no end after {welded} passes");
        seam = plan_seam(&sections, &params).unwrap();
    }
    let reinforcement = median(sections.iter().filter_map(|s| s.section.reinforcement()).collect());
    eprintln!(
        "seed {seed}: planned {planned}, welded {welded}, reinforcement {reinforcement:.3} mm, \
         measured − made deposit ≤ {:.3} of a bead, {flags} flagged",
        area_miss.iter().copied().fold(0.0, f64::max)
    );
    Outcome {
        planned,
        welded,
        reinforcement,
        area_miss,
        drawn,
        flags,
    }
}

fn run(seeds: std::ops::Range<u64>, snaps: usize) {
    let target = PassParams::default().reinforcement_mm;
    let outcomes: Vec<Outcome> = seeds.clone().map(|s| weld(s, snaps)).collect();
    let pass_err: Vec<f64> = outcomes.iter().map(|o| o.welded as f64 - o.planned as f64).collect();
    let cap_err: Vec<f64> = outcomes.iter().map(|o| (o.reinforcement - target).abs()).collect();
    let miss: Vec<f64> = outcomes.iter().flat_map(|o| o.area_miss.clone()).collect();
    let drawn: Vec<f64> = outcomes.iter().flat_map(|o| o.drawn.clone()).collect();
    println!(
        "seeds {seeds:?} ({snaps} snaps): planned {} passes; welded − planned median {} p95 {} (max |·| {}); \
         |reinforcement − {target}| median {:.3} p95 {:.3} max {:.3} mm; signed median {:.3} mm; \
         |measured − made| deposit median {:.3} p95 {:.3} of a bead; area factors drawn {:+.3}..{:+.3}; {} flagged",
        outcomes[0].planned,
        median(pass_err.clone()),
        percentile(pass_err.clone(), 0.95),
        pass_err.iter().map(|e| e.abs()).fold(0.0, f64::max),
        median(cap_err.clone()),
        percentile(cap_err.clone(), 0.95),
        cap_err.iter().copied().fold(0.0, f64::max),
        median(outcomes.iter().map(|o| o.reinforcement - target).collect()),
        median(miss.clone()),
        percentile(miss, 0.95),
        drawn.iter().copied().fold(f64::MAX, f64::min),
        drawn.iter().copied().fold(f64::MIN, f64::max),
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
            (o.reinforcement - target).abs() <= 0.5,
            "seed {s}: reinforcement {:.3} mm, target {target}",
            o.reinforcement
        );
    }
}

#[test]
fn a_rendered_y_groove_fills_to_the_cap_in_the_planned_passes() {
    run(0..3, 5);
}

/// The sweep of the README (`cargo test --release --test main
/// closed_loop_rendered_sweep -- --ignored --nocapture`).
#[test]
#[ignore]
fn closed_loop_rendered_sweep() {
    run(100..120, 5);
}

/// Seeds not looked at while the loop was written (`cargo test --release
/// --test main closed_loop_rendered_held_out -- --ignored --nocapture`).
#[test]
#[ignore]
fn closed_loop_rendered_held_out() {
    run(9000..9010, 5);
}
