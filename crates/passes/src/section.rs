//! The cross-section to fill: the measured surface between (and beyond)
//! the top edges, the plate tops, and the regions built from them.

use nalgebra::{Point2, Vector2};

use crate::PassError;
use crate::polygon::{self, Region};

/// A groove cross-section in `(across, up)` mm: `across` from the root
/// centre, `up` along the plate normal, out of the part.
///
/// `surface` is what a scan sees, from left to right: the left plate top
/// (optionally), the left top edge, the flank, the root (gap, root face)
/// or the fill surface of a partly filled groove, the right flank, the
/// right top edge and (optionally) the right plate top. Beyond its end
/// points the surface continues along the plate tops (`left_plate`,
/// `right_plate`: unit directions pointing away from the groove). The top
/// edges stay those of the joint when beads cover them, so the
/// reinforcement is measured from the chord between them.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossSection {
    /// The surface from left to right (mm).
    pub surface: Vec<Point2<f64>>,
    /// Top edge of the left plate (mm).
    pub left_edge: Point2<f64>,
    /// Top edge of the right plate (mm).
    pub right_edge: Point2<f64>,
    /// Unit direction of the left plate top, away from the groove.
    pub left_plate: Vector2<f64>,
    /// Unit direction of the right plate top, away from the groove.
    pub right_plate: Vector2<f64>,
}

/// Material is grown by this share of the section's extent before it is
/// laid on the surface (a numerical contact tolerance, not a weld setting).
const CONTACT_SHARE: f64 = 1e-6;

/// The far sides of an air region (mm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AirFrame {
    pub left: f64,
    pub right: f64,
    pub top: f64,
    pub bottom: f64,
}

impl AirFrame {
    /// The frame that holds both.
    pub fn union(&self, o: &AirFrame) -> AirFrame {
        AirFrame {
            left: self.left.min(o.left),
            right: self.right.max(o.right),
            top: self.top.max(o.top),
            bottom: self.bottom.min(o.bottom),
        }
    }
}

/// The regions of a cross-section for a given cap.
#[derive(Debug, Clone, PartialEq)]
pub struct FillRegions {
    /// Everything to fill: the remaining groove below the plate tops and
    /// the cap up to its crown.
    pub fill: Region,
    /// The remaining groove alone (below the edge chord and plate tops).
    pub groove: Region,
    /// The region above the surface (the air), bounded far beyond the part.
    pub air: Region,
    /// The cap's crown from toe to toe.
    pub crown: Vec<Point2<f64>>,
}

impl CrossSection {
    /// A cross-section with flat plate tops along `across` (the usual case:
    /// the scan's `across` axis lies in the plate tops).
    pub fn new(surface: Vec<Point2<f64>>, left_edge: Point2<f64>, right_edge: Point2<f64>) -> Result<Self, PassError> {
        let s = Self {
            surface,
            left_edge,
            right_edge,
            left_plate: -Vector2::x(),
            right_plate: Vector2::x(),
        };
        s.validate()?;
        Ok(s)
    }

    /// A cross-section whose surface runs from the left top edge to the
    /// right one.
    pub fn from_surface(surface: Vec<Point2<f64>>) -> Result<Self, PassError> {
        let (Some(&l), Some(&r)) = (surface.first(), surface.last()) else {
            return Err(PassError::TooFewPoints {
                what: "surface",
                got: 0,
                need: 3,
            });
        };
        Self::new(surface, l, r)
    }

    /// Checks the section: finite points, at least three, edges apart,
    /// unit plate directions pointing outwards.
    pub fn validate(&self) -> Result<(), PassError> {
        if self.surface.len() < 3 {
            return Err(PassError::TooFewPoints {
                what: "surface",
                got: self.surface.len(),
                need: 3,
            });
        }
        let finite = |p: &Point2<f64>| p.x.is_finite() && p.y.is_finite();
        if !self.surface.iter().all(finite) {
            return Err(PassError::NonFinite { what: "surface point" });
        }
        if !finite(&self.left_edge) || !finite(&self.right_edge) {
            return Err(PassError::NonFinite { what: "top edge" });
        }
        let v = |v: &Vector2<f64>| v.x.is_finite() && v.y.is_finite() && (v.norm() - 1.0).abs() < 1e-6;
        if !v(&self.left_plate) || !v(&self.right_plate) || self.left_plate.x >= 0.0 || self.right_plate.x <= 0.0 {
            return Err(PassError::Degenerate {
                reason: "plate directions must be unit vectors pointing away from the groove",
            });
        }
        if self.right_edge.x - self.left_edge.x <= 1e-6 {
            return Err(PassError::Degenerate {
                reason: "the right top edge must lie right of the left one",
            });
        }
        let span = self.extent();
        if span > 1e5 {
            return Err(PassError::BadParameter {
                name: "cross-section extent (mm)",
                value: span,
                range: "at most 1e5 mm",
            });
        }
        Ok(())
    }

    /// Width between the top edges (mm).
    pub fn top_width(&self) -> f64 {
        (self.right_edge - self.left_edge).norm()
    }

    /// The reinforcement the surface shows: the largest height (mm) above
    /// the chord between the top edges of the surface polyline between the
    /// edges' `across` (negative while the groove is not full); `None` when
    /// the surface does not reach between the edges.
    ///
    /// ```
    /// use nalgebra::Point2;
    /// use weldscan_passes::CrossSection;
    /// let capped = vec![Point2::new(-12.0, 10.0), Point2::new(-10.0, 10.0), Point2::new(0.0, 11.5), Point2::new(10.0, 10.0)];
    /// let s = CrossSection::new(capped, Point2::new(-10.0, 10.0), Point2::new(10.0, 10.0))?;
    /// assert_eq!(s.reinforcement(), Some(1.5));
    /// # Ok::<(), weldscan_passes::PassError>(())
    /// ```
    pub fn reinforcement(&self) -> Option<f64> {
        let chord = self.right_edge - self.left_edge;
        let normal = Vector2::new(-chord.y, chord.x) / chord.norm();
        let (l, r) = (self.left_edge.x, self.right_edge.x);
        // The polyline's highest point over [l, r] is a vertex inside or
        // where it crosses l or r.
        let crossings = self.surface.windows(2).flat_map(|w| {
            let (a, b) = (w[0], w[1]);
            [l, r]
                .into_iter()
                .filter(move |&x| (a.x - x) * (b.x - x) <= 0.0 && a.x != b.x)
                .map(move |x| a + (b - a) * ((x - a.x) / (b.x - a.x)))
        });
        self.surface
            .iter()
            .copied()
            .filter(|p| p.x > l && p.x < r)
            .chain(crossings)
            .map(|p| (p - self.left_edge).dot(&normal))
            .max_by(f64::total_cmp)
    }

    fn extent(&self) -> f64 {
        let pts = self.surface.iter().chain([&self.left_edge, &self.right_edge]);
        let (mut lo, mut hi) = (Point2::new(f64::MAX, f64::MAX), Point2::new(f64::MIN, f64::MIN));
        for p in pts {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        (hi - lo).norm()
    }

    /// The frame of the air region: its left and right sides (x, mm) and
    /// its top (y, mm), `margin` mm and more beyond the part.
    pub(crate) fn air_frame(&self, margin: f64) -> AirFrame {
        let far = 2.0 * (self.extent() + margin) + 10.0;
        let (first, last) = (self.surface[0], self.surface[self.surface.len() - 1]);
        AirFrame {
            left: first.x.min(self.left_edge.x) - far,
            right: last.x.max(self.right_edge.x) + far,
            top: self.surface.iter().map(|p| p.y).fold(f64::MIN, f64::max) + far,
            bottom: self.surface.iter().map(|p| p.y).fold(f64::MAX, f64::min) - far,
        }
    }

    /// The air above the surface and the plate tops within `frame`, and
    /// its far left and right points on the plate tops.
    pub(crate) fn air(&self, frame: &AirFrame) -> (Region, Point2<f64>, Point2<f64>) {
        let (first, last) = (self.surface[0], self.surface[self.surface.len() - 1]);
        let left_far = first + self.left_plate * ((frame.left - first.x) / self.left_plate.x);
        let right_far = last + self.right_plate * ((frame.right - last.x) / self.right_plate.x);
        let mut air = vec![left_far];
        air.extend(&self.surface);
        air.extend([
            right_far,
            Point2::new(frame.right, frame.top),
            Point2::new(frame.left, frame.top),
        ]);
        (Region::from_polygon(&air), left_far, right_far)
    }

    /// The section after `added` material (a deposited bead, in this
    /// section's frame) has been laid on it: the new surface is the lower
    /// boundary of the air that is left, from the left to the right end of
    /// the old surface or of the material, whichever reaches farther
    /// (plus 1 mm). Edges and plate directions stay.
    ///
    /// ```
    /// use nalgebra::Point2;
    /// use weldscan_passes::{CrossSection, Region};
    /// let v = CrossSection::from_surface(vec![Point2::new(-10.0, 10.0), Point2::new(0.0, 0.0), Point2::new(10.0, 10.0)])?;
    /// let filled = v.with_material(&Region::rectangle(-20.0, 20.0, -1.0, 5.0))?;
    /// // The V below 5 mm is filled: 75 mm² of the 100 remain.
    /// assert!((filled.regions(0.0, 0.0, 4)?.groove.area() - 75.0).abs() < 1e-3);
    /// # Ok::<(), weldscan_passes::PassError>(())
    /// ```
    pub fn with_material(&self, added: &Region) -> Result<CrossSection, PassError> {
        self.validate()?;
        let Some((lo, hi)) = added.bounds() else {
            return Ok(self.clone());
        };
        if !(lo.x.is_finite() && lo.y.is_finite() && hi.x.is_finite() && hi.y.is_finite()) {
            return Err(PassError::NonFinite { what: "added material" });
        }
        let margin = (hi - lo).norm() + (lo - self.left_edge).norm().max((hi - self.right_edge).norm());
        let frame = self.air_frame(margin);
        let top = frame.top;
        let (air, left_far, right_far) = self.air(&frame);
        // Grown by a millionth of the section's size: material laid on the
        // surface touches it, whatever the rounding of the polygon engine
        // (its grid is about 1e-8 of the extent) left between them.
        let rest = air.difference(&added.grown(CONTACT_SHARE * self.extent()));
        let Some(outer) = rest
            .shapes
            .iter()
            .filter_map(|s| s.first())
            .max_by(|a, b| polygon::signed_area(a).abs().total_cmp(&polygon::signed_area(b).abs()))
        else {
            return Err(PassError::Degenerate {
                reason: "the added material covers the whole air region",
            });
        };
        let nearest = |q: Point2<f64>| {
            (0..outer.len())
                .min_by(|&i, &j| {
                    let d = |k: usize| (Point2::new(outer[k][0], outer[k][1]) - q).norm_squared();
                    d(i).total_cmp(&d(j))
                })
                .unwrap_or(0)
        };
        let (i0, i1) = (nearest(left_far), nearest(right_far));
        let n = outer.len();
        let walk = |step: usize| -> Vec<Point2<f64>> {
            let mut out = Vec::new();
            let mut i = i0;
            for _ in 0..n {
                out.push(Point2::new(outer[i][0], outer[i][1]));
                if i == i1 {
                    break;
                }
                i = (i + step) % n;
            }
            out
        };
        // The lower boundary is the walk that stays away from the top.
        let high = |path: &[Point2<f64>]| path.iter().any(|p| p.y > top - 1e-6 * top.abs().max(1.0));
        let forward = walk(1);
        let path = if high(&forward) { walk(n - 1) } else { forward };
        let (first, last) = (self.surface[0], self.surface[self.surface.len() - 1]);
        let x_min = first.x.min(lo.x - 1.0);
        let x_max = last.x.max(hi.x + 1.0);
        let surface = despike(trim_x(&path, x_min, x_max));
        let s = CrossSection {
            surface,
            ..self.clone()
        };
        s.validate()?;
        Ok(s)
    }

    /// The regions to fill with a cap of `reinforcement` mm above the edge
    /// chord, running `overhang` mm past each edge, its crown a parabola
    /// sampled at `crown_points`.
    ///
    /// Errors: an invalid section; `reinforcement` or `overhang` not in
    /// [0, 1e4] mm; `crown_points` not in [2, 10000].
    pub fn regions(&self, reinforcement: f64, overhang: f64, crown_points: usize) -> Result<FillRegions, PassError> {
        self.validate()?;
        for (name, value) in [("reinforcement", reinforcement), ("overhang", overhang)] {
            if !(0.0..=1e4).contains(&value) {
                return Err(PassError::BadParameter {
                    name,
                    value,
                    range: "[0, 1e4] mm",
                });
            }
        }
        if !(2..=10_000).contains(&crown_points) {
            return Err(PassError::BadParameter {
                name: "crown_points",
                value: crown_points as f64,
                range: "[2, 10000]",
            });
        }
        let frame = self.air_frame(overhang + reinforcement);
        let (air, _, _) = self.air(&frame);
        let bottom = frame.bottom;
        // Below a crest, between its ends: no edge runs along the plate
        // tops, which the air already bounds (shared edges would leave
        // rounding slivers along the plates).
        let under = |crest: &[Point2<f64>]| {
            let (l, r) = (crest[0], crest[crest.len() - 1]);
            let mut pts = crest.to_vec();
            pts.extend([Point2::new(r.x, bottom), Point2::new(l.x, bottom)]);
            Region::from_polygon(&pts)
        };
        let groove = air.intersection(&under(&[self.left_edge, self.right_edge]));
        let toe_l = self.left_edge + self.left_plate * overhang;
        let toe_r = self.right_edge + self.right_plate * overhang;
        let chord = toe_r - toe_l;
        let normal = Vector2::new(-chord.y, chord.x) / chord.norm();
        let n = crown_points.max(2);
        // The crown's height above the edge chord at the middle is the
        // reinforcement (the toe chord may sit lower with sloping plates).
        let mid_edge = nalgebra::center(&self.left_edge, &self.right_edge);
        let lift = reinforcement + (mid_edge - nalgebra::center(&toe_l, &toe_r)).dot(&normal);
        let crown: Vec<Point2<f64>> = (0..n)
            .map(|i| {
                let u = i as f64 / (n - 1) as f64;
                toe_l + chord * u + normal * (4.0 * lift * u * (1.0 - u))
            })
            .collect();
        let fill = air.intersection(&under(&crown));
        Ok(FillRegions {
            fill,
            groove,
            air,
            crown,
        })
    }
}

/// An ideal joint preparation (ISO 9692-1 dimensions): lengths in mm,
/// angles in rad. The origin of its sections is the root centre, at the
/// root side of the plates, `up` towards the welding side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IdealJoint {
    /// Single-V (a Y when `root_face > 0`): plate thickness `t`, included
    /// angle `alpha`, root gap `b`, root face `c`.
    V {
        /// Plate thickness t (mm).
        thickness: f64,
        /// Included angle α (rad).
        angle: f64,
        /// Root gap b (mm).
        gap: f64,
        /// Root face c (mm).
        root_face: f64,
    },
    /// Single bevel: the left face square, the right one bevelled by `bevel`.
    SingleBevel {
        /// Plate thickness t (mm).
        thickness: f64,
        /// Bevel angle β (rad) from the plate normal.
        bevel: f64,
        /// Root gap b (mm).
        gap: f64,
        /// Root face c (mm).
        root_face: f64,
    },
    /// U: flanks at `bevel` from the normal tangent to a bottom of radius
    /// `radius` that rests on the root face.
    U {
        /// Plate thickness t (mm).
        thickness: f64,
        /// Flank angle β (rad) from the plate normal.
        bevel: f64,
        /// Bottom radius R (mm).
        radius: f64,
        /// Root gap b (mm).
        gap: f64,
        /// Root face c (mm).
        root_face: f64,
    },
    /// Double-V: a front V `front_depth` deep, the root face, and a back V
    /// filling the rest of the thickness (welded after back gouging).
    DoubleV {
        /// Plate thickness t (mm).
        thickness: f64,
        /// Included angle α of both Vs (rad).
        angle: f64,
        /// Root gap b (mm).
        gap: f64,
        /// Root face c (mm).
        root_face: f64,
        /// Depth of the front V (mm); `(t − c) / 2` for a symmetric joint.
        front_depth: f64,
    },
}

/// Which side of a joint a section is welded from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    /// The front (the only side of a single-sided joint).
    Front,
    /// The back, after turning the part over (double-sided joints).
    Back,
}

impl Side {
    /// `"front"` or `"back"`.
    pub fn key(&self) -> &'static str {
        match self {
            Side::Front => "front",
            Side::Back => "back",
        }
    }
}

/// One side's section of an ideal joint, with its place in the joint.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSection {
    /// The side.
    pub side: Side,
    /// The section in its own frame (origin at its root centre, up
    /// towards the side's torch).
    pub section: CrossSection,
    /// Height (mm) of the section's origin in the joint frame (root side
    /// of the plates at 0, up to the front).
    pub origin_up_mm: f64,
}

impl JointSection {
    /// A point of the section in the joint frame (front up; the back side
    /// is turned over about the seam).
    pub fn joint_from_section(&self, p: &Point2<f64>) -> Point2<f64> {
        match self.side {
            Side::Front => Point2::new(p.x, p.y + self.origin_up_mm),
            Side::Back => Point2::new(-p.x, self.origin_up_mm - p.y),
        }
    }
}

impl IdealJoint {
    /// Checks dimensions: positive thickness, angles in (0, π/2) per flank,
    /// gap and root face ≥ 0 and smaller than the plate.
    pub fn validate(&self) -> Result<(), PassError> {
        let (t, b, c) = self.common();
        check("thickness", t, t > 0.0 && t <= 1000.0, "(0, 1000] mm")?;
        check("gap", b, (0.0..=t.max(0.0) * 10.0).contains(&b), "[0, 10 t] mm")?;
        check("root_face", c, c >= 0.0 && c < t, "[0, t) mm")?;
        match *self {
            IdealJoint::V { angle, .. } => check("angle", angle, angle > 0.0 && angle < 2.0 * 1.4, "(0, 160°)"),
            IdealJoint::SingleBevel { bevel, .. } => check("bevel", bevel, bevel > 0.0 && bevel < 1.4, "(0, 80°)"),
            IdealJoint::U { bevel, radius, .. } => {
                check("bevel", bevel, (0.0..1.4).contains(&bevel), "[0, 80°)")?;
                let below_top = c + radius * (1.0 - bevel.sin()) < t;
                check(
                    "radius",
                    radius,
                    radius > 0.0 && below_top,
                    "(0, c + R(1 − sin β) < t) mm",
                )
            }
            IdealJoint::DoubleV { angle, front_depth, .. } => {
                check("angle", angle, angle > 0.0 && angle < 2.0 * 1.4, "(0, 160°)")?;
                check(
                    "front_depth",
                    front_depth,
                    front_depth > 0.0 && front_depth < t - c,
                    "(0, t − c) mm",
                )
            }
        }
    }

    fn common(&self) -> (f64, f64, f64) {
        match *self {
            IdealJoint::V {
                thickness,
                gap,
                root_face,
                ..
            }
            | IdealJoint::SingleBevel {
                thickness,
                gap,
                root_face,
                ..
            }
            | IdealJoint::U {
                thickness,
                gap,
                root_face,
                ..
            }
            | IdealJoint::DoubleV {
                thickness,
                gap,
                root_face,
                ..
            } => (thickness, gap, root_face),
        }
    }

    /// The sections to fill, front first (one for single-sided joints).
    ///
    /// ```
    /// use weldscan_passes::IdealJoint;
    /// let y = IdealJoint::V { thickness: 20.0, angle: 60f64.to_radians(), gap: 2.0, root_face: 1.5 };
    /// let s = &y.sections()?[0].section;
    /// assert!((s.top_width() - (2.0 + 2.0 * 18.5 * 30f64.to_radians().tan())).abs() < 1e-9);
    /// # Ok::<(), weldscan_passes::PassError>(())
    /// ```
    pub fn sections(&self) -> Result<Vec<JointSection>, PassError> {
        self.validate()?;
        let front = |surface: Vec<Point2<f64>>, origin_up_mm| -> Result<JointSection, PassError> {
            Ok(JointSection {
                side: Side::Front,
                section: CrossSection::from_surface(dedup(surface))?,
                origin_up_mm,
            })
        };
        match *self {
            IdealJoint::V {
                thickness,
                angle,
                gap,
                root_face,
            } => Ok(vec![front(
                v_surface(thickness, angle * 0.5, angle * 0.5, gap, root_face),
                0.0,
            )?]),
            IdealJoint::SingleBevel {
                thickness,
                bevel,
                gap,
                root_face,
            } => {
                let (t, h) = (thickness, gap * 0.5);
                let s = vec![
                    Point2::new(-h, t),
                    Point2::new(-h, 0.0),
                    Point2::new(h, 0.0),
                    Point2::new(h, root_face),
                    Point2::new(h + (t - root_face) * bevel.tan(), t),
                ];
                Ok(vec![front(s, 0.0)?])
            }
            IdealJoint::U {
                thickness,
                bevel,
                radius,
                gap,
                root_face,
            } => Ok(vec![front(u_surface(thickness, bevel, radius, gap, root_face), 0.0)?]),
            IdealJoint::DoubleV {
                thickness,
                angle,
                gap,
                root_face,
                front_depth,
            } => {
                let back_depth = thickness - root_face - front_depth;
                let half = angle * 0.5;
                let mut out = vec![front(
                    v_surface(front_depth + root_face, half, half, gap, root_face),
                    back_depth,
                )?];
                if back_depth > 1e-9 {
                    out.push(JointSection {
                        side: Side::Back,
                        section: CrossSection::from_surface(dedup(v_surface(back_depth, half, half, gap, 0.0)))?,
                        origin_up_mm: back_depth,
                    });
                }
                Ok(out)
            }
        }
    }
}

fn check(name: &'static str, value: f64, ok: bool, range: &'static str) -> Result<(), PassError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(PassError::BadParameter { name, value, range })
    }
}

/// A V (or bevel) from the top edges down the flanks to the root face and gap.
fn v_surface(t: f64, left: f64, right: f64, gap: f64, c: f64) -> Vec<Point2<f64>> {
    let h = gap * 0.5;
    vec![
        Point2::new(-h - (t - c) * left.tan(), t),
        Point2::new(-h, c),
        Point2::new(-h, 0.0),
        Point2::new(h, 0.0),
        Point2::new(h, c),
        Point2::new(h + (t - c) * right.tan(), t),
    ]
}

fn u_surface(t: f64, bevel: f64, radius: f64, gap: f64, c: f64) -> Vec<Point2<f64>> {
    let h = gap * 0.5;
    const ARC: usize = 16;
    // Left arc centre (−h, c + R), from the tangent point with the flank
    // (direction 180° + β) down to the bottom (270°).
    let arc = |sign: f64| -> Vec<Point2<f64>> {
        (0..=ARC)
            .map(|i| {
                let phi = std::f64::consts::PI + bevel + (std::f64::consts::FRAC_PI_2 - bevel) * i as f64 / ARC as f64;
                Point2::new(sign * (h + radius * -phi.cos()), c + radius + radius * phi.sin())
            })
            .collect()
    };
    let left_arc = arc(-1.0);
    let tangent_y = left_arc[0].y;
    let top_x = h + radius * bevel.cos() + (t - tangent_y) * bevel.tan();
    let mut s = vec![Point2::new(-top_x, t)];
    s.extend(&left_arc);
    s.extend([
        Point2::new(-h, c),
        Point2::new(-h, 0.0),
        Point2::new(h, 0.0),
        Point2::new(h, c),
    ]);
    s.extend(arc(1.0).into_iter().rev());
    s.push(Point2::new(top_x, t));
    s
}

/// The part of an x-ordered path between `x = x_min` and `x = x_max`
/// (the ends interpolated on the first and last crossing).
fn trim_x(path: &[Point2<f64>], x_min: f64, x_max: f64) -> Vec<Point2<f64>> {
    let lerp = |p: Point2<f64>, q: Point2<f64>, x: f64| {
        let t = if (q.x - p.x).abs() > 1e-300 {
            (x - p.x) / (q.x - p.x)
        } else {
            0.0
        };
        p + (q - p) * t
    };
    let start = path.iter().position(|p| p.x >= x_min).unwrap_or(0);
    let end = path.iter().rposition(|p| p.x <= x_max).unwrap_or(path.len() - 1);
    let mut out = Vec::with_capacity(end + 3 - start.min(end));
    if start > 0 {
        out.push(lerp(path[start - 1], path[start], x_min));
    }
    out.extend(path[start..=end.max(start)].iter().copied());
    if end + 1 < path.len() {
        out.push(lerp(path[end], path[end + 1], x_max));
    }
    dedup(out)
}

/// Drops the zero-width spikes that rounding slivers leave in a boundary
/// (a vertex where the path turns back on itself with no area).
fn despike(mut s: Vec<Point2<f64>>) -> Vec<Point2<f64>> {
    let mut i = 1;
    while i + 1 < s.len() {
        let (a, b) = (s[i] - s[i - 1], s[i + 1] - s[i]);
        let cross = (a.x * b.y - a.y * b.x).abs();
        if a.dot(&b) < 0.0 && cross <= 1e-6 * a.norm().max(b.norm()) {
            s.remove(i);
            i = i.saturating_sub(1).max(1);
        } else {
            i += 1;
        }
    }
    s
}

fn dedup(mut s: Vec<Point2<f64>>) -> Vec<Point2<f64>> {
    s.dedup_by(|a, b| (*a - *b).norm() < 1e-9);
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn y_groove_areas() {
        let y = IdealJoint::V {
            thickness: 20.0,
            angle: 60f64.to_radians(),
            gap: 2.0,
            root_face: 1.5,
        };
        let s = &y.sections().unwrap()[0].section;
        let r = s.regions(1.5, 1.5, 64).unwrap();
        let half = 30f64.to_radians().tan();
        let exact = 2.0 * 20.0 + 18.5 * 18.5 * half;
        assert!((r.groove.area() - exact).abs() < 1e-3, "{} vs {exact}", r.groove.area());
        let cap = r.fill.area() - r.groove.area();
        let w = s.top_width() + 3.0;
        // The sampled parabola falls a little short of the exact 2/3 w h.
        assert!((cap - 2.0 / 3.0 * w * 1.5).abs() < 0.01 * cap, "{cap}");
    }

    #[test]
    fn u_flanks_are_tangent_to_the_bottom() {
        let u = IdealJoint::U {
            thickness: 30.0,
            bevel: 10f64.to_radians(),
            radius: 6.0,
            gap: 0.0,
            root_face: 2.0,
        };
        let s = &u.sections().unwrap()[0].section;
        assert!(s.surface.iter().all(|p| p.y >= -1e-12 && p.y <= 30.0 + 1e-12));
        assert!(s.regions(1.5, 1.5, 24).unwrap().groove.area() > 0.0);
    }

    #[test]
    fn bad_sections_are_errors() {
        assert!(CrossSection::from_surface(vec![Point2::new(0.0, 0.0)]).is_err());
        let nan = vec![Point2::new(0.0, 1.0), Point2::new(f64::NAN, 0.0), Point2::new(2.0, 1.0)];
        assert!(matches!(
            CrossSection::from_surface(nan),
            Err(PassError::NonFinite { .. })
        ));
        let v = IdealJoint::V {
            thickness: -1.0,
            angle: 1.0,
            gap: 0.0,
            root_face: 0.0,
        };
        assert!(matches!(
            v.sections(),
            Err(PassError::BadParameter { name: "thickness", .. })
        ));
    }
}
