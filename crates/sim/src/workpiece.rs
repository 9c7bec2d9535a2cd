//! A workpiece: an [`IsoJoint`] swept along a straight or bent seam, with
//! earlier passes, tack welds and deposited beads in its groove, its mesh,
//! and the exact truth of every cross-section.
//!
//! The seam runs through the workpiece origin; arc length `s` is measured
//! from there (the seam covers `−length/2 ≤ s ≤ length/2`). The section at
//! `s` is the plane normal to the seam's tangent; its `(across, up)` frame
//! is the joint's (see [`crate::iso`]'s documentation): `across` horizontal
//! and normal to the tangent, `up` the plate normal (workpiece +z).

use nalgebra::{Isometry3, Matrix3, Point2, Translation3, Vector3};
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

use crate::iso::{IsoClass, IsoJoint, JointSection, Support};
use crate::polygon::{Polygon, clean, difference, intersection, is_simple, outers, region_area, signed_area, union};
use crate::{Mesh, SimError};

/// The seam's path in the plate plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SeamPath {
    /// Along workpiece +y.
    Straight {
        /// Length (mm).
        length: f64,
    },
    /// A circular arc in the plate plane, tangent to +y at the origin; its
    /// centre lies at `across = radius` (positive: the right plate on the
    /// inside of the bend; negative: the left one).
    Bent {
        /// Signed radius of curvature (mm, |radius| ≥ 1).
        radius: f64,
        /// Arc length (mm).
        length: f64,
    },
    /// A saddle, as where a branch pipe meets a main pipe: in plan the arc
    /// of [`SeamPath::Bent`], and the seam rising out of the plate plane
    /// by `rise · (1 − cos 2θ) / 2` at plan angle `θ = s / radius` (two
    /// highs and two lows per turn). Arc length `s` is measured in plan;
    /// `across` stays horizontal, `up` tilts with the seam's slope.
    Saddle {
        /// Signed plan radius (mm, |radius| ≥ 1), as for `Bent`.
        radius: f64,
        /// Height (mm, ≥ 0) of the saddle's highs above its lows.
        rise: f64,
        /// Plan arc length (mm).
        length: f64,
    },
}

impl SeamPath {
    /// The seam's length (mm).
    pub fn length(&self) -> f64 {
        match *self {
            SeamPath::Straight { length } | SeamPath::Bent { length, .. } | SeamPath::Saddle { length, .. } => length,
        }
    }

    /// Curvature (1/mm, signed like the radius; 0 when straight; in plan
    /// for a saddle).
    pub fn curvature(&self) -> f64 {
        self.plan_radius().map_or(0.0, |r| 1.0 / r)
    }

    /// The signed plan radius of a bent or saddle seam.
    fn plan_radius(&self) -> Option<f64> {
        match *self {
            SeamPath::Straight { .. } => None,
            SeamPath::Bent { radius, .. } | SeamPath::Saddle { radius, .. } => Some(radius),
        }
    }

    fn validate(&self) -> Result<(), SimError> {
        let l = self.length();
        if !(l.is_finite() && l > 0.0) {
            return Err(SimError::InvalidParameter {
                name: "seam length",
                value: l,
                reason: "must be finite and > 0",
            });
        }
        if let SeamPath::Saddle { rise, .. } = *self
            && !(rise.is_finite() && rise >= 0.0)
        {
            return Err(SimError::InvalidParameter {
                name: "saddle rise",
                value: rise,
                reason: "must be finite and ≥ 0",
            });
        }
        if let Some(radius) = self.plan_radius()
            && !(radius.is_finite() && radius.abs() >= 1.0 && l < 1.8 * std::f64::consts::PI * radius.abs())
        {
            return Err(SimError::InvalidParameter {
                name: "seam radius",
                value: radius,
                reason: "must be finite, ≥ 1 mm in size, and the arc shorter than 0.9 turns",
            });
        }
        Ok(())
    }

    /// The section frame at arc length `s`: maps the section's point
    /// `(across, 0, up)` into the workpiece frame (x across, y along the
    /// tangent, z up).
    ///
    /// ```
    /// use nalgebra::Point3;
    /// use weldscan_sim::SeamPath;
    /// let arc = SeamPath::Bent { radius: 50.0, length: 60.0 };
    /// let f = arc.workpiece_from_section(50.0 * std::f64::consts::FRAC_PI_2 / 3.0);
    /// // every section's across line passes through the bend's centre
    /// let centre = f * Point3::new(50.0, 0.0, 0.0);
    /// assert!((centre - Point3::new(50.0, 0.0, 0.0)).norm() < 1e-9);
    /// ```
    pub fn workpiece_from_section(&self, s: f64) -> Isometry3<f64> {
        match *self {
            SeamPath::Straight { .. } => Isometry3::translation(0.0, s, 0.0),
            SeamPath::Bent { radius, .. } => {
                let th = s / radius;
                let (sn, cs) = th.sin_cos();
                let across = Vector3::new(cs, -sn, 0.0);
                let tangent = Vector3::new(sn, cs, 0.0);
                let r = Matrix3::from_columns(&[across, tangent, Vector3::z()]);
                let rot = weldscan_kinematics::quaternion_from_rotation(&nalgebra::Rotation3::from_matrix_unchecked(r));
                Isometry3::from_parts(Translation3::new(radius * (1.0 - cs), radius * sn, 0.0), rot)
            }
            SeamPath::Saddle { radius, rise, .. } => {
                let th = s / radius;
                let (sn, cs) = th.sin_cos();
                let across = Vector3::new(cs, -sn, 0.0);
                // d/ds of (R(1 − cos θ), R sin θ, rise (1 − cos 2θ)/2).
                let tangent = Vector3::new(sn, cs, rise * (2.0 * th).sin() / radius).normalize();
                let up = across.cross(&tangent);
                let r = Matrix3::from_columns(&[across, tangent, up]);
                let rot = weldscan_kinematics::quaternion_from_rotation(&nalgebra::Rotation3::from_matrix_unchecked(r));
                let z = 0.5 * rise * (1.0 - (2.0 * th).cos());
                Isometry3::from_parts(Translation3::new(radius * (1.0 - cs), radius * sn, z), rot)
            }
        }
    }

    /// Arc lengths of the sweep's rings from `s0` to `s1`: the ends, and
    /// on a bend enough between them that chords over a section reaching
    /// `reach` mm across stay within `chord_mm` of the arcs.
    fn stations(&self, s0: f64, s1: f64, reach: f64, chord_mm: f64) -> Vec<f64> {
        let n = match self.plan_radius() {
            None => 1,
            Some(radius) => {
                let r = radius.abs() + reach;
                let dth = 2.0 * (1.0 - chord_mm / r).clamp(-1.0, 1.0).acos();
                (((s1 - s0) / radius.abs() / dth.max(1e-4)).ceil() as usize).clamp(1, 5000)
            }
        };
        (0..=n).map(|k| s0 + (s1 - s0) * k as f64 / n as f64).collect()
    }
}

/// Material in the groove: an earlier pass, a tack weld or a deposited
/// bead, as a cross-section polygon in the joint's `(across, up)` frame
/// swept along part of the seam.
#[derive(Debug, Clone, PartialEq)]
pub struct Bead {
    /// The cross-section (mm, simple, counter-clockwise).
    pub section: Polygon,
    /// Arc-length interval covered (mm), `None` for the whole seam.
    pub span: Option<(f64, f64)>,
}

impl Bead {
    fn covers(&self, s: f64) -> bool {
        self.span.is_none_or(|(a, b)| (a..=b).contains(&s))
    }
}

/// Most spatter droplets [`Workpiece::add_spatter`] adds at once.
const MAX_SPATTER: usize = 100_000;

/// Pieces of a deposit smaller than this (mm²) are rounding slivers of the
/// polygon overlay along shared edges, not material.
pub const SLIVER_MM2: f64 = 1e-4;

/// Random deviation of a deposited bead from its plan.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DepositionParams {
    /// Largest relative area deviation: the area factor is drawn uniform
    /// in `[1 − a, 1 + a]` (0 ≤ a < 1; default 0.1).
    pub area_deviation: f64,
    /// Largest across shift (mm, uniform in `[−d, d]`, ≥ 0; default 0.3).
    pub position_deviation_mm: f64,
    /// Seed of the draws.
    pub seed: u64,
}

impl Default for DepositionParams {
    fn default() -> Self {
        Self {
            area_deviation: 0.1,
            position_deviation_mm: 0.3,
            seed: 0,
        }
    }
}

/// What [`Workpiece::deposit`] put into the joint.
#[derive(Debug, Clone, PartialEq)]
pub struct Deposit {
    /// The polygons added (mm): the bead as deposited (it may overlap what
    /// was there already), then the voids it closed over.
    pub added: Vec<Polygon>,
    /// Area of the planned bead polygon (mm²).
    pub planned_area: f64,
    /// Area factor drawn (deposited polygon area / planned).
    pub area_factor: f64,
    /// Across shift drawn (mm).
    pub shift_mm: f64,
    /// Area the joint gained (mm²): the area of `added`.
    pub added_area: f64,
}

/// The exact truth of one cross-section (mm, rad). Fields that do not
/// apply to the class are `None`.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionTruth {
    /// The class.
    pub class: IsoClass,
    /// Arc length of the section along the seam (mm).
    pub s: f64,
    /// Seam curvature there (1/mm).
    pub curvature: f64,
    /// t (left plate; flange of a T; lower plate of a lap).
    pub thickness: f64,
    /// Horizontal distance between the top edges.
    pub top_width: Option<f64>,
    /// Left plate top to the root face's top (X, K: of the upper half).
    pub depth: Option<f64>,
    /// Left groove face from the plate normal (0 for a square face).
    pub left_bevel: Option<f64>,
    /// Right groove face from the plate normal.
    pub right_bevel: Option<f64>,
    /// Angle between the groove faces (90° for T and lap corners).
    pub included_angle: Option<f64>,
    /// b.
    pub root_gap: Option<f64>,
    /// c (`None` for I, T, lap).
    pub root_face: Option<f64>,
    /// R of U and J.
    pub radius: Option<f64>,
    /// Hi-lo (right top above left top).
    pub misalignment: f64,
    /// Area of the empty opening (mm²; see [`JointSection::opening`]):
    /// for one-sided preparations down to the plates' underside, the gap
    /// between the root faces included.
    pub area: Option<f64>,
    /// Area of the empty opening above the root faces' tops (mm²): `area`
    /// less the gap between the root faces (b × c of one-sided
    /// preparations with a root face; equal to `area` otherwise). What a
    /// sensor above the groove sees of it when the gap is a hole: the
    /// groove crate's area counts the gap only down to a floor it sees.
    pub area_above_root: Option<f64>,
    /// Area of the opening still unfilled at this section (mm²).
    pub remaining_area: Option<f64>,
    /// Left plate top to the fill surface at the groove's centre line, when
    /// passes or tacks lie in the groove here (mm).
    pub fill_depth: Option<f64>,
    /// Distance (mm) along the seam to the nearest end of a partial bead
    /// (tack), `None` without partial beads: a laser line crosses a range
    /// of `s`, so sections close to a tack's end are ambiguous.
    pub bead_end_distance: Option<f64>,
    /// Left top edge (T, lap: the fillet corner) in `(across, up)`.
    pub left_edge: Point2<f64>,
    /// Right top edge in `(across, up)`.
    pub right_edge: Point2<f64>,
}

impl SectionTruth {
    /// `(JSON name, value)` of every parameter that applies, in the names of
    /// the groove crate's parameters: lengths in mm, areas in mm², angles
    /// in degrees (`thickness_mm`, `top_width_mm`, `depth_mm`,
    /// `left_bevel_deg`, `right_bevel_deg`, `included_angle_deg`,
    /// `root_gap_mm`, `root_face_mm`, `bottom_radius_mm`, `misalignment_mm`,
    /// `area_mm2`, `area_above_root_mm2`, `remaining_area_mm2`,
    /// `fill_depth_mm`).
    pub fn entries(&self) -> Vec<(&'static str, f64)> {
        let deg = |v: Option<f64>| v.map(f64::to_degrees);
        [
            ("thickness_mm", Some(self.thickness)),
            ("top_width_mm", self.top_width),
            ("depth_mm", self.depth),
            ("left_bevel_deg", deg(self.left_bevel)),
            ("right_bevel_deg", deg(self.right_bevel)),
            ("included_angle_deg", deg(self.included_angle)),
            ("root_gap_mm", self.root_gap),
            ("root_face_mm", self.root_face),
            ("bottom_radius_mm", self.radius),
            ("misalignment_mm", Some(self.misalignment)),
            ("area_mm2", self.area),
            ("area_above_root_mm2", self.area_above_root),
            ("remaining_area_mm2", self.remaining_area),
            ("fill_depth_mm", self.fill_depth),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| (k, v)))
        .collect()
    }
}

/// A joint along a seam with the material in its groove.
#[derive(Debug, Clone, PartialEq)]
pub struct Workpiece {
    /// The joint (the same along the whole seam).
    pub joint: IsoJoint,
    /// The seam.
    pub seam: SeamPath,
    /// Earlier passes, tacks and deposited beads, in the order laid.
    pub beads: Vec<Bead>,
    /// Spatter: droplets on the plate tops beside the groove (rendered,
    /// not part of the groove's truth; [`Workpiece::add_spatter`]).
    pub spatter: Vec<Bead>,
    /// Chord tolerance of arcs in sections and along bends (mm).
    pub chord_mm: f64,
    section: JointSection,
}

impl Workpiece {
    /// A workpiece with an empty groove; checks that the joint fits inside
    /// the bend (every part closer to the bend's centre than |radius|).
    pub fn new(joint: IsoJoint, seam: SeamPath) -> Result<Self, SimError> {
        seam.validate()?;
        let chord_mm = crate::iso::DEFAULT_CHORD_MM;
        let section = joint.section(chord_mm)?;
        if let Some(radius) = seam.plan_radius() {
            let inner = section
                .plates
                .iter()
                .chain(&section.supports)
                .flatten()
                .map(|p| p.x * radius.signum())
                .fold(f64::MIN, f64::max);
            if inner + 20.0 >= radius.abs() {
                return Err(SimError::InvalidParameter {
                    name: "seam radius",
                    value: radius,
                    reason: "the plates on the inside of the bend reach within 20 mm of its centre",
                });
            }
        }
        Ok(Self {
            joint,
            seam,
            beads: Vec::new(),
            spatter: Vec::new(),
            chord_mm,
            section,
        })
    }

    /// The joint's cross-section polygons.
    pub fn section(&self) -> &JointSection {
        &self.section
    }

    /// Parts, supports and the beads covering `s`.
    fn material_at(&self, s: f64) -> Vec<Polygon> {
        let mut m: Vec<Polygon> = self.section.plates.clone();
        m.extend(self.beads.iter().filter(|b| b.covers(s)).map(|b| b.section.clone()));
        m
    }

    fn check_span(&self, span: Option<(f64, f64)>) -> Result<(), SimError> {
        let h = 0.5 * self.seam.length();
        if let Some((a, b)) = span
            && !(a.is_finite() && b.is_finite() && -h <= a && a < b && b <= h)
        {
            return Err(SimError::InvalidParameter {
                name: "bead span",
                value: if a.is_finite() { b } else { a },
                reason: "must be finite, increasing and within the seam",
            });
        }
        Ok(())
    }

    /// Adds a bead as given (an earlier pass or tack, no deviation).
    pub fn add_bead(&mut self, bead: Bead) -> Result<(), SimError> {
        self.check_span(bead.span)?;
        if !is_simple(&bead.section) {
            return Err(SimError::InvalidParameter {
                name: "bead section",
                value: bead.section.len() as f64,
                reason: "must be a simple polygon of ≥ 3 finite points",
            });
        }
        let mut bead = bead;
        if signed_area(&bead.section) < 0.0 {
            bead.section.reverse();
        }
        self.beads.push(bead);
        Ok(())
    }

    /// Scatters `count` spatter droplets from `seed` on the plate tops
    /// beside the groove (at least 1.5 mm from its top edges, 2 mm from the
    /// plates' outer ends): flattened half-ellipses 0.6–2 mm across and
    /// 0.15–0.8 mm high, each as long along the seam as it is wide. They
    /// are rendered (stray bumps and reflections for the profile
    /// segmentation) but are no part of the groove's truth. Fillet and lap
    /// joints get none (their tops are legs).
    ///
    /// ```
    /// use weldscan_sim::{IsoClass, IsoJoint, SeamPath, Workpiece};
    /// let mut w = Workpiece::new(IsoJoint::nominal(IsoClass::V), SeamPath::Straight { length: 100.0 })?;
    /// let before = w.truth_at(0.0)?;
    /// w.add_spatter(50, 7)?;
    /// assert_eq!(w.spatter.len(), 50);
    /// assert_eq!(w.truth_at(0.0)?, before);
    /// # Ok::<(), weldscan_sim::SimError>(())
    /// ```
    pub fn add_spatter(&mut self, count: usize, seed: u64) -> Result<(), SimError> {
        if count > MAX_SPATTER {
            return Err(SimError::InvalidParameter {
                name: "spatter count",
                value: count as f64,
                reason: "at most 100000 droplets",
            });
        }
        if !self.joint.class.is_groove() {
            return Ok(());
        }
        let sec = &self.section;
        let xs = sec.plates.iter().flatten().map(|p| p.x);
        let (xlo, xhi) = xs.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
        let (le, re) = (sec.left_edge, sec.right_edge);
        let sides = [(xlo + 2.0, le.x - 1.5, le.y), (re.x + 1.5, xhi - 2.0, re.y)];
        let room: f64 = sides.iter().map(|(a, b, _)| (b - a).max(0.0)).sum();
        if room <= 0.0 {
            return Ok(());
        }
        let h = 0.5 * self.seam.length();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        for _ in 0..count {
            let width = rng.random_range(0.6..=2.0);
            let height = width * rng.random_range(0.25..=0.4);
            let mut at = rng.random_range(0.0..room);
            let (x0, top) = {
                let first = (sides[0].1 - sides[0].0).max(0.0);
                if at < first {
                    (sides[0].0, sides[0].2)
                } else {
                    at -= first;
                    (sides[1].0, sides[1].2)
                }
            };
            let xc = x0 + at;
            let s0 = rng.random_range(-h..=(h - width));
            // A half-ellipse sunk 0.05 mm into the plate (overlapping it).
            let section: Polygon = (0..=8)
                .map(|k| {
                    let a = std::f64::consts::PI * k as f64 / 8.0;
                    Point2::new(xc + 0.5 * width * a.cos(), top - 0.05 + (height + 0.05) * a.sin())
                })
                .collect();
            self.spatter.push(Bead {
                section,
                span: Some((s0, s0 + width)),
            });
        }
        Ok(())
    }

    /// Fills the groove over `span` (`None`: the whole seam) up to a fill
    /// surface `level` mm above the plates' underside at the groove's centre
    /// line, curved by `crown` mm (the surface is the parabola `up = level −
    /// crown·(d/w)²`, `d` the distance from the centre line, `w` half the
    /// top width: positive `crown` bulges up, negative is concave). Adds the
    /// unfilled part of the opening below that surface as beads; returns the
    /// area added (mm²).
    ///
    /// ```
    /// use weldscan_sim::{IsoClass, IsoJoint, SeamPath, Workpiece};
    /// let mut w = Workpiece::new(IsoJoint::nominal(IsoClass::V), SeamPath::Straight { length: 100.0 })?;
    /// let empty = w.truth_at(0.0)?.remaining_area.unwrap();
    /// let added = w.fill_to(8.0, 0.0, None)?;
    /// let left = w.truth_at(0.0)?.remaining_area.unwrap();
    /// assert!((empty - added - left).abs() < 1e-6);
    /// assert!((w.truth_at(0.0)?.fill_depth.unwrap() - 12.0).abs() < 1e-6);
    /// # Ok::<(), weldscan_sim::SimError>(())
    /// ```
    pub fn fill_to(&mut self, level: f64, crown: f64, span: Option<(f64, f64)>) -> Result<f64, SimError> {
        self.check_span(span)?;
        if !(level.abs() <= 1e6 && crown.abs() <= 1e6) {
            return Err(SimError::InvalidParameter {
                name: "fill level",
                value: if level.abs() <= 1e6 { crown } else { level },
                reason: "level and crown must be finite, within ±1e6 mm",
            });
        }
        if self.section.opening.is_empty() {
            return Err(SimError::InvalidParameter {
                name: "fill level",
                value: level,
                reason: "fillet and lap joints have no groove to fill",
            });
        }
        let (le, re) = (self.section.left_edge, self.section.right_edge);
        let (xc, w) = (0.5 * (le.x + re.x), 0.5 * (re.x - le.x).max(1e-3));
        let n = 64;
        let mut region: Polygon = (0..=n)
            .map(|k| {
                let x = xc - 2.0 * w + 4.0 * w * k as f64 / n as f64;
                let d = (x - xc) / w;
                Point2::new(x, level - crown * d * d)
            })
            .collect();
        region.push(Point2::new(xc + 2.0 * w, -1.0));
        region.push(Point2::new(xc - 2.0 * w, -1.0));
        region.reverse(); // counter-clockwise
        // The layer is the opening below the surface; where it overlaps
        // earlier material nothing changes (the truth is of the union).
        let s_probe = span.map_or(0.0, |(a, b)| 0.5 * (a + b));
        let before = self.material_at(s_probe);
        let layer = intersection(&self.section.opening, std::slice::from_ref(&region));
        let mut added = 0.0;
        for shape in &layer {
            let Some(c) = shape.first().map(|c| clean(c)) else {
                continue;
            };
            if !is_simple(&c) || signed_area(&c).abs() <= SLIVER_MM2 {
                continue;
            }
            added += region_area(&difference(std::slice::from_ref(&c), &before));
            let mut c = c;
            if signed_area(&c) < 0.0 {
                c.reverse();
            }
            self.beads.push(Bead { section: c, span });
        }
        Ok(added)
    }

    /// Deposits a planned bead along the whole seam: `planned` (the bead's
    /// cross-section in `(across, up)` mm, a simple polygon) is scaled about
    /// its lowest point by `√f` (`f` the area factor drawn from `params`)
    /// and shifted across by the drawn shift; the joint gains that polygon
    /// less the material already there, plus any void it closes over (molten
    /// metal wets what it covers). Tacks are ignored when the voids are
    /// found (the section at `s = 0` less its tacks decides).
    ///
    /// ```
    /// use nalgebra::Point2;
    /// use weldscan_sim::{DepositionParams, IsoClass, IsoJoint, SeamPath, Workpiece};
    /// let mut w = Workpiece::new(IsoJoint::nominal(IsoClass::V), SeamPath::Straight { length: 100.0 })?;
    /// // a 6 × 2 mm bead lying on a flat fill at 10 mm
    /// w.fill_to(10.0, 0.0, None)?;
    /// let bead = [Point2::new(-3.0, 10.0), Point2::new(3.0, 10.0), Point2::new(3.0, 12.0), Point2::new(-3.0, 12.0)];
    /// let exact = DepositionParams { area_deviation: 0.0, position_deviation_mm: 0.0, seed: 1 };
    /// let d = w.deposit(&bead, &exact)?;
    /// assert!((d.added_area - 12.0).abs() < 1e-6);
    /// # Ok::<(), weldscan_sim::SimError>(())
    /// ```
    pub fn deposit(&mut self, planned: &[Point2<f64>], params: &DepositionParams) -> Result<Deposit, SimError> {
        if !is_simple(planned) {
            return Err(SimError::InvalidParameter {
                name: "bead section",
                value: planned.len() as f64,
                reason: "must be a simple polygon of ≥ 3 finite points",
            });
        }
        let a = params.area_deviation;
        if !(a.is_finite() && (0.0..1.0).contains(&a)) {
            return Err(SimError::InvalidParameter {
                name: "area_deviation",
                value: a,
                reason: "must be in [0, 1)",
            });
        }
        let d = params.position_deviation_mm;
        if !(d.is_finite() && d >= 0.0) {
            return Err(SimError::InvalidParameter {
                name: "position_deviation_mm",
                value: d,
                reason: "must be finite and ≥ 0",
            });
        }
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(params.seed);
        let f = if a > 0.0 {
            rng.random_range(1.0 - a..=1.0 + a)
        } else {
            1.0
        };
        let dx = if d > 0.0 { rng.random_range(-d..=d) } else { 0.0 };
        let mut bead: Polygon = planned.to_vec();
        if signed_area(&bead) < 0.0 {
            bead.reverse();
        }
        let planned_area = signed_area(&bead);
        let low = bead
            .iter()
            .copied()
            .min_by(|p, q| p.y.total_cmp(&q.y))
            .unwrap_or(Point2::origin());
        let k = f.sqrt();
        for p in &mut bead {
            *p = Point2::new(low.x + k * (p.x - low.x) + dx, low.y + k * (p.y - low.y));
        }
        let material: Vec<Polygon> = self
            .section
            .plates
            .iter()
            .cloned()
            .chain(
                self.beads
                    .iter()
                    .filter(|b| b.span.is_none())
                    .map(|b| b.section.clone()),
            )
            .collect();
        // The joint gains the bead and every void the bead closes over (the
        // holes the union gains); pieces below `SLIVER_MM2` are rounding.
        let covered = |r: &[Polygon]| region_area(&outers(&union(r, &[])).into_iter().map(|c| vec![c]).collect());
        let area0 = covered(&material);
        let with_bead: Vec<Polygon> = material.iter().cloned().chain([bead.clone()]).collect();
        let voids: Vec<Polygon> = union(&with_bead, &[])
            .iter()
            .flat_map(|shape| shape.iter().skip(1))
            .map(|h| clean(h))
            .filter(|h| signed_area(h).abs() > SLIVER_MM2 && is_simple(h))
            .map(|mut h| {
                if signed_area(&h) < 0.0 {
                    h.reverse();
                }
                h
            })
            .collect();
        let mut added = vec![bead];
        added.extend(voids);
        let all: Vec<Polygon> = material.iter().cloned().chain(added.iter().cloned()).collect();
        let added_area = covered(&all) - area0;
        for c in &added {
            self.beads.push(Bead {
                section: c.clone(),
                span: None,
            });
        }
        Ok(Deposit {
            added,
            planned_area,
            area_factor: f,
            shift_mm: dx,
            added_area,
        })
    }

    /// The exact truth of the section at arc length `s`.
    pub fn truth_at(&self, s: f64) -> Result<SectionTruth, SimError> {
        let h = 0.5 * self.seam.length();
        if !(s.is_finite() && (-h..=h).contains(&s)) {
            return Err(SimError::InvalidParameter {
                name: "s",
                value: s,
                reason: "must lie on the seam",
            });
        }
        let j = &self.joint;
        let sec = &self.section;
        let groove = j.class.is_groove();
        let (bl, br) = j.face_angles();
        let area = groove.then(|| region_area(&sec.opening.iter().map(|p| vec![p.clone()]).collect()));
        let here: Vec<&Bead> = self.beads.iter().filter(|b| b.covers(s)).collect();
        let remaining = groove.then(|| region_area(&difference(&sec.opening, &self.material_at(s))));
        let (le, re) = (sec.left_edge, sec.right_edge);
        let fill_depth = if groove && !here.is_empty() {
            let xc = 0.5 * (le.x + re.x);
            let top = here
                .iter()
                .flat_map(|b| {
                    let p = &b.section;
                    (0..p.len()).filter_map(move |i| {
                        let (a, c) = (p[i], p[(i + 1) % p.len()]);
                        ((a.x - xc) * (c.x - xc) <= 0.0 && a.x != c.x)
                            .then(|| a.y + (c.y - a.y) * (xc - a.x) / (c.x - a.x))
                    })
                })
                .fold(f64::NEG_INFINITY, f64::max);
            top.is_finite().then_some(j.thickness - top)
        } else {
            None
        };
        let ends: Vec<f64> = self
            .beads
            .iter()
            .filter_map(|b| b.span)
            .flat_map(|(a, b)| [a, b])
            .collect();
        let bead_end_distance = (!ends.is_empty()).then(|| ends.iter().map(|e| (e - s).abs()).fold(f64::MAX, f64::min));
        Ok(SectionTruth {
            class: j.class,
            s,
            curvature: self.seam.curvature(),
            thickness: j.thickness,
            top_width: groove.then(|| re.x - le.x),
            depth: groove.then_some(j.thickness - sec.root_face_top),
            left_bevel: groove.then_some(bl),
            right_bevel: groove.then_some(br),
            included_angle: Some(if groove { bl + br } else { std::f64::consts::FRAC_PI_2 }),
            root_gap: groove.then_some(j.root_gap),
            root_face: (groove && j.class != IsoClass::I).then_some(j.root_face),
            radius: matches!(j.class, IsoClass::U | IsoClass::J).then_some(j.radius),
            misalignment: j.misalignment,
            area,
            area_above_root: area.map(|a| {
                if j.class.is_double_sided() {
                    a
                } else {
                    a - j.root_gap * sec.root_face_top
                }
            }),
            remaining_area: remaining,
            fill_depth,
            bead_end_distance,
            left_edge: le,
            right_edge: re,
        })
    }

    /// The workpiece's mesh (workpiece frame): parts, beads, and the
    /// support (a table under the plates, or bars on two table halves with
    /// nothing under the joint), everything swept along the seam.
    pub fn mesh(&self) -> Result<Mesh, SimError> {
        let sec = &self.section;
        let xs = sec.plates.iter().flatten().map(|p| p.x);
        let (xlo, xhi) = xs.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
        // Table beyond the plates: up to 150 mm, less on the inside of a bend.
        let room = match self.seam.plan_radius() {
            None => (150.0, 150.0),
            Some(radius) => {
                let inner = radius.abs() - 10.0;
                if radius > 0.0 {
                    (150.0, (inner - xhi).clamp(0.0, 150.0))
                } else {
                    ((inner + xlo).clamp(0.0, 150.0), 150.0)
                }
            }
        };
        let rect = |x0: f64, z0: f64, x1: f64, z1: f64| {
            vec![
                Point2::new(x0, z0),
                Point2::new(x1, z0),
                Point2::new(x1, z1),
                Point2::new(x0, z1),
            ]
        };
        let mut parts: Vec<(Polygon, Option<(f64, f64)>)> = sec.plates.iter().map(|p| (p.clone(), None)).collect();
        parts.extend(sec.supports.iter().map(|p| (p.clone(), None)));
        match self.joint.support {
            Support::Table => parts.push((rect(xlo - room.0, -20.0, xhi + room.1, 0.0), None)),
            Support::Bars { height } => {
                let inner_l = sec.supports.first().map_or(xlo, |b| b[1].x);
                let inner_r = sec.supports.get(1).map_or(xhi, |b| b[0].x);
                parts.push((rect(xlo - room.0, -height - 20.0, inner_l, -height), None));
                parts.push((rect(inner_r, -height - 20.0, xhi + room.1, -height), None));
            }
        }
        parts.extend(
            self.beads
                .iter()
                .chain(&self.spatter)
                .map(|b| (b.section.clone(), b.span)),
        );
        let reach = xlo.abs().max(xhi.abs()) + room.0.max(room.1);
        let h = 0.5 * self.seam.length();
        let mut mesh = Mesh {
            vertices: Vec::new(),
            triangles: Vec::new(),
        };
        for (poly, span) in parts {
            let (a, b) = span.unwrap_or((-h, h));
            let frames: Vec<Isometry3<f64>> = self
                .seam
                .stations(a, b, reach, self.chord_mm)
                .into_iter()
                .map(|s| self.seam.workpiece_from_section(s))
                .collect();
            mesh.append(&Mesh::sweep(&poly, &frames)?);
        }
        Ok(mesh)
    }
}
