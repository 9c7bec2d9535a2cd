//! Comparison of a scan with the workpiece's CAD mesh: distances from the
//! measured points to the mesh after a best rigid alignment (trimmed
//! iterative closest point, Besl & McKay 1992, with Kabsch updates).

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Vector3};
use parry3d_f64::math::Vector as PVector;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::TriMesh;
use weldscan_kinematics::{nearest_rotation, quaternion_from_rotation};

use crate::GrooveError;

/// Settings of [`compare_with_mesh`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CadParams {
    /// ICP iterations.
    pub iterations: usize,
    /// Points farther than this from the mesh (mm) are left out of the
    /// alignment and the statistics (the support, stray reflections).
    pub trim_mm: f64,
}

impl Default for CadParams {
    /// 50 iterations, 2 mm trim.
    fn default() -> Self {
        Self {
            iterations: 50,
            trim_mm: 2.0,
        }
    }
}

/// The outcome of [`compare_with_mesh`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CadComparison {
    /// The aligned pose of the mesh in the base frame.
    pub base_from_mesh: Isometry3<f64>,
    /// Points within the trim distance.
    pub used: usize,
    /// Mean distance of those points to the mesh (mm).
    pub mean_mm: f64,
    /// RMS distance (mm).
    pub rms_mm: f64,
    /// Largest distance (mm).
    pub max_mm: f64,
}

/// Aligns the mesh (`vertices`, `triangles`, mm) to the points (base frame)
/// from the starting pose `base_from_mesh`, then reports the point-to-mesh
/// distances. A prism-shaped part slides freely along its axis; distances
/// do not depend on that slide.
pub fn compare_with_mesh(
    points: &[Point3<f64>],
    vertices: &[Point3<f64>],
    triangles: &[[u32; 3]],
    base_from_mesh: &Isometry3<f64>,
    params: &CadParams,
) -> Result<CadComparison, GrooveError> {
    if points.is_empty() {
        return Err(GrooveError::Empty { what: "point set" });
    }
    if points
        .iter()
        .chain(vertices)
        .any(|p| !p.coords.iter().all(|c| c.is_finite()))
    {
        return Err(GrooveError::NonFinite {
            what: "point or mesh vertex",
        });
    }
    let mesh = TriMesh::new(
        vertices.iter().map(|v| PVector::from(v.coords)).collect(),
        triangles.to_vec(),
    )
    .map_err(|e| GrooveError::NoGroove {
        reason: format!("invalid mesh: {e:?}"),
    })?;
    let closest = |q: &Point3<f64>| -> Point3<f64> {
        let proj = mesh.project_local_point(PVector::from(q.coords), false);
        Point3::from(Vector3::from(proj.point))
    };
    let mut pose = *base_from_mesh;
    for _ in 0..params.iterations {
        let mesh_from_base = pose.inverse();
        let pairs: Vec<(Point3<f64>, Point3<f64>)> = points
            .iter()
            .map(|p| {
                let q = mesh_from_base * p;
                (q, closest(&q))
            })
            .filter(|(q, c)| (q - c).norm() <= params.trim_mm)
            .collect();
        if pairs.len() < 3 {
            return Err(GrooveError::NoGroove {
                reason: "fewer than 3 points near the mesh".into(),
            });
        }
        let n = pairs.len() as f64;
        let cq = pairs.iter().fold(Vector3::zeros(), |a, (q, _)| a + q.coords) / n;
        let cc = pairs.iter().fold(Vector3::zeros(), |a, (_, c)| a + c.coords) / n;
        let mut h = Matrix3::zeros();
        for (q, c) in &pairs {
            h += (c.coords - cc) * (q.coords - cq).transpose();
        }
        let r = nearest_rotation(&h);
        let t = cc - r * cq;
        // T maps the points (mesh frame) onto the mesh: mesh_from_base' = T · mesh_from_base.
        let step = Isometry3::from_parts(Translation3::from(t), quaternion_from_rotation(&r));
        pose = (step * mesh_from_base).inverse();
        if t.norm() < 1e-7 && r.angle() < 1e-10 {
            break;
        }
    }
    let mesh_from_base = pose.inverse();
    let d: Vec<f64> = points
        .iter()
        .map(|p| {
            let q = mesh_from_base * p;
            (q - closest(&q)).norm()
        })
        .filter(|d| *d <= params.trim_mm)
        .collect();
    if d.is_empty() {
        return Err(GrooveError::NoGroove {
            reason: "no point near the aligned mesh".into(),
        });
    }
    let n = d.len() as f64;
    Ok(CadComparison {
        base_from_mesh: pose,
        used: d.len(),
        mean_mm: d.iter().sum::<f64>() / n,
        rms_mm: (d.iter().map(|x| x * x).sum::<f64>() / n).sqrt(),
        max_mm: d.iter().copied().fold(0.0, f64::max),
    })
}
