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
//! A template may add circular arcs (the rounded root of a U or J): a
//! point's residual to an arc is `|q − c| − R` where its direction from the
//! centre lies within the arc's span (else the arc's end points, which the
//! chains hold, are nearer), moving with the centre as `−(q − c)/|q − c|`
//! and with the radius as `−1`; the arcs' centres and radii are
//! differentiated by the parameters like the vertices.
//!
//! The covariance of the parameters is `σ² (JᵀWJ)⁻¹` (a pseudo-inverse:
//! directions the points leave free get no variance), `σ²` the weighted
//! residual variance `Σ w r² / (n − k)`.

use nalgebra::{DMatrix, DVector, Point2, Vector2};
use weldscan_numeric::{Damping, Trial, marquardt_step};

/// Open polylines of a template: each chain's consecutive vertices are
/// joined by segments.
pub(super) type Chains = Vec<Vec<Point2<f64>>>;

/// A circular arc of a template: centre, radius and the unit directions
/// from the centre to its ends (the shorter way round from `from` to
/// `to`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct TemplateArc {
    pub(super) centre: Point2<f64>,
    pub(super) radius: f64,
    pub(super) from: Vector2<f64>,
    pub(super) to: Vector2<f64>,
}

impl TemplateArc {
    /// Whether the direction `d` from the centre lies within the span.
    fn spans(&self, d: &Vector2<f64>) -> bool {
        let s = self.from.perp(&self.to).signum();
        self.from.perp(d) * s >= 0.0 && d.perp(&self.to) * s >= 0.0
    }
}

/// A parametric profile model.
pub(super) trait Template {
    /// Number of parameters.
    fn len(&self) -> usize;
    /// The chains of parameters `p`; `None` outside the model's domain.
    fn chains(&self, p: &[f64]) -> Option<Chains>;
    /// The arcs of parameters `p` (none by default); `None` outside the
    /// model's domain.
    fn arcs(&self, _p: &[f64]) -> Option<Vec<TemplateArc>> {
        Some(Vec::new())
    }
    /// The chains and arcs of parameters `p` (a template with arcs may
    /// compute their common geometry once).
    fn shape(&self, p: &[f64]) -> Option<(Chains, Vec<TemplateArc>)> {
        Some((self.chains(p)?, self.arcs(p)?))
    }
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
    /// Their covariance `σ² (JᵀWJ)⁺` (pseudo-inverse); `None` when it
    /// cannot be computed.
    pub(super) covariance: Option<DMatrix<f64>>,
    /// Robust cost `Σ ρ(r)` at `p` (mm²).
    pub(super) cost: f64,
    /// Number of points fitted.
    pub(super) n: usize,
    /// Largest absolute residual at `p` (mm).
    pub(super) max_residual: f64,
}

/// The segments of chains and the arcs, ready for nearest-point queries.
struct Segments(Vec<Prepared>, Vec<TemplateArc>);

/// The feature of a template nearest a point.
enum Nearest {
    /// A segment: chain, index of its first vertex, foot parameter `u`.
    Segment(usize, usize, f64),
    /// An arc (its index).
    Arc(usize),
}

/// One prepared segment: chain, index of its first vertex, that vertex,
/// the direction to the next, 1 / squared length (0 for a point).
type Prepared = (usize, usize, Point2<f64>, Vector2<f64>, f64);

impl Segments {
    fn new(chains: &Chains, arcs: Vec<TemplateArc>) -> Self {
        let mut v = Vec::with_capacity(chains.iter().map(Vec::len).sum());
        for (c, chain) in chains.iter().enumerate() {
            if chain.len() == 1 {
                v.push((c, 0, chain[0], Vector2::zeros(), 0.0));
            }
            for i in 0..chain.len().saturating_sub(1) {
                let ab = chain[i + 1] - chain[i];
                let l2 = ab.norm_squared();
                v.push((c, i, chain[i], ab, if l2 > 1e-24 { 1.0 / l2 } else { 0.0 }));
            }
        }
        Self(v, arcs)
    }

    /// Nearest feature to `q`, with the signed distance to a segment's line
    /// for an interior foot, the distance to the nearer end point, or
    /// `|q − c| − R` to an arc, and the gradient of that distance by `q`.
    fn nearest(&self, q: &Point2<f64>) -> Option<(Nearest, f64, Vector2<f64>)> {
        let mut best: Option<(usize, f64, f64)> = None;
        for (k, &(_, _, a, ab, inv)) in self.0.iter().enumerate() {
            let d = q - a;
            let u = (d.dot(&ab) * inv).clamp(0.0, 1.0);
            let d2 = (d - ab * u).norm_squared();
            if best.is_none_or(|b| d2 < b.2) {
                best = Some((k, u, d2));
            }
        }
        let mut arc: Option<(usize, f64, f64, Vector2<f64>)> = None;
        for (k, a) in self.1.iter().enumerate() {
            let d = q - a.centre;
            let n = d.norm();
            if n > 1e-12 && a.spans(&d) {
                let r = n - a.radius;
                if arc.is_none_or(|b| r * r < b.1 * b.1) {
                    arc = Some((k, r, r * r, d / n));
                }
            }
        }
        if let Some((k, r, r2, g)) = arc
            && best.is_none_or(|b| r2 < b.2)
        {
            return Some((Nearest::Arc(k), r, g));
        }
        let (k, u, _) = best?;
        let (c, i, a, ab, inv) = self.0[k];
        if u > 0.0 && u < 1.0 && inv > 0.0 {
            let n = Vector2::new(-ab.y, ab.x) * inv.sqrt();
            Some((Nearest::Segment(c, i, u), n.dot(&(q - a)), n))
        } else {
            let v = if u >= 1.0 { a + ab } else { a };
            let d = q - v;
            let r = d.norm();
            let g = if r > 1e-12 { d / r } else { Vector2::zeros() };
            Some((Nearest::Segment(c, i, u), r, g))
        }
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
    let (chains, arcs) = t.shape(p)?;
    let segments = Segments::new(&chains, arcs);
    let mut s = 0.0;
    for q in points {
        s += rho(segments.nearest(q)?.1, c);
    }
    Some(s)
}

/// The normal equations `JᵀWJ`, `JᵀWr` at `p`, with `Σ w r²` and the
/// largest `|r|`.
fn normal_equations(
    t: &dyn Template,
    p: &[f64],
    points: &[Point2<f64>],
    c: f64,
) -> Option<(DMatrix<f64>, DVector<f64>, f64, f64)> {
    let k = t.len();
    let (chains, arcs) = t.shape(p)?;
    // Derivatives of every vertex by every parameter (central differences).
    let mut dv: Vec<Vec<Vec<Vector2<f64>>>> = chains
        .iter()
        .map(|ch| vec![vec![Vector2::zeros(); k]; ch.len()])
        .collect();
    // Derivatives of every arc's centre and radius by every parameter.
    let mut da: Vec<Vec<(Vector2<f64>, f64)>> = vec![vec![(Vector2::zeros(), 0.0); k]; arcs.len()];
    let mut q = p.to_vec();
    for j in 0..k {
        let h = 1e-6 * (1.0 + p[j].abs());
        q[j] = p[j] + h;
        let (plus, arcs_plus) = t.shape(&q)?;
        q[j] = p[j] - h;
        let (minus, arcs_minus) = t.shape(&q)?;
        q[j] = p[j];
        for (ci, ch) in dv.iter_mut().enumerate() {
            for (vi, d) in ch.iter_mut().enumerate() {
                d[j] = (plus.get(ci)?.get(vi)? - minus.get(ci)?.get(vi)?) / (2.0 * h);
            }
        }
        for (ai, d) in da.iter_mut().enumerate() {
            let (a, b) = (arcs_plus.get(ai)?, arcs_minus.get(ai)?);
            d[j] = ((a.centre - b.centre) / (2.0 * h), (a.radius - b.radius) / (2.0 * h));
        }
    }
    let segments = Segments::new(&chains, arcs);
    // Accumulated in plain arrays over each row's non-zero entries (a
    // point moves with the few parameters of its segment's two vertices).
    let mut jtj = vec![0.0; k * k];
    let mut jtr = vec![0.0; k];
    let mut nz: Vec<(usize, f64)> = Vec::with_capacity(k);
    let (mut wrr, mut max_residual) = (0.0, 0.0f64);
    for pt in points {
        let (feature, r, g) = segments.nearest(pt)?;
        max_residual = max_residual.max(r.abs());
        let w = weight(r, c);
        wrr += w * r * r;
        nz.clear();
        match feature {
            Nearest::Segment(ci, i, u) => {
                let ch = &dv[ci];
                let last = ch.len() - 1;
                let (ia, ib) = (i, (i + 1).min(last));
                // ∂r/∂a = −(1 − u) g, ∂r/∂b = −u g (an end point: all on it).
                let (wa, wb) = if ia == ib { (1.0, 0.0) } else { (1.0 - u, u) };
                for (j, (da, db)) in ch[ia].iter().zip(&ch[ib]).enumerate() {
                    let v = -(wa * g.dot(da) + wb * g.dot(db));
                    if v != 0.0 {
                        nz.push((j, v));
                    }
                }
            }
            // ∂r/∂c = −g, ∂r/∂R = −1.
            Nearest::Arc(ai) => {
                for (j, (dc, dr)) in da[ai].iter().enumerate() {
                    let v = -(g.dot(dc) + dr);
                    if v != 0.0 {
                        nz.push((j, v));
                    }
                }
            }
        }
        for (x, &(a, va)) in nz.iter().enumerate() {
            jtr[a] += w * va * r;
            for &(b, vb) in &nz[x..] {
                jtj[a * k + b] += w * va * vb;
            }
        }
    }
    let jtj = DMatrix::from_fn(k, k, |a, b| if a <= b { jtj[a * k + b] } else { jtj[b * k + a] });
    let jtr = DVector::from_vec(jtr);
    Some((jtj, jtr, wrr, max_residual))
}

/// When a fit has converged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Stop {
    /// The cost falls by less than a millionth of itself, or the step is
    /// below a nanometre (or a nanoradian).
    Tight,
    /// As [`Stop::Tight`], or the cost falls by less than this fraction of
    /// the residual variance `σ² = 2Σρ / (n − k)`: the reweighted steps
    /// converge linearly (points off the model keep their Cauchy weights'
    /// curvature out of the normal equations), and what such a fall leaves
    /// moves the parameters by a small fraction of their standard errors.
    Variance(f64),
}

/// Fits template `t` to `points` from `start` until [`Stop::Tight`];
/// `None` when the start lies outside the model's domain or fewer points
/// than parameters are given.
pub(super) fn fit_template(
    t: &dyn Template,
    start: &[f64],
    points: &[Point2<f64>],
    s: &FitSettings,
) -> Option<TemplateFit> {
    fit_template_until(t, start, points, s, Stop::Tight)
}

/// [`fit_template`] with the convergence test `stop`.
pub(super) fn fit_template_until(
    t: &dyn Template,
    start: &[f64],
    points: &[Point2<f64>],
    s: &FitSettings,
    stop: Stop,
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
        let (jtj, jtr, ..) = normal_equations(t, &p, points, c)?;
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
        // Converged: the cost falls by less than a millionth, or the step
        // is below a nanometre (or a nanoradian).
        let enough = match stop {
            Stop::Tight => false,
            Stop::Variance(f) => gain <= f * 2.0 * cost / (points.len() - k) as f64,
        };
        if gain <= 1e-6 * cost || size < 1e-6 || enough {
            break;
        }
    }
    let (jtj, _, wrr, max_residual) = normal_equations(t, &p, points, c)?;
    let dof = (points.len() - k) as f64;
    // A pseudo-inverse: a direction the points do not constrain (a flank
    // end held on the floor) moves nothing derived and gets no variance.
    let scale = jtj.diagonal().max().max(1e-300);
    let covariance = jtj.pseudo_inverse(1e-12 * scale).ok().map(|inv| inv * (wrr / dof));
    Some(TemplateFit {
        p,
        covariance,
        cost,
        n: points.len(),
        max_residual,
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

/// The points' bounding box grown by a margin: where a fitted model's
/// corners must stay (a fit whose corners leave it has diverged).
pub(super) struct Extent {
    lo: Point2<f64>,
    hi: Point2<f64>,
}

impl Extent {
    /// The box of `points` grown by `margin` (mm); `None` without points.
    pub(super) fn of(points: &[Point2<f64>], margin: f64) -> Option<Self> {
        let first = *points.first()?;
        let (lo, hi) = points.iter().fold((first, first), |(lo, hi), p| {
            (
                Point2::new(lo.x.min(p.x), lo.y.min(p.y)),
                Point2::new(hi.x.max(p.x), hi.y.max(p.y)),
            )
        });
        let m = Vector2::new(margin, margin);
        Some(Self { lo: lo - m, hi: hi + m })
    }

    /// Whether `c` lies within the box.
    pub(super) fn holds(&self, c: &Point2<f64>) -> bool {
        c.x >= self.lo.x && c.x <= self.hi.x && c.y >= self.lo.y && c.y <= self.hi.y
    }
}

/// Test helpers shared by the models' tests.
#[cfg(test)]
pub(super) mod testing {
    use super::*;

    /// A simulated profile of `profile/testdata/` (`s h` lines, `#`
    /// comments).
    pub(in crate::profile) fn testdata(text: &str) -> Vec<Point2<f64>> {
        text.lines()
            .filter(|l| !l.starts_with('#'))
            .filter_map(|l| {
                let mut v = l.split_whitespace().filter_map(|x| x.parse::<f64>().ok());
                Some(Point2::new(v.next()?, v.next()?))
            })
            .collect()
    }

    /// Samples of `h(s)` every 0.05 mm over ±40 mm, offset by half a
    /// spacing from the integers (an edge at an integer lies midway).
    pub(in crate::profile) fn sampled(h: impl Fn(f64) -> Option<f64>) -> Vec<Point2<f64>> {
        (0..1600)
            .map(|k| -40.025 + 0.05 * k as f64)
            .filter_map(|s| h(s).map(|v| Point2::new(s, v)))
            .collect()
    }

    /// The surface of template `t` at parameters `p` seen from above:
    /// vertical rays every `step` over ±30 mm, the highest chain or arc
    /// (its lower half, within its span) crossing each.
    pub(in crate::profile) fn ray_profile(t: &dyn Template, p: &[f64], step: f64) -> Vec<Point2<f64>> {
        let chains = t.chains(p).unwrap();
        let arcs = t.arcs(p).unwrap();
        let mut out = Vec::new();
        let mut s = -30.0;
        while s <= 30.0 {
            let mut best: Option<f64> = None;
            for a in &arcs {
                let dx = s - a.centre.x;
                if dx.abs() < a.radius {
                    let h = a.centre.y - (a.radius * a.radius - dx * dx).sqrt();
                    if a.spans(&Vector2::new(dx, h - a.centre.y)) {
                        best = Some(best.map_or(h, |x: f64| x.max(h)));
                    }
                }
            }
            for ch in &chains {
                for w in ch.windows(2) {
                    let (a, b) = (w[0], w[1]);
                    if (a.x - s) * (b.x - s) <= 0.0 && (b.x - a.x).abs() > 1e-9 {
                        let h = a.y + (b.y - a.y) * (s - a.x) / (b.x - a.x);
                        best = Some(best.map_or(h, |x: f64| x.max(h)));
                    }
                }
            }
            if let Some(h) = best {
                out.push(Point2::new(s, h));
            }
            s += step;
        }
        out
    }

    /// A seeded standard normal draw (xorshift64* and Box–Muller).
    pub(in crate::profile) fn normal(state: &mut u64) -> f64 {
        let mut uniform = || {
            *state ^= *state >> 12;
            *state ^= *state << 25;
            *state ^= *state >> 27;
            ((state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (a, b) = (uniform(), uniform());
        (-2.0 * a.ln()).sqrt() * (std::f64::consts::TAU * b).cos()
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
