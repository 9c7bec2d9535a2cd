//! The laser plane's 2-D frame `(s, h)`.

use nalgebra::{Point2, Point3, Vector3};
use weldscan_geometry::Plane;

/// The laser plane's 2-D frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileFrame {
    /// Origin: the plane's point nearest the camera centre.
    pub origin: Point3<f64>,
    /// Unit direction of `s` (camera frame).
    pub e_s: Vector3<f64>,
    /// Unit direction of `h` (camera frame), towards the camera.
    pub e_h: Vector3<f64>,
}

impl ProfileFrame {
    /// The frame of a laser plane given in the camera frame.
    pub fn new(plane: &Plane) -> Self {
        let n = plane.normal.into_inner();
        let e_s = (Vector3::x() - n * n.x).normalize();
        let mut e_h = n.cross(&e_s);
        if e_h.z > 0.0 {
            e_h = -e_h;
        }
        Self {
            origin: plane.origin_point(),
            e_s,
            e_h,
        }
    }

    /// `(s, h)` of a camera-frame point (projected onto the plane).
    pub fn to_2d(&self, p: &Point3<f64>) -> Point2<f64> {
        let d = p - self.origin;
        Point2::new(d.dot(&self.e_s), d.dot(&self.e_h))
    }

    /// The camera-frame point of `(s, h)`.
    pub fn to_3d(&self, q: &Point2<f64>) -> Point3<f64> {
        self.origin + self.e_s * q.x + self.e_h * q.y
    }
}
