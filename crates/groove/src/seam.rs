//! Groove parameters along the seam.

use std::borrow::Cow;
use std::collections::BTreeMap;

use nalgebra::{DMatrix, Isometry3, Point2, Point3, Vector3};
use weldscan_geometry::{Plane, fit_line3_tls};

use crate::{
    ClassUndecided, GrooveError, GrooveParameter, GrooveParams, Joint, JointClass, PointCloud, ProfileFrame, ScanPoint,
    classify_profile,
};

/// Statistics of one parameter over the profiles measured.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterStats {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation.
    pub std_dev: f64,
    /// Median.
    pub median: f64,
    /// Robust standard deviation: 1.4826 × the median absolute deviation
    /// from the median (the standard deviation for normal values, unmoved by
    /// a few outlying snaps).
    pub robust_sigma: f64,
    /// Smallest and largest.
    pub range: (f64, f64),
    /// Snaps whose value is more than 3 robust σ (1.4826 MAD) from the median.
    pub outliers: Vec<usize>,
}

impl ParameterStats {
    /// Statistics of `(snap, value)` pairs; `None` when empty.
    pub fn from_values(values: &[(usize, f64)]) -> Option<Self> {
        if values.is_empty() {
            return None;
        }
        let n = values.len() as f64;
        let mean = values.iter().map(|v| v.1).sum::<f64>() / n;
        let var = if values.len() > 1 {
            values.iter().map(|v| (v.1 - mean).powi(2)).sum::<f64>() / (n - 1.0)
        } else {
            0.0
        };
        let mut sorted: Vec<f64> = values.iter().map(|v| v.1).collect();
        sorted.sort_by(f64::total_cmp);
        let median = weldscan_numeric::median(&mut sorted.clone())?;
        let sigma = weldscan_numeric::robust_sigma(&mut sorted.clone())?;
        let outliers = values
            .iter()
            .filter(|v| (v.1 - median).abs() > 3.0 * sigma.max(1e-9))
            .map(|v| v.0)
            .collect();
        Some(Self {
            mean,
            std_dev: var.sqrt(),
            median,
            robust_sigma: sigma,
            range: (sorted[0], sorted[sorted.len() - 1]),
            outliers,
        })
    }
}

/// A point of the seam path with its local frame (base frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeamPoint {
    /// Snap.
    pub snap: usize,
    /// The groove root (mm).
    pub root: Point3<f64>,
    /// The groove centre between the top edges (mm).
    pub centre: Point3<f64>,
    /// Unit tangent along the seam at this snap (the cross-section is
    /// normal to it): the line through the on-seam roots (the groove
    /// centres when a fill covers the root in some snap) when they all lie
    /// within `seam_threshold_mm` of it, else their local fit within
    /// `seam_window_mm` (a scan of three or four grooves whose top edges
    /// bow alike: the local fit of its groove centres); the roots of the snaps [`measure_scan`]'s first
    /// pass measured (every snap, but on a long straight scan those it
    /// needed for the direction to settle; of three or four, when more
    /// than half fit a class, only theirs: a snap read as another class
    /// puts its root and edges elsewhere).
    pub tangent: Vector3<f64>,
    /// Unit normal of the groove (out of the part, orthogonal to the tangent).
    pub normal: Vector3<f64>,
    /// Unit bisector from the root towards the opening (orthogonal to the tangent).
    pub bisector: Vector3<f64>,
    /// The root smoothed along the seam: the local fit (a quadratic along
    /// the seam) of the on-seam roots within `seam_window_mm` at this root,
    /// so curved seams keep their shape.
    pub smoothed_root: Point3<f64>,
    /// The root lies farther than `seam_threshold_mm` from the local fit of
    /// the on-seam roots: a plate end, a tack or a stray piece.
    pub off_seam: bool,
}

/// The outcome of [`measure_scan`].
#[derive(Debug, Clone, PartialEq)]
pub struct SeamReport {
    /// Per snap: the joint measured (groove or fillet) or why there is none.
    pub profiles: Vec<Result<Joint, GrooveError>>,
    /// The seam path (snaps with a measurement).
    pub seam: Vec<SeamPoint>,
    /// Statistics per parameter over the profiles that show it, in the
    /// parameter's JSON unit (mm, mm², degrees; fillet snaps count for the
    /// included angle only). Parameters no profile shows are absent.
    pub stats: BTreeMap<GrooveParameter, ParameterStats>,
}

/// Measures every snap of a scan. `plane` is the laser plane (camera
/// frame) the cloud was triangulated with; `base_from_camera[i]` the camera
/// pose of snap `i`.
///
/// Two passes: the roots measured in the laser plane give the seam's
/// direction, then each snap is measured in its cross-section normal to
/// it. On a scan of more than 64 snaps the first pass goes coarse to fine
/// and stops once a straight seam's direction has settled (to 1e-5 rad):
/// a long straight scan's direction then comes from a few dozen evenly
/// spaced snaps, at a fraction of the cost.
pub fn measure_scan(
    cloud: &PointCloud,
    plane: &Plane,
    base_from_camera: &[Isometry3<f64>],
    params: &GrooveParams,
) -> Result<SeamReport, GrooveError> {
    measure_scan_with(cloud, plane, base_from_camera, params, FIRST_PASS_SNAPS)
}

/// [`measure_scan`] with pass 1 starting on about `first_snaps` snaps (see
/// [`first_pass`]).
fn measure_scan_with(
    cloud: &PointCloud,
    plane: &Plane,
    base_from_camera: &[Isometry3<f64>],
    params: &GrooveParams,
    first_snaps: usize,
) -> Result<SeamReport, GrooveError> {
    params.validate()?;
    if cloud.snaps() != base_from_camera.len() {
        return Err(GrooveError::CountMismatch {
            poses: base_from_camera.len(),
            profiles: cloud.snaps(),
        });
    }
    let by_snap = points_by_snap(cloud);
    measure_snaps_with(
        &|s| Cow::Borrowed(by_snap[s].as_ref()),
        plane,
        base_from_camera,
        params,
        first_snaps,
    )
}

/// [`measure_scan`] of a scan kept as no cloud: snap `s`, taken with the
/// camera at `base_from_camera[s]`, has the points `points(s)` (its points
/// of a cloud, in column order; `points` is called once or twice per snap
/// and must give the same points each time). For a caller that makes each
/// snap's points when they are needed (the facade's
/// `Scanner::measure_profiles` triangulates them again): the report of
/// [`measure_scan`] on the cloud of those points, without the memory of
/// the whole cloud.
pub fn measure_snaps<'a>(
    points: &(dyn Fn(usize) -> Cow<'a, [ScanPoint]> + Sync),
    plane: &Plane,
    base_from_camera: &[Isometry3<f64>],
    params: &GrooveParams,
) -> Result<SeamReport, GrooveError> {
    params.validate()?;
    measure_snaps_with(points, plane, base_from_camera, params, FIRST_PASS_SNAPS)
}

/// The snap points of [`measure_snaps`].
type SnapPoints<'p, 'a> = &'p (dyn Fn(usize) -> Cow<'a, [ScanPoint]> + Sync);

/// [`measure_snaps`] with pass 1 starting on about `first_snaps` snaps
/// (`params` validated).
fn measure_snaps_with(
    by_snap: SnapPoints<'_, '_>,
    plane: &Plane,
    base_from_camera: &[Isometry3<f64>],
    params: &GrooveParams,
    first_snaps: usize,
) -> Result<SeamReport, GrooveError> {
    let frame = ProfileFrame::new(plane);
    let n = base_from_camera.len();
    // Pass 1, in the laser plane: the roots lie along the seam whatever the
    // plane's tilt, so they give the seam direction. When a fill or a tack
    // covers the root in some snap, the groove centres (midpoints of the top
    // edges, on the plate surface) give it instead: a root guessed under a
    // fill would tilt the sections out of the plates' normal.
    // (Snaps on all cores with the `parallel` feature, the same results.)
    let first = first_pass(by_snap, &frame, base_from_camera, params, first_snaps);
    let g = guides(&first, &frame, base_from_camera);
    let (guides, root_snaps) = (&g.points, &g.snaps);
    if guides.len() < 2 {
        // Without a seam direction the laser-plane section is all there is
        // (`first_pass` measured every snap).
        let first: Vec<Result<Joint, GrooveError>> = first
            .into_iter()
            .map(|m| m.unwrap_or(Err(GrooveError::Empty { what: "snap profile" })))
            .collect();
        return Ok(SeamReport {
            stats: statistics(&first),
            profiles: first,
            seam: Vec::new(),
        });
    }
    // The seam direction per snap from a local fit of the guides around it
    // (a curved seam has no one direction); the chord through all guides
    // where no local fit exists.
    let chord = chord_of(guides);
    // A straight seam keeps one direction for every snap (a local fit only
    // adds the guides' noise to it): straight when the quadratic through all
    // guides (refit without those off it) bows less than
    // `seam_threshold_mm` from its chord over the guides' span.
    let straight = straight_seam(&g, chord, params);
    // A short groove scan taken for curved by its top edges' bows is fitted
    // through the groove centres between them (see
    // [`short_bow_is_significant`]): what was judged, and on the plate
    // surface, where a root's height may scatter.
    let centres = g.short_scan_centres().filter(|_| straight.is_none());
    let fits = local_seam_fits(centres.as_deref().unwrap_or(guides), chord, params, SeamFit::Sections);
    // On a bent seam each snap's points are turned into its section about
    // the bend's axis (the nearest local fit's centre of curvature).
    let locals: Vec<(Vector3<f64>, Option<Bend>)> = (0..n)
        .map(|snap| match straight {
            Some(t) => (t, None),
            None => root_snaps
                .iter()
                .zip(&fits)
                .filter_map(|(&s, f)| Some((s, f.as_ref()?)))
                .min_by_key(|(s, _)| s.abs_diff(snap))
                .map_or((chord, None), |(_, f)| {
                    let k = f.curvature.norm();
                    let bend = (k > 1e-9).then(|| Bend {
                        point: f.point,
                        tangent: f.tangent,
                        centre: f.point + f.curvature / (k * k),
                    });
                    (f.tangent, bend)
                }),
        })
        .collect();
    let tangents: Vec<Vector3<f64>> = locals.iter().map(|l| l.0).collect();
    // Pass 2, in the true cross-section: points projected along the seam
    // onto the plane normal to it (an oblique laser plane stretches heights
    // and angles). Per snap its axes: across (the laser line's direction
    // without its seam component) and up (towards the camera).
    let axes: Vec<(Vector3<f64>, Vector3<f64>)> = base_from_camera
        .iter()
        .zip(&tangents)
        .map(|(pose, &tangent)| {
            let r = pose.rotation;
            let across = r * frame.e_s;
            let across = (across - tangent * across.dot(&tangent)).normalize();
            let up = tangent.cross(&across);
            (across, if up.dot(&(r * frame.e_h)) < 0.0 { -up } else { up })
        })
        .collect();
    let snaps: Vec<usize> = (0..n).collect();
    // The seam point of a snap (its points `pts`) measured in its section.
    let seam_point = |snap: usize, pts: &[ScanPoint], m: &Joint| {
        let (across, up) = axes[snap];
        let tangent = tangents[snap];
        // The section point nearest the snap's own laser line.
        let along = match locals[snap].1 {
            Some(b) => b.point.coords.dot(&tangent),
            None => pts.iter().map(|p| p.base.coords.dot(&tangent)).sum::<f64>() / pts.len().max(1) as f64,
        };
        let to3 = |q: &Point2<f64>| Point3::from(across * q.x + up * q.y + tangent * along);
        let (root, centre) = (to3(&m.root()), to3(&m.centre()));
        let b2 = m.bisector();
        let bis = across * b2.x + up * b2.y;
        let bisector = (bis - tangent * bis.dot(&tangent)).normalize();
        SeamPoint {
            snap,
            root,
            centre,
            tangent,
            normal: up,
            bisector,
            smoothed_root: root,
            off_seam: false,
        }
    };
    // Per snap its joint and seam point, on all cores (the seam point reads
    // all the snap's points too).
    let measured: Vec<(Result<Joint, GrooveError>, Option<SeamPoint>)> = weldscan_numeric::par::map(&snaps, |&s| {
        let (across, up) = &axes[s];
        let (_, bend) = &locals[s];
        let points = by_snap(s);
        let section = |q: &Point3<f64>| Point2::new(q.coords.dot(across), q.coords.dot(up));
        // (The bend chosen once per snap, not per point.)
        let pts: Vec<Point2<f64>> = match bend {
            None => points.iter().map(|p| section(&p.base)).collect(),
            Some(b) => points.iter().map(|p| section(&b.section_point(&p.base))).collect(),
        };
        if pts.is_empty() {
            return (Err(GrooveError::Empty { what: "snap profile" }), None);
        }
        let m = classify_profile(&pts, params);
        let point = m.as_ref().ok().map(|j| seam_point(s, &points, j));
        (m, point)
    });
    let (profiles, points): (Vec<_>, Vec<_>) = measured.into_iter().unzip();
    let mut seam: Vec<SeamPoint> = points.into_iter().flatten().collect();
    smooth_seam(&mut seam, params);
    Ok(SeamReport {
        stats: statistics(&profiles),
        profiles,
        seam,
    })
}

/// Each snap's points in cloud order: slices of the cloud when its points
/// come snap by snap (as [`assemble`](crate::assemble) and the facade's
/// scanner write them), else copies gathered per snap (points of a snap
/// past the cloud's count are left out either way).
fn points_by_snap(cloud: &PointCloud) -> Vec<Cow<'_, [ScanPoint]>> {
    let n = cloud.snaps();
    let points = &cloud.points;
    let grouped = points.windows(2).all(|w| w[0].snap <= w[1].snap) && points.last().is_none_or(|p| p.snap < n);
    if !grouped {
        return cloud
            .indices_by_snap()
            .into_iter()
            .map(|idx| Cow::Owned(idx.into_iter().map(|i| points[i]).collect()))
            .collect();
    }
    let mut start = 0;
    (0..n)
        .map(|snap| {
            let len = points[start..].iter().take_while(|p| p.snap == snap).count();
            start += len;
            Cow::Borrowed(&points[start - len..start])
        })
        .collect()
}

/// Pass 1 measures every snap of a scan of at most twice this many snaps;
/// a longer scan starts with about this many, evenly spaced (see
/// [`first_pass`]).
const FIRST_PASS_SNAPS: usize = 32;

/// A straight seam's direction has settled when it turns by less than this
/// (rad) as pass 1 doubles its snaps: re-projecting a profile whose points
/// spread 10 mm along the seam moves them by less than 1e-4 mm.
const DIRECTION_SETTLED_RAD: f64 = 1e-5;

/// Pass 1 of [`measure_scan`]: each snap's joint in the laser plane, `None`
/// for the snaps it did not need. A scan of more than `2 · first_snaps`
/// snaps ([`FIRST_PASS_SNAPS`]) is measured coarse to fine (every `2^k`-th
/// snap, starting with about `first_snaps` of them, `k` falling by one per
/// round): once two rounds in a row show a straight seam whose
/// direction turned by at most [`DIRECTION_SETTLED_RAD`], more roots would
/// not move the sections, and the other snaps are left to pass 2. A bent
/// seam, or one whose direction does not settle, has every snap measured,
/// as a short scan has.
fn first_pass(
    by_snap: SnapPoints<'_, '_>,
    frame: &ProfileFrame,
    base_from_camera: &[Isometry3<f64>],
    params: &GrooveParams,
    first_snaps: usize,
) -> Vec<Option<Result<Joint, GrooveError>>> {
    let n = base_from_camera.len();
    let mut first: Vec<Option<Result<Joint, GrooveError>>> = vec![None; n];
    let mut stride = 1;
    if n > first_snaps.saturating_mul(2) {
        while n.div_ceil(2 * stride) >= first_snaps.max(2) {
            stride *= 2;
        }
    }
    let mut previous: Option<Vector3<f64>> = None;
    loop {
        let todo: Vec<usize> = (0..n).step_by(stride).filter(|&s| first[s].is_none()).collect();
        let done = weldscan_numeric::par::map(&todo, |&s| {
            let pts: Vec<_> = by_snap(s).iter().map(|p| frame.to_2d(&p.camera)).collect();
            if pts.is_empty() {
                return Err(GrooveError::Empty { what: "snap profile" });
            }
            classify_profile(&pts, params)
        });
        for (s, m) in todo.into_iter().zip(done) {
            first[s] = Some(m);
        }
        if stride == 1 {
            return first;
        }
        let g = guides(&first, frame, base_from_camera);
        let direction = (g.points.len() >= 2)
            .then(|| straight_seam(&g, chord_of(&g.points), params))
            .flatten();
        if let (Some(a), Some(b)) = (previous, direction)
            && a.dot(&b) > 0.0
            && a.cross(&b).norm() <= DIRECTION_SETTLED_RAD
        {
            return first;
        }
        previous = direction;
        stride /= 2;
    }
}

/// How many snaps measured in pass 1 make a short scan: three or four,
/// too few for a longer scan's straight line to leave out a guide off
/// the others' quadratic (a short scan's bow is tested, its centres may
/// guide the seam, and its snaps of the class most of them fit guide it).
const SHORT_SCAN_SNAPS: std::ops::Range<usize> = 3..5;

/// What pass 1 gives the seam fit.
struct Guides {
    /// Per snap measured (of three or four: of the class more than half
    /// of them fit, if any), its root (its groove centre when some snap's groove holds
    /// a fill, of whichever class), base frame.
    points: Vec<Point3<f64>>,
    /// Those snaps.
    snaps: Vec<usize>,
    /// Two seam-parallel curves to check a short scan's bow by (see
    /// [`short_bow_is_significant`]): the left and the right top edges,
    /// when every snap measured is a groove (the snaps of `points`).
    edges: Option<[Vec<Point3<f64>>; 2]>,
    /// The guides' position standard error (mm, RMS over the guides) when
    /// every guide is a fillet's corner (from its legs' fits).
    corner_standard_error: Option<f64>,
}

impl Guides {
    /// The groove centres (the midpoints of the top edges) of a scan of
    /// three or four guides whose snaps are all grooves.
    fn short_scan_centres(&self) -> Option<Vec<Point3<f64>>> {
        let [left, right] = self
            .edges
            .as_ref()
            .filter(|_| SHORT_SCAN_SNAPS.contains(&self.points.len()))?;
        Some(left.iter().zip(right).map(|(l, r)| nalgebra::center(l, r)).collect())
    }
}

/// The guides of the snaps pass 1 measured (see [`measure_scan`]).
fn guides(
    first: &[Option<Result<Joint, GrooveError>>],
    frame: &ProfileFrame,
    base_from_camera: &[Isometry3<f64>],
) -> Guides {
    let all = || {
        first
            .iter()
            .enumerate()
            .filter_map(|(s, m)| Some((s, m.as_ref()?.as_ref().ok()?)))
    };
    // A snap read as another class than most snaps (a misread profile: a
    // fill's slope or an arc taken for a flank) puts its root and edges
    // elsewhere in the groove. Of a short scan (three or four snaps
    // measured; a longer one's straight line leaves out guides off the
    // others' quadratic), when more than half the snaps fit one
    // class, only those guide the seam. A snap whose class is undecided
    // fits both of its classes (a fill over a U's root reads as a V or a
    // U).
    let fits = |m: &Joint, c: JointClass| {
        m.class() == c
            || m.groove()
                .and_then(|g| g.class_undecided())
                .is_some_and(|ClassUndecided::RootUnderFill { or }| or == c)
    };
    // The class (named, or the other of an undecided snap) most snaps fit.
    let named = all().map(|(_, m)| m.class());
    let other = all()
        .filter_map(|(_, m)| m.groove()?.class_undecided())
        .map(|ClassUndecided::RootUnderFill { or }| or);
    let count = |c: JointClass| all().filter(|(_, m)| fits(m, c)).count();
    // Counted on a short scan only (a long one's snaps are not).
    let snaps = all().count();
    let most = SHORT_SCAN_SNAPS
        .contains(&snaps)
        .then(|| named.chain(other).map(|c| (count(c), c)).max_by_key(|(n, _)| *n))
        .flatten()
        .filter(|(n, _)| 2 * n > snaps)
        .map(|(_, c)| c);
    let measured = || all().filter(move |(_, m)| most.is_none_or(|c| fits(m, c)));
    let filled = all().any(|(_, m)| m.groove().is_some_and(|g| g.fill.is_some()));
    let (points, snaps): (Vec<Point3<f64>>, Vec<usize>) = measured()
        .map(|(s, m)| {
            let g = base_from_camera[s] * frame.to_3d(&if filled { m.centre() } else { m.root() });
            (g, s)
        })
        .unzip();
    let edge = |left: bool| -> Option<Vec<Point3<f64>>> {
        measured()
            .map(|(s, m)| {
                let g = m.groove()?;
                Some(base_from_camera[s] * frame.to_3d(if left { &g.left_edge } else { &g.right_edge }))
            })
            .collect()
    };
    let edges = edge(true).zip(edge(false)).map(|(l, r)| [l, r]);
    let corner_standard_error = measured()
        .map(|(_, m)| m.fillet().map(|f| f.corner_standard_error.powi(2)))
        .sum::<Option<f64>>()
        .map(|sum| (sum / snaps.len().max(1) as f64).sqrt());
    Guides {
        points,
        snaps,
        edges,
        corner_standard_error,
    }
}

/// The unit direction of the line through `guides` (at least two),
/// oriented from the first towards the last.
fn chord_of(guides: &[Point3<f64>]) -> Vector3<f64> {
    let chord = fit_line3_tls(guides).map_or(Vector3::x(), |l| l.direction.into_inner());
    if (guides[guides.len() - 1] - guides[0]).dot(&chord) < 0.0 {
        -chord
    } else {
        chord
    }
}

/// Flags the roots off the seam and smooths the others (see
/// [`SeamPoint::smoothed_root`]).
fn smooth_seam(seam: &mut [SeamPoint], params: &GrooveParams) {
    let roots: Vec<Point3<f64>> = seam.iter().map(|p| p.root).collect();
    let Some(first) = seam.first() else {
        return;
    };
    let fits = local_seam_fits(&roots, first.tangent, params, SeamFit::Smoothing);
    for (p, fit) in seam.iter_mut().zip(fits) {
        if let Some(f) = fit {
            p.smoothed_root = f.point;
            p.off_seam = f.off_seam;
        }
    }
}

/// The seam's direction when it is straight (see [`measure_scan`]): the
/// line through the guides within `seam_threshold_mm` of their quadratic
/// fit along `chord`, oriented along it; `None` for a curved seam (from
/// three or four guides: see [`short_bow_is_significant`]).
fn straight_seam(guides: &Guides, chord: Vector3<f64>, params: &GrooveParams) -> Option<Vector3<f64>> {
    let roots = guides.points.as_slice();
    let mid = Point3::from(roots.iter().fold(Vector3::zeros(), |a, r| a + r.coords) / roots.len() as f64);
    let along: Vec<f64> = roots.iter().map(|r| (r - mid).dot(&chord)).collect();
    let (lo, hi) = along
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| (a.min(t), b.max(t)));
    let half = 0.5 * (hi - lo);
    if half.is_nan() || half <= 0.0 {
        return None;
    }
    let t: Vec<f64> = along.iter().map(|a| (a - 0.5 * (lo + hi)) / half).collect();
    let all = vec![true; roots.len()];
    let degree = if roots.len() >= 5 { 2 } else { 1 };
    let mut coef = polynomial_fit(roots, &t, &all, degree)?;
    let on: Vec<bool> = roots
        .iter()
        .zip(&t)
        .map(|(r, &tj)| (r - polynomial_at(&coef, tj)).norm() <= params.seam_threshold_mm)
        .collect();
    let refit = on.iter().filter(|k| **k).count() > degree + 1;
    if refit {
        coef = polynomial_fit(roots, &t, &on, degree)?;
    }
    // Over t in [−1, 1] the quadratic term bows |c₂| from its chord: a
    // seam is curved when that bow exceeds `seam_threshold_mm`, or when it
    // stands out of the roots' scatter (a mild bend still turns the
    // tangent by 2 |c₂| / half-span at the ends, which tilts the sections
    // there).
    if coef.get(2).is_some_and(|c2| {
        c2.norm() > params.seam_threshold_mm
            || bow_is_significant(roots, &t, if refit { &on } else { &all }, &coef, params.seam_bow_sigmas)
    }) || short_bow_is_significant(guides, &t, half, params.seam_bow_sigmas)
    {
        return None;
    }
    let kept: Vec<Point3<f64>> = roots.iter().zip(&on).filter(|(_, k)| **k).map(|(r, _)| *r).collect();
    let d = fit_line3_tls(if kept.len() >= 2 { &kept } else { roots })
        .ok()?
        .direction
        .into_inner();
    Some(if d.dot(&chord) < 0.0 { -d } else { d })
}

/// Whether the quadratic term of `coef` (the fit of [`polynomial_fit`]
/// through the points `keep` selects, at `t`) exceeds
/// `sigmas` standard errors: the scatter of
/// the points about the fit across the seam (two coordinates; the third
/// is the parameter), by the least-squares covariance of the
/// coefficient. `false` with fewer than five points (no scatter left to
/// judge it by).
fn bow_is_significant(points: &[Point3<f64>], t: &[f64], keep: &[bool], coef: &[Vector3<f64>], sigmas: f64) -> bool {
    let Some(c2) = coef.get(2) else {
        return false;
    };
    let rows: Vec<usize> = (0..points.len()).filter(|&j| keep[j]).collect();
    if rows.len() < 5 {
        return false;
    }
    let dof = 2.0 * (rows.len() - 3) as f64;
    let variance = rows
        .iter()
        .map(|&j| (points[j] - polynomial_at(coef, t[j])).norm_squared())
        .sum::<f64>()
        / dof;
    let a = DMatrix::from_fn(rows.len(), 3, |i, k| t[rows[i]].powi(k as i32));
    let Some(inverse) = (a.transpose() * a).try_inverse() else {
        return false;
    };
    let se = (variance * inverse[(2, 2)]).sqrt();

    c2.norm() > sigmas * se
}

/// Whether the bow of a scan of three or four guides at `t` (along the
/// chord, in units of `half` mm; too few for [`bow_is_significant`]'s
/// scatter: a quadratic through three leaves none) stands more than
/// `sigmas` standard errors out of the guides' noise, judged by what else
/// pass 1 measured at the same snaps:
///
/// - grooves: the left and right top edges lie on two seam-parallel
///   curves either side of the groove centres' (their midpoints). On a
///   bend each edge's quadratic (in the guides' `t`) bows as the centres'
///   scaled by `1 − d·κ` (`d` the edge's mean offset from the centres,
///   `κ` the centres' curvature vector: a parallel curve nearer the
///   bend's centre bows less), so each gives an estimate of the centres'
///   bow; the two estimates' scatter is their noise, the standard error
///   of one, and the bow tested is their mean. The roots take no part (a
///   curved short groove scan is fitted through the centres): a stray
///   root (a tack) or a root's height scatter does not decide. A misread
///   snap moves its edges apart and keeps the scan straight;
/// - fillet corners: their standard error from the legs' fits, through
///   the least-squares covariance of the quadratic term.
///
/// `false` for any other count or mix of snaps: those scans stay
/// straight.
fn short_bow_is_significant(guides: &Guides, t: &[f64], half: f64, sigmas: f64) -> bool {
    let roots = guides.points.as_slice();
    if !SHORT_SCAN_SNAPS.contains(&roots.len()) {
        return false;
    }
    let all = vec![true; roots.len()];
    let bow = |points: &[Point3<f64>]| polynomial_fit(points, t, &all, 2).and_then(|c| c.get(2).copied());
    let (estimate, se) = if let (Some(edges), Some(centres)) = (&guides.edges, guides.short_scan_centres()) {
        let Some(c2) = bow(&centres) else {
            return false;
        };
        // t is the distance along the chord in units of `half` mm: the
        // curvature vector is 2 c₂ / half².
        let kappa = 2.0 * c2 / (half * half);
        let mut estimates = Vec::new();
        for curve in edges {
            let Some(c) = bow(curve) else {
                return false;
            };
            let offset = curve.iter().zip(&centres).map(|(e, m)| e - m).sum::<Vector3<f64>>() / centres.len() as f64;
            let scale = 1.0 - offset.dot(&kappa);
            if scale <= 0.0 {
                return false;
            }
            estimates.push(c / scale);
        }
        let mean = estimates.iter().sum::<Vector3<f64>>() / estimates.len() as f64;
        // The bows lie across the chord: two coordinates per estimate.
        let dof = 2.0 * (estimates.len() - 1) as f64;
        let variance = estimates.iter().map(|e| (e - mean).norm_squared()).sum::<f64>() / dof;
        (mean, variance.sqrt())
    } else if let Some(sigma) = guides.corner_standard_error {
        let Some(c2) = bow(roots) else {
            return false;
        };
        let a = DMatrix::from_fn(roots.len(), 3, |i, k| t[i].powi(k as i32));
        let Some(inverse) = (a.transpose() * a).try_inverse() else {
            return false;
        };
        (c2, sigma * inverse[(2, 2)].sqrt())
    } else {
        return false;
    };
    estimate.norm() > sigmas * se
}

/// The seam around one root, fitted through the roots near it.
struct LocalSeam {
    /// The fitted seam point at the root.
    point: Point3<f64>,
    /// The unit tangent there.
    tangent: Vector3<f64>,
    /// The root lies farther than `seam_threshold_mm` from the fit.
    off_seam: bool,
    /// The curvature vector there (1/mm, towards the bend's centre; zero
    /// for a line fit).
    curvature: Vector3<f64>,
}

/// A bend of the seam at a snap: the seam point, its unit tangent, and
/// the centre of curvature.
#[derive(Clone, Copy)]
struct Bend {
    point: Point3<f64>,
    tangent: Vector3<f64>,
    centre: Point3<f64>,
}

impl Bend {
    /// `p` turned about the bend's axis (through its centre, normal to
    /// the seam's plane) into the plane normal to the seam at `point`: a
    /// laser line crosses a bent seam obliquely, and its points off the
    /// section lie on the bend's circles, not on lines along the tangent.
    fn section_point(&self, p: &Point3<f64>) -> Point3<f64> {
        let inward = self.centre - self.point;
        let r = inward.norm();
        let n = inward / r;
        let axis = self.tangent.cross(&n);
        let v = p - self.centre;
        let radial = v - axis * v.dot(&axis);
        let rho = radial.norm();
        self.centre + axis * v.dot(&axis) - n * rho
    }
}

/// What [`local_seam_fits`] fits for.
#[derive(Clone, Copy, PartialEq, Eq)]
enum SeamFit {
    /// The sections of a curved seam (pass 1's guides): the tangent and
    /// curvature at each root, a quadratic also through three roots
    /// around it (the line through them has the chord's direction, and no
    /// curvature for the bend's mapping; a short scan's middle snap).
    Sections,
    /// The smoothed roots and the off-seam flags of pass 2's roots: a
    /// line through three roots around it (a quadratic through three
    /// would pass through each and flag none).
    Smoothing,
}

/// Per root, the seam fitted through the roots within half
/// `seam_window_mm` of it (the three nearest when fewer lie there): a
/// quadratic in the distance along their line (a line for three roots
/// around it; curved seams keep their shape, and a line through roots
/// spread unevenly about the root would lean by the curvature),
/// trimmed of the roots farther than `seam_threshold_mm` from it one at a
/// time, worst first (plate ends, tacks, stray pieces); a root with fewer
/// than two others within the window is also off the seam when it lies
/// farther than `seam_threshold_mm` from the line through its three
/// nearest others. Tangents are oriented along
/// `chord`; `None` with fewer than three roots. With
/// [`SeamFit::Sections`] three roots around it give a quadratic too.
fn local_seam_fits(
    roots: &[Point3<f64>],
    chord: Vector3<f64>,
    params: &GrooveParams,
    fit: SeamFit,
) -> Vec<Option<LocalSeam>> {
    let half = 0.5 * params.seam_window_mm;
    // Roots on all cores with the `parallel` feature (each fit depends on
    // its root only: the same fits).
    weldscan_numeric::par::map(roots, |r0| {
        let mut near: Vec<Point3<f64>> = roots.iter().filter(|r| (*r - r0).norm() <= half).copied().collect();
        // Sparse snaps or a stray root far from the others: the three
        // roots nearest, and the root is tested against the line
        // through its nearest others (it cannot pull a fit it is left
        // out of).
        let mut stray = false;
        if near.len() < 3 {
            near = roots.to_vec();
            near.sort_by(|a, b| (a - r0).norm().total_cmp(&(b - r0).norm()));
            let others: Vec<Point3<f64>> = near.iter().skip(1).take(3).copied().collect();
            if others.len() >= 2
                && let Ok(line) = fit_line3_tls(&others)
            {
                stray = line.distance(r0) > params.seam_threshold_mm;
            }
            near.truncate(3);
        }
        if near.len() < 3 {
            return None;
        }
        let mut dir = fit_line3_tls(&near).ok()?.direction.into_inner();
        if dir.dot(&chord) < 0.0 {
            dir = -dir;
        }
        let t: Vec<f64> = near.iter().map(|r| (r - r0).dot(&dir) / half).collect();
        // At a seam's end the roots lie on one side: a line through
        // them leans by the curvature, so a quadratic from three on;
        // four roots lie unevenly about the root wherever they are
        // (a line through them has the chord's direction, the tangent
        // at their middle, not at the root), so a quadratic too.
        let one_sided = t.iter().all(|&x| x >= -1e-9) || t.iter().all(|&x| x <= 1e-9);
        let degree = if near.len() >= 4 || one_sided || fit == SeamFit::Sections {
            2
        } else {
            1
        };
        let all = vec![true; near.len()];
        // Trimmed fit: the root farthest from the fit is left out while
        // it lies beyond `seam_threshold_mm` and more than `degree + 2`
        // roots remain (one stray root must not pull its neighbours'
        // fits off them); clean roots keep the plain fit.
        let mut keep = all;
        let mut coef = polynomial_fit(&near, &t, &keep, degree)?;
        loop {
            let worst = near
                .iter()
                .zip(&t)
                .enumerate()
                .filter(|(j, _)| keep[*j])
                .map(|(j, (r, &tj))| (j, (r - polynomial_at(&coef, tj)).norm()))
                .max_by(|a, b| a.1.total_cmp(&b.1));
            let Some((j, d)) = worst else { break };
            if d <= params.seam_threshold_mm || keep.iter().filter(|k| **k).count() <= degree + 2 {
                break;
            }
            keep[j] = false;
            coef = polynomial_fit(&near, &t, &keep, degree)?;
        }
        let point = polynomial_at(&coef, 0.0);
        let d1 = coef.get(1).copied()?;
        let mut tangent = d1.try_normalize(1e-12)?;
        if tangent.dot(&chord) < 0.0 {
            tangent = -tangent;
        }
        let d2 = coef.get(2).map_or(Vector3::zeros(), |c| 2.0 * c);
        let curvature = (d2 - tangent * d2.dot(&tangent)) / d1.norm_squared();
        Some(LocalSeam {
            point,
            tangent,
            off_seam: stray || (r0 - point).norm() > params.seam_threshold_mm,
            curvature,
        })
    })
}

/// Least-squares polynomial of `degree` through the points `keep` selects,
/// each coordinate in `t`: its coefficient vectors, constant first.
fn polynomial_fit(points: &[Point3<f64>], t: &[f64], keep: &[bool], degree: usize) -> Option<Vec<Vector3<f64>>> {
    let rows: Vec<usize> = (0..points.len()).filter(|&j| keep[j]).collect();
    if rows.len() <= degree {
        return None;
    }
    let a = DMatrix::from_fn(rows.len(), degree + 1, |i, k| t[rows[i]].powi(k as i32));
    let b = DMatrix::from_fn(rows.len(), 3, |i, c| points[rows[i]][c]);
    // The SVD of a matrix with a NaN or infinite entry does not converge.
    if !a.iter().chain(b.iter()).all(|v| v.is_finite()) {
        return None;
    }
    let x = a.svd(true, true).solve(&b, 1e-12).ok()?;
    Some(
        (0..=degree)
            .map(|k| Vector3::new(x[(k, 0)], x[(k, 1)], x[(k, 2)]))
            .collect(),
    )
}

/// The polynomial of [`polynomial_fit`] at `t`.
fn polynomial_at(coef: &[Vector3<f64>], t: f64) -> Point3<f64> {
    Point3::from(coef.iter().rev().fold(Vector3::zeros(), |acc, c| acc * t + c))
}

fn statistics(profiles: &[Result<Joint, GrooveError>]) -> BTreeMap<GrooveParameter, ParameterStats> {
    GrooveParameter::ALL
        .into_iter()
        .filter_map(|p| {
            let values: Vec<(usize, f64)> = profiles
                .iter()
                .enumerate()
                .filter_map(|(s, j)| Some((s, j.as_ref().ok()?.value(p)?)))
                .collect();
            Some((p, ParameterStats::from_values(&values)?))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Rotation3, UnitQuaternion};

    /// A 90° V (20 mm wide, 10 mm deep, tops at z = 0) along the base y
    /// axis, `snaps` snaps `spacing` mm apart, the laser line turned `yaw`
    /// from across the seam; heights with ±0.01 mm of noise and the seam
    /// wandering ±0.02 mm across from snap to snap (a fixed sequence).
    fn straight_v_scan(snaps: usize, spacing: f64, yaw: f64) -> (PointCloud, Plane, Vec<Isometry3<f64>>) {
        let v = |_: usize, u: f64| if u.abs() < 10.0 { -10.0 + u.abs() } else { 0.0 };
        straight_scan(snaps, spacing, yaw, &v)
    }

    /// The scan of [`straight_v_scan`] with snap `k`'s section `height(k,
    /// u)` (`u` across from the seam, tops at 0).
    fn straight_scan(
        snaps: usize,
        spacing: f64,
        yaw: f64,
        height: &dyn Fn(usize, f64) -> f64,
    ) -> (PointCloud, Plane, Vec<Isometry3<f64>>) {
        // A fixed pseudo-random sequence in [-1, 1).
        let noise = |i: u64| {
            let x = i
                .wrapping_mul(0x9E37_79B9_7F4A_7C15)
                .rotate_left(29)
                .wrapping_mul(0xBF58_476D_1CE4_E5B9);
            (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        };
        let d = Vector3::new(yaw.cos(), yaw.sin(), 0.0);
        let z_cam = -Vector3::z();
        let rot = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[d, z_cam.cross(&d), z_cam]));
        let mut cloud = PointCloud::default();
        let mut poses = Vec::new();
        for k in 0..snaps {
            let seam = Point3::new(0.02 * noise(k as u64), k as f64 * spacing, 0.0);
            let pose = Isometry3::from_parts(
                (seam.coords + Vector3::z() * 300.0).into(),
                UnitQuaternion::from_rotation_matrix(&rot),
            );
            for i in 0..=600 {
                let q = seam + d * (-30.0 + 0.1 * i as f64);
                let z = height(k, q.x - seam.x) + 0.01 * noise(1_000_003 * k as u64 + i);
                let base = Point3::new(q.x, q.y, z);
                cloud.points.push(ScanPoint {
                    base,
                    camera: pose.inverse_transform_point(&base),
                    snap: k,
                    column: i as f64,
                });
            }
            poses.push(pose);
        }
        cloud.dropouts = vec![0; snaps];
        // The laser plane is the camera's y = 0 (the points lie in it up to their noise).
        let plane = Plane::from_point_normal(&Point3::new(0.0, 0.0, 300.0), &Vector3::y()).unwrap();
        (cloud, plane, poses)
    }

    #[test]
    fn a_long_straight_scan_needs_few_first_pass_snaps_and_keeps_its_answers() {
        let (cloud, plane, poses) = straight_v_scan(300, 2.0, 20f64.to_radians());
        let params = GrooveParams::default();
        let frame = ProfileFrame::new(&plane);
        let by_snap = points_by_snap(&cloud);
        let measured = first_pass(&|s| by_snap[s].clone(), &frame, &poses, &params, FIRST_PASS_SNAPS)
            .iter()
            .filter(|m| m.is_some())
            .count();
        // Every 8th snap (38), then every 4th: the direction settled.
        assert_eq!(measured, 75, "pass 1 measured {measured} of 300 snaps");
        let sparse = measure_scan(&cloud, &plane, &poses, &params).unwrap();
        let full = measure_scan_with(&cloud, &plane, &poses, &params, usize::MAX).unwrap();
        assert_eq!(sparse.seam.len(), 300);
        assert_eq!(full.seam.len(), 300);
        let (mut worst_value, mut worst_point, mut worst_turn) = (0.0f64, 0.0f64, 0.0f64);
        for ((a, b), (pa, pb)) in sparse
            .seam
            .iter()
            .zip(&full.seam)
            .zip(sparse.profiles.iter().zip(&full.profiles))
        {
            let (ja, jb) = (pa.as_ref().unwrap(), pb.as_ref().unwrap());
            assert_eq!(ja.class(), jb.class());
            for p in GrooveParameter::ALL {
                if let (Some(x), Some(y)) = (ja.value(p), jb.value(p)) {
                    worst_value = worst_value.max((x - y).abs());
                }
            }
            worst_point = worst_point
                .max((a.root - b.root).norm())
                .max((a.smoothed_root - b.smoothed_root).norm());
            worst_turn = worst_turn.max(a.tangent.cross(&b.tangent).norm());
        }
        eprintln!(
            "300 snaps, pass 1 on {measured}: values within {worst_value:.2e} (mm, mm², °), roots within \
             {worst_point:.2e} mm, tangents within {worst_turn:.2e} rad of pass 1 on every snap"
        );
        assert!(worst_turn <= DIRECTION_SETTLED_RAD, "tangents {worst_turn}");
        assert!(
            worst_value <= 1e-3 && worst_point <= 1e-3,
            "{worst_value} {worst_point}"
        );
    }

    #[test]
    fn a_cloud_in_any_order_gives_the_report_of_its_snap_ordered_cloud() {
        let (cloud, plane, poses) = straight_v_scan(12, 2.0, 10f64.to_radians());
        // The same points column by column (snaps interleaved), each
        // snap's points still in their order.
        let mut mixed = cloud.clone();
        mixed
            .points
            .sort_by(|a, b| a.column.total_cmp(&b.column).then(a.snap.cmp(&b.snap)));
        assert!(mixed.points.windows(2).any(|w| w[0].snap > w[1].snap));
        let by_snap = points_by_snap(&mixed);
        assert!(by_snap.iter().all(|p| matches!(p, Cow::Owned(_))));
        assert!(points_by_snap(&cloud).iter().all(|p| matches!(p, Cow::Borrowed(_))));
        for (snap, pts) in by_snap.iter().enumerate() {
            let own: Vec<ScanPoint> = cloud.points.iter().filter(|p| p.snap == snap).copied().collect();
            assert_eq!(pts.as_ref(), own.as_slice(), "snap {snap}");
        }
        let params = GrooveParams::default();
        assert_eq!(
            measure_scan(&mixed, &plane, &poses, &params).unwrap(),
            measure_scan(&cloud, &plane, &poses, &params).unwrap()
        );
    }

    #[test]
    fn a_short_scan_measures_every_snap_in_pass_1() {
        let (cloud, plane, poses) = straight_v_scan(2 * FIRST_PASS_SNAPS, 2.0, 20f64.to_radians());
        let frame = ProfileFrame::new(&plane);
        let by_snap = points_by_snap(&cloud);
        let first = first_pass(
            &|s| by_snap[s].clone(),
            &frame,
            &poses,
            &GrooveParams::default(),
            FIRST_PASS_SNAPS,
        );
        assert!(first.iter().all(|m| m.as_ref().is_some_and(|m| m.is_ok())));
    }

    /// Three snaps 15 mm apart of the V of [`straight_v_scan`] (bevels
    /// 45°, the laser line 20° from across the seam), the last one read as
    /// another class: a single bevel (its flank from the left edge down to
    /// a square face 2 mm right of the V's root). Its root and centre lie
    /// off the V's seam: the seam's direction is the two V snaps' (main:
    /// the bevel's guide turned the sections, snap 0's left bevel read
    /// 44.22°).
    #[test]
    fn a_snap_read_as_another_class_does_not_guide_the_seam() {
        let height = |k: usize, u: f64| match k {
            2 if u > -10.0 && u < 2.0 => -10.0 * (u + 10.0) / 12.0,
            2 => 0.0,
            _ if u.abs() < 10.0 => -10.0 + u.abs(),
            _ => 0.0,
        };
        let (cloud, plane, poses) = straight_scan(3, 15.0, 20f64.to_radians(), &height);
        let report = measure_scan(&cloud, &plane, &poses, &GrooveParams::default()).unwrap();
        let class = |k: usize| report.profiles[k].as_ref().map(Joint::class).ok();
        assert_eq!(class(2), Some(JointClass::SingleBevel));
        for k in 0..2 {
            assert_eq!(class(k), Some(JointClass::SingleV), "snap {k}");
            let j = report.profiles[k].as_ref().unwrap();
            for p in [GrooveParameter::LeftBevel, GrooveParameter::RightBevel] {
                let got = j.value(p).unwrap();
                assert!((got - 45.0).abs() < 0.1, "snap {k} {p}: {got:.3}°");
            }
        }
    }
}
