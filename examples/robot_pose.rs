//! Prints the KUKA KR16-2 flange pose for given axis values.
//!
//! ```text
//! cargo run --release --example robot_pose -- --q "1.056,-1.221,1.737,0.146,-0.400,-0.193"
//! ```

use std::process::ExitCode;

use weldscan::kinematics::{KinematicsError, KukaAbc, KukaKr16_2};

mod cli;

const HELP: &str = "\
robot_pose: forward kinematics of the KUKA KR16-2 (nominal dimensions)

USAGE:
    robot_pose --q \"A1,A2,A3,A4,A5,A6\" [--degrees] [--json]

OPTIONS:
    --q LIST     six comma-separated axis values A1..A6, in radians
                 (the controller's axis values; --degrees for degrees),
                 each within one turn (±2π rad, ±360°)
    --degrees    read --q in degrees
    --json       print one JSON object instead of text:
                 {\"base_from_flange\": 4x4 row-major (mm), \"translation_mm\": [x,y,z],
                  \"abc_deg\": [A,B,C]}
    -h, --help   this text

OUTPUT:
    base_from_flange as a 4 x 4 matrix (translation in mm), the translation,
    and KUKA A-B-C in degrees (R = Rz(A) Ry(B) Rx(C)).";

struct Args {
    q: [f64; 6],
    degrees: bool,
    json: bool,
}

fn parse_args() -> Result<Option<Args>, String> {
    let mut q_text = None;
    let (mut degrees, mut json) = (false, false);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "-h" | "--help" => return Ok(None),
            "--q" => q_text = Some(cli::value(&mut args, "--q", "six values A1,...,A6")?),
            "--degrees" => degrees = true,
            "--json" => json = true,
            other => return Err(format!("unknown argument \"{other}\" (see --help)")),
        }
    }
    let q_text = q_text.ok_or("missing --q (see --help)")?;
    let fields: Vec<&str> = q_text.split(',').collect();
    if fields.len() != 6 {
        return Err(format!(
            "--q \"{q_text}\": needs 6 comma-separated axis values A1..A6, got {}",
            fields.len()
        ));
    }
    let mut q = [0.0; 6];
    for (k, (v, s)) in q.iter_mut().zip(&fields).enumerate() {
        let x: f64 = s
            .trim()
            .parse()
            .map_err(|e| format!("--q: A{} \"{}\": {e}", k + 1, s.trim()))?;
        if !x.is_finite() {
            return Err(format!(
                "--q: A{} is {x}: every axis value must be a finite number",
                k + 1
            ));
        }
        // No axis turns more than a full turn either way.
        let (turn, unit) = if degrees {
            (360.0, "°")
        } else {
            (std::f64::consts::TAU, " rad")
        };
        if x.abs() > turn {
            return Err(format!(
                "--q: A{} is {}: axis values must be from -{turn:.4}{unit} to {turn:.4}{unit} (one turn)",
                k + 1,
                s.trim()
            ));
        }
        *v = if degrees { x.to_radians() } else { x };
    }
    Ok(Some(Args { q, degrees, json }))
}

/// A kinematics error in the controller's axis names (A1..A6, 1-based).
fn axis_message(e: &KinematicsError, degrees: bool) -> String {
    match e {
        KinematicsError::JointLimit { joint, value, min, max } => {
            let unit = |x: f64| {
                if degrees {
                    format!("{:.3}°", x.to_degrees())
                } else {
                    format!("{x:.4} rad")
                }
            };
            format!(
                "A{} = {} is outside its limits {} to {} of the KR16-2",
                joint + 1,
                unit(*value),
                unit(*min),
                unit(*max)
            )
        }
        other => other.to_string(),
    }
}

fn run(args: &Args) -> Result<(), String> {
    let pose = KukaKr16_2::nominal()
        .base_from_flange(&args.q)
        .map_err(|e| axis_message(&e, args.degrees))?;
    let m = pose.to_homogeneous();
    let t = pose.translation.vector;
    let abc = KukaAbc::from_rotation(&pose.rotation.to_rotation_matrix()).to_degrees();
    if args.json {
        let rows: Vec<String> = (0..4)
            .map(|i| {
                format!(
                    "[{}]",
                    (0..4).map(|j| format!("{}", m[(i, j)])).collect::<Vec<_>>().join(",")
                )
            })
            .collect();
        println!(
            "{{\"base_from_flange\":[{}],\"translation_mm\":[{},{},{}],\"abc_deg\":[{},{},{}]}}",
            rows.join(","),
            t.x,
            t.y,
            t.z,
            abc[0],
            abc[1],
            abc[2]
        );
    } else {
        println!("base_from_flange (translation in mm):");
        for i in 0..4 {
            println!(
                "  [{:>12.6} {:>12.6} {:>12.6} {:>12.4}]",
                m[(i, 0)],
                m[(i, 1)],
                m[(i, 2)],
                m[(i, 3)]
            );
        }
        println!("translation: x {:.4} mm, y {:.4} mm, z {:.4} mm", t.x, t.y, t.z);
        println!("KUKA A-B-C:  A {:.4}°, B {:.4}°, C {:.4}°", abc[0], abc[1], abc[2]);
    }
    Ok(())
}

fn main() -> ExitCode {
    cli::run_cli(HELP, parse_args, run)
}
