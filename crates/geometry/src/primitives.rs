//! Lines, rays and planes in 3-D, lines in 2-D.

use nalgebra::{Point2, Point3, Unit, Vector2, Vector3};

use crate::GeometryError;

/// Below this length a direction or normal counts as zero.
pub const MIN_LENGTH: f64 = 1e-12;

fn unit3(v: Vector3<f64>, what: &'static str) -> Result<Unit<Vector3<f64>>, GeometryError> {
    if v.iter().any(|c| !c.is_finite()) {
        return Err(GeometryError::NonFinite { what });
    }
    let length = v.norm();
    if length < MIN_LENGTH {
        return Err(GeometryError::ZeroLength { what, length });
    }
    Ok(Unit::new_unchecked(v / length))
}

fn finite3(p: &Point3<f64>, what: &'static str) -> Result<(), GeometryError> {
    if p.coords.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(GeometryError::NonFinite { what })
    }
}

/// A plane `n·x = distance` with unit normal `n`: `distance` is the signed
/// distance of the plane from the origin along `n` (mm).
///
/// The `[a, b, c, d]` form `a x + b y + c z + d = 0` is
/// `[n.x, n.y, n.z, −distance]` ([`Plane::abcd`], [`Plane::from_abcd`]).
///
/// ```
/// use weldscan_geometry::Plane;
/// use nalgebra::{Point3, Vector3};
/// let p = Plane::from_point_normal(&Point3::new(0.0, 0.0, 5.0), &Vector3::new(0.0, 0.0, 2.0))?;
/// assert_eq!(p.distance, 5.0);
/// assert_eq!(p.signed_distance(&Point3::new(1.0, 2.0, 8.0)), 3.0);
/// assert_eq!(p.abcd(), [0.0, 0.0, 1.0, -5.0]);
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Unit normal.
    pub normal: Unit<Vector3<f64>>,
    /// Signed distance from the origin along `normal` (mm).
    pub distance: f64,
}

impl Plane {
    /// The plane through `point` with normal `normal` (any non-zero length).
    pub fn from_point_normal(point: &Point3<f64>, normal: &Vector3<f64>) -> Result<Self, GeometryError> {
        finite3(point, "plane point")?;
        let normal = unit3(*normal, "plane normal")?;
        Ok(Self {
            distance: normal.dot(&point.coords),
            normal,
        })
    }

    /// The plane `a x + b y + c z + d = 0`, normalised so that `|(a, b, c)| = 1`
    /// (a `(a, b, c)` of unit length within 4 ε is kept as it is: the
    /// plane of [`Plane::abcd`] reads back bit for bit).
    ///
    /// ```
    /// let p = weldscan_geometry::Plane::from_abcd([0.0, 0.0, 2.0, -10.0])?;
    /// assert_eq!(p.distance, 5.0);
    /// # Ok::<(), weldscan_geometry::GeometryError>(())
    /// ```
    pub fn from_abcd(abcd: [f64; 4]) -> Result<Self, GeometryError> {
        if !abcd[3].is_finite() {
            return Err(GeometryError::NonFinite { what: "plane offset d" });
        }
        let n = Vector3::new(abcd[0], abcd[1], abcd[2]);
        let length = n.norm();
        let normal = unit3(n, "plane normal (a, b, c)")?;
        if (length - 1.0).abs() <= 4.0 * f64::EPSILON {
            // Already unit (as `abcd` writes it): kept bit for bit, so a
            // plane read back from its `abcd` is the plane written
            // (renormalising moves the last bits of some normals).
            return Ok(Self {
                normal: Unit::new_unchecked(n),
                distance: -abcd[3],
            });
        }
        Ok(Self {
            normal,
            distance: -abcd[3] / length,
        })
    }

    /// The plane through three points, normal `(b − a) × (c − a)`.
    /// Collinear (or coincident) points give [`GeometryError::Degenerate`].
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use weldscan_geometry::{GeometryError, Plane};
    /// let p = Plane::from_points(&Point3::origin(), &Point3::new(1.0, 0.0, 0.0), &Point3::new(0.0, 1.0, 0.0))?;
    /// assert_eq!(p.normal.z, 1.0);
    /// let line = Plane::from_points(&Point3::origin(), &Point3::new(1.0, 1.0, 1.0), &Point3::new(2.0, 2.0, 2.0));
    /// assert!(matches!(line, Err(GeometryError::Degenerate { .. })));
    /// # Ok::<(), GeometryError>(())
    /// ```
    pub fn from_points(a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> Result<Self, GeometryError> {
        for p in [a, b, c] {
            finite3(p, "plane point")?;
        }
        let (ab, ac) = (b - a, c - a);
        let n = ab.cross(&ac);
        // sin of the angle at `a`, scale free.
        let scale = ab.norm() * ac.norm();
        let measure = if scale > 0.0 { n.norm() / scale } else { 0.0 };
        if measure < 1e-12 {
            return Err(GeometryError::Degenerate {
                what: "three collinear points do not define a plane",
                measure,
            });
        }
        Self::from_point_normal(a, &n)
    }

    /// `[a, b, c, d]` with `a x + b y + c z + d = 0` and `|(a, b, c)| = 1`.
    pub fn abcd(&self) -> [f64; 4] {
        [self.normal.x, self.normal.y, self.normal.z, -self.distance]
    }

    /// Signed distance of `p` from the plane, positive on the normal's side.
    #[inline]
    pub fn signed_distance(&self, p: &Point3<f64>) -> f64 {
        self.normal.dot(&p.coords) - self.distance
    }

    /// The orthogonal projection of `p` onto the plane.
    #[inline]
    pub fn project(&self, p: &Point3<f64>) -> Point3<f64> {
        p - self.normal.into_inner() * self.signed_distance(p)
    }

    /// The point of the plane nearest to the origin.
    pub fn origin_point(&self) -> Point3<f64> {
        Point3::from(self.normal.into_inner() * self.distance)
    }

    /// The same plane with the normal reversed.
    pub fn flipped(&self) -> Self {
        Self {
            normal: -self.normal,
            distance: -self.distance,
        }
    }
}

/// An infinite line `point + t·direction` in 3-D (unit direction).
///
/// ```
/// use nalgebra::{Point3, Vector3};
/// let l = weldscan_geometry::Line3::new(Point3::origin(), Vector3::new(0.0, 0.0, 3.0))?;
/// assert_eq!(l.distance(&Point3::new(3.0, 4.0, 7.0)), 5.0);
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line3 {
    /// A point on the line.
    pub point: Point3<f64>,
    /// Unit direction.
    pub direction: Unit<Vector3<f64>>,
}

impl Line3 {
    /// A line through `point` along `direction` (any non-zero length).
    pub fn new(point: Point3<f64>, direction: Vector3<f64>) -> Result<Self, GeometryError> {
        finite3(&point, "line point")?;
        Ok(Self {
            point,
            direction: unit3(direction, "line direction")?,
        })
    }

    /// The line through two distinct points.
    pub fn through(a: &Point3<f64>, b: &Point3<f64>) -> Result<Self, GeometryError> {
        Self::new(*a, b - a)
    }

    /// `point + t·direction`.
    pub fn at(&self, t: f64) -> Point3<f64> {
        self.point + self.direction.into_inner() * t
    }

    /// Parameter `t` of the orthogonal projection of `p`.
    pub fn parameter(&self, p: &Point3<f64>) -> f64 {
        self.direction.dot(&(p - self.point))
    }

    /// Distance of `p` from the line.
    #[inline]
    pub fn distance(&self, p: &Point3<f64>) -> f64 {
        let v = p - self.point;
        (v - self.direction.into_inner() * self.direction.dot(&v)).norm()
    }
}

/// A half-line `origin + t·direction`, `t ≥ 0` (unit direction), such as a
/// camera ray.
///
/// ```
/// use nalgebra::{Point3, Vector3};
/// let r = weldscan_geometry::Ray3::new(Point3::origin(), Vector3::new(0.0, 0.0, 1.0))?;
/// assert_eq!(r.at(2.0), Point3::new(0.0, 0.0, 2.0));
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray3 {
    /// Start point.
    pub origin: Point3<f64>,
    /// Unit direction.
    pub direction: Unit<Vector3<f64>>,
}

impl Ray3 {
    /// A ray from `origin` along `direction` (any non-zero length).
    pub fn new(origin: Point3<f64>, direction: Vector3<f64>) -> Result<Self, GeometryError> {
        finite3(&origin, "ray origin")?;
        Ok(Self {
            origin,
            direction: unit3(direction, "ray direction")?,
        })
    }

    /// `origin + t·direction`.
    pub fn at(&self, t: f64) -> Point3<f64> {
        self.origin + self.direction.into_inner() * t
    }

    /// The infinite line that carries the ray.
    pub fn line(&self) -> Line3 {
        Line3 {
            point: self.origin,
            direction: self.direction,
        }
    }
}

/// A line `n·x = distance` in 2-D with unit normal `n`, e.g. a straight
/// piece of a laser profile in the laser plane.
///
/// ```
/// use nalgebra::{Point2, Vector2};
/// let l = weldscan_geometry::Line2::from_point_direction(&Point2::new(0.0, 1.0), &Vector2::new(1.0, 0.0))?;
/// assert!((l.signed_distance(&Point2::new(5.0, 3.0)).abs() - 2.0).abs() < 1e-15);
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line2 {
    /// Unit normal.
    pub normal: Unit<Vector2<f64>>,
    /// Signed distance from the origin along `normal`.
    pub distance: f64,
}

impl Line2 {
    /// The line through `point` along `direction` (any non-zero length);
    /// its normal is `direction` turned by +90°.
    pub fn from_point_direction(point: &Point2<f64>, direction: &Vector2<f64>) -> Result<Self, GeometryError> {
        if !(point.coords.iter().chain(direction.iter()).all(|c| c.is_finite())) {
            return Err(GeometryError::NonFinite { what: "2-D line" });
        }
        let length = direction.norm();
        if length < MIN_LENGTH {
            return Err(GeometryError::ZeroLength {
                what: "2-D line direction",
                length,
            });
        }
        let normal = Unit::new_unchecked(Vector2::new(-direction.y, direction.x) / length);
        Ok(Self {
            distance: normal.dot(&point.coords),
            normal,
        })
    }

    /// The line through two distinct points.
    pub fn through(a: &Point2<f64>, b: &Point2<f64>) -> Result<Self, GeometryError> {
        Self::from_point_direction(a, &(b - a))
    }

    /// Unit direction (the normal turned by −90°).
    #[inline]
    pub fn direction(&self) -> Vector2<f64> {
        Vector2::new(self.normal.y, -self.normal.x)
    }

    /// Signed distance of `p`, positive on the normal's side.
    #[inline]
    pub fn signed_distance(&self, p: &Point2<f64>) -> f64 {
        self.normal.dot(&p.coords) - self.distance
    }

    /// Angle of the direction from the +x axis (rad, in `(−π, π]`).
    pub fn angle(&self) -> f64 {
        let d = self.direction();
        d.y.atan2(d.x)
    }

    /// Intersection with another line, `None` when (nearly) parallel.
    ///
    /// ```
    /// use nalgebra::{Point2, Vector2};
    /// use weldscan_geometry::Line2;
    /// let a = Line2::from_point_direction(&Point2::new(0.0, 0.0), &Vector2::new(1.0, 1.0))?;
    /// let b = Line2::from_point_direction(&Point2::new(2.0, 0.0), &Vector2::new(-1.0, 1.0))?;
    /// let p = a.intersection(&b).unwrap();
    /// assert!((p - Point2::new(1.0, 1.0)).norm() < 1e-12);
    /// # Ok::<(), weldscan_geometry::GeometryError>(())
    /// ```
    #[inline]
    pub fn intersection(&self, other: &Line2) -> Option<Point2<f64>> {
        let det = self.normal.x * other.normal.y - self.normal.y * other.normal.x;
        if det.abs() < 1e-12 {
            return None;
        }
        let x = (self.distance * other.normal.y - other.distance * self.normal.y) / det;
        let y = (self.normal.x * other.distance - other.normal.x * self.distance) / det;
        Some(Point2::new(x, y))
    }
}
