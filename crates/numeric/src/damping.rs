//! The damping schedule of a Levenberg-Marquardt minimiser (Marquardt 1963,
//! with Nielsen's gentle decrease): the least-squares refinements of this
//! workspace (inverse kinematics, camera calibration, hand-eye and the
//! laser plane) share it, each with its own step solve
//! (the dense ones, hand-eye and the joint laser refinement, with
//! [`marquardt_step`]).

use nalgebra::{DMatrix, DVector};

/// What one damped step gave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Trial<T> {
    /// The damped system could not be solved (or the step left the valid
    /// parameter domain): damp much harder.
    Singular,
    /// The step does not lower the cost: damp harder.
    Worse,
    /// The step lowers the cost; `T` carries what the caller needs to take
    /// it.
    Better(T),
}

/// Levenberg-Marquardt damping λ: ×10 after a singular system, ×4 after a
/// rejected step, ÷3 (not below a floor) after an accepted one.
///
/// ```
/// use weldscan_numeric::{Damping, Trial};
/// // Minimise (x − 3)² by damped Newton steps x ← x − g / (h (1 + λ)).
/// let mut x = 0.0f64;
/// let mut damping = Damping::new(1e-3, 1e-12, 10);
/// for _ in 0..50 {
///     let cost = (x - 3.0).powi(2);
///     let Some(next) = damping.step(|lambda| {
///         let trial = x - 2.0 * (x - 3.0) / (2.0 * (1.0 + lambda));
///         if (trial - 3.0).powi(2) < cost { Trial::Better(trial) } else { Trial::Worse }
///     }) else {
///         break;
///     };
///     x = next;
/// }
/// assert!((x - 3.0).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Damping {
    lambda: f64,
    floor: f64,
    tries: usize,
}

impl Damping {
    /// Starts at `lambda` (> 0), never decreases below `floor` and gives up
    /// an iteration after `tries` failed trials.
    pub fn new(lambda: f64, floor: f64, tries: usize) -> Self {
        Self { lambda, floor, tries }
    }

    /// The current damping.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// One iteration: calls `trial` with growing damping until a step
    /// lowers the cost, then relaxes the damping and returns that step;
    /// `None` when every try failed (the minimiser has converged or is
    /// stuck).
    pub fn step<T>(&mut self, mut trial: impl FnMut(f64) -> Trial<T>) -> Option<T> {
        for _ in 0..self.tries {
            match trial(self.lambda) {
                Trial::Singular => self.lambda *= 10.0,
                Trial::Worse => self.lambda *= 4.0,
                Trial::Better(t) => {
                    self.lambda = (self.lambda / 3.0).max(self.floor);
                    return Some(t);
                }
            }
        }
        None
    }
}

/// The Marquardt step of a dense problem: solves
/// `(JᵀJ + λ · diag(JᵀJ)) δ = −Jᵀr` (diagonal entries floored at 1e-12, so
/// a parameter the residuals ignore is still damped); `None` when the
/// damped system is not positive definite, or when `jtj` is not square or
/// `jtr` not of its size.
///
/// ```
/// use nalgebra::{DMatrix, DVector};
/// // r = (x − 2, 3y): JᵀJ = diag(1, 9), Jᵀr = (−2, 0) at the origin.
/// let jtj = DMatrix::from_diagonal(&DVector::from_vec(vec![1.0, 9.0]));
/// let jtr = DVector::from_vec(vec![-2.0, 0.0]);
/// let step = weldscan_numeric::marquardt_step(&jtj, &jtr, 1.0).unwrap();
/// assert!((step[0] - 1.0).abs() < 1e-12 && step[1] == 0.0);
/// ```
pub fn marquardt_step(jtj: &DMatrix<f64>, jtr: &DVector<f64>, lambda: f64) -> Option<DVector<f64>> {
    if !jtj.is_square() || jtr.len() != jtj.nrows() {
        return None;
    }
    let mut a = jtj.clone();
    for k in 0..a.nrows().min(a.ncols()) {
        a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
    }
    Some(a.cholesky()?.solve(&(-jtr)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_schedule_grows_and_relaxes_as_documented() {
        let mut d = Damping::new(1.0, 0.5, 3);
        let mut seen = Vec::new();
        let outcomes = [Trial::Singular, Trial::Worse, Trial::Better(7)];
        let mut k = 0;
        assert_eq!(
            d.step(|l| {
                seen.push(l);
                k += 1;
                outcomes[k - 1]
            }),
            Some(7)
        );
        assert_eq!(seen, vec![1.0, 10.0, 40.0]);
        assert!((d.lambda() - 40.0 / 3.0).abs() < 1e-12);
        // Relaxation stops at the floor; all tries failing gives None.
        let mut d = Damping::new(1.0, 0.5, 2);
        assert_eq!(d.step(|_| Trial::Better(())), Some(()));
        assert_eq!(d.lambda(), 0.5);
        assert_eq!(d.step::<()>(|_| Trial::Worse), None);
        assert_eq!(d.lambda(), 8.0);
    }
}
