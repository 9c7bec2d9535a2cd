//! Segmentation: a profile split into straight pieces by sequential
//! RANSAC with a contiguity rule.

use nalgebra::{Point2, Vector2};
use weldscan_geometry::{Line2, RansacParams, Threshold, fit_line2_tls, ransac};

use super::GrooveParams;
use crate::{GrooveError, NoGrooveReason};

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
        let mut pts: Vec<Point2<f64>> = Vec::with_capacity(self.points.len());
        for p in &self.points {
            if keep(p) {
                pts.push(*p);
            }
        }
        if pts.len() < min_points {
            return self.clone();
        }
        Segment::from_points(pts).unwrap_or_else(|_| self.clone())
    }

    /// How far (mm) from a corner the piece's points are left out of its
    /// refit: `corner_trim_mm`, at most a quarter of the piece's length (a
    /// small groove keeps the middle of its flanks).
    pub(crate) fn corner_trim(&self, params: &GrooveParams) -> f64 {
        let length = (self.points[self.points.len() - 1] - self.points[0]).norm();
        params.corner_trim_mm.min(0.25 * length)
    }

    pub(crate) fn s_range(&self) -> (f64, f64) {
        (self.points[0].x, self.points[self.points.len() - 1].x)
    }

    /// Angle of the line from the `s` axis (rad, in (−π/2, π/2]).
    pub(super) fn slope(&self) -> f64 {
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
    params.validate()?;
    if points.is_empty() {
        return Err(GrooveError::Empty { what: "profile" });
    }
    // (A fold without short cuts: the compiler vectorises it.)
    if points
        .iter()
        .fold(false, |bad, p| bad | !(p.x.is_finite() & p.y.is_finite()))
    {
        return Err(GrooveError::NonFinite { what: "profile point" });
    }
    let mut remaining: Vec<Point2<f64>> = points.to_vec();
    remaining.sort_by(|a, b| a.x.total_cmp(&b.x));
    let mut segments = Vec::new();
    // Scratch reused by every round: the scored sample and the inlier flags.
    let mut sample: Vec<Point2<f64>> = Vec::with_capacity(params.ransac_points.max(2) + 1);
    let mut is_in: Vec<bool> = Vec::with_capacity(remaining.len());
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
        sample.clear();
        sample.extend(remaining.iter().step_by(stride).copied());
        let Ok(fit) = ransac::<Line2>(&sample, &rp) else {
            break;
        };
        // Every point's inlier flag (a pass without branches), then the
        // longest contiguous run of inliers, by inlier count, over the
        // flags. A run ends at a hole (no points) wider than max_gap_mm, or
        // at min_segment_points or more points in a row off the line: they
        // are a feature of their own (a small groove between two collinear
        // tops), not spatter.
        is_in.clear();
        is_in.extend(
            remaining
                .iter()
                .map(|p| fit.model.signed_distance(p).abs() <= params.line_threshold_mm),
        );
        // The inliers (index, `s`) in order; each run is walked to the
        // inlier that does not join it (the next run's first), and the
        // first longest run is kept.
        let mut inliers = remaining
            .iter()
            .zip(&is_in)
            .enumerate()
            .filter(|(_, (_, inlier))| **inlier)
            .map(|(i, (p, _))| (i, p.x));
        let (mut best, mut best_count) = ((0usize, 0usize), 0usize);
        let mut next = inliers.next();
        while let Some((start, start_x)) = next {
            let (mut last, mut last_x, mut count) = (start, start_x, 1usize);
            next = None;
            for (i, x) in inliers.by_ref() {
                if x - last_x <= params.max_gap_mm && i - last - 1 < params.min_segment_points {
                    (last, last_x) = (i, x);
                    count += 1;
                } else {
                    next = Some((i, x));
                    break;
                }
            }
            if count > best_count {
                best = (start, last);
                best_count = count;
            }
        }
        let run = best.0..=best.1;
        // `best_count` is the number of inliers from the run's first to its
        // last point. The run is taken out in one pass: its inliers
        // gathered, the points off the line between them closed up
        // (written at or before the point read), then the rest moves down.
        let mut pts: Vec<Point2<f64>> = Vec::with_capacity(best_count);
        let mut kept = best.0;
        for k in run {
            let p = remaining[k];
            if is_in[k] {
                pts.push(p);
            } else {
                remaining[kept] = p;
                kept += 1;
            }
        }
        remaining.drain(kept..=best.1);
        if best_count < params.min_segment_points {
            misses += 1;
        } else {
            segments.push(Segment::from_points(pts)?);
        }
    }
    segments.sort_by(|a, b| a.s_range().0.total_cmp(&b.s_range().0));
    if segments.is_empty() {
        return Err(GrooveError::no(NoGrooveReason::NoStraightPiece));
    }
    Ok(segments)
}
