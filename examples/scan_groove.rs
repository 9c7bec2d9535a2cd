//! The main job: calibrate camera, laser plane and hand-eye, scan a groove
//! and print its parameters (a shell over `weldscan::session::scan_groove`).
//!
//! ```text
//! cargo run --release --example scan_groove                 # the simulator's built-in rig
//! cargo run --release --example scan_groove -- --data DIR --board 10x6 --square 20
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use weldscan::formats::report::{ReportParams, groove_section, write_report};
use weldscan::groove::PcdEncoding;
use weldscan::profile::Method;
use weldscan::session::{
    GrooveRun, LensModel, ScanGrooveOptions, SessionOverrides, run_builtin_simulation, scan_groove,
};

mod cli;

const HELP: &str = "\
scan_groove: the whole chain, from calibration images to weld-groove parameters

USAGE:
    scan_groove [--data DIR [--board CxR --square MM] [--calibration FILE] [...]] [--json]
                [--ply FILE] [--ascii-ply] [--pcd FILE] [--ascii-pcd] [--report DIR]
                [--save-calibration FILE] [--force]

With no --data it runs on the simulator's built-in rig (2019-like camera, laser and mounting,
a 15 mm single-V plate pair): renders 12 board views and their laser frames, calibrates camera,
laser plane and hand-eye from them, scans 20 profiles 5 mm apart and prints the groove beside
the ground truth. With --data DIR it reads a session folder described by DIR/session.json (see
README, \"Sessions\"); without one, the layout of kr16-vgroove-2019: calibration/images/NN.png,
calibration/laser/NN.csv (u,v per column), calibration/robot_poses.csv (m, matrix columns),
scan/flange_poses.csv and the scan from scan/images (stripe images) when present, else
scan/stripes (u,v files), else scan/profiles (camera-frame points, turned back into pixels with
the camera that made them, default calibration/matlab_reference.json). Files are paired by the
number in their name. A flag overrides the manifest.

OPTIONS:
    --data DIR              a session folder
    --board CxR             calibration board inner corners, e.g. 9x6
    --square MM             board square size (mm)
    --row-offset PX         what the stripe files' rows count from (0 or 1; any offset in px,
                            -10000 to 10000)
    --robot-units m|mm      unit of the translations in the robot pose files
    --calibration FILE      scan with this saved calibration bundle (--save-calibration);
                            no calibration images needed
    --scan-source S         images | stripes | points
    --profiles-camera FILE  the camera that made the scan points (camera file, bundle or
                            MATLAB calibration in the layout of matlab_reference.json)
    --model M               lens model: k1k2 | full | auto (default auto)
    --method NAME           stripe extraction of the images: max | max-plateau | trsh | cog |
                            cog-bg | gauss3 | gauss (default: the manifest's, else cog)
    --threshold DN          stripe extraction threshold in the images' grey levels, 1 to 65535
                            (default: the manifest's, else 120)
    --json                  one JSON object: thickness_mm, top_width_mm, depth_mm,
                            included_angle_deg, left_bevel_deg, right_bevel_deg, root_gap_mm,
                            area_mm2, misalignment_mm (medians over the profiles; null when
                            no profile gave the value), profiles_measured, profiles: [per snap: class
                            (SingleV, SingleBevel, U; Fillet with corner_mm in the
                            cross-section, included_angle_deg, bisector), class_undecided
                            ({reason: root_under_fill, or: the other class} when a fill
                            hides the root and the thickness is not seen), the parameters,
                            bottom_radius_mm, standard_errors, or error], seam: [per measured snap: root_mm,
                            smoothed_root_mm, centre_mm (robot base frame), tangent,
                            normal, bisector, off_seam], points, calibration: {camera (model,
                            model_reason, views_left_out), laser_plane, hand_eye (views_used,
                            views_left_out)}, reference: the manifest's expected values or
                            the session's ground_truth.json (null with neither)
    --ply FILE              write the point cloud (binary PLY; --ascii-ply for text)
    --pcd FILE              write the point cloud as PCD v0.7 (binary; --ascii-pcd for
                            text): x y z (mm, base frame), snap, column; no intensity
    --report DIR            write SVG pictures and DIR/index.html: cross-sections with
                            fitted flanks, edges, root, gap and parameters; the seam
                            from above; the cloud as a height map (a new or empty folder)
    --save-calibration F    write the calibration bundle (camera, laser plane, hand-eye)
    --force                 overwrite existing output files
    -h, --help              this text

Exit codes: 0 done, 1 the run failed (the message names the file and what to do), 2 bad arguments.";

#[derive(Default)]
struct Args {
    options: ScanGrooveOptions,
    data: bool,
    model: Option<LensModel>,
    json: bool,
    ply: Option<PathBuf>,
    ascii: bool,
    pcd: Option<PathBuf>,
    ascii_pcd: bool,
    report: Option<PathBuf>,
    save: Option<PathBuf>,
    force: bool,
}

fn parse() -> Result<Option<Args>, String> {
    let mut a = Args::default();
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut val = |n: &str| match it.next() {
            Some(v) if !v.is_empty() && !v.starts_with("--") => Ok(v),
            _ => Err(format!("{n} needs a value (see --help)")),
        };
        let o = &mut a.options.overrides;
        match flag.as_str() {
            "-h" | "--help" => return Ok(None),
            "--data" => {
                a.options.data = PathBuf::from(val("--data")?);
                a.data = true;
            }
            "--board" => o.board = Some(cli::board(&val("--board")?)?),
            "--square" => o.square_mm = Some(cli::square(&val("--square")?)?),
            "--row-offset" => o.row_offset = Some(cli::row_offset(&val("--row-offset")?)?),
            "--robot-units" => {
                o.robot_units = Some(
                    val("--robot-units")?
                        .parse()
                        .map_err(|e| format!("--robot-units: {e}"))?,
                )
            }
            "--scan-source" => {
                o.scan_source = Some(
                    val("--scan-source")?
                        .parse()
                        .map_err(|e| format!("--scan-source: {e}"))?,
                )
            }
            "--profiles-camera" => o.profiles_camera = Some(PathBuf::from(val("--profiles-camera")?)),
            "--model" => {
                let m: LensModel = val("--model")?.parse().map_err(|e| format!("--model: {e}"))?;
                o.model = Some(m);
                a.model = Some(m);
            }
            "--method" => {
                let m = val("--method")?;
                if Method::from_name(&m).is_none() {
                    return Err(format!("--method {m}: unknown; one of {}", Method::NAMES));
                }
                o.extraction_method = Some(m);
            }
            "--threshold" => {
                o.extraction_threshold =
                    Some(cli::count_in("--threshold", &val("--threshold")?, 1, u16::MAX as usize)? as u32)
            }
            "--calibration" => a.options.calibration = Some(PathBuf::from(val("--calibration")?)),
            "--json" => a.json = true,
            "--ply" => a.ply = Some(PathBuf::from(val("--ply")?)),
            "--ascii-ply" => a.ascii = true,
            "--pcd" => a.pcd = Some(PathBuf::from(val("--pcd")?)),
            "--ascii-pcd" => a.ascii_pcd = true,
            "--report" => a.report = Some(PathBuf::from(val("--report")?)),
            "--save-calibration" => a.save = Some(PathBuf::from(val("--save-calibration")?)),
            "--force" => a.force = true,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
    let data_flags = SessionOverrides {
        model: None,
        ..a.options.overrides.clone()
    } != SessionOverrides::default()
        || a.options.calibration.is_some();
    if !a.data && data_flags {
        return Err("--board, --square, --row-offset, --robot-units, --scan-source, --profiles-camera, --method, --threshold and --calibration need --data DIR".into());
    }
    Ok(Some(a))
}

fn run(a: &Args) -> Result<(), String> {
    let mut inputs: Vec<&Path> = a
        .options
        .calibration
        .iter()
        .chain(&a.options.overrides.profiles_camera)
        .map(PathBuf::as_path)
        .collect();
    if a.data {
        inputs.push(&a.options.data);
    }
    let outputs: Vec<&Path> = a
        .ply
        .iter()
        .chain(&a.pcd)
        .chain(&a.save)
        .map(PathBuf::as_path)
        .collect();
    cli::check_outputs(&outputs, &inputs, a.force)?;
    if let Some(dir) = &a.report {
        cli::check_output_folder(dir, &inputs, a.force)?;
    }
    cli::progress(if a.data {
        "[scan_groove] calibrating and scanning the session"
    } else {
        "[scan_groove] rendering and scanning the built-in simulated rig"
    });
    let run: GrooveRun = if a.data {
        scan_groove(&a.options)
    } else {
        run_builtin_simulation(a.model.unwrap_or_default())
    }
    .map_err(|e| e.to_string())?;
    cli::end_progress();
    if let Some(p) = &a.ply {
        // Written beside the target, then renamed over it.
        let mut name = std::ffi::OsString::from(".");
        name.push(p.file_name().unwrap_or_default());
        name.push(format!(".tmp-{}", std::process::id()));
        let tmp = p.with_file_name(name);
        let written = run
            .scan
            .cloud
            .write_ply(&tmp, !a.ascii)
            .map_err(|e| e.to_string())
            .and_then(|()| std::fs::rename(&tmp, p).map_err(|e| format!("cannot write {}: {e}", p.display())));
        if written.is_err() {
            std::fs::remove_file(&tmp).ok();
        }
        written?;
    }
    if let Some(p) = &a.pcd {
        let encoding = if a.ascii_pcd {
            PcdEncoding::Ascii
        } else {
            PcdEncoding::Binary
        };
        let bytes = run.scan.cloud.to_pcd(encoding, None).map_err(|e| e.to_string())?;
        cli::write_atomic(p, &bytes)?;
    }
    if let Some(dir) = &a.report {
        let section =
            groove_section(&run.scan.report, &run.scan.cloud, &ReportParams::default()).map_err(|e| e.to_string())?;
        write_report(dir, "scan_groove", vec![section]).map_err(|e| e.to_string())?;
    }
    if let Some(p) = &a.save {
        let text = run.calibration.to_json_string().map_err(|e| e.to_string())?;
        cli::write_atomic(p, text.as_bytes())?;
    }
    if a.json {
        println!("{}", run.to_json());
    } else {
        print!("{}", run.to_text());
    }
    Ok(())
}

fn main() -> ExitCode {
    cli::run_cli(HELP, parse, run)
}
