//! Calibrates the laser plane from board images and stripe profiles.
//!
//! ```text
//! cargo run --release --example calibrate_laser_plane -- --camera camera.json --images DIR --laser DIR [--out sensor.json] [--json]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use nalgebra::Point2;
use serde_json::json;
use weldscan::calibration_file::{CameraFile, SensorFile};
use weldscan::camera::{DetectParams, GrayImage, PlanarView, detect_checkerboard, planar_target_pose};
use weldscan::laser::{JointParams, LaserSensor, LaserView, PlaneCalibrationParams, calibrate_plane, refine_jointly};
use weldscan::recording::{list_images, read_stripe_csv};

mod cli;

const HELP: &str = "\
calibrate_laser_plane: laser-plane calibration from board images and stripe profiles

USAGE:
    calibrate_laser_plane --camera camera.json --images DIR --laser DIR
                          [--board COLSxROWS] [--square MM] [--row-offset PX] [--joint]
                          [--out sensor.json] [--json]

OPTIONS:
    --camera FILE     camera file written by calibrate_camera --out
    --images DIR      board images (PNG/JPEG); each board pose is fitted with the camera
    --laser DIR       stripe profiles, one CSV per image with the same stem: u,v per
                      column (v = 0: no stripe), as in kr16-vgroove-2019/calibration/laser
    --board CxR       inner corners (default 10x6)
    --square MM       square size in mm (default 20)
    --row-offset PX   added to every profile row (default 0; for cameras whose rows are 1-based use -1)
    --joint           also refine the plane jointly with the board poses (reported
                      under \"joint\"; --out then saves the joint plane)
    --out FILE        write a versioned sensor file (weldscan-sensor, version 1)
    --json            print one JSON object: normal, distance_mm, mean_abs_residual_mm,
                      rms_residual_mm, max_residual_mm, plane_axis_angle_deg,
                      views: [{image, points, inliers, mean_abs_residual_mm,
                      held_out_mean_abs_residual_mm, used}], flagged_views, joint
    -h, --help        this text";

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
        json: false,
    };
    let (mut cam, mut img, mut las) = (false, false, false);
    let mut it = std::env::args().skip(1);
    let value = |it: &mut dyn Iterator<Item = String>, name: &str| it.next().ok_or(format!("{name} needs a value"));
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "-h" | "--help" => return Ok(None),
            "--camera" => (a.camera, cam) = (PathBuf::from(value(&mut it, "--camera")?), true),
            "--images" => (a.images, img) = (PathBuf::from(value(&mut it, "--images")?), true),
            "--laser" => (a.laser, las) = (PathBuf::from(value(&mut it, "--laser")?), true),
            "--board" => {
                let b = value(&mut it, "--board")?;
                let (c, r) = b.split_once('x').ok_or("--board must look like 10x6")?;
                a.cols = c.parse().map_err(|e| format!("--board: {e}"))?;
                a.rows = r.parse().map_err(|e| format!("--board: {e}"))?;
            }
            "--square" => {
                a.square = value(&mut it, "--square")?
                    .parse()
                    .map_err(|e| format!("--square: {e}"))?
            }
            "--row-offset" => {
                a.row_offset = value(&mut it, "--row-offset")?
                    .parse()
                    .map_err(|e| format!("--row-offset: {e}"))?
            }
            "--joint" => a.joint = true,
            "--out" => a.out = Some(PathBuf::from(value(&mut it, "--out")?)),
            "--json" => a.json = true,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
    if !(cam && img && las) {
        return Err("--camera, --images and --laser are required (see --help)".into());
    }
    Ok(Some(a))
}

fn run(a: &Args) -> Result<(), String> {
    let camera = CameraFile::load(&a.camera)
        .and_then(|f| f.camera())
        .map_err(|e| e.to_string())?;
    let files = list_images(&a.images).map_err(|e| e.to_string())?;
    let (mut laser_views, mut corner_views, mut names, mut skipped) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for path in &files {
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let img = image::open(path)
            .map_err(|e| format!("{}: {e}", path.display()))?
            .into_luma8();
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
        let (pose, _) = planar_target_pose(&camera, &view).map_err(|e| format!("{name}: {e}"))?;
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let stripe: Vec<Point2<f64>> = read_stripe_csv(&a.laser.join(format!("{stem}.csv")))
            .map_err(|e| e.to_string())?
            .into_iter()
            .map(|p| Point2::new(p.x, p.y + a.row_offset))
            .collect();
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
        SensorFile::from_sensor(&LaserSensor::new(camera, saved), Some(stats.mean_abs))
            .save(out)
            .map_err(|e| e.to_string())?;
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
