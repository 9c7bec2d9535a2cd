//! Random scenes: a joint of a class with random dimensions, on a straight
//! or bent seam, partly filled or tacked, and the sensor view that scans
//! it — everything from one seed.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

use crate::iso::{IsoClass, IsoJoint, JointRanges};
use crate::workpiece::{SeamPath, Workpiece};
use crate::{SessionParams, SimError};

/// Settings of [`random_workpiece`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SceneParams {
    /// Ranges of the joint's dimensions.
    pub joint: JointRanges,
    /// Seam length (mm, > 0; default 100).
    pub length_mm: f64,
    /// Probability of a seam bent in the plate plane (default 0.3).
    pub bent_probability: f64,
    /// Smallest and largest |radius| of a bend (mm; default 50–400; the
    /// smallest is raised where the plates on the inside need more room).
    pub radius_mm: (f64, f64),
    /// Probability of earlier passes in a groove (default 0.3): one to three
    /// layers up to at most `max_fill_fraction` of the depth.
    pub fill_probability: f64,
    /// Highest fill level as a fraction of the groove's depth (default 0.6).
    pub max_fill_fraction: f64,
    /// Probability of a tack weld at the root (default 0.2): 3–4 mm high,
    /// 10–20 mm long, somewhere along the seam.
    pub tack_probability: f64,
}

impl Default for SceneParams {
    fn default() -> Self {
        Self {
            joint: JointRanges::default(),
            length_mm: 100.0,
            bent_probability: 0.3,
            radius_mm: (50.0, 400.0),
            fill_probability: 0.3,
            max_fill_fraction: 0.6,
            tack_probability: 0.2,
        }
    }
}

impl SceneParams {
    /// Checks the probabilities (in [0, 1]), the length and the radii.
    pub fn validate(&self) -> Result<(), SimError> {
        self.joint.validate()?;
        let bad = |name, value: f64, reason| Err(SimError::InvalidParameter { name, value, reason });
        for (name, p) in [
            ("bent_probability", self.bent_probability),
            ("fill_probability", self.fill_probability),
            ("tack_probability", self.tack_probability),
            ("max_fill_fraction", self.max_fill_fraction),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return bad(name, p, "must be in [0, 1]");
            }
        }
        if !(self.length_mm.is_finite() && self.length_mm > 0.0) {
            return bad("length_mm", self.length_mm, "must be finite and > 0");
        }
        let (lo, hi) = self.radius_mm;
        if !(lo.is_finite() && hi.is_finite() && lo >= 1.0 && lo <= hi) {
            return bad("radius_mm", lo, "must be finite, ≥ 1 and ordered");
        }
        Ok(())
    }
}

/// A random workpiece of `class` from `seed` (see [`SceneParams`]).
///
/// ```
/// use weldscan_sim::{IsoClass, SceneParams, random_workpiece};
/// let w = random_workpiece(IsoClass::U, &SceneParams::default(), 11)?;
/// assert_eq!(w, random_workpiece(IsoClass::U, &SceneParams::default(), 11)?);
/// let t = w.truth_at(0.0)?;
/// assert!(t.remaining_area.unwrap() <= t.area.unwrap());
/// # Ok::<(), weldscan_sim::SimError>(())
/// ```
pub fn random_workpiece(class: IsoClass, params: &SceneParams, seed: u64) -> Result<Workpiece, SimError> {
    params.validate()?;
    let joint = IsoJoint::random(class, &params.joint, seed)?;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x5eed_5ce7e);
    let mut u = |lo: f64, hi: f64| if hi > lo { rng.random_range(lo..=hi) } else { lo };
    let length = params.length_mm;
    let bent = u(0.0, 1.0) < params.bent_probability;
    let sign = if u(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
    let r_draw = u(0.0, 1.0);
    let seam = if bent {
        let section = joint.section(crate::iso::DEFAULT_CHORD_MM)?;
        let inner = section
            .plates
            .iter()
            .chain(&section.supports)
            .flatten()
            .map(|p| p.x * sign)
            .fold(0.0, f64::max);
        let lo = params.radius_mm.0.max(inner + 30.0).max(length / 5.0);
        let hi = params.radius_mm.1.max(lo);
        SeamPath::Bent {
            radius: sign * (lo + r_draw * (hi - lo)),
            length,
        }
    } else {
        SeamPath::Straight { length }
    };
    let mut w = Workpiece::new(joint, seam)?;
    if !class.is_groove() {
        return Ok(w);
    }
    let base = w.section().root_face_top;
    let depth = joint.thickness - base;
    let fill = u(0.0, 1.0) < params.fill_probability;
    let layers = 1 + (u(0.0, 2.999) as usize);
    let top = base + params.max_fill_fraction * depth * u(0.3, 1.0);
    let crowns: Vec<f64> = (0..3).map(|_| u(-0.8, 1.0)).collect();
    let tack = u(0.0, 1.0) < params.tack_probability;
    let (tack_len, tack_at, tack_h) = (u(10.0, 20.0), u(-0.4, 0.3), u(3.0, 4.0));
    if fill {
        for (k, crown) in crowns.iter().enumerate().take(layers) {
            let level = base + (top - base) * (k + 1) as f64 / layers as f64;
            w.fill_to(level, *crown, None)?;
        }
    }
    if tack {
        let s0 = tack_at * length;
        let level = if fill { top } else { base } + tack_h.min(0.5 * depth);
        w.fill_to(level, 1.0, Some((s0, s0 + tack_len)))?;
    }
    Ok(w)
}

/// The sensor's view of a scene: grooves straight down from 560 mm, aimed
/// at the root centre on the left plate's top; T and lap corners from the
/// side (rolled 45° about the seam, aimed at the corner, 640 mm away).
/// `count` snaps `step_mm` apart, `seed` for the noise.
pub fn scene_view(workpiece: &Workpiece, count: usize, step_mm: f64, seed: u64) -> SessionParams {
    let j = &workpiece.joint;
    let (aim, tilt, distance_mm) = if j.class.is_groove() {
        ((0.0, j.thickness), 0.0, 560.0)
    } else {
        let c = workpiece.section().left_edge;
        ((c.x, c.y), -std::f64::consts::FRAC_PI_4, 640.0)
    };
    SessionParams {
        count,
        seed,
        step_mm,
        aim,
        tilt,
        distance_mm,
        ..Default::default()
    }
}
