//! # weldscan-laser
//!
//! Laser-plane calibration and the calibrated triangulation sensor.
//!
//! * [`calibrate_plane`]: from a calibrated camera, per-view board poses and
//!   the stripe pixels of each view, the laser plane in the camera frame, with
//!   per-view statistics, flagged views and leave-one-view-out residuals.
//! * [`LaserSensor`]: camera + plane; triangulates stripe pixels into
//!   camera-frame points (mm). [`ProfileTriangulator`] is its fast path for
//!   whole profiles (a per-pixel undistortion table).
//!
//! ## Conventions
//!
//! Camera frame as in `weldscan-camera` (z along the optical axis, mm);
//! pixels 0-based; the plane is `n·x = distance` with `distance > 0`.
//!
//! ## Example
//!
//! ```
//! use nalgebra::{Isometry3, Point2, Point3, Vector3};
//! use weldscan_camera::{Camera, Distortion, Intrinsics};
//! use weldscan_geometry::Plane;
//! use weldscan_laser::*;
//! let camera = Camera::new(Intrinsics { fx: 3000.0, fy: 3000.0, cx: 1024.0, cy: 544.0, skew: 0.0 },
//!     Distortion { k1: -0.05, k2: 0.3, ..Default::default() }, (2048, 1088))?;
//! let truth = Plane::from_point_normal(&Point3::new(0.0, 0.0, 550.0), &Vector3::new(0.0, 0.76, 0.65)).unwrap();
//! // Two board poses; the stripe is where the laser plane meets each board.
//! let views: Vec<LaserView> = [0.25f64, -0.2].iter().map(|&a| {
//!     let pose = Isometry3::new(Vector3::new(-100.0, -60.0, 560.0), Vector3::new(a, 0.1, 0.0));
//!     let n = pose.rotation * Vector3::z();
//!     let stripe = (200..1800).step_by(8).filter_map(|u| {
//!         // solve for the row where the board point lies on the laser plane
//!         let (mut lo, mut hi) = (0.0f64, 1087.0f64);
//!         let f = |v: f64| {
//!             let xy = camera.undistort_normalized(&Point2::new(u as f64, v)).unwrap();
//!             let ray = Vector3::new(xy.x, xy.y, 1.0);
//!             let p = Point3::from(ray * (n.dot(&pose.translation.vector) / n.dot(&ray)));
//!             truth.signed_distance(&p)
//!         };
//!         if f(lo).signum() == f(hi).signum() { return None; }
//!         for _ in 0..60 { let m = 0.5 * (lo + hi); if f(m).signum() == f(lo).signum() { lo = m } else { hi = m } }
//!         Some(Point2::new(u as f64, 0.5 * (lo + hi)))
//!     }).collect();
//!     LaserView { camera_from_board: pose, stripe }
//! }).collect();
//! let mut params = PlaneCalibrationParams::for_checkerboard(10, 6, 20.0);
//! params.region = BoardRegion { x_min: -500.0, x_max: 500.0, y_min: -500.0, y_max: 500.0 };
//! let cal = calibrate_plane(&camera, &views, &params)?;
//! assert!(cal.plane.normal.dot(&truth.normal).abs() > 1.0 - 1e-12);
//! assert!(cal.inlier_stats.max_abs < 1e-6);
//! # Ok::<(), LaserError>(())
//! ```

mod calibrate;
pub mod design;
mod error;
mod joint;
mod sensor;

pub use calibrate::{
    BoardRegion, LaserView, PlaneCalibration, PlaneCalibrationParams, PlaneViewReport, calibrate_plane, view_points,
};
pub use error::LaserError;
pub use joint::{JointCalibration, JointParams, refine_jointly};
pub use sensor::{LaserSensor, MIN_RAY_PLANE_ANGLE, ProfileTriangulator};
