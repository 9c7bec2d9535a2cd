//! Plans along a seam: one layer and bead structure for the whole seam,
//! the torch targets of every bead in the robot base frame at every
//! measured section, and travel speeds that keep each bead's area share
//! where the groove widens or narrows.

use nalgebra::{Point2, Point3, Vector3};

use crate::plan::{self, Layout, PassPlan};
use crate::polygon::{self, Axis};
use crate::section::CrossSection;
use crate::{PassError, PassParams};

/// A measured cross-section placed on the seam (base frame, mm).
#[derive(Debug, Clone, PartialEq)]
pub struct SeamSection {
    /// The scan's snap (profile index) it comes from.
    pub snap: usize,
    /// The section's origin `(across, up) = (0, 0)` in the base frame.
    pub origin: Point3<f64>,
    /// Unit `across` axis in the base frame.
    pub across: Vector3<f64>,
    /// Unit `up` axis in the base frame (the plate normal).
    pub up: Vector3<f64>,
    /// The cross-section.
    pub section: CrossSection,
}

impl SeamSection {
    /// A section point in the base frame.
    pub fn base_from_section(&self, p: &Point2<f64>) -> Point3<f64> {
        self.origin + self.across * p.x + self.up * p.y
    }
}

/// One bead at one section of the seam.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeadStation {
    /// The section's snap.
    pub snap: usize,
    /// The bead's area at this section (mm²).
    pub area_mm2: f64,
    /// Torch aim in the section (mm).
    pub target: Point2<f64>,
    /// Torch aim in the base frame (mm).
    pub target_base: Point3<f64>,
    /// Unit torch axis in the base frame, from the target towards the torch.
    pub torch_axis_base: Vector3<f64>,
    /// Work angle (rad), as in [`Bead::work_angle`](crate::Bead::work_angle).
    pub work_angle: f64,
    /// Travel speed (mm/s) for this area, when the deposit is a process.
    pub travel_speed_mm_s: Option<f64>,
}

/// The plan of a seam: the reference section's plan, and per bead (same
/// layer and bead numbers as the reference) its stations along the seam.
#[derive(Debug, Clone, PartialEq)]
pub struct SeamPlan {
    /// Index (into the sections given) of the reference section: the one
    /// with the median area to fill.
    pub reference: usize,
    /// The reference section.
    pub reference_section: CrossSection,
    /// The plan of the reference section (with bead polygons).
    pub plan: PassPlan,
    /// Area to fill per section (mm²), in the order given.
    pub section_areas_mm2: Vec<f64>,
    /// `stations[layer][bead][section]`, layers and beads as in `plan`.
    pub stations: Vec<Vec<Vec<BeadStation>>>,
}

/// Plans a seam: the layers and bead counts come from the section with the
/// median area to fill; every section is split into the same layers and
/// beads with the same area shares, so each bead's area (and travel speed)
/// follows the local groove size.
///
/// ```
/// use nalgebra::{Point3, Vector3};
/// use weldscan_passes::{IdealJoint, PassParams, SeamSection, plan_seam};
/// let sections: Vec<SeamSection> = (0..5)
///     .map(|i| {
///         let v = IdealJoint::V { thickness: 20.0, angle: (55.0 + i as f64).to_radians(), gap: 2.0, root_face: 1.5 };
///         let section = v.sections().unwrap().remove(0).section;
///         SeamSection { snap: i, origin: Point3::new(5.0 * i as f64, 0.0, 0.0), across: Vector3::y(), up: Vector3::z(), section }
///     })
///     .collect();
/// let seam = plan_seam(&sections, &PassParams::default())?;
/// assert_eq!(seam.reference, 2);
/// let first = &seam.stations[0][0];
/// assert_eq!(first.len(), 5);
/// // A wider groove: a larger root bead, a slower travel.
/// assert!(first[4].area_mm2 > first[0].area_mm2);
/// assert!(first[4].travel_speed_mm_s < first[0].travel_speed_mm_s);
/// # Ok::<(), weldscan_passes::PassError>(())
/// ```
pub fn plan_seam(sections: &[SeamSection], params: &PassParams) -> Result<SeamPlan, PassError> {
    params.validate()?;
    if sections.is_empty() {
        return Err(PassError::TooFewPoints {
            what: "seam sections",
            got: 0,
            need: 1,
        });
    }
    for s in sections {
        let finite = s
            .origin
            .iter()
            .chain(s.across.iter())
            .chain(s.up.iter())
            .all(|v| v.is_finite());
        if !finite {
            return Err(PassError::NonFinite {
                what: "seam section frame",
            });
        }
        if (s.across.norm() - 1.0).abs() > 1e-6 || (s.up.norm() - 1.0).abs() > 1e-6 || s.across.dot(&s.up).abs() > 1e-6
        {
            return Err(PassError::Degenerate {
                reason: "a seam section's across and up must be orthonormal",
            });
        }
    }
    let regions = sections
        .iter()
        .map(|s| {
            s.section
                .regions(params.reinforcement_mm, params.cap_overhang_mm, params.crown_points)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let areas: Vec<f64> = regions.iter().map(|r| r.fill.area()).collect();
    let mut by_area: Vec<usize> = (0..areas.len()).collect();
    by_area.sort_by(|&a, &b| areas[a].total_cmp(&areas[b]));
    let reference = by_area[by_area.len() / 2];
    let layout = plan::layout(&regions[reference], params)?;
    let layers = plan::layers_from_layout(&regions[reference].fill, &layout, params, true);
    // Cumulative area shares of the layer tops.
    let total_ref = areas[reference];
    let contours_ref = regions[reference].fill.cut_contours(&[]);
    let shares: Vec<f64> = layout.levels[1..layout.levels.len() - 1]
        .iter()
        .map(|&y| polygon::area_below(&contours_ref, Axis::Up, y) / total_ref)
        .collect();
    let plan = plan::assemble(regions[reference].clone(), layers, params);
    let mut stations: Vec<Vec<Vec<BeadStation>>> = plan
        .layers
        .iter()
        .map(|l| vec![Vec::with_capacity(sections.len()); l.beads.len()])
        .collect();
    for ((s, r), &total) in sections.iter().zip(&regions).zip(&areas) {
        if total.is_nan() || total <= 0.0 {
            return Err(PassError::NothingToFill { area_mm2: total });
        }
        let contours = r.fill.cut_contours(&[]);
        let Some((lo, hi)) = polygon::bounds_of(contours.iter()) else {
            return Err(PassError::NothingToFill { area_mm2: total });
        };
        let mut levels = vec![lo.y];
        levels.extend(
            shares
                .iter()
                .map(|f| polygon::level_for_area(&contours, Axis::Up, f * total)),
        );
        levels.push(hi.y);
        let local = Layout {
            levels,
            counts: layout.counts.clone(),
        };
        let layers = plan::layers_from_layout(&r.fill, &local, params, false);
        for (k, layer) in layers.iter().enumerate() {
            for (i, b) in layer.beads.iter().enumerate() {
                let axis = s.up * b.work_angle.cos() + s.across * b.work_angle.sin();
                stations[k][i].push(BeadStation {
                    snap: s.snap,
                    area_mm2: b.area_mm2,
                    target: b.target,
                    target_base: s.base_from_section(&b.target),
                    torch_axis_base: axis,
                    work_angle: b.work_angle,
                    travel_speed_mm_s: b.travel_speed_mm_s,
                });
            }
        }
    }
    Ok(SeamPlan {
        reference,
        reference_section: sections[reference].section.clone(),
        plan,
        section_areas_mm2: areas,
        stations,
    })
}
