//! Sensor design figures for a camera, lens, laser and mounting.
//!
//! ```text
//! cargo run --release --example sensor_design -- [--focal-mm 16 --pixel-um 5.5 --resolution 2048x1088 --distance-mm 500 --baseline-mm 325 --fan-deg 45 --f-number 1.4] [--json]
//! ```

use std::process::ExitCode;

use serde_json::json;
use weldscan::calibration_file::SensorFile;
use weldscan::laser::design::*;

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
depth resolution (mm), root visibility of a V-groove, and the calibrated figures.";

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let mut o = Optics::rig_2019();
    let (mut d, mut baseline, mut fan, mut n, mut coc, mut usable) = (500.0, 325.0, 45.0f64, 1.4, 11.0, 0.8);
    let (mut flank, mut tilt, mut sigma) = (45.0f64, 0.0f64, 0.1);
    let (mut sensor_path, mut json_out) = (None, false);
    let mut it = std::env::args().skip(1);
    while let Some(a) = it.next() {
        let mut num = |name: &str| -> Result<f64, String> {
            it.next()
                .ok_or(format!("{name} needs a value"))?
                .parse::<f64>()
                .map_err(|e| format!("{name}: {e}"))
        };
        match a.as_str() {
            "-h" | "--help" => {
                println!("{HELP}");
                return Ok(());
            }
            "--focal-mm" => o.focal_mm = num("--focal-mm")?,
            "--pixel-um" => o.pixel_mm = num("--pixel-um")? / 1000.0,
            "--distance-mm" => d = num("--distance-mm")?,
            "--baseline-mm" => baseline = num("--baseline-mm")?,
            "--fan-deg" => fan = num("--fan-deg")?,
            "--f-number" => n = num("--f-number")?,
            "--coc-um" => coc = num("--coc-um")?,
            "--usable" => usable = num("--usable")?,
            "--flank-deg" => flank = num("--flank-deg")?,
            "--tilt-deg" => tilt = num("--tilt-deg")?,
            "--sigma-px" => sigma = num("--sigma-px")?,
            "--resolution" => {
                let r = it.next().ok_or("--resolution needs WxH")?;
                let (w, h) = r.split_once('x').ok_or("--resolution must look like 2048x1088")?;
                o.resolution = (
                    w.parse().map_err(|e| format!("--resolution: {e}"))?,
                    h.parse().map_err(|e| format!("--resolution: {e}"))?,
                );
            }
            "--sensor" => sensor_path = Some(it.next().ok_or("--sensor needs a file")?),
            "--json" => json_out = true,
            other => return Err(format!("unknown argument {other:?} (see --help)")),
        }
    }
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
    let calibrated = match &sensor_path {
        Some(p) => {
            let sensor = SensorFile::load(std::path::Path::new(p))
                .and_then(|f| f.sensor())
                .map_err(|x| x.to_string())?;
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
    if json_out {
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
