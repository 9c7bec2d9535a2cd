//! Settings of the profile measurement.

use crate::GrooveError;

/// Settings of [`measure_profile`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrooveParams {
    /// Distance (mm) within which points belong to a straight piece.
    pub line_threshold_mm: f64,
    /// Fewest points of a piece.
    pub min_segment_points: usize,
    /// Largest hole (mm along `s`) inside one piece.
    /// (A piece also ends at `min_segment_points` or more points in a row
    /// off its line: a feature of its own, however small.)
    pub max_gap_mm: f64,
    /// Pieces within this angle (rad) of the plate tops count as flat.
    pub flat_angle: f64,
    /// Most pieces extracted.
    pub max_segments: usize,
    /// Seed of the line RANSAC.
    pub seed: u64,
    /// Points this close (mm) to an edge or the root are left out of the
    /// final line fits (they lie within the threshold of both lines); at
    /// most a quarter of a piece's length is trimmed at each corner.
    pub corner_trim_mm: f64,
    /// A hole wider than this (mm) ends a flank at the root.
    pub end_hole_mm: f64,
    /// ... and wider than this many of the flank's usual sample steps
    /// (the mean step of the walk down it so far): a steep flank seen
    /// from above holds its samples 0.5–1.5 mm apart along it, and one
    /// missed sample is no end. Range: finite, ≥ 1 (1: `end_hole_mm`
    /// alone; sensible 2–4).
    pub end_hole_steps: f64,
    /// Largest root gap (mm) of a single-bevel joint.
    pub max_bevel_root_gap_mm: f64,
    /// Flank ends farther apart than this (mm) make a root gap.
    pub min_root_gap_mm: f64,
    /// Most points the line RANSAC scores hypotheses on.
    pub ransac_points: usize,
    /// Height (mm) above the support piece within which support points
    /// are searched for rib crests.
    pub support_band_mm: f64,
    /// Rib crests rise at least this much (mm) above the support between
    /// them; with fewer than two crests beside a plate the support counts
    /// as flat and the thickness is measured to its fitted line.
    pub rib_prominence_mm: f64,
    /// About one rib pitch (mm): the neighbourhood in which a crest is the
    /// highest point and rises by `rib_prominence_mm` on each side.
    pub rib_window_mm: f64,
    /// Roots farther than this (mm) from the local seam fit are off the
    /// seam and do not steer it ([`measure_scan`](crate::measure_scan)).
    pub seam_threshold_mm: f64,
    /// Length (mm) along the seam of the local fit that gives each snap's
    /// seam tangent and smoothed root (a quadratic: curved seams keep their
    /// shape).
    pub seam_window_mm: f64,
    /// A seam of five or more pass-1 roots is curved when its quadratic's
    /// bow exceeds this many standard errors of the roots' scatter (as well
    /// as when it bows more than `seam_threshold_mm`). Pass 1's roots are
    /// not independent normal samples (each carries a systematic error of
    /// its profile: the sampling phase, a face cut into pieces), so the
    /// bound lies far above a normal law's 3: measured
    /// (`groove_scene_saddle_50mm`, `fillet_scene_mild_bend_angles`), a
    /// straight seam's roots bowed by 3.4 standard errors at most, a seam
    /// of 365 mm radius scanned over 40 mm by 660 and more. Default 10;
    /// finite and > 0 (sensible 5–100).
    pub seam_bow_sigmas: f64,
    /// Flat pieces within this height (mm) of the highest flat level are
    /// plate tops; a support lies lower than the tops by more.
    pub top_band_mm: f64,
    /// Walking down a flank, a step that turns more than this (rad) from
    /// its line ends it (floor samples near the corner).
    pub end_turn_angle: f64,
    /// Smallest and largest angle (rad) between a fillet's legs.
    pub fillet_angle_range: (f64, f64),
    /// Smallest and largest radius (mm) of a U or J groove's rounded root
    /// (ISO 9692-1 draws R of 4–8 mm; a circle smaller than the lower
    /// bound through a sharp V corner is no rounded root).
    pub bottom_radius_range_mm: (f64, f64),
    /// A rounded root's points lie this far (mm) or farther from their
    /// chord (a straight flank's do not).
    pub min_arc_sagitta_mm: f64,
    /// The plates' underside lies at most this far (mm) below the groove's
    /// lowest seen point (a root face, or a root the view does not reach).
    /// A support beside the plates lying farther below is not what they
    /// rest on (plates on bars, the table lower) and gives no thickness,
    /// unless the plate it leaves below the groove is within
    /// `max_root_face_mm` of the groove's depth (an X or K: the back side's
    /// groove as deep as the front's) and the root shows no hole
    /// ([`ThicknessUnseen`](crate::ThicknessUnseen)).
    pub max_unseen_root_mm: f64,
    /// Largest root gap (mm): flank ends farther apart with a surface
    /// between them end on a fill (earlier passes, tacks), not at a gap;
    /// the largest gap of a square butt (I).
    pub max_root_gap_mm: f64,
    /// Fewest samples of a wall too steep or too short to be a piece of
    /// its own (a steep wall seen from above, a double-V's shallow upper
    /// V): followed down from a plate top's end when no flank pair is
    /// found (3 to `min_segment_points`).
    pub min_wall_points: usize,
    /// Largest root face (mm) of a single-sided preparation: more plate
    /// below a groove's root means the other side is prepared too (X, K;
    /// [`BackSide`](crate::BackSide)). ISO 9692-1 draws root faces of Y
    /// and single-bevel joints up to 4 mm.
    pub max_root_face_mm: f64,
    /// Scale (mm) of the Cauchy loss of the groove model fits: a point this
    /// far from the model weighs half (spatter and reflections farther out
    /// lose their pull). Range: finite, > 0.
    pub fit_cauchy_mm: f64,
    /// Most points a groove model is fitted to (half from within
    /// `max_root_gap_mm` of the root, a quarter from the rest of the
    /// groove, a quarter from the plate tops; each evenly thinned).
    /// Range: ≥ 16.
    pub fit_max_points: usize,
    /// Most Levenberg–Marquardt iterations of a model fit. Range: ≥ 1.
    pub fit_max_iterations: usize,
    /// Weight of the parameter count in the choice among groove models:
    /// the model with the lowest `n ln(2Σρ/n) + model_penalty · k ln n`
    /// (`k` parameters, `n` points; 1 is the Bayesian information
    /// criterion). Range: finite, ≥ 0.
    pub model_penalty: f64,
}

impl Default for GrooveParams {
    /// 0.2 mm, 10 points, 2 mm holes, 10° flat tolerance, 12 pieces, 300
    /// RANSAC points, a 2 mm support band, ribs 0.3 mm high within 3 mm,
    /// roots within 0.5 mm of the seam line, smoothed over 25 mm, tops
    /// within 3 mm of the highest level, flank ends at a 20° turn, fillet
    /// legs 45°–135° apart, rounded roots of radius 1–30 mm curving 0.3 mm
    /// from their chord, the underside at most 8 mm below the groove's
    /// lowest seen point, root gaps up to 5 mm, walls of 4 samples or more,
    /// root faces up to 4 mm; model fits with a 0.1 mm Cauchy scale on at
    /// most 128 points in at most 30 iterations, chosen by the Bayesian
    /// information criterion.
    fn default() -> Self {
        Self {
            line_threshold_mm: 0.2,
            min_segment_points: 10,
            max_gap_mm: 2.0,
            flat_angle: 10f64.to_radians(),
            max_segments: 12,
            seed: 0,
            corner_trim_mm: 1.0,
            end_hole_mm: 1.5,
            end_hole_steps: 2.5,
            min_root_gap_mm: 0.5,
            max_bevel_root_gap_mm: 5.0,
            ransac_points: 300,
            support_band_mm: 2.0,
            rib_prominence_mm: 0.3,
            rib_window_mm: 3.0,
            seam_threshold_mm: 0.5,
            seam_window_mm: 25.0,
            seam_bow_sigmas: 10.0,
            top_band_mm: 3.0,
            end_turn_angle: 20f64.to_radians(),
            fillet_angle_range: (45f64.to_radians(), 135f64.to_radians()),
            bottom_radius_range_mm: (1.0, 30.0),
            min_arc_sagitta_mm: 0.3,
            max_unseen_root_mm: 8.0,
            max_root_gap_mm: 5.0,
            min_wall_points: 4,
            max_root_face_mm: 4.0,
            fit_cauchy_mm: 0.1,
            fit_max_points: 128,
            fit_max_iterations: 30,
            model_penalty: 1.0,
        }
    }
}

impl GrooveParams {
    /// Checks every setting against its range; the measurement functions
    /// call it first. [`GrooveError::InvalidParameter`] names the first
    /// field out of range.
    ///
    /// ```
    /// use weldscan_groove::{GrooveError, GrooveParams};
    /// assert!(GrooveParams::default().validate().is_ok());
    /// let bad = GrooveParams { min_segment_points: 0, ..Default::default() };
    /// assert!(matches!(bad.validate(), Err(GrooveError::InvalidParameter { name: "min_segment_points", .. })));
    /// ```
    pub fn validate(&self) -> Result<(), GrooveError> {
        let bad = |name, value: f64, expected| Err(GrooveError::InvalidParameter { name, value, expected });
        let positive = [
            ("line_threshold_mm", self.line_threshold_mm),
            ("max_gap_mm", self.max_gap_mm),
            ("end_hole_mm", self.end_hole_mm),
            ("max_bevel_root_gap_mm", self.max_bevel_root_gap_mm),
            ("rib_prominence_mm", self.rib_prominence_mm),
            ("rib_window_mm", self.rib_window_mm),
            ("seam_threshold_mm", self.seam_threshold_mm),
            ("seam_window_mm", self.seam_window_mm),
            ("top_band_mm", self.top_band_mm),
            ("support_band_mm", self.support_band_mm),
            ("min_arc_sagitta_mm", self.min_arc_sagitta_mm),
            ("max_unseen_root_mm", self.max_unseen_root_mm),
            ("max_root_gap_mm", self.max_root_gap_mm),
            ("max_root_face_mm", self.max_root_face_mm),
            ("fit_cauchy_mm", self.fit_cauchy_mm),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return bad(name, v, "finite and > 0 (mm)");
            }
        }
        for (name, v) in [
            ("corner_trim_mm", self.corner_trim_mm),
            ("min_root_gap_mm", self.min_root_gap_mm),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "finite and >= 0 (mm)");
            }
        }
        if !(self.seam_bow_sigmas.is_finite() && self.seam_bow_sigmas > 0.0) {
            return bad("seam_bow_sigmas", self.seam_bow_sigmas, "finite and > 0");
        }
        if !(self.end_hole_steps.is_finite() && self.end_hole_steps >= 1.0) {
            return bad("end_hole_steps", self.end_hole_steps, "finite and >= 1");
        }
        if !(self.model_penalty.is_finite() && self.model_penalty >= 0.0) {
            return bad("model_penalty", self.model_penalty, "finite and >= 0");
        }
        if self.fit_max_points < 16 {
            return bad("fit_max_points", self.fit_max_points as f64, ">= 16");
        }
        let half_pi = std::f64::consts::FRAC_PI_2;
        for (name, v) in [("flat_angle", self.flat_angle), ("end_turn_angle", self.end_turn_angle)] {
            if !(v > 0.0 && v < half_pi) {
                return bad(name, v, "in (0, π/2) rad");
            }
        }
        let (lo, hi) = self.fillet_angle_range;
        if !(lo > 0.0 && lo < std::f64::consts::PI) {
            return bad("fillet_angle_range.0", lo, "in (0, π) rad");
        }
        if !(hi > lo && hi < std::f64::consts::PI) {
            return bad("fillet_angle_range.1", hi, "in (fillet_angle_range.0, π) rad");
        }
        let (rlo, rhi) = self.bottom_radius_range_mm;
        if !(rlo.is_finite() && rlo > 0.0) {
            return bad("bottom_radius_range_mm.0", rlo, "finite and > 0 (mm)");
        }
        if !(rhi.is_finite() && rhi > rlo) {
            return bad(
                "bottom_radius_range_mm.1",
                rhi,
                "finite and > bottom_radius_range_mm.0 (mm)",
            );
        }
        for (name, v, min) in [
            ("min_segment_points", self.min_segment_points, 3),
            ("max_segments", self.max_segments, 1),
            ("ransac_points", self.ransac_points, 3),
            ("fit_max_iterations", self.fit_max_iterations, 1),
        ] {
            if v < min {
                return bad(
                    name,
                    v as f64,
                    match min {
                        1 => ">= 1",
                        _ => ">= 3",
                    },
                );
            }
        }
        if !(self.min_wall_points >= 3 && self.min_wall_points <= self.min_segment_points) {
            return bad(
                "min_wall_points",
                self.min_wall_points as f64,
                ">= 3 and <= min_segment_points",
            );
        }
        Ok(())
    }
}
