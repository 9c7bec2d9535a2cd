//! Groove measurement of simulated scans (V, single bevel, U, double V,
//! fillet) against their exact geometry.

use nalgebra::Isometry3;
use weldscan::groove::{GrooveParameter, GrooveParams, JointClass, PointCloud, SeamReport, measure_scan};
use weldscan::sim::{JointSpec, Rig, ScanSession, SessionParams, scan_session};

use crate::common::sim_cloud;

/// A simulated scan measured with the true calibration: stripe images
/// rendered, profiles extracted as a real sensor would, assembled into the
/// base frame and measured snap by snap.
struct SimScan {
    session: ScanSession,
    cloud: PointCloud,
    cams: Vec<Isometry3<f64>>,
    report: SeamReport,
}

fn simulated_scan(rig: &Rig, spec: &JointSpec, params: &SessionParams) -> SimScan {
    let session = scan_session(rig, spec, params).unwrap();
    let (cloud, cams) = sim_cloud(rig, &session.snaps);
    let cloud = cloud.unwrap();
    let report = measure_scan(&cloud, &rig.laser_plane, &cams, &GrooveParams::default()).unwrap();
    SimScan {
        session,
        cloud,
        cams,
        report,
    }
}

#[test]
fn simulated_v_groove_is_measured_within_the_targets() {
    let rig = Rig::rig_2019();
    let spec = JointSpec {
        root_gap: 0.0,
        ..JointSpec::v_groove()
    };
    let SimScan {
        session,
        cloud,
        cams,
        report,
    } = simulated_scan(
        &rig,
        &spec,
        &SessionParams {
            count: 6,
            seed: 3,
            distance_mm: 560.0,
            ..Default::default()
        },
    );
    let t = session.truth;
    let stat = |p: GrooveParameter| report.stats[&p].median;
    // Stats hold angles in degrees (JSON units).
    let (w, d, bl, br, a, th) = (
        stat(GrooveParameter::TopWidth),
        stat(GrooveParameter::Depth),
        stat(GrooveParameter::LeftBevel).to_radians(),
        stat(GrooveParameter::RightBevel).to_radians(),
        stat(GrooveParameter::Area),
        stat(GrooveParameter::Thickness),
    );
    eprintln!(
        "simulated V: width {w:.3} (true {:.3}), depth {d:.3} ({:.3}), bevels {:.3}° {:.3}° ({:.1}°), area {a:.2} ({:.2}), thickness {th:.3} ({:.3})",
        t.top_width,
        t.depth,
        bl.to_degrees(),
        br.to_degrees(),
        t.bevels.0.to_degrees(),
        t.area,
        t.thickness
    );
    assert!(report.profiles.iter().all(|p| p.is_ok()));
    assert!(
        (w - t.top_width).abs() < 0.05 && (d - t.depth).abs() < 0.05,
        "width {w} depth {d}"
    );
    assert!((bl - t.bevels.0).abs().to_degrees() < 0.1 && (br - t.bevels.1).abs().to_degrees() < 0.1);
    assert!((a / t.area - 1.0).abs() < 0.01, "area {a}");
    assert!((th - t.thickness).abs() < 0.05, "thickness {th}");
    let up = cams[0].rotation * -nalgebra::Vector3::z();
    let pm = weldscan::groove::measure_planes(&cloud, &up, &weldscan::groove::PlaneMethodParams::default()).unwrap();
    eprintln!(
        "simulated V, plane method: width {:.3}, bevels {:.3}° {:.3}°, thickness {:?}",
        pm.top_width,
        pm.bevels.0.to_degrees(),
        pm.bevels.1.to_degrees(),
        pm.thickness
    );
    assert!((pm.top_width - t.top_width).abs() < 0.05);
    assert!((pm.bevels.0 - t.bevels.0).abs().to_degrees() < 0.1 && (pm.bevels.1 - t.bevels.1).abs().to_degrees() < 0.1);
    assert!((pm.thickness.unwrap() - t.thickness).abs() < 0.05);
    // The cloud against the exact mesh, from a start 1 mm and 1° off.
    let (mesh, _) = weldscan::sim::build_joint(&spec).unwrap();
    let pts: Vec<_> = cloud
        .points
        .iter()
        .map(|p| p.base)
        .filter(|p| p.z > session.base_from_workpiece.translation.vector.z + 0.5)
        .collect();
    let start = session.base_from_workpiece
        * nalgebra::Isometry3::new(
            nalgebra::Vector3::new(1.0, 0.0, 0.5),
            nalgebra::Vector3::new(0.0, 0.017, 0.0),
        );
    let cad = weldscan::groove::compare_with_mesh(&pts, &mesh.vertices, &mesh.triangles, &start, &Default::default())
        .unwrap();
    let moved = (cad.base_from_mesh.translation.vector - session.base_from_workpiece.translation.vector).norm();
    eprintln!(
        "simulated V against its mesh: {} points, mean {:.4} mm, RMS {:.4} mm, pose off by {moved:.3} mm",
        cad.used, cad.mean_mm, cad.rms_mm
    );
    assert!(cad.rms_mm < 0.02 && cad.used > pts.len() * 9 / 10);
}

/// Per joint kind, against the targets (width, depth, misalignment
/// and root gap within 0.05 mm, angles within 0.1°, area within 1 %), for
/// what the classifier handles; the single bevel's top width and root gap
/// are known to half a column (its square face is not seen: see
/// `single_bevel_square_edge_over_column_phases`).
#[test]
fn simulated_joint_kinds() {
    use weldscan::sim::JointKind;
    let rig = Rig::rig_2019();
    let base = JointSpec::v_groove();
    let cases = [
        (
            "V 30°",
            JointSpec {
                left_bevel: 30f64.to_radians(),
                right_bevel: 30f64.to_radians(),
                ..base
            },
        ),
        (
            "V with 0.8 mm hi-lo",
            JointSpec {
                misalignment: 0.8,
                ..base
            },
        ),
        (
            "single bevel, 1 mm gap",
            JointSpec {
                kind: JointKind::SingleBevel,
                root_gap: 1.0,
                ..base
            },
        ),
        (
            "U, 25° walls, 5 mm radius, 2 mm root face",
            JointSpec {
                kind: JointKind::U,
                left_bevel: 25f64.to_radians(),
                right_bevel: 25f64.to_radians(),
                root_face: 2.0,
                u_radius: 5.0,
                ..base
            },
        ),
        (
            "double V, 2 mm root face",
            JointSpec {
                kind: JointKind::DoubleV,
                root_face: 2.0,
                ..base
            },
        ),
    ];
    for (name, spec) in cases {
        let SimScan {
            session: s,
            report: rep,
            ..
        } = simulated_scan(
            &rig,
            &spec,
            &SessionParams {
                count: 3,
                distance_mm: 560.0,
                ..Default::default()
            },
        );
        let t = s.truth;
        for m in rep.profiles.iter().map(|p| p.as_ref().unwrap().groove().unwrap()) {
            eprintln!(
                "{name}: {:?} width {:.3}/{:.3} depth {:.3}/{:.3} bevels {:.3}/{:.3}° {:.3}/{:.3}° hi-lo {:.3}/{:.3} gap {:.3}/{:.3} area {:.2}/{:.2} radius {:?}",
                m.class,
                m.top_width,
                t.top_width,
                m.depth,
                t.depth,
                m.left_bevel.to_degrees(),
                t.bevels.0.to_degrees(),
                m.right_bevel.to_degrees(),
                t.bevels.1.to_degrees(),
                m.misalignment,
                t.misalignment,
                m.root_gap,
                t.root_gap,
                m.area,
                t.top_area,
                m.bottom_radius
            );
            let class = match spec.kind {
                JointKind::SingleBevel => JointClass::SingleBevel,
                JointKind::U => JointClass::U,
                _ => JointClass::SingleV,
            };
            assert_eq!(m.class, class, "{name} class");
            if spec.kind == JointKind::U {
                let r = m.bottom_radius.unwrap();
                assert!((r - spec.u_radius).abs() < 0.05, "{name} radius {r}");
            }
            assert!((m.depth - t.depth).abs() < 0.1, "{name} depth");
            assert!(
                (m.left_bevel - t.bevels.0).abs().to_degrees() < 0.1,
                "{name} left bevel"
            );
            assert!(
                (m.right_bevel - t.bevels.1).abs().to_degrees() < 0.1,
                "{name} right bevel"
            );
            assert!((m.misalignment - t.misalignment).abs() < 0.05, "{name} hi-lo");
            assert!((m.depth - t.depth).abs() < 0.05, "{name} depth");
            if spec.kind == JointKind::SingleBevel {
                // The square face is not seen from above: its top edge lies
                // between two columns and is put midway (see the phase test
                // below), so width and gap are known to half a column.
                let half = 0.5 * column_spacing(m) + 0.02;
                assert!((m.top_width - t.top_width).abs() < half, "{name} width");
                assert!((m.root_gap - t.root_gap).abs() < half, "{name} root gap");
            } else {
                assert!((m.root_gap - t.root_gap).abs() < 0.05, "{name} root gap");
                assert!((m.top_width - t.top_width).abs() < 0.05, "{name} width");
                assert!((m.area / t.top_area - 1.0).abs() < 0.01, "{name} area");
            }
        }
    }
}

/// Median distance between neighbouring points of the largest (flat)
/// piece: the column spacing on the part (mm).
fn column_spacing(m: &weldscan::groove::GrooveMeasurement) -> f64 {
    let piece = m.segments.iter().max_by_key(|s| s.points.len()).unwrap();
    let mut d: Vec<f64> = piece.points.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    weldscan::geometry::median(&mut d).unwrap()
}

#[test]
fn single_bevel_square_edge_over_column_phases() {
    // The square face's top edge falls anywhere between two columns; over
    // shifts of the part across the stripe by fractions of a column the
    // midway estimate is unbiased, each profile within half a column.
    use weldscan::sim::JointKind;
    let rig = Rig::rig_2019();
    let spec = JointSpec {
        kind: JointKind::SingleBevel,
        root_gap: 1.0,
        ..JointSpec::v_groove()
    };
    let (mut widths, mut gaps, mut half) = (Vec::new(), Vec::new(), 0.0f64);
    for k in 0..6 {
        let SimScan {
            session: s,
            report: rep,
            ..
        } = simulated_scan(
            &rig,
            &spec,
            &SessionParams {
                count: 2,
                seed: 11 + k,
                distance_mm: 560.0,
                aim: (0.031 * k as f64, 0.0),
                ..Default::default()
            },
        );
        for j in &rep.profiles {
            let m = j.as_ref().unwrap().groove().unwrap();
            assert_eq!(m.class, JointClass::SingleBevel);
            half = half.max(0.5 * column_spacing(m));
            widths.push(m.top_width - s.truth.top_width);
            gaps.push(m.root_gap - s.truth.root_gap);
            assert!((m.depth - s.truth.depth).abs() < 0.05, "depth {}", m.depth);
        }
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
    eprintln!(
        "single bevel over 6 column phases: width error mean {:+.3} RMS {:.3} mm, gap error mean {:+.3} RMS {:.3} mm (half a column {half:.3} mm)",
        mean(&widths),
        rms(&widths),
        mean(&gaps),
        rms(&gaps)
    );
    assert!(widths.iter().chain(&gaps).all(|e| e.abs() < half + 0.02));
    assert!(mean(&widths).abs() < 0.05 && mean(&gaps).abs() < 0.05);
    assert!(rms(&widths) < 0.07 && rms(&gaps) < 0.07);
}

#[test]
fn simulated_fillet_corner_scanned_from_the_side() {
    use weldscan::sim::JointKind;
    // A T-joint: 15 mm flange, 10 mm web; the sensor rolled 45° about the
    // seam, aimed at the web's left foot.
    let rig = Rig::rig_2019();
    let spec = JointSpec {
        kind: JointKind::Fillet,
        root_gap: 10.0,
        ..JointSpec::v_groove()
    };
    let t = weldscan::sim::build_joint(&spec).unwrap().1;
    let corner = t.left_edge;
    let SimScan {
        session: s,
        report: rep,
        ..
    } = simulated_scan(
        &rig,
        &spec,
        &SessionParams {
            count: 4,
            seed: 5,
            distance_mm: 640.0,
            aim: (corner.x, corner.y),
            tilt: -45f64.to_radians(),
            ..Default::default()
        },
    );
    // The corner line and the bisector in the base frame.
    let wp = s.base_from_workpiece;
    let axis = wp.rotation * nalgebra::Vector3::y();
    let on_corner = wp * nalgebra::Point3::new(corner.x, 0.0, corner.y);
    let true_bisector = wp.rotation * nalgebra::Vector3::new(-1.0, 0.0, 1.0).normalize();
    assert_eq!(rep.seam.len(), 4, "{:?}", rep.profiles);
    for (p, j) in rep.seam.iter().zip(&rep.profiles) {
        let f = j.as_ref().unwrap().fillet().expect("a fillet corner");
        let d = p.root - on_corner;
        let off = (d - axis * d.dot(&axis)).norm();
        let bis = p.bisector.dot(&true_bisector).min(1.0).acos().to_degrees();
        eprintln!(
            "fillet snap {}: corner {off:.4} mm off the true corner line, included {:.3}° (true 90), bisector {bis:.3}° off (se corner {:.4} mm, angle {:.3}°)",
            p.snap,
            f.included_angle.to_degrees(),
            f.corner_standard_error,
            f.included_angle_standard_error.to_degrees()
        );
        assert!(off < 0.05, "corner {off} mm off");
        assert!((f.included_angle.to_degrees() - 90.0).abs() < 0.1);
        assert!(bis < 0.1, "bisector {bis}° off");
    }
    // The seam runs along the corner line (either sense).
    let off = rep.seam[0].tangent.dot(&axis).abs().min(1.0).acos().to_degrees();
    assert!(off < 0.1, "tangent {off}° off");
}
