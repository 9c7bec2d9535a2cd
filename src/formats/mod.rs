//! Files other tools read and write: camera files as OpenCV FileStorage
//! YAML and ROS `camera_info` YAML beside weldscan's JSON, the hand-eye
//! transform as ROS-style YAML (metres, quaternion x, y, z, w), and robot
//! pose files with quaternion columns `x,y,z,qx,qy,qz,qw`.
//!
//! Every camera reader detects the format by content ([`CameraFormat::detect`]),
//! so any `--camera` input may be any of the three; a writer picks the
//! format from the file extension ([`CameraFormat::from_path`]) unless one is
//! given.
//!
//! Units at this boundary: pixels (0-based, as OpenCV and ROS) for cameras;
//! the hand-eye YAML and quaternion pose files hold metres by default
//! (converted to mm once, here), quaternions are unit and `(x, y, z, w)`.
//!
//! ```
//! use weldscan::formats::CameraFormat;
//! assert_eq!(CameraFormat::from_path(std::path::Path::new("cam.yml")), Some(CameraFormat::OpenCv));
//! assert_eq!("ros".parse::<CameraFormat>(), Ok(CameraFormat::Ros));
//! assert_eq!(CameraFormat::detect("%YAML:1.0\n---\nimage_width: 640\n"), CameraFormat::OpenCv);
//! ```

mod camera_yaml;
mod hand_eye;
pub(crate) mod poses;
#[cfg(feature = "report")]
pub mod report;
mod yaml;

use std::fmt;
use std::path::Path;
use std::str::FromStr;

pub use camera_yaml::{ROS_CAMERA_NAME, to_opencv_yaml, to_ros_yaml};
pub use hand_eye::{HandEyeYaml, hand_eye_from_yaml, hand_eye_to_yaml, load_hand_eye_yaml};
pub use poses::{QUATERNION_NORM_TOLERANCE, parse_quaternion_poses, read_quaternion_poses, read_robot_poses_as};

use crate::Error;
use crate::calibration_file::{CameraFile, parse_versioned};

/// A camera file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CameraFormat {
    /// weldscan's versioned JSON ([`CameraFile`]).
    Json,
    /// OpenCV FileStorage YAML ([`to_opencv_yaml`]).
    OpenCv,
    /// ROS `camera_info` YAML, plumb_bob ([`to_ros_yaml`]).
    Ros,
}

impl CameraFormat {
    /// All formats, in `--format` help order.
    pub const ALL: [CameraFormat; 3] = [CameraFormat::Json, CameraFormat::OpenCv, CameraFormat::Ros];

    /// The `--format` name: `json`, `opencv` or `ros`.
    pub fn key(self) -> &'static str {
        match self {
            CameraFormat::Json => "json",
            CameraFormat::OpenCv => "opencv",
            CameraFormat::Ros => "ros",
        }
    }

    /// The format an output path asks for by its extension: `.json` JSON,
    /// `.yml` and `.yaml` OpenCV FileStorage (what `cv::FileStorage` and the
    /// OpenCV calibration sample read; ROS files need `--format ros`); any
    /// other extension `None`.
    pub fn from_path(path: &Path) -> Option<Self> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "json" => Some(CameraFormat::Json),
            "yml" | "yaml" => Some(CameraFormat::OpenCv),
            _ => None,
        }
    }

    /// The format of a file's text: JSON when it opens with `{`; ROS when a
    /// top-level `distortion_model`, `camera_name` or `projection_matrix`
    /// key is present; otherwise OpenCV FileStorage YAML (which the YAML
    /// reader then checks).
    pub fn detect(text: &str) -> Self {
        if text.trim_start().starts_with('{') {
            return CameraFormat::Json;
        }
        let ros_key = text.lines().any(|l| {
            ["distortion_model:", "camera_name:", "projection_matrix:"]
                .iter()
                .any(|k| l.starts_with(k))
        });
        if ros_key {
            CameraFormat::Ros
        } else {
            CameraFormat::OpenCv
        }
    }
}

impl fmt::Display for CameraFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.key())
    }
}

/// A `--format` value that is none of `json`, `opencv`, `ros`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown camera format {given:?}: json, opencv or ros")]
pub struct UnknownFormat {
    /// What was given.
    pub given: String,
}

impl FromStr for CameraFormat {
    type Err = UnknownFormat;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        CameraFormat::ALL
            .into_iter()
            .find(|f| f.key() == s)
            .ok_or_else(|| UnknownFormat { given: s.to_string() })
    }
}

/// Reads a camera file of any of the three formats, detected by content
/// ([`CameraFormat::detect`]); `path` is only used in errors.
pub fn parse_camera(text: &str, path: &Path) -> Result<CameraFile, Error> {
    match CameraFormat::detect(text) {
        CameraFormat::Json => parse_versioned(text, path),
        CameraFormat::OpenCv | CameraFormat::Ros => camera_yaml::parse_yaml_camera(text, path),
    }
}

/// The text of a camera file in `format`.
pub fn camera_to_string(file: &CameraFile, format: CameraFormat) -> Result<String, Error> {
    match format {
        CameraFormat::Json => {
            serde_json::to_string_pretty(file).map_err(|e| yaml::parse_error(Path::new("-"), 0, e.to_string()))
        }
        CameraFormat::OpenCv => Ok(to_opencv_yaml(file)),
        CameraFormat::Ros => Ok(to_ros_yaml(file)),
    }
}

/// The format to write `path` in: `format` when given, else the one its
/// extension names ([`CameraFormat::from_path`]), else JSON.
pub fn output_format(path: &Path, format: Option<CameraFormat>) -> CameraFormat {
    format
        .or_else(|| CameraFormat::from_path(path))
        .unwrap_or(CameraFormat::Json)
}
