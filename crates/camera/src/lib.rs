//! # weldscan-camera
//!
//! Everything needed to turn checkerboard images into a calibrated camera:
//! the pinhole + Brown-Conrady lens model with analytic Jacobians, iterative
//! undistortion, homographies, Zhang's closed-form initialisation,
//! Levenberg-Marquardt refinement with the Schur complement, standard errors,
//! planar-target pose, and checkerboard detection.
//!
//! ## Conventions
//!
//! * Pixels are 0-based, `(0, 0)` the centre of the top-left pixel, u right,
//!   v down (OpenCV). MATLAB's principal point is `(cx + 1, cy + 1)`.
//! * The camera frame has z along the optical axis, x right, y down; mm.
//! * `camera_from_board` maps board points (mm, board plane z = 0) into the
//!   camera frame.
//!
//! ## Example
//!
//! ```
//! use nalgebra::{Isometry3, Point2, Vector3};
//! use weldscan_camera::*;
//! let truth = Camera::new(
//!     Intrinsics { fx: 3000.0, fy: 3005.0, cx: 1030.0, cy: 560.0, skew: 0.0 },
//!     Distortion { k1: -0.05, k2: 0.3, ..Default::default() },
//!     (2048, 1088),
//! )?;
//! let board: Vec<Point2<f64>> = (0..60).map(|i| Point2::new((i % 10) as f64 * 20.0, (i / 10) as f64 * 20.0)).collect();
//! let views: Vec<PlanarView> = [(0.2, 0.1), (-0.25, 0.15), (0.1, -0.3), (-0.1, -0.2)]
//!     .iter()
//!     .map(|&(a, b)| {
//!         let pose = Isometry3::new(Vector3::new(-90.0, -50.0, 600.0), Vector3::new(a, b, 0.05));
//!         let image = board.iter().map(|p| truth.project(&(pose * nalgebra::Point3::new(p.x, p.y, 0.0))).unwrap()).collect();
//!         PlanarView { object: board.clone(), image }
//!     })
//!     .collect();
//! let cal = calibrate(&views, (2048, 1088), &CalibrationParams::default())?;
//! assert!((cal.camera.intrinsics.fx - 3000.0).abs() < 1e-6);
//! assert!(cal.mean_error_px < 1e-8);
//! # Ok::<(), CameraError>(())
//! ```

mod calibrate;
pub mod detect;
mod error;
mod homography;
mod model;
mod undistort_map;
mod zhang;

pub use calibrate::{
    Calibration, CalibrationParams, CandidateFit, DistortionModel, ModelChoice, ModelReason, PlanarView, ViewReport,
    calibrate, planar_target_pose, refine,
};
pub use detect::{
    BoardRejection, BoardSide, Checkerboard, CornerFlaw, DetectError, DetectParams, Exclusion, GrayImage,
    corner_asymmetry, detect_checkerboard, detect_checkerboard_excluding, detect_checkerboards,
};
pub use error::CameraError;
pub use homography::homography_dlt;
pub use model::{
    CAMERA_PARAM_NAMES, Camera, Distortion, Intrinsics, MAX_IMAGE_SIDE, N_CAMERA_PARAMS, ParamJacobian,
    UNDISTORT_TOLERANCE_PX,
};
pub use undistort_map::UndistortMap;
pub use zhang::{pose_from_homography, zhang_intrinsics};
