//! ISO 9692-1 joint preparations: a typed description of every class, its
//! exact cross-section, and dimensions drawn at random from a seed.
//!
//! ## Cross-section frame
//!
//! `(across, up)` in mm: `across` from the root centre (the middle of the
//! root gap), positive towards the right plate; `up` along the plate normal
//! from the plates' underside (the support's top, `up = 0`). The left plate
//! has thickness `t`; the right one `t + hi-lo` (both rest on the support,
//! so hi-lo raises the right plate's top). Bevel angles are measured from
//! the plate normal; the included angle is their sum. Bead and fill
//! polygons passed to [`Workpiece::deposit`](crate::Workpiece::deposit)
//! use this frame.
//!
//! ## Classes and their ISO 9692-1 reference numbers
//!
//! The reference numbers are those WelDX assigns to its groove types
//! (`weldx.welding.groove.iso_9692_1`): I 1.2.1, V 1.3, Y 1.5, single
//! bevel (HV) 1.9.1, U 1.8, J (HU) 1.11, double V (X, DV) 2.5.1, double
//! bevel (K, DHV) 2.9.1, and for the unprepared T and lap joints 3.1.1 and
//! 3.1.3.

use nalgebra::Point2;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

use crate::SimError;
use crate::polygon::{Polygon, difference, outers};

/// An ISO 9692-1 joint class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum IsoClass {
    /// Square butt: two square faces, gap b.
    I,
    /// Single V: both plates bevelled, no root face.
    V,
    /// Single V with a root face c (Y).
    Y,
    /// Single bevel (½V, HV): the left plate bevelled, the right square.
    SingleBevel,
    /// Single U: both plates with a radiused (R) bottom and walls at β.
    U,
    /// Single J (HU): the left plate radiused, the right square.
    J,
    /// Double V (X, DV): both plates bevelled from both sides, root face in
    /// the middle; the upper half is the side scanned.
    DoubleV,
    /// Double bevel (K, DHV): the left plate bevelled from both sides, the
    /// right square; the upper half is the side scanned.
    DoubleBevel,
    /// T-joint (fillet welds): a web standing on a flange.
    Fillet,
    /// Lap joint: an upper plate lying on a lower one (a fillet corner at
    /// the upper plate's edge).
    Lap,
}

impl IsoClass {
    /// Every class.
    pub const ALL: [IsoClass; 10] = [
        IsoClass::I,
        IsoClass::V,
        IsoClass::Y,
        IsoClass::SingleBevel,
        IsoClass::U,
        IsoClass::J,
        IsoClass::DoubleV,
        IsoClass::DoubleBevel,
        IsoClass::Fillet,
        IsoClass::Lap,
    ];

    /// The ISO 9692-1 reference number (see the module documentation).
    pub fn iso_reference(self) -> &'static str {
        match self {
            IsoClass::I => "1.2.1",
            IsoClass::V => "1.3",
            IsoClass::Y => "1.5",
            IsoClass::SingleBevel => "1.9.1",
            IsoClass::U => "1.8",
            IsoClass::J => "1.11",
            IsoClass::DoubleV => "2.5.1",
            IsoClass::DoubleBevel => "2.9.1",
            IsoClass::Fillet => "3.1.1",
            IsoClass::Lap => "3.1.3",
        }
    }

    /// The name used in JSON (`"single_bevel"`, `"double_v"`, …).
    pub fn key(self) -> &'static str {
        match self {
            IsoClass::I => "i",
            IsoClass::V => "v",
            IsoClass::Y => "y",
            IsoClass::SingleBevel => "single_bevel",
            IsoClass::U => "u",
            IsoClass::J => "j",
            IsoClass::DoubleV => "double_v",
            IsoClass::DoubleBevel => "double_bevel",
            IsoClass::Fillet => "fillet",
            IsoClass::Lap => "lap",
        }
    }

    /// A butt-joint groove (everything but fillet and lap).
    pub fn is_groove(self) -> bool {
        !matches!(self, IsoClass::Fillet | IsoClass::Lap)
    }

    /// Prepared from both sides (X, K): the scanned opening ends at the top
    /// of the root face.
    pub fn is_double_sided(self) -> bool {
        matches!(self, IsoClass::DoubleV | IsoClass::DoubleBevel)
    }

    fn preparations(self) -> (Prep, Prep) {
        use Prep::*;
        match self {
            IsoClass::I | IsoClass::Fillet | IsoClass::Lap => (Square, Square),
            IsoClass::V | IsoClass::Y => (Bevel, Bevel),
            IsoClass::SingleBevel => (Bevel, Square),
            IsoClass::U => (Radiused, Radiused),
            IsoClass::J => (Radiused, Square),
            IsoClass::DoubleV => (DoubleBevel, DoubleBevel),
            IsoClass::DoubleBevel => (DoubleBevel, Square),
        }
    }
}

impl std::fmt::Display for IsoClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.key())
    }
}

/// How one plate's groove face is prepared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Prep {
    Square,
    Bevel,
    Radiused,
    DoubleBevel,
}

/// What the plates rest on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Support {
    /// A table touching the plates' underside: the gap has a floor.
    Table,
    /// Two bars under the plates' outer halves, the table `height` mm
    /// below: the gap is a hole, the table is seen beside the plates one
    /// step lower.
    Bars {
        /// Bar height (mm, > 0).
        height: f64,
    },
}

/// A joint: class, dimensions (mm, rad) and the plates' extent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsoJoint {
    /// The class.
    pub class: IsoClass,
    /// t: the left plate's thickness (the flange of a T, the lower plate of
    /// a lap) (mm).
    pub thickness: f64,
    /// Left and right groove faces' angle from the plate normal (rad): β of
    /// a bevel, the wall above the arc of a U or J; ignored for square faces
    /// (reported as 0). A symmetric V has `α = 2β`.
    pub bevels: (f64, f64),
    /// b: root gap (mm).
    pub root_gap: f64,
    /// c: root face (mm; V and I have none).
    pub root_face: f64,
    /// R: the radius of a U or J bottom (mm).
    pub radius: f64,
    /// Hi-lo: the right plate's top above the left one's (mm).
    pub misalignment: f64,
    /// Width of the left and right plates, from the root (`across = ∓b/2`)
    /// to their outer edges (mm).
    pub plate_widths: (f64, f64),
    /// The web's thickness of a T, the upper plate's of a lap (mm).
    pub second_thickness: f64,
    /// The web's height above the flange of a T (mm).
    pub web_height: f64,
    /// What the plates rest on.
    pub support: Support,
}

/// The polygons of one cross-section.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSection {
    /// The parts (plates, web), counter-clockwise.
    pub plates: Vec<Polygon>,
    /// The supports under the plates (bars), counter-clockwise; empty on a table.
    pub supports: Vec<Polygon>,
    /// The groove opening seen from the scanned side, closed by the line
    /// between the top edges and, at the bottom, by the plates' underside
    /// (`up = 0`) or, for X and K, by the line across the root faces' tops;
    /// empty for fillet and lap joints.
    pub opening: Vec<Polygon>,
    /// The left plate's top edge (for T and lap: the fillet corner).
    pub left_edge: Point2<f64>,
    /// The right plate's top edge (for T: the web's right foot; lap: the
    /// upper plate's top edge).
    pub right_edge: Point2<f64>,
    /// Height of the root face's top on the left (mm).
    pub root_face_top: f64,
}

impl IsoJoint {
    /// A joint of `class` with textbook dimensions: t = 20, α = 60°
    /// (β = 30° for one-sided bevels, 10° walls for U and J), b = 2, c = 1.5
    /// (Y, single bevel, U, J, X, K), R = 6, no hi-lo, 80 mm plates on a
    /// table.
    pub fn nominal(class: IsoClass) -> Self {
        let (bevels, root_face, gap) = match class {
            IsoClass::U | IsoClass::J => ((10f64.to_radians(), 10f64.to_radians()), 1.5, 2.0),
            IsoClass::V => ((30f64.to_radians(), 30f64.to_radians()), 0.0, 2.0),
            IsoClass::I => ((0.0, 0.0), 0.0, 2.0),
            IsoClass::Fillet | IsoClass::Lap => ((0.0, 0.0), 0.0, 0.0),
            _ => ((30f64.to_radians(), 30f64.to_radians()), 1.5, 2.0),
        };
        Self {
            class,
            thickness: if class == IsoClass::I { 8.0 } else { 20.0 },
            bevels,
            root_gap: gap,
            root_face,
            radius: 6.0,
            misalignment: 0.0,
            plate_widths: (80.0, 80.0),
            second_thickness: 10.0,
            web_height: 50.0,
            support: Support::Table,
        }
    }

    /// The bevel actually used on each side (0 on square faces).
    pub fn face_angles(&self) -> (f64, f64) {
        let (l, r) = self.class.preparations();
        let a = |p: Prep, b: f64| if p == Prep::Square { 0.0 } else { b };
        (a(l, self.bevels.0), a(r, self.bevels.1))
    }

    /// Checks every dimension (finite, in range, the parts fit together).
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |name, value: f64, reason| Err(SimError::InvalidParameter { name, value, reason });
        for (name, v) in [
            ("thickness", self.thickness),
            ("plate_widths.0", self.plate_widths.0),
            ("plate_widths.1", self.plate_widths.1),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, v, "must be finite and > 0");
            }
        }
        for (name, v) in [
            ("root_gap", self.root_gap),
            ("root_face", self.root_face),
            ("radius", self.radius),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "must be finite and ≥ 0");
            }
        }
        let (bl, br) = self.face_angles();
        for (name, v) in [("bevels.0", bl), ("bevels.1", br)] {
            if !(v.is_finite() && (0.0..1.4).contains(&v)) {
                return bad(name, v, "must be in [0, 1.4) rad");
            }
        }
        if !(self.misalignment.is_finite() && self.misalignment.abs() < 0.5 * self.thickness) {
            return bad(
                "misalignment",
                self.misalignment,
                "must be finite and below t/2 in size",
            );
        }
        if let Support::Bars { height } = self.support
            && !(height.is_finite() && height > 0.0)
        {
            return bad("support height", height, "must be finite and > 0");
        }
        match self.class {
            IsoClass::Fillet | IsoClass::Lap => {
                for (name, v) in [
                    ("second_thickness", self.second_thickness),
                    ("web_height", self.web_height),
                ] {
                    if !(v.is_finite() && v > 0.0) {
                        return bad(name, v, "must be finite and > 0");
                    }
                }
                let need = if self.class == IsoClass::Fillet {
                    0.5 * self.second_thickness
                } else {
                    1.0
                };
                if self.plate_widths.0 <= need || self.plate_widths.1 <= need {
                    return bad(
                        "plate_widths",
                        self.plate_widths.0.min(self.plate_widths.1),
                        "too narrow",
                    );
                }
                return Ok(());
            }
            IsoClass::I if self.root_gap <= 0.0 => {
                return bad("root_gap", self.root_gap, "an I joint needs a gap > 0");
            }
            _ => {}
        }
        let tmin = self.thickness.min(self.thickness + self.misalignment);
        let (pl, _) = self.class.preparations();
        let used = match pl {
            Prep::Radiused => self.root_face + self.radius * (1.0 - self.bevels.0.max(self.bevels.1).sin()),
            Prep::DoubleBevel => self.root_face + 2.0,
            _ => self.root_face,
        };
        if used >= tmin - 0.5 {
            return bad(
                "root_face",
                self.root_face,
                "root face (and U/J radius) leave no groove in t",
            );
        }
        let (l, r) = self.sides();
        if l.last()
            .is_none_or(|p| p.x <= -self.root_gap / 2.0 - self.plate_widths.0 + 1.0)
            || r.last()
                .is_none_or(|p| p.x >= self.root_gap / 2.0 + self.plate_widths.1 - 1.0)
        {
            return bad(
                "plate_widths",
                self.plate_widths.0.min(self.plate_widths.1),
                "narrower than the groove face",
            );
        }
        Ok(())
    }

    /// One groove face as a polyline from the plate's underside to its top
    /// edge, for the plate on `side` (−1 left, +1 right).
    fn face(&self, prep: Prep, side: f64, bevel: f64, top: f64, chord_mm: f64) -> Polygon {
        let xf = side * 0.5 * self.root_gap;
        let c = self.root_face;
        let mut pts = Vec::new();
        match prep {
            Prep::Square => {
                pts.push(Point2::new(xf, 0.0));
                pts.push(Point2::new(xf, top));
            }
            Prep::Bevel => {
                pts.push(Point2::new(xf, 0.0));
                if c > 0.0 {
                    pts.push(Point2::new(xf, c));
                }
                pts.push(Point2::new(xf + side * (top - c) * bevel.tan(), top));
            }
            Prep::Radiused => {
                pts.push(Point2::new(xf, 0.0));
                if c > 0.0 {
                    pts.push(Point2::new(xf, c));
                }
                // Arc centred R above the root face's top edge, from its
                // lowest point to where its tangent has the wall angle.
                let r = self.radius;
                let end = std::f64::consts::FRAC_PI_2 - bevel;
                let step = 2.0 * (1.0 - chord_mm / r.max(chord_mm)).clamp(-1.0, 1.0).acos();
                let n = ((end / step.max(1e-3)).ceil() as usize).clamp(4, 400);
                for k in 1..=n {
                    let phi = end * k as f64 / n as f64;
                    pts.push(Point2::new(xf + side * r * phi.sin(), c + r - r * phi.cos()));
                }
                let a = *pts.last().unwrap_or(&Point2::new(xf, c));
                pts.push(Point2::new(a.x + side * (top - a.y) * bevel.tan(), top));
            }
            Prep::DoubleBevel => {
                let h = 0.5 * (top - c);
                pts.push(Point2::new(xf + side * h * bevel.tan(), 0.0));
                pts.push(Point2::new(xf, h));
                if c > 0.0 {
                    pts.push(Point2::new(xf, h + c));
                }
                pts.push(Point2::new(xf + side * (top - h - c) * bevel.tan(), top));
            }
        }
        pts
    }

    /// Both groove faces (bottom to top) at the default chord tolerance.
    fn sides(&self) -> (Polygon, Polygon) {
        self.sides_with(DEFAULT_CHORD_MM)
    }

    fn sides_with(&self, chord_mm: f64) -> (Polygon, Polygon) {
        let (pl, pr) = self.class.preparations();
        let (bl, br) = self.face_angles();
        let t = self.thickness;
        (
            self.face(pl, -1.0, bl, t, chord_mm),
            self.face(pr, 1.0, br, t + self.misalignment, chord_mm),
        )
    }

    /// The cross-section's polygons; arcs are polygons whose chords
    /// deviate at most `chord_mm` from the true arc (the truth is that of
    /// the polygons, which is what is rendered).
    pub fn section(&self, chord_mm: f64) -> Result<JointSection, SimError> {
        self.validate()?;
        if !(chord_mm.is_finite() && chord_mm > 0.0) {
            return Err(SimError::InvalidParameter {
                name: "chord_mm",
                value: chord_mm,
                reason: "must be finite and > 0",
            });
        }
        let t = self.thickness;
        let (wl, wr) = self.plate_widths;
        let supports = |x0: f64, x1: f64| match self.support {
            Support::Table => Vec::new(),
            Support::Bars { height } => {
                let q = 0.5 * (x1 - x0);
                vec![
                    rect(x0, -height, x0 + 0.5 * q, 0.0),
                    rect(x1 - 0.5 * q, -height, x1, 0.0),
                ]
            }
        };
        match self.class {
            IsoClass::Fillet => {
                let w = 0.5 * self.second_thickness;
                let plates = vec![rect(-wl, 0.0, wr, t), rect(-w, t, w, t + self.web_height)];
                return Ok(JointSection {
                    plates,
                    supports: supports(-wl, wr),
                    opening: Vec::new(),
                    left_edge: Point2::new(-w, t),
                    right_edge: Point2::new(w, t),
                    root_face_top: t,
                });
            }
            IsoClass::Lap => {
                let t2 = self.second_thickness;
                let plates = vec![rect(-wl, 0.0, wr, t), rect(0.0, t, wr, t + t2)];
                return Ok(JointSection {
                    plates,
                    supports: supports(-wl, wr),
                    opening: Vec::new(),
                    left_edge: Point2::new(0.0, t),
                    right_edge: Point2::new(0.0, t + t2),
                    root_face_top: t,
                });
            }
            _ => {}
        }
        let (l, r) = self.sides_with(chord_mm);
        let tr = t + self.misalignment;
        let (xlo, xro) = (-0.5 * self.root_gap - wl, 0.5 * self.root_gap + wr);
        let mut left = vec![Point2::new(xlo, 0.0)];
        left.extend(l.iter().copied());
        left.push(Point2::new(xlo, t));
        let mut right = vec![Point2::new(xro, tr)];
        right.extend(r.iter().rev().copied());
        right.push(Point2::new(xro, 0.0));
        let (le, re) = (*l.last().unwrap_or(&left[0]), *r.last().unwrap_or(&right[0]));
        let (zl, zr) = if self.class.is_double_sided() {
            let h = 0.5 * (t - self.root_face) + self.root_face;
            let hr = if self.class == IsoClass::DoubleV {
                0.5 * (tr - self.root_face) + self.root_face
            } else {
                h
            };
            (h, hr)
        } else {
            (0.0, 0.0)
        };
        let hull = vec![
            Point2::new(le.x, zl),
            Point2::new(re.x, zr),
            Point2::new(re.x, tr),
            Point2::new(le.x, t),
        ];
        let plates = vec![left, right];
        let opening = outers(&difference(&[hull], &plates));
        Ok(JointSection {
            plates,
            supports: supports(xlo, xro),
            opening,
            left_edge: le,
            right_edge: re,
            root_face_top: if self.class.is_double_sided() {
                zl
            } else if self.class == IsoClass::I {
                0.0
            } else {
                self.root_face
            },
        })
    }

    /// Draws a joint of `class` with dimensions uniform in `ranges`, from
    /// `seed` (the same seed gives the same joint).
    ///
    /// Class rules on top of the ranges: V has no root face and Y one of at
    /// least 0.5 mm; I has a gap of at least 1 mm and t ≤ 12 mm; a U or J
    /// wall angle comes from `wall_angle`, and t ≥ c + R + 2; X and K have
    /// t ≥ c + 6; bevels of V, Y and X are symmetric (β = α/2), the single
    /// bevel and K draw β from half the included-angle range; T webs and
    /// lap plates draw their thickness from `second_thickness_mm`. Plates
    /// reach `plate_margin_mm` beyond the groove's top edge (so plate edges
    /// and the table beside them are in view of a sensor over the groove),
    /// and rest on bars (the gap a hole) with probability `bars_probability`.
    /// A V, Y, single bevel, U, J, X or K is closed (b = 0) with probability
    /// `closed_probability`, decided from a stream of its own after every
    /// other draw: a joint left open has the dimensions it had without it.
    ///
    /// ```
    /// use weldscan_sim::{IsoClass, IsoJoint, JointRanges};
    /// let j = IsoJoint::random(IsoClass::Y, &JointRanges::default(), 7)?;
    /// assert!((6.0..=40.0).contains(&j.thickness) && j.root_face >= 0.5);
    /// assert_eq!(j, IsoJoint::random(IsoClass::Y, &JointRanges::default(), 7)?);
    /// # Ok::<(), weldscan_sim::SimError>(())
    /// ```
    pub fn random(class: IsoClass, ranges: &JointRanges, seed: u64) -> Result<Self, SimError> {
        ranges.validate()?;
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut u = |(lo, hi): (f64, f64)| if hi > lo { rng.random_range(lo..=hi) } else { lo };
        let c_frac = u((0.0, 1.0));
        let c = ranges.root_face_mm.0 + c_frac * (ranges.root_face_mm.1 - ranges.root_face_mm.0);
        let b = u(ranges.root_gap_mm);
        let rad = u(ranges.radius_mm);
        let half = u((0.5 * ranges.included_angle.0, 0.5 * ranges.included_angle.1));
        let wall = u(ranges.wall_angle);
        let t_any = u((0.0, 1.0));
        let m = u(ranges.misalignment_mm) * if u((0.0, 1.0)) < 0.5 { -1.0 } else { 1.0 };
        let margins = (u(ranges.plate_margin_mm), u(ranges.plate_margin_mm));
        let second = u(ranges.second_thickness_mm);
        let web_height = u((30.0, 60.0));
        let bars = u((0.0, 1.0)) < ranges.bars_probability;
        let bar_height = u((30.0, 80.0));
        let (tlo, thi) = ranges.thickness_mm;
        let t_in = |lo: f64, hi: f64| {
            let lo = lo.max(tlo).min(thi);
            let hi = hi.min(thi).max(lo);
            lo + t_any * (hi - lo)
        };
        let mut j = Self {
            class,
            thickness: t_in(tlo, thi),
            bevels: (half, half),
            root_gap: b,
            root_face: c,
            radius: rad,
            misalignment: m,
            plate_widths: (0.0, 0.0),
            second_thickness: second,
            web_height,
            support: if bars {
                Support::Bars { height: bar_height }
            } else {
                Support::Table
            },
        };
        match class {
            IsoClass::I => {
                j.root_gap = b.max(ranges.root_gap_mm.1.min(1.0));
                j.root_face = 0.0;
                j.thickness = t_in(tlo, 12.0);
            }
            IsoClass::V => j.root_face = 0.0,
            IsoClass::Y => {
                let (lo, hi) = ranges.root_face_mm;
                let lo = lo.max(0.5).min(hi);
                j.root_face = lo + c_frac * (hi - lo);
            }
            IsoClass::U | IsoClass::J => {
                j.bevels = (wall, wall);
                j.thickness = t_in(c + rad + 2.0, thi);
            }
            IsoClass::DoubleV | IsoClass::DoubleBevel => j.thickness = t_in(c + 6.0, thi),
            IsoClass::Fillet | IsoClass::Lap => {
                j.root_gap = 0.0;
                j.root_face = 0.0;
                j.misalignment = 0.0;
                j.bevels = (0.0, 0.0);
            }
            IsoClass::SingleBevel => {}
        }
        let mut closing = Xoshiro256PlusPlus::seed_from_u64(seed ^ CLOSED_STREAM);
        let closed: f64 = closing.random_range(0.0..1.0);
        if class.is_groove() && class != IsoClass::I && closed < ranges.closed_probability {
            j.root_gap = 0.0;
        }
        j.misalignment = j.misalignment.clamp(-0.25 * j.thickness, 0.25 * j.thickness);
        // Plate widths: the groove face's run plus the margin.
        let (l, r) = j.sides();
        let run_l = l.iter().map(|p| -p.x - 0.5 * j.root_gap).fold(0.0, f64::max);
        let run_r = r.iter().map(|p| p.x - 0.5 * j.root_gap).fold(0.0, f64::max);
        j.plate_widths = if class.is_groove() {
            (run_l + margins.0, run_r + margins.1)
        } else {
            (0.5 * second + margins.0 + 10.0, 0.5 * second + margins.1 + 10.0)
        };
        j.validate()?;
        Ok(j)
    }
}

/// Mixed into the seed of [`IsoJoint::random`]'s stream that decides a
/// closed root, so that decision is independent of the dimensions' draws.
const CLOSED_STREAM: u64 = 0xc105_ed00_b0b0_0000;

/// Default chord tolerance of arcs in cross-sections (mm).
pub const DEFAULT_CHORD_MM: f64 = 0.002;

fn rect(x0: f64, z0: f64, x1: f64, z1: f64) -> Polygon {
    vec![
        Point2::new(x0, z0),
        Point2::new(x1, z0),
        Point2::new(x1, z1),
        Point2::new(x0, z1),
    ]
}

/// Ranges of the random dimensions of [`IsoJoint::random`] (uniform
/// draws; lengths mm, angles rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointRanges {
    /// t (default 6–40 mm).
    pub thickness_mm: (f64, f64),
    /// α of V, Y and X; halved for one bevel (default 30°–90°).
    pub included_angle: (f64, f64),
    /// The straight wall of U and J above the arc (default 5°–20°).
    pub wall_angle: (f64, f64),
    /// b (default 0–4 mm; b = 0 also with `closed_probability`).
    pub root_gap_mm: (f64, f64),
    /// c (default 0–3 mm).
    pub root_face_mm: (f64, f64),
    /// R (default 3–8 mm).
    pub radius_mm: (f64, f64),
    /// |hi-lo| (default 0–2 mm; the sign is drawn too).
    pub misalignment_mm: (f64, f64),
    /// Plate top beyond the groove's top edge (default 15–60 mm).
    pub plate_margin_mm: (f64, f64),
    /// Web of a T, upper plate of a lap (default 6–20 mm).
    pub second_thickness_mm: (f64, f64),
    /// Probability of plates on bars, the gap a hole (default 0.5).
    pub bars_probability: f64,
    /// Probability (0–1) that a V, Y, single bevel, U, J, X or K is closed,
    /// b = 0, its root faces (or a V's flanks) touching (default 0.15: ISO
    /// 9692-1 gives b ≤ 4 or 0–3 mm for these classes, and a closed root is
    /// a common preparation, on backing or for partial penetration; at 0.15
    /// a class of 20 scenes has about three closed ones, the rest keep b drawn
    /// from `root_gap_mm`). An I keeps its gap of at least 1 mm, T and lap
    /// have none.
    pub closed_probability: f64,
}

impl Default for JointRanges {
    fn default() -> Self {
        Self {
            thickness_mm: (6.0, 40.0),
            included_angle: (30f64.to_radians(), 90f64.to_radians()),
            wall_angle: (5f64.to_radians(), 20f64.to_radians()),
            root_gap_mm: (0.0, 4.0),
            root_face_mm: (0.0, 3.0),
            radius_mm: (3.0, 8.0),
            misalignment_mm: (0.0, 2.0),
            plate_margin_mm: (15.0, 60.0),
            second_thickness_mm: (6.0, 20.0),
            bars_probability: 0.5,
            closed_probability: 0.15,
        }
    }
}

impl JointRanges {
    /// Checks that every range is finite, ordered and physically possible.
    pub fn validate(&self) -> Result<(), SimError> {
        let check = |name: &'static str, (lo, hi): (f64, f64), min: f64, max: f64| {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi && lo >= min && hi <= max) {
                Err(SimError::InvalidParameter {
                    name,
                    value: if lo.is_finite() && lo >= min { hi } else { lo },
                    reason: "range must be finite, ordered and within its physical bounds",
                })
            } else {
                Ok(())
            }
        };
        check("thickness_mm", self.thickness_mm, 1.0, 500.0)?;
        check("included_angle", self.included_angle, 0.0, 2.6)?;
        check("wall_angle", self.wall_angle, 0.0, 1.2)?;
        check("root_gap_mm", self.root_gap_mm, 0.0, 50.0)?;
        check("root_face_mm", self.root_face_mm, 0.0, 50.0)?;
        check("radius_mm", self.radius_mm, 0.5, 100.0)?;
        check("misalignment_mm", self.misalignment_mm, 0.0, 50.0)?;
        check("plate_margin_mm", self.plate_margin_mm, 2.0, 1000.0)?;
        check("second_thickness_mm", self.second_thickness_mm, 1.0, 500.0)?;
        check(
            "bars_probability",
            (self.bars_probability, self.bars_probability),
            0.0,
            1.0,
        )?;
        check(
            "closed_probability",
            (self.closed_probability, self.closed_probability),
            0.0,
            1.0,
        )
    }
}
