//! The virtual sensor: camera, laser and hand-eye mounting.

use nalgebra::{Isometry3, Matrix3, Point3, Vector3};
use weldscan_camera::{Camera, Distortion, Intrinsics};
use weldscan_geometry::Plane;
use weldscan_kinematics::pose_from_parts;

use crate::SimError;

/// A laser-triangulation sensor on a robot flange.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rig {
    /// The camera.
    pub camera: Camera,
    /// The laser plane in the camera frame.
    pub laser_plane: Plane,
    /// The laser's emitter (a point of the plane) in the camera frame.
    pub laser_origin: Point3<f64>,
    /// The sensor's mounting on the flange.
    pub flange_from_camera: Isometry3<f64>,
}

impl Rig {
    /// A rig like the 2019 one: its camera calibration, its calibrated laser
    /// plane (crossing the optical axis 678 mm out, 23.6° to it), the emitter
    /// 300 mm from the camera, and the 2019 `flange_from_camera`.
    pub fn rig_2019() -> Self {
        let camera = Camera::new(
            Intrinsics {
                fx: 3026.2,
                fy: 3029.4,
                cx: 1038.3,
                cy: 570.5,
                skew: 0.0,
            },
            Distortion {
                k1: -0.0467,
                k2: 0.387,
                ..Default::default()
            },
            (2048, 1088),
        )
        .unwrap_or_else(|_| unreachable!("the 2019 intrinsics are valid"));
        let normal = Vector3::new(0.0069, 0.9162, 0.4006).normalize();
        let laser_plane = Plane {
            normal: nalgebra::Unit::new_unchecked(normal),
            distance: 271.6,
        };
        let laser_origin = laser_plane.project(&Point3::new(0.0, -300.0, 0.0));
        let r = Matrix3::new(
            -0.002155, -0.003825, 0.99999, -0.000247, -0.999993, -0.003825, 0.999998, -0.000256, 0.002154,
        );
        let flange_from_camera = pose_from_parts(&r, &Vector3::new(63.486, 134.772, 107.075), 1e-4)
            .unwrap_or_else(|_| unreachable!("the 2019 hand-eye rotation is orthonormal to 1e-5"));
        Self {
            camera,
            laser_plane,
            laser_origin,
            flange_from_camera,
        }
    }

    /// Checks that the camera image has no zero side (and none beyond
    /// `weldscan_camera::MAX_IMAGE_SIDE`), the camera centre is off the laser
    /// plane and the emitter on it.
    pub fn validate(&self) -> Result<(), SimError> {
        // An image with a zero side (or one too large to tabulate) cannot be
        // rendered.
        self.camera.pixel_count()?;
        if self.laser_plane.distance.abs() < 1.0 {
            return Err(SimError::DegenerateRig {
                reason: "the laser plane passes through the camera centre",
            });
        }
        if self.laser_plane.signed_distance(&self.laser_origin).abs() > 1e-6 {
            return Err(SimError::DegenerateRig {
                reason: "the laser origin is not on the laser plane",
            });
        }
        Ok(())
    }
}
