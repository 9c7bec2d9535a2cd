//! Calibrates the laser plane from board images and stripe profiles.
//!
//! ```text
//! cargo run --release --example calibrate_laser_plane -- --camera camera.json --images DIR --laser DIR [--out sensor.json [--force]] [--report DIR] [--json]
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use nalgebra::Point2;
use serde_json::json;
use weldscan::calibration_file::{CameraFile, SensorFile};
use weldscan::camera::{DetectParams, GrayImage, PlanarView, detect_checkerboard, planar_target_pose};
use weldscan::formats::report::{laser_section, write_report};
use weldscan::laser::{JointParams, LaserSensor, LaserView, PlaneCalibrationParams, calibrate_plane, refine_jointly};
use weldscan::recording::{list_images, read_stripe_csv};

mod cli;

const HELP: &str = "\
calibrate_laser_plane: laser-plane calibration from board images and stripe profiles

USAGE:
    calibrate_laser_plane --camera camera.json --images DIR --laser DIR
                          [--board COLSxROWS] [--square MM] [--row-offset PX] [--joint]
                          [--out sensor.json] [--report DIR] [--force] [--json]

OPTIONS:
    --camera FILE     camera file written by calibrate_camera --out
    --images DIR      board images (PNG/JPEG); each board pose is fitted with the camera
    --laser DIR       stripe profiles, one CSV per image with the same stem, columns u and v
                      found by header name, extra columns ignored (v = 0: no stripe): as in
                      kr16-vgroove-2019/calibration/laser, or as extract_profile --csv writes
    --board CxR       inner corners, each 2 to 100 (default 10x6)
    --square MM       square size in mm, above 0 and at most 1000 (default 20)
    --row-offset PX   added to every profile row, -10000 to 10000 (default 0; for cameras
                      whose rows are 1-based use -1)
    --joint           also refine the plane jointly with the board poses (reported
                      under \"joint\"; --out then saves the joint plane)
    --out FILE        write a versioned sensor file (weldscan-sensor, version 1); checked
                      before the calibration runs: not an input, folder writable
    --report DIR      write SVG pictures and DIR/index.html: residual per stripe point
                      along the line per view (left-out views marked), the plane in
                      the camera's field of view
    --force           replace an existing --out file or a non-empty --report folder
    --json            print one JSON object: normal, distance_mm, mean_abs_residual_mm,
                      rms_residual_mm, max_residual_mm, plane_axis_angle_deg,
                      views: [{image, points, inliers, mean_abs_residual_mm,
                      held_out_mean_abs_residual_mm, used}], flagged_views, joint
    -h, --help        this text

The camera file is checked for plausibility first (see the README: principal point in
the image, lens distortion scaling the radius by 0.5 to 1.5 and monotonic).";

struct Args {
    camera: PathBuf,
    images: PathBuf,
    laser: PathBuf,
    cols: usize,
    rows: usize,
    square: f64,
    row_offset: f64,
    joint: bool,
    out: Option<PathBuf>,
    report: Option<PathBuf>,
    force: bool,
    json: bool,
}

fn parse_args() -> Result<Option<Args>, String> {
    let mut a = Args {
        camera: PathBuf::new(),
        images: PathBuf::new(),
        laser: PathBuf::new(),
        cols: 10,
        rows: 6,
        square: 20.0,
        row_offset: 0.0,
        joint: false,
        out: None,
        report: None,
        force: false,
        json: false,
    };
    let (mut cam, mut img, mut las) = (false, false, false);
    let mut it = std::env::args().skip(1);
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "-h" | "--help" => return Ok(None),
            "--camera" => (a.camera, cam) = (PathBuf::from(cli::value(&mut it, "--camera", "a file")?), true),
            "--images" => (a.images, img) = (PathBuf::from(cli::value(&mut it, "--images", "a folder")?), true),
            "--laser" => (a.laser, las) = (PathBuf::from(cli::value(&mut it, "--laser", "a folder")?), true),
            "--board" => (a.cols, a.rows) = cli::board(&cli::value(&mut it, "--board", "COLSxROWS")?)?,
            "--square" => a.square = cli::square(&cli::value(&mut it, "--square", "a size in mm")?)?,
            "--row-offset" => {
                let v = cli::value(&mut it, "--row-offset", "a value")?;
                a.row_offset = cli::row_offset(&v)?;
            }
            "--joint" => a.joint = true,
            "--out" => a.out = Some(PathBuf::from(cli::value(&mut it, "--out", "a file")?)),
            "--report" => a.report = Some(PathBuf::from(cli::value(&mut it, "--report", "a folder")?)),
            "--force" => a.force = true,
            "--json" => a.json = true,
            other => return Err(format!("unknown argument \"{other}\" (see --help)")),
        }
    }
    if !(cam && img && las) {
        return Err("--camera, --images and --laser are required (see --help)".into());
    }
    Ok(Some(a))
}

/// The stripe file of the image `path`: `--laser DIR/<stem>.csv`.
fn stripe_file(laser: &Path, path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    laser.join(format!("{stem}.csv"))
}

fn run(a: &Args) -> Result<(), String> {
    let files = list_images(&a.images).map_err(|e| e.to_string())?;
    let stripe_files: Vec<PathBuf> = files.iter().map(|p| stripe_file(&a.laser, p)).collect();
    // Nothing read may be overwritten, and an unwritable --out must fail now,
    // not after the calibration.
    let mut inputs: Vec<&Path> = vec![&a.camera, &a.images, &a.laser];
    inputs.extend(files.iter().map(PathBuf::as_path));
    inputs.extend(stripe_files.iter().map(PathBuf::as_path));
    let outputs: Vec<&Path> = a.out.iter().map(PathBuf::as_path).collect();
    cli::check_outputs(&outputs, &inputs, a.force)?;
    if let Some(dir) = &a.report {
        cli::check_output_folder(dir, &inputs, a.force)?;
    }
    let camera = CameraFile::load(&a.camera)
        .map_err(|e| e.to_string())?
        .camera()
        .map_err(|e| format!("{}: {e}", a.camera.display()))?;
    cli::check_camera(&camera, &a.camera)?;
    // Every stripe file is read and checked before the slow board search.
    let mut stripes = Vec::with_capacity(stripe_files.len());
    for stripe_path in &stripe_files {
        if !stripe_path.is_file() {
            return Err(format!(
                "no stripe file {} for the image of the same name; --laser must hold one CSV per image",
                stripe_path.display()
            ));
        }
        let (w, h) = (camera.image_size.0 as f64, camera.image_size.1 as f64);
        let stripe: Vec<Point2<f64>> = read_stripe_csv(stripe_path)
            .map_err(|e| e.to_string())?
            .into_iter()
            .map(|p| Point2::new(p.x, p.y + a.row_offset))
            .collect();
        if let Some(p) = stripe
            .iter()
            .find(|p| !(p.x >= -0.5 && p.y >= -0.5 && p.x <= w - 0.5 && p.y <= h - 0.5))
        {
            return Err(format!(
                "{}: stripe pixel ({}, {}) (after --row-offset {}) is outside the {w} × {h} image of the camera",
                stripe_path.display(),
                p.x,
                p.y,
                a.row_offset
            ));
        }
        stripes.push(stripe);
    }
    let (mut laser_views, mut corner_views, mut names, mut skipped) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (path, stripe) in files.iter().zip(stripes) {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let img = cli::open_gray_for(path, &camera, &a.camera)?;
        let (w, h) = (img.width() as usize, img.height() as usize);
        let gray = GrayImage::new(img.as_raw(), w, h, w).map_err(|e| e.to_string())?;
        let board = match detect_checkerboard(&gray, &DetectParams::new(a.cols, a.rows)) {
            Ok(b) => b,
            Err(e) => {
                // A view without a board pose cannot place its stripe.
                skipped.push(json!({"image": name, "reason": e.to_string()}));
                continue;
            }
        };
        let (object, image) = board.usable(a.square);
        let view = PlanarView { object, image };
        let (pose, _) = planar_target_pose(&camera, &view).map_err(|e| format!("{}: {e}", path.display()))?;
        laser_views.push(LaserView {
            camera_from_board: pose,
            stripe,
        });
        corner_views.push(view);
        names.push(name);
    }
    let params = PlaneCalibrationParams::for_checkerboard(a.cols, a.rows, a.square);
    let cal = calibrate_plane(&camera, &laser_views, &params).map_err(|e| e.to_string())?;
    let all: Vec<f64> = cal.points.iter().map(|(_, p)| cal.plane.signed_distance(p)).collect();
    let stats = weldscan::geometry::ResidualStats::from_residuals(&all).map_err(|e| e.to_string())?;
    let joint = if a.joint {
        Some(
            refine_jointly(
                &camera,
                &corner_views,
                &laser_views,
                &cal.plane,
                &params,
                &JointParams::default(),
            )
            .map_err(|e| e.to_string())?,
        )
    } else {
        None
    };
    // The figures describe the plane fitted with the poses fixed; the file
    // gets the jointly refined plane when --joint is given.
    let plane = cal.plane;
    let axis_angle = plane.normal.z.abs().asin().to_degrees();
    if let Some(out) = &a.out {
        let saved = joint.as_ref().map_or(cal.plane, |j| j.plane);
        let file = SensorFile::from_sensor(&LaserSensor::new(camera, saved), Some(stats.mean_abs));
        let text = serde_json::to_string_pretty(&file).map_err(|e| e.to_string())?;
        cli::write_atomic(out, text.as_bytes())?;
    }
    if let Some(dir) = &a.report {
        let section = laser_section(&cal, &camera, &names).map_err(|e| e.to_string())?;
        write_report(dir, "calibrate_laser_plane", vec![section]).map_err(|e| e.to_string())?;
    }
    if a.json {
        let views: Vec<_> = names
            .iter()
            .zip(&cal.views)
            .map(|(n, v)| {
                json!({"image": n, "points": v.points, "inliers": v.inliers,
                       "mean_abs_residual_mm": v.mean_abs_residual_mm,
                       "held_out_mean_abs_residual_mm": v.held_out_mean_abs_residual_mm, "used": v.used})
            })
            .collect();
        let joint_json = joint.as_ref().map(|j| {
            json!({"normal": [j.plane.normal.x, j.plane.normal.y, j.plane.normal.z], "distance_mm": j.plane.distance,
                   "corner_error_px_before": j.corner_error_px.0, "corner_error_px_after": j.corner_error_px.1,
                   "stripe_mean_abs_residual_mm": j.stripe_stats.mean_abs})
        });
        let flagged: Vec<&String> = cal.outlier_views.iter().map(|&i| &names[i]).collect();
        println!(
            "{}",
            json!({
                "normal": [plane.normal.x, plane.normal.y, plane.normal.z], "distance_mm": plane.distance,
                "mean_abs_residual_mm": stats.mean_abs, "rms_residual_mm": stats.rms, "max_residual_mm": stats.max_abs,
                "plane_axis_angle_deg": axis_angle, "views": views, "flagged_views": flagged,
                "skipped_images": skipped, "joint": joint_json,
            })
        );
    } else {
        println!(
            "laser plane (camera frame): n = ({:.6}, {:.6}, {:.6}), distance {:.3} mm",
            plane.normal.x, plane.normal.y, plane.normal.z, plane.distance
        );
        println!("angle between laser plane and optical axis: {axis_angle:.2}°");
        println!(
            "{} points: mean |residual| {:.4} mm, RMS {:.4} mm, max {:.4} mm",
            stats.count, stats.mean_abs, stats.rms, stats.max_abs
        );
        for (n, v) in names.iter().zip(&cal.views) {
            if v.used {
                println!(
                    "  {n}: {} points, {} inliers, mean {:.4} mm, held out {:.4} mm",
                    v.points, v.inliers, v.mean_abs_residual_mm, v.held_out_mean_abs_residual_mm
                );
            } else {
                println!("  {n}: not used ({} points on the board)", v.points);
            }
        }
        for s in &skipped {
            println!("  {}: skipped ({})", s["image"], s["reason"]);
        }
        if let Some(j) = &joint {
            println!(
                "joint refinement: corners {:.4} -> {:.4} px, stripe mean |r| {:.4} mm",
                j.corner_error_px.0, j.corner_error_px.1, j.stripe_stats.mean_abs
            );
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    cli::run_cli(HELP, parse_args, run)
}
