//! Writes a complete simulated session in the layout of kr16-vgroove-2019.
//!
//! ```text
//! cargo run --release --example simulate -- --scene v-groove --out DIR
//! ```

use std::fmt::Write as _;
use std::path::Path;
use std::process::ExitCode;

use nalgebra::Isometry3;
use serde_json::json;
use weldscan::sim::{
    BoardTarget, JointKind, JointSpec, Rig, SessionParams, build_joint, calibration_session, scan_session,
};

const HELP: &str = "\
simulate: a complete simulated session with exact ground truth

USAGE:
    simulate --scene SCENE --out DIR [--views N] [--snaps N] [--seed S]

OPTIONS:
    --scene SCENE   v-groove | single-bevel | double-v | u-groove | fillet (a T-joint,
                    scanned from the side: sensor rolled 45° about the seam, aimed at
                    the web's left foot; the grooves are scanned straight down)
    --out DIR       output folder (created)
    --views N       calibration views (default 12)
    --snaps N       scan snaps, 5 mm apart along the seam (default 20)
    --seed S        seed of poses and noise (default 0)
    -h, --help      this text

WRITES (layout of kr16-vgroove-2019; translations in metres in the CSVs):
    calibration/images/NN.png        board images with the laser line across them
    calibration/laser/NN.csv         u,v exact stripe row per column (v = 0: none)
    calibration/robot_poses.csv      view,q1..q6,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz
    scan/images/NN.png               stripe images
    scan/profiles/NN.csv             x,y,z exact stripe points in the camera frame (mm)
    scan/flange_poses.csv            snap,r11,...,tz
    ground_truth.json                camera, laser plane, flange_from_camera, base_from_board,
                                     base_from_workpiece, joint and groove truth, scan (aim_mm
                                     in the cross-section, tilt_deg, distance_mm)";

fn pose_row(p: &Isometry3<f64>) -> String {
    let m = p.to_homogeneous();
    let mut s = String::new();
    for i in 0..3 {
        for j in 0..3 {
            let _ = write!(s, ",{}", m[(i, j)]);
        }
        let _ = write!(s, ",{}", m[(i, 3)] / 1000.0);
    }
    s
}

fn matrix_json(p: &Isometry3<f64>) -> serde_json::Value {
    let m = p.to_homogeneous();
    json!(
        (0..4)
            .map(|i| (0..4).map(|j| m[(i, j)]).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    )
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
}

fn png(path: &Path, data: &[u8], w: usize, h: usize) -> Result<(), String> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    image::save_buffer(path, data, w as u32, h as u32, image::ExtendedColorType::L8)
        .map_err(|e| format!("{}: {e}", path.display()))
}

fn run() -> Result<(), String> {
    let (mut scene, mut out, mut views, mut snaps, mut seed) = (None, None, 12usize, 20usize, 0u64);
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut val = |n: &str| it.next().ok_or(format!("{n} needs a value"));
        match a.as_str() {
            "-h" | "--help" => {
                println!("{HELP}");
                return Ok(());
            }
            "--scene" => scene = Some(val("--scene")?),
            "--out" => out = Some(val("--out")?),
            "--views" => views = val("--views")?.parse().map_err(|e| format!("--views: {e}"))?,
            "--snaps" => snaps = val("--snaps")?.parse().map_err(|e| format!("--snaps: {e}"))?,
            "--seed" => seed = val("--seed")?.parse().map_err(|e| format!("--seed: {e}"))?,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
    let scene = scene.ok_or("missing --scene (see --help)")?;
    let out = std::path::PathBuf::from(out.ok_or("missing --out (see --help)")?);
    let kind = match scene.as_str() {
        "v-groove" => JointKind::SingleV,
        "single-bevel" => JointKind::SingleBevel,
        "double-v" => JointKind::DoubleV,
        "u-groove" => JointKind::U,
        "fillet" => JointKind::Fillet,
        other => return Err(format!("unknown --scene {other:?} (see --help)")),
    };
    let spec = JointSpec {
        kind,
        ..JointSpec::v_groove()
    };
    let rig = Rig::rig_2019();
    let target = BoardTarget::board_2019();
    eprintln!("rendering {views} calibration views …");
    let cal = calibration_session(
        &rig,
        &target,
        &SessionParams {
            count: views,
            seed,
            ..Default::default()
        },
    )
    .map_err(|e| e.to_string())?;
    let (w, h) = rig.camera.image_size;
    let mut robot_csv = String::from("view,q1,q2,q3,q4,q5,q6,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n");
    for (k, v) in cal.views.iter().enumerate() {
        let n = k + 1;
        png(&out.join(format!("calibration/images/{n:02}.png")), &v.image, w, h)?;
        let mut laser = String::from("u,v\n");
        for (u, t) in v.stripe.iter().enumerate() {
            let _ = writeln!(laser, "{u},{:.6}", t.map_or(0.0, |t| t.row));
        }
        write(&out.join(format!("calibration/laser/{n:02}.csv")), &laser)?;
        let q = v.joints;
        let _ = writeln!(
            robot_csv,
            "{n},{},{},{},{},{},{}{}",
            q[0],
            q[1],
            q[2],
            q[3],
            q[4],
            q[5],
            pose_row(&v.base_from_flange)
        );
    }
    write(&out.join("calibration/robot_poses.csv"), &robot_csv)?;
    eprintln!("rendering {snaps} scan snaps of a {scene} …");
    // Grooves are scanned straight down; a fillet's corner from the side:
    // the sensor rolled 45° about the seam, aimed at the web's left foot,
    // 640 mm away (the laser line then crosses the image's middle rows).
    let side = match kind {
        JointKind::Fillet => {
            let corner = build_joint(&spec).map_err(|e| e.to_string())?.1.left_edge;
            SessionParams {
                aim: (corner.x, corner.y),
                tilt: -45f64.to_radians(),
                distance_mm: 640.0,
                ..Default::default()
            }
        }
        _ => SessionParams::default(),
    };
    let scan = scan_session(
        &rig,
        &spec,
        &SessionParams {
            count: snaps,
            seed,
            ..side
        },
    )
    .map_err(|e| e.to_string())?;
    let mut flange_csv = String::from("snap,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n");
    for (k, s) in scan.snaps.iter().enumerate() {
        let n = k + 1;
        png(&out.join(format!("scan/images/{n:02}.png")), &s.image.to_u8(), w, h)?;
        let mut prof = String::from("x,y,z\n");
        for t in s.image.truth.iter().flatten() {
            let _ = writeln!(
                prof,
                "{:.6},{:.6},{:.6}",
                t.point_camera.x, t.point_camera.y, t.point_camera.z
            );
        }
        write(&out.join(format!("scan/profiles/{n:02}.csv")), &prof)?;
        let _ = writeln!(flange_csv, "{n}{}", pose_row(&s.base_from_flange));
    }
    write(&out.join("scan/flange_poses.csv"), &flange_csv)?;
    let i = rig.camera.intrinsics;
    let t = scan.truth;
    let truth = json!({
        "camera": {"image_size": [w, h], "fx": i.fx, "fy": i.fy, "cx": i.cx, "cy": i.cy, "skew": i.skew,
                   "distortion": rig.camera.distortion.to_array(), "pixels": "0-based"},
        "laser_plane": {"normal": [rig.laser_plane.normal.x, rig.laser_plane.normal.y, rig.laser_plane.normal.z],
                        "distance_mm": rig.laser_plane.distance},
        "flange_from_camera": matrix_json(&rig.flange_from_camera),
        "base_from_board": matrix_json(&cal.base_from_board),
        "board": {"cols": target.cols, "rows": target.rows, "square_mm": target.square_mm},
        "base_from_workpiece": matrix_json(&scan.base_from_workpiece),
        "joint": {"kind": scene, "thickness_mm": spec.thickness, "left_bevel_deg": spec.left_bevel.to_degrees(),
                  "right_bevel_deg": spec.right_bevel.to_degrees(), "root_gap_mm": spec.root_gap,
                  "root_face_mm": spec.root_face, "misalignment_mm": spec.misalignment, "length_mm": spec.length},
        "scan": {"aim_mm": [side.aim.0, side.aim.1], "tilt_deg": side.tilt.to_degrees(), "distance_mm": side.distance_mm},
        "groove": {"top_width_mm": t.top_width, "depth_mm": t.depth, "left_bevel_deg": t.bevels.0.to_degrees(),
                   "right_bevel_deg": t.bevels.1.to_degrees(), "root_gap_mm": t.root_gap, "root_face_mm": t.root_face,
                   "misalignment_mm": t.misalignment, "area_mm2": t.area, "thickness_mm": t.thickness},
    });
    write(
        &out.join("ground_truth.json"),
        &serde_json::to_string_pretty(&truth).map_err(|e| e.to_string())?,
    )?;
    println!(
        "wrote {} calibration views and {} scan snaps to {}",
        cal.views.len(),
        scan.snaps.len(),
        out.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
