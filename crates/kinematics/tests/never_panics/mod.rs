//! No argument values make the public functions panic (issue #17): NaN,
//! infinite, zero and huge angles, lengths and matrix entries; wrong joint
//! counts; any DH chain and IK settings.

use nalgebra::{Isometry3, Matrix3, Matrix4, Vector3};
use proptest::prelude::*;
use weldscan_kinematics::*;
use weldscan_testkit::{wild, wild_pose_quaternion as wild_pose};

fn matrix3() -> impl Strategy<Value = Matrix3<f64>> {
    prop_oneof![
        prop::collection::vec(wild(), 9).prop_map(|v| Matrix3::from_column_slice(&v)),
        // near rotations, small noise
        ((-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64), -1e-5..1e-5f64)
            .prop_map(|((a, b, c), e)| rot_z(a).matrix() * rot_y(b).matrix() * rot_x(c).matrix() + Matrix3::repeat(e)),
    ]
}

fn joint() -> impl Strategy<Value = DhJoint> {
    (
        any::<bool>(),
        wild(),
        wild(),
        wild(),
        prop::option::of((wild(), wild(), wild(), wild())),
    )
        .prop_map(|(revolute, a, alpha, d, extra)| {
            let j = if revolute {
                DhJoint::revolute(a, alpha, d)
            } else {
                DhJoint::prismatic(a, alpha, d)
            };
            match extra {
                Some((sign, offset, min, max)) => j.with_sign_offset(sign, offset).with_limits(min, max),
                None => j,
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn rotations_never_panic(m in matrix3(), tolerance in wild(), angles in (wild(), wild(), wild()), q in (wild(), wild(), wild(), wild())) {
        let r = rotation_from_matrix(&m, tolerance);
        if let Ok(r) = &r {
            let _ = (Rpy::from_rotation(r), KukaAbc::from_rotation(r), log_so3(r), rotation_angle(r));
            let _ = quaternion_from_rotation(r);
        }
        let _ = (rot_x(angles.0), rot_y(angles.1), rot_z(angles.2));
        let v = Vector3::new(angles.0, angles.1, angles.2);
        let _ = (hat(&v), vee(&m), exp_so3(&v));
        let abc = KukaAbc::from_degrees(angles.0, angles.1, angles.2);
        let _ = (abc.to_rotation(), abc.to_degrees());
        let rpy = Rpy { roll: angles.0, pitch: angles.1, yaw: angles.2 };
        let _ = rpy.to_rotation();
        if let Ok(u) = unit_quaternion(q.0, q.1, q.2, q.3) {
            let _ = rotation_from_quaternion(&u);
            let _ = quaternion_distance(&u, &u);
        }
        let mut h = Matrix4::identity();
        h.fixed_view_mut::<3, 3>(0, 0).copy_from(&m);
        h[(0, 3)] = angles.0;
        h[(3, 0)] = angles.1;
        let _ = pose_from_matrix(&h, tolerance);
        let _ = pose_from_parts(&m, &v, tolerance);
    }

    /// Procrustes on a finite matrix (a NaN one is for the callers to
    /// reject: it is not a rotation up to noise).
    #[test]
    fn nearest_rotation_never_panics(m in prop::collection::vec(-1e6..1e6f64, 9)) {
        let r = nearest_rotation(&Matrix3::from_column_slice(&m));
        let _ = geodesic_angle(&r, &r);
    }

    #[test]
    fn interpolation_never_panics(a in wild_pose(), b in wild_pose(), t in wild()) {
        let _ = interpolate_pose(&a, &b, t);
    }

    #[test]
    fn chains_never_panic(
        modified in any::<bool>(),
        joints in prop::collection::vec(joint(), 0..4),
        base in wild_pose(),
        tool in wild_pose(),
        q in prop::collection::vec(wild(), 0..5),
        target in wild_pose(),
        (pos_tol, rot_tol, iterations) in (wild(), wild(), 0usize..30),
        which in 0usize..6,
    ) {
        let convention = if modified { DhConvention::Modified } else { DhConvention::Standard };
        for j in &joints {
            let _ = j.transform(q.first().copied().unwrap_or(0.0), convention);
        }
        let Ok(chain) = DhChain::new(convention, joints, base, Isometry3::identity()) else { return Ok(()) };
        let chain = chain.with_tool(tool);
        let _ = (chain.check_joints(&q), chain.base_from_flange(&q), chain.base_from_tcp(&q));
        if let Ok(frames) = chain.base_from_links(&q) {
            let _ = joint_axis(&frames, which, convention);
        }
        let params = IkParams { position_tolerance: pos_tol, rotation_tolerance: rot_tol, max_iterations: iterations };
        let _ = chain.inverse_kinematics(&target, &q, &params);
    }

    #[test]
    fn the_kr16_never_panics(
        dims in prop::collection::vec(wild(), 6),
        tool in wild_pose(),
        q in prop::collection::vec(wild(), 6),
    ) {
        let d = Kr16Dimensions {
            base_height: dims[0],
            shoulder_offset: dims[1],
            upper_arm: dims[2],
            elbow_offset: dims[3],
            forearm: dims[4],
            wrist_to_flange: dims[5],
        };
        let q: [f64; 6] = q.try_into().unwrap();
        if let Ok(robot) = KukaKr16_2::new(d, tool) {
            let _ = (robot.base_from_flange(&q), robot.base_from_tcp(&q));
        }
        let nominal = KukaKr16_2::nominal();
        let _ = (nominal.base_from_flange(&q), nominal.base_from_tcp(&q));
    }
}
