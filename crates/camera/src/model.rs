//! The pinhole camera with Brown-Conrady lens distortion.
//!
//! A point `X = (X, Y, Z)` in the camera frame (mm, z along the optical axis,
//! x right, y down) projects as
//!
//! ```text
//! x = X / Z,  y = Y / Z,  r² = x² + y²
//! radial = 1 + k1 r² + k2 r⁴ + k3 r⁶
//! x_d = x·radial + 2 p1 x y + p2 (r² + 2x²)
//! y_d = y·radial + p1 (r² + 2y²) + 2 p2 x y
//! u = fx·x_d + skew·y_d + cx,   v = fy·y_d + cy
//! ```
//!
//! (OpenCV's model, with MATLAB's skew term). Pixels are 0-based with
//! `(0, 0)` the centre of the top-left pixel; MATLAB's principal point is one
//! pixel larger in both coordinates.

use nalgebra::{Matrix2, Matrix2x3, Point2, Point3, SMatrix, Unit, Vector2, Vector3};

use crate::CameraError;

/// Pinhole intrinsics (pixels).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intrinsics {
    /// Focal length along u (px).
    pub fx: f64,
    /// Focal length along v (px).
    pub fy: f64,
    /// Principal point column (px, 0-based).
    pub cx: f64,
    /// Principal point row (px, 0-based).
    pub cy: f64,
    /// Skew (px): `u = fx·x + skew·y + cx`.
    pub skew: f64,
}

/// Brown-Conrady distortion coefficients (OpenCV order `k1, k2, p1, p2, k3`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Distortion {
    /// Radial, r².
    pub k1: f64,
    /// Radial, r⁴.
    pub k2: f64,
    /// Tangential.
    pub p1: f64,
    /// Tangential.
    pub p2: f64,
    /// Radial, r⁶.
    pub k3: f64,
}

impl Distortion {
    /// `[k1, k2, p1, p2, k3]`.
    pub fn to_array(&self) -> [f64; 5] {
        [self.k1, self.k2, self.p1, self.p2, self.k3]
    }

    /// From `[k1, k2, p1, p2, k3]`.
    pub fn from_array(a: [f64; 5]) -> Self {
        Self {
            k1: a[0],
            k2: a[1],
            p1: a[2],
            p2: a[3],
            k3: a[4],
        }
    }
}

/// Number of camera parameters in [`Camera::params`] order:
/// `fx, fy, cx, cy, skew, k1, k2, p1, p2, k3`.
pub const N_CAMERA_PARAMS: usize = 10;

/// `∂(u, v)/∂params` of one projection (2 × [`N_CAMERA_PARAMS`]).
pub type ParamJacobian = SMatrix<f64, 2, N_CAMERA_PARAMS>;

/// Names of the camera parameters, in [`Camera::params`] order.
pub const CAMERA_PARAM_NAMES: [&str; N_CAMERA_PARAMS] = ["fx", "fy", "cx", "cy", "skew", "k1", "k2", "p1", "p2", "k3"];

/// A calibrated camera: intrinsics, distortion and image size.
///
/// ```
/// use nalgebra::Point3;
/// use weldscan_camera::{Camera, Distortion, Intrinsics};
/// let cam = Camera::new(
///     Intrinsics { fx: 3000.0, fy: 3000.0, cx: 1024.0, cy: 544.0, skew: 0.0 },
///     Distortion { k1: -0.05, k2: 0.3, ..Default::default() },
///     (2048, 1088),
/// )?;
/// let p = cam.project(&Point3::new(10.0, -5.0, 500.0))?;
/// let ray = cam.unproject(&p)?;
/// assert!((ray.into_inner() - nalgebra::Vector3::new(10.0, -5.0, 500.0).normalize()).norm() < 1e-9);
/// # Ok::<(), weldscan_camera::CameraError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Pinhole intrinsics.
    pub intrinsics: Intrinsics,
    /// Lens distortion.
    pub distortion: Distortion,
    /// Image size `(width, height)` in pixels.
    pub image_size: (usize, usize),
}

/// Largest image side (px) a [`Camera`] accepts: per-pixel tables of the
/// image (undistortion maps, profile tables) must fit in memory.
pub const MAX_IMAGE_SIDE: usize = 1 << 16;

/// Settings of the iterative undistortion.
pub const UNDISTORT_TOLERANCE_PX: f64 = 1e-6;
const UNDISTORT_MAX_ITERATIONS: usize = 30;

impl Camera {
    /// A camera, validated: finite values, positive focal lengths, image
    /// sides from 1 to [`MAX_IMAGE_SIDE`].
    pub fn new(
        intrinsics: Intrinsics,
        distortion: Distortion,
        image_size: (usize, usize),
    ) -> Result<Self, CameraError> {
        let cam = Self {
            intrinsics,
            distortion,
            image_size,
        };
        cam.validate()?;
        Ok(cam)
    }

    /// Width × height: errors for a zero side or one beyond
    /// [`MAX_IMAGE_SIDE`] (the fields are public, so tables built from them
    /// check again).
    pub fn pixel_count(&self) -> Result<usize, CameraError> {
        let (width, height) = self.image_size;
        if width == 0 || height == 0 {
            return Err(CameraError::InvalidIntrinsics {
                reason: "image size must be non-zero",
            });
        }
        if width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
            return Err(CameraError::ImageTooLarge {
                width,
                height,
                max: MAX_IMAGE_SIDE,
            });
        }
        Ok(width * height)
    }

    fn validate(&self) -> Result<(), CameraError> {
        if self.params().iter().any(|v| !v.is_finite()) {
            return Err(CameraError::NonFinite {
                what: "camera parameters",
            });
        }
        if self.intrinsics.fx <= 0.0 || self.intrinsics.fy <= 0.0 {
            return Err(CameraError::InvalidIntrinsics {
                reason: "focal lengths must be positive",
            });
        }
        self.pixel_count()?;
        Ok(())
    }

    /// The parameter vector `fx, fy, cx, cy, skew, k1, k2, p1, p2, k3`.
    pub fn params(&self) -> [f64; N_CAMERA_PARAMS] {
        let i = &self.intrinsics;
        let d = &self.distortion;
        [i.fx, i.fy, i.cx, i.cy, i.skew, d.k1, d.k2, d.p1, d.p2, d.k3]
    }

    /// The camera with a parameter vector (see [`Camera::params`]).
    pub fn with_params(&self, p: &[f64; N_CAMERA_PARAMS]) -> Self {
        Self {
            intrinsics: Intrinsics {
                fx: p[0],
                fy: p[1],
                cx: p[2],
                cy: p[3],
                skew: p[4],
            },
            distortion: Distortion::from_array([p[5], p[6], p[7], p[8], p[9]]),
            image_size: self.image_size,
        }
    }

    /// The 3 × 3 camera matrix `K` (0-based pixels).
    pub fn k_matrix(&self) -> nalgebra::Matrix3<f64> {
        let i = &self.intrinsics;
        nalgebra::Matrix3::new(i.fx, i.skew, i.cx, 0.0, i.fy, i.cy, 0.0, 0.0, 1.0)
    }

    /// Distorted normalised coordinates of undistorted `(x, y)`.
    pub fn distort(&self, x: f64, y: f64) -> Vector2<f64> {
        let d = &self.distortion;
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
        Vector2::new(
            x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
            y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y,
        )
    }

    /// Jacobian of [`Camera::distort`] with respect to `(x, y)`.
    fn distort_jacobian(&self, x: f64, y: f64) -> Matrix2<f64> {
        let d = &self.distortion;
        let r2 = x * x + y * y;
        let radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
        let dr = d.k1 + r2 * (2.0 * d.k2 + 3.0 * d.k3 * r2); // d radial / d r²
        Matrix2::new(
            radial + 2.0 * x * x * dr + 2.0 * d.p1 * y + 6.0 * d.p2 * x,
            2.0 * x * y * dr + 2.0 * d.p1 * x + 2.0 * d.p2 * y,
            2.0 * x * y * dr + 2.0 * d.p1 * x + 2.0 * d.p2 * y,
            radial + 2.0 * y * y * dr + 6.0 * d.p1 * y + 2.0 * d.p2 * x,
        )
    }

    /// Pixel of distorted normalised coordinates.
    fn pixel_of(&self, xd: &Vector2<f64>) -> Point2<f64> {
        let i = &self.intrinsics;
        Point2::new(i.fx * xd.x + i.skew * xd.y + i.cx, i.fy * xd.y + i.cy)
    }

    /// Projects a camera-frame point (mm) to a pixel. Errors when `Z ≤ 0`
    /// or the point is not finite.
    pub fn project(&self, p: &Point3<f64>) -> Result<Point2<f64>, CameraError> {
        if !p.coords.iter().all(|c| c.is_finite()) {
            return Err(CameraError::NonFinite { what: "point" });
        }
        if p.z <= 0.0 {
            return Err(CameraError::BehindCamera { z: p.z });
        }
        Ok(self.pixel_of(&self.distort(p.x / p.z, p.y / p.z)))
    }

    /// Projection with analytic Jacobians: the pixel, `∂(u, v)/∂X` (2 × 3)
    /// and `∂(u, v)/∂params` (2 × 10, [`Camera::params`] order).
    pub fn project_with_jacobians(
        &self,
        p: &Point3<f64>,
    ) -> Result<(Point2<f64>, Matrix2x3<f64>, ParamJacobian), CameraError> {
        let pixel = self.project(p)?;
        let (x, y) = (p.x / p.z, p.y / p.z);
        let i = &self.intrinsics;
        let xd = self.distort(x, y);
        let jd = self.distort_jacobian(x, y);
        let jk = Matrix2::new(i.fx, i.skew, 0.0, i.fy);
        let jn = Matrix2x3::new(1.0 / p.z, 0.0, -x / p.z, 0.0, 1.0 / p.z, -y / p.z);
        let j_point = jk * jd * jn;
        let r2 = x * x + y * y;
        let (r4, r6) = (r2 * r2, r2 * r2 * r2);
        // ∂(x_d, y_d)/∂(k1, k2, p1, p2, k3)
        let jdist = SMatrix::<f64, 2, 5>::new(
            x * r2,
            x * r4,
            2.0 * x * y,
            r2 + 2.0 * x * x,
            x * r6,
            y * r2,
            y * r4,
            r2 + 2.0 * y * y,
            2.0 * x * y,
            y * r6,
        );
        let jdist_px = jk * jdist;
        let mut j_params = SMatrix::<f64, 2, N_CAMERA_PARAMS>::zeros();
        j_params[(0, 0)] = xd.x;
        j_params[(1, 1)] = xd.y;
        j_params[(0, 2)] = 1.0;
        j_params[(1, 3)] = 1.0;
        j_params[(0, 4)] = xd.y;
        j_params.fixed_view_mut::<2, 5>(0, 5).copy_from(&jdist_px);
        Ok((pixel, j_point, j_params))
    }

    /// Undistorted normalised coordinates `(x, y)` of a pixel, by Newton's
    /// method on the distortion model, to [`UNDISTORT_TOLERANCE_PX`] in the
    /// image; a typed error when it does not converge (e.g. outside the
    /// region where the distortion model is invertible).
    pub fn undistort_normalized(&self, pixel: &Point2<f64>) -> Result<Vector2<f64>, CameraError> {
        if !(pixel.x.is_finite() && pixel.y.is_finite()) {
            return Err(CameraError::NonFinite { what: "pixel" });
        }
        let i = &self.intrinsics;
        // Distorted normalised coordinates: invert K.
        let yd = (pixel.y - i.cy) / i.fy;
        let xd = (pixel.x - i.cx - i.skew * yd) / i.fx;
        let target = Vector2::new(xd, yd);
        let mut xy = target;
        for _ in 0..UNDISTORT_MAX_ITERATIONS {
            let err = self.distort(xy.x, xy.y) - target;
            if (err.x * i.fx).hypot(err.y * i.fy) < UNDISTORT_TOLERANCE_PX * 0.01 {
                break;
            }
            let Some(inv) = self.distort_jacobian(xy.x, xy.y).try_inverse() else {
                break;
            };
            xy -= inv * err;
            if !(xy.x.is_finite() && xy.y.is_finite()) {
                break;
            }
        }
        let err = self.distort(xy.x, xy.y) - target;
        let residual_px = (err.x * i.fx).hypot(err.y * i.fy);
        // A root beyond the fold of the distortion (where the model maps
        // backwards) is not the pixel's ray.
        let d = &self.distortion;
        let r2 = xy.norm_squared();
        let radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
        let radial_slope = 1.0 + r2 * (3.0 * d.k1 + r2 * (5.0 * d.k2 + 7.0 * r2 * d.k3)); // d(r·radial)/dr
        if radial <= 0.0 || radial_slope <= 0.0 || self.distort_jacobian(xy.x, xy.y).determinant() <= 0.0 {
            return Err(CameraError::UndistortOutsideModel { u: pixel.x, v: pixel.y });
        }
        if residual_px.is_finite() && residual_px <= UNDISTORT_TOLERANCE_PX {
            Ok(xy)
        } else {
            Err(CameraError::UndistortNoConvergence {
                u: pixel.x,
                v: pixel.y,
                residual_px,
            })
        }
    }

    /// The undistorted pixel (the same `K`, no distortion) of a pixel.
    pub fn undistort_pixel(&self, pixel: &Point2<f64>) -> Result<Point2<f64>, CameraError> {
        let xy = self.undistort_normalized(pixel)?;
        Ok(self.pixel_of(&xy))
    }

    /// The unit ray (camera frame) through a pixel.
    pub fn unproject(&self, pixel: &Point2<f64>) -> Result<Unit<Vector3<f64>>, CameraError> {
        let xy = self.undistort_normalized(pixel)?;
        Ok(Unit::new_normalize(Vector3::new(xy.x, xy.y, 1.0)))
    }
}
