//! Re-planning from a new scan: the deposited bead measured between the
//! scans before and after a pass, compared with its plan, and the rest of
//! the plan redone on the new fill surface.

use nalgebra::{Point2, Vector2};

use crate::plan::{Bead, PassPlan, plan_section};
use crate::polygon::Region;
use crate::section::CrossSection;
use crate::{PassError, PassParams};

/// Whether a deposit matched its plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FillStatus {
    /// Within the tolerance of the planned area.
    Within,
    /// Less than planned beyond the tolerance.
    Underfill,
    /// More than planned beyond the tolerance.
    Overfill,
}

impl FillStatus {
    /// `"within"`, `"underfill"` or `"overfill"`.
    pub fn key(&self) -> &'static str {
        match self {
            FillStatus::Within => "within",
            FillStatus::Underfill => "underfill",
            FillStatus::Overfill => "overfill",
        }
    }
}

/// Re-planning settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplanParams {
    /// Relative area deviation beyond which a deposit is flagged as under-
    /// or overfill, in (0, 1].
    pub fill_tolerance: f64,
    /// Distance from a toe (mm) over which its angle is measured, > 0.
    pub toe_run_mm: f64,
    /// Remaining area (as a share of the nominal bead area) below which the
    /// joint counts as filled, in [0, 1).
    pub done_share: f64,
}

impl Default for ReplanParams {
    fn default() -> Self {
        Self {
            fill_tolerance: 0.15,
            toe_run_mm: 1.0,
            done_share: 0.3,
        }
    }
}

impl ReplanParams {
    /// Checks the ranges documented on the fields.
    pub fn validate(&self) -> Result<(), PassError> {
        let bad = |name, value: f64, range| PassError::BadParameter { name, value, range };
        if !(self.fill_tolerance > 0.0 && self.fill_tolerance <= 1.0) {
            return Err(bad("fill_tolerance", self.fill_tolerance, "(0, 1]"));
        }
        if !(self.toe_run_mm > 0.0 && self.toe_run_mm.is_finite()) {
            return Err(bad("toe_run_mm", self.toe_run_mm, "> 0 mm"));
        }
        if !(0.0..1.0).contains(&self.done_share) {
            return Err(bad("done_share", self.done_share, "[0, 1)"));
        }
        Ok(())
    }
}

/// A bead as deposited: the material between two scans.
#[derive(Debug, Clone, PartialEq)]
pub struct DepositedBead {
    /// The added material.
    pub region: Region,
    /// Its area (mm²).
    pub area_mm2: f64,
    /// Its extent along across (mm).
    pub width_mm: f64,
    /// Its extent along up (mm).
    pub height_mm: f64,
    /// Its centroid (mm).
    pub centroid: Point2<f64>,
    /// Angle (rad) between the new surface and the old one at the left toe,
    /// over `toe_run_mm` (π/2 for a bead standing square on its base).
    pub left_toe_angle: f64,
    /// The same at the right toe.
    pub right_toe_angle: f64,
    /// The bead that was planned, when given: (area − planned) / planned.
    pub area_deviation: Option<f64>,
    /// Centroid minus the planned centroid (mm), when the plan is given.
    pub centroid_offset: Option<Vector2<f64>>,
    /// Against the plan and its tolerance ([`FillStatus::Within`] without a plan).
    pub status: FillStatus,
}

/// Measures the material added between the scans `before` and `after` of
/// the same section (same frame and edges), against `planned` when given.
pub fn measure_deposit(
    before: &CrossSection,
    after: &CrossSection,
    planned: Option<&Bead>,
    params: &ReplanParams,
) -> Result<DepositedBead, PassError> {
    params.validate()?;
    // Air regions extend far beyond both sections; the deposit is what the
    // air lost.
    before.validate()?;
    after.validate()?;
    let frame = before.air_frame(0.0).union(&after.air_frame(0.0));
    let (air_before, _, _) = before.air(&frame);
    let (air_after, _, _) = after.air(&frame);
    let region = air_before.difference(&air_after);
    let area = region.area();
    let (Some((lo, hi)), Some(centroid)) = (region.bounds(), region.centroid()) else {
        return Err(PassError::NothingToFill { area_mm2: area });
    };
    let toe = |x: f64, dir: f64| -> f64 {
        let run = params.toe_run_mm.min(0.5 * (hi.x - lo.x)).max(1e-6);
        let x1 = x + dir * run;
        let base = region.vertical_extent(x).map_or(lo.y, |(l, _)| l);
        match (air_after.vertical_extent(x1), air_before.vertical_extent(x1)) {
            (Some((a, _)), Some((b, _))) => ((a - base).atan2(run) - (b - base).atan2(run)).abs(),
            _ => 0.0,
        }
    };
    let (area_deviation, centroid_offset, status) = match planned {
        Some(p) => {
            let dev = (area - p.area_mm2) / p.area_mm2;
            let status = if dev < -params.fill_tolerance {
                FillStatus::Underfill
            } else if dev > params.fill_tolerance {
                FillStatus::Overfill
            } else {
                FillStatus::Within
            };
            (Some(dev), Some(centroid - p.centroid), status)
        }
        None => (None, None, FillStatus::Within),
    };
    Ok(DepositedBead {
        area_mm2: area,
        width_mm: hi.x - lo.x,
        height_mm: hi.y - lo.y,
        centroid,
        left_toe_angle: toe(lo.x, 1.0),
        right_toe_angle: toe(hi.x, -1.0),
        area_deviation,
        centroid_offset,
        status,
        region,
    })
}

/// The outcome of [`replan`].
#[derive(Debug, Clone, PartialEq)]
pub struct Replan {
    /// The bead just laid, measured.
    pub deposit: DepositedBead,
    /// The plan of what is left (`None` once the joint is filled: less than
    /// `done_share` of a bead remains).
    pub plan: Option<PassPlan>,
}

/// After a pass: measures the deposit between `before` and `after` against
/// `planned` (the bead that was to be laid) and plans the rest on the new
/// surface.
///
/// ```
/// use weldscan_passes::{IdealJoint, PassParams, ReplanParams, plan_section, replan};
/// let y = IdealJoint::V { thickness: 20.0, angle: 60f64.to_radians(), gap: 2.0, root_face: 1.5 };
/// let before = y.sections()?.remove(0).section;
/// let plan = plan_section(&before, &PassParams::default())?;
/// let root = plan.beads_in_order()[0].clone();
/// let after = before.with_material(&root.polygon)?; // as planned
/// let next = replan(&before, &after, Some(&root), &PassParams::default(), &ReplanParams::default())?;
/// assert!(next.deposit.area_deviation.unwrap().abs() < 1e-3);
/// assert_eq!(next.plan.unwrap().passes(), plan.passes() - 1);
/// # Ok::<(), weldscan_passes::PassError>(())
/// ```
pub fn replan(
    before: &CrossSection,
    after: &CrossSection,
    planned: Option<&Bead>,
    params: &PassParams,
    replan_params: &ReplanParams,
) -> Result<Replan, PassError> {
    params.validate()?;
    let deposit = measure_deposit(before, after, planned, replan_params)?;
    let remaining = after
        .regions(params.reinforcement_mm, params.cap_overhang_mm, params.crown_points)?
        .fill
        .area();
    let plan = if remaining < replan_params.done_share * params.bead_area_mm2() {
        None
    } else {
        Some(plan_section(after, params)?)
    };
    Ok(Replan { deposit, plan })
}
