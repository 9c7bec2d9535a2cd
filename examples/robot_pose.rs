//! Prints the KUKA KR16-2 flange pose for given axis values.
//!
//! ```text
//! cargo run --release --example robot_pose -- --q "1.056,-1.221,1.737,0.146,-0.400,-0.193"
//! ```

use std::process::ExitCode;

use weldscan::kinematics::{KukaAbc, KukaKr16_2};

const HELP: &str = "\
robot_pose: forward kinematics of the KUKA KR16-2 (nominal dimensions)

USAGE:
    robot_pose --q \"A1,A2,A3,A4,A5,A6\" [--degrees] [--json]

OPTIONS:
    --q LIST     six comma-separated axis values A1..A6, in radians
                 (the controller's axis values; --degrees for degrees)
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
    json: bool,
}

fn parse_args() -> Result<Option<Args>, String> {
    let mut q_text = None;
    let (mut degrees, mut json) = (false, false);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "-h" | "--help" => return Ok(None),
            "--q" => q_text = Some(args.next().ok_or("--q needs a value")?),
            "--degrees" => degrees = true,
            "--json" => json = true,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
    let q_text = q_text.ok_or("missing --q (see --help)")?;
    let values: Vec<f64> = q_text
        .split(',')
        .map(|s| s.trim().parse::<f64>().map_err(|e| format!("--q value {s:?}: {e}")))
        .collect::<Result<_, _>>()?;
    let mut q: [f64; 6] = values
        .try_into()
        .map_err(|v: Vec<f64>| format!("--q needs 6 values, got {}", v.len()))?;
    if degrees {
        q.iter_mut().for_each(|v| *v = v.to_radians());
    }
    Ok(Some(Args { q, json }))
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(Some(a)) => a,
        Ok(None) => {
            println!("{HELP}");
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let pose = match KukaKr16_2::nominal().base_from_flange(&args.q) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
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
    ExitCode::SUCCESS
}
