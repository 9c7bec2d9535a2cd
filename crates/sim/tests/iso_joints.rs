//! ISO 9692-1 joints, bent seams and deposition against analytic geometry.

use nalgebra::{Point2, Point3, Vector3};
use weldscan_sim::*;

fn straight() -> SeamPath {
    SeamPath::Straight { length: 100.0 }
}

/// Area between the plane `across = 0` and one U/J face beyond its root
/// face, up to the top `t` (the exact arc, not its chords).
fn u_side_area(t: f64, c: f64, r: f64, beta: f64) -> f64 {
    let pe = std::f64::consts::FRAC_PI_2 - beta;
    let arc = r * r * (0.5 * pe - 0.25 * (2.0 * pe).sin());
    let za = c + r - r * beta.sin();
    let x0 = r * beta.cos();
    arc + 0.5 * (t - za) * (2.0 * x0 + (t - za) * beta.tan())
}

/// The classes [`JointRanges::closed_probability`] closes.
fn closable(class: IsoClass) -> bool {
    !matches!(class, IsoClass::I | IsoClass::Fillet | IsoClass::Lap)
}

/// Every class with its nominal dimensions, and closed (b = 0) where it can be.
#[test]
fn every_class_matches_its_analytic_cross_section() {
    let closed = |class| IsoJoint {
        root_gap: 0.0,
        ..IsoJoint::nominal(class)
    };
    let joints = IsoClass::ALL.into_iter().map(IsoJoint::nominal);
    for j in joints.chain(IsoClass::ALL.into_iter().filter(|&c| closable(c)).map(closed)) {
        let class = j.class;
        let w = Workpiece::new(j, straight()).unwrap();
        let tr = w.truth_at(0.0).unwrap();
        let (t, b, c, r) = (j.thickness, j.root_gap, j.root_face, j.radius);
        let tb = j.bevels.0.tan();
        let h = 0.5 * (t - c);
        let (area, width, depth) = match class {
            IsoClass::I => (b * t, b, t),
            IsoClass::V => (b * t + t * t * tb, b + 2.0 * t * tb, t),
            IsoClass::Y => (b * t + (t - c).powi(2) * tb, b + 2.0 * (t - c) * tb, t - c),
            IsoClass::SingleBevel => (b * t + 0.5 * (t - c).powi(2) * tb, b + (t - c) * tb, t - c),
            IsoClass::DoubleV => (b * h + h * h * tb, b + 2.0 * h * tb, h),
            IsoClass::DoubleBevel => (b * h + 0.5 * h * h * tb, b + h * tb, h),
            IsoClass::U | IsoClass::J => {
                let side = u_side_area(t, c, r, j.bevels.0);
                let run = r * j.bevels.0.cos() + (t - c - r + r * j.bevels.0.sin()) * tb;
                let k = if class == IsoClass::U { 2.0 } else { 1.0 };
                (b * t + k * side, b + k * run, t - c)
            }
            IsoClass::Fillet | IsoClass::Lap => {
                assert_eq!(tr.area, None);
                assert!((tr.included_angle.unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
                continue;
            }
        };
        let got = tr.area.unwrap();
        eprintln!(
            "{class}: area {got:.4} (analytic {area:.4}), width {:.4} ({width:.4})",
            tr.top_width.unwrap()
        );
        // U and J faces are chords within 0.002 mm of the arc: each side
        // loses at most 2/3 of sagitta × arc length.
        let chords = if matches!(class, IsoClass::U | IsoClass::J) {
            2.0 / 3.0 * 0.002 * r * std::f64::consts::FRAC_PI_2 * 2.0
        } else {
            1e-6
        };
        assert!((got - area).abs() < chords, "{class} area {got} vs {area}");
        assert!((tr.top_width.unwrap() - width).abs() < 1e-3, "{class} width");
        assert!((tr.depth.unwrap() - depth).abs() < 1e-9, "{class} depth");
        assert_eq!(tr.remaining_area, tr.area);
        let (bl, br) = j.face_angles();
        assert!((tr.included_angle.unwrap() - bl - br).abs() < 1e-12);
        let keys: Vec<&str> = tr.entries().iter().map(|(k, _)| *k).collect();
        for k in [
            "thickness_mm",
            "top_width_mm",
            "depth_mm",
            "included_angle_deg",
            "root_gap_mm",
            "area_mm2",
        ] {
            assert!(keys.contains(&k), "{class} lacks {k}");
        }
    }
}

#[test]
fn random_joints_are_valid_in_range_and_reproducible() {
    let ranges = JointRanges::default();
    for class in IsoClass::ALL {
        for seed in 0..40 {
            let j = IsoJoint::random(class, &ranges, seed).unwrap();
            assert_eq!(j, IsoJoint::random(class, &ranges, seed).unwrap());
            assert!((6.0..=40.0).contains(&j.thickness), "{class} t {}", j.thickness);
            assert!(j.misalignment.abs() <= 2.0 && j.root_gap <= 4.0 && j.root_face <= 3.0);
            let sec = j.section(0.002).unwrap();
            if class.is_groove() {
                let tr = Workpiece::new(j, straight()).unwrap().truth_at(0.0).unwrap();
                assert!(
                    tr.area.unwrap() > 0.0 && tr.top_width.unwrap() > 0.0,
                    "{class} seed {seed}"
                );
                assert!((tr.root_gap.unwrap() - j.root_gap).abs() < 1e-12);
                assert_eq!(sec.opening.len(), 1, "{class} seed {seed}: one opening");
                let a = (tr.included_angle.unwrap().to_degrees(), class);
                match class {
                    IsoClass::V | IsoClass::Y | IsoClass::DoubleV => assert!((30.0..=90.0).contains(&a.0), "{a:?}"),
                    IsoClass::U | IsoClass::J => assert!(j.radius >= 3.0 && j.radius <= 8.0),
                    _ => {}
                }
            }
        }
    }
    assert!(
        IsoJoint::random(
            IsoClass::V,
            &JointRanges {
                thickness_mm: (5.0, 1.0),
                ..ranges
            },
            1
        )
        .is_err()
    );
}

/// `closed_probability` 1 closes every V, Y, single bevel, U, J, X and K
/// (b = 0) and changes nothing else of the joint drawn with 0; an I keeps
/// its gap, T and lap are the same; 0.15 (the default) closes some of the
/// closable joints of seeds 0..100 and no other; outside 0..1 it is refused.
/// Rendered on a table and on bars, a vertical ray at the seam and 0.05 mm
/// either side stops on the closed root or above it (the root face's top, a
/// V's flanks, a square face grazed), never in the hole under it.
#[test]
fn closed_joints_keep_their_other_dimensions_and_render_closed() {
    let open = JointRanges {
        closed_probability: 0.0,
        ..JointRanges::default()
    };
    // The plate widths are the face's run (the same) plus the margin, to rounding.
    let same_but_gap = |j: IsoJoint, o: IsoJoint| {
        let w = (j.plate_widths.0 - o.plate_widths.0)
            .abs()
            .max((j.plate_widths.1 - o.plate_widths.1).abs());
        w < 1e-9
            && IsoJoint {
                root_gap: o.root_gap,
                plate_widths: o.plate_widths,
                ..j
            } == o
    };
    let (mut closed_by_default, mut open_by_default) = (0, 0);
    for class in IsoClass::ALL {
        for seed in 0..100 {
            let o = IsoJoint::random(class, &open, seed).unwrap();
            let j = IsoJoint::random(class, &JointRanges::default(), seed).unwrap();
            if j == o {
                open_by_default += 1;
            } else {
                assert!(closable(class), "{class} seed {seed}");
                assert!(same_but_gap(j, o), "{class} seed {seed}: {j:?} for {o:?}");
                assert_eq!(j.root_gap, 0.0);
                closed_by_default += 1;
            }
            if seed >= 12 {
                continue;
            }
            let all = JointRanges {
                closed_probability: 1.0,
                ..open
            };
            let c = IsoJoint::random(class, &all, seed).unwrap();
            assert!(same_but_gap(c, o), "{class} seed {seed}: {c:?} for {o:?}");
            if !closable(class) {
                assert_eq!(c, o, "{class} seed {seed}");
                continue;
            }
            assert_eq!(c.root_gap, 0.0, "{class} seed {seed}");
            let w = Workpiece::new(c, straight()).unwrap();
            assert_eq!(w.truth_at(0.0).unwrap().root_gap, Some(0.0));
            let scene = Scene::new(w.mesh().unwrap()).unwrap();
            // An X's right root face, on the plate raised by hi-lo, starts
            // at half its own groove's depth.
            let right = 0.5 * (c.thickness + c.misalignment - c.root_face) + c.root_face;
            let floor = match class {
                IsoClass::DoubleV => w.section().root_face_top.min(right),
                _ => w.section().root_face_top,
            };
            for x in [-0.05, 0.0, 0.05] {
                let hit = scene.cast(&Point3::new(x, 0.0, 100.0), &-Vector3::z(), 300.0);
                let z = 100.0 - hit.map_or(f64::INFINITY, |h| h.t);
                assert!(
                    z >= floor - 1e-6,
                    "{class} seed {seed} {:?} at x {x}: hit at {z}, the closed root at {floor}",
                    c.support
                );
            }
        }
    }
    assert!(closed_by_default > 0 && open_by_default > closed_by_default);
    for p in [-0.1, 1.5, f64::NAN] {
        let bad = JointRanges {
            closed_probability: p,
            ..open
        };
        assert!(matches!(
            IsoJoint::random(IsoClass::V, &bad, 1),
            Err(SimError::InvalidParameter {
                name: "closed_probability",
                ..
            })
        ));
    }
}

#[test]
fn bent_seam_sections_are_normal_to_the_tangent_and_exact() {
    // A V bent with 60 mm radius (right plate inside): a vertical ray onto
    // the left flank at depth 10 hits it where the straight section says.
    let mut j = IsoJoint::nominal(IsoClass::V);
    j.plate_widths = (40.0, 30.0);
    let seam = SeamPath::Bent {
        radius: 60.0,
        length: 80.0,
    };
    let w = Workpiece::new(j, seam).unwrap();
    let scene = Scene::new(w.mesh().unwrap()).unwrap();
    let straight_truth = Workpiece::new(j, straight()).unwrap().truth_at(0.0).unwrap();
    for s in [-30.0, -7.0, 0.0, 12.5, 33.0] {
        let f = seam.workpiece_from_section(s);
        // the frame's y axis is the derivative of the seam point
        let d = (f.translation.vector - seam.workpiece_from_section(s - 1e-4).translation.vector) / 1e-4;
        assert!((d.normalize() - f.rotation * Vector3::y()).norm() < 1e-6);
        let x = -0.5 * j.root_gap - (j.thickness - 10.0) * j.bevels.0.tan();
        let top = f * Point3::new(x, 0.0, 100.0);
        let hit = scene.cast(&top, &-Vector3::z(), 200.0).unwrap();
        let z = 100.0 - hit.t;
        assert!((z - 10.0).abs() < 0.005, "s {s}: flank at {z}");
        let tr = w.truth_at(s).unwrap();
        assert!((tr.curvature - 1.0 / 60.0).abs() < 1e-12);
        assert_eq!(tr.area, straight_truth.area);
        assert_eq!(tr.top_width, straight_truth.top_width);
    }
    // too tight a bend for the inner plate
    assert!(
        Workpiece::new(
            IsoJoint::nominal(IsoClass::V),
            SeamPath::Bent {
                radius: 50.0,
                length: 60.0
            }
        )
        .is_err()
    );
}

#[test]
fn deposition_adds_exactly_the_bead_area() {
    let mut w = Workpiece::new(IsoJoint::nominal(IsoClass::Y), straight()).unwrap();
    let before = w.truth_at(0.0).unwrap().remaining_area.unwrap();
    let root = w.fill_to(4.0, -0.5, None).unwrap();
    let after_root = w.truth_at(0.0).unwrap().remaining_area.unwrap();
    assert!((before - root - after_root).abs() < 1e-6);
    // a bead lying on the flat part of a fill at 6 mm
    w.fill_to(6.0, 0.0, None).unwrap();
    let r0 = w.truth_at(0.0).unwrap().remaining_area.unwrap();
    let bead = vec![
        Point2::new(-2.0, 6.0),
        Point2::new(2.0, 6.0),
        Point2::new(1.5, 8.0),
        Point2::new(-1.5, 8.0),
    ];
    let exact = DepositionParams {
        area_deviation: 0.0,
        position_deviation_mm: 0.0,
        seed: 0,
    };
    let d = w.deposit(&bead, &exact).unwrap();
    let r1 = w.truth_at(0.0).unwrap().remaining_area.unwrap();
    assert!((d.added_area - 7.0).abs() < 1e-6, "{}", d.added_area);
    assert!((r0 - r1 - 7.0).abs() < 1e-6);
    // a bead bridging the flanks 1 mm above the fill closes the void below
    // it: the joint gains the whole opening between 6 and 8 mm, less the
    // first bead
    let bridge = vec![
        Point2::new(-20.0, 7.0),
        Point2::new(20.0, 7.0),
        Point2::new(20.0, 8.0),
        Point2::new(-20.0, 8.0),
    ];
    let j = w.joint;
    let c = j.root_face;
    let opening_6_8 = 2.0 * j.root_gap + j.bevels.0.tan() * ((8.0 - c).powi(2) - (6.0 - c).powi(2));
    let d2 = w.clone().deposit(&bridge, &exact).unwrap();
    assert!((d2.added_area - (opening_6_8 - 7.0)).abs() < 1e-6, "{}", d2.added_area);
    // random deviations stay within their bounds and are reproducible
    let dev = DepositionParams {
        area_deviation: 0.1,
        position_deviation_mm: 0.3,
        seed: 42,
    };
    let mut w2 = w.clone();
    let a = w.deposit(&bead, &dev).unwrap();
    let b = w2.deposit(&bead, &dev).unwrap();
    assert_eq!(a, b);
    assert!((0.9..=1.1).contains(&a.area_factor) && a.shift_mm.abs() <= 0.3);
    // bad input is an error, not a panic
    assert!(w.deposit(&bead[..2], &exact).is_err());
    assert!(
        w.deposit(
            &bead,
            &DepositionParams {
                area_deviation: 1.5,
                ..exact
            }
        )
        .is_err()
    );
}

#[test]
fn tack_welds_change_the_truth_only_where_they_lie() {
    let mut w = Workpiece::new(IsoJoint::nominal(IsoClass::V), straight()).unwrap();
    let empty = w.truth_at(0.0).unwrap();
    w.fill_to(5.0, 1.0, Some((10.0, 25.0))).unwrap();
    let on = w.truth_at(15.0).unwrap();
    let off = w.truth_at(-20.0).unwrap();
    assert_eq!(off.remaining_area, empty.remaining_area);
    assert!(on.remaining_area.unwrap() < empty.area.unwrap() - 1.0);
    assert!((on.fill_depth.unwrap() - 15.0).abs() < 1e-6);
    assert_eq!(off.fill_depth, None);
    assert!((on.bead_end_distance.unwrap() - 5.0).abs() < 1e-12);
    assert!(w.fill_to(5.0, 0.0, Some((30.0, 10.0))).is_err());
}
