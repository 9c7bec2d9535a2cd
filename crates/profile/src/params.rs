//! Settings and per-column results.

use crate::ProfileError;

/// How a stripe's sub-pixel row is computed from its run of pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Row of the maximum. `plateau_centre = false`: the first maximum (what
    /// the camera reports when saturated); `true`: the midpoint of the first
    /// and last pixel holding the maximum value.
    Max {
        /// Report the centre of a flat (saturated) top instead of its first pixel.
        plateau_centre: bool,
    },
    /// Midpoint of the left and right threshold crossings, each interpolated
    /// linearly between the pixels on either side; width = their distance.
    Threshold,
    /// Centre of gravity `Σ (I − b)·v / Σ (I − b)` of the run's pixels.
    Cog {
        /// Background level `b` subtracted before weighting.
        background: Background,
    },
    /// Parabola through the logarithms of the maximum and its two
    /// neighbours (exact for a sampled Gaussian). When the maximum is held
    /// by more than one pixel (a saturated or flat top, which no parabola
    /// fits), the plateau centre: the midpoint of the first and last pixel
    /// holding it.
    GaussianThreePoint,
    /// Least-squares fit of `A·exp(−(v − μ)²/(2s²)) + B` to the run and
    /// `margin` pixels either side (Gauss-Newton from the centre of gravity).
    GaussianFit {
        /// Extra pixels either side of the run included in the fit.
        margin: usize,
    },
}

impl Method {
    /// The names of [`Method::from_name`], as the examples' `--method` and
    /// a session manifest's `extraction.method` spell them.
    pub const NAMES: &'static str = "max, max-plateau, trsh, cog, cog-bg, gauss3 or gauss";

    /// The method of a command-line name: `max` (first maximum),
    /// `max-plateau`, `trsh`, `cog` (no background), `cog-bg` (threshold
    /// background), `gauss3`, `gauss` (fit with a 2-pixel margin); `None`
    /// for any other name.
    ///
    /// ```
    /// use weldscan_profile::Method;
    /// assert_eq!(Method::from_name("gauss3"), Some(Method::GaussianThreePoint));
    /// assert_eq!(Method::from_name("xyz"), None);
    /// ```
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "max" => Self::Max { plateau_centre: false },
            "max-plateau" => Self::Max { plateau_centre: true },
            "trsh" => Self::Threshold,
            "cog" => Self::Cog {
                background: Background::None,
            },
            "cog-bg" => Self::Cog {
                background: Background::Threshold,
            },
            "gauss3" => Self::GaussianThreePoint,
            "gauss" => Self::GaussianFit { margin: 2 },
            _ => return None,
        })
    }
}

/// Background subtracted in [`Method::Cog`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Background {
    /// None: plain centre of gravity of the run (the camera's COG mode).
    None,
    /// Subtract the intensity threshold.
    Threshold,
    /// Subtract a fixed level (sample units).
    Level(f64),
}

/// Which stripe to report when a column holds several runs above threshold.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PeakPolicy {
    /// Highest peak intensity (ties: larger intensity sum).
    Strongest,
    /// Most pixels above threshold (ties: higher peak).
    Widest,
    /// Nearest to the row found in the previous valid column (tracking);
    /// the strongest when there is none, or none within `max_jump` rows.
    NearestToPrevious {
        /// Largest accepted jump (rows) from the previous column's row.
        max_jump: f64,
    },
}

/// Settings of [`crate::ProfileExtractor`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileParams {
    /// Sub-pixel method.
    pub method: Method,
    /// Intensity threshold (sample units): pixels `≥ threshold` belong to a
    /// stripe.
    pub threshold: u32,
    /// Area of interest; `None` for the whole image.
    pub aoi: Option<crate::Aoi>,
    /// Multiple-peak policy.
    pub peak_policy: PeakPolicy,
    /// Narrowest accepted run (pixels above threshold).
    pub min_width: usize,
    /// Widest accepted run.
    pub max_width: usize,
}

impl Default for ProfileParams {
    /// COG without background subtraction, threshold 120 (as the recorded
    /// camera), whole image, strongest peak, runs of 1 to 64 pixels.
    fn default() -> Self {
        Self {
            method: Method::Cog {
                background: Background::None,
            },
            threshold: 120,
            aoi: None,
            peak_policy: PeakPolicy::Strongest,
            min_width: 1,
            max_width: 64,
        }
    }
}

impl ProfileParams {
    /// Checks every field: `threshold ≥ 1`, `1 ≤ min_width ≤ max_width`,
    /// `max_width + 2·margin ≤ 512` for the Gaussian fit, a finite
    /// background level, a finite positive tracking `max_jump`.
    /// [`crate::ProfileExtractor::new`] calls it first. (The area of
    /// interest and the threshold's bit depth are checked against each
    /// image.)
    ///
    /// # Errors
    ///
    /// [`ProfileError::InvalidParameter`] naming the first field out of range.
    ///
    /// ```
    /// use weldscan_profile::{ProfileError, ProfileParams};
    /// let p = ProfileParams { max_width: 0, ..Default::default() };
    /// assert!(matches!(p.validate(), Err(ProfileError::InvalidParameter { name: "max_width", .. })));
    /// ```
    pub fn validate(&self) -> Result<(), ProfileError> {
        let invalid = |name, value: f64, reason| Err(ProfileError::InvalidParameter { name, value, reason });
        if self.threshold == 0 {
            return invalid("threshold", 0.0, "must be ≥ 1");
        }
        if self.min_width == 0 {
            return invalid("min_width", 0.0, "must be ≥ 1");
        }
        if self.max_width < self.min_width {
            return invalid("max_width", self.max_width as f64, "must be ≥ min_width (and ≥ 1)");
        }
        match self.method {
            Method::GaussianFit { margin }
                if self
                    .max_width
                    .checked_add(margin.saturating_mul(2))
                    .is_none_or(|w| w > crate::MAX_FIT_WINDOW) =>
            {
                return invalid("margin", margin as f64, "max_width + 2·margin must be ≤ 512");
            }
            Method::Cog {
                background: Background::Level(b),
            } if !b.is_finite() => return invalid("background", b, "must be finite"),
            _ => {}
        }
        if let PeakPolicy::NearestToPrevious { max_jump } = self.peak_policy
            && !(max_jump.is_finite() && max_jump > 0.0)
        {
            return invalid("max_jump", max_jump, "must be finite and > 0");
        }
        Ok(())
    }
}

/// Why a column has no valid stripe.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ColumnStatus {
    /// A stripe was found.
    Valid,
    /// The column is outside the area of interest.
    #[default]
    OutsideAoi,
    /// No pixel reached the threshold.
    NoStripe,
    /// Every run was narrower than `min_width`.
    TooNarrow,
    /// Every run was wider than `max_width`.
    TooWide,
    /// The sub-pixel estimate failed (flat or non-Gaussian data, estimate
    /// outside the run).
    FitFailed,
}

/// The stripe found in one column.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ColumnResult {
    /// Valid, or the reason it is not.
    pub status: ColumnStatus,
    /// Sub-pixel row (0 = centre of the top image row); 0 when invalid.
    pub row: f64,
    /// Peak intensity of the chosen run (sample units).
    pub intensity: f64,
    /// Stripe width (pixels): threshold-crossing distance for
    /// [`Method::Threshold`], `2·√(2 ln 2)·s` (FWHM) for the Gaussian fit, the
    /// run length otherwise.
    pub width: f64,
    /// Runs above threshold seen in the column (all, including rejected ones).
    pub peaks: u16,
}

impl ColumnResult {
    /// `status == Valid`.
    pub fn is_valid(&self) -> bool {
        self.status == ColumnStatus::Valid
    }
}
