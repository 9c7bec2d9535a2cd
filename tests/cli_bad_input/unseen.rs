//! Inputs of the kind scripts outside this repository try: every flag of
//! calibrate_camera, simulate, scan_groove and plan_passes with odd values,
//! and the cases found by hand that were wrong (each asserts the exit
//! code, the message and unchanged inputs).

use super::*;

/// Every flag of the four examples with odd values (empty, NaN, infinite,
/// negative, zero, huge, words, lists): never a panic, always exit 0, 1 or
/// 2 with an `error: ` line, never a changed input. Runs that pass the
/// checks end quickly: the outputs are files that exist (no `--force`), so
/// nothing is rendered or calibrated.
#[test]
fn odd_flag_values_of_the_long_runs_never_panic() {
    let d = Scratch::new("odd_long");
    std::fs::create_dir_all(d.path("img")).unwrap();
    write_png(&d.path("img/01.png"), 64, 48, 20..23, 200);
    std::fs::create_dir_all(d.path("full")).unwrap();
    std::fs::write(d.path("full/old.txt"), "mine").unwrap();
    std::fs::write(d.path("old.json"), "mine").unwrap();
    let (img, full, old) = (d.s("img"), d.s("full"), d.s("old.json"));
    let values = ["", "nan", "-inf", "1e400", "-1", "0", "abc", "3,4", "0x0", "--force"];
    let cases: [(&str, Vec<&str>, &[&str]); 4] = [
        (
            "calibrate_camera",
            vec!["--images", &img, "--board", "10x6", "--square", "20", "--out", &old],
            &[
                "--board",
                "--square",
                "--model",
                "--stripe-half-width",
                "--format",
                "--images",
            ],
        ),
        (
            "simulate",
            vec!["--scene", "v-groove", "--out", &full],
            &[
                "--scene",
                "--board",
                "--square",
                "--views",
                "--snaps",
                "--seed",
                "--stripe-row-origin",
            ],
        ),
        (
            "scan_groove",
            vec!["--ply", &old],
            &[
                "--model",
                "--data",
                "--board",
                "--square",
                "--row-offset",
                "--robot-units",
                "--scan-source",
            ],
        ),
        (
            "plan_passes",
            vec!["--svg", &old],
            &[
                "--groove",
                "--wire-mm",
                "--wire-speed-m-min",
                "--travel-mm-s",
                "--efficiency",
                "--bead-area-mm2",
                "--reinforcement-mm",
                "--overhang-mm",
                "--width-to-height",
                "--overlap",
            ],
        ),
    ];
    for (name, base, flags) in cases {
        for flag in flags {
            sweep_flag(&d, name, &base, flag, &values, 1);
        }
    }
}

#[test]
fn robot_pose_rejects_axis_values_beyond_one_turn() {
    let r = run("robot_pose", &["--q", "1e308,0,0,0,0,0"]);
    expect(&r, 2, &["A1", "one turn"]);
    // The message is short: no 300-digit number.
    assert!(r.stderr.len() < 200, "{}", r.stderr);
    expect(
        &run("robot_pose", &["--q", "0,0,0,0,400,0", "--degrees"]),
        2,
        &["A5", "360"],
    );
    // Within a turn but outside the limits: the run fails, naming the limits.
    expect(&run("robot_pose", &["--q", "0,0,0,0,0,6.2"]), 1, &["A6", "limits"]);
    expect(&run("robot_pose", &["--q", ",,,,,"]), 2, &["A1"]);
}

#[test]
fn plan_passes_rejects_beads_no_torch_lays() {
    let g = ["--groove", "t=20,alpha=60"];
    // A bead of 1e-300 mm² (was: a 300-digit bead count).
    let mut args = g.to_vec();
    args.extend(["--bead-area-mm2", "1e-300"]);
    let r = run("plan_passes", &args);
    expect(&r, 2, &["--bead-area-mm2", "0.01 to 10000"]);
    assert!(r.stderr.len() < 200, "{}", r.stderr);
    // A travel speed that makes a 10⁹ mm² bead (was: "nothing to fill").
    let mut args = g.to_vec();
    args.extend(["--travel-mm-s", "1e-9"]);
    expect(
        &run("plan_passes", &args),
        2,
        &["bead area of the process", "[0.01, 1e4]"],
    );
    // A key given twice.
    expect(
        &run("plan_passes", &["--groove", "t=20,alpha=60,t=30"]),
        2,
        &["t is given twice"],
    );
    expect(&run("plan_passes", &["--groove", "class=z,t=20"]), 2, &["class=z"]);
    expect(&run("plan_passes", &["--groove", "t=20,alpha"]), 2, &["key=value"]);
    expect(&run("plan_passes", &g), 0, &[]);
}

#[test]
fn odd_images_and_camera_files_are_named() {
    let d = Scratch::new("odd_files");
    write_png(&d.path("one.png"), 1, 1, 0..0, 0);
    std::fs::write(d.path("empty.png"), b"").unwrap();
    std::fs::write(d.path("text.png"), b"hello").unwrap();
    // A 1 × 1 image: no stripe, a hint, exit 0.
    expect(
        &run_unchanged(&d, "extract_profile", &["--image", &d.s("one.png")]),
        0,
        &["no valid column"],
    );
    for bad in ["empty.png", "text.png"] {
        expect(
            &run_unchanged(&d, "extract_profile", &["--image", &d.s(bad)]),
            1,
            &[bad],
        );
    }
    // A folder where a file is expected.
    expect(
        &run_unchanged(&d, "extract_profile", &["--image", &d.0.display().to_string()]),
        1,
        &["weldscan-cli"],
    );
    expect(
        &run_unchanged(&d, "sensor_design", &["--sensor", &d.0.display().to_string()]),
        1,
        &["cannot read"],
    );
    // Camera files that are not camera files.
    std::fs::create_dir_all(d.path("img")).unwrap();
    write_png(&d.path("img/01.png"), 64, 48, 20..23, 200);
    std::fs::create_dir_all(d.path("las")).unwrap();
    std::fs::write(d.path("las/01.csv"), "u,v\n1,21\n").unwrap();
    std::fs::write(
        d.path("robot.csv"),
        "view,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n1,1,0,0,0,0,1,0,0,0,0,1,0\n",
    )
    .unwrap();
    let (img, las, robot) = (d.s("img"), d.s("las"), d.s("robot.csv"));
    for text in [
        "{}",
        "not json",
        "",
        "[1,2,3]",
        "{\"format\": \"weldscan-sensor\", \"version\": 1}",
    ] {
        std::fs::write(d.path("cam.json"), text).unwrap();
        let cam = d.s("cam.json");
        expect(
            &run_unchanged(
                &d,
                "calibrate_laser_plane",
                &["--camera", &cam, "--images", &img, "--laser", &las],
            ),
            1,
            &["cam.json"],
        );
        expect(
            &run_unchanged(
                &d,
                "calibrate_hand_eye",
                &["--camera", &cam, "--robot", &robot, "--images", &img],
            ),
            1,
            &["cam.json"],
        );
    }
    // Text that is neither JSON nor a YAML mapping says so.
    std::fs::write(d.path("cam.json"), "not json").unwrap();
    let cam = d.s("cam.json");
    expect(
        &run_unchanged(
            &d,
            "calibrate_laser_plane",
            &["--camera", &cam, "--images", &img, "--laser", &las],
        ),
        1,
        &["cam.json:1", "not a camera file"],
    );
}

/// A failed write says "cannot write", a failed read "cannot read"
/// (`Error::Write` and `Error::Io`).
#[test]
fn write_and_read_failures_are_told_apart() {
    let file = CameraFile::from_camera(&rig_like_camera(), None);
    let err = file.save(Path::new("/proc/weldscan-camera.json")).unwrap_err();
    assert!(matches!(err, weldscan::Error::Write { .. }), "{err:?}");
    assert!(
        err.to_string().starts_with("cannot write /proc/weldscan-camera.json"),
        "{err}"
    );
    let err = CameraFile::load(Path::new("/proc/weldscan-no-such-file.json")).unwrap_err();
    assert!(matches!(err, weldscan::Error::Io { .. }), "{err:?}");
    assert!(
        err.to_string()
            .starts_with("cannot read /proc/weldscan-no-such-file.json"),
        "{err}"
    );
}

/// `example … | head`: a reader that closes standard output early ends the
/// run quietly with exit 141 (128 + SIGPIPE), no panic message.
#[test]
fn a_closed_standard_output_ends_the_run_quietly() {
    use std::process::{Command, Stdio};
    for name in ["robot_pose", "sensor_design", "plan_passes"] {
        let mut child = Command::new(examples_dir().join(name))
            .arg("--help")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot run example {name}: {e}"));
        // The reader goes away before the example prints its help.
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("wait for the example");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{name}: {stderr}");
        assert!(
            matches!(out.status.code(), Some(0) | Some(141)),
            "{name}: exit {:?}, {stderr}",
            out.status.code()
        );
    }
}
