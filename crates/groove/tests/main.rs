//! Analytic and bad-input tests of weldscan-groove.

mod never_panics;

use nalgebra::{Isometry3, Point2, Point3, Vector2, Vector3};
use weldscan_camera::{Camera, Distortion, Intrinsics};
use weldscan_geometry::Plane;
use weldscan_groove::*;
use weldscan_laser::LaserSensor;

fn sensor() -> LaserSensor {
    let camera = Camera::new(
        Intrinsics {
            fx: 3000.0,
            fy: 3000.0,
            cx: 1024.0,
            cy: 544.0,
            skew: 0.0,
        },
        Distortion::default(),
        (2048, 1088),
    )
    .unwrap();
    let plane = Plane::from_point_normal(&Point3::new(0.0, 0.0, 600.0), &Vector3::new(0.0, 0.9, 0.4)).unwrap();
    LaserSensor::new(camera, plane)
}

/// A synthetic V profile in the laser plane: tops at h = 0, 45° flanks to
/// the root at (0, −10), support at h = −15 beyond ±40 mm.
fn v_profile() -> Vec<Point2<f64>> {
    let mut pts = Vec::new();
    let mut s: f64 = -60.0;
    while s <= 60.0 {
        let h = if s.abs() > 40.0 {
            -15.0
        } else if s.abs() < 10.0 {
            -10.0 + s.abs()
        } else {
            0.0
        };
        pts.push(Point2::new(s, h));
        s += 0.2;
    }
    pts
}

#[test]
fn exact_v_profile_is_measured_exactly() {
    let m = measure_profile(&v_profile(), &GrooveParams::default()).unwrap();
    assert_eq!(m.class, JointClass::SingleV);
    assert!((m.top_width - 20.0).abs() < 1e-9 && (m.depth - 10.0).abs() < 1e-9);
    assert!((m.left_bevel.to_degrees() - 45.0).abs() < 1e-9 && (m.right_bevel.to_degrees() - 45.0).abs() < 1e-9);
    assert!((m.area - 100.0).abs() < 1e-6);
    assert!((m.thickness.unwrap() - 15.0).abs() < 1e-9);
    assert!(m.misalignment.abs() < 1e-9 && m.root_gap == 0.0);
    for p in GrooveParameter::ALL {
        assert_eq!(
            m.standard_error(p).is_some(),
            m.value(p).is_some() && p != GrooveParameter::BottomRadius
        );
        assert!(
            m.standard_error(p).is_none_or(|e| e < 1e-6),
            "{p}: {:?}",
            m.standard_error(p)
        );
    }
}

#[test]
fn thickness_is_measured_to_the_rib_crests_of_a_ribbed_support() {
    // The V profile on a ribbed mat: crests at h = −15 every 3 mm, valleys
    // 1.4 mm lower (a raised cosine), as on the 2019 recording's table.
    let ribbed: Vec<Point2<f64>> = v_profile()
        .into_iter()
        .map(|p| {
            if p.x.abs() > 40.0 {
                let phase = std::f64::consts::TAU * (p.x.abs() - 40.0) / 3.0;
                Point2::new(p.x, -15.0 - 0.7 * (1.0 - phase.cos()))
            } else {
                p
            }
        })
        .collect();
    let m = measure_profile(&ribbed, &GrooveParams::default()).unwrap();
    assert_eq!(m.class, JointClass::SingleV);
    let t = m.thickness.unwrap();
    // Sampled crests (0.2 mm steps) are refined by parabolas: 1e-3 mm.
    assert!(
        (t - 15.0).abs() < 1e-3,
        "thickness {t} (the mat's mean surface would give 15.7)"
    );
    assert!((m.top_width - 20.0).abs() < 1e-9);
}

#[test]
fn exact_u_profile_is_measured_exactly() {
    // Tops at h = 0; flanks at 15° from the vertical, tangent to a bottom
    // circle of radius 4 centred at (0, −11): lowest point (0, −15).
    let (beta, r, c) = (15f64.to_radians(), 4.0, Point2::new(0.0, -11.0));
    // Tangent point on the right flank and the flank's top edge.
    let t = c + nalgebra::Vector2::new(beta.cos(), -beta.sin()) * r;
    let edge = t.x + (0.0 - t.y) * beta.tan();
    let mut pts = Vec::new();
    let mut s: f64 = -60.0;
    while s <= 60.0 {
        let a = s.abs();
        let h = if a >= edge {
            0.0
        } else if a >= t.x {
            t.y + (a - t.x) / beta.tan()
        } else {
            c.y - (r * r - a * a).sqrt()
        };
        pts.push(Point2::new(s, h));
        s += 0.05;
    }
    let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
    assert_eq!(m.class, JointClass::U);
    assert!(
        (m.bottom_radius.unwrap() - r).abs() < 1e-6,
        "radius {:?}",
        m.bottom_radius
    );
    assert!((m.depth - 15.0).abs() < 1e-6, "depth {}", m.depth);
    assert!((m.top_width - 2.0 * edge).abs() < 1e-6, "width {}", m.top_width);
    assert!((m.left_bevel.to_degrees() - 15.0).abs() < 1e-6);
    // Area: the trapezoid down to the tangent points, plus the circular
    // segment below their chord.
    let trapezoid = 0.5 * (2.0 * edge + 2.0 * t.x) * (0.0 - t.y);
    let half = std::f64::consts::FRAC_PI_2 - beta;
    let segment = r * r * (half - half.sin() * half.cos());
    assert!(
        (m.area - (trapezoid + segment)).abs() < 0.01,
        "area {} vs {}",
        m.area,
        trapezoid + segment
    );
}

#[test]
fn a_v_profile_classifies_as_a_groove_and_a_lone_corner_as_a_fillet() {
    let p = GrooveParams::default();
    assert_eq!(classify_profile(&v_profile(), &p).unwrap().class(), JointClass::SingleV);
    // A corner with no plate tops beside it: flange h = 0 (s < 0), web face
    // rising at 80° from it.
    let corner: Vec<Point2<f64>> = (0..=500)
        .map(|i| -25.0 + 0.1 * i as f64)
        .map(|s| Point2::new(s, if s < 0.0 { 0.0 } else { s * 80f64.to_radians().tan() }))
        .collect();
    let j = classify_profile(&corner, &p).unwrap();
    let f = j.fillet().expect("a fillet");
    assert!(
        (f.included_angle.to_degrees() - 100.0).abs() < 1e-6,
        "{}",
        f.included_angle.to_degrees()
    );
    assert!(f.corner.coords.norm() < 1e-6);
    assert_eq!(j.root(), f.corner);
}

/// A T seen from the side with its plate's end standing on the support in
/// view: two concave corners of about 90°. The joint's web face is one
/// face cut into two pieces by a 2° kink (a face seen across a bent seam in
/// the laser plane is slightly curved): its legs are the whole runs, so the
/// joint's corner (legs 85 and 57 mm) wins over the plate end's (45 and 45
/// mm), which the longer piece's length alone (39 mm) would have lost to.
#[test]
fn a_fillet_leg_cut_into_pieces_counts_whole() {
    let d45 = Vector2::new(1.0, 1.0).normalize();
    let kinked = Vector2::new(47f64.to_radians().cos(), 47f64.to_radians().sin());
    let down = Vector2::new(1.0, -1.0).normalize();
    // Flange (to the corner at the origin), web face in two pieces, web top
    // down to the second corner, a support rising from it.
    let knots = [
        Point2::new(-60.0, 60.0),
        Point2::origin(),
        Point2::origin() + d45 * 28.0,
        Point2::origin() + d45 * 28.0 + kinked * 28.0,
    ];
    let b = knots[3] + down * 45.0;
    let knots = [knots[0], knots[1], knots[2], knots[3], b, b + d45 * 45.0];
    let mut pts = Vec::new();
    for w in knots.windows(2) {
        let n = ((w[1] - w[0]).norm() / 0.1) as usize;
        pts.extend((0..n).map(|i| w[0] + (w[1] - w[0]) * (i as f64 / n as f64)));
    }
    let f = measure_fillet(&pts, &GrooveParams::default()).unwrap();
    assert!(f.corner.coords.norm() < 0.2, "corner {:?}", f.corner);
    assert!(
        (f.included_angle.to_degrees() - 90.0).abs() < 0.5,
        "{}",
        f.included_angle.to_degrees()
    );
}

#[test]
fn profiles_without_a_groove_say_so() {
    let flat: Vec<Point2<f64>> = (0..500).map(|i| Point2::new(i as f64 * 0.2, 3.0)).collect();
    assert!(matches!(
        measure_profile(&flat, &GrooveParams::default()),
        Err(GrooveError::NoGroove { .. })
    ));
    assert!(matches!(
        measure_profile(&[], &GrooveParams::default()),
        Err(GrooveError::Empty { .. })
    ));
    let nan = vec![Point2::new(f64::NAN, 0.0); 20];
    assert!(matches!(
        measure_profile(&nan, &GrooveParams::default()),
        Err(GrooveError::NonFinite { .. })
    ));
    // The fillet search and the classifier: the same typed errors.
    let p = GrooveParams::default();
    assert!(matches!(measure_fillet(&flat, &p), Err(GrooveError::NoGroove { .. })));
    assert!(matches!(classify_profile(&flat, &p), Err(GrooveError::NoGroove { .. })));
    assert!(matches!(measure_fillet(&[], &p), Err(GrooveError::Empty { .. })));
    assert!(matches!(classify_profile(&nan, &p), Err(GrooveError::NonFinite { .. })));
    // Two legs at 170°: no corner.
    let shallow: Vec<Point2<f64>> = (0..400)
        .map(|i| -20.0 + 0.1 * i as f64)
        .map(|s| Point2::new(s, 0.087 * s.abs()))
        .collect();
    assert!(matches!(
        measure_fillet(&shallow, &p),
        Err(GrooveError::NoGroove { .. })
    ));
}

#[test]
fn assembly_exports_ply_and_csv() {
    let s = sensor();
    let poses = vec![Isometry3::identity(), Isometry3::translation(0.0, 5.0, 0.0)];
    let profile: Vec<Point2<f64>> = (0..100).map(|u| Point2::new(900.0 + u as f64, 544.0)).collect();
    let cloud = assemble(&s, &Isometry3::identity(), &poses, &[profile.clone(), profile.clone()]).unwrap();
    assert_eq!(cloud.points.len(), 200);
    assert_eq!(cloud.snaps(), 2);
    assert!((cloud.points[100].base.y - cloud.points[0].base.y - 5.0).abs() < 1e-9);
    let dir = std::env::temp_dir().join(format!("weldscan-groove-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for binary in [false, true] {
        let path = dir.join(if binary { "b.ply" } else { "a.ply" });
        cloud.write_ply(&path, binary).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let header_end = bytes.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
        let header = String::from_utf8_lossy(&bytes[..header_end]);
        assert!(header.contains("element vertex 200"));
        if binary {
            assert_eq!(bytes.len() - header_end, 200 * (3 * 8 + 4 + 4));
        } else {
            assert_eq!(String::from_utf8_lossy(&bytes[header_end..]).lines().count(), 200);
        }
    }
    let csv = dir.join("c.csv");
    cloud.write_csv(&csv).unwrap();
    assert_eq!(std::fs::read_to_string(&csv).unwrap().lines().count(), 201);
    std::fs::remove_dir_all(&dir).ok();
    assert!(matches!(
        assemble(&s, &Isometry3::identity(), &poses, &[profile]),
        Err(GrooveError::CountMismatch { .. })
    ));
    assert!(matches!(
        assemble(&s, &Isometry3::identity(), &[], &[]),
        Err(GrooveError::Empty { .. })
    ));
}

/// A single-V (Y with a root face) butt joint seen from above, sampled
/// every `step` mm over `s` in [−`view`, `view`]: plates `t` thick on a
/// table at h = −t, included angle `alpha`, root gap `b`, root face `c`,
/// the plates' outer edges at |s| = `outer` (the table beyond them and in
/// the gap; the square faces give no points from above).
fn y_joint(t: f64, alpha: f64, b: f64, c: f64, outer: f64, view: f64, step: f64) -> Vec<Point2<f64>> {
    let half = 0.5 * alpha;
    let n = (2.0 * view / step).round() as usize;
    (0..=n)
        // Half a step off the corners (their phase is random in a scan).
        .map(|i| -view + step * (i as f64 + 0.5))
        .map(|s: f64| {
            let a = s.abs();
            let h = if a > outer || a < 0.5 * b {
                -t
            } else {
                (-t + c + (a - 0.5 * b) / half.tan()).min(0.0)
            };
            Point2::new(s, h)
        })
        .collect()
}

#[test]
fn y_joint_with_plate_edges_and_table_in_view_is_a_groove() {
    // The joint of issue 15: 20 mm, 60°, b = 2, c = 1.5, both outer plate
    // edges and the table in view.
    let (t, alpha, b, c) = (20.0, 60f64.to_radians(), 2.0, 1.5);
    let pts = y_joint(t, alpha, b, c, 45.0, 60.0, 0.1);
    let j = classify_profile(&pts, &GrooveParams::default()).unwrap();
    let m = j.groove().cloned().expect("a groove");
    assert_eq!(m.class, JointClass::SingleV);
    let w = b + 2.0 * (t - c) * (0.5 * alpha).tan();
    // Noise-free and sampled off the corners: exact (README figure).
    assert!((m.top_width - w).abs() < 1e-6);
    assert!((m.depth - (t - c)).abs() < 1e-6);
    assert!((m.root_gap - b).abs() < 1e-6, "gap {}", m.root_gap);
    assert!((m.root_face.unwrap() - c).abs() < 1e-6, "face {:?}", m.root_face);
    assert!((m.thickness.unwrap() - t).abs() < 1e-6);
    assert!((m.included_angle - alpha).abs().to_degrees() < 1e-6);
}

#[test]
fn a_small_v_sampled_finely_is_measured() {
    // A 2 mm wide, 90° V sampled every 0.01 mm.
    let pts = y_joint(5.0, 90f64.to_radians(), 0.0, 4.0, 1e9, 10.0, 0.01);
    let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
    assert!((m.top_width - 2.0).abs() < 0.01, "width {}", m.top_width);
    assert!((m.depth - 1.0).abs() < 0.01, "depth {}", m.depth);
}

/// A 90° V (20 mm wide, 10 mm deep, tops at z = 0) along a seam bent in
/// the plate plane: a circle of `radius` about the base z axis, scanned at
/// `snaps` positions `spacing` mm apart along it by a laser plane turned
/// `tilt` from the seam's normal plane. Cloud, laser plane (camera frame)
/// and camera poses.
fn curved_v_scan(radius: f64, snaps: usize, spacing: f64, tilt: f64) -> (PointCloud, Plane, Vec<Isometry3<f64>>) {
    use nalgebra::{Matrix3, Rotation3, UnitQuaternion};
    let depth_at = |r: f64| {
        let u = (r - radius).abs();
        if u < 10.0 { -10.0 + u } else { 0.0 }
    };
    let mut cloud = PointCloud::default();
    let mut poses = Vec::new();
    for k in 0..snaps {
        let theta = (k as f64 - 0.5 * (snaps - 1) as f64) * spacing / radius;
        let (radial, tangent) = (
            Vector3::new(theta.cos(), theta.sin(), 0.0),
            Vector3::new(-theta.sin(), theta.cos(), 0.0),
        );
        let d = radial * tilt.cos() + tangent * tilt.sin();
        let z_cam = -Vector3::z();
        let y_cam = z_cam.cross(&d);
        let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[d, y_cam, z_cam]));
        let seam = Point3::from(radial * radius);
        let pose = Isometry3::from_parts(
            (seam.coords + Vector3::z() * 300.0).into(),
            UnitQuaternion::from_rotation_matrix(&rot),
        );
        for i in 0..=600 {
            let u = -30.0 + 0.1 * (i as f64 + 0.37);
            let q = seam + d * u;
            let base = Point3::new(q.x, q.y, depth_at(q.coords.xy().norm()));
            cloud.points.push(ScanPoint {
                base,
                camera: pose.inverse_transform_point(&base),
                snap: k,
                column: i as f64,
            });
        }
        poses.push(pose);
    }
    cloud.dropouts = vec![0; snaps];
    let plane = Plane::from_point_normal(&Point3::new(0.0, 0.0, 300.0), &Vector3::y()).unwrap();
    (cloud, plane, poses)
}

/// The worst |error| over the profiles of a `curved_v_scan` (a 20 mm wide,
/// 10 mm deep 90° V around the z axis): top width (mm), depth (mm),
/// included angle (°) and the seam tangent's angle to the circle's (°).
fn worst_bend_errors(report: &SeamReport) -> (f64, f64, f64, f64) {
    let mut worst = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (p, j) in report.seam.iter().zip(&report.profiles) {
        let m = j.as_ref().unwrap().groove().unwrap();
        let theta = p.root.coords.xy().y.atan2(p.root.coords.xy().x);
        let true_tangent = Vector3::new(-theta.sin(), theta.cos(), 0.0);
        worst.0 = worst.0.max((m.top_width - 20.0).abs());
        worst.1 = worst.1.max((m.depth - 10.0).abs());
        worst.2 = worst.2.max((m.included_angle.to_degrees() - 90.0).abs());
        worst.3 = worst.3.max(p.tangent.dot(&true_tangent).min(1.0).acos().to_degrees());
    }
    worst
}

#[test]
fn a_seam_bent_to_a_50_mm_radius_is_measured_in_its_local_cross_sections() {
    // 21 snaps over 50 mm of arc (±29° of turn), the laser 5° off normal.
    let (cloud, plane, poses) = curved_v_scan(50.0, 21, 2.5, 5f64.to_radians());
    let report = measure_scan(&cloud, &plane, &poses, &GrooveParams::default()).unwrap();
    assert_eq!(report.seam.len(), 21);
    let worst = worst_bend_errors(&report);
    for p in &report.seam {
        assert!(!p.off_seam, "snap {} off the seam", p.snap);
        assert!((p.smoothed_root.coords.xy().norm() - 50.0).abs() < 0.01);
    }
    eprintln!(
        "50 mm radius seam: worst width error {:.4} mm, depth {:.4} mm, included angle {:.4}°, tangent {:.4}°",
        worst.0, worst.1, worst.2, worst.3
    );
    // The straight seam's targets: width and depth ±0.1 mm, angles ±0.2°.
    assert!(
        worst.0 < 0.05 && worst.1 < 0.05 && worst.2 < 0.1 && worst.3 < 0.2,
        "{worst:?}"
    );
}

#[test]
fn a_short_scan_of_a_bend_is_cut_along_its_local_tangents() {
    // Three or four snaps 15 mm apart on a 100 mm bend: too few roots for
    // their scatter to judge the bow by; the top edges' bows agree with
    // the roots', so the seam is taken for curved. Taken for straight (as
    // before), the end snaps' sections were the chord's, 8.6° (3 snaps)
    // off their tangents.
    for snaps in [3, 4] {
        let (cloud, plane, poses) = curved_v_scan(100.0, snaps, 15.0, 5f64.to_radians());
        let report = measure_scan(&cloud, &plane, &poses, &GrooveParams::default()).unwrap();
        assert_eq!(report.seam.len(), snaps);
        let worst = worst_bend_errors(&report);
        eprintln!(
            "{snaps} snaps on a 100 mm bend: worst width error {:.4} mm, depth {:.4} mm, included angle {:.4}°, tangent {:.4}°",
            worst.0, worst.1, worst.2, worst.3
        );
        assert!(
            worst.0 < 0.05 && worst.1 < 0.05 && worst.2 < 0.1 && worst.3 < 0.2,
            "{snaps} snaps: {worst:?}"
        );
    }
}

#[test]
fn bad_settings_are_refused_by_name_not_by_a_panic() {
    let cases = [
        GrooveParams {
            min_segment_points: 0,
            ..Default::default()
        },
        GrooveParams {
            line_threshold_mm: f64::NAN,
            ..Default::default()
        },
        GrooveParams {
            fillet_angle_range: (2.0, 1.0),
            ..Default::default()
        },
    ];
    for p in cases {
        for r in [
            measure_profile(&v_profile(), &p).err(),
            measure_fillet(&v_profile(), &p).err(),
            classify_profile(&v_profile(), &p).err(),
        ] {
            assert!(matches!(r, Some(GrooveError::InvalidParameter { .. })), "{r:?}");
        }
    }
}

/// `end_hole_steps` (round 12) below 1 or not finite is refused by its name.
#[test]
fn end_hole_steps_below_one_or_nan_is_refused_by_name() {
    for v in [0.5, f64::NAN, f64::INFINITY] {
        let p = GrooveParams {
            end_hole_steps: v,
            ..Default::default()
        };
        let r = measure_profile(&v_profile(), &p).err();
        assert!(
            matches!(
                r,
                Some(GrooveError::InvalidParameter {
                    name: "end_hole_steps",
                    ..
                })
            ),
            "{v}: {r:?}"
        );
    }
    let p = GrooveParams {
        end_hole_steps: 1.0,
        ..Default::default()
    };
    assert!(p.validate().is_ok());
}

/// A U (`j` false) or J (its right face square) 20 mm thick on a table
/// (h = −20 beyond |s| = 35), walls at `beta` from the plate normal, arcs
/// of radius `r` whose lowest points lie on the 1.5 mm root face's top at
/// the 2 mm gap's edges, filled flat `fill` mm below the tops (the arcs
/// under the fill), sampled every 0.05 mm over ±45 mm.
fn filled_u_or_j(j: bool, beta: f64, r: f64, fill: f64) -> Vec<Point2<f64>> {
    let (t, c, b) = (20.0, 1.5, 2.0);
    let xf = 0.5 * b;
    let (ax, ay) = (xf + r * beta.cos(), c + r - r * beta.sin());
    let edge = ax + (t - ay) * beta.tan();
    // Height above the underside at distance `a` from the centre line.
    let rounded = |a: f64| {
        if a >= edge {
            t
        } else if a >= ax {
            ay + (a - ax) / beta.tan()
        } else if a >= xf {
            c + r - (r * r - (a - xf).powi(2)).sqrt()
        } else {
            0.0
        }
    };
    (0..1800)
        .map(|k| -45.025 + 0.05 * k as f64)
        .map(|s: f64| {
            let square = j && s > 0.0;
            let (h, inside) = match (s.abs() > 35.0, square) {
                (true, _) => (0.0, false),
                (false, true) => (if s >= xf { t } else { 0.0 }, s < xf),
                (false, false) => (rounded(s.abs()), s.abs() < edge),
            };
            let h = if inside { h.max(t - fill) } else { h };
            Point2::new(s, h - t)
        })
        .collect()
}

#[test]
fn a_filled_u_or_j_is_told_from_a_v_or_bevel_by_where_its_walls_pass_the_underside() {
    let p = GrooveParams::default();
    // Walls at 14° (a J's wall within `flat_angle`, 10°, of its square
    // face is taken for a square face when seen).
    let beta = 14f64.to_radians();
    // Arcs (R 6, tangent 4.5 mm above the root face) under a fill 8.5 mm
    // above it: the walls' lines pass the underside ~10.6 mm (U) and ~6.3
    // mm (J, from the square face) apart, more than a root gap.
    for (j, class) in [(false, JointClass::U), (true, JointClass::J)] {
        let m = measure_profile(&filled_u_or_j(j, beta, 6.0, 10.0), &p).unwrap_or_else(|e| panic!("J {j}: {e}"));
        assert_eq!(m.class, class, "J {j}");
        assert!(m.fill_surface().is_some());
        // The root is under the fill: no depth, area or radius.
        assert_eq!(m.value(GrooveParameter::Depth), None);
        assert_eq!(m.value(GrooveParameter::Area), None);
        assert_eq!(m.bottom_radius, None);
        assert!((m.thickness.unwrap() - 20.0).abs() < 1e-6);
        assert!(
            (m.left_bevel - beta).abs().to_degrees() < 0.05,
            "β {}",
            m.left_bevel.to_degrees()
        );
    }
    // A V with flanks as steep (14°) reaching its 2 mm gap at the
    // underside, filled as high: a V.
    let v: Vec<Point2<f64>> = (0..1800)
        .map(|k| -45.025 + 0.05 * k as f64)
        .map(|s: f64| {
            let a = s.abs();
            let h = if a > 35.0 {
                -20.0
            } else {
                (-20.0 + (a - 1.0).max(0.0) / beta.tan()).clamp(-10.0, 0.0)
            };
            Point2::new(s, h)
        })
        .collect();
    let m = measure_profile(&v, &p).unwrap();
    assert_eq!(m.class, JointClass::SingleV);
    assert!(m.fill_surface().is_some());
}
