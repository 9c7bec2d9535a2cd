//! The command-line shape the examples share: the parse/help/run/exit-code
//! main, output-path safety (nothing an example reads is ever overwritten,
//! an existing file only with `--force`, every file written to a temporary
//! name and renamed), progress lines that end before an error is printed,
//! and flag values checked against a stated range.
//!
//! Each example includes this module with `mod cli;` and is compiled on its
//! own, so each uses only a part of it: the `dead_code` allowance below is
//! for that reason alone.
#![allow(dead_code)]

use std::ffi::OsString;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::str::FromStr;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Parses the arguments (`Ok(None)` for `--help`, which prints `help`) and
/// runs. Exit codes: 0 done, 1 the run failed, 2 bad arguments; errors go
/// to standard error, on a line of their own (an open [`progress`] line is
/// ended first).
pub fn run_cli<A>(
    help: &str,
    parse: impl FnOnce() -> Result<Option<A>, String>,
    run: impl FnOnce(&A) -> Result<(), String>,
) -> ExitCode {
    quiet_on_closed_stdout();
    match parse() {
        Ok(None) => {
            println!("{help}");
            ExitCode::SUCCESS
        }
        Ok(Some(args)) => match run(&args) {
            Ok(()) => {
                end_progress();
                ExitCode::SUCCESS
            }
            Err(e) => {
                end_progress();
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

/// Exit code of a run whose standard output was closed by the reader
/// (`example … | head`): 128 + SIGPIPE, as a shell reports a process ended
/// by that signal.
pub const CLOSED_STDOUT_EXIT: i32 = 141;

/// `println!` panics when the reader of standard output has gone (a pipe
/// into `head`); such a run ends quietly with [`CLOSED_STDOUT_EXIT`]
/// instead of a panic message. Every other panic keeps the default report.
fn quiet_on_closed_stdout() {
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let message = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .or_else(|| info.payload().downcast_ref::<&str>().copied())
            .unwrap_or("");
        if message.starts_with("failed printing to stdout") && message.contains("Broken pipe") {
            std::process::exit(CLOSED_STDOUT_EXIT);
        }
        default_hook(info);
    }));
}

/// Whether a [`progress`] line is open on standard error.
static PROGRESS_OPEN: AtomicBool = AtomicBool::new(false);

/// Overwrites the progress line on standard error with `message` (no line
/// end); [`run_cli`] and [`end_progress`] end the line.
pub fn progress(message: &str) {
    eprint!("\r{message}   ");
    std::io::stderr().flush().ok();
    PROGRESS_OPEN.store(true, Ordering::Relaxed);
}

/// Ends an open [`progress`] line, so that what follows starts on a line of
/// its own; does nothing when none is open.
pub fn end_progress() {
    if PROGRESS_OPEN.swap(false, Ordering::Relaxed) {
        eprintln!();
    }
}

/// `path` made absolute with its symbolic links resolved: the path itself
/// when it exists, else its (existing) folder joined with its file name.
/// `None` when neither can be resolved.
fn resolved(path: &Path) -> Option<PathBuf> {
    if let Ok(p) = path.canonicalize() {
        return Some(p);
    }
    let name = path.file_name()?;
    parent_folder(path).canonicalize().ok().map(|p| p.join(name))
}

/// The folder `path` is written into (`.` for a bare file name).
fn parent_folder(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Whether `a` and `b` name the same existing file, also through hard links.
#[cfg(unix)]
fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => false,
    }
}

/// Whether `a` and `b` name the same existing file.
#[cfg(not(unix))]
fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Checks that `folder` exists, is a folder and accepts new files (by
/// creating and removing a probe file: permission bits alone do not tell,
/// e.g. on read-only mounts).
fn check_writable_folder(folder: &Path, what: &Path) -> Result<(), String> {
    match std::fs::metadata(folder) {
        Ok(m) if m.is_dir() => {}
        Ok(_) => {
            return Err(format!(
                "cannot write {}: {} is not a folder",
                what.display(),
                folder.display()
            ));
        }
        Err(_) => {
            return Err(format!(
                "cannot write {}: folder {} does not exist; create it first or choose another path",
                what.display(),
                folder.display()
            ));
        }
    }
    let probe = temporary_name(folder, what.file_name().unwrap_or_else(|| "out".as_ref()));
    match OpenOptions::new().write(true).create_new(true).open(&probe) {
        Ok(f) => {
            drop(f);
            std::fs::remove_file(&probe).ok();
            Ok(())
        }
        Err(e) => Err(format!(
            "cannot write {}: folder {} is not writable ({e}); choose another path",
            what.display(),
            folder.display()
        )),
    }
}

/// Checks output paths before any work starts, so that a run never fails at
/// the end for a reason known at the start and never destroys its input:
///
/// - no output is empty, an existing folder, or named twice;
/// - no output is (after resolving `.`/`..`, symbolic and hard links) one
///   of `inputs` (files or folders the run reads), nor an existing file
///   inside an input folder (new files there are accepted);
/// - the folder of each output exists and is writable;
/// - an existing output file is accepted only with `force`.
///
/// Errors name the path, say what is wrong and what to do.
pub fn check_outputs(outputs: &[&Path], inputs: &[&Path], force: bool) -> Result<(), String> {
    let mut seen: Vec<PathBuf> = Vec::new();
    for &out in outputs {
        if out.as_os_str().is_empty() {
            return Err("an output path is empty; name a file".into());
        }
        if out.is_dir() {
            return Err(format!(
                "output {} is a folder; name a file in it instead",
                out.display()
            ));
        }
        let out_resolved = resolved(out).unwrap_or_else(|| out.to_path_buf());
        for &input in inputs {
            let input_resolved = resolved(input);
            let clash = input_resolved.as_ref().is_some_and(|i| *i == out_resolved) || same_file(out, input);
            if clash {
                return Err(format!(
                    "output {} is the input {}: it would be overwritten; choose another output path",
                    out.display(),
                    input.display()
                ));
            }
            // Every file of an input folder may be read: an existing one is
            // never replaced, even with --force; new files are fine.
            if out.exists() && input.is_dir() && input_resolved.is_some_and(|i| out_resolved.starts_with(&i)) {
                return Err(format!(
                    "output {} is a file inside the input folder {}: it would be overwritten; \
                     choose a path outside that folder or a new file name",
                    out.display(),
                    input.display()
                ));
            }
        }
        if seen.contains(&out_resolved) {
            return Err(format!(
                "output {} is named twice; give each output its own file",
                out.display()
            ));
        }
        seen.push(out_resolved);
        check_writable_folder(parent_folder(out), out)?;
        if out.exists() && !force {
            return Err(format!(
                "output {} exists; pass --force to replace it, or choose another path",
                out.display()
            ));
        }
    }
    Ok(())
}

/// Checks an output folder before any work starts (e.g. a simulated
/// session): not empty as a path, not one of `inputs`, not an existing
/// file; an existing folder must be empty unless `force`; a new folder's
/// parent must exist and be writable (the caller creates it).
pub fn check_output_folder(dir: &Path, inputs: &[&Path], force: bool) -> Result<(), String> {
    if dir.as_os_str().is_empty() {
        return Err("the output folder is empty; name a new or empty folder".into());
    }
    let dir_resolved = resolved(dir).unwrap_or_else(|| dir.to_path_buf());
    for &input in inputs {
        let clash = resolved(input)
            .is_some_and(|i| i == dir_resolved || i.starts_with(&dir_resolved) || dir_resolved.starts_with(&i));
        if clash {
            return Err(format!(
                "output folder {} overlaps the input {}; choose a new or empty folder",
                dir.display(),
                input.display()
            ));
        }
    }
    match std::fs::metadata(dir) {
        Ok(m) if !m.is_dir() => Err(format!(
            "output {} is a file, not a folder; name a new or empty folder",
            dir.display()
        )),
        Ok(_) => {
            let entries = std::fs::read_dir(dir).map_err(|e| format!("cannot read folder {}: {e}", dir.display()))?;
            if entries.count() > 0 && !force {
                return Err(format!(
                    "output folder {} is not empty; name a new or empty folder, or pass --force to write into it",
                    dir.display()
                ));
            }
            check_writable_folder(dir, &dir.join("out"))
        }
        Err(_) => check_writable_folder(parent_folder(dir), dir),
    }
}

/// Counter that keeps temporary names of one process apart.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// A hidden name in `folder`, unique to this process and call, for a file
/// that will be renamed to `name`.
fn temporary_name(folder: &Path, name: &std::ffi::OsStr) -> PathBuf {
    let mut tmp = OsString::from(".");
    tmp.push(name);
    tmp.push(format!(
        ".tmp-{}-{}",
        std::process::id(),
        TEMP_COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    folder.join(tmp)
}

/// Writes `bytes` to `path` atomically: to a temporary file in the same
/// folder, flushed to disk, then renamed over `path`. A failure leaves any
/// previous `path` intact and removes the temporary file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let name = path
        .file_name()
        .ok_or_else(|| format!("cannot write {}: not a file name", path.display()))?;
    let tmp = temporary_name(parent_folder(path), name);
    let written = File::create(&tmp)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_all()))
        .and_then(|()| std::fs::rename(&tmp, path));
    written.map_err(|e| {
        std::fs::remove_file(&tmp).ok();
        format!("cannot write {}: {e}", path.display())
    })
}

/// The value following flag `name`, or an error saying it is missing.
pub fn value(it: &mut dyn Iterator<Item = String>, name: &str, what: &str) -> Result<String, String> {
    it.next().ok_or_else(|| format!("{name} needs {what}"))
}

/// Parses `text` as the value of flag `name`, naming flag and text on error.
pub fn parse<T: FromStr>(name: &str, text: &str) -> Result<T, String>
where
    T::Err: std::fmt::Display,
{
    text.trim().parse().map_err(|e| format!("{name} {text:?}: {e}"))
}

/// Parses `text` as a finite number in `[lo, hi]` for flag `name`; the
/// error states the range.
pub fn number_in(name: &str, text: &str, lo: f64, hi: f64) -> Result<f64, String> {
    let x: f64 = parse(name, text)?;
    if x.is_finite() && (lo..=hi).contains(&x) {
        Ok(x)
    } else {
        Err(format!("{name} {text}: must be a finite number from {lo} to {hi}"))
    }
}

/// Parses `text` as a finite number strictly between `lo` and `hi` for
/// flag `name`; the error states the range.
pub fn number_open(name: &str, text: &str, lo: f64, hi: f64) -> Result<f64, String> {
    let x: f64 = parse(name, text)?;
    if x.is_finite() && x > lo && x < hi {
        Ok(x)
    } else {
        Err(format!(
            "{name} {text}: must be a finite number above {lo} and below {hi}"
        ))
    }
}

/// Parses `text` as a whole number in `[lo, hi]` for flag `name`; the error
/// states the range.
pub fn count_in(name: &str, text: &str, lo: usize, hi: usize) -> Result<usize, String> {
    let x: usize =
        parse(name, text).map_err(|_| format!("{name} {text:?}: must be a whole number from {lo} to {hi}"))?;
    if (lo..=hi).contains(&x) {
        Ok(x)
    } else {
        Err(format!("{name} {text}: must be a whole number from {lo} to {hi}"))
    }
}

/// The most inner corners a board may have along one side.
pub const MAX_BOARD_CORNERS: usize = 100;

/// Parses `--board COLSxROWS` (inner corners, each 2 to
/// [`MAX_BOARD_CORNERS`]).
pub fn board(text: &str) -> Result<(usize, usize), String> {
    let (c, r) = text
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("--board {text:?}: must look like 10x6 (inner corners COLSxROWS)"))?;
    let cols = count_in("--board columns", c, 2, MAX_BOARD_CORNERS)?;
    let rows = count_in("--board rows", r, 2, MAX_BOARD_CORNERS)?;
    Ok((cols, rows))
}

/// Largest `--row-offset` accepted (pixels).
pub const MAX_ROW_OFFSET_PX: f64 = 10_000.0;

/// Parses `--row-offset PX`: a finite number of pixels within
/// ±[`MAX_ROW_OFFSET_PX`].
pub fn row_offset(text: &str) -> Result<f64, String> {
    number_in("--row-offset", text, -MAX_ROW_OFFSET_PX, MAX_ROW_OFFSET_PX)
}

/// The largest board square accepted (mm).
pub const MAX_SQUARE_MM: f64 = 1000.0;

/// Parses `--square MM`: a positive, finite size up to [`MAX_SQUARE_MM`].
pub fn square(text: &str) -> Result<f64, String> {
    let s: f64 = parse("--square", text)?;
    if s.is_finite() && s > 0.0 && s <= MAX_SQUARE_MM {
        Ok(s)
    } else {
        Err(format!(
            "--square {text}: the square size must be a positive number of mm, at most {MAX_SQUARE_MM}"
        ))
    }
}

/// Largest relative change of the radius by the lens distortion accepted
/// within the image by [`check_camera`]: the distorted radius must stay
/// between 0.5 and 1.5 times the undistorted one.
pub const MAX_DISTORTION_SCALE_CHANGE: f64 = 0.5;

/// Checks that a camera read from `file` is plausible before it is used:
/// the principal point lies in the image, and along the rays from the
/// principal point to the four image corners the lens distortion (radial
/// and tangential) scales the radius by 0.5 to 1.5 and maps it
/// monotonically (a larger radius stays larger). Coefficients such as
/// k1 = 5, k2 = 50 fail this (the corner radius of a 2048 × 1088, 16 mm
/// camera would almost triple) and would give planes tens of mm off.
/// Decodes `path` to 8-bit gray and checks it has the image size of the
/// camera read from `camera_file`: an image of another camera is an error
/// that names both files and what to do.
pub fn open_gray_for(
    path: &Path,
    camera: &weldscan::camera::Camera,
    camera_file: &Path,
) -> Result<image::GrayImage, String> {
    let img = image::open(path)
        .map_err(|e| format!("{}: {e}", path.display()))?
        .into_luma8();
    let (w, h) = (img.width() as usize, img.height() as usize);
    if (w, h) != camera.image_size {
        return Err(format!(
            "{} is {w} × {h} pixels, the camera of {} is {} × {}; use the camera calibrated for these images",
            path.display(),
            camera_file.display(),
            camera.image_size.0,
            camera.image_size.1
        ));
    }
    Ok(img)
}

pub fn check_camera(camera: &weldscan::camera::Camera, file: &Path) -> Result<(), String> {
    let i = &camera.intrinsics;
    let (w, h) = (camera.image_size.0 as f64, camera.image_size.1 as f64);
    if !((-0.5..=w - 0.5).contains(&i.cx) && (-0.5..=h - 0.5).contains(&i.cy)) {
        return Err(format!(
            "{}: principal point ({}, {}) is outside the {w} × {h} image; is this the right camera file?",
            file.display(),
            i.cx,
            i.cy
        ));
    }
    const STEPS: usize = 64;
    for (u, v) in [(-0.5, -0.5), (w - 0.5, -0.5), (-0.5, h - 0.5), (w - 0.5, h - 0.5)] {
        // Normalised coordinates of the corner by the pinhole part alone.
        let y = (v - i.cy) / i.fy;
        let x = (u - i.cx - i.skew * y) / i.fx;
        let mut previous = 0.0;
        for k in 1..=STEPS {
            let s = k as f64 / STEPS as f64;
            let (px, py) = (s * x, s * y);
            let r = (px * px + py * py).sqrt();
            if r == 0.0 {
                continue;
            }
            let rd = camera.distort(px, py).norm();
            let scale = rd / r;
            if !(scale.is_finite() && (scale - 1.0).abs() <= MAX_DISTORTION_SCALE_CHANGE && rd > previous) {
                let d = camera.distortion;
                return Err(format!(
                    "{}: implausible lens distortion (k1 {}, k2 {}, p1 {}, p2 {}, k3 {}): at {:.0} % of the way \
                     to the image corner ({u}, {v}) it scales the radius by {scale:.3}{}; accepted are 0.5 to 1.5 \
                     and a radius that grows outwards. Recalibrate the camera or check the file",
                    file.display(),
                    d.k1,
                    d.k2,
                    d.p1,
                    d.p2,
                    d.k3,
                    100.0 * s,
                    if rd > previous { "" } else { " and folds back" }
                ));
            }
            previous = rd;
        }
    }
    Ok(())
}

/// Largest deviation of a sensor file's plane normal from unit length.
pub const NORMAL_LENGTH_TOLERANCE: f64 = 1e-4;

/// Checks a sensor file read from `file` before it is used: a plane normal
/// of unit length (within [`NORMAL_LENGTH_TOLERANCE`]; a longer one would
/// silently rescale every depth), a finite, non-zero plane distance, and a
/// plausible camera ([`check_camera`]).
pub fn check_sensor_file(sensor: &weldscan::calibration_file::SensorFile, file: &Path) -> Result<(), String> {
    let [a, b, c] = sensor.normal;
    let length = (a * a + b * b + c * c).sqrt();
    if !(length.is_finite() && (length - 1.0).abs() <= NORMAL_LENGTH_TOLERANCE) {
        return Err(format!(
            "{}: the laser-plane normal [{a}, {b}, {c}] has length {length}, it must be a unit vector \
             (within {NORMAL_LENGTH_TOLERANCE}); write the file with calibrate_laser_plane --out or normalise it",
            file.display()
        ));
    }
    let d = sensor.distance_mm;
    if !(d.is_finite() && d != 0.0) {
        return Err(format!(
            "{}: distance_mm {d} must be a finite, non-zero number of mm (a laser plane through the camera \
             centre cannot triangulate)",
            file.display()
        ));
    }
    let camera = sensor.camera.camera().map_err(|e| format!("{}: {e}", file.display()))?;
    check_camera(&camera, file)
}
