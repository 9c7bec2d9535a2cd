//! Scan assembly: profiles (pixels) → sensor → camera frame →
//! `flange_from_camera` → `base_from_flange` per snap, into one cloud.

use std::io::Write;
use std::path::Path;

use nalgebra::{Isometry3, Point2, Point3};
use weldscan_laser::LaserSensor;

use crate::GrooveError;

/// One point of a scan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanPoint {
    /// Position in the robot base frame (mm).
    pub base: Point3<f64>,
    /// Position in the camera frame of its snap (mm).
    pub camera: Point3<f64>,
    /// Snap index (0-based).
    pub snap: usize,
    /// Image column of the stripe pixel.
    pub column: f64,
}

/// An assembled scan.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PointCloud {
    /// The points, snap by snap, column order within a snap.
    pub points: Vec<ScanPoint>,
    /// Stripe pixels that gave no point (ray parallel to the plane or
    /// outside the image), per snap.
    pub dropouts: Vec<usize>,
}

/// Assembles profiles into a base-frame cloud. `profiles[i]` are the stripe
/// pixels of snap `i`, taken at `base_from_flange[i]`.
pub fn assemble(
    sensor: &LaserSensor,
    flange_from_camera: &Isometry3<f64>,
    base_from_flange: &[Isometry3<f64>],
    profiles: &[Vec<Point2<f64>>],
) -> Result<PointCloud, GrooveError> {
    let cameras = base_from_camera(flange_from_camera, base_from_flange, profiles.len())?;
    let mut cloud = PointCloud::default();
    for (snap, (base_from_camera, profile)) in cameras.iter().zip(profiles).enumerate() {
        let mut dropped = 0;
        for px in profile {
            match sensor.triangulate(px) {
                Ok(Some(p)) => cloud.points.push(ScanPoint {
                    base: base_from_camera * p,
                    camera: p,
                    snap,
                    column: px.x,
                }),
                _ => dropped += 1,
            }
        }
        cloud.dropouts.push(dropped);
    }
    Ok(cloud)
}

/// The camera pose of every snap, `base_from_flange[i] · flange_from_camera`,
/// after the checks of [`assemble`]: as many poses as profiles
/// (`profiles`), at least one, every pose finite (the first non-finite one
/// is the error).
///
/// ```
/// use nalgebra::{Isometry3, Vector3};
/// let flange_from_camera = Isometry3::translation(0.0, 0.0, 100.0);
/// let poses = [Isometry3::translation(500.0, 0.0, 0.0)];
/// let cameras = weldscan_groove::base_from_camera(&flange_from_camera, &poses, 1)?;
/// assert_eq!(cameras[0].translation.vector, Vector3::new(500.0, 0.0, 100.0));
/// assert!(weldscan_groove::base_from_camera(&flange_from_camera, &poses, 2).is_err());
/// # Ok::<(), weldscan_groove::GrooveError>(())
/// ```
pub fn base_from_camera(
    flange_from_camera: &Isometry3<f64>,
    base_from_flange: &[Isometry3<f64>],
    profiles: usize,
) -> Result<Vec<Isometry3<f64>>, GrooveError> {
    if base_from_flange.len() != profiles {
        return Err(GrooveError::CountMismatch {
            poses: base_from_flange.len(),
            profiles,
        });
    }
    if profiles == 0 {
        return Err(GrooveError::Empty { what: "scan" });
    }
    base_from_flange
        .iter()
        .map(|pose| {
            if pose
                .translation
                .vector
                .iter()
                .chain(pose.rotation.coords.iter())
                .any(|v| !v.is_finite())
            {
                return Err(GrooveError::NonFinite { what: "flange pose" });
            }
            Ok(pose * flange_from_camera)
        })
        .collect()
}

fn io_err(path: &Path, e: std::io::Error) -> GrooveError {
    GrooveError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    }
}

impl PointCloud {
    /// Points of one snap (camera frame), in column order.
    pub fn snap_points(&self, snap: usize) -> Vec<Point3<f64>> {
        self.points
            .iter()
            .filter(|p| p.snap == snap)
            .map(|p| p.camera)
            .collect()
    }

    /// The indices of each snap's points (`snaps()` lists, in cloud
    /// order), in one pass; points with a snap beyond `snaps()` are left out.
    pub fn indices_by_snap(&self) -> Vec<Vec<usize>> {
        let mut by_snap = vec![Vec::new(); self.snaps()];
        for (i, p) in self.points.iter().enumerate() {
            if let Some(v) = by_snap.get_mut(p.snap) {
                v.push(i);
            }
        }
        by_snap
    }

    /// Number of snaps.
    pub fn snaps(&self) -> usize {
        self.dropouts.len()
    }

    /// Writes a PLY file (binary little-endian or ASCII) with x, y, z (mm,
    /// base frame) and the snap and column of each point, as CloudCompare,
    /// MeshLab and Open3D read it.
    pub fn write_ply(&self, path: &Path, binary: bool) -> Result<(), GrooveError> {
        let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(|e| io_err(path, e))?);
        let format = if binary { "binary_little_endian" } else { "ascii" };
        let header = format!(
            "ply\nformat {format} 1.0\ncomment weldscan scan, mm, robot base frame\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nproperty int snap\nproperty float column\nend_header\n",
            self.points.len()
        );
        f.write_all(header.as_bytes()).map_err(|e| io_err(path, e))?;
        for p in &self.points {
            if binary {
                let mut buf = Vec::with_capacity(32);
                for c in [p.base.x, p.base.y, p.base.z] {
                    buf.extend_from_slice(&c.to_le_bytes());
                }
                buf.extend_from_slice(&(p.snap as i32).to_le_bytes());
                buf.extend_from_slice(&(p.column as f32).to_le_bytes());
                f.write_all(&buf).map_err(|e| io_err(path, e))?;
            } else {
                writeln!(f, "{} {} {} {} {}", p.base.x, p.base.y, p.base.z, p.snap, p.column)
                    .map_err(|e| io_err(path, e))?;
            }
        }
        f.flush().map_err(|e| io_err(path, e))
    }

    /// Writes `x,y,z,snap,column` CSV (base frame, mm).
    pub fn write_csv(&self, path: &Path) -> Result<(), GrooveError> {
        let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(|e| io_err(path, e))?);
        writeln!(f, "x,y,z,snap,column").map_err(|e| io_err(path, e))?;
        for p in &self.points {
            writeln!(f, "{},{},{},{},{}", p.base.x, p.base.y, p.base.z, p.snap, p.column)
                .map_err(|e| io_err(path, e))?;
        }
        f.flush().map_err(|e| io_err(path, e))
    }
}
