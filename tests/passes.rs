//! Pass planning on simulated scans: the measured seam's sections planned
//! against the plan of the joint's exact geometry.

use weldscan::groove::{GrooveParams, assemble, measure_scan};
use weldscan::laser::LaserSensor;
use weldscan::passes::{IdealJoint, PassParams, SectionParams, plan_seam, plan_section, seam_sections};
use weldscan::sim::{JointSpec, Rig, SessionParams, scan_session};

use crate::common::sim_profiles;

#[test]
fn a_scanned_v_groove_is_planned_like_its_exact_section() {
    let rig = Rig::rig_2019();
    let spec = JointSpec::v_groove();
    let session = scan_session(
        &rig,
        &spec,
        &SessionParams {
            count: 6,
            seed: 5,
            distance_mm: 560.0,
            ..Default::default()
        },
    )
    .unwrap();
    let profiles = sim_profiles(&session.snaps);
    let poses: Vec<_> = session.snaps.iter().map(|x| x.base_from_flange).collect();
    let sensor = LaserSensor::new(rig.camera, rig.laser_plane);
    let cloud = assemble(&sensor, &rig.flange_from_camera, &poses, &profiles).unwrap();
    let cams: Vec<_> = poses.iter().map(|p| p * rig.flange_from_camera).collect();
    let report = measure_scan(&cloud, &rig.laser_plane, &cams, &GrooveParams::default()).unwrap();
    let sections = seam_sections(&cloud, &report, &SectionParams::default()).unwrap();
    assert!(sections.len() >= 5, "{} sections", sections.len());
    let params = PassParams::default();
    let seam = plan_seam(&sections, &params).unwrap();
    let truth = session.truth;
    let exact = IdealJoint::V {
        thickness: spec.thickness,
        angle: spec.left_bevel + spec.right_bevel,
        gap: 0.0,
        root_face: 0.0,
    };
    let ideal = plan_section(&exact.sections().unwrap()[0].section, &params).unwrap();
    let p = &seam.plan;
    eprintln!(
        "scanned V: groove {:.2} mm² (true {:.2}), cap {:.2}, planned {:.2}, {} passes (exact section: {})",
        p.groove_area_mm2,
        truth.area,
        p.cap_area_mm2,
        p.planned_area_mm2,
        p.passes(),
        ideal.passes()
    );
    assert!((p.groove_area_mm2 / truth.area - 1.0).abs() < 0.01);
    assert!((p.planned_area_mm2 / (p.groove_area_mm2 + p.cap_area_mm2) - 1.0).abs() < 0.01);
    assert!(p.passes().abs_diff(ideal.passes()) <= 1);
    // The root bead aims at the measured root at every section.
    for (st, s) in seam.stations[0][0].iter().zip(&sections) {
        assert!(
            (st.target_base - s.origin).norm() < 0.5,
            "snap {}: {:?} vs {:?}",
            st.snap,
            st.target_base,
            s.origin
        );
    }
}
