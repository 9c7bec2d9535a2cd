//! The circle fit of a U's bottom.

use nalgebra::{Matrix3, Point2, Vector2, Vector3};

/// The circle through points (Kåsa's algebraic fit, then Gauss-Newton on
/// the geometric distances): centre, radius and RMS distance; `None` for
/// fewer than three points or collinear ones.
pub(super) fn fit_circle(points: &[Point2<f64>]) -> Option<(Point2<f64>, f64, f64)> {
    if points.len() < 3 {
        return None;
    }
    let m = points.iter().fold(Vector2::zeros(), |a, p| a + p.coords) / points.len() as f64;
    let (mut ata, mut atb) = (Matrix3::zeros(), Vector3::zeros());
    for p in points {
        let q = p.coords - m;
        let row = Vector3::new(q.x, q.y, 1.0);
        ata += row * row.transpose();
        atb -= row * q.norm_squared();
    }
    let x = ata.cholesky()?.solve(&atb);
    let mut c = Vector2::new(-0.5 * x.x, -0.5 * x.y);
    let mut r = (c.norm_squared() - x.z).max(0.0).sqrt();
    for _ in 0..10 {
        let (mut jtj, mut jtr) = (Matrix3::zeros(), Vector3::zeros());
        for p in points {
            let d = p.coords - m - c;
            let n = d.norm().max(1e-12);
            let j = Vector3::new(-d.x / n, -d.y / n, -1.0);
            jtj += j * j.transpose();
            jtr += j * (n - r);
        }
        let step = jtj.cholesky()?.solve(&(-jtr));
        c += Vector2::new(step.x, step.y);
        r += step.z;
        if step.norm() < 1e-12 {
            break;
        }
    }
    let rms = (points
        .iter()
        .map(|p| ((p.coords - m - c).norm() - r).powi(2))
        .sum::<f64>()
        / points.len() as f64)
        .sqrt();
    (r.is_finite() && r > 0.0).then_some((Point2::from(c + m), r, rms))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn circle_fit_recovers_any_arc(
            cx in -100.0..100.0f64,
            cy in -100.0..100.0f64,
            r in 0.5..50.0f64,
            start in 0.0..std::f64::consts::TAU,
            span in 0.5..std::f64::consts::TAU,
        ) {
            let pts: Vec<Point2<f64>> = (0..40)
                .map(|k| {
                    let a = start + span * k as f64 / 39.0;
                    Point2::new(cx + r * a.cos(), cy + r * a.sin())
                })
                .collect();
            let (c, fitted, rms) = fit_circle(&pts).unwrap();
            prop_assert!((c - Point2::new(cx, cy)).norm() < 1e-6 * r.max(1.0));
            prop_assert!((fitted - r).abs() < 1e-6 * r.max(1.0));
            prop_assert!(rms < 1e-6);
        }
    }

    #[test]
    fn circle_fit_refuses_collinear_and_too_few_points() {
        let line: Vec<Point2<f64>> = (0..10).map(|k| Point2::new(k as f64, 2.0 * k as f64)).collect();
        assert!(fit_circle(&line).is_none());
        assert!(fit_circle(&line[..2]).is_none());
    }
}
