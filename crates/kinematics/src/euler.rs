//! Euler-angle conventions: roll-pitch-yaw (Z-Y-X) and KUKA A-B-C.
//!
//! Both are the intrinsic Z-Y′-X″ sequence, equivalently the extrinsic
//! X-Y-Z sequence:
//!
//! ```text
//! R = Rz(yaw) · Ry(pitch) · Rx(roll)        (roll-pitch-yaw)
//! R = Rz(A)   · Ry(B)     · Rx(C)           (KUKA A-B-C)
//! ```
//!
//! so `A = yaw`, `B = pitch`, `C = roll`. KUKA controllers display A, B, C in
//! degrees; this crate stores radians and converts at the boundary
//! ([`KukaAbc::from_degrees`], [`KukaAbc::to_degrees`]).
//!
//! # Ranges and the gimbal lock
//!
//! Angles extracted from a matrix lie in `yaw, roll ∈ (−π, π]` and
//! `pitch ∈ [−π/2, π/2]`. At `pitch = ±π/2` (gimbal lock) only `yaw ∓ roll`
//! is determined. The extraction then sets `roll = 0` (`C = 0`) and puts the
//! whole rotation about the vertical into `yaw` (`A`), the choice KUKA
//! controllers make. It is taken when `cos(pitch) < GIMBAL_LOCK_COS`.

use nalgebra::Rotation3;

use crate::{rot_x, rot_y, rot_z};

/// Below this value of `cos(pitch)` the extraction treats the rotation as
/// gimbal-locked (see the module docs). `1e-12` keeps round trips exact to
/// ~1e-4 rad in the worst case next to the threshold and to machine precision
/// away from it.
pub const GIMBAL_LOCK_COS: f64 = 1e-12;

/// Z-Y-X angles `(z, y, x)` of `R = Rz(z) Ry(y) Rx(x)`, with the gimbal-lock
/// rule of the module docs.
fn zyx_from_rotation(r: &Rotation3<f64>) -> (f64, f64, f64) {
    let m = r.matrix();
    let cos_y = m[(0, 0)].hypot(m[(1, 0)]);
    let y = (-m[(2, 0)]).atan2(cos_y);
    if cos_y < GIMBAL_LOCK_COS {
        // x = 0; then m01 = -sin z, m11 = cos z for both signs of y.
        ((-m[(0, 1)]).atan2(m[(1, 1)]), y, 0.0)
    } else {
        (m[(1, 0)].atan2(m[(0, 0)]), y, m[(2, 1)].atan2(m[(2, 2)]))
    }
}

fn rotation_from_zyx(z: f64, y: f64, x: f64) -> Rotation3<f64> {
    rot_z(z) * rot_y(y) * rot_x(x)
}

/// Roll, pitch and yaw (rad): `R = Rz(yaw) · Ry(pitch) · Rx(roll)`.
///
/// ```
/// use weldscan_kinematics::Rpy;
/// let rpy = Rpy { roll: 0.1, pitch: -0.2, yaw: 0.3 };
/// let back = Rpy::from_rotation(&rpy.to_rotation());
/// assert!((back.roll - 0.1).abs() < 1e-15 && (back.yaw - 0.3).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rpy {
    /// Rotation about x (rad), applied first.
    pub roll: f64,
    /// Rotation about y (rad).
    pub pitch: f64,
    /// Rotation about z (rad), applied last.
    pub yaw: f64,
}

impl Rpy {
    /// The rotation `Rz(yaw) · Ry(pitch) · Rx(roll)`.
    pub fn to_rotation(&self) -> Rotation3<f64> {
        rotation_from_zyx(self.yaw, self.pitch, self.roll)
    }

    /// Roll, pitch and yaw of a rotation; `roll = 0` at gimbal lock.
    pub fn from_rotation(r: &Rotation3<f64>) -> Self {
        let (yaw, pitch, roll) = zyx_from_rotation(r);
        Self { roll, pitch, yaw }
    }
}

/// KUKA A, B, C angles (rad): `R = Rz(A) · Ry(B) · Rx(C)`.
///
/// ```
/// use weldscan_kinematics::KukaAbc;
/// // A = 90°, B = 0, C = 180°: tool z pointing down, x along base y.
/// let abc = KukaAbc::from_degrees(90.0, 0.0, 180.0);
/// let r = abc.to_rotation();
/// assert!((r * nalgebra::Vector3::z() + nalgebra::Vector3::z()).norm() < 1e-15);
/// let [a, b, c] = KukaAbc::from_rotation(&r).to_degrees();
/// assert!((a - 90.0).abs() < 1e-12 && b.abs() < 1e-12 && (c.abs() - 180.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KukaAbc {
    /// Rotation about z (rad), applied last.
    pub a: f64,
    /// Rotation about y (rad).
    pub b: f64,
    /// Rotation about x (rad), applied first.
    pub c: f64,
}

impl KukaAbc {
    /// From angles in degrees, as a KUKA controller displays them.
    pub fn from_degrees(a_deg: f64, b_deg: f64, c_deg: f64) -> Self {
        Self {
            a: a_deg.to_radians(),
            b: b_deg.to_radians(),
            c: c_deg.to_radians(),
        }
    }

    /// `[A, B, C]` in degrees.
    pub fn to_degrees(&self) -> [f64; 3] {
        [self.a.to_degrees(), self.b.to_degrees(), self.c.to_degrees()]
    }

    /// The rotation `Rz(A) · Ry(B) · Rx(C)`.
    pub fn to_rotation(&self) -> Rotation3<f64> {
        rotation_from_zyx(self.a, self.b, self.c)
    }

    /// A, B, C of a rotation; `C = 0` at gimbal lock (`B = ±90°`).
    pub fn from_rotation(r: &Rotation3<f64>) -> Self {
        let (a, b, c) = zyx_from_rotation(r);
        Self { a, b, c }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn gimbal_lock_keeps_the_rotation() {
        for pitch in [FRAC_PI_2, -FRAC_PI_2] {
            let r = Rpy {
                roll: 0.7,
                pitch,
                yaw: -0.4,
            }
            .to_rotation();
            let e = Rpy::from_rotation(&r);
            assert_eq!(e.roll, 0.0);
            assert!((e.pitch - pitch).abs() < 1e-7);
            assert!(e.to_rotation().angle_to(&r) < 1e-12);
        }
    }
}
