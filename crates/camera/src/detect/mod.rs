//! Checkerboard detection: ChESS corner response (Bennett & Lasenby 2014,
//! "ChESS – Quick and robust detection of chess-board features"), grid
//! growing from a seed with local lattice vectors, and gradient-based
//! sub-pixel refinement (Förstner 1987; the method of OpenCV's
//! `cornerSubPix`).
//!
//! # Orientation and the 180° ambiguity
//!
//! Corners are returned row-major for a grid of `cols × rows` inner corners,
//! `corners[r * cols + c]`, with the board frame's x along `c` and y along
//! `r`, and z = x × y pointing away from the camera (the ordering is chosen
//! so that x then y turn clockwise in the image). That leaves two orderings:
//! the board and the board turned 180° about its normal. When the numbers of
//! squares `cols + 1` and `rows + 1` are both odd or both even, the pattern
//! looks the same both ways and no detector can tell them apart:
//! [`Checkerboard::ambiguous_180`] is `true`, the corner nearest the
//! image's top-left is put first, and [`Checkerboard::turned_180`] gives the
//! other ordering for a caller (such as hand-eye calibration) that resolves
//! it with outside knowledge. Otherwise the ordering is fixed by colour: the
//! square diagonally outside corner 0 is dark.

mod grid;
mod response;
mod subpix;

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

    /// Bilinear sample at a real position (clamped to the image).
    pub(crate) fn sample(&self, u: f64, v: f64) -> f64 {
        let u = u.clamp(0.0, (self.width - 1) as f64);
        let v = v.clamp(0.0, (self.height - 1) as f64);
        let (u0, v0) = (u.floor() as usize, v.floor() as usize);
        let (u1, v1) = ((u0 + 1).min(self.width - 1), (v0 + 1).min(self.height - 1));
        let (a, b) = (u - u0 as f64, v - v0 as f64);
        let p = |x, y| self.at(x, y) as f64;
        (1.0 - b) * ((1.0 - a) * p(u0, v0) + a * p(u1, v0)) + b * ((1.0 - a) * p(u0, v1) + a * p(u1, v1))
    }
}

/// Settings of [`detect_checkerboard`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DetectParams {
    /// Inner corners along the board's x (columns).
    pub cols: usize,
    /// Inner corners along the board's y (rows).
    pub rows: usize,
    /// Work on an image downsampled by this factor (1 = full resolution;
    /// `0` = choose: 2 for images wider than 1200 px).
    pub downsample: usize,
    /// ChESS ring radius (pixels of the working image).
    pub ring_radius: usize,
    /// Candidates need a response above this fraction of the image's
    /// strongest response.
    pub response_fraction: f64,
    /// Half-size (full-resolution pixels) of the sub-pixel window; `0` =
    /// choose from the grid spacing.
    pub subpix_half_window: usize,
    /// A corner is marked suspect when it lies farther than this (px) from
    /// the position its grid neighbours predict (typically where a laser
    /// line crosses the corner).
    pub max_local_error_px: f64,
}

impl DetectParams {
    /// Settings for a `cols × rows` inner-corner grid, other values default.
    pub fn new(cols: usize, rows: usize) -> Self {
        Self {
            cols,
            rows,
            downsample: 0,
            ring_radius: 5,
            response_fraction: 0.1,
            subpix_half_window: 0,
            max_local_error_px: 1.0,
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
    /// Per corner: its position disagrees with its neighbours' prediction by
    /// more than [`DetectParams::max_local_error_px`] (an occluded or
    /// disturbed corner; leave it out of calibration).
    pub suspect: Vec<bool>,
}

impl Checkerboard {
    /// The same corners in the order of the board turned 180° about its normal.
    pub fn turned_180(&self) -> Vec<Point2<f64>> {
        self.corners.iter().rev().copied().collect()
    }

    /// Board-plane points (mm) and pixels of the corners not marked suspect.
    pub fn usable(&self, square_mm: f64) -> (Vec<Point2<f64>>, Vec<Point2<f64>>) {
        self.object_points(square_mm)
            .into_iter()
            .zip(&self.corners)
            .zip(&self.suspect)
            .filter(|(_, s)| !**s)
            .map(|((o, c), _)| (o, *c))
            .unzip()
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
    if params.cols < 2 || params.rows < 2 {
        return Err(CameraError::InvalidParameter {
            name: "cols/rows",
            value: params.cols.min(params.rows) as f64,
            reason: "a board needs at least 2 × 2 inner corners",
        }
        .into());
    }
    if !(params.response_fraction > 0.0 && params.response_fraction < 1.0) || params.ring_radius < 2 {
        return Err(CameraError::InvalidParameter {
            name: "response_fraction/ring_radius",
            value: params.response_fraction,
            reason: "need 0 < response_fraction < 1 and ring_radius ≥ 2",
        }
        .into());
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
    let ambiguous_180 = (params.cols + 1) % 2 == (params.rows + 1) % 2;
    let suspect = local_outliers(&corners, params.cols, params.rows, params.max_local_error_px);
    let mut board = Checkerboard {
        cols: params.cols,
        rows: params.rows,
        corners,
        ambiguous_180,
        suspect,
    };
    orient(image, &mut board);
    Ok(board)
}

/// Fixes the remaining 180° choice (see the module docs).
fn orient(image: &GrayImage<'_>, board: &mut Checkerboard) {
    let flip = if board.ambiguous_180 {
        let (first, last) = (board.corners[0], board.corners[board.corners.len() - 1]);
        last.x + last.y < first.x + first.y
    } else {
        // The square diagonally outside corner 0 must be dark.
        let c = board.cols;
        let p0 = board.corners[0];
        let diag = (board.corners[c + 1] - p0) * 0.5;
        let outside = image.sample(p0.x - diag.x, p0.y - diag.y);
        let inside = image.sample(p0.x + diag.x, p0.y + diag.y);
        outside > inside
    };
    if flip {
        board.corners.reverse();
        board.suspect.reverse();
    }
}

/// Marks corners that deviate by more than `limit` (px) from the position
/// a homography fitted to their undisturbed grid neighbours (the 5 × 5
/// neighbourhood) predicts: exact under perspective, and the lens distortion
/// is smooth over two squares. The worst corner is marked first and the
/// check repeated without it, since a bad corner also spoils its
/// neighbours' predictions.
fn local_outliers(corners: &[Point2<f64>], cols: usize, rows: usize, limit: f64) -> Vec<bool> {
    let n = corners.len();
    let mut suspect = vec![false; n];
    let deviation = |k: usize, suspect: &[bool]| -> f64 {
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
                if !suspect[j] {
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
            .filter(|&k| !suspect[k])
            .map(|k| (k, deviation(k, &suspect)))
            .max_by(|a, b| a.1.total_cmp(&b.1));
        match worst {
            Some((k, d)) if d > limit => suspect[k] = true,
            _ => break,
        }
    }
    suspect
}
