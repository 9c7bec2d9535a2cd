//! Comparison of a scan with the workpiece's CAD mesh: distances from the
//! measured points to the mesh after a best rigid alignment (trimmed
//! iterative closest point, Besl & McKay 1992, with Gauss-Newton steps on
//! the point-to-mesh distances, Chen & Medioni 1992).

use nalgebra::{Isometry3, Matrix6, Point3, Translation3, Vector3, Vector6};
use weldscan_kinematics::{exp_so3, quaternion_from_rotation};
use weldscan_mesh::{Mesh, QueryMesh};

use crate::{GrooveError, NoGrooveReason};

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
/// distances. An invalid mesh is [`GrooveError::Mesh`]. A prism-shaped part slides freely along its axis; distances
/// do not depend on that slide.
///
/// # Errors
///
/// [`GrooveError::Empty`] without points, [`GrooveError::NonFinite`] for a
/// NaN or infinite point, [`GrooveError::Mesh`] for a mesh that is not
/// valid (a non-finite vertex, a triangle index beyond the vertices, …).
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
    if points.iter().any(|p| !p.coords.iter().all(|c| c.is_finite())) {
        return Err(GrooveError::NonFinite { what: "point" });
    }
    let mesh = QueryMesh::new(Mesh {
        vertices: vertices.to_vec(),
        triangles: triangles.to_vec(),
    })?;
    let closest = |q: &Point3<f64>| mesh.closest_point(q);
    let mut pose = *base_from_mesh;
    for _ in 0..params.iterations {
        let mesh_from_base = pose.inverse();
        // Gauss-Newton on the point-to-mesh distances (point-to-plane ICP,
        // Chen & Medioni 1992): each near point's distance, along the
        // direction to its closest mesh point (a face's normal, or towards
        // an edge or vertex).
        let pairs: Vec<(Point3<f64>, f64, Vector3<f64>)> = points
            .iter()
            .filter_map(|p| {
                let q = mesh_from_base * p;
                let v = q - closest(&q);
                let d = v.norm();
                (d <= params.trim_mm && d > 1e-12).then(|| (q, d, v / d))
            })
            .collect();
        if pairs.len() < 6 {
            return Err(GrooveError::no(NoGrooveReason::TooFewNearMesh {
                found: pairs.len(),
                needed: 6,
            }));
        }
        let centre = pairs.iter().fold(Vector3::zeros(), |a, (q, _, _)| a + q.coords) / pairs.len() as f64;
        let (mut a, mut b) = (Matrix6::zeros(), Vector6::zeros());
        for (q, d, n) in &pairs {
            // d' ≈ d + n·(ω × (q − centre) + t)
            let j = Vector6::from_iterator((q.coords - centre).cross(n).iter().chain(n.iter()).copied());
            a += j * j.transpose();
            b += j * *d;
        }
        // A prism slides freely along its axis: light damping keeps that
        // direction still instead of singular.
        let scale = a.trace() / 6.0;
        for k in 0..6 {
            a[(k, k)] += 1e-9 * scale;
        }
        let Some(x) = a.cholesky().map(|c| c.solve(&(-b))) else {
            break;
        };
        let (omega, t) = (Vector3::new(x[0], x[1], x[2]), Vector3::new(x[3], x[4], x[5]));
        let r = exp_so3(&omega);
        // T(x) = R (x − centre) + centre + t maps the points (mesh frame)
        // towards the mesh: mesh_from_base' = T · mesh_from_base.
        let step = Isometry3::from_parts(
            Translation3::from(centre + t - r * centre),
            quaternion_from_rotation(&r),
        );
        pose = (step * mesh_from_base).inverse();
        if t.norm() < 1e-7 && omega.norm() < 1e-10 {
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
        return Err(GrooveError::no(NoGrooveReason::TooFewNearMesh { found: 0, needed: 1 }));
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
