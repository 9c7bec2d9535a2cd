//! Robot models.

use std::f64::consts::FRAC_PI_2;

use nalgebra::Isometry3;

use crate::{DhChain, DhConvention, DhJoint, KinematicsError};

/// Link dimensions (mm) of a KUKA KR16-2 style six-axis arm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kr16Dimensions {
    /// Height of axis 2 above the base frame's floor plane (`d₁`).
    pub base_height: f64,
    /// Horizontal offset of axis 2 from axis 1 (`a₁`).
    pub shoulder_offset: f64,
    /// Axis 2 to axis 3 (`a₂`).
    pub upper_arm: f64,
    /// Offset of the forearm axis from axis 3 (`a₃`).
    pub elbow_offset: f64,
    /// Axis 3 to the wrist centre along the forearm (`d₄`).
    pub forearm: f64,
    /// Wrist centre to the flange face (`d₆`).
    pub wrist_to_flange: f64,
}

impl Default for Kr16Dimensions {
    /// The nominal KR16-2 dimensions: 675, 260, 680, 35, 670, 158 mm.
    fn default() -> Self {
        Self {
            base_height: 675.0,
            shoulder_offset: 260.0,
            upper_arm: 680.0,
            elbow_offset: 35.0,
            forearm: 670.0,
            wrist_to_flange: 158.0,
        }
    }
}

/// The KUKA KR16-2 as a standard-DH chain.
///
/// Joint values are the controller's axis values A1…A6 in radians (KUKA
/// displays degrees). The DH variables are
///
/// ```text
/// θ = [−A1, A2, A3 + π/2, −A4, A5, −A6]
/// a = [260, 680, 35, 0, 0, 0] mm,   d = [675, 0, 0, 670, 0, 158] mm,
/// α = [−π/2, 0, π/2, −π/2, π/2, 0]
/// ```
///
/// so that at `A = (0, −90°, 90°, 0, 0, 0)` (KUKA's home) the upper arm is
/// vertical and the forearm points along base +x, 35 mm below axis 3, with the
/// flange z axis forward. The base frame has its origin on
/// axis 1 at the foot (z up, x forward), the flange frame is KUKA's `$FLANGE`
/// (z out of the flange face). These signs and offsets reproduce the flange
/// poses recorded by the controller software in the kr16-vgroove-2019 data
/// set to 1e-15 m (its test).
///
/// Joint limits are the maker's software limits: A1 ±185°, A2 −155°…35°,
/// A3 −130°…154°, A4 ±350°, A5 ±130°, A6 ±350°.
///
/// ```
/// use weldscan_kinematics::KukaKr16_2;
/// let robot = KukaKr16_2::nominal();
/// let home = [0.0, -90f64.to_radians(), 90f64.to_radians(), 0.0, 0.0, 0.0];
/// let p = robot.base_from_flange(&home)?.translation.vector;
/// // flange 260 + 670 + 158 mm ahead, 675 + 680 − 35 mm up
/// assert!((p.x - 1088.0).abs() < 1e-9 && p.y.abs() < 1e-9 && (p.z - 1320.0).abs() < 1e-9);
/// # Ok::<(), weldscan_kinematics::KinematicsError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct KukaKr16_2 {
    chain: DhChain,
}

impl KukaKr16_2 {
    /// The robot with nominal dimensions and no tool.
    pub fn nominal() -> Self {
        // The nominal dimensions are finite, so construction cannot fail;
        // `new` still validates user-supplied dimensions.
        Self::new(Kr16Dimensions::default(), Isometry3::identity())
            .unwrap_or_else(|_| unreachable!("nominal KR16-2 parameters are valid"))
    }

    /// The robot with given dimensions and tool (`flange_from_tcp`).
    pub fn new(dims: Kr16Dimensions, flange_from_tcp: Isometry3<f64>) -> Result<Self, KinematicsError> {
        let deg = |d: f64| d.to_radians();
        let joints = vec![
            DhJoint::revolute(dims.shoulder_offset, -FRAC_PI_2, dims.base_height)
                .with_sign_offset(-1.0, 0.0)
                .with_limits(deg(-185.0), deg(185.0)),
            DhJoint::revolute(dims.upper_arm, 0.0, 0.0).with_limits(deg(-155.0), deg(35.0)),
            DhJoint::revolute(dims.elbow_offset, FRAC_PI_2, 0.0)
                .with_sign_offset(1.0, FRAC_PI_2)
                .with_limits(deg(-130.0), deg(154.0)),
            DhJoint::revolute(0.0, -FRAC_PI_2, dims.forearm)
                .with_sign_offset(-1.0, 0.0)
                .with_limits(deg(-350.0), deg(350.0)),
            DhJoint::revolute(0.0, FRAC_PI_2, 0.0).with_limits(deg(-130.0), deg(130.0)),
            DhJoint::revolute(0.0, 0.0, dims.wrist_to_flange)
                .with_sign_offset(-1.0, 0.0)
                .with_limits(deg(-350.0), deg(350.0)),
        ];
        let chain = DhChain::new(DhConvention::Standard, joints, Isometry3::identity(), flange_from_tcp)?;
        Ok(Self { chain })
    }

    /// The underlying DH chain.
    pub fn chain(&self) -> &DhChain {
        &self.chain
    }

    /// `base_from_flange` (mm) for axis values A1…A6 (rad).
    pub fn base_from_flange(&self, q: &[f64; 6]) -> Result<Isometry3<f64>, KinematicsError> {
        self.chain.base_from_flange(q)
    }

    /// `base_from_tcp` (mm) for axis values A1…A6 (rad).
    pub fn base_from_tcp(&self, q: &[f64; 6]) -> Result<Isometry3<f64>, KinematicsError> {
        self.chain.base_from_tcp(q)
    }
}
