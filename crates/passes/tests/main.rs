//! Plans of ideal joints (V, Y, U, single bevel, double V): areas, layer
//! order, beads inside the groove; random dimensions never panic; rescans of bad or random clouds
//! are errors or sections, never panics.

mod never_panics;

use proptest::prelude::*;
use weldscan_passes::{IdealJoint, JointPlan, PassParams, PassPlan, Region, Side};

fn deg(d: f64) -> f64 {
    d.to_radians()
}

/// Checks every invariant of a plan: planned area = groove + cap within
/// 1 %, layers stacked bottom to top, every bead inside the region to fill
/// (beyond it by at most 0.1 mm², i.e. no bead crosses a flank by more than
/// 0.1 mm over its length), orders 1..=passes.
fn check(plan: &PassPlan, what: &str) {
    let want = plan.groove_area_mm2 + plan.cap_area_mm2;
    let err = (plan.planned_area_mm2 - want).abs() / want;
    assert!(err < 0.01, "{what}: planned {} vs {want}", plan.planned_area_mm2);
    for w in plan.layers.windows(2) {
        assert!(w[0].top_mm <= w[1].bottom_mm + 1e-9, "{what}: layers overlap");
        assert!(w[0].bottom_mm < w[1].bottom_mm, "{what}: layers out of order");
    }
    // Grown by 0.1 mm: the fill region's outline moved outwards.
    let fill = &plan.regions.fill;
    let mut orders: Vec<usize> = Vec::new();
    for l in &plan.layers {
        for b in &l.beads {
            let outside = b.polygon.difference(fill).area();
            let (lo, hi) = b.polygon.bounds().unwrap();
            // Any part outside the fill is a sliver thinner than 0.1 mm.
            assert!(
                outside <= 0.1 * (hi - lo).norm(),
                "{what}: bead {} outside by {outside} mm²",
                b.order
            );
            assert!(b.target.y >= l.bottom_mm - 1e-6 && b.target.y <= l.top_mm + 1e-6);
            assert!(b.area_mm2 > 0.0 && b.width_mm > 0.0 && b.height_mm > 0.0);
            orders.push(b.order);
        }
    }
    orders.sort();
    assert_eq!(orders, (1..=plan.passes()).collect::<Vec<_>>(), "{what}");
    // Earlier layers are welded first.
    let first_of = |k: usize| plan.layers[k].beads.iter().map(|b| b.order).min().unwrap();
    for k in 1..plan.layers.len() {
        assert!(first_of(k) > first_of(k - 1), "{what}: layer {k} welded early");
    }
}

fn joints() -> Vec<(&'static str, IdealJoint)> {
    vec![
        (
            "V 20 mm 60°",
            IdealJoint::V {
                thickness: 20.0,
                angle: deg(60.0),
                gap: 2.0,
                root_face: 0.0,
            },
        ),
        (
            "Y 20 mm 60° c 1.5",
            IdealJoint::V {
                thickness: 20.0,
                angle: deg(60.0),
                gap: 2.0,
                root_face: 1.5,
            },
        ),
        (
            "U 30 mm β 10° R 6",
            IdealJoint::U {
                thickness: 30.0,
                bevel: deg(10.0),
                radius: 6.0,
                gap: 0.0,
                root_face: 2.0,
            },
        ),
        (
            "bevel 16 mm 45°",
            IdealJoint::SingleBevel {
                thickness: 16.0,
                bevel: deg(45.0),
                gap: 3.0,
                root_face: 1.0,
            },
        ),
        (
            "double V 40 mm 60°",
            IdealJoint::DoubleV {
                thickness: 40.0,
                angle: deg(60.0),
                gap: 2.0,
                root_face: 2.0,
                front_depth: 19.0,
            },
        ),
    ]
}

#[test]
fn ideal_joints_fill_to_the_cap() {
    for (what, j) in joints() {
        let plan = JointPlan::ideal(&j, &PassParams::default()).unwrap();
        for (s, p) in &plan.sides {
            check(p, what);
            assert!(p.passes() >= 3, "{what}: {} passes", p.passes());
            assert_eq!(p.layers[0].beads.len(), 1, "{what}: one root bead");
            if matches!(j, IdealJoint::DoubleV { .. }) {
                assert_eq!(plan.sides.len(), 2);
                assert!(s.side == Side::Front || s.side == Side::Back);
            }
        }
    }
}

#[test]
fn the_cap_reaches_the_reinforcement() {
    let params = PassParams {
        reinforcement_mm: 2.0,
        ..Default::default()
    };
    let y = IdealJoint::V {
        thickness: 20.0,
        angle: deg(60.0),
        gap: 2.0,
        root_face: 1.5,
    };
    let plan = JointPlan::ideal(&y, &params).unwrap();
    let cap = plan.sides[0].1.layers.last().unwrap();
    assert!((cap.top_mm - 22.0).abs() < 1e-3, "{}", cap.top_mm);
    assert!(cap.beads.len() >= 3);
}

#[test]
fn a_bead_area_given_directly() {
    let y = IdealJoint::V {
        thickness: 20.0,
        angle: deg(60.0),
        gap: 2.0,
        root_face: 1.5,
    };
    let small = PassParams {
        deposit: weldscan_passes::Deposit::Area(12.0),
        ..Default::default()
    };
    let big = PassParams {
        deposit: weldscan_passes::Deposit::Area(40.0),
        ..Default::default()
    };
    let s = &JointPlan::ideal(&y, &small).unwrap().sides[0].1;
    let b = &JointPlan::ideal(&y, &big).unwrap().sides[0].1;
    check(s, "small beads");
    check(b, "big beads");
    assert!(s.passes() > b.passes());
    assert!(s.layers[0].beads[0].travel_speed_mm_s.is_none());
}

#[test]
fn bad_parameters_are_errors() {
    let y = IdealJoint::V {
        thickness: 20.0,
        angle: deg(60.0),
        gap: 2.0,
        root_face: 1.5,
    };
    for bad in [
        PassParams {
            overlap: 0.95,
            ..Default::default()
        },
        PassParams {
            width_to_height: f64::NAN,
            ..Default::default()
        },
        PassParams {
            deposit: weldscan_passes::Deposit::Area(0.0),
            ..Default::default()
        },
        PassParams {
            crown_points: 1,
            ..Default::default()
        },
        // Beyond MAX_BEADS.
        PassParams {
            deposit: weldscan_passes::Deposit::Area(1e-4),
            ..Default::default()
        },
    ] {
        assert!(JointPlan::ideal(&y, &bad).is_err(), "{bad:?}");
    }
    assert!(Region::default().is_empty());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_joints_plan_or_fail_cleanly(
        class in 0usize..4,
        t in 3.0f64..60.0,
        angle in 20.0f64..100.0,
        b in 0.0f64..4.0,
        c in 0.0f64..3.0,
        r in 2.0f64..10.0,
        area in 8.0f64..60.0,
    ) {
        let j = match class {
            0 => IdealJoint::V { thickness: t, angle: deg(angle), gap: b, root_face: c },
            1 => IdealJoint::SingleBevel { thickness: t, bevel: deg(angle * 0.5), gap: b, root_face: c },
            2 => IdealJoint::U { thickness: t, bevel: deg(angle * 0.15), radius: r, gap: b, root_face: c },
            _ => IdealJoint::DoubleV { thickness: t, angle: deg(angle), gap: b, root_face: c, front_depth: 0.5 * (t - c) },
        };
        let params = PassParams { deposit: weldscan_passes::Deposit::Area(area), ..Default::default() };
        if let Ok(plan) = JointPlan::ideal(&j, &params) {
            for (_, p) in &plan.sides {
                check(p, "random joint");
            }
        }
    }
}

/// A reference section for rescans: a 20 mm Y's section placed at the
/// base origin, across along x, up along z.
fn reference() -> weldscan_passes::SeamSection {
    let y = IdealJoint::V {
        thickness: 20.0,
        angle: deg(60.0),
        gap: 2.0,
        root_face: 1.5,
    };
    weldscan_passes::SeamSection {
        snap: 0,
        origin: nalgebra::Point3::origin(),
        across: nalgebra::Vector3::x(),
        up: nalgebra::Vector3::z(),
        section: y.sections().unwrap().remove(0).section,
    }
}

fn cloud(points: &[[f64; 2]]) -> weldscan_groove::PointCloud {
    weldscan_groove::PointCloud {
        points: points
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let base = nalgebra::Point3::new(p[0], 0.0, p[1]);
                weldscan_groove::ScanPoint {
                    base,
                    camera: base,
                    snap: 0,
                    column: i as f64,
                }
            })
            .collect(),
        dropouts: vec![0],
    }
}

#[test]
fn bad_rescans_are_errors() {
    use weldscan_passes::{PassError, SectionParams, rescan_sections};
    let r = [reference()];
    let flat: Vec<[f64; 2]> = (0..100).map(|i| [-25.0 + 0.5 * i as f64, 20.0]).collect();
    let bad = SectionParams {
        plate_margin_mm: f64::NAN,
        ..Default::default()
    };
    assert!(matches!(
        rescan_sections(&cloud(&flat), &r, &bad),
        Err(PassError::BadParameter {
            name: "plate_margin_mm",
            ..
        })
    ));
    // No points of the snap, or only NaN ones, or all beyond the margin.
    for pts in [vec![], vec![[f64::NAN, 1.0]; 10], vec![[100.0, 20.0]; 10]] {
        assert!(matches!(
            rescan_sections(&cloud(&pts), &r, &SectionParams::default()),
            Err(PassError::TooFewPoints { .. })
        ));
    }
    // A groove filled flush: the reinforcement is 0, nothing but the cap is left.
    let s = rescan_sections(&cloud(&flat), &r, &SectionParams::default()).unwrap();
    let sec = &s[0].section;
    assert!(sec.reinforcement().unwrap().abs() < 1e-9);
    assert!(sec.regions(0.0, 0.0, 8).unwrap().groove.area() < 1e-6);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn random_rescans_never_panic(
        pts in proptest::collection::vec((-40.0f64..40.0, -5.0f64..30.0), 0..80),
        margin in 0.0f64..20.0,
    ) {
        let pts: Vec<[f64; 2]> = pts.into_iter().map(|(x, y)| [x, y]).collect();
        let params = weldscan_passes::SectionParams { plate_margin_mm: margin, ..Default::default() };
        if let Ok(s) = weldscan_passes::rescan_sections(&cloud(&pts), &[reference()], &params) {
            let _ = s[0].section.reinforcement();
            let _ = weldscan_passes::plan_section(&s[0].section, &PassParams::default());
        }
    }
}
