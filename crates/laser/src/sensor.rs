//! The calibrated laser-triangulation sensor: a camera and a laser plane in
//! its frame.

use nalgebra::{Point2, Point3, Vector3};
use weldscan_camera::Camera;
use weldscan_geometry::Plane;

use crate::LaserError;

/// Rays closer to parallel with the laser plane than this angle (rad) give
/// no point: the intersection is ill-conditioned (depth error grows as
/// `1 / sin`).
pub const MIN_RAY_PLANE_ANGLE: f64 = 0.035; // 2°

/// A camera and the laser plane (camera frame, mm).
///
/// ```
/// use nalgebra::{Point2, Vector3, Point3};
/// use weldscan_camera::{Camera, Distortion, Intrinsics};
/// use weldscan_geometry::Plane;
/// use weldscan_laser::LaserSensor;
/// let camera = Camera::new(Intrinsics { fx: 3000.0, fy: 3000.0, cx: 1024.0, cy: 544.0, skew: 0.0 },
///     Distortion::default(), (2048, 1088))?;
/// // A laser plane through (0, 0, 500) tilted 45° about x.
/// let plane = Plane::from_point_normal(&Point3::new(0.0, 0.0, 500.0), &Vector3::new(0.0, 1.0, 1.0)).unwrap();
/// let sensor = LaserSensor::new(camera, plane);
/// let p = sensor.triangulate(&Point2::new(1024.0, 544.0))?.unwrap();
/// assert!((p - Point3::new(0.0, 0.0, 500.0)).norm() < 1e-9);
/// # Ok::<(), weldscan_laser::LaserError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaserSensor {
    /// The calibrated camera.
    pub camera: Camera,
    /// The laser plane in the camera frame.
    pub plane: Plane,
}

impl LaserSensor {
    /// A sensor from its parts.
    pub fn new(camera: Camera, plane: Plane) -> Self {
        Self { camera, plane }
    }

    /// Intersection of the ray through normalised undistorted coordinates
    /// `(x, y)` with the plane; `None` when the ray is within
    /// [`MIN_RAY_PLANE_ANGLE`] of parallel or meets the plane behind the camera.
    #[inline]
    pub fn point_from_normalized(&self, x: f64, y: f64) -> Option<Point3<f64>> {
        let ray = Vector3::new(x, y, 1.0);
        let n = self.plane.normal;
        let denom = n.dot(&ray);
        // sin of the angle between ray and plane = |n·r| / |r|
        if denom.abs() < MIN_RAY_PLANE_ANGLE.sin() * ray.norm() {
            return None;
        }
        let s = self.plane.distance / denom;
        (s > 0.0).then(|| Point3::from(ray * s))
    }

    /// The camera-frame point (mm) of a stripe pixel; `Ok(None)` when its
    /// ray is nearly parallel to the plane. Errors for pixels outside the
    /// image or where undistortion fails.
    pub fn triangulate(&self, pixel: &Point2<f64>) -> Result<Option<Point3<f64>>, LaserError> {
        let (w, h) = self.camera.image_size;
        if !(pixel.x >= -0.5 && pixel.y >= -0.5 && pixel.x <= w as f64 - 0.5 && pixel.y <= h as f64 - 0.5) {
            return Err(LaserError::PixelOutside {
                u: pixel.x,
                v: pixel.y,
                width: w,
                height: h,
            });
        }
        let xy = self.camera.undistort_normalized(pixel)?;
        Ok(self.point_from_normalized(xy.x, xy.y))
    }
}

/// The fast path for whole profiles: for every image column `u` and row
/// `v`, the undistorted normalised coordinates of pixel `(u, v)` (f32),
/// interpolated linearly in `v` for sub-pixel rows. Build once per camera
/// (about 18 MB for 2048 × 1088), then [`ProfileTriangulator::triangulate`]
/// costs a few nanoseconds per column.
#[derive(Debug, Clone)]
pub struct ProfileTriangulator {
    sensor: LaserSensor,
    width: usize,
    height: usize,
    /// `table[v * width + u] = (x, y)` of pixel `(u, v)`: row after row, so
    /// that a profile (one row per column, rows changing little from
    /// column to column) reads neighbouring entries, not one cache line and
    /// page per column.
    table: Vec<[f32; 2]>,
}

impl ProfileTriangulator {
    /// Precomputes the table. Errors when undistortion fails for some pixel
    /// of the image (a distortion model that is not invertible there).
    pub fn new(sensor: LaserSensor) -> Result<Self, LaserError> {
        let (width, height) = sensor.camera.image_size;
        if height < 2 {
            return Err(LaserError::InvalidParameter {
                name: "image height",
                value: height as f64,
                reason: "the profile table needs at least 2 rows",
            });
        }
        sensor.camera.pixel_count()?;
        // Rows on all cores with the `parallel` feature of
        // `weldscan-numeric` (each pixel's entry depends on that pixel only:
        // the same table as a loop over the pixels). A row stops at its
        // first failing pixel; the error is that of the first failing pixel
        // column by column (the least column, then the least row).
        let rows: Vec<usize> = (0..height).collect();
        let per_row = weldscan_numeric::par::map(&rows, |&v| {
            (0..width)
                .map(|u| {
                    let xy = sensor
                        .camera
                        .undistort_normalized(&Point2::new(u as f64, v as f64))
                        .map_err(|e| (u, LaserError::from(e)))?;
                    Ok([xy.x as f32, xy.y as f32])
                })
                .collect::<Result<Vec<[f32; 2]>, (usize, LaserError)>>()
        });
        let mut table_rows = Vec::with_capacity(height);
        let mut first_error: Option<(usize, LaserError)> = None;
        for row in per_row {
            match row {
                Ok(r) => table_rows.push(r),
                Err((u, e)) if first_error.as_ref().is_none_or(|(f, _)| u < *f) => first_error = Some((u, e)),
                Err(_) => {}
            }
        }
        if let Some((_, e)) = first_error {
            return Err(e);
        }
        let table = weldscan_numeric::par::concat(&table_rows);
        Ok(Self {
            sensor,
            width,
            height,
            table,
        })
    }

    /// The sensor.
    pub fn sensor(&self) -> &LaserSensor {
        &self.sensor
    }

    /// Triangulates a profile given as one sub-pixel row per image column
    /// (`rows[u]`, NaN for columns without a stripe) into `out[u]`; columns
    /// without a stripe, outside the image rows or with rays nearly parallel
    /// to the plane give `None`. Returns the number of points.
    pub fn triangulate(&self, rows: &[f64], out: &mut [Option<Point3<f64>>]) -> Result<usize, LaserError> {
        if rows.len() != self.width || out.len() != self.width {
            return Err(LaserError::InvalidParameter {
                name: "profile length",
                value: rows.len().min(out.len()) as f64,
                reason: "rows and out must have one entry per image column",
            });
        }
        let mut count = 0;
        for (u, (&v, o)) in rows.iter().zip(out.iter_mut()).enumerate() {
            *o = self.point(u, v);
            count += usize::from(o.is_some());
        }
        Ok(count)
    }

    /// The camera-frame point of the stripe at sub-pixel row `v` of image
    /// column `u` (what [`ProfileTriangulator::triangulate`] gives for
    /// `rows[u] = v`): `None` for a column outside the image, a row outside
    /// `[0, height − 1]` (NaN included) or a ray nearly parallel to the
    /// plane. For callers that look up pixels one at a time (no per-column
    /// buffers).
    #[inline]
    pub fn point(&self, u: usize, v: f64) -> Option<Point3<f64>> {
        if u >= self.width || !(v >= 0.0 && v <= (self.height - 1) as f64) {
            return None;
        }
        // `v` is in [0, height − 1]: the cast truncates to its floor.
        let v0 = (v as usize).min(self.height - 2);
        let t = (v - v0 as f64) as f32;
        let at = v0 * self.width + u;
        let (a, b) = (self.table[at], self.table[at + self.width]);
        let x = a[0] + t * (b[0] - a[0]);
        let y = a[1] + t * (b[1] - a[1]);
        self.sensor.point_from_normalized(x as f64, y as f64)
    }
}
