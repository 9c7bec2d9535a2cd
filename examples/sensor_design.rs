//! Sensor design figures for a camera, lens, laser and mounting.
//!
//! ```text
//! cargo run --release --example sensor_design -- [--focal-mm 16 --pixel-um 5.5 --resolution 2048x1088 --distance-mm 500 --baseline-mm 325 --fan-deg 45 --f-number 1.4] [--json]
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use serde_json::json;
use weldscan::calibration_file::SensorFile;
use weldscan::laser::design::*;

mod cli;

const HELP: &str = "\
sensor_design: what a laser-triangulation sensor will see, and how well

USAGE:
    sensor_design [--focal-mm F] [--pixel-um P] [--resolution WxH] [--distance-mm D]
                  [--baseline-mm B] [--fan-deg A] [--f-number N] [--coc-um C]
                  [--usable 0.8] [--flank-deg 45] [--tilt-deg 0] [--sensor sensor.json]
                  [--sigma-px 0.1] [--json]

Defaults are the 2019 rig: 16 mm, 5.5 um, 2048x1088, 500 mm, 325 mm baseline, 45° fan,
f/1.4, circle of confusion 11 um (2 pixels), 80 % usable line, 45° groove flanks.
With --sensor (a file from calibrate_laser_plane --out) the exact depth resolution and the
propagated depth noise at the image centre come from the calibrated sensor.

OUTPUT (text, or one JSON object with --json): field of view h/v/diagonal (deg), covered
area (mm), mm per pixel, smallest feature (mm), magnification, depth of field near/far (mm),
laser line length and usable length (mm), nominal triangulation angle (deg), small-angle
depth resolution (mm), root visibility of a V-groove, and the calibrated figures.

RANGES (a value outside is an error that names the range): --focal-mm 0.5 to 2000 and
below --distance-mm, --pixel-um 0.5 to 100, --resolution sides 1 to 65536, --distance-mm
1 to 100000, --baseline-mm 0.1 to 100000, --fan-deg 0.1 to 170, --f-number 0.5 to 64,
--coc-um 0.1 to 1000, --usable 0.01 to 1, --flank-deg above 0 and below 90, --tilt-deg
above -90 and below 90, --sigma-px 0 to 100. A --sensor file must hold a unit plane
normal (within 1e-4) and a plausible camera.";

fn main() -> ExitCode {
    cli::run_cli(HELP, parse_args, run)
}

/// The accepted range of each numeric flag: (flag, lowest, highest), in the
/// flag's unit. Bounds are inclusive unless the flag is in [`OPEN`].
const RANGES: [(&str, f64, f64); 11] = [
    ("--focal-mm", 0.5, 2000.0),
    ("--pixel-um", 0.5, 100.0),
    ("--distance-mm", 1.0, 100_000.0),
    ("--baseline-mm", 0.1, 100_000.0),
    ("--fan-deg", 0.1, 170.0),
    ("--f-number", 0.5, 64.0),
    ("--coc-um", 0.1, 1000.0),
    ("--usable", 0.01, 1.0),
    ("--flank-deg", 0.0, 90.0),
    ("--tilt-deg", -90.0, 90.0),
    ("--sigma-px", 0.0, 100.0),
];

/// Flags whose bounds are excluded (a 0° or 90° flank, a ±90° tilt).
const OPEN: [&str; 2] = ["--flank-deg", "--tilt-deg"];

/// Parses the value of `name` within its [`RANGES`] entry.
fn ranged(name: &str, text: &str) -> Result<f64, String> {
    let (_, lo, hi) = RANGES
        .iter()
        .copied()
        .find(|r| r.0 == name)
        .ok_or_else(|| format!("no range for {name}"))?;
    if OPEN.contains(&name) {
        cli::number_open(name, text, lo, hi)
    } else {
        cli::number_in(name, text, lo, hi)
    }
}

struct Args {
    optics: Optics,
    d: f64,
    baseline: f64,
    fan: f64,
    n: f64,
    coc: f64,
    usable: f64,
    flank: f64,
    tilt: f64,
    sigma: f64,
    sensor: Option<PathBuf>,
    json: bool,
}

fn parse_args() -> Result<Option<Args>, String> {
    let mut a = Args {
        optics: Optics::rig_2019(),
        d: 500.0,
        baseline: 325.0,
        fan: 45.0,
        n: 1.4,
        coc: 11.0,
        usable: 0.8,
        flank: 45.0,
        tilt: 0.0,
        sigma: 0.1,
        sensor: None,
        json: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut num = |name: &str| -> Result<f64, String> { ranged(name, &cli::value(&mut it, name, "a value")?) };
        match flag.as_str() {
            "-h" | "--help" => return Ok(None),
            "--focal-mm" => a.optics.focal_mm = num("--focal-mm")?,
            "--pixel-um" => a.optics.pixel_mm = num("--pixel-um")? / 1000.0,
            "--distance-mm" => a.d = num("--distance-mm")?,
            "--baseline-mm" => a.baseline = num("--baseline-mm")?,
            "--fan-deg" => a.fan = num("--fan-deg")?,
            "--f-number" => a.n = num("--f-number")?,
            "--coc-um" => a.coc = num("--coc-um")?,
            "--usable" => a.usable = num("--usable")?,
            "--flank-deg" => a.flank = num("--flank-deg")?,
            "--tilt-deg" => a.tilt = num("--tilt-deg")?,
            "--sigma-px" => a.sigma = num("--sigma-px")?,
            "--resolution" => {
                let r = cli::value(&mut it, "--resolution", "WxH")?;
                let (w, h) = r
                    .split_once(['x', 'X'])
                    .ok_or_else(|| format!("--resolution {r:?}: must look like 2048x1088"))?;
                let side = |t: &str| cli::count_in("--resolution", t, 1, 65536);
                a.optics.resolution = (side(w)?, side(h)?);
            }
            "--sensor" => a.sensor = Some(PathBuf::from(cli::value(&mut it, "--sensor", "a file")?)),
            "--json" => a.json = true,
            other => return Err(format!("unknown argument \"{other}\" (see --help)")),
        }
    }
    if a.optics.focal_mm >= a.d {
        return Err(format!(
            "--focal-mm {} is not shorter than --distance-mm {}: the lens cannot focus closer than its focal length",
            a.optics.focal_mm, a.d
        ));
    }
    Ok(Some(a))
}

fn run(a: &Args) -> Result<(), String> {
    let o = a.optics;
    let (d, baseline, fan, n, coc, usable) = (a.d, a.baseline, a.fan, a.n, a.coc, a.usable);
    let (flank, tilt, sigma) = (a.flank, a.tilt, a.sigma);
    let e = |x: weldscan::laser::LaserError| x.to_string();
    let fov = o.field_of_view(d).map_err(e)?;
    let mmpp = o.mm_per_pixel(d).map_err(e)?;
    let feature = o.smallest_feature_mm(d).map_err(e)?;
    let m = o.magnification(d).map_err(e)?;
    let (near, far) = o.depth_of_field(d, n, coc / 1000.0).map_err(e)?;
    let (line, line_usable) = laser_line_length(fan.to_radians(), d, usable).map_err(e)?;
    let theta = nominal_triangulation_angle(baseline, d).map_err(e)?;
    let dz = depth_resolution_small_angle(mmpp, theta).map_err(e)?;
    let (cam_root, laser_root) = root_visibility(flank.to_radians(), flank.to_radians(), tilt.to_radians(), theta);
    let calibrated = match &a.sensor {
        Some(p) => {
            let file = SensorFile::load(p).map_err(|x| x.to_string())?;
            cli::check_sensor_file(&file, p)?;
            let sensor = file.sensor().map_err(|x| format!("{}: {x}", p.display()))?;
            let (w, h) = sensor.camera.image_size;
            let (cu, cv) = (0.5 * (w as f64 - 1.0), 0.5 * (h as f64 - 1.0));
            let (d3, dzc) = depth_per_pixel(&sensor, cu, cv).map_err(e)?;
            let (nz, n3) = depth_noise(&sensor, cu, cv, sigma).map_err(e)?;
            let range = measurement_range(&sensor, cu, (near, far));
            Some(json!({"plane_axis_angle_deg": plane_axis_angle(&sensor).to_degrees(),
                        "depth_per_pixel_mm": d3, "depth_per_pixel_z_mm": dzc,
                        "depth_noise_z_mm": nz, "depth_noise_mm": n3, "sigma_px": sigma,
                        "measurement_range_mm": range.map(|r| [r.0, r.1])}))
        }
        None => None,
    };
    let doc = json!({
        "fov_horizontal_deg": fov.horizontal.to_degrees(), "fov_vertical_deg": fov.vertical.to_degrees(),
        "fov_diagonal_deg": fov.diagonal.to_degrees(), "area_mm": [fov.width_mm, fov.height_mm],
        "mm_per_pixel": mmpp, "smallest_feature_mm": feature, "magnification": m,
        "depth_of_field_mm": [near, far], "laser_line_mm": line, "laser_line_usable_mm": line_usable,
        "nominal_triangulation_angle_deg": theta.to_degrees(), "depth_resolution_small_angle_mm": dz,
        "root_visible": {"camera": cam_root, "laser": laser_root}, "calibrated": calibrated,
    });
    if a.json {
        println!("{doc}");
    } else {
        println!(
            "field of view: {:.2}° × {:.2}° (diagonal {:.2}°), {:.1} × {:.1} mm at {d} mm",
            fov.horizontal.to_degrees(),
            fov.vertical.to_degrees(),
            fov.diagonal.to_degrees(),
            fov.width_mm,
            fov.height_mm
        );
        println!(
            "lateral resolution: {mmpp:.4} mm/pixel; smallest feature (2 px): {feature:.3} mm; magnification {m:.5}"
        );
        println!("depth of field at f/{n}, CoC {coc} µm: {near:.1} … {far:.1} mm");
        println!(
            "laser line: {line:.1} mm, usable ({:.0} %): {line_usable:.1} mm",
            usable * 100.0
        );
        println!(
            "nominal triangulation angle atan({baseline}/{d}) = {:.2}°; ΔZ ≈ ΔX / tan Θ = {dz:.3} mm",
            theta.to_degrees()
        );
        println!(
            "V-groove with {flank}° flanks, tilt {tilt}°: root seen by camera {cam_root}, reached by laser {laser_root}"
        );
        if let Some(c) = calibrated {
            println!("calibrated sensor: {c}");
        }
    }
    Ok(())
}
