//! Triangle meshes: STL loading, validation, extrusion of cross-sections,
//! and the parry3d ray-casting view of a mesh.

use std::path::Path;

use nalgebra::{Isometry3, Point2, Point3, Vector3};
use parry3d_f64::math::Vector as PVector;
use parry3d_f64::query::{Ray, RayCast};
use parry3d_f64::shape::TriMesh;

use crate::SimError;

/// A triangle mesh in mm.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Vertices.
    pub vertices: Vec<Point3<f64>>,
    /// Triangles as vertex indices (counter-clockwise seen from outside).
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// Checks that there are triangles, indices are in range and vertices
    /// finite.
    pub fn validate(&self) -> Result<(), SimError> {
        if self.triangles.is_empty() {
            return Err(SimError::InvalidMesh {
                reason: "no triangles".into(),
            });
        }
        if self.vertices.iter().any(|v| !v.coords.iter().all(|c| c.is_finite())) {
            return Err(SimError::InvalidMesh {
                reason: "non-finite vertex".into(),
            });
        }
        let n = self.vertices.len() as u32;
        if let Some(t) = self.triangles.iter().find(|t| t.iter().any(|&i| i >= n)) {
            return Err(SimError::InvalidMesh {
                reason: format!("triangle {t:?} indexes past {n} vertices"),
            });
        }
        Ok(())
    }

    /// Loads a binary or ASCII STL file (mm).
    pub fn from_stl(path: &Path) -> Result<Self, SimError> {
        let err = |m: String| SimError::Stl {
            path: path.display().to_string(),
            message: m,
        };
        let mut file = std::fs::File::open(path).map_err(|e| err(e.to_string()))?;
        let indexed = stl_io::read_stl(&mut file).map_err(|e| err(e.to_string()))?;
        let mesh = Self {
            vertices: indexed
                .vertices
                .iter()
                .map(|v| Point3::new(v[0] as f64, v[1] as f64, v[2] as f64))
                .collect(),
            triangles: indexed
                .faces
                .iter()
                .map(|f| [f.vertices[0] as u32, f.vertices[1] as u32, f.vertices[2] as u32])
                .collect(),
        };
        mesh.validate()?;
        Ok(mesh)
    }

    /// The mesh moved by `to_from_mesh`.
    pub fn transformed(&self, to_from_mesh: &Isometry3<f64>) -> Self {
        Self {
            vertices: self.vertices.iter().map(|v| to_from_mesh * v).collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// Appends another mesh.
    pub fn append(&mut self, other: &Mesh) {
        let offset = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles.extend(
            other
                .triangles
                .iter()
                .map(|t| [t[0] + offset, t[1] + offset, t[2] + offset]),
        );
    }

    /// A prism: the polygon `section` (x, z; counter-clockwise) swept along
    /// y from `y0` to `y1`, with both end caps.
    pub fn extrude(section: &[Point2<f64>], y0: f64, y1: f64) -> Result<Self, SimError> {
        Self::sweep(
            section,
            &[
                Isometry3::translation(0.0, y0, 0.0),
                Isometry3::translation(0.0, y1, 0.0),
            ],
        )
    }

    /// The polygon `section` (x, z; counter-clockwise) swept through the
    /// frames `frames` (each maps the section plane's point `(x, 0, z)`
    /// into the mesh frame; consecutive frames are joined by quads), with
    /// end caps at the first and last frame.
    pub fn sweep(section: &[Point2<f64>], frames: &[Isometry3<f64>]) -> Result<Self, SimError> {
        if section.len() < 3 {
            return Err(SimError::InvalidMesh {
                reason: "a cross-section needs 3 or more points".into(),
            });
        }
        if frames.len() < 2 {
            return Err(SimError::InvalidMesh {
                reason: "a sweep needs 2 or more frames".into(),
            });
        }
        let n = section.len() as u32;
        let mut vertices = Vec::with_capacity(frames.len() * section.len());
        for f in frames {
            vertices.extend(section.iter().map(|p| f * Point3::new(p.x, 0.0, p.y)));
        }
        let mut triangles = Vec::new();
        for r in 0..frames.len() as u32 - 1 {
            let (a, b) = (r * n, (r + 1) * n);
            for i in 0..n {
                let j = (i + 1) % n;
                triangles.push([a + i, a + j, b + j]);
                triangles.push([a + i, b + j, b + i]);
            }
        }
        let last = (frames.len() as u32 - 1) * n;
        for tri in ear_clip(section)? {
            triangles.push([tri[0], tri[2], tri[1]]);
            triangles.push([last + tri[0], last + tri[1], last + tri[2]]);
        }
        let mesh = Self { vertices, triangles };
        mesh.validate()?;
        Ok(mesh)
    }

    /// The parry3d view of the mesh for ray casting.
    pub fn to_trimesh(&self) -> Result<TriMesh, SimError> {
        self.validate()?;
        let vertices = self.vertices.iter().map(|v| PVector::from(v.coords)).collect();
        TriMesh::new(vertices, self.triangles.clone()).map_err(|e| SimError::InvalidMesh {
            reason: format!("{e:?}"),
        })
    }
}

/// Triangulation of a simple polygon (counter-clockwise) by ear clipping.
fn ear_clip(poly: &[Point2<f64>]) -> Result<Vec<[u32; 3]>, SimError> {
    let cross = |a: Point2<f64>, b: Point2<f64>, c: Point2<f64>| (b - a).perp(&(c - a));
    let mut idx: Vec<usize> = (0..poly.len()).collect();
    let area: f64 = (0..poly.len())
        .map(|i| poly[i].coords.perp(&poly[(i + 1) % poly.len()].coords))
        .sum();
    if area < 0.0 {
        idx.reverse();
    }
    let mut out = Vec::new();
    let mut guard = 0;
    while idx.len() > 3 {
        guard += 1;
        if guard > 10_000 {
            return Err(SimError::InvalidMesh {
                reason: "cross-section is not a simple polygon".into(),
            });
        }
        let m = idx.len();
        let mut clipped = false;
        for k in 0..m {
            let (a, b, c) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            if cross(poly[a], poly[b], poly[c]) <= 1e-12 {
                continue;
            }
            let inside = idx.iter().any(|&p| {
                p != a && p != b && p != c && {
                    let q = poly[p];
                    cross(poly[a], poly[b], q) > 0.0
                        && cross(poly[b], poly[c], q) > 0.0
                        && cross(poly[c], poly[a], q) > 0.0
                }
            });
            if inside {
                continue;
            }
            out.push([a as u32, b as u32, c as u32]);
            idx.remove(k);
            clipped = true;
            break;
        }
        if !clipped {
            return Err(SimError::InvalidMesh {
                reason: "cross-section could not be triangulated".into(),
            });
        }
    }
    out.push([idx[0] as u32, idx[1] as u32, idx[2] as u32]);
    Ok(out)
}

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
pub struct Scene {
    mesh: Mesh,
    trimesh: TriMesh,
}

impl std::fmt::Debug for Scene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scene")
            .field("vertices", &self.mesh.vertices.len())
            .field("triangles", &self.mesh.triangles.len())
            .finish()
    }
}

impl Scene {
    /// A scene from a world-frame mesh.
    pub fn new(mesh: Mesh) -> Result<Self, SimError> {
        let trimesh = mesh.to_trimesh()?;
        Ok(Self { mesh, trimesh })
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// First hit of the ray `origin + t·dir` (`dir` unit), up to `max_t`.
    pub fn cast(&self, origin: &Point3<f64>, dir: &Vector3<f64>, max_t: f64) -> Option<Hit> {
        let ray = Ray::new(PVector::from(origin.coords), PVector::from(*dir));
        let hit = self.trimesh.cast_local_ray_and_get_normal(&ray, max_t, false)?;
        let mut normal: Vector3<f64> = Vector3::from(hit.normal);
        if normal.dot(dir) > 0.0 {
            normal = -normal;
        }
        Some(Hit {
            t: hit.time_of_impact,
            normal: normal.normalize(),
        })
    }
}
