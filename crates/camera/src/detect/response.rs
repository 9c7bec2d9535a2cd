//! ChESS corner response and its peaks.

use nalgebra::Point2;

use super::GrayImage;

/// An owned working image (f32 for the response arithmetic).
pub struct Plane {
    pub width: usize,
    pub height: usize,
    pub data: Vec<f32>,
}

/// Box-filter downsampling by an integer factor.
pub fn downsample(image: &GrayImage<'_>, factor: usize) -> Plane {
    let factor = factor.max(1);
    let (w, h) = (image.width() / factor, image.height() / factor);
    let mut data = vec![0f32; w * h];
    let norm = 1.0 / (factor * factor) as f32;
    for y in 0..h {
        for x in 0..w {
            let mut s = 0u32;
            for dy in 0..factor {
                for dx in 0..factor {
                    s += image.at(x * factor + dx, y * factor + dy) as u32;
                }
            }
            data[y * w + x] = s as f32 * norm;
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
    for y in radius..h - radius {
        for x in radius..w - radius {
            let c = (y * w + x) as isize;
            let mut s = [0f32; 16];
            for (k, o) in offsets.iter().enumerate() {
                s[k] = d[(c + o) as usize];
            }
            let mut sr = 0f32;
            for n in 0..4 {
                sr += ((s[n] + s[n + 8]) - (s[n + 4] + s[n + 12])).abs();
            }
            let mut dr = 0f32;
            for n in 0..8 {
                dr += (s[n] - s[n + 8]).abs();
            }
            let ring_mean = s.iter().sum::<f32>() / 16.0;
            let ci = c as usize;
            let local = (d[ci] + d[ci - 1] + d[ci + 1] + d[ci - w] + d[ci + w]) / 5.0;
            out[ci] = sr - dr - 16.0 * (local - ring_mean).abs();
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
    let max = resp.data.iter().copied().fold(0f32, f32::max);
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
