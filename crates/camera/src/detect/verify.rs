//! Checks that an assembled grid is the requested board: regular spacing,
//! one homography for all corners, alternating square colours, and no
//! squares continuing the pattern beyond it. The same square colours fix
//! the board's origin when its pattern is not symmetric under a half turn.

use nalgebra::{Matrix3, Point2, Vector3};

use super::{BoardRejection, BoardSide, CornerFlaw, DetectParams, GrayImage};
use weldscan_numeric::median;

use crate::homography_dlt;

/// Sample offsets (square units) inside a square's central half.
const SAMPLE_OFFSETS: [f64; 5] = [-0.25, -0.125, 0.0, 0.125, 0.25];

/// Which square parity (`(i + j) % 2` of square `(i, j)`, square `(0, 0)`
/// diagonally outside corner 0) is the dark one.
pub struct Colours {
    /// `true` when the squares of parity 0 are dark.
    pub parity0_dark: bool,
}

fn apply(h: &Matrix3<f64>, x: f64, y: f64) -> Option<Point2<f64>> {
    let q = h * Vector3::new(x, y, 1.0);
    (q.z.abs() > 1e-12).then(|| Point2::new(q.x / q.z, q.y / q.z))
}

/// Median grey level of square `(i, j)` (its centre at grid coordinates
/// `(i − ½, j − ½)`), `None` when its centre is off the image.
fn square_value(image: &GrayImage<'_>, h: &Matrix3<f64>, i: i64, j: i64) -> Option<f64> {
    let (x0, y0) = (i as f64 - 0.5, j as f64 - 0.5);
    let centre = apply(h, x0, y0)?;
    let (w, ht) = (image.width() as f64, image.height() as f64);
    if !(centre.x >= 0.0 && centre.y >= 0.0 && centre.x <= w - 1.0 && centre.y <= ht - 1.0) {
        return None;
    }
    let mut values = Vec::with_capacity(SAMPLE_OFFSETS.len().pow(2));
    for dy in SAMPLE_OFFSETS {
        for dx in SAMPLE_OFFSETS {
            if let Some(p) = apply(h, x0 + dx, y0 + dy) {
                values.push(image.sample(p.x, p.y));
            }
        }
    }
    median(&mut values)
}

/// Largest relative change between consecutive steps along rows and
/// columns, over corners not flagged.
fn worst_step_change(corners: &[Point2<f64>], flaws: &[Option<CornerFlaw>], cols: usize, rows: usize) -> f64 {
    let ok = |k: usize| flaws[k].is_none();
    let mut worst: f64 = 0.0;
    let mut check = |a: usize, b: usize, c: usize| {
        if ok(a) && ok(b) && ok(c) {
            let (s1, s2) = (corners[b] - corners[a], corners[c] - corners[b]);
            let scale = 0.5 * (s1.norm() + s2.norm());
            if scale > 0.0 {
                worst = worst.max((s2 - s1).norm() / scale);
            }
        }
    };
    for r in 0..rows {
        for c in 1..cols.saturating_sub(1) {
            check(r * cols + c - 1, r * cols + c, r * cols + c + 1);
        }
    }
    for c in 0..cols {
        for r in 1..rows.saturating_sub(1) {
            check((r - 1) * cols + c, r * cols + c, (r + 1) * cols + c);
        }
    }
    worst
}

/// Verifies the grid `corners[r * cols + c]` (refined, with their flaws)
/// and returns the colours of its squares, or why it is not the board.
pub fn verify(
    image: &GrayImage<'_>,
    corners: &[Point2<f64>],
    flaws: &[Option<CornerFlaw>],
    params: &DetectParams,
    spacing: f64,
) -> Result<Colours, BoardRejection> {
    let (cols, rows) = (params.cols, params.rows);
    let change = worst_step_change(corners, flaws, cols, rows);
    if change > params.max_step_change {
        return Err(BoardRejection::IrregularGrid {
            step_change: change,
            limit: params.max_step_change,
        });
    }
    let flawed = flaws.iter().filter(|f| f.is_some()).count();
    if 2 * flawed > corners.len() {
        return Err(BoardRejection::MostCornersFlawed {
            flawed,
            total: corners.len(),
        });
    }
    let (grid, pix): (Vec<Point2<f64>>, Vec<Point2<f64>>) = corners
        .iter()
        .enumerate()
        .filter(|(k, _)| flaws[*k].is_none())
        .map(|(k, p)| (Point2::new((k % cols) as f64, (k / cols) as f64), *p))
        .unzip();
    let h = homography_dlt(&grid, &pix).map_err(|_| BoardRejection::HomographyResidual {
        rms_squares: f64::INFINITY,
        limit: params.max_homography_residual,
    })?;
    let sq: f64 = grid
        .iter()
        .zip(&pix)
        .map(|(g, p)| apply(&h, g.x, g.y).map_or(f64::INFINITY, |q| (q - p).norm_squared()))
        .sum();
    let rms_squares = (sq / grid.len() as f64).sqrt() / spacing.max(1e-9);
    if rms_squares.is_nan() || rms_squares > params.max_homography_residual {
        return Err(BoardRejection::HomographyResidual {
            rms_squares,
            limit: params.max_homography_residual,
        });
    }
    // The board's squares, outer ring included.
    let mut by_parity: [Vec<f64>; 2] = [Vec::new(), Vec::new()];
    let mut squares = Vec::new();
    for j in 0..=rows as i64 {
        for i in 0..=cols as i64 {
            if let Some(v) = square_value(image, &h, i, j) {
                by_parity[((i + j) % 2) as usize].push(v);
                squares.push((((i + j) % 2) as usize, v));
            }
        }
    }
    let (Some(m0), Some(m1)) = (median(&mut by_parity[0]), median(&mut by_parity[1])) else {
        return Err(BoardRejection::LowContrast {
            contrast: 0.0,
            limit: params.min_contrast,
        });
    };
    let contrast = (m0 - m1).abs() / m0.max(m1).max(1.0);
    if contrast.is_nan() || contrast < params.min_contrast {
        return Err(BoardRejection::LowContrast {
            contrast,
            limit: params.min_contrast,
        });
    }
    let threshold = 0.5 * (m0 + m1);
    let parity0_dark = m0 < m1;
    let is_dark = |v: f64| v < threshold;
    let wrong = squares
        .iter()
        .filter(|(p, v)| is_dark(*v) != ((*p == 0) == parity0_dark))
        .count();
    if wrong as f64 > params.max_wrong_squares * squares.len() as f64 {
        return Err(BoardRejection::ColoursNotAlternating {
            wrong,
            total: squares.len(),
        });
    }
    // One ring further out: a printed board ends there (margin or
    // background); alternating squares mean the board is larger.
    let sides: [(BoardSide, Vec<(i64, i64)>); 4] = [
        (BoardSide::Top, (0..=cols as i64).map(|i| (i, -1)).collect()),
        (
            BoardSide::Bottom,
            (0..=cols as i64).map(|i| (i, rows as i64 + 1)).collect(),
        ),
        (BoardSide::Left, (0..=rows as i64).map(|j| (-1, j)).collect()),
        (
            BoardSide::Right,
            (0..=rows as i64).map(|j| (cols as i64 + 1, j)).collect(),
        ),
    ];
    for (side, cells) in sides {
        let values: Vec<(usize, f64)> = cells
            .iter()
            .filter_map(|&(i, j)| square_value(image, &h, i, j).map(|v| ((i + j).rem_euclid(2) as usize, v)))
            .collect();
        if values.len() < 3 {
            continue;
        }
        let mut dark: Vec<f64> = values
            .iter()
            .filter(|(p, _)| (*p == 0) == parity0_dark)
            .map(|x| x.1)
            .collect();
        let mut light: Vec<f64> = values
            .iter()
            .filter(|(p, _)| (*p == 0) != parity0_dark)
            .map(|x| x.1)
            .collect();
        let (Some(d), Some(l)) = (median(&mut dark), median(&mut light)) else {
            continue;
        };
        let continues = values
            .iter()
            .filter(|(p, v)| is_dark(*v) == ((*p == 0) == parity0_dark))
            .count();
        if l - d > 0.5 * (m0 - m1).abs() && continues as f64 >= (1.0 - params.max_wrong_squares) * values.len() as f64 {
            return Err(BoardRejection::LargerBoard { side });
        }
    }
    Ok(Colours { parity0_dark })
}
