//! Sensor design figures: what a camera, lens, laser and mounting will see,
//! and how well, before anything is built.
//!
//! Thin-lens optics with the work distance `D` measured from the lens to the
//! object: magnification `m = f / (D − f)`, so an image length `s` covers
//! `s / m` on the object. Lengths in mm, angles in rad unless a name says
//! `_deg`.
//!
//! ## The 2019 rig
//!
//! 16 mm lens, 2048 × 1088 pixels of 5.5 µm (an 11.264 × 5.984 mm sensor),
//! 500 mm work distance, 45° laser fan: field of view 38.8° × 21.2°
//! (43.5° diagonal), 340.7 × 181.0 mm at 500 mm, 0.1664 mm per pixel; the fan
//! gives a 414.2 mm line, 331.4 mm of it usable (80 %).
//!
//! Triangulation angle, three ways (tested in `tests/laser_real.rs` and
//! this crate's tests):
//!
//! | source | angle |
//! | --- | --- |
//! | stated in 2019 | 49.5° |
//! | nominal geometry, 325 mm baseline at 500 mm, one axis perpendicular to the surface: `atan(325 / 500)` | 33.0° |
//! | calibrated laser plane on the recording: angle between the optical axis and the plane | 23.6° |
//!
//! The stated 49.5° follows from neither the baseline and distance nor the
//! calibration; the calibrated plane crosses the optical axis 678 mm from
//! the camera, not at 500 mm, so the rig as recorded was not set up as
//! described. The small-angle depth resolution `ΔX / tan Θ` at 500 mm is
//! 0.1664 / tan 33.0° = 0.26 mm per pixel of stripe shift with the nominal
//! angle and 0.1664 / tan 23.6° = 0.38 mm with the calibrated one; the exact
//! figure from the calibrated sensor ([`depth_per_pixel`]) at the image
//! centre, where the stripe lies 678 mm away, is 0.58 mm per pixel (0.53 mm
//! along the optical axis), so a 0.1 px stripe noise gives 0.053 mm of depth
//! noise there ([`depth_noise`]).

use nalgebra::{Point2, Point3};

use crate::{LaserError, LaserSensor};

fn positive(name: &'static str, value: f64) -> Result<f64, LaserError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(LaserError::InvalidParameter {
            name,
            value,
            reason: "must be finite and > 0",
        })
    }
}

/// A camera and lens: focal length, pixel pitch and resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Optics {
    /// Focal length (mm).
    pub focal_mm: f64,
    /// Pixel pitch (mm).
    pub pixel_mm: f64,
    /// Pixels `(width, height)`.
    pub resolution: (usize, usize),
}

/// Field of view and covered area.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldOfView {
    /// Horizontal angle (rad).
    pub horizontal: f64,
    /// Vertical angle (rad).
    pub vertical: f64,
    /// Diagonal angle (rad).
    pub diagonal: f64,
    /// Scene width covered at the work distance (mm).
    pub width_mm: f64,
    /// Scene height covered at the work distance (mm).
    pub height_mm: f64,
}

impl Optics {
    /// The 2019 rig: 16 mm lens, 5.5 µm pixels, 2048 × 1088.
    pub fn rig_2019() -> Self {
        Self {
            focal_mm: 16.0,
            pixel_mm: 0.0055,
            resolution: (2048, 1088),
        }
    }

    fn check(&self) -> Result<(), LaserError> {
        positive("focal_mm", self.focal_mm)?;
        positive("pixel_mm", self.pixel_mm)?;
        positive("resolution", (self.resolution.0.min(self.resolution.1)) as f64)?;
        Ok(())
    }

    /// Sensor size `(width, height)` in mm.
    pub fn sensor_mm(&self) -> (f64, f64) {
        (
            self.resolution.0 as f64 * self.pixel_mm,
            self.resolution.1 as f64 * self.pixel_mm,
        )
    }

    /// Magnification `f / (D − f)` at work distance `D` (mm); errors when
    /// `D ≤ f`.
    ///
    /// ```
    /// let m = weldscan_laser::design::Optics::rig_2019().magnification(500.0)?;
    /// assert!((m - 16.0 / 484.0).abs() < 1e-15);
    /// # Ok::<(), weldscan_laser::LaserError>(())
    /// ```
    pub fn magnification(&self, distance_mm: f64) -> Result<f64, LaserError> {
        self.check()?;
        positive("distance_mm", distance_mm)?;
        if distance_mm <= self.focal_mm {
            return Err(LaserError::InvalidParameter {
                name: "distance_mm",
                value: distance_mm,
                reason: "the object must be farther than the focal length",
            });
        }
        Ok(self.focal_mm / (distance_mm - self.focal_mm))
    }

    /// Field of view (angles from the sensor size and focal length) and the
    /// area covered at `distance_mm`.
    ///
    /// ```
    /// let fov = weldscan_laser::design::Optics::rig_2019().field_of_view(500.0)?;
    /// assert!((fov.horizontal.to_degrees() - 38.78).abs() < 0.01);
    /// # Ok::<(), weldscan_laser::LaserError>(())
    /// ```
    pub fn field_of_view(&self, distance_mm: f64) -> Result<FieldOfView, LaserError> {
        let m = self.magnification(distance_mm)?;
        let (w, h) = self.sensor_mm();
        let angle = |s: f64| 2.0 * (0.5 * s / self.focal_mm).atan();
        Ok(FieldOfView {
            horizontal: angle(w),
            vertical: angle(h),
            diagonal: angle(w.hypot(h)),
            width_mm: w / m,
            height_mm: h / m,
        })
    }

    /// Lateral resolution: object size of one pixel at `distance_mm` (mm).
    pub fn mm_per_pixel(&self, distance_mm: f64) -> Result<f64, LaserError> {
        Ok(self.pixel_mm / self.magnification(distance_mm)?)
    }

    /// Smallest feature that spans two pixels at `distance_mm` (mm).
    pub fn smallest_feature_mm(&self, distance_mm: f64) -> Result<f64, LaserError> {
        Ok(2.0 * self.mm_per_pixel(distance_mm)?)
    }

    /// Depth of field `(near, far)` (mm from the lens) for f-number `n` and
    /// circle of confusion `coc_mm`, focused at `distance_mm`; `far` is
    /// infinite beyond the hyperfocal distance.
    ///
    /// ```
    /// let (near, far) = weldscan_laser::design::Optics::rig_2019().depth_of_field(500.0, 1.4, 0.011)?;
    /// assert!(near < 500.0 && far > 500.0);
    /// # Ok::<(), weldscan_laser::LaserError>(())
    /// ```
    pub fn depth_of_field(&self, distance_mm: f64, f_number: f64, coc_mm: f64) -> Result<(f64, f64), LaserError> {
        self.magnification(distance_mm)?;
        positive("f_number", f_number)?;
        positive("coc_mm", coc_mm)?;
        let f = self.focal_mm;
        let hyper = f * f / (f_number * coc_mm) + f;
        let d = distance_mm;
        let near = d * (hyper - f) / (hyper + d - 2.0 * f);
        let far = if d >= hyper {
            f64::INFINITY
        } else {
            d * (hyper - f) / (hyper - d)
        };
        Ok((near, far))
    }
}

/// Length (mm) of the line a laser of fan angle `fan` (rad) draws at
/// `distance_mm`: `2 D tan(fan / 2)`; `usable_fraction` (0, 1] of it has
/// homogeneous light (80 % by a common maker's rule).
///
/// ```
/// use weldscan_laser::design::laser_line_length;
/// let (full, usable) = laser_line_length(45f64.to_radians(), 500.0, 0.8)?;
/// assert!((full - 414.2).abs() < 0.05 && (usable - 331.4).abs() < 0.05);
/// # Ok::<(), weldscan_laser::LaserError>(())
/// ```
pub fn laser_line_length(fan: f64, distance_mm: f64, usable_fraction: f64) -> Result<(f64, f64), LaserError> {
    if !(fan.is_finite() && fan > 0.0 && fan < std::f64::consts::PI) {
        return Err(LaserError::InvalidParameter {
            name: "fan",
            value: fan,
            reason: "must be in (0, π)",
        });
    }
    positive("distance_mm", distance_mm)?;
    if !(usable_fraction > 0.0 && usable_fraction <= 1.0) {
        return Err(LaserError::InvalidParameter {
            name: "usable_fraction",
            value: usable_fraction,
            reason: "must be in (0, 1]",
        });
    }
    let full = 2.0 * distance_mm * (0.5 * fan).tan();
    Ok((full, full * usable_fraction))
}

/// The fan angle (rad) that draws a line of `length_mm` at `distance_mm`.
pub fn fan_for_line_length(length_mm: f64, distance_mm: f64) -> Result<f64, LaserError> {
    positive("length_mm", length_mm)?;
    positive("distance_mm", distance_mm)?;
    Ok(2.0 * (0.5 * length_mm / distance_mm).atan())
}

/// Triangulation angle (rad) of a nominal geometry: one axis perpendicular
/// to the surface at `distance_mm`, the other offset by `baseline_mm` and
/// aimed at the same point: `atan(baseline / distance)`.
pub fn nominal_triangulation_angle(baseline_mm: f64, distance_mm: f64) -> Result<f64, LaserError> {
    Ok(positive("baseline_mm", baseline_mm)?.atan2(positive("distance_mm", distance_mm)?))
}

/// Small-angle depth resolution `ΔZ ≈ ΔX / tan Θ` (reverse geometry: the
/// camera views the surface, the laser is inclined by `Θ`).
pub fn depth_resolution_small_angle(lateral_mm: f64, triangulation_angle: f64) -> Result<f64, LaserError> {
    positive("lateral_mm", lateral_mm)?;
    if !(triangulation_angle > 0.0 && triangulation_angle < std::f64::consts::FRAC_PI_2) {
        return Err(LaserError::InvalidParameter {
            name: "triangulation_angle",
            value: triangulation_angle,
            reason: "must be in (0, π/2)",
        });
    }
    Ok(lateral_mm / triangulation_angle.tan())
}

/// The angle (rad) between a calibrated sensor's optical axis and its laser
/// plane: the triangulation angle the calibration implies.
pub fn plane_axis_angle(sensor: &LaserSensor) -> f64 {
    sensor.plane.normal.z.abs().min(1.0).asin()
}

/// Exact depth resolution at an image position: the 3-D displacement (mm)
/// of the triangulated point when the stripe moves by one pixel row
/// (`v ± ½`), and its component along the optical axis. Errors where the
/// sensor gives no point.
pub fn depth_per_pixel(sensor: &LaserSensor, u: f64, v: f64) -> Result<(f64, f64), LaserError> {
    let p = |vv: f64| -> Result<Point3<f64>, LaserError> {
        sensor.triangulate(&Point2::new(u, vv))?.ok_or(LaserError::Degenerate {
            reason: "the ray is (nearly) parallel to the laser plane here",
        })
    };
    let (a, b) = (p(v - 0.5)?, p(v + 0.5)?);
    Ok(((b - a).norm(), (b.z - a.z).abs()))
}

/// Expected depth noise (mm, 1σ, along the optical axis and in 3-D) from a
/// stripe-centre noise of `sigma_px` rows, by linear error propagation
/// through the sensor.
pub fn depth_noise(sensor: &LaserSensor, u: f64, v: f64, sigma_px: f64) -> Result<(f64, f64), LaserError> {
    positive("sigma_px", sigma_px)?;
    let (d3, dz) = depth_per_pixel(sensor, u, v)?;
    Ok((dz * sigma_px, d3 * sigma_px))
}

/// The range of distances along the optical axis (mm) over which the stripe
/// at image column `u` stays inside the image rows and within the depth of
/// field `(near, far)`: `None` when the two do not overlap or the laser
/// never meets the view.
pub fn measurement_range(sensor: &LaserSensor, u: f64, dof: (f64, f64)) -> Option<(f64, f64)> {
    let h = sensor.camera.image_size.1 as f64;
    let zs: Vec<f64> = [0.0, h - 1.0]
        .iter()
        .filter_map(|&v| sensor.triangulate(&Point2::new(u, v)).ok().flatten().map(|p| p.z))
        .collect();
    if zs.len() < 2 {
        return None;
    }
    let (lo, hi) = (zs[0].min(zs[1]).max(dof.0), zs[0].max(zs[1]).min(dof.1));
    (lo < hi).then_some((lo, hi))
}

/// Whether a viewing direction sees the root of a groove: in the groove's
/// cross-section, with flanks at `left_flank` and `right_flank` (rad) from
/// the surface normal, a ray from the root at `direction` (rad from the
/// normal, positive towards the right flank) clears the groove when
/// `−left_flank ≤ direction ≤ right_flank`. For the root to be measured
/// both the camera's line of sight and the laser must clear it.
pub fn sees_root(left_flank: f64, right_flank: f64, direction: f64) -> bool {
    (-left_flank..=right_flank).contains(&direction)
}

/// Root visibility for a sensor tilted by `tilt` (rad from the surface
/// normal, in the groove's cross-section) with the laser `triangulation_angle`
/// away from the camera axis: `(camera sees it, laser reaches it)`.
pub fn root_visibility(left_flank: f64, right_flank: f64, tilt: f64, triangulation_angle: f64) -> (bool, bool) {
    (
        sees_root(left_flank, right_flank, tilt),
        sees_root(left_flank, right_flank, tilt + triangulation_angle),
    )
}
