//! # weldscan-kinematics
//!
//! Rotations, Euler conventions, quaternions, rigid transforms and
//! Denavit-Hartenberg robot kinematics for weldscan: everything needed to turn
//! a robot controller's joint values and poses into `base_from_flange`.
//!
//! ## Conventions
//!
//! * Scalars `f64`; lengths in **millimetres**, angles in **radians**. Convert
//!   metres and degrees once, at the I/O boundary.
//! * Rigid transforms are `nalgebra::Isometry3<f64>` named `a_from_b`: they map
//!   points expressed in frame `b` into frame `a`, and compose right to left,
//!   `base_from_camera = base_from_flange * flange_from_camera` ([`pose`]).
//! * Rotations act on column vectors: `p_a = R_a_from_b · p_b`.
//! * Euler angles: roll-pitch-yaw is `R = Rz(yaw)·Ry(pitch)·Rx(roll)` and KUKA
//!   A-B-C is `R = Rz(A)·Ry(B)·Rx(C)`, so `A = yaw, B = pitch, C = roll`
//!   ([`euler`], where the gimbal lock is documented).
//! * Quaternions `(w, x, y, z)` with `w ≥ 0` as returned here.
//!
//! ## Example
//!
//! ```
//! use weldscan_kinematics::{KukaAbc, KukaKr16_2};
//! // Axis values A1…A6 (rad) of view 1 of the kr16-vgroove-2019 recording.
//! let q = [1.056, -1.221, 1.737, 0.146, -0.400, -0.193];
//! let base_from_flange = KukaKr16_2::nominal().base_from_flange(&q)?;
//! let t = base_from_flange.translation.vector; // mm
//! let [a, b, c] = KukaAbc::from_rotation(&base_from_flange.rotation.to_rotation_matrix()).to_degrees();
//! assert!((t.x - 606.1).abs() < 1.0 && (t.z - 933.5).abs() < 1.0);
//! println!("x {:.3} y {:.3} z {:.3} mm, A {a:.3}° B {b:.3}° C {c:.3}°", t.x, t.y, t.z);
//! # Ok::<(), weldscan_kinematics::KinematicsError>(())
//! ```

pub mod dh;
pub mod distance;
mod error;
pub mod euler;
pub mod pose;
mod quaternion;
mod robots;
mod rotation;
mod so3;
mod trig;

pub use dh::{DhChain, DhConvention, DhJoint, IkParams, JointKind, joint_axis};
pub use distance::{geodesic_angle, quaternion_distance};
pub use error::KinematicsError;
pub use euler::{GIMBAL_LOCK_COS, KukaAbc, Rpy};
pub use pose::{interpolate_pose, pose_from_matrix, pose_from_parts};
pub use quaternion::{quaternion_from_rotation, rotation_from_quaternion, unit_quaternion};
pub use robots::{Kr16Dimensions, KukaKr16_2};
pub use rotation::{ROTATION_TOLERANCE, nearest_rotation, rot_x, rot_y, rot_z, rotation_from_matrix};
pub use so3::{exp_so3, hat, log_so3, rotation_angle, vee};
