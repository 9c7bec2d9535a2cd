//! Joint refinement of the laser plane and the board poses.
//!
//! Minimises, over every view's `camera_from_board` and the plane, the
//! corner reprojection errors (px) plus the weighted distances (mm) of the
//! stripe points (each stripe ray cut with its view's board plane) from the
//! laser plane. The camera intrinsics stay fixed. The stripe group is
//! weighted so that its cost at the start is `stripe_weight` times the
//! corner group's: thousands of stripe pixels then cannot bend the poses
//! away from the corners (the result reports how much the corner error
//! rose). Levenberg-Marquardt with central-difference Jacobians, block by
//! block (a pose moves only its own view's residuals).

use nalgebra::{DMatrix, DVector, Isometry3, Point3, Translation3, Unit, Vector3};
use weldscan_camera::{Camera, PlanarView};
use weldscan_geometry::{Plane, ResidualStats};
use weldscan_kinematics::{exp_so3, quaternion_from_rotation};
use weldscan_numeric::{Damping, Trial, central_difference_jacobian, marquardt_step};

use crate::{LaserError, PlaneCalibrationParams, view_points};

/// Settings of [`refine_jointly`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointParams {
    /// Cost of the stripe group relative to the corner group at the start.
    pub stripe_weight: f64,
    /// Levenberg-Marquardt iterations.
    pub max_iterations: usize,
}

impl Default for JointParams {
    /// Stripe group weighted 0.1 of the corners; 30 iterations.
    fn default() -> Self {
        Self {
            stripe_weight: 0.1,
            max_iterations: 30,
        }
    }
}

impl JointParams {
    /// Checks the ranges of the fields: a finite positive `stripe_weight`.
    pub fn validate(&self) -> Result<(), LaserError> {
        if !(self.stripe_weight.is_finite() && self.stripe_weight > 0.0) {
            return Err(LaserError::InvalidParameter {
                name: "stripe_weight",
                value: self.stripe_weight,
                reason: "must be finite and > 0",
            });
        }
        Ok(())
    }
}

/// The outcome of [`refine_jointly`].
#[derive(Debug, Clone, PartialEq)]
pub struct JointCalibration {
    /// The refined plane (`distance > 0`).
    pub plane: Plane,
    /// The refined `camera_from_board` per view.
    pub camera_from_board: Vec<Isometry3<f64>>,
    /// Mean corner reprojection error before and after (px).
    pub corner_error_px: (f64, f64),
    /// Signed stripe-point distances from the plane after refinement (mm).
    pub stripe_stats: ResidualStats,
    /// Iterations done.
    pub iterations: usize,
}

struct Problem<'a> {
    camera: &'a Camera,
    corners: &'a [PlanarView],
    /// Per view: normalised stripe rays (z = 1).
    rays: Vec<Vec<Vector3<f64>>>,
    weight: f64,
}

fn stripe_residual(pose: &Isometry3<f64>, plane: &Plane, ray: &Vector3<f64>) -> f64 {
    let nb = pose.rotation * Vector3::z();
    let q = ray * (nb.dot(&pose.translation.vector) / nb.dot(ray));
    plane.signed_distance(&Point3::from(q))
}

impl Problem<'_> {
    fn view_residuals(&self, i: usize, pose: &Isometry3<f64>, plane: &Plane, out: &mut Vec<f64>) {
        out.clear();
        for (o, obs) in self.corners[i].object.iter().zip(&self.corners[i].image) {
            match self.camera.project(&(pose * Point3::new(o.x, o.y, 0.0))) {
                Ok(p) => {
                    out.push(p.x - obs.x);
                    out.push(p.y - obs.y);
                }
                Err(_) => {
                    out.push(1e6);
                    out.push(1e6);
                }
            }
        }
        for r in &self.rays[i] {
            out.push(self.weight * stripe_residual(pose, plane, r));
        }
    }

    fn cost(&self, poses: &[Isometry3<f64>], plane: &Plane) -> f64 {
        let mut buf = Vec::new();
        (0..poses.len())
            .map(|i| {
                self.view_residuals(i, &poses[i], plane, &mut buf);
                buf.iter().map(|r| r * r).sum::<f64>()
            })
            .sum()
    }
}

fn perturb_pose(p: &Isometry3<f64>, k: usize, h: f64) -> Isometry3<f64> {
    let mut d = [0.0; 6];
    d[k] = h;
    apply(p, &d)
}

fn apply(p: &Isometry3<f64>, d: &[f64]) -> Isometry3<f64> {
    let r = exp_so3(&Vector3::new(d[0], d[1], d[2])) * p.rotation.to_rotation_matrix();
    Isometry3::from_parts(
        Translation3::from(p.translation.vector + Vector3::new(d[3], d[4], d[5])),
        quaternion_from_rotation(&r),
    )
}

fn plane_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let a = if n.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let e1 = n.cross(&a).normalize();
    (e1, n.cross(&e1))
}

fn perturb_plane(p: &Plane, d: &[f64]) -> Plane {
    let (e1, e2) = plane_basis(&p.normal);
    let n = Unit::new_normalize(p.normal.into_inner() + e1 * d[0] + e2 * d[1]);
    Plane {
        normal: n,
        distance: p.distance + d[2],
    }
}

/// Refines the plane and the board poses jointly (see the module docs).
/// `corners[i]` and `laser_views[i]` are the same view; the stripe points
/// are selected as in [`crate::calibrate_plane`] with the starting poses.
pub fn refine_jointly(
    camera: &Camera,
    corners: &[PlanarView],
    laser_views: &[crate::LaserView],
    plane0: &Plane,
    selection: &PlaneCalibrationParams,
    params: &JointParams,
) -> Result<JointCalibration, LaserError> {
    if corners.len() != laser_views.len() {
        return Err(LaserError::InvalidParameter {
            name: "views",
            value: corners.len() as f64,
            reason: "corner views and laser views must pair up",
        });
    }
    params.validate()?;
    let mut poses: Vec<Isometry3<f64>> = laser_views.iter().map(|v| v.camera_from_board).collect();
    let mut rays = Vec::with_capacity(laser_views.len());
    for (i, v) in laser_views.iter().enumerate() {
        let pts = view_points(camera, v, i, selection)?;
        let pts = if pts.len() >= selection.min_points_per_view {
            pts
        } else {
            Vec::new()
        };
        rays.push(pts.iter().map(|p| p.coords / p.z).collect::<Vec<_>>());
    }
    let n_stripe: usize = rays.iter().map(Vec::len).sum();
    if n_stripe == 0 {
        return Err(LaserError::TooFewViews { got: 0, need: 2 });
    }
    let mut plane = *plane0;
    // Weight: stripe cost = stripe_weight × corner cost at the start.
    let unweighted = Problem {
        camera,
        corners,
        rays: rays.clone(),
        weight: 1.0,
    };
    let (mut corner_cost, mut stripe_cost) = (0.0, 0.0);
    let mut buf = Vec::new();
    for (i, pose) in poses.iter().enumerate() {
        unweighted.view_residuals(i, pose, &plane, &mut buf);
        let nc = 2 * corners[i].object.len();
        corner_cost += buf[..nc].iter().map(|r| r * r).sum::<f64>();
        stripe_cost += buf[nc..].iter().map(|r| r * r).sum::<f64>();
    }
    let weight = (params.stripe_weight * corner_cost / stripe_cost.max(1e-300)).sqrt();
    let problem = Problem {
        camera,
        corners,
        rays,
        weight,
    };
    let corner_error = |poses: &[Isometry3<f64>]| -> f64 {
        let (mut s, mut n) = (0.0, 0usize);
        for (v, pose) in corners.iter().zip(poses) {
            for (o, obs) in v.object.iter().zip(&v.image) {
                if let Ok(p) = camera.project(&(pose * Point3::new(o.x, o.y, 0.0))) {
                    s += (p - obs).norm();
                    n += 1;
                }
            }
        }
        s / n.max(1) as f64
    };
    let before = corner_error(&poses);
    let nv = poses.len();
    let np = 6 * nv + 3;
    let mut damping = Damping::new(1e-3, 1e-12, 10);
    let mut cost = problem.cost(&poses, &plane);
    let mut iterations = 0;
    let h = 1e-6;
    for _ in 0..params.max_iterations {
        iterations += 1;
        let mut jtj = DMatrix::<f64>::zeros(np, np);
        let mut jtr = DVector::<f64>::zeros(np);
        let mut r0 = Vec::new();
        for (i, pose) in poses.iter().enumerate() {
            problem.view_residuals(i, pose, &plane, &mut r0);
            // Columns: the 6 pose parameters of view i (moved on SE(3)), then
            // the 3 plane parameters.
            let jac = central_difference_jacobian(9, h, |k, delta, out| {
                if k < 6 {
                    problem.view_residuals(i, &perturb_pose(pose, k, delta), &plane, out);
                } else {
                    let mut d = [0.0; 3];
                    d[k - 6] = delta;
                    problem.view_residuals(i, pose, &perturb_plane(&plane, &d), out);
                }
            })?;
            let column = |k: usize| if k < 6 { 6 * i + k } else { 6 * nv + k - 6 };
            let jt_r = jac.tr_mul(&DVector::from_column_slice(&r0));
            let jt_j = jac.tr_mul(&jac);
            for a in 0..9 {
                jtr[column(a)] += jt_r[a];
                for b in 0..9 {
                    jtj[(column(a), column(b))] += jt_j[(a, b)];
                }
            }
        }
        let accepted = damping.step(|lambda| {
            let Some(step) = marquardt_step(&jtj, &jtr, lambda) else {
                return Trial::Singular;
            };
            let trial_poses: Vec<Isometry3<f64>> = (0..nv)
                .map(|i| apply(&poses[i], &step.as_slice()[6 * i..6 * i + 6]))
                .collect();
            let trial_plane = perturb_plane(&plane, &step.as_slice()[6 * nv..]);
            let c = problem.cost(&trial_poses, &trial_plane);
            if c < cost {
                Trial::Better((trial_poses, trial_plane, c))
            } else {
                Trial::Worse
            }
        });
        let Some((trial_poses, trial_plane, c)) = accepted else {
            break;
        };
        let improved = (cost - c) > 1e-12 * cost;
        poses = trial_poses;
        plane = trial_plane;
        cost = c;
        if !improved {
            break;
        }
    }
    let after = corner_error(&poses);
    let stripe_stats = ResidualStats::from_values(
        problem
            .rays
            .iter()
            .zip(&poses)
            .flat_map(|(rs, pose)| rs.iter().map(move |r| stripe_residual(pose, &plane, r))),
    )?;
    let plane = if plane.distance < 0.0 { plane.flipped() } else { plane };
    Ok(JointCalibration {
        plane,
        camera_from_board: poses,
        corner_error_px: (before, after),
        stripe_stats,
        iterations,
    })
}
