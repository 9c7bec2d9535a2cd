//! calibrate_camera, simulate and scan_groove: outputs equal to inputs,
//! existing files without `--force`, unwritable folders (found before any
//! work), limits of counts, empty paths, boards and squares out of range,
//! NaN flags, missing values, bad session files.

use super::*;

/// A folder `img/` of two 64 × 48 blank images and a camera file.
fn board_images(test: &str) -> Scratch {
    let d = Scratch::new(test);
    std::fs::create_dir_all(d.path("img")).unwrap();
    for n in ["01", "02"] {
        write_png(&d.path(&format!("img/{n}.png")), 64, 48, 20..23, 200);
    }
    d
}

// ---- calibrate_camera ----------------------------------------------------

#[test]
fn calibrate_camera_never_overwrites_an_input() {
    let d = board_images("cc_input");
    let img = d.s("img");
    let base = ["--images", img.as_str(), "--board", "10x6", "--square", "20"];
    for target in ["img/01.png", "img/02.png"] {
        let out = d.s(target);
        let mut args = base.to_vec();
        args.extend(["--out", out.as_str(), "--force"]);
        expect(
            &run_unchanged(&d, "calibrate_camera", &args),
            1,
            &[target.rsplit('/').next().unwrap(), "input"],
        );
    }
    // The image folder itself, as --out (a folder) and as --report.
    let mut args = base.to_vec();
    args.extend(["--out", img.as_str()]);
    expect(&run_unchanged(&d, "calibrate_camera", &args), 1, &["folder"]);
    let mut args = base.to_vec();
    args.extend(["--report", img.as_str(), "--force"]);
    expect(
        &run_unchanged(&d, "calibrate_camera", &args),
        1,
        &["overlaps the input"],
    );
}

#[test]
fn calibrate_camera_checks_its_output_before_the_detection() {
    let d = board_images("cc_out");
    let img = d.s("img");
    let base = ["--images", img.as_str(), "--board", "10x6", "--square", "20"];
    std::fs::write(d.path("camera.json"), "mine").unwrap();
    for (out, code, words) in [
        (d.s("camera.json"), 1, vec!["camera.json", "exists", "--force"]),
        (d.s("missing/camera.json"), 1, vec!["missing", "does not exist"]),
        (String::new(), 1, vec!["empty"]),
        (
            "/proc/weldscan-camera.json".to_string(),
            1,
            vec!["cannot write", "/proc"],
        ),
    ] {
        let mut args = base.to_vec();
        args.extend(["--out", out.as_str()]);
        let r = run_unchanged(&d, "calibrate_camera", &args);
        expect(&r, code, &words);
        // Failed before any image was looked at.
        assert!(!r.stderr.contains("detect"), "{}", r.stderr);
    }
    // Without --out the blank images reach the calibration and fail there.
    let r = run_unchanged(&d, "calibrate_camera", &base);
    expect(&r, 1, &["views"]);
    // The progress line ends before the error.
    assert!(r.stderr.lines().any(|l| l.starts_with("error: ")), "{:?}", r.stderr);
}

#[test]
fn calibrate_camera_flags_are_checked_with_their_range() {
    let d = board_images("cc_flags");
    let img = d.s("img");
    for (extra, words) in [
        (vec!["--board", "0x0"], vec!["--board", "2 to 100"]),
        (vec!["--board", "10"], vec!["--board", "10x6"]),
        (vec!["--board", "axb"], vec!["--board"]),
        (vec!["--board", "1000x6"], vec!["--board", "2 to 100"]),
        (vec!["--square", "0"], vec!["--square", "positive"]),
        (vec!["--square", "-20"], vec!["--square", "positive"]),
        (vec!["--square", "NaN"], vec!["--square", "positive"]),
        (vec!["--square", "inf"], vec!["--square", "positive"]),
        (vec!["--square", "abc"], vec!["--square", "\"abc\""]),
        (vec!["--model", "xyz"], vec!["--model", "xyz"]),
        (vec!["--format", "png"], vec!["--format"]),
        (vec!["--stripe-half-width", "-1"], vec!["--stripe-half-width"]),
        (vec!["--stripe-half-width", "NaN"], vec!["--stripe-half-width"]),
        (vec!["--bogus"], vec!["unknown argument"]),
    ] {
        let mut args = vec!["--images", img.as_str(), "--board", "10x6", "--square", "20"];
        args.extend(extra.iter());
        expect(&run_unchanged(&d, "calibrate_camera", &args), 2, &words);
    }
    for flag in [
        "--images", "--board", "--square", "--model", "--out", "--laser", "--report", "--format",
    ] {
        let mut args = vec!["--images", img.as_str(), "--board", "10x6", "--square", "20"];
        args.push(flag);
        expect(&run_unchanged(&d, "calibrate_camera", &args), 2, &["needs"]);
    }
    expect(
        &run_unchanged(&d, "calibrate_camera", &["--images", &img, "--square", "20"]),
        2,
        &["missing --board"],
    );
    expect(
        &run_unchanged(&d, "calibrate_camera", &["--board", "10x6", "--square", "20"]),
        2,
        &["missing --images"],
    );
}

#[test]
fn calibrate_camera_names_the_bad_image() {
    let d = board_images("cc_images");
    write_png(&d.path("img/03.png"), 32, 48, 0..0, 0);
    let img = d.s("img");
    let base = ["--images", img.as_str(), "--board", "10x6", "--square", "20"];
    expect(
        &run_unchanged(&d, "calibrate_camera", &base),
        1,
        &["03.png", "32 × 48", "64 × 48"],
    );
    std::fs::write(d.path("img/03.png"), b"not a png").unwrap();
    expect(&run_unchanged(&d, "calibrate_camera", &base), 1, &["03.png"]);
    let empty = d.s("none");
    std::fs::create_dir_all(&empty).unwrap();
    expect(
        &run_unchanged(
            &d,
            "calibrate_camera",
            &["--images", &empty, "--board", "10x6", "--square", "20"],
        ),
        1,
        &["no png or jpeg"],
    );
    let missing = d.s("absent");
    expect(
        &run_unchanged(
            &d,
            "calibrate_camera",
            &["--images", &missing, "--board", "10x6", "--square", "20"],
        ),
        1,
        &["absent"],
    );
    // A stripe folder without the image's stripe file.
    std::fs::remove_file(d.path("img/03.png")).unwrap();
    std::fs::create_dir_all(d.path("las")).unwrap();
    let las = d.s("las");
    let mut args = base.to_vec();
    args.extend(["--laser", las.as_str()]);
    expect(&run_unchanged(&d, "calibrate_camera", &args), 1, &["01.csv"]);
}

// ---- simulate ------------------------------------------------------------

#[test]
fn simulate_writes_only_into_a_new_or_empty_folder() {
    let d = Scratch::new("sim_out");
    std::fs::create_dir_all(d.path("old/calibration/images")).unwrap();
    std::fs::write(d.path("old/calibration/images/01.png"), "precious").unwrap();
    std::fs::write(d.path("file.txt"), "mine").unwrap();
    for (out, words) in [
        (d.s("old"), vec!["not empty", "--force"]),
        (d.s("file.txt"), vec!["file.txt", "not a folder"]),
        (d.s("missing/deeper"), vec!["does not exist"]),
        ("/proc/weldscan-session".to_string(), vec!["cannot write", "/proc"]),
    ] {
        let r = run_unchanged(&d, "simulate", &["--scene", "v-groove", "--out", &out]);
        expect(&r, 1, &words);
        // Nothing rendered.
        assert!(!r.stderr.contains("rendering"), "{}", r.stderr);
    }
    expect(
        &run_unchanged(&d, "simulate", &["--scene", "v-groove", "--out", ""]),
        2,
        &["--out", "needs a value"],
    );
}

#[test]
fn simulate_flags_are_checked_with_their_range() {
    let d = Scratch::new("sim_flags");
    let out = d.s("new");
    for (extra, words) in [
        (vec!["--views", "1000000"], vec!["--views", "3 to 200"]),
        (vec!["--views", "2"], vec!["--views", "3 to 200"]),
        (vec!["--views", "-1"], vec!["--views", "whole number"]),
        (vec!["--views", "NaN"], vec!["--views", "whole number"]),
        (vec!["--snaps", "1000000"], vec!["--snaps", "1 to 2000"]),
        (vec!["--snaps", "0"], vec!["--snaps", "1 to 2000"]),
        (vec!["--board", "0x0"], vec!["--board", "2 to 100"]),
        (vec!["--board", "10x"], vec!["--board"]),
        (vec!["--square", "0"], vec!["--square", "positive"]),
        (vec!["--square", "NaN"], vec!["--square", "positive"]),
        (vec!["--square", "-inf"], vec!["--square", "positive"]),
        (vec!["--seed", "-1"], vec!["--seed"]),
        (vec!["--stripe-row-origin", "2"], vec!["--stripe-row-origin", "0 or 1"]),
        (vec!["--scene", "t-joint"], vec!["unknown --scene", "\"t-joint\""]),
        (vec!["--bogus"], vec!["unknown argument"]),
    ] {
        let mut args = vec!["--scene", "v-groove", "--out", out.as_str()];
        args.extend(extra.iter());
        expect(&run_unchanged(&d, "simulate", &args), 2, &words);
    }
    for flag in [
        "--scene", "--out", "--board", "--square", "--views", "--snaps", "--seed",
    ] {
        let mut args = vec!["--scene", "v-groove", "--out", out.as_str()];
        args.push(flag);
        expect(&run_unchanged(&d, "simulate", &args), 2, &["needs a value"]);
    }
    // A flag where the value should be.
    expect(
        &run_unchanged(&d, "simulate", &["--out", "--scene", "v-groove"]),
        2,
        &["--out", "needs a value"],
    );
    expect(
        &run_unchanged(&d, "simulate", &["--out", &out]),
        2,
        &["missing --scene"],
    );
    expect(
        &run_unchanged(&d, "simulate", &["--scene", "v-groove"]),
        2,
        &["missing --out"],
    );
}

// ---- scan_groove ---------------------------------------------------------

/// A session folder of the recording's layout with two blank board images,
/// their stripe files, robot poses and two scan stripe files.
fn groove_session(test: &str) -> Scratch {
    let d = calibration_session(test);
    let mk = |p: &str| std::fs::create_dir_all(d.path(p)).unwrap();
    mk("data/calibration/images");
    mk("data/calibration/laser");
    mk("data/scan/stripes");
    for n in ["01", "02"] {
        std::fs::copy(
            d.path(&format!("img/{n}.png")),
            d.path(&format!("data/calibration/images/{n}.png")),
        )
        .unwrap();
        std::fs::copy(
            d.path(&format!("las/{n}.csv")),
            d.path(&format!("data/calibration/laser/{n}.csv")),
        )
        .unwrap();
        std::fs::write(d.path(&format!("data/scan/stripes/{n}.csv")), "u,v\n0,500\n1,500.5\n").unwrap();
    }
    std::fs::copy(d.path("robot.csv"), d.path("data/calibration/robot_poses.csv")).unwrap();
    std::fs::copy(d.path("robot.csv"), d.path("data/scan/flange_poses.csv")).unwrap();
    d
}

#[test]
fn scan_groove_never_overwrites_an_input() {
    let d = groove_session("sg_input");
    let data = d.s("data");
    let base = ["--data", data.as_str(), "--board", "10x6", "--square", "20"];
    for (flag, target) in [
        ("--ply", "data/calibration/robot_poses.csv"),
        ("--pcd", "data/scan/flange_poses.csv"),
        ("--save-calibration", "data/calibration/images/01.png"),
    ] {
        let out = d.s(target);
        let mut args = base.to_vec();
        args.extend([flag, out.as_str(), "--force"]);
        expect(
            &run_unchanged(&d, "scan_groove", &args),
            1,
            &[target.rsplit('/').next().unwrap(), "input folder"],
        );
    }
    // The calibration bundle and the points' camera given as files.
    let (cam, bundle) = (d.s("cam.json"), d.s("bundle.json"));
    std::fs::write(&bundle, "{}").unwrap();
    for args in [
        vec![
            "--data",
            data.as_str(),
            "--calibration",
            bundle.as_str(),
            "--save-calibration",
            bundle.as_str(),
            "--force",
        ],
        vec![
            "--data",
            data.as_str(),
            "--profiles-camera",
            cam.as_str(),
            "--ply",
            cam.as_str(),
            "--force",
        ],
    ] {
        expect(
            &run_unchanged(&d, "scan_groove", &args),
            1,
            &["is the input", "overwritten"],
        );
    }
    // --report into the session folder.
    let mut args = base.to_vec();
    args.extend(["--report", data.as_str(), "--force"]);
    expect(&run_unchanged(&d, "scan_groove", &args), 1, &["overlaps the input"]);
}

#[test]
fn scan_groove_checks_its_outputs_before_the_run() {
    let d = Scratch::new("sg_out");
    std::fs::write(d.path("cloud.ply"), "mine").unwrap();
    let (ply, pcd) = (d.s("cloud.ply"), d.s("cloud.pcd"));
    for (args, words) in [
        (vec!["--ply", ply.as_str()], vec!["cloud.ply", "exists", "--force"]),
        (vec!["--pcd", pcd.as_str(), "--ply", pcd.as_str()], vec!["named twice"]),
        (vec!["--ply", "/proc/weldscan.ply"], vec!["cannot write", "/proc"]),
        (
            vec!["--save-calibration", "/no/such/folder/cal.json"],
            vec!["does not exist"],
        ),
        (vec!["--report", ply.as_str()], vec!["is a file"]),
    ] {
        let r = run_unchanged(&d, "scan_groove", &args);
        expect(&r, 1, &words);
        // The built-in simulation (seconds of rendering) never started.
        assert!(!r.stderr.contains("rendering"), "{}", r.stderr);
    }
}

#[test]
fn scan_groove_flags_are_checked_with_their_range() {
    let d = groove_session("sg_flags");
    let data = d.s("data");
    for (extra, words) in [
        (vec!["--board", "0x0"], vec!["--board", "2 to 100"]),
        (vec!["--square", "0"], vec!["--square", "positive"]),
        (vec!["--square", "NaN"], vec!["--square", "positive"]),
        (vec!["--row-offset", "NaN"], vec!["--row-offset", "-10000 to 10000"]),
        (vec!["--row-offset", "1e9"], vec!["--row-offset", "-10000 to 10000"]),
        (vec!["--robot-units", "km"], vec!["--robot-units", "km"]),
        (vec!["--scan-source", "video"], vec!["--scan-source", "video"]),
        (vec!["--model", "xyz"], vec!["xyz"]),
        (vec!["--method", "xyz"], vec!["--method", "xyz", "cog-bg"]),
        (vec!["--threshold", "0"], vec!["--threshold", "1 to 65535"]),
        (vec!["--threshold", "NaN"], vec!["--threshold"]),
        (vec!["--bogus"], vec!["unknown argument"]),
    ] {
        let mut args = vec!["--data", data.as_str()];
        args.extend(extra.iter());
        expect(&run_unchanged(&d, "scan_groove", &args), 2, &words);
    }
    for flag in [
        "--data",
        "--board",
        "--square",
        "--row-offset",
        "--ply",
        "--pcd",
        "--report",
        "--save-calibration",
        "--calibration",
    ] {
        expect(
            &run_unchanged(&d, "scan_groove", &["--data", &data, flag]),
            2,
            &["needs a value"],
        );
    }
    expect(
        &run_unchanged(&d, "scan_groove", &["--ply", ""]),
        2,
        &["--ply", "needs a value"],
    );
    expect(
        &run_unchanged(&d, "scan_groove", &["--board", "10x6"]),
        2,
        &["need --data"],
    );
}

#[test]
fn scan_groove_bad_session_files_name_file_and_line() {
    let d = groove_session("sg_files");
    let data = d.s("data");
    let base = ["--data", data.as_str(), "--board", "10x6", "--square", "20"];
    // Not a folder.
    let missing = d.s("absent");
    expect(&run_unchanged(&d, "scan_groove", &["--data", &missing]), 1, &["absent"]);
    // A manifest that is not JSON, or of another kind.
    std::fs::write(d.path("data/session.json"), "{ \"board\": ").unwrap();
    expect(&run_unchanged(&d, "scan_groove", &base), 1, &["session.json"]);
    std::fs::write(d.path("data/session.json"), "[1, 2]").unwrap();
    expect(&run_unchanged(&d, "scan_groove", &base), 1, &["session.json"]);
    std::fs::remove_file(d.path("data/session.json")).unwrap();
    // A calibration bundle that is not one.
    std::fs::write(d.path("bundle.json"), "{\"format\": \"weldscan-camera\"}").unwrap();
    let bundle = d.s("bundle.json");
    expect(
        &run_unchanged(&d, "scan_groove", &["--data", &data, "--calibration", &bundle]),
        1,
        &["bundle.json"],
    );
    // A NaN in the scan's flange poses.
    let good = std::fs::read_to_string(d.path("data/scan/flange_poses.csv")).unwrap();
    std::fs::write(
        d.path("data/scan/flange_poses.csv"),
        good.replace("2,1,0,0,0.5", "2,1,0,0,NaN"),
    )
    .unwrap();
    let r = run_unchanged(&d, "scan_groove", &base);
    assert_eq!(r.code, 1, "{}", r.stderr);
    std::fs::write(d.path("data/scan/flange_poses.csv"), good).unwrap();
    // No board in the blank calibration images: the views are named.
    expect(&run_unchanged(&d, "scan_groove", &base), 1, &["views"]);
}

/// `simulate --force` replaces an earlier session as a whole (no file of
/// the old run stays beside the new one) and refuses a folder that holds
/// no weldscan session, leaving it as it was.
#[test]
fn simulate_force_replaces_only_an_earlier_session() {
    let d = Scratch::new("sim_force");
    std::fs::create_dir_all(d.path("mine")).unwrap();
    std::fs::write(d.path("mine/notes.txt"), "precious").unwrap();
    let r = run_unchanged(
        &d,
        "simulate",
        &["--scene", "v-groove", "--out", &d.s("mine"), "--force"],
    );
    expect(&r, 1, &["session.json", "new or empty folder"]);
    assert!(!r.stderr.contains("rendering"), "{}", r.stderr);

    std::fs::create_dir_all(d.path("old/calibration/images")).unwrap();
    std::fs::write(d.path("old/calibration/images/18.png"), "stale").unwrap();
    std::fs::write(
        d.path("old/session.json"),
        r#"{"format":"weldscan-session","version":1,"board":{"cols":9,"rows":6,"square_mm":20}}"#,
    )
    .unwrap();
    let r = run(
        "simulate",
        &[
            "--scene",
            "v-groove",
            "--views",
            "3",
            "--snaps",
            "1",
            "--out",
            &d.s("old"),
            "--force",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        !d.path("old/calibration/images/18.png").exists(),
        "a stale file of the old run stayed"
    );
    assert!(d.path("old/session.json").is_file());
    let left: Vec<_> = std::fs::read_dir(&d.0)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "only `mine` and `old` remain: {left:?}");
}
