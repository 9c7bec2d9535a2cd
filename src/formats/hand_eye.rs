//! The hand-eye transform as YAML in the shape of a ROS
//! `geometry_msgs/Transform`: translation in metres, rotation as a unit
//! quaternion `(x, y, z, w)`.

use std::fmt::Write as _;
use std::path::Path;

use nalgebra::{Isometry3, Quaternion, UnitQuaternion, Vector3};

use crate::Error;
use crate::recording::METRES_TO_MM;

use super::poses::QUATERNION_NORM_TOLERANCE;
use super::yaml::{field, float_field, load_document, parse_error, real};

/// What a hand-eye YAML file holds.
#[derive(Debug, Clone, PartialEq)]
pub struct HandEyeYaml {
    /// The frame the transform maps into (`flange` for eye-in-hand).
    pub parent_frame: String,
    /// The frame it maps from (`camera`).
    pub child_frame: String,
    /// `parent_from_child`, translation in mm (converted from the file's
    /// metres).
    pub parent_from_child: Isometry3<f64>,
}

/// The YAML text of `parent_from_child` (mm inside, written in metres):
///
/// ```yaml
/// # weldscan hand-eye: flange_from_camera ...
/// parent_frame: flange
/// child_frame: camera
/// translation:   # metres
///   x: 0.012
///   ...
/// rotation:      # unit quaternion x, y, z, w
///   x: 0.0
///   ...
///   w: 1.0
/// ```
///
/// Values in Rust's shortest round-trip form; reading back gives the
/// transform to ~1e-12 mm (the m ↔ mm scaling rounds once each way).
///
/// ```
/// use nalgebra::{Isometry3, Vector3};
/// use weldscan::formats::{hand_eye_from_yaml, hand_eye_to_yaml};
/// let x = Isometry3::new(Vector3::new(12.5, -3.0, 150.0), Vector3::new(0.1, -0.2, 0.3));
/// let text = hand_eye_to_yaml(&x, "flange", "camera");
/// let back = hand_eye_from_yaml(&text, std::path::Path::new("mem.yaml"))?;
/// assert!((back.parent_from_child.to_homogeneous() - x.to_homogeneous()).abs().max() < 1e-9);
/// assert_eq!(back.child_frame, "camera");
/// # Ok::<(), weldscan::Error>(())
/// ```
pub fn hand_eye_to_yaml(parent_from_child: &Isometry3<f64>, parent_frame: &str, child_frame: &str) -> String {
    let t = parent_from_child.translation.vector / METRES_TO_MM;
    let q = parent_from_child.rotation.coords; // (x, y, z, w)
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# weldscan hand-eye: {parent_frame}_from_{child_frame} maps points in the {child_frame} frame into the {parent_frame} frame"
    );
    let _ = writeln!(s, "parent_frame: {parent_frame}\nchild_frame: {child_frame}");
    let _ = writeln!(
        s,
        "translation:  # metres\n  x: {}\n  y: {}\n  z: {}",
        real(t.x),
        real(t.y),
        real(t.z)
    );
    let _ = writeln!(
        s,
        "rotation:  # unit quaternion (x, y, z, w)\n  x: {}\n  y: {}\n  z: {}\n  w: {}",
        real(q.x),
        real(q.y),
        real(q.z),
        real(q.w)
    );
    s
}

/// A unit quaternion from file components, refusing ones whose norm is off
/// 1 by more than [`QUATERNION_NORM_TOLERANCE`] (a sign of another order or
/// unit); renormalised.
pub(crate) fn checked_quaternion(x: f64, y: f64, z: f64, w: f64) -> Result<UnitQuaternion<f64>, String> {
    checked_quaternion_within(x, y, z, w, QUATERNION_NORM_TOLERANCE)
}

/// [`checked_quaternion`] with the norm tolerance given.
pub(crate) fn checked_quaternion_within(
    x: f64,
    y: f64,
    z: f64,
    w: f64,
    norm_tolerance: f64,
) -> Result<UnitQuaternion<f64>, String> {
    let q = Quaternion::new(w, x, y, z);
    let n = q.norm();
    if !n.is_finite() || (n - 1.0).abs() > norm_tolerance {
        return Err(format!(
            "quaternion ({x}, {y}, {z}, {w}): quaternion norm {n}, expected 1"
        ));
    }
    Ok(UnitQuaternion::from_quaternion(q))
}

/// Reads a hand-eye YAML file: weldscan's layout ([`hand_eye_to_yaml`];
/// `translation` and `rotation` blocks), or easy_handeye's
/// (`transformation: {x, y, z, qx, qy, qz, qw}`, metres). Missing frame names
/// read as `flange` and `camera`. `path` is only used in errors.
pub fn hand_eye_from_yaml(text: &str, path: &Path) -> Result<HandEyeYaml, Error> {
    let doc = load_document(text, path)?;
    let name = |key: &str, default: &str| doc[key].as_str().unwrap_or(default).to_string();
    let (t, q) = if doc["transformation"].is_badvalue() {
        let t = field(&doc, "translation", path)?;
        let r = field(&doc, "rotation", path)?;
        let v = |m, k| float_field(m, k, path);
        (
            [v(t, "x")?, v(t, "y")?, v(t, "z")?],
            [v(r, "x")?, v(r, "y")?, v(r, "z")?, v(r, "w")?],
        )
    } else {
        let m = field(&doc, "transformation", path)?;
        let v = |k| float_field(m, k, path);
        ([v("x")?, v("y")?, v("z")?], [v("qx")?, v("qy")?, v("qz")?, v("qw")?])
    };
    let rotation = checked_quaternion(q[0], q[1], q[2], q[3]).map_err(|m| parse_error(path, 0, m))?;
    let translation = Vector3::new(t[0], t[1], t[2]) * METRES_TO_MM;
    Ok(HandEyeYaml {
        parent_frame: name("parent_frame", "flange"),
        child_frame: name("child_frame", "camera"),
        parent_from_child: Isometry3::from_parts(translation.into(), rotation),
    })
}

/// Reads a hand-eye YAML file from disk ([`hand_eye_from_yaml`]).
pub fn load_hand_eye_yaml(path: &Path) -> Result<HandEyeYaml, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    hand_eye_from_yaml(&text, path)
}
