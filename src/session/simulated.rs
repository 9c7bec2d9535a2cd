//! A simulated session written to a folder, with its manifest and ground
//! truth (what the `simulate` example writes).

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::Isometry3;
use serde_json::json;
use weldscan_sim::{
    BoardTarget, IsoClass, JointKind, JointRanges, JointSpec, Rig, SceneParams, SeamPath, SectionTruth, SessionParams,
    Support, Workpiece, build_joint, calibration_session, random_workpiece, scan_session, scan_workpiece, scene_view,
};

use super::{BoardSpec, ExtractionSpec, Manifest, PointFiles, PointsCamera, PoseFileSpec, ScanSource, StripeFiles};
use crate::Error;
use crate::calibration_file::CameraFile;
use crate::recording::{LengthUnit, PoseLayout};

/// What a simulated session scans.
#[derive(Debug, Clone, PartialEq)]
pub enum SimulatedScene {
    /// A parametric joint (see [`scene_joint`]) on a table, its straight
    /// seam scanned straight down from 600 mm (a fillet from the side).
    Joint(JointSpec),
    /// An ISO 9692-1 workpiece (see [`iso_scene`]): finite plates whose
    /// edges and the support beside them are in view, a straight or bent
    /// seam, earlier passes or tacks; scanned as
    /// [`weldscan_sim::scene_view`] says, with the truth of every section
    /// (boxed: a workpiece is large beside a joint spec).
    Workpiece(Box<Workpiece>),
}

impl From<JointSpec> for SimulatedScene {
    fn from(j: JointSpec) -> Self {
        Self::Joint(j)
    }
}

/// What to render.
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatedSession {
    /// The scene scanned.
    pub scene: SimulatedScene,
    /// The board.
    pub board: BoardSpec,
    /// Calibration views (≥ 3; 0 writes no calibration part: a folder to
    /// scan with a saved calibration). The board is held at the scans'
    /// working distance, or farther where it would not fit the image
    /// ([`calibration_distance_mm`]).
    pub views: usize,
    /// Scan snaps, 5 mm apart (≥ 1).
    pub snaps: usize,
    /// Seed of poses and noise.
    pub seed: u64,
    /// What the written stripe files' rows count from (0 or 1); declared in
    /// the manifest.
    pub stripe_row_origin: f64,
    /// Unit of the written robot files' translations; declared in the manifest.
    pub robot_units: LengthUnit,
    /// Columns of the written robot files; declared in the manifest.
    pub pose_layout: PoseLayout,
}

impl Default for SimulatedSession {
    /// A single V, the 2019 rig's board, 12 views, 20 snaps, seed 0, 0-based
    /// rows, robot files in metres with the recording's matrix columns.
    fn default() -> Self {
        let b = BoardTarget::board_2019();
        Self {
            scene: SimulatedScene::Joint(JointSpec::v_groove()),
            board: BoardSpec {
                cols: b.cols,
                rows: b.rows,
                square_mm: b.square_mm,
            },
            views: 12,
            snaps: 20,
            seed: 0,
            stripe_row_origin: 0.0,
            robot_units: LengthUnit::Metres,
            pose_layout: PoseLayout::Matrix,
        }
    }
}

/// Snap spacing along the seam of simulated scans (mm).
pub const SNAP_STEP_MM: f64 = 5.0;

/// An ISO 9692-1 scene of `class` with dimensions drawn from `seed` (the
/// ranges of [`JointRanges::default`]), its seam long enough for `snaps`
/// snaps [`SNAP_STEP_MM`] apart (at least 100 mm). `plain`: a straight,
/// empty seam; otherwise bends, earlier passes and tacks are drawn with the
/// probabilities of [`SceneParams::default`].
pub fn iso_scene(class: IsoClass, snaps: usize, seed: u64, plain: bool) -> Result<Workpiece, Error> {
    let base = SceneParams {
        joint: JointRanges::default(),
        length_mm: (SNAP_STEP_MM * snaps.saturating_sub(1) as f64 + 20.0).max(100.0),
        ..SceneParams::default()
    };
    let params = if plain {
        SceneParams {
            bent_probability: 0.0,
            fill_probability: 0.0,
            tack_probability: 0.0,
            ..base
        }
    } else {
        base
    };
    Ok(random_workpiece(class, &params, seed)?)
}

/// A robot file's row: number, flange pose, joint values if known.
type PoseRow = (usize, Isometry3<f64>, Option<[f64; 6]>);

/// The rows of a robot file: the header and one line per pose (`n`,
/// pose, and for the matrix layout optionally joint values).
fn robot_file(id: &str, poses: &[PoseRow], unit: LengthUnit, layout: PoseLayout) -> String {
    let scale = 1.0 / unit.to_mm();
    let joints = poses.iter().all(|p| p.2.is_some());
    let mut s = match layout {
        PoseLayout::Matrix if joints => {
            format!("{id},q1,q2,q3,q4,q5,q6,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n")
        }
        PoseLayout::Matrix => format!("{id},r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n"),
        PoseLayout::Quaternion => format!("{id},x,y,z,qx,qy,qz,qw\n"),
    };
    for (n, p, q) in poses {
        let _ = write!(s, "{n}");
        match layout {
            PoseLayout::Matrix => {
                if let (true, Some(q)) = (joints, q) {
                    for v in q {
                        let _ = write!(s, ",{v}");
                    }
                }
                let m = p.to_homogeneous();
                for i in 0..3 {
                    for j in 0..3 {
                        let _ = write!(s, ",{}", m[(i, j)]);
                    }
                    let _ = write!(s, ",{}", m[(i, 3)] * scale);
                }
            }
            PoseLayout::Quaternion => {
                let t = p.translation.vector * scale;
                let q = p.rotation.coords;
                let _ = write!(s, ",{},{},{},{},{},{},{}", t.x, t.y, t.z, q.x, q.y, q.z, q.w);
            }
        }
        s.push('\n');
    }
    s
}

fn matrix_json(p: &Isometry3<f64>) -> serde_json::Value {
    let m = p.to_homogeneous();
    json!(
        (0..4)
            .map(|i| (0..4).map(|j| m[(i, j)]).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    )
}

fn cannot_write(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Write {
        path: path.to_path_buf(),
        source,
    }
}

fn write(path: &Path, text: &str) -> Result<(), Error> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(cannot_write(dir))?;
    }
    std::fs::write(path, text).map_err(cannot_write(path))
}

fn png(path: &Path, data: &[u8], w: usize, h: usize) -> Result<(), Error> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(cannot_write(dir))?;
    }
    image::save_buffer(path, data, w as u32, h as u32, image::ExtendedColorType::L8).map_err(|e| Error::Write {
        path: path.to_path_buf(),
        source: std::io::Error::other(e),
    })
}

/// The joint of a scene: the 15 mm single V of [`JointSpec::v_groove`]
/// with the kind's own features: a single bevel with a 1 mm root gap (the
/// square face's foot is seen through it), a double V and a U (25° walls,
/// 5 mm radius) with a 2 mm root face, a T-joint for `Fillet`.
pub fn scene_joint(kind: JointKind) -> JointSpec {
    let base = JointSpec {
        kind,
        ..JointSpec::v_groove()
    };
    match kind {
        JointKind::SingleBevel => JointSpec { root_gap: 1.0, ..base },
        JointKind::DoubleV => JointSpec { root_face: 2.0, ..base },
        JointKind::U => JointSpec {
            left_bevel: 25f64.to_radians(),
            right_bevel: 25f64.to_radians(),
            root_face: 2.0,
            u_radius: 5.0,
            ..base
        },
        JointKind::SingleV | JointKind::Fillet => base,
    }
}

/// The scene names of [`JointKind`]s.
pub fn scene_name(kind: JointKind) -> &'static str {
    match kind {
        JointKind::SingleV => "v-groove",
        JointKind::SingleBevel => "single-bevel",
        JointKind::DoubleV => "double-v",
        JointKind::U => "u-groove",
        JointKind::Fillet => "fillet",
    }
}

/// The `groove` block of `ground_truth.json`: the groove values in the
/// JSON names of `scan_groove` (`top_area_mm2`: the part of the area seen
/// from above, the top V of a double V); for a fillet (T) joint, the
/// included angle between the web and the flange (the web stands square on
/// the flange) and the corner.
fn groove_truth(kind: JointKind, t: &weldscan_sim::GrooveTruth) -> serde_json::Value {
    if kind == JointKind::Fillet {
        return json!({"included_angle_deg": std::f64::consts::FRAC_PI_2.to_degrees(),
                      "corner_mm": [t.left_edge.x, t.left_edge.y]});
    }
    json!({"top_width_mm": t.top_width, "depth_mm": t.depth, "left_bevel_deg": t.bevels.0.to_degrees(),
           "right_bevel_deg": t.bevels.1.to_degrees(), "included_angle_deg": (t.bevels.0 + t.bevels.1).to_degrees(),
           "root_gap_mm": t.root_gap, "root_face_mm": t.root_face, "misalignment_mm": t.misalignment,
           "area_mm2": t.area, "top_area_mm2": t.top_area, "thickness_mm": t.thickness})
}

/// The `joint` block of `ground_truth.json` for an ISO workpiece.
fn iso_joint_json(w: &Workpiece) -> serde_json::Value {
    let j = &w.joint;
    let support = match j.support {
        Support::Table => json!({"kind": "table"}),
        Support::Bars { height } => json!({"kind": "bars", "height_mm": height}),
    };
    let seam = match w.seam {
        SeamPath::Straight { length } => json!({"kind": "straight", "length_mm": length}),
        SeamPath::Bent { radius, length } => json!({"kind": "bent", "radius_mm": radius, "length_mm": length}),
        SeamPath::Saddle { radius, rise, length } => {
            json!({"kind": "saddle", "radius_mm": radius, "rise_mm": rise, "length_mm": length})
        }
    };
    json!({"kind": format!("iso:{}", j.class.key()), "iso_9692_1": j.class.iso_reference(),
           "thickness_mm": j.thickness, "left_bevel_deg": j.bevels.0.to_degrees(), "right_bevel_deg": j.bevels.1.to_degrees(),
           "root_gap_mm": j.root_gap, "root_face_mm": j.root_face, "radius_mm": j.radius,
           "misalignment_mm": j.misalignment, "plate_widths_mm": [j.plate_widths.0, j.plate_widths.1],
           "second_thickness_mm": j.second_thickness, "web_height_mm": j.web_height, "support": support,
           "seam": seam, "beads": w.beads.len()})
}

/// A section's truth as a JSON object of the groove parameters' names
/// (`top_area_mm2` = `area_mm2`: the opening seen from above).
fn section_json(t: &SectionTruth) -> serde_json::Map<String, serde_json::Value> {
    let mut m = serde_json::Map::new();
    for (k, v) in t.entries() {
        m.insert(k.into(), json!(v));
    }
    if let Some(a) = t.area {
        m.insert("top_area_mm2".into(), json!(a));
    }
    m
}

/// Medians over the snaps of every value all snaps have.
fn median_truth(per: &[serde_json::Map<String, serde_json::Value>]) -> serde_json::Value {
    let mut out = serde_json::Map::new();
    let Some(first) = per.first() else {
        return serde_json::Value::Object(out);
    };
    for k in first.keys() {
        let mut v: Vec<f64> = per.iter().filter_map(|m| m.get(k).and_then(|x| x.as_f64())).collect();
        if v.len() == per.len()
            && let Some(med) = weldscan_geometry::median(&mut v)
        {
            out.insert(k.clone(), json!(med));
        }
    }
    serde_json::Value::Object(out)
}

fn to_json_text(path: &Path, v: &serde_json::Value) -> Result<String, Error> {
    serde_json::to_string_pretty(v).map_err(|e| Error::Parse {
        path: path.to_path_buf(),
        line: 0,
        message: e.to_string(),
    })
}

/// Largest part of the image side a calibration board's outline (the outer
/// edges of its squares) may span at the calibration distance: room for
/// the views to move and tilt ([`weldscan_sim::ViewSpread`]).
pub const BOARD_IMAGE_FILL: f64 = 0.7;

/// The distance a simulated session holds `target` at: the scans' working
/// distance ([`SessionParams::default`]), or farther where the board's
/// outline would span more than [`BOARD_IMAGE_FILL`] of an image side.
pub fn calibration_distance_mm(rig: &Rig, target: &BoardTarget) -> f64 {
    let i = rig.camera.intrinsics;
    let (w, h) = (rig.camera.image_size.0 as f64, rig.camera.image_size.1 as f64);
    let s = target.square_mm;
    // At distance z the image spans w·z/fx by h·z/fy mm.
    let fit_x = (target.cols as f64 + 1.0) * s * i.fx / (BOARD_IMAGE_FILL * w);
    let fit_y = (target.rows as f64 + 1.0) * s * i.fy / (BOARD_IMAGE_FILL * h);
    SessionParams::default().distance_mm.max(fit_x).max(fit_y)
}

/// Renders a session with the 2019 rig and writes it to `out` (created):
/// board images, stripe files (rows counting from `stripe_row_origin`),
/// robot poses (in `robot_units`, `pose_layout`), scan images,
/// camera-frame profile points and the camera that made them
/// (`scan/profiles_camera.json`), the truth of every snap
/// (`scan/profile_truth.json`), `ground_truth.json` and `session.json`
/// describing all of it.
///
/// The whole chain on a small simulated session (8 views of a 9×6 board,
/// 2 snaps of a 15 mm V):
///
/// ```
/// use weldscan::pipeline::Scanner;
/// use weldscan::session::*;
/// let dir = std::env::temp_dir().join(format!("weldscan-doc-session-{}", std::process::id()));
/// std::fs::create_dir_all(&dir).unwrap();
/// write_simulated_session(&dir, &SimulatedSession {
///     board: BoardSpec { cols: 9, rows: 6, square_mm: 20.0 },
///     views: 8,
///     snaps: 2,
///     ..SimulatedSession::default()
/// })?;
/// // Open it (its session.json describes the board and the files),
/// // calibrate camera, laser plane and hand-eye, scan with the table path.
/// let session = Session::open(&dir, &SessionOverrides::default())?;
/// let calibrated = calibrate_session(&session, &CalibrateParams::default())?;
/// let scan = Scanner::new(calibrated.calibration).scan_session(&session)?;
/// assert_eq!(scan.measured(), 2);
/// let width = scan.report.stats[&weldscan::groove::GrooveParameter::TopWidth].median;
/// assert!((width - 30.0).abs() < 0.1, "top width {width}");
/// std::fs::remove_dir_all(&dir).ok();
/// # Ok::<(), weldscan::Error>(())
/// ```
pub fn write_simulated_session(out: &Path, spec: &SimulatedSession) -> Result<(), Error> {
    spec.board.validate()?;
    if !(spec.stripe_row_origin == 0.0 || spec.stripe_row_origin == 1.0) {
        return Err(Error::InvalidSetting {
            name: "stripe_row_origin",
            value: spec.stripe_row_origin.to_string(),
            reason: "0 or 1",
        });
    }
    let rig = Rig::rig_2019();
    let target = BoardTarget {
        cols: spec.board.cols,
        rows: spec.board.rows,
        square_mm: spec.board.square_mm,
        ..BoardTarget::board_2019()
    };
    let (w, h) = rig.camera.image_size;
    let cal = if spec.views == 0 {
        None
    } else {
        let params = SessionParams {
            count: spec.views,
            seed: spec.seed,
            distance_mm: calibration_distance_mm(&rig, &target),
            ..Default::default()
        };
        Some(calibration_session(&rig, &target, &params)?)
    };
    let mut robot = Vec::new();
    for (k, v) in cal.iter().flat_map(|c| &c.views).enumerate() {
        let n = k + 1;
        png(&out.join(format!("calibration/images/{n:02}.png")), &v.image, w, h)?;
        let mut laser = String::from("u,v\n");
        for (u, t) in v.stripe.iter().enumerate() {
            let _ = writeln!(laser, "{u},{:.6}", t.map_or(0.0, |t| t.row + spec.stripe_row_origin));
        }
        write(&out.join(format!("calibration/laser/{n:02}.csv")), &laser)?;
        robot.push((n, v.base_from_flange, Some(v.joints)));
    }
    if cal.is_some() {
        write(
            &out.join("calibration/robot_poses.csv"),
            &robot_file("view", &robot, spec.robot_units, spec.pose_layout),
        )?;
    }
    // The scan, the truth per snap, the joint's description.
    // Per snap: the groove values, and what else is known of the section.
    let mut extras: Vec<serde_json::Map<String, serde_json::Value>> = Vec::new();
    let (snaps, base_from_workpiece, per_snap, joint_json, view) = match &spec.scene {
        SimulatedScene::Joint(joint) => {
            // Grooves are scanned straight down; a fillet's corner from the
            // side: the sensor rolled 45° about the seam, aimed at the web's
            // left foot, 640 mm away (the laser line then crosses the
            // image's middle rows).
            let view = match joint.kind {
                JointKind::Fillet => {
                    let corner = build_joint(joint)?.1.left_edge;
                    SessionParams {
                        aim: (corner.x, corner.y),
                        tilt: -45f64.to_radians(),
                        distance_mm: 640.0,
                        ..Default::default()
                    }
                }
                _ => SessionParams::default(),
            };
            let view = SessionParams {
                count: spec.snaps,
                seed: spec.seed,
                step_mm: SNAP_STEP_MM,
                ..view
            };
            let scan = scan_session(&rig, joint, &view)?;
            let t = groove_truth(joint.kind, &scan.truth);
            let per: Vec<_> = (0..scan.snaps.len())
                .map(|_| t.as_object().cloned().unwrap_or_default())
                .collect();
            let joint_json = json!({"kind": scene_name(joint.kind), "thickness_mm": joint.thickness, "left_bevel_deg": joint.left_bevel.to_degrees(),
                  "right_bevel_deg": joint.right_bevel.to_degrees(), "root_gap_mm": joint.root_gap,
                  "root_face_mm": joint.root_face, "misalignment_mm": joint.misalignment, "length_mm": joint.length});
            (scan.snaps, scan.base_from_workpiece, per, joint_json, view)
        }
        SimulatedScene::Workpiece(wp) => {
            let view = scene_view(wp, spec.snaps, SNAP_STEP_MM, spec.seed);
            let scan = scan_workpiece(&rig, wp, &view)?;
            let per: Vec<_> = scan.truth.iter().map(section_json).collect();
            extras = scan
                .truth
                .iter()
                .map(|t| {
                    let mut m = serde_json::Map::new();
                    m.insert("class".into(), json!(t.class.key()));
                    m.insert("s_mm".into(), json!(t.s));
                    m.insert("curvature_per_mm".into(), json!(t.curvature));
                    m.insert("bead_end_distance_mm".into(), json!(t.bead_end_distance));
                    m.insert("left_edge_mm".into(), json!([t.left_edge.x, t.left_edge.y]));
                    m.insert("right_edge_mm".into(), json!([t.right_edge.x, t.right_edge.y]));
                    m
                })
                .collect();
            (scan.snaps, scan.base_from_workpiece, per, iso_joint_json(wp), view)
        }
    };
    let mut flange = Vec::with_capacity(snaps.len());
    let mut profile_truth = Vec::with_capacity(snaps.len());
    for (k, s) in snaps.iter().enumerate() {
        let n = k + 1;
        png(&out.join(format!("scan/images/{n:02}.png")), &s.image.to_u8(), w, h)?;
        let mut prof = String::from("x,y,z\n");
        for t in s.image.truth.iter().flatten() {
            let _ = writeln!(
                prof,
                "{:.6},{:.6},{:.6}",
                t.point_camera.x, t.point_camera.y, t.point_camera.z
            );
        }
        write(&out.join(format!("scan/profiles/{n:02}.csv")), &prof)?;
        flange.push((n, s.base_from_flange, None));
        let mut m = serde_json::Map::new();
        m.insert("snap".into(), json!(n));
        m.extend(per_snap[k].clone());
        m.extend(extras.get(k).cloned().unwrap_or_default());
        profile_truth.push(serde_json::Value::Object(m));
    }
    write(
        &out.join("scan/flange_poses.csv"),
        &robot_file("snap", &flange, spec.robot_units, spec.pose_layout),
    )?;
    let truth_file = out.join("scan/profile_truth.json");
    write(
        &truth_file,
        &to_json_text(&truth_file, &json!({"snaps": profile_truth}))?,
    )?;
    CameraFile::from_camera(&rig.camera, None).save(&out.join("scan/profiles_camera.json"))?;
    let i = rig.camera.intrinsics;
    let truth = json!({
        "camera": {"image_size": [w, h], "fx": i.fx, "fy": i.fy, "cx": i.cx, "cy": i.cy, "skew": i.skew,
                   "distortion": rig.camera.distortion.to_array(), "pixels": "0-based"},
        "laser_plane": {"normal": [rig.laser_plane.normal.x, rig.laser_plane.normal.y, rig.laser_plane.normal.z],
                        "distance_mm": rig.laser_plane.distance},
        "flange_from_camera": matrix_json(&rig.flange_from_camera),
        "base_from_board": cal.as_ref().map(|c| matrix_json(&c.base_from_board)),
        "board": {"cols": target.cols, "rows": target.rows, "square_mm": target.square_mm},
        "base_from_workpiece": matrix_json(&base_from_workpiece),
        "joint": joint_json,
        "scan": {"aim_mm": [view.aim.0, view.aim.1], "tilt_deg": view.tilt.to_degrees(), "distance_mm": view.distance_mm,
                 "step_mm": view.step_mm, "per_snap": "scan/profile_truth.json"},
        "groove": median_truth(&per_snap),
    });
    let truth_path = out.join("ground_truth.json");
    write(&truth_path, &to_json_text(&truth_path, &truth)?)?;
    let robot_spec = |file: &str| PoseFileSpec {
        file: file.into(),
        units: spec.robot_units,
        layout: spec.pose_layout,
    };
    // The extraction matched to the scan's frames (centre of gravity
    // above the threshold no background pixel reaches).
    let extraction = weldscan_sim::stripe_extraction_for(&view.stripe);
    let mut manifest = Manifest {
        board: Some(spec.board),
        extraction: ExtractionSpec {
            method: "cog-bg".into(),
            threshold: extraction.threshold,
            min_width: extraction.min_width,
            ..ExtractionSpec::default()
        },
        ..Manifest::default()
    };
    manifest.calibration.robot = robot_spec("calibration/robot_poses.csv");
    manifest.scan.robot = robot_spec("scan/flange_poses.csv");
    manifest.calibration.stripes = Some(StripeFiles {
        folder: "calibration/laser".into(),
        row_origin: spec.stripe_row_origin,
    });
    manifest.scan.source = Some(ScanSource::Images);
    manifest.scan.points = PointFiles {
        folder: "scan/profiles".into(),
        camera: PointsCamera {
            file: "scan/profiles_camera.json".into(),
            pixel_origin: 0.0,
        },
    };
    manifest.save(&out.join(super::MANIFEST_NAME))
}

/// The main job on the simulator's built-in rig, in memory (what
/// `scan_groove` without `--data` runs): 12 board views and their laser
/// frames rendered, camera, laser plane and hand-eye calibrated from them
/// (lens model `model`), 20 profiles of a single-V plate pair 5 mm apart
/// scanned and measured, the ground truth as reference.
pub fn run_builtin_simulation(model: super::LensModel) -> Result<super::GrooveRun, Error> {
    use weldscan_profile::{Background, Method, ProfileExtractor, ProfileParams};
    use weldscan_sim::{BoardParams, StripeParams};
    let rig = Rig::rig_2019();
    let target = BoardTarget::board_2019();
    let session = calibration_session(
        &rig,
        &target,
        &SessionParams {
            count: 12,
            seed: 1,
            board: BoardParams {
                supersample: 2,
                ..Default::default()
            },
            ..Default::default()
        },
    )?;
    let (w, h) = rig.camera.image_size;
    let extraction = ProfileParams {
        method: Method::Cog {
            background: Background::Threshold,
        },
        threshold: 40,
        min_width: 2,
        ..Default::default()
    };
    let mut extractor = ProfileExtractor::new(extraction)?;
    let mut views = Vec::with_capacity(session.views.len());
    for (k, v) in session.views.iter().enumerate() {
        let frame = session.stripe_image(
            k,
            &StripeParams {
                seed: k as u64,
                ..Default::default()
            },
        )?;
        views.push(super::ViewData {
            id: k + 1,
            image: v.image.clone(),
            width: w,
            height: h,
            stripe: Some(super::extract_stripe(&frame.to_u8(), w, h, &mut extractor)?),
            base_from_flange: v.base_from_flange,
        });
    }
    let board = BoardSpec {
        cols: target.cols,
        rows: target.rows,
        square_mm: target.square_mm,
    };
    let cal = super::calibrate_views(&board, &views, model, &extraction, &super::CalibrateParams::default())?;
    let scan = scan_session(
        &rig,
        &JointSpec::v_groove(),
        &SessionParams {
            count: 20,
            seed: 2,
            distance_mm: 560.0,
            ..Default::default()
        },
    )?;
    let profiles = scan
        .snaps
        .iter()
        .map(|s| super::extract_stripe(&s.image.to_u8(), w, h, &mut extractor))
        .collect::<Result<Vec<_>, _>>()?;
    let flange: Vec<Isometry3<f64>> = scan.snaps.iter().map(|s| s.base_from_flange).collect();
    let scanner = crate::pipeline::Scanner::new(cal.calibration);
    let (cloud, report) = scanner.scan(&flange, &profiles)?;
    let t = scan.truth;
    let values = [
        ("thickness_mm", t.thickness),
        ("top_width_mm", t.top_width),
        ("depth_mm", t.depth),
        ("left_bevel_deg", t.bevels.0.to_degrees()),
        ("right_bevel_deg", t.bevels.1.to_degrees()),
        ("included_angle_deg", (t.bevels.0 + t.bevels.1).to_degrees()),
        ("root_gap_mm", t.root_gap),
        ("area_mm2", t.area),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    Ok(super::GrooveRun {
        calibration: cal.calibration,
        figures: cal.figures(),
        scan: super::SessionScan {
            snap_ids: (1..=flange.len()).collect(),
            cloud,
            report,
        },
        reference: Some(super::Reference {
            source: "simulator ground truth".into(),
            values,
        }),
    })
}
