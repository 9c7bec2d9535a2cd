//! Undistortion maps for whole images.

use nalgebra::{Point2, Vector2};

use crate::{Camera, CameraError};

/// For every pixel of the undistorted output image (the same `K`, no
/// distortion), the position in the distorted input image to sample:
/// `source[v * width + u] = (u_src, v_src)`.
#[derive(Debug, Clone, PartialEq)]
pub struct UndistortMap {
    /// Output width.
    pub width: usize,
    /// Output height.
    pub height: usize,
    /// Source positions (px), row-major.
    pub source: Vec<Point2<f32>>,
}

impl UndistortMap {
    /// The map of a camera for its own image size; errors for an image size
    /// [`Camera::pixel_count`] refuses.
    ///
    /// ```
    /// use weldscan_camera::{Camera, Distortion, Intrinsics, UndistortMap};
    /// let cam = Camera::new(Intrinsics { fx: 500.0, fy: 500.0, cx: 31.5, cy: 23.5, skew: 0.0 },
    ///     Distortion { k1: -0.2, ..Default::default() }, (64, 48))?;
    /// let map = UndistortMap::new(&cam)?;
    /// let img = vec![100u8; 64 * 48];
    /// let out = map.remap(&img)?;
    /// assert_eq!(out[24 * 64 + 32], 100);
    /// # Ok::<(), weldscan_camera::CameraError>(())
    /// ```
    pub fn new(camera: &Camera) -> Result<Self, CameraError> {
        let (width, height) = camera.image_size;
        let i = &camera.intrinsics;
        let mut source = Vec::with_capacity(camera.pixel_count()?);
        for v in 0..height {
            for u in 0..width {
                // Ideal pixel → normalised undistorted coordinates → distorted pixel.
                let y = (v as f64 - i.cy) / i.fy;
                let x = (u as f64 - i.cx - i.skew * y) / i.fx;
                let d: Vector2<f64> = camera.distort(x, y);
                let su = i.fx * d.x + i.skew * d.y + i.cx;
                let sv = i.fy * d.y + i.cy;
                source.push(Point2::new(su as f32, sv as f32));
            }
        }
        Ok(Self { width, height, source })
    }

    /// Bilinear remapping of an 8-bit image of the map's size (stride =
    /// width); samples outside the input are 0.
    pub fn remap(&self, image: &[u8]) -> Result<Vec<u8>, CameraError> {
        let (w, h) = (self.width, self.height);
        if image.len() != w * h {
            return Err(CameraError::BadImage {
                got: image.len(),
                need: w * h,
                width: w,
                height: h,
            });
        }
        let px = |u: i64, v: i64| -> f32 {
            if u < 0 || v < 0 || u >= w as i64 || v >= h as i64 {
                0.0
            } else {
                image[v as usize * w + u as usize] as f32
            }
        };
        Ok(self
            .source
            .iter()
            .map(|s| {
                if !(s.x > -1.0 && s.y > -1.0 && s.x < w as f32 && s.y < h as f32) {
                    return 0;
                }
                let (u0, v0) = (s.x.floor(), s.y.floor());
                let (a, b) = (s.x - u0, s.y - v0);
                let (u0, v0) = (u0 as i64, v0 as i64);
                let val = (1.0 - b) * ((1.0 - a) * px(u0, v0) + a * px(u0 + 1, v0))
                    + b * ((1.0 - a) * px(u0, v0 + 1) + a * px(u0 + 1, v0 + 1));
                val.round().clamp(0.0, 255.0) as u8
            })
            .collect())
    }
}
