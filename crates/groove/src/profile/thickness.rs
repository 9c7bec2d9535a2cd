//! Plate thickness: the support beside the plates, flat or ribbed, when
//! the plates rest on it; else the floor under the groove, or no thickness
//! with the reason.

use nalgebra::{Point2, Vector2};
use weldscan_geometry::{fit_line2_tls, median};

use super::derive::{Derived, Lines};
use super::lines::{Project, mean_height};
use super::pairing::Pair;
use super::{GrooveMeasurement, GrooveParams, Segment};
use crate::ribs::{RibParams, crests};

/// The support beside a plate (pieces `range`, points on the `outside` of
/// the tops): a plate on a ribbed table rests on the rib crests, which form
/// no piece of their own. The points within `support_band_mm` above the
/// flat pieces lower than the tops by `top_band_mm` are searched for crests:
/// the crests' centroid at the median crest height, or the pieces' centroid
/// on a flat support (fewer than two crests).
fn support_beside(
    points: &[Point2<f64>],
    segments: &[Segment],
    pair: &Pair,
    range: std::ops::Range<usize>,
    tops_h: f64,
    outside: impl Fn(f64) -> bool,
    params: &GrooveParams,
) -> Option<Point2<f64>> {
    let below = tops_h - params.top_band_mm;
    let mut piece_points: Vec<Point2<f64>> = Vec::new();
    for k in range.filter(|&k| pair.flat[k] && mean_height(&segments[k]) < below) {
        piece_points.extend_from_slice(&segments[k].points);
    }
    if piece_points.is_empty() {
        return None;
    }
    let line = fit_line2_tls(&piece_points).ok()?;
    let up = if line.normal.y >= 0.0 { 1.0 } else { -1.0 };
    // A plain loop: the tests are inlined (as iterator closures they were
    // calls per point).
    let mut band: Vec<(Point2<f64>, f64)> = Vec::new();
    for p in points {
        if outside(p.x) {
            let d = up * line.signed_distance(p);
            if d >= -params.line_threshold_mm && d <= params.support_band_mm {
                band.push((*p, d));
            }
        }
    }
    band.sort_by(|a, b| a.0.x.total_cmp(&b.0.x));
    let samples: Vec<(f64, f64)> = band.iter().map(|(p, d)| (p.x, *d)).collect();
    let found = crests(
        &samples,
        &RibParams::new(params.rib_prominence_mm, params.rib_window_mm),
    );
    if found.len() < 2 {
        return Some(Point2::from(
            piece_points.iter().fold(Vector2::zeros(), |a, p| a + p.coords) / piece_points.len() as f64,
        ));
    }
    let mut heights: Vec<f64> = found.iter().map(|&(_, v)| v).collect();
    let crest = median(&mut heights)?;
    let mean = found.iter().fold(Vector2::zeros(), |a, &(i, _)| a + band[i].0.coords) / found.len() as f64;
    Some(line.project(&Point2::from(mean)) + line.normal.into_inner() * (up * crest))
}

/// The supports beside both plates of `pair` ([`support_beside`]): left of
/// the left top's first sample and right of the right top's last, below
/// the tops' mean height.
pub(super) fn supports_beside(
    points: &[Point2<f64>],
    segments: &[Segment],
    pair: &Pair,
    params: &GrooveParams,
) -> (Option<Point2<f64>>, Option<Point2<f64>>) {
    let (l, r) = (pair.l, pair.r);
    let (s_left, s_right) = (segments[l].s_range().0, segments[r].s_range().1);
    let tops_h = 0.5 * (mean_height(&segments[l]) + mean_height(&segments[r]));
    (
        support_beside(points, segments, pair, 0..l, tops_h, |x| x < s_left, params),
        support_beside(
            points,
            segments,
            pair,
            r + 1..segments.len(),
            tops_h,
            |x| x > s_right,
            params,
        ),
    )
}

/// Why a profile gives no plate thickness
/// ([`GrooveMeasurement::thickness_unseen`](crate::GrooveMeasurement::thickness_unseen)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ThicknessUnseen {
    /// No support beside the plates and no floor under the groove is in
    /// the profile.
    NoSupportInView,
    /// The support beside the plates lies `below_mm` below the groove's
    /// lowest seen point, more than `max_unseen_root_mm` and not the
    /// groove's depth within `max_root_face_mm` (the back side of an X or
    /// K): the plates do not rest on it (bars under them, the table lower),
    /// and their underside is not seen.
    SupportBelowGroove {
        /// Depth of the support below the groove's lowest seen point (mm).
        below_mm: f64,
    },
}

impl std::fmt::Display for ThicknessUnseen {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ThicknessUnseen::NoSupportInView => write!(f, "no support beside or under the plates in view"),
            ThicknessUnseen::SupportBelowGroove { below_mm } => write!(
                f,
                "the support beside the plates lies {below_mm:.2} mm below the groove's lowest point: the plates' underside is not seen"
            ),
        }
    }
}

/// The support points beside the left and the right plate.
pub(super) type Supports = (Option<Point2<f64>>, Option<Point2<f64>>);

/// The supports that are the plates' underside: a support beside the
/// plates counts when it lies at most `max_unseen_root_mm` below the
/// groove's lowest seen point (the root, or the floor seen through the
/// gap), or when the plate it leaves below that point is within
/// `max_root_face_mm` of the groove's depth (a double-sided preparation, X
/// or K, as ISO 9692-1 draws it: the other side's groove as deep as the one
/// scanned, a root face between them) and the root shows no hole (no root
/// gap wider than `min_root_gap_mm`, or the floor seen through it; a root
/// not seen, `root_seen` false, shows nothing); failing both sides, the floor seen directly under the groove when
/// it lies within that distance of the flank ends (the support under the
/// plates, seen through the gap). Otherwise no support, and why.
pub(super) fn underside(
    lines: &Lines,
    d: &Derived,
    root_seen: bool,
    params: &GrooveParams,
) -> (Supports, Option<ThicknessUnseen>) {
    // A floor far below the flank ends is not the root face's foot (a
    // table seen through the gap of plates on bars).
    let face = d.root_face.filter(|f| *f <= params.max_unseen_root_mm);
    let lowest = d.depth + face.unwrap_or(0.0);
    // Both plates rest on one plane: depths below the left top.
    let below = |c: &Point2<f64>| lines.top_l.signed_distance(c).abs() - lowest;
    // An X's or K's back side is taken only where the root shows no hole:
    // flanks meeting (no root gap), or the floor seen through the gap. A
    // gap with nothing seen through it is what plates on bars show (a Y
    // on bars as high as its groove is deep looks like an X otherwise).
    let no_hole = root_seen && (d.root_gap <= params.min_root_gap_mm || lines.floor.is_some());
    let back_side = |c: &Point2<f64>| no_hole && (below(c) - d.depth).abs() <= params.max_root_face_mm;
    let rests_on = |c: Option<Point2<f64>>| c.filter(|c| below(c) <= params.max_unseen_root_mm || back_side(c));
    let beside = (rests_on(lines.support.0), rests_on(lines.support.1));
    if beside.0.is_some() || beside.1.is_some() {
        return (beside, None);
    }
    // The floor under the groove stands in only when it lies below the
    // flank ends (a root face): one at their level may be a fill the flank
    // ends on.
    if let (Some(floor), Some(_)) = (lines.floor, face.filter(|f| *f > params.line_threshold_mm)) {
        return ((Some(floor.project(&d.root)), None), None);
    }
    let reason = match lines.support.0.or(lines.support.1) {
        Some(c) => ThicknessUnseen::SupportBelowGroove { below_mm: below(&c) },
        None => ThicknessUnseen::NoSupportInView,
    };
    ((None, None), Some(reason))
}

/// What lies under a groove's root, seen from the side scanned
/// ([`GrooveMeasurement::back_side`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BackSide {
    /// The plate below the root is no thicker than a root face
    /// (`max_root_face_mm`): a single-sided preparation (V, Y, single
    /// bevel, U, J, I).
    SingleSided {
        /// Plate thickness below the root (mm): the root face, or 0.
        below_root_mm: f64,
    },
    /// More plate below the root than a root face: the other side is
    /// prepared too (a double V, X, or double bevel, K, seen from one
    /// side; their root lies near mid-thickness).
    DoubleSided {
        /// Plate thickness below the root (mm): the root face and the
        /// other side's groove.
        below_root_mm: f64,
    },
    /// Not known from this profile: no thickness (`Some`: why), or a fill
    /// hides the root (`None`).
    Unknown {
        /// Why there is no thickness; `None` when the fill hides the root.
        thickness_unseen: Option<ThicknessUnseen>,
    },
}

impl GrooveMeasurement {
    /// The back side under the root: from the plate thickness (when the
    /// support is seen) less the depth of the root, against
    /// `max_root_face_mm`. A double V (X) or double bevel (K) scanned from
    /// one side looks like a V or a single bevel with a root at
    /// mid-thickness; without the thickness the back side is unknown (not
    /// guessed).
    ///
    /// ```
    /// use nalgebra::Point2;
    /// use weldscan_groove::{measure_profile, BackSide, GrooveParams};
    /// // A 90° V 10 mm deep, the table beside the plates (beyond ±40 mm)
    /// // `t` below their tops.
    /// let v = |t: f64| -> Vec<Point2<f64>> {
    ///     (0..=600)
    ///         .map(|i| -60.0 + 0.2 * i as f64)
    ///         .map(|s: f64| Point2::new(s, if s.abs() > 40.0 { -t } else if s.abs() < 10.0 { -10.0 + s.abs() } else { 0.0 }))
    ///         .collect()
    /// };
    /// let p = GrooveParams::default();
    /// let x = measure_profile(&v(16.0), &p)?.back_side(&p);
    /// assert!(matches!(x, BackSide::DoubleSided { below_root_mm } if (below_root_mm - 6.0).abs() < 1e-9));
    /// // An X: the table 13 mm below the 10 mm V's root, the groove's depth
    /// // and a 3 mm root face (within `max_root_face_mm`).
    /// let x = measure_profile(&v(23.0), &p)?;
    /// assert!((x.thickness.unwrap() - 23.0).abs() < 1e-9);
    /// assert!(matches!(x.back_side(&p), BackSide::DoubleSided { below_root_mm } if (below_root_mm - 13.0).abs() < 1e-9));
    /// // The table farther below than `max_unseen_root_mm` and than an
    /// // X's back side: bars under the plates: not known.
    /// let far = measure_profile(&v(40.0), &p)?.back_side(&p);
    /// assert!(matches!(far, BackSide::Unknown { thickness_unseen: Some(_) }));
    /// let y = measure_profile(&v(12.0), &p)?.back_side(&p);
    /// assert!(matches!(y, BackSide::SingleSided { below_root_mm } if (below_root_mm - 2.0).abs() < 1e-9));
    /// # Ok::<(), weldscan_groove::GrooveError>(())
    /// ```
    pub fn back_side(&self, params: &GrooveParams) -> BackSide {
        if self.fill.is_some() {
            return BackSide::Unknown { thickness_unseen: None };
        }
        match (self.thickness, self.depth_seen && self.root_seen) {
            (Some(t), true) => {
                let below_root_mm = (t - self.depth).max(0.0);
                if below_root_mm > params.max_root_face_mm {
                    BackSide::DoubleSided { below_root_mm }
                } else {
                    BackSide::SingleSided { below_root_mm }
                }
            }
            _ => BackSide::Unknown {
                thickness_unseen: self.thickness_unseen,
            },
        }
    }
}
