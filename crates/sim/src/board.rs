//! Rendered checkerboard images with exact corner positions.

use nalgebra::{Isometry3, Point2, Point3, Vector3};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan_camera::Camera;

use crate::SimError;

/// A printed checkerboard: `cols × rows` inner corners, squares of
/// `square_mm`, on a white sheet extending `margin_mm` beyond the squares.
/// Board frame: corner (0, 0) at the origin, x along columns, y along rows,
/// z = x × y into the board.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoardTarget {
    /// Inner corners along x.
    pub cols: usize,
    /// Inner corners along y.
    pub rows: usize,
    /// Square size (mm).
    pub square_mm: f64,
    /// White margin beyond the outer squares (mm).
    pub margin_mm: f64,
}

impl BoardTarget {
    /// The 2019 board: 10 × 6 inner corners, 20 mm, 20 mm margin.
    pub fn board_2019() -> Self {
        Self {
            cols: 10,
            rows: 6,
            square_mm: 20.0,
            margin_mm: 20.0,
        }
    }

    /// Albedo (0 dark … 1 white) at board-plane point `(x, y)`, `None` off the sheet.
    pub fn albedo(&self, x: f64, y: f64) -> Option<f64> {
        let s = self.square_mm;
        let (x0, y0) = (-s - self.margin_mm, -s - self.margin_mm);
        let (x1, y1) = (
            self.cols as f64 * s + self.margin_mm,
            self.rows as f64 * s + self.margin_mm,
        );
        if !(x0..=x1).contains(&x) || !(y0..=y1).contains(&y) {
            return None;
        }
        let (i, j) = ((x / s).floor() + 1.0, (y / s).floor() + 1.0);
        let printed = (0.0..=self.cols as f64).contains(&i) && (0.0..=self.rows as f64).contains(&j);
        Some(if printed && (i as i64 + j as i64) % 2 == 0 {
            0.08
        } else {
            0.92
        })
    }

    /// Every point where square edges or the sheet's edges meet (board
    /// coordinates, mm): the square lattice including the outer squares'
    /// corners, and the sheet's four corners.
    pub fn vertices(&self) -> Vec<(f64, f64)> {
        let s = self.square_mm;
        let mut out: Vec<(f64, f64)> = (-1..=self.rows as i64)
            .flat_map(|j| (-1..=self.cols as i64).map(move |i| (i as f64 * s, j as f64 * s)))
            .collect();
        let (x0, y0) = (-s - self.margin_mm, -s - self.margin_mm);
        let (x1, y1) = (
            self.cols as f64 * s + self.margin_mm,
            self.rows as f64 * s + self.margin_mm,
        );
        out.extend([(x0, y0), (x1, y0), (x0, y1), (x1, y1)]);
        out
    }

    /// The inner corners in board coordinates, row-major.
    pub fn corners(&self) -> Vec<Point2<f64>> {
        (0..self.cols * self.rows)
            .map(|k| {
                Point2::new(
                    (k % self.cols) as f64 * self.square_mm,
                    (k / self.cols) as f64 * self.square_mm,
                )
            })
            .collect()
    }
}

/// Pixels within this distance (px) of a projected vertex are always
/// supersampled (a square's corner may reach into a pixel without covering
/// any of the pixel's corners).
const VERTEX_REACH_PX: f64 = 2.0;

/// Settings of [`render_board`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoardParams {
    /// Samples per pixel along each axis (anti-aliasing) of the pixels near
    /// a vertex of the pattern (where square edges or the sheet's edges
    /// meet) and of any other pixel whose corners differ in a way one
    /// straight boundary cannot explain; a pixel crossed by one boundary is
    /// integrated exactly (area on each side of the straight segment
    /// between its crossings of the pixel's sides).
    pub supersample: usize,
    /// Brightness of white paper (DN).
    pub white: f64,
    /// Background level off the sheet (DN).
    pub background: f64,
    /// Vignetting: brightness falls by this fraction at the image corners.
    pub vignetting: f64,
    /// Gaussian blur σ (px), 0 for none.
    pub blur_px: f64,
    /// Noise σ (DN).
    pub noise: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for BoardParams {
    /// 8 × 8 supersampling near vertices, white 220 DN, background 40 DN, 15 % vignetting,
    /// 1.6 px optical blur (the σ of the edges in the kr16-vgroove-2019 board
    /// images: their 10–90 % rise is 4.3 px, median over 905 edges), 2 DN
    /// noise.
    fn default() -> Self {
        Self {
            supersample: 8,
            white: 220.0,
            background: 40.0,
            vignetting: 0.15,
            blur_px: 1.6,
            noise: 2.0,
            seed: 0,
        }
    }
}

/// Largest blur σ (px) of [`BoardParams::blur_px`] and
/// [`Decoy::BlurredNoise`]: the kernel spans ±3σ.
pub const MAX_BLUR_PX: f64 = 1000.0;

/// Largest [`BoardParams::supersample`].
pub const MAX_SUPERSAMPLE: usize = 16;

impl BoardParams {
    /// Checks the ranges of the fields: supersample 1 to
    /// [`MAX_SUPERSAMPLE`]; white and background levels finite; vignetting
    /// in [0, 1]; blur σ from 0 to [`MAX_BLUR_PX`]; noise finite and ≥ 0.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |name, value, reason| Err(SimError::InvalidParameter { name, value, reason });
        if !(1..=MAX_SUPERSAMPLE).contains(&self.supersample) {
            return bad("supersample", self.supersample as f64, "must be 1 to 16");
        }
        for (name, v) in [("white", self.white), ("background", self.background)] {
            if !v.is_finite() {
                return bad(name, v, "must be finite");
            }
        }
        if !(0.0..=1.0).contains(&self.vignetting) {
            return bad("vignetting", self.vignetting, "must be in [0, 1]");
        }
        if !(0.0..=MAX_BLUR_PX).contains(&self.blur_px) {
            return bad("blur_px", self.blur_px, "must be 0 to 1000 px");
        }
        if !(self.noise.is_finite() && self.noise >= 0.0) {
            return bad("noise", self.noise, "must be finite and ≥ 0");
        }
        Ok(())
    }
}

/// A rendered board view: 8-bit image and the exact corner pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct BoardImage {
    /// Width.
    pub width: usize,
    /// Height.
    pub height: usize,
    /// Samples, row-major.
    pub data: Vec<u8>,
    /// Exact corner pixels (with lens distortion), row-major.
    pub corners: Vec<Point2<f64>>,
}

/// Undistorted normalised coordinates for every pixel centre of a camera,
/// row-major: the expensive part of rendering, computed once per camera.
/// Errors for an image side of 0 or beyond `weldscan_camera::MAX_IMAGE_SIDE`.
pub fn ray_table(camera: &Camera) -> Result<Vec<[f64; 2]>, SimError> {
    let (w, h) = camera.image_size;
    let mut out = Vec::with_capacity(camera.pixel_count()?);
    for v in 0..h {
        for u in 0..w {
            let xy = camera.undistort_normalized(&Point2::new(u as f64, v as f64))?;
            out.push([xy.x, xy.y]);
        }
    }
    Ok(out)
}

/// Renders the board at `camera_from_board`. `rays` is [`ray_table`] of the
/// camera (rays of sub-pixel samples are interpolated bilinearly in it).
///
/// # Errors
///
/// [`SimError::InvalidParameter`] for a camera image side below 2 pixels,
/// a `rays` table of another camera, or settings out of range (see
/// [`BoardParams::validate`]).
pub fn render_board(
    camera: &Camera,
    rays: &[[f64; 2]],
    target: &BoardTarget,
    camera_from_board: &Isometry3<f64>,
    params: &BoardParams,
) -> Result<BoardImage, SimError> {
    let (w, h) = camera.image_size;
    if w < 2 || h < 2 {
        return Err(SimError::InvalidParameter {
            name: "camera.image_size",
            value: w.min(h) as f64,
            reason: "both sides must be at least 2 pixels",
        });
    }
    if rays.len() != w * h {
        return Err(SimError::InvalidParameter {
            name: "rays",
            value: rays.len() as f64,
            reason: "must be ray_table(camera)",
        });
    }
    params.validate()?;
    let n = camera_from_board.rotation * Vector3::z();
    let d = n.dot(&camera_from_board.translation.vector);
    let board_from_camera = camera_from_board.inverse();
    let ss = params.supersample;
    let step = 1.0 / ss as f64;
    let ray_at = |u: f64, v: f64| -> [f64; 2] {
        let (u, v) = (u.clamp(0.0, (w - 1) as f64), v.clamp(0.0, (h - 1) as f64));
        let (u0, v0) = ((u.floor() as usize).min(w - 2), (v.floor() as usize).min(h - 2));
        let (a, b) = (u - u0 as f64, v - v0 as f64);
        let r = |x: usize, y: usize| rays[y * w + x];
        let (p00, p10, p01, p11) = (r(u0, v0), r(u0 + 1, v0), r(u0, v0 + 1), r(u0 + 1, v0 + 1));
        let mix = |k: usize| (1.0 - b) * ((1.0 - a) * p00[k] + a * p10[k]) + b * ((1.0 - a) * p01[k] + a * p11[k]);
        [mix(0), mix(1)]
    };
    let albedo_at = |pu: f64, pv: f64| -> Option<f64> {
        let [x, y] = ray_at(pu, pv);
        let ray = Vector3::new(x, y, 1.0);
        let denom = n.dot(&ray);
        if denom.abs() > 1e-12 && d / denom > 0.0 {
            let pb = board_from_camera * Point3::from(ray * (d / denom));
            target.albedo(pb.x, pb.y)
        } else {
            None
        }
    };
    let level = |albedo: Option<f64>| albedo.map_or(params.background, |a| a * params.white);
    // Albedo at the pixel corners: a pixel whose four corners agree and
    // which is not near a square's or the sheet's vertex lies in one square
    // (edges are straight across a pixel), so one sample gives its exact
    // average; only the others are supersampled.
    let mut at_corner = Vec::with_capacity((w + 1) * (h + 1));
    for v in 0..=h {
        for u in 0..=w {
            at_corner.push(albedo_at(u as f64 - 0.5, v as f64 - 0.5));
        }
    }
    let mut near_vertex = vec![false; w * h];
    for (x, y) in target.vertices() {
        let Ok(p) = camera.project(&(camera_from_board * Point3::new(x, y, 0.0))) else {
            continue;
        };
        let reach = VERTEX_REACH_PX;
        let (u0, u1) = ((p.x - reach).floor().max(0.0), (p.x + reach).ceil().min(w as f64 - 1.0));
        let (v0, v1) = ((p.y - reach).floor().max(0.0), (p.y + reach).ceil().min(h as f64 - 1.0));
        if u0 > u1 || v0 > v1 {
            continue;
        }
        for v in v0 as usize..=v1 as usize {
            for u in u0 as usize..=u1 as usize {
                near_vertex[v * w + u] = true;
            }
        }
    }
    let (cx, cy) = (0.5 * (w as f64 - 1.0), 0.5 * (h as f64 - 1.0));
    let rmax2 = cx * cx + cy * cy;
    let mut img = vec![0f64; w * h];
    for v in 0..h {
        for u in 0..w {
            let c = at_corner[v * (w + 1) + u];
            let uniform = !near_vertex[v * w + u]
                && at_corner[v * (w + 1) + u + 1] == c
                && at_corner[(v + 1) * (w + 1) + u] == c
                && at_corner[(v + 1) * (w + 1) + u + 1] == c;
            let corners = [
                at_corner[v * (w + 1) + u],
                at_corner[v * (w + 1) + u + 1],
                at_corner[(v + 1) * (w + 1) + u + 1],
                at_corner[(v + 1) * (w + 1) + u],
            ];
            let exact = if uniform || near_vertex[v * w + u] {
                None
            } else {
                one_edge_mean(u as f64 - 0.5, v as f64 - 0.5, corners.map(level), &|x, y| {
                    level(albedo_at(x, y))
                })
            };
            let mean = if uniform {
                level(c)
            } else if let Some(m) = exact {
                m
            } else {
                let mut acc = 0.0;
                for sy in 0..ss {
                    for sx in 0..ss {
                        acc += level(albedo_at(
                            u as f64 - 0.5 + step * (sx as f64 + 0.5),
                            v as f64 - 0.5 + step * (sy as f64 + 0.5),
                        ));
                    }
                }
                acc / (ss * ss) as f64
            };
            let r2 = ((u as f64 - cx).powi(2) + (v as f64 - cy).powi(2)) / rmax2;
            img[v * w + u] = mean * (1.0 - params.vignetting * r2);
        }
    }
    if params.blur_px > 0.0 {
        img = blur(&img, w, h, params.blur_px);
    }
    let data = add_noise(&img, params);
    let corners = target
        .corners()
        .iter()
        .map(|c| camera.project(&(camera_from_board * Point3::new(c.x, c.y, 0.0))))
        .collect::<Result<_, _>>()?;
    Ok(BoardImage {
        width: w,
        height: h,
        data,
        corners,
    })
}

/// The exact mean level over the unit pixel with top-left corner `(x0, y0)`
/// when one straight boundary crosses it: `levels` are the values at its
/// corners (top-left, top-right, bottom-right, bottom-left), `level_at`
/// the value anywhere. The boundary's crossings of the two sides whose
/// ends differ are found by bisection and the pixel is split along the
/// straight segment between them. `None` when the corners hold more than
/// two values or the boundary does not cross exactly two sides (near a
/// vertex: the caller supersamples).
fn one_edge_mean(x0: f64, y0: f64, levels: [f64; 4], level_at: &dyn Fn(f64, f64) -> f64) -> Option<f64> {
    let pos = [(x0, y0), (x0 + 1.0, y0), (x0 + 1.0, y0 + 1.0), (x0, y0 + 1.0)];
    let a = levels[0];
    let b = *levels.iter().find(|&&l| l != a)?;
    if levels.iter().any(|&l| l != a && l != b) {
        return None;
    }
    let changing: Vec<usize> = (0..4).filter(|&k| levels[k] != levels[(k + 1) % 4]).collect();
    if changing.len() != 2 {
        return None;
    }
    let crossing = |k: usize| -> (f64, f64) {
        let (p, q) = (pos[k], pos[(k + 1) % 4]);
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..30 {
            let t = 0.5 * (lo + hi);
            if level_at(p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1)) == levels[k] {
                lo = t;
            } else {
                hi = t;
            }
        }
        let t = 0.5 * (lo + hi);
        (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1))
    };
    // The polygon of the part holding value `a`: walk the pixel's boundary.
    let mut poly = Vec::with_capacity(6);
    for k in 0..4 {
        if levels[k] == a {
            poly.push(pos[k]);
        }
        if changing.contains(&k) {
            poly.push(crossing(k));
        }
    }
    let area = 0.5
        * (0..poly.len())
            .map(|i| {
                let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
                p.0 * q.1 - q.0 * p.1
            })
            .sum::<f64>()
            .abs();
    let area = area.clamp(0.0, 1.0);
    Some(area * a + (1.0 - area) * b)
}

/// Separable Gaussian blur with clamped borders.
fn blur(img: &[f64], w: usize, h: usize, sigma: f64) -> Vec<f64> {
    let r = (3.0 * sigma).ceil() as i64;
    let kernel: Vec<f64> = (-r..=r).map(|i| (-0.5 * (i as f64 / sigma).powi(2)).exp()).collect();
    let norm: f64 = kernel.iter().sum();
    let pass = |src: &[f64], horizontal: bool| -> Vec<f64> {
        let mut out = vec![0.0; w * h];
        for y in 0..h as i64 {
            for x in 0..w as i64 {
                let mut s = 0.0;
                for (k, kv) in kernel.iter().enumerate() {
                    let o = k as i64 - r;
                    let (xx, yy) = if horizontal {
                        ((x + o).clamp(0, w as i64 - 1), y)
                    } else {
                        (x, (y + o).clamp(0, h as i64 - 1))
                    };
                    s += kv * src[yy as usize * w + xx as usize];
                }
                out[y as usize * w + x as usize] = s / norm;
            }
        }
        out
    };
    pass(&pass(img, true), false)
}

/// An image with no board in it, for rejection tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Decoy {
    /// A uniform grey field at the paper level.
    Blank,
    /// Random grey levels between background and paper, blurred with this
    /// σ (px): blobs the size of a few σ, the texture that corner detectors
    /// take for corners.
    BlurredNoise {
        /// Blur σ (px) of the random field, above 0 and at most [`MAX_BLUR_PX`].
        blob_px: f64,
    },
}

/// Renders a [`Decoy`] of `width × height` with the sensor effects of
/// `params` (vignetting, blur, noise; seed `params.seed`).
pub fn render_decoy(width: usize, height: usize, decoy: Decoy, params: &BoardParams) -> Result<Vec<u8>, SimError> {
    params.validate()?;
    if width < 2 || height < 2 {
        return Err(SimError::InvalidParameter {
            name: "width/height",
            value: width.min(height) as f64,
            reason: "must be ≥ 2",
        });
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(params.seed ^ 0x5eed_dec0);
    let mut img = match decoy {
        Decoy::Blank => vec![params.white; width * height],
        Decoy::BlurredNoise { blob_px } => {
            if !(blob_px > 0.0 && blob_px <= MAX_BLUR_PX) {
                return Err(SimError::InvalidParameter {
                    name: "blob_px",
                    value: blob_px,
                    reason: "must be above 0 and at most 1000 px",
                });
            }
            let field: Vec<f64> = (0..width * height).map(|_| rng.random::<f64>()).collect();
            let field = blur(&field, width, height, blob_px);
            // Stretch the blurred field back to the full grey range.
            let (lo, hi) = field
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
            let span = (hi - lo).max(1e-12);
            field
                .iter()
                .map(|&v| params.background + (params.white - params.background) * (v - lo) / span)
                .collect()
        }
    };
    let (cx, cy) = (0.5 * (width as f64 - 1.0), 0.5 * (height as f64 - 1.0));
    let rmax2 = cx * cx + cy * cy;
    for v in 0..height {
        for u in 0..width {
            let r2 = ((u as f64 - cx).powi(2) + (v as f64 - cy).powi(2)) / rmax2;
            img[v * width + u] *= 1.0 - params.vignetting * r2;
        }
    }
    if params.blur_px > 0.0 {
        img = blur(&img, width, height, params.blur_px);
    }
    Ok(add_noise(&img, params))
}

/// Adds the sensor noise of `params` and quantises to 8 bits.
fn add_noise(img: &[f64], params: &BoardParams) -> Vec<u8> {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(params.seed);
    let k = params.noise * 3f64.sqrt(); // four uniforms: σ = √(4/12) = 1/√3
    img.iter()
        .map(|&v| {
            let s: f64 = (0..4).map(|_| rng.random::<f64>()).sum::<f64>() - 2.0;
            (v + k * s).round().clamp(0.0, 255.0) as u8
        })
        .collect()
}
