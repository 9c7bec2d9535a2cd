//! No argument values make the public functions panic (issue #17): NaN,
//! infinite, zero, negative and huge settings, cameras and planes; empty,
//! single, outside and NaN stripe pixels; mismatched view lists.

use nalgebra::{Isometry3, Point2, Unit, Vector3};
use proptest::prelude::*;
use weldscan_camera::{Camera, Distortion, Intrinsics, PlanarView};
use weldscan_geometry::{Plane, RansacParams, Threshold};
use weldscan_laser::design::*;
use weldscan_laser::*;
use weldscan_testkit::{wild, wild_pose_axis_angle};

/// A small camera (validated) or one with any field values.
fn camera() -> impl Strategy<Value = Camera> {
    prop_oneof![
        (
            50.0..500.0f64,
            prop::collection::vec(-1.0..1.0f64, 5),
            (1usize..40, 1usize..40)
        )
            .prop_map(|(f, k, (w, h))| {
                Camera::new(
                    Intrinsics {
                        fx: f,
                        fy: f,
                        cx: 0.5 * (w as f64 - 1.0),
                        cy: 0.5 * (h as f64 - 1.0),
                        skew: 0.0,
                    },
                    Distortion::from_array(k.try_into().unwrap()),
                    (w, h),
                )
                .unwrap()
            }),
        (prop::collection::vec(wild(), 10), (0usize..40, 0usize..40)).prop_map(|(p, image_size)| {
            let base = Camera {
                intrinsics: Intrinsics {
                    fx: 1.0,
                    fy: 1.0,
                    cx: 0.0,
                    cy: 0.0,
                    skew: 0.0,
                },
                distortion: Distortion::default(),
                image_size,
            };
            base.with_params(&p.try_into().unwrap())
        }),
    ]
}

/// A plane, unit normal or not.
fn plane() -> impl Strategy<Value = Plane> {
    prop_oneof![
        ((-1.0..1.0f64, -1.0..1.0f64), 10.0..500.0f64).prop_map(|((a, b), d)| {
            Plane::from_point_normal(&nalgebra::Point3::new(0.0, 0.0, d), &Vector3::new(a, b, 1.0)).unwrap()
        }),
        (wild(), wild(), wild(), wild()).prop_map(|(a, b, c, distance)| Plane {
            normal: Unit::new_unchecked(Vector3::new(a, b, c)),
            distance
        }),
    ]
}

fn pose() -> impl Strategy<Value = Isometry3<f64>> {
    prop_oneof![
        ((-0.5..0.5f64, -0.5..0.5f64), 100.0..600.0f64)
            .prop_map(|((a, b), z)| Isometry3::new(Vector3::new(-50.0, -30.0, z), Vector3::new(a, b, 0.0))),
        wild_pose_axis_angle(),
    ]
}

fn pixels() -> impl Strategy<Value = Vec<Point2<f64>>> {
    prop_oneof![
        prop::collection::vec((wild(), wild()).prop_map(|(u, v)| Point2::new(u, v)), 0..8),
        // a straight stripe across a small image
        (0.0..40.0f64, -0.5..0.5f64, 0usize..40)
            .prop_map(|(v0, slope, n)| (0..n).map(|u| Point2::new(u as f64, v0 + slope * u as f64)).collect()),
    ]
}

fn views() -> impl Strategy<Value = Vec<LaserView>> {
    prop::collection::vec(
        (pose(), pixels()).prop_map(|(camera_from_board, stripe)| LaserView {
            camera_from_board,
            stripe,
        }),
        0..4,
    )
}

fn selection() -> impl Strategy<Value = PlaneCalibrationParams> {
    (
        prop::collection::vec(wild(), 6),
        0usize..60,
        0usize..4,
        (0usize..5, 0usize..50),
    )
        .prop_map(|(v, min_points, min_views, (cols, square))| {
            let mut p = PlaneCalibrationParams::for_checkerboard(cols, cols, square as f64);
            if v[5] > 0.0 {
                p.region = BoardRegion {
                    x_min: v[0],
                    x_max: v[1],
                    y_min: v[2],
                    y_max: v[3],
                };
                p.stripe_line_threshold_mm = v[4];
                p.ransac = RansacParams {
                    threshold: Threshold::Fixed(v[4]),
                    max_iterations: 50,
                    ..Default::default()
                };
            }
            p.min_points_per_view = min_points;
            p.min_views = min_views;
            p
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn sensors_never_panic(cam in camera(), plane in plane(), (x, y) in (wild(), wild()), rows in prop::collection::vec(wild(), 0..42), extra in 0usize..2) {
        let sensor = LaserSensor::new(cam, plane);
        let _ = sensor.point_from_normalized(x, y);
        let _ = sensor.triangulate(&Point2::new(x, y));
        let _ = (plane_axis_angle(&sensor), depth_per_pixel(&sensor, x, y), depth_noise(&sensor, x, y, rows.first().copied().unwrap_or(1.0)));
        let _ = measurement_range(&sensor, x, (y, x));
        if let Ok(fast) = ProfileTriangulator::new(sensor) {
            let mut out = vec![None; rows.len() + extra];
            let _ = fast.triangulate(&rows, &mut out);
            let _ = fast.sensor();
        }
    }

    #[test]
    fn design_never_panics(v in prop::collection::vec(wild(), 8), resolution in (0usize..5000, 0usize..5000)) {
        let optics = Optics { focal_mm: v[0], pixel_mm: v[1], resolution };
        let _ = (optics.sensor_mm(), optics.magnification(v[2]), optics.field_of_view(v[2]), optics.mm_per_pixel(v[2]));
        let _ = (optics.smallest_feature_mm(v[2]), optics.depth_of_field(v[2], v[3], v[4]));
        let _ = (laser_line_length(v[5], v[2], v[6]), fan_for_line_length(v[5], v[2]), nominal_triangulation_angle(v[7], v[2]));
        let _ = depth_resolution_small_angle(v[3], v[4]);
        let _ = (sees_root(v[3], v[4], v[5]), root_visibility(v[3], v[4], v[5], v[6]));
    }

    #[test]
    fn plane_calibration_never_panics(cam in camera(), views in views(), params in selection(), index in 0usize..5) {
        let _ = calibrate_plane(&cam, &views, &params);
        for v in &views {
            let _ = view_points(&cam, v, index, &params);
        }
    }

    #[test]
    fn joint_refinement_never_panics(
        cam in camera(),
        views in views(),
        corners in prop::collection::vec(prop::collection::vec((wild(), wild()), 0..6), 0..4),
        plane in plane(),
        params in selection(),
        (weight, iterations) in (wild(), 0usize..5),
    ) {
        let corners: Vec<PlanarView> = corners
            .iter()
            .map(|c| PlanarView {
                object: c.iter().map(|&(x, y)| Point2::new(x, y)).collect(),
                image: c.iter().map(|&(x, y)| Point2::new(y, x)).collect(),
            })
            .collect();
        let joint = JointParams { stripe_weight: weight, max_iterations: iterations };
        let _ = refine_jointly(&cam, &corners, &views, &plane, &params, &joint);
    }
}
