//! ChESS corner response and its peaks.

use nalgebra::Point2;

use super::GrayImage;

/// An owned working image (f32 for the response arithmetic).
pub struct Plane {
    pub width: usize,
    pub height: usize,
    pub data: Vec<f32>,
}

/// Box-filter downsampling by an integer factor (row by row: the pixel sums
/// of each output row are accumulated over its `factor` input rows).
pub fn downsample(image: &GrayImage<'_>, factor: usize) -> Plane {
    let factor = factor.max(1);
    let (w, h) = (image.width() / factor, image.height() / factor);
    let mut data = vec![0f32; w * h];
    let norm = 1.0 / (factor * factor) as f32;
    if factor == 2 {
        // The automatic factor: each output pixel from two row slices.
        for (y, out) in data.chunks_exact_mut(w.max(1)).take(h).enumerate() {
            let (r0, r1) = (image.row(2 * y), image.row(2 * y + 1));
            for ((o, a), b) in out.iter_mut().zip(r0.chunks_exact(2)).zip(r1.chunks_exact(2)) {
                *o = (a[0] as u32 + a[1] as u32 + b[0] as u32 + b[1] as u32) as f32 * norm;
            }
        }
    } else {
        let mut sums = vec![0u32; w];
        for (y, out) in data.chunks_exact_mut(w.max(1)).take(h).enumerate() {
            sums.fill(0);
            for dy in 0..factor {
                let row = image.row(y * factor + dy);
                for (s, px) in sums.iter_mut().zip(row.chunks_exact(factor)) {
                    *s += px.iter().map(|&p| p as u32).sum::<u32>();
                }
            }
            for (o, &s) in out.iter_mut().zip(&sums) {
                *o = s as f32 * norm;
            }
        }
    }
    Plane {
        width: w,
        height: h,
        data,
    }
}

/// ChESS response `SR − DR − 16·|local mean − ring mean|` on a ring of 16
/// samples of the given radius; 0 within `radius` of the border.
pub fn chess_response(img: &Plane, radius: usize) -> Plane {
    let (w, h) = (img.width, img.height);
    let r = radius as f64;
    let offsets: Vec<isize> = (0..16)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 16.0;
            let (dx, dy) = ((r * a.cos()).round() as isize, (r * a.sin()).round() as isize);
            dy * w as isize + dx
        })
        .collect();
    let mut out = vec![0f32; w * h];
    if w <= 2 * radius + 1 || h <= 2 * radius + 1 {
        return Plane {
            width: w,
            height: h,
            data: out,
        };
    }
    let d = &img.data;
    // Row by row, each term of the response accumulated over the row's
    // slices in the order of the per-pixel formula (the same sums, in a
    // form the compiler vectorises).
    let n = w - 2 * radius;
    let (mut sr, mut dr, mut ring_sum) = (vec![0f32; n], vec![0f32; n], vec![0f32; n]);
    for y in radius..h - radius {
        let base = y * w + radius;
        let at = |offset: isize| {
            let start = (base as isize + offset) as usize;
            &d[start..start + n]
        };
        let ring: [&[f32]; 16] = std::array::from_fn(|k| at(offsets[k]));
        sr.fill(0.0);
        for k in 0..4 {
            for ((((o, a), b), c), e) in sr
                .iter_mut()
                .zip(ring[k])
                .zip(ring[k + 8])
                .zip(ring[k + 4])
                .zip(ring[k + 12])
            {
                *o += ((a + b) - (c + e)).abs();
            }
        }
        dr.fill(0.0);
        for k in 0..8 {
            for ((o, a), b) in dr.iter_mut().zip(ring[k]).zip(ring[k + 8]) {
                *o += (a - b).abs();
            }
        }
        ring_sum.copy_from_slice(ring[0]);
        for slice in &ring[1..] {
            for (o, a) in ring_sum.iter_mut().zip(*slice) {
                *o += a;
            }
        }
        let (centre, left, right, up, down) = (at(0), at(-1), at(1), at(-(w as isize)), at(w as isize));
        for (x, o) in out[base..base + n].iter_mut().enumerate() {
            let local = (centre[x] + left[x] + right[x] + up[x] + down[x]) / 5.0;
            *o = sr[x] - dr[x] - 16.0 * (local - ring_sum[x] / 16.0).abs();
        }
    }
    Plane {
        width: w,
        height: h,
        data: out,
    }
}

/// A response peak in working-image pixels.
pub struct Peak {
    pub pos: Point2<f64>,
    pub strength: f64,
}

/// Local maxima in a `(2·nms + 1)²` window above `fraction` of the maximum,
/// with a quadratic sub-pixel offset.
pub fn peaks(resp: &Plane, fraction: f64, nms: usize) -> Vec<Peak> {
    let (w, h) = (resp.width, resp.height);
    // (The response is finite: a plain comparison, which vectorises.)
    let max = resp.data.iter().fold(0f32, |m, &v| if v > m { v } else { m });
    if max <= 0.0 || w <= 2 * nms || h <= 2 * nms {
        return Vec::new();
    }
    let t = (fraction as f32) * max;
    let d = &resp.data;
    let mut out = Vec::new();
    for y in nms..h - nms {
        for x in nms..w - nms {
            let v = d[y * w + x];
            if v <= t {
                continue;
            }
            let beaten = |yy: usize, xx: usize| {
                let o = d[yy * w + xx];
                o > v || (o == v && (yy, xx) < (y, x))
            };
            // The 3 × 3 neighbours first: most pixels above the threshold
            // are beaten there (the window test below gives the same answer).
            if beaten(y, x - 1) || beaten(y, x + 1) || (x - 1..=x + 1).any(|xx| beaten(y - 1, xx) || beaten(y + 1, xx))
            {
                continue;
            }
            let mut is_max = true;
            'win: for yy in y - nms..=y + nms {
                for xx in x - nms..=x + nms {
                    let o = d[yy * w + xx];
                    if o > v || (o == v && (yy, xx) < (y, x)) {
                        is_max = false;
                        break 'win;
                    }
                }
            }
            if !is_max {
                continue;
            }
            let q = |a: f32, b: f32, c: f32| {
                let den = a - 2.0 * b + c;
                if den < 0.0 {
                    (0.5 * (a - c) / den).clamp(-0.5, 0.5) as f64
                } else {
                    0.0
                }
            };
            let dx = q(d[y * w + x - 1], v, d[y * w + x + 1]);
            let dy = q(d[(y - 1) * w + x], v, d[(y + 1) * w + x]);
            out.push(Peak {
                pos: Point2::new(x as f64 + dx, y as f64 + dy),
                strength: v as f64,
            });
        }
    }
    out
}
