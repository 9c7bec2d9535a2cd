//! Readers for recorded robot data in the layout of the kr16-vgroove-2019
//! data set: CSV files with a header row, one pose per row, the top three
//! rows of a 4 × 4 flange pose as `r11,r12,r13,tx,r21,…,tz` and optionally
//! joint values `q1…q6` (rad).
//!
//! Translations in these files are in **metres**; the readers convert them
//! to millimetres, once, here ([`METRES_TO_MM`]). [`read_pose_file`] reads
//! the other units and layouts a session manifest can declare
//! ([`LengthUnit`], [`PoseLayout`]); [`numbered_files`] pairs files by the
//! number in their stem.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use weldscan_kinematics::pose_from_parts;

use crate::Error;

/// Millimetres per metre.
pub const METRES_TO_MM: f64 = 1000.0;

/// Largest element of `|RᵀR − I|` (and `|det R − 1|`) accepted for a
/// rotation block read from a file; the block is then replaced by the
/// nearest exact rotation. Files printed with 6 decimals round each element
/// by up to 5e-7, which moves `RᵀR − I` by up to about 3e-6 (1.2e-6 is
/// typical): 1e-5 accepts them and still rejects any matrix that is not a
/// rotation (a 0.1 % scale error gives 2e-3).
pub const FILE_ROTATION_TOLERANCE: f64 = 1e-5;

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

/// The length unit of the translations in a pose file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum LengthUnit {
    /// Metres (the recording's unit).
    #[default]
    #[serde(rename = "m")]
    Metres,
    /// Millimetres.
    #[serde(rename = "mm")]
    Millimetres,
}

impl LengthUnit {
    /// Millimetres per unit.
    pub fn to_mm(self) -> f64 {
        match self {
            Self::Metres => METRES_TO_MM,
            Self::Millimetres => 1.0,
        }
    }

    /// The unit's name as in files and flags (`m`, `mm`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Metres => "m",
            Self::Millimetres => "mm",
        }
    }
}

impl std::str::FromStr for LengthUnit {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "m" => Ok(Self::Metres),
            "mm" => Ok(Self::Millimetres),
            other => Err(format!("unknown length unit {other:?} (m or mm)")),
        }
    }
}

/// The columns of a pose file (after the identifier column; columns are
/// found by their header names, any order): the session manifest's
/// `layout` (`"matrix"`, `"x,y,z,qx,qy,qz,qw"`) and the examples'
/// `--pose-layout` / `--robot-format` (`matrix`, `quaternion`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum PoseLayout {
    /// `r11,r12,r13,tx,r21,…,tz` (the recording's: the top three rows of
    /// the 4 × 4 matrix), optionally `q1…q6`.
    #[default]
    #[serde(rename = "matrix")]
    Matrix,
    /// `x,y,z,qx,qy,qz,qw`: translation and unit quaternion.
    #[serde(rename = "x,y,z,qx,qy,qz,qw")]
    Quaternion,
}

impl PoseLayout {
    /// The flag name: `matrix` or `quaternion`.
    pub fn key(self) -> &'static str {
        match self {
            Self::Matrix => "matrix",
            Self::Quaternion => "quaternion",
        }
    }
}

impl std::fmt::Display for PoseLayout {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

impl std::str::FromStr for PoseLayout {
    type Err = String;
    /// The flag names `matrix` or `quaternion`.
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "matrix" => Ok(Self::Matrix),
            "quaternion" => Ok(Self::Quaternion),
            other => Err(format!("unknown pose layout {other:?}: matrix or quaternion")),
        }
    }
}

/// Reads a pose file of either [`PoseLayout`] with translations in `unit`.
///
/// ```
/// use weldscan::recording::{LengthUnit, PoseLayout, parse_pose_file};
/// let text = "snap,x,y,z,qx,qy,qz,qw\n1,10,20,30,0,0,0,1\n";
/// let poses = parse_pose_file(text, std::path::Path::new("mem"), LengthUnit::Millimetres, PoseLayout::Quaternion)?;
/// assert_eq!(poses[0].base_from_flange.translation.vector.z, 30.0);
/// # Ok::<(), weldscan::Error>(())
/// ```
pub fn parse_pose_file(
    text: &str,
    path: &Path,
    unit: LengthUnit,
    layout: PoseLayout,
) -> Result<Vec<RobotPoseRecord>, Error> {
    match layout {
        PoseLayout::Matrix => parse_robot_poses_scaled(text, path, unit.to_mm()),
        PoseLayout::Quaternion => {
            crate::formats::poses::parse_quaternion_poses_within(text, path, unit.to_mm(), FILE_ROTATION_TOLERANCE)
        }
    }
}

/// [`parse_pose_file`] on a file.
pub fn read_pose_file(path: &Path, unit: LengthUnit, layout: PoseLayout) -> Result<Vec<RobotPoseRecord>, Error> {
    parse_pose_file(&read_text(path)?, path, unit, layout)
}

/// The number in a file stem: its last run of ASCII digits (`01` → 1,
/// `img10` → 10, `view_3_left` → 3); `None` without digits.
pub fn stem_number(path: &Path) -> Option<usize> {
    let stem = path.file_stem()?.to_str()?;
    let end = stem.rfind(|c: char| c.is_ascii_digit())? + 1;
    let start = stem[..end].rfind(|c: char| !c.is_ascii_digit()).map_or(0, |i| i + 1);
    stem[start..end].parse().ok()
}

/// The files of `dir` whose extension is one of `extensions` (any case),
/// keyed by the number in their stem ([`stem_number`]): the pairing of
/// images, stripe files and pose rows (never sort order: `img10` sorts
/// before `img2`).
///
/// Errors: [`Error::Io`] when `dir` cannot be read, [`Error::Unnumbered`]
/// for a matching file without a number, [`Error::DuplicateNumber`] when
/// two files carry the same number, [`Error::NoFiles`] when none matches.
pub fn numbered_files(dir: &Path, extensions: &[&str]) -> Result<BTreeMap<usize, PathBuf>, Error> {
    let entries = std::fs::read_dir(dir).map_err(|source| Error::Io {
        path: dir.to_path_buf(),
        source,
    })?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| extensions.iter().any(|x| x.eq_ignore_ascii_case(e)))
        })
        .collect();
    paths.sort();
    let mut out = BTreeMap::new();
    for p in paths {
        let n = stem_number(&p).ok_or_else(|| Error::Unnumbered { file: p.clone() })?;
        if let Some(first) = out.insert(n, p.clone()) {
            return Err(Error::DuplicateNumber {
                number: n,
                first,
                second: p,
            });
        }
    }
    if out.is_empty() {
        return Err(Error::NoFiles {
            dir: dir.to_path_buf(),
            extensions: extensions.join(", "),
        });
    }
    Ok(out)
}

/// The image extensions the readers accept.
pub const IMAGE_EXTENSIONS: [&str; 3] = ["png", "jpg", "jpeg"];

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
///
/// Rotation blocks are accepted within [`FILE_ROTATION_TOLERANCE`]; every
/// value must be a finite number. Errors name the file and 1-based line.
pub fn parse_robot_poses_scaled(text: &str, path: &Path, unit_to_mm: f64) -> Result<Vec<RobotPoseRecord>, Error> {
    if !(unit_to_mm.is_finite() && unit_to_mm > 0.0) {
        return Err(parse_error(
            path,
            0,
            format!("unit scale {unit_to_mm} mm per unit must be a positive finite number"),
        ));
    }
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
        let num = |c: usize| match fields[c].parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(parse_error(
                path,
                line_no,
                format!("column {}: {} is not a finite number", names[c], fields[c]),
            )),
            Err(e) => Err(parse_error(
                path,
                line_no,
                format!("column {} \"{}\": {e}", names[c], fields[c]),
            )),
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
            pose_from_parts(&r, &t, FILE_ROTATION_TOLERANCE).map_err(|e| parse_error(path, line_no, e.to_string()))?;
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
            .map(|x| match x.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(v),
                Ok(_) => Err(format!("{} is not a finite number", x.trim())),
                Err(e) => Err(format!("\"{}\": {e}", x.trim())),
            })
            .collect::<Result<_, _>>()
            .map_err(|e| parse_error(path, i + 1, e))?;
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

/// Reads a stripe profile CSV: a header naming the columns, then one row
/// per image column. The columns `u` and `v` are found by their header
/// names and any others are ignored, so both the recording's
/// `calibration/laser/NN.csv` (`u,v`, `v = 0` for "no stripe") and the
/// `u,v,intensity,width` files of `extract_profile --csv` are read. Returns
/// the `(u, v)` of the columns with a stripe, rows as recorded.
///
/// Errors ([`Error::Parse`], with the file and 1-based line): no `u` or `v`
/// column, a row with another number of fields than the header, a value
/// that is not a finite number.
pub fn read_stripe_csv(path: &Path) -> Result<Vec<nalgebra::Point2<f64>>, Error> {
    parse_stripe_csv(&read_text(path)?, path)
}

/// [`read_stripe_csv`] of the text of a file; `path` is only used in errors.
///
/// ```
/// use weldscan::recording::parse_stripe_csv;
/// let text = "u,v,intensity,width\n3,10.5,200,4.0\n4,0,0,0\n";
/// let stripe = parse_stripe_csv(text, std::path::Path::new("mem.csv"))?;
/// assert_eq!(stripe, vec![nalgebra::Point2::new(3.0, 10.5)]);
/// assert!(parse_stripe_csv("u,v\n1,NaN\n", std::path::Path::new("mem.csv")).is_err());
/// # Ok::<(), weldscan::Error>(())
/// ```
pub fn parse_stripe_csv(text: &str, path: &Path) -> Result<Vec<nalgebra::Point2<f64>>, Error> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| parse_error(path, 1, "empty file: expected a header with columns u and v".into()))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let column = |name: &str| {
        names.iter().position(|n| *n == name).ok_or_else(|| {
            parse_error(
                path,
                1,
                format!(
                    "header \"{}\" has no column {name}: a stripe file needs columns u and v",
                    header.trim()
                ),
            )
        })
    };
    let (cu, cv) = (column("u")?, column("v")?);
    let mut out = Vec::new();
    for (i, line) in lines {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            return Err(parse_error(
                path,
                i + 1,
                format!(
                    "{} fields, expected {} (the header's {} columns)",
                    fields.len(),
                    header.trim(),
                    names.len()
                ),
            ));
        }
        let num = |c: usize| match fields[c].parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(parse_error(
                path,
                i + 1,
                format!("{}: {} is not a finite number", names[c], fields[c]),
            )),
            Err(e) => Err(parse_error(path, i + 1, format!("{} \"{}\": {e}", names[c], fields[c]))),
        };
        let (u, v) = (num(cu)?, num(cv)?);
        if v != 0.0 {
            out.push(nalgebra::Point2::new(u, v));
        }
    }
    Ok(out)
}

/// [`read_stripe_csv`] for files whose rows count from `row_origin` (0 or
/// 1, or the offset in pixels the camera adds): returns 0-based rows
/// `v − row_origin`. `v = 0` still means "no stripe".
pub fn read_stripe_csv_with_origin(path: &Path, row_origin: f64) -> Result<Vec<nalgebra::Point2<f64>>, Error> {
    let mut stripe = read_stripe_csv(path)?;
    for p in &mut stripe {
        p.y -= row_origin;
    }
    Ok(stripe)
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
