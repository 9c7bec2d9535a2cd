//! Residual statistics.

use crate::GeometryError;

/// Summary of a set of residuals (e.g. signed point-to-plane distances, mm).
///
/// ```
/// let s = weldscan_geometry::ResidualStats::from_residuals(&[1.0, -1.0, 2.0, -2.0])?;
/// assert_eq!(s.mean_abs, 1.5);
/// assert_eq!(s.max_abs, 2.0);
/// assert!((s.rms - 2.5f64.sqrt()).abs() < 1e-15);
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResidualStats {
    /// Number of residuals.
    pub count: usize,
    /// Mean of the signed residuals.
    pub mean: f64,
    /// Mean of `|r|`.
    pub mean_abs: f64,
    /// Root mean square `sqrt(Σ r² / n)`.
    pub rms: f64,
    /// Largest `|r|`.
    pub max_abs: f64,
    /// Sample standard deviation of the signed residuals (`n − 1` in the
    /// denominator; 0 for a single residual).
    pub std_dev: f64,
}

impl ResidualStats {
    /// Statistics of `residuals`; errors on an empty slice or non-finite values.
    pub fn from_residuals(residuals: &[f64]) -> Result<Self, GeometryError> {
        Self::from_values(residuals.iter().copied())
    }

    /// Statistics of residuals given by an iterator.
    pub fn from_values(residuals: impl IntoIterator<Item = f64>) -> Result<Self, GeometryError> {
        // Welford's update for mean and variance: no cancellation when the
        // mean is large compared with the spread.
        let (mut n, mut mean, mut m2, mut sum_abs, mut sum_sq, mut max_abs) = (0usize, 0.0, 0.0, 0.0, 0.0, 0.0f64);
        for r in residuals {
            if !r.is_finite() {
                return Err(GeometryError::NonFinite { what: "residual" });
            }
            n += 1;
            let delta = r - mean;
            mean += delta / n as f64;
            m2 += delta * (r - mean);
            sum_abs += r.abs();
            sum_sq += r * r;
            max_abs = max_abs.max(r.abs());
        }
        if n == 0 {
            return Err(GeometryError::TooFewPoints {
                what: "residual statistics",
                got: 0,
                need: 1,
            });
        }
        let nf = n as f64;
        let var = if n > 1 { m2 / (nf - 1.0) } else { 0.0 };
        Ok(Self {
            count: n,
            mean,
            mean_abs: sum_abs / nf,
            rms: (sum_sq / nf).sqrt(),
            max_abs,
            std_dev: var.sqrt(),
        })
    }

    /// The statistics of two sets of residuals together (Chan, Golub &
    /// LeVeque's update of the variance: no cancellation however large the
    /// means), e.g. of the chunks of a large set computed in parallel.
    ///
    /// ```
    /// use weldscan_geometry::ResidualStats;
    /// let all = ResidualStats::from_residuals(&[1.0, -1.0, 2.0, -2.0, 7.0])?;
    /// let a = ResidualStats::from_residuals(&[1.0, -1.0])?;
    /// let b = ResidualStats::from_residuals(&[2.0, -2.0, 7.0])?;
    /// let merged = a.merge(&b);
    /// assert_eq!(merged.count, 5);
    /// assert_eq!(merged.max_abs, 7.0);
    /// assert!((merged.mean - all.mean).abs() < 1e-15 && (merged.std_dev - all.std_dev).abs() < 1e-14);
    /// assert!((merged.rms - all.rms).abs() < 1e-14 && (merged.mean_abs - all.mean_abs).abs() < 1e-15);
    /// # Ok::<(), weldscan_geometry::GeometryError>(())
    /// ```
    pub fn merge(&self, other: &ResidualStats) -> ResidualStats {
        if other.count == 0 {
            return *self;
        }
        if self.count == 0 {
            return *other;
        }
        let (na, nb) = (self.count as f64, other.count as f64);
        let n = na + nb;
        // Σ (r − mean)² of each set, from its sample standard deviation.
        let m2 = |s: &ResidualStats, k: f64| {
            if s.count > 1 {
                s.std_dev * s.std_dev * (k - 1.0)
            } else {
                0.0
            }
        };
        let delta = other.mean - self.mean;
        let m2 = m2(self, na) + m2(other, nb) + delta * delta * na * nb / n;
        let count = self.count + other.count;
        ResidualStats {
            count,
            mean: self.mean + delta * nb / n,
            mean_abs: (self.mean_abs * na + other.mean_abs * nb) / n,
            rms: ((self.rms * self.rms * na + other.rms * other.rms * nb) / n).sqrt(),
            max_abs: self.max_abs.max(other.max_abs),
            std_dev: if count > 1 { (m2 / (n - 1.0)).sqrt() } else { 0.0 },
        }
    }
}
