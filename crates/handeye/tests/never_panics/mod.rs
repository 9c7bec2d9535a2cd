//! No argument values make the public functions panic (issue #17): poses
//! with NaN, infinite or huge entries and unnormalised quaternions; lists
//! of different lengths; view indices past the lists; any settings.

use nalgebra::{Isometry3, Point2, Rotation3, Vector3};
use proptest::prelude::*;
use weldscan_camera::{Camera, Distortion, Intrinsics, PlanarView};
use weldscan_handeye::*;
use weldscan_testkit::{wild, wild_pose_quaternion};

/// A pose: an ordinary one, or one with any entries (quaternion not
/// normalised).
fn pose() -> impl Strategy<Value = Isometry3<f64>> {
    prop_oneof![
        3 => (prop::collection::vec(-500.0..500.0f64, 3), prop::collection::vec(-3.0..3.0f64, 3))
            .prop_map(|(t, r)| Isometry3::new(Vector3::new(t[0], t[1], t[2]), Vector3::new(r[0], r[1], r[2]))),
        1 => wild_pose_quaternion(),
    ]
}

fn poses() -> impl Strategy<Value = Vec<Isometry3<f64>>> {
    prop::collection::vec(pose(), 0..6)
}

fn views() -> impl Strategy<Value = Vec<PlanarView>> {
    prop::collection::vec(
        prop::collection::vec((wild(), wild(), 0.0..640.0f64, 0.0..480.0f64), 0..5).prop_map(|c| PlanarView {
            object: c.iter().map(|&(x, y, _, _)| Point2::new(x, y)).collect(),
            image: c.iter().map(|&(_, _, u, v)| Point2::new(u, v)).collect(),
        }),
        0..6,
    )
}

fn camera() -> Camera {
    Camera::new(
        Intrinsics {
            fx: 800.0,
            fy: 800.0,
            cx: 319.5,
            cy: 239.5,
            skew: 0.0,
        },
        Distortion::default(),
        (640, 480),
    )
    .unwrap()
}

fn params() -> impl Strategy<Value = HandEyeParams> {
    (
        prop::sample::select(vec![
            Method::ParkMartin,
            Method::TsaiLenz,
            Method::Daniilidis,
            Method::Andreff,
        ]),
        prop::sample::select(vec![
            Refinement::None,
            Refinement::AxXb,
            Refinement::AxZb,
            Refinement::Reprojection,
        ]),
        prop::collection::vec(wild(), 5),
        0usize..40,
        any::<u64>(),
        prop::option::of(pose()),
        any::<bool>(),
    )
        .prop_map(|(method, refinement, v, iterations, seed, board_turn, ordinary)| {
            let mut p = HandEyeParams {
                method,
                refinement,
                iterations,
                seed,
                board_turn,
                ..Default::default()
            };
            if !ordinary {
                p.min_pair_angle = v[0];
                p.max_pair_angle = v[1];
                p.origin_threshold_mm = v[2];
                p.rotation_threshold = v[3];
                p.rotation_weight_mm = v[4];
            }
            p
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn calibration_never_panics(a in poses(), b in poses(), params in params(), corners in views(), with_corners in any::<bool>()) {
        let cam = camera();
        let reprojection = with_corners.then_some((&cam, corners.as_slice()));
        let _ = calibrate_hand_eye(&a, &b, &params, reprojection);
        // One robot pose per camera pose (the common case), any corners.
        let b2: Vec<Isometry3<f64>> = a.iter().zip(b.iter().cycle()).map(|(ai, bi)| ai * bi).collect();
        if !b.is_empty() {
            let _ = calibrate_hand_eye(&a, &b2, &params, reprojection);
        }
    }

    #[test]
    fn solvers_never_panic(
        a in poses(),
        b in poses(),
        views in prop::collection::vec(0usize..8, 0..6),
        (min_angle, max_angle) in (wild(), wild()),
        rx in prop::collection::vec(wild(), 3),
        weight in wild(),
        corners in views(),
        (x, z) in (pose(), pose()),
    ) {
        let (motions, _) = motion_pairs(&a, &b, &views, min_angle, max_angle);
        for method in [Method::ParkMartin, Method::TsaiLenz, Method::Daniilidis, Method::Andreff] {
            let _ = solve(&motions, method);
        }
        let _ = conditioning(&motions);
        let _ = solve_translation(&motions, &Rotation3::new(Vector3::new(rx[0], rx[1], rx[2])));
        let _ = refine_ax_xb(&x, &motions, weight);
        let _ = refine_ax_zb(&x, &z, &a, &b, weight);
        let cam = camera();
        let _ = refine_reprojection(&x, &z, &cam, &a, &corners);
        for (pose, view) in a.iter().zip(&corners) {
            let _ = chain_reprojection_error(&x, &z, &cam, pose, view);
        }
    }

    #[test]
    fn helpers_never_panic(cols in 0usize..12, rows in 0usize..12, square in wild(), turned in any::<bool>(), corners in views(), params in params()) {
        let _ = board_half_turn(cols, rows, square);
        for v in &corners {
            let _ = turn_view(v, turned, &params);
        }
    }
}
