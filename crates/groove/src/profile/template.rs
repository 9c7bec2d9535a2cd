//! Robust Levenberg–Marquardt fit of a polyline template to profile points.
//!
//! A template maps a parameter vector to a few open polylines ("chains"):
//! the plate tops (long rays), flanks, root faces and the floor of one
//! joint class. Each point's residual is its distance to the nearest
//! segment of the chains; the cost is Cauchy's robust loss
//! `Σ c²/2 · ln(1 + (r/c)²)` (spatter and reflections lose their pull), and
//! the Gauss–Newton normal equations carry the iteratively reweighted
//! Cauchy weights `w = 1 / (1 + (r/c)²)`. The Jacobian is analytic per point
//! (a point's distance to a segment moves with the segment's end points as
//! `−(1 − u) n` and `−u n`, `u` the foot's position along it) chained with
//! the vertices' derivatives by the parameters (central differences of the
//! template's few vertices: cheap, whatever the number of points).
//!
//! The covariance of the parameters is `σ² (JᵀWJ)⁻¹`, `σ²` the weighted
//! residual variance `Σ w r² / (n − k)`.

use nalgebra::{DMatrix, DVector, Point2, Vector2};
use weldscan_numeric::{Damping, Trial, marquardt_step};

/// Open polylines of a template: each chain's consecutive vertices are
/// joined by segments.
pub(super) type Chains = Vec<Vec<Point2<f64>>>;

/// A parametric profile model.
pub(super) trait Template {
    /// Number of parameters.
    fn len(&self) -> usize;
    /// The chains of parameters `p`; `None` outside the model's domain.
    fn chains(&self, p: &[f64]) -> Option<Chains>;
}

/// Settings of [`fit_template`].
#[derive(Debug, Clone, Copy)]
pub(super) struct FitSettings {
    /// Cauchy scale `c` (mm).
    pub(super) cauchy_mm: f64,
    /// Most Levenberg–Marquardt iterations.
    pub(super) max_iterations: usize,
}

/// A fitted template.
#[derive(Debug, Clone)]
pub(super) struct TemplateFit {
    /// The parameters.
    pub(super) p: Vec<f64>,
    /// Their covariance `σ² (JᵀWJ)⁻¹`; `None` when `JᵀWJ` is singular.
    pub(super) covariance: Option<DMatrix<f64>>,
    /// Robust cost `Σ ρ(r)` at `p` (mm²).
    pub(super) cost: f64,
    /// Number of points fitted.
    pub(super) n: usize,
}

/// Nearest segment of `chains` to `q`: (chain, index of the segment's first
/// vertex, foot parameter `u` in [0, 1], signed or unsigned distance,
/// gradient of the distance by `q`).
fn nearest(chains: &Chains, q: &Point2<f64>) -> Option<(usize, usize, f64, f64, Vector2<f64>)> {
    let mut best: Option<(usize, usize, f64, f64)> = None;
    for (c, chain) in chains.iter().enumerate() {
        for i in 0..chain.len().saturating_sub(1) {
            let (a, b) = (chain[i], chain[i + 1]);
            let ab = b - a;
            let l2 = ab.norm_squared();
            let u = if l2 > 1e-24 {
                ((q - a).dot(&ab) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d2 = (q - (a + ab * u)).norm_squared();
            if best.is_none_or(|b| d2 < b.3) {
                best = Some((c, i, u, d2));
            }
        }
        if chain.len() == 1 {
            let d2 = (q - chain[0]).norm_squared();
            if best.is_none_or(|b| d2 < b.3) {
                best = Some((c, 0, 0.0, d2));
            }
        }
    }
    let (c, i, u, _) = best?;
    let chain = &chains[c];
    let a = chain[i];
    let b = chain.get(i + 1).copied().unwrap_or(a);
    let ab = b - a;
    let l = ab.norm();
    if u > 0.0 && u < 1.0 && l > 1e-12 {
        // Interior foot: signed distance to the segment's line.
        let n = Vector2::new(-ab.y, ab.x) / l;
        Some((c, i, u, n.dot(&(q - a)), n))
    } else {
        // Nearest to an end point: the distance to it.
        let v = if u >= 1.0 { b } else { a };
        let d = q - v;
        let r = d.norm();
        let g = if r > 1e-12 { d / r } else { Vector2::zeros() };
        Some((c, i, u, r, g))
    }
}

fn rho(r: f64, c: f64) -> f64 {
    0.5 * c * c * (r / c).powi(2).ln_1p()
}

fn weight(r: f64, c: f64) -> f64 {
    1.0 / (1.0 + (r / c).powi(2))
}

/// Robust cost of `p`; `None` outside the domain.
fn cost_of(t: &dyn Template, p: &[f64], points: &[Point2<f64>], c: f64) -> Option<f64> {
    let chains = t.chains(p)?;
    let mut s = 0.0;
    for q in points {
        s += rho(nearest(&chains, q)?.3, c);
    }
    Some(s)
}

/// The normal equations `JᵀWJ`, `JᵀWr` at `p`, with `Σ w r²` and `Σ ρ`.
fn normal_equations(
    t: &dyn Template,
    p: &[f64],
    points: &[Point2<f64>],
    c: f64,
) -> Option<(DMatrix<f64>, DVector<f64>, f64, f64)> {
    let k = t.len();
    let chains = t.chains(p)?;
    // Derivatives of every vertex by every parameter (central differences).
    let mut dv: Vec<Vec<Vec<Vector2<f64>>>> = chains
        .iter()
        .map(|ch| vec![vec![Vector2::zeros(); k]; ch.len()])
        .collect();
    let mut q = p.to_vec();
    for j in 0..k {
        let h = 1e-6 * (1.0 + p[j].abs());
        q[j] = p[j] + h;
        let plus = t.chains(&q)?;
        q[j] = p[j] - h;
        let minus = t.chains(&q)?;
        q[j] = p[j];
        for (ci, ch) in dv.iter_mut().enumerate() {
            for (vi, d) in ch.iter_mut().enumerate() {
                d[j] = (plus.get(ci)?.get(vi)? - minus.get(ci)?.get(vi)?) / (2.0 * h);
            }
        }
    }
    let mut jtj = DMatrix::zeros(k, k);
    let mut jtr = DVector::zeros(k);
    let mut row = vec![0.0; k];
    let (mut wrr, mut cost) = (0.0, 0.0);
    for pt in points {
        let (ci, i, u, r, g) = nearest(&chains, pt)?;
        let w = weight(r, c);
        wrr += w * r * r;
        cost += rho(r, c);
        let ch = &dv[ci];
        let last = ch.len() - 1;
        let (ia, ib) = (i, (i + 1).min(last));
        // ∂r/∂a = −(1 − u) g, ∂r/∂b = −u g (an end point: all on it).
        let (wa, wb) = if ia == ib { (1.0, 0.0) } else { (1.0 - u, u) };
        for (j, rj) in row.iter_mut().enumerate() {
            *rj = -(wa * g.dot(&ch[ia][j]) + wb * g.dot(&ch[ib][j]));
        }
        for a in 0..k {
            if row[a] == 0.0 {
                continue;
            }
            jtr[a] += w * row[a] * r;
            for b in a..k {
                jtj[(a, b)] += w * row[a] * row[b];
            }
        }
    }
    for a in 0..k {
        for b in 0..a {
            jtj[(a, b)] = jtj[(b, a)];
        }
    }
    Some((jtj, jtr, wrr, cost))
}

/// Fits template `t` to `points` from `start`; `None` when the start lies
/// outside the model's domain or fewer points than parameters are given.
pub(super) fn fit_template(
    t: &dyn Template,
    start: &[f64],
    points: &[Point2<f64>],
    s: &FitSettings,
) -> Option<TemplateFit> {
    let k = t.len();
    if start.len() != k || points.len() <= k {
        return None;
    }
    let c = s.cauchy_mm;
    let mut p = start.to_vec();
    let mut cost = cost_of(t, &p, points, c)?;
    let mut damping = Damping::new(1e-3, 1e-9, 8);
    for _ in 0..s.max_iterations {
        let (jtj, jtr, _, _) = normal_equations(t, &p, points, c)?;
        let step = damping.step(|lambda| {
            let Some(delta) = marquardt_step(&jtj, &jtr, lambda) else {
                return Trial::Singular;
            };
            let trial: Vec<f64> = p.iter().zip(delta.iter()).map(|(a, d)| a + d).collect();
            match cost_of(t, &trial, points, c) {
                None => Trial::Singular,
                Some(tc) if tc < cost => Trial::Better((trial, tc, delta.norm())),
                Some(_) => Trial::Worse,
            }
        });
        let Some((next, next_cost, size)) = step else {
            break;
        };
        let gain = cost - next_cost;
        p = next;
        cost = next_cost;
        if gain <= 1e-12 * cost.max(1e-12) || size < 1e-10 {
            break;
        }
    }
    let (jtj, _, wrr, cost) = normal_equations(t, &p, points, c)?;
    let dof = (points.len() - k) as f64;
    let covariance = jtj.try_inverse().map(|inv| inv * (wrr / dof));
    Some(TemplateFit {
        p,
        covariance,
        cost,
        n: points.len(),
    })
}

impl TemplateFit {
    /// The standard error of `f(p)` by first-order propagation of the
    /// covariance (central differences of `f`); `None` without covariance
    /// or where `f` fails.
    pub(super) fn propagate<const N: usize>(&self, f: impl Fn(&[f64]) -> Option<[f64; N]>) -> Option<[f64; N]> {
        let cov = self.covariance.as_ref()?;
        let k = self.p.len();
        let mut grad = DMatrix::<f64>::zeros(N, k);
        let mut q = self.p.clone();
        for j in 0..k {
            let h = 1e-6 * (1.0 + self.p[j].abs());
            q[j] = self.p[j] + h;
            let a = f(&q)?;
            q[j] = self.p[j] - h;
            let b = f(&q)?;
            q[j] = self.p[j];
            for i in 0..N {
                grad[(i, j)] = (a[i] - b[i]) / (2.0 * h);
            }
        }
        let var = &grad * cov * grad.transpose();
        let mut out = [0.0; N];
        for (i, o) in out.iter_mut().enumerate() {
            *o = var[(i, i)].max(0.0).sqrt();
        }
        Some(out)
    }

    /// The penalised cost of model selection (BIC-like): `n ln(2 Σρ / n) +
    /// penalty · k ln n`, `k` the number of parameters.
    pub(super) fn criterion(&self, penalty: f64) -> f64 {
        let n = self.n as f64;
        n * (2.0 * self.cost / n).max(1e-300).ln() + penalty * self.p.len() as f64 * n.ln()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A line `h = p0 + p1 s` as a long chain.
    struct LineT;
    impl Template for LineT {
        fn len(&self) -> usize {
            2
        }
        fn chains(&self, p: &[f64]) -> Option<Chains> {
            Some(vec![vec![
                Point2::new(-100.0, p[0] - 100.0 * p[1]),
                Point2::new(100.0, p[0] + 100.0 * p[1]),
            ]])
        }
    }

    #[test]
    fn a_line_is_recovered_and_its_errors_match_ordinary_least_squares() {
        let pts: Vec<Point2<f64>> = (0..50)
            .map(|i| {
                let s = i as f64 * 0.2 - 5.0;
                Point2::new(s, 1.0 + 0.1 * s + if i % 2 == 0 { 0.01 } else { -0.01 })
            })
            .collect();
        let s = FitSettings {
            cauchy_mm: 10.0,
            max_iterations: 50,
        };
        let f = fit_template(&LineT, &[0.0, 0.0], &pts, &s).unwrap();
        assert!((f.p[0] - 1.0).abs() < 1e-3 && (f.p[1] - 0.1).abs() < 1e-3, "{:?}", f.p);
        let se = f.propagate(|p| Some([p[0]])).unwrap()[0];
        // OLS: σ/√n for the intercept at the centroid (s̄ = −0.1, near 0).
        let expect = 0.01 * (50.0f64 / 48.0).sqrt() / 50f64.sqrt() / (1.0 + 0.01f64).sqrt();
        assert!((se / expect - 1.0).abs() < 0.05, "{se} vs {expect}");
    }

    #[test]
    fn too_few_points_or_a_wrong_start_give_none() {
        let s = FitSettings {
            cauchy_mm: 0.1,
            max_iterations: 5,
        };
        assert!(fit_template(&LineT, &[0.0], &[Point2::origin(); 5], &s).is_none());
        assert!(fit_template(&LineT, &[0.0, 0.0], &[Point2::origin(); 2], &s).is_none());
    }
}
