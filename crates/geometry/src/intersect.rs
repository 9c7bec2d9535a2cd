//! Intersections of lines, rays and planes, with the special cases as
//! explicit outcomes.

use nalgebra::Point3;

use crate::{Line3, Plane, Ray3};

/// `|n·d|` below which a line counts as parallel to a plane, and
/// `|n₁ × n₂|` below which two planes count as parallel.
pub const PARALLEL_TOLERANCE: f64 = 1e-12;

/// Distance (mm) below which a parallel line lies in the plane, or two
/// parallel planes coincide.
pub const COINCIDENCE_TOLERANCE: f64 = 1e-9;

/// Where a line meets a plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LinePlaneIntersection {
    /// One point, at parameter `t` along the line.
    Point {
        /// The intersection point.
        point: Point3<f64>,
        /// Its parameter on the line.
        t: f64,
    },
    /// Parallel and apart: no intersection.
    Parallel,
    /// The line lies in the plane.
    Contained,
}

/// Where a ray meets a plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RayPlaneIntersection {
    /// One point at `t ≥ 0`.
    Point {
        /// The intersection point.
        point: Point3<f64>,
        /// Distance along the ray.
        t: f64,
    },
    /// The carrying line meets the plane behind the origin (`t < 0`).
    Behind {
        /// The (negative) parameter.
        t: f64,
    },
    /// Parallel and apart.
    Parallel,
    /// The ray lies in the plane.
    Contained,
}

/// How two planes meet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlanePlaneIntersection {
    /// Along a line.
    Line(Line3),
    /// Parallel and apart.
    Parallel,
    /// The same plane (possibly with opposite normals).
    Coincident,
}

/// Intersection of a line and a plane.
///
/// ```
/// use nalgebra::{Point3, Vector3};
/// use weldscan_geometry::{intersect_line_plane, Line3, LinePlaneIntersection, Plane};
/// let plane = Plane::from_point_normal(&Point3::new(0.0, 0.0, 10.0), &Vector3::z())?;
/// let line = Line3::new(Point3::origin(), Vector3::new(1.0, 0.0, 1.0))?;
/// match intersect_line_plane(&line, &plane) {
///     LinePlaneIntersection::Point { point, .. } => assert!((point - Point3::new(10.0, 0.0, 10.0)).norm() < 1e-12),
///     other => panic!("{other:?}"),
/// }
/// let flat = Line3::new(Point3::new(0.0, 0.0, 10.0), Vector3::x())?;
/// assert_eq!(intersect_line_plane(&flat, &plane), LinePlaneIntersection::Contained);
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
pub fn intersect_line_plane(line: &Line3, plane: &Plane) -> LinePlaneIntersection {
    let denom = plane.normal.dot(&line.direction);
    let dist = plane.signed_distance(&line.point);
    if denom.abs() < PARALLEL_TOLERANCE {
        return if dist.abs() < COINCIDENCE_TOLERANCE {
            LinePlaneIntersection::Contained
        } else {
            LinePlaneIntersection::Parallel
        };
    }
    let t = -dist / denom;
    LinePlaneIntersection::Point { point: line.at(t), t }
}

/// Intersection of a ray and a plane.
///
/// ```
/// use nalgebra::{Point3, Vector3};
/// use weldscan_geometry::{intersect_ray_plane, Plane, Ray3, RayPlaneIntersection};
/// let plane = Plane::from_point_normal(&Point3::new(0.0, 0.0, 10.0), &Vector3::z())?;
/// let away = Ray3::new(Point3::origin(), -Vector3::z())?;
/// assert_eq!(intersect_ray_plane(&away, &plane), RayPlaneIntersection::Behind { t: -10.0 });
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
pub fn intersect_ray_plane(ray: &Ray3, plane: &Plane) -> RayPlaneIntersection {
    match intersect_line_plane(&ray.line(), plane) {
        LinePlaneIntersection::Point { point, t } if t >= 0.0 => RayPlaneIntersection::Point { point, t },
        LinePlaneIntersection::Point { t, .. } => RayPlaneIntersection::Behind { t },
        LinePlaneIntersection::Parallel => RayPlaneIntersection::Parallel,
        LinePlaneIntersection::Contained => RayPlaneIntersection::Contained,
    }
}

/// Intersection line of two planes; its direction is `n₁ × n₂` and its point
/// the one nearest the origin.
///
/// ```
/// use nalgebra::{Point3, Vector3};
/// use weldscan_geometry::{intersect_planes, Plane, PlanePlaneIntersection};
/// let a = Plane::from_point_normal(&Point3::new(0.0, 0.0, 1.0), &Vector3::z())?;
/// let b = Plane::from_point_normal(&Point3::new(2.0, 0.0, 0.0), &Vector3::x())?;
/// let PlanePlaneIntersection::Line(line) = intersect_planes(&a, &b) else { panic!() };
/// assert!((line.point - Point3::new(2.0, 0.0, 1.0)).norm() < 1e-12);
/// assert!((line.direction.y.abs() - 1.0).abs() < 1e-12);
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
pub fn intersect_planes(a: &Plane, b: &Plane) -> PlanePlaneIntersection {
    let dir = a.normal.cross(&b.normal);
    let s2 = dir.norm_squared();
    if s2.sqrt() < PARALLEL_TOLERANCE {
        let c = a.normal.dot(&b.normal).signum();
        return if (a.distance - c * b.distance).abs() < COINCIDENCE_TOLERANCE {
            PlanePlaneIntersection::Coincident
        } else {
            PlanePlaneIntersection::Parallel
        };
    }
    let c = a.normal.dot(&b.normal);
    let ka = (a.distance - c * b.distance) / s2;
    let kb = (b.distance - c * a.distance) / s2;
    let point = Point3::from(a.normal.into_inner() * ka + b.normal.into_inner() * kb);
    PlanePlaneIntersection::Line(Line3 {
        point,
        direction: nalgebra::Unit::new_normalize(dir),
    })
}
