//! Analytic, property and robustness tests of weldscan-geometry.

mod never_panics;

use nalgebra::{Point2, Point3, Vector3};
use proptest::prelude::*;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan_geometry::*;

/// Standard normal sample (Box-Muller).
fn gauss(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// `n` points on `plane` within a 200 mm square around its foot point, with
/// Gaussian noise `sigma` along the normal, and a fraction `outliers` of
/// points replaced by uniform junk in a 200 mm cube.
fn noisy_plane(plane: &Plane, n: usize, sigma: f64, outliers: f64, seed: u64) -> (Vec<Point3<f64>>, Vec<bool>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let nrm = plane.normal.into_inner();
    let u = nrm
        .cross(&if nrm.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() })
        .normalize();
    let v = nrm.cross(&u);
    let o = plane.origin_point();
    (0..n)
        .map(|_| {
            if rng.random::<f64>() < outliers {
                let junk = Vector3::new(
                    rng.random_range(-100.0..100.0),
                    rng.random_range(-100.0..100.0),
                    rng.random_range(-100.0..100.0),
                );
                (o + junk, false)
            } else {
                let (a, b) = (rng.random_range(-100.0..100.0), rng.random_range(-100.0..100.0));
                (o + u * a + v * b + nrm * (sigma * gauss(&mut rng)), true)
            }
        })
        .unzip()
}

fn unit_vector() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("short", |(x, y, z)| (x * x + y * y + z * z).sqrt() > 0.1)
        .prop_map(|(x, y, z)| Vector3::new(x, y, z).normalize())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn ransac_plane_normal_within_0_01_degree(normal in unit_vector(), distance in -500.0..500.0f64, seed in 0u64..1000) {
        let truth = Plane::from_point_normal(&Point3::from(normal * distance), &normal).unwrap();
        let (pts, _) = noisy_plane(&truth, 3000, 0.1, 0.4, seed);
        let params = RansacParams { threshold: Threshold::Fixed(0.3), seed, ..Default::default() };
        let fit = ransac::<Plane>(&pts, &params).unwrap();
        let angle = fit.model.normal.dot(&truth.normal).abs().min(1.0).acos().to_degrees();
        prop_assert!(angle < 0.01, "normal off by {angle}°");
        let d = if fit.model.normal.dot(&truth.normal) > 0.0 { fit.model.distance } else { -fit.model.distance };
        prop_assert!((d - truth.distance).abs() < 0.05);
    }

    #[test]
    fn plane_from_three_points_contains_them(a in unit_vector(), b in unit_vector(), c in unit_vector()) {
        let (a, b, c) = (Point3::from(a * 100.0), Point3::from(b * 50.0), Point3::from(c * 70.0));
        if let Ok(p) = Plane::from_points(&a, &b, &c) {
            for q in [a, b, c] {
                prop_assert!(p.signed_distance(&q).abs() < 1e-9);
            }
            let back = Plane::from_abcd(p.abcd()).unwrap();
            prop_assert!((back.normal.into_inner() - p.normal.into_inner()).norm() < 1e-15);
            prop_assert_eq!(back, p, "abcd reads back bit for bit");
        }
    }

    #[test]
    fn tls_plane_is_exact_on_exact_points(normal in unit_vector(), distance in -1000.0..1000.0f64, seed in 0u64..100) {
        let truth = Plane::from_point_normal(&Point3::from(normal * distance), &normal).unwrap();
        let (pts, _) = noisy_plane(&truth, 50, 0.0, 0.0, seed);
        let fit = fit_plane_tls(&pts).unwrap();
        prop_assert!(fit.normal.dot(&truth.normal).abs() > 1.0 - 1e-14);
        prop_assert!(pts.iter().all(|p| fit.signed_distance(p).abs() < 1e-9));
    }

    #[test]
    fn plane_plane_line_lies_on_both(n1 in unit_vector(), n2 in unit_vector(), d1 in -100.0..100.0f64, d2 in -100.0..100.0f64) {
        prop_assume!(n1.cross(&n2).norm() > 1e-3);
        let a = Plane { normal: nalgebra::Unit::new_normalize(n1), distance: d1 };
        let b = Plane { normal: nalgebra::Unit::new_normalize(n2), distance: d2 };
        let PlanePlaneIntersection::Line(l) = intersect_planes(&a, &b) else { panic!("not a line") };
        for t in [-50.0, 0.0, 80.0] {
            prop_assert!(a.signed_distance(&l.at(t)).abs() < 1e-8);
            prop_assert!(b.signed_distance(&l.at(t)).abs() < 1e-8);
        }
    }

    #[test]
    fn line2_fit_recovers_any_orientation(angle in -3.2..3.2f64, offset in -50.0..50.0f64) {
        let dir = nalgebra::Vector2::new(angle.cos(), angle.sin());
        let nrm = nalgebra::Vector2::new(-dir.y, dir.x);
        let pts: Vec<_> = (0..20).map(|i| Point2::from(nrm * offset + dir * (i as f64 - 7.0))).collect();
        let l = fit_line2_tls(&pts).unwrap();
        prop_assert!(pts.iter().all(|p| l.signed_distance(p).abs() < 1e-9));
    }
}

#[test]
fn plane_z_fit_matches_the_2019_model() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(5);
    let pts: Vec<_> = (0..500)
        .map(|_| {
            let (x, y) = (rng.random_range(-50.0..50.0), rng.random_range(-50.0..50.0));
            Point3::new(x, y, 0.02 * x - 0.3 * y + 480.0)
        })
        .collect();
    let f = fit_plane_z(&pts).unwrap();
    assert!((f.a - 0.02).abs() < 1e-12 && (f.b + 0.3).abs() < 1e-12 && (f.d - 480.0).abs() < 1e-9);
    let tls = fit_plane_tls(&pts).unwrap();
    assert!((tls.normal.into_inner() - f.plane.normal.into_inner()).norm() < 1e-12);
}

#[test]
fn scorings_and_derived_threshold_agree_at_low_outlier_rate() {
    let truth = Plane::from_point_normal(&Point3::new(0.0, 0.0, 300.0), &Vector3::new(0.1, 0.2, 1.0)).unwrap();
    // The derived threshold comes from a non-robust least-squares fit, so it
    // is tested at the outlier rate it is meant for (1 %); the fixed
    // thresholds at 5 %.
    for (threshold, scoring, outliers) in [
        (Threshold::Fixed(0.3), Scoring::Ransac, 0.05),
        (Threshold::Fixed(0.3), Scoring::Msac, 0.05),
        (Threshold::MeanPlusSigma { sigmas: 1.0 }, Scoring::Msac, 0.01),
    ] {
        let (pts, is_inlier) = noisy_plane(&truth, 5000, 0.1, outliers, 9);
        let params = RansacParams {
            threshold,
            scoring,
            seed: 3,
            ..Default::default()
        };
        let fit = ransac::<Plane>(&pts, &params).unwrap();
        let angle = fit.model.normal.dot(&truth.normal).abs().min(1.0).acos().to_degrees();
        assert!(angle < 0.01, "{threshold:?} {scoring:?}: {angle}°");
        // Nearly every true outlier is rejected.
        let false_inliers = fit.inliers.iter().filter(|&&i| !is_inlier[i]).count();
        assert!(false_inliers < 30, "{false_inliers} outliers accepted");
    }
}

#[test]
fn same_seed_same_result() {
    let truth = Plane::from_point_normal(&Point3::new(0.0, 0.0, 10.0), &Vector3::z()).unwrap();
    let (pts, _) = noisy_plane(&truth, 2000, 0.1, 0.5, 1);
    let params = RansacParams {
        threshold: Threshold::Fixed(0.3),
        seed: 77,
        ..Default::default()
    };
    assert_eq!(
        ransac::<Plane>(&pts, &params).unwrap(),
        ransac::<Plane>(&pts, &params).unwrap()
    );
}

#[test]
fn line_models_reject_outliers() {
    let mut pts: Vec<_> = (0..100).map(|i| Point3::new(i as f64, 2.0 * i as f64, 5.0)).collect();
    pts.extend((0..30).map(|i| Point3::new(i as f64, -40.0, 90.0 - i as f64)));
    let params = RansacParams {
        threshold: Threshold::Fixed(0.01),
        ..Default::default()
    };
    let fit = ransac::<Line3>(&pts, &params).unwrap();
    assert_eq!(fit.inliers, (0..100).collect::<Vec<_>>());
    let pts2: Vec<_> = pts.iter().map(|p| Point2::new(p.x, p.y)).collect();
    let fit2 = ransac::<Line2>(&pts2, &params).unwrap();
    assert_eq!(fit2.inliers.len(), 100);
}

#[test]
fn segmentation_finds_groove_like_planes() {
    // Table (z = 0), plate top (z = 15) and a 45° flank, in one cloud.
    let mut pts = Vec::new();
    for i in 0..40 {
        for j in 0..40 {
            let (x, y) = (i as f64 * 2.0, j as f64 * 2.0);
            pts.push(Point3::new(x, y, 0.0));
            pts.push(Point3::new(x + 100.0, y, 15.0));
            if i < 8 {
                pts.push(Point3::new(200.0 + i as f64 * 2.0, y, 15.0 - i as f64 * 2.0));
            }
        }
    }
    let params = SegmentParams {
        ransac: RansacParams {
            threshold: Threshold::Fixed(0.05),
            ..Default::default()
        },
        min_inliers: 100,
        max_planes: 5,
    };
    let seg = segment_planes(&pts, &params).unwrap();
    assert_eq!(
        seg.planes.len(),
        3,
        "{:?}",
        seg.planes.iter().map(|p| p.inliers.len()).collect::<Vec<_>>()
    );
    let total: usize = seg.planes.iter().map(|p| p.inliers.len()).sum();
    assert_eq!(total + seg.unassigned.len(), pts.len());
    let flank = seg.planes.iter().find(|p| p.plane.normal.x.abs() > 0.5).unwrap();
    assert!((flank.plane.normal.x.abs() - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-9);
}

#[test]
fn bad_input_is_a_typed_error() {
    let p = Point3::origin();
    assert!(matches!(
        fit_plane_tls(&[]),
        Err(GeometryError::TooFewPoints { got: 0, need: 3, .. })
    ));
    assert!(matches!(
        fit_plane_tls(&[p, p]),
        Err(GeometryError::TooFewPoints { .. })
    ));
    assert!(matches!(
        fit_plane_tls(&[
            p,
            Point3::new(1.0, 1.0, 1.0),
            Point3::new(2.0, 2.0, 2.0),
            Point3::new(3.0, 3.0, 3.0)
        ]),
        Err(GeometryError::Degenerate { .. })
    ));
    assert!(matches!(
        fit_plane_tls(&[p, Point3::new(f64::NAN, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)]),
        Err(GeometryError::NonFinite { .. })
    ));
    let vertical = [
        p,
        Point3::new(0.0, 0.0, 1.0),
        Point3::new(1.0, 1.0, 0.0),
        Point3::new(1.0, 1.0, 5.0),
    ];
    assert!(matches!(fit_plane_z(&vertical), Err(GeometryError::Degenerate { .. })));
    assert!(matches!(
        fit_line2_tls(&[Point2::origin(); 4]),
        Err(GeometryError::Degenerate { .. })
    ));
    // Non-finite points (found from their sum), and +inf and −inf that
    // would cancel to NaN in it.
    for bad in [
        Point2::new(f64::NAN, 0.0),
        Point2::new(0.0, f64::INFINITY),
        Point2::new(f64::NEG_INFINITY, 1.0),
    ] {
        let pts = [Point2::new(0.0, 0.0), bad, Point2::new(2.0, 1.0)];
        assert!(
            matches!(fit_line2_tls(&pts), Err(GeometryError::NonFinite { .. })),
            "{bad:?}"
        );
    }
    let opposite = [
        Point2::new(f64::INFINITY, 0.0),
        Point2::new(f64::NEG_INFINITY, 1.0),
        Point2::new(2.0, 1.0),
    ];
    assert!(matches!(fit_line2_tls(&opposite), Err(GeometryError::NonFinite { .. })));
    assert!(matches!(fit_line3_tls(&[p; 4]), Err(GeometryError::Degenerate { .. })));
    assert!(matches!(
        Plane::from_abcd([0.0, 0.0, 0.0, 1.0]),
        Err(GeometryError::ZeroLength { .. })
    ));
    assert!(matches!(
        Line3::new(p, Vector3::zeros()),
        Err(GeometryError::ZeroLength { .. })
    ));
    assert!(matches!(
        Ray3::new(Point3::new(f64::INFINITY, 0.0, 0.0), Vector3::z()),
        Err(GeometryError::NonFinite { .. })
    ));
    assert!(matches!(
        ResidualStats::from_residuals(&[]),
        Err(GeometryError::TooFewPoints { .. })
    ));
    assert!(matches!(
        ResidualStats::from_residuals(&[f64::NAN]),
        Err(GeometryError::NonFinite { .. })
    ));
    let params = RansacParams {
        threshold: Threshold::Fixed(-1.0),
        ..Default::default()
    };
    let pts = [p, Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
    assert!(matches!(
        ransac::<Plane>(&pts, &params),
        Err(GeometryError::InvalidParameter { name: "threshold", .. })
    ));
    let params = RansacParams {
        confidence: 1.0,
        ..Default::default()
    };
    assert!(matches!(
        ransac::<Plane>(&pts, &params),
        Err(GeometryError::InvalidParameter { .. })
    ));
    assert!(matches!(
        ransac::<Plane>(&pts[..2], &RansacParams::default()),
        Err(GeometryError::TooFewPoints { .. })
    ));
    // All collinear: every sample is degenerate.
    let line: Vec<_> = (0..50).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
    assert!(matches!(
        ransac::<Plane>(&line, &RansacParams::default()),
        Err(GeometryError::NoConsensus { .. })
    ));
    let params = RansacParams {
        min_inliers: 40,
        threshold: Threshold::Fixed(0.01),
        ..Default::default()
    };
    let (scattered, _) = noisy_plane(&Plane::from_abcd([0.0, 0.0, 1.0, 0.0]).unwrap(), 50, 0.0, 1.0, 4);
    assert!(matches!(
        ransac::<Plane>(&scattered, &params),
        Err(GeometryError::NoConsensus { .. })
    ));
}

#[test]
fn parallel_and_coincident_cases_are_explicit() {
    let plane = Plane::from_abcd([0.0, 0.0, 1.0, -10.0]).unwrap();
    let above = Line3::new(Point3::new(0.0, 0.0, 11.0), Vector3::x()).unwrap();
    assert_eq!(intersect_line_plane(&above, &plane), LinePlaneIntersection::Parallel);
    let ray = Ray3::new(Point3::new(0.0, 0.0, 10.0), Vector3::y()).unwrap();
    assert_eq!(intersect_ray_plane(&ray, &plane), RayPlaneIntersection::Contained);
    let ray = Ray3::new(Point3::new(0.0, 0.0, 12.0), Vector3::y()).unwrap();
    assert_eq!(intersect_ray_plane(&ray, &plane), RayPlaneIntersection::Parallel);
    assert_eq!(
        intersect_planes(&plane, &plane.flipped()),
        PlanePlaneIntersection::Coincident
    );
    let other = Plane::from_abcd([0.0, 0.0, 2.0, 4.0]).unwrap();
    assert_eq!(intersect_planes(&plane, &other), PlanePlaneIntersection::Parallel);
    let a = Line2::through(&Point2::origin(), &Point2::new(1.0, 0.0)).unwrap();
    let b = Line2::through(&Point2::new(0.0, 1.0), &Point2::new(1.0, 1.0)).unwrap();
    assert_eq!(a.intersection(&b), None);
}

/// The pre-scoring subset only skips hypotheses: on a large cloud with 40 %
/// outliers the fit with it finds the same inliers (within 0.5 %) and a
/// normal as good as scoring every hypothesis on all data.
#[test]
fn preemptive_subset_keeps_the_fit() {
    let truth = Plane::from_point_normal(&Point3::new(0.0, 0.0, 500.0), &Vector3::new(0.1, -0.2, 1.0)).unwrap();
    let (pts, is_inlier) = noisy_plane(&truth, 200_000, 0.1, 0.4, 5);
    let true_inliers = is_inlier.iter().filter(|&&b| b).count() as f64;
    for seed in [1, 2, 3] {
        let with = RansacParams {
            threshold: Threshold::Fixed(0.3),
            seed,
            ..Default::default()
        };
        let without = RansacParams {
            preemptive_subset: 0,
            ..with
        };
        let (a, b) = (
            ransac::<Plane>(&pts, &with).unwrap(),
            ransac::<Plane>(&pts, &without).unwrap(),
        );
        let angle = |f: &RansacResult<Plane>| f.model.normal.dot(&truth.normal).abs().min(1.0).acos().to_degrees();
        assert!(
            (a.inliers.len() as f64 - b.inliers.len() as f64).abs() <= 0.005 * b.inliers.len() as f64,
            "seed {seed}: {} vs {} inliers",
            a.inliers.len(),
            b.inliers.len()
        );
        // Inliers within 0.3 mm of a 0.1 mm-noise plane: 99.7 % of the true ones.
        assert!(a.inliers.len() as f64 > 0.99 * true_inliers);
        assert!(angle(&a) < 0.002, "seed {seed}: {}°", angle(&a));
    }
}

/// The two-pass scatter keeps full precision far from the origin: a plane
/// 10 km away is fitted to 1e-12 of its tilt.
#[test]
fn tls_plane_far_from_origin() {
    let normal = Vector3::new(0.3, -0.1, 1.0).normalize();
    let truth = Plane::from_point_normal(&Point3::new(1e7, -1e7, 1e7), &normal).unwrap();
    let (pts, _) = noisy_plane(&truth, 10_000, 0.0, 0.0, 2);
    let fit = fit_plane_tls(&pts).unwrap();
    assert!((fit.normal.into_inner() - normal).norm() < 1e-10, "{:?}", fit.normal);
    let pa = principal_axes(&pts).unwrap();
    assert!(pa.singular_values[2] < 1e-6 * pa.singular_values[1]);
}

/// Results do not depend on how many threads score the hypotheses.
#[cfg(feature = "parallel")]
#[test]
fn parallel_scoring_is_deterministic() {
    let truth = Plane::from_point_normal(&Point3::new(0.0, 0.0, 50.0), &Vector3::new(0.0, 0.3, 1.0)).unwrap();
    let (pts, _) = noisy_plane(&truth, 150_000, 0.1, 0.3, 8);
    let params = RansacParams {
        threshold: Threshold::Fixed(0.3),
        seed: 4,
        ..Default::default()
    };
    let on = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| ransac::<Plane>(&pts, &params).unwrap())
    };
    assert_eq!(on(1), on(3));
}

/// A plane's inlier sums (taken about a point of each chunk and merged)
/// give the two-pass TLS plane, also 10 km from the origin; masked-out
/// non-finite points leave them unchanged.
#[test]
fn point_moments_match_the_two_pass_fit() {
    let normal = Vector3::new(0.3, -0.1, 1.0).normalize();
    let truth = Plane::from_point_normal(&Point3::new(1e7, -1e7, 1e7), &normal).unwrap();
    let (pts, _) = noisy_plane(&truth, 10_000, 0.05, 0.0, 3);
    let two_pass = fit_plane_tls(&pts).unwrap();
    let mut all = PointMoments::default();
    for chunk in pts.chunks(777) {
        let mut part = PointMoments::about(&chunk[0]);
        for p in chunk {
            part.add_masked(p, !0);
            part.add_masked(&Point3::new(f64::NAN, f64::INFINITY, 1.0), 0);
        }
        all.merge(&part);
    }
    assert_eq!(all.count(), pts.len());
    let one_pass = all.plane().unwrap();
    let angle = one_pass.normal.dot(&two_pass.normal).abs().min(1.0).acos();
    assert!(angle < 1e-10, "{angle} rad");
    assert!((one_pass.distance - two_pass.distance).abs() < 1e-6 * two_pass.distance.abs());
}

/// Non-finite points in a large cloud (scored on all cores, refitted from
/// inlier sums) are outliers and do not spoil the refits.
#[test]
fn plane_ransac_ignores_non_finite_points() {
    let truth = Plane::from_point_normal(&Point3::new(0.0, 0.0, 500.0), &Vector3::new(0.1, -0.2, 1.0)).unwrap();
    let (mut pts, mut is_inlier) = noisy_plane(&truth, 120_000, 0.1, 0.4, 6);
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for k in (0..pts.len()).step_by(97) {
        pts[k].x = bad[k % 3];
        is_inlier[k] = false;
    }
    let true_inliers = is_inlier.iter().filter(|&&b| b).count() as f64;
    let params = RansacParams {
        threshold: Threshold::Fixed(0.3),
        seed: 2,
        ..Default::default()
    };
    let fit = ransac::<Plane>(&pts, &params).unwrap();
    assert!(fit.inliers.iter().all(|&i| pts[i].x.is_finite()));
    assert!(fit.inliers.len() as f64 > 0.99 * true_inliers);
    let angle = fit.model.normal.dot(&truth.normal).abs().min(1.0).acos().to_degrees();
    assert!(angle < 0.002, "{angle}°");
}

#[test]
fn inlier_stats_are_the_inliers_residuals_on_demand() {
    let mut pts: Vec<Point2<f64>> = (0..200)
        .map(|i| Point2::new(i as f64, 0.5 * i as f64 + 0.01 * ((i * 7 % 11) as f64 - 5.0)))
        .collect();
    pts[13].y += 30.0;
    let params = RansacParams {
        threshold: Threshold::Fixed(0.2),
        ..Default::default()
    };
    let fit = ransac::<Line2>(&pts, &params).unwrap();
    assert_eq!(fit.inliers.len(), 199);
    let expected = ResidualStats::from_values(fit.inliers.iter().map(|&i| fit.model.residual(&pts[i]))).unwrap();
    assert_eq!(fit.inlier_stats(&pts).unwrap(), expected);
    assert!(expected.max_abs > 0.0 && expected.max_abs < 0.2);
    // Data shorter than the inliers' indices is a typed error.
    assert!(matches!(
        fit.inlier_stats(&pts[..100]),
        Err(GeometryError::TooFewPoints {
            got: 100,
            need: 200,
            ..
        })
    ));
}
