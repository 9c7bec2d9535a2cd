//! # weldscan-handeye
//!
//! Eye-in-hand calibration: `X = flange_from_camera` from robot flange poses
//! `A_i = base_from_flange_i` and board poses `B_i = camera_from_board_i`,
//! with `A_i X B_i = base_from_board` for every view. Closed-form solvers
//! (Park & Martin 1994, Tsai & Lenz 1989, Daniilidis 1999, Andreff et al.
//! 2001) on motion pairs `A X = X B`, a consensus over views that finds
//! mis-paired or corrupted poses and per-view 180° board turns, and
//! refinement on SE(3) (AX = XB residuals, or AX = ZB by reprojection).
//!
//! Lengths in mm, angles in rad; poses `nalgebra::Isometry3<f64>` named
//! `a_from_b`.
//!
//! ## Example
//!
//! ```
//! use nalgebra::{Isometry3, Vector3};
//! use weldscan_handeye::*;
//! let x = Isometry3::new(Vector3::new(63.0, 135.0, 107.0), Vector3::new(0.0, 1.57, 0.0));
//! let z = Isometry3::new(Vector3::new(600.0, -1100.0, 300.0), Vector3::new(0.0, 0.0, 0.3));
//! let a: Vec<Isometry3<f64>> = (0..8).map(|i| {
//!     let f = i as f64;
//!     Isometry3::new(Vector3::new(600.0 + 10.0 * f, -1000.0, 900.0), Vector3::new(0.2 * (f * 0.9).sin(), 3.0 + 0.2 * (f * 1.3).cos(), 0.1 * f))
//! }).collect();
//! let b: Vec<Isometry3<f64>> = a.iter().map(|ai| (ai * x).inverse() * z).collect();
//! let he = calibrate_hand_eye(&a, &b, &HandEyeParams::default(), None)?;
//! assert!((he.flange_from_camera.translation.vector - x.translation.vector).norm() < 1e-6);
//! assert!(he.views.iter().all(|v| v.used));
//! # Ok::<(), HandEyeError>(())
//! ```

mod calibrate;
mod error;
mod lm;
mod solvers;

pub use calibrate::{
    HandEye, HandEyeParams, Refinement, ViewRejection, ViewStatus, board_half_turn, calibrate_hand_eye,
    chain_reprojection_error, refine_ax_xb, refine_ax_zb, refine_reprojection, turn_view,
};
pub use error::HandEyeError;
pub use solvers::{MIN_CONDITIONING, Method, Motion, conditioning, motion_pairs, solve, solve_translation};
