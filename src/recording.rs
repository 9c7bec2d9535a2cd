//! Readers for recorded robot data in the layout of the kr16-vgroove-2019
//! data set: CSV files with a header row, one pose per row, the top three
//! rows of a 4 × 4 flange pose as `r11,r12,r13,tx,r21,…,tz` and optionally
//! joint values `q1…q6` (rad).
//!
//! Translations in these files are in **metres**; the readers convert them
//! to millimetres, once, here ([`METRES_TO_MM`]).

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Vector3};
use weldscan_kinematics::{ROTATION_TOLERANCE, pose_from_parts};

use crate::Error;

/// Millimetres per metre.
pub const METRES_TO_MM: f64 = 1000.0;

/// One recorded robot pose.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotPoseRecord {
    /// The row's identifier (`view` or `snap` column), as in the file (1-based).
    pub id: usize,
    /// Joint values A1…A6 (rad), when the file has `q1…q6`.
    pub joints: Option<[f64; 6]>,
    /// The recorded flange pose, translation converted to mm.
    pub base_from_flange: Isometry3<f64>,
}

/// Reads a pose CSV file (see the module docs). The identifier column is
/// the first column (`view` or `snap`).
///
/// Errors: unreadable file, missing columns, unparsable numbers, rotation
/// blocks that are not rotations.
pub fn read_robot_poses(path: &Path) -> Result<Vec<RobotPoseRecord>, Error> {
    read_robot_poses_scaled(path, METRES_TO_MM)
}

fn parse_error(path: &Path, line: usize, message: String) -> Error {
    Error::Parse {
        path: PathBuf::from(path),
        line,
        message,
    }
}

/// Parses the text of a pose CSV file with translations in metres; `path`
/// is only used in errors.
pub fn parse_robot_poses(text: &str, path: &Path) -> Result<Vec<RobotPoseRecord>, Error> {
    parse_robot_poses_scaled(text, path, METRES_TO_MM)
}

/// Reads a pose CSV file whose translations are in a unit with
/// `unit_to_mm` millimetres per unit (1000 for metres, 1 for mm).
pub fn read_robot_poses_scaled(path: &Path, unit_to_mm: f64) -> Result<Vec<RobotPoseRecord>, Error> {
    parse_robot_poses_scaled(&read_text(path)?, path, unit_to_mm)
}

/// [`parse_robot_poses`] for translations with `unit_to_mm` mm per unit.
pub fn parse_robot_poses_scaled(text: &str, path: &Path, unit_to_mm: f64) -> Result<Vec<RobotPoseRecord>, Error> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or_else(|| parse_error(path, 1, "empty file".into()))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let col = |name: &str| names.iter().position(|n| *n == name);
    let need = |name: &str| col(name).ok_or_else(|| parse_error(path, 1, format!("missing column {name}")));
    let rot_cols: Vec<usize> = ["r11", "r12", "r13", "r21", "r22", "r23", "r31", "r32", "r33"]
        .iter()
        .map(|n| need(n))
        .collect::<Result<_, _>>()?;
    let t_cols = [need("tx")?, need("ty")?, need("tz")?];
    let q_cols: Option<Vec<usize>> = (1..=6).map(|i| col(&format!("q{i}"))).collect();
    let mut out = Vec::new();
    for (i, line) in lines {
        let line_no = i + 1;
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(parse_error(
                path,
                line_no,
                format!("{} fields, header has {}", fields.len(), names.len()),
            ));
        }
        let num = |c: usize| {
            fields[c]
                .parse::<f64>()
                .map_err(|e| parse_error(path, line_no, format!("column {}: {e}", names[c])))
        };
        let id = fields[0]
            .parse::<usize>()
            .map_err(|e| parse_error(path, line_no, format!("identifier: {e}")))?;
        let mut r = Matrix3::zeros();
        for (k, &c) in rot_cols.iter().enumerate() {
            r[(k / 3, k % 3)] = num(c)?;
        }
        let t = Vector3::new(num(t_cols[0])?, num(t_cols[1])?, num(t_cols[2])?) * unit_to_mm;
        let base_from_flange =
            pose_from_parts(&r, &t, ROTATION_TOLERANCE).map_err(|e| parse_error(path, line_no, e.to_string()))?;
        let joints = match &q_cols {
            Some(cols) => {
                let mut q = [0.0; 6];
                for (k, &c) in cols.iter().enumerate() {
                    q[k] = num(c)?;
                }
                Some(q)
            }
            None => None,
        };
        out.push(RobotPoseRecord {
            id,
            joints,
            base_from_flange,
        });
    }
    Ok(out)
}

/// The MATLAB camera calibration recorded with kr16-vgroove-2019
/// (`matlab_reference.json`), converted to 0-based pixels. The recording's
/// scan profiles were triangulated with it: projecting them with this model
/// gives back the camera's own stripe pixels (whole columns, rows in 1/64 px,
/// as the camera reported them: 2019 passed the raw values to MATLAB).
pub fn matlab_camera_2019() -> Result<weldscan_camera::Camera, Error> {
    use weldscan_camera::{Camera, Distortion, Intrinsics};
    // 2019 used the camera's raw (u, v) as MATLAB coordinates, so the MATLAB
    // principal point is used as recorded (not shifted by one) to recover them.
    Ok(Camera::new(
        Intrinsics {
            fx: 3026.4,
            fy: 3029.8,
            cx: 1039.8,
            cy: 570.45,
            skew: 0.0,
        },
        Distortion {
            k1: -0.04676,
            k2: 0.37044,
            ..Default::default()
        },
        (2048, 1088),
    )?)
}

/// Reads `path` whole; an I/O failure names the file.
fn read_text(path: &Path) -> Result<String, Error> {
    std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// The rows of a numeric CSV file with a header line, `N` fields per row
/// (`layout` names them in errors); blank lines are skipped.
fn numeric_rows<const N: usize>(path: &Path, layout: &str) -> Result<Vec<[f64; N]>, Error> {
    let text = read_text(path)?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let v: Vec<f64> = line
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| parse_error(path, i + 1, e.to_string()))?;
        let row: [f64; N] = v[..]
            .try_into()
            .map_err(|_| parse_error(path, i + 1, format!("{} fields, expected {layout}", v.len())))?;
        out.push(row);
    }
    Ok(out)
}

/// Reads a profile CSV of camera-frame points `x,y,z` (mm) and returns the
/// pixels `camera` projects them to (points it cannot project are skipped).
pub fn read_profile_pixels(path: &Path, camera: &weldscan_camera::Camera) -> Result<Vec<nalgebra::Point2<f64>>, Error> {
    Ok(numeric_rows::<3>(path, "x,y,z")?
        .into_iter()
        .filter_map(|[x, y, z]| camera.project(&nalgebra::Point3::new(x, y, z)).ok())
        .collect())
}

/// Reads a stripe profile CSV in the layout of the recording's
/// `calibration/laser/NN.csv`: a header, then `u,v` per image column with
/// `v = 0` for "no stripe". Returns the `(u, v)` of the columns with a
/// stripe, rows as recorded.
pub fn read_stripe_csv(path: &Path) -> Result<Vec<nalgebra::Point2<f64>>, Error> {
    Ok(numeric_rows::<2>(path, "u,v")?
        .into_iter()
        .filter(|[_, v]| *v != 0.0)
        .map(|[u, v]| nalgebra::Point2::new(u, v))
        .collect())
}

/// The PNG and JPEG files of `dir` (extension `png`, `jpg` or `jpeg`, any
/// case), sorted by path: the order the examples pair images with robot
/// poses and stripe files in.
///
/// Errors: [`Error::Io`] when `dir` cannot be read, [`Error::NoImages`]
/// when it holds no image.
pub fn list_images(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let entries = std::fs::read_dir(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| matches!(e.to_ascii_lowercase().as_str(), "png" | "jpg" | "jpeg"))
        })
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(Error::NoImages { dir: dir.to_path_buf() });
    }
    Ok(files)
}
