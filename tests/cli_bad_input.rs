//! Bad input to the examples (issue #17): every case runs the example's
//! binary and asserts its exit code (0 done, 1 the run failed, 2 bad
//! arguments), the key words of its message, that no `Debug` text or panic
//! leaks, and that every input is byte-identical afterwards. A few library
//! entry points that used to panic or return `Ok` on bad values are called
//! directly at the end.
//!
//! How the binaries are found: examples have no `CARGO_BIN_EXE_` variable,
//! so the first test to need one runs `cargo build --examples` (the `cargo`
//! that built this test, same target folder and profile as this test
//! binary) once per test process; that is a no-op when they are up to date,
//! and guarantees that the binaries match the sources. To test prebuilt
//! binaries instead, set `WELDSCAN_EXAMPLES_DIR` to the folder holding
//! them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

use weldscan::calibration_file::{CameraFile, SensorFile};

mod runs;
mod unseen;

/// The folder of the example binaries (see the module docs).
fn examples_dir() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        if let Some(dir) = std::env::var_os("WELDSCAN_EXAMPLES_DIR") {
            return PathBuf::from(dir);
        }
        // This binary is <target>/<profile>/deps/main-<hash>.
        let exe = std::env::current_exe().expect("test binary path");
        let profile_dir = exe.parent().and_then(Path::parent).expect("target/<profile>");
        let target_dir = profile_dir.parent().expect("target folder");
        let mut cmd = Command::new(option_env!("CARGO").unwrap_or("cargo"));
        cmd.current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(["build", "--quiet", "--examples", "--target-dir"])
            .arg(target_dir);
        if profile_dir.file_name().is_some_and(|n| n == "release") {
            cmd.arg("--release");
        }
        let status = cmd.status().expect("cannot run cargo to build the examples");
        assert!(status.success(), "cargo build --examples failed");
        profile_dir.join("examples")
    })
}

/// What a run printed and returned.
struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

/// Runs example `name` with `args`.
fn run(name: &str, args: &[&str]) -> Run {
    let out = Command::new(examples_dir().join(name))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run example {name}: {e}"));
    let r = Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    for leak in ["Some(", "None", "panicked", "RUST_BACKTRACE"] {
        assert!(
            !r.stderr.contains(leak),
            "{name} {args:?}: {leak} in the message:\n{}",
            r.stderr
        );
    }
    r
}

/// Asserts exit code `code` and that the error message holds every one of
/// `words` (case-insensitive).
#[track_caller]
fn expect(r: &Run, code: i32, words: &[&str]) {
    assert_eq!(r.code, code, "stdout:\n{}\nstderr:\n{}", r.stdout, r.stderr);
    let text = r.stderr.to_lowercase();
    for w in words {
        assert!(text.contains(&w.to_lowercase()), "message lacks {w:?}:\n{}", r.stderr);
    }
}

/// A fresh, empty folder for one test, removed when dropped.
struct Scratch(PathBuf);

impl Scratch {
    fn new(test: &str) -> Self {
        static N: AtomicUsize = AtomicUsize::new(0);
        let dir = std::env::temp_dir().join(format!(
            "weldscan-cli-{}-{}-{test}",
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        std::fs::create_dir_all(&dir).unwrap();
        Self(dir)
    }

    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    fn s(&self, name: &str) -> String {
        self.path(name).display().to_string()
    }

    /// Every file below the folder and its bytes.
    fn snapshot(&self) -> BTreeMap<PathBuf, Vec<u8>> {
        fn walk(dir: &Path, out: &mut BTreeMap<PathBuf, Vec<u8>>) {
            for e in std::fs::read_dir(dir).unwrap().flatten() {
                let p = e.path();
                if p.is_dir() {
                    walk(&p, out);
                } else {
                    out.insert(p.clone(), std::fs::read(&p).unwrap());
                }
            }
        }
        let mut out = BTreeMap::new();
        walk(&self.0, &mut out);
        out
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        std::fs::remove_dir_all(&self.0).ok();
    }
}

/// Runs `name args` in `dir`, asserting that no file of `dir` changed and
/// none appeared.
fn run_unchanged(dir: &Scratch, name: &str, args: &[&str]) -> Run {
    let before = dir.snapshot();
    let r = run(name, args);
    assert!(
        before == dir.snapshot(),
        "{name} {args:?} changed files in {}",
        dir.0.display()
    );
    r
}

/// A 2048 × 1088 camera with a 16 mm lens on 5.5 µm pixels (the shape of
/// the recording's), 0-based principal point.
fn rig_like_camera() -> weldscan::camera::Camera {
    use weldscan::camera::{Camera, Distortion, Intrinsics};
    let intrinsics = Intrinsics {
        fx: 3026.0,
        fy: 3029.0,
        cx: 1038.0,
        cy: 570.0,
        skew: 0.0,
    };
    Camera::new(
        intrinsics,
        Distortion::from_array([-0.05, 0.4, 0.0, 0.0, 0.0]),
        (2048, 1088),
    )
    .unwrap()
}

/// A camera file of [`rig_like_camera`], with distortion `k`.
fn camera_json(k: [f64; 5]) -> String {
    let cam = rig_like_camera();
    let mut file = CameraFile::from_camera(&cam, None);
    file.distortion = k;
    serde_json::to_string_pretty(&file).unwrap()
}

const RIG_DISTORTION: [f64; 5] = [-0.04676, 0.37044, 0.0, 0.0, 0.0];

/// A gray 8-bit PNG of `w × h` with a horizontal stripe of `rows` at `level`.
fn write_png(path: &Path, w: u32, h: u32, rows: std::ops::Range<u32>, level: u8) {
    let img = image::GrayImage::from_fn(w, h, |_, y| image::Luma([if rows.contains(&y) { level } else { 10 }]));
    img.save(path).unwrap();
}

/// A scratch session for the calibration examples: `cam.json`, `img/`
/// with two small blank images, `las/` with their stripe files, and
/// `robot.csv` with two poses.
fn calibration_session(test: &str) -> Scratch {
    let d = Scratch::new(test);
    std::fs::write(d.path("cam.json"), camera_json(RIG_DISTORTION)).unwrap();
    std::fs::create_dir_all(d.path("img")).unwrap();
    std::fs::create_dir_all(d.path("las")).unwrap();
    for n in ["01", "02"] {
        write_png(&d.path(&format!("img/{n}.png")), 2048, 1088, 0..0, 0);
        std::fs::write(d.path(&format!("las/{n}.csv")), "u,v\n0,0.000000\n1,500.25\n2,500.5\n").unwrap();
    }
    let pose = |id: usize| format!("{id},1,0,0,0.5,0,1,0,0.1,0,0,1,0.9\n");
    std::fs::write(
        d.path("robot.csv"),
        format!(
            "view,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n{}{}",
            pose(1),
            pose(2)
        ),
    )
    .unwrap();
    d
}

impl Scratch {
    /// The input flags of `calibrate_laser_plane` for a [`calibration_session`].
    fn laser_inputs(&self) -> Vec<String> {
        let (cam, img, las) = (self.s("cam.json"), self.s("img"), self.s("las"));
        ["--camera", &cam, "--images", &img, "--laser", &las]
            .map(String::from)
            .to_vec()
    }

    /// The input flags of `calibrate_hand_eye` for a [`calibration_session`].
    fn hand_eye_inputs(&self) -> Vec<String> {
        let (cam, robot, img) = (self.s("cam.json"), self.s("robot.csv"), self.s("img"));
        ["--camera", &cam, "--robot", &robot, "--images", &img]
            .map(String::from)
            .to_vec()
    }
}

/// [`run_unchanged`] with the flags `base` followed by `extra`.
fn run_with(dir: &Scratch, name: &str, base: &[String], extra: &[&str]) -> Run {
    let mut args: Vec<&str> = base.iter().map(String::as_str).collect();
    args.extend(extra);
    run_unchanged(dir, name, &args)
}

// ---- extract_profile ----------------------------------------------------

#[test]
fn extract_profile_never_overwrites_its_image() {
    let d = Scratch::new("ep_input");
    write_png(&d.path("a.png"), 64, 48, 20..23, 200);
    let r = run_unchanged(
        &d,
        "extract_profile",
        &["--image", &d.s("a.png"), "--csv", &d.s("a.png")],
    );
    expect(&r, 1, &["a.png", "input", "overwritten"]);
    // Also through another spelling of the same path and with --force.
    let other = format!(
        "{}/../{}/a.png",
        d.0.display(),
        d.0.file_name().unwrap().to_string_lossy()
    );
    let r = run_unchanged(
        &d,
        "extract_profile",
        &["--image", &d.s("a.png"), "--csv", &other, "--force"],
    );
    expect(&r, 1, &["input"]);
}

#[test]
fn extract_profile_replaces_an_existing_file_only_with_force() {
    let d = Scratch::new("ep_force");
    write_png(&d.path("a.png"), 64, 48, 20..23, 200);
    std::fs::write(d.path("old.csv"), "precious").unwrap();
    let r = run_unchanged(
        &d,
        "extract_profile",
        &["--image", &d.s("a.png"), "--csv", &d.s("old.csv")],
    );
    expect(&r, 1, &["old.csv", "exists", "--force"]);
    let r = run(
        "extract_profile",
        &["--image", &d.s("a.png"), "--csv", &d.s("old.csv"), "--force"],
    );
    expect(&r, 0, &[]);
    let text = std::fs::read_to_string(d.path("old.csv")).unwrap();
    assert!(text.starts_with("u,v,intensity,width\n0,21."), "{text}");
    // No temporary file is left behind.
    assert_eq!(d.snapshot().len(), 2);
}

#[test]
fn extract_profile_checks_the_output_folder_first() {
    let d = Scratch::new("ep_folder");
    write_png(&d.path("a.png"), 64, 48, 20..23, 200);
    let missing = d.s("no/such/folder/out.csv");
    let r = run_unchanged(&d, "extract_profile", &["--image", &d.s("a.png"), "--csv", &missing]);
    expect(&r, 1, &["does not exist", "folder"]);
    let r = run_unchanged(&d, "extract_profile", &["--image", &d.s("a.png"), "--csv", ""]);
    expect(&r, 1, &["empty"]);
    let r = run_unchanged(
        &d,
        "extract_profile",
        &["--image", &d.s("a.png"), "--csv", &d.0.display().to_string()],
    );
    expect(&r, 1, &["folder"]);
    // /proc accepts no new files, not even from root.
    let r = run_unchanged(
        &d,
        "extract_profile",
        &["--image", &d.s("a.png"), "--csv", "/proc/weldscan-out.csv"],
    );
    expect(&r, 1, &["cannot write", "/proc"]);
}

#[test]
fn extract_profile_flags_are_checked_with_their_range() {
    let d = Scratch::new("ep_flags");
    write_png(&d.path("a.png"), 64, 48, 20..23, 200);
    let img = d.s("a.png");
    for (args, words) in [
        (vec!["--max-width", "0"], vec!["--max-width", "1 to"]),
        (
            vec!["--min-width", "5", "--max-width", "3"],
            vec!["--max-width 3", "--min-width 5"],
        ),
        (vec!["--min-width", "-1"], vec!["--min-width", "whole number"]),
        (vec!["--threshold", "0"], vec!["--threshold", "1 to 65535"]),
        (vec!["--threshold", "nan"], vec!["--threshold"]),
        (vec!["--method", "xyz"], vec!["unknown --method", "\"xyz\"", "gauss3"]),
        (vec!["--method"], vec!["--method needs"]),
        (vec!["--policy", "best"], vec!["unknown --policy", "strongest"]),
        (vec!["--aoi", "1,2,3"], vec!["--aoi", "four"]),
        (vec!["--aoi", "0,0,0,10"], vec!["--aoi", "at least 1"]),
        (vec!["--aoi", "-1,0,10,10"], vec!["--aoi", "0 or more"]),
        (vec!["--aoi", "a,b,c,d"], vec!["--aoi", "whole numbers"]),
        (vec!["--bogus"], vec!["unknown argument"]),
    ] {
        let mut all = vec!["--image", img.as_str()];
        all.extend(args.iter());
        let r = run_unchanged(&d, "extract_profile", &all);
        expect(&r, 2, &words);
    }
    // An area of interest outside the image is a run failure naming it.
    let r = run_unchanged(&d, "extract_profile", &["--image", &img, "--aoi", "60,0,10,10"]);
    expect(&r, 1, &["area of interest", "64 × 48"]);
    let r = run_unchanged(&d, "extract_profile", &["--image", &d.s("missing.png")]);
    expect(&r, 1, &["missing.png"]);
}

#[test]
fn extract_profile_saturated_stripe_gives_the_plateau_centre() {
    let d = Scratch::new("ep_saturated");
    // A flat 30-row stripe, rows 20..50: centre 34.5.
    write_png(&d.path("flat.png"), 16, 80, 20..50, 255);
    for method in ["gauss3", "cog", "cog-bg", "trsh", "gauss", "max-plateau"] {
        let r = run_unchanged(
            &d,
            "extract_profile",
            &["--image", &d.s("flat.png"), "--method", method, "--json"],
        );
        expect(&r, 0, &[]);
        let doc: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
        assert_eq!(doc["valid"], 16, "{method}");
        for c in doc["columns"].as_array().unwrap() {
            let v = c["v"].as_f64().unwrap();
            assert!((v - 34.5).abs() < 1e-9, "{method}: row {v}");
        }
    }
}

#[test]
fn extract_profile_sixteen_bit_default_threshold_scales() {
    let d = Scratch::new("ep_16bit");
    // 16-bit: background 2570 (10 × 257), stripe 51400 (200 × 257) on rows 20..23.
    let img = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_fn(32, 100, |_, y| {
        image::Luma([if (20..23).contains(&y) { 51400 } else { 2570 }])
    });
    img.save(d.path("deep.png")).unwrap();
    let r = run_unchanged(&d, "extract_profile", &["--image", &d.s("deep.png"), "--json"]);
    expect(&r, 0, &[]);
    let doc: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(doc["valid"], 32);
    // A threshold below the background: every run is the whole column; the
    // hint says so and names the 16-bit units.
    let r = run_unchanged(
        &d,
        "extract_profile",
        &["--image", &d.s("deep.png"), "--threshold", "120"],
    );
    expect(&r, 0, &["no valid column", "16-bit", "--threshold"]);
}

// ---- calibrate_laser_plane -----------------------------------------------

#[test]
fn laser_plane_out_is_checked_before_the_calibration() {
    let d = calibration_session("lp_out");
    let base = d.laser_inputs();
    for target in ["cam.json", "img/01.png", "las/02.csv"] {
        let r = run_with(&d, "calibrate_laser_plane", &base, &["--out", &d.s(target), "--force"]);
        expect(&r, 1, &[target.rsplit('/').next().unwrap(), "input"]);
    }
    // An existing file inside an input folder is never replaced.
    std::fs::write(d.path("las/notes.txt"), "mine").unwrap();
    let r = run_with(
        &d,
        "calibrate_laser_plane",
        &base,
        &["--out", &d.s("las/notes.txt"), "--force"],
    );
    expect(&r, 1, &["notes.txt", "inside the input folder"]);
    let r = run_with(
        &d,
        "calibrate_laser_plane",
        &base,
        &["--out", &d.s("nowhere/sensor.json")],
    );
    expect(&r, 1, &["nowhere", "does not exist"]);
    std::fs::write(d.path("sensor.json"), "old").unwrap();
    let r = run_with(&d, "calibrate_laser_plane", &base, &["--out", &d.s("sensor.json")]);
    expect(&r, 1, &["sensor.json", "exists", "--force"]);
}

#[test]
fn laser_plane_flags_are_checked_before_the_search() {
    let d = calibration_session("lp_flags");
    let base = d.laser_inputs();
    for (extra, words) in [
        (["--square", "0"], vec!["--square", "positive"]),
        (["--square", "-20"], vec!["--square", "positive"]),
        (["--square", "NaN"], vec!["--square"]),
        (["--board", "0x0"], vec!["--board", "2 to 100"]),
        (["--board", "10"], vec!["--board", "10x6"]),
        (["--row-offset", "inf"], vec!["--row-offset", "-10000 to 10000"]),
    ] {
        expect(&run_with(&d, "calibrate_laser_plane", &base, &extra), 2, &words);
    }
}

#[test]
fn laser_plane_rejects_an_implausible_camera_file() {
    let d = calibration_session("lp_camera");
    let base = d.laser_inputs();
    let negative = camera_json(RIG_DISTORTION).replacen("\"fx\": ", "\"fx\": -", 1);
    for (text, words) in [
        (
            camera_json([5.0, 50.0, 0.0, 0.0, 0.0]),
            vec!["cam.json", "distortion", "k1 5", "k2 50"],
        ),
        (negative, vec!["cam.json", "focal lengths must be positive"]),
        ("{\"format\": \"weldscan-camera\",".to_string(), vec!["cam.json"]),
    ] {
        std::fs::write(d.path("cam.json"), text).unwrap();
        expect(&run_with(&d, "calibrate_laser_plane", &base, &[]), 1, &words);
    }
}

#[test]
fn laser_plane_stripe_file_errors_name_file_and_line() {
    let d = calibration_session("lp_stripes");
    let base = d.laser_inputs();
    let args: Vec<&str> = base.iter().map(String::as_str).collect();
    for (text, words) in [
        ("u,v\n0,0\n1,NaN\n", vec!["02.csv:3", "not a finite number"]),
        ("u,v\n0,0\n1,abc\n", vec!["02.csv:3", "abc"]),
        ("x,y\n0,0\n", vec!["02.csv:1", "column u"]),
        ("u,v\n0,0,7\n", vec!["02.csv:2", "3 fields"]),
        ("u,v\n5000,10\n", vec!["02.csv", "outside", "2048 × 1088"]),
    ] {
        std::fs::write(d.path("las/02.csv"), text).unwrap();
        let r = run_unchanged(&d, "calibrate_laser_plane", &args);
        expect(&r, 1, &words);
    }
    std::fs::remove_file(d.path("las/02.csv")).unwrap();
    let r = run_unchanged(&d, "calibrate_laser_plane", &args);
    expect(&r, 1, &["02.csv", "no stripe file"]);
}

/// `extract_profile --csv` output is what `calibrate_laser_plane --laser`
/// reads: three real views, extracted and calibrated.
#[test]
fn extract_profile_csv_chains_into_calibrate_laser_plane() {
    let Some(data) = crate::common::data_dir("extract_profile_csv_chains_into_calibrate_laser_plane") else {
        return;
    };
    let cal = data.join("kr16-vgroove-2019/calibration");
    let d = Scratch::new("chain");
    std::fs::write(d.path("cam.json"), camera_json(RIG_DISTORTION)).unwrap();
    std::fs::create_dir_all(d.path("img")).unwrap();
    std::fs::create_dir_all(d.path("las")).unwrap();
    for n in ["02", "03", "04"] {
        std::fs::copy(cal.join(format!("images/{n}.png")), d.path(&format!("img/{n}.png"))).unwrap();
        let r = run(
            "extract_profile",
            &[
                "--image",
                &d.s(&format!("img/{n}.png")),
                "--csv",
                &d.s(&format!("las/{n}.csv")),
            ],
        );
        expect(&r, 0, &[]);
    }
    let r = run(
        "calibrate_laser_plane",
        &[
            "--camera",
            &d.s("cam.json"),
            "--images",
            &d.s("img"),
            "--laser",
            &d.s("las"),
            "--json",
        ],
    );
    expect(&r, 0, &[]);
    let doc: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let distance = doc["distance_mm"].as_f64().unwrap();
    assert!(distance > 100.0 && distance < 1000.0, "{distance}");
}

// ---- calibrate_hand_eye --------------------------------------------------

#[test]
fn hand_eye_never_overwrites_its_inputs() {
    let d = calibration_session("he_out");
    let base = d.hand_eye_inputs();
    for target in ["robot.csv", "cam.json", "img/02.png"] {
        let r = run_with(&d, "calibrate_hand_eye", &base, &["--out", &d.s(target), "--force"]);
        expect(&r, 1, &[target.rsplit('/').next().unwrap(), "input"]);
    }
}

#[test]
fn hand_eye_flags_and_files_are_checked() {
    let d = calibration_session("he_flags");
    let base = d.hand_eye_inputs();
    for (extra, words) in [
        (vec!["--method", "xyz"], vec!["unknown --method", "\"xyz\"", "park"]),
        (vec!["--robot-units", "km"], vec!["--robot-units", "m or mm"]),
        (vec!["--square", "0"], vec!["--square", "positive"]),
        (vec!["--board", "1x1"], vec!["--board", "2 to 100"]),
    ] {
        expect(&run_with(&d, "calibrate_hand_eye", &base, &extra), 2, &words);
    }
    let a: Vec<&str> = base.iter().map(String::as_str).collect();
    // A NaN in the pose file: file and 1-based line.
    let good = std::fs::read_to_string(d.path("robot.csv")).unwrap();
    std::fs::write(d.path("robot.csv"), good.replace("2,1,0,0,0.5", "2,1,0,0,NaN")).unwrap();
    expect(
        &run_unchanged(&d, "calibrate_hand_eye", &a),
        1,
        &["robot.csv:3", "tx", "not a finite number"],
    );
    // A matrix that is no rotation.
    std::fs::write(d.path("robot.csv"), good.replace("2,1,0,0,0.5", "2,2,0,0,0.5")).unwrap();
    expect(
        &run_unchanged(&d, "calibrate_hand_eye", &a),
        1,
        &["robot.csv:3", "not a rotation"],
    );
    // One pose per image.
    let one_pose: String = good.lines().take(2).map(|l| format!("{l}\n")).collect();
    std::fs::write(d.path("robot.csv"), one_pose).unwrap();
    expect(
        &run_unchanged(&d, "calibrate_hand_eye", &a),
        1,
        &["2 images", "1 robot poses"],
    );
    // The wild camera.
    std::fs::write(d.path("robot.csv"), good).unwrap();
    std::fs::write(d.path("cam.json"), camera_json([5.0, 50.0, 0.0, 0.0, 0.0])).unwrap();
    expect(
        &run_unchanged(&d, "calibrate_hand_eye", &a),
        1,
        &["cam.json", "distortion"],
    );
}

/// Robot poses written with 6 decimals (|RᵀR − I| up to a few 1e-6) are
/// read: 500 rotations, rounded, every one accepted, and the largest
/// deviation above the old 1e-6 tolerance.
#[test]
fn robot_poses_rounded_to_six_decimals_are_accepted() {
    use weldscan::kinematics::{rot_x, rot_y, rot_z};
    let mut text = String::from("view,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n");
    let mut worst = 0.0f64;
    for k in 0..500 {
        let t = k as f64;
        let r = rot_z(0.37 * t) * rot_y(-0.91 * t) * rot_x(1.3 * t);
        let m = r.matrix().map(|x| (x * 1e6).round() / 1e6);
        worst = worst.max((m.transpose() * m - nalgebra::Matrix3::identity()).abs().max());
        let row = |i: usize| format!("{:.6},{:.6},{:.6}", m[(i, 0)], m[(i, 1)], m[(i, 2)]);
        text.push_str(&format!("{},{},0.1,{},0.2,{},0.3\n", k + 1, row(0), row(1), row(2)));
    }
    assert!(
        worst >= 1.2e-6,
        "the rounding should exceed the old 1e-6 tolerance: {worst}"
    );
    let poses = weldscan::recording::parse_robot_poses(&text, Path::new("mem.csv")).unwrap();
    assert_eq!(poses.len(), 500);
}

// ---- sensor_design -------------------------------------------------------

#[test]
fn sensor_design_rejects_nonsense_with_the_range() {
    for (args, words) in [
        (vec!["--tilt-deg", "NaN"], vec!["--tilt-deg", "above -90 and below 90"]),
        (vec!["--flank-deg", "180"], vec!["--flank-deg", "above 0 and below 90"]),
        (vec!["--focal-mm", "1e-300"], vec!["--focal-mm", "0.5 to 2000"]),
        (vec!["--focal-mm", "600"], vec!["--focal-mm", "--distance-mm"]),
        (vec!["--distance-mm", "-5"], vec!["--distance-mm", "1 to"]),
        (vec!["--fan-deg", "inf"], vec!["--fan-deg"]),
        (vec!["--usable", "1.5"], vec!["--usable", "0.01 to 1"]),
        (vec!["--resolution", "0x0"], vec!["--resolution", "1 to 65536"]),
        (vec!["--resolution", "2048"], vec!["--resolution", "2048x1088"]),
        (vec!["--f-number", "0"], vec!["--f-number"]),
    ] {
        expect(&run("sensor_design", &args), 2, &words);
    }
    expect(&run("sensor_design", &["--json"]), 0, &[]);
}

#[test]
fn sensor_design_rejects_a_sensor_file_without_a_unit_normal() {
    let d = Scratch::new("sd_sensor");
    let cam = rig_like_camera();
    let plane = weldscan::geometry::Plane::from_abcd([0.0, 0.917, 0.399, -270.8]).unwrap();
    let mut file = SensorFile::from_sensor(&weldscan::laser::LaserSensor::new(cam, plane), None);
    std::fs::write(d.path("good.json"), serde_json::to_string(&file).unwrap()).unwrap();
    expect(
        &run_unchanged(&d, "sensor_design", &["--sensor", &d.s("good.json")]),
        0,
        &[],
    );
    file.normal = file.normal.map(|x| 2.0 * x);
    std::fs::write(d.path("long.json"), serde_json::to_string(&file).unwrap()).unwrap();
    let r = run_unchanged(&d, "sensor_design", &["--sensor", &d.s("long.json")]);
    expect(&r, 1, &["long.json", "normal", "unit"]);
}

// ---- robot_pose ----------------------------------------------------------

#[test]
fn robot_pose_names_axes_as_the_controller() {
    let r = run("robot_pose", &["--q", "0,-5,0,0,0,0"]);
    expect(&r, 1, &["A2 ", "limits"]);
    assert!(!r.stderr.contains("joint 1"), "{}", r.stderr);
    expect(&run("robot_pose", &["--q", "0,0,0,0,0"]), 2, &["6", "got 5"]);
    expect(&run("robot_pose", &["--q", "0,0,nan,0,0,0"]), 2, &["A3", "finite"]);
    expect(&run("robot_pose", &["--q", "0,0,x,0,0,0"]), 2, &["A3", "\"x\""]);
    expect(&run("robot_pose", &["--q", "0,-90,90,0,0,0", "--degrees"]), 0, &[]);
}

// ---- library entry points that panicked or accepted NaN -------------------

#[test]
fn library_entry_points_reject_bad_values() {
    use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
    // Inverse kinematics with a NaN target rotation.
    let robot = weldscan::kinematics::KukaKr16_2::nominal();
    let q0 = [1.056, -1.221, 1.737, 0.146, -0.400, -0.193];
    let mut target = robot.base_from_flange(&q0).unwrap();
    target.rotation = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(f64::NAN, 0.0, 0.0, 0.0));
    let ik = robot.chain().inverse_kinematics(&target, &q0, &Default::default());
    assert!(ik.is_err(), "{ik:?}");
    // A board rendered on a 1 × 1 camera.
    let cam = weldscan::camera::Camera::new(
        weldscan::camera::Intrinsics {
            fx: 100.0,
            fy: 100.0,
            cx: 0.0,
            cy: 0.0,
            skew: 0.0,
        },
        Default::default(),
        (1, 1),
    )
    .unwrap();
    let rays = weldscan::sim::ray_table(&cam).unwrap();
    let pose = Isometry3::translation(0.0, 0.0, 500.0);
    let rendered = weldscan::sim::render_board(
        &cam,
        &rays,
        &weldscan::sim::BoardTarget::board_2019(),
        &pose,
        &Default::default(),
    );
    assert!(rendered.is_err());
    // A mesh whose triangle points past its vertices.
    let vertices = [Point3::origin(), Point3::new(1.0, 0.0, 0.0), Point3::new(0.0, 1.0, 0.0)];
    let cmp = weldscan::groove::compare_with_mesh(
        &[Point3::new(0.2, 0.2, 0.1)],
        &vertices,
        &[[0, 1, 7]],
        &Isometry3::identity(),
        &Default::default(),
    );
    assert!(
        matches!(
            cmp,
            Err(weldscan::groove::GrooveError::Mesh(
                weldscan::mesh::MeshError::IndexOutOfRange { vertex: 7, .. }
            ))
        ),
        "{cmp:?}"
    );
    // Hand-eye with the reprojection refinement and fewer corner views than poses.
    let a: Vec<Isometry3<f64>> = (0..4)
        .map(|i| Isometry3::new(Vector3::new(i as f64, 0.0, 0.0), Vector3::new(0.1 * i as f64, 0.2, 0.0)))
        .collect();
    let params = weldscan::handeye::HandEyeParams {
        refinement: weldscan::handeye::Refinement::Reprojection,
        ..Default::default()
    };
    let no_views: &[weldscan::camera::PlanarView] = &[];
    let he = weldscan::handeye::calibrate_hand_eye(&a, &a, &params, Some((&cam, no_views)));
    assert!(
        matches!(
            he,
            Err(weldscan::handeye::HandEyeError::CornerViewCount { poses: 4, views: 0 })
        ),
        "{he:?}"
    );
}

// ---- never a panic --------------------------------------------------------

/// Every flag of the five examples with odd values (empty, NaN, infinite,
/// negative, zero, huge, words, lists): never a panic, always exit 0, 1 or
/// 2, never a changed input. The calibration examples get a tiny session
/// (64 × 48 blank images, a matching camera) so that runs which pass the
/// checks end quickly ("no board").
#[test]
fn odd_flag_values_never_panic() {
    let d = Scratch::new("odd");
    let mut cam = rig_like_camera();
    cam.image_size = (64, 48);
    cam.intrinsics.cx = 31.5;
    cam.intrinsics.cy = 23.5;
    std::fs::write(
        d.path("cam.json"),
        serde_json::to_string(&CameraFile::from_camera(&cam, None)).unwrap(),
    )
    .unwrap();
    std::fs::create_dir_all(d.path("img")).unwrap();
    std::fs::create_dir_all(d.path("las")).unwrap();
    for n in ["01", "02", "03"] {
        write_png(&d.path(&format!("img/{n}.png")), 64, 48, 20..23, 200);
        std::fs::write(d.path(&format!("las/{n}.csv")), "u,v\n1,21.0\n").unwrap();
    }
    std::fs::write(
        d.path("robot.csv"),
        "view,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n1,1,0,0,0,0,1,0,0,0,0,1,0\n2,1,0,0,1,0,1,0,0,0,0,1,0\n3,1,0,0,2,0,1,0,0,0,0,1,0\n",
    )
    .unwrap();
    let values = ["", "nan", "-inf", "1e400", "-1", "0", "abc", "3,4"];
    let (img, cam, las, robot) = (d.s("img/01.png"), d.s("cam.json"), d.s("las"), d.s("robot.csv"));
    let images = d.s("img");
    let cases: [(&str, Vec<&str>, &[&str]); 5] = [
        (
            "extract_profile",
            vec!["--image", &img],
            &[
                "--threshold",
                "--min-width",
                "--max-width",
                "--aoi",
                "--method",
                "--policy",
            ],
        ),
        (
            "calibrate_laser_plane",
            vec!["--camera", &cam, "--images", &images, "--laser", &las],
            &["--board", "--square", "--row-offset"],
        ),
        (
            "calibrate_hand_eye",
            vec!["--camera", &cam, "--robot", &robot, "--images", &images],
            &["--board", "--square", "--robot-units", "--method"],
        ),
        (
            "sensor_design",
            vec![],
            &[
                "--focal-mm",
                "--pixel-um",
                "--resolution",
                "--distance-mm",
                "--baseline-mm",
                "--fan-deg",
                "--f-number",
                "--coc-um",
                "--usable",
                "--flank-deg",
                "--tilt-deg",
                "--sigma-px",
            ],
        ),
        ("robot_pose", vec![], &["--q"]),
    ];
    for (name, base, flags) in cases {
        for flag in flags {
            sweep_flag(&d, name, &base, flag, &values, 0);
            // The flag without its value.
            let mut args = base.clone();
            args.push(flag);
            expect(&run_unchanged(&d, name, &args), 2, &["needs"]);
        }
    }
}

/// Runs `name base flag value` for each of `values` in `d`: never a panic
/// or a changed input, an exit code from `lowest` to 2, and an `error: `
/// line whenever the run fails.
fn sweep_flag(d: &Scratch, name: &str, base: &[&str], flag: &str, values: &[&str], lowest: i32) {
    for value in values {
        let mut args = base.to_vec();
        args.extend([flag, *value]);
        let r = run_unchanged(d, name, &args);
        assert!(
            (lowest..=2).contains(&r.code),
            "{name} {args:?}: exit {}\n{}",
            r.code,
            r.stderr
        );
        if r.code != 0 {
            assert!(
                r.stderr.lines().any(|l| l.starts_with("error: ")),
                "{name} {args:?}:\n{}",
                r.stderr
            );
        }
    }
}
