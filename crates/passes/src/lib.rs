//! # weldscan-passes
//!
//! Multi-pass fill planning from a measured groove: the bead area from the
//! process (wire, wire feed, travel speed, deposition efficiency), the
//! layers from root pass to cap with their beads (cross-section polygon,
//! area, torch target and work angle), the torch targets in the robot base
//! frame along a measured seam with travel speeds that keep each bead's
//! share where the groove widens or narrows, and re-planning after each
//! pass from a new scan (the deposited bead measured and compared with the
//! plan).
//!
//! ## Conventions
//!
//! A cross-section lives in `(across, up)` mm: `across` from the root
//! centre, `up` along the plate normal out of the part (towards the torch).
//! Angles are in radians inside the library; JSON writes degrees and says so
//! in the field name (`work_angle_deg`). Base-frame points are mm.
//! Regions are polygons; intersections, unions and differences come from
//! the [`i_overlay`] crate, areas from the shoelace formula.
//!
//! ## Method
//!
//! Layer-by-layer planning with a trapezoid/parabola bead model (see
//! [`PassParams`]): each layer is a horizontal slab of the region to fill
//! holding a whole number of nominal beads, their number set by the layer's
//! width, the bead width and the overlap; the beads split the slab by
//! vertical cuts into equal areas and are welded from the flanks to the
//! centre. The region to fill is the groove above the measured surface up
//! to a parabolic cap of the given reinforcement, so the planned area is
//! the remaining groove area plus the cap, and no bead leaves the groove.
//! (Layer planning as in Zhang et al., "A multi-pass welding path planning
//! method", and the trapezoid bead model of Suryakumar et al. 2011.)
//!
//! ## Example
//!
//! ```
//! use weldscan_passes::{IdealJoint, PassParams, plan_section};
//! let v = IdealJoint::V { thickness: 20.0, angle: 60f64.to_radians(), gap: 2.0, root_face: 1.5 };
//! let plan = plan_section(&v.sections()?[0].section, &PassParams::default())?;
//! assert!(plan.passes() >= 8 && plan.layers.len() >= 4);
//! for layer in &plan.layers {
//!     for bead in &layer.beads {
//!         assert!(bead.area_mm2 > 0.0 && bead.target.y >= layer.bottom_mm - 1e-9);
//!     }
//! }
//! # Ok::<(), weldscan_passes::PassError>(())
//! ```

mod adapter;
mod error;
mod json;
mod params;
mod plan;
mod polygon;
mod replan;
mod seam;
mod section;
mod svg;

pub use adapter::{SectionParams, rescan_sections, seam_sections, section_from_groove};
pub use json::JointPlan;
pub use replan::{DepositedBead, FillStatus, Replan, ReplanParams, measure_deposit, replan};
pub use seam::{BeadStation, SeamPlan, SeamSection, plan_seam};

pub use error::PassError;
pub use params::{Deposit, LayerOrder, MAX_BEAD_AREA_MM2, MIN_BEAD_AREA_MM2, PassParams, Process};
pub use plan::{Bead, Layer, LayerKind, MAX_BEADS, PassPlan, plan_section};
pub use polygon::{MAX_COORDINATE_MM, Region};
pub use section::{CrossSection, FillRegions, IdealJoint, JointSection, Side};
