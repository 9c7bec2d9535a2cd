//! Denavit-Hartenberg kinematic chains.
//!
//! Two conventions:
//!
//! * [`DhConvention::Standard`] (Denavit & Hartenberg 1955, as in Spong):
//!   `ᶦ⁻¹Tᵢ = Rz(θᵢ) · Tz(dᵢ) · Tx(aᵢ) · Rx(αᵢ)`.
//! * [`DhConvention::Modified`] (Craig 1986):
//!   `ᶦ⁻¹Tᵢ = Rx(αᵢ₋₁) · Tx(aᵢ₋₁) · Rz(θᵢ) · Tz(dᵢ)`, where the row of joint `i`
//!   holds `aᵢ₋₁, αᵢ₋₁`.
//!
//! Each joint maps the controller's joint value `q` to the DH variable by
//! `θ = sign·q + offset` (revolute, `d` fixed) or `d = sign·q + offset`
//! (prismatic, `θ` fixed). The sign and offset absorb the difference between
//! the direction and zero a robot maker uses and the DH frames.
//!
//! `base_from_flange = base_from_link0 · ⁰T₁ · … · ⁿ⁻¹Tₙ` and
//! `base_from_tcp = base_from_flange · flange_from_tcp`. Lengths in mm, angles
//! in rad.

use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};
use weldscan_numeric::{Damping, Trial, central_difference_jacobian};

use crate::KinematicsError;
use crate::quaternion::shepperd;
use crate::trig::sin_cos;

/// Which Denavit-Hartenberg convention the parameters of a chain follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhConvention {
    /// `Rz(θ) Tz(d) Tx(a) Rx(α)`.
    Standard,
    /// Craig's `Rx(α) Tx(a) Rz(θ) Tz(d)`.
    Modified,
}

/// Whether a joint rotates (its value moves `θ`) or slides (it moves `d`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Joint value in rad, added to `θ`.
    Revolute,
    /// Joint value in mm, added to `d`.
    Prismatic,
}

/// One joint of a DH chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhJoint {
    /// Link length `a` (mm).
    pub a: f64,
    /// Link twist `α` (rad).
    pub alpha: f64,
    /// Link offset `d` (mm); the fixed part for a prismatic joint.
    pub d: f64,
    /// Joint angle `θ` (rad); the fixed part for a revolute joint (usually 0,
    /// the zero shift belongs in `offset`).
    pub theta: f64,
    /// Added to the joint's variable after the sign: `sign·q + offset`.
    pub offset: f64,
    /// `+1.0` or `−1.0`: the maker's positive direction relative to the DH axis.
    pub sign: f64,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Allowed range `[min, max]` of the controller's joint value `q`
    /// (rad or mm), if limited.
    pub limits: Option<(f64, f64)>,
}

impl DhJoint {
    /// A revolute joint with sign `+1`, no offset and no limits.
    ///
    /// ```
    /// let j = weldscan_kinematics::DhJoint::revolute(260.0, -std::f64::consts::FRAC_PI_2, 675.0);
    /// assert_eq!(j.sign, 1.0);
    /// ```
    pub fn revolute(a: f64, alpha: f64, d: f64) -> Self {
        Self {
            a,
            alpha,
            d,
            theta: 0.0,
            offset: 0.0,
            sign: 1.0,
            kind: JointKind::Revolute,
            limits: None,
        }
    }

    /// A prismatic joint with sign `+1`, no offset and no limits.
    ///
    /// ```
    /// let j = weldscan_kinematics::DhJoint::prismatic(0.0, 0.0, 0.0);
    /// assert_eq!(j.kind, weldscan_kinematics::JointKind::Prismatic);
    /// ```
    pub fn prismatic(a: f64, alpha: f64, theta: f64) -> Self {
        Self {
            a,
            alpha,
            d: 0.0,
            theta,
            offset: 0.0,
            sign: 1.0,
            kind: JointKind::Prismatic,
            limits: None,
        }
    }

    /// The same joint with `sign` and `offset` set.
    pub fn with_sign_offset(mut self, sign: f64, offset: f64) -> Self {
        self.sign = sign;
        self.offset = offset;
        self
    }

    /// The same joint with limits on `q`.
    pub fn with_limits(mut self, min: f64, max: f64) -> Self {
        self.limits = Some((min, max));
        self
    }

    /// `(θ, d)` for joint value `q`.
    fn theta_d(&self, q: f64) -> (f64, f64) {
        let v = self.sign * q + self.offset;
        match self.kind {
            JointKind::Revolute => (self.theta + v, self.d),
            JointKind::Prismatic => (self.theta, self.d + v),
        }
    }

    /// The transform from this joint's link frame to the previous one,
    /// `ᶦ⁻¹Tᵢ`, for joint value `q`, in the given convention.
    ///
    /// ```
    /// use weldscan_kinematics::{DhConvention, DhJoint};
    /// let j = DhJoint::revolute(100.0, 0.0, 50.0);
    /// let t = j.transform(std::f64::consts::FRAC_PI_2, DhConvention::Standard);
    /// assert!((t.translation.vector - nalgebra::Vector3::new(0.0, 100.0, 50.0)).norm() < 1e-12);
    /// ```
    pub fn transform(&self, q: f64, convention: DhConvention) -> Isometry3<f64> {
        self.transform_with(&TwistTrig::new(self.alpha), q, convention)
    }

    /// [`DhJoint::transform`] with the twist's sines and cosines given: one
    /// `sin_cos` per call (of `θ/2`; `sin θ`, `cos θ` follow from it).
    fn transform_with(&self, twist: &TwistTrig, q: f64, convention: DhConvention) -> Isometry3<f64> {
        let (theta, d) = self.theta_d(q);
        let (hs, hc) = sin_cos(0.5 * theta);
        let (st, ct) = (2.0 * hs * hc, 1.0 - 2.0 * hs * hs);
        let TwistTrig { sa, ca, hsa, hca } = *twist;
        match convention {
            DhConvention::Standard => {
                // Rz(θ)·Rx(α) as a quaternion product, (a cos θ, a sin θ, d).
                let q = Quaternion::new(hc * hca, hc * hsa, hs * hsa, hs * hca);
                Isometry3::from_parts(
                    Translation3::new(self.a * ct, self.a * st, d),
                    UnitQuaternion::new_unchecked(q),
                )
            }
            DhConvention::Modified => {
                // Rx(α)·Rz(θ), (a, −d sin α, d cos α).
                let q = Quaternion::new(hca * hc, hsa * hc, -hsa * hs, hca * hs);
                Isometry3::from_parts(
                    Translation3::new(self.a, -d * sa, d * ca),
                    UnitQuaternion::new_unchecked(q),
                )
            }
        }
    }
}

/// A pose as rotation matrix columns and translation, for composing a chain
/// with column operations (about half the work of quaternion products).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Frame {
    c0: Vector3<f64>,
    c1: Vector3<f64>,
    c2: Vector3<f64>,
    p: Vector3<f64>,
}

impl Frame {
    fn from_isometry(iso: &Isometry3<f64>) -> Self {
        let r = iso.rotation.to_rotation_matrix();
        let m = r.matrix();
        Self {
            c0: m.column(0).into_owned(),
            c1: m.column(1).into_owned(),
            c2: m.column(2).into_owned(),
            p: iso.translation.vector,
        }
    }

    fn to_isometry(self) -> Isometry3<f64> {
        // Products of exact rotations stay orthonormal to rounding, so the
        // quaternion needs no normalisation.
        let q = shepperd(&Matrix3::from_columns(&[self.c0, self.c1, self.c2]));
        Isometry3::from_parts(Translation3::from(self.p), UnitQuaternion::new_unchecked(q))
    }

    /// `self ← self · Rz(θ)`.
    fn rotate_z(&mut self, s: f64, c: f64) {
        let (c0, c1) = (self.c0, self.c1);
        self.c0 = c0 * c + c1 * s;
        self.c1 = c1 * c - c0 * s;
    }

    /// `self ← self · Rx(α)`.
    fn rotate_x(&mut self, s: f64, c: f64) {
        let (c1, c2) = (self.c1, self.c2);
        self.c1 = c1 * c + c2 * s;
        self.c2 = c2 * c - c1 * s;
    }

    /// `self ← self · ᶦ⁻¹Tᵢ(q)`.
    fn append(&mut self, j: &DhJoint, tw: &TwistTrig, q: f64, convention: DhConvention) {
        let (theta, d) = j.theta_d(q);
        let (st, ct) = sin_cos(theta);
        match convention {
            // Zero lengths and twists (half the parameters of a typical
            // arm) are skipped: predictable branches, less arithmetic.
            DhConvention::Standard => {
                // Rz(θ) Tz(d) Tx(a) Rx(α)
                self.rotate_z(st, ct);
                if j.a != 0.0 {
                    self.p += self.c0 * j.a;
                }
                if d != 0.0 {
                    self.p += self.c2 * d;
                }
                if tw.sa != 0.0 || tw.ca != 1.0 {
                    self.rotate_x(tw.sa, tw.ca);
                }
            }
            DhConvention::Modified => {
                // Rx(α) Tx(a) Rz(θ) Tz(d)
                if j.a != 0.0 {
                    self.p += self.c0 * j.a;
                }
                if tw.sa != 0.0 || tw.ca != 1.0 {
                    self.rotate_x(tw.sa, tw.ca);
                }
                self.rotate_z(st, ct);
                if d != 0.0 {
                    self.p += self.c2 * d;
                }
            }
        }
    }
}

/// Sines and cosines of a link twist `α` and of `α/2`, computed once per
/// chain.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TwistTrig {
    sa: f64,
    ca: f64,
    hsa: f64,
    hca: f64,
}

impl TwistTrig {
    fn new(alpha: f64) -> Self {
        let (sa, ca) = alpha.sin_cos();
        let (hsa, hca) = (0.5 * alpha).sin_cos();
        Self { sa, ca, hsa, hca }
    }
}

/// A serial chain of DH joints with a base and a tool transform.
///
/// ```
/// use weldscan_kinematics::{DhChain, DhConvention, DhJoint};
/// use nalgebra::Isometry3;
/// // Planar two-link arm, 300 mm and 200 mm links.
/// let chain = DhChain::new(
///     DhConvention::Standard,
///     vec![DhJoint::revolute(300.0, 0.0, 0.0), DhJoint::revolute(200.0, 0.0, 0.0)],
///     Isometry3::identity(),
///     Isometry3::identity(),
/// )?;
/// let base_from_flange = chain.base_from_flange(&[0.0, std::f64::consts::FRAC_PI_2])?;
/// assert!((base_from_flange.translation.vector - nalgebra::Vector3::new(300.0, 200.0, 0.0)).norm() < 1e-12);
/// # Ok::<(), weldscan_kinematics::KinematicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct DhChain {
    convention: DhConvention,
    joints: Vec<DhJoint>,
    twists: Vec<TwistTrig>,
    base_frame: Frame,
    base_from_link0: Isometry3<f64>,
    flange_from_tcp: Isometry3<f64>,
}

impl DhChain {
    /// A chain from its joints (first to last), the pose of link frame 0 in
    /// the base frame and the tool centre point in the flange frame.
    ///
    /// Errors: no joints, non-finite parameters, a sign other than ±1, or
    /// limits with `min > max`.
    pub fn new(
        convention: DhConvention,
        joints: Vec<DhJoint>,
        base_from_link0: Isometry3<f64>,
        flange_from_tcp: Isometry3<f64>,
    ) -> Result<Self, KinematicsError> {
        if joints.is_empty() {
            return Err(KinematicsError::EmptyChain);
        }
        for (i, j) in joints.iter().enumerate() {
            let finite = [j.a, j.alpha, j.d, j.theta, j.offset, j.sign]
                .iter()
                .all(|v| v.is_finite());
            if !finite || j.sign.abs() != 1.0 {
                return Err(KinematicsError::NonFinite {
                    what: "DH parameter (or a joint sign other than ±1)",
                });
            }
            if let Some((min, max)) = j.limits
                && !(min.is_finite() && max.is_finite() && min <= max)
            {
                return Err(KinematicsError::InvalidLimits { joint: i, min, max });
            }
        }
        for (what, p) in [
            ("base_from_link0", &base_from_link0),
            ("flange_from_tcp", &flange_from_tcp),
        ] {
            if p.translation
                .vector
                .iter()
                .chain(p.rotation.coords.iter())
                .any(|v| !v.is_finite())
            {
                return Err(KinematicsError::NonFinite { what });
            }
        }
        let twists = joints.iter().map(|j| TwistTrig::new(j.alpha)).collect();
        Ok(Self {
            convention,
            joints,
            twists,
            base_frame: Frame::from_isometry(&base_from_link0),
            base_from_link0,
            flange_from_tcp,
        })
    }

    /// The chain's DH convention.
    pub fn convention(&self) -> DhConvention {
        self.convention
    }

    /// The joints, first to last.
    pub fn joints(&self) -> &[DhJoint] {
        &self.joints
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The tool centre point in the flange frame.
    pub fn flange_from_tcp(&self) -> &Isometry3<f64> {
        &self.flange_from_tcp
    }

    /// The same chain with another tool (TCP) offset.
    pub fn with_tool(mut self, flange_from_tcp: Isometry3<f64>) -> Self {
        self.flange_from_tcp = flange_from_tcp;
        self
    }

    /// Checks the number, finiteness and limits of joint values.
    pub fn check_joints(&self, q: &[f64]) -> Result<(), KinematicsError> {
        if q.len() != self.joints.len() {
            return Err(KinematicsError::JointCount {
                expected: self.joints.len(),
                got: q.len(),
            });
        }
        // One cheap pass; the error is located only when something is wrong.
        let all_ok = self.joints.iter().zip(q).all(|(j, &v)| match j.limits {
            Some((min, max)) => v >= min && v <= max,
            None => v.is_finite(),
        });
        if all_ok {
            return Ok(());
        }
        for (i, (j, &v)) in self.joints.iter().zip(q).enumerate() {
            if !v.is_finite() {
                return Err(KinematicsError::NonFinite { what: "joint value" });
            }
            if let Some((min, max)) = j.limits
                && !(min..=max).contains(&v)
            {
                return Err(KinematicsError::JointLimit {
                    joint: i,
                    value: v,
                    min,
                    max,
                });
            }
        }
        Ok(())
    }

    /// Forward kinematics: `base_from_flange` (the last link frame) for joint
    /// values `q`, after checking them with [`DhChain::check_joints`].
    pub fn base_from_flange(&self, q: &[f64]) -> Result<Isometry3<f64>, KinematicsError> {
        self.check_joints(q)?;
        let mut acc = self.base_frame;
        for ((j, tw), &v) in self.joints.iter().zip(&self.twists).zip(q) {
            acc.append(j, tw, v, self.convention);
        }
        Ok(acc.to_isometry())
    }

    /// Forward kinematics of the tool centre point: `base_from_tcp`.
    pub fn base_from_tcp(&self, q: &[f64]) -> Result<Isometry3<f64>, KinematicsError> {
        Ok(self.base_from_flange(q)? * self.flange_from_tcp)
    }

    /// `base_from_link_i` for every link frame `i = 0 … n` (frame 0 is the
    /// chain's base, frame `n` the flange): `n + 1` poses.
    pub fn base_from_links(&self, q: &[f64]) -> Result<Vec<Isometry3<f64>>, KinematicsError> {
        self.check_joints(q)?;
        let mut frames = Vec::with_capacity(q.len() + 1);
        let mut acc = self.base_frame;
        frames.push(self.base_from_link0);
        for ((j, tw), &v) in self.joints.iter().zip(&self.twists).zip(q) {
            acc.append(j, tw, v, self.convention);
            frames.push(acc.to_isometry());
        }
        Ok(frames)
    }
}

/// The joint axis (z of link frame `i − 1` in the standard convention, of
/// link frame `i` in the modified one) in the base frame, for Jacobian-style
/// uses; `frames` as returned by [`DhChain::base_from_links`].
///
/// ```
/// use weldscan_kinematics::{joint_axis, DhChain, DhConvention, DhJoint};
/// use nalgebra::Isometry3;
/// let chain = DhChain::new(DhConvention::Standard, vec![DhJoint::revolute(1.0, 0.0, 0.0)],
///     Isometry3::identity(), Isometry3::identity())?;
/// let frames = chain.base_from_links(&[0.3])?;
/// assert_eq!(joint_axis(&frames, 0, DhConvention::Standard), Some(nalgebra::Vector3::z()));
/// # Ok::<(), weldscan_kinematics::KinematicsError>(())
/// ```
pub fn joint_axis(frames: &[Isometry3<f64>], joint: usize, convention: DhConvention) -> Option<Vector3<f64>> {
    let frame = match convention {
        DhConvention::Standard => frames.get(joint)?,
        DhConvention::Modified => frames.get(joint + 1)?,
    };
    Some(frame.rotation * Vector3::z())
}

/// Settings of [`DhChain::inverse_kinematics`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkParams {
    /// Stop when the position error is below this (mm) …
    pub position_tolerance: f64,
    /// … and the rotation error below this (rad).
    pub rotation_tolerance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
}

impl Default for IkParams {
    /// 1e-9 mm, 1e-12 rad, 200 iterations.
    fn default() -> Self {
        Self {
            position_tolerance: 1e-9,
            rotation_tolerance: 1e-12,
            max_iterations: 200,
        }
    }
}

impl DhChain {
    /// Numerical inverse kinematics of the flange: joint values near `q0`
    /// with `base_from_flange(q) = target`, by damped least squares
    /// (Levenberg-Marquardt) on the pose error, with central-difference
    /// Jacobians. It finds the solution in the branch of `q0`; limits are
    /// checked on the result. Errors: non-finite input, no convergence
    /// ([`KinematicsError::IkNoConvergence`]), or a result outside the limits.
    ///
    /// ```
    /// use weldscan_kinematics::{IkParams, KukaKr16_2};
    /// let robot = KukaKr16_2::nominal();
    /// let q = [1.0, -1.2, 1.7, 0.1, -0.4, -0.2];
    /// let target = robot.base_from_flange(&q)?;
    /// let start = [0.9, -1.1, 1.6, 0.0, -0.3, -0.1];
    /// let back = robot.chain().inverse_kinematics(&target, &start, &IkParams::default())?;
    /// assert!(back.iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9));
    /// # Ok::<(), weldscan_kinematics::KinematicsError>(())
    /// ```
    pub fn inverse_kinematics(
        &self,
        target: &Isometry3<f64>,
        q0: &[f64],
        params: &IkParams,
    ) -> Result<Vec<f64>, KinematicsError> {
        if q0.len() != self.dof() {
            return Err(KinematicsError::JointCount {
                expected: self.dof(),
                got: q0.len(),
            });
        }
        if q0.iter().any(|v| !v.is_finite())
            || target.translation.vector.iter().any(|v| !v.is_finite())
            || target.rotation.coords.iter().any(|v| !v.is_finite())
        {
            return Err(KinematicsError::NonFinite { what: "IK input" });
        }
        let fk = |q: &[f64]| -> Isometry3<f64> {
            let mut acc = self.base_frame;
            for ((j, tw), &v) in self.joints.iter().zip(&self.twists).zip(q) {
                acc.append(j, tw, v, self.convention);
            }
            acc.to_isometry()
        };
        let error = |q: &[f64]| -> nalgebra::Vector6<f64> {
            let e = target.inverse() * fk(q);
            let w = crate::log_so3(&e.rotation.to_rotation_matrix());
            let t = e.translation.vector;
            nalgebra::Vector6::new(t.x, t.y, t.z, w.x * 1000.0, w.y * 1000.0, w.z * 1000.0)
        };
        let n = self.dof();
        let mut q = q0.to_vec();
        let mut e = error(&q);
        let mut damping = Damping::new(1e-3, 1e-15, 10);
        for _ in 0..params.max_iterations {
            let pos = e.fixed_rows::<3>(0).norm();
            let rot = e.fixed_rows::<3>(3).norm() / 1000.0;
            if pos < params.position_tolerance && rot < params.rotation_tolerance {
                break;
            }
            let jac = central_difference_jacobian(n, 1e-7, |k, delta, out| {
                let mut moved = q.clone();
                moved[k] += delta;
                out.clear();
                out.extend_from_slice(error(&moved).as_slice());
            })
            .map_err(|_| KinematicsError::NonFinite { what: "IK Jacobian" })?;
            let jtj = jac.transpose() * &jac;
            let jte = jac.transpose() * nalgebra::DVector::from_column_slice(e.as_slice());
            let accepted = damping.step(|lambda| {
                let mut a = jtj.clone();
                for k in 0..n {
                    a[(k, k)] += lambda * (1.0 + jtj[(k, k)]);
                }
                let Some(chol) = a.cholesky() else {
                    return Trial::Singular;
                };
                let step = chol.solve(&(-&jte));
                let trial: Vec<f64> = q.iter().zip(step.iter()).map(|(x, d)| x + d).collect();
                let et = error(&trial);
                if et.norm() < e.norm() {
                    Trial::Better((trial, et))
                } else {
                    Trial::Worse
                }
            });
            let Some((trial, et)) = accepted else {
                break;
            };
            q = trial;
            e = et;
        }
        let pos = e.fixed_rows::<3>(0).norm();
        let rot = e.fixed_rows::<3>(3).norm() / 1000.0;
        if pos > params.position_tolerance.max(1e-6) || rot > params.rotation_tolerance.max(1e-9) {
            return Err(KinematicsError::IkNoConvergence {
                position_error: pos,
                rotation_error: rot,
            });
        }
        self.check_joints(&q)?;
        Ok(q)
    }
}
