//! Parametric weld joints and their exact groove geometry.
//!
//! Cross-sections live in the x-z plane (x across the joint, z up), extruded
//! along y (the seam). Plates rest on z = 0, the groove is centred on x = 0,
//! the left plate has thickness `thickness`, the right one `thickness +
//! misalignment` (hi-lo). Bevel angles are measured from the vertical.

use nalgebra::Point2;

use crate::{Mesh, SimError};

/// The kinds of joint the generator builds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Both plates bevelled from the top.
    SingleV,
    /// Left plate bevelled, right plate square.
    SingleBevel,
    /// Both plates bevelled from top and bottom, root face in the middle.
    DoubleV,
    /// Both plates with a radiused (J) preparation above the root face.
    U,
    /// A T-joint: a web standing on a flange plate (fillet weld corners).
    Fillet,
}

/// Dimensions of a joint (mm, rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSpec {
    /// Kind of joint.
    pub kind: JointKind,
    /// Left bevel from the vertical (rad).
    pub left_bevel: f64,
    /// Right bevel from the vertical (rad; ignored by single-bevel).
    pub right_bevel: f64,
    /// Gap between the plates at the root (mm).
    pub root_gap: f64,
    /// Height of the unbevelled land at the root (mm).
    pub root_face: f64,
    /// Left plate thickness (mm).
    pub thickness: f64,
    /// Right plate top minus left plate top (mm).
    pub misalignment: f64,
    /// Width of each plate (mm).
    pub plate_width: f64,
    /// Length along the seam (mm).
    pub length: f64,
    /// Radius of the U's bottom (mm): a circle centred this far above each
    /// root face's top edge, tangent to the flank.
    pub u_radius: f64,
}

impl JointSpec {
    /// A single-V joint like the 2019 test piece: 15 mm plates, 45° bevels
    /// (90° included), no gap, no root face, 200 mm long.
    pub fn v_groove() -> Self {
        Self {
            kind: JointKind::SingleV,
            left_bevel: std::f64::consts::FRAC_PI_4,
            right_bevel: std::f64::consts::FRAC_PI_4,
            root_gap: 0.0,
            root_face: 0.0,
            thickness: 15.0,
            misalignment: 0.0,
            plate_width: 60.0,
            length: 200.0,
            u_radius: 4.0,
        }
    }

    fn check(&self) -> Result<(), SimError> {
        let bad = |name, value: f64, reason| Err(SimError::InvalidParameter { name, value, reason });
        for (name, v) in [
            ("thickness", self.thickness),
            ("plate_width", self.plate_width),
            ("length", self.length),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, v, "must be finite and > 0");
            }
        }
        for (name, v) in [
            ("root_gap", self.root_gap),
            ("root_face", self.root_face),
            ("u_radius", self.u_radius),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "must be finite and ≥ 0");
            }
        }
        for (name, v) in [("left_bevel", self.left_bevel), ("right_bevel", self.right_bevel)] {
            if !(v.is_finite() && (0.0..1.4).contains(&v)) {
                return bad(name, v, "must be in [0, 1.4) rad");
            }
        }
        if !(self.misalignment.is_finite() && self.misalignment > -self.thickness) {
            return bad("misalignment", self.misalignment, "must be finite and > −thickness");
        }
        if self.root_face >= self.thickness.min(self.thickness + self.misalignment) {
            return bad("root_face", self.root_face, "must be below the plate thickness");
        }
        Ok(())
    }
}

/// The exact groove geometry of a generated joint (the ground truth the
/// groove crate must measure).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrooveTruth {
    /// Top edge of the left plate `(x, z)` (mm).
    pub left_edge: Point2<f64>,
    /// Top edge of the right plate `(x, z)` (mm).
    pub right_edge: Point2<f64>,
    /// Horizontal distance between the top edges (mm).
    pub top_width: f64,
    /// Left plate top to the top of the root face (mm).
    pub depth: f64,
    /// Left and right bevel angles from the vertical (rad).
    pub bevels: (f64, f64),
    /// Root gap (mm).
    pub root_gap: f64,
    /// Root face (mm).
    pub root_face: f64,
    /// Hi-lo (mm).
    pub misalignment: f64,
    /// Cross-section area of the opening between the plates, closed by the
    /// line between the top edges and by z = 0 under the gap (mm²).
    pub area: f64,
    /// The part of `area` a sensor above the joint can see: the top V of a
    /// double-V (closed at the root face's top), `area` otherwise (mm²).
    pub top_area: f64,
    /// Plate thickness (left) (mm).
    pub thickness: f64,
}

fn polygon_area(p: &[Point2<f64>]) -> f64 {
    0.5 * (0..p.len())
        .map(|i| p[i].coords.perp(&p[(i + 1) % p.len()].coords))
        .sum::<f64>()
}

/// The flank of one plate from the root-face top upwards, as points from
/// bottom to top, for a plate whose root face is at `x_face`, growing
/// outwards in direction `side` (−1 left, +1 right).
fn flank(spec: &JointSpec, x_face: f64, side: f64, bevel: f64, top: f64) -> Vec<Point2<f64>> {
    let f = spec.root_face;
    let mut pts = vec![Point2::new(x_face, f)];
    let mut start = Point2::new(x_face, f);
    if spec.kind == JointKind::U && spec.u_radius > 0.0 {
        // The U's bottom: a circle of radius R centred R above the root
        // face's top edge, from its lowest point (horizontal tangent) up to
        // where its tangent has the bevel angle, then the straight flank.
        let r = spec.u_radius;
        let centre = Point2::new(x_face, f + r);
        let end = std::f64::consts::FRAC_PI_2 - bevel;
        let steps = 24;
        for k in 1..=steps {
            let phi = end * k as f64 / steps as f64;
            let p = Point2::new(centre.x + side * r * phi.sin(), centre.y - r * phi.cos());
            if p.y >= top {
                break;
            }
            pts.push(p);
            start = p;
        }
    }
    let rise = top - start.y;
    pts.push(Point2::new(start.x + side * rise * bevel.tan(), top));
    pts
}

/// Builds the joint's mesh (both plates, no table) and its groove truth.
///
/// ```
/// use weldscan_sim::{build_joint, JointSpec};
/// let (mesh, truth) = build_joint(&JointSpec::v_groove())?;
/// assert!(!mesh.triangles.is_empty());
/// assert!((truth.top_width - 30.0).abs() < 1e-12);
/// assert!((truth.area - 225.0).abs() < 1e-9);
/// # Ok::<(), weldscan_sim::SimError>(())
/// ```
pub fn build_joint(spec: &JointSpec) -> Result<(Mesh, GrooveTruth), SimError> {
    spec.check()?;
    let (t, g, w) = (spec.thickness, spec.root_gap, spec.plate_width);
    let tr = t + spec.misalignment;
    let y0 = -0.5 * spec.length;
    let y1 = 0.5 * spec.length;
    if spec.kind == JointKind::Fillet {
        // Flange plate across, web of thickness `root_gap.max(10)` on top.
        let web = if g > 0.0 { g } else { 10.0 };
        let height = 4.0 * t;
        let flange = [
            Point2::new(-w, 0.0),
            Point2::new(w, 0.0),
            Point2::new(w, t),
            Point2::new(-w, t),
        ];
        let webp = [
            Point2::new(-0.5 * web, t),
            Point2::new(0.5 * web, t),
            Point2::new(0.5 * web, t + height),
            Point2::new(-0.5 * web, t + height),
        ];
        let mut mesh = Mesh::extrude(&flange, y0, y1)?;
        mesh.append(&Mesh::extrude(&webp, y0, y1)?);
        let truth = GrooveTruth {
            left_edge: Point2::new(-0.5 * web, t),
            right_edge: Point2::new(0.5 * web, t),
            top_width: web,
            depth: 0.0,
            bevels: (std::f64::consts::FRAC_PI_2, std::f64::consts::FRAC_PI_2),
            root_gap: 0.0,
            root_face: 0.0,
            misalignment: 0.0,
            area: 0.0,
            top_area: 0.0,
            thickness: t,
        };
        return Ok((mesh, truth));
    }
    let right_bevel = if spec.kind == JointKind::SingleBevel {
        0.0
    } else {
        spec.right_bevel
    };
    let (xl, xr) = (-0.5 * g, 0.5 * g);
    let (left, right): (Vec<Point2<f64>>, Vec<Point2<f64>>) = if spec.kind == JointKind::DoubleV {
        let f = spec.root_face;
        let db = 0.5 * (t - f);
        let dbr = 0.5 * (tr - f);
        let left = vec![
            Point2::new(-w, 0.0),
            Point2::new(xl - db * spec.left_bevel.tan(), 0.0),
            Point2::new(xl, db),
            Point2::new(xl, db + f),
            Point2::new(xl - db * spec.left_bevel.tan(), t),
            Point2::new(-w, t),
        ];
        let right = vec![
            Point2::new(xr + dbr * right_bevel.tan(), 0.0),
            Point2::new(w, 0.0),
            Point2::new(w, tr),
            Point2::new(xr + dbr * right_bevel.tan(), tr),
            Point2::new(xr, dbr + f),
            Point2::new(xr, dbr),
        ];
        (left, right)
    } else {
        let lf = flank(spec, xl, -1.0, spec.left_bevel, t);
        let rf = flank(spec, xr, 1.0, right_bevel, tr);
        let mut left = vec![Point2::new(-w, 0.0), Point2::new(xl, 0.0)];
        left.extend(
            lf.iter()
                .copied()
                .filter(|p| p.y > 0.0 || spec.root_face > 0.0)
                .skip_while(|p| p.y <= 0.0 && spec.root_face > 0.0),
        );
        left.dedup_by(|a, b| (a.coords - b.coords).norm() < 1e-12);
        left.push(Point2::new(-w, t));
        let mut right = vec![Point2::new(w, tr)];
        right.extend(rf.iter().rev().copied());
        right.push(Point2::new(xr, 0.0));
        right.push(Point2::new(w, 0.0));
        right.dedup_by(|a, b| (a.coords - b.coords).norm() < 1e-12);
        // counter-clockwise: start at the bottom outer corner
        right.rotate_right(1);
        (left, right)
    };
    let mut mesh = Mesh::extrude(&left, y0, y1)?;
    mesh.append(&Mesh::extrude(&right, y0, y1)?);
    let left_edge = *left
        .iter()
        .filter(|p| (p.y - t).abs() < 1e-12)
        .max_by(|a, b| a.x.total_cmp(&b.x))
        .unwrap_or(&left[0]);
    let right_edge = *right
        .iter()
        .filter(|p| (p.y - tr).abs() < 1e-12)
        .min_by(|a, b| a.x.total_cmp(&b.x))
        .unwrap_or(&right[0]);
    // The opening: the left plate's groove side, the gap floor, the right
    // plate's groove side, closed between the top edges.
    let mut opening: Vec<Point2<f64>> = left.iter().copied().filter(|p| p.x > -w + 1e-9).collect();
    opening.reverse(); // top edge first, down the left flank to (xl, 0)
    let mut right_side: Vec<Point2<f64>> = right.iter().copied().filter(|p| p.x < w - 1e-9).collect();
    right_side.sort_by(|a, b| a.y.total_cmp(&b.y).then(a.x.total_cmp(&b.x)));
    opening.extend(right_side);
    let area = polygon_area(&opening).abs();
    let top_area = if spec.kind == JointKind::DoubleV {
        // Above the top of the root face: edges, the root face tops, closed there.
        let lf = left
            .iter()
            .copied()
            .filter(|p| p.x > -w + 1e-9 && p.y > 0.5 * (t - spec.root_face) + 1e-9);
        let mut top: Vec<Point2<f64>> = lf.collect();
        top.reverse();
        let mut rs: Vec<Point2<f64>> = right
            .iter()
            .copied()
            .filter(|p| p.x < w - 1e-9 && p.y > 0.5 * (tr - spec.root_face) + 1e-9)
            .collect();
        rs.sort_by(|a, b| a.y.total_cmp(&b.y));
        top.extend(rs);
        polygon_area(&top).abs()
    } else {
        area
    };
    let truth = GrooveTruth {
        left_edge,
        right_edge,
        top_width: right_edge.x - left_edge.x,
        depth: t
            - spec.root_face
            - if spec.kind == JointKind::DoubleV {
                0.5 * (t - spec.root_face)
            } else {
                0.0
            },
        bevels: (spec.left_bevel, right_bevel),
        root_gap: g,
        root_face: spec.root_face,
        misalignment: spec.misalignment,
        area,
        top_area,
        thickness: t,
    };
    Ok((mesh, truth))
}

/// A table: a slab of `size × size` mm under z = 0, 20 mm thick, centred on
/// the origin.
pub fn table(size: f64) -> Result<Mesh, SimError> {
    let h = 0.5 * size;
    Mesh::extrude(
        &[
            Point2::new(-h, -20.0),
            Point2::new(h, -20.0),
            Point2::new(h, 0.0),
            Point2::new(-h, 0.0),
        ],
        -h,
        h,
    )
    .map_err(SimError::from)
}
