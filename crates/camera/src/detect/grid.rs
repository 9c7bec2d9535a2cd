//! Assembling corner candidates into a regular grid.

use std::collections::{HashMap, VecDeque};

use nalgebra::{Point2, Vector2};

use super::DetectError;

/// An ordered grid: `corners[r * cols + c]`, x (c) then y (r) clockwise.
pub struct Grid {
    pub corners: Vec<Point2<f64>>,
    /// Mean distance between neighbouring corners (px).
    pub spacing: f64,
}

/// Seeds tried (strongest candidates first).
const MAX_SEEDS: usize = 40;
/// A candidate must lie within this fraction of the local spacing of the
/// predicted position.
const MATCH_FRACTION: f64 = 0.3;

struct Grown {
    nodes: HashMap<(i32, i32), usize>,
    off_image: bool,
}

fn nearest_free(points: &[Point2<f64>], used: &[bool], target: Point2<f64>, radius: f64) -> Option<usize> {
    let mut best = None;
    let mut best_d = radius;
    for (k, p) in points.iter().enumerate() {
        if used[k] {
            continue;
        }
        let d = (p - target).norm();
        if d < best_d {
            best_d = d;
            best = Some(k);
        }
    }
    best
}

fn grow(points: &[Point2<f64>], seed: usize, va: Vector2<f64>, vb: Vector2<f64>, size: (usize, usize)) -> Grown {
    let mut nodes: HashMap<(i32, i32), usize> = HashMap::new();
    let mut used = vec![false; points.len()];
    let mut queue = VecDeque::new();
    nodes.insert((0, 0), seed);
    used[seed] = true;
    queue.push_back((0, 0));
    let mut off_image = false;
    let (w, h) = (size.0 as f64, size.1 as f64);
    while let Some((i, j)) = queue.pop_front() {
        let p = points[nodes[&(i, j)]];
        for (di, dj) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
            let key = (i + di, j + dj);
            if nodes.contains_key(&key) {
                continue;
            }
            // Local lattice step along (di, dj): from the opposite neighbour,
            // else from a parallel neighbouring pair, else the seed vectors.
            let step = if let Some(&o) = nodes.get(&(i - di, j - dj)) {
                p - points[o]
            } else {
                let side = [(dj, di), (-dj, -di)];
                side.iter()
                    .find_map(|&(si, sj)| {
                        let a = nodes.get(&(i + si, j + sj))?;
                        let b = nodes.get(&(i + si + di, j + sj + dj))?;
                        Some(points[*b] - points[*a])
                    })
                    .unwrap_or(if di != 0 { va * di as f64 } else { vb * dj as f64 })
            };
            let target = p + step;
            if target.x < 0.0 || target.y < 0.0 || target.x > w - 1.0 || target.y > h - 1.0 {
                off_image = true;
                continue;
            }
            if let Some(k) = nearest_free(points, &used, target, MATCH_FRACTION * step.norm()) {
                used[k] = true;
                nodes.insert(key, k);
                queue.push_back(key);
            }
        }
    }
    Grown { nodes, off_image }
}

/// Seed lattice vectors: the nearest neighbour, and the most orthogonal of
/// the next nearest ones with a similar length.
fn seed_vectors(points: &[Point2<f64>], seed: usize) -> Option<(Vector2<f64>, Vector2<f64>)> {
    let p = points[seed];
    let mut near: Vec<(f64, Vector2<f64>)> = points
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != seed)
        .map(|(_, q)| ((q - p).norm(), q - p))
        .collect();
    near.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (la, va) = *near.first()?;
    if la <= 0.0 {
        return None;
    }
    let vb = near
        .iter()
        .skip(1)
        .take(6)
        .filter(|(l, _)| *l < 2.0 * la)
        .map(|(l, v)| (((va.x * v.y - va.y * v.x) / (la * l)).abs(), *v))
        .filter(|(s, _)| *s > 0.6)
        .max_by(|a, b| a.0.total_cmp(&b.0))?
        .1;
    Some((va, vb))
}

/// Builds the `cols × rows` grid from candidate corners (full-resolution
/// pixels), trying the strongest candidates as seeds.
pub fn assemble(
    points: &[Point2<f64>],
    strengths: &[f64],
    cols: usize,
    rows: usize,
    width: usize,
    height: usize,
) -> Result<Grid, DetectError> {
    let expected = cols * rows;
    if points.len() < expected {
        return Err(DetectError::NotFound {
            detail: format!("{} corner candidates, {expected} needed", points.len()),
        });
    }
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by(|&a, &b| strengths[b].total_cmp(&strengths[a]));
    let mut best: Option<(usize, bool, (usize, usize))> = None;
    for &seed in order.iter().take(MAX_SEEDS) {
        let Some((va, vb)) = seed_vectors(points, seed) else {
            continue;
        };
        let grown = grow(points, seed, va, vb, (width, height));
        let (imin, imax, jmin, jmax) = grown
            .nodes
            .keys()
            .fold((i32::MAX, i32::MIN, i32::MAX, i32::MIN), |a, k| {
                (a.0.min(k.0), a.1.max(k.0), a.2.min(k.1), a.3.max(k.1))
            });
        let (ni, nj) = ((imax - imin + 1) as usize, (jmax - jmin + 1) as usize);
        let count = grown.nodes.len();
        let fits = (ni == cols && nj == rows) || (ni == rows && nj == cols);
        if fits && count == expected {
            return Ok(order_grid(points, &grown.nodes, (imin, jmin), ni == cols, cols, rows));
        }
        if count > expected
            && let Some(window) = best_window(&grown.nodes, strengths, (imin, jmin), (ni, nj), cols, rows)
        {
            let (origin, i_is_col) = window;
            let sub: HashMap<(i32, i32), usize> = grown
                .nodes
                .iter()
                .filter(|(k, _)| {
                    let (a, b) = (k.0 - origin.0, k.1 - origin.1);
                    let (wa, wb) = if i_is_col { (cols, rows) } else { (rows, cols) };
                    a >= 0 && b >= 0 && (a as usize) < wa && (b as usize) < wb
                })
                .map(|(k, v)| (*k, *v))
                .collect();
            return Ok(order_grid(points, &sub, origin, i_is_col, cols, rows));
        }
        if count > expected && ni * nj == count && ((ni >= cols && nj >= rows) || (ni >= rows && nj >= cols)) {
            return Err(DetectError::Ambiguous {
                got_cols: ni,
                got_rows: nj,
                cols,
                rows,
            });
        }
        if best.is_none_or(|b| count > b.0) {
            best = Some((count, grown.off_image, (ni, nj)));
        }
    }
    match best {
        Some((found, true, _)) if found < expected => Err(DetectError::PartlyOutside { found, expected }),
        Some((found, _, (ni, nj))) => Err(DetectError::NotFound {
            detail: format!("largest grid {ni} × {nj} with {found} corners, {cols} × {rows} expected"),
        }),
        None => Err(DetectError::NotFound {
            detail: "no lattice around any candidate".into(),
        }),
    }
}

/// The fully populated `cols × rows` window (either orientation) inside a
/// larger grown grid with the strongest total response: extra corners come
/// from the board's outer edge or from the laser line crossing it, and are
/// weaker than the board's own X-junctions. `None` when no window is full.
fn best_window(
    nodes: &HashMap<(i32, i32), usize>,
    strengths: &[f64],
    min: (i32, i32),
    extent: (usize, usize),
    cols: usize,
    rows: usize,
) -> Option<((i32, i32), bool)> {
    let mut best: Option<(f64, (i32, i32), bool)> = None;
    for (wi, wj, i_is_col) in [(cols, rows, true), (rows, cols, false)] {
        if wi > extent.0 || wj > extent.1 {
            continue;
        }
        for oi in 0..=(extent.0 - wi) as i32 {
            for oj in 0..=(extent.1 - wj) as i32 {
                let origin = (min.0 + oi, min.1 + oj);
                let mut total = 0.0;
                let full = (0..wi as i32).all(|a| {
                    (0..wj as i32).all(|b| {
                        nodes
                            .get(&(origin.0 + a, origin.1 + b))
                            .map(|&k| total += strengths[k])
                            .is_some()
                    })
                });
                if full && best.is_none_or(|b| total > b.0) {
                    best = Some((total, origin, i_is_col));
                }
            }
        }
        if cols == rows {
            break;
        }
    }
    best.map(|b| (b.1, b.2))
}

fn order_grid(
    points: &[Point2<f64>],
    nodes: &HashMap<(i32, i32), usize>,
    min: (i32, i32),
    i_is_col: bool,
    cols: usize,
    rows: usize,
) -> Grid {
    let mut corners = vec![Point2::origin(); cols * rows];
    for (&(i, j), &k) in nodes {
        let (a, b) = ((i - min.0) as usize, (j - min.1) as usize);
        let (c, r) = if i_is_col { (a, b) } else { (b, a) };
        corners[r * cols + c] = points[k];
    }
    // x (c) then y (r) must turn clockwise in the image (v down).
    let ec = corners[1] - corners[0];
    let er = corners[cols] - corners[0];
    if ec.x * er.y - ec.y * er.x < 0.0 {
        let mut flipped = corners.clone();
        for r in 0..rows {
            for c in 0..cols {
                flipped[r * cols + c] = corners[(rows - 1 - r) * cols + c];
            }
        }
        corners = flipped;
    }
    let mut total = 0.0;
    let mut n = 0usize;
    for r in 0..rows {
        for c in 0..cols {
            if c + 1 < cols {
                total += (corners[r * cols + c + 1] - corners[r * cols + c]).norm();
                n += 1;
            }
            if r + 1 < rows {
                total += (corners[(r + 1) * cols + c] - corners[r * cols + c]).norm();
                n += 1;
            }
        }
    }
    Grid {
        corners,
        spacing: total / n.max(1) as f64,
    }
}
