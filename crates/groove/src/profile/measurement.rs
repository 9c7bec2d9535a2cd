//! The measured groove and its parameters.

use nalgebra::Point2;

use super::{FillSurface, Segment, ThicknessUnseen};
use crate::GrooveParameter;

/// The joint seen in a profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointClass {
    /// Two flanks sloping towards each other.
    SingleV,
    /// One sloping flank and one (nearly) square face.
    SingleBevel,
    /// A fillet (T or corner) joint: two straight legs meeting at a concave
    /// corner, scanned from the side ([`measure_fillet`](crate::measure_fillet)).
    Fillet,
    /// Two walls joined by a rounded bottom (a circular arc on each side,
    /// the walls tangent to them): the U preparation.
    U,
    /// One rounded wall (an arc with its wall tangent) and one square face:
    /// the J (HU) preparation.
    J,
    /// Square butt (I): two square faces with a gap between the plate
    /// tops, no flanks.
    SquareButt,
}

impl JointClass {
    /// The class's name in WelDX's ISO 9692-1 groove types (`"VGroove"`,
    /// `"HVGroove"` for the single bevel, `"UGroove"`, `"FFGroove"`).
    pub fn weldx_name(self) -> &'static str {
        match self {
            JointClass::SingleV => "VGroove",
            JointClass::SingleBevel => "HVGroove",
            JointClass::U => "UGroove",
            JointClass::Fillet => "FFGroove",
            JointClass::J => "HUGroove",
            JointClass::SquareButt => "IGroove",
        }
    }

    /// The ISO 9692-1 reference numbers WelDX lists for the class's groove
    /// type (a single V is 1.3, or 1.5 with a root face; for the fillet the
    /// T joint's 3.1.1 of WelDX's FF-groove; `"IGroove"` 1.2.1, `"HUGroove"` 1.11).
    ///
    /// ```
    /// use weldscan_groove::JointClass;
    /// assert_eq!(JointClass::SingleV.iso_9692_1_numbers(), ["1.3", "1.5"]);
    /// ```
    pub fn iso_9692_1_numbers(self) -> &'static [&'static str] {
        match self {
            JointClass::SingleV => &["1.3", "1.5"],
            JointClass::SingleBevel => &["1.9.1", "1.9.2", "2.8"],
            JointClass::U => &["1.8"],
            JointClass::Fillet => &["3.1.1"],
            JointClass::J => &["1.11"],
            JointClass::SquareButt => &["1.2.1"],
        }
    }
}

/// Why a profile's class is not decided: what it shows fits two classes
/// ([`GrooveMeasurement::class_undecided`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClassUndecided {
    /// A fill covers the groove's bottom and the plates' underside is not
    /// seen (plates on bars, no support in view): the flanks seen above the
    /// fill are a V's (single bevel's) and a U's (J's) walls alike. What
    /// tells them apart lies under the fill (a V's flanks meet at its root,
    /// a U's walls end on arcs), or is the plates' thickness (a U's walls,
    /// continued, pass the underside farther apart than a root gap). The
    /// measurement's `class` is the flank reading (single V or single
    /// bevel); `or` the rounded-root class the groove may be as well.
    RootUnderFill {
        /// The other class the profile fits (U for a single V, J for a
        /// single bevel).
        or: JointClass,
    },
}

/// Parameters of a groove in one profile. Lengths in mm, angles in rad,
/// points in the profile frame `(s, h)`.
#[derive(Debug, Clone, PartialEq)]
pub struct GrooveMeasurement {
    /// The joint's class.
    pub class: JointClass,
    /// Top edge of the left plate.
    pub left_edge: Point2<f64>,
    /// Top edge of the right plate.
    pub right_edge: Point2<f64>,
    /// Root: the intersection of the flank lines; the lowest point of the
    /// bottom arc for a U.
    pub root: Point2<f64>,
    /// Distance between the top edges along the left plate top (the
    /// groove's width; hi-lo does not add to it).
    pub top_width: f64,
    /// Distance of the root (or of the midpoint of the flank ends, with a
    /// root gap) below the left plate top; 0 for a square butt whose gap
    /// shows no floor and whose support is not seen
    /// ([`value`](Self::value) gives `None` for depth and area then).
    pub depth: f64,
    /// Left flank's angle from the normal of the left plate top.
    pub left_bevel: f64,
    /// Right flank's angle from the normal of the right plate top.
    pub right_bevel: f64,
    /// Angle between the flanks.
    pub included_angle: f64,
    /// Distance between the flanks' lower ends along the plate top (0 when
    /// the flanks meet).
    pub root_gap: f64,
    /// Height of the flank ends above the floor seen through the gap, when seen.
    pub root_face: Option<f64>,
    /// Radius of a U's bottom arc (mm); `None` for other joints.
    pub bottom_radius: Option<f64>,
    /// Right top minus left top, measured along the left top's normal at the
    /// groove centre.
    pub misalignment: f64,
    /// Cross-section area between the edge chord and the flanks (mm²).
    pub area: f64,
    /// Plate thickness: plate top to the surface beside the plates, when the
    /// plates rest on it (else to the floor seen under the groove); `None`
    /// when their underside is not seen ([`Self::thickness_unseen`] says why).
    pub thickness: Option<f64>,
    /// Why there is no thickness (`Some` exactly when `thickness` is `None`).
    pub thickness_unseen: Option<ThicknessUnseen>,
    /// The fill surface of a partly filled groove (earlier passes, tacks),
    /// `None` for an empty one; see [`Self::fill_surface`].
    pub fill: Option<FillSurface>,
    /// Midpoint of the edges.
    pub centre: Point2<f64>,
    /// First-order standard errors, per parameter in internal units (mm,
    /// mm², rad): of an empty V, Y or single bevel from its model fit's
    /// covariance (hi-lo and thickness from the line fits), of the other
    /// joints from the line fits; read them with
    /// [`standard_error`](Self::standard_error). A single bevel's width and
    /// area also carry the square edge's sampling (a column spacing over √12).
    pub(crate) standard_errors: ParameterValues,
    /// Whether the depth was seen (see [`depth`](Self::depth)).
    pub(crate) depth_seen: bool,
    /// Whether the walls (flanks) were seen: `false` for a partly filled
    /// groove whose walls show too few samples to be fitted (see
    /// [`walls_seen`](Self::walls_seen)).
    pub(crate) walls_seen: bool,
    /// Whether the flanks' lower ends were seen: `false` for a single
    /// bevel whose steep flank reaches its square face only in runs of
    /// samples with holes between them, its lower end in a hole (depth,
    /// area, root gap and root face are not measured; see
    /// [`value`](Self::value)).
    pub(crate) root_seen: bool,
    /// Why the class is not decided, if so (see
    /// [`class_undecided`](Self::class_undecided)).
    pub(crate) class_undecided: Option<ClassUndecided>,
    /// The straight pieces.
    pub segments: Vec<Segment>,
}

/// One optional value per [`GrooveParameter`], in internal units (boxed:
/// a [`Joint`](crate::Joint) stays small).
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct ParameterValues(Box<[Option<f64>; GrooveParameter::ALL.len()]>);

impl ParameterValues {
    /// The value of `p`.
    pub(crate) fn get(&self, p: GrooveParameter) -> Option<f64> {
        self.0[p as usize]
    }

    /// Sets the value of `p`.
    pub(crate) fn set(&mut self, p: GrooveParameter, v: Option<f64>) {
        self.0[p as usize] = v;
    }
}

impl GrooveMeasurement {
    /// The value of a parameter in its JSON unit (mm, mm², degrees; see
    /// [`GrooveParameter::key`]); `None` when the profile does not show it
    /// (no support: no thickness; no floor seen: no root face; no rounded
    /// bottom: no radius; walls not seen ([`walls_seen`](Self::walls_seen)):
    /// no bevels, included angle, root gap, root face or radius; a single
    /// bevel's flank seen down to its square face only in runs of samples,
    /// its lower end not seen: no depth, area, root gap or root face).
    ///
    /// ```
    /// use nalgebra::Point2;
    /// use weldscan_groove::{measure_profile, GrooveParameter, GrooveParams};
    /// let profile: Vec<Point2<f64>> = (0..=400)
    ///     .map(|i| -40.0 + 0.2 * i as f64)
    ///     .map(|s: f64| Point2::new(s, if s.abs() < 10.0 { -10.0 + s.abs() } else { 0.0 }))
    ///     .collect();
    /// let m = measure_profile(&profile, &GrooveParams::default())?;
    /// assert!((m.value(GrooveParameter::IncludedAngle).unwrap() - 90.0).abs() < 1e-9);
    /// assert_eq!(m.value(GrooveParameter::Thickness), None);
    /// # Ok::<(), weldscan_groove::GrooveError>(())
    /// ```
    pub fn value(&self, p: GrooveParameter) -> Option<f64> {
        let internal = match p {
            GrooveParameter::Thickness => self.thickness,
            GrooveParameter::TopWidth => Some(self.top_width),
            GrooveParameter::Depth => (self.depth_seen && self.root_seen).then_some(self.depth),
            GrooveParameter::LeftBevel => self.walls_seen.then_some(self.left_bevel),
            GrooveParameter::RightBevel => self.walls_seen.then_some(self.right_bevel),
            GrooveParameter::IncludedAngle => self.walls_seen.then_some(self.included_angle),
            GrooveParameter::RootGap => (self.walls_seen && self.root_seen).then_some(self.root_gap),
            GrooveParameter::RootFace => self.root_face.filter(|_| self.walls_seen && self.root_seen),
            GrooveParameter::Area => (self.depth_seen && self.root_seen).then_some(self.area),
            GrooveParameter::Misalignment => Some(self.misalignment),
            GrooveParameter::BottomRadius => self.bottom_radius.filter(|_| self.walls_seen),
        };
        internal.map(|v| p.to_json_unit(v))
    }

    /// Whether the groove's walls were seen. `false` for a partly filled U
    /// or J whose steep walls show too few samples to be fitted (seen from
    /// above, a wall 5°–20° from the plate normal often shows none): its
    /// class is read from where the fill meets the plates, and the bevels,
    /// included angle, root gap, root face and radius under the fill are
    /// not measured ([`value`](Self::value) gives `None`; the fields
    /// `left_bevel` and `right_bevel` then hold each wall's steepest
    /// bound, the angle from the edge to the nearest fill sample, 0 for a
    /// J's square face). `true` for every other groove.
    pub fn walls_seen(&self) -> bool {
        self.walls_seen
    }

    /// `Some` when the profile fits two classes and shows nothing that
    /// tells them apart ([`ClassUndecided`]): [`class`](Self::class) is
    /// then one of them, not a decision; the parameters seen (top width,
    /// bevels and included angle of the flanks above the fill, hi-lo, the
    /// fill) are measured all the same. `None` when the class is decided.
    pub fn class_undecided(&self) -> Option<ClassUndecided> {
        self.class_undecided
    }

    /// The first-order standard error of a parameter, in its JSON unit;
    /// `None` when the value is `None` or its error is not propagated.
    pub fn standard_error(&self, p: GrooveParameter) -> Option<f64> {
        self.value(p)?;
        self.standard_errors.get(p).map(|v| p.to_json_unit(v))
    }
}
