//! Sequential multi-plane segmentation: find the best-supported plane, take
//! its inliers out, repeat.

use nalgebra::Point3;

use crate::{GeometryError, Plane, RansacParams, ResidualStats, ransac};

/// Settings of [`segment_planes`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentParams {
    /// Settings of each plane's RANSAC; the seed is advanced per plane.
    pub ransac: RansacParams,
    /// Inliers a plane needs to be reported.
    pub min_inliers: usize,
    /// Largest number of planes to extract.
    pub max_planes: usize,
}

impl Default for SegmentParams {
    /// Default RANSAC, 100 inliers per plane, up to 8 planes.
    fn default() -> Self {
        Self {
            ransac: RansacParams::default(),
            min_inliers: 100,
            max_planes: 8,
        }
    }
}

/// One extracted plane.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneSegment {
    /// The plane (total-least-squares on its inliers).
    pub plane: Plane,
    /// Indices into the input points, increasing.
    pub inliers: Vec<usize>,
    /// Statistics of the inliers' distances.
    pub stats: ResidualStats,
}

/// The outcome of [`segment_planes`].
#[derive(Debug, Clone, PartialEq)]
pub struct Segmentation {
    /// Planes in the order found (largest support first, as a rule).
    pub planes: Vec<PlaneSegment>,
    /// Indices of the points assigned to no plane, increasing.
    pub unassigned: Vec<usize>,
}

/// Extracts up to `max_planes` planes with at least `min_inliers` inliers
/// each. A point belongs to the first plane that claims it.
///
/// ```
/// use nalgebra::Point3;
/// use weldscan_geometry::{segment_planes, RansacParams, SegmentParams, Threshold};
/// let mut pts = Vec::new();
/// for i in 0..20 { for j in 0..20 {
///     pts.push(Point3::new(i as f64, j as f64, 0.0));          // floor
///     pts.push(Point3::new(i as f64, 30.0, 1.0 + j as f64));   // wall
/// } }
/// let params = SegmentParams {
///     ransac: RansacParams { threshold: Threshold::Fixed(0.01), ..Default::default() },
///     min_inliers: 50, max_planes: 4 };
/// let seg = segment_planes(&pts, &params)?;
/// assert_eq!(seg.planes.len(), 2);
/// assert!(seg.unassigned.is_empty());
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
pub fn segment_planes(points: &[Point3<f64>], params: &SegmentParams) -> Result<Segmentation, GeometryError> {
    crate::error::check_finite(points, "point")?;
    let mut remaining: Vec<usize> = (0..points.len()).collect();
    let mut subset: Vec<Point3<f64>> = Vec::new();
    let mut planes = Vec::new();
    let min_inliers = params.min_inliers.max(3);
    while planes.len() < params.max_planes && remaining.len() >= min_inliers {
        subset.clear();
        subset.extend(remaining.iter().map(|&i| points[i]));
        let mut rp = params.ransac;
        rp.seed = rp.seed.wrapping_add(planes.len() as u64);
        rp.min_inliers = min_inliers;
        let result = match ransac::<Plane>(&subset, &rp) {
            Ok(r) => r,
            Err(GeometryError::NoConsensus { .. }) => break,
            Err(e) => return Err(e),
        };
        let inliers: Vec<usize> = result.inliers.iter().map(|&k| remaining[k]).collect();
        let mut is_inlier = vec![false; subset.len()];
        for &k in &result.inliers {
            is_inlier[k] = true;
        }
        remaining = remaining
            .iter()
            .zip(&is_inlier)
            .filter(|(_, inl)| !**inl)
            .map(|(&i, _)| i)
            .collect();
        planes.push(PlaneSegment {
            plane: result.model,
            inliers,
            stats: result.inlier_stats(&subset)?,
        });
    }
    Ok(Segmentation {
        planes,
        unassigned: remaining,
    })
}
