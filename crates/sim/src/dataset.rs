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
    /// Largest board tilt (rad) in calibration views.
    pub max_tilt: f64,
    /// Camera height above the table (mm) for scans; board distance for calibration.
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
    /// 12 views, seed 0, default rendering, tilts up to 0.35 rad, 600 mm,
    /// 5 mm steps, scans aimed at the table origin straight down.
    fn default() -> Self {
        Self {
            count: 12,
            seed: 0,
            board: BoardParams::default(),
            stripe: StripeParams::default(),
            max_tilt: 0.35,
            distance_mm: 600.0,
            step_mm: 5.0,
            aim: (0.0, 0.0),
            tilt: 0.0,
        }
    }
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

/// A calibration session: the board fixed in the base, the robot moving
/// the sensor around it (poses reachable near [`REFERENCE_JOINTS`]).
pub fn calibration_session(
    rig: &Rig,
    target: &BoardTarget,
    params: &SessionParams,
) -> Result<CalibrationSession, SimError> {
    if params.count < 3 {
        return Err(SimError::InvalidParameter {
            name: "count",
            value: params.count as f64,
            reason: "need ≥ 3 views",
        });
    }
    let robot = KukaKr16_2::nominal();
    let x = rig.flange_from_camera;
    let centre = Vector3::new(
        0.5 * target.cols.saturating_sub(1) as f64 * target.square_mm,
        0.5 * target.rows.saturating_sub(1) as f64 * target.square_mm,
        0.0,
    );
    let facing = |r: &nalgebra::Rotation3<f64>, dist: f64, shift: Vector3<f64>| {
        let t = Vector3::new(0.0, 0.0, dist) + shift - r * centre;
        Isometry3::from_parts(t.into(), quaternion_from_rotation(r))
    };
    let c0 = robot
        .base_from_flange(&REFERENCE_JOINTS)
        .map_err(|_| SimError::DegenerateRig {
            reason: "reference joints outside the robot's limits",
        })?
        * x;
    let base_from_board = c0 * facing(&nalgebra::Rotation3::identity(), params.distance_mm, Vector3::zeros());
    let board_scene = Scene::new(board_mesh(target).transformed(&base_from_board))?;
    let rays = ray_table(&rig.camera)?;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(params.seed);
    let mut views = Vec::with_capacity(params.count);
    let mut q_prev = REFERENCE_JOINTS;
    while views.len() < params.count {
        let k = views.len();
        let phi = rng.random_range(0.0..std::f64::consts::TAU);
        let tilt = params.max_tilt * rng.random_range(0.4..1.0);
        let r = exp_so3(&Vector3::new(
            tilt * phi.cos(),
            tilt * phi.sin(),
            rng.random_range(-0.2..0.2),
        ));
        let shift = Vector3::new(
            rng.random_range(-20.0..20.0),
            rng.random_range(-10.0..10.0),
            rng.random_range(-40.0..40.0),
        );
        let camera_from_board = facing(&r, params.distance_mm, shift);
        let base_from_camera = base_from_board * camera_from_board.inverse();
        let base_from_flange = base_from_camera * x.inverse();
        let Ok(q) = robot
            .chain()
            .inverse_kinematics(&base_from_flange, &q_prev, &IkParams::default())
        else {
            continue;
        };
        let joints: [f64; 6] = [q[0], q[1], q[2], q[3], q[4], q[5]];
        q_prev = joints;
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
