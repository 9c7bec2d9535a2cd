//! The ray-casting scene: a world-frame mesh (see `weldscan-mesh` for
//! loading, validation and extrusion) seen by the rig's camera rays.

use nalgebra::{Point3, Vector3};
use weldscan_mesh::{Mesh, QueryMesh};

use crate::SimError;

/// A ray hit: distance along the (unit) ray and the surface normal facing
/// the ray's origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Distance (mm).
    pub t: f64,
    /// Unit normal, towards the ray's origin.
    pub normal: Vector3<f64>,
}

/// A scene: one mesh (in the world frame) ready for ray casting.
#[derive(Debug)]
pub struct Scene {
    query: QueryMesh,
}

impl Scene {
    /// A scene from a world-frame mesh.
    pub fn new(mesh: Mesh) -> Result<Self, SimError> {
        Ok(Self {
            query: QueryMesh::new(mesh)?,
        })
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        self.query.mesh()
    }

    /// First hit of the ray `origin + t·dir` (`dir` unit), up to `max_t`.
    pub fn cast(&self, origin: &Point3<f64>, dir: &Vector3<f64>, max_t: f64) -> Option<Hit> {
        let hit = self.query.cast_ray(origin, dir, max_t)?;
        let normal = if hit.normal.dot(dir) > 0.0 {
            -hit.normal
        } else {
            hit.normal
        };
        Some(Hit { t: hit.t, normal })
    }
}
