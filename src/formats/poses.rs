//! Robot pose files with quaternion columns, the layout of common hand-eye
//! tools: one pose per row, `x,y,z,qx,qy,qz,qw` (translation, unit
//! quaternion), optionally after an identifier column.

use std::path::Path;

use nalgebra::{Isometry3, Vector3};

use crate::Error;
use crate::recording::{PoseLayout, RobotPoseRecord, read_robot_poses_scaled};

use super::hand_eye::checked_quaternion_within;
use super::yaml::parse_error;

/// How far a file's quaternion norm may be from 1 before the row is refused
/// (a quaternion in `w, x, y, z` order or in degrees fails this); accepted
/// ones are renormalised. Dimensionless.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-3;

const QUATERNION_COLUMNS: [&str; 7] = ["x", "y", "z", "qx", "qy", "qz", "qw"];

fn split_fields(line: &str) -> Vec<&str> {
    line.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|f| !f.is_empty())
        .collect()
}

/// Parses a quaternion pose file: fields separated by commas or white space;
/// an optional header naming the columns `x, y, z, qx, qy, qz, qw` (any
/// order, other columns ignored; a first column not among them, e.g. `view`,
/// is the row identifier); without a header, seven columns in that order, or
/// eight with the identifier first. Rows without an identifier are numbered
/// from 1. Lines starting with `#` and blank lines are skipped. Translations
/// are in a unit of `unit_to_mm` mm (1000 for metres, 1 for mm); quaternions
/// must be unit to [`QUATERNION_NORM_TOLERANCE`]. `path` is only used in
/// errors.
///
/// ```
/// use weldscan::formats::parse_quaternion_poses;
/// let text = "view,x,y,z,qx,qy,qz,qw\n1,0.5,0,1.2,0,0,0.7071067811865476,0.7071067811865476\n";
/// let poses = parse_quaternion_poses(text, std::path::Path::new("poses.csv"), 1000.0)?;
/// assert_eq!(poses[0].id, 1);
/// assert!((poses[0].base_from_flange.translation.vector.x - 500.0).abs() < 1e-12);
/// # Ok::<(), weldscan::Error>(())
/// ```
pub fn parse_quaternion_poses(text: &str, path: &Path, unit_to_mm: f64) -> Result<Vec<RobotPoseRecord>, Error> {
    parse_quaternion_poses_within(text, path, unit_to_mm, QUATERNION_NORM_TOLERANCE)
}

/// [`parse_quaternion_poses`] with the quaternion-norm tolerance given (the
/// session reader holds robot files to
/// [`crate::recording::FILE_ROTATION_TOLERANCE`]).
pub(crate) fn parse_quaternion_poses_within(
    text: &str,
    path: &Path,
    unit_to_mm: f64,
    norm_tolerance: f64,
) -> Result<Vec<RobotPoseRecord>, Error> {
    if !(unit_to_mm.is_finite() && unit_to_mm > 0.0) {
        return Err(parse_error(
            path,
            0,
            format!("unit scale {unit_to_mm} mm per unit must be positive"),
        ));
    }
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'))
        .peekable();
    let (first_no, first) = *lines
        .peek()
        .ok_or_else(|| parse_error(path, 1, "no poses in the file"))?;
    let header_fields = split_fields(first);
    let has_header = header_fields.iter().any(|f| f.parse::<f64>().is_err());
    // Column of each quaternion-layout quantity, and of the identifier.
    let (cols, id_col, n_fields) = if has_header {
        lines.next();
        let names: Vec<String> = header_fields.iter().map(|f| f.to_ascii_lowercase()).collect();
        let cols: Vec<usize> = QUATERNION_COLUMNS
            .iter()
            .map(|c| {
                names
                    .iter()
                    .position(|n| n == c)
                    .ok_or_else(|| parse_error(path, first_no, format!("missing column {c}")))
            })
            .collect::<Result<_, _>>()?;
        let id_col = (!QUATERNION_COLUMNS.contains(&names[0].as_str())).then_some(0);
        (cols, id_col, names.len())
    } else {
        match header_fields.len() {
            7 => ((0..7).collect(), None, 7),
            8 => ((1..8).collect(), Some(0), 8),
            n => {
                return Err(parse_error(
                    path,
                    first_no,
                    format!("{n} fields: expected x,y,z,qx,qy,qz,qw (7) or an identifier and those (8)"),
                ));
            }
        }
    };
    let mut out = Vec::new();
    for (row, (line_no, line)) in lines.enumerate() {
        let fields = split_fields(line);
        if fields.len() != n_fields {
            return Err(parse_error(
                path,
                line_no,
                format!("{} fields, expected {n_fields}", fields.len()),
            ));
        }
        let num = |c: usize| {
            fields[c].parse::<f64>().ok().filter(|v| v.is_finite()).ok_or_else(|| {
                parse_error(
                    path,
                    line_no,
                    format!("field {} ({:?}) is not a finite number", c + 1, fields[c]),
                )
            })
        };
        let v: Vec<f64> = cols.iter().map(|&c| num(c)).collect::<Result<_, _>>()?;
        let id = match id_col {
            Some(c) => fields[c]
                .parse::<usize>()
                .map_err(|e| parse_error(path, line_no, format!("identifier {:?}: {e}", fields[c])))?,
            None => row + 1,
        };
        let rotation = checked_quaternion_within(v[3], v[4], v[5], v[6], norm_tolerance)
            .map_err(|m| parse_error(path, line_no, m))?;
        out.push(RobotPoseRecord {
            id,
            joints: None,
            base_from_flange: Isometry3::from_parts((Vector3::new(v[0], v[1], v[2]) * unit_to_mm).into(), rotation),
        });
    }
    if out.is_empty() {
        return Err(parse_error(path, first_no, "a header but no poses"));
    }
    Ok(out)
}

/// Reads a quaternion pose file from disk ([`parse_quaternion_poses`]).
pub fn read_quaternion_poses(path: &Path, unit_to_mm: f64) -> Result<Vec<RobotPoseRecord>, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_quaternion_poses(&text, path, unit_to_mm)
}

/// Reads a robot pose file in `format`, translations in a unit of
/// `unit_to_mm` mm.
pub fn read_robot_poses_as(path: &Path, format: PoseLayout, unit_to_mm: f64) -> Result<Vec<RobotPoseRecord>, Error> {
    match format {
        PoseLayout::Matrix => read_robot_poses_scaled(path, unit_to_mm),
        PoseLayout::Quaternion => read_quaternion_poses(path, unit_to_mm),
    }
}
