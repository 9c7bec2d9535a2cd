//! Writes a complete simulated session (a shell over
//! `weldscan::session::write_simulated_session`).
//!
//! ```text
//! cargo run --release --example simulate -- --scene v-groove --out DIR [--board 9x6 --square 20]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use weldscan::session::{SimulatedSession, scene_joint, write_simulated_session};
use weldscan::sim::JointKind;

mod cli;

/// Most calibration views accepted.
const MAX_VIEWS: usize = 200;
/// Most scan snaps accepted.
const MAX_SNAPS: usize = 2000;

const HELP: &str = "\
simulate: a complete simulated session with exact ground truth

USAGE:
    simulate --scene SCENE --out DIR [--board CxR] [--square MM] [--views N] [--snaps N]
             [--seed S] [--stripe-row-origin 0|1] [--force]

OPTIONS:
    --scene SCENE   v-groove (15 mm plate, 45° bevels) | single-bevel (1 mm root gap) |
                    double-v | u-groove (25° walls, 5 mm radius; both with a 2 mm root
                    face) | fillet (a T-joint, scanned from the side: sensor rolled 45°
                    about the seam, aimed at the web's left foot; the grooves are
                    scanned straight down)
    --out DIR       output folder: new or empty (created), or any folder with --force
    --board CxR     board inner corners (default 10x6)
    --square MM     board square size (default 20)
    --views N       calibration views, 3..=200 (default 12)
    --snaps N       scan snaps, 5 mm apart along the seam, 1..=2000 (default 20)
    --seed S        seed of poses and noise (default 0)
    --stripe-row-origin R  rows of the written stripe files count from R (0 or 1,
                    default 0); declared in session.json
    --force         write into a folder that is not empty
    -h, --help      this text

WRITES (layout of kr16-vgroove-2019; translations in metres in the CSVs):
    session.json                     the manifest describing all of it (board, stripe row
                                     origin, extraction settings, scan source images, the
                                     points' camera)
    calibration/images/NN.png        board images with the laser line across them
    calibration/laser/NN.csv         u,v exact stripe row per column (v = 0: none)
    calibration/robot_poses.csv      view,q1..q6,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz
    scan/images/NN.png               stripe images
    scan/profiles/NN.csv             x,y,z exact stripe points in the camera frame (mm)
    scan/profiles_camera.json        the camera that made them (weldscan-camera file)
    scan/flange_poses.csv            snap,r11,...,tz
    ground_truth.json                camera, laser plane, flange_from_camera, base_from_board,
                                     base_from_workpiece, board, joint and groove truth, scan
                                     (aim_mm in the cross-section, tilt_deg, distance_mm)";

fn parse() -> Result<Option<(PathBuf, SimulatedSession, bool)>, String> {
    let mut spec = SimulatedSession::default();
    let (mut scene, mut out, mut force) = (None, None, false);
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut val = |n: &str| match it.next() {
            Some(v) if !v.is_empty() && !v.starts_with("--") => Ok(v),
            _ => Err(format!("{n} needs a value (see --help)")),
        };
        match a.as_str() {
            "-h" | "--help" => return Ok(None),
            "--scene" => scene = Some(val("--scene")?),
            "--out" => out = Some(val("--out")?),
            "--board" => (spec.board.cols, spec.board.rows) = cli::board(&val("--board")?)?,
            "--square" => spec.board.square_mm = cli::square(&val("--square")?)?,
            "--views" => spec.views = cli::count_in("--views", &val("--views")?, 3, MAX_VIEWS)?,
            "--snaps" => spec.snaps = cli::count_in("--snaps", &val("--snaps")?, 1, MAX_SNAPS)?,
            "--seed" => spec.seed = val("--seed")?.parse().map_err(|e| format!("--seed: {e}"))?,
            "--stripe-row-origin" => {
                spec.stripe_row_origin = match val("--stripe-row-origin")?.as_str() {
                    "0" => 0.0,
                    "1" => 1.0,
                    other => return Err(format!("--stripe-row-origin {other:?}: 0 or 1")),
                }
            }
            "--force" => force = true,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
    spec.joint = scene_joint(match scene.ok_or("missing --scene (see --help)")?.as_str() {
        "v-groove" => JointKind::SingleV,
        "single-bevel" => JointKind::SingleBevel,
        "double-v" => JointKind::DoubleV,
        "u-groove" => JointKind::U,
        "fillet" => JointKind::Fillet,
        other => return Err(format!("unknown --scene {other:?} (see --help)")),
    });
    let out = PathBuf::from(out.ok_or("missing --out (see --help)")?);
    Ok(Some((out, spec, force)))
}

fn run((out, spec, force): &(PathBuf, SimulatedSession, bool)) -> Result<(), String> {
    cli::check_output_folder(out, &[], *force)?;
    eprintln!(
        "rendering {} calibration views and {} scan snaps …",
        spec.views, spec.snaps
    );
    write_simulated_session(out, spec).map_err(|e| e.to_string())?;
    println!(
        "wrote {} calibration views and {} scan snaps to {}",
        spec.views,
        spec.snaps,
        out.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    cli::run_cli(HELP, parse, run)
}
