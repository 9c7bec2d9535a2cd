//! Hand-eye calibration (eye-in-hand) from board images and robot poses.
//!
//! ```text
//! cargo run --release --example calibrate_hand_eye -- --camera camera.json --robot robot_poses.csv --images DIR [--robot-units m|mm] [--robot-format matrix|quaternion] [--method park|tsai|daniilidis|andreff|refined|reprojection] [--out handeye.json|handeye.yaml [--force]] [--report DIR] [--json]
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use nalgebra::Isometry3;
use serde_json::json;
use weldscan::calibration_file::CameraFile;
use weldscan::camera::{DetectParams, GrayImage, PlanarView, detect_checkerboard, planar_target_pose};
use weldscan::formats::report::{hand_eye_section, write_report};
use weldscan::formats::{CameraFormat, hand_eye_to_yaml, read_robot_poses_as};
use weldscan::handeye::{
    HandEyeParams, Method, Refinement, board_half_turn, calibrate_hand_eye, chain_reprojection_error, turn_view,
};
use weldscan::recording::PoseLayout;
use weldscan::recording::list_images;

mod cli;

const HELP: &str = "\
calibrate_hand_eye: flange_from_camera from board images and robot flange poses

USAGE:
    calibrate_hand_eye --camera camera.json --robot robot_poses.csv --images DIR
                       [--board COLSxROWS] [--square MM] [--robot-units m|mm]
                       [--method park|tsai|daniilidis|andreff|refined|reprojection]
                       [--robot-format matrix|quaternion] [--out handeye.json|.yaml]
                       [--report DIR] [--force] [--json]

OPTIONS:
    --camera FILE       camera file written by calibrate_camera --out
    --robot FILE        flange poses, one row per view, in the layout of
                        kr16-vgroove-2019/calibration/robot_poses.csv (view, [q1..q6],
                        r11 r12 r13 tx r21 r22 r23 ty r31 r32 r33 tz)
    --images DIR        the board images, sorted by name, one per robot row
    --board CxR         inner corners, each 2 to 100 (default 10x6)
    --square MM         square size in mm, above 0 and at most 1000 (default 20)
    --robot-units U     unit of the robot translations: m (default) or mm
    --robot-format F    matrix (default: the columns above) or quaternion: columns
                        x,y,z,qx,qy,qz,qw (translation, unit quaternion), optionally
                        after an identifier column, header optional
    --method M          park, tsai, daniilidis, andreff: that closed form alone;
                        refined (default): Park-Martin then AX = ZB refinement on SE(3);
                        reprojection: Park-Martin then AX = ZB by corner reprojection
    --out FILE          write {format: weldscan-handeye, version: 1, flange_from_camera};
                        checked before the calibration runs: not an input, folder writable
                        .yml/.yaml: ROS-style YAML, translation in metres and
                        rotation as a quaternion (x, y, z, w), parent_frame flange,
                        child_frame camera
    --report DIR        write SVG pictures and DIR/index.html: board-origin deviation
                        per view, left-out views with their reasons
    --force             replace an existing --out file or a non-empty --report folder
    --json              print one JSON object: method, flange_from_camera {rotation,
                        translation_mm}, base_from_board, views: [{view, used, reason,
                        turned, board_origin_deviation_mm, chain_reprojection_error_px}],
                        pairs_used, pairs_left_out, conditioning
    -h, --help          this text

Views whose board pose disagrees with the others are left out and named.";

fn pose_json(p: &Isometry3<f64>) -> serde_json::Value {
    let r = p.rotation.to_rotation_matrix();
    let m = r.matrix();
    json!({
        "rotation": [[m[(0,0)], m[(0,1)], m[(0,2)]], [m[(1,0)], m[(1,1)], m[(1,2)]], [m[(2,0)], m[(2,1)], m[(2,2)]]],
        "translation_mm": [p.translation.vector.x, p.translation.vector.y, p.translation.vector.z],
    })
}

struct Args {
    camera: PathBuf,
    robot: PathBuf,
    images: PathBuf,
    out: Option<PathBuf>,
    force: bool,
    cols: usize,
    rows: usize,
    square: f64,
    to_mm: f64,
    robot_format: PoseLayout,
    report: Option<PathBuf>,
    method_name: String,
    method: Method,
    refinement: Refinement,
    json: bool,
}

fn parse_args() -> Result<Option<Args>, String> {
    let (mut camera, mut robot, mut images, mut out, mut force) = (None, None, None, None, false);
    let (mut cols, mut rows, mut square, mut to_mm) = (10usize, 6usize, 20.0f64, 1000.0f64);
    let (mut method_name, mut json) = ("refined".to_string(), false);
    let (mut robot_format, mut report) = (PoseLayout::Matrix, None);
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        match a.as_str() {
            "-h" | "--help" => return Ok(None),
            "--camera" => camera = Some(PathBuf::from(cli::value(&mut it, "--camera", "a file")?)),
            "--robot" => robot = Some(PathBuf::from(cli::value(&mut it, "--robot", "a file")?)),
            "--images" => images = Some(PathBuf::from(cli::value(&mut it, "--images", "a folder")?)),
            "--out" => out = Some(PathBuf::from(cli::value(&mut it, "--out", "a file")?)),
            "--force" => force = true,
            "--board" => (cols, rows) = cli::board(&cli::value(&mut it, "--board", "COLSxROWS")?)?,
            "--square" => square = cli::square(&cli::value(&mut it, "--square", "a size in mm")?)?,
            "--robot-units" => {
                to_mm = match cli::value(&mut it, "--robot-units", "m or mm")?.as_str() {
                    "m" => 1000.0,
                    "mm" => 1.0,
                    other => return Err(format!("unknown --robot-units \"{other}\": use m or mm")),
                }
            }
            "--robot-format" => {
                robot_format = cli::value(&mut it, "--robot-format", "matrix or quaternion")?
                    .parse::<PoseLayout>()
                    .map_err(|e| format!("--robot-format: {e}"))?
            }
            "--report" => report = Some(PathBuf::from(cli::value(&mut it, "--report", "a folder")?)),
            "--method" => method_name = cli::value(&mut it, "--method", "a name")?,
            "--json" => json = true,
            other => return Err(format!("unknown argument \"{other}\" (see --help)")),
        }
    }
    let (method, refinement) = match method_name.as_str() {
        "park" => (Method::ParkMartin, Refinement::None),
        "tsai" => (Method::TsaiLenz, Refinement::None),
        "daniilidis" => (Method::Daniilidis, Refinement::None),
        "andreff" => (Method::Andreff, Refinement::None),
        "refined" => (Method::ParkMartin, Refinement::AxZb),
        "reprojection" => (Method::ParkMartin, Refinement::Reprojection),
        other => {
            return Err(format!(
                "unknown --method \"{other}\": use park, tsai, daniilidis, andreff, refined or reprojection"
            ));
        }
    };
    Ok(Some(Args {
        camera: camera.ok_or("missing --camera (see --help)")?,
        robot: robot.ok_or("missing --robot (see --help)")?,
        images: images.ok_or("missing --images (the board poses come from the images; see --help)")?,
        out,
        force,
        cols,
        rows,
        square,
        to_mm,
        robot_format,
        report,
        method_name,
        method,
        refinement,
        json,
    }))
}

fn run(args: &Args) -> Result<(), String> {
    let (cols, rows, square) = (args.cols, args.rows, args.square);
    let files = list_images(&args.images).map_err(|e| e.to_string())?;
    let mut inputs: Vec<&Path> = vec![&args.camera, &args.robot, &args.images];
    inputs.extend(files.iter().map(PathBuf::as_path));
    let outputs: Vec<&Path> = args.out.iter().map(PathBuf::as_path).collect();
    cli::check_outputs(&outputs, &inputs, args.force)?;
    if let Some(dir) = &args.report {
        cli::check_output_folder(dir, &inputs, args.force)?;
    }
    let camera = CameraFile::load(&args.camera)
        .map_err(|e| e.to_string())?
        .camera()
        .map_err(|e| format!("{}: {e}", args.camera.display()))?;
    cli::check_camera(&camera, &args.camera)?;
    let robot = read_robot_poses_as(&args.robot, args.robot_format, args.to_mm).map_err(|e| e.to_string())?;
    if files.len() != robot.len() {
        return Err(format!(
            "{} holds {} images but {} holds {} robot poses: give one pose per image",
            args.images.display(),
            files.len(),
            args.robot.display(),
            robot.len()
        ));
    }
    let (mut a, mut b, mut views, mut ids) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut skipped = Vec::new();
    for (path, rec) in files.iter().zip(&robot) {
        let img = cli::open_gray_for(path, &camera, &args.camera)?;
        let (w, h) = (img.width() as usize, img.height() as usize);
        let gray = GrayImage::new(img.as_raw(), w, h, w).map_err(|e| e.to_string())?;
        match detect_checkerboard(&gray, &DetectParams::new(cols, rows)) {
            Ok(board) => {
                let (object, image) = board.usable(square);
                let view = PlanarView { object, image };
                let (pose, _) = planar_target_pose(&camera, &view).map_err(|e| format!("{}: {e}", path.display()))?;
                a.push(rec.base_from_flange);
                b.push(pose);
                views.push(view);
                ids.push(rec.id);
            }
            Err(e) => skipped.push(json!({"view": rec.id, "used": false, "reason": format!("no board: {e}")})),
        }
    }
    let board_turn = ((cols + 1) % 2 == (rows + 1) % 2).then(|| board_half_turn(cols, rows, square));
    let params = HandEyeParams {
        method: args.method,
        refinement: args.refinement,
        board_turn,
        ..Default::default()
    };
    let he = calibrate_hand_eye(&a, &b, &params, Some((&camera, &views))).map_err(|e| e.to_string())?;
    let chain: Vec<f64> = (0..a.len())
        .map(|i| {
            let v = turn_view(&views[i], he.views[i].turned, &params);
            chain_reprojection_error(&he.flange_from_camera, &he.base_from_board, &camera, &a[i], &v)
        })
        .collect();
    if let Some(path) = &args.out {
        let text = if CameraFormat::from_path(path) == Some(CameraFormat::OpenCv) {
            hand_eye_to_yaml(&he.flange_from_camera, "flange", "camera")
        } else {
            let doc = json!({"format": "weldscan-handeye", "version": 1, "flange_from_camera": pose_json(&he.flange_from_camera)});
            serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?
        };
        cli::write_atomic(path, text.as_bytes())?;
    }
    if let Some(dir) = &args.report {
        let labels: Vec<String> = ids.iter().map(|id| id.to_string()).collect();
        let section = hand_eye_section(&he, &labels).map_err(|e| e.to_string())?;
        write_report(dir, "calibrate_hand_eye", vec![section]).map_err(|e| e.to_string())?;
    }
    let method_name = &args.method_name;
    if args.json {
        let mut view_json: Vec<serde_json::Value> = he
            .views
            .iter()
            .enumerate()
            .map(|(i, v)| {
                json!({"view": ids[i], "used": v.used, "reason": v.reason.map(|r| r.to_string()), "turned": v.turned,
                       "board_origin_deviation_mm": v.board_origin_deviation_mm,
                       "chain_reprojection_error_px": chain[i]})
            })
            .collect();
        view_json.extend(skipped);
        println!(
            "{}",
            json!({"method": method_name, "flange_from_camera": pose_json(&he.flange_from_camera),
                   "base_from_board": pose_json(&he.base_from_board), "views": view_json,
                   "pairs_used": he.pairs.0, "pairs_left_out": he.pairs.1, "conditioning": he.conditioning})
        );
    } else {
        let t = he.flange_from_camera.translation.vector;
        println!(
            "method {method_name}: flange_from_camera translation ({:.3}, {:.3}, {:.3}) mm",
            t.x, t.y, t.z
        );
        println!("{}", he.flange_from_camera.to_homogeneous());
        for (i, v) in he.views.iter().enumerate() {
            match &v.reason {
                None => println!(
                    "  view {}: used, board origin {:.3} mm from the median, chain reprojection {:.3} px",
                    ids[i], v.board_origin_deviation_mm, chain[i]
                ),
                Some(r) => println!("  view {}: left out ({r})", ids[i]),
            }
        }
        for s in &skipped {
            println!("  view {}: {}", s["view"], s["reason"]);
        }
        println!(
            "motion pairs used {}, left out {} (rotation limits); conditioning {:.3}",
            he.pairs.0, he.pairs.1, he.conditioning
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    cli::run_cli(HELP, parse_args, run)
}
