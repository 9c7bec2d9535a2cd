//! Calibrates a camera from a folder of checkerboard images.
//!
//! ```text
//! cargo run --release --example calibrate_camera -- --images DIR --board 10x6 --square 20 [--model k1k2|full|auto] [--laser DIR | --no-stripe-search] [--out camera.json|camera.yml [--force]] [--format json|opencv|ros] [--report DIR] [--json]
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use serde_json::json;
use weldscan::board_stripe::{BoardStripeParams, find_board_stripe};
use weldscan::calibration_file::CameraFile;
use weldscan::camera::{
    CAMERA_PARAM_NAMES, CalibrationParams, Checkerboard, CornerFlaw, DetectError, DetectParams, DistortionModel,
    Exclusion, GrayImage, PlanarView, calibrate, detect_checkerboard_excluding,
};
use weldscan::formats::report::{ReportParams, camera_section, write_report};
use weldscan::formats::{CameraFormat, camera_to_string, output_format};
use weldscan::recording::{list_images, read_stripe_csv};

mod cli;

const HELP: &str = "\
calibrate_camera: Zhang calibration from checkerboard images

USAGE:
    calibrate_camera --images DIR --board COLSxROWS --square MM [--model k1k2|full|auto]
                     [--laser DIR] [--stripe-half-width PX] [--no-stripe-search]
                     [--out camera.json|camera.yml]
                     [--force] [--format json|opencv|ros] [--report DIR] [--json]

OPTIONS:
    --images DIR   folder of PNG/JPEG images (sorted by name; all the same size)
    --board CxR    inner corners, e.g. 10x6 (exactly: a larger board is rejected)
    --square MM    square size in mm
    --model M      k1k2 (default), full (k1, k2, p1, p2, k3) or auto (the
                   simplest of k1k2 and full that the data support, by
                   leave-one-view-out reprojection error); also none,
                   k1k2k3, k1k2p1p2
    --laser DIR    stripe files NN.csv (u,v per column, v = 0 for none) named
                   like the images: corners whose refinement window the stripe
                   reaches are left out
    --stripe-half-width PX
                   half-width of the stripe band for --laser (default 3)
    --no-stripe-search
                   without --laser, the laser line is found in each board image
                   (weldscan::board_stripe: ridge response, the profile crate's
                   centre of gravity, gaps on saturated squares bridged; band =
                   half the stripe's measured width + 3 px) and the corners it
                   reaches are left out; this flag turns that search off
    --out FILE     write the camera file; the format follows the extension: .json
                   weldscan JSON (weldscan-camera, version 1), .yml/.yaml OpenCV
                   FileStorage YAML (camera_matrix, distortion_coefficients,
                   image_width, image_height, avg_reprojection_error)
    --format F     json, opencv or ros (ROS camera_info YAML, plumb_bob): overrides
                   the extension
    --report DIR   write SVG pictures and DIR/index.html: reprojection error per
                   view, corner residuals over the image, distortion field, board poses
    --force        replace an existing --out file (and files in --report DIR)
    --json         print one JSON object on stdout: fx, fy, cx, cy, skew,
                   distortion [k1,k2,p1,p2,k3], mean_reprojection_error_px,
                   rms_reprojection_error_px, standard_errors {name: value},
                   outlier_views, corners_left_out (disturbed corners, e.g. under
                   the laser line), detect_seconds (the detection's seconds
                   summed over the images, which run on all cores),
                   calibrate_seconds, model
                   (the model fitted), model_choice (auto only: {reason,
                   candidates: [{model, mean_reprojection_error_px,
                   rms_reprojection_error_px, held_out_rms_px}]}),
                   views_left_out (outlier views not used in the final fit),
                   stripe_source (file, found or none), and views: [{image,
                     found, reason, reprojection_error_px,
                     camera_from_board: {rotation (3x3 rows), translation_mm},
                     used, corners_left_out: [{corner, reason, flaw, value}],
                     stripe: {source, columns, half_width_px}}]; a left-out
                   corner's flaw is under_stripe (value: distance px from the
                   window's centre to the stripe), asymmetric (value: the
                   window's point asymmetry) or off_grid (value: px off the
                   local grid)
    -h, --help     this text

Views whose reprojection error stands out are named and left out of the final
fit; fewer than 3 good views is an error. Pixels are 0-based (MATLAB's
principal point is ours + 1).";

struct Args {
    images: PathBuf,
    cols: usize,
    rows: usize,
    square: f64,
    model: DistortionModel,
    laser: Option<PathBuf>,
    stripe_half_width: f64,
    stripe_search: bool,
    out: Option<PathBuf>,
    format: Option<CameraFormat>,
    report: Option<PathBuf>,
    force: bool,
    json: bool,
}

fn parse_args() -> Result<Option<Args>, String> {
    let (mut images, mut board, mut square, mut out) = (None, None, None, None);
    let (mut model, mut json) = (DistortionModel::K1K2, false);
    let (mut laser, mut stripe_half_width, mut force) = (None, 3.0, false);
    let mut stripe_search = true;
    let (mut format, mut report) = (None, None);
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        match a.as_str() {
            "-h" | "--help" => return Ok(None),
            "--images" => images = Some(PathBuf::from(it.next().ok_or("--images needs a folder")?)),
            "--board" => board = Some(it.next().ok_or("--board needs COLSxROWS")?),
            "--square" => square = Some(it.next().ok_or("--square needs a value")?),
            "--model" => {
                let name = it.next().ok_or("--model needs k1k2, full or auto")?;
                model = name.parse().map_err(|e| format!("--model: {e}"))?;
            }
            "--laser" => laser = Some(PathBuf::from(it.next().ok_or("--laser needs a folder")?)),
            "--stripe-half-width" => {
                let s = it.next().ok_or("--stripe-half-width needs a value")?;
                stripe_half_width = s
                    .parse::<f64>()
                    .map_err(|e| format!("--stripe-half-width {s:?}: {e}"))?;
                if !(stripe_half_width.is_finite() && stripe_half_width >= 0.0) {
                    return Err("--stripe-half-width must be ≥ 0".into());
                }
            }
            "--no-stripe-search" => stripe_search = false,
            "--out" => out = Some(PathBuf::from(it.next().ok_or("--out needs a file")?)),
            "--format" => {
                let f = it.next().ok_or("--format needs json, opencv or ros")?;
                format = Some(f.parse::<CameraFormat>().map_err(|e| format!("--format: {e}"))?);
            }
            "--report" => report = Some(PathBuf::from(it.next().ok_or("--report needs a folder")?)),
            "--json" => json = true,
            "--force" => force = true,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
    let (cols, rows) = cli::board(&board.ok_or("missing --board (see --help)")?)?;
    let square = cli::square(&square.ok_or("missing --square (see --help)")?)?;
    Ok(Some(Args {
        images: images.ok_or("missing --images (see --help)")?,
        cols,
        rows,
        square,
        model,
        laser,
        stripe_half_width,
        stripe_search,
        out,
        format,
        report,
        force,
        json,
    }))
}

/// What one calibration image gave: its size, the stripe left out of the
/// detection, the board (or why not) and the detection's own seconds.
struct Examined {
    size: (usize, usize),
    exclusion_columns: usize,
    half_width_px: Option<f64>,
    found: Result<Checkerboard, DetectError>,
    seconds: f64,
}

/// Decodes one image, finds or reads its laser stripe and detects the board.
fn examine(path: &Path, args: &Args, detect_params: &DetectParams) -> Result<Examined, String> {
    let img = image::open(path)
        .map_err(|e| format!("{}: {e}", path.display()))?
        .into_luma8();
    let (w, h) = (img.width() as usize, img.height() as usize);
    let gray = GrayImage::new(img.as_raw(), w, h, w).map_err(|e| e.to_string())?;
    let exclusion = match &args.laser {
        Some(dir) => {
            let stem = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default();
            let stripe = dir.join(format!("{stem}.csv"));
            Some(Exclusion {
                points: read_stripe_csv(&stripe).map_err(|e| e.to_string())?,
                half_width_px: args.stripe_half_width,
            })
        }
        None if args.stripe_search => {
            Some(find_board_stripe(img.as_raw(), w, h, &BoardStripeParams::default()).map_err(|e| e.to_string())?)
        }
        None => None,
    };
    let t = Instant::now();
    let found = detect_checkerboard_excluding(&gray, detect_params, exclusion.as_ref());
    Ok(Examined {
        size: (w, h),
        exclusion_columns: exclusion.as_ref().map_or(0, |e| e.points.len()),
        half_width_px: exclusion.as_ref().map(|e| e.half_width_px),
        found,
        seconds: t.elapsed().as_secs_f64(),
    })
}

fn run(args: &Args) -> Result<(), String> {
    let files = list_images(&args.images).map_err(|e| e.to_string())?;
    // Nothing read may be overwritten, and an unwritable --out must fail now.
    let mut inputs: Vec<&Path> = vec![&args.images];
    inputs.extend(files.iter().map(PathBuf::as_path));
    inputs.extend(args.laser.iter().map(PathBuf::as_path));
    let outputs: Vec<&Path> = args.out.iter().map(PathBuf::as_path).collect();
    cli::check_outputs(&outputs, &inputs, args.force)?;
    if let Some(dir) = &args.report {
        cli::check_output_folder(dir, &inputs, args.force)?;
    }
    let detect_params = DetectParams::new(args.cols, args.rows);
    let stripe_source = match (&args.laser, args.stripe_search) {
        (Some(_), _) => "file",
        (None, true) => "found",
        (None, false) => "none",
    };
    // Every image on all cores (decoding, the stripe, the board); the results
    // keep the files' order, so the answer does not depend on the threads.
    cli::progress(&format!("detecting the board in {} images", files.len()));
    let examined = weldscan_numeric::par::map(&files, |path| examine(path, args, &detect_params));
    let mut views = Vec::new();
    let mut records = Vec::new();
    let mut size = None;
    let mut detect_seconds = 0.0;
    let mut suspects = 0usize;
    for (path, examined) in files.iter().zip(examined) {
        let Examined {
            size: (w, h),
            exclusion_columns,
            half_width_px,
            found,
            seconds,
        } = examined?;
        if *size.get_or_insert((w, h)) != (w, h) {
            let (w0, h0) = size.unwrap_or((w, h));
            return Err(format!(
                "{} is {w} × {h}, the first image is {w0} × {h0}; all images must come from one camera",
                path.display()
            ));
        }
        let stripe_json = json!({
            "source": stripe_source,
            "columns": exclusion_columns,
            "half_width_px": half_width_px,
        });
        detect_seconds += seconds;
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        match found {
            Ok(board) => {
                let left_out: Vec<_> = board.left_out().iter().map(|(k, f)| flaw_json(*k, f)).collect();
                records.push((name, None, Some(views.len()), left_out, stripe_json));
                let (object, image) = board.usable(args.square);
                suspects += board.corners.len() - object.len();
                views.push(PlanarView { object, image });
            }
            Err(e) => records.push((name, Some(e.to_string()), None, Vec::new(), stripe_json)),
        }
    }
    cli::progress(&format!(
        "detected the board in {} of {} images; {suspects} corners left out as disturbed{:20}",
        views.len(),
        files.len(),
        ""
    ));
    cli::end_progress();
    let size = size.ok_or("no images")?;
    let params = CalibrationParams {
        distortion: args.model,
        ..Default::default()
    };
    let t = Instant::now();
    let cal = calibrate(&views, size, &params).map_err(|e| e.to_string())?;
    let calibrate_seconds = t.elapsed().as_secs_f64();
    if let Some(out) = &args.out {
        let file = CameraFile::from_camera(&cal.camera, Some(cal.mean_error_px));
        let text = camera_to_string(&file, output_format(out, args.format)).map_err(|e| e.to_string())?;
        cli::write_atomic(out, text.as_bytes())?;
    }
    if let Some(dir) = &args.report {
        let labels: Vec<String> = records.iter().filter(|r| r.2.is_some()).map(|r| r.0.clone()).collect();
        let section = camera_section(&cal, &views, &labels, &ReportParams::default()).map_err(|e| e.to_string())?;
        write_report(dir, "calibrate_camera", vec![section]).map_err(|e| e.to_string())?;
    }
    let i = cal.camera.intrinsics;
    let d = cal.camera.distortion.to_array();
    if args.json {
        let view_json: Vec<_> = records
            .iter()
            .map(|(name, reason, idx, left_out, stripe)| match idx {
                Some(v) => {
                    let pose = cal.camera_from_board[*v];
                    let r = pose.rotation.to_rotation_matrix();
                    let m = r.matrix();
                    json!({
                        "image": name, "found": true, "reason": null,
                        "reprojection_error_px": cal.views[*v].mean_error_px,
                        "camera_from_board": {
                            "rotation": [[m[(0,0)], m[(0,1)], m[(0,2)]], [m[(1,0)], m[(1,1)], m[(1,2)]], [m[(2,0)], m[(2,1)], m[(2,2)]]],
                            "translation_mm": [pose.translation.vector.x, pose.translation.vector.y, pose.translation.vector.z],
                        },
                        "used": !(cal.outliers_excluded && cal.outlier_views.contains(v)),
                        "corners_left_out": left_out,
                        "stripe": stripe,
                    })
                }
                None => json!({"image": name, "found": false, "reason": reason, "reprojection_error_px": null, "camera_from_board": null, "used": false, "corners_left_out": [], "stripe": stripe}),
            })
            .collect();
        let se: serde_json::Map<String, serde_json::Value> = CAMERA_PARAM_NAMES
            .iter()
            .zip(cal.standard_errors)
            .map(|(n, v)| (n.to_string(), json!(v)))
            .collect();
        let outliers: Vec<&str> = cal
            .outlier_views
            .iter()
            .map(|&v| {
                records
                    .iter()
                    .find(|r| r.2 == Some(v))
                    .map(|r| r.0.as_str())
                    .unwrap_or("")
            })
            .collect();
        let views_left_out: Vec<&str> = if cal.outliers_excluded {
            outliers.clone()
        } else {
            Vec::new()
        };
        let model_choice = cal.model_choice.as_ref().map(|c| {
            json!({
                "reason": c.reason.to_string(),
                "candidates": c.candidates.iter().map(|f| json!({
                    "model": f.model.to_string(),
                    "mean_reprojection_error_px": f.mean_error_px,
                    "rms_reprojection_error_px": f.rms_error_px,
                    "held_out_rms_px": f.held_out_rms_px,
                })).collect::<Vec<_>>(),
            })
        });
        let doc = json!({
            "fx": i.fx, "fy": i.fy, "cx": i.cx, "cy": i.cy, "skew": i.skew,
            "distortion": d,
            "mean_reprojection_error_px": cal.mean_error_px,
            "rms_reprojection_error_px": cal.rms_error_px,
            "standard_errors": se,
            "outlier_views": outliers,
            "corners_left_out": suspects,
            "detect_seconds": detect_seconds,
            "calibrate_seconds": calibrate_seconds,
            "model": cal.model.to_string(),
            "model_choice": model_choice,
            "views_left_out": views_left_out,
            "stripe_source": stripe_source,
            "views": view_json,
        });
        println!("{doc}");
    } else {
        println!("views used: {} of {}", views.len(), files.len());
        for (name, reason, idx, left_out, _) in &records {
            match idx {
                Some(v) if cal.outliers_excluded && cal.outlier_views.contains(v) => println!(
                    "  {name}: {:.4} px, stands out: left out of the final fit",
                    cal.views[*v].mean_error_px
                ),
                Some(v) => println!(
                    "  {name}: {:.4} px, {} corners left out",
                    cal.views[*v].mean_error_px,
                    left_out.len()
                ),
                None => println!("  {name}: not used ({})", reason.as_deref().unwrap_or("")),
            }
        }
        println!(
            "fx {:.3} ± {:.3} px, fy {:.3} ± {:.3} px",
            i.fx, cal.standard_errors[0], i.fy, cal.standard_errors[1]
        );
        println!(
            "cx {:.3} ± {:.3} px, cy {:.3} ± {:.3} px (0-based), skew {:.4}",
            i.cx, cal.standard_errors[2], i.cy, cal.standard_errors[3], i.skew
        );
        println!(
            "distortion k1 {:.5} k2 {:.5} p1 {:.6} p2 {:.6} k3 {:.5}",
            d[0], d[1], d[2], d[3], d[4]
        );
        println!(
            "reprojection error: mean {:.4} px, RMS {:.4} px",
            cal.mean_error_px, cal.rms_error_px
        );
        if !cal.outlier_views.is_empty() {
            // Views are numbered among the images with a board: name the images.
            let used: Vec<&str> = records.iter().filter(|r| r.2.is_some()).map(|r| r.0.as_str()).collect();
            let names: Vec<&str> = cal.outlier_views.iter().filter_map(|&k| used.get(k).copied()).collect();
            println!("views that stand out: {}", names.join(", "));
        }
        println!("lens model: {}", cal.model);
        if let Some(c) = &cal.model_choice {
            for f in &c.candidates {
                println!(
                    "  candidate {}: mean {:.4} px, held-out RMS {:.4} px",
                    f.model, f.mean_error_px, f.held_out_rms_px
                );
            }
            println!("  chosen {}: {}", c.chosen, c.reason);
        }
        println!(
            "time: detection {:.3} s, calibration {:.3} s (decoding excluded)",
            detect_seconds, calibrate_seconds
        );
    }
    Ok(())
}

/// A left-out corner in the JSON: its index, the reason in words, the flaw
/// kind and its value.
fn flaw_json(corner: usize, flaw: &CornerFlaw) -> serde_json::Value {
    let (kind, value) = match *flaw {
        CornerFlaw::UnderStripe { distance_px } => ("under_stripe", distance_px),
        CornerFlaw::Asymmetric { asymmetry } => ("asymmetric", asymmetry),
        CornerFlaw::OffGrid { deviation_px } => ("off_grid", deviation_px),
    };
    json!({"corner": corner, "reason": flaw.to_string(), "flaw": kind, "value": value})
}

fn main() -> ExitCode {
    cli::run_cli(HELP, parse_args, run)
}
