//! Camera → laser plane → hand-eye on a session's board views.

use std::path::Path;

use nalgebra::{Isometry3, Point2};
use serde::{Deserialize, Serialize};
use serde_json::json;
use weldscan_camera::{CalibrationParams, DetectParams, DistortionModel, GrayImage, PlanarView, calibrate};
use weldscan_handeye::{HandEye, HandEyeParams, board_half_turn, calibrate_hand_eye};
use weldscan_laser::{LaserSensor, LaserView, PlaneCalibration, PlaneCalibrationParams, calibrate_plane};
use weldscan_profile::{ProfileExtractor, ProfileParams};

use super::{BoardSpec, Session, extract_stripe, load_gray};
use crate::Error;
use crate::pipeline::Calibration;
use crate::recording::{LengthUnit, RobotPoseRecord, read_stripe_csv_with_origin};

/// The lens model the camera calibration fits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LensModel {
    /// Radial `k1, k2`.
    K1k2,
    /// `k1, k2, p1, p2, k3`.
    Full,
    /// Chosen by the data (see [`ModelChoice`]).
    #[default]
    Auto,
}

impl LensModel {
    /// The name in flags and manifests.
    pub fn name(self) -> &'static str {
        match self {
            Self::K1k2 => "k1k2",
            Self::Full => "full",
            Self::Auto => "auto",
        }
    }
}

impl std::str::FromStr for LensModel {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "k1k2" => Ok(Self::K1k2),
            "full" => Ok(Self::Full),
            "auto" => Ok(Self::Auto),
            other => Err(format!("unknown lens model {other:?} (k1k2, full or auto)")),
        }
    }
}

/// Which distortion model the calibration used, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelChoice {
    /// What was asked for.
    pub requested: LensModel,
    /// What was fitted.
    pub chosen: DistortionModel,
    /// Why.
    pub reason: String,
}

/// Plausibility gate on flange translations: the median distance of the
/// flange from the robot base origin, read in the declared unit, must lie
/// in `[min_flange_distance_mm, max_flange_distance_mm]`; outside, the
/// declared unit is taken as wrong (a millimetre file read as metres lies
/// 1000 times too far, a metre file read as millimetres within a few mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlausibilityParams {
    /// Smallest plausible median flange distance (mm, > 0; default 50:
    /// no arm holds its flange closer to its base origin).
    pub min_flange_distance_mm: f64,
    /// Largest (mm, > min; default 50 000: larger than any arm's reach
    /// plus a track).
    pub max_flange_distance_mm: f64,
}

impl Default for PlausibilityParams {
    fn default() -> Self {
        Self {
            min_flange_distance_mm: 50.0,
            max_flange_distance_mm: 50_000.0,
        }
    }
}

impl PlausibilityParams {
    /// Errors unless `0 < min < max`, both finite.
    pub fn validate(&self) -> Result<(), Error> {
        let (a, b) = (self.min_flange_distance_mm, self.max_flange_distance_mm);
        if !(a.is_finite() && b.is_finite() && a > 0.0 && b > a) {
            return Err(Error::InvalidSetting {
                name: "flange distance range",
                value: format!("{a}..{b}"),
                reason: "0 < min < max, finite (mm)",
            });
        }
        Ok(())
    }

    /// Checks the poses read from `file` in `unit`.
    pub fn check(&self, file: &Path, unit: LengthUnit, poses: &[RobotPoseRecord]) -> Result<(), Error> {
        self.validate()?;
        let mut d: Vec<f64> = poses
            .iter()
            .map(|p| p.base_from_flange.translation.vector.norm())
            .collect();
        let Some(median_mm) = weldscan_geometry::median(&mut d) else {
            return Ok(());
        };
        let (lo, hi) = (self.min_flange_distance_mm, self.max_flange_distance_mm);
        if (lo..=hi).contains(&median_mm) {
            return Ok(());
        }
        let likely = if median_mm > hi {
            LengthUnit::Millimetres
        } else {
            LengthUnit::Metres
        };
        Err(Error::ImplausibleUnits {
            file: file.to_path_buf(),
            declared: unit.name(),
            likely: likely.name(),
            flag: "--robot-units",
            median_mm,
            min_mm: lo,
            max_mm: hi,
        })
    }
}

/// Settings of [`calibrate_session`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CalibrateParams {
    /// Camera calibration settings; `distortion` is set by the session's
    /// lens model (`auto`: the camera crate's held-out-view rule, see
    /// [`weldscan_camera::ModelChoice`]).
    pub camera: CalibrationParams,
    /// Hand-eye settings; `board_turn` is set from the board when `None`
    /// and the board looks the same turned by 180°.
    pub hand_eye: HandEyeParams,
    /// Laser-plane settings; `None`: [`PlaneCalibrationParams::for_checkerboard`] of the board.
    pub plane: Option<PlaneCalibrationParams>,
    /// Flange-translation gate.
    pub plausibility: PlausibilityParams,
}

/// One board view in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewData {
    /// Its number.
    pub id: usize,
    /// 8-bit grey pixels, row-major.
    pub image: Vec<u8>,
    /// Image width (px).
    pub width: usize,
    /// Image height (px).
    pub height: usize,
    /// Stripe pixels (0-based rows); `None`: extracted from the image.
    pub stripe: Option<Vec<Point2<f64>>>,
    /// Flange pose (mm).
    pub base_from_flange: Isometry3<f64>,
}

/// What happened to one view in the camera calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewOutcome {
    /// The view's number.
    pub id: usize,
    /// `None` when the board was found; else why the view was left out.
    pub left_out: Option<String>,
    /// Corners used (not suspect).
    pub corners: usize,
}

/// The outcome of [`calibrate_session`]: the calibration and each step's
/// full report.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionCalibration {
    /// Camera, laser plane, hand-eye.
    pub calibration: Calibration,
    /// The lens model used and why.
    pub model: ModelChoice,
    /// Per input view: board found or why not.
    pub views: Vec<ViewOutcome>,
    /// Numbers of the views with a board, in the order of the camera, laser
    /// and hand-eye reports' views.
    pub used_ids: Vec<usize>,
    /// The camera calibration.
    pub camera: weldscan_camera::Calibration,
    /// The laser-plane calibration.
    pub laser: PlaneCalibration,
    /// The hand-eye calibration.
    pub hand_eye: HandEye,
}

impl SessionCalibration {
    /// The figures of `scan_groove --json`'s `calibration` block.
    pub fn figures(&self) -> serde_json::Value {
        let cam = &self.camera;
        let i = cam.camera.intrinsics;
        let he = &self.hand_eye;
        let used: Vec<usize> = (0..he.views.len()).filter(|&k| he.views[k].used).collect();
        let dev = used.iter().map(|&k| he.views[k].board_origin_deviation_mm).sum::<f64>() / used.len().max(1) as f64;
        let t = he.flange_from_camera.translation.vector;
        let n = self.laser.plane.normal;
        json!({
            "camera": {"fx": i.fx, "fy": i.fy, "cx": i.cx, "cy": i.cy, "distortion": cam.camera.distortion.to_array(),
                       "mean_reprojection_error_px": cam.mean_error_px, "views": self.used_ids.len(),
                       "image_size": [cam.camera.image_size.0, cam.camera.image_size.1],
                       "model": self.model.chosen.to_string(), "model_requested": self.model.requested.name(),
                       "model_reason": self.model.reason,
                       "views_left_out": self.views.iter().filter_map(|v| v.left_out.as_ref().map(|r| json!({"view": v.id, "reason": r}))).collect::<Vec<_>>()},
            "laser_plane": {"normal": [n.x, n.y, n.z], "distance_mm": self.laser.plane.distance,
                            "mean_abs_residual_mm": self.laser.inlier_stats.mean_abs,
                            "views_used": self.laser.views.iter().zip(&self.used_ids).filter(|(v, _)| v.used).map(|(_, id)| *id).collect::<Vec<_>>(),
                            "views_left_out": self.laser.views.iter().zip(&self.used_ids).filter(|(v, _)| !v.used)
                                .map(|(v, id)| json!({"view": id, "reason": format!("{} points on the board and the stripe line, too few", v.points)})).collect::<Vec<_>>()},
            "hand_eye": {"translation_mm": [t.x, t.y, t.z],
                         "views_used": used.iter().map(|&k| self.used_ids[k]).collect::<Vec<_>>(),
                         "views_left_out": (0..he.views.len()).filter(|&k| !he.views[k].used)
                             .map(|k| json!({"view": self.used_ids[k], "reason": he.views[k].reason.as_ref().map(ToString::to_string)})).collect::<Vec<_>>(),
                         "mean_board_origin_deviation_mm": dev},
        })
    }
}

/// Calibrates camera, laser plane and hand-eye from a session's board
/// views (files paired by number; see [`Session::calibration_views`]).
pub fn calibrate_session(session: &Session, params: &CalibrateParams) -> Result<SessionCalibration, Error> {
    let board = session.board()?;
    let files = session.calibration_views(&params.plausibility)?;
    let origin = session.calibration_row_origin();
    let mut views = Vec::with_capacity(files.len());
    let mut size: Option<((usize, usize), &Path)> = None;
    for f in &files {
        let (image, width, height) = load_gray(&f.image)?;
        match size {
            Some((s, first)) if s != (width, height) => {
                return Err(Error::ImageSizeMismatch {
                    file: first.to_path_buf(),
                    camera: s,
                    image_file: f.image.clone(),
                    image: (width, height),
                });
            }
            _ => size = Some(((width, height), &f.image)),
        }
        let stripe = match &f.stripe {
            Some(p) => Some(read_stripe_csv_with_origin(p, origin)?),
            None => None,
        };
        views.push(ViewData {
            id: f.id,
            image,
            width,
            height,
            stripe,
            base_from_flange: f.base_from_flange,
        });
    }
    calibrate_views(&board, &views, session.model, &session.extraction()?, params)
}

/// The camera crate's distortion model of a lens-model choice.
fn distortion_model(model: LensModel) -> DistortionModel {
    match model {
        LensModel::K1k2 => DistortionModel::K1K2,
        LensModel::Full => DistortionModel::Full,
        LensModel::Auto => DistortionModel::Auto,
    }
}

/// [`calibrate_session`] on views in memory: detects the board in each
/// image (views without a board are left out and named), calibrates the
/// camera with `model`, the laser plane from the views' stripes (extracted
/// with `extraction` where a view has none) and the hand-eye.
pub fn calibrate_views(
    board: &BoardSpec,
    views: &[ViewData],
    model: LensModel,
    extraction: &ProfileParams,
    params: &CalibrateParams,
) -> Result<SessionCalibration, Error> {
    board.validate()?;
    params.plausibility.validate()?;
    let Some(first) = views.first() else {
        return Err(weldscan_camera::CameraError::TooFewViews { got: 0, need: 3 }.into());
    };
    let size = (first.width, first.height);
    let detect = DetectParams::new(board.cols, board.rows);
    if let Some(v) = views.iter().find(|v| (v.width, v.height) != size) {
        return Err(Error::InvalidSetting {
            name: "image size",
            value: format!("{}x{} (view {})", v.width, v.height, v.id),
            reason: "all calibration images of a session have one size",
        });
    }
    // Detection view by view on all cores (`weldscan_numeric::par`); the
    // results keep the views' order, so the answer does not depend on the
    // number of threads.
    let found = weldscan_numeric::par::map(views, |v| {
        GrayImage::new(&v.image, v.width, v.height, v.width)
            .map(|gray| weldscan_camera::detect_checkerboard(&gray, &detect))
    });
    let mut planar = Vec::new();
    let mut outcomes = Vec::new();
    let mut used = Vec::new();
    for (v, found) in views.iter().zip(found) {
        match found? {
            Ok(b) => {
                let (object, image) = b.usable(board.square_mm);
                outcomes.push(ViewOutcome {
                    id: v.id,
                    left_out: None,
                    corners: object.len(),
                });
                planar.push(PlanarView { object, image });
                used.push(v);
            }
            Err(e) => outcomes.push(ViewOutcome {
                id: v.id,
                left_out: Some(format!("no board: {e}")),
                corners: 0,
            }),
        }
    }
    let cam_params = CalibrationParams {
        distortion: distortion_model(model),
        ..params.camera
    };
    let cam = calibrate(&planar, size, &cam_params)?;
    let choice = ModelChoice {
        requested: model,
        chosen: cam.model,
        reason: cam
            .model_choice
            .as_ref()
            .map_or_else(|| "requested".to_string(), |c| format!("auto: {}", c.reason)),
    };
    let mut extractor = ProfileExtractor::new(*extraction)?;
    let mut laser_views = Vec::with_capacity(used.len());
    for (v, pose) in used.iter().zip(&cam.camera_from_board) {
        let stripe = match &v.stripe {
            Some(s) => s.clone(),
            None => extract_stripe(&v.image, v.width, v.height, &mut extractor)?,
        };
        laser_views.push(LaserView {
            camera_from_board: *pose,
            stripe,
        });
    }
    let plane_params = params
        .plane
        .unwrap_or_else(|| PlaneCalibrationParams::for_checkerboard(board.cols, board.rows, board.square_mm));
    let laser = calibrate_plane(&cam.camera, &laser_views, &plane_params)?;
    // Both square counts odd or both even: the board looks the same turned.
    let ambiguous = (board.cols + 1) % 2 == (board.rows + 1) % 2;
    let he_params = HandEyeParams {
        board_turn: params
            .hand_eye
            .board_turn
            .or_else(|| ambiguous.then(|| board_half_turn(board.cols, board.rows, board.square_mm))),
        ..params.hand_eye
    };
    let flange: Vec<Isometry3<f64>> = used.iter().map(|v| v.base_from_flange).collect();
    let hand_eye = calibrate_hand_eye(&flange, &cam.camera_from_board, &he_params, None)?;
    Ok(SessionCalibration {
        calibration: Calibration {
            sensor: LaserSensor::new(cam.camera, laser.plane),
            flange_from_camera: hand_eye.flange_from_camera,
        },
        model: choice,
        views: outcomes,
        used_ids: used.iter().map(|v| v.id).collect(),
        camera: cam,
        laser,
        hand_eye,
    })
}
