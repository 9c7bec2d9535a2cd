//! Writes a complete simulated session (a shell over
//! `weldscan::session::write_simulated_session`).
//!
//! ```text
//! cargo run --release --example simulate -- --scene v-groove --out DIR [--board 9x6 --square 20]
//! cargo run --release --example simulate -- --scene iso:y --seed 7 --out DIR
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use weldscan::recording::PoseLayout;
use weldscan::session::{Manifest, SimulatedScene, SimulatedSession, iso_scene, scene_joint, write_simulated_session};
use weldscan::sim::{IsoClass, JointKind};

mod cli;

/// Most calibration views accepted.
const MAX_VIEWS: usize = 200;
/// Most scan snaps accepted.
const MAX_SNAPS: usize = 2000;

const HELP: &str = "\
simulate: a complete simulated session with exact ground truth

USAGE:
    simulate --scene SCENE --out DIR [--board CxR] [--square MM] [--views N] [--snaps N]
             [--seed S] [--stripe-row-origin 0|1] [--robot-units m|mm]
             [--pose-layout matrix|quaternion] [--plain] [--force]

OPTIONS:
    --scene SCENE   v-groove (15 mm plate, 45° bevels) | single-bevel (1 mm root gap) |
                    double-v | u-groove (25° walls, 5 mm radius; both with a 2 mm root
                    face) | fillet (a T-joint, scanned from the side: sensor rolled 45°
                    about the seam, aimed at the web's left foot; the grooves are
                    scanned straight down from 600 mm) |
                    iso:CLASS, CLASS one of i, v, y, single_bevel, u, j, double_v,
                    double_bevel, fillet, lap: an ISO 9692-1 joint with dimensions drawn
                    from --seed (t 6-40 mm, included angle 30-90°, gap 0-4 (closed,
                    0, with probability 0.15 but for I), root face 0-3, radius 3-8,
                    hi-lo 0-2), finite plates (their edges and the
                    support beside them in view; table or bars), the seam bent with
                    probability 0.3, earlier passes 0.3, a tack 0.2; grooves scanned
                    straight down from 560 mm, T and lap corners from the side
    --out DIR       output folder: new or empty (created), or any folder with --force
    --board CxR     board inner corners (default 10x6)
    --square MM     board square size (default 20)
    --views N       calibration views, 3..=200 (default 12)
    --snaps N       scan snaps, 5 mm apart along the seam, 1..=2000 (default 20)
    --seed S        seed of poses and noise (default 0)
    --stripe-row-origin R  rows of the written stripe files count from R (0 or 1,
                    default 0); declared in session.json
    --robot-units U translations of the robot files in m (default) or mm; declared
    --pose-layout L matrix (default: q1..q6 and the top three matrix rows, as the
                    recording) or quaternion (x,y,z,qx,qy,qz,qw); declared
    --plain         iso scenes: a straight seam, no passes, no tack
    --force         replace the earlier simulated session in a folder that is not
                    empty (it must hold a weldscan session.json): the new session
                    is written beside it and swapped in, no old file stays
    -h, --help      this text

WRITES (layout of kr16-vgroove-2019; translations in --robot-units):
    session.json                     the manifest describing all of it (board, stripe row
                                     origin, extraction settings, scan source images, the
                                     points' camera)
    calibration/images/NN.png        board images with the laser line across them
    calibration/laser/NN.csv         u,v exact stripe row per column (v = 0: none)
    calibration/robot_poses.csv      view,q1..q6,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz
                                     (or view,x,y,z,qx,qy,qz,qw)
    scan/images/NN.png               stripe images
    scan/profiles/NN.csv             x,y,z exact stripe points in the camera frame (mm)
    scan/profiles_camera.json        the camera that made them (weldscan-camera file)
    scan/flange_poses.csv            snap,r11,...,tz (or snap,x,y,z,qx,qy,qz,qw)
    scan/profile_truth.json          per snap: snap, s_mm, class, and thickness_mm,
                                     top_width_mm, ... in scan_groove's JSON names: the
                                     exact section each snap's laser line crosses at its aim
    ground_truth.json                camera, laser plane, flange_from_camera, base_from_board,
                                     base_from_workpiece, board, joint, scan (aim_mm in the
                                     cross-section, tilt_deg, distance_mm, step_mm) and groove:
                                     the median over the snaps of profile_truth.json's values
                                     (scan_groove's reference)";

fn parse() -> Result<Option<(PathBuf, SimulatedSession, bool)>, String> {
    let mut spec = SimulatedSession::default();
    let (mut scene, mut out, mut force, mut plain) = (None, None, false, false);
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
            "--robot-units" => spec.robot_units = cli::parse("--robot-units", &val("--robot-units")?)?,
            "--pose-layout" => {
                let v = val("--pose-layout")?;
                spec.pose_layout = v
                    .parse::<PoseLayout>()
                    .map_err(|_| format!("--pose-layout {v:?}: matrix or quaternion"))?
            }
            "--plain" => plain = true,
            "--force" => force = true,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
    let scene = scene.ok_or("missing --scene (see --help)")?;
    spec.scene = if let Some(class) = scene.strip_prefix("iso:") {
        let class = IsoClass::ALL
            .into_iter()
            .find(|c| c.key() == class)
            .ok_or_else(|| format!("unknown --scene {scene:?}: iso classes are i, v, y, single_bevel, u, j, double_v, double_bevel, fillet, lap"))?;
        SimulatedScene::Workpiece(Box::new(
            iso_scene(class, spec.snaps, spec.seed, plain).map_err(|e| e.to_string())?,
        ))
    } else {
        if plain {
            return Err("--plain applies to iso:CLASS scenes only".into());
        }
        SimulatedScene::Joint(scene_joint(match scene.as_str() {
            "v-groove" => JointKind::SingleV,
            "single-bevel" => JointKind::SingleBevel,
            "double-v" => JointKind::DoubleV,
            "u-groove" => JointKind::U,
            "fillet" => JointKind::Fillet,
            other => return Err(format!("unknown --scene {other:?} (see --help)")),
        }))
    };
    let out = PathBuf::from(out.ok_or("missing --out (see --help)")?);
    Ok(Some((out, spec, force)))
}

fn run((out, spec, force): &(PathBuf, SimulatedSession, bool)) -> Result<(), String> {
    cli::check_output_folder(out, &[], *force)?;
    let occupied = std::fs::read_dir(out).is_ok_and(|mut d| d.next().is_some());
    if occupied {
        check_replaceable(out)?;
    }
    eprintln!(
        "rendering {} calibration views and {} scan snaps …",
        spec.views, spec.snaps
    );
    if occupied {
        replace_session(out, spec)?;
    } else {
        write_simulated_session(out, spec).map_err(|e| e.to_string())?;
    }
    println!(
        "wrote {} calibration views and {} scan snaps to {}",
        spec.views,
        spec.snaps,
        out.display()
    );
    Ok(())
}

/// `--force` on a folder that is not empty: it must hold an earlier
/// weldscan session (a `session.json` this build reads).
fn check_replaceable(out: &Path) -> Result<(), String> {
    let manifest = out.join("session.json");
    let text = std::fs::read_to_string(&manifest).map_err(|_| {
        format!(
            "output folder {} is not empty and holds no session.json: --force replaces only an earlier \
             simulated session; name a new or empty folder",
            out.display()
        )
    })?;
    Manifest::parse(&text, &manifest)
        .map_err(|e| format!("{e}; --force replaces only an earlier weldscan session: name a new or empty folder"))?;
    Ok(())
}

/// Replaces the earlier session in `out` (see [`check_replaceable`]) as a
/// whole: the new session is written beside it first and swapped in, so no
/// file of the old run stays beside the new one and a failed run leaves
/// the old session as it was.
fn replace_session(out: &Path, spec: &SimulatedSession) -> Result<(), String> {
    let sibling = |tag: &str| {
        let mut name = out.file_name().unwrap_or_default().to_os_string();
        name.push(format!(".{tag}-{}", std::process::id()));
        out.with_file_name(name)
    };
    let (new, old) = (sibling("new"), sibling("old"));
    if let Err(e) = write_simulated_session(&new, spec) {
        std::fs::remove_dir_all(&new).ok();
        return Err(e.to_string());
    }
    std::fs::rename(out, &old).map_err(|e| format!("cannot move the old session {} aside: {e}", out.display()))?;
    if let Err(e) = std::fs::rename(&new, out) {
        std::fs::rename(&old, out).ok();
        return Err(format!("cannot put the new session in place of {}: {e}", out.display()));
    }
    std::fs::remove_dir_all(&old).map_err(|e| {
        format!(
            "new session written; cannot remove the old one at {}: {e}",
            old.display()
        )
    })
}

fn main() -> ExitCode {
    cli::run_cli(HELP, parse, run)
}
