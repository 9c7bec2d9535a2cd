//! A validated mesh with parry3d's acceleration structure.

use nalgebra::{Point3, Vector3};
use parry3d_f64::math::Vector as PVector;
use parry3d_f64::query::{PointQuery, Ray, RayCast};
use parry3d_f64::shape::TriMesh;

use crate::{Mesh, MeshError};

/// A ray hit: distance along the ray and the unit normal of the surface hit
/// (as stored, not turned towards the ray).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    /// Distance along the ray, in units of the direction's length (mm for
    /// a unit direction).
    pub t: f64,
    /// Unit surface normal.
    pub normal: Vector3<f64>,
}

/// A validated mesh ready for closest-point and ray queries.
pub struct QueryMesh {
    mesh: Mesh,
    trimesh: TriMesh,
}

impl std::fmt::Debug for QueryMesh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("QueryMesh")
            .field("vertices", &self.mesh.vertices.len())
            .field("triangles", &self.mesh.triangles.len())
            .finish()
    }
}

impl QueryMesh {
    /// Validates `mesh` ([`Mesh::validate`]) and builds the query structure.
    pub fn new(mesh: Mesh) -> Result<Self, MeshError> {
        mesh.validate()?;
        let vertices = mesh.vertices.iter().map(|v| PVector::from(v.coords)).collect();
        let trimesh = TriMesh::new(vertices, mesh.triangles.clone()).map_err(|e| MeshError::Query {
            message: format!("{e:?}"),
        })?;
        Ok(Self { mesh, trimesh })
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// The point of the mesh surface closest to `p`.
    pub fn closest_point(&self, p: &Point3<f64>) -> Point3<f64> {
        let proj = self.trimesh.project_local_point(PVector::from(p.coords), false);
        Point3::from(Vector3::from(proj.point))
    }

    /// The first hit of the ray `origin + t·dir` with `0 ≤ t ≤ max_t`, hitting
    /// triangles from either side.
    pub fn cast_ray(&self, origin: &Point3<f64>, dir: &Vector3<f64>, max_t: f64) -> Option<RayHit> {
        let ray = Ray::new(PVector::from(origin.coords), PVector::from(*dir));
        let hit = self.trimesh.cast_local_ray_and_get_normal(&ray, max_t, false)?;
        Some(RayHit {
            t: hit.time_of_impact,
            normal: Vector3::from(hit.normal).normalize(),
        })
    }
}
