//! Checkerboard detection: ChESS corner response (Bennett & Lasenby 2014,
//! "ChESS – Quick and robust detection of chess-board features"), grid
//! growing from a seed with local lattice vectors, and gradient-based
//! sub-pixel refinement (Förstner 1987; the method of OpenCV's
//! `cornerSubPix`).
//!
//! # Origin, orientation and the 180° ambiguity
//!
//! Corners are returned row-major for a grid of `cols × rows` inner corners,
//! `corners[r * cols + c]`, with the board frame's x along `c` and y along
//! `r`, and z = x × y pointing away from the camera (the ordering is chosen
//! so that x then y turn clockwise in the image). Number the board's
//! `(cols + 1) × (rows + 1)` squares `(i, j)`, `i` along x, so that square
//! `(0, 0)` lies diagonally outside corner 0 and corner `(c, r)` is shared
//! by squares `(c, r)`, `(c + 1, r)`, `(c, r + 1)`, `(c + 1, r + 1)`.
//!
//! **Origin convention:** corner 0 is the inner corner next to a *dark*
//! outer corner square, that is, square `(0, 0)` is dark. A half turn about
//! the board normal maps square `(i, j)` to `(cols − i, rows − j)`, whose
//! colour parity differs by `cols + rows`. So:
//!
//! * when exactly one of the square counts `cols + 1`, `rows + 1` is even
//!   (`cols + rows` odd: 9 × 6, 8 × 5, 7 × 4, 11 × 8 inner corners), the
//!   two corners at the ends of the grid's diagonal have squares of
//!   different colours outside them; the colours fix the origin,
//!   [`Checkerboard::ambiguous_180`] is `false` and the ordering is the same
//!   in every view of the board;
//! * when both are odd or both are even (10 × 6, 7 × 5), the pattern is the
//!   same turned by 180° and no detector can tell the two orderings apart:
//!   `ambiguous_180` is `true`, the one whose corner 0 is nearest the
//!   image's top-left is returned, and [`Checkerboard::turned_180`] gives
//!   the other for a caller (such as hand-eye calibration) that resolves it
//!   with outside knowledge. (A board with an even number of squares along
//!   *both* sides is symmetric too, although its corner squares differ in
//!   colour pairwise.)
//!
//! OpenCV's `findChessboardCorners(image, (cols, rows))` lists its corners
//! in the same layout, row by row, `cols` per row; but it picks the first
//! corner by the grid's position in the image, not by the square colours,
//! so on an asymmetric board its list is ours or ours reversed
//! (`corners.iter().rev()`), depending on the view; its handedness is not
//! fixed either. Compare with OpenCV after putting both in our order.
//!
//! # Verification and corner flaws
//!
//! A grid of the requested size is a board only when it passes geometric
//! and photometric checks ([`BoardRejection`] says which failed): regular
//! steps between neighbouring corners, one homography for all corners,
//! alternating dark and light squares, and no further alternating squares
//! beyond any side (a larger board of which this would be a part).
//! Corners that are found but unfit for calibration are kept in the list
//! and flagged with a [`CornerFlaw`]: under the caller's [`Exclusion`] (the
//! laser stripe), a refinement window that is not point-symmetric about the
//! corner, or a position off the local grid.

mod corner_check;
mod grid;
mod response;
mod subpix;
mod verify;

use nalgebra::Point2;

use crate::CameraError;

/// A borrowed 8-bit grayscale image, row-major with stride.
#[derive(Debug, Clone, Copy)]
pub struct GrayImage<'a> {
    data: &'a [u8],
    width: usize,
    height: usize,
    stride: usize,
}

impl<'a> GrayImage<'a> {
    /// Wraps a buffer; errors when it is shorter than `(height − 1)·stride + width`,
    /// a size is zero, or `stride < width`.
    pub fn new(data: &'a [u8], width: usize, height: usize, stride: usize) -> Result<Self, CameraError> {
        let need = if width == 0 || height == 0 || stride < width {
            usize::MAX
        } else {
            (height - 1)
                .checked_mul(stride)
                .and_then(|n| n.checked_add(width))
                .unwrap_or(usize::MAX)
        };
        if data.len() < need || need == usize::MAX {
            return Err(CameraError::BadImage {
                got: data.len(),
                need,
                width,
                height,
            });
        }
        Ok(Self {
            data,
            width,
            height,
            stride,
        })
    }

    /// Width.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height.
    pub fn height(&self) -> usize {
        self.height
    }

    pub(crate) fn at(&self, u: usize, v: usize) -> u8 {
        self.data[v * self.stride + u]
    }

    /// Row `v` (`width` pixels).
    pub(crate) fn row(&self, v: usize) -> &[u8] {
        &self.data[v * self.stride..v * self.stride + self.width]
    }

    /// Bilinear sample at a real position (clamped to the image).
    pub(crate) fn sample(&self, u: f64, v: f64) -> f64 {
        let u = u.clamp(0.0, (self.width - 1) as f64);
        let v = v.clamp(0.0, (self.height - 1) as f64);
        // u, v ≥ 0: truncation is the floor (and needs no libm call).
        let (u0, v0) = (u as usize, v as usize);
        let (u1, v1) = ((u0 + 1).min(self.width - 1), (v0 + 1).min(self.height - 1));
        let (a, b) = (u - u0 as f64, v - v0 as f64);
        let p = |x, y| self.at(x, y) as f64;
        (1.0 - b) * ((1.0 - a) * p(u0, v0) + a * p(u1, v0)) + b * ((1.0 - a) * p(u0, v1) + a * p(u1, v1))
    }
}

/// Settings of [`detect_checkerboard`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectParams {
    /// Inner corners along the board's x (columns), ≥ 2.
    pub cols: usize,
    /// Inner corners along the board's y (rows), ≥ 2.
    pub rows: usize,
    /// Work on an image downsampled by this factor (1 = full resolution;
    /// `0` = choose: 2 for images wider than 1200 px).
    pub downsample: usize,
    /// ChESS ring radius (pixels of the working image), ≥ 2.
    pub ring_radius: usize,
    /// Candidates need a response above this fraction of the image's
    /// strongest response, in (0, 1).
    pub response_fraction: f64,
    /// Half-size (full-resolution pixels) of the sub-pixel window; `0` =
    /// choose from the grid spacing.
    pub subpix_half_window: usize,
    /// A corner is flagged [`CornerFlaw::OffGrid`] when it lies farther than
    /// this (px, > 0) from the position its grid neighbours predict.
    pub max_local_error_px: f64,
    /// A corner is flagged [`CornerFlaw::Asymmetric`] when the point
    /// asymmetry of its refinement window ([`corner_asymmetry`]) exceeds
    /// this multiple (> 1) of the median over the board's corners: the
    /// board's own level (noise, blur, lens and print) sets the scale.
    /// Rendered boards have a median of 0.02, the kr16-vgroove-2019 images
    /// 0.055; a stripe or an edge across the window gives 0.2–0.9.
    pub max_asymmetry_ratio: f64,
    /// Largest relative change between consecutive steps along a row or
    /// column, `|s₂ − s₁| / mean(|s₁|, |s₂|)` (> 0): perspective and lens
    /// change it by a few per cent, a grid assembled from clutter by much
    /// more.
    pub max_step_change: f64,
    /// Largest RMS distance (in units of the mean corner spacing, > 0) of
    /// the corners from the best homography of the grid: perspective is
    /// exact, lens distortion adds a little.
    pub max_homography_residual: f64,
    /// Smallest contrast between the dark and the light squares, as a
    /// fraction of the light squares' grey level, in (0, 1).
    pub min_contrast: f64,
    /// Largest fraction of squares of the wrong colour, in [0, 1).
    pub max_wrong_squares: f64,
}

impl DetectParams {
    /// Settings for a `cols × rows` inner-corner grid, other values default:
    /// automatic downsampling and window, ring radius 5, response fraction
    /// 0.1, 1 px local error, asymmetry ratio 3, step change 0.3, homography
    /// residual 0.1 spacing, contrast 0.25, 5 % wrong squares.
    pub fn new(cols: usize, rows: usize) -> Self {
        Self {
            cols,
            rows,
            downsample: 0,
            ring_radius: 5,
            response_fraction: 0.1,
            subpix_half_window: 0,
            max_local_error_px: 1.0,
            max_asymmetry_ratio: 3.0,
            max_step_change: 0.3,
            max_homography_residual: 0.1,
            min_contrast: 0.25,
            max_wrong_squares: 0.05,
        }
    }

    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), CameraError> {
        let bad = |name: &'static str, value: f64, reason: &'static str| {
            Err(CameraError::InvalidParameter { name, value, reason })
        };
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if self.cols < 2 || self.rows < 2 {
            return bad(
                "cols/rows",
                self.cols.min(self.rows) as f64,
                "a board needs at least 2 × 2 inner corners",
            );
        }
        if !(self.response_fraction > 0.0 && self.response_fraction < 1.0) {
            return bad("response_fraction", self.response_fraction, "must be in (0, 1)");
        }
        if self.ring_radius < 2 {
            return bad("ring_radius", self.ring_radius as f64, "must be ≥ 2");
        }
        for (name, v) in [
            ("max_local_error_px", self.max_local_error_px),
            ("max_step_change", self.max_step_change),
            ("max_homography_residual", self.max_homography_residual),
        ] {
            if !positive(v) {
                return bad(name, v, "must be finite and > 0");
            }
        }
        if !(self.max_asymmetry_ratio.is_finite() && self.max_asymmetry_ratio > 1.0) {
            return bad(
                "max_asymmetry_ratio",
                self.max_asymmetry_ratio,
                "must be finite and > 1",
            );
        }
        if !(self.min_contrast > 0.0 && self.min_contrast < 1.0) {
            return bad("min_contrast", self.min_contrast, "must be in (0, 1)");
        }
        if !(self.max_wrong_squares >= 0.0 && self.max_wrong_squares < 1.0) {
            return bad("max_wrong_squares", self.max_wrong_squares, "must be in [0, 1)");
        }
        Ok(())
    }
}

/// Image regions the caller knows to be disturbed, typically the laser
/// stripe across the board (found by a stripe extractor, or the camera's
/// own stripe file): points (0-based pixels) and the half-width of the band
/// around them. Corners whose refinement window the band reaches are
/// flagged [`CornerFlaw::UnderStripe`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Exclusion {
    /// Points of the disturbed band's centre line (e.g. one per image column).
    pub points: Vec<Point2<f64>>,
    /// Half-width of the band around the points (px, ≥ 0).
    pub half_width_px: f64,
}

/// Why a found corner is left out of calibration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CornerFlaw {
    /// The caller's [`Exclusion`] reaches into the refinement window.
    UnderStripe {
        /// Chebyshev distance (px) from the corner to the nearest excluded point.
        distance_px: f64,
    },
    /// The refinement window is not point-symmetric about the corner.
    Asymmetric {
        /// The window's point asymmetry (see [`corner_asymmetry`] and
        /// [`DetectParams::max_asymmetry_ratio`]).
        asymmetry: f64,
    },
    /// The corner disagrees with the homography of its grid neighbours.
    OffGrid {
        /// Distance (px) from the predicted position.
        deviation_px: f64,
    },
}

impl std::fmt::Display for CornerFlaw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::UnderStripe { distance_px } => {
                write!(f, "under the stripe ({distance_px:.1} px from the window's centre)")
            }
            Self::Asymmetric { asymmetry } => write!(f, "window not symmetric (asymmetry {asymmetry:.3})"),
            Self::OffGrid { deviation_px } => write!(f, "off the local grid by {deviation_px:.2} px"),
        }
    }
}

/// A side of the board in grid terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoardSide {
    /// Before row 0.
    Top,
    /// After the last row.
    Bottom,
    /// Before column 0.
    Left,
    /// After the last column.
    Right,
}

impl std::fmt::Display for BoardSide {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Top => "before the first row",
            Self::Bottom => "after the last row",
            Self::Left => "before the first column",
            Self::Right => "after the last column",
        })
    }
}

/// Why a grid of the requested size is not accepted as the board.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BoardRejection {
    /// More than half of the corners have a [`CornerFlaw`]: the grid was
    /// assembled from features that are not X-junctions.
    MostCornersFlawed {
        /// Corners with a flaw.
        flawed: usize,
        /// Corners in the grid.
        total: usize,
    },
    /// Steps between neighbouring corners change too much.
    IrregularGrid {
        /// Largest relative step change found.
        step_change: f64,
        /// [`DetectParams::max_step_change`].
        limit: f64,
    },
    /// The corners do not follow one homography.
    HomographyResidual {
        /// RMS distance from the homography, in corner spacings.
        rms_squares: f64,
        /// [`DetectParams::max_homography_residual`].
        limit: f64,
    },
    /// Dark and light squares are not told apart.
    LowContrast {
        /// Contrast found (fraction of the light level).
        contrast: f64,
        /// [`DetectParams::min_contrast`].
        limit: f64,
    },
    /// The squares do not alternate dark / light.
    ColoursNotAlternating {
        /// Squares of the wrong colour.
        wrong: usize,
        /// Squares sampled.
        total: usize,
    },
    /// Alternating squares continue beyond a side: the board is larger than
    /// requested.
    LargerBoard {
        /// The side.
        side: BoardSide,
    },
}

impl std::fmt::Display for BoardRejection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::MostCornersFlawed { flawed, total } => {
                write!(f, "{flawed} of {total} corners are not clean X-junctions")
            }
            Self::IrregularGrid { step_change, limit } => write!(
                f,
                "irregular grid: steps change by {:.0} % (at most {:.0} %)",
                100.0 * step_change,
                100.0 * limit
            ),
            Self::HomographyResidual { rms_squares, limit } => write!(
                f,
                "corners {rms_squares:.3} spacings RMS off one homography (at most {limit})"
            ),
            Self::LowContrast { contrast, limit } => write!(
                f,
                "dark and light squares differ by {:.0} % (at least {:.0} %)",
                100.0 * contrast,
                100.0 * limit
            ),
            Self::ColoursNotAlternating { wrong, total } => {
                write!(f, "{wrong} of {total} squares have the wrong colour")
            }
            Self::LargerBoard { side } => {
                write!(f, "squares continue {side}: the board is larger than requested")
            }
        }
    }
}

/// Why no board was returned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DetectError {
    /// Bad input (image or parameters).
    #[error(transparent)]
    Input(#[from] CameraError),
    /// No grid of the requested size could be assembled.
    #[error("board not found: {detail}")]
    NotFound {
        /// What was found instead.
        detail: String,
    },
    /// A grid was found but it runs off the image.
    #[error("board partly outside the image: found {found} of {expected} corners")]
    PartlyOutside {
        /// Corners found.
        found: usize,
        /// Corners expected.
        expected: usize,
    },
    /// More corners in a regular grid than the board has.
    #[error("ambiguous: a {got_cols} × {got_rows} grid, larger than the {cols} × {rows} board")]
    Ambiguous {
        /// Grid found.
        got_cols: usize,
        /// Grid found.
        got_rows: usize,
        /// Board.
        cols: usize,
        /// Board.
        rows: usize,
    },
    /// A grid of the requested size was found but failed verification.
    #[error("not the board: {0}")]
    Rejected(BoardRejection),
}

/// A detected board.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkerboard {
    /// Inner corners along x.
    pub cols: usize,
    /// Inner corners along y.
    pub rows: usize,
    /// Sub-pixel corners, row-major (`corners[r * cols + c]`), 0-based pixels.
    pub corners: Vec<Point2<f64>>,
    /// Whether the board looks the same turned by 180° (see the module docs).
    pub ambiguous_180: bool,
    /// Per corner: why it should be left out of calibration (`None`: usable).
    pub flaws: Vec<Option<CornerFlaw>>,
    /// Half-size (px) of the sub-pixel refinement window used.
    pub half_window: usize,
}

impl Checkerboard {
    /// The same corners in the order of the board turned 180° about its normal.
    pub fn turned_180(&self) -> Vec<Point2<f64>> {
        self.corners.iter().rev().copied().collect()
    }

    /// Board-plane points (mm) and pixels of the corners without a flaw.
    pub fn usable(&self, square_mm: f64) -> (Vec<Point2<f64>>, Vec<Point2<f64>>) {
        self.object_points(square_mm)
            .into_iter()
            .zip(&self.corners)
            .zip(&self.flaws)
            .filter(|(_, f)| f.is_none())
            .map(|((o, c), _)| (o, *c))
            .unzip()
    }

    /// The corners left out: `(index, flaw)` in corner order.
    pub fn left_out(&self) -> Vec<(usize, CornerFlaw)> {
        self.flaws
            .iter()
            .enumerate()
            .filter_map(|(k, f)| f.map(|f| (k, f)))
            .collect()
    }

    /// Board-plane coordinates (mm) of the corners, in the order of
    /// [`Checkerboard::corners`], for square size `square_mm`.
    pub fn object_points(&self, square_mm: f64) -> Vec<Point2<f64>> {
        (0..self.rows * self.cols)
            .map(|k| Point2::new((k % self.cols) as f64 * square_mm, (k / self.cols) as f64 * square_mm))
            .collect()
    }
}

/// Finds a `cols × rows` inner-corner checkerboard in an 8-bit image.
///
/// ```
/// use weldscan_camera::{detect_checkerboard, DetectParams, GrayImage};
/// // A synthetic 5 × 4-square board (4 × 3 inner corners), 40 px squares.
/// let (w, h) = (320, 260);
/// let mut img = vec![200u8; w * h];
/// for v in 0..h { for u in 0..w {
///     let (i, j) = ((u as i64 - 60) / 40, (v as i64 - 50) / 40);
///     if u >= 60 && v >= 50 && i < 5 && j < 4 && (i + j) % 2 == 0 { img[v * w + u] = 30; }
/// } }
/// let board = detect_checkerboard(&GrayImage::new(&img, w, h, w)?, &DetectParams::new(4, 3)).unwrap();
/// assert_eq!(board.corners.len(), 12);
/// assert!((board.corners[0].x - 99.5).abs() < 0.1 && (board.corners[0].y - 89.5).abs() < 0.1);
/// # Ok::<(), weldscan_camera::CameraError>(())
/// ```
pub fn detect_checkerboard(image: &GrayImage<'_>, params: &DetectParams) -> Result<Checkerboard, DetectError> {
    detect_checkerboard_excluding(image, params, None)
}

/// [`detect_checkerboard`] with corners near a known disturbance (the laser
/// stripe) flagged [`CornerFlaw::UnderStripe`]: those whose refinement
/// window the exclusion band reaches.
///
/// ```
/// use nalgebra::Point2;
/// use weldscan_camera::{detect_checkerboard_excluding, CornerFlaw, DetectParams, Exclusion, GrayImage};
/// let (w, h) = (320, 260);
/// let mut img = vec![200u8; w * h];
/// for v in 0..h { for u in 0..w {
///     let (i, j) = ((u as i64 - 60) / 40, (v as i64 - 50) / 40);
///     if u >= 60 && v >= 50 && i < 5 && j < 4 && (i + j) % 2 == 0 { img[v * w + u] = 30; }
/// } }
/// // A stripe along row 131 passes 1.5 px below the second row of corners.
/// let stripe = Exclusion { points: (0..w).map(|u| Point2::new(u as f64, 131.0)).collect(), half_width_px: 2.0 };
/// let board = detect_checkerboard_excluding(&GrayImage::new(&img, w, h, w)?, &DetectParams::new(4, 3), Some(&stripe)).unwrap();
/// let left_out = board.left_out();
/// assert_eq!(left_out.len(), 4);
/// assert!(left_out.iter().all(|(k, f)| k / 4 == 1 && matches!(f, CornerFlaw::UnderStripe { .. })));
/// # Ok::<(), weldscan_camera::CameraError>(())
/// ```
pub fn detect_checkerboard_excluding(
    image: &GrayImage<'_>,
    params: &DetectParams,
    exclusion: Option<&Exclusion>,
) -> Result<Checkerboard, DetectError> {
    params.validate()?;
    if let Some(e) = exclusion {
        if !(e.half_width_px.is_finite() && e.half_width_px >= 0.0) {
            return Err(CameraError::InvalidParameter {
                name: "half_width_px",
                value: e.half_width_px,
                reason: "must be finite and ≥ 0",
            }
            .into());
        }
        if e.points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
            return Err(CameraError::NonFinite {
                what: "exclusion points",
            }
            .into());
        }
    }
    let factor = match params.downsample {
        0 if image.width() > 1200 => 2,
        0 => 1,
        f => f,
    };
    let work = response::downsample(image, factor);
    let resp = response::chess_response(&work, params.ring_radius);
    let candidates = response::peaks(&resp, params.response_fraction, params.ring_radius + 2);
    let scale = factor as f64;
    let offset = 0.5 * (scale - 1.0); // working-pixel centre in full-resolution pixels
    let full: Vec<Point2<f64>> = candidates
        .iter()
        .map(|c| Point2::new(c.pos.x * scale + offset, c.pos.y * scale + offset))
        .collect();
    let strengths: Vec<f64> = candidates.iter().map(|c| c.strength).collect();
    let grid = grid::assemble(
        &full,
        &strengths,
        params.cols,
        params.rows,
        image.width(),
        image.height(),
    )?;
    let spacing = grid.spacing;
    let mut corners = grid.corners;
    let half = if params.subpix_half_window > 0 {
        params.subpix_half_window
    } else {
        ((0.25 * spacing).round() as usize).clamp(2, 12)
    };
    for c in corners.iter_mut() {
        *c = subpix::refine(image, *c, half);
    }
    let asymmetries: Vec<f64> = corners.iter().map(|&c| corner_asymmetry(image, c, half)).collect();
    let limit = params.max_asymmetry_ratio * weldscan_numeric::median(&mut asymmetries.clone()).unwrap_or(0.0);
    let mut flaws: Vec<Option<CornerFlaw>> = corners
        .iter()
        .zip(&asymmetries)
        .map(|(&c, &asymmetry)| {
            if let Some(distance_px) = exclusion.and_then(|e| corner_check::excluded(c, half, e)) {
                return Some(CornerFlaw::UnderStripe { distance_px });
            }
            (asymmetry.is_nan() || asymmetry > limit).then_some(CornerFlaw::Asymmetric { asymmetry })
        })
        .collect();
    local_outliers(
        &corners,
        params.cols,
        params.rows,
        params.max_local_error_px,
        &mut flaws,
    );
    let colours = verify::verify(image, &corners, &flaws, params, spacing).map_err(DetectError::Rejected)?;
    let ambiguous_180 = (params.cols + params.rows).is_multiple_of(2);
    let flip = if ambiguous_180 {
        let (first, last) = (corners[0], corners[corners.len() - 1]);
        last.x + last.y < first.x + first.y
    } else {
        // Square (0, 0), diagonally outside corner 0, must be dark.
        !colours.parity0_dark
    };
    if flip {
        corners.reverse();
        flaws.reverse();
    }
    Ok(Checkerboard {
        cols: params.cols,
        rows: params.rows,
        corners,
        ambiguous_180,
        flaws,
        half_window: half,
    })
}

/// [`detect_checkerboard_excluding`] on many images (the views of a
/// calibration), one result per image in input order: on all cores with the
/// crate's `parallel` feature (default), the same results as the loop over
/// the images. `exclusions` is empty (none) or holds one entry per image.
///
/// ```
/// use weldscan_camera::{detect_checkerboards, DetectParams, GrayImage};
/// let (w, h) = (320, 260);
/// let mut img = vec![200u8; w * h];
/// for v in 0..h { for u in 0..w {
///     let (i, j) = ((u as i64 - 60) / 40, (v as i64 - 50) / 40);
///     if u >= 60 && v >= 50 && i < 5 && j < 4 && (i + j) % 2 == 0 { img[v * w + u] = 30; }
/// } }
/// let blank = vec![200u8; w * h];
/// let images = [GrayImage::new(&img, w, h, w)?, GrayImage::new(&blank, w, h, w)?];
/// let boards = detect_checkerboards(&images, &DetectParams::new(4, 3), &[])?;
/// assert!(boards[0].is_ok() && boards[1].is_err());
/// # Ok::<(), weldscan_camera::CameraError>(())
/// ```
pub fn detect_checkerboards(
    images: &[GrayImage<'_>],
    params: &DetectParams,
    exclusions: &[Option<Exclusion>],
) -> Result<Vec<Result<Checkerboard, DetectError>>, CameraError> {
    params.validate()?;
    if !exclusions.is_empty() && exclusions.len() != images.len() {
        return Err(CameraError::ExclusionCount {
            images: images.len(),
            exclusions: exclusions.len(),
        });
    }
    let indices: Vec<usize> = (0..images.len()).collect();
    Ok(weldscan_numeric::par::map(&indices, |&i| {
        let exclusion = exclusions.get(i).and_then(Option::as_ref);
        detect_checkerboard_excluding(&images[i], params, exclusion)
    }))
}

/// The point asymmetry of the `(2 half + 1)²` window about `corner`, the
/// corner-level check of [`CornerFlaw::Asymmetric`]: 0 for an ideal
/// X-junction seen under any local affine map, about 0.7 for pure noise.
///
/// ```
/// use nalgebra::Point2;
/// use weldscan_camera::{corner_asymmetry, GrayImage};
/// let (w, h) = (40, 40);
/// let img: Vec<u8> = (0..w * h).map(|k| if (k % w < 20) == (k / w < 20) { 200 } else { 30 }).collect();
/// let gray = GrayImage::new(&img, w, h, w)?;
/// assert!(corner_asymmetry(&gray, Point2::new(19.5, 19.5), 6) < 1e-9);
/// assert!(corner_asymmetry(&gray, Point2::new(16.5, 19.5), 6) > 0.3);
/// # Ok::<(), weldscan_camera::CameraError>(())
/// ```
pub fn corner_asymmetry(image: &GrayImage<'_>, corner: Point2<f64>, half: usize) -> f64 {
    corner_check::asymmetry(image, corner, half)
}

/// Flags corners that deviate by more than `limit` (px) from the position
/// a homography fitted to their unflagged grid neighbours (the 5 × 5
/// neighbourhood) predicts: exact under perspective, and the lens distortion
/// is smooth over two squares. The worst corner is marked first and the
/// check repeated without it, since a bad corner also spoils its
/// neighbours' predictions.
fn local_outliers(corners: &[Point2<f64>], cols: usize, rows: usize, limit: f64, flaws: &mut [Option<CornerFlaw>]) {
    let n = corners.len();
    let deviation = |k: usize, flaws: &[Option<CornerFlaw>]| -> f64 {
        let (c, r) = ((k % cols) as i64, (k / cols) as i64);
        let mut grid = Vec::with_capacity(24);
        let mut pix = Vec::with_capacity(24);
        for dr in -2..=2i64 {
            for dc in -2..=2i64 {
                let (cc, rr) = (c + dc, r + dr);
                if (dc, dr) == (0, 0) || cc < 0 || rr < 0 || cc as usize >= cols || rr as usize >= rows {
                    continue;
                }
                let j = rr as usize * cols + cc as usize;
                if flaws[j].is_none() {
                    grid.push(Point2::new(dc as f64, dr as f64));
                    pix.push(corners[j]);
                }
            }
        }
        if grid.len() < 6 {
            return 0.0;
        }
        match crate::homography_dlt(&grid, &pix) {
            Ok(h) => {
                let q = h * nalgebra::Vector3::new(0.0, 0.0, 1.0);
                if q.z.abs() < 1e-12 {
                    return 0.0;
                }
                (Point2::new(q.x / q.z, q.y / q.z) - corners[k]).norm()
            }
            Err(_) => 0.0,
        }
    };
    for _ in 0..n / 3 {
        let worst = (0..n)
            .filter(|&k| flaws[k].is_none())
            .map(|k| (k, deviation(k, flaws)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        match worst {
            Some((k, d)) if d > limit => flaws[k] = Some(CornerFlaw::OffGrid { deviation_px: d }),
            _ => break,
        }
    }
}
