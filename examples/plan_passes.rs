//! Plans the weld passes of a groove: an ideal joint (`--groove`) or a
//! scanned seam (`--data DIR [--calibration FILE]`).
//!
//! ```text
//! cargo run --release --example plan_passes -- --groove t=20,alpha=60,b=2,c=1.5 --json
//! cargo run --release --example plan_passes -- --groove class=double-v,t=40,alpha=60,b=2,c=2 --svg plan.svg
//! cargo run --release --example plan_passes -- --groove t=20,alpha=60,b=2,c=1.5 --report plan_report
//! ```

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use serde_json::{Value, json};
use weldscan::formats::report::{Figure, Report};
use weldscan::passes::{
    Deposit, IdealJoint, JointPlan, MAX_BEAD_AREA_MM2, MIN_BEAD_AREA_MM2, PassParams, Process, SeamPlan, SectionParams,
    plan_seam, seam_sections,
};
use weldscan::session::{ScanGrooveOptions, SessionOverrides, scan_groove};

mod cli;

const HELP: &str = "\
plan_passes: layers and beads from root to cap for a weld groove

USAGE:
    plan_passes --groove SPEC [process] [--json] [--svg FILE] [--report DIR] [--force]
    plan_passes --data DIR [--board CxR --square MM] [--calibration FILE] [process] [--json] [--svg FILE] [--report DIR] [--force]

INPUT (one of):
    --groove SPEC           an ideal joint, comma-separated key=value (angles in degrees, mm):
                              class=v|y|bevel|u|double-v   (default v; y is a v with a root face)
                              t=THICKNESS  b=ROOT_GAP  c=ROOT_FACE
                              alpha=INCLUDED_ANGLE  (v, y, double-v)
                              beta=BEVEL_ANGLE      (bevel: the bevelled face; u: the flanks)
                              r=BOTTOM_RADIUS       (u)
                              h=FRONT_DEPTH         (double-v; default (t - c) / 2)
                            e.g. t=20,alpha=60,b=2,c=1.5
    --data DIR              a session folder, read as scan_groove reads it (session.json, or the
                            layout of kr16-vgroove-2019): calibrated from its board views (or
                            --calibration), scanned, and the seam planned section by section
    --board CxR             --data: calibration board inner corners, e.g. 10x6 (when the folder
                            has no session.json saying so; as scan_groove --board)
    --square MM             --data: board square size (mm)
    --calibration FILE      scan --data with this calibration bundle (scan_groove
                            --save-calibration FILE) instead of calibrating

PROCESS (defaults in brackets):
    --wire-mm D             wire diameter [1.2]
    --wire-speed-m-min V    wire feed speed [8]
    --travel-mm-s S         travel speed [6]
    --efficiency E          deposition efficiency, 0..1 [0.95]
    --bead-area-mm2 A       give the bead area directly instead of the process (0.01 to 10000)
    --reinforcement-mm H    cap height above the edge chord [1.5]
    --overhang-mm O         cap run past each top edge [1.5]
    --width-to-height R     free bead width over height [3]
    --overlap F             neighbouring bead overlap, share of the width [0.3]

OUTPUT:
    --json                  one JSON object: groove_area_mm2 (remaining area to fill), cap_area_mm2,
                            planned_area_mm2, passes (bead count), nominal_bead_area_mm2, process,
                            layers: [{layer, kind, side, bottom_mm, top_mm, beads: [{bead, order,
                            area_mm2, width_mm, height_mm, target_mm: [across, up], work_angle_deg,
                            travel_mm_s, polygon_mm}]}]; with --data also seam: {sections, snaps,
                            reference_snap, section_areas_mm2} and per bead a path: [{snap, area_mm2,
                            target_mm: [x, y, z] (robot base), torch_axis, work_angle_deg, travel_mm_s}]
    --svg FILE              the cross-section with every bead numbered in weld order, axes in mm
    --report DIR            write DIR/index.html with the key figures (areas, passes, layers,
                            process) and SVG pictures: passes_plan.svg (the --svg picture) and,
                            with --data, passes_seam_areas.svg (area to fill per section along
                            the seam, the reference section marked); a new or empty folder
    --force                 replace an existing --svg file or files in the --report folder
    -h, --help              this text

Cross-section frame: across from the root centre, up along the plate normal (mm); work angles
tilt the torch from up towards +across.";

struct Args {
    groove: Option<IdealJoint>,
    data: Option<PathBuf>,
    calibration: Option<PathBuf>,
    overrides: SessionOverrides,
    params: PassParams,
    json: bool,
    svg: Option<PathBuf>,
    report: Option<PathBuf>,
    force: bool,
}

/// Parses `--groove` (see HELP).
fn parse_groove(spec: &str) -> Result<IdealJoint, String> {
    let mut class = "v".to_string();
    let (mut t, mut alpha, mut beta, mut b, mut c, mut r, mut h) = (None, None, None, 0.0, 0.0, None, None);
    let mut seen: Vec<&str> = Vec::new();
    for item in spec.split(',').filter(|s| !s.trim().is_empty()) {
        let (k, v) = item
            .split_once('=')
            .ok_or_else(|| format!("--groove {item:?}: expected key=value"))?;
        let k = k.trim();
        if seen.contains(&k) {
            return Err(format!("--groove {spec:?}: {k} is given twice"));
        }
        seen.push(k);
        let num = |lo, hi| cli::number_in(&format!("--groove {k}"), v, lo, hi);
        match k {
            "class" => class = v.trim().to_ascii_lowercase(),
            "t" => t = Some(num(0.1, 1000.0)?),
            "alpha" => alpha = Some(num(1.0, 160.0)?),
            "beta" => beta = Some(num(0.0, 80.0)?),
            "b" => b = num(0.0, 100.0)?,
            "c" => c = num(0.0, 1000.0)?,
            "r" => r = Some(num(0.1, 1000.0)?),
            "h" => h = Some(num(0.1, 1000.0)?),
            other => {
                return Err(format!(
                    "--groove: unknown key {other:?} (class, t, alpha, beta, b, c, r, h)"
                ));
            }
        }
    }
    let t = t.ok_or("--groove needs t=THICKNESS")?;
    let need = |v: Option<f64>, key: &str| v.ok_or(format!("--groove class={class} needs {key}="));
    let rad = f64::to_radians;
    let joint = match class.as_str() {
        "v" | "y" | "single-v" => IdealJoint::V {
            thickness: t,
            angle: rad(need(alpha, "alpha")?),
            gap: b,
            root_face: c,
        },
        "bevel" | "single-bevel" => IdealJoint::SingleBevel {
            thickness: t,
            bevel: rad(need(beta, "beta")?),
            gap: b,
            root_face: c,
        },
        "u" => IdealJoint::U {
            thickness: t,
            bevel: rad(beta.unwrap_or(0.0)),
            radius: need(r, "r")?,
            gap: b,
            root_face: c,
        },
        "double-v" | "x" => IdealJoint::DoubleV {
            thickness: t,
            angle: rad(need(alpha, "alpha")?),
            gap: b,
            root_face: c,
            front_depth: h.unwrap_or(0.5 * (t - c)),
        },
        other => return Err(format!("--groove class={other}: expected v, y, bevel, u or double-v")),
    };
    joint.validate().map_err(|e| format!("--groove {spec}: {e}"))?;
    Ok(joint)
}

fn parse_args() -> Result<Option<Args>, String> {
    let mut it = std::env::args().skip(1);
    let mut a = Args {
        groove: None,
        data: None,
        calibration: None,
        overrides: SessionOverrides::default(),
        params: PassParams::default(),
        json: false,
        svg: None,
        report: None,
        force: false,
    };
    let (mut wire, mut speed, mut travel, mut eff, mut area) = (1.2, 8.0, 6.0, 0.95, None);
    while let Some(flag) = it.next() {
        let mut val = |what| cli::value(&mut it, &flag, what);
        match flag.as_str() {
            "-h" | "--help" => return Ok(None),
            "--groove" => a.groove = Some(parse_groove(&val("a joint, e.g. t=20,alpha=60,b=2,c=1.5")?)?),
            "--data" => a.data = Some(PathBuf::from(val("a folder")?)),
            "--calibration" => a.calibration = Some(PathBuf::from(val("a file")?)),
            "--board" => a.overrides.board = Some(cli::board(&val("inner corners, e.g. 10x6")?)?),
            "--square" => a.overrides.square_mm = Some(cli::square(&val("a size (mm)")?)?),
            "--wire-mm" => wire = cli::number_open(&flag, &val("a diameter")?, 0.0, 10.0)?,
            "--wire-speed-m-min" => speed = cli::number_open(&flag, &val("a speed")?, 0.0, 100.0)?,
            "--travel-mm-s" => travel = cli::number_open(&flag, &val("a speed")?, 0.0, 1000.0)?,
            "--efficiency" => eff = cli::number_in(&flag, &val("a share")?, 0.01, 1.0)?,
            "--bead-area-mm2" => {
                area = Some(cli::number_in(
                    &flag,
                    &val("an area")?,
                    MIN_BEAD_AREA_MM2,
                    MAX_BEAD_AREA_MM2,
                )?)
            }
            "--reinforcement-mm" => a.params.reinforcement_mm = cli::number_in(&flag, &val("a height")?, 0.0, 10.0)?,
            "--overhang-mm" => a.params.cap_overhang_mm = cli::number_in(&flag, &val("a length")?, 0.0, 20.0)?,
            "--width-to-height" => a.params.width_to_height = cli::number_in(&flag, &val("a ratio")?, 1.0, 10.0)?,
            "--overlap" => a.params.overlap = cli::number_in(&flag, &val("a share")?, 0.0, 0.8)?,
            "--json" => a.json = true,
            "--svg" => a.svg = Some(PathBuf::from(val("a file")?)),
            "--report" => a.report = Some(PathBuf::from(val("a folder")?)),
            "--force" => a.force = true,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
    a.params.deposit = match area {
        Some(x) => Deposit::Area(x),
        None => Deposit::Process(Process::from_wire_speed_m_min(wire, speed, travel, eff)),
    };
    a.params.validate().map_err(|e| e.to_string())?;
    match (&a.groove, &a.data) {
        (Some(_), Some(_)) => Err("give either --groove or --data, not both".into()),
        (Some(_), None) if a.overrides != SessionOverrides::default() || a.calibration.is_some() => {
            Err("--board, --square and --calibration need --data DIR".into())
        }
        (None, None) => Err("nothing to plan: give --groove SPEC or --data DIR (see --help)".into()),
        _ => Ok(Some(a)),
    }
}

fn process_json(params: &PassParams) -> Value {
    match &params.deposit {
        Deposit::Process(p) => json!({
            "wire_mm": p.wire_diameter_mm,
            "wire_speed_m_min": p.wire_speed_mm_s * 60.0 / 1000.0,
            "travel_mm_s": p.travel_speed_mm_s,
            "efficiency": p.efficiency,
            "bead_area_mm2": p.bead_area_mm2(),
        }),
        Deposit::Area(a) => json!({ "bead_area_mm2": a }),
    }
}

fn scan_seam(
    dir: &Path,
    calibration: Option<&Path>,
    overrides: &SessionOverrides,
    params: &PassParams,
) -> Result<SeamPlan, String> {
    cli::progress("calibrating (or loading the calibration) and measuring the scan");
    let run = scan_groove(&ScanGrooveOptions {
        data: dir.to_path_buf(),
        calibration: calibration.map(Path::to_path_buf),
        overrides: overrides.clone(),
        ..Default::default()
    })
    .map_err(|e| e.to_string())?;
    cli::end_progress();
    let sections =
        seam_sections(&run.scan.cloud, &run.scan.report, &SectionParams::default()).map_err(|e| e.to_string())?;
    plan_seam(&sections, params).map_err(|e| e.to_string())
}

fn joint_title(j: &IdealJoint) -> String {
    match *j {
        IdealJoint::V {
            thickness,
            angle,
            gap,
            root_face,
        } => format!(
            "{} t={thickness} α={:.0}° b={gap} c={root_face}",
            if root_face > 0.0 { "Y" } else { "V" },
            angle.to_degrees()
        ),
        IdealJoint::SingleBevel {
            thickness,
            bevel,
            gap,
            root_face,
        } => {
            format!(
                "single bevel t={thickness} β={:.0}° b={gap} c={root_face}",
                bevel.to_degrees()
            )
        }
        IdealJoint::U {
            thickness,
            bevel,
            radius,
            gap,
            root_face,
        } => {
            format!(
                "U t={thickness} β={:.0}° R={radius} b={gap} c={root_face}",
                bevel.to_degrees()
            )
        }
        IdealJoint::DoubleV {
            thickness,
            angle,
            gap,
            root_face,
            front_depth,
        } => format!(
            "double-V t={thickness} α={:.0}° b={gap} c={root_face} h={front_depth}",
            angle.to_degrees()
        ),
    }
}

fn print_summary(plan: &JointPlan) {
    let sum = |f: fn(&weldscan::passes::PassPlan) -> f64| plan.sides.iter().map(|(_, p)| f(p)).sum::<f64>();
    println!(
        "groove {:.1} mm² + cap {:.1} mm², planned {:.1} mm² in {} passes",
        sum(|p| p.groove_area_mm2),
        sum(|p| p.cap_area_mm2),
        sum(|p| p.planned_area_mm2),
        plan.passes()
    );
    println!("layer  side   kind  beads  bottom..top (mm)  bead areas (mm²)");
    let mut k = 0;
    for (s, p) in &plan.sides {
        for l in &p.layers {
            k += 1;
            let areas: Vec<String> = l.beads.iter().map(|b| format!("{:.1}", b.area_mm2)).collect();
            println!(
                "{k:>5}  {:<5}  {:<4}  {:>5}  {:>6.2}..{:<6.2}    {}",
                s.side.key(),
                l.kind.key(),
                l.beads.len(),
                l.bottom_mm,
                l.top_mm,
                areas.join(" ")
            );
        }
    }
}

fn run(a: &Args) -> Result<(), String> {
    let mut inputs: Vec<&Path> = Vec::new();
    if let Some(d) = &a.data {
        inputs.push(d);
    }
    if let Some(c) = &a.calibration {
        inputs.push(c);
    }
    if let Some(svg) = &a.svg {
        cli::check_outputs(&[svg], &inputs, a.force)?;
    }
    if let Some(dir) = &a.report {
        cli::check_output_folder(dir, &inputs, a.force)?;
    }
    let (plan, mut out, title, seam) = if let Some(joint) = &a.groove {
        let plan = JointPlan::ideal(joint, &a.params).map_err(|e| e.to_string())?;
        let out = plan.to_json();
        (plan, out, joint_title(joint), None)
    } else {
        let dir = a.data.as_deref().ok_or("no --data")?;
        let seam = scan_seam(dir, a.calibration.as_deref(), &a.overrides, &a.params)?;
        let out = seam.to_json();
        let plan = JointPlan::single(seam.reference_section.clone(), seam.plan.clone());
        (plan, out, format!("{} (reference section)", dir.display()), Some(seam))
    };
    out["process"] = process_json(&a.params);
    if a.json {
        println!("{}", serde_json::to_string_pretty(&out).map_err(|e| e.to_string())?);
    } else {
        print_summary(&plan);
    }
    let picture = plan.to_svg(&format!("{title}: {} passes", plan.passes()));
    if let Some(svg) = &a.svg {
        cli::write_atomic(svg, picture.as_bytes())?;
    }
    if let Some(dir) = &a.report {
        write_report(dir, &plan, &title, picture, seam.as_ref(), &a.params)?;
    }
    Ok(())
}

/// The `--report` folder: key figures, the plan's picture and, along a
/// scanned seam, the area to fill per section.
fn write_report(
    dir: &Path,
    plan: &JointPlan,
    title: &str,
    picture: String,
    seam: Option<&SeamPlan>,
    params: &PassParams,
) -> Result<(), String> {
    let sum = |f: fn(&weldscan::passes::PassPlan) -> f64| plan.sides.iter().map(|(_, p)| f(p)).sum::<f64>();
    let layers: usize = plan.sides.iter().map(|(_, p)| p.layers.len()).sum();
    let mut keys = vec![
        ("joint".to_string(), title.to_string()),
        (
            "remaining groove area".into(),
            format!("{:.1} mm²", sum(|p| p.groove_area_mm2)),
        ),
        ("cap area".into(), format!("{:.1} mm²", sum(|p| p.cap_area_mm2))),
        ("planned area".into(), format!("{:.1} mm²", sum(|p| p.planned_area_mm2))),
        ("passes".into(), plan.passes().to_string()),
        ("layers".into(), layers.to_string()),
        ("nominal bead area".into(), format!("{:.2} mm²", params.bead_area_mm2())),
        ("cap reinforcement".into(), format!("{} mm", params.reinforcement_mm)),
    ];
    if let Some(p) = params.deposit.process() {
        keys.push((
            "process".into(),
            format!(
                "wire {} mm, {:.2} m/min, travel {} mm/s, efficiency {}",
                p.wire_diameter_mm,
                p.wire_speed_mm_s * 60.0 / 1000.0,
                p.travel_speed_mm_s,
                p.efficiency
            ),
        ));
    }
    let mut figures = vec![Figure {
        file_name: "passes_plan.svg".into(),
        caption: "The cross-section with every bead numbered in weld order (dots: torch targets), axes in mm".into(),
        svg: picture,
    }];
    if let Some(seam) = seam {
        keys.push((
            "sections along the seam".into(),
            seam.section_areas_mm2.len().to_string(),
        ));
        let (lo, hi) = seam
            .section_areas_mm2
            .iter()
            .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        keys.push(("area to fill per section".into(), format!("{lo:.1} to {hi:.1} mm²")));
        figures.push(Figure {
            file_name: "passes_seam_areas.svg".into(),
            caption: "Area to fill per section along the seam; red: the reference section whose layers and beads every section shares".into(),
            svg: seam.areas_svg("area to fill along the seam"),
        });
    }
    let mut report = Report::new("plan_passes");
    report.section("Pass plan", keys, figures);
    report.write(dir).map_err(|e| e.to_string())
}

fn main() -> ExitCode {
    cli::run_cli(HELP, parse_args, run)
}
