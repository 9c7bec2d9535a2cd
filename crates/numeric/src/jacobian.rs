//! The finite-difference Jacobian.

use nalgebra::DMatrix;

use crate::NumericError;

/// The central-difference Jacobian `J[(i, k)] ≈ (rᵢ(p + h eₖ) − rᵢ(p − h eₖ)) / 2h`
/// of a residual function of `n` parameters (error O(h²)).
///
/// `residuals_moved(k, delta, out)` writes into `out` (cleared by the
/// caller or overwritten: its length after the call is what counts) the
/// residuals with parameter `k` moved by `delta` (`+h` or `−h`); how a
/// parameter moves is the caller's (a pose is moved on SE(3), a plane on its
/// sphere of normals). Errors: `h` not positive finite, `n = 0`, residual
/// vectors of varying length or with non-finite entries.
///
/// ```
/// use weldscan_numeric::central_difference_jacobian;
/// // r(p) = (sin p₀, p₀ p₁) at p = (0, 2): J = [[1, 0], [2, 0]].
/// let p = [0.0, 2.0];
/// let j = central_difference_jacobian(2, 1e-6, |k, d, out| {
///     let mut q = p;
///     q[k] += d;
///     out.clear();
///     out.extend([q[0].sin(), q[0] * q[1]]);
/// })?;
/// assert!((j[(0, 0)] - 1.0).abs() < 1e-9 && (j[(1, 0)] - 2.0).abs() < 1e-9);
/// assert!(j[(0, 1)].abs() < 1e-12 && j[(1, 1)].abs() < 1e-9);
/// # Ok::<(), weldscan_numeric::NumericError>(())
/// ```
pub fn central_difference_jacobian(
    n: usize,
    h: f64,
    mut residuals_moved: impl FnMut(usize, f64, &mut Vec<f64>),
) -> Result<DMatrix<f64>, NumericError> {
    if !(h.is_finite() && h > 0.0) {
        return Err(NumericError::BadStep { step: h });
    }
    if n == 0 {
        return Err(NumericError::NoParameters);
    }
    let (mut plus, mut minus) = (Vec::new(), Vec::new());
    let mut jacobian = DMatrix::<f64>::zeros(0, n);
    for k in 0..n {
        residuals_moved(k, h, &mut plus);
        residuals_moved(k, -h, &mut minus);
        if k == 0 {
            jacobian = DMatrix::zeros(plus.len(), n);
        }
        let m = jacobian.nrows();
        for got in [plus.len(), minus.len()] {
            if got != m {
                return Err(NumericError::ResidualLength {
                    expected: m,
                    got,
                    parameter: k,
                });
            }
        }
        for (i, (a, b)) in plus.iter().zip(&minus).enumerate() {
            let d = (a - b) / (2.0 * h);
            if !d.is_finite() {
                return Err(NumericError::NonFinite { parameter: k, row: i });
            }
            jacobian[(i, k)] = d;
        }
    }
    Ok(jacobian)
}

/// [`central_difference_jacobian`] of `residuals(p)` for a plain parameter
/// vector, moved coordinate by coordinate.
///
/// ```
/// let j = weldscan_numeric::jacobian_of(&[1.0, 2.0], 1e-6, |p| vec![p[0] + 3.0 * p[1]])?;
/// assert!((j[(0, 0)] - 1.0).abs() < 1e-9 && (j[(0, 1)] - 3.0).abs() < 1e-9);
/// # Ok::<(), weldscan_numeric::NumericError>(())
/// ```
pub fn jacobian_of(
    p: &[f64],
    h: f64,
    mut residuals: impl FnMut(&[f64]) -> Vec<f64>,
) -> Result<DMatrix<f64>, NumericError> {
    let mut moved = p.to_vec();
    central_difference_jacobian(p.len(), h, |k, delta, out| {
        moved[k] = p[k] + delta;
        *out = residuals(&moved);
        moved[k] = p[k];
    })
}
