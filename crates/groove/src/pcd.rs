//! Point Cloud Data (PCD v0.7) export and import, the format of PCL and
//! the tools built on it (CloudCompare, Open3D, ROS `pcl_ros`).
//!
//! Fields, one point per scan point, in cloud order:
//!
//! | field | type | meaning |
//! | --- | --- | --- |
//! | `x y z` | F 4 | position in the robot base frame (mm) |
//! | `intensity` | F 4 | stripe peak intensity (grey levels), only when given |
//! | `snap` | U 4 | snap (profile) index, 0-based |
//! | `column` | F 4 | image column of the stripe pixel |
//!
//! `x y z` are 32-bit floats, as PCL's `PointXYZ`/`PointXYZI` expect: at
//! 2 m from the base that keeps about 0.1 µm. A [`PointCloud`] carries no
//! intensity; when the caller has none, the `intensity` field is left out
//! (not written as zeros), so tools show the cloud without a fake channel.
//! `WIDTH` is the number of points, `HEIGHT 1` (unorganised), the viewpoint
//! the identity.

use std::io::Write;
use std::path::Path;

use nalgebra::Point3;

use crate::{GrooveError, PointCloud};

/// How the point data is stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PcdEncoding {
    /// `DATA ascii`: one line per point.
    Ascii,
    /// `DATA binary`: packed little-endian records.
    Binary,
}

/// One point read back from a PCD file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PcdPoint {
    /// Position (mm, base frame), as stored (f32 precision).
    pub base: Point3<f64>,
    /// Snap index.
    pub snap: usize,
    /// Image column.
    pub column: f64,
    /// Intensity, when the file has the field.
    pub intensity: Option<f32>,
}

fn pcd_err(path: &Path, line: usize, message: impl Into<String>) -> GrooveError {
    GrooveError::Pcd {
        path: path.display().to_string(),
        line,
        message: message.into(),
    }
}

fn io_err(path: &Path, e: std::io::Error) -> GrooveError {
    GrooveError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

impl PointCloud {
    /// The PCD v0.7 bytes of the cloud (see the [module docs](self) for the
    /// fields). `intensity`, when given, holds one value per point.
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use weldscan_groove::{PcdEncoding, PointCloud, ScanPoint, parse_pcd};
    /// let p = Point3::new(1000.5, -20.25, 300.0);
    /// let cloud = PointCloud {
    ///     points: vec![ScanPoint { base: p, camera: p, snap: 3, column: 512.0 }],
    ///     dropouts: vec![0; 4],
    /// };
    /// let bytes = cloud.to_pcd(PcdEncoding::Binary, Some(&[180.0]))?;
    /// let back = parse_pcd(&bytes, std::path::Path::new("mem.pcd"))?;
    /// assert_eq!((back[0].snap, back[0].intensity), (3, Some(180.0)));
    /// assert!((back[0].base - p).norm() < 1e-3);
    /// # Ok::<(), weldscan_groove::GrooveError>(())
    /// ```
    pub fn to_pcd(&self, encoding: PcdEncoding, intensity: Option<&[f32]>) -> Result<Vec<u8>, GrooveError> {
        if let Some(i) = intensity
            && i.len() != self.points.len()
        {
            return Err(pcd_err(
                Path::new("-"),
                0,
                format!("{} intensity values for {} points", i.len(), self.points.len()),
            ));
        }
        if self.points.iter().any(|p| !p.base.coords.iter().all(|v| v.is_finite())) {
            return Err(GrooveError::NonFinite { what: "cloud point" });
        }
        let n = self.points.len();
        let (fields, sizes, types, counts) = if intensity.is_some() {
            (
                "x y z intensity snap column",
                "4 4 4 4 4 4",
                "F F F F U F",
                "1 1 1 1 1 1",
            )
        } else {
            ("x y z snap column", "4 4 4 4 4", "F F F U F", "1 1 1 1 1")
        };
        let data = match encoding {
            PcdEncoding::Ascii => "ascii",
            PcdEncoding::Binary => "binary",
        };
        let mut out = format!(
            "# .PCD v0.7 - Point Cloud Data file format\n# weldscan scan, mm, robot base frame\nVERSION 0.7\nFIELDS {fields}\nSIZE {sizes}\nTYPE {types}\nCOUNT {counts}\nWIDTH {n}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {n}\nDATA {data}\n"
        )
        .into_bytes();
        for (k, p) in self.points.iter().enumerate() {
            let xyz = [p.base.x as f32, p.base.y as f32, p.base.z as f32];
            let inten = intensity.map(|i| i[k]);
            let snap = u32::try_from(p.snap)
                .map_err(|_| pcd_err(Path::new("-"), 0, format!("snap {} exceeds u32", p.snap)))?;
            match encoding {
                PcdEncoding::Ascii => {
                    let mut line = format!("{} {} {}", xyz[0], xyz[1], xyz[2]);
                    if let Some(v) = inten {
                        line.push_str(&format!(" {v}"));
                    }
                    line.push_str(&format!(" {snap} {}\n", p.column as f32));
                    out.extend_from_slice(line.as_bytes());
                }
                PcdEncoding::Binary => {
                    for v in xyz.iter().chain(inten.iter()) {
                        out.extend_from_slice(&v.to_le_bytes());
                    }
                    out.extend_from_slice(&snap.to_le_bytes());
                    out.extend_from_slice(&(p.column as f32).to_le_bytes());
                }
            }
        }
        Ok(out)
    }

    /// Writes a PCD v0.7 file ([`Self::to_pcd`]).
    pub fn write_pcd(&self, path: &Path, encoding: PcdEncoding, intensity: Option<&[f32]>) -> Result<(), GrooveError> {
        let bytes = self.to_pcd(encoding, intensity).map_err(|e| match e {
            GrooveError::Pcd { line, message, .. } => pcd_err(path, line, message),
            other => other,
        })?;
        let mut f = std::fs::File::create(path).map_err(|e| io_err(path, e))?;
        f.write_all(&bytes).map_err(|e| io_err(path, e))
    }
}

/// A field of the PCD header: name, byte size, type letter.
struct Field {
    name: String,
    size: usize,
    kind: char,
}

fn decode(bytes: &[u8], kind: char) -> Option<f64> {
    Some(match (kind, bytes.len()) {
        ('F', 4) => f32::from_le_bytes(bytes.try_into().ok()?) as f64,
        ('F', 8) => f64::from_le_bytes(bytes.try_into().ok()?),
        ('U', 1) => bytes[0] as f64,
        ('U', 2) => u16::from_le_bytes(bytes.try_into().ok()?) as f64,
        ('U', 4) => u32::from_le_bytes(bytes.try_into().ok()?) as f64,
        ('I', 1) => bytes[0] as i8 as f64,
        ('I', 2) => i16::from_le_bytes(bytes.try_into().ok()?) as f64,
        ('I', 4) => i32::from_le_bytes(bytes.try_into().ok()?) as f64,
        _ => return None,
    })
}

/// Reads PCD v0.7 bytes (ASCII or binary; `COUNT 1` fields of types F 4/8,
/// U and I 1/2/4) with at least `x y z`; `snap` and `column` read as 0 when
/// absent, `intensity` as `None`. `binary_compressed` is refused. `path` is
/// only used in errors.
pub fn parse_pcd(bytes: &[u8], path: &Path) -> Result<Vec<PcdPoint>, GrooveError> {
    let mut fields: Vec<Field> = Vec::new();
    let (mut points, mut offset, mut line_no) = (None, 0usize, 0usize);
    let mut binary = None;
    while binary.is_none() {
        let rest = &bytes[offset..];
        let end = rest
            .iter()
            .position(|&b| b == b'\n')
            .ok_or_else(|| pcd_err(path, line_no + 1, "header ends before DATA"))?;
        line_no += 1;
        let line = std::str::from_utf8(&rest[..end])
            .map_err(|_| pcd_err(path, line_no, "header is not text"))?
            .trim();
        offset += end + 1;
        let mut words = line.split_whitespace();
        let Some(key) = words.next() else { continue };
        let values: Vec<&str> = words.collect();
        let num = |v: &str| {
            v.parse::<usize>()
                .map_err(|_| pcd_err(path, line_no, format!("{key}: {v:?} is not a count")))
        };
        match key {
            k if k.starts_with('#') => {}
            "FIELDS" => {
                fields = values
                    .iter()
                    .map(|n| Field {
                        name: n.to_string(),
                        size: 4,
                        kind: 'F',
                    })
                    .collect()
            }
            "SIZE" | "TYPE" | "COUNT" if values.len() != fields.len() => {
                return Err(pcd_err(
                    path,
                    line_no,
                    format!("{key} has {} entries for {} fields", values.len(), fields.len()),
                ));
            }
            "SIZE" => {
                for (f, v) in fields.iter_mut().zip(&values) {
                    f.size = num(v)?;
                }
            }
            "TYPE" => {
                for (f, v) in fields.iter_mut().zip(&values) {
                    f.kind = v.chars().next().unwrap_or('?');
                }
            }
            "COUNT" => {
                if let Some(v) = values.iter().find(|v| **v != "1") {
                    return Err(pcd_err(
                        path,
                        line_no,
                        format!("COUNT {v}: only one value per field is read"),
                    ));
                }
            }
            "POINTS" => points = Some(num(values.first().copied().unwrap_or(""))?),
            "DATA" => match values.first().copied() {
                Some("ascii") => binary = Some(false),
                Some("binary") => binary = Some(true),
                other => return Err(pcd_err(path, line_no, format!("DATA {other:?}: ascii or binary"))),
            },
            _ => {}
        }
    }
    let n = points.ok_or_else(|| pcd_err(path, line_no, "no POINTS line"))?;
    for f in &fields {
        if decode(&vec![0; f.size], f.kind).is_none() {
            return Err(pcd_err(
                path,
                0,
                format!("field {} has type {} size {}: not read", f.name, f.kind, f.size),
            ));
        }
    }
    let col = |name: &str| fields.iter().position(|f| f.name == name);
    let (ix, iy, iz) = match (col("x"), col("y"), col("z")) {
        (Some(x), Some(y), Some(z)) => (x, y, z),
        _ => return Err(pcd_err(path, 0, "FIELDS lacks x, y or z")),
    };
    let (isnap, icol, iint) = (col("snap"), col("column"), col("intensity"));
    let make = |v: &[f64], line: usize| -> Result<PcdPoint, GrooveError> {
        let snap = isnap.map_or(0.0, |i| v[i]);
        if !(snap >= 0.0 && snap.fract() == 0.0) {
            return Err(pcd_err(
                path,
                line,
                format!("snap {snap} is not a non-negative integer"),
            ));
        }
        Ok(PcdPoint {
            base: Point3::new(v[ix], v[iy], v[iz]),
            snap: snap as usize,
            column: icol.map_or(0.0, |i| v[i]),
            intensity: iint.map(|i| v[i] as f32),
        })
    };
    let body = &bytes[offset..];
    let mut out = Vec::with_capacity(n.min(1 << 24));
    if binary == Some(true) {
        let record: usize = fields.iter().map(|f| f.size).sum();
        if body.len() < n * record {
            return Err(pcd_err(
                path,
                0,
                format!("{} data bytes for {n} points of {record} bytes", body.len()),
            ));
        }
        for rec in body.chunks_exact(record).take(n) {
            let mut v = Vec::with_capacity(fields.len());
            let mut at = 0;
            for f in &fields {
                v.push(decode(&rec[at..at + f.size], f.kind).unwrap_or(f64::NAN));
                at += f.size;
            }
            out.push(make(&v, 0)?);
        }
    } else {
        let text = std::str::from_utf8(body).map_err(|_| pcd_err(path, line_no + 1, "ASCII data is not text"))?;
        for (k, l) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()).take(n) {
            let ln = line_no + 1 + k;
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|x| x.parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| pcd_err(path, ln, e.to_string()))?;
            if v.len() != fields.len() {
                return Err(pcd_err(
                    path,
                    ln,
                    format!("{} values for {} fields", v.len(), fields.len()),
                ));
            }
            out.push(make(&v, ln)?);
        }
        if out.len() != n {
            return Err(pcd_err(path, 0, format!("{} points for POINTS {n}", out.len())));
        }
    }
    Ok(out)
}

/// Reads a PCD file from disk ([`parse_pcd`]).
pub fn read_pcd(path: &Path) -> Result<Vec<PcdPoint>, GrooveError> {
    let bytes = std::fs::read(path).map_err(|e| GrooveError::Read {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    parse_pcd(&bytes, path)
}
