//! No argument values make the public functions panic (issue #17): any
//! settings (each field in turn NaN, infinite, zero, negative or huge);
//! surfaces that are empty, a point, collinear, NaN, self-crossing or a
//! real groove; regions from any polygon; mismatched before/after scans.

use nalgebra::{Point2, Point3, Vector3};
use proptest::prelude::*;
use weldscan_passes::*;
use weldscan_testkit::{wild, wild_point2 as p2};

/// A V groove surface (top at 0, root `depth` down), maybe with odd points.
fn surface() -> impl Strategy<Value = Vec<Point2<f64>>> {
    prop_oneof![
        prop::collection::vec(p2(), 0..6),
        (p2(), p2(), 0usize..20).prop_map(|(a, b, n)| (0..n).map(|i| a + (b - a) * (i as f64 / 20.0)).collect()),
        (
            1.0..30.0f64,
            0.0..20.0f64,
            0.0..4.0f64,
            prop::collection::vec((0usize..8, p2()), 0..2)
        )
            .prop_map(|(depth, half, gap, odd)| {
                let mut s = vec![
                    Point2::new(-half - depth - 10.0, 0.0),
                    Point2::new(-half - depth, 0.0),
                    Point2::new(-0.5 * gap, -depth),
                    Point2::new(0.5 * gap, -depth),
                    Point2::new(half + depth, 0.0),
                    Point2::new(half + depth + 10.0, 0.0),
                ];
                for (i, p) in odd {
                    let k = i % s.len();
                    s[k] = p;
                }
                s
            }),
    ]
}

/// The defaults with up to three fields set to odd values.
fn pass_params() -> impl Strategy<Value = PassParams> {
    prop::collection::vec((0usize..16, wild(), 0usize..400), 0..4).prop_map(|changes| {
        let mut p = PassParams::default();
        for (field, v, n) in changes {
            match field {
                0 => p.deposit = Deposit::Area(v),
                1 => p.deposit = Deposit::Process(Process::from_wire_speed_m_min(v, 8.0, 6.0, 0.95)),
                2 => {
                    p.deposit = Deposit::Process(Process {
                        travel_speed_mm_s: v,
                        ..Process::default()
                    })
                }
                3 => p.width_to_height = v,
                4 => p.overlap = v,
                5 => p.reinforcement_mm = v,
                6 => p.cap_overhang_mm = v,
                7 => p.crown_points = n,
                8 => p.order = LayerOrder::LeftToRight,
                9 => p.max_work_angle = v,
                10 => p.wall_tilt = v,
                11 => p.cap_slack_beads = v,
                12 => p.fullness_weight = v,
                _ => {}
            }
        }
        p
    })
}

fn replan_params() -> impl Strategy<Value = ReplanParams> {
    (any::<bool>(), wild(), wild(), wild()).prop_map(|(ordinary, a, b, c)| {
        if ordinary {
            ReplanParams::default()
        } else {
            ReplanParams {
                fill_tolerance: a,
                toe_run_mm: b,
                done_share: c,
            }
        }
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn sections_and_plans_never_panic(
        s in surface(),
        (left, right) in (p2(), p2()),
        params in pass_params(),
        (reinforcement, overhang, crown) in (wild(), wild(), 0usize..300),
    ) {
        let _ = CrossSection::new(s.clone(), left, right);
        let Ok(section) = CrossSection::from_surface(s) else { return Ok(()) };
        let _ = (section.top_width(), section.regions(reinforcement, overhang, crown));
        if let Ok(plan) = plan_section(&section, &params) {
            let _ = (plan.passes(), plan.beads_in_order().len());
            let _ = JointPlan::single(section.clone(), plan).to_json();
        }
        let _ = (params.bead_area_mm2(), params.bead_size(reinforcement), params.beads_for_width(overhang));
    }

    #[test]
    fn regions_never_panic(a in prop::collection::vec(p2(), 0..6), b in prop::collection::vec(p2(), 0..6), r in (wild(), wild(), wild(), wild()), by in wild()) {
        let (ra, rb) = (Region::from_polygon(&a), Region::from_polygon(&b));
        let rect = Region::rectangle(r.0, r.1, r.2, r.3);
        for x in [&ra, &rb, &rect] {
            let _ = (x.grown(by), x.intersection(&rb), x.union(&rect), x.difference(&ra));
            let _ = (x.is_empty(), x.contours().count(), x.area(), x.centroid(), x.bounds());
            let _ = (x.vertical_extent(by), x.horizontal_extent(by), x.mapped(|p| Point2::new(p.y, p.x)));
        }
    }

    #[test]
    fn replanning_never_panics(
        before in surface(),
        after in surface(),
        params in pass_params(),
        replan_params in replan_params(),
        frame in prop::collection::vec(wild(), 9),
    ) {
        let (Ok(before), Ok(after)) = (CrossSection::from_surface(before), CrossSection::from_surface(after)) else { return Ok(()) };
        let plan = plan_section(&before, &PassParams::default()).ok();
        let bead = plan.as_ref().and_then(|p| p.beads_in_order().first().map(|b| (*b).clone()));
        let _ = measure_deposit(&before, &after, bead.as_ref(), &replan_params);
        let _ = replan(&before, &after, bead.as_ref(), &params, &replan_params);
        let section = SeamSection {
            snap: 0,
            origin: Point3::new(frame[0], frame[1], frame[2]),
            across: Vector3::new(frame[3], frame[4], frame[5]),
            up: Vector3::new(frame[6], frame[7], frame[8]),
            section: before,
        };
        let _ = plan_seam(&[section.clone(), SeamSection { snap: 1, section: after, ..section }], &params);
        let _ = plan_seam(&[], &params);
    }
}
