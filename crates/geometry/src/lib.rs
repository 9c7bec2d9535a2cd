//! # weldscan-geometry
//!
//! Geometric primitives and estimators for weldscan: points, lines, rays and
//! planes with their intersections; least-squares and total-least-squares
//! fits; a generic robust estimator (RANSAC / MSAC with adaptive iteration
//! count and local optimisation) over a [`Model`] trait; sequential
//! multi-plane segmentation.
//!
//! ## Conventions
//!
//! * `f64`, lengths in millimetres; points are `nalgebra::Point3<f64>` /
//!   `Point2<f64>`.
//! * A [`Plane`] is `n·x = distance` with unit normal `n`; its `[a, b, c, d]`
//!   form is `[n, −distance]`. Signed distances are positive on the normal's
//!   side.
//! * Special cases are explicit outcomes ([`LinePlaneIntersection::Parallel`],
//!   …) or typed errors ([`GeometryError`]), never NaN.
//! * Randomised algorithms take a seed ([`RansacParams::seed`]): same seed,
//!   same result.
//!
//! ## Example
//!
//! ```
//! use nalgebra::Point3;
//! use weldscan_geometry::{ransac, Plane, RansacParams, Threshold};
//! // A tilted plane z = 0.1 x + 5 with one gross outlier.
//! let mut pts: Vec<_> = (0..400)
//!     .map(|i| { let (x, y) = ((i % 20) as f64, (i / 20) as f64); Point3::new(x, y, 0.1 * x + 5.0) })
//!     .collect();
//! pts[7].z += 40.0;
//! let fit = ransac::<Plane>(&pts, &RansacParams { threshold: Threshold::Fixed(0.05), ..Default::default() })?;
//! assert_eq!(fit.inliers.len(), 399);
//! assert!(fit.inlier_stats(&pts)?.max_abs < 1e-9);
//! # Ok::<(), weldscan_geometry::GeometryError>(())
//! ```

mod error;
pub mod fit;
pub mod intersect;
mod models;
mod primitives;
pub mod ransac;
pub mod segment;
mod stats;

pub use error::GeometryError;
pub use fit::{
    DEGENERACY_RATIO, PlaneZFit, PointMoments, PrincipalAxes, fit_line2_tls, fit_line3_tls, fit_plane_tls, fit_plane_z,
    principal_axes,
};
pub use intersect::{
    COINCIDENCE_TOLERANCE, LinePlaneIntersection, PARALLEL_TOLERANCE, PlanePlaneIntersection, RayPlaneIntersection,
    intersect_line_plane, intersect_planes, intersect_ray_plane,
};
pub use models::{Line2Model, Line3Model, PlaneModel};
pub use primitives::{Line2, Line3, MIN_LENGTH, Plane, Ray3};
pub use ransac::{FitSums, Model, NoSums, RansacParams, RansacResult, Scoring, Threshold, ransac};
pub use segment::{PlaneSegment, SegmentParams, Segmentation, segment_planes};
pub use stats::ResidualStats;
/// The workspace's one median (averaging the two middle values for an even
/// count, `None` when empty), re-exported from `weldscan-numeric`.
pub use weldscan_numeric::median;
