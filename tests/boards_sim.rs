//! Checkerboards as they come, on rendered calibration sessions with exact
//! truth: boards of both parities, square sizes 15–30 mm, the laser line
//! across the board, blur 0.7–2 px, noise 1–3 DN; orientation, corners
//! under the stripe, images that hold no board (or another board), the
//! camera calibration of a 15-view session, the lens model chosen by the
//! data and the hand-eye calibration with corrupted robot poses.
//!
//! The long sweeps are `#[ignore]`d:
//! `cargo test --release --test main boards_sim_sweep -- --ignored --nocapture`
//! (about 30 s per 15-view session on 2 busy cores) and
//! `cargo test --release --test main boards_sim_recording_like_sweep -- --ignored --nocapture`;
//! `boards_sim_pp_diagnosis` compares the principal point's error with
//! what independent corner noise of the measured size gives.

use std::sync::OnceLock;

use nalgebra::{Isometry3, Point2, Vector3};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan::board_stripe::{BoardStripeParams, find_board_stripe};
use weldscan::camera::{
    Calibration, CalibrationParams, Camera, Checkerboard, CornerFlaw, DetectError, DetectParams, Distortion,
    DistortionModel, Exclusion, GrayImage, PlanarView, calibrate, detect_checkerboard, detect_checkerboard_excluding,
};
use weldscan::handeye::{HandEyeParams, board_half_turn, calibrate_hand_eye};
use weldscan::sim::{
    BoardParams, BoardTarget, CalibrationSession, CalibrationView, Decoy, Rig, SessionParams, ViewSpread,
    calibration_session, render_decoy,
};

/// Boards of the issue: inner corners (cols, rows).
const BOARDS: [(usize, usize); 5] = [(9, 6), (8, 5), (7, 4), (10, 6), (11, 8)];

/// A session of `count` views of a `cols × rows` board; square size, blur
/// and noise drawn from `seed` in the ranges unless given.
fn session(
    rig: &Rig,
    cols: usize,
    rows: usize,
    count: usize,
    seed: u64,
    look: Option<(f64, f64, f64)>,
) -> CalibrationSession {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ 0xb0a4d);
    let (square_mm, blur_px, noise) = look.unwrap_or((
        rng.random_range(15.0..30.0),
        rng.random_range(0.7..2.0),
        rng.random_range(1.0..3.0),
    ));
    let target = BoardTarget {
        cols,
        rows,
        square_mm,
        margin_mm: square_mm,
    };
    // Keep the board about as large in the image as the recording's. The
    // rig's laser line leaves the image nearer than about 490 mm: from
    // 520 mm on every view has the line on the board, nearer none needs it.
    let extent = (cols.max(rows) + 1) as f64 * square_mm;
    let distance_mm = (600.0 * extent / 220.0).clamp(400.0, 900.0);
    let params = SessionParams {
        count,
        seed,
        board: BoardParams {
            blur_px,
            noise,
            supersample: std::env::var("DIAG_SS")
                .map(|s| s.parse().unwrap())
                .unwrap_or(BoardParams::default().supersample),
            ..Default::default()
        },
        distance_mm,
        spread: ViewSpread {
            stripe_inset: ViewSpread::default().stripe_inset.filter(|_| distance_mm >= 520.0),
            ..Default::default()
        },
        ..Default::default()
    };
    calibration_session(rig, &target, &params).unwrap()
}

/// The view's stripe as its stripe file would give it: the true rows, a
/// band of ±3σ of the stripe's width.
fn stripe_of(view: &CalibrationView) -> Exclusion {
    let sigma = view.stripe.iter().flatten().map(|c| c.sigma_px).fold(0.0, f64::max);
    Exclusion {
        points: view
            .stripe
            .iter()
            .enumerate()
            .filter_map(|(u, c)| c.map(|c| Point2::new(u as f64, c.row)))
            .collect(),
        half_width_px: 3.0 * sigma,
    }
}

/// Per view: the detection (with the stripe excluded), whether its ordering
/// is the truth's, and the largest error of a kept corner (px).
struct Found {
    board: Checkerboard,
    direct: bool,
    worst_kept_px: f64,
}

fn detect(s: &CalibrationSession, view: &CalibrationView) -> Result<Found, DetectError> {
    detect_with(s, view, |_| {})
}

fn detect_with(
    s: &CalibrationSession,
    view: &CalibrationView,
    adjust: impl Fn(&mut DetectParams),
) -> Result<Found, DetectError> {
    let (w, h) = s.rig.camera.image_size;
    let gray = GrayImage::new(&view.image, w, h, w).unwrap();
    let mut params = DetectParams::new(s.target.cols, s.target.rows);
    adjust(&mut params);
    let board = detect_checkerboard_excluding(&gray, &params, Some(&stripe_of(view)))?;
    let mean = |c: &[Point2<f64>]| c.iter().zip(&view.corners).map(|(a, b)| (a - b).norm()).sum::<f64>();
    let direct = mean(&board.corners) <= mean(&board.turned_180());
    let corners = if direct {
        board.corners.clone()
    } else {
        board.turned_180()
    };
    let flaws: Vec<_> = if direct {
        board.flaws.clone()
    } else {
        board.flaws.iter().rev().copied().collect()
    };
    let worst_kept_px = corners
        .iter()
        .zip(&view.corners)
        .zip(&flaws)
        .filter(|(_, f)| f.is_none())
        .map(|((a, b), _)| (a - b).norm())
        .fold(0.0, f64::max);
    Ok(Found {
        board,
        direct,
        worst_kept_px,
    })
}

/// Planar views in the truth's ordering (the hand-eye resolves the turn of
/// symmetric boards itself; here we only need the camera).
fn planar_views(s: &CalibrationSession, found: &[Found]) -> Vec<PlanarView> {
    found
        .iter()
        .map(|f| {
            let (object, image) = f.board.usable(s.target.square_mm);
            if f.direct || !f.board.ambiguous_180 {
                PlanarView { object, image }
            } else {
                // Board points of the turned ordering: p → (W − x, H − y).
                let (wmm, hmm) = (
                    (s.target.cols - 1) as f64 * s.target.square_mm,
                    (s.target.rows - 1) as f64 * s.target.square_mm,
                );
                PlanarView {
                    object: object.iter().map(|p| Point2::new(wmm - p.x, hmm - p.y)).collect(),
                    image,
                }
            }
        })
        .collect()
}

/// Relative fx error (%) and principal-point error (px) of a calibration.
fn camera_errors(truth: &Camera, cal: &Calibration) -> (f64, f64) {
    let (t, e) = (truth.intrinsics, cal.camera.intrinsics);
    (
        100.0 * (e.fx / t.fx - 1.0).abs(),
        ((e.cx - t.cx).powi(2) + (e.cy - t.cy).powi(2)).sqrt(),
    )
}

/// The 15-view 9 × 6 session shot like the recording (20 mm squares, 0.7 px
/// blur, 1.5 DN noise), shared by the tests below.
fn recording_like() -> &'static (CalibrationSession, Vec<Found>) {
    static CELL: OnceLock<(CalibrationSession, Vec<Found>)> = OnceLock::new();
    CELL.get_or_init(|| {
        let s = session(&Rig::rig_2019(), 9, 6, 15, 3, Some((20.0, 0.7, 1.5)));
        let found = s.views.iter().map(|v| detect(&s, v).unwrap()).collect();
        (s, found)
    })
}

#[test]
fn boards_of_both_parities_are_found_oriented_and_clean() {
    let rig = Rig::rig_2019();
    for (k, &(cols, rows)) in BOARDS.iter().enumerate() {
        let s = session(&rig, cols, rows, 3, 100 + k as u64, None);
        for (i, v) in s.views.iter().enumerate() {
            let f = detect(&s, v).unwrap_or_else(|e| panic!("{cols}x{rows} view {i}: {e}"));
            let symmetric = (cols + rows).is_multiple_of(2);
            assert_eq!(f.board.ambiguous_180, symmetric, "{cols}x{rows}");
            assert!(symmetric || f.direct, "{cols}x{rows} view {i} turned by 180°");
            eprintln!(
                "{cols}x{rows} {:.1} mm view {i}: worst kept corner {:.3} px, left out {:?}",
                s.target.square_mm,
                f.worst_kept_px,
                f.board
                    .left_out()
                    .iter()
                    .map(|(k, f)| format!("{k}: {f}"))
                    .collect::<Vec<_>>()
            );
            assert!(
                f.worst_kept_px <= 0.25,
                "{cols}x{rows} view {i}: {} px",
                f.worst_kept_px
            );
        }
    }
}

/// The laser line found in the board images (as `calibrate_camera` does
/// without stripe files) against the rendered truth: every found point
/// within 2.5 px of the true stripe (the band is 5 px wide each side),
/// every corner the true stripe's band (±3σ) reaches also left out, and no
/// kept corner more than 0.25 px from the truth.
#[test]
fn the_stripe_found_in_board_images_follows_the_truth() {
    let (s, found) = recording_like();
    let (w, h) = s.rig.camera.image_size;
    let (mut worst_row, mut missed, mut worst_kept) = (0.0f64, 0usize, 0.0f64);
    for (v, f) in s.views.iter().zip(found).take(6) {
        let stripe = find_board_stripe(&v.image, w, h, &BoardStripeParams::default()).unwrap();
        for p in &stripe.points {
            let truth = v.stripe[p.x as usize].map(|t| t.row);
            worst_row = worst_row.max(truth.map_or(f64::INFINITY, |t| (t - p.y).abs()));
        }
        let gray = GrayImage::new(&v.image, w, h, w).unwrap();
        let board = detect_checkerboard_excluding(&gray, &DetectParams::new(9, 6), Some(&stripe)).unwrap();
        let worst = board
            .corners
            .iter()
            .zip(&v.corners)
            .zip(&board.flaws)
            .filter(|(_, f)| f.is_none())
            .map(|((a, b), _)| (a - b).norm())
            .fold(0.0, f64::max);
        worst_kept = worst_kept.max(worst);
        // Both detections of the same image share the corner order.
        missed += f
            .board
            .flaws
            .iter()
            .zip(&board.flaws)
            .filter(|(t, b)| matches!(t, Some(CornerFlaw::UnderStripe { .. })) && b.is_none())
            .count();
        eprintln!(
            "found stripe: {} columns, half-width {:.1} px, {} corners left out (true stripe: {})",
            stripe.points.len(),
            stripe.half_width_px,
            board.left_out().len(),
            f.board.left_out().len()
        );
    }
    eprintln!(
        "found stripes: worst row error {worst_row:.3} px, {missed} corners under the true stripe kept, worst kept corner {worst_kept:.3} px"
    );
    assert!(worst_row <= 2.5, "{worst_row} px");
    assert_eq!(missed, 0);
    assert!(worst_kept <= 0.25, "{worst_kept} px");
}

#[test]
fn fifteen_views_like_the_recording_calibrate_within_the_targets() {
    let (s, found) = recording_like();
    assert!(found.iter().all(|f| f.direct), "orientation");
    let worst = found.iter().map(|f| f.worst_kept_px).fold(0.0, f64::max);
    let views = planar_views(s, found);
    let cal = calibrate(&views, s.rig.camera.image_size, &CalibrationParams::default()).unwrap();
    let (fx_pct, pp_px) = camera_errors(&s.rig.camera, &cal);
    eprintln!(
        "9x6, 15 views: worst kept corner {worst:.3} px, {} corners left out; fx off by {fx_pct:.4} %, principal point by {pp_px:.3} px",
        found.iter().map(|f| f.board.left_out().len()).sum::<usize>()
    );
    assert!(worst <= 0.25, "{worst} px");
    assert!(fx_pct <= 0.035, "fx {fx_pct} %");
    assert!(pp_px <= 0.35, "principal point {pp_px} px");
}

#[test]
fn hand_eye_names_exactly_the_three_corrupted_robot_poses() {
    let (s, found) = recording_like();
    let views = planar_views(s, found);
    let cal = calibrate(&views, s.rig.camera.image_size, &CalibrationParams::default()).unwrap();
    let corrupted = [2usize, 7, 11];
    let a: Vec<Isometry3<f64>> = s
        .views
        .iter()
        .enumerate()
        .map(|(i, v)| {
            if corrupted.contains(&i) {
                // 3 mm and 1° off: a robot pose mis-recorded.
                Isometry3::new(Vector3::new(3.0, -2.0, 1.5), Vector3::new(0.0, 0.017, 0.0)) * v.base_from_flange
            } else {
                v.base_from_flange
            }
        })
        .collect();
    // The board is asymmetric: no turn search.
    assert!(found.iter().all(|f| !f.board.ambiguous_180));
    let he = calibrate_hand_eye(&a, &cal.camera_from_board, &HandEyeParams::default(), None).unwrap();
    let left_out: Vec<usize> = (0..a.len()).filter(|&i| !he.views[i].used).collect();
    eprintln!("hand-eye: views left out {left_out:?}");
    assert_eq!(left_out, corrupted);
    let _ = board_half_turn; // symmetric boards would pass Some(board_half_turn(..))
}

#[test]
fn the_lens_model_is_chosen_by_the_data() {
    let (s, found) = recording_like();
    let views = planar_views(s, found);
    let auto = CalibrationParams {
        distortion: DistortionModel::Auto,
        ..Default::default()
    };
    let cal = calibrate(&views, s.rig.camera.image_size, &auto).unwrap();
    let choice = cal.model_choice.clone().unwrap();
    eprintln!(
        "k1k2 lens: chose {} ({}); {:?}",
        choice.chosen, choice.reason, choice.candidates
    );
    assert_eq!(cal.model, DistortionModel::K1K2);
    let hand = calibrate(&views, s.rig.camera.image_size, &CalibrationParams::default()).unwrap();
    assert!(camera_errors(&s.rig.camera, &cal).1 <= camera_errors(&s.rig.camera, &hand).1 + 1e-6);

    // A lens with tangential and k3 terms.
    let mut rig = Rig::rig_2019();
    rig.camera.distortion = Distortion {
        k1: -0.12,
        k2: 0.25,
        p1: 1.5e-3,
        p2: -1.0e-3,
        k3: 0.4,
    };
    let s = session(&rig, 9, 6, 10, 21, Some((20.0, 1.0, 2.0)));
    let found: Vec<Found> = s.views.iter().map(|v| detect(&s, v).unwrap()).collect();
    let views = planar_views(&s, &found);
    let cal = calibrate(&views, s.rig.camera.image_size, &auto).unwrap();
    let full = calibrate(
        &views,
        s.rig.camera.image_size,
        &CalibrationParams {
            distortion: DistortionModel::Full,
            ..Default::default()
        },
    )
    .unwrap();
    let choice = cal.model_choice.clone().unwrap();
    eprintln!(
        "full lens: chose {} ({}); {:?}",
        choice.chosen, choice.reason, choice.candidates
    );
    assert_eq!(cal.model, DistortionModel::Full);
    assert!(camera_errors(&s.rig.camera, &cal).1 <= camera_errors(&s.rig.camera, &full).1 + 1e-6);
}

#[test]
fn images_without_the_board_are_rejected_with_a_reason() {
    let (s, _) = recording_like();
    let (w, h) = s.rig.camera.image_size;
    let params = BoardParams::default();
    for (name, decoy) in [
        ("blank", Decoy::Blank),
        ("noise", Decoy::BlurredNoise { blob_px: 4.0 }),
        ("coarse noise", Decoy::BlurredNoise { blob_px: 12.0 }),
    ] {
        let img = render_decoy(w, h, decoy, &params).unwrap();
        let gray = GrayImage::new(&img, w, h, w).unwrap();
        let e = detect_checkerboard(&gray, &DetectParams::new(9, 6)).unwrap_err();
        eprintln!("{name}: {e}");
    }
    // The 9 × 6 board's images searched for other boards.
    let view = &s.views[0];
    let gray = GrayImage::new(&view.image, w, h, w).unwrap();
    for (cols, rows) in [(8, 5), (3, 3), (2, 2), (8, 6), (10, 6)] {
        let e = detect_checkerboard(&gray, &DetectParams::new(cols, rows)).unwrap_err();
        eprintln!("9x6 image as {cols}x{rows}: {e}");
        assert!(
            matches!(
                e,
                DetectError::Rejected(_) | DetectError::Ambiguous { .. } | DetectError::NotFound { .. }
            ),
            "{e}"
        );
    }
}

/// Median and 95th percentile (nearest rank).
pub(crate) fn median_p95(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let p95 = v[((0.95 * n as f64).ceil() as usize).clamp(1, n) - 1];
    (0.5 * (v[(n - 1) / 2] + v[n / 2]), p95)
}

/// The sweep: 15-view sessions of random boards, looks and lenses.
fn sweep(seeds: std::ops::Range<u64>, label: &str) {
    let (mut fx, mut pp, mut worst) = (Vec::new(), Vec::new(), Vec::new());
    let (mut turned, mut views, mut wrong_model) = (0usize, 0usize, 0usize);
    for seed in seeds.clone() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let (cols, rows) = BOARDS[rng.random_range(0..BOARDS.len())];
        // Half the seeds: a lens with tangential and k3 terms.
        let full_lens = !seed.is_multiple_of(2);
        let mut rig = Rig::rig_2019();
        if full_lens {
            rig.camera.distortion = Distortion {
                k1: rng.random_range(-0.2..-0.05),
                k2: rng.random_range(0.1..0.4),
                p1: rng.random_range(0.8e-3..2e-3) * if rng.random::<bool>() { 1.0 } else { -1.0 },
                p2: rng.random_range(0.8e-3..2e-3) * if rng.random::<bool>() { 1.0 } else { -1.0 },
                k3: rng.random_range(0.2..0.6),
            };
        }
        let s = session(&rig, cols, rows, 15, seed, None);
        let found: Vec<Found> = s
            .views
            .iter()
            .enumerate()
            .map(|(i, v)| detect(&s, v).unwrap_or_else(|e| panic!("seed {seed} {cols}x{rows} view {i}: {e}")))
            .collect();
        let asymmetric = !(cols + rows).is_multiple_of(2);
        views += found.len();
        turned += found.iter().filter(|f| asymmetric && !f.direct).count();
        worst.extend(found.iter().map(|f| f.worst_kept_px));
        let planar = planar_views(&s, &found);
        let cal = calibrate(
            &planar,
            s.rig.camera.image_size,
            &CalibrationParams {
                distortion: DistortionModel::Auto,
                ..Default::default()
            },
        )
        .unwrap();
        let right = if full_lens {
            DistortionModel::Full
        } else {
            DistortionModel::K1K2
        };
        wrong_model += usize::from(cal.model != right);
        let (f, p) = camera_errors(&s.rig.camera, &cal);
        eprintln!(
            "{label} seed {seed}: {cols}x{rows} {:.1} mm, {} lens -> {}; fx {f:.4} %, principal point {p:.3} px, worst kept corner {:.3} px",
            s.target.square_mm,
            right,
            cal.model,
            found.iter().map(|f| f.worst_kept_px).fold(0.0, f64::max)
        );
        fx.push(f);
        pp.push(p);
    }
    let ((fx50, fx95), (pp50, pp95)) = (median_p95(fx), median_p95(pp));
    let worst_all = worst.iter().cloned().fold(0.0, f64::max);
    eprintln!(
        "{label} seeds {seeds:?}: fx error median {fx50:.4} % p95 {fx95:.4} %; principal point median {pp50:.3} px p95 {pp95:.3} px; \
         {turned} of {views} views turned; worst kept corner {worst_all:.3} px; wrong model {wrong_model}"
    );
    assert_eq!(turned, 0, "asymmetric-board views turned by 180°");
}

#[test]
#[ignore = "long sweep: cargo test --release --test main boards_sim_sweep -- --ignored --nocapture"]
fn boards_sim_sweep() {
    sweep(1000..1012, "sweep");
    // Seeds never looked at while developing, run last.
    sweep(7000..7004, "unseen");
}

/// 15-view 9 × 6 sessions shot like the recording (20 mm, 0.7 px blur,
/// 1.5 DN, the rig's k1, k2 lens) over `seeds`: fx and principal-point
/// errors of the auto calibration; every session within the issue's
/// targets (fx 0.035 %, principal point 0.35 px).
fn recording_like_sweep(seeds: std::ops::Range<u64>, label: &str) {
    let rig = Rig::rig_2019();
    let (mut fx, mut pp) = (Vec::new(), Vec::new());
    for seed in seeds.clone() {
        let s = session(&rig, 9, 6, 15, seed, Some((20.0, 0.7, 1.5)));
        let found: Vec<Found> = s.views.iter().map(|v| detect(&s, v).unwrap()).collect();
        let worst = found.iter().map(|f| f.worst_kept_px).fold(0.0, f64::max);
        assert!(found.iter().all(|f| f.direct) && worst <= 0.25, "seed {seed}");
        let views = planar_views(&s, &found);
        let auto = CalibrationParams {
            distortion: DistortionModel::Auto,
            ..Default::default()
        };
        let cal = calibrate(&views, rig.camera.image_size, &auto).unwrap();
        let (f, p) = camera_errors(&rig.camera, &cal);
        eprintln!(
            "{label} seed {seed}: model {}, fx {f:.4} %, principal point {p:.3} px, worst kept corner {worst:.3} px, views left out {:?}",
            cal.model, cal.outlier_views
        );
        fx.push(f);
        pp.push(p);
    }
    let (worst_fx, worst_pp) = (
        fx.iter().cloned().fold(0.0, f64::max),
        pp.iter().cloned().fold(0.0, f64::max),
    );
    let ((fx50, fx95), (pp50, pp95)) = (median_p95(fx), median_p95(pp));
    eprintln!(
        "{label} seeds {seeds:?}: fx error median {fx50:.4} % p95 {fx95:.4} % max {worst_fx:.4} %; principal point median {pp50:.3} px p95 {pp95:.3} px max {worst_pp:.3} px"
    );
    assert!(
        worst_fx <= 0.035 && worst_pp <= 0.35,
        "{label}: fx {worst_fx} %, principal point {worst_pp} px"
    );
}

#[test]
#[ignore = "long sweep: cargo test --release --test main boards_sim_recording_like_sweep -- --ignored --nocapture"]
fn boards_sim_recording_like_sweep() {
    recording_like_sweep(2000..2010, "recording-like");
    // Seeds never looked at while developing, run last.
    recording_like_sweep(8100..8103, "recording-like unseen");
}

/// Diagnosis of the principal-point error on recording-like sessions: the
/// detected corners' error against the truth, the calibration's own
/// standard error, and calibrations from the true corners (exact, and with
/// independent noise of the detected corners' RMS).
#[test]
#[ignore = "diagnosis: cargo test --release --test main boards_sim_pp_diagnosis -- --ignored --nocapture"]
fn boards_sim_pp_diagnosis() {
    let rig = Rig::rig_2019();
    let seeds: Vec<u64> = std::env::var("DIAG_SEEDS")
        .map(|s| s.split(',').map(|x| x.parse().unwrap()).collect())
        .unwrap_or_else(|_| (2000..2005).collect());
    let env = |k: &str, d: f64| std::env::var(k).map(|s| s.parse().unwrap()).unwrap_or(d);
    let (noise, blur, half) = (
        env("DIAG_NOISE", 1.5),
        env("DIAG_BLUR", 0.7),
        env("DIAG_HALF", 0.0) as usize,
    );
    for seed in seeds {
        let s = session(&rig, 9, 6, 15, seed, Some((20.0, blur, noise)));
        let found: Vec<Found> = s
            .views
            .iter()
            .map(|v| detect_with(&s, v, |p| p.subpix_half_window = half).unwrap())
            .collect();
        eprintln!("half window {}", found[0].board.half_window);
        let params = CalibrationParams {
            exclude_outlier_views: std::env::var("DIAG_KEEP").is_err(),
            ..Default::default()
        };
        let views = planar_views(&s, &found);
        let cal = calibrate(&views, rig.camera.image_size, &params).unwrap();
        let (_, p) = camera_errors(&rig.camera, &cal);
        let t = rig.camera.intrinsics;
        let e = cal.camera.intrinsics;
        // Kept corners' error vectors.
        let mut errs = Vec::new();
        let mut truth_views = Vec::new();
        let mut view_rms = Vec::new();
        for (f, v) in found.iter().zip(&s.views) {
            let truth: Vec<Point2<f64>> = if f.direct {
                v.corners.clone()
            } else {
                v.corners.iter().rev().copied().collect()
            };
            let mut tv = PlanarView {
                object: Vec::new(),
                image: Vec::new(),
            };
            for ((o, c), (fl, tr)) in f
                .board
                .object_points(s.target.square_mm)
                .iter()
                .zip(&f.board.corners)
                .zip(f.board.flaws.iter().zip(&truth))
            {
                if fl.is_none() {
                    errs.push(c - tr);
                    tv.object.push(*o);
                    tv.image.push(*tr);
                }
            }
            let k = tv.image.len();
            let e2: f64 = errs[errs.len() - k..].iter().map(|e| e.norm_squared()).sum();
            view_rms.push(format!("{:.3}", (e2 / k as f64).sqrt()));
            truth_views.push(tv);
        }
        eprintln!("view corner rms vs truth {view_rms:?}");
        let n = errs.len() as f64;
        let mean = errs.iter().fold(nalgebra::Vector2::zeros(), |a, b| a + b) / n;
        let rms = (errs.iter().map(|e| e.norm_squared()).sum::<f64>() / n).sqrt();
        let exact = calibrate(&truth_views, rig.camera.image_size, &params).unwrap();
        let (_, p_exact) = camera_errors(&rig.camera, &exact);
        // Monte Carlo with iid noise of the same RMS per axis.
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let sd = rms / 2f64.sqrt();
        let mut mc = Vec::new();
        for _ in 0..20 {
            let noisy: Vec<PlanarView> = truth_views
                .iter()
                .map(|v| PlanarView {
                    object: v.object.clone(),
                    image: v
                        .image
                        .iter()
                        .map(|q| {
                            let g = |r: &mut Xoshiro256PlusPlus| (0..12).map(|_| r.random::<f64>()).sum::<f64>() - 6.0;
                            Point2::new(q.x + sd * g(&mut rng), q.y + sd * g(&mut rng))
                        })
                        .collect(),
                })
                .collect();
            let c = calibrate(&noisy, rig.camera.image_size, &params).unwrap();
            mc.push(camera_errors(&rig.camera, &c).1);
        }
        let (mc50, mc95) = median_p95(mc);
        eprintln!(
            "view errors {:?}",
            cal.views
                .iter()
                .map(|v| format!("{:.3}", v.mean_error_px))
                .collect::<Vec<_>>()
        );
        eprintln!(
            "seed {seed}: pp {p:.3} px (dcx {:+.3} dcy {:+.3}; se cx {:.3} cy {:.3}); kept {} corners, error rms {rms:.4} px, mean ({:+.4}, {:+.4}); exact corners pp {p_exact:.4}; iid noise pp median {mc50:.3} p95 {mc95:.3}; outliers {:?}",
            e.cx - t.cx,
            e.cy - t.cy,
            cal.standard_errors[2],
            cal.standard_errors[3],
            errs.len(),
            mean.x,
            mean.y,
            cal.outlier_views
        );
    }
}
