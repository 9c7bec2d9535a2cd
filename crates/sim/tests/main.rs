//! Tests of the renderer against the analytic model.

use nalgebra::{Isometry3, Point2, Point3, Vector3};
use weldscan_camera::{DetectParams, GrayImage, detect_checkerboard};
use weldscan_mesh::MeshError;
use weldscan_sim::*;

mod iso_joints;
mod never_panics;

fn v_scene() -> (Scene, GrooveTruth) {
    let (mut mesh, truth) = build_joint(&JointSpec::v_groove()).unwrap();
    mesh.append(&table(500.0).unwrap());
    (Scene::new(mesh).unwrap(), truth)
}

#[test]
fn stripe_truth_is_exact_on_the_mesh_and_in_the_image() {
    let (scene, _) = v_scene();
    let rig = Rig::rig_2019();
    let pose = look_down(&rig, 560.0);
    let params = StripeParams {
        noise: 0.0,
        ambient: 0.0,
        peak: 60000.0,
        bits: 16,
        ..Default::default()
    };
    let img = render_stripe(&scene, &rig, &pose, &params).unwrap();
    let eye = pose * Point3::origin();
    let (mut worst_mesh, mut worst_row, mut worst_cog) = (0.0f64, 0.0f64, 0.0f64);
    let mut seen = 0;
    for (u, t) in img.truth.iter().enumerate() {
        let Some(t) = t else { continue };
        seen += 1;
        // on the laser plane and where the camera ray meets the mesh
        assert!(rig.laser_plane.signed_distance(&t.point_camera).abs() < 1e-9);
        let d = t.point_world - eye;
        let hit = scene.cast(&eye, &d.normalize(), d.norm() + 10.0).unwrap();
        worst_mesh = worst_mesh.max((hit.t - d.norm()).abs());
        // the row is the projection of the point
        let p = rig.camera.project(&t.point_camera).unwrap();
        worst_row = worst_row.max((p.x - u as f64).abs()).max((p.y - t.row).abs());
        // the rendered (noise-free) column's centre of gravity is the row
        let (mut s, mut sv) = (0.0, 0.0);
        for v in 0..img.height {
            let i = img.data[v * img.width + u] as f64;
            s += i;
            sv += i * v as f64;
        }
        if t.sigma_px < 4.0 && t.row > 20.0 && t.row < img.height as f64 - 20.0 {
            worst_cog = worst_cog.max((sv / s - t.row).abs());
        }
    }
    eprintln!(
        "{seen} columns: mesh {worst_mesh:.2e} mm, projection {worst_row:.2e} px, rendered COG {worst_cog:.4} px"
    );
    assert!(seen > 1500);
    assert!(worst_mesh < 1e-9, "{worst_mesh}");
    assert!(worst_row < 1e-6, "{worst_row}");
    assert!(worst_cog < 0.01, "{worst_cog}");
}

#[test]
fn the_groove_hides_part_of_the_stripe_from_a_tilted_view() {
    // A camera tilted 40° about the seam sees one flank only partly: some
    // columns that the straight view sees are occluded.
    let (scene, _) = v_scene();
    let rig = Rig::rig_2019();
    let straight = look_down(&rig, 560.0);
    let tilt = Isometry3::rotation(Vector3::new(0.0, 0.7, 0.0));
    let a = render_stripe(&scene, &rig, &straight, &StripeParams::default()).unwrap();
    let b = render_stripe(&scene, &rig, &(tilt * straight), &StripeParams::default()).unwrap();
    let (na, nb) = (a.truth.iter().flatten().count(), b.truth.iter().flatten().count());
    assert!(na > 0 && nb > 0 && nb != na);
}

#[test]
fn same_seed_same_bytes() {
    let (scene, _) = v_scene();
    let rig = Rig::rig_2019();
    let pose = look_down(&rig, 560.0);
    let p = StripeParams {
        seed: 7,
        ..Default::default()
    };
    assert_eq!(
        render_stripe(&scene, &rig, &pose, &p).unwrap(),
        render_stripe(&scene, &rig, &pose, &p).unwrap()
    );
    let q = StripeParams {
        seed: 8,
        ..Default::default()
    };
    assert_ne!(
        render_stripe(&scene, &rig, &pose, &p).unwrap().data,
        render_stripe(&scene, &rig, &pose, &q).unwrap().data
    );
}

#[test]
fn rendered_boards_are_detected_at_their_true_corners() {
    let rig = Rig::rig_2019();
    let rays = ray_table(&rig.camera).unwrap();
    // the ray table is the inverse of the projection
    for &(u, v) in &[(0usize, 0usize), (1024, 544), (2047, 1087)] {
        let [x, y] = rays[v * 2048 + u];
        let p = rig.camera.project(&Point3::new(x, y, 1.0)).unwrap();
        assert!((p - Point2::new(u as f64, v as f64)).norm() < 1e-6);
    }
    let target = BoardTarget::board_2019();
    let measure = |params: BoardParams| -> f64 {
        let mut sq = Vec::new();
        for (k, (a, b)) in [(0.3, 0.2), (-0.25, 0.1), (0.1, -0.3)].iter().enumerate() {
            let r = weldscan_kinematics::exp_so3(&Vector3::new(*a, *b, 0.05));
            let t = Vector3::new(0.0, 0.0, 600.0) - r * Vector3::new(90.0, 50.0, 0.0);
            let pose = Isometry3::from_parts(t.into(), weldscan_kinematics::quaternion_from_rotation(&r));
            let params = BoardParams {
                seed: k as u64,
                ..params
            };
            let img = render_board(&rig.camera, &rays, &target, &pose, &params).unwrap();
            let gray = GrayImage::new(&img.data, img.width, img.height, img.width).unwrap();
            let found = detect_checkerboard(&gray, &DetectParams::new(10, 6)).unwrap();
            let direct: f64 = found
                .corners
                .iter()
                .zip(&img.corners)
                .map(|(a, b)| (a - b).norm())
                .sum();
            let turned: f64 = found
                .turned_180()
                .iter()
                .zip(&img.corners)
                .map(|(a, b)| (a - b).norm())
                .sum();
            let corners = if direct <= turned {
                found.corners.clone()
            } else {
                found.turned_180()
            };
            sq.extend(corners.iter().zip(&img.corners).map(|(a, b)| (a - b).norm_squared()));
        }
        (sq.iter().sum::<f64>() / sq.len() as f64).sqrt()
    };
    // With the lens blur of the recording (the default) and without.
    let (rms, sharp) = (
        measure(BoardParams::default()),
        measure(BoardParams {
            blur_px: 0.0,
            ..Default::default()
        }),
    );
    eprintln!(
        "rendered boards (distortion, vignetting, 1.6 px blur, 2 DN noise): detector RMS {rms:.4} px; unblurred {sharp:.4} px"
    );
    // The camera issue's target for rendered boards.
    assert!(rms <= 0.05, "{rms}");
}

#[test]
fn bad_input_is_a_typed_error_or_an_empty_result() {
    assert!(matches!(
        Scene::new(Mesh {
            vertices: vec![],
            triangles: vec![]
        }),
        Err(SimError::Mesh(MeshError::NoTriangles))
    ));
    let nan = Mesh {
        vertices: vec![Point3::new(f64::NAN, 0.0, 0.0); 3],
        triangles: vec![[0, 1, 2]],
    };
    assert!(matches!(
        Scene::new(nan),
        Err(SimError::Mesh(MeshError::NonFiniteVertex { index: 0 }))
    ));
    let bad_index = Mesh {
        vertices: vec![Point3::origin(); 3],
        triangles: vec![[0, 1, 5]],
    };
    assert!(matches!(
        bad_index.validate(),
        Err(MeshError::IndexOutOfRange { vertex: 5, .. })
    ));
    let mut spec = JointSpec::v_groove();
    spec.thickness = -1.0;
    assert!(matches!(
        build_joint(&spec),
        Err(SimError::InvalidParameter { name: "thickness", .. })
    ));
    // a camera looking away from everything sees no stripe
    let (scene, _) = v_scene();
    let rig = Rig::rig_2019();
    let away = look_down(&rig, 560.0) * Isometry3::rotation(Vector3::new(std::f64::consts::PI, 0.0, 0.0));
    let img = render_stripe(&scene, &rig, &away, &StripeParams::default()).unwrap();
    assert_eq!(img.truth.iter().flatten().count(), 0);
    // a laser plane through the camera centre cannot triangulate
    let mut degenerate = rig;
    degenerate.laser_plane.distance = 0.0;
    degenerate.laser_origin = Point3::origin();
    assert!(matches!(
        render_stripe(&scene, &degenerate, &look_down(&rig, 560.0), &StripeParams::default()),
        Err(SimError::DegenerateRig { .. })
    ));
}

#[test]
fn every_joint_kind_builds_and_its_area_is_exact_for_v_grooves() {
    for kind in [
        JointKind::SingleV,
        JointKind::SingleBevel,
        JointKind::DoubleV,
        JointKind::U,
        JointKind::Fillet,
    ] {
        let spec = JointSpec {
            kind,
            root_gap: 2.0,
            root_face: 1.5,
            misalignment: 0.5,
            ..JointSpec::v_groove()
        };
        let (mesh, truth) = build_joint(&spec).unwrap();
        mesh.validate().unwrap();
        assert!(truth.top_width > 0.0, "{kind:?}");
    }
    // single V, 30° bevels, 2 mm gap, 1.5 mm root face, 12 mm plates
    let spec = JointSpec {
        left_bevel: 30f64.to_radians(),
        right_bevel: 30f64.to_radians(),
        root_gap: 2.0,
        root_face: 1.5,
        thickness: 12.0,
        ..JointSpec::v_groove()
    };
    let (_, t) = build_joint(&spec).unwrap();
    let h = 12.0 - 1.5;
    let top = 2.0 + 2.0 * h * 30f64.to_radians().tan();
    assert!((t.top_width - top).abs() < 1e-12);
    let area = 2.0 * 12.0 + h * h * 30f64.to_radians().tan();
    assert!((t.area - area).abs() < 1e-9, "{} vs {area}", t.area);
    assert!((t.depth - h).abs() < 1e-12);
}

#[test]
fn background_noise_has_the_requested_sigma() {
    let (scene, _) = v_scene();
    let rig = Rig::rig_2019();
    let away = look_down(&rig, 560.0) * Isometry3::rotation(Vector3::new(std::f64::consts::PI, 0.0, 0.0));
    let p = StripeParams {
        noise: 3.0,
        ambient: 50.0,
        bits: 16,
        ..Default::default()
    };
    let img = render_stripe(&scene, &rig, &away, &p).unwrap();
    let n = img.data.len() as f64;
    let mean = img.data.iter().map(|&v| v as f64).sum::<f64>() / n;
    let sd = (img.data.iter().map(|&v| (v as f64 - mean).powi(2)).sum::<f64>() / n).sqrt();
    // rounding to integers adds 1/12 DN² of variance
    let expected = (9.0f64 + 1.0 / 12.0).sqrt();
    assert!(
        (mean - 50.0).abs() < 0.05 && (sd / expected - 1.0).abs() < 0.02,
        "mean {mean}, sd {sd}"
    );
}

#[test]
fn calibration_views_spread_over_the_image_for_any_board_and_distance() {
    // Boards of the session sweep (both parities, 15–30 mm squares) and the
    // 2019 board nearer and farther: every view has its corners inside the
    // image, and the corners of all views together reach the image's
    // corners and sides.
    let rig = Rig::rig_2019();
    let (w, h) = (2048.0, 1088.0);
    for (cols, rows, square, distance) in [
        (9, 6, 20.0, 600.0),
        (8, 5, 15.0, 560.0),
        (10, 6, 30.0, 900.0),
        (9, 6, 25.0, 750.0),
        (10, 6, 20.0, 650.0),
    ] {
        let target = BoardTarget {
            cols,
            rows,
            square_mm: square,
            margin_mm: square,
        };
        let params = SessionParams {
            count: 9,
            seed: 3,
            distance_mm: distance,
            ..Default::default()
        };
        let poses = calibration_poses(&rig, &target, &params).unwrap();
        let (mut lo, mut hi) = (Point2::new(w, h), Point2::new(0.0, 0.0));
        let mut far = 0.0f64;
        for (_, _, camera_from_board) in &poses.views {
            for j in 0..rows {
                for i in 0..cols {
                    let p = Point3::new(i as f64 * square, j as f64 * square, 0.0);
                    let c = rig.camera.project(&(camera_from_board * p)).unwrap();
                    assert!(c.x > 0.0 && c.y > 0.0 && c.x < w - 1.0 && c.y < h - 1.0, "{c}");
                    lo = lo.inf(&c);
                    hi = hi.sup(&c);
                    far = far.max(((c.x - 1023.5) / 1024.0).hypot((c.y - 543.5) / 544.0));
                }
            }
        }
        let tilts: Vec<f64> = poses.views.iter().map(|v| v.2.rotation.angle().to_degrees()).collect();
        eprintln!(
            "{cols}x{rows} {square} mm at {distance} mm: corners over u {:.0}..{:.0}, v {:.0}..{:.0}, farthest at {far:.2} of the half-diagonal; tilts {tilts:.1?}",
            lo.x, hi.x, lo.y, hi.y
        );
        assert!(lo.x < 0.15 * w && hi.x > 0.85 * w, "u {}..{}", lo.x, hi.x);
        assert!(far > 0.8, "{far}");
    }
    // Rendered: the laser line lies on the board in every view.
    let target = BoardTarget {
        cols: 8,
        rows: 5,
        square_mm: 15.0,
        margin_mm: 15.0,
    };
    let params = SessionParams {
        count: 9,
        seed: 3,
        distance_mm: 560.0,
        board: BoardParams {
            supersample: 1,
            ..Default::default()
        },
        ..Default::default()
    };
    let s = calibration_session(&rig, &target, &params).unwrap();
    for v in &s.views {
        let on = v.stripe.iter().flatten().count();
        assert!(on > 100, "stripe on {on} columns");
    }
}

#[test]
fn view_spread_params_out_of_range_are_named() {
    let rig = Rig::rig_2019();
    for (spread, name) in [
        (
            ViewSpread {
                max_tilt: 0.0,
                ..Default::default()
            },
            "max_tilt",
        ),
        (
            ViewSpread {
                coverage: f64::NAN,
                ..Default::default()
            },
            "coverage",
        ),
        (
            ViewSpread {
                margin: 0.3,
                ..Default::default()
            },
            "margin",
        ),
        (
            ViewSpread {
                stripe_inset: Some(0.5),
                ..Default::default()
            },
            "stripe_inset",
        ),
    ] {
        let params = SessionParams {
            count: 3,
            spread,
            ..Default::default()
        };
        match calibration_session(&rig, &BoardTarget::board_2019(), &params) {
            Err(SimError::InvalidParameter { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
    // The 2019 laser line leaves the image below 490 mm: with the line
    // required on the board that is an error, without it views are made.
    let near = SessionParams {
        count: 3,
        distance_mm: 420.0,
        ..Default::default()
    };
    assert!(matches!(
        calibration_session(&rig, &BoardTarget::board_2019(), &near),
        Err(SimError::InvalidParameter {
            name: "distance_mm",
            ..
        })
    ));
    let camera_only = SessionParams {
        spread: ViewSpread {
            stripe_inset: None,
            ..Default::default()
        },
        ..near
    };
    assert_eq!(
        calibration_session(&rig, &BoardTarget::board_2019(), &camera_only)
            .unwrap()
            .views
            .len(),
        3
    );
    // A board larger than the image at that distance is an error, not a hang.
    let big = BoardTarget {
        cols: 10,
        rows: 6,
        square_mm: 60.0,
        margin_mm: 20.0,
    };
    let params = SessionParams {
        count: 3,
        ..Default::default()
    };
    assert!(matches!(
        calibration_session(&rig, &big, &params),
        Err(SimError::InvalidParameter {
            name: "distance_mm",
            ..
        })
    ));
}
