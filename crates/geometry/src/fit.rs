//! Least-squares and total-least-squares fits of planes and lines.
//!
//! * [`fit_plane_z`]: ordinary least squares `z = a x + b y + d`, the model of
//!   the 2019 study; it minimises vertical (z) errors, so it is only right for
//!   planes far from vertical in the frame used.
//! * [`fit_plane_tls`], [`fit_line3_tls`]: total least squares (orthogonal
//!   distances): the principal axes of the centred points, from the
//!   eigen-decomposition of their 3 × 3 scatter matrix, accumulated in two
//!   streaming passes (centroid, then centred scatter).
//! * [`fit_line2_tls`]: orthogonal 2-D line fit for profiles.

use nalgebra::{Matrix3, Point2, Point3, Unit, Vector2, Vector3};

use crate::error::{check_count, check_finite};
use crate::{GeometryError, Line2, Line3, Plane};

/// Smallest accepted ratio of singular values that must be non-zero
/// (e.g. σ₂/σ₁ for a plane): below it the points are collinear (or coincident).
///
/// The singular values come from the eigenvalues of the 3 × 3 scatter matrix,
/// whose rounding floor is about `1e-16 · σ₁²`, so a σ ratio below about
/// `1e-8` cannot be told from zero; this bound keeps a margin above it.
pub const DEGENERACY_RATIO: f64 = 1e-7;

/// Centroid, principal directions (columns, by decreasing spread) and
/// singular values of a set of 3-D points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrincipalAxes {
    /// Mean of the points.
    pub centroid: Point3<f64>,
    /// Orthonormal columns: the directions of largest to smallest spread.
    pub axes: Matrix3<f64>,
    /// Singular values of the centred N × 3 point matrix, decreasing:
    /// `σᵢ² / N` is the variance along axis `i` (mm²).
    pub singular_values: Vector3<f64>,
}

/// Points summed per block before the block sums are added: the rounding
/// error of a sum of N terms then grows like `N / BLOCK + BLOCK` instead of N.
const BLOCK: usize = 1024;

/// Sum of the points' coordinates, by blocks (see [`BLOCK`]), with four
/// independent accumulators inside a block so the additions pipeline.
fn coordinate_sum<'a>(points: impl Iterator<Item = &'a Point3<f64>>) -> Vector3<f64> {
    let mut total = Vector3::zeros();
    let mut lanes = [Vector3::<f64>::zeros(); 4];
    let mut in_block = 0;
    for (i, p) in points.enumerate() {
        lanes[i & 3] += p.coords;
        in_block += 1;
        if in_block == BLOCK {
            total += lanes[0] + lanes[1] + lanes[2] + lanes[3];
            lanes = [Vector3::zeros(); 4];
            in_block = 0;
        }
    }
    total + lanes[0] + lanes[1] + lanes[2] + lanes[3]
}

/// Upper triangle `[xx, xy, xz, yy, yz, zz]` of the scatter matrix
/// `Σ (p − c)(p − c)ᵀ`, summed like [`coordinate_sum`].
fn scatter<'a>(points: impl Iterator<Item = &'a Point3<f64>>, c: &Vector3<f64>) -> [f64; 6] {
    let add = |acc: &mut [f64; 6], o: &[f64; 6]| acc.iter_mut().zip(o).for_each(|(a, b)| *a += b);
    let mut total = [0.0; 6];
    let mut lanes = [[0.0f64; 6]; 2];
    let mut in_block = 0;
    for (i, p) in points.enumerate() {
        let (x, y, z) = (p.x - c.x, p.y - c.y, p.z - c.z);
        let l = &mut lanes[i & 1];
        l[0] += x * x;
        l[1] += x * y;
        l[2] += x * z;
        l[3] += y * y;
        l[4] += y * z;
        l[5] += z * z;
        in_block += 1;
        if in_block == BLOCK {
            let [a, b] = lanes;
            add(&mut total, &a);
            add(&mut total, &b);
            lanes = [[0.0; 6]; 2];
            in_block = 0;
        }
    }
    let [a, b] = lanes;
    add(&mut total, &a);
    add(&mut total, &b);
    total
}

/// Principal axes of 3-D points (at least one point, all finite).
///
/// Two streaming passes: the centroid, then the scatter matrix of the
/// centred points (so no cancellation from large coordinates), whose
/// eigen-decomposition gives the axes and `σᵢ = √λᵢ`. About 2.5 ns a
/// point (`cargo bench --bench ransac`, `tls_fit`).
///
/// ```
/// use nalgebra::Point3;
/// let pts: Vec<_> = (0..10).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
/// let pa = weldscan_geometry::principal_axes(&pts)?;
/// assert!((pa.axes.column(0).x.abs() - 1.0).abs() < 1e-12);
/// assert!(pa.singular_values[1] < 1e-12);
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
pub fn principal_axes(points: &[Point3<f64>]) -> Result<PrincipalAxes, GeometryError> {
    principal_axes_of(points.iter(), points.len())
}

/// [`principal_axes`] of `count` points given by an iterator that can be
/// walked twice (e.g. indexed inliers, without gathering them).
pub(crate) fn principal_axes_of<'a, I>(points: I, count: usize) -> Result<PrincipalAxes, GeometryError>
where
    I: Iterator<Item = &'a Point3<f64>> + Clone,
{
    check_count(count, 1, "principal axes")?;
    let sum = coordinate_sum(points.clone());
    // A NaN or infinite coordinate makes the sum non-finite; finite points
    // whose sum overflows are rejected by the same test.
    if !sum.iter().all(|v| v.is_finite()) {
        return Err(GeometryError::NonFinite { what: "point" });
    }
    let centroid = sum / count as f64;
    let [xx, xy, xz, yy, yz, zz] = scatter(points, &centroid);
    let s = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
    if !s.iter().all(|v| v.is_finite()) {
        return Err(GeometryError::NonFinite { what: "point scatter" });
    }
    let eig = s.symmetric_eigen();
    // Order the eigenvalues decreasingly.
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let axes = Matrix3::from_fn(|i, j| eig.eigenvectors[(i, order[j])]);
    let singular_values = Vector3::from_fn(|i, _| eig.eigenvalues[order[i]].max(0.0).sqrt());
    Ok(PrincipalAxes {
        centroid: Point3::from(centroid),
        axes,
        singular_values,
    })
}

/// Total-least-squares plane through at least three non-collinear points:
/// the plane through the centroid normal to the direction of least spread.
/// The normal is oriented towards +z (or +y, +x when it lies in a
/// coordinate plane) so that results are reproducible.
///
/// ```
/// use nalgebra::Point3;
/// let pts = [Point3::new(0.0, 0.0, 1.0), Point3::new(1.0, 0.0, 1.0), Point3::new(0.0, 1.0, 1.0), Point3::new(1.0, 1.0, 1.0)];
/// let plane = weldscan_geometry::fit_plane_tls(&pts)?;
/// assert!((plane.normal.z - 1.0).abs() < 1e-12 && (plane.distance - 1.0).abs() < 1e-12);
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
pub fn fit_plane_tls(points: &[Point3<f64>]) -> Result<Plane, GeometryError> {
    fit_plane_tls_of(points.iter(), points.len())
}

/// [`fit_plane_tls`] of `count` points given by a re-walkable iterator.
pub(crate) fn fit_plane_tls_of<'a, I>(points: I, count: usize) -> Result<Plane, GeometryError>
where
    I: Iterator<Item = &'a Point3<f64>> + Clone,
{
    check_count(count, 3, "total-least-squares plane")?;
    let pa = principal_axes_of(points, count)?;
    let measure = if pa.singular_values[0] > 0.0 {
        pa.singular_values[1] / pa.singular_values[0]
    } else {
        0.0
    };
    if measure < DEGENERACY_RATIO {
        return Err(GeometryError::Degenerate {
            what: "points are collinear or coincident, no unique plane",
            measure,
        });
    }
    let n: Vector3<f64> = pa.axes.column(2).into_owned();
    let plane = Plane::from_point_normal(&pa.centroid, &orient(n))?;
    Ok(plane)
}

/// Flips `n` so that its first non-negligible component among z, y, x is
/// positive.
fn orient(n: Vector3<f64>) -> Vector3<f64> {
    let key = [n.z, n.y, n.x].into_iter().find(|c| c.abs() > 1e-12).unwrap_or(1.0);
    if key < 0.0 { -n } else { n }
}

/// Total-least-squares 3-D line through at least two distinct points:
/// through the centroid along the direction of largest spread.
///
/// ```
/// use nalgebra::Point3;
/// let pts: Vec<_> = (0..5).map(|i| Point3::new(1.0, 2.0, i as f64)).collect();
/// let line = weldscan_geometry::fit_line3_tls(&pts)?;
/// assert!((line.direction.z.abs() - 1.0).abs() < 1e-12);
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
pub fn fit_line3_tls(points: &[Point3<f64>]) -> Result<Line3, GeometryError> {
    check_count(points.len(), 2, "total-least-squares 3-D line")?;
    let pa = principal_axes(points)?;
    if pa.singular_values[0] < 1e-12 {
        return Err(GeometryError::Degenerate {
            what: "all points coincide, no unique line",
            measure: pa.singular_values[0],
        });
    }
    let d: Vector3<f64> = pa.axes.column(0).into_owned();
    Line3::new(pa.centroid, orient(d))
}

/// Result of [`fit_plane_z`]: `z = a x + b y + d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneZFit {
    /// Slope along x.
    pub a: f64,
    /// Slope along y.
    pub b: f64,
    /// Height at `x = y = 0`.
    pub d: f64,
    /// The same plane as a [`Plane`] (normal towards +z).
    pub plane: Plane,
}

/// Ordinary least-squares plane `z = a x + b y + d` (minimising vertical
/// residuals), as fitted in the 2019 study. Needs three points whose
/// projections on the x-y plane are not collinear.
///
/// ```
/// use nalgebra::Point3;
/// let pts: Vec<_> = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (2.0, 3.0)]
///     .iter().map(|&(x, y)| Point3::new(x, y, 0.5 * x - 0.25 * y + 3.0)).collect();
/// let f = weldscan_geometry::fit_plane_z(&pts)?;
/// assert!((f.a - 0.5).abs() < 1e-12 && (f.b + 0.25).abs() < 1e-12 && (f.d - 3.0).abs() < 1e-12);
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
pub fn fit_plane_z(points: &[Point3<f64>]) -> Result<PlaneZFit, GeometryError> {
    check_count(points.len(), 3, "least-squares plane z = ax + by + d")?;
    check_finite(points, "point")?;
    let n = points.len() as f64;
    let c = points.iter().fold(Vector3::zeros(), |acc, p| acc + p.coords) / n;
    // Centred normal equations for (a, b); d follows from the centroid.
    let (mut sxx, mut sxy, mut syy, mut sxz, mut syz) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for p in points {
        let (x, y, z) = (p.x - c.x, p.y - c.y, p.z - c.z);
        sxx += x * x;
        sxy += x * y;
        syy += y * y;
        sxz += x * z;
        syz += y * z;
    }
    let det = sxx * syy - sxy * sxy;
    let scale = sxx * syy;
    let measure = if scale > 0.0 { det / scale } else { 0.0 };
    if measure < DEGENERACY_RATIO {
        return Err(GeometryError::Degenerate {
            what: "x-y projections are collinear, z = ax + by + d is undetermined",
            measure,
        });
    }
    let a = (sxz * syy - syz * sxy) / det;
    let b = (syz * sxx - sxz * sxy) / det;
    let d = c.z - a * c.x - b * c.y;
    let plane = Plane::from_point_normal(&Point3::new(0.0, 0.0, d), &Vector3::new(-a, -b, 1.0))?;
    Ok(PlaneZFit { a, b, d, plane })
}

/// Total-least-squares 2-D line through at least two distinct points.
/// The direction is the major axis of the scatter matrix,
/// `θ = ½·atan2(2 Sxy, Sxx − Syy)`, exact and stable for every orientation.
///
/// ```
/// use nalgebra::Point2;
/// let pts: Vec<_> = (0..5).map(|i| Point2::new(i as f64, 2.0 * i as f64 + 1.0)).collect();
/// let line = weldscan_geometry::fit_line2_tls(&pts)?;
/// assert!(pts.iter().all(|p| line.signed_distance(p).abs() < 1e-12));
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
pub fn fit_line2_tls(points: &[Point2<f64>]) -> Result<Line2, GeometryError> {
    fit_line2_tls_of(points.iter(), points.len())
}

/// [`fit_line2_tls`] of `count` points given by a re-walkable iterator
/// (the inliers of a robust fit, read in place).
pub(crate) fn fit_line2_tls_of<'a, I>(points: I, count: usize) -> Result<Line2, GeometryError>
where
    I: Iterator<Item = &'a Point2<f64>> + Clone,
{
    check_count(count, 2, "total-least-squares 2-D line")?;
    let n = count as f64;
    let sum = points.clone().fold(Vector2::zeros(), |acc, p| acc + p.coords);
    // A non-finite coordinate makes the sum non-finite: the points are
    // checked only then (one pass fewer on every clean fit).
    if !(sum.x.is_finite() && sum.y.is_finite()) && points.clone().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(GeometryError::NonFinite { what: "point" });
    }
    let c = sum / n;
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in points {
        let (x, y) = (p.x - c.x, p.y - c.y);
        sxx += x * x;
        sxy += x * y;
        syy += y * y;
    }
    if sxx + syy < 1e-24 {
        return Err(GeometryError::Degenerate {
            what: "all points coincide, no unique line",
            measure: sxx + syy,
        });
    }
    let theta = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    let dir = Vector2::new(theta.cos(), theta.sin());
    let normal = Unit::new_unchecked(Vector2::new(-dir.y, dir.x));
    Ok(Line2 {
        distance: normal.dot(&c),
        normal,
    })
}
