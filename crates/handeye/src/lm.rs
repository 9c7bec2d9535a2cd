//! A small Levenberg-Marquardt minimiser with central-difference Jacobians
//! for the few-parameter problems of this crate (6 or 12 unknowns).

use nalgebra::DVector;
use weldscan_numeric::{Damping, Trial, jacobian_of, marquardt_step};

/// Minimises `Σ r(p)²` from `p0`; returns the parameters and the final cost.
pub fn minimise(p0: &[f64], residuals: impl Fn(&[f64]) -> Vec<f64>, max_iterations: usize) -> (Vec<f64>, f64) {
    let mut p = p0.to_vec();
    let mut r = residuals(&p);
    let mut cost: f64 = r.iter().map(|x| x * x).sum();
    let mut damping = Damping::new(1e-3, 1e-12, 10);
    let h = 1e-7;
    for _ in 0..max_iterations {
        // A non-finite Jacobian (a degenerate view) ends the refinement here.
        let Ok(j) = jacobian_of(&p, h, &residuals) else {
            break;
        };
        let jtj = j.transpose() * &j;
        let jtr = j.transpose() * DVector::from_column_slice(&r);
        let accepted = damping.step(|lambda| {
            let Some(step) = marquardt_step(&jtj, &jtr, lambda) else {
                return Trial::Singular;
            };
            let trial: Vec<f64> = p.iter().zip(step.iter()).map(|(x, d)| x + d).collect();
            let rt = residuals(&trial);
            let c: f64 = rt.iter().map(|x| x * x).sum();
            if c < cost {
                Trial::Better((trial, rt, c))
            } else {
                Trial::Worse
            }
        });
        let Some((trial, rt, c)) = accepted else {
            break;
        };
        let improved = cost - c > 1e-14 * cost;
        p = trial;
        r = rt;
        cost = c;
        if !improved {
            break;
        }
    }
    (p, cost)
}
