//! The laser line across a checkerboard image, found with the profile
//! crate, as the [`Exclusion`] of the board detector: corners whose
//! refinement window it crosses are left out of the camera calibration.
//!
//! A board image is exposed for the board, not for the laser: the stripe is
//! a narrow ridge on top of dark and light squares (saturated where the
//! squares are already light). Each column's ridge response
//! `I(v) − max(I(v − d), I(v + d))` is positive only on something brighter
//! than both its neighbours at `d` rows, never on a square's edge (a step is
//! monotonic); the profile crate's centre of gravity finds the stripe in
//! that response. Short, isolated pieces (specks, glints) are dropped, and
//! gaps where the stripe is invisible (on saturated light squares) are
//! bridged by straight segments, since a corner next to such a gap still
//! has the stripe in its window.

use nalgebra::Point2;
use weldscan_camera::Exclusion;
use weldscan_profile::{Background, ColumnResult, ImageView, Method, PeakPolicy, ProfileExtractor, ProfileParams};

use crate::Error;

/// Settings of [`find_board_stripe`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoardStripeParams {
    /// Row offset `d` (px, ≥ 1) of the ridge response: more than half the
    /// stripe's full width (saturated plateau included), less than half a
    /// square.
    pub ridge_offset_px: usize,
    /// Smallest ridge response (grey levels, 1–255) of a stripe pixel.
    pub min_ridge: u8,
    /// Widest stripe run (px, ≥ 1) across a column.
    pub max_width_px: usize,
    /// Pieces of the stripe (consecutive columns within `max_step_px` rows
    /// of each other) shorter than this many columns (≥ 1) are dropped.
    pub min_piece_columns: usize,
    /// Largest row step (px, > 0) between neighbouring columns of a piece.
    pub max_step_px: f64,
    /// Gaps along the image columns up to this length (px, ≥ 0) between
    /// pieces are bridged by a straight segment.
    pub max_gap_px: f64,
    /// Added to half the stripe's measured width (90th percentile of the
    /// columns' run lengths) for the band's half-width (px, ≥ 0): the blur
    /// halo beyond the run.
    pub margin_px: f64,
}

impl Default for BoardStripeParams {
    /// Ridge offset 16 px, response ≥ 20 grey levels, runs up to 40 px,
    /// pieces of ≥ 10 columns with steps ≤ 2 px, gaps up to 300 px
    /// bridged, margin 3 px. (The kr16-vgroove-2019 images: a saturated
    /// stripe about 15 px wide plus a halo, squares about 110 px.)
    fn default() -> Self {
        Self {
            ridge_offset_px: 16,
            min_ridge: 20,
            max_width_px: 40,
            min_piece_columns: 10,
            max_step_px: 2.0,
            max_gap_px: 300.0,
            margin_px: 3.0,
        }
    }
}

impl BoardStripeParams {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), Error> {
        let bad = |name: &'static str, value: String, reason: &'static str| {
            Err(Error::InvalidSetting { name, value, reason })
        };
        if self.ridge_offset_px == 0 {
            return bad("ridge_offset_px", "0".into(), "must be ≥ 1");
        }
        if self.min_ridge == 0 {
            return bad("min_ridge", "0".into(), "must be in 1–255");
        }
        if self.max_width_px == 0 {
            return bad("max_width_px", "0".into(), "must be ≥ 1");
        }
        if self.min_piece_columns == 0 {
            return bad("min_piece_columns", "0".into(), "must be ≥ 1");
        }
        if !(self.max_step_px.is_finite() && self.max_step_px > 0.0) {
            return bad("max_step_px", self.max_step_px.to_string(), "must be finite and > 0");
        }
        for (name, v) in [("max_gap_px", self.max_gap_px), ("margin_px", self.margin_px)] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v.to_string(), "must be finite and ≥ 0");
            }
        }
        Ok(())
    }
}

/// The laser stripe in an 8-bit board image (`width × height`, row-major,
/// no padding) as an [`Exclusion`]: one point per column where the stripe
/// was found or bridged, and the band's half-width from the stripe's
/// measured width. No stripe found gives an empty exclusion.
///
/// # Errors
///
/// [`Error::InvalidSetting`] for parameters out of range,
/// [`Error::Profile`] for an image buffer that does not match its size.
///
/// ```
/// use weldscan::board_stripe::{BoardStripeParams, find_board_stripe};
/// // Light squares (200) and dark squares (30) of 40 px, a 3-px stripe on row 61.
/// let (w, h) = (200, 120);
/// let mut img: Vec<u8> = (0..w * h)
///     .map(|k| if ((k % w) / 40 + (k / w) / 40) % 2 == 0 { 200 } else { 30 })
///     .collect();
/// for u in 0..w {
///     for v in 60..63 {
///         img[v * w + u] = img[v * w + u].saturating_add(120);
///     }
/// }
/// let stripe = find_board_stripe(&img, w, h, &BoardStripeParams::default())?;
/// assert_eq!(stripe.points.len(), w);
/// assert!(stripe.points.iter().all(|p| (p.y - 61.0).abs() < 0.01));
/// # Ok::<(), weldscan::Error>(())
/// ```
pub fn find_board_stripe(
    data: &[u8],
    width: usize,
    height: usize,
    params: &BoardStripeParams,
) -> Result<Exclusion, Error> {
    params.validate()?;
    // Checks the buffer against the size.
    ImageView::new(data, width, height, width)?;
    let d = params.ridge_offset_px;
    let mut ridge = vec![0u8; width * height];
    for v in d..height.saturating_sub(d) {
        for u in 0..width {
            let at = |row: usize| data[row * width + u];
            let r = at(v) as i32 - at(v - d).max(at(v + d)) as i32;
            ridge[v * width + u] = r.clamp(0, 255) as u8;
        }
    }
    let mut extractor = ProfileExtractor::new(ProfileParams {
        method: Method::Cog {
            background: Background::Threshold,
        },
        threshold: params.min_ridge as u32,
        aoi: None,
        peak_policy: PeakPolicy::Strongest,
        min_width: 1,
        max_width: params.max_width_px,
    })?;
    let mut out = vec![ColumnResult::default(); width];
    extractor.extract(&ImageView::new(&ridge, width, height, width)?, &mut out)?;
    let found: Vec<(Point2<f64>, f64)> = out
        .iter()
        .enumerate()
        .filter(|(_, c)| c.is_valid())
        .map(|(u, c)| (Point2::new(u as f64, c.row), c.width))
        .collect();
    // Pieces: runs of neighbouring columns with small row steps.
    let mut pieces: Vec<Vec<(Point2<f64>, f64)>> = Vec::new();
    for p in found {
        match pieces.last_mut() {
            Some(piece)
                if piece
                    .last()
                    .is_some_and(|q| p.0.x - q.0.x <= 1.5 && (p.0.y - q.0.y).abs() <= params.max_step_px) =>
            {
                piece.push(p)
            }
            _ => pieces.push(vec![p]),
        }
    }
    pieces.retain(|piece| piece.len() >= params.min_piece_columns);
    let mut widths: Vec<f64> = pieces.iter().flatten().map(|p| p.1).collect();
    widths.sort_by(f64::total_cmp);
    let half_width_px = widths
        .get((widths.len() * 9 / 10).min(widths.len().saturating_sub(1)))
        .map_or(0.0, |w| 0.5 * w)
        + params.margin_px;
    let mut points: Vec<Point2<f64>> = Vec::new();
    for piece in &pieces {
        if let (Some(last), Some(first)) = (points.last().copied(), piece.first()) {
            let gap = first.0.x - last.x;
            if gap > 1.0 && gap <= params.max_gap_px {
                let steps = gap.ceil() as usize;
                points.extend((1..steps).map(|k| {
                    let t = k as f64 / steps as f64;
                    Point2::new(last.x + t * gap, last.y + t * (first.0.y - last.y))
                }));
            }
        }
        points.extend(piece.iter().map(|p| p.0));
    }
    Ok(Exclusion { points, half_width_px })
}
