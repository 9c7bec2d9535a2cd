//! The mesh as data: validation, STL loading, transforms, extrusion.

use std::io::{Read, Seek};
use std::path::Path;

use nalgebra::{Isometry3, Point2, Point3};

use crate::MeshError;

/// A triangle mesh in mm.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Vertices (mm).
    pub vertices: Vec<Point3<f64>>,
    /// Triangles as vertex indices (counter-clockwise seen from outside).
    pub triangles: Vec<[u32; 3]>,
}

impl Mesh {
    /// Checks that there are triangles, every vertex is finite and every
    /// index is in range.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use weldscan_mesh::{Mesh, MeshError};
    /// let bad = Mesh { vertices: vec![Point3::origin(); 3], triangles: vec![[0, 1, 5]] };
    /// assert_eq!(bad.validate(), Err(MeshError::IndexOutOfRange { triangle: 0, vertex: 5, vertices: 3 }));
    /// ```
    pub fn validate(&self) -> Result<(), MeshError> {
        if self.triangles.is_empty() {
            return Err(MeshError::NoTriangles);
        }
        if let Some(index) = self
            .vertices
            .iter()
            .position(|v| !v.coords.iter().all(|c| c.is_finite()))
        {
            return Err(MeshError::NonFiniteVertex { index });
        }
        let n = self.vertices.len();
        if u32::try_from(n).is_err() {
            return Err(MeshError::TooManyVertices { vertices: n });
        }
        for (triangle, t) in self.triangles.iter().enumerate() {
            if let Some(&vertex) = t.iter().find(|&&i| i as usize >= n) {
                return Err(MeshError::IndexOutOfRange {
                    triangle,
                    vertex,
                    vertices: n,
                });
            }
        }
        Ok(())
    }

    /// Loads a binary or ASCII STL file (coordinates taken as mm) and
    /// validates it.
    pub fn from_stl(path: &Path) -> Result<Self, MeshError> {
        let mut file = std::fs::File::open(path).map_err(|e| MeshError::Stl {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Self::read_stl(&mut file).map_err(|e| match e {
            MeshError::Stl { message, .. } => MeshError::Stl {
                path: path.display().to_string(),
                message,
            },
            other => other,
        })
    }

    /// Reads a binary or ASCII STL from `reader` and validates it.
    ///
    /// ```
    /// let stl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
    /// let mesh = weldscan_mesh::Mesh::read_stl(&mut std::io::Cursor::new(stl))?;
    /// assert_eq!((mesh.vertices.len(), mesh.triangles.len()), (3, 1));
    /// # Ok::<(), weldscan_mesh::MeshError>(())
    /// ```
    pub fn read_stl(reader: &mut (impl Read + Seek)) -> Result<Self, MeshError> {
        let indexed = stl_io::read_stl(reader).map_err(|e| MeshError::Stl {
            path: "<reader>".into(),
            message: e.to_string(),
        })?;
        let vertices: Vec<Point3<f64>> = indexed
            .vertices
            .iter()
            .map(|v| Point3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2])))
            .collect();
        if u32::try_from(vertices.len()).is_err() {
            return Err(MeshError::TooManyVertices {
                vertices: vertices.len(),
            });
        }
        let mesh = Self {
            triangles: indexed.faces.iter().map(|f| f.vertices.map(|i| i as u32)).collect(),
            vertices,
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

    /// Appends another mesh (its indices shifted past this mesh's vertices).
    pub fn append(&mut self, other: &Mesh) {
        let offset = self.vertices.len() as u32;
        self.vertices.extend_from_slice(&other.vertices);
        self.triangles
            .extend(other.triangles.iter().map(|t| t.map(|i| i + offset)));
    }

    /// A prism: the simple polygon `section` (points `(x, z)`, either
    /// orientation) swept along y from `y0` to `y1`, with both end caps.
    ///
    /// ```
    /// use nalgebra::Point2;
    /// let tri = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(0.0, 1.0)];
    /// let prism = weldscan_mesh::Mesh::extrude(&tri, 0.0, 5.0)?;
    /// assert_eq!((prism.vertices.len(), prism.triangles.len()), (6, 8));
    /// # Ok::<(), weldscan_mesh::MeshError>(())
    /// ```
    pub fn extrude(section: &[Point2<f64>], y0: f64, y1: f64) -> Result<Self, MeshError> {
        if !(y0.is_finite() && y1.is_finite()) {
            return Err(MeshError::NonFiniteVertex { index: section.len() });
        }
        Self::sweep(
            section,
            &[
                Isometry3::translation(0.0, y0, 0.0),
                Isometry3::translation(0.0, y1, 0.0),
            ],
        )
    }

    /// The polygon `section` (x, z) swept through `frames`: each frame maps
    /// the section's point `(x, 0, z)` into the mesh frame, consecutive
    /// frames are joined by quads, and the first and last carry end caps
    /// (a curved seam is a sweep through frames along the curve; an
    /// extrusion is a sweep through two translations).
    ///
    /// ```
    /// use nalgebra::{Isometry3, Point2, Vector3};
    /// let tri = [Point2::new(0.0, 0.0), Point2::new(1.0, 0.0), Point2::new(0.0, 1.0)];
    /// let frames: Vec<_> = (0..4).map(|k| Isometry3::rotation(Vector3::z() * 0.1 * k as f64)).collect();
    /// let bent = weldscan_mesh::Mesh::sweep(&tri, &frames)?;
    /// assert_eq!((bent.vertices.len(), bent.triangles.len()), (12, 20));
    /// # Ok::<(), weldscan_mesh::MeshError>(())
    /// ```
    pub fn sweep(section: &[Point2<f64>], frames: &[Isometry3<f64>]) -> Result<Self, MeshError> {
        if section.len() < 3 {
            return Err(MeshError::TooFewSectionPoints { got: section.len() });
        }
        if let Some(index) = section.iter().position(|p| !(p.x.is_finite() && p.y.is_finite())) {
            return Err(MeshError::NonFiniteVertex { index });
        }
        if frames.len() < 2 {
            return Err(MeshError::TooFewFrames { got: frames.len() });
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
}

/// Triangulation of a simple polygon by ear clipping (counter-clockwise
/// triangles whatever the polygon's orientation).
fn ear_clip(poly: &[Point2<f64>]) -> Result<Vec<[u32; 3]>, MeshError> {
    let cross = |a: Point2<f64>, b: Point2<f64>, c: Point2<f64>| (b - a).perp(&(c - a));
    let mut idx: Vec<usize> = (0..poly.len()).collect();
    let area: f64 = (0..poly.len())
        .map(|i| poly[i].coords.perp(&poly[(i + 1) % poly.len()].coords))
        .sum();
    if area < 0.0 {
        idx.reverse();
    }
    let mut out = Vec::with_capacity(poly.len() - 2);
    // Each pass clips one ear, so there are at most n − 3 passes.
    while idx.len() > 3 {
        let m = idx.len();
        let ear = (0..m).find(|&k| {
            let (a, b, c) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
            cross(poly[a], poly[b], poly[c]) > 1e-12
                && !idx.iter().any(|&p| {
                    p != a && p != b && p != c && {
                        let q = poly[p];
                        cross(poly[a], poly[b], q) > 0.0
                            && cross(poly[b], poly[c], q) > 0.0
                            && cross(poly[c], poly[a], q) > 0.0
                    }
                })
        });
        let Some(k) = ear else {
            return Err(MeshError::NotSimplePolygon { remaining: m });
        };
        out.push([idx[(k + m - 1) % m] as u32, idx[k] as u32, idx[(k + 1) % m] as u32]);
        idx.remove(k);
    }
    out.push([idx[0] as u32, idx[1] as u32, idx[2] as u32]);
    Ok(out)
}
