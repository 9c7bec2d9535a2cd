//! Randomized sweep of the groove measurement over simulated ISO 9692-1
//! scenes: every class, random dimensions (t 6–40 mm, α 30–90°, b 0–4 and
//! closed, b = 0, for 15 % of the joints but I, T and lap, c 0–3, R 3–8,
//! hi-lo 0–2), plate edges and the table in view, gaps with a
//! floor or a hole, partial fills and tacks, straight and bent seams (radius
//! down to 50 mm). Each scene is rendered, its stripes extracted as a real
//! sensor would, assembled with the true calibration and measured by
//! `measure_scan`; the truth of each profile is the section the laser line
//! crosses at the aim point.
//!
//! The full sweep (≥ 200 scenes) prints the error table of the README's
//! "Groove measurement" section:
//!
//! ```text
//! cargo test --release --test main groove_sweep_200 -- --ignored --nocapture
//! ```
//!
//! and, scanned densely (9 profiles 5 mm apart instead of 3 15 mm apart):
//!
//! ```text
//! GROOVE_SWEEP_SNAPS=9 GROOVE_SWEEP_SPACING_MM=5 cargo test --release --test main groove_sweep_200 -- --ignored --nocapture
//! ```
//!
//! A profile whose measurement leaves its class undecided
//! (`GrooveMeasurement::class_undecided`: a fill hides the root and the
//! plates' thickness is not seen, a V's and a U's walls alike above it)
//! counts as class right when the class it names (the flank reading) is
//! the true one, as any profile; a table after the classes' counts the
//! undecided ones per class, how many of them name the true class, and
//! how many have the true class among the two (their errors are
//! tallied: a filled section's visible parameters do not depend on which
//! of the two it is).
//!
//! `GROOVE_SWEEP_FAILURES=1` also lists every profile whose class is wrong
//! and the errors per class; `GROOVE_SWEEP_OUTLIERS=F` every error beyond
//! F times the issue's tolerance (seed, snap, class, parameter, measured,
//! truth; `0`: every error). `GROOVE_SWEEP_CLOSED=P` sets the
//! probability of a closed root (b = 0) of the full and held-out sweeps
//! (`JointRanges::closed_probability`, default 0.15; `0` gives the open
//! scenes of rounds up to 12, bit for bit).

use weldscan::groove::{ClassUndecided, GrooveParameter, GrooveParams, Joint, JointClass, measure_scan};
use weldscan::sim::{
    IsoClass, JointRanges, Rig, SceneParams, SectionTruth, random_workpiece, scan_workpiece, scene_view,
};

use crate::common::sim_cloud;

/// Sections this close (mm) to a tack's end are ambiguous (the laser line
/// crosses a range of arc lengths) and left out.
const TACK_END_MARGIN_MM: f64 = 20.0;

/// The groove crate's class for a joint of `class`, for the classes it
/// tells apart today (`None`: not supported yet).
fn expected_class(class: IsoClass) -> Option<JointClass> {
    match class {
        IsoClass::V | IsoClass::Y | IsoClass::DoubleV => Some(JointClass::SingleV),
        IsoClass::SingleBevel | IsoClass::DoubleBevel => Some(JointClass::SingleBevel),
        IsoClass::U => Some(JointClass::U),
        IsoClass::J => Some(JointClass::J),
        IsoClass::Fillet | IsoClass::Lap => Some(JointClass::Fillet),
        IsoClass::I => Some(JointClass::SquareButt),
    }
}

fn joint_class(j: &Joint) -> JointClass {
    match j {
        Joint::Groove(m) => m.class,
        Joint::Fillet(_) => JointClass::Fillet,
    }
}

/// Why a measured joint's class is not decided, if so.
fn undecided(j: &Joint) -> Option<ClassUndecided> {
    match j {
        Joint::Groove(m) => m.class_undecided(),
        Joint::Fillet(_) => None,
    }
}

/// One measured profile against its truth.
struct Outcome {
    class: IsoClass,
    seed: u64,
    snap: usize,
    truth: SectionTruth,
    measured: Option<Joint>,
    /// Why it was not measured (the error's message).
    error: Option<String>,
}

/// With `GROOVE_SWEEP_DUMP=DIR` set, writes each profile's laser-plane
/// points `(s, h)` with its truth to `DIR/CLASS_SEED_SNAP.txt` (for looking
/// at failures; not used by the assertions). These are the first pass's
/// profiles, in the laser plane's own frame: `measure_scan`'s second pass
/// measures sections normal to the seam, and a laser plane tilted to the
/// section stretches a profile's heights by the inverse cosine of the tilt
/// (about 9 % in some sweep scenes), so a case read only by the second pass
/// may not reproduce from its dump.
fn dump_profiles(
    class: IsoClass,
    seed: u64,
    cloud: &weldscan::groove::PointCloud,
    plane: &weldscan::geometry::Plane,
    truth: &[SectionTruth],
) {
    let Ok(dir) = std::env::var("GROOVE_SWEEP_DUMP") else {
        return;
    };
    let frame = weldscan::groove::ProfileFrame::new(plane);
    for (snap, idx) in cloud.indices_by_snap().iter().enumerate() {
        let mut text = String::new();
        if let Some(t) = truth.get(snap) {
            for (k, v) in t.entries() {
                text.push_str(&format!("# {k} {v}\n"));
            }
        }
        for &i in idx {
            let q = frame.to_2d(&cloud.points[i].camera);
            text.push_str(&format!("{} {}\n", q.x, q.y));
        }
        let _ = std::fs::write(format!("{dir}/{class}_{seed}_{snap}.txt"), text);
    }
}

/// Renders and measures the scene of `seed` (class `IsoClass::ALL[seed %
/// 10]` unless `class` is given), `snaps` profiles `spacing` mm apart
/// (the sweeps: 3 profiles 15 mm apart, or N profiles D mm apart with
/// `GROOVE_SWEEP_SNAPS=N` and `GROOVE_SWEEP_SPACING_MM=D` set: a denser
/// scan steadies the seam fit on bends).
fn measure_scene(
    rig: &Rig,
    scene: &SceneParams,
    seed: u64,
    class: Option<IsoClass>,
    snaps: usize,
    spacing: f64,
) -> Vec<Outcome> {
    let class = class.unwrap_or(IsoClass::ALL[(seed % IsoClass::ALL.len() as u64) as usize]);
    let w = random_workpiece(class, scene, seed).unwrap();
    let view = scene_view(&w, snaps, spacing, seed);
    let scan = scan_workpiece(rig, &w, &view).unwrap();
    let (cloud, cams) = sim_cloud(rig, &scan.snaps);
    if let Ok(cloud) = &cloud {
        dump_profiles(class, seed, cloud, &rig.laser_plane, &scan.truth);
    }
    let report = cloud.map_err(|e| e.to_string()).and_then(|cloud| {
        measure_scan(&cloud, &rig.laser_plane, &cams, &GrooveParams::default()).map_err(|e| e.to_string())
    });
    if std::env::var_os("GROOVE_SWEEP_SECTIONS").is_some()
        && let Ok(r) = &report
    {
        print_sections(class, seed, &w, &scan, r);
    }
    scan.truth
        .into_iter()
        .enumerate()
        .map(|(k, truth)| {
            let got = match &report {
                Ok(r) => match r.profiles.get(k) {
                    Some(Ok(j)) => Ok(j.clone()),
                    Some(Err(e)) => Err(e.to_string()),
                    None => Err("no profile".to_string()),
                },
                Err(e) => Err(e.clone()),
            };
            Outcome {
                class,
                seed,
                snap: k,
                measured: got.as_ref().ok().cloned(),
                error: got.err(),
                truth,
            }
        })
        .collect()
}

/// With `GROOVE_SWEEP_SECTIONS` set, prints one line per snap measured:
/// the seam's true radius (0: straight), the estimated section's tangent
/// error in the true section's frame (yaw about the true groove normal,
/// positive towards +across; pitch towards the normal), its roll (the
/// estimated up turned about the tangent from the true normal, positive
/// towards +across), all in the true section through the snap's root, the
/// signed errors (measured − true) of the left and right bevel and the
/// included angle (degrees), of the top width, thickness, depth and root
/// face (mm), and whether the seam was taken for straight (one tangent).
/// With three snaps also a `bow:` line per scene (the middle root's
/// distance from the end roots' line, mm). For finding which error of
/// the section moves the angles (not used by the assertions).
fn print_sections(
    class: IsoClass,
    seed: u64,
    w: &weldscan::sim::Workpiece,
    scan: &weldscan::sim::WorkpieceScan,
    report: &weldscan::groove::SeamReport,
) {
    let radius = if w.seam.curvature() == 0.0 {
        0.0
    } else {
        1.0 / w.seam.curvature()
    };
    if let [a, b, c] = report.seam.as_slice() {
        let chord = (c.root - a.root).normalize();
        let off = b.root - a.root;
        let bow = off - chord * off.dot(&chord);
        eprintln!(
            "bow: {class} {seed} {radius:.1} {:.4} {:.4}",
            bow.norm(),
            (c.root - a.root).norm()
        );
    }
    for p in &report.seam {
        let Some(truth) = scan.truth.get(p.snap) else { continue };
        let Some(Ok(j)) = report.profiles.get(p.snap) else {
            continue;
        };
        if Some(joint_class(j)) != expected_class(class) {
            continue;
        }
        // The true section through the snap's root (the laser plane meets
        // the root some way along the seam from the aim's section `truth.s`).
        let frame = |s: f64| scan.base_from_workpiece * w.seam.workpiece_from_section(s);
        let mut s = truth.s;
        for _ in 0..8 {
            let f = frame(s);
            s += (p.root - f.translation.vector)
                .coords
                .dot(&(f.rotation * nalgebra::Vector3::y()));
        }
        let r = frame(s).rotation;
        let (x, y, z) = (
            r * nalgebra::Vector3::x(),
            r * nalgebra::Vector3::y(),
            r * nalgebra::Vector3::z(),
        );
        let yaw = p.tangent.dot(&x).atan2(p.tangent.dot(&y)).to_degrees();
        let pitch = p.tangent.dot(&z).atan2(p.tangent.dot(&y)).to_degrees();
        let roll = p.normal.dot(&x).atan2(p.normal.dot(&z)).to_degrees();
        let err = |q: GrooveParameter| {
            let t = truth.entries().into_iter().find(|(k, _)| *k == q.key())?.1;
            Some(j.value(q)? - t)
        };
        let show = |v: Option<f64>| v.map_or("nan".to_string(), |v| format!("{v:.4}"));
        let straight = report.seam.iter().all(|q| q.tangent == p.tangent);
        eprintln!(
            "section: {class} {seed} {} {radius:.1} {yaw:.4} {pitch:.4} {roll:.4} {} {} {} {} {} {} {} {}",
            p.snap,
            show(err(GrooveParameter::LeftBevel)),
            show(err(GrooveParameter::RightBevel)),
            show(err(GrooveParameter::IncludedAngle)),
            show(err(GrooveParameter::TopWidth)),
            show(err(GrooveParameter::Thickness)),
            show(err(GrooveParameter::Depth)),
            show(err(GrooveParameter::RootFace)),
            if straight { "straight" } else { "curved" },
        );
    }
}

/// Per parameter, the absolute errors (area: relative, %), over profiles
/// whose class is right or undecided between the true class and another;
/// filled sections compare only what the fill leaves
/// visible (t, top width, bevels, included angle, hi-lo).
#[derive(Default)]
struct Tally {
    profiles: usize,
    ambiguous: usize,
    /// Per class: profiles, measured at all, class right (the class
    /// named, decided or not).
    per_class: Vec<(IsoClass, usize, usize, usize)>,
    /// Per class: profiles measured whose class is undecided
    /// (`GrooveMeasurement::class_undecided`), of those the profiles
    /// whose named class is right, and those whose true class is one of
    /// the two.
    undecided: Vec<(IsoClass, usize, usize, usize)>,
    errors: Vec<(GrooveParameter, Vec<f64>)>,
    /// Per class and parameter, the same errors (printed with
    /// `GROOVE_SWEEP_FAILURES` set).
    class_errors: Vec<((IsoClass, GrooveParameter), Vec<f64>)>,
    /// One line per profile whose class is wrong: seed, snap, class, what
    /// was measured (or why not).
    failures: Vec<String>,
    /// One line per error beyond the issue's tolerance times
    /// [`outlier_factor`]: seed, snap, class, parameter, error, measured and
    /// true value.
    outliers: Vec<String>,
}

/// `GROOVE_SWEEP_OUTLIERS=F` lists the errors beyond `F` times the issue's
/// tolerance (`1` the outliers, `0` every error).
fn outlier_factor() -> Option<f64> {
    std::env::var("GROOVE_SWEEP_OUTLIERS")
        .ok()
        .map(|v| v.parse().expect("GROOVE_SWEEP_OUTLIERS=F"))
}

/// The issue's tolerance of a parameter's |error| (area: %), for listing
/// outliers.
fn tolerance(p: GrooveParameter) -> f64 {
    match p {
        GrooveParameter::Thickness => 0.05,
        GrooveParameter::LeftBevel | GrooveParameter::RightBevel | GrooveParameter::IncludedAngle => 0.2,
        GrooveParameter::Area => 1.0,
        _ => 0.1,
    }
}

/// The truth of the groove crate's depth from the simulator's: the left
/// plate top to the midpoint of the flank ends (`GrooveMeasurement::depth`),
/// where the simulator gives the left plate top to the left root face's
/// top. They differ for an X only: each of its halves is half its own
/// plate (`IsoJoint::section`: root face tops at `(t + c)/2` and `(t + m +
/// c)/2`), so with hi-lo `m` the right root face's top lies `m/2` above the
/// left one's and the midpoint `m/4` above it. (The session sweep takes the
/// same definition.)
pub(crate) fn measured_depth_truth(class: IsoClass, depth: f64, misalignment: f64) -> f64 {
    if class == IsoClass::DoubleV {
        depth - 0.25 * misalignment
    } else {
        depth
    }
}

fn visible_when_filled(p: GrooveParameter) -> bool {
    matches!(
        p,
        GrooveParameter::Thickness
            | GrooveParameter::TopWidth
            | GrooveParameter::LeftBevel
            | GrooveParameter::RightBevel
            | GrooveParameter::IncludedAngle
            | GrooveParameter::Misalignment
    )
}

impl Tally {
    fn add(&mut self, o: &Outcome) {
        if o.truth.bead_end_distance.is_some_and(|d| d < TACK_END_MARGIN_MM) {
            self.ambiguous += 1;
            return;
        }
        self.profiles += 1;
        // The class named is right or not, decided or not; undecided
        // profiles are counted apart as well.
        let open = o.measured.as_ref().and_then(undecided);
        let right = o
            .measured
            .as_ref()
            .is_some_and(|m| Some(joint_class(m)) == expected_class(o.class));
        // An undecided profile whose true class is one of its two: its
        // parameters (those a fill leaves visible) are tallied.
        let mut fits = false;
        if let (Some(ClassUndecided::RootUnderFill { or }), Some(m)) = (open, &o.measured) {
            fits = [joint_class(m), or]
                .into_iter()
                .any(|c| Some(c) == expected_class(o.class));
            match self.undecided.iter_mut().find(|u| u.0 == o.class) {
                Some(u) => (u.1, u.2, u.3) = (u.1 + 1, u.2 + usize::from(right), u.3 + usize::from(fits)),
                None => self.undecided.push((o.class, 1, usize::from(right), usize::from(fits))),
            }
        }
        let slot = match self.per_class.iter().position(|c| c.0 == o.class) {
            Some(i) => i,
            None => {
                self.per_class.push((o.class, 0, 0, 0));
                self.per_class.len() - 1
            }
        };
        let c = &mut self.per_class[slot];
        c.1 += 1;
        c.2 += usize::from(o.measured.is_some());
        c.3 += usize::from(right);
        if !right {
            let got = match (&o.measured, &o.error) {
                (Some(m), _) => match undecided(m) {
                    Some(ClassUndecided::RootUnderFill { or }) => format!(
                        "{:?} or {or:?} (undecided: a fill covers the root, the thickness is not seen)",
                        joint_class(m)
                    ),
                    None => format!("{:?}", joint_class(m)),
                },
                (None, Some(e)) => e.clone(),
                (None, None) => "nothing".to_string(),
            };
            self.failures
                .push(format!("seed {} snap {} {}: {got}", o.seed, o.snap, o.class));
        }
        let Some(m) = o.measured.as_ref().filter(|_| right || fits) else {
            return;
        };
        // A pass lies in the section when some of the opening is filled:
        // the truth's fill depth is taken on the groove's centre line, which
        // a root pass in a deep single bevel or K (in the corner at the
        // square face) does not cross.
        let filled = o.truth.fill_depth.is_some()
            || matches!((o.truth.remaining_area, o.truth.area), (Some(r), Some(a)) if r < a * (1.0 - 1e-9));
        let truth = o.truth.entries();
        for p in GrooveParameter::ALL {
            if filled && !visible_when_filled(p) {
                continue;
            }
            // The area's truth is what the README's area definition says it
            // measures: down to the root faces' foot where a root face is
            // reported, else the opening above the root (as
            // groove_scene_area_definition_matches_the_truth compares).
            let t = if p == GrooveParameter::Area && m.value(GrooveParameter::RootFace).is_none() {
                o.truth.area_above_root
            } else if p == GrooveParameter::Depth {
                o.truth
                    .depth
                    .map(|d| measured_depth_truth(o.class, d, o.truth.misalignment))
            } else {
                truth.iter().find(|(k, _)| *k == p.key()).map(|e| e.1)
            };
            let (Some(t), Some(v)) = (t, m.value(p)) else {
                continue;
            };
            let e = if p == GrooveParameter::Area {
                100.0 * (v / t - 1.0).abs()
            } else {
                (v - t).abs()
            };
            if outlier_factor().is_some_and(|f| e > f * tolerance(p)) {
                self.outliers.push(format!(
                    "seed {} snap {} {} {p}: error {e:.3} measured {v:.3} truth {t:.3}{}",
                    o.seed,
                    o.snap,
                    o.class,
                    if filled { " (filled)" } else { "" }
                ));
            }
            match self.errors.iter_mut().find(|(q, _)| *q == p) {
                Some((_, v)) => v.push(e),
                None => self.errors.push((p, vec![e])),
            }
            match self.class_errors.iter_mut().find(|(q, _)| *q == (o.class, p)) {
                Some((_, v)) => v.push(e),
                None => self.class_errors.push(((o.class, p), vec![e])),
            }
        }
    }

    fn stats(&self, p: GrooveParameter) -> Option<(usize, f64, f64)> {
        let (_, v) = self.errors.iter().find(|(q, _)| *q == p)?;
        let mut v = v.clone();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let median = weldscan::geometry::median(&mut v.clone())?;
        let p95 = v[((0.95 * n as f64).ceil() as usize).clamp(1, n) - 1];
        Some((n, median, p95))
    }

    fn print(&self, title: &str) {
        eprintln!(
            "\n{title}: {} profiles ({} near tack ends left out)",
            self.profiles, self.ambiguous
        );
        eprintln!("| class | profiles | measured | class right |");
        eprintln!("| --- | ---: | ---: | ---: |");
        for (c, n, got, right) in &self.per_class {
            let exp = expected_class(*c).map_or("unsupported".to_string(), |e| format!("{e:?}"));
            eprintln!(
                "| {c} (ISO {}; as {exp}) | {n} | {got} | {right} ({:.1} %) |",
                c.iso_reference(),
                100.0 * *right as f64 / (*n).max(1) as f64
            );
        }
        if !self.undecided.is_empty() {
            eprintln!(
                "| class | undecided | of those class named right | true class one of the two (errors tallied) |"
            );
            eprintln!("| --- | ---: | ---: | ---: |");
            for (c, n, right, fits) in &self.undecided {
                eprintln!("| {c} | {n} | {right} | {fits} |");
            }
        }
        eprintln!("| parameter | n | median abs error | p95 abs error |");
        eprintln!("| --- | ---: | ---: | ---: |");
        for p in GrooveParameter::ALL {
            if let Some((n, med, p95)) = self.stats(p) {
                let unit = if p == GrooveParameter::Area { "%" } else { "" };
                eprintln!("| {} | {n} | {med:.3}{unit} | {p95:.3}{unit} |", p.key());
            }
        }
        if outlier_factor().is_some() {
            for f in &self.outliers {
                eprintln!("outlier: {f}");
            }
        }
        if std::env::var_os("GROOVE_SWEEP_FAILURES").is_some() {
            for f in &self.failures {
                eprintln!("class wrong: {f}");
            }
            for ((c, p), v) in &self.class_errors {
                let mut v = v.clone();
                v.sort_by(f64::total_cmp);
                let n = v.len();
                let p95 = v[((0.95 * n as f64).ceil() as usize).clamp(1, n) - 1];
                eprintln!(
                    "per class: {c} {p}: n {n} median {:.3} p95 {p95:.3} max {:.3}",
                    v[n / 2],
                    v[n - 1]
                );
            }
        }
    }
}

fn sweep(seeds: impl Iterator<Item = u64>, snaps: usize, scene: &SceneParams) -> Tally {
    let rig = Rig::rig_2019();
    let mut tally = Tally::default();
    let env = |name: &str| std::env::var(name).ok().map(|v| v.parse::<f64>().expect(name));
    let (snaps, spacing) = match (env("GROOVE_SWEEP_SNAPS"), env("GROOVE_SWEEP_SPACING_MM")) {
        (Some(n), Some(d)) => (n as usize, d),
        _ => (snaps, 15.0),
    };
    for seed in seeds {
        for o in measure_scene(&rig, scene, seed, None, snaps, spacing) {
            tally.add(&o);
        }
    }
    tally
}

/// The default scenes with a closed root (b = 0) with probability `closed`.
fn scenes_closed(closed: f64) -> SceneParams {
    SceneParams {
        joint: JointRanges {
            closed_probability: closed,
            ..JointRanges::default()
        },
        ..SceneParams::default()
    }
}

/// The scenes of the full and held-out sweeps: the default ones, with
/// `GROOVE_SWEEP_CLOSED=P` the probability of a closed root.
fn sweep_scene() -> SceneParams {
    match std::env::var("GROOVE_SWEEP_CLOSED") {
        Ok(p) => scenes_closed(p.parse().expect("GROOVE_SWEEP_CLOSED is a probability")),
        Err(_) => SceneParams::default(),
    }
}

/// The full sweep: 200 scenes (20 per class), 3 profiles each.
#[test]
#[ignore = "slow (a few minutes in release): cargo test --release --test main groove_sweep_200 -- --ignored --nocapture"]
fn groove_sweep_200_random_scenes() {
    // `GROOVE_SWEEP_SEEDS=A..B` sweeps other development seeds (e.g. 200..1000 to check that
    // a change generalises beyond the 200 the README quotes); never the held-out range.
    let (from, to) = match std::env::var("GROOVE_SWEEP_SEEDS") {
        Ok(range) => {
            let (a, b) = range.split_once("..").expect("GROOVE_SWEEP_SEEDS is A..B");
            let (a, b) = (a.parse::<u64>().expect("A"), b.parse::<u64>().expect("B"));
            assert!(
                a < b && b <= HELD_OUT.start,
                "GROOVE_SWEEP_SEEDS below the held-out seeds"
            );
            (a, b)
        }
        Err(_) => (0, 200),
    };
    let t = sweep(from..to, 3, &sweep_scene());
    t.print(&format!("groove sweep, seeds {from}..{to}"));
    assert!(t.profiles as u64 >= 2 * (to - from));
}

/// Held-out seeds, not looked at during development: run last. Rounds 8–12
/// held out 1000000..1000100; round 12 ran them on each branch to attribute
/// two regressions, so from round 13 they are development seeds
/// (`GROOVE_SWEEP_SEEDS=1000000..1000100`) and these are held out.
const HELD_OUT: std::ops::Range<u64> = 2_000_000..2_000_100;

/// The held-out sweep: [`HELD_OUT`], 3 profiles each.
#[test]
#[ignore = "held-out seeds: cargo test --release --test main groove_sweep_held_out -- --ignored --nocapture"]
fn groove_sweep_held_out() {
    let t = sweep(HELD_OUT, 3, &sweep_scene());
    t.print(&format!(
        "groove sweep, held-out seeds {}..{}",
        HELD_OUT.start, HELD_OUT.end
    ));
}

/// Fast seeded subset in the default suite: one scene per class (seeds
/// 0..10), 2 profiles each; asserts what the groove crate achieves on them
/// today (medians over the profiles whose class is right or undecided
/// between the true class and another; the class bound counts the class
/// named, as the sweeps do). Its joints are open (`closed_probability` 0,
/// the scenes its bounds were set on); the sweeps hold closed roots.
#[test]
fn groove_sweep_fast_subset() {
    let open = scenes_closed(0.0);
    let t = sweep(0..10, 2, &open);
    t.print("groove sweep, fast subset (seeds 0..10)");
    let right: usize = t.per_class.iter().map(|c| c.3).sum();
    let supported: usize = t
        .per_class
        .iter()
        .filter(|c| expected_class(c.0).is_some())
        .map(|c| c.1)
        .sum();
    eprintln!("class right in {right} of {supported} profiles of supported classes");
    for (p, bound) in [
        (GrooveParameter::TopWidth, FAST_MEDIAN_WIDTH_MM),
        (GrooveParameter::Misalignment, FAST_MEDIAN_HILO_MM),
        (GrooveParameter::IncludedAngle, FAST_MEDIAN_ANGLE_DEG),
        (GrooveParameter::Depth, FAST_MEDIAN_DEPTH_MM),
        (GrooveParameter::RootGap, FAST_MEDIAN_GAP_MM),
    ] {
        let (n, med, _) = t.stats(p).unwrap();
        assert!(n > 0 && med <= bound, "{p}: median {med} over {n}");
    }
    assert!(
        right * 100 >= FAST_CLASS_RIGHT_PERCENT * supported,
        "{right}/{supported}"
    );
}

// What the fast subset measured on 2026-12-16 after U, J and I were
// recognised (top width 0.046 mm, hi-lo 0.033 mm, included angle 0.009°
// medians; class right in 12 of 18 profiles: the single bevels of seed 3
// are partly filled and read as J, the J of seed 5 and the X of seed 6 are
// filled and not measured), with a small margin. The top-width bound is
// back at 0.05 mm (0.055 after an earlier regression).
// After steep and short walls were followed down from the plate tops and
// filled bevels paired (gscene, 2026-12-16): class right in 16 of 18 (the
// filled bevels of seed 3 and the filled X of seed 6 now count; the filled
// J of seed 5 reads as a single bevel: its arc is under the fill); the
// included-angle median over those 16 is 0.043° (the filled profiles'
// walls hold few samples), width 0.046 mm, hi-lo 0.030 mm.
// With the model fits of V, Y and single bevel (gfit, round 5, merged with
// gscene's change): depth 0.111 mm (4 profiles), root gap 0.078 (6), width
// 0.048, hi-lo 0.030, included angle 0.043°, class right 16 of 18; the
// depth and gap bounds are those with a small margin.
const FAST_MEDIAN_WIDTH_MM: f64 = 0.05;
const FAST_MEDIAN_HILO_MM: f64 = 0.04;
const FAST_MEDIAN_ANGLE_DEG: f64 = 0.05;
const FAST_MEDIAN_DEPTH_MM: f64 = 0.12;
const FAST_MEDIAN_GAP_MM: f64 = 0.09;
const FAST_CLASS_RIGHT_PERCENT: usize = 85;

/// Fast closed-root subset in the default suite: the V, Y and X of seeds
/// 0..40 drawn closed (`closed_probability` 1, b = 0), 2 profiles each.
/// A closed root shows no gap: every profile must be class right and read
/// no gap wider than [`FAST_CLOSED_MAX_GAP_MM`].
#[test]
fn groove_sweep_fast_closed_roots() {
    let closed = scenes_closed(1.0);
    let seeds = (0..40u64).filter(|s| {
        matches!(
            IsoClass::ALL[(s % IsoClass::ALL.len() as u64) as usize],
            IsoClass::V | IsoClass::Y | IsoClass::DoubleV
        )
    });
    let t = sweep(seeds, 2, &closed);
    t.print("groove sweep, closed V, Y and X of seeds 0..40");
    let (profiles, right): (usize, usize) = t.per_class.iter().fold((0, 0), |(p, r), c| (p + c.1, r + c.3));
    assert!(
        profiles >= 20 && right == profiles,
        "class right in {right} of {profiles}"
    );
    let gaps = &t.errors.iter().find(|(p, _)| *p == GrooveParameter::RootGap).unwrap().1;
    let worst = gaps.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    assert!(
        !gaps.is_empty() && worst <= FAST_CLOSED_MAX_GAP_MM,
        "worst gap error {worst} over {}",
        gaps.len()
    );
}

// What the closed subset measured on 2026-12-22 (round 13, r13-closed
// merged): 24 of 24 class right, every one of the 18 root gaps read 0.000
// (depth p95 0.044 mm); the bound is a fifth of the issue's ±0.1 mm.
const FAST_CLOSED_MAX_GAP_MM: f64 = 0.02;
