//! Fillet joints (T and corner joints): two straight legs, the flange and
//! the web face, meeting at a concave corner. A sensor scans such a corner
//! from the side (about 45° to both legs); seen straight from above, the
//! web's face is edge-on and the corner in its shadow.

use nalgebra::{Point2, Vector2};
use weldscan_geometry::Line2;

use crate::profile::{angle_between, floor_then_flank, inside_opening, line_error_propagation};
use crate::{
    GrooveError, GrooveMeasurement, GrooveParameter, GrooveParams, JointClass, NoGrooveReason, Segment,
    measure_profile, segment_profile,
};

/// A fillet corner in one profile. Lengths in mm, angles in rad, points in
/// the profile frame `(s, h)`.
#[derive(Debug, Clone, PartialEq)]
pub struct FilletMeasurement {
    /// The corner: where the two leg lines meet (the fillet weld's root).
    pub corner: Point2<f64>,
    /// The legs' lines, in `s` order.
    pub legs: (Line2, Line2),
    /// The far ends of the legs as seen (the leg lengths available to a
    /// weld of this profile).
    pub leg_ends: (Point2<f64>, Point2<f64>),
    /// Angle between the legs, inside the joint (π/2 for a square T).
    pub included_angle: f64,
    /// Unit bisector of the legs from the corner into the opening (the
    /// torch direction of a fillet weld).
    pub bisector: Vector2<f64>,
    /// First-order standard error of the corner position from the leg fits
    /// (mm, RMS over both coordinates).
    pub corner_standard_error: f64,
    /// First-order standard error of the included angle (rad).
    pub included_angle_standard_error: f64,
    /// The straight pieces.
    pub segments: Vec<Segment>,
}

/// The two legs' corner, far ends, included angle and bisector.
fn corner_of(a: &Line2, b: &Line2, far_a: Point2<f64>, far_b: Point2<f64>) -> Option<(Point2<f64>, f64, Vector2<f64>)> {
    let c = a.intersection(b)?;
    // Along each line, towards its far end.
    let toward = |l: &Line2, far: Point2<f64>| {
        let d = l.direction();
        if (far - c).dot(&d) < 0.0 { -d } else { d }
    };
    let (ua, ub) = (toward(a, far_a), toward(b, far_b));
    let included = ua.dot(&ub).clamp(-1.0, 1.0).acos();
    Some((c, included, (ua + ub).try_normalize(1e-12)?))
}

/// Measures a fillet corner in one profile: the pair of neighbouring long
/// pieces whose lines meet near their facing ends at a concave corner
/// (below the chord of their far ends, `h` growing towards the sensor)
/// with an included angle in `fillet_angle_range` (45°–135° by default);
/// of several such pairs, the one whose shorter leg is longest, a leg
/// counted over the straight run of pieces it belongs to (a plate's end
/// standing on its support makes a concave corner too, with the plate's
/// thickness as its short leg).
///
/// A V groove's flanks form such a corner too: [`classify_profile`] tries
/// the groove first.
///
/// ```
/// use nalgebra::Point2;
/// use weldscan_groove::{measure_fillet, GrooveParams};
/// // A square T seen at 45°: flange h = −s (s < 0), web face h = s (s > 0).
/// let pts: Vec<Point2<f64>> = (0..=400).map(|i| -20.0 + 0.1 * i as f64).map(|s| Point2::new(s, s.abs())).collect();
/// let f = measure_fillet(&pts, &GrooveParams::default())?;
/// assert!(f.corner.coords.norm() < 1e-9);
/// assert!((f.included_angle.to_degrees() - 90.0).abs() < 1e-9);
/// assert!((f.bisector.y - 1.0).abs() < 1e-9);
/// # Ok::<(), weldscan_groove::GrooveError>(())
/// ```
pub fn measure_fillet(points: &[Point2<f64>], params: &GrooveParams) -> Result<FilletMeasurement, GrooveError> {
    params.validate()?;
    let segments = segment_profile(points, params)?;
    let near = params.max_gap_mm + 2.0 * params.corner_trim_mm;
    let mut best: Option<(usize, f64)> = None;
    for i in 0..segments.len().saturating_sub(1) {
        let (a, b) = (&segments[i], &segments[i + 1]);
        let (end_a, end_b) = (a.points[a.points.len() - 1], b.points[0]);
        let (far_a, far_b) = (a.points[0], b.points[b.points.len() - 1]);
        let Some((c, included, _)) = corner_of(&a.line, &b.line, far_a, far_b) else {
            continue;
        };
        let chord_h = far_a.y + (far_b.y - far_a.y) * (c.x - far_a.x) / (far_b.x - far_a.x);
        let ok = (c - end_a).norm() <= near
            && (c - end_b).norm() <= near
            && c.y < chord_h
            && (params.fillet_angle_range.0..=params.fillet_angle_range.1).contains(&included);
        // A leg's length over the straight run it belongs to: the
        // segmentation can cut one face into collinear pieces, and a
        // piece's length alone would let a short corner (a plate's end on
        // its support) win over the joint's.
        let legs = run_reach(&segments, i, -1, c, params).min(run_reach(&segments, i + 1, 1, c, params));
        if ok && best.is_none_or(|(_, l)| legs > l) {
            best = Some((i, legs));
        }
    }
    let (i, _) = best.ok_or(GrooveError::no(NoGrooveReason::NoConcaveCorner))?;
    let (a, b) = (&segments[i], &segments[i + 1]);
    let (far_a, far_b) = (a.points[0], b.points[b.points.len() - 1]);
    let c0 = a
        .line
        .intersection(&b.line)
        .ok_or(GrooveError::no(NoGrooveReason::ParallelLines))?;
    // Points near the corner, and near a leg's far end (often an edge of
    // the next piece), lie within the threshold of two lines: refit the
    // legs without them.
    let trimmed = |sg: &Segment| -> Segment {
        let far = [sg.points[0], sg.points[sg.points.len() - 1]];
        let trim = sg.corner_trim(params);
        sg.refit_keeping(
            |p| (p - c0).norm() > trim && far.iter().all(|f| (p - f).norm() > trim),
            params.min_segment_points,
        )
    };
    let (ta, tb) = (trimmed(a), trimmed(b));
    let (corner, included_angle, bisector) =
        corner_of(&ta.line, &tb.line, far_a, far_b).ok_or(GrooveError::no(NoGrooveReason::ParallelLines))?;
    // First-order propagation of each leg's angle and offset errors.
    let [sx, sy, se_angle] = line_error_propagation(
        &[(0, &ta), (1, &tb)],
        [ta.line, tb.line],
        &[corner.x, corner.y, included_angle],
        |l| corner_of(&l[0], &l[1], far_a, far_b).map(|(c, inc, _)| [c.x, c.y, inc]),
    );
    Ok(FilletMeasurement {
        corner,
        legs: (ta.line, tb.line),
        leg_ends: (far_a, far_b),
        included_angle,
        bisector,
        corner_standard_error: (0.5 * (sx * sx + sy * sy)).sqrt(),
        included_angle_standard_error: se_angle,
        segments,
    })
}

/// How far from the corner `c` the straight run of `segments[i]` reaches,
/// going towards its far end (`step` −1: lower `s`, +1: higher): over the
/// neighbouring pieces in that direction that continue it (within
/// `flat_angle` of its direction, starting within `max_gap_mm` of where
/// the last one ended). A face seen in the laser plane across a bent seam
/// is slightly curved and cut into such pieces.
fn run_reach(segments: &[Segment], i: usize, step: isize, c: Point2<f64>, params: &GrooveParams) -> f64 {
    let ends = |sg: &Segment| {
        let (first, last) = (sg.points[0], sg.points[sg.points.len() - 1]);
        if step < 0 { (last, first) } else { (first, last) }
    };
    let mut far = ends(&segments[i]).1;
    let mut k = i;
    while let Some(next) = k.checked_add_signed(step).and_then(|n| segments.get(n)) {
        let (near, outer) = ends(next);
        if angle_between(&segments[k].line, &next.line) > params.flat_angle || (near - far).norm() > params.max_gap_mm {
            break;
        }
        far = outer;
        k = k.wrapping_add_signed(step);
    }
    (far - c).norm()
}

/// What one profile shows.
#[derive(Debug, Clone, PartialEq)]
pub enum Joint {
    /// A groove (single-V, single-bevel, U; a double-V's top V).
    Groove(GrooveMeasurement),
    /// A fillet corner.
    Fillet(FilletMeasurement),
}

impl Joint {
    /// The joint's class.
    pub fn class(&self) -> JointClass {
        match self {
            Joint::Groove(m) => m.class,
            Joint::Fillet(_) => JointClass::Fillet,
        }
    }

    /// The groove, if it is one.
    pub fn groove(&self) -> Option<&GrooveMeasurement> {
        match self {
            Joint::Groove(m) => Some(m),
            Joint::Fillet(_) => None,
        }
    }

    /// The value of a parameter in its JSON unit (see
    /// [`GrooveMeasurement::value`]); a fillet has its included angle only.
    pub fn value(&self, p: GrooveParameter) -> Option<f64> {
        match self {
            Joint::Groove(m) => m.value(p),
            Joint::Fillet(f) => (p == GrooveParameter::IncludedAngle).then(|| p.to_json_unit(f.included_angle)),
        }
    }

    /// The standard error of a parameter in its JSON unit (see
    /// [`GrooveMeasurement::standard_error`]).
    pub fn standard_error(&self, p: GrooveParameter) -> Option<f64> {
        match self {
            Joint::Groove(m) => m.standard_error(p),
            Joint::Fillet(f) => {
                (p == GrooveParameter::IncludedAngle).then(|| p.to_json_unit(f.included_angle_standard_error))
            }
        }
    }

    /// The fillet corner, if it is one.
    pub fn fillet(&self) -> Option<&FilletMeasurement> {
        match self {
            Joint::Fillet(f) => Some(f),
            Joint::Groove(_) => None,
        }
    }

    /// The root: a groove's root, a fillet's corner.
    pub fn root(&self) -> Point2<f64> {
        match self {
            Joint::Groove(m) => m.root,
            Joint::Fillet(f) => f.corner,
        }
    }

    /// The centre of the opening: a groove's centre between its edges, a
    /// fillet's corner.
    pub fn centre(&self) -> Point2<f64> {
        match self {
            Joint::Groove(m) => m.centre,
            Joint::Fillet(f) => f.corner,
        }
    }

    /// Unit bisector from the root into the opening: towards a groove's
    /// centre, along a fillet's leg bisector.
    pub fn bisector(&self) -> Vector2<f64> {
        match self {
            Joint::Groove(m) => (m.centre - m.root).try_normalize(1e-12).unwrap_or_else(|| {
                let n = m.segments.first().map_or(Vector2::y(), |s| s.line.normal.into_inner());
                n * n.y.signum()
            }),
            Joint::Fillet(f) => f.bisector,
        }
    }
}

/// Classifies and measures one profile: a groove
/// ([`measure_profile`]) if there is one, else a fillet corner
/// ([`measure_fillet`]). [`GrooveError::NoGroove`] when it is neither
/// (its reason names what the groove search missed).
pub fn classify_profile(points: &[Point2<f64>], params: &GrooveParams) -> Result<Joint, GrooveError> {
    match measure_profile(points, params) {
        Ok(m) => Ok(Joint::Groove(m)),
        Err(GrooveError::NoGroove { reason }) => match measure_fillet(points, params) {
            // A corner inside a groove's opening (a fill meeting a flank,
            // a root between two plate tops) or of a groove running out of
            // the view is no fillet: the groove's error says what it
            // missed.
            Ok(f) if inside_opening(&f.segments, &f.corner, params) || cut_off_groove(&reason, &f, params) => {
                Err(GrooveError::NoGroove { reason })
            }
            Ok(f) => Ok(Joint::Fillet(f)),
            Err(GrooveError::NoGroove { .. }) => Err(GrooveError::NoGroove { reason }),
            Err(e) => Err(e),
        },
        Err(e) => Err(e),
    }
}

/// Whether the fillet `f` is the corner of a groove running out of the
/// view ([`NoGrooveReason::OutsideView`]): both flanks in the profile (the
/// root seen, a plate top missing: their corner is the root), or a floor
/// seen through the gap next to the plate top with a flank rising beyond
/// it (the other flank in shadow).
fn cut_off_groove(reason: &NoGrooveReason, f: &FilletMeasurement, params: &GrooveParams) -> bool {
    let NoGrooveReason::OutsideView { missing } = reason else {
        return false;
    };
    if !missing.root && !missing.left_flank && !missing.right_flank {
        return true;
    }
    let holding = |p: Point2<f64>| f.segments.iter().position(|s| s.points.contains(&p));
    match (holding(f.leg_ends.0), holding(f.leg_ends.1)) {
        (Some(a), Some(b)) if a < b => floor_then_flank(&f.segments, a, b, params),
        _ => false,
    }
}
