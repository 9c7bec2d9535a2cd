//! # weldscan-groove
//!
//! From scans to weld-groove parameters: assembly of stripe profiles into a
//! base-frame point cloud (PLY, CSV); per profile the joint's class
//! (single-V, single-bevel, U, fillet; [`classify_profile`]) and its
//! parameters (edges, root, width, depth, bevel angles, misalignment, root
//! gap and face, area, bottom radius, plate thickness to the support or the
//! rib crests of a ribbed table, with first-order standard errors; a
//! fillet's corner, included angle and bisector); along the seam the path
//! with its frames, smoothed, and statistics with outliers; the plane
//! method ([`measure_planes`]) and, with the cargo feature `cad` (default
//! off: it pulls parry3d through `weldscan-mesh`), the comparison with a CAD
//! mesh (`compare_with_mesh`).
//!
//! Lengths in mm, angles in rad; profile points are `(s, h)` in the laser
//! plane ([`ProfileFrame`]), or in the cross-section normal to the seam once
//! [`measure_scan`] knows the seam direction.
//!
//! ## Example
//!
//! ```
//! use nalgebra::Point2;
//! use weldscan_groove::{measure_profile, GrooveParams, JointClass};
//! // Plate tops at h = 0, a 90° V to the root 10 mm below, support at −15 mm.
//! let profile: Vec<Point2<f64>> = (0..=600)
//!     .map(|i| {
//!         let s = -60.0 + 0.2 * i as f64;
//!         let h = if s.abs() > 40.0 { -15.0 } else if s.abs() < 10.0 { -10.0 + s.abs() } else { 0.0 };
//!         Point2::new(s, h)
//!     })
//!     .collect();
//! let m = measure_profile(&profile, &GrooveParams::default())?;
//! assert_eq!(m.class, JointClass::SingleV);
//! assert!((m.top_width - 20.0).abs() < 1e-9 && (m.depth - 10.0).abs() < 1e-9);
//! assert!((m.thickness.unwrap() - 15.0).abs() < 1e-9);
//! # Ok::<(), weldscan_groove::GrooveError>(())
//! ```

#[cfg(feature = "cad")]
mod cad;
mod cloud;
mod error;
mod fillet;
mod parameter;
mod pcd;
mod planes;
mod profile;
mod ribs;
mod seam;

#[cfg(feature = "cad")]
pub use cad::{CadComparison, CadParams, compare_with_mesh};
pub use cloud::{PointCloud, ScanPoint, assemble, base_from_camera};
pub use error::{GrooveError, MissingParts, NoGrooveReason, Side};
pub use fillet::{FilletMeasurement, Joint, classify_profile, measure_fillet};
pub use parameter::{GrooveParameter, ParameterUnit};
pub use pcd::{PcdEncoding, PcdPoint, parse_pcd, read_pcd};
pub use planes::{PlaneMethodParams, PlaneMethodResult, measure_planes};
pub use profile::{
    BackSide, ClassUndecided, FillSurface, GrooveMeasurement, GrooveParams, JointClass, ProfileFrame, Segment,
    ThicknessUnseen, measure_profile, segment_profile,
};
pub use seam::{ParameterStats, SeamPoint, SeamReport, measure_scan, measure_snaps};
