//! Analytic and bad-input tests of weldscan-laser.

mod never_panics;

use nalgebra::{Isometry3, Point2, Point3, Vector3};
use proptest::prelude::*;
use weldscan_camera::{Camera, Distortion, Intrinsics};
use weldscan_geometry::Plane;
use weldscan_laser::*;

fn camera() -> Camera {
    Camera::new(
        Intrinsics {
            fx: 3026.0,
            fy: 3030.0,
            cx: 1038.0,
            cy: 569.0,
            skew: 0.0,
        },
        Distortion {
            k1: -0.047,
            k2: 0.37,
            ..Default::default()
        },
        (2048, 1088),
    )
    .unwrap()
}

fn laser() -> Plane {
    Plane::from_point_normal(&Point3::new(0.0, 0.0, 678.0), &Vector3::new(0.007, 0.916, 0.401)).unwrap()
}

/// The stripe a board at `pose` shows: per column, the row where the board
/// point lies on the laser plane (bisection on the exact model).
fn stripe(cam: &Camera, plane: &Plane, pose: &Isometry3<f64>) -> Vec<Point2<f64>> {
    let n = pose.rotation * Vector3::z();
    let d = n.dot(&pose.translation.vector);
    (0..2048)
        .step_by(4)
        .filter_map(|u| {
            let f = |v: f64| {
                let xy = cam.undistort_normalized(&Point2::new(u as f64, v)).ok()?;
                let ray = Vector3::new(xy.x, xy.y, 1.0);
                Some(plane.signed_distance(&Point3::from(ray * (d / n.dot(&ray)))))
            };
            let (mut lo, mut hi) = (0.0f64, 1087.0f64);
            let (flo, fhi) = (f(lo)?, f(hi)?);
            if flo.signum() == fhi.signum() {
                return None;
            }
            for _ in 0..60 {
                let m = 0.5 * (lo + hi);
                if f(m)?.signum() == flo.signum() { lo = m } else { hi = m }
            }
            Some(Point2::new(u as f64, 0.5 * (lo + hi)))
        })
        .collect()
}

fn board_pose(a: f64, b: f64) -> Isometry3<f64> {
    let r = weldscan_kinematics::exp_so3(&Vector3::new(a, b, 0.02));
    let t = Vector3::new(0.0, 40.0, 600.0) - r * Vector3::new(90.0, 50.0, 0.0);
    Isometry3::from_parts(t.into(), weldscan_kinematics::quaternion_from_rotation(&r))
}

#[test]
fn exact_stripes_give_the_exact_plane() {
    let (cam, truth) = (camera(), laser());
    let views: Vec<LaserView> = [(0.2, 0.1), (-0.25, 0.05), (0.1, -0.3), (-0.1, 0.25)]
        .iter()
        .map(|&(a, b)| {
            let pose = board_pose(a, b);
            LaserView {
                stripe: stripe(&cam, &truth, &pose),
                camera_from_board: pose,
            }
        })
        .collect();
    let params = PlaneCalibrationParams::for_checkerboard(10, 6, 20.0);
    let cal = calibrate_plane(&cam, &views, &params).unwrap();
    let angle = cal.plane.normal.dot(&truth.normal).min(1.0).acos().to_degrees();
    assert!(angle < 1e-6, "{angle}°");
    assert!((cal.plane.distance - truth.distance).abs() < 1e-6);
    assert!(
        cal.views
            .iter()
            .all(|v| v.used && v.held_out_mean_abs_residual_mm < 1e-6)
    );
}

#[test]
fn fast_path_agrees_with_the_exact_path_to_1_um() {
    let sensor = LaserSensor::new(camera(), laser());
    let fast = ProfileTriangulator::new(sensor).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..40 {
        // rows at awkward sub-pixel positions over the whole image
        let rows: Vec<f64> = (0..2048)
            .map(|u| ((u * 37 + k * 101) % 1087) as f64 + 0.137 * (k % 7) as f64)
            .collect();
        let mut out = vec![None; 2048];
        fast.triangulate(&rows, &mut out).unwrap();
        for (u, (v, p)) in rows.iter().zip(&out).enumerate() {
            let exact = sensor.triangulate(&Point2::new(u as f64, *v)).unwrap();
            match (exact, p) {
                (Some(e), Some(f)) => worst = worst.max((e - f).norm()),
                (None, None) => {}
                other => panic!("column {u}: {other:?}"),
            }
        }
    }
    eprintln!("fast path vs exact: worst {:.3e} mm", worst);
    assert!(worst < 1e-3, "{worst} mm");
}

proptest! {
    #[test]
    fn triangulated_points_lie_on_the_plane_and_the_ray(u in 0.0..2047.0f64, v in 0.0..1087.0f64) {
        let sensor = LaserSensor::new(camera(), laser());
        if let Some(p) = sensor.triangulate(&Point2::new(u, v)).unwrap() {
            prop_assert!(sensor.plane.signed_distance(&p).abs() < 1e-9);
            let back = sensor.camera.project(&p).unwrap();
            prop_assert!((back - Point2::new(u, v)).norm() < 1e-6);
        }
    }
}

#[test]
fn bad_input_is_a_typed_error() {
    let (cam, truth) = (camera(), laser());
    let sensor = LaserSensor::new(cam, truth);
    assert!(matches!(
        sensor.triangulate(&Point2::new(3000.0, 10.0)),
        Err(LaserError::PixelOutside { .. })
    ));
    // a ray in the laser plane itself is parallel to it: no point
    let edge = Plane::from_point_normal(&Point3::origin(), &Vector3::new(0.0, 1.0, 0.0)).unwrap();
    let s2 = LaserSensor::new(cam, Plane { distance: 1e-9, ..edge });
    assert_eq!(s2.triangulate(&Point2::new(1038.0, 569.0)).unwrap(), None);
    let params = PlaneCalibrationParams::for_checkerboard(10, 6, 20.0);
    let pose = board_pose(0.2, 0.1);
    let one = vec![LaserView {
        stripe: stripe(&cam, &truth, &pose),
        camera_from_board: pose,
    }];
    assert!(matches!(
        calibrate_plane(&cam, &one, &params),
        Err(LaserError::TooFewViews { got: 1, need: 2 })
    ));
    // two views of the same board pose: all points on one line
    let same = vec![one[0].clone(), one[0].clone()];
    assert!(matches!(
        calibrate_plane(&cam, &same, &params),
        Err(LaserError::Degenerate { .. })
    ));
    let mut outside = one[0].clone();
    outside.stripe.push(Point2::new(-5.0, 3.0));
    let err = calibrate_plane(&cam, &[outside, one[0].clone()], &params).unwrap_err();
    assert!(matches!(err, LaserError::PixelOutsideImage { view: 0, .. }));
    assert!(err.to_string().starts_with("view 1: "), "{err}");
    let fast = ProfileTriangulator::new(sensor).unwrap();
    assert!(matches!(
        fast.triangulate(&[0.0; 10], &mut [None; 10]),
        Err(LaserError::InvalidParameter { .. })
    ));
    // A camera whose public size was set beyond reason: refused, not a
    // wrapped table size.
    let mut huge = sensor;
    huge.camera.image_size = (1 << 40, 1 << 40);
    assert!(matches!(
        ProfileTriangulator::new(huge),
        Err(LaserError::Camera(weldscan_camera::CameraError::ImageTooLarge { .. }))
    ));
}

#[test]
fn the_table_fails_with_the_first_failing_pixel_column_by_column() {
    // A small wide-angle camera whose strong barrel distortion folds over
    // away from the principal point (near the top left corner):
    // undistortion fails on the pixels far from it. The table (built row by
    // row) reports the error of the least failing column, its least failing
    // row, as a loop over the columns would (not the first failing pixel
    // row by row, another pixel here).
    let cam = Camera::new(
        Intrinsics {
            fx: 12.0,
            fy: 12.0,
            cx: 2.0,
            cy: 2.0,
            skew: 0.0,
        },
        Distortion {
            k1: -0.6,
            ..Default::default()
        },
        (40, 30),
    )
    .unwrap();
    let first = (0..40)
        .flat_map(|u| (0..30).map(move |v| Point2::new(u as f64, v as f64)))
        .find_map(|px| cam.undistort_normalized(&px).err())
        .expect("some pixel fails to undistort");
    let first_by_rows = (0..30)
        .flat_map(|v| (0..40).map(move |u| Point2::new(u as f64, v as f64)))
        .find_map(|px| cam.undistort_normalized(&px).err());
    assert_ne!(first_by_rows, Some(first.clone()));
    let got = ProfileTriangulator::new(LaserSensor::new(cam, laser())).unwrap_err();
    assert_eq!(got, LaserError::Camera(first));
}

#[test]
fn design_figures_of_the_2019_rig() {
    use weldscan_laser::design::*;
    let o = Optics::rig_2019();
    let (w, h) = o.sensor_mm();
    assert!((w - 11.264).abs() < 1e-12 && (h - 5.984).abs() < 1e-12);
    let fov = o.field_of_view(500.0).unwrap();
    assert!((fov.horizontal.to_degrees() - 38.78).abs() < 0.01);
    assert!((fov.vertical.to_degrees() - 21.18).abs() < 0.01);
    assert!((fov.width_mm - 11.264 * 484.0 / 16.0).abs() < 1e-9);
    assert!((o.mm_per_pixel(500.0).unwrap() - 0.0055 * 484.0 / 16.0).abs() < 1e-12);
    let (full, usable) = laser_line_length(45f64.to_radians(), 500.0, 0.8).unwrap();
    assert!((full - 414.21).abs() < 0.01 && (usable - 331.37).abs() < 0.01);
    assert!((fan_for_line_length(full, 500.0).unwrap().to_degrees() - 45.0).abs() < 1e-9);
    assert!((nominal_triangulation_angle(325.0, 500.0).unwrap().to_degrees() - 33.02).abs() < 0.01);
    // The README's figures (sensor design section), to their last digit.
    assert!(
        (fov.diagonal.to_degrees() - 43.46).abs() < 0.005,
        "{}",
        fov.diagonal.to_degrees()
    );
    assert!((fov.width_mm - 340.7).abs() < 0.05 && (fov.height_mm - 181.0).abs() < 0.05);
    assert!((o.mm_per_pixel(500.0).unwrap() - 0.1664).abs() < 5e-5);
    let (near, far) = o.depth_of_field(500.0, 1.4, 0.011).unwrap();
    assert!(
        (near - 485.9).abs() < 0.05 && (far - 515.0).abs() < 0.05,
        "{near} {far}"
    );
    assert!(o.magnification(10.0).is_err());
    assert!(laser_line_length(0.0, 500.0, 0.8).is_err());
    assert!(depth_resolution_small_angle(0.17, 0.0).is_err());
    // root of a 90° V-groove (flanks 45° from the normal)
    let q = std::f64::consts::FRAC_PI_4;
    assert_eq!(root_visibility(q, q, 0.0, 0.4), (true, true));
    assert_eq!(root_visibility(q, q, 0.0, 0.9), (true, false));
}

#[test]
fn propagated_depth_noise_agrees_with_monte_carlo() {
    use rand::rngs::Xoshiro256PlusPlus;
    use rand::{RngExt, SeedableRng};
    let sensor = LaserSensor::new(camera(), laser());
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(8);
    for (u, v) in [(1024.0, 544.0), (200.0, 100.0), (1900.0, 1000.0)] {
        let sigma = 0.1;
        let (dz, _) = weldscan_laser::design::depth_noise(&sensor, u, v, sigma).unwrap();
        let z0 = sensor.triangulate(&Point2::new(u, v)).unwrap().unwrap().z;
        let n = 20000;
        let var = (0..n)
            .map(|_| {
                let u1: f64 = rng.random_range(f64::EPSILON..1.0);
                let g = (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * rng.random::<f64>()).cos();
                let z = sensor.triangulate(&Point2::new(u, v + sigma * g)).unwrap().unwrap().z;
                (z - z0).powi(2)
            })
            .sum::<f64>()
            / n as f64;
        let mc = var.sqrt();
        assert!(
            (dz / mc - 1.0).abs() < 0.05,
            "({u}, {v}): propagated {dz} vs Monte-Carlo {mc}"
        );
    }
}
