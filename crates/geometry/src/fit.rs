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

/// Adds the upper triangle `[xx, xy, xz, yy, yz, zz]` of the outer
/// product of `(x, y, z)` with itself to `s`.
#[inline(always)]
fn add_outer(s: &mut [f64; 6], x: f64, y: f64, z: f64) {
    s[0] += x * x;
    s[1] += x * y;
    s[2] += x * z;
    s[3] += y * y;
    s[4] += y * z;
    s[5] += z * z;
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
        add_outer(&mut lanes[i & 1], x, y, z);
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
    check_count(points.len(), 1, "principal axes")?;
    let sum = coordinate_sum(points.iter());
    // A NaN or infinite coordinate makes the sum non-finite; finite points
    // whose sum overflows are rejected by the same test.
    if !sum.iter().all(|v| v.is_finite()) {
        return Err(GeometryError::NonFinite { what: "point" });
    }
    let centroid = sum / points.len() as f64;
    axes_of_scatter(centroid, scatter(points.iter(), &centroid))
}

/// Principal axes from the centroid and the upper triangle
/// `[xx, xy, xz, yy, yz, zz]` of the centred scatter matrix: its
/// eigen-decomposition, by decreasing eigenvalue, `σᵢ = √λᵢ`.
fn axes_of_scatter(centroid: Vector3<f64>, scatter: [f64; 6]) -> Result<PrincipalAxes, GeometryError> {
    let [xx, xy, xz, yy, yz, zz] = scatter;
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

/// Sums of 3-D points from which their centroid, scatter matrix, principal
/// axes and total-least-squares plane follow without the points: what a
/// RANSAC scoring pass accumulates over a plane hypothesis's inliers, so
/// that the refit on them needs no pass of its own (the plane's
/// [`Model::Sums`](crate::Model::Sums)).
///
/// The sums are taken about an anchor ([`PointMoments::about`], a point of
/// the set) so they cancel only down to the points' own spread, not their
/// distance from the origin: the plane agrees with the two-pass
/// [`fit_plane_tls`] of the same points to rounding. [`PointMoments::add`]
/// takes or skips a point without a branch; the sums of consecutive runs of
/// points merge ([`PointMoments::merge`]).
///
/// ```
/// use nalgebra::Point3;
/// use weldscan_geometry::PointMoments;
/// let pts = [Point3::new(0.0, 0.0, 1.0), Point3::new(1.0, 0.0, 1.0), Point3::new(0.0, 1.0, 1.0), Point3::new(9.0, 9.0, 9.0)];
/// let (mut first, mut second) = (PointMoments::about(&pts[0]), PointMoments::about(&pts[1]));
/// first.add_masked(&pts[0], !0);
/// first.add_masked(&pts[3], 0); // skipped
/// second.add_masked(&pts[1], !0);
/// second.add_masked(&pts[2], !0);
/// first.merge(&second);
/// assert_eq!(first.count(), 3);
/// let plane = first.plane()?;
/// assert!((plane.normal.z - 1.0).abs() < 1e-12 && (plane.distance - 1.0).abs() < 1e-12);
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PointMoments {
    /// Points added.
    count: usize,
    /// The point the sums are taken about (the origin by default).
    anchor: Vector3<f64>,
    /// `Σ (p − anchor)`.
    sum: Vector3<f64>,
    /// Upper triangle `[xx, xy, xz, yy, yz, zz]` of `Σ (p − anchor)(p − anchor)ᵀ`.
    scatter: [f64; 6],
}

impl PointMoments {
    /// No points yet, sums to be taken about `anchor` (best one of the
    /// points, or near them).
    pub fn about(anchor: &Point3<f64>) -> Self {
        Self {
            anchor: anchor.coords,
            ..Self::default()
        }
    }

    /// Adds `p` if `mask` has all bits set; leaves the sums unchanged if it
    /// has none, even for a non-finite `p` (its offsets are masked to zero,
    /// not multiplied by zero). A mask rather than a flag so that a scoring
    /// loop has no branch: points taken and skipped alternate at random in
    /// a cloud.
    #[inline(always)]
    pub fn add_masked(&mut self, p: &Point3<f64>, mask: u64) {
        let keep = |v: f64| f64::from_bits(v.to_bits() & mask);
        let (x, y, z) = (
            keep(p.x - self.anchor.x),
            keep(p.y - self.anchor.y),
            keep(p.z - self.anchor.z),
        );
        self.count += (mask & 1) as usize;
        self.sum += Vector3::new(x, y, z);
        add_outer(&mut self.scatter, x, y, z);
    }

    /// Adds the sums of other points (`later`), as if they had been added
    /// one by one; `later`'s sums are moved to this anchor (their offset is
    /// the distance between two of the points, so no precision is lost).
    pub fn merge(&mut self, later: &PointMoments) {
        if later.count == 0 {
            return;
        }
        if self.count == 0 {
            *self = *later;
            return;
        }
        // Σ (q + d)(q + d)ᵀ = Σ q qᵀ + d (Σ q)ᵀ + (Σ q) dᵀ + n d dᵀ.
        let d = later.anchor - self.anchor;
        let (n, q) = (later.count as f64, later.sum);
        let (o, s) = (&later.scatter, &mut self.scatter);
        s[0] += o[0] + 2.0 * d.x * q.x + n * d.x * d.x;
        s[1] += o[1] + d.x * q.y + q.x * d.y + n * d.x * d.y;
        s[2] += o[2] + d.x * q.z + q.x * d.z + n * d.x * d.z;
        s[3] += o[3] + 2.0 * d.y * q.y + n * d.y * d.y;
        s[4] += o[4] + d.y * q.z + q.y * d.z + n * d.y * d.z;
        s[5] += o[5] + 2.0 * d.z * q.z + n * d.z * d.z;
        self.sum += q + d * n;
        self.count += later.count;
    }

    /// Points added.
    pub fn count(&self) -> usize {
        self.count
    }

    /// [`principal_axes`] of the points added (at least one, all finite).
    pub fn principal_axes(&self) -> Result<PrincipalAxes, GeometryError> {
        check_count(self.count, 1, "principal axes")?;
        let n = self.count as f64;
        let mean = self.sum / n;
        if !(mean.iter().chain(self.anchor.iter()).all(|v| v.is_finite())) {
            return Err(GeometryError::NonFinite { what: "point" });
        }
        let (q, s) = (&self.sum, &self.scatter);
        // Centred: Σ (p − c)(p − c)ᵀ = Σ q qᵀ − (Σ q)(Σ q)ᵀ / n.
        let centred = [
            s[0] - q.x * mean.x,
            s[1] - q.x * mean.y,
            s[2] - q.x * mean.z,
            s[3] - q.y * mean.y,
            s[4] - q.y * mean.z,
            s[5] - q.z * mean.z,
        ];
        axes_of_scatter(self.anchor + mean, centred)
    }

    /// [`fit_plane_tls`] of the points added (at least three, not collinear).
    pub fn plane(&self) -> Result<Plane, GeometryError> {
        check_count(self.count, 3, "total-least-squares plane")?;
        plane_of_axes(&self.principal_axes()?)
    }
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
    check_count(points.len(), 3, "total-least-squares plane")?;
    plane_of_axes(&principal_axes(points)?)
}

/// The plane through the centroid normal to the axis of least spread,
/// unless the points are collinear ([`DEGENERACY_RATIO`]).
fn plane_of_axes(pa: &PrincipalAxes) -> Result<Plane, GeometryError> {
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
