//! Randomized whole sessions: ISO 9692-1 joint classes with dimensions
//! drawn by the simulator's ISO generator (`simulate --scene iso:CLASS
//! --plain`: a straight, empty seam), boards 9×6, 8×5 and 10×6 (both square
//! parities) with 15–30 mm squares, stripe files 0- or 1-based, robot files
//! in m or mm with either column layout, the scan read from images or from
//! camera-frame points; each session through the library's session path
//! (`scan_groove`, the calibration from its own board views), some also
//! through the `scan_groove` example binary. Reported: the errors of the
//! groove's medians (measured − true; area relative) per joint class,
//! median and 95th percentile of |error|, and how often a value the truth
//! has was not measured.
//!
//! Long sweep (about 10 s per session in release on 2 busy cores; the
//! binary is built first: `cargo test --test main` does not rebuild
//! examples, and a stale binary gives other figures):
//! `cargo build --release --example scan_groove && cargo test --release --test main session_sweep_long -- --ignored --nocapture`.
//! The fast subset in the default suite (`session_sweep_fast`) calibrates
//! two sessions from their board views and scans more joints with those
//! calibrations (`--calibration`). The sessions' roots are open unless
//! `WELDSCAN_SWEEP_CLOSED=P` sets the probability of a closed one.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan::recording::{LengthUnit, PoseLayout};
use weldscan::session::{
    BoardSpec, GrooveRun, SNAP_STEP_MM, ScanGrooveOptions, ScanSource, SessionOverrides, SimulatedScene,
    SimulatedSession, scan_groove, write_simulated_session,
};
use weldscan::sim::{IsoClass, JointRanges, SceneParams, Workpiece, random_workpiece};

use super::boards_sim::median_p95;
use super::session::binary_json;

/// Boards of the sweep: inner corners (cols, rows).
const BOARDS: [(usize, usize); 3] = [(9, 6), (8, 5), (10, 6)];

/// The groove values compared: JSON name, and whether the error is
/// relative (area, in %).
const KEYS: [(&str, bool); 8] = [
    ("thickness_mm", false),
    ("top_width_mm", false),
    ("depth_mm", false),
    ("root_gap_mm", false),
    ("left_bevel_deg", false),
    ("right_bevel_deg", false),
    ("included_angle_deg", false),
    ("area_mm2", true),
];

/// The fast subset's bounds: key, |error| median and p95 (mm, °, area %).
const BOUNDS: [(&str, f64, f64); 8] = [
    ("thickness_mm", 0.003, 0.011),
    ("top_width_mm", 0.014, 0.093),
    ("depth_mm", 0.055, 1.10),
    ("root_gap_mm", 0.022, 3.03),
    ("left_bevel_deg", 0.005, 0.048),
    ("right_bevel_deg", 0.004, 0.032),
    ("included_angle_deg", 0.008, 0.049),
    ("area_mm2", 0.58, 39.5),
];

/// One random session.
#[derive(Debug, Clone, Copy)]
struct Draw {
    seed: u64,
    class: IsoClass,
    board: BoardSpec,
    row_origin: f64,
    units: LengthUnit,
    layout: PoseLayout,
    source: ScanSource,
}

fn draw(seed: u64) -> Draw {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed ^ 0x5e55_0013);
    let class = IsoClass::ALL[rng.random_range(0..IsoClass::ALL.len())];
    let (cols, rows) = BOARDS[rng.random_range(0..BOARDS.len())];
    let square_mm = (rng.random_range(15.0..30.0f64) * 10.0).round() / 10.0;
    Draw {
        seed,
        class,
        board: BoardSpec { cols, rows, square_mm },
        row_origin: if rng.random::<bool>() { 1.0 } else { 0.0 },
        units: if rng.random::<bool>() {
            LengthUnit::Metres
        } else {
            LengthUnit::Millimetres
        },
        layout: if rng.random::<bool>() {
            PoseLayout::Matrix
        } else {
            PoseLayout::Quaternion
        },
        source: if rng.random::<bool>() {
            ScanSource::Images
        } else {
            ScanSource::Points
        },
    }
}

impl std::fmt::Display for Draw {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "seed {} {} board {}x{} {} mm, rows from {}, robot {} {}, from {:?}",
            self.seed,
            self.class.key(),
            self.board.cols,
            self.board.rows,
            self.board.square_mm,
            self.row_origin,
            self.units.name(),
            self.layout,
            self.source
        )
    }
}

/// The scene of `weldscan::session::iso_scene(class, snaps, seed, true)`
/// (straight, empty) with a closed root with probability `closed`. The
/// sweeps' sessions are open (0: the population their bounds and README
/// rows were measured on) unless `WELDSCAN_SWEEP_CLOSED=P` is set
/// ([`sweep_closed`]); closed roots are in the groove sweeps.
fn session_scene(class: IsoClass, snaps: usize, seed: u64, closed: f64) -> Workpiece {
    let params = SceneParams {
        joint: JointRanges {
            closed_probability: closed,
            ..JointRanges::default()
        },
        length_mm: (SNAP_STEP_MM * snaps.saturating_sub(1) as f64 + 20.0).max(100.0),
        bent_probability: 0.0,
        fill_probability: 0.0,
        tack_probability: 0.0,
        ..SceneParams::default()
    };
    random_workpiece(class, &params, seed).unwrap()
}

/// `WELDSCAN_SWEEP_CLOSED=P`: the probability of a closed root (b = 0) of
/// the swept sessions' V, Y, single bevel, U, J, X and K (default 0).
fn sweep_closed() -> f64 {
    std::env::var("WELDSCAN_SWEEP_CLOSED").map_or(0.0, |p| p.parse().expect("WELDSCAN_SWEEP_CLOSED is a probability"))
}

/// Renders `d` (with `views` calibration views, 0: none) into a fresh folder.
fn render(d: &Draw, views: usize, snaps: usize) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("weldscan-sweep-{}-{}", d.seed, std::process::id()));
    std::fs::remove_dir_all(&dir).ok();
    std::fs::create_dir_all(&dir).unwrap();
    let workpiece = session_scene(d.class, snaps, d.seed, sweep_closed());
    write_simulated_session(
        &dir,
        &SimulatedSession {
            scene: SimulatedScene::Workpiece(Box::new(workpiece)),
            board: d.board,
            views,
            snaps,
            seed: d.seed,
            stripe_row_origin: d.row_origin,
            robot_units: d.units,
            pose_layout: d.layout,
        },
    )
    .unwrap_or_else(|e| panic!("{d}: {e}"));
    dir
}

/// The errors of one run, by key (None: the truth has it, the run not).
type Errors = BTreeMap<&'static str, Option<f64>>;

fn errors(run: &GrooveRun, dir: &Path, class: IsoClass) -> Errors {
    let text = std::fs::read_to_string(dir.join("ground_truth.json")).unwrap();
    let truth = serde_json::from_str::<serde_json::Value>(&text).unwrap()["groove"].clone();
    let mut out = Errors::new();
    for (k, relative) in KEYS {
        let want = if relative { "top_area_mm2" } else { k };
        let Some(w) = truth.get(want).and_then(|v| v.as_f64()) else {
            continue;
        };
        // The depth to the flank ends' midpoint (an X's differs with hi-lo).
        let w = match truth.get("misalignment_mm").and_then(|v| v.as_f64()) {
            Some(m) if k == "depth_mm" => super::groove_sweep::measured_depth_truth(class, w, m),
            _ => w,
        };
        out.insert(
            k,
            run.median(k)
                .map(|g| if relative { 100.0 * (g - w) / w } else { g - w }),
        );
    }
    out
}

fn scan(dir: &Path, d: &Draw, calibration: Option<&Path>) -> Result<GrooveRun, weldscan::Error> {
    scan_groove(&ScanGrooveOptions {
        data: dir.to_path_buf(),
        overrides: SessionOverrides {
            scan_source: Some(d.source),
            ..Default::default()
        },
        calibration: calibration.map(Path::to_path_buf),
        ..Default::default()
    })
}

/// The library with the saved `bundle`, and the `scan_groove` binary on
/// `dir` with it, give `run`'s medians to 1e-9.
fn check_binary(dir: &Path, d: &Draw, bundle: &Path, run: &GrooveRun) {
    let again = scan(dir, d, Some(bundle)).unwrap_or_else(|e| panic!("{d}: {e}"));
    for (k, _) in KEYS {
        let (a, b) = (run.median(k), again.median(k));
        assert!(
            a.zip(b)
                .map_or(a.is_none() && b.is_none(), |(a, b)| (a - b).abs() <= 1e-9),
            "saved calibration {d} {k}: {a:?} vs {b:?}"
        );
    }
    let source = match d.source {
        ScanSource::Images => "images",
        ScanSource::Stripes => "stripes",
        ScanSource::Points => "points",
    };
    let board = format!("{}x{}", d.board.cols, d.board.rows);
    let square = d.board.square_mm.to_string();
    let args = [
        "--data",
        dir.to_str().unwrap(),
        "--board",
        &board,
        "--square",
        &square,
        "--scan-source",
        source,
        "--calibration",
        bundle.to_str().unwrap(),
        "--json",
    ];
    let Some((code, out, err)) = binary_json(&args) else {
        return;
    };
    assert_eq!(code, Some(0), "{d}: {err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    for (k, _) in KEYS {
        let (a, b) = (run.median(k), v[k].as_f64());
        assert!(
            a.zip(b)
                .map_or(a.is_none() && b.is_none(), |(a, b)| (a - b).abs() <= 1e-9),
            "binary {d} {k}: {a:?} vs {b:?} (is the binary current? cargo build --example scan_groove)"
        );
    }
    eprintln!("{d}: the scan_groove binary gives the same medians");
}

/// Per class and key: the errors seen, and how many were not measured.
#[derive(Default)]
struct Table {
    errors: BTreeMap<(&'static str, &'static str), Vec<f64>>,
    missing: BTreeMap<(&'static str, &'static str), usize>,
    failed: Vec<String>,
}

impl Table {
    fn add(&mut self, d: &Draw, e: &Errors) {
        let line: Vec<String> = e
            .iter()
            .map(|(k, v)| v.map_or(format!("{k} -"), |v| format!("{k} {v:+.3}")))
            .collect();
        eprintln!("{d}: {}", line.join(", "));
        for (k, v) in e {
            match v {
                Some(v) => self.errors.entry((d.class.key(), k)).or_default().push(v.abs()),
                None => *self.missing.entry((d.class.key(), k)).or_default() += 1,
            }
        }
    }

    /// Prints the table; returns the median, p95 and count over all
    /// classes per key.
    fn print(&self, label: &str) -> BTreeMap<&'static str, (f64, f64, usize)> {
        eprintln!("{label}: |error| median / p95 (n, not measured); area in %");
        let classes: Vec<&str> = IsoClass::ALL.iter().map(|c| c.key()).collect();
        for class in &classes {
            let mut line = String::new();
            for (k, _) in KEYS {
                let miss = self.missing.get(&(*class, k)).copied().unwrap_or(0);
                if let Some(v) = self.errors.get(&(*class, k)) {
                    let (m, p) = median_p95(v.clone());
                    line += &format!(" {k} {m:.3}/{p:.3} ({}, {miss})", v.len());
                } else if miss > 0 {
                    line += &format!(" {k} - (0, {miss})");
                }
            }
            if !line.is_empty() {
                eprintln!("  {class}:{line}");
            }
        }
        let mut all = BTreeMap::new();
        for (k, _) in KEYS {
            let v: Vec<f64> = self
                .errors
                .iter()
                .filter(|((_, key), _)| *key == k)
                .flat_map(|(_, v)| v.iter().copied())
                .collect();
            if !v.is_empty() {
                let (m, p) = median_p95(v.clone());
                eprintln!("  all {k}: median {m:.3} p95 {p:.3} (n {})", v.len());
                all.insert(k, (m, p, v.len()));
            }
        }
        for f in &self.failed {
            eprintln!("  failed: {f}");
        }
        all
    }
}

/// The simulator rig's exact calibration saved in `dir` (for runs that
/// separate the calibration's error from the measurement's).
fn exact_bundle(dir: &Path) -> PathBuf {
    let rig = weldscan::sim::Rig::rig_2019();
    let exact = weldscan::pipeline::Calibration {
        sensor: weldscan::laser::LaserSensor::new(rig.camera, rig.laser_plane),
        flange_from_camera: rig.flange_from_camera,
    };
    let path = dir.join("exact_calibration.json");
    exact.save(&path).unwrap();
    path
}

/// With `WELDSCAN_SWEEP_DUMP=DIR` set, writes each snap's measured points
/// in the laser plane of the calibration used (`s h` per line) to
/// `DIR/CLASS_SEED_SNAP.txt`, headed by the snap's truth (`# key value`)
/// and what was measured (`# measured key value`), and the ray-cast truth
/// points of the snap (the session's `scan/profiles`, camera frame) in the
/// same plane frame to `DIR/CLASS_SEED_SNAP_truth.txt` (for looking at
/// failures; not used by the assertions). The session folders are kept.
fn dump_profiles(d: &Draw, run: &GrooveRun, dir: &Path) {
    let Ok(out) = std::env::var("WELDSCAN_SWEEP_DUMP") else {
        return;
    };
    let frame = weldscan::groove::ProfileFrame::new(&run.calibration.sensor.plane);
    let text = std::fs::read_to_string(dir.join("scan/profile_truth.json")).unwrap();
    let truth: serde_json::Value = serde_json::from_str(&text).unwrap();
    let by_snap = run.scan.cloud.indices_by_snap();
    for (k, id) in run.scan.snap_ids.iter().enumerate() {
        let mut text = String::new();
        if let Some(t) = truth["snaps"]
            .as_array()
            .and_then(|a| a.get(id - 1))
            .and_then(|t| t.as_object())
        {
            for (key, v) in t {
                if let Some(v) = v.as_f64() {
                    text.push_str(&format!("# {key} {v}\n"));
                }
            }
        }
        match run.scan.report.profiles.get(k) {
            Some(Ok(weldscan::groove::Joint::Groove(m))) => {
                text.push_str(&format!("# measured class {:?}\n", m.class));
                for p in weldscan::groove::GrooveParameter::ALL {
                    if let Some(v) = m.value(p) {
                        text.push_str(&format!("# measured {} {v}\n", p.key()));
                    }
                }
            }
            Some(Ok(j)) => text.push_str(&format!("# measured class {:?}\n", j.class())),
            Some(Err(e)) => text.push_str(&format!("# measured error {e}\n")),
            None => {}
        }
        for &i in by_snap.get(k).map(Vec::as_slice).unwrap_or_default() {
            let q = frame.to_2d(&run.scan.cloud.points[i].camera);
            text.push_str(&format!("{} {}\n", q.x, q.y));
        }
        let name = format!("{out}/{}_{}_{}", d.class.key(), d.seed, k);
        std::fs::write(format!("{name}.txt"), text).unwrap();
        let points = std::fs::read_to_string(dir.join(format!("scan/profiles/{id:02}.csv"))).unwrap();
        let mut text = String::new();
        for line in points.lines().skip(1) {
            let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            let q = frame.to_2d(&nalgebra::Point3::new(v[0], v[1], v[2]));
            text.push_str(&format!("{} {}\n", q.x, q.y));
        }
        std::fs::write(format!("{name}_truth.txt"), text).unwrap();
    }
}

/// Whole sessions over `seeds`: each calibrated from its own views and
/// scanned; every `binary_every`-th also through the binary.
/// `WELDSCAN_SWEEP_EXACT=1`: scanned with the simulator rig's exact
/// calibration instead (no board views rendered, no binary run);
/// `WELDSCAN_SWEEP_SOURCE=images|points`: every session scanned from that
/// source.
fn sweep(seeds: std::ops::Range<u64>, views: usize, snaps: usize, binary_every: u64, label: &str) -> Table {
    let mut table = Table::default();
    let exact = std::env::var("WELDSCAN_SWEEP_EXACT").is_ok_and(|v| v == "1");
    let source: Option<ScanSource> = std::env::var("WELDSCAN_SWEEP_SOURCE").ok().map(|s| s.parse().unwrap());
    for seed in seeds {
        let mut d = draw(seed);
        if let Some(s) = source {
            d.source = s;
        }
        let dir = render(&d, if exact { 0 } else { views }, snaps);
        let bundle = exact.then(|| exact_bundle(&dir));
        match scan(&dir, &d, bundle.as_deref()) {
            Ok(run) => {
                table.add(&d, &errors(&run, &dir, d.class));
                dump_profiles(&d, &run, &dir);
                if !exact && seed % binary_every == 0 {
                    let bundle = dir.join("calibration.json");
                    run.calibration.save(&bundle).unwrap();
                    check_binary(&dir, &d, &bundle, &run);
                }
            }
            Err(e) => table.failed.push(format!("{d}: {e}")),
        }
        if std::env::var("WELDSCAN_SWEEP_DUMP").is_ok() {
            eprintln!("{d}: session kept in {}", dir.display());
        } else {
            std::fs::remove_dir_all(&dir).ok();
        }
    }
    table.print(label);
    table
}

#[test]
#[ignore = "long sweep: cargo build --release --example scan_groove && cargo test --release --test main session_sweep_long -- --ignored --nocapture"]
fn session_sweep_long() {
    // `WELDSCAN_SWEEP_SEEDS=A..B`: those seeds only, each through the binary.
    if let Ok(r) = std::env::var("WELDSCAN_SWEEP_SEEDS") {
        let (a, b) = r.split_once("..").expect("A..B");
        sweep(
            a.parse().unwrap()..b.parse().unwrap(),
            8,
            3,
            1,
            &format!("session sweep seeds {r}"),
        );
        return;
    }
    sweep(0..40, 8, 3, 10, "session sweep seeds 0..40");
    // Seeds never looked at while developing, run last.
    sweep(9100..9110, 8, 3, 5, "session sweep unseen 9100..9110");
}

/// The fast subset: two sessions calibrated from their own 8 board views
/// (one through the binary as well), then eight more joints scanned with
/// those two calibrations (their folders hold no board views).
#[test]
fn session_sweep_fast() {
    let start = std::time::Instant::now();
    let mut table = Table::default();
    let mut bundles = Vec::new();
    let keep = std::env::temp_dir().join(format!("weldscan-sweep-bundles-{}", std::process::id()));
    std::fs::create_dir_all(&keep).unwrap();
    for seed in [500, 501] {
        let d = draw(seed);
        let dir = render(&d, 8, 3);
        let run = scan(&dir, &d, None).unwrap_or_else(|e| panic!("{d}: {e}"));
        table.add(&d, &errors(&run, &dir, d.class));
        let bundle = keep.join(format!("{seed}.json"));
        run.calibration.save(&bundle).unwrap();
        if seed == 500 {
            check_binary(&dir, &d, &bundle, &run);
        }
        bundles.push(bundle);
        std::fs::remove_dir_all(&dir).ok();
    }
    eprintln!("two calibrated sessions: {:.1} s", start.elapsed().as_secs_f64());
    for seed in 502..510 {
        let d = draw(seed);
        let dir = render(&d, 0, 3);
        let bundle = &bundles[(seed % 2) as usize];
        match scan(&dir, &d, Some(bundle)) {
            Ok(run) => table.add(&d, &errors(&run, &dir, d.class)),
            Err(e) => table.failed.push(format!("{d}: {e}")),
        }
        std::fs::remove_dir_all(&dir).ok();
    }
    std::fs::remove_dir_all(&keep).ok();
    eprintln!("with eight scans: {:.1} s", start.elapsed().as_secs_f64());
    let all = table.print("session sweep fast subset seeds 500..510");
    assert!(table.failed.is_empty(), "{:?}", table.failed);
    // What this subset measures, all classes together (README, session
    // sweep): |error| median and p95 bounds, each the measured figure with
    // a margin of 10 % (at least 0.002; seeded: the margin only absorbs harmless numerical
    // change; a better groove measurement passes; thickness and angles
    // tightened in round 7 to the figures with the manifest's stripe
    // threshold of 20 DN, top width and area left where they were). Several p95 are far
    // beyond issue 13's targets: the groove measurement's, per class in the
    // README (V and double V root gaps not found, single-bevel, Y and
    // double-bevel areas).
    for (k, median_max, p95_max) in BOUNDS {
        let (m, p, n) = all[k];
        assert!(n >= 3, "{k}: measured on {n} sessions");
        assert!(
            m <= median_max && p <= p95_max,
            "{k}: median {m} > {median_max} or p95 {p} > {p95_max}"
        );
    }
}

/// Why every J session's top width and gap were short (round 12): no
/// bias. The square face's top edge is not seen from above; the groove
/// crate puts it half a sample spacing beyond the plate top's first
/// sample, an error within half a spacing (0.185 mm here) set by where the
/// edge falls between two columns. A session's three snaps of a straight,
/// plain seam see the same section through the same columns (the same
/// measurement to 1e-9), so its median is one profile's error; over J
/// scenes the edge's error spreads over ± half a spacing about zero.
/// Measured against the ray-cast edge in the laser plane (the section's
/// edge line crossing the plane), from the exact rig's ray-cast points.
#[test]
fn j_square_face_edge_is_within_half_a_spacing_and_unbiased() {
    use nalgebra::{Point2, Point3, Vector3};
    use weldscan::geometry::{Line3, LinePlaneIntersection, intersect_line_plane};
    use weldscan::groove::{GrooveParams, ProfileFrame, measure_profile};
    use weldscan::sim::{Rig, scan_workpiece, scene_view};
    let rig = Rig::rig_2019();
    let frame = ProfileFrame::new(&rig.laser_plane);
    let mut errors = Vec::new();
    for seed in 0..24 {
        let w = session_scene(IsoClass::J, 3, seed, 0.0);
        let scan = scan_workpiece(&rig, &w, &scene_view(&w, 3, 5.0, seed)).unwrap();
        let mut per_snap = Vec::new();
        for (snap, t) in scan.snaps.iter().zip(&scan.truth) {
            let camera_from_section = (snap.base_from_flange * rig.flange_from_camera).inverse()
                * scan.base_from_workpiece
                * w.seam.workpiece_from_section(t.s);
            // The section's right (square face) edge, a line along the
            // seam, where it crosses the laser plane.
            let line = Line3::new(
                camera_from_section * Point3::new(t.right_edge.x, 0.0, t.right_edge.y),
                camera_from_section * Vector3::y(),
            )
            .unwrap();
            let LinePlaneIntersection::Point { point, .. } = intersect_line_plane(&line, &rig.laser_plane) else {
                panic!("seed {seed}: the edge line does not cross the laser plane");
            };
            let edge = frame.to_2d(&point);
            let pts: Vec<Point2<f64>> = snap
                .image
                .truth
                .iter()
                .flatten()
                .map(|c| frame.to_2d(&c.point_camera))
                .collect();
            let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
            per_snap.push(m.right_edge.x - edge.x);
        }
        assert!(
            per_snap.iter().all(|e| (e - per_snap[0]).abs() < 1e-9),
            "seed {seed}: snaps {per_snap:?}"
        );
        errors.push(per_snap[0]);
    }
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    let worst = errors.iter().fold(0.0f64, |a, e| a.max(e.abs()));
    eprintln!(
        "J square face edge: mean {mean:+.4} mm, worst {worst:.4} over {}",
        errors.len()
    );
    assert!(worst < 0.5 * 0.19, "worst {worst}");
    assert!(mean.abs() < 0.03, "mean {mean}");
    assert!(errors.iter().any(|&e| e > 0.05) && errors.iter().any(|&e| e < -0.05));
}
