//! Whole sessions: a calibration session (robot poses viewing the board,
//! board images with the laser line across them, exact poses and stripe
//! rows) and a scan session (stripe images along a straight seam).

use nalgebra::{Isometry3, Point2, Point3, Translation3, UnitQuaternion, Vector3};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan_kinematics::{IkParams, KukaKr16_2, exp_so3, quaternion_from_rotation};

use crate::{
    BoardParams, BoardTarget, ColumnTruth, GrooveTruth, JointSpec, Mesh, Rig, Scene, SectionTruth, SimError,
    StripeImage, StripeParams, Workpiece, build_joint, look_down, ray_table, render_board, render_stripe, table,
};

/// Joint values A1…A6 (rad) near which the sessions place the robot: view 1
/// of the kr16-vgroove-2019 recording.
pub const REFERENCE_JOINTS: [f64; 6] = [1.056, -1.221, 1.737, 0.146, -0.400, -0.193];

/// One view of a calibration session.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationView {
    /// Robot axis values (rad) reaching `base_from_flange`.
    pub joints: [f64; 6],
    /// Exact flange pose (mm).
    pub base_from_flange: Isometry3<f64>,
    /// Exact board pose.
    pub camera_from_board: Isometry3<f64>,
    /// The board image (8-bit) with the laser line across it.
    pub image: Vec<u8>,
    /// Exact corner pixels, row-major.
    pub corners: Vec<Point2<f64>>,
    /// Exact stripe truth per column on the board.
    pub stripe: Vec<Option<ColumnTruth>>,
}

/// A calibration session.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationSession {
    /// The rig (the truth for camera, laser and hand-eye).
    pub rig: Rig,
    /// The board.
    pub target: BoardTarget,
    /// The board in the robot base.
    pub base_from_board: Isometry3<f64>,
    /// The views.
    pub views: Vec<CalibrationView>,
}

/// Settings of the sessions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SessionParams {
    /// Views (calibration) or snaps (scan).
    pub count: usize,
    /// Seed of poses and noise.
    pub seed: u64,
    /// Board rendering.
    pub board: BoardParams,
    /// Stripe rendering.
    pub stripe: StripeParams,
    /// Calibration: how the board views spread over the image.
    pub spread: ViewSpread,
    /// Camera height above the table (mm) for scans; board distance for
    /// calibration (the middle of [`ViewSpread::distance_spread`]).
    pub distance_mm: f64,
    /// Step along the seam between snaps (mm).
    pub step_mm: f64,
    /// Scans: the point of the joint's cross-section (across, height; mm,
    /// the frame of [`GrooveTruth`](crate::GrooveTruth)) the laser line is
    /// centred on; `distance_mm` is then the camera's distance above it.
    pub aim: (f64, f64),
    /// Scans: the sensor's roll about the seam axis (rad, about +y of the
    /// workpiece, through `aim`; 0 looks straight down, negative views from
    /// the −x side). Fillet corners are scanned at about ±45°.
    pub tilt: f64,
}

impl Default for SessionParams {
    /// 12 views, seed 0, default rendering, the default [`ViewSpread`],
    /// 600 mm, 5 mm steps, scans aimed at the table origin straight down.
    fn default() -> Self {
        Self {
            count: 12,
            seed: 0,
            board: BoardParams::default(),
            stripe: StripeParams::default(),
            spread: ViewSpread::default(),
            distance_mm: 600.0,
            step_mm: 5.0,
            aim: (0.0, 0.0),
            tilt: 0.0,
        }
    }
}

/// How the views of a calibration session spread over the camera's field
/// of view, for any board, lens and distance: view `k` places the board at
/// anchor `k mod 9` of the image (centre, the four corners, the four edge
/// middles, in that order), as far towards it as the board's outline
/// (the outer edges of its squares) can go while staying `margin` inside
/// the image; it is tilted about an in-plane axis of random direction
/// (so about both image axes) and turned about its normal. The laser line
/// must cross the board's corner area in every view (a calibration view
/// feeds the laser plane too): where the anchor's pose misses it, the board
/// slides across the line just far enough (a draw that then leaves the
/// image is drawn again; see [`ViewSpread::stripe_inset`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ViewSpread {
    /// Largest board tilt from facing the camera (rad, in `(0, 1.2]`;
    /// default 0.35 ≈ 20°).
    pub max_tilt: f64,
    /// Smallest tilt as a fraction of `max_tilt` (in `[0, 1]`; default 0.4:
    /// views facing the camera square-on add little to the intrinsics).
    pub min_tilt_fraction: f64,
    /// Largest turn about the board normal (rad, in `[0, π]`; default 0.2).
    pub max_roll: f64,
    /// How far towards its anchor a view goes, as a fraction of the room
    /// the board has in the image (in `[0, 1]`; 1 puts the outline on the
    /// margin; default 0.9).
    pub coverage: f64,
    /// Random offset of each anchor, as a fraction of that room (in
    /// `[0, 1]`; default 0.15).
    pub jitter: f64,
    /// Margin the board's outline keeps from the image edges, as a fraction
    /// of the image's shorter side (in `[0, 0.25)`; default 0.03).
    pub margin: f64,
    /// The board's distance varies by ± this fraction of
    /// [`SessionParams::distance_mm`] (in `[0, 0.5]`; default 0.07).
    pub distance_spread: f64,
    /// The laser line crosses the board's corner area at least this
    /// fraction of its extent across the line inside its edges (in
    /// `[0, 0.5)`; default 0.1); `None` lets it fall anywhere (sessions for
    /// the camera alone, distances where the line leaves the image).
    pub stripe_inset: Option<f64>,
}

impl Default for ViewSpread {
    fn default() -> Self {
        Self {
            max_tilt: 0.35,
            min_tilt_fraction: 0.4,
            max_roll: 0.2,
            coverage: 0.9,
            jitter: 0.15,
            margin: 0.03,
            distance_spread: 0.07,
            stripe_inset: Some(0.1),
        }
    }
}

impl ViewSpread {
    /// Errors on a value outside its documented range (or not finite).
    pub fn validate(&self) -> Result<(), SimError> {
        let checks: [(&'static str, f64, bool, &'static str); 8] = [
            (
                "max_tilt",
                self.max_tilt,
                self.max_tilt > 0.0 && self.max_tilt <= 1.2,
                "in (0, 1.2] rad",
            ),
            (
                "min_tilt_fraction",
                self.min_tilt_fraction,
                (0.0..=1.0).contains(&self.min_tilt_fraction),
                "in [0, 1]",
            ),
            (
                "max_roll",
                self.max_roll,
                (0.0..=std::f64::consts::PI).contains(&self.max_roll),
                "in [0, π] rad",
            ),
            (
                "coverage",
                self.coverage,
                (0.0..=1.0).contains(&self.coverage),
                "in [0, 1]",
            ),
            ("jitter", self.jitter, (0.0..=1.0).contains(&self.jitter), "in [0, 1]"),
            (
                "margin",
                self.margin,
                (0.0..0.25).contains(&self.margin),
                "in [0, 0.25)",
            ),
            (
                "distance_spread",
                self.distance_spread,
                (0.0..=0.5).contains(&self.distance_spread),
                "in [0, 0.5]",
            ),
            (
                "stripe_inset",
                self.stripe_inset.unwrap_or(0.0),
                self.stripe_inset.is_none_or(|v| (0.0..0.5).contains(&v)),
                "in [0, 0.5)",
            ),
        ];
        for (name, value, ok, reason) in checks {
            if !ok {
                return Err(SimError::InvalidParameter { name, value, reason });
            }
        }
        Ok(())
    }
}

/// The image anchors of [`ViewSpread`], in units of the board's room:
/// centre, corners, edge middles.
const ANCHORS: [(f64, f64); 9] = [
    (0.0, 0.0),
    (-1.0, -1.0),
    (1.0, 1.0),
    (1.0, -1.0),
    (-1.0, 1.0),
    (0.0, -1.0),
    (0.0, 1.0),
    (-1.0, 0.0),
    (1.0, 0.0),
];

/// Tries to place the board for one calibration view (see [`ViewSpread`]):
/// `camera_from_board`, or `None` when this draw cannot be placed (board
/// outside the image, laser off the board).
fn spread_view(
    rig: &Rig,
    target: &BoardTarget,
    params: &SessionParams,
    anchor: (f64, f64),
    rng: &mut Xoshiro256PlusPlus,
) -> Option<Isometry3<f64>> {
    let sp = &params.spread;
    let s = target.square_mm;
    let (cols, rows) = (target.cols as f64, target.rows as f64);
    let centre = Vector3::new(0.5 * (cols - 1.0) * s, 0.5 * (rows - 1.0) * s, 0.0);
    let phi = rng.random_range(0.0..std::f64::consts::TAU);
    let tilt = sp.max_tilt * rng.random_range(sp.min_tilt_fraction..=1.0);
    let roll = sp.max_roll * rng.random_range(-1.0..=1.0);
    let r = exp_so3(&Vector3::new(tilt * phi.cos(), tilt * phi.sin(), roll));
    let z = params.distance_mm * (1.0 + sp.distance_spread * rng.random_range(-1.0..=1.0));
    let jitter = |a: f64, rng: &mut Xoshiro256PlusPlus| (a + sp.jitter * rng.random_range(-1.0..=1.0)).clamp(-1.0, 1.0);
    let (au, av) = (jitter(anchor.0, rng), jitter(anchor.1, rng));
    let cam = &rig.camera;
    let (w, h) = (cam.image_size.0 as f64, cam.image_size.1 as f64);
    let m = sp.margin * w.min(h);
    let outline = [(-s, -s), (cols * s, -s), (cols * s, rows * s), (-s, rows * s)];
    let pose = |t: Vector3<f64>| Isometry3::from_parts(t.into(), quaternion_from_rotation(&r));
    // The outline's pixel box at a translation, if all of it is in front.
    let bbox = |t: Vector3<f64>| -> Option<[f64; 4]> {
        let p = pose(t);
        let mut b = [f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY];
        for (x, y) in outline {
            let q = cam.project(&(p * Point3::new(x, y, 0.0))).ok()?;
            b = [b[0].min(q.x), b[1].min(q.y), b[2].max(q.x), b[3].max(q.y)];
        }
        Some(b)
    };
    let inside = |b: [f64; 4]| b[0] >= m && b[1] >= m && b[2] <= w - 1.0 - m && b[3] <= h - 1.0 - m;
    let i = cam.intrinsics;
    let lateral = |du: f64, dv: f64| Vector3::new(du * z / i.fx, dv * z / i.fy, 0.0);
    let t0 = Vector3::new(0.0, 0.0, z) - r * centre;
    let b0 = bbox(t0)?;
    // The room of the box's shift in pixels, per axis.
    let room = |lo: f64, hi: f64, side: f64| -> Option<(f64, f64)> {
        let (a, b) = (m - lo, side - 1.0 - m - hi);
        (a <= b).then_some((0.5 * (a + b), 0.5 * (b - a)))
    };
    let (mu, hu) = room(b0[0], b0[2], w)?;
    let (mv, hv) = room(b0[1], b0[3], h)?;
    // Towards the anchor; the shift is linearised, so step back until the
    // outline is inside.
    let mut t = None;
    let mut reach = sp.coverage;
    for _ in 0..12 {
        let c = t0 + lateral(mu + au * hu * reach, mv + av * hv * reach);
        if bbox(c).is_some_and(inside) {
            t = Some(c);
            break;
        }
        reach *= 0.8;
    }
    let mut t = t?;
    let Some(inset) = sp.stripe_inset else {
        return Some(pose(t));
    };
    // The laser line on the board's corner area: n·(R q + t) − d changes
    // sign across it, `stripe_inset` of the way in.
    let plane = rig.laser_plane;
    let n = plane.normal.into_inner();
    let n_lat = Vector3::new(n.x, n.y, 0.0);
    let corners = [
        (0.0, 0.0),
        ((cols - 1.0) * s, 0.0),
        ((cols - 1.0) * s, (rows - 1.0) * s),
        (0.0, (rows - 1.0) * s),
    ];
    let f: Vec<f64> = corners
        .iter()
        .map(|&(x, y)| n.dot(&(r * Vector3::new(x, y, 0.0) + t)) - plane.distance)
        .collect();
    let (lo, hi) = f
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let (lo, hi) = (lo + inset * (hi - lo), hi - inset * (hi - lo));
    let need = if lo > 0.0 {
        lo
    } else if hi < 0.0 {
        hi
    } else {
        0.0
    };
    if need != 0.0 {
        if n_lat.norm() < 1e-9 {
            return None;
        }
        // f moves by n_lat·δ for a shift δ across the line.
        t -= n_lat * (need / n_lat.norm_squared());
        if !bbox(t).is_some_and(inside) {
            return None;
        }
    }
    Some(pose(t))
}

/// The board sheet as a mesh (two triangles) in the board frame.
fn board_mesh(target: &BoardTarget) -> Mesh {
    let s = target.square_mm;
    let (x0, y0) = (-s - target.margin_mm, -s - target.margin_mm);
    let (x1, y1) = (
        target.cols as f64 * s + target.margin_mm,
        target.rows as f64 * s + target.margin_mm,
    );
    Mesh {
        vertices: vec![
            Point3::new(x0, y0, 0.0),
            Point3::new(x1, y0, 0.0),
            Point3::new(x1, y1, 0.0),
            Point3::new(x0, y1, 0.0),
        ],
        triangles: vec![[0, 1, 2], [0, 2, 3]],
    }
}

/// The poses of a calibration session, before rendering: the board fixed
/// in the base, the robot moving the sensor around it (poses reachable near
/// [`REFERENCE_JOINTS`]), the views spread over the image by
/// [`SessionParams::spread`].
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationPoses {
    /// The board in the robot base.
    pub base_from_board: Isometry3<f64>,
    /// Per view: robot axis values (rad), flange pose, board pose.
    pub views: Vec<([f64; 6], Isometry3<f64>, Isometry3<f64>)>,
}

/// The poses [`calibration_session`] renders (see [`ViewSpread`]).
///
/// ```
/// use weldscan_sim::*;
/// let target = BoardTarget { cols: 8, rows: 5, square_mm: 15.0, margin_mm: 15.0 };
/// let params = SessionParams { count: 9, distance_mm: 560.0, ..Default::default() };
/// let poses = calibration_poses(&Rig::rig_2019(), &target, &params)?;
/// assert_eq!(poses.views.len(), 9);
/// # Ok::<(), SimError>(())
/// ```
pub fn calibration_poses(
    rig: &Rig,
    target: &BoardTarget,
    params: &SessionParams,
) -> Result<CalibrationPoses, SimError> {
    if params.count < 3 {
        return Err(SimError::InvalidParameter {
            name: "count",
            value: params.count as f64,
            reason: "need ≥ 3 views",
        });
    }
    params.spread.validate()?;
    if !(params.distance_mm.is_finite() && params.distance_mm > 0.0) {
        return Err(SimError::InvalidParameter {
            name: "distance_mm",
            value: params.distance_mm,
            reason: "a finite distance > 0 mm",
        });
    }
    rig.validate()?;
    let robot = KukaKr16_2::nominal();
    let x = rig.flange_from_camera;
    let centre = Vector3::new(
        0.5 * target.cols.saturating_sub(1) as f64 * target.square_mm,
        0.5 * target.rows.saturating_sub(1) as f64 * target.square_mm,
        0.0,
    );
    let c0 = robot
        .base_from_flange(&REFERENCE_JOINTS)
        .map_err(|_| SimError::DegenerateRig {
            reason: "reference joints outside the robot's limits",
        })?
        * x;
    let base_from_board = c0 * Isometry3::translation(-centre.x, -centre.y, params.distance_mm - centre.z);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(params.seed);
    let mut views = Vec::with_capacity(params.count);
    let mut q_prev = REFERENCE_JOINTS;
    // Draws that cannot be placed or reached are drawn again, a bounded
    // number of times.
    let mut draws_left = 50 * params.count;
    while views.len() < params.count {
        if draws_left == 0 {
            return Err(SimError::InvalidParameter {
                name: "distance_mm",
                value: params.distance_mm,
                reason: "no reachable board view fits the image with the laser line on the board",
            });
        }
        draws_left -= 1;
        let anchor = ANCHORS[views.len() % ANCHORS.len()];
        let Some(camera_from_board) = spread_view(rig, target, params, anchor, &mut rng) else {
            continue;
        };
        let base_from_flange = base_from_board * camera_from_board.inverse() * x.inverse();
        let Ok(q) = robot
            .chain()
            .inverse_kinematics(&base_from_flange, &q_prev, &IkParams::default())
        else {
            continue;
        };
        let joints: [f64; 6] = [q[0], q[1], q[2], q[3], q[4], q[5]];
        q_prev = joints;
        views.push((joints, base_from_flange, camera_from_board));
    }
    Ok(CalibrationPoses { base_from_board, views })
}

/// A calibration session: the views of [`calibration_poses`] rendered,
/// each board image with the laser line across it.
pub fn calibration_session(
    rig: &Rig,
    target: &BoardTarget,
    params: &SessionParams,
) -> Result<CalibrationSession, SimError> {
    let poses = calibration_poses(rig, target, params)?;
    let base_from_board = poses.base_from_board;
    let board_scene = Scene::new(board_mesh(target).transformed(&base_from_board))?;
    let rays = ray_table(&rig.camera)?;
    let mut views = Vec::with_capacity(poses.views.len());
    for (k, (joints, base_from_flange, camera_from_board)) in poses.views.into_iter().enumerate() {
        let base_from_camera = base_from_board * camera_from_board.inverse();
        let board_params = BoardParams {
            seed: params.seed.wrapping_add(k as u64),
            ..params.board
        };
        let board = render_board(&rig.camera, &rays, target, &camera_from_board, &board_params)?;
        let stripe_params = StripeParams {
            noise: 0.0,
            ambient: 0.0,
            seed: params.seed.wrapping_add(1000 + k as u64),
            ..params.stripe
        };
        let stripe = render_stripe(&board_scene, rig, &base_from_camera, &stripe_params)?;
        let image = board
            .data
            .iter()
            .zip(stripe.to_u8())
            .map(|(&b, s)| b.saturating_add(s))
            .collect();
        views.push(CalibrationView {
            joints,
            base_from_flange,
            camera_from_board,
            image,
            corners: board.corners,
            stripe: stripe.truth,
        });
    }
    Ok(CalibrationSession {
        rig: *rig,
        target: *target,
        base_from_board,
        views,
    })
}

impl CalibrationSession {
    /// The laser-mode frame of view `k` (the camera's own stripe exposure:
    /// the board dark, only the laser line bright), rendered with `params`.
    pub fn stripe_image(&self, k: usize, params: &StripeParams) -> Result<StripeImage, SimError> {
        let view = self.views.get(k).ok_or(SimError::InvalidParameter {
            name: "view",
            value: k as f64,
            reason: "no such view",
        })?;
        let scene = Scene::new(board_mesh(&self.target).transformed(&self.base_from_board))?;
        let base_from_camera = self.base_from_board * view.camera_from_board.inverse();
        render_stripe(&scene, &self.rig, &base_from_camera, params)
    }
}

/// One snap of a scan session.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanSnap {
    /// Exact flange pose.
    pub base_from_flange: Isometry3<f64>,
    /// The stripe image and its truth.
    pub image: StripeImage,
}

/// A scan session over a parametric joint.
#[derive(Debug, Clone, PartialEq)]
pub struct ScanSession {
    /// The rig.
    pub rig: Rig,
    /// The joint and its truth.
    pub spec: JointSpec,
    /// The exact groove.
    pub truth: GrooveTruth,
    /// The workpiece frame (groove along y, table top z = 0) in the base.
    pub base_from_workpiece: Isometry3<f64>,
    /// The snaps, stepping along the seam.
    pub snaps: Vec<ScanSnap>,
}

/// A straight scan along the seam of `spec`: the camera looks straight down
/// from `distance_mm` above the table, the laser line crosses the groove,
/// and the sensor steps `step_mm` along y between snaps.
pub fn scan_session(rig: &Rig, spec: &JointSpec, params: &SessionParams) -> Result<ScanSession, SimError> {
    if params.count == 0 {
        return Err(SimError::InvalidParameter {
            name: "count",
            value: 0.0,
            reason: "need ≥ 1 snap",
        });
    }
    let (mut mesh, truth) = build_joint(spec)?;
    mesh.append(&table(4.0 * spec.plate_width.max(spec.length))?);
    let base_from_workpiece = workpiece_under_reference_camera(rig, params.distance_mm)?;
    let scene = Scene::new(mesh.transformed(&base_from_workpiece))?;
    let mut snaps = Vec::with_capacity(params.count);
    for (k, s) in snap_stations(params).into_iter().enumerate() {
        let workpiece_from_camera = Isometry3::translation(0.0, s, 0.0) * sensor_over_section(rig, params);
        snaps.push(render_snap(
            &scene,
            rig,
            &(base_from_workpiece * workpiece_from_camera),
            params,
            k,
        )?);
    }
    Ok(ScanSession {
        rig: *rig,
        spec: *spec,
        truth,
        base_from_workpiece,
        snaps,
    })
}

/// The workpiece frame placed `distance_mm` below the camera of the robot
/// at [`REFERENCE_JOINTS`].
fn workpiece_under_reference_camera(rig: &Rig, distance_mm: f64) -> Result<Isometry3<f64>, SimError> {
    let c0 = KukaKr16_2::nominal()
        .base_from_flange(&REFERENCE_JOINTS)
        .map_err(|_| SimError::DegenerateRig {
            reason: "reference joints outside the robot's limits",
        })?
        * rig.flange_from_camera;
    let p = c0.translation.vector;
    Ok(Isometry3::translation(p.x, p.y, p.z - distance_mm))
}

/// Arc lengths of the snaps: `count` steps of `step_mm` centred on `s = 0`.
fn snap_stations(params: &SessionParams) -> Vec<f64> {
    let first = -0.5 * params.count.saturating_sub(1) as f64 * params.step_mm;
    (0..params.count).map(|k| first + k as f64 * params.step_mm).collect()
}

/// The camera in a section's frame (x across, y along the seam, z up):
/// aimed at `params.aim`, rolled by `params.tilt` about the seam,
/// `distance_mm` away, the laser line crossing the seam.
fn sensor_over_section(rig: &Rig, params: &SessionParams) -> Isometry3<f64> {
    let aim = Isometry3::from_parts(
        Translation3::new(params.aim.0, 0.0, params.aim.1),
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), params.tilt),
    );
    aim * look_down(rig, params.distance_mm)
}

fn render_snap(
    scene: &Scene,
    rig: &Rig,
    world_from_camera: &Isometry3<f64>,
    params: &SessionParams,
    k: usize,
) -> Result<ScanSnap, SimError> {
    let stripe_params = StripeParams {
        seed: params.seed.wrapping_add(k as u64),
        ..params.stripe
    };
    let image = render_stripe(scene, rig, world_from_camera, &stripe_params)?;
    Ok(ScanSnap {
        base_from_flange: world_from_camera * rig.flange_from_camera.inverse(),
        image,
    })
}

/// A scan along a [`Workpiece`]'s seam with the truth of every snap.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkpieceScan {
    /// The rig.
    pub rig: Rig,
    /// The workpiece scanned.
    pub workpiece: Workpiece,
    /// The workpiece frame in the base.
    pub base_from_workpiece: Isometry3<f64>,
    /// The snaps.
    pub snaps: Vec<ScanSnap>,
    /// Per snap, the truth of the section the laser line crosses at the
    /// aim point (arc length `truth[k].s`).
    pub truth: Vec<SectionTruth>,
}

/// Scans `workpiece` along its seam: snap `k` sits over the section at arc
/// length `s_k` (`count` steps of `step_mm` centred on the seam's middle),
/// the sensor turned with the seam's tangent, so the laser line crosses the
/// seam at right angles in the plate plane (it is inclined along the seam
/// by the rig's triangulation angle), aimed at `aim`, rolled by `tilt`,
/// `distance_mm` away.
///
/// ```no_run
/// use weldscan_sim::*;
/// let joint = IsoJoint::random(IsoClass::Y, &JointRanges::default(), 3)?;
/// let w = Workpiece::new(joint, SeamPath::Bent { radius: 300.0, length: 80.0 })?;
/// let params = SessionParams { count: 3, aim: (0.0, joint.thickness), distance_mm: 560.0, ..Default::default() };
/// let scan = scan_workpiece(&Rig::rig_2019(), &w, &params)?;
/// assert_eq!(scan.truth.len(), 3);
/// # Ok::<(), SimError>(())
/// ```
pub fn scan_workpiece(rig: &Rig, workpiece: &Workpiece, params: &SessionParams) -> Result<WorkpieceScan, SimError> {
    if params.count == 0 {
        return Err(SimError::InvalidParameter {
            name: "count",
            value: 0.0,
            reason: "need ≥ 1 snap",
        });
    }
    let stations = snap_stations(params);
    let h = 0.5 * workpiece.seam.length();
    if let Some(&s) = stations.iter().find(|s| s.abs() > h) {
        return Err(SimError::InvalidParameter {
            name: "step_mm",
            value: s,
            reason: "snaps run past the seam's ends",
        });
    }
    let base_from_workpiece = workpiece_under_reference_camera(rig, params.distance_mm)?;
    let scene = Scene::new(workpiece.mesh()?.transformed(&base_from_workpiece))?;
    let over = sensor_over_section(rig, params);
    let mut snaps = Vec::with_capacity(params.count);
    let mut truth = Vec::with_capacity(params.count);
    for (k, &s) in stations.iter().enumerate() {
        let world_from_camera = base_from_workpiece * workpiece.seam.workpiece_from_section(s) * over;
        snaps.push(render_snap(&scene, rig, &world_from_camera, params, k)?);
        truth.push(workpiece.truth_at(s)?);
    }
    Ok(WorkpieceScan {
        rig: *rig,
        workpiece: workpiece.clone(),
        base_from_workpiece,
        snaps,
        truth,
    })
}
