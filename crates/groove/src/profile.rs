//! Groove parameters of one profile, in the laser plane.
//!
//! The profile's camera-frame points are expressed in the laser plane as
//! `(s, h)`: `s` along the stripe (the camera's x projected into the plane),
//! `h` across it, growing towards the camera (height above the part for a
//! sensor looking down). The profile is split into straight pieces by
//! sequential RANSAC with a contiguity rule (reflections and dropouts leave
//! holes, not bridges), the pieces are classified (plate tops, flanks,
//! table), and the key points are intersections of the fitted lines.

use nalgebra::{Matrix3, Point2, Point3, Unit, Vector2, Vector3};
use weldscan_geometry::{Line2, Plane, RansacParams, Threshold, fit_line2_tls, median, ransac};

use crate::GrooveError;
use crate::ribs::{RibParams, crests};

/// The laser plane's 2-D frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfileFrame {
    /// Origin: the plane's point nearest the camera centre.
    pub origin: Point3<f64>,
    /// Unit direction of `s` (camera frame).
    pub e_s: Vector3<f64>,
    /// Unit direction of `h` (camera frame), towards the camera.
    pub e_h: Vector3<f64>,
}

impl ProfileFrame {
    /// The frame of a laser plane given in the camera frame.
    pub fn new(plane: &Plane) -> Self {
        let n = plane.normal.into_inner();
        let e_s = (Vector3::x() - n * n.x).normalize();
        let mut e_h = n.cross(&e_s);
        if e_h.z > 0.0 {
            e_h = -e_h;
        }
        Self {
            origin: plane.origin_point(),
            e_s,
            e_h,
        }
    }

    /// `(s, h)` of a camera-frame point (projected onto the plane).
    pub fn to_2d(&self, p: &Point3<f64>) -> Point2<f64> {
        let d = p - self.origin;
        Point2::new(d.dot(&self.e_s), d.dot(&self.e_h))
    }

    /// The camera-frame point of `(s, h)`.
    pub fn to_3d(&self, q: &Point2<f64>) -> Point3<f64> {
        self.origin + self.e_s * q.x + self.e_h * q.y
    }
}

/// Settings of [`measure_profile`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrooveParams {
    /// Distance (mm) within which points belong to a straight piece.
    pub line_threshold_mm: f64,
    /// Fewest points of a piece.
    pub min_segment_points: usize,
    /// Largest hole (mm along `s`) inside one piece.
    pub max_gap_mm: f64,
    /// Pieces within this angle (rad) of the plate tops count as flat.
    pub flat_angle: f64,
    /// Most pieces extracted.
    pub max_segments: usize,
    /// Seed of the line RANSAC.
    pub seed: u64,
    /// Points this close (mm) to an edge or the root are left out of the
    /// final line fits (they lie within the threshold of both lines).
    pub corner_trim_mm: f64,
    /// A hole wider than this (mm) ends a flank at the root.
    pub end_hole_mm: f64,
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
    /// Roots farther than this (mm) from the seam line do not steer its
    /// direction ([`measure_scan`](crate::measure_scan), a RANSAC line).
    pub seam_threshold_mm: f64,
    /// Length (mm) along the seam over which roots are smoothed.
    pub seam_window_mm: f64,
    /// Flat pieces within this height (mm) of the highest flat level are
    /// plate tops; a support lies lower than the tops by more.
    pub top_band_mm: f64,
    /// Walking down a flank, a step that turns more than this (rad) from
    /// its line ends it (floor samples near the corner).
    pub end_turn_angle: f64,
}

impl Default for GrooveParams {
    /// 0.2 mm, 10 points, 2 mm holes, 10° flat tolerance, 12 pieces, 300
    /// RANSAC points, a 2 mm support band, ribs 0.3 mm high within 3 mm,
    /// roots within 0.5 mm of the seam line, smoothed over 25 mm, tops
    /// within 3 mm of the highest level, flank ends at a 20° turn.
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
            min_root_gap_mm: 0.5,
            max_bevel_root_gap_mm: 5.0,
            ransac_points: 300,
            support_band_mm: 2.0,
            rib_prominence_mm: 0.3,
            rib_window_mm: 3.0,
            seam_threshold_mm: 0.5,
            seam_window_mm: 25.0,
            top_band_mm: 3.0,
            end_turn_angle: 20f64.to_radians(),
        }
    }
}

/// A straight piece of the profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// The fitted line (TLS on its points).
    pub line: Line2,
    /// Its points, ordered by `s`.
    pub points: Vec<Point2<f64>>,
    /// RMS distance of its points from the line (mm).
    pub rms: f64,
}

impl Segment {
    pub(crate) fn from_points(points: Vec<Point2<f64>>) -> Result<Self, GrooveError> {
        let mut line = fit_line2_tls(&points)?;
        if line.direction().x < 0.0 {
            line = Line2 {
                normal: -line.normal,
                distance: -line.distance,
            };
        }
        let rms = (points.iter().map(|p| line.signed_distance(p).powi(2)).sum::<f64>() / points.len() as f64).sqrt();
        Ok(Self { line, points, rms })
    }

    /// The piece refit on the points `keep` accepts (corner points lie
    /// within the threshold of two lines and bias a fit); the piece itself
    /// when fewer than `min_points` remain or the refit fails.
    pub(crate) fn refit_keeping(&self, keep: impl Fn(&Point2<f64>) -> bool, min_points: usize) -> Segment {
        let pts: Vec<Point2<f64>> = self.points.iter().copied().filter(|p| keep(p)).collect();
        if pts.len() < min_points {
            return self.clone();
        }
        Segment::from_points(pts).unwrap_or_else(|_| self.clone())
    }

    pub(crate) fn s_range(&self) -> (f64, f64) {
        (self.points[0].x, self.points[self.points.len() - 1].x)
    }

    /// Angle of the line from the `s` axis (rad, in (−π/2, π/2]).
    fn slope(&self) -> f64 {
        let d = self.line.direction();
        (d.y / d.x).atan()
    }

    /// Standard errors of the line's angle (rad) and offset (mm) from its
    /// residuals and the spread of its points.
    pub(crate) fn standard_errors(&self) -> (f64, f64) {
        let n = self.points.len() as f64;
        let d = self.line.direction();
        let c = self.points.iter().fold(Vector2::zeros(), |a, p| a + p.coords) / n;
        let spread: f64 = self.points.iter().map(|p| (p.coords - c).dot(&d).powi(2)).sum();
        let sigma = self.rms * (n / (n - 2.0).max(1.0)).sqrt();
        (sigma / spread.max(1e-12).sqrt(), sigma / n.sqrt())
    }
}

/// Splits a profile (points in any order) into straight pieces.
pub fn segment_profile(points: &[Point2<f64>], params: &GrooveParams) -> Result<Vec<Segment>, GrooveError> {
    if points.is_empty() {
        return Err(GrooveError::Empty { what: "profile" });
    }
    if points.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(GrooveError::NonFinite { what: "profile point" });
    }
    let mut remaining: Vec<Point2<f64>> = points.to_vec();
    remaining.sort_by(|a, b| a.x.total_cmp(&b.x));
    let mut segments = Vec::new();
    // Hypotheses whose longest run is too short for a piece (the crests of
    // a ribbed table line up, but their runs are short): their run is set
    // aside and the search goes on, at most `max_segments` times.
    let mut misses = 0;
    while segments.len() < params.max_segments
        && misses < params.max_segments
        && remaining.len() >= params.min_segment_points
    {
        let rp = RansacParams {
            threshold: Threshold::Fixed(params.line_threshold_mm),
            seed: params.seed.wrapping_add(segments.len() as u64),
            min_iterations: 20,
            // One refit: iterating would let a piece grow into the corner
            // points of its neighbour.
            final_refits: 1,
            ..Default::default()
        };
        // Hypotheses are scored on at most `ransac_points` evenly spaced
        // points (a line needs few); inliers are then taken from all points.
        let stride = remaining.len().div_ceil(params.ransac_points.max(2));
        let sample: Vec<Point2<f64>> = remaining.iter().step_by(stride).copied().collect();
        let Ok(fit) = ransac::<Line2>(&sample, &rp) else {
            break;
        };
        let is_in: Vec<bool> = remaining
            .iter()
            .map(|p| fit.model.signed_distance(p).abs() <= params.line_threshold_mm)
            .collect();
        // Longest contiguous run of inliers (holes up to max_gap_mm), by
        // inlier count, in one pass.
        let (mut best, mut best_count) = ((0usize, 0usize), 0usize);
        let (mut start, mut count) = (0usize, 0usize);
        let mut last_in: Option<usize> = None;
        for i in (0..remaining.len()).filter(|&i| is_in[i]) {
            match last_in {
                Some(l) if remaining[i].x - remaining[l].x <= params.max_gap_mm => count += 1,
                _ => {
                    start = i;
                    count = 1;
                }
            }
            last_in = Some(i);
            if count > best_count {
                best = (start, i);
                best_count = count;
            }
        }
        let run: Vec<usize> = (best.0..=best.1).filter(|&k| is_in[k]).collect();
        if run.len() < params.min_segment_points {
            misses += 1;
        } else {
            let pts: Vec<Point2<f64>> = run.iter().map(|&k| remaining[k]).collect();
            segments.push(Segment::from_points(pts)?);
        }
        let mut keep = vec![true; remaining.len()];
        for &k in &run {
            keep[k] = false;
        }
        remaining = remaining
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(p, _)| *p)
            .collect();
    }
    segments.sort_by(|a, b| a.s_range().0.total_cmp(&b.s_range().0));
    if segments.is_empty() {
        return Err(GrooveError::NoGroove {
            reason: "no straight piece in the profile".into(),
        });
    }
    Ok(segments)
}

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
    /// Two flanks joined by a rounded bottom (a circular arc tangent to
    /// both): U and J preparations.
    U,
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
    /// Distance between the top edges.
    pub top_width: f64,
    /// Distance of the root (or of the midpoint of the flank ends, with a
    /// root gap) below the left plate top.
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
    /// profile reaches it.
    pub thickness: Option<f64>,
    /// Midpoint of the edges.
    pub centre: Point2<f64>,
    /// First-order standard errors from the line fits: top width, depth,
    /// left bevel, right bevel, area, thickness. A single bevel's width and
    /// area also carry the square edge's sampling (a column spacing over √12).
    pub standard_errors: [f64; 6],
    /// The straight pieces.
    pub segments: Vec<Segment>,
}

#[derive(Clone, Copy)]
struct Lines {
    top_l: Line2,
    flank_l: Line2,
    flank_r: Line2,
    top_r: Line2,
    /// Centroids of the support's upper envelope beside the left and right plates.
    support: (Option<Point2<f64>>, Option<Point2<f64>>),
    /// Lower ends of the flanks (last points seen), when they stop apart
    /// (a root gap).
    ends: Option<(Point2<f64>, Point2<f64>)>,
    /// The floor seen through the gap.
    floor: Option<Line2>,
    /// A U's bottom arc: centre and radius.
    bottom: Option<(Point2<f64>, f64)>,
    /// The flanks end on `floor` (a single bevel without root face): the
    /// ends are the lines' intersections with it.
    meets_floor: bool,
}

struct Derived {
    root_gap: f64,
    root_face: Option<f64>,
    left_edge: Point2<f64>,
    right_edge: Point2<f64>,
    root: Point2<f64>,
    top_width: f64,
    depth: f64,
    left_bevel: f64,
    right_bevel: f64,
    included: f64,
    misalignment: f64,
    area: f64,
    thickness: Option<f64>,
}

fn angle_between(a: &Line2, b: &Line2) -> f64 {
    a.direction().dot(&b.direction()).abs().min(1.0).acos()
}

fn derive(l: &Lines) -> Option<Derived> {
    let left_edge = l.top_l.intersection(&l.flank_l)?;
    let right_edge = l.top_r.intersection(&l.flank_r)?;
    let (root, depth, area, root_gap, root_face) = match l.ends {
        Some((a, b)) => {
            // Flanks ending apart: the root is between their lower ends.
            let on_floor = |flank: &Line2, p: Point2<f64>| match l.floor {
                Some(f) if l.meets_floor => flank.intersection(&f).unwrap_or_else(|| flank.project(&p)),
                _ => flank.project(&p),
            };
            let (a, b) = (on_floor(&l.flank_l, a), on_floor(&l.flank_r, b));
            let root = nalgebra::center(&a, &b);
            let gap = (b - a).dot(&l.top_l.direction()).abs();
            let face = l.floor.map(|f| f.signed_distance(&root).abs());
            let poly = [left_edge, a, b, right_edge];
            let area = 0.5
                * (0..4)
                    .map(|i| poly[i].coords.perp(&poly[(i + 1) % 4].coords))
                    .sum::<f64>()
                    .abs()
                + gap * face.unwrap_or(0.0);
            (root, l.top_l.signed_distance(&root).abs(), area, gap, face)
        }
        None => match l.bottom {
            Some((c, r)) => {
                // Edges, down the flanks to their tangent points, along the
                // arc through its lowest point.
                let up = l.top_l.normal.into_inner() * l.top_l.normal.y.signum();
                let root = c - up * r;
                let (tl, tr) = (l.flank_l.project(&c), l.flank_r.project(&c));
                let angle = |p: Point2<f64>| (p - c).y.atan2((p - c).x);
                let (a0, mut a1) = (angle(tl), angle(tr));
                // From the left tangent point the arc runs counter-clockwise
                // (downwards, then up to the right) to the right one.
                while a1 < a0 {
                    a1 += std::f64::consts::TAU;
                }
                let steps = 64;
                let mut poly = vec![left_edge];
                poly.extend((0..=steps).map(|k| {
                    let a = a0 + (a1 - a0) * k as f64 / steps as f64;
                    c + Vector2::new(a.cos(), a.sin()) * r
                }));
                poly.push(right_edge);
                let area = 0.5
                    * (0..poly.len())
                        .map(|i| poly[i].coords.perp(&poly[(i + 1) % poly.len()].coords))
                        .sum::<f64>()
                        .abs();
                (root, l.top_l.signed_distance(&root).abs(), area, 0.0, None)
            }
            None => {
                let root = l.flank_l.intersection(&l.flank_r)?;
                let area = 0.5 * ((right_edge - left_edge).perp(&(root - left_edge))).abs();
                (root, l.top_l.signed_distance(&root).abs(), area, 0.0, None)
            }
        },
    };
    let left_bevel = std::f64::consts::FRAC_PI_2 - angle_between(&l.top_l, &l.flank_l);
    let right_bevel = std::f64::consts::FRAC_PI_2 - angle_between(&l.top_r, &l.flank_r);
    let centre = nalgebra::center(&left_edge, &right_edge);
    let misalignment = l.top_l.signed_distance(&l.top_r.project(&centre)) * l.top_l.normal.y.signum();
    // Plate top to the support beside it, per side, averaged.
    let left = l.support.0.map(|c| l.top_l.signed_distance(&c).abs());
    let right = l.support.1.map(|c| l.top_r.signed_distance(&c).abs());
    let thickness = match (left, right) {
        (Some(a), Some(b)) => Some(0.5 * (a + b)),
        (a, b) => a.or(b),
    };
    Some(Derived {
        left_edge,
        right_edge,
        root,
        top_width: (right_edge - left_edge).norm(),
        depth,
        left_bevel,
        right_bevel,
        included: angle_between(&l.flank_l, &l.flank_r),
        misalignment,
        area,
        thickness,
        root_gap,
        root_face,
    })
}

/// Median distance between neighbouring points: the sample spacing.
fn sample_spacing(points: &[Point2<f64>]) -> Option<f64> {
    let mut steps: Vec<f64> = points.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    median(&mut steps)
}

/// `last` moved on along `dir` by half the sample spacing `step`: where a
/// sampled piece ends on average. `last` itself without spacing or
/// direction.
fn half_step_beyond(last: Point2<f64>, dir: Vector2<f64>, step: Option<f64>) -> Point2<f64> {
    match (step, dir.try_normalize(1e-12)) {
        (Some(step), Some(d)) => last + d * (0.5 * step),
        _ => last,
    }
}

/// The circle through points (Kåsa's algebraic fit, then Gauss-Newton on
/// the geometric distances): centre, radius and RMS distance; `None` for
/// fewer than three points or collinear ones.
fn fit_circle(points: &[Point2<f64>]) -> Option<(Point2<f64>, f64, f64)> {
    if points.len() < 3 {
        return None;
    }
    let m = points.iter().fold(Vector2::zeros(), |a, p| a + p.coords) / points.len() as f64;
    let (mut ata, mut atb) = (Matrix3::zeros(), Vector3::zeros());
    for p in points {
        let q = p.coords - m;
        let row = Vector3::new(q.x, q.y, 1.0);
        ata += row * row.transpose();
        atb -= row * q.norm_squared();
    }
    let x = ata.cholesky()?.solve(&atb);
    let mut c = Vector2::new(-0.5 * x.x, -0.5 * x.y);
    let mut r = (c.norm_squared() - x.z).max(0.0).sqrt();
    for _ in 0..10 {
        let (mut jtj, mut jtr) = (Matrix3::zeros(), Vector3::zeros());
        for p in points {
            let d = p.coords - m - c;
            let n = d.norm().max(1e-12);
            let j = Vector3::new(-d.x / n, -d.y / n, -1.0);
            jtj += j * j.transpose();
            jtr += j * (n - r);
        }
        let step = jtj.cholesky()?.solve(&(-jtr));
        c += Vector2::new(step.x, step.y);
        r += step.z;
        if step.norm() < 1e-12 {
            break;
        }
    }
    let rms = (points
        .iter()
        .map(|p| ((p.coords - m - c).norm() - r).powi(2))
        .sum::<f64>()
        / points.len() as f64)
        .sqrt();
    (r.is_finite() && r > 0.0).then_some((Point2::from(c + m), r, rms))
}

trait Project {
    fn project(&self, p: &Point2<f64>) -> Point2<f64>;
}

impl Project for Line2 {
    fn project(&self, p: &Point2<f64>) -> Point2<f64> {
        p - self.normal.into_inner() * self.signed_distance(p)
    }
}

fn perturbed(line: &Line2, d_angle: f64, d_offset: f64, pivot: &Point2<f64>) -> Line2 {
    let (s, c) = d_angle.sin_cos();
    let n = line.normal.into_inner();
    let n2 = Unit::new_normalize(Vector2::new(c * n.x - s * n.y, s * n.x + c * n.y));
    let p = line.project(pivot);
    Line2 {
        normal: n2,
        distance: n2.dot(&p.coords) + d_offset,
    }
}

/// Measures the groove of one profile (points in the profile frame).
///
/// The plate tops are the flat pieces at the highest level, one on each
/// side of the sloping flanks between them; the table is a flat piece
/// below the tops outside them. Errors when no flank pair is found
/// ([`GrooveError::NoGroove`] names what is missing).
pub fn measure_profile(points: &[Point2<f64>], params: &GrooveParams) -> Result<GrooveMeasurement, GrooveError> {
    let segments = segment_profile(points, params)?;
    let no = |r: &str| GrooveError::NoGroove { reason: r.to_string() };
    let pair = flank_pair(&segments, params)?;
    let Pair { l, fl, fr, r, .. } = pair;
    let up = upward(&segments[l].line);
    // A square face (single bevel): the line normal to the plate top
    // through its edge. It is not seen from above: the edge lies between
    // the plate top's last sample and the next column's ray, half a sample
    // spacing beyond the last sample on average.
    let square = |top: &Segment, pts: &mut dyn Iterator<Item = Point2<f64>>| -> Line2 {
        let near: Vec<Point2<f64>> = pts.take(11).collect();
        let dir = near.get(1).map_or(Vector2::zeros(), |p| near[0] - p);
        let at = half_step_beyond(near[0], dir, sample_spacing(&near));
        let n = top.line.direction();
        Line2 {
            normal: Unit::new_unchecked(n),
            distance: n.dot(&at.coords),
        }
    };
    let flank_l = match fl {
        Some(k) => segments[k].line,
        None => square(&segments[l], &mut segments[l].points.iter().rev().copied()),
    };
    let flank_r = match fr {
        Some(k) => segments[k].line,
        None => square(&segments[r], &mut segments[r].points.iter().copied()),
    };
    let end_l = fl.and_then(|k| flank_end(&segments[k].line, &mut segments[k].points.iter().copied(), params));
    let end_r = fr.and_then(|k| flank_end(&segments[k].line, &mut segments[k].points.iter().rev().copied(), params));
    // A single bevel's flank ends on the floor seen in its narrow gap when
    // its last sample lies within a sample spacing of it (else the floor
    // lies below a root face).
    let narrow_floor = match (end_l, end_r) {
        (Some((a, _)), None) => narrow_gap_floor(points, &flank_l, a, &flank_r, &segments[l].line, params),
        (None, Some((b, _))) => narrow_gap_floor(points, &flank_r, b, &flank_l, &segments[l].line, params),
        _ => None,
    };
    let meets_floor = narrow_floor.is_some_and(|f| {
        end_l
            .or(end_r)
            .is_some_and(|(e, step)| f.signed_distance(&e).abs() <= params.line_threshold_mm + step)
    });
    let (end_l, end_r) = (end_l.map(|e| e.0), end_r.map(|e| e.0));
    // A single bevel's flank must reach down to the square face; a V whose
    // other flank was not seen is not a bevel.
    let bevel_ok = |end: Option<Point2<f64>>, square: &Line2| {
        end.is_some_and(|e| square.signed_distance(&e).abs() <= params.max_bevel_root_gap_mm)
    };
    if (fl.is_none() && !bevel_ok(end_r, &flank_l)) || (fr.is_none() && !bevel_ok(end_l, &flank_r)) {
        return Err(no(
            "one sloping flank that does not reach the other plate's face (a flank not seen?)",
        ));
    }
    // The floor seen through a gap: a flat piece between the tops, below
    // both flank ends.
    let floor_below = |a: Point2<f64>, b: Point2<f64>| {
        segments
            .iter()
            .enumerate()
            .filter(|(k, sg)| {
                pair.flat[*k] && *k > l && *k < r && mean_height(sg) < a.y.min(b.y) - params.line_threshold_mm
            })
            .max_by_key(|(_, sg)| sg.points.len())
            .map(|(_, sg)| sg.line)
    };
    let bottom = match (fl, fr) {
        (Some(a), Some(b)) => u_bottom(points, &segments[a], &segments[b], &flank_l, &flank_r, up, params),
        _ => None,
    };
    // Flank ends apart count as a root gap only with evidence: a single
    // bevel, or the floor seen between them (holes in a flank are common,
    // so ends alone are no proof).
    let ends = match (end_l, end_r) {
        _ if bottom.is_some() => None,
        (Some(a), Some(b))
            if (b - a).dot(&segments[l].line.direction()) > params.min_root_gap_mm && floor_below(a, b).is_some() =>
        {
            Some((a, b))
        }
        (Some(a), None) => Some((a, flank_r.project(&a))),
        (None, Some(b)) => Some((flank_l.project(&b), b)),
        _ => None,
    };
    let floor = ends.and_then(|(a, b)| floor_below(a, b)).or(narrow_floor);
    let (s_left, s_right) = (segments[l].s_range().0, segments[r].s_range().1);
    let tops_h = 0.5 * (mean_height(&segments[l]) + mean_height(&segments[r]));
    let support = (
        support_beside(points, &segments, &pair, 0..l, tops_h, &|x| x < s_left, params),
        support_beside(
            points,
            &segments,
            &pair,
            r + 1..segments.len(),
            tops_h,
            &|x| x > s_right,
            params,
        ),
    );
    let lines = Lines {
        top_l: segments[l].line,
        flank_l,
        flank_r,
        top_r: segments[r].line,
        support,
        ends,
        floor,
        bottom,
        meets_floor,
    };
    let d0 = derive(&lines).ok_or_else(|| no("flank and top lines are parallel"))?;
    // Points near a corner lie within the threshold of both lines and bias
    // the fits: refit the four key lines without them.
    let corners = [d0.left_edge, d0.right_edge, d0.root];
    let trimmed = |k: usize| -> Segment {
        segments[k].refit_keeping(
            |p| {
                corners.iter().all(|c| (p - c).norm() > params.corner_trim_mm)
                    // A U's flanks without the start of the arc: only points
                    // above the tangent point by more than the trim distance.
                    && match bottom {
                        Some((c, _)) if Some(k) == fl || Some(k) == fr => {
                            (p - segments[k].line.project(&c)).dot(&up) > params.corner_trim_mm
                        }
                        _ => true,
                    }
            },
            params.min_segment_points,
        )
    };
    let key: [Option<Segment>; 4] = [Some(trimmed(l)), fl.map(trimmed), fr.map(trimmed), Some(trimmed(r))];
    let line_of = |i: usize, fallback: Line2| key[i].as_ref().map_or(fallback, |sg| sg.line);
    let lines = Lines {
        top_l: line_of(0, lines.top_l),
        flank_l: line_of(1, lines.flank_l),
        flank_r: line_of(2, lines.flank_r),
        top_r: line_of(3, lines.top_r),
        ..lines
    };
    let d = derive(&lines).ok_or_else(|| no("flank and top lines are parallel"))?;
    let mut se = propagated_errors(&lines, &key, &d);
    // A square face's edge is known to a column: uniform over the spacing.
    if fl.is_none() || fr.is_none() {
        let top = if fl.is_none() { &segments[l] } else { &segments[r] };
        if let Some(step) = sample_spacing(&top.points) {
            let q = step / 12f64.sqrt();
            se[0] = se[0].hypot(q);
            se[4] = se[4].hypot(q * d.depth);
        }
    }
    let class = if bottom.is_some() {
        JointClass::U
    } else if fl.is_none() || fr.is_none() {
        JointClass::SingleBevel
    } else {
        JointClass::SingleV
    };
    Ok(GrooveMeasurement {
        class,
        left_edge: d.left_edge,
        right_edge: d.right_edge,
        root: d.root,
        top_width: d.top_width,
        depth: d.depth,
        left_bevel: d.left_bevel,
        right_bevel: d.right_bevel,
        included_angle: d.included,
        root_gap: d.root_gap,
        root_face: d.root_face,
        bottom_radius: bottom.map(|(_, r)| r),
        misalignment: d.misalignment,
        area: d.area,
        thickness: d.thickness,
        centre: nalgebra::center(&d.left_edge, &d.right_edge),
        standard_errors: se,
        segments,
    })
}

/// Mean height `h` of a piece's points.
fn mean_height(s: &Segment) -> f64 {
    s.points.iter().map(|p| p.y).sum::<f64>() / s.points.len() as f64
}

/// The unit normal of a plate top pointing up (towards growing `h`).
fn upward(top: &Line2) -> Vector2<f64> {
    top.normal.into_inner() * top.normal.y.signum()
}

/// The groove's pieces: plate tops `l` and `r` around the flanks `fl`
/// (falling) and `fr` (rising); a single bevel has one of them only.
struct Pair {
    l: usize,
    fl: Option<usize>,
    fr: Option<usize>,
    r: usize,
    /// Per piece: within `flat_angle` of the longest piece (tops, table,
    /// floor).
    flat: Vec<bool>,
}

/// Finds the plate tops (the flat pieces within `top_band_mm` of the
/// highest flat level) with sloping flanks between them; the widest such
/// opening.
fn flank_pair(segments: &[Segment], params: &GrooveParams) -> Result<Pair, GrooveError> {
    let no = |r: &str| GrooveError::NoGroove { reason: r.to_string() };
    // Reference direction: the longest piece.
    let longest = segments
        .iter()
        .max_by(|a, b| (a.s_range().1 - a.s_range().0).total_cmp(&(b.s_range().1 - b.s_range().0)))
        .ok_or_else(|| no("no pieces"))?;
    let reference = longest.slope();
    let flat: Vec<bool> = segments
        .iter()
        .map(|s| (s.slope() - reference).abs() < params.flat_angle)
        .collect();
    let top_level = segments
        .iter()
        .zip(&flat)
        .filter(|(_, f)| **f)
        .map(|(s, _)| mean_height(s))
        .fold(f64::NEG_INFINITY, f64::max);
    let top_floor = top_level - params.top_band_mm;
    let is_top = |i: usize| flat[i] && mean_height(&segments[i]) > top_floor;
    // A falling piece followed (in s) by a rising one, between tops. A
    // single sloping piece is a single-bevel joint: its square face is
    // (nearly) parallel to the view and stands in as a virtual flank.
    let mut best: Option<(usize, Option<usize>, Option<usize>, usize)> = None;
    for l in 0..segments.len() {
        if !is_top(l) {
            continue;
        }
        let Some(r) = (l + 1..segments.len()).find(|&r| is_top(r)) else {
            continue;
        };
        let inclined: Vec<usize> = (l + 1..r).filter(|&k| !flat[k]).collect();
        let (fl, fr) = match inclined.len() {
            0 => continue,
            1 if segments[inclined[0]].slope() - reference < 0.0 => (Some(inclined[0]), None),
            1 => (None, Some(inclined[0])),
            _ => (Some(inclined[0]), Some(inclined[inclined.len() - 1])),
        };
        let width = segments[r].s_range().0 - segments[l].s_range().1;
        if best.is_none_or(|b| width > segments[b.3].s_range().0 - segments[b.0].s_range().1) {
            best = Some((l, fl, fr, r));
        }
    }
    let (l, fl, fr, r) = best.ok_or_else(|| no("no sloping flank between two plate tops"))?;
    if let (Some(a), Some(b)) = (fl, fr) {
        let (sl, sr) = (segments[a].slope() - reference, segments[b].slope() - reference);
        if sl * sr >= 0.0 {
            return Err(no("the flanks slope the same way"));
        }
    }
    Ok(Pair { l, fl, fr, r, flat })
}

/// The lower end of a flank, walking down its points from the top edge,
/// and the sample spacing there. It ends at a hole wider than
/// `end_hole_mm`, or where the samples turn more than `end_turn_angle`
/// away from its line (floor points near the corner lie within the
/// threshold of the flank line too). The flank goes on past its last
/// sample by half a spacing on average (the next column's ray misses it),
/// so the end is put there.
fn flank_end(
    line: &Line2,
    pts: &mut dyn Iterator<Item = Point2<f64>>,
    params: &GrooveParams,
) -> Option<(Point2<f64>, f64)> {
    let along = line.direction();
    let mut last = pts.next()?;
    let mut steps = Vec::new();
    let mut dir = Vector2::zeros();
    for p in pts {
        let step = p - last;
        let n = step.norm();
        if n > params.end_hole_mm || (n > 0.0 && step.dot(&along).abs() < n * params.end_turn_angle.cos()) {
            break;
        }
        steps.push(n);
        dir = step;
        last = p;
    }
    let step = median(&mut steps);
    Some((half_step_beyond(last, dir, step), step.unwrap_or(0.0)))
}

/// The floor in a single bevel's narrow gap (too few points for a piece):
/// the points between the flank's end and the square face, off both lines
/// and within `end_hole_mm` of the end's height, fitted by a line within
/// `flat_angle` of the plate top.
fn narrow_gap_floor(
    points: &[Point2<f64>],
    flank: &Line2,
    end: Point2<f64>,
    face: &Line2,
    top: &Line2,
    params: &GrooveParams,
) -> Option<Line2> {
    let up = upward(top);
    let b = face.project(&end);
    let (s0, s1) = (end.x.min(b.x), end.x.max(b.x));
    let pts: Vec<Point2<f64>> = points
        .iter()
        .copied()
        .filter(|p| {
            p.x > s0
                && p.x < s1
                && flank.signed_distance(p).abs() > params.line_threshold_mm
                && face.signed_distance(p).abs() > params.line_threshold_mm
                && (p - end).dot(&up).abs() <= params.end_hole_mm
        })
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let line = fit_line2_tls(&pts).ok()?;
    let rms = (pts.iter().map(|p| line.signed_distance(p).powi(2)).sum::<f64>() / pts.len() as f64).sqrt();
    (rms <= params.line_threshold_mm && angle_between(&line, top) < params.flat_angle).then_some(line)
}

/// A rounded bottom between two flanks (a U): the points between the
/// flanks' lower ends and above where the flank lines cross, on a circle
/// (RMS within the line threshold) tangent to both flanks (within a tenth
/// of its radius, at least twice the threshold) whose lowest point lies
/// above the crossing by twice the threshold. Its flattest part may form a
/// piece of its own; that is then no floor seen through a gap.
fn u_bottom(
    points: &[Point2<f64>],
    left: &Segment,
    right: &Segment,
    flank_l: &Line2,
    flank_r: &Line2,
    up: Vector2<f64>,
    params: &GrooveParams,
) -> Option<(Point2<f64>, f64)> {
    let apex = flank_l.intersection(flank_r)?;
    let (from, to) = (left.s_range().1, right.s_range().0);
    let inner: Vec<Point2<f64>> = points
        .iter()
        .copied()
        .filter(|p| p.x > from && p.x < to && (p - apex).dot(&up) > params.line_threshold_mm)
        .collect();
    let (c, r, rms) = fit_circle(&inner)?;
    let tangent = |f: &Line2| (f.signed_distance(&c).abs() - r).abs() <= (0.1 * r).max(2.0 * params.line_threshold_mm);
    let rounded = (c - up * r - apex).dot(&up) > 2.0 * params.line_threshold_mm;
    (inner.len() >= params.min_segment_points
        && rms <= params.line_threshold_mm
        && tangent(flank_l)
        && tangent(flank_r)
        && rounded)
        .then_some((c, r))
}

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
    outside: &dyn Fn(f64) -> bool,
    params: &GrooveParams,
) -> Option<Point2<f64>> {
    let below = tops_h - params.top_band_mm;
    let piece_points: Vec<Point2<f64>> = range
        .filter(|&k| pair.flat[k] && mean_height(&segments[k]) < below)
        .flat_map(|k| segments[k].points.iter().copied())
        .collect();
    if piece_points.is_empty() {
        return None;
    }
    let line = fit_line2_tls(&piece_points).ok()?;
    let up = if line.normal.y >= 0.0 { 1.0 } else { -1.0 };
    let mut band: Vec<(Point2<f64>, f64)> = points
        .iter()
        .filter_map(|p| {
            let d = up * line.signed_distance(p);
            (outside(p.x) && d >= -params.line_threshold_mm && d <= params.support_band_mm).then_some((*p, d))
        })
        .collect();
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

/// First-order standard errors of width, depth, bevels, area and thickness
/// from each key line's angle and offset errors (`key`: left top, left
/// flank, right flank, right top as fitted; a virtual square face has none).
fn propagated_errors(lines: &Lines, key: &[Option<Segment>; 4], d: &Derived) -> [f64; 6] {
    let values = |d: &Derived| {
        [
            d.top_width,
            d.depth,
            d.left_bevel,
            d.right_bevel,
            d.area,
            d.thickness.unwrap_or(0.0),
        ]
    };
    let fitted: Vec<(usize, &Segment)> = key
        .iter()
        .enumerate()
        .filter_map(|(k, s)| Some((k, s.as_ref()?)))
        .collect();
    let four = [lines.top_l, lines.flank_l, lines.flank_r, lines.top_r];
    line_error_propagation(&fitted, four, &values(d), |l| {
        derive(&Lines {
            top_l: l[0],
            flank_l: l[1],
            flank_r: l[2],
            top_r: l[3],
            ..*lines
        })
        .map(|d| values(&d))
    })
}

/// First-order error propagation through line fits: each fitted piece's
/// line (`fitted`: its slot in `lines` and the piece) is turned by its
/// angle's standard error and shifted by its offset's, `eval` re-evaluated,
/// and the squared changes from `base` summed; the roots of the sums.
pub(crate) fn line_error_propagation<const M: usize, const N: usize>(
    fitted: &[(usize, &Segment)],
    lines: [Line2; M],
    base: &[f64; N],
    eval: impl Fn(&[Line2; M]) -> Option<[f64; N]>,
) -> [f64; N] {
    let mut se = [0.0f64; N];
    for &(slot, seg) in fitted {
        let (sa, so) = seg.standard_errors();
        let pivot =
            Point2::from(seg.points.iter().fold(Vector2::zeros(), |a, p| a + p.coords) / seg.points.len() as f64);
        for (da, dofs) in [(sa, 0.0), (0.0, so)] {
            let mut lp = lines;
            lp[slot] = perturbed(&lines[slot], da, dofs, &pivot);
            if let Some(v) = eval(&lp) {
                for (s, (v, b)) in se.iter_mut().zip(v.iter().zip(base)) {
                    *s += (v - b).powi(2);
                }
            }
        }
    }
    se.map(f64::sqrt)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn circle_fit_recovers_any_arc(
            cx in -100.0..100.0f64,
            cy in -100.0..100.0f64,
            r in 0.5..50.0f64,
            start in 0.0..std::f64::consts::TAU,
            span in 0.5..std::f64::consts::TAU,
        ) {
            let pts: Vec<Point2<f64>> = (0..40)
                .map(|k| {
                    let a = start + span * k as f64 / 39.0;
                    Point2::new(cx + r * a.cos(), cy + r * a.sin())
                })
                .collect();
            let (c, fitted, rms) = fit_circle(&pts).unwrap();
            prop_assert!((c - Point2::new(cx, cy)).norm() < 1e-6 * r.max(1.0));
            prop_assert!((fitted - r).abs() < 1e-6 * r.max(1.0));
            prop_assert!(rms < 1e-6);
        }
    }

    #[test]
    fn circle_fit_refuses_collinear_and_too_few_points() {
        let line: Vec<Point2<f64>> = (0..10).map(|k| Point2::new(k as f64, 2.0 * k as f64)).collect();
        assert!(fit_circle(&line).is_none());
        assert!(fit_circle(&line[..2]).is_none());
    }
}
