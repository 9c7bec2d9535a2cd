//! Camera files in OpenCV FileStorage YAML and ROS `camera_info` YAML.

use std::fmt::Write as _;
use std::path::Path;

use crate::Error;
use crate::calibration_file::{CAMERA_FORMAT, CAMERA_VERSION, CameraFile};

use super::yaml::{float_field, load_document, matrix_field, parse_error, real, usize_field};

/// The ROS `camera_name` written by [`to_ros_yaml`].
pub const ROS_CAMERA_NAME: &str = "weldscan_camera";

/// `data: [ a, b, ... ]` of a matrix, one line.
fn data_list(values: &[f64]) -> String {
    let items: Vec<String> = values.iter().map(|&v| real(v)).collect();
    format!("[ {} ]", items.join(", "))
}

fn k_row_major(file: &CameraFile) -> [f64; 9] {
    [file.fx, file.skew, file.cx, 0.0, file.fy, file.cy, 0.0, 0.0, 1.0]
}

/// The camera as OpenCV FileStorage YAML, in the layout `cv::FileStorage`
/// and OpenCV's calibration sample write: the `%YAML:1.0` header,
/// `image_width`, `image_height`, `camera_matrix` and
/// `distortion_coefficients` (1 × 5: k1, k2, p1, p2, k3) as
/// `!!opencv-matrix` with `dt: d`, and `avg_reprojection_error` when known.
/// Values are written in Rust's shortest round-trip form, so reading gives
/// back the same `f64`s.
///
/// ```
/// use weldscan::calibration_file::CameraFile;
/// use weldscan::formats::{parse_camera, to_opencv_yaml};
/// let cam = weldscan::camera::Camera::new(
///     weldscan::camera::Intrinsics { fx: 500.0, fy: 501.0, cx: 319.5, cy: 239.5, skew: 0.0 },
///     weldscan::camera::Distortion { k1: -0.1, ..Default::default() },
///     (640, 480),
/// )?;
/// let file = CameraFile::from_camera(&cam, Some(0.2));
/// let text = to_opencv_yaml(&file);
/// assert!(text.starts_with("%YAML:1.0\n---\n"));
/// let back = parse_camera(&text, std::path::Path::new("mem.yml"))?;
/// assert_eq!(back, file);
/// # Ok::<(), weldscan::Error>(())
/// ```
pub fn to_opencv_yaml(file: &CameraFile) -> String {
    let mut s = String::from("%YAML:1.0\n---\n");
    let _ = writeln!(s, "image_width: {}", file.image_size[0]);
    let _ = writeln!(s, "image_height: {}", file.image_size[1]);
    let _ = writeln!(
        s,
        "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: {}",
        data_list(&k_row_major(file))
    );
    let _ = writeln!(
        s,
        "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: {}",
        data_list(&file.distortion)
    );
    if let Some(e) = file.mean_reprojection_error_px {
        let _ = writeln!(s, "avg_reprojection_error: {}", real(e));
    }
    s
}

/// The camera as a ROS `camera_info` YAML file (the layout of
/// `camera_calibration_parsers`): `image_width`, `image_height`,
/// `camera_name` ([`ROS_CAMERA_NAME`]), `camera_matrix`, `distortion_model:
/// plumb_bob`, `distortion_coefficients` (k1, k2, p1, p2, k3),
/// `rectification_matrix` (identity: a monocular camera) and
/// `projection_matrix` (`[K | 0]`). Pixels are 0-based in ROS as here.
pub fn to_ros_yaml(file: &CameraFile) -> String {
    let k = k_row_major(file);
    let p = [k[0], k[1], k[2], 0.0, k[3], k[4], k[5], 0.0, k[6], k[7], k[8], 0.0];
    let identity = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    let mut s = String::new();
    let _ = writeln!(s, "image_width: {}", file.image_size[0]);
    let _ = writeln!(s, "image_height: {}", file.image_size[1]);
    let _ = writeln!(s, "camera_name: {ROS_CAMERA_NAME}");
    let matrix = |s: &mut String, name: &str, rows: usize, cols: usize, data: &[f64]| {
        let _ = writeln!(
            s,
            "{name}:\n  rows: {rows}\n  cols: {cols}\n  data: {}",
            data_list(data)
        );
    };
    matrix(&mut s, "camera_matrix", 3, 3, &k);
    let _ = writeln!(s, "distortion_model: plumb_bob");
    matrix(&mut s, "distortion_coefficients", 1, 5, &file.distortion);
    matrix(&mut s, "rectification_matrix", 3, 3, &identity);
    matrix(&mut s, "projection_matrix", 3, 4, &p);
    s
}

/// Reads an OpenCV FileStorage or ROS `camera_info` YAML camera (both keep
/// `image_width`, `image_height`, `camera_matrix` and
/// `distortion_coefficients` as `{rows, cols, data}`). The distortion may
/// hold 4, 5 or more coefficients (OpenCV's order); coefficients beyond k3
/// (rational and thin-prism models) must be zero, since weldscan's lens model
/// stops at k3. A ROS `distortion_model` other than `plumb_bob` is refused
/// unless those extra terms are zero. `path` is only used in errors.
pub(crate) fn parse_yaml_camera(text: &str, path: &Path) -> Result<CameraFile, Error> {
    let doc = load_document(text, path)?;
    if doc.as_hash().is_none() {
        return Err(parse_error(
            path,
            1,
            "not a camera file: neither weldscan JSON (opening with `{`) nor OpenCV or ROS YAML \
             (a mapping with image_width, image_height, camera_matrix, …)",
        ));
    }
    let width = usize_field(&doc, "image_width", path)?;
    let height = usize_field(&doc, "image_height", path)?;
    let (rows, cols, k) = matrix_field(&doc, "camera_matrix", path)?;
    if (rows, cols) != (3, 3) {
        return Err(parse_error(
            path,
            0,
            format!("camera_matrix is {rows}x{cols}, expected 3x3"),
        ));
    }
    let tol = 1e-12;
    if k[3].abs() > tol || k[6].abs() > tol || k[7].abs() > tol || (k[8] - 1.0).abs() > tol {
        return Err(parse_error(
            path,
            0,
            format!(
                "camera_matrix last row / k21 must be 0 0 1 and 0, found [{}, {}, {}], {}",
                k[6], k[7], k[8], k[3]
            ),
        ));
    }
    let (rows, cols, d) = matrix_field(&doc, "distortion_coefficients", path)?;
    if rows != 1 && cols != 1 {
        return Err(parse_error(
            path,
            0,
            format!("distortion_coefficients is {rows}x{cols}, expected a vector"),
        ));
    }
    if d.len() < 4 {
        return Err(parse_error(
            path,
            0,
            format!("{} distortion coefficients, expected at least 4", d.len()),
        ));
    }
    if let Some(extra) = d.iter().skip(5).find(|v| **v != 0.0) {
        return Err(parse_error(
            path,
            0,
            format!("distortion coefficient {extra} beyond k3: weldscan's lens model is k1, k2, p1, p2, k3"),
        ));
    }
    if let Some(model) = doc["distortion_model"].as_str()
        && model != "plumb_bob"
        && d.len() <= 5
    {
        return Err(parse_error(
            path,
            0,
            format!("distortion_model {model:?}: only plumb_bob is read"),
        ));
    }
    let mean = match &doc["avg_reprojection_error"] {
        v if v.is_badvalue() => None,
        _ => Some(float_field(&doc, "avg_reprojection_error", path)?),
    };
    Ok(CameraFile {
        format: CAMERA_FORMAT.into(),
        version: CAMERA_VERSION,
        image_size: [width, height],
        fx: k[0],
        fy: k[4],
        cx: k[2],
        cy: k[5],
        skew: k[1],
        distortion: [d[0], d[1], d[2], d[3], d.get(4).copied().unwrap_or(0.0)],
        mean_reprojection_error_px: mean,
    })
}
