//! # weldscan-sim
//!
//! A seeded, deterministic virtual laser-triangulation rig with exact
//! ground truth: workpiece meshes (STL or parametric weld joints on a
//! table), a camera with lens distortion, a laser plane fixed to it, the
//! hand-eye mounting, rendered stripe images (ray-cast occlusion from both
//! the camera and the emitter) and rendered checkerboard images.
//!
//! World frame = robot base, mm, rad; `world_from_camera` places the
//! sensor; the rig's laser plane is in the camera frame.
//!
//! ## Example
//!
//! ```
//! use nalgebra::{Isometry3, Vector3};
//! use weldscan_sim::*;
//! let (mut mesh, truth) = build_joint(&JointSpec::v_groove())?;
//! mesh.append(&table(400.0)?);
//! let scene = Scene::new(mesh)?;
//! let rig = Rig::rig_2019();
//! // camera 560 mm above the groove looking straight down, image x across the groove
//! let world_from_camera = look_down(&rig, 560.0);
//! let img = render_stripe(&scene, &rig, &world_from_camera, &StripeParams::default())?;
//! let seen = img.truth.iter().flatten().count();
//! assert!(seen > 1000);
//! assert!((truth.top_width - 30.0).abs() < 1e-12);
//! # Ok::<(), SimError>(())
//! ```

mod board;
mod dataset;
mod error;
pub mod iso;
mod joints;
mod mesh;
mod polygon;
mod rig;
mod scene;
mod stripe;
mod workpiece;

pub use board::{
    BoardImage, BoardParams, BoardTarget, Decoy, MAX_BLUR_PX, MAX_SUPERSAMPLE, ray_table, render_board, render_decoy,
};
pub use dataset::{
    CalibrationPoses, CalibrationSession, CalibrationView, REFERENCE_JOINTS, ScanSession, ScanSnap, SessionParams,
    ViewSpread, WorkpieceScan, calibration_poses, calibration_session, scan_session, scan_workpiece,
};
pub use error::SimError;
pub use iso::{IsoClass, IsoJoint, JointRanges, JointSection, Support};
pub use joints::{GrooveTruth, JointKind, JointSpec, build_joint, table};
pub use mesh::{Hit, Scene};
pub use polygon::Polygon;
pub use rig::Rig;
pub use scene::{SceneParams, random_workpiece, scene_view};
pub use stripe::{
    ColumnTruth, DETECTION_SIGMAS, StripeImage, StripeParams, render_stripe, stripe_extraction, stripe_extraction_for,
};
pub use weldscan_mesh::Mesh;
pub use workpiece::{Bead, Deposit, DepositionParams, SLIVER_MM2, SeamPath, SectionTruth, Workpiece};

use nalgebra::{Isometry3, Matrix3, Translation3, Vector3};

/// A camera pose looking straight down (camera z = world −z, camera x =
/// world x, so image rows run along world y) with the camera centre
/// `height_mm` above the plane z = 0, placed so that the laser line on that
/// plane passes through the world origin at the image's centre column: a
/// groove along world y is crossed by the stripe.
pub fn look_down(rig: &Rig, height_mm: f64) -> Isometry3<f64> {
    // Camera axes in the world: x → +x, y → −y, z → −z (a right-handed frame).
    let r = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
    let rot = weldscan_kinematics::quaternion_from_rotation(&nalgebra::Rotation3::from_matrix_unchecked(r));
    // Where does the laser plane meet the camera-frame plane z = height
    // along the image centre column (x = 0)? n·(0, y, h) = d.
    let n = rig.laser_plane.normal;
    let y = if n.y.abs() > 1e-9 {
        (rig.laser_plane.distance - n.z * height_mm) / n.y
    } else {
        0.0
    };
    // That camera-frame point must be the world origin.
    let p_cam = Vector3::new(0.0, y, height_mm);
    let t = -(r * p_cam);
    Isometry3::from_parts(Translation3::from(t), rot)
}
