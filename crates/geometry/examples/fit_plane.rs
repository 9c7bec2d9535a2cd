//! Robust plane fit (MSAC + local optimisation, then total least squares)
//! to a point cloud in an ASCII `.xyz` file (`x y z` per line, mm; blank
//! lines and lines starting with `#` are skipped).
//!
//! ```text
//! cargo run --release -p weldscan-geometry --example fit_plane -- \
//!     --cloud FILE.xyz --threshold 0.3 [--repeat 5] [--seed 0] [--json]
//! ```
//!
//! Prints the plane, the inlier count and the median wall time of
//! `--repeat` runs (file reading excluded). `scripts/compare_open3d.py`
//! runs it beside Open3D's `segment_plane` on the same clouds.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use nalgebra::Point3;
use weldscan_geometry::{Plane, RansacParams, Threshold, median, ransac};

const USAGE: &str =
    "usage: fit_plane --cloud FILE.xyz --threshold MM [--repeat N (1-1000, default 5)] [--seed N] [--json]";

struct Args {
    cloud: PathBuf,
    threshold: f64,
    repeat: usize,
    seed: u64,
    json: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let (mut cloud, mut threshold, mut repeat, mut seed, mut json) = (None, None, 5usize, 0u64, false);
    while let Some(flag) = it.next() {
        let mut value = |name: &str| it.next().ok_or(format!("{name} needs a value"));
        match flag.as_str() {
            "--cloud" => cloud = Some(PathBuf::from(value("--cloud")?)),
            "--threshold" => {
                let v = value("--threshold")?;
                threshold = Some(v.parse::<f64>().map_err(|_| format!("--threshold {v}: not a number"))?);
            }
            "--repeat" => {
                let v = value("--repeat")?;
                repeat = v.parse().map_err(|_| format!("--repeat {v}: not a whole number"))?;
            }
            "--seed" => {
                let v = value("--seed")?;
                seed = v.parse().map_err(|_| format!("--seed {v}: not a whole number"))?;
            }
            "--json" => json = true,
            "--help" | "-h" => return Err(USAGE.to_string()),
            other => return Err(format!("unknown flag {other}\n{USAGE}")),
        }
    }
    let cloud = cloud.ok_or(format!("--cloud is required\n{USAGE}"))?;
    let threshold = threshold.ok_or(format!("--threshold is required\n{USAGE}"))?;
    if !(threshold.is_finite() && threshold > 0.0) {
        return Err(format!("--threshold {threshold}: must be a finite distance > 0 mm"));
    }
    if !(1..=1000).contains(&repeat) {
        return Err(format!("--repeat {repeat}: must be 1-1000"));
    }
    Ok(Args {
        cloud,
        threshold,
        repeat,
        seed,
        json,
    })
}

fn read_xyz(path: &PathBuf) -> Result<Vec<Point3<f64>>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let mut points = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let v: Vec<f64> = line
            .split_whitespace()
            .take(3)
            .map(str::parse)
            .collect::<Result<_, _>>()
            .map_err(|_| format!("{}:{}: expected three numbers x y z", path.display(), k + 1))?;
        if v.len() != 3 || !v.iter().all(|c| c.is_finite()) {
            return Err(format!(
                "{}:{}: expected three finite numbers x y z",
                path.display(),
                k + 1
            ));
        }
        points.push(Point3::new(v[0], v[1], v[2]));
    }
    Ok(points)
}

fn run() -> Result<(), String> {
    let args = parse_args()?;
    let points = read_xyz(&args.cloud)?;
    let params = RansacParams {
        threshold: Threshold::Fixed(args.threshold),
        seed: args.seed,
        ..Default::default()
    };
    let mut times_ms = Vec::with_capacity(args.repeat);
    let mut result = None;
    for _ in 0..args.repeat {
        let start = Instant::now();
        let fit = ransac::<Plane>(&points, &params).map_err(|e| e.to_string())?;
        times_ms.push(start.elapsed().as_secs_f64() * 1e3);
        result = Some(fit);
    }
    let fit = result.ok_or("no run")?;
    let time_ms = median(&mut times_ms).ok_or("no timing")?;
    let n = fit.model.normal;
    if args.json {
        println!(
            "{{\"points\": {}, \"inliers\": {}, \"iterations\": {}, \"normal\": [{:.9}, {:.9}, {:.9}], \"distance_mm\": {:.6}, \"time_ms\": {:.3}}}",
            points.len(),
            fit.inliers.len(),
            fit.iterations,
            n.x,
            n.y,
            n.z,
            fit.model.distance,
            time_ms
        );
    } else {
        println!(
            "{} points, {} inliers after {} samples; normal ({:.6}, {:.6}, {:.6}), distance {:.4} mm; median time {:.2} ms over {} runs",
            points.len(),
            fit.inliers.len(),
            fit.iterations,
            n.x,
            n.y,
            n.z,
            fit.model.distance,
            time_ms,
            args.repeat
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fit_plane: {e}");
            ExitCode::from(2)
        }
    }
}
