//! The main job: calibrate camera, laser plane and hand-eye, scan a groove
//! and print its parameters.
//!
//! ```text
//! cargo run --release --example scan_groove                 # the simulator's built-in rig
//! cargo run --release --example scan_groove -- --data DIR   # a recording like kr16-vgroove-2019
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use nalgebra::{Isometry3, Point2};
use serde_json::json;
use weldscan::camera::{CalibrationParams, DetectParams, GrayImage, PlanarView, calibrate, detect_checkerboard};
use weldscan::formats::report::{ReportParams, groove_section, write_report};
use weldscan::groove::{GrooveParameter, Joint, PcdEncoding, SeamReport};
use weldscan::handeye::{HandEyeParams, board_half_turn, calibrate_hand_eye};
use weldscan::laser::{LaserSensor, LaserView, PlaneCalibrationParams, calibrate_plane};
use weldscan::pipeline::{Calibration, Scanner};
use weldscan::profile::{Background, ColumnResult, ImageView, Method, ProfileExtractor, ProfileParams, stripe_pixels};
use weldscan::recording::{matlab_camera_2019, read_profile_pixels, read_robot_poses, read_stripe_csv};
use weldscan::sim::{
    BoardParams, BoardTarget, JointSpec, Rig, SessionParams, StripeParams, calibration_session, scan_session,
};

const HELP: &str = "\
scan_groove: the whole chain, from calibration images to weld-groove parameters

USAGE:
    scan_groove [--data DIR] [--json] [--ply FILE] [--ascii-ply] [--pcd FILE] [--ascii-pcd]
                [--report DIR] [--save-calibration FILE]

With no --data it runs on the simulator's built-in rig (2019-like camera, laser and mounting,
a 15 mm single-V plate pair): renders 12 board views and their laser frames, calibrates camera,
laser plane and hand-eye from them, scans 20 profiles 5 mm apart and prints the groove beside
the ground truth. With --data DIR it reads a recording in the layout of kr16-vgroove-2019
(calibration/images, calibration/laser, calibration/robot_poses.csv, scan/flange_poses.csv,
scan/profiles: camera-frame points turned back into pixels with the recording's MATLAB
camera model) and prints the groove beside the known workpiece.

OPTIONS:
    --data DIR              a recording (the folder holding calibration/ and scan/)
    --json                  one JSON object: thickness_mm, top_width_mm, depth_mm,
                            included_angle_deg, left_bevel_deg, right_bevel_deg, root_gap_mm,
                            area_mm2, misalignment_mm (medians over the profiles; null when
                            no profile gave the value), profiles: [per snap: class
                            (SingleV, SingleBevel, U; Fillet with corner_mm in the
                            cross-section, included_angle_deg, bisector), the parameters,
                            bottom_radius_mm, standard_errors, or error], seam: [per measured snap: root_mm,
                            smoothed_root_mm, centre_mm (robot base frame), tangent,
                            normal, bisector, off_seam], calibration: {...}, truth (simulator) or reference (recording)
    --ply FILE              write the point cloud (binary PLY; --ascii-ply for text)
    --pcd FILE              write the point cloud as PCD v0.7 (binary; --ascii-pcd for
                            text): x y z (mm, base frame), snap, column; no intensity
    --report DIR            write SVG pictures and DIR/index.html: cross-sections with
                            fitted flanks, edges, root, gap and parameters; the seam
                            from above; the cloud as a height map
    --save-calibration F    write the calibration bundle (camera, laser plane, hand-eye)
    -h, --help              this text";

struct Outcome {
    calibration: Calibration,
    figures: serde_json::Value,
    report: SeamReport,
    cloud: weldscan::groove::PointCloud,
    reference: serde_json::Value,
}

fn progress(msg: &str) {
    eprintln!("[scan_groove] {msg}");
}

fn board_views(images: &[(Vec<u8>, usize, usize)]) -> Result<Vec<PlanarView>, String> {
    images
        .iter()
        .enumerate()
        .map(|(k, (data, w, h))| {
            let gray = GrayImage::new(data, *w, *h, *w).map_err(|e| e.to_string())?;
            let board =
                detect_checkerboard(&gray, &DetectParams::new(10, 6)).map_err(|e| format!("view {}: {e}", k + 1))?;
            let (object, image) = board.usable(20.0);
            Ok(PlanarView { object, image })
        })
        .collect()
}

fn calibrate_all(
    images: &[(Vec<u8>, usize, usize)],
    stripes: Vec<Vec<Point2<f64>>>,
    base_from_flange: &[Isometry3<f64>],
) -> Result<(Calibration, serde_json::Value), String> {
    progress("detecting boards and calibrating the camera");
    let views = board_views(images)?;
    let (w, h) = (images[0].1, images[0].2);
    let cam = calibrate(&views, (w, h), &CalibrationParams::default()).map_err(|e| e.to_string())?;
    progress("calibrating the laser plane");
    let lviews: Vec<LaserView> = stripes
        .into_iter()
        .zip(&cam.camera_from_board)
        .map(|(stripe, pose)| LaserView {
            camera_from_board: *pose,
            stripe,
        })
        .collect();
    let plane = calibrate_plane(
        &cam.camera,
        &lviews,
        &PlaneCalibrationParams::for_checkerboard(10, 6, 20.0),
    )
    .map_err(|e| e.to_string())?;
    progress("calibrating hand-eye");
    let params = HandEyeParams {
        board_turn: Some(board_half_turn(10, 6, 20.0)),
        ..Default::default()
    };
    let he = calibrate_hand_eye(base_from_flange, &cam.camera_from_board, &params, None).map_err(|e| e.to_string())?;
    let used: Vec<usize> = (0..he.views.len()).filter(|&i| he.views[i].used).collect();
    let dev = used.iter().map(|&i| he.views[i].board_origin_deviation_mm).sum::<f64>() / used.len().max(1) as f64;
    let i = cam.camera.intrinsics;
    let figures = json!({
        "camera": {"fx": i.fx, "fy": i.fy, "cx": i.cx, "cy": i.cy, "distortion": cam.camera.distortion.to_array(),
                   "mean_reprojection_error_px": cam.mean_error_px, "views": views.len()},
        "laser_plane": {"normal": [plane.plane.normal.x, plane.plane.normal.y, plane.plane.normal.z],
                        "distance_mm": plane.plane.distance, "mean_abs_residual_mm": plane.inlier_stats.mean_abs},
        "hand_eye": {"translation_mm": [he.flange_from_camera.translation.vector.x, he.flange_from_camera.translation.vector.y, he.flange_from_camera.translation.vector.z],
                     "views_used": used.iter().map(|v| v + 1).collect::<Vec<_>>(), "mean_board_origin_deviation_mm": dev},
    });
    Ok((
        Calibration {
            sensor: LaserSensor::new(cam.camera, plane.plane),
            flange_from_camera: he.flange_from_camera,
        },
        figures,
    ))
}

fn extract(data: &[u8], w: usize, h: usize, extractor: &mut ProfileExtractor) -> Result<Vec<Point2<f64>>, String> {
    let view = ImageView::new(data, w, h, w).map_err(|e| e.to_string())?;
    let mut out = vec![ColumnResult::default(); w];
    extractor.extract(&view, &mut out).map_err(|e| e.to_string())?;
    Ok(stripe_pixels(&out))
}

fn run_simulated() -> Result<Outcome, String> {
    let rig = Rig::rig_2019();
    let target = BoardTarget::board_2019();
    progress("rendering 12 calibration views");
    let session = calibration_session(
        &rig,
        &target,
        &SessionParams {
            count: 12,
            seed: 1,
            board: BoardParams {
                supersample: 2,
                ..Default::default()
            },
            ..Default::default()
        },
    )
    .map_err(|e| e.to_string())?;
    let (w, h) = rig.camera.image_size;
    let mut extractor = ProfileExtractor::new(ProfileParams {
        method: Method::Cog {
            background: Background::Threshold,
        },
        threshold: 40,
        min_width: 2,
        ..Default::default()
    })
    .map_err(|e| e.to_string())?;
    let images: Vec<(Vec<u8>, usize, usize)> = session.views.iter().map(|v| (v.image.clone(), w, h)).collect();
    let mut stripes = Vec::new();
    for k in 0..session.views.len() {
        let frame = session
            .stripe_image(
                k,
                &StripeParams {
                    seed: k as u64,
                    ..Default::default()
                },
            )
            .map_err(|e| e.to_string())?;
        stripes.push(extract(&frame.to_u8(), w, h, &mut extractor)?);
    }
    let poses: Vec<Isometry3<f64>> = session.views.iter().map(|v| v.base_from_flange).collect();
    let (calibration, figures) = calibrate_all(&images, stripes, &poses)?;
    progress("scanning a single-V groove: 20 profiles, 5 mm apart");
    let spec = JointSpec::v_groove();
    let scan = scan_session(
        &rig,
        &spec,
        &SessionParams {
            count: 20,
            seed: 2,
            distance_mm: 560.0,
            ..Default::default()
        },
    )
    .map_err(|e| e.to_string())?;
    let profiles = scan
        .snaps
        .iter()
        .map(|s| extract(&s.image.to_u8(), w, h, &mut extractor))
        .collect::<Result<Vec<_>, _>>()?;
    let flange: Vec<Isometry3<f64>> = scan.snaps.iter().map(|s| s.base_from_flange).collect();
    let scanner = Scanner::new(calibration);
    let (cloud, report) = scanner.scan(&flange, &profiles).map_err(|e| e.to_string())?;
    let t = scan.truth;
    let reference = json!({"source": "simulator ground truth", "thickness_mm": t.thickness, "top_width_mm": t.top_width,
        "depth_mm": t.depth, "left_bevel_deg": t.bevels.0.to_degrees(), "right_bevel_deg": t.bevels.1.to_degrees(),
        "included_angle_deg": (t.bevels.0 + t.bevels.1).to_degrees(), "root_gap_mm": t.root_gap, "area_mm2": t.area});
    Ok(Outcome {
        calibration,
        figures,
        report,
        cloud,
        reference,
    })
}

fn run_recording(dir: &Path) -> Result<Outcome, String> {
    let cal_dir = dir.join("calibration");
    let robot = read_robot_poses(&cal_dir.join("robot_poses.csv")).map_err(|e| e.to_string())?;
    progress(&format!("reading {} calibration images", robot.len()));
    let mut images = Vec::new();
    let mut stripes = Vec::new();
    for r in &robot {
        let img = image::open(cal_dir.join(format!("images/{:02}.png", r.id)))
            .map_err(|e| e.to_string())?
            .into_luma8();
        images.push((img.as_raw().clone(), img.width() as usize, img.height() as usize));
        stripes.push(read_stripe_csv(&cal_dir.join(format!("laser/{:02}.csv", r.id))).map_err(|e| e.to_string())?);
    }
    let poses: Vec<Isometry3<f64>> = robot.iter().map(|r| r.base_from_flange).collect();
    let (calibration, figures) = calibrate_all(&images, stripes, &poses)?;
    progress("re-triangulating the recorded profiles with this calibration");
    // The recording's profiles are camera-frame points from 2019; the
    // MATLAB camera model they were made with gives back the camera's pixels.
    let matlab = matlab_camera_2019().map_err(|e| e.to_string())?;
    let scan = read_robot_poses(&dir.join("scan/flange_poses.csv")).map_err(|e| e.to_string())?;
    let profiles = scan
        .iter()
        .map(|s| read_profile_pixels(&dir.join(format!("scan/profiles/{:02}.csv", s.id)), &matlab))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let flange: Vec<Isometry3<f64>> = scan.iter().map(|s| s.base_from_flange).collect();
    let scanner = Scanner::new(calibration);
    let (cloud, report) = scanner.scan(&flange, &profiles).map_err(|e| e.to_string())?;
    let reference = json!({"source": "workpiece: caliper thickness, nominal groove", "thickness_mm": 15.01,
        "top_width_mm": 30.0, "left_bevel_deg": 45.0, "right_bevel_deg": 45.0, "included_angle_deg": 90.0,
        "thickness_2019_mm": 15.71});
    Ok(Outcome {
        calibration,
        figures,
        report,
        cloud,
        reference,
    })
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let (mut data, mut json_out, mut ply, mut ascii, mut save) = (None, false, None, false, None);
    let (mut pcd, mut ascii_pcd, mut report_dir) = (None, false, None);
    while let Some(a) = args.next() {
        match a.as_str() {
            "-h" | "--help" => {
                println!("{HELP}");
                return ExitCode::SUCCESS;
            }
            "--data" => data = args.next().map(PathBuf::from),
            "--json" => json_out = true,
            "--ply" => ply = args.next().map(PathBuf::from),
            "--ascii-ply" => ascii = true,
            "--pcd" => pcd = args.next().map(PathBuf::from),
            "--ascii-pcd" => ascii_pcd = true,
            "--report" => report_dir = args.next().map(PathBuf::from),
            "--save-calibration" => save = args.next().map(PathBuf::from),
            other => {
                eprintln!("error: unknown argument {other:?} (see --help)");
                return ExitCode::from(2);
            }
        }
    }
    let outcome = match &data {
        Some(dir) => run_recording(dir),
        None => run_simulated(),
    };
    let o = match outcome {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    if let Some(p) = &ply
        && let Err(e) = o.cloud.write_ply(p, !ascii)
    {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    let encoding = if ascii_pcd {
        PcdEncoding::Ascii
    } else {
        PcdEncoding::Binary
    };
    if let Some(p) = &pcd
        && let Err(e) = o.cloud.write_pcd(p, encoding, None)
    {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    if let Some(dir) = &report_dir
        && let Err(e) = groove_section(&o.report, &o.cloud, &ReportParams::default())
            .and_then(|s| write_report(dir, "scan_groove", vec![s]))
    {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    if let Some(p) = &save
        && let Err(e) = o.calibration.save(p)
    {
        eprintln!("error: {e}");
        return ExitCode::FAILURE;
    }
    let med = |p: GrooveParameter| o.report.stats.get(&p).map(|s| s.median);
    let per: Vec<_> = o
        .report
        .profiles
        .iter()
        .enumerate()
        .map(|(k, p)| match p {
            Ok(Joint::Fillet(f)) => json!({"snap": k + 1, "class": "Fillet", "corner_mm": [f.corner.x, f.corner.y],
                "included_angle_deg": f.included_angle.to_degrees(), "bisector": [f.bisector.x, f.bisector.y],
                "standard_errors": {"corner_mm": f.corner_standard_error, "included_angle_deg": f.included_angle_standard_error.to_degrees()}}),
            Ok(Joint::Groove(m)) => {
                let se = |p: GrooveParameter| m.standard_error(p).unwrap_or(0.0);
                json!({"snap": k + 1, "class": format!("{:?}", m.class), "top_width_mm": m.top_width, "depth_mm": m.depth,
                "bottom_radius_mm": m.bottom_radius, "root_gap_mm": m.root_gap,
                "left_bevel_deg": m.left_bevel.to_degrees(), "right_bevel_deg": m.right_bevel.to_degrees(),
                "area_mm2": m.area, "thickness_mm": m.thickness, "misalignment_mm": m.misalignment,
                "standard_errors": {"top_width_mm": se(GrooveParameter::TopWidth), "depth_mm": se(GrooveParameter::Depth),
                    "left_bevel_deg": se(GrooveParameter::LeftBevel), "right_bevel_deg": se(GrooveParameter::RightBevel),
                    "area_mm2": se(GrooveParameter::Area), "thickness_mm": se(GrooveParameter::Thickness)}})
            }
            Err(e) => json!({"snap": k + 1, "error": e.to_string()}),
        })
        .collect();
    let measured = o.report.profiles.iter().filter(|p| p.is_ok()).count();
    let v3 = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
    let seam: Vec<_> = o
        .report
        .seam
        .iter()
        .map(|p| {
            json!({"snap": p.snap + 1, "root_mm": v3(&p.root.coords), "smoothed_root_mm": v3(&p.smoothed_root.coords),
                "centre_mm": v3(&p.centre.coords), "tangent": v3(&p.tangent), "normal": v3(&p.normal),
                "bisector": v3(&p.bisector), "off_seam": p.off_seam})
        })
        .collect();
    if json_out {
        println!(
            "{}",
            json!({"thickness_mm": med(GrooveParameter::Thickness), "top_width_mm": med(GrooveParameter::TopWidth), "depth_mm": med(GrooveParameter::Depth),
                "included_angle_deg": med(GrooveParameter::IncludedAngle), "left_bevel_deg": med(GrooveParameter::LeftBevel),
                "right_bevel_deg": med(GrooveParameter::RightBevel), "root_gap_mm": med(GrooveParameter::RootGap), "area_mm2": med(GrooveParameter::Area),
                "misalignment_mm": med(GrooveParameter::Misalignment), "profiles_measured": measured, "profiles": per, "seam": seam,
                "points": o.cloud.points.len(), "calibration": o.figures, "reference": o.reference})
        );
    } else {
        println!("calibration: {}", o.figures);
        println!(
            "{} of {} profiles with a groove, {} points",
            measured,
            o.report.profiles.len(),
            o.cloud.points.len()
        );
        println!("{:<20} {:>12} {:>12}", "median over profiles", "measured", "reference");
        let r = &o.reference;
        let row = |name: &str, v: Option<f64>, key: &str| {
            let reference = r[key].as_f64().map_or("-".to_string(), |x| format!("{x:.3}"));
            println!(
                "{name:<20} {:>12} {:>12}",
                v.map_or("-".to_string(), |x| format!("{x:.3}")),
                reference
            );
        };
        row("thickness (mm)", med(GrooveParameter::Thickness), "thickness_mm");
        row("top width (mm)", med(GrooveParameter::TopWidth), "top_width_mm");
        row("depth (mm)", med(GrooveParameter::Depth), "depth_mm");
        row("left bevel (°)", med(GrooveParameter::LeftBevel), "left_bevel_deg");
        row("right bevel (°)", med(GrooveParameter::RightBevel), "right_bevel_deg");
        row(
            "included (°)",
            med(GrooveParameter::IncludedAngle),
            "included_angle_deg",
        );
        row("area (mm²)", med(GrooveParameter::Area), "area_mm2");
        row(
            "misalignment (mm)",
            med(GrooveParameter::Misalignment),
            "misalignment_mm",
        );
        row("root gap (mm)", med(GrooveParameter::RootGap), "root_gap_mm");
    }
    ExitCode::SUCCESS
}
