//! Camera calibration from views of a planar target: Zhang initialisation,
//! then Levenberg-Marquardt refinement of the camera and all view poses,
//! exploiting the block structure (each view's 6 pose parameters couple only
//! to the camera's: the normal equations are reduced to the camera block by
//! the Schur complement, Triggs et al. 2000).

use nalgebra::{
    DMatrix, DVector, Isometry3, Matrix3, Matrix6, Point2, Point3, SMatrix, Translation3, Vector2, Vector3, Vector6,
};
use weldscan_kinematics::{exp_so3, hat, quaternion_from_rotation};
use weldscan_numeric::{Damping, Trial, median, robust_sigma};

use crate::{Camera, CameraError, Distortion, N_CAMERA_PARAMS, homography_dlt, pose_from_homography, zhang_intrinsics};

/// One view of a planar target: corresponding board-plane points (mm, the
/// board frame's z = 0 plane) and detected pixels.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarView {
    /// Points on the target plane (mm).
    pub object: Vec<Point2<f64>>,
    /// Their pixels in the image (0-based).
    pub image: Vec<Point2<f64>>,
}

/// Which distortion coefficients are estimated (the others stay 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DistortionModel {
    /// No distortion.
    None,
    /// `k1, k2` (MATLAB's default; the 2019 reference).
    K1K2,
    /// `k1, k2, k3`.
    K1K2K3,
    /// `k1, k2, p1, p2`.
    K1K2Tangential,
    /// `k1, k2, p1, p2, k3` (OpenCV's default).
    Full,
    /// Chosen by the data between [`DistortionModel::AUTO_CANDIDATES`] (see
    /// [`ModelChoice`] for the rule); [`Calibration::model`] says which.
    Auto,
}

impl DistortionModel {
    /// The candidates of [`DistortionModel::Auto`], simplest first.
    pub const AUTO_CANDIDATES: [DistortionModel; 2] = [DistortionModel::K1K2, DistortionModel::Full];

    /// Distortion coefficients estimated (`None` for `Auto`, not yet chosen).
    pub fn coefficient_count(self) -> Option<usize> {
        match self {
            Self::None => Some(0),
            Self::K1K2 => Some(2),
            Self::K1K2K3 => Some(3),
            Self::K1K2Tangential => Some(4),
            Self::Full => Some(5),
            Self::Auto => None,
        }
    }
}

impl std::fmt::Display for DistortionModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::None => "none",
            Self::K1K2 => "k1k2",
            Self::K1K2K3 => "k1k2k3",
            Self::K1K2Tangential => "k1k2p1p2",
            Self::Full => "full",
            Self::Auto => "auto",
        })
    }
}

impl std::str::FromStr for DistortionModel {
    type Err = CameraError;

    /// Parses the [`Display`](std::fmt::Display) names.
    ///
    /// ```
    /// use weldscan_camera::DistortionModel;
    /// for m in [DistortionModel::None, DistortionModel::K1K2, DistortionModel::K1K2K3,
    ///           DistortionModel::K1K2Tangential, DistortionModel::Full, DistortionModel::Auto] {
    ///     assert_eq!(m.to_string().parse::<DistortionModel>(), Ok(m));
    /// }
    /// assert!("k1k2k3p1".parse::<DistortionModel>().is_err());
    /// ```
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(match s {
            "none" => Self::None,
            "k1k2" => Self::K1K2,
            "k1k2k3" => Self::K1K2K3,
            "k1k2p1p2" => Self::K1K2Tangential,
            "full" => Self::Full,
            "auto" => Self::Auto,
            other => {
                return Err(CameraError::UnknownModel {
                    name: other.to_string(),
                });
            }
        })
    }
}

/// One candidate lens model of an [`DistortionModel::Auto`] calibration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CandidateFit {
    /// The model.
    pub model: DistortionModel,
    /// Mean reprojection error (px) of the fit to all kept views.
    pub mean_error_px: f64,
    /// RMS reprojection error (px) of the fit to all kept views.
    pub rms_error_px: f64,
    /// Held-out error: mean over views of the RMS reprojection error (px) of
    /// a view when the camera is fitted to the other views only (the view's
    /// own pose is then fitted with that camera).
    pub held_out_rms_px: f64,
}

/// Why [`DistortionModel::Auto`] chose its model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ModelReason {
    /// No richer candidate predicted held-out views significantly better.
    SimplestSufficient,
    /// A richer candidate predicted held-out views better, beyond chance.
    HeldOutBetter {
        /// The simpler model it replaced.
        over: DistortionModel,
        /// Mean held-out RMS gain per view (px).
        gain_px: f64,
        /// Standard error of that mean (px).
        standard_error_px: f64,
    },
}

impl std::fmt::Display for ModelReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::SimplestSufficient => f.write_str("no richer model predicts held-out views significantly better"),
            Self::HeldOutBetter {
                over,
                gain_px,
                standard_error_px,
            } => write!(
                f,
                "predicts held-out views {gain_px:.4} px better than {over} (standard error {standard_error_px:.4} px)"
            ),
        }
    }
}

/// The choice of an [`DistortionModel::Auto`] calibration.
///
/// Rule (leave-one-view-out cross-validation with a paired test): every
/// candidate is fitted to all views; then for each view `i`, the camera is
/// refitted to the others (starting from the all-view solution), the pose
/// of view `i` alone is fitted with it, and `e(m, i)` is the RMS
/// reprojection error of view `i` under model `m`. Starting from the
/// simplest candidate, a richer one replaces the current choice when the
/// per-view gains `dᵢ = e(current, i) − e(richer, i)` have a positive mean
/// above [`CalibrationParams::auto_z`] standard errors of that mean. A
/// richer model that only fits noise does not predict other views better,
/// so the simpler one is kept.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelChoice {
    /// All candidates, simplest first.
    pub candidates: Vec<CandidateFit>,
    /// The model chosen.
    pub chosen: DistortionModel,
    /// Why.
    pub reason: ModelReason,
}

/// Settings of [`calibrate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibrationParams {
    /// Distortion coefficients to estimate.
    pub distortion: DistortionModel,
    /// Estimate the skew (otherwise fixed at 0).
    pub estimate_skew: bool,
    /// Keep `fy / fx` at its initial value.
    pub fix_aspect_ratio: bool,
    /// Keep the principal point at the image centre `((w − 1)/2, (h − 1)/2)`.
    pub fix_principal_point: bool,
    /// Huber loss threshold (px) on each corner's residual norm; `None` for
    /// plain least squares.
    pub huber_px: Option<f64>,
    /// Levenberg-Marquardt iteration limit.
    pub max_iterations: usize,
    /// Fewest views accepted (also after leaving out outlier views).
    pub min_views: usize,
    /// Leave the [`Calibration::outlier_views`] of a first fit out of the
    /// final one (their poses and errors are still reported, from the final
    /// camera).
    pub exclude_outlier_views: bool,
    /// Absolute floor of the outlier-view rule (px, finite, in `[0, 10]`;
    /// default 0.15): a view whose mean reprojection error is at most this
    /// never stands out, however small the others' (rendered views of
    /// 0.02–0.03 px would otherwise lose a good view at 0.06 px; the
    /// recording's views lie near 0.18 px).
    pub outlier_floor_px: f64,
    /// [`DistortionModel::Auto`]: standard errors (> 0) by which a richer
    /// model's held-out gain must exceed 0 (see [`ModelChoice`]).
    pub auto_z: f64,
}

impl Default for CalibrationParams {
    /// k1, k2; no skew; free aspect ratio and principal point; least
    /// squares; 100 iterations; at least 3 views; outlier views left out,
    /// none under 0.15 px; `auto_z` 2.
    fn default() -> Self {
        Self {
            distortion: DistortionModel::K1K2,
            estimate_skew: false,
            fix_aspect_ratio: false,
            fix_principal_point: false,
            huber_px: None,
            max_iterations: 100,
            min_views: 3,
            exclude_outlier_views: true,
            outlier_floor_px: 0.15,
            auto_z: 2.0,
        }
    }
}

impl CalibrationParams {
    /// Checks the ranges of the fields.
    pub fn validate(&self) -> Result<(), CameraError> {
        if let Some(d) = self.huber_px
            && !(d.is_finite() && d > 0.0)
        {
            return Err(CameraError::InvalidParameter {
                name: "huber_px",
                value: d,
                reason: "must be finite and > 0",
            });
        }
        if !(0.0..=10.0).contains(&self.outlier_floor_px) {
            return Err(CameraError::InvalidParameter {
                name: "outlier_floor_px",
                value: self.outlier_floor_px,
                reason: "must be in [0, 10] px",
            });
        }
        if !(self.auto_z.is_finite() && self.auto_z > 0.0) {
            return Err(CameraError::InvalidParameter {
                name: "auto_z",
                value: self.auto_z,
                reason: "must be finite and > 0",
            });
        }
        Ok(())
    }
}

/// Reprojection statistics of one view.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewReport {
    /// Mean Euclidean reprojection error (px).
    pub mean_error_px: f64,
    /// RMS reprojection error (px).
    pub rms_error_px: f64,
    /// Residual `projected − observed` per corner (px).
    pub residuals: Vec<Vector2<f64>>,
    /// Standard errors of the pose: rotation vector (rad, 3) then
    /// translation (mm, 3).
    pub pose_standard_errors: [f64; 6],
}

/// The outcome of [`calibrate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// The calibrated camera.
    pub camera: Camera,
    /// `camera_from_board` per view, in input order.
    pub camera_from_board: Vec<Isometry3<f64>>,
    /// Mean Euclidean reprojection error over the corners of the views used
    /// (px).
    pub mean_error_px: f64,
    /// RMS reprojection error over the corners of the views used (px).
    pub rms_error_px: f64,
    /// Per-view statistics, input order (views left out: errors under the
    /// final camera, pose standard errors NaN).
    pub views: Vec<ViewReport>,
    /// Standard errors of the camera parameters in [`Camera::params`] order
    /// (0 for fixed parameters), from the covariance `σ² (JᵀJ)⁻¹` at the
    /// solution with `σ² = Σ r² / (2N − p)`.
    pub standard_errors: [f64; N_CAMERA_PARAMS],
    /// Views whose mean error stands out in a first fit to all views (above
    /// twice the median view error, median + 3 robust σ and
    /// [`CalibrationParams::outlier_floor_px`]), 0-based.
    pub outlier_views: Vec<usize>,
    /// Whether the outlier views were left out of the final fit
    /// ([`CalibrationParams::exclude_outlier_views`]).
    pub outliers_excluded: bool,
    /// The distortion model fitted (never `Auto`).
    pub model: DistortionModel,
    /// With [`DistortionModel::Auto`]: the candidates and the choice.
    pub model_choice: Option<ModelChoice>,
    /// Levenberg-Marquardt iterations done.
    pub iterations: usize,
}

/// The linear map from free parameters θ to the 10 camera parameters:
/// `p = p₀ + M θ` (columns of M).
fn parameter_map(
    params: &CalibrationParams,
    model: DistortionModel,
    p0: &[f64; N_CAMERA_PARAMS],
) -> Vec<[f64; N_CAMERA_PARAMS]> {
    let unit = |i: usize| {
        let mut c = [0.0; N_CAMERA_PARAMS];
        c[i] = 1.0;
        c
    };
    let mut cols = Vec::new();
    if params.fix_aspect_ratio {
        let mut c = unit(0);
        c[1] = p0[1] / p0[0];
        cols.push(c);
    } else {
        cols.push(unit(0));
        cols.push(unit(1));
    }
    if !params.fix_principal_point {
        cols.push(unit(2));
        cols.push(unit(3));
    }
    if params.estimate_skew {
        cols.push(unit(4));
    }
    let dist: &[usize] = match model {
        DistortionModel::None | DistortionModel::Auto => &[],
        DistortionModel::K1K2 => &[5, 6],
        DistortionModel::K1K2K3 => &[5, 6, 9],
        DistortionModel::K1K2Tangential => &[5, 6, 7, 8],
        DistortionModel::Full => &[5, 6, 7, 8, 9],
    };
    cols.extend(dist.iter().map(|&i| unit(i)));
    cols
}

struct Normal {
    u: DMatrix<f64>,
    gc: DVector<f64>,
    w: Vec<SMatrix<f64, { N_CAMERA_PARAMS }, 6>>,
    v: Vec<Matrix6<f64>>,
    gp: Vec<Vector6<f64>>,
    cost: f64,
}

fn huber_weight(norm: f64, delta: Option<f64>) -> f64 {
    match delta {
        Some(d) if norm > d => d / norm,
        _ => 1.0,
    }
}

/// Robust cost `Σ ρ(‖r‖)` with `ρ` quadratic (½ r²) or Huber.
fn rho(norm: f64, delta: Option<f64>) -> f64 {
    match delta {
        Some(d) if norm > d => d * (norm - 0.5 * d),
        _ => 0.5 * norm * norm,
    }
}

fn object_point(p: &Point2<f64>) -> Point3<f64> {
    Point3::new(p.x, p.y, 0.0)
}

fn evaluate_cost(camera: &Camera, poses: &[Isometry3<f64>], views: &[PlanarView], huber: Option<f64>) -> Option<f64> {
    let mut cost = 0.0;
    for (pose, view) in poses.iter().zip(views) {
        for (o, obs) in view.object.iter().zip(&view.image) {
            let pix = camera.project(&(pose * object_point(o))).ok()?;
            cost += rho((pix - obs).norm(), huber);
        }
    }
    cost.is_finite().then_some(cost)
}

fn normal_equations(
    camera: &Camera,
    poses: &[Isometry3<f64>],
    views: &[PlanarView],
    m: &DMatrix<f64>,
    huber: Option<f64>,
) -> Result<Normal, CameraError> {
    let k = m.ncols();
    let mut u = DMatrix::<f64>::zeros(k, k);
    let mut gc = DVector::<f64>::zeros(k);
    let mut w_blocks = Vec::with_capacity(views.len());
    let mut v_blocks = Vec::with_capacity(views.len());
    let mut gp = Vec::with_capacity(views.len());
    let mut cost = 0.0;
    // Full-parameter accumulators, reduced by M at the end (M is 10 × k).
    let mut u_full = SMatrix::<f64, N_CAMERA_PARAMS, N_CAMERA_PARAMS>::zeros();
    let mut g_full = SMatrix::<f64, N_CAMERA_PARAMS, 1>::zeros();
    // Per view (in parallel with the `parallel` feature), then added in
    // view order: the same sums either way.
    let pairs: Vec<(&Isometry3<f64>, &PlanarView)> = poses.iter().zip(views).collect();
    let blocks = weldscan_numeric::par::map(&pairs, |&(pose, view)| view_blocks(camera, pose, view, huber));
    for block in blocks {
        let b = block?;
        u_full += b.u;
        g_full += b.g;
        cost += b.cost;
        let mw = m.transpose() * DMatrix::from_column_slice(N_CAMERA_PARAMS, 6, b.w.as_slice());
        w_blocks.push(SMatrix::<f64, N_CAMERA_PARAMS, 6>::from_fn(|i, j| {
            if i < k { mw[(i, j)] } else { 0.0 }
        }));
        v_blocks.push(b.v);
        gp.push(b.gp);
    }
    let uf = DMatrix::from_column_slice(N_CAMERA_PARAMS, N_CAMERA_PARAMS, u_full.as_slice());
    u += m.transpose() * uf * m;
    gc += m.transpose() * DVector::from_column_slice(g_full.as_slice());
    Ok(Normal {
        u,
        gc,
        w: w_blocks,
        v: v_blocks,
        gp,
        cost,
    })
}

/// One view's terms of the normal equations (full camera parameters).
struct ViewBlocks {
    u: SMatrix<f64, N_CAMERA_PARAMS, N_CAMERA_PARAMS>,
    g: SMatrix<f64, N_CAMERA_PARAMS, 1>,
    w: SMatrix<f64, N_CAMERA_PARAMS, 6>,
    v: Matrix6<f64>,
    gp: Vector6<f64>,
    cost: f64,
}

fn view_blocks(
    camera: &Camera,
    pose: &Isometry3<f64>,
    view: &PlanarView,
    huber: Option<f64>,
) -> Result<ViewBlocks, CameraError> {
    let mut b = ViewBlocks {
        u: SMatrix::zeros(),
        g: SMatrix::zeros(),
        w: SMatrix::zeros(),
        v: Matrix6::zeros(),
        gp: Vector6::zeros(),
        cost: 0.0,
    };
    for (o, obs) in view.object.iter().zip(&view.image) {
        let pc = pose * object_point(o);
        let (pix, jx, jc) = camera.project_with_jacobians(&pc)?;
        let r = pix - obs;
        let wt = huber_weight(r.norm(), huber);
        b.cost += rho(r.norm(), huber);
        // Left perturbation: X = exp(δ) R P + t + δt, ∂X/∂δ = −[R P]×.
        let rp = pc.coords - pose.translation.vector;
        let mut jpose = SMatrix::<f64, 3, 6>::zeros();
        jpose.fixed_view_mut::<3, 3>(0, 0).copy_from(&(-hat(&rp)));
        jpose.fixed_view_mut::<3, 3>(0, 3).copy_from(&Matrix3::identity());
        let jp = jx * jpose; // 2 × 6
        b.u += jc.transpose() * jc * wt;
        b.g += jc.transpose() * r * wt;
        b.w += jc.transpose() * jp * wt;
        b.v += jp.transpose() * jp * wt;
        b.gp += jp.transpose() * r * wt;
    }
    Ok(b)
}

/// Solves the damped normal equations by the Schur complement; returns the
/// camera step (k) and the pose steps (6 each).
fn solve_step(n: &Normal, k: usize, lambda: f64) -> Option<(DVector<f64>, Vec<Vector6<f64>>)> {
    let mut s = n.u.clone();
    for i in 0..k {
        s[(i, i)] += lambda * n.u[(i, i)].max(1e-12);
    }
    let mut rhs = -n.gc.clone();
    let mut v_inv = Vec::with_capacity(n.v.len());
    for ((w, v), g) in n.w.iter().zip(&n.v).zip(&n.gp) {
        let mut vd = *v;
        for i in 0..6 {
            vd[(i, i)] += lambda * v[(i, i)].max(1e-12);
        }
        let vi = vd.try_inverse()?;
        let wk = w.rows(0, k);
        let wvi = wk * vi;
        s -= &wvi * wk.transpose();
        rhs += &wvi * g;
        v_inv.push(vi);
    }
    let dc = if k == 0 {
        DVector::zeros(0)
    } else {
        s.cholesky()?.solve(&rhs)
    };
    let dp =
        n.w.iter()
            .zip(&v_inv)
            .zip(&n.gp)
            .map(|((w, vi), g)| {
                let wk = w.rows(0, k);
                let t = -(g + wk.transpose() * &dc);
                vi * Vector6::from_column_slice(t.as_slice())
            })
            .collect();
    Some((dc, dp))
}

fn apply_pose_step(pose: &Isometry3<f64>, d: &Vector6<f64>) -> Isometry3<f64> {
    let dr = exp_so3(&Vector3::new(d[0], d[1], d[2]));
    let r = dr * pose.rotation.to_rotation_matrix();
    Isometry3::from_parts(
        Translation3::from(pose.translation.vector + Vector3::new(d[3], d[4], d[5])),
        quaternion_from_rotation(&r),
    )
}

fn check_views(views: &[PlanarView], min_views: usize) -> Result<(), CameraError> {
    if views.len() < min_views.max(1) {
        return Err(CameraError::TooFewViews {
            got: views.len(),
            need: min_views.max(1),
        });
    }
    for (i, v) in views.iter().enumerate() {
        if v.object.len() != v.image.len() {
            return Err(CameraError::CountMismatch {
                view: i,
                object: v.object.len(),
                image: v.image.len(),
            });
        }
        if v.object.len() < 4 {
            return Err(CameraError::TooFewPoints {
                what: "calibration view",
                got: v.object.len(),
                need: 4,
            });
        }
        if v.object
            .iter()
            .chain(&v.image)
            .any(|p| !(p.x.is_finite() && p.y.is_finite()))
        {
            return Err(CameraError::NonFinite {
                what: "calibration points",
            });
        }
    }
    Ok(())
}

/// Calibrates a camera from views of a planar target (Zhang initialisation
/// with zero distortion, then joint Levenberg-Marquardt refinement; views
/// that stand out left out, and the lens model chosen when
/// [`DistortionModel::Auto`]: see [`refine`]).
///
/// Errors: fewer than `min_views` views (before or after leaving out
/// outliers), mismatched or non-finite points, invalid parameters,
/// degenerate view sets (boards all parallel), failed refinement.
pub fn calibrate(
    views: &[PlanarView],
    image_size: (usize, usize),
    params: &CalibrationParams,
) -> Result<Calibration, CameraError> {
    params.validate()?;
    check_views(views, params.min_views)?;
    let homographies: Vec<Matrix3<f64>> = views
        .iter()
        .map(|v| homography_dlt(&v.object, &v.image))
        .collect::<Result<_, _>>()?;
    let mut intr = zhang_intrinsics(&homographies, image_size, !params.estimate_skew)?;
    if params.fix_principal_point {
        intr.cx = 0.5 * (image_size.0 as f64 - 1.0);
        intr.cy = 0.5 * (image_size.1 as f64 - 1.0);
    }
    let camera0 = Camera::new(intr, Distortion::default(), image_size)?;
    let k = camera0.k_matrix();
    let poses: Vec<Isometry3<f64>> = homographies
        .iter()
        .map(|h| pose_from_homography(h, &k))
        .collect::<Result<_, _>>()?;
    refine(views, camera0, poses, params)
}

/// Levenberg-Marquardt refinement of a camera and view poses from given
/// starting values (the second stage of [`calibrate`]): a first fit to all
/// views (with the richest candidate when the model is `Auto`); with
/// [`CalibrationParams::exclude_outlier_views`], a refit without the
/// views that stand out; with [`DistortionModel::Auto`], the model chosen
/// on the views the richest candidate keeps, by the rule of [`ModelChoice`],
/// and the result that of the chosen model given by hand.
pub fn refine(
    views: &[PlanarView],
    camera0: Camera,
    poses0: Vec<Isometry3<f64>>,
    params: &CalibrationParams,
) -> Result<Calibration, CameraError> {
    params.validate()?;
    check_views(views, params.min_views)?;
    if poses0.len() != views.len() {
        return Err(CameraError::TooFewViews {
            got: poses0.len(),
            need: views.len(),
        });
    }
    // Auto judges the views with the richest candidate: a simpler model's
    // misfit on a lens that needs more would make good views stand out.
    let first_model = match params.distortion {
        DistortionModel::Auto => DistortionModel::AUTO_CANDIDATES[DistortionModel::AUTO_CANDIDATES.len() - 1],
        m => m,
    };
    let poses0_copy = poses0.clone();
    let first = fit(views, camera0, poses0, params, first_model)?;
    let outlier_views = first.outlier_views.clone();
    let excluded = params.exclude_outlier_views && !outlier_views.is_empty();
    let kept: Vec<usize> = (0..views.len())
        .filter(|i| !(excluded && outlier_views.contains(i)))
        .collect();
    if kept.len() < params.min_views.max(1) {
        return Err(CameraError::TooFewViews {
            got: kept.len(),
            need: params.min_views.max(1),
        });
    }
    let kept_views: Vec<PlanarView> = kept.iter().map(|&i| views[i].clone()).collect();
    let kept_poses: Vec<Isometry3<f64>> = kept.iter().map(|&i| first.camera_from_board[i]).collect();
    if params.distortion == DistortionModel::Auto {
        // The choice is made on the views the richest model keeps; the
        // result is then exactly the calibration with the chosen model.
        let choice = choose_model(&kept_views, first.camera, kept_poses, params)?;
        let chosen = CalibrationParams {
            distortion: choice.chosen,
            ..*params
        };
        let mut cal = refine(views, camera0, poses0_copy, &chosen)?;
        cal.model_choice = Some(choice);
        return Ok(cal);
    }
    let mut cal = if excluded {
        fit(&kept_views, first.camera, kept_poses, params, params.distortion)?
    } else {
        first
    };
    if kept.len() < views.len() {
        cal = expand(views, &kept, cal)?;
    }
    cal.outlier_views = outlier_views;
    cal.outliers_excluded = excluded;
    Ok(cal)
}

/// Puts the views left out back into a calibration of the `kept` ones: their
/// poses fitted with the final camera, their errors, NaN pose standard
/// errors.
fn expand(views: &[PlanarView], kept: &[usize], cal: Calibration) -> Result<Calibration, CameraError> {
    let mut poses = Vec::with_capacity(views.len());
    let mut reports = Vec::with_capacity(views.len());
    let mut it = cal.camera_from_board.iter().zip(cal.views);
    for (i, view) in views.iter().enumerate() {
        if kept.contains(&i) {
            let (pose, report) = it.next().ok_or(CameraError::RefinementFailed {
                reason: "fewer fitted views than kept",
            })?;
            poses.push(*pose);
            reports.push(report);
        } else {
            let (pose, _) = planar_target_pose(&cal.camera, view)?;
            let residuals: Vec<Vector2<f64>> = view
                .object
                .iter()
                .zip(&view.image)
                .map(|(o, obs)| cal.camera.project(&(pose * object_point(o))).map(|p| p - obs))
                .collect::<Result<_, _>>()?;
            let n = residuals.len() as f64;
            reports.push(ViewReport {
                mean_error_px: residuals.iter().map(|r| r.norm()).sum::<f64>() / n,
                rms_error_px: (residuals.iter().map(|r| r.norm_squared()).sum::<f64>() / n).sqrt(),
                residuals,
                pose_standard_errors: [f64::NAN; 6],
            });
            poses.push(pose);
        }
    }
    Ok(Calibration {
        camera_from_board: poses,
        views: reports,
        ..cal
    })
}

/// Held-out RMS error of each view under `model`, the camera refitted to
/// the other views from the all-view solution `cal`.
fn held_out_errors(
    views: &[PlanarView],
    cal: &Calibration,
    params: &CalibrationParams,
    model: DistortionModel,
) -> Result<Vec<f64>, CameraError> {
    let others_params = CalibrationParams {
        min_views: params.min_views.saturating_sub(1).max(1),
        ..*params
    };
    // One refit per view, in parallel with the `parallel` feature.
    let indices: Vec<usize> = (0..views.len()).collect();
    weldscan_numeric::par::map(&indices, |&i| {
        let others: Vec<PlanarView> = (0..views.len()).filter(|&j| j != i).map(|j| views[j].clone()).collect();
        let poses: Vec<Isometry3<f64>> = (0..views.len())
            .filter(|&j| j != i)
            .map(|j| cal.camera_from_board[j])
            .collect();
        let camera = fit(&others, cal.camera, poses, &others_params, model)?.camera;
        let (pose, _) = planar_target_pose(&camera, &views[i])?;
        let sq: f64 = views[i]
            .object
            .iter()
            .zip(&views[i].image)
            .map(|(o, obs)| {
                camera
                    .project(&(pose * object_point(o)))
                    .map(|p| (p - obs).norm_squared())
            })
            .sum::<Result<f64, _>>()?;
        Ok((sq / views[i].object.len() as f64).sqrt())
    })
    .into_iter()
    .collect()
}

/// Fits every candidate of `Auto` and keeps one by the rule of
/// [`ModelChoice`].
fn choose_model(
    views: &[PlanarView],
    camera0: Camera,
    poses0: Vec<Isometry3<f64>>,
    params: &CalibrationParams,
) -> Result<ModelChoice, CameraError> {
    if views.len() < 3 {
        return Err(CameraError::TooFewViews {
            got: views.len(),
            need: 3,
        });
    }
    let mut fits = Vec::new();
    for model in DistortionModel::AUTO_CANDIDATES {
        let cal = fit(views, camera0, poses0.clone(), params, model)?;
        let held_out = held_out_errors(views, &cal, params, model)?;
        fits.push((cal, held_out));
    }
    let candidates: Vec<CandidateFit> = fits
        .iter()
        .map(|(cal, held_out)| CandidateFit {
            model: cal.model,
            mean_error_px: cal.mean_error_px,
            rms_error_px: cal.rms_error_px,
            held_out_rms_px: held_out.iter().sum::<f64>() / held_out.len() as f64,
        })
        .collect();
    let mut current = 0;
    let mut reason = ModelReason::SimplestSufficient;
    for richer in 1..fits.len() {
        let d: Vec<f64> = fits[current]
            .1
            .iter()
            .zip(&fits[richer].1)
            .map(|(a, b)| a - b)
            .collect();
        let n = d.len() as f64;
        let mean = d.iter().sum::<f64>() / n;
        let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        let se = (var / n).sqrt();
        if mean > 0.0 && mean > params.auto_z * se {
            reason = ModelReason::HeldOutBetter {
                over: fits[current].0.model,
                gain_px: mean,
                standard_error_px: se,
            };
            current = richer;
        }
    }
    Ok(ModelChoice {
        candidates,
        chosen: fits[current].0.model,
        reason,
    })
}

/// Levenberg-Marquardt with one fixed distortion model.
fn fit(
    views: &[PlanarView],
    camera0: Camera,
    poses0: Vec<Isometry3<f64>>,
    params: &CalibrationParams,
    model: DistortionModel,
) -> Result<Calibration, CameraError> {
    check_views(views, params.min_views)?;
    // Coefficients the model does not estimate stay 0 (see DistortionModel).
    let mut p0 = camera0.params();
    let estimated: Vec<usize> = parameter_map(params, model, &p0)
        .iter()
        .filter_map(|c| c.iter().position(|&x| x == 1.0).filter(|&i| i >= 5))
        .collect();
    for (i, p) in p0.iter_mut().enumerate().skip(5) {
        if !estimated.contains(&i) {
            *p = 0.0;
        }
    }
    let camera0 = camera0.with_params(&p0);
    let cols = parameter_map(params, model, &p0);
    let k = cols.len();
    let m = DMatrix::from_fn(N_CAMERA_PARAMS, k, |i, j| cols[j][i]);
    let mut camera = camera0;
    let mut poses = poses0;
    let huber = params.huber_px;
    let mut damping = Damping::new(1e-3, 1e-12, 12);
    let mut iterations = 0;
    let mut normal = normal_equations(&camera, &poses, views, &m, huber)?;
    while iterations < params.max_iterations {
        iterations += 1;
        let accepted = damping.step(|lambda| {
            let Some((dc, dp)) = solve_step(&normal, k, lambda) else {
                return Trial::Singular;
            };
            let delta = &m * &dc;
            let mut p = camera.params();
            for (pi, d) in p.iter_mut().zip(delta.iter()) {
                *pi += d;
            }
            let trial_cam = camera.with_params(&p);
            if trial_cam.intrinsics.fx <= 0.0 || trial_cam.intrinsics.fy <= 0.0 {
                return Trial::Singular;
            }
            let trial_poses: Vec<Isometry3<f64>> = poses.iter().zip(&dp).map(|(q, d)| apply_pose_step(q, d)).collect();
            match evaluate_cost(&trial_cam, &trial_poses, views, huber) {
                Some(c) if c < normal.cost => Trial::Better((trial_cam, trial_poses, c)),
                _ => Trial::Worse,
            }
        });
        let Some((trial_cam, trial_poses, c)) = accepted else {
            break;
        };
        let rel = (normal.cost - c) / normal.cost.max(1e-300);
        camera = trial_cam;
        poses = trial_poses;
        normal = normal_equations(&camera, &poses, views, &m, huber)?;
        if rel <= 1e-14 {
            break;
        }
    }
    let mut cal = report(views, camera, poses, &normal, &m, iterations, model)?;
    cal.outlier_views = outliers(
        &cal.views.iter().map(|v| v.mean_error_px).collect::<Vec<_>>(),
        params.outlier_floor_px,
    );
    Ok(cal)
}

fn report(
    views: &[PlanarView],
    camera: Camera,
    poses: Vec<Isometry3<f64>>,
    normal: &Normal,
    m: &DMatrix<f64>,
    iterations: usize,
    model: DistortionModel,
) -> Result<Calibration, CameraError> {
    let k = m.ncols();
    let mut per_view = Vec::with_capacity(views.len());
    let (mut sum, mut sum2, mut n) = (0.0, 0.0, 0usize);
    for (pose, view) in poses.iter().zip(views) {
        let residuals: Vec<Vector2<f64>> = view
            .object
            .iter()
            .zip(&view.image)
            .map(|(o, obs)| camera.project(&(pose * object_point(o))).map(|p| p - obs))
            .collect::<Result<_, _>>()?;
        let e: Vec<f64> = residuals.iter().map(|r| r.norm()).collect();
        sum += e.iter().sum::<f64>();
        sum2 += e.iter().map(|x| x * x).sum::<f64>();
        n += e.len();
        per_view.push(ViewReport {
            mean_error_px: e.iter().sum::<f64>() / e.len() as f64,
            rms_error_px: (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt(),
            residuals,
            pose_standard_errors: [0.0; 6],
        });
    }
    // Covariance at the solution (undamped, unweighted by the loss).
    let dof = (2 * n) as f64 - (k + 6 * views.len()) as f64;
    let sigma2 = if dof > 0.0 { sum2 / dof } else { f64::NAN };
    let mut standard_errors = [0.0; N_CAMERA_PARAMS];
    let mut s = normal.u.clone();
    let mut v_inv = Vec::with_capacity(views.len());
    for (w, v) in normal.w.iter().zip(&normal.v) {
        let vi = v.try_inverse().ok_or(CameraError::RefinementFailed {
            reason: "a view's pose block is singular",
        })?;
        let wk = w.rows(0, k);
        s -= &(wk * vi) * wk.transpose();
        v_inv.push(vi);
    }
    let s_inv = s.try_inverse().ok_or(CameraError::RefinementFailed {
        reason: "camera parameters are not determined by these views",
    })?;
    let cov_p = m * &s_inv * m.transpose() * sigma2;
    for (i, se) in standard_errors.iter_mut().enumerate() {
        *se = cov_p[(i, i)].max(0.0).sqrt();
    }
    for ((rep, w), vi) in per_view.iter_mut().zip(&normal.w).zip(&v_inv) {
        let wk = w.rows(0, k);
        let b = wk.transpose() * &s_inv * wk;
        let cov = vi + vi * Matrix6::from_column_slice(b.as_slice()) * vi;
        for i in 0..6 {
            rep.pose_standard_errors[i] = (cov[(i, i)] * sigma2).max(0.0).sqrt();
        }
    }
    Ok(Calibration {
        camera,
        camera_from_board: poses,
        mean_error_px: sum / n as f64,
        rms_error_px: (sum2 / n as f64).sqrt(),
        views: per_view,
        standard_errors,
        outlier_views: Vec::new(),
        outliers_excluded: false,
        model,
        model_choice: None,
        iterations,
    })
}

fn outliers(errors: &[f64], floor_px: f64) -> Vec<usize> {
    let (Some(med), Some(sigma)) = (median(&mut errors.to_vec()), robust_sigma(&mut errors.to_vec())) else {
        return Vec::new();
    };
    errors
        .iter()
        .enumerate()
        .filter(|(_, x)| **x > 2.0 * med && **x > med + 3.0 * sigma && **x > floor_px)
        .map(|(i, _)| i)
        .collect()
}

/// Pose of a planar target seen by a calibrated camera: homography of the
/// undistorted points for a start, then Levenberg-Marquardt on the 6 pose
/// parameters minimising the reprojection error. Returns `camera_from_board`
/// and the mean reprojection error (px).
///
/// ```
/// use nalgebra::{Isometry3, Point2, Point3, Vector3};
/// use weldscan_camera::*;
/// let cam = Camera::new(Intrinsics { fx: 3000.0, fy: 3000.0, cx: 1024.0, cy: 544.0, skew: 0.0 },
///     Distortion { k1: -0.05, k2: 0.3, ..Default::default() }, (2048, 1088))?;
/// let truth = Isometry3::new(Vector3::new(-80.0, -40.0, 550.0), Vector3::new(0.3, -0.2, 0.1));
/// let object: Vec<Point2<f64>> = (0..60).map(|i| Point2::new((i % 10) as f64 * 20.0, (i / 10) as f64 * 20.0)).collect();
/// let image = object.iter().map(|p| cam.project(&(truth * Point3::new(p.x, p.y, 0.0)))).collect::<Result<_, _>>()?;
/// let (pose, err) = planar_target_pose(&cam, &PlanarView { object, image })?;
/// assert!((pose.translation.vector - truth.translation.vector).norm() < 1e-6 && err < 1e-6);
/// # Ok::<(), CameraError>(())
/// ```
pub fn planar_target_pose(camera: &Camera, view: &PlanarView) -> Result<(Isometry3<f64>, f64), CameraError> {
    check_views(std::slice::from_ref(view), 1)?;
    let normalized: Vec<Point2<f64>> = view
        .image
        .iter()
        .map(|p| camera.undistort_normalized(p).map(Point2::from))
        .collect::<Result<_, _>>()?;
    let h = homography_dlt(&view.object, &normalized)?;
    let mut poses = vec![pose_from_homography(&h, &Matrix3::identity())?];
    let views = std::slice::from_ref(view);
    let m = DMatrix::<f64>::zeros(N_CAMERA_PARAMS, 0);
    let mut normal = normal_equations(camera, &poses, views, &m, None)?;
    let mut damping = Damping::new(1e-3, 1e-12, 12);
    for _ in 0..50 {
        let accepted = damping.step(|lambda| {
            let Some((_, dp)) = solve_step(&normal, 0, lambda) else {
                return Trial::Singular;
            };
            let trial = vec![apply_pose_step(&poses[0], &dp[0])];
            match evaluate_cost(camera, &trial, views, None) {
                Some(c) if c < normal.cost => Trial::Better((trial, c)),
                _ => Trial::Worse,
            }
        });
        let Some((trial, c)) = accepted else {
            break;
        };
        let improved = (normal.cost - c) > 1e-15 * normal.cost;
        poses = trial;
        normal = normal_equations(camera, &poses, views, &m, None)?;
        if !improved {
            break;
        }
    }
    let pose = poses[0];
    let mut total = 0.0;
    for (o, obs) in view.object.iter().zip(&view.image) {
        total += (camera.project(&(pose * object_point(o)))? - obs).norm();
    }
    Ok((pose, total / view.object.len() as f64))
}
