//! Property and analytic tests of weldscan-kinematics.

mod never_panics;

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Isometry3, Matrix3, Vector3};
use proptest::prelude::*;
use weldscan_kinematics::*;

fn vec3(range: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

fn rotation() -> impl Strategy<Value = nalgebra::Rotation3<f64>> {
    // Uniform enough: rotation vectors of angle up to π.
    (vec3(1.0), 0.0..PI).prop_filter_map("zero axis", |(v, angle)| {
        (v.norm() > 1e-3).then(|| exp_so3(&(v.normalize() * angle)))
    })
}

fn pose() -> impl Strategy<Value = Isometry3<f64>> {
    (rotation(), vec3(1000.0)).prop_map(|(r, t)| Isometry3::from_parts(t.into(), quaternion_from_rotation(&r)))
}

proptest! {
    #[test]
    fn rpy_round_trip_away_from_gimbal_lock(roll in -3.1..3.1f64, pitch in -1.55..1.55f64, yaw in -3.1..3.1f64) {
        let r = Rpy { roll, pitch, yaw };
        let back = Rpy::from_rotation(&r.to_rotation());
        prop_assert!((back.roll - roll).abs() < 1e-12);
        prop_assert!((back.pitch - pitch).abs() < 1e-12);
        prop_assert!((back.yaw - yaw).abs() < 1e-12);
    }

    #[test]
    fn abc_round_trip_and_matrix(a in -3.1..3.1f64, b in -1.55..1.55f64, c in -3.1..3.1f64) {
        let abc = KukaAbc { a, b, c };
        let r = abc.to_rotation();
        let expected = rot_z(a) * rot_y(b) * rot_x(c);
        prop_assert!((r.matrix() - expected.matrix()).norm() < 1e-14);
        let back = KukaAbc::from_rotation(&r);
        prop_assert!((back.a - a).abs() < 1e-12 && (back.b - b).abs() < 1e-12 && (back.c - c).abs() < 1e-12);
    }

    #[test]
    fn euler_matrix_round_trip_everywhere(r in rotation()) {
        // Any rotation, gimbal lock included, comes back as the same matrix.
        let back = KukaAbc::from_rotation(&r).to_rotation();
        prop_assert!(geodesic_angle(&back, &r) < 1e-9);
    }

    #[test]
    fn exp_log_round_trip(axis in vec3(1.0), angle in 0.0..PI) {
        prop_assume!(axis.norm() > 1e-3);
        let w = axis.normalize() * angle;
        let back = log_so3(&exp_so3(&w));
        prop_assert!((back - w).norm() < 1e-9 * (1.0 + 1.0 / (PI - angle).max(1e-6)).min(1e3), "{back} vs {w}");
    }

    #[test]
    fn log_exp_round_trip(r in rotation()) {
        let back = exp_so3(&log_so3(&r));
        prop_assert!((back.matrix() - r.matrix()).norm() < 1e-13);
    }

    #[test]
    fn quaternion_round_trip(r in rotation()) {
        let q = quaternion_from_rotation(&r);
        prop_assert!(q.w >= 0.0);
        prop_assert!((q.norm() - 1.0).abs() < 1e-15);
        prop_assert!((rotation_from_quaternion(&q).matrix() - r.matrix()).norm() < 1e-14);
    }

    #[test]
    fn rotation_metrics(a in rotation(), b in rotation(), c in rotation(), g in rotation()) {
        let (qa, qb) = (quaternion_from_rotation(&a), quaternion_from_rotation(&b));
        // identity
        prop_assert!(geodesic_angle(&a, &a) < 1e-7);
        prop_assert!(quaternion_distance(&qa, &qa) < 1e-15);
        // symmetry
        prop_assert!((geodesic_angle(&a, &b) - geodesic_angle(&b, &a)).abs() < 1e-12);
        prop_assert!((quaternion_distance(&qa, &qb) - quaternion_distance(&qb, &qa)).abs() < 1e-15);
        // sign independence of the quaternion metric
        let neg = nalgebra::UnitQuaternion::new_unchecked(-qb.into_inner());
        prop_assert!((quaternion_distance(&qa, &neg) - quaternion_distance(&qa, &qb)).abs() < 1e-15);
        // range
        let d = quaternion_distance(&qa, &qb);
        prop_assert!((0.0..=1.0).contains(&d));
        let theta = geodesic_angle(&a, &b);
        prop_assert!((0.0..=PI).contains(&theta));
        // documented relation d = 1 - cos(θ/2)
        prop_assert!((d - (1.0 - (0.5 * theta).cos())).abs() < 1e-12);
        // left and right invariance
        prop_assert!((geodesic_angle(&(g * a), &(g * b)) - theta).abs() < 1e-9);
        prop_assert!((geodesic_angle(&(a * g), &(b * g)) - theta).abs() < 1e-9);
        let qg = quaternion_from_rotation(&g);
        prop_assert!((quaternion_distance(&(qg * qa), &(qg * qb)) - d).abs() < 1e-12);
        // triangle inequality of the geodesic angle
        prop_assert!(geodesic_angle(&a, &c) <= geodesic_angle(&a, &b) + geodesic_angle(&b, &c) + 1e-9);
    }

    #[test]
    fn interpolation_ends_and_midpoint(p0 in pose(), p1 in pose()) {
        let start = interpolate_pose(&p0, &p1, 0.0).unwrap();
        let end = interpolate_pose(&p0, &p1, 1.0).unwrap();
        prop_assert!((start.to_homogeneous() - p0.to_homogeneous()).norm() < 1e-9);
        prop_assert!((end.to_homogeneous() - p1.to_homogeneous()).norm() < 1e-9);
        let r0 = p0.rotation.to_rotation_matrix();
        let r1 = p1.rotation.to_rotation_matrix();
        let mid = interpolate_pose(&p0, &p1, 0.5).unwrap().rotation.to_rotation_matrix();
        let total = geodesic_angle(&r0, &r1);
        prop_assume!(total < PI - 1e-6);
        prop_assert!((geodesic_angle(&r0, &mid) - 0.5 * total).abs() < 1e-9);
        prop_assert!((geodesic_angle(&mid, &r1) - 0.5 * total).abs() < 1e-9);
    }

    #[test]
    fn pose_inverse_and_composition(a_from_b in pose(), b_from_c in pose(), p in vec3(500.0)) {
        let a_from_c = a_from_b * b_from_c;
        let p_c = nalgebra::Point3::from(p);
        prop_assert!((a_from_c * p_c - a_from_b * (b_from_c * p_c)).norm() < 1e-9);
        let identity = a_from_c.inverse() * a_from_c;
        prop_assert!(identity.translation.vector.norm() < 1e-9 && identity.rotation.angle() < 1e-7);
        let m = pose_from_matrix(&a_from_c.to_homogeneous(), ROTATION_TOLERANCE).unwrap();
        prop_assert!((m.to_homogeneous() - a_from_c.to_homogeneous()).norm() < 1e-9);
    }

    #[test]
    fn fk_is_the_product_of_link_transforms(q in proptest::array::uniform6(-3.0..3.0f64), modified in any::<bool>()) {
        let convention = if modified { DhConvention::Modified } else { DhConvention::Standard };
        let joints = vec![
            DhJoint::revolute(260.0, -FRAC_PI_2, 675.0).with_sign_offset(-1.0, 0.1),
            DhJoint::revolute(680.0, 0.0, 0.0),
            DhJoint::prismatic(35.0, FRAC_PI_2, 0.3).with_sign_offset(1.0, 20.0),
            DhJoint::revolute(0.0, -FRAC_PI_2, 670.0).with_sign_offset(-1.0, 0.0),
            DhJoint::revolute(0.0, FRAC_PI_2, 0.0),
            DhJoint::revolute(0.0, 0.0, 158.0).with_sign_offset(-1.0, PI),
        ];
        let base = Isometry3::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.1, 0.0, 0.2));
        let tool = Isometry3::new(Vector3::new(0.0, 0.0, 250.0), Vector3::new(0.0, 0.3, 0.0));
        let chain = DhChain::new(convention, joints.clone(), base, tool).unwrap();
        // Reference: 4x4 matrices built directly from the textbook formulas.
        let mut m = base.to_homogeneous();
        for (j, &v) in joints.iter().zip(&q) {
            let (theta, d) = match j.kind {
                JointKind::Revolute => (j.theta + j.sign * v + j.offset, j.d),
                JointKind::Prismatic => (j.theta, j.d + j.sign * v + j.offset),
            };
            let rz = rot_z(theta).to_homogeneous();
            let rx = rot_x(j.alpha).to_homogeneous();
            let tz = nalgebra::Translation3::new(0.0, 0.0, d).to_homogeneous();
            let tx = nalgebra::Translation3::new(j.a, 0.0, 0.0).to_homogeneous();
            m *= match convention {
                DhConvention::Standard => rz * tz * tx * rx,
                DhConvention::Modified => rx * tx * rz * tz,
            };
        }
        let flange = chain.base_from_flange(&q).unwrap();
        prop_assert!((flange.to_homogeneous() - m).abs().max() < 1e-9);
        let links = chain.base_from_links(&q).unwrap();
        prop_assert_eq!(links.len(), 7);
        prop_assert!((links[6].to_homogeneous() - m).abs().max() < 1e-9);
        let tcp = chain.base_from_tcp(&q).unwrap();
        prop_assert!((tcp.to_homogeneous() - m * tool.to_homogeneous()).abs().max() < 1e-9);
    }
}

#[test]
fn log_near_pi_is_accurate() {
    for eps in [0.0, 1e-12, 1e-8, 1e-4] {
        for axis in [Vector3::x(), Vector3::new(1.0, -2.0, 0.5).normalize(), Vector3::z()] {
            let w = axis * (PI - eps);
            let back = log_so3(&exp_so3(&w));
            // At θ = π exactly the sign of the axis is free.
            let err = (back - w).norm().min((back + w).norm());
            assert!(err < 1e-7, "eps {eps}: {back} vs {w}");
            if eps > 0.0 {
                assert!((back - w).norm() < 1e-7, "sign lost at eps {eps}");
            }
        }
    }
}

#[test]
fn exp_log_near_zero() {
    let w = Vector3::new(1e-10, -2e-10, 3e-11);
    assert!((log_so3(&exp_so3(&w)) - w).norm() < 1e-24);
    assert_eq!(log_so3(&nalgebra::Rotation3::identity()), Vector3::zeros());
}

#[test]
fn bad_matrices_are_typed_errors() {
    let scaled = Matrix3::identity() * 1.1;
    assert!(matches!(
        rotation_from_matrix(&scaled, ROTATION_TOLERANCE),
        Err(KinematicsError::NotARotation { .. })
    ));
    let mut nan = Matrix3::identity();
    nan[(1, 2)] = f64::NAN;
    assert!(matches!(
        rotation_from_matrix(&nan, ROTATION_TOLERANCE),
        Err(KinematicsError::NonFinite { .. })
    ));
    let mut m = nalgebra::Matrix4::identity();
    m[(3, 0)] = 0.5;
    assert!(matches!(
        pose_from_matrix(&m, ROTATION_TOLERANCE),
        Err(KinematicsError::NotHomogeneous { .. })
    ));
    assert!(interpolate_pose(&Isometry3::identity(), &Isometry3::identity(), f64::NAN).is_err());
}

#[test]
fn chain_rejects_bad_joint_values() {
    let robot = KukaKr16_2::nominal();
    let chain = robot.chain();
    assert_eq!(
        chain.base_from_flange(&[0.0; 5]),
        Err(KinematicsError::JointCount { expected: 6, got: 5 })
    );
    assert!(matches!(
        robot.base_from_flange(&[0.0, 1.0, 0.0, 0.0, 0.0, 0.0]),
        Err(KinematicsError::JointLimit { joint: 1, .. })
    ));
    assert!(matches!(
        robot.base_from_flange(&[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]),
        Err(KinematicsError::NonFinite { .. })
    ));
    assert_eq!(
        DhChain::new(
            DhConvention::Standard,
            vec![],
            Isometry3::identity(),
            Isometry3::identity()
        ),
        Err(KinematicsError::EmptyChain)
    );
    let bad = DhJoint::revolute(1.0, 0.0, 0.0).with_limits(1.0, -1.0);
    assert!(matches!(
        DhChain::new(
            DhConvention::Standard,
            vec![bad],
            Isometry3::identity(),
            Isometry3::identity()
        ),
        Err(KinematicsError::InvalidLimits { joint: 0, .. })
    ));
}

#[test]
fn tool_offset_moves_the_tcp_along_flange_z() {
    let tool = Isometry3::translation(0.0, 0.0, 100.0);
    let robot = KukaKr16_2::new(Kr16Dimensions::default(), tool).unwrap();
    let q = [0.0, -FRAC_PI_2, FRAC_PI_2, 0.0, 0.0, 0.0];
    let flange = robot.base_from_flange(&q).unwrap();
    let tcp = robot.base_from_tcp(&q).unwrap();
    let along = flange.rotation * Vector3::z() * 100.0;
    assert!((tcp.translation.vector - flange.translation.vector - along).norm() < 1e-12);
}
