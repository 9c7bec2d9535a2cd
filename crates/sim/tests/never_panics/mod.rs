//! No argument values make the public functions panic (issue #17): any
//! render, joint, scene and session settings (each field in turn NaN,
//! infinite, zero, negative or huge); cameras from 0 × 0 pixels up; boards
//! of no squares.

use nalgebra::{Isometry3, Point2, Point3, Vector3};
use proptest::prelude::*;
use weldscan_camera::{Camera, Distortion, Intrinsics};
use weldscan_sim::*;
use weldscan_testkit::{wild, wild_pose_axis_angle};

/// A camera of at most 24 × 24 pixels (fields not validated).
fn camera() -> impl Strategy<Value = Camera> {
    ((0usize..24, 0usize..24), prop::option::of(wild())).prop_map(|((w, h), odd)| Camera {
        intrinsics: Intrinsics {
            fx: odd.unwrap_or(30.0),
            fy: 30.0,
            cx: 0.5 * w as f64,
            cy: 0.5 * h as f64,
            skew: 0.0,
        },
        distortion: Distortion::default(),
        image_size: (w, h),
    })
}

/// The defaults with up to two fields set to odd values.
fn board_params() -> impl Strategy<Value = BoardParams> {
    prop::collection::vec((0usize..8, wild(), 0usize..40), 0..3).prop_map(|changes| {
        let mut p = BoardParams::default();
        for (field, v, n) in changes {
            match field {
                0 => p.supersample = n,
                1 => p.white = v,
                2 => p.background = v,
                3 => p.vignetting = v,
                4 => p.blur_px = v,
                5 => p.noise = v,
                _ => {}
            }
        }
        p
    })
}

fn stripe_params() -> impl Strategy<Value = StripeParams> {
    prop::collection::vec((0usize..9, wild(), 0u32..20), 0..3).prop_map(|changes| {
        let mut p = StripeParams::default();
        for (field, v, n) in changes {
            match field {
                0 => p.beam_sigma_mm = v,
                1 => p.peak = v,
                2 => p.reflectance = v,
                3 => p.ambient = v,
                4 => p.noise = v,
                5 => p.glint = v,
                6 => p.glint_width = v,
                7 => p.bits = n,
                _ => {}
            }
        }
        p
    })
}

fn target() -> impl Strategy<Value = BoardTarget> {
    (0usize..6, 0usize..6, wild(), wild(), any::<bool>()).prop_map(|(cols, rows, square_mm, margin_mm, real)| {
        if real {
            BoardTarget::board_2019()
        } else {
            BoardTarget {
                cols,
                rows,
                square_mm,
                margin_mm,
            }
        }
    })
}

/// A rig with a small camera looking at the laser plane of the 2019 rig.
fn rig(camera: Camera) -> Rig {
    Rig {
        camera,
        ..Rig::rig_2019()
    }
}

fn spec() -> impl Strategy<Value = JointSpec> {
    (
        prop::sample::select(vec![
            JointKind::SingleV,
            JointKind::SingleBevel,
            JointKind::DoubleV,
            JointKind::U,
            JointKind::Fillet,
        ]),
        prop::collection::vec((0usize..10, wild()), 0..3),
    )
        .prop_map(|(kind, changes)| {
            let mut s = JointSpec {
                kind,
                ..JointSpec::v_groove()
            };
            for (field, v) in changes {
                match field {
                    0 => s.left_bevel = v,
                    1 => s.right_bevel = v,
                    2 => s.root_gap = v,
                    3 => s.root_face = v,
                    4 => s.thickness = v,
                    5 => s.misalignment = v,
                    6 => s.plate_width = v,
                    7 => s.length = v,
                    8 => s.u_radius = v,
                    _ => {}
                }
            }
            s
        })
}

fn session_params() -> impl Strategy<Value = SessionParams> {
    (
        1usize..4,
        board_params(),
        stripe_params(),
        prop::collection::vec((0usize..8, wild()), 0..3),
    )
        .prop_map(|(count, board, stripe, changes)| {
            let mut p = SessionParams {
                count,
                board,
                stripe,
                ..SessionParams::default()
            };
            for (field, v) in changes {
                match field {
                    0 => p.spread.max_tilt = v,
                    1 => p.distance_mm = v,
                    2 => p.step_mm = v,
                    3 => p.aim.0 = v,
                    4 => p.tilt = v,
                    5 => p.count = 0,
                    _ => {}
                }
            }
            p
        })
}

fn pose() -> impl Strategy<Value = Isometry3<f64>> {
    prop_oneof![
        3 => ((-0.3..0.3f64), 200.0..800.0f64).prop_map(|(a, z)| Isometry3::new(Vector3::new(-80.0, -50.0, z), Vector3::new(a, 0.0, 0.0))),
        1 => wild_pose_axis_angle(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn boards_never_panic(camera in camera(), target in target(), pose in pose(), params in board_params(), (w, h) in (0usize..24, 0usize..24), blob in wild(), (x, y) in (wild(), wild())) {
        let _ = (target.albedo(x, y), target.vertices(), target.corners());
        if let Ok(rays) = ray_table(&camera) {
            let _ = render_board(&camera, &rays, &target, &pose, &params);
            let _ = render_board(&camera, &rays[..rays.len() / 2], &target, &pose, &params);
        }
        let _ = render_decoy(w, h, Decoy::Blank, &params);
        let _ = render_decoy(w, h, Decoy::BlurredNoise { blob_px: blob }, &params);
    }

    #[test]
    fn joints_and_stripes_never_panic(spec in spec(), camera in camera(), params in stripe_params(), size in wild(), (pose, height) in (pose(), wild())) {
        let _ = table(size);
        let r = rig(camera);
        let _ = look_down(&r, height);
        let Ok((mesh, _truth)) = build_joint(&spec) else { return Ok(()) };
        let Ok(scene) = Scene::new(mesh) else { return Ok(()) };
        let _ = scene.cast(&Point3::new(0.0, 0.0, 500.0), &Vector3::new(0.0, 0.0, -1.0), size);
        if let Ok(image) = render_stripe(&scene, &r, &pose, &params) {
            let _ = image.to_u8();
        }
    }

    #[test]
    fn iso_joints_and_workpieces_never_panic(
        class in prop::sample::select(IsoClass::ALL.to_vec()),
        seed in any::<u64>(),
        changes in prop::collection::vec((0usize..8, wild()), 0..3),
        (chord, length, radius, s) in (wild(), wild(), wild(), wild()),
        planned in prop::collection::vec((wild(), wild()).prop_map(|(x, y)| Point2::new(x, y)), 0..5),
        (level, crown) in (wild(), wild()),
    ) {
        let _ = IsoJoint::random(class, &JointRanges::default(), seed);
        let mut joint = IsoJoint::nominal(class);
        for (field, v) in changes {
            match field {
                0 => joint.thickness = v,
                1 => joint.bevels.0 = v,
                2 => joint.root_gap = v,
                3 => joint.root_face = v,
                4 => joint.radius = v,
                5 => joint.misalignment = v,
                6 => joint.plate_widths.1 = v,
                _ => {}
            }
        }
        let _ = (joint.validate(), joint.face_angles(), joint.section(chord));
        let seam = if radius.is_finite() && radius.abs() < 1.0 { SeamPath::Straight { length } } else { SeamPath::Bent { radius, length } };
        let Ok(mut w) = Workpiece::new(joint, seam) else { return Ok(()) };
        let _ = (w.truth_at(s), w.section().clone());
        let _ = w.fill_to(level, crown, None);
        let _ = w.deposit(&planned, &DepositionParams::default());
        let _ = w.mesh();
        let scene_params = SceneParams { length_mm: length, ..SceneParams::default() };
        let _ = random_workpiece(class, &scene_params, seed);
    }

    #[test]
    fn sessions_never_panic(camera in camera(), spec in spec(), params in session_params(), target in target()) {
        let r = rig(camera);
        let _ = scan_session(&r, &spec, &params);
        let _ = calibration_session(&r, &target, &params);
    }
}
