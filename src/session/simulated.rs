//! A simulated session written to a folder, with its manifest and ground
//! truth (what the `simulate` example writes).

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::Isometry3;
use serde_json::json;
use weldscan_sim::{
    BoardTarget, JointKind, JointSpec, Rig, SessionParams, build_joint, calibration_session, scan_session,
};

use super::{BoardSpec, ExtractionSpec, Manifest, PointFiles, PointsCamera, ScanSource, StripeFiles};
use crate::Error;
use crate::calibration_file::CameraFile;

/// What to render.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimulatedSession {
    /// The joint scanned (see [`scene_joint`]).
    pub joint: JointSpec,
    /// The board.
    pub board: BoardSpec,
    /// Calibration views (≥ 3).
    pub views: usize,
    /// Scan snaps, 5 mm apart (≥ 1).
    pub snaps: usize,
    /// Seed of poses and noise.
    pub seed: u64,
    /// What the written stripe files' rows count from (0 or 1); declared in
    /// the manifest.
    pub stripe_row_origin: f64,
}

impl Default for SimulatedSession {
    /// A single V, the 2019 rig's board, 12 views, 20 snaps, seed 0, 0-based rows.
    fn default() -> Self {
        let b = BoardTarget::board_2019();
        Self {
            joint: JointSpec::v_groove(),
            board: BoardSpec {
                cols: b.cols,
                rows: b.rows,
                square_mm: b.square_mm,
            },
            views: 12,
            snaps: 20,
            seed: 0,
            stripe_row_origin: 0.0,
        }
    }
}

fn pose_row(p: &Isometry3<f64>) -> String {
    let m = p.to_homogeneous();
    let mut s = String::new();
    for i in 0..3 {
        for j in 0..3 {
            let _ = write!(s, ",{}", m[(i, j)]);
        }
        let _ = write!(s, ",{}", m[(i, 3)] / crate::recording::METRES_TO_MM);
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

/// Renders a session with the 2019 rig and writes it to `out` (created):
/// board images, stripe files (rows counting from `stripe_row_origin`),
/// robot poses (m), scan images, camera-frame profile points and the
/// camera that made them (`scan/profiles_camera.json`), `ground_truth.json`
/// and `session.json` describing all of it.
pub fn write_simulated_session(out: &Path, spec: &SimulatedSession) -> Result<(), Error> {
    spec.board.validate()?;
    if !(spec.stripe_row_origin == 0.0 || spec.stripe_row_origin == 1.0) {
        return Err(Error::InvalidSetting {
            name: "stripe_row_origin",
            value: spec.stripe_row_origin.to_string(),
            reason: "0 or 1",
        });
    }
    let joint = spec.joint;
    let rig = Rig::rig_2019();
    let target = BoardTarget {
        cols: spec.board.cols,
        rows: spec.board.rows,
        square_mm: spec.board.square_mm,
        ..BoardTarget::board_2019()
    };
    let cal = calibration_session(
        &rig,
        &target,
        &SessionParams {
            count: spec.views,
            seed: spec.seed,
            ..Default::default()
        },
    )?;
    let (w, h) = rig.camera.image_size;
    let mut robot_csv = String::from("view,q1,q2,q3,q4,q5,q6,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n");
    for (k, v) in cal.views.iter().enumerate() {
        let n = k + 1;
        png(&out.join(format!("calibration/images/{n:02}.png")), &v.image, w, h)?;
        let mut laser = String::from("u,v\n");
        for (u, t) in v.stripe.iter().enumerate() {
            let _ = writeln!(laser, "{u},{:.6}", t.map_or(0.0, |t| t.row + spec.stripe_row_origin));
        }
        write(&out.join(format!("calibration/laser/{n:02}.csv")), &laser)?;
        let q = v.joints;
        let _ = writeln!(
            robot_csv,
            "{n},{},{},{},{},{},{}{}",
            q[0],
            q[1],
            q[2],
            q[3],
            q[4],
            q[5],
            pose_row(&v.base_from_flange)
        );
    }
    write(&out.join("calibration/robot_poses.csv"), &robot_csv)?;
    // Grooves are scanned straight down; a fillet's corner from the side:
    // the sensor rolled 45° about the seam, aimed at the web's left foot,
    // 640 mm away (the laser line then crosses the image's middle rows).
    let side = match joint.kind {
        JointKind::Fillet => {
            let corner = build_joint(&joint)?.1.left_edge;
            SessionParams {
                aim: (corner.x, corner.y),
                tilt: -45f64.to_radians(),
                distance_mm: 640.0,
                ..Default::default()
            }
        }
        _ => SessionParams::default(),
    };
    let scan = scan_session(
        &rig,
        &joint,
        &SessionParams {
            count: spec.snaps,
            seed: spec.seed,
            ..side
        },
    )?;
    let mut flange_csv = String::from("snap,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n");
    for (k, s) in scan.snaps.iter().enumerate() {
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
        let _ = writeln!(flange_csv, "{n}{}", pose_row(&s.base_from_flange));
    }
    write(&out.join("scan/flange_poses.csv"), &flange_csv)?;
    CameraFile::from_camera(&rig.camera, None).save(&out.join("scan/profiles_camera.json"))?;
    let i = rig.camera.intrinsics;
    let t = scan.truth;
    let truth = json!({
        "camera": {"image_size": [w, h], "fx": i.fx, "fy": i.fy, "cx": i.cx, "cy": i.cy, "skew": i.skew,
                   "distortion": rig.camera.distortion.to_array(), "pixels": "0-based"},
        "laser_plane": {"normal": [rig.laser_plane.normal.x, rig.laser_plane.normal.y, rig.laser_plane.normal.z],
                        "distance_mm": rig.laser_plane.distance},
        "flange_from_camera": matrix_json(&rig.flange_from_camera),
        "base_from_board": matrix_json(&cal.base_from_board),
        "board": {"cols": target.cols, "rows": target.rows, "square_mm": target.square_mm},
        "base_from_workpiece": matrix_json(&scan.base_from_workpiece),
        "joint": {"kind": scene_name(joint.kind), "thickness_mm": joint.thickness, "left_bevel_deg": joint.left_bevel.to_degrees(),
                  "right_bevel_deg": joint.right_bevel.to_degrees(), "root_gap_mm": joint.root_gap,
                  "root_face_mm": joint.root_face, "misalignment_mm": joint.misalignment, "length_mm": joint.length},
        "scan": {"aim_mm": [side.aim.0, side.aim.1], "tilt_deg": side.tilt.to_degrees(), "distance_mm": side.distance_mm},
        "groove": groove_truth(joint.kind, &t),
    });
    write(
        &out.join("ground_truth.json"),
        &serde_json::to_string_pretty(&truth).map_err(|e| Error::Parse {
            path: out.join("ground_truth.json"),
            line: 0,
            message: e.to_string(),
        })?,
    )?;
    let mut manifest = Manifest {
        board: Some(spec.board),
        extraction: ExtractionSpec {
            method: "cog-bg".into(),
            threshold: 40,
            min_width: 2,
            ..ExtractionSpec::default()
        },
        ..Manifest::default()
    };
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
