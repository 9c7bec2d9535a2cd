//! No argument values make the public functions panic (issue #17): NaN,
//! infinite, zero and huge coordinates; empty, single, repeated and
//! collinear point sets; any RANSAC and segmentation settings.

use nalgebra::{Point2, Point3, Vector2};
use proptest::prelude::*;
use weldscan_geometry::*;
use weldscan_testkit::{wild, wild_point3 as p3};

/// Point sets: arbitrary, all on one line, or one point repeated.
fn points3() -> impl Strategy<Value = Vec<Point3<f64>>> {
    prop_oneof![
        prop::collection::vec(p3(), 0..12),
        (p3(), p3(), 0usize..12).prop_map(|(a, b, n)| (0..n).map(|i| a + (b - a) * i as f64).collect()),
        (p3(), 0usize..12).prop_map(|(a, n)| vec![a; n]),
    ]
}

fn points2() -> impl Strategy<Value = Vec<Point2<f64>>> {
    points3().prop_map(|v| v.iter().map(|p| Point2::new(p.x, p.y)).collect())
}

fn ransac_params() -> impl Strategy<Value = RansacParams> {
    (
        prop_oneof![
            wild().prop_map(Threshold::Fixed),
            wild().prop_map(|sigmas| Threshold::MeanPlusSigma { sigmas })
        ],
        any::<bool>(),
        wild(),
        (
            0usize..60,
            0usize..60,
            0usize..4,
            0usize..20,
            0usize..4,
            0usize..20,
            0usize..8,
        ),
        any::<u64>(),
    )
        .prop_map(
            |(threshold, msac, confidence, (max_i, min_i, lo, lo_max, refits, min_inliers, subset), seed)| {
                RansacParams {
                    threshold,
                    scoring: if msac { Scoring::Msac } else { Scoring::Ransac },
                    confidence,
                    max_iterations: max_i,
                    min_iterations: min_i,
                    local_optimization: lo,
                    lo_max_points: lo_max,
                    final_refits: refits,
                    min_inliers,
                    preemptive_subset: subset,
                    seed,
                }
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn constructors_and_intersections_never_panic(
        (a, b, c) in (p3(), p3(), p3()),
        abcd in (wild(), wild(), wild(), wild()),
        t in wild(),
    ) {
        let n = b - Point3::origin();
        let planes = [
            Plane::from_point_normal(&a, &n),
            Plane::from_abcd([abcd.0, abcd.1, abcd.2, abcd.3]),
            Plane::from_points(&a, &b, &c),
        ];
        let line = Line3::new(a, n);
        let through = Line3::through(&a, &b);
        let ray = Ray3::new(c, n);
        for plane in planes.iter().flatten() {
            let _ = (plane.abcd(), plane.signed_distance(&c), plane.project(&c), plane.origin_point(), plane.flipped());
            for other in planes.iter().flatten() {
                let _ = intersect_planes(plane, other);
            }
            for l in [&line, &through].into_iter().flatten() {
                let _ = intersect_line_plane(l, plane);
            }
            if let Ok(r) = &ray {
                let _ = intersect_ray_plane(r, plane);
            }
        }
        for l in [&line, &through].into_iter().flatten() {
            let _ = (l.at(t), l.parameter(&c), l.distance(&c));
        }
        if let Ok(r) = &ray {
            let _ = (r.at(t), r.line());
        }
        let (a2, b2) = (Point2::new(a.x, a.y), Point2::new(b.x, b.y));
        let lines2 = [Line2::from_point_direction(&a2, &Vector2::new(c.x, c.y)), Line2::through(&a2, &b2)];
        for l in lines2.iter().flatten() {
            let _ = (l.direction(), l.signed_distance(&b2), l.angle());
            for m in lines2.iter().flatten() {
                let _ = l.intersection(m);
            }
        }
    }

    #[test]
    fn fits_never_panic(points in points3(), residuals in prop::collection::vec(wild(), 0..6)) {
        let _ = principal_axes(&points);
        let _ = fit_plane_tls(&points);
        let _ = fit_line3_tls(&points);
        let _ = fit_plane_z(&points);
        let flat: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p.x, p.y)).collect();
        let _ = fit_line2_tls(&flat);
        let _ = ResidualStats::from_residuals(&residuals);
    }

    #[test]
    fn ransac_never_panics(points in points3(), flat in points2(), params in ransac_params()) {
        let _ = ransac::<PlaneModel>(&points, &params);
        let _ = ransac::<Line3Model>(&points, &params);
        let _ = ransac::<Line2Model>(&flat, &params);
    }

    #[test]
    fn segmentation_never_panics(
        points in points3(),
        ransac in ransac_params(),
        (min_inliers, max_planes) in (0usize..8, 0usize..4),
    ) {
        let _ = segment_planes(&points, &SegmentParams { ransac, min_inliers, max_planes });
    }
}
