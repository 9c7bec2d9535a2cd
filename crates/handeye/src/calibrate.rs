//! Robust hand-eye calibration: consensus over views, per-view 180° board
//! flips, closed-form solution on the consistent views, SE(3) refinement.

use nalgebra::{Isometry3, Matrix3, Point2, Point3, Translation3, Vector3};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan_camera::{Camera, PlanarView};
use weldscan_kinematics::{exp_so3, geodesic_angle, nearest_rotation, quaternion_from_rotation};
use weldscan_numeric::median;

use crate::lm::minimise;
use crate::solvers::finite_pose;
use crate::{HandEyeError, Method, Motion, conditioning, motion_pairs, solve};

/// How `flange_from_camera` is finally estimated on the consistent views.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refinement {
    /// The closed-form solution only.
    None,
    /// Minimise the AX = XB residuals of all motion pairs on SE(3).
    AxXb,
    /// Estimate X and `base_from_board` Z jointly on SE(3) from every view
    /// once, minimising the pose residuals `Z⁻¹ A_i X B_i` (rotation weighted
    /// by [`HandEyeParams::rotation_weight_mm`]). Unlike the pairwise form it
    /// does not reuse each measurement in `n − 1` correlated pairs.
    AxZb,
    /// Estimate X and `base_from_board` jointly (AX = ZB) by the board
    /// corners' reprojection error through the robot chain (needs the camera
    /// and the corners).
    Reprojection,
}

/// Settings of [`calibrate_hand_eye`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandEyeParams {
    /// Closed-form method, used both for the 3-view hypotheses and for the
    /// solve on the consensus views.
    pub method: Method,
    /// Final refinement.
    pub refinement: Refinement,
    /// Motion pairs with a flange rotation below this (rad) are left out
    /// (axis undefined).
    pub min_pair_angle: f64,
    /// … and above this (rad; near 180° the axis is ill-defined too).
    pub max_pair_angle: f64,
    /// A view agrees with a hypothesis when its board origin in the base is
    /// within this distance (mm) of the consensus …
    pub origin_threshold_mm: f64,
    /// … and its board orientation within this angle (rad).
    pub rotation_threshold: f64,
    /// Hypotheses drawn (3 views each).
    pub iterations: usize,
    /// Seed of the sampler.
    pub seed: u64,
    /// For boards that look the same turned by 180° (both square counts odd
    /// or both even): the transform `board_from_turned_board` (a half turn
    /// about the board normal through the grid centre). `None` when the
    /// orientation of every detection is certain.
    pub board_turn: Option<Isometry3<f64>>,
    /// Weight (mm per rad) of rotation residuals in the AX = XB refinement.
    pub rotation_weight_mm: f64,
}

impl Default for HandEyeParams {
    /// Park-Martin, AX = ZB refinement, pairs between 5° and 175°, 2 mm and
    /// 0.5° consensus thresholds, 300 hypotheses, no board turn, rotation
    /// weight 200 mm/rad.
    fn default() -> Self {
        Self {
            method: Method::ParkMartin,
            refinement: Refinement::AxZb,
            min_pair_angle: 5f64.to_radians(),
            max_pair_angle: 175f64.to_radians(),
            origin_threshold_mm: 2.0,
            rotation_threshold: 0.5f64.to_radians(),
            iterations: 300,
            seed: 0,
            board_turn: None,
            rotation_weight_mm: 200.0,
        }
    }
}

impl HandEyeParams {
    /// Checks the ranges of the fields: pair angles within [0, π] with
    /// `min_pair_angle < max_pair_angle`; thresholds and the rotation
    /// weight finite and > 0; a finite board turn.
    pub fn validate(&self) -> Result<(), HandEyeError> {
        let bad = |name, value, reason| Err(HandEyeError::InvalidParameter { name, value, reason });
        let pi = std::f64::consts::PI;
        if !(self.min_pair_angle >= 0.0 && self.min_pair_angle < pi) {
            return bad("min_pair_angle", self.min_pair_angle, "must be in [0, π) rad");
        }
        if !(self.max_pair_angle > self.min_pair_angle && self.max_pair_angle <= pi) {
            return bad(
                "max_pair_angle",
                self.max_pair_angle,
                "must be above min_pair_angle and at most π rad",
            );
        }
        for (name, v) in [
            ("origin_threshold_mm", self.origin_threshold_mm),
            ("rotation_threshold", self.rotation_threshold),
            ("rotation_weight_mm", self.rotation_weight_mm),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, v, "must be finite and > 0");
            }
        }
        if let Some(t) = &self.board_turn
            && !finite_pose(t)
        {
            return bad("board_turn", f64::NAN, "must be finite");
        }
        Ok(())
    }
}

/// The half turn of a `cols × rows` inner-corner board of `square_mm`
/// squares about its normal through the grid centre:
/// `board_from_turned_board`, mapping corner `k` of the turned ordering to
/// corner `n − 1 − k`.
pub fn board_half_turn(cols: usize, rows: usize, square_mm: f64) -> Isometry3<f64> {
    let (w, h) = (
        cols.saturating_sub(1) as f64 * square_mm,
        rows.saturating_sub(1) as f64 * square_mm,
    );
    Isometry3::from_parts(
        Translation3::new(w, h, 0.0),
        quaternion_from_rotation(&weldscan_kinematics::rot_z(std::f64::consts::PI)),
    )
}

/// Why a view was left out of the final estimate. Deviations are measured
/// between the view's `base_from_board` (through the final X) and the
/// consensus `base_from_board`; thresholds are those of [`HandEyeParams`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViewRejection {
    /// The board origin is farther from the consensus than
    /// [`HandEyeParams::origin_threshold_mm`].
    OriginOff {
        /// Distance (mm).
        deviation_mm: f64,
        /// The threshold (mm).
        threshold_mm: f64,
    },
    /// The board orientation is farther from the consensus than
    /// [`HandEyeParams::rotation_threshold`].
    OrientationOff {
        /// Angle (rad).
        deviation: f64,
        /// The threshold (rad).
        threshold: f64,
    },
    /// Both the origin and the orientation are off.
    OriginAndOrientationOff {
        /// Distance (mm).
        deviation_mm: f64,
        /// Angle (rad).
        deviation: f64,
    },
    /// Within both thresholds of the final estimate but outside the
    /// consensus set it was computed from (the set stopped growing, or
    /// regrowing it would have left fewer than 3 views).
    OutsideConsensus {
        /// Distance (mm).
        deviation_mm: f64,
        /// Angle (rad).
        deviation: f64,
    },
}

impl ViewRejection {
    fn classify(deviation_mm: f64, deviation: f64, params: &HandEyeParams) -> Self {
        match (
            deviation_mm > params.origin_threshold_mm,
            deviation > params.rotation_threshold,
        ) {
            (true, true) => Self::OriginAndOrientationOff {
                deviation_mm,
                deviation,
            },
            (true, false) => Self::OriginOff {
                deviation_mm,
                threshold_mm: params.origin_threshold_mm,
            },
            (false, true) => Self::OrientationOff {
                deviation,
                threshold: params.rotation_threshold,
            },
            (false, false) => Self::OutsideConsensus {
                deviation_mm,
                deviation,
            },
        }
    }
}

impl std::fmt::Display for ViewRejection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::OriginOff {
                deviation_mm,
                threshold_mm,
            } => write!(
                f,
                "board origin {deviation_mm:.2} mm from the consensus (threshold {threshold_mm:.2} mm)"
            ),
            Self::OrientationOff { deviation, threshold } => write!(
                f,
                "board orientation {:.3}° from the consensus (threshold {:.3}°)",
                deviation.to_degrees(),
                threshold.to_degrees()
            ),
            Self::OriginAndOrientationOff {
                deviation_mm,
                deviation,
            } => write!(
                f,
                "inconsistent with the other views: board origin {deviation_mm:.2} mm from the consensus, orientation {:.3}° off",
                deviation.to_degrees()
            ),
            Self::OutsideConsensus {
                deviation_mm,
                deviation,
            } => write!(
                f,
                "outside the consensus set (board origin {deviation_mm:.2} mm, orientation {:.3}° from the consensus)",
                deviation.to_degrees()
            ),
        }
    }
}

/// What happened to one view.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewStatus {
    /// Used in the final estimate.
    pub used: bool,
    /// Why not, when not used.
    pub reason: Option<ViewRejection>,
    /// The board detection was taken turned by 180°.
    pub turned: bool,
    /// Distance of this view's board origin in the base from the median of
    /// the used views' (mm), with the final X.
    pub board_origin_deviation_mm: f64,
    /// Angle between this view's board orientation and the consensus (rad).
    pub board_rotation_deviation: f64,
}

/// The outcome of [`calibrate_hand_eye`].
#[derive(Debug, Clone, PartialEq)]
pub struct HandEye {
    /// The estimate.
    pub flange_from_camera: Isometry3<f64>,
    /// The board in the robot base (consensus of the used views).
    pub base_from_board: Isometry3<f64>,
    /// Per view, input order.
    pub views: Vec<ViewStatus>,
    /// Motion pairs used and left out (by the angle limits).
    pub pairs: (usize, usize),
    /// [`conditioning`] of the used pairs.
    pub conditioning: f64,
}

fn check(base_from_flange: &[Isometry3<f64>], camera_from_board: &[Isometry3<f64>]) -> Result<(), HandEyeError> {
    if base_from_flange.len() != camera_from_board.len() {
        return Err(HandEyeError::CountMismatch {
            robot: base_from_flange.len(),
            camera: camera_from_board.len(),
        });
    }
    if base_from_flange.len() < 3 {
        return Err(HandEyeError::TooFewViews {
            got: base_from_flange.len(),
            need: 3,
        });
    }
    for (i, (a, b)) in base_from_flange.iter().zip(camera_from_board).enumerate() {
        if !finite_pose(a) || !finite_pose(b) {
            return Err(HandEyeError::NonFinite { view: i });
        }
    }
    Ok(())
}

/// Consensus `base_from_board` of some views: mean origin, chordal mean rotation.
fn consensus(boards: &[Isometry3<f64>]) -> Isometry3<f64> {
    let n = boards.len().max(1) as f64;
    let t = boards.iter().fold(Vector3::zeros(), |a, b| a + b.translation.vector) / n;
    let m = boards.iter().fold(Matrix3::zeros(), |a, b| {
        a + b.rotation.to_rotation_matrix().into_inner()
    });
    Isometry3::from_parts(Translation3::from(t), quaternion_from_rotation(&nearest_rotation(&m)))
}

fn deviation(board: &Isometry3<f64>, reference: &Isometry3<f64>) -> (f64, f64) {
    (
        (board.translation.vector - reference.translation.vector).norm(),
        geodesic_angle(
            &board.rotation.to_rotation_matrix(),
            &reference.rotation.to_rotation_matrix(),
        ),
    )
}

struct Hypothesis {
    turned: Vec<bool>,
    inliers: Vec<usize>,
    total: f64,
}

/// For a given X: per view the board orientation (turned or not) closest to
/// `reference`, the consistent views and their summed deviations.
fn assess(
    x: &Isometry3<f64>,
    base_from_flange: &[Isometry3<f64>],
    camera_from_board: &[Isometry3<f64>],
    reference: &Isometry3<f64>,
    params: &HandEyeParams,
) -> Hypothesis {
    let mut turned = vec![false; base_from_flange.len()];
    let mut inliers = Vec::new();
    let mut total = 0.0;
    for (i, (a, b)) in base_from_flange.iter().zip(camera_from_board).enumerate() {
        let plain = deviation(&(a * x * b), reference);
        let (dev, t) = match params.board_turn {
            Some(f) => {
                let alt = deviation(&(a * x * b * f), reference);
                if alt.0 + alt.1 * 100.0 < plain.0 + plain.1 * 100.0 {
                    (alt, true)
                } else {
                    (plain, false)
                }
            }
            None => (plain, false),
        };
        turned[i] = t;
        if dev.0 <= params.origin_threshold_mm && dev.1 <= params.rotation_threshold {
            inliers.push(i);
            total += dev.0;
        }
    }
    Hypothesis { turned, inliers, total }
}

fn turned_poses(camera_from_board: &[Isometry3<f64>], turned: &[bool], params: &HandEyeParams) -> Vec<Isometry3<f64>> {
    camera_from_board
        .iter()
        .zip(turned)
        .map(|(b, &t)| match (t, params.board_turn) {
            (true, Some(f)) => b * f,
            _ => *b,
        })
        .collect()
}

/// Applies a 6-vector perturbation (rotation vector, translation) to a pose.
fn perturb(p: &Isometry3<f64>, d: &[f64]) -> Isometry3<f64> {
    let r = exp_so3(&Vector3::new(d[0], d[1], d[2])) * p.rotation.to_rotation_matrix();
    Isometry3::from_parts(
        Translation3::from(p.translation.vector + Vector3::new(d[3], d[4], d[5])),
        quaternion_from_rotation(&r),
    )
}

/// Minimises the AX = XB residuals `(X B)⁻¹ (A X) = I` over X on SE(3).
pub fn refine_ax_xb(x0: &Isometry3<f64>, motions: &[Motion], rotation_weight_mm: f64) -> Isometry3<f64> {
    let residuals = |d: &[f64]| -> Vec<f64> {
        let x = perturb(x0, d);
        motions
            .iter()
            .flat_map(|m| {
                let e = (x * m.b).inverse() * (m.a * x);
                let w = weldscan_kinematics::log_so3(&e.rotation.to_rotation_matrix()) * rotation_weight_mm;
                let t = e.translation.vector;
                [w.x, w.y, w.z, t.x, t.y, t.z]
            })
            .collect()
    };
    let (d, _) = minimise(&[0.0; 6], residuals, 50);
    perturb(x0, &d)
}

/// Estimates X and `base_from_board` Z jointly from the pose residuals
/// `Z⁻¹ A_i X B_i` of every view (rotation in rad × `rotation_weight_mm`,
/// translation in mm).
pub fn refine_ax_zb(
    x0: &Isometry3<f64>,
    z0: &Isometry3<f64>,
    base_from_flange: &[Isometry3<f64>],
    camera_from_board: &[Isometry3<f64>],
    rotation_weight_mm: f64,
) -> (Isometry3<f64>, Isometry3<f64>) {
    let residuals = |d: &[f64]| -> Vec<f64> {
        let x = perturb(x0, &d[..6]);
        let z_inv = perturb(z0, &d[6..]).inverse();
        base_from_flange
            .iter()
            .zip(camera_from_board)
            .flat_map(|(a, b)| {
                let e = z_inv * a * x * b;
                let w = weldscan_kinematics::log_so3(&e.rotation.to_rotation_matrix()) * rotation_weight_mm;
                let t = e.translation.vector;
                [w.x, w.y, w.z, t.x, t.y, t.z]
            })
            .collect()
    };
    let (d, _) = minimise(&[0.0; 12], residuals, 50);
    (perturb(x0, &d[..6]), perturb(z0, &d[6..]))
}

/// Estimates X and `base_from_board` Z jointly by the reprojection error of
/// the board corners predicted through the chain,
/// `camera_from_board_i = X⁻¹ A_i⁻¹ Z` (AX = ZB). `corners[i]` are the
/// corners of view `i` in the ordering of `camera_from_board_i` (turn them
/// with the view's flip beforehand).
pub fn refine_reprojection(
    x0: &Isometry3<f64>,
    z0: &Isometry3<f64>,
    camera: &Camera,
    base_from_flange: &[Isometry3<f64>],
    corners: &[PlanarView],
) -> (Isometry3<f64>, Isometry3<f64>) {
    let residuals = |d: &[f64]| -> Vec<f64> {
        let x = perturb(x0, &d[..6]);
        let z = perturb(z0, &d[6..]);
        let x_inv = x.inverse();
        let mut out = Vec::new();
        for (a, view) in base_from_flange.iter().zip(corners) {
            let b = x_inv * a.inverse() * z;
            for (o, obs) in view.object.iter().zip(&view.image) {
                match camera.project(&(b * Point3::new(o.x, o.y, 0.0))) {
                    Ok(p) => {
                        out.push(p.x - obs.x);
                        out.push(p.y - obs.y);
                    }
                    Err(_) => {
                        out.push(1e3);
                        out.push(1e3);
                    }
                }
            }
        }
        out
    };
    let (d, _) = minimise(&[0.0; 12], residuals, 50);
    (perturb(x0, &d[..6]), perturb(z0, &d[6..]))
}

/// Mean reprojection error (px) of the corners when each view's camera pose
/// is predicted through the robot chain, `X⁻¹ A_i⁻¹ Z`.
pub fn chain_reprojection_error(
    x: &Isometry3<f64>,
    z: &Isometry3<f64>,
    camera: &Camera,
    base_from_flange: &Isometry3<f64>,
    view: &PlanarView,
) -> f64 {
    let b = x.inverse() * base_from_flange.inverse() * z;
    let e: Vec<f64> = view
        .object
        .iter()
        .zip(&view.image)
        .filter_map(|(o, obs)| {
            camera
                .project(&(b * Point3::new(o.x, o.y, 0.0)))
                .ok()
                .map(|p| (p - obs).norm())
        })
        .collect();
    e.iter().sum::<f64>() / e.len().max(1) as f64
}

/// Robust hand-eye calibration (eye-in-hand): `A_i = base_from_flange_i`,
/// `B_i = camera_from_board_i`; returns `X = flange_from_camera` with the
/// views that disagree left out and named. With
/// [`Refinement::Reprojection`], pass the camera and the corner views.
///
/// # Errors
///
/// [`HandEyeError::InvalidParameter`] for settings out of range (see
/// [`HandEyeParams::validate`]); [`HandEyeError::CornerViewCount`] when
/// `reprojection` holds another number of corner views than there are
/// poses; the errors of the solvers otherwise.
pub fn calibrate_hand_eye(
    base_from_flange: &[Isometry3<f64>],
    camera_from_board: &[Isometry3<f64>],
    params: &HandEyeParams,
    reprojection: Option<(&Camera, &[PlanarView])>,
) -> Result<HandEye, HandEyeError> {
    params.validate()?;
    check(base_from_flange, camera_from_board)?;
    let n = base_from_flange.len();
    if let Some((_, corners)) = reprojection
        && corners.len() != n
    {
        return Err(HandEyeError::CornerViewCount {
            poses: n,
            views: corners.len(),
        });
    }
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(params.seed);
    let mut best: Option<Hypothesis> = None;
    let flips: &[(bool, bool)] = if params.board_turn.is_some() {
        &[(false, false), (true, false), (false, true), (true, true)]
    } else {
        &[(false, false)]
    };
    for _ in 0..params.iterations {
        let mut s = [0usize; 3];
        s[0] = rng.random_range(0..n);
        loop {
            s[1] = rng.random_range(0..n);
            if s[1] != s[0] {
                break;
            }
        }
        loop {
            s[2] = rng.random_range(0..n);
            if s[2] != s[0] && s[2] != s[1] {
                break;
            }
        }
        for &(f1, f2) in flips {
            let mut turned = vec![false; n];
            turned[s[1]] = f1;
            turned[s[2]] = f2;
            let b = turned_poses(camera_from_board, &turned, params);
            let (motions, _) = motion_pairs(base_from_flange, &b, &s, params.min_pair_angle, params.max_pair_angle);
            let Ok(x) = solve(&motions, params.method) else {
                continue;
            };
            let boards: Vec<Isometry3<f64>> = s.iter().map(|&i| base_from_flange[i] * x * b[i]).collect();
            let h = assess(&x, base_from_flange, camera_from_board, &consensus(&boards), params);
            let better = best.as_ref().is_none_or(|bh| {
                h.inliers.len() > bh.inliers.len() || (h.inliers.len() == bh.inliers.len() && h.total < bh.total)
            });
            if better {
                best = Some(h);
            }
        }
    }
    let mut hyp = best.ok_or(HandEyeError::NoConsensus { best: 0, need: 3 })?;
    if hyp.inliers.len() < 3 {
        return Err(HandEyeError::NoConsensus {
            best: hyp.inliers.len(),
            need: 3,
        });
    }
    // Solve on the consensus views, reassess, twice (the set can grow).
    let mut result = None;
    for _ in 0..3 {
        let b = turned_poses(camera_from_board, &hyp.turned, params);
        let (motions, left_out) = motion_pairs(
            base_from_flange,
            &b,
            &hyp.inliers,
            params.min_pair_angle,
            params.max_pair_angle,
        );
        let cond = conditioning(&motions);
        let mut x = solve(&motions, params.method)?;
        if params.refinement == Refinement::AxXb {
            x = refine_ax_xb(&x, &motions, params.rotation_weight_mm);
        }
        let boards: Vec<Isometry3<f64>> = hyp.inliers.iter().map(|&i| base_from_flange[i] * x * b[i]).collect();
        let mut z = consensus(&boards);
        if params.refinement == Refinement::AxZb {
            let a: Vec<Isometry3<f64>> = hyp.inliers.iter().map(|&i| base_from_flange[i]).collect();
            let bi: Vec<Isometry3<f64>> = hyp.inliers.iter().map(|&i| b[i]).collect();
            (x, z) = refine_ax_zb(&x, &z, &a, &bi, params.rotation_weight_mm);
        }
        if let (Refinement::Reprojection, Some((camera, corners))) = (params.refinement, reprojection) {
            let a: Vec<Isometry3<f64>> = hyp.inliers.iter().map(|&i| base_from_flange[i]).collect();
            let views: Vec<PlanarView> = hyp
                .inliers
                .iter()
                .map(|&i| turn_view(&corners[i], hyp.turned[i], params))
                .collect();
            (x, z) = refine_reprojection(&x, &z, camera, &a, &views);
        }
        let next = assess(&x, base_from_flange, camera_from_board, &z, params);
        let stable = next.inliers == hyp.inliers;
        result = Some((x, z, motions.len(), left_out, cond));
        if next.inliers.len() < 3 {
            break;
        }
        hyp = next;
        if stable {
            break;
        }
    }
    let (x, z, used_pairs, left_out, cond) = result.ok_or(HandEyeError::Numerical { what: "final solve" })?;
    let b = turned_poses(camera_from_board, &hyp.turned, params);
    // Deviations from the median board origin of the used views.
    let origins: Vec<Vector3<f64>> = (0..n)
        .map(|i| (base_from_flange[i] * x * b[i]).translation.vector)
        .collect();
    let median = median_point(&hyp.inliers.iter().map(|&i| origins[i]).collect::<Vec<_>>());
    let views = (0..n)
        .map(|i| {
            let board = base_from_flange[i] * x * b[i];
            let (origin_off, rot) = deviation(&board, &z);
            let dev = (origins[i] - median).norm();
            let used = hyp.inliers.contains(&i);
            let reason = (!used).then(|| ViewRejection::classify(origin_off, rot, params));
            ViewStatus {
                used,
                reason,
                turned: hyp.turned[i],
                board_origin_deviation_mm: dev,
                board_rotation_deviation: rot,
            }
        })
        .collect();
    Ok(HandEye {
        flange_from_camera: x,
        base_from_board: z,
        views,
        pairs: (used_pairs, left_out),
        conditioning: cond,
    })
}

/// The corner view in the ordering of the turned board when `turned`.
pub fn turn_view(view: &PlanarView, turned: bool, params: &HandEyeParams) -> PlanarView {
    match (turned, params.board_turn) {
        (true, Some(f)) => {
            // Corner k of the turned ordering is the original object point mapped by f⁻¹.
            let inv = f.inverse();
            PlanarView {
                object: view
                    .object
                    .iter()
                    .map(|o| {
                        let p = inv * Point3::new(o.x, o.y, 0.0);
                        Point2::new(p.x, p.y)
                    })
                    .collect(),
                image: view.image.clone(),
            }
        }
        _ => view.clone(),
    }
}

/// The coordinate-wise median of `points` (the origin when empty).
fn median_point(points: &[Vector3<f64>]) -> Vector3<f64> {
    let med = |k: usize| median(&mut points.iter().map(|p| p[k]).collect::<Vec<_>>()).unwrap_or(0.0);
    Vector3::new(med(0), med(1), med(2))
}
