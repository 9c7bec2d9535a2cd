//! # weldscan-groove
//!
//! From scans to weld-groove parameters: assembly of stripe profiles into a
//! base-frame point cloud (PLY, CSV), the groove of each profile in the
//! laser plane (edges, root, width, depth, bevel angles, misalignment,
//! area, plate thickness, with first-order standard errors), and their
//! statistics along the seam.
//!
//! Lengths in mm, angles in rad; profile points are `(s, h)` in the laser
//! plane ([`ProfileFrame`]).

mod cad;
mod cloud;
mod error;
mod planes;
mod profile;
mod seam;

pub use cad::{CadComparison, CadParams, compare_with_mesh};
pub use cloud::{PointCloud, ScanPoint, assemble};
pub use error::GrooveError;
pub use planes::{PlaneMethodParams, PlaneMethodResult, measure_planes};
pub use profile::{
    GrooveMeasurement, GrooveParams, JointClass, ProfileFrame, Segment, measure_profile, segment_profile,
};
pub use seam::{PARAMETER_NAMES, ParameterStats, SeamPoint, SeamReport, measure_scan};
