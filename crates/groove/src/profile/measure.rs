//! The groove measurement of one profile.

use nalgebra::{Point2, Unit, Vector2};
use weldscan_geometry::Line2;

use super::derive::{Derived, Lines, derive};
use super::errors::propagated_errors;
use super::fill::{fill_reaches_face, fill_surface, toward_face};
use super::lines::{Project, half_step_beyond, mean_height, sample_spacing, upward};
use super::model::{Start, fit_models};
use super::outside::missing_parts;
use super::pairing::{Pair, flank_end, flank_pair, tops, with_short_walls};
use super::root::{
    columns_missed_between, end_at_floor_edge, flat_floor, floor_edges_at_one_level, narrow_gap_floor,
    seen_below_crossing, u_bottom,
};
use super::rounded::{hidden_walls_groove, rounded_groove, rounded_under_fill};
use super::square::{GapContents, split_tops_at_gaps, square_butt};
use super::thickness::{Supports, supports_beside, underside};
use super::{ClassUndecided, GrooveMeasurement, GrooveParams, JointClass, Segment, segment_profile};
use crate::{GrooveError, GrooveParameter, NoGrooveReason, ThicknessUnseen};

/// Measures the groove of one profile (points in the profile frame).
///
/// The plate tops are the flat pieces at the highest level, one on each
/// side of the sloping flanks between them; the table is a flat piece
/// below the tops outside them. Errors when no flank pair is found
/// ([`GrooveError::NoGroove`] names what is missing).
pub fn measure_profile(points: &[Point2<f64>], params: &GrooveParams) -> Result<GrooveMeasurement, GrooveError> {
    params.validate()?;
    let segments = segment_profile(points, params)?;
    let strict = GapContents::BelowTopBand;
    match measure_pieces(points, &segments, strict, params) {
        // Walls too steep or short to be pieces: with them added.
        Err(
            e @ GrooveError::NoGroove {
                reason:
                    NoGrooveReason::NoFlankBetweenTops
                    | NoGrooveReason::FlankMissesFace
                    | NoGrooveReason::OutsideView { .. },
            },
        ) => match with_short_walls(points, &segments, params) {
            Some(more) => measure_pieces(points, &more, strict, params).map_err(|_| e),
            None => Err(e),
        }
        .or_else(|e| {
            // Two level plate tops over a narrow gap make one piece: split
            // where the floor shows through or the tops step across a
            // hole, a square butt or nothing.
            split_tops_at_gaps(points, &segments, params)
                .and_then(|split| measure_pieces(points, &split, strict, params).ok())
                .filter(|m| m.class == JointClass::SquareButt)
                .ok_or(e)
        })
        .or_else(|e| {
            // A square butt whose gap shows a bead within `top_band_mm`
            // of the tops.
            measure_pieces(points, &segments, GapContents::BelowTops, params)
                .ok()
                .filter(|m| m.class == JointClass::SquareButt)
                .ok_or(e)
        })
        .or_else(|e| {
            // A filled U or J whose steep walls are not seen: the last
            // reading tried, only when no flank was found.
            let no_flank = matches!(
                e,
                GrooveError::NoGroove {
                    reason: NoGrooveReason::NoFlankBetweenTops
                }
            );
            no_flank
                .then(|| hidden_walls_groove(points, &segments, params))
                .flatten()
                .ok_or(e)
        }),
        // Measured again with the short walls added (the steep or short
        // walls no piece holds), a single bevel or a square butt may show
        // the groove it is. One flank a piece, the other too short to be
        // one (a small double-V's upper V, a filled V's short walls): the
        // square face of a single bevel is not seen from above, so a wall
        // of samples standing where it would be, sloping by more than
        // `flat_angle` from the square face's normal, is a flank; a V
        // whose bevels both exceed `flat_angle` is taken. A square butt
        // whose gap holds a wall of samples from a top's edge (a bevel's
        // steep flank whose upper samples were missed, lower than
        // `top_band_mm`): a bevel or a V whose bevels exceed `flat_angle`
        // is taken (a square face's samples make a wall within it: no
        // groove opens).
        Ok(m) if matches!(m.class, JointClass::SquareButt | JointClass::SingleBevel) => {
            let takes = |w: &GrooveMeasurement| match m.class {
                JointClass::SquareButt => {
                    matches!(w.class, JointClass::SingleBevel | JointClass::SingleV)
                        && w.left_bevel.max(w.right_bevel) > params.flat_angle
                }
                _ => w.class == JointClass::SingleV && w.left_bevel.min(w.right_bevel) > params.flat_angle,
            };
            Ok(with_short_walls(points, &segments, params)
                .and_then(|more| measure_pieces(points, &more, strict, params).ok())
                .filter(takes)
                .unwrap_or(m))
        }
        other => other,
    }
}

/// Fewest points a line refit on a flank's own samples keeps: two fix a
/// line, a third gives its fit a residual (its standard errors).
const MIN_LINE_POINTS: usize = 3;

/// `flank` refit without its trailing points (from its lower end: the
/// last points along `s` for a left flank, the first for a right one,
/// `right`) reached by steps that each turn off its line by more than
/// `end_turn_angle`; `None` when no step there turns or fewer than
/// [`MIN_LINE_POINTS`] would remain.
fn before_turn(flank: &Segment, right: bool, params: &GrooveParams) -> Option<Segment> {
    let mut pts = flank.points.clone();
    if right {
        pts.reverse();
    }
    let along = flank.line.direction();
    let turns = |a: &Point2<f64>, b: &Point2<f64>| {
        let step = b - a;
        let n = step.norm();
        n > 0.0 && step.dot(&along).abs() < n * params.end_turn_angle.cos()
    };
    let mut keep = pts.len();
    while keep >= 2 && turns(&pts[keep - 2], &pts[keep - 1]) {
        keep -= 1;
    }
    if keep == pts.len() || keep < MIN_LINE_POINTS {
        return None;
    }
    pts.truncate(keep);
    if right {
        pts.reverse();
    }
    Segment::from_points(pts).ok()
}

/// Which of a key piece's points its refit keeps besides the corner trim
/// (heights along the profile's `up`).
#[derive(Clone, Copy)]
enum Beyond {
    /// All.
    All,
    /// Those higher than the point by more than the distance.
    AboveBy(Point2<f64>, f64),
    /// Those not lower than the point.
    NotBelow(Point2<f64>),
}

impl Beyond {
    #[inline]
    fn keeps(self, p: &Point2<f64>, up: Vector2<f64>) -> bool {
        match self {
            Beyond::All => true,
            Beyond::AboveBy(a, by) => (p - a).dot(&up) > by,
            Beyond::NotBelow(e) => (p - e).dot(&up) >= 0.0,
        }
    }
}

/// [`measure_profile`] on the profile's pieces; a square butt's gap shows
/// nothing higher than `contents` allows.
fn measure_pieces(
    points: &[Point2<f64>],
    segments: &[Segment],
    contents: GapContents,
    params: &GrooveParams,
) -> Result<GrooveMeasurement, GrooveError> {
    let no = GrooveError::no;
    // A rounded root (U, J) or a square butt (I) between neighbouring tops.
    let (flat, top_list, reference) = tops(segments, params)?;
    // The supports beside each pair of neighbouring tops, found once: the
    // rounded-root search, the square butt and the flank pair's
    // measurement (its tops are neighbours) all need them.
    let mut supports: Vec<Supports> = Vec::with_capacity(top_list.len().saturating_sub(1));
    for w in top_list.windows(2) {
        let pair = Pair::neighbours(w[0], w[1], &flat);
        let beside = supports_beside(points, segments, &pair, params);
        supports.push(beside);
        if let Some(m) = rounded_groove(points, segments, &flat, w[0], w[1], beside, params) {
            return Ok(m);
        }
    }
    let pair = match flank_pair(points, segments, params) {
        Err(
            e @ GrooveError::NoGroove {
                reason: NoGrooveReason::NoFlankBetweenTops,
            },
        ) => {
            let butt = top_list
                .windows(2)
                .zip(&supports)
                .filter_map(|(w, &beside)| {
                    square_butt(
                        points,
                        segments,
                        (&flat, reference),
                        (w[0], w[1]),
                        beside,
                        contents,
                        params,
                    )
                })
                .max_by(|a, b| a.root_gap.total_cmp(&b.root_gap));
            return butt.ok_or_else(|| missing_parts(segments, params).map_or(e, no));
        }
        other => other?,
    };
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
    let end_l = fl.and_then(|k| {
        flank_end(
            &segments[k].line,
            &mut segments[k].points.iter().copied(),
            points,
            params,
        )
    });
    let end_r = fr.and_then(|k| {
        flank_end(
            &segments[k].line,
            &mut segments[k].points.iter().rev().copied(),
            points,
            params,
        )
    });
    // A walk that stopped above the floor seen through the gap (a hole in
    // the flank) ends where that floor begins on its side, both flanks'
    // ends at one level (`floor_edges_at_one_level`).
    let floor_edges = match (end_l, end_r) {
        (Some(a), Some(b)) => {
            let mid = nalgebra::center(&a.0, &b.0);
            let hilo = segments[r].line.signed_distance(&segments[l].line.project(&mid));
            let edges = (
                end_at_floor_edge(points, &flank_l, a.0, b.0, &segments[l].line, params),
                end_at_floor_edge(points, &flank_r, b.0, a.0, &segments[l].line, params),
            );
            floor_edges_at_one_level(edges, (a, b), up, hilo, params)
        }
        _ => (None, None),
    };
    let (end_l, end_r) = (
        end_l.map(|a| floor_edges.0.map_or(a, |e| (e, a.1))),
        end_r.map(|b| floor_edges.1.map_or(b, |e| (e, b.1))),
    );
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
    // Flank ends apart by a root gap's size (farther apart with a surface
    // between, they end on a fill).
    let gap_size = |g: f64| g > params.min_root_gap_mm && g <= params.max_root_gap_mm;
    // Flank ends apart at one level with nothing seen between them but
    // what is seen through a gap: a root gap over a hole (plates on bars),
    // over root faces not seen, or over samples lower than both ends by
    // more than the line threshold that make a flat floor (`flat_floor`)
    // or lie off both flank lines (or below their crossing, within the
    // threshold): a floor whose samples near the crossing joined the flank
    // pieces, the table under an X's other side. A flank sample below its
    // walked end is no such sample (the walk stopped early; a flank's
    // samples make no flat floor). At least three samples seen through the gap
    // prove one of any width (a V's solid root shows nothing below its
    // flank ends), and so does one sample seen below the flanks' crossing
    // off both flank lines, the others on a flank line or below the
    // crossing too (`seen_below_crossing`: a closed root's flanks meet
    // there); a hole proves one wider than `min_root_gap_mm`, or one
    // of any width when it holds no sample and columns went unseen
    // between the ends (`columns_missed_between`: the rays passed
    // into the gap; a V's flanks without a gap meet). The ends
    // lie at one level but for the hi-lo (each plate's root face may lie as
    // far off the other's as its top: an X's halves are each half their
    // plate).
    // `Some` with the floor the samples seen through the gap make (a line
    // through three or more, flat: `flat_floor`), if any.
    let level_ends: Option<Option<Line2>> = match (end_l, end_r) {
        (Some((a, sa)), Some((b, sb))) => {
            let thr = params.line_threshold_mm;
            let low = up.dot(&a.coords).min(up.dot(&b.coords)) - thr;
            let crossing = flank_l.intersection(&flank_r).map(|c| up.dot(&c.coords));
            let through = |p: &Point2<f64>| {
                let h = up.dot(&p.coords);
                h < low
                    && (crossing.is_some_and(|c| h < c + thr)
                        || (flank_l.signed_distance(p).abs() > thr && flank_r.signed_distance(p).abs() > thr))
            };
            let inside: Vec<Point2<f64>> = points.iter().copied().filter(|p| p.x > a.x && p.x < b.x).collect();
            let floor = flat_floor(&inside, &segments[l].line, params);
            let below_crossing = seen_below_crossing(&inside, (&flank_l, &flank_r), up, params);
            let between = !below_crossing
                && (inside.iter().any(|p| up.dot(&p.coords) >= low)
                    || (floor.is_none() && inside.iter().any(|p| !through(p))));
            let gap = (b - a).dot(&segments[l].line.direction());
            let mid = nalgebra::center(&a, &b);
            let hilo = segments[r].line.signed_distance(&segments[l].line.project(&mid)).abs();
            let seen_gap =
                inside.len() >= 3 || below_crossing || (inside.is_empty() && columns_missed_between(points, a, b));
            ((gap_size(gap) || (seen_gap && gap > 0.0 && gap <= params.max_root_gap_mm))
                && (b - a).dot(&up).abs() <= thr + sa.max(sb) + hilo
                && !between)
                .then_some(floor)
        }
        _ => None,
    };
    let (end_l, end_r) = (end_l.map(|e| e.0), end_r.map(|e| e.0));
    // A single bevel's flank must reach down to the square face; a V whose
    // other flank was not seen is not a bevel.
    let at_face = |e: Point2<f64>, square: &Line2| square.signed_distance(&e).abs() <= params.max_bevel_root_gap_mm;
    // A steep flank is seen in runs of samples with holes between them
    // (the columns between miss it): its walk ends at the first hole, its
    // piece holds the runs below. Its lowest sample at the face reaches
    // it as well, but where it ends is not seen (its lower end lies in a
    // hole, or under the other plate's edge seen from the camera): no
    // depth, area, root gap or root face (`root_seen`).
    let lowest = |k: usize| {
        segments[k]
            .points
            .iter()
            .copied()
            .min_by(|a, b| up.dot(&a.coords).total_cmp(&up.dot(&b.coords)))
    };
    // Nothing seen between the sample `e` and the face `square` stands
    // higher than `e` less `line_threshold_mm` (a hole, or a floor seen
    // through the gap: no fill, no other wall rising to the other top;
    // the face top's own samples beyond its piece left aside).
    let open_to_face = |e: Point2<f64>, square: &Line2, face_top: &Line2| {
        toward_face(points, e, (square, face_top), params).all(|p| up.dot(&(p - e)) < -params.line_threshold_mm)
    };
    // `Some(true)`: the flank's end reaches the face, `Some(false)`: only
    // its lowest sample does, `None`: it does not reach it.
    let bevel_reach = |end: Option<Point2<f64>>, flank: Option<usize>, square: &Line2, face_top: usize| {
        let seen = end.is_some_and(|e| {
            at_face(e, square)
                || fill_reaches_face(points, e, (square, &segments[face_top].line), &segments[l].line, params)
        });
        let runs = flank
            .and_then(lowest)
            .is_some_and(|e| at_face(e, square) && open_to_face(e, square, &segments[face_top].line));
        (seen || runs).then_some(seen)
    };
    let reach = match (fl, fr) {
        (None, _) => bevel_reach(end_r, fr, &flank_l, l),
        (_, None) => bevel_reach(end_l, fl, &flank_r, r),
        _ => Some(true),
    };
    let Some(root_seen) = reach else {
        return Err(no(NoGrooveReason::FlankMissesFace));
    };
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
        (Some(a), Some(b)) if gap_size((b - a).dot(&segments[l].line.direction())) && floor_below(a, b).is_some() => {
            Some((a, b))
        }
        (Some(a), Some(b)) if level_ends.is_some() => Some((a, b)),
        // A bevel's flank ending farther from its face than a root gap
        // ends on a fill.
        (Some(a), None) if at_face(a, &flank_r) => Some((a, flank_r.project(&a))),
        (None, Some(b)) if at_face(b, &flank_l) => Some((flank_l.project(&b), b)),
        _ => None,
    };
    let floor = ends
        .and_then(|(a, b)| floor_below(a, b))
        .or(narrow_floor)
        .or(level_ends.flatten().filter(|_| ends.is_some()));
    let support = top_list
        .windows(2)
        .zip(&supports)
        .find(|(w, _)| w[0] == l && w[1] == r)
        .map_or_else(
            || supports_beside(points, segments, &pair, params),
            |(_, &beside)| beside,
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
    let d0 = derive(&lines).ok_or_else(|| no(NoGrooveReason::ParallelLines))?;
    let seen_beside = lines.support;
    let (support, thickness_unseen) = underside(&lines, &d0, root_seen, params);
    let lines = Lines { support, ..lines };
    // Points near a corner lie within the threshold of both lines and bias
    // the fits: refit the four key lines without them.
    let corners = [d0.left_edge, d0.right_edge, d0.root];
    let trimmed = |k: usize| -> Segment {
        let trim = segments[k].corner_trim(params);
        // The piece's own test beside the corners, chosen once per piece:
        // a U's flanks without the start of the arc (only points above the
        // tangent point by more than the trim distance); other flanks
        // without the points past their lower end (floor points in line
        // with the flank); the tops keep all.
        let beyond = match bottom {
            Some((c, _)) if Some(k) == fl || Some(k) == fr => Beyond::AboveBy(segments[k].line.project(&c), trim),
            None if Some(k) == fl => end_l.map_or(Beyond::All, Beyond::NotBelow),
            None if Some(k) == fr => end_r.map_or(Beyond::All, Beyond::NotBelow),
            _ => Beyond::All,
        };
        // A flank's lower points whose steps all turn off its line lie on
        // what it meets (a fill, a floor, an arc's bottom): left out
        // however few remain (a steep wall seen at a few samples over a
        // fill, which the walk down it ends at its first sample); the
        // corner trim keeps a piece of `min_segment_points`.
        let own = match beyond {
            Beyond::NotBelow(_) | Beyond::All if bottom.is_none() && (Some(k) == fl || Some(k) == fr) => {
                before_turn(&segments[k], Some(k) == fr, params).unwrap_or_else(|| segments[k].clone())
            }
            _ => segments[k].clone(),
        };
        own.refit_keeping(
            |p| {
                // (A point farther along `s` than `trim` is farther in all:
                // `sqrt(fl(x²) + y²) ≥ |x|` in floating point too.)
                corners
                    .iter()
                    .all(|c| (p.x - c.x).abs() > trim || (p - c).norm() > trim)
                    && beyond.keeps(p, up)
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
    let d = derive(&lines).ok_or_else(|| no(NoGrooveReason::ParallelLines))?;
    // A bevel within `flat_angle` of the square face is a square face:
    // no groove opens between the two (checked before the error
    // propagation, the fill and the model fits: the bevels stay the
    // lines').
    if bottom.is_none() && (fl.is_none() || fr.is_none()) && d.left_bevel.max(d.right_bevel) < params.flat_angle {
        return Err(GrooveError::no(NoGrooveReason::SquareFaces));
    }
    let mut se = propagated_errors(&lines, &key, &d);
    // A "fill" at the level of the support the plates rest on is that
    // support seen through a root gap (flanks ending on it, no root face).
    let fill = fill_surface(points, &lines, &d, (end_l, end_r), up, params).filter(|f| {
        d.thickness
            .is_none_or(|t| (f.depth - t).abs() > 2.0 * params.line_threshold_mm)
    });
    // An empty V, Y or single bevel: the values of the class's model fitted
    // to the points (started from the lines), its standard errors from the
    // fit's covariance. Not with the root unseen: nothing seen holds the
    // model's root, and the supports are not judged against it.
    let fitted = (fill.is_none() && bottom.is_none() && root_seen)
        .then(|| {
            let start = Start {
                lines: &lines,
                derived: &d,
                tops: (&segments[l], &segments[r]),
                flanks: (fl.map(|k| &segments[k]), fr.map(|k| &segments[k])),
                floor_edges,
            };
            fit_models(points, &start, params)
        })
        .flatten();
    // The supports were taken for the lines' root: flanks meeting, when
    // their ends were not found apart, which lets a support as far below
    // as an X's or K's back side count. A model whose flanks end apart over
    // a hole (a root gap wider than `min_root_gap_mm`, no floor seen) shows
    // plates on bars instead: each support taken is checked again against
    // the model's root and kept only if it still passes.
    // The other way round: a support set aside for lying too far below
    // the lines' root (their flank ends found above the real ones, at a
    // hole the walk down a flank stopped at) is checked again against the
    // model's root, and taken if it passes there.
    let hole = |g: f64, floor: Option<Line2>| g > params.min_root_gap_mm && floor.is_none();
    let check = Lines {
        support: seen_beside,
        ..lines
    };
    let recheck = |model: &Derived| underside(&check, model, root_seen, params);
    let changed = match &fitted {
        Some(m) if hole(m.derived.root_gap, m.floor.or(lines.floor)) && !hole(d0.root_gap, lines.floor) => {
            let (again, unseen) = recheck(&m.derived);
            let kept = (
                lines.support.0.filter(|_| again.0.is_some()),
                lines.support.1.filter(|_| again.1.is_some()),
            );
            Some((kept, thickness_unseen.or(unseen)))
        }
        Some(m) if matches!(thickness_unseen, Some(ThicknessUnseen::SupportBelowGroove { .. })) => {
            match recheck(&m.derived) {
                (again, None) => Some((again, None)),
                _ => None,
            }
        }
        _ => None,
    }
    .filter(|(support, _)| *support != lines.support);
    let (lines, d, thickness_unseen) = match changed {
        Some((support, unseen)) => {
            let lines = Lines { support, ..lines };
            let d = derive(&lines).ok_or_else(|| no(NoGrooveReason::ParallelLines))?;
            se = propagated_errors(&lines, &key, &d);
            (lines, d, unseen)
        }
        None => (lines, d, thickness_unseen),
    };
    // Hi-lo, thickness and the flank angles stay the lines' (tops and
    // flanks fitted to all their points; the model sees a thinned set).
    let d = match fitted {
        Some(m) => {
            let mut fse = m.standard_errors;
            for p in [
                GrooveParameter::Misalignment,
                GrooveParameter::Thickness,
                GrooveParameter::LeftBevel,
                GrooveParameter::RightBevel,
                GrooveParameter::IncludedAngle,
            ] {
                fse.set(p, se.get(p));
            }
            se = fse;
            Derived {
                misalignment: d.misalignment,
                thickness: d.thickness,
                left_bevel: d.left_bevel,
                right_bevel: d.right_bevel,
                included: d.included,
                ..m.derived
            }
        }
        None => d,
    };
    // A floor seen through the gap farther below the flank ends than the
    // largest root face (`max_root_face_mm`) is not the root faces' foot:
    // an X's or K's other side opens below its root face (ISO 9692-1
    // 2.5.1, 2.9.1), or the plates lie on bars over a table. The root face
    // is not seen, and the area is the opening above the root.
    let d = match d.root_face {
        Some(c) if c > params.max_root_face_mm => {
            se.set(GrooveParameter::RootFace, None);
            Derived {
                area: d.area - d.root_gap * c,
                root_face: None,
                ..d
            }
        }
        _ => d,
    };
    // A square face's edge is known to a column: uniform over the spacing.
    if fl.is_none() || fr.is_none() {
        let top = if fl.is_none() { &segments[l] } else { &segments[r] };
        if let Some(step) = sample_spacing(&top.points) {
            let q = step / 12f64.sqrt();
            for (p, extra) in [(GrooveParameter::TopWidth, q), (GrooveParameter::Area, q * d.depth)] {
                se.set(p, se.get(p).map(|e| e.hypot(extra)));
            }
        }
    }
    // A fill over a rounded root: the flanks are a U's or J's walls (its
    // depth and area are not the flanks' crossing's). The plates'
    // underside lies at most as deep as the support beside them (plates
    // on bars: above it): the flanks stand farther apart at the underside
    // than at that depth.
    let hidden_round = fill.is_some()
        && bottom.is_none()
        && d.thickness
            .or(d0.thickness)
            .is_some_and(|t| rounded_under_fill(&lines, t, params));
    let class = match (bottom.is_some(), fl.is_none() || fr.is_none()) {
        (true, _) => JointClass::U,
        (false, true) if hidden_round => JointClass::J,
        (false, true) => JointClass::SingleBevel,
        (false, false) if hidden_round => JointClass::U,
        (false, false) => JointClass::SingleV,
    };
    // A fill over the groove's bottom with the plates' underside not seen
    // (a support seen below them only bounds it: `hidden_round` takes a
    // U or J when the flanks stand apart even there): the flanks above
    // the fill are a V's (bevel's) and a U's (J's) walls alike, unless the
    // fill is too narrow for a rounded root under it (each arc spans at
    // least the smallest radius times the cosine of its wall's angle
    // across the groove at the fill's level).
    let class_undecided = match &fill {
        Some(f) if !hidden_round && bottom.is_none() && d.thickness.is_none() => {
            let (rmin, _) = params.bottom_radius_range_mm;
            let room: f64 = [(fl, d.left_bevel), (fr, d.right_bevel)]
                .iter()
                .filter(|(k, _)| k.is_some())
                .map(|(_, b)| rmin * b.cos())
                .sum();
            let (first, last) = (f.points[0], f.points[f.points.len() - 1]);
            let width = (last - first).dot(&lines.top_l.direction()).abs();
            let or = if fl.is_none() || fr.is_none() {
                JointClass::J
            } else {
                JointClass::U
            };
            (width > room).then_some(ClassUndecided::RootUnderFill { or })
        }
        _ => None,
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
        thickness_unseen,
        fill,
        centre: nalgebra::center(&d.left_edge, &d.right_edge),
        standard_errors: se,
        depth_seen: !hidden_round,
        walls_seen: true,
        root_seen,
        class_undecided,
        segments: segments.to_vec(),
    })
}

#[cfg(test)]
mod tests {
    use super::super::template::testing::{normal, testdata};
    use super::*;

    /// `h(s)` seen by vertical rays every 0.19 mm over s ∈ [−60, 60),
    /// shifted by 777 mm along `s` (a section frame's coordinates lie far
    /// from its origin), with 0.01 mm of seeded noise; `None`: nothing seen.
    fn rays(h: impl Fn(f64) -> Option<f64>) -> Vec<Point2<f64>> {
        let mut state = 0x2545_F491_4F6C_DD1Du64;
        (0..632)
            .map(|k| -60.0 + 0.19 * k as f64)
            .filter_map(|s| h(s).map(|v| Point2::new(777.0 + s, v + 0.01 * normal(&mut state))))
            .collect()
    }

    /// A Y measured: tops at 0, flanks of slope `1/t` (t the bevel's
    /// tangent) down to its root faces (`c`) over a gap `g` at `depth`,
    /// the floor seen through the gap leaning `lean` rad.
    fn measure_y(t: f64, g: f64, c: f64, depth: f64, lean: f64) -> GrooveMeasurement {
        let edge = 0.5 * g + depth * t;
        let pts = rays(|s: f64| {
            Some(if s.abs() >= edge {
                0.0
            } else if s.abs() > 0.5 * g {
                -(edge - s.abs()) / t
            } else {
                -depth - c + lean * s
            })
        });
        measure_profile(&pts, &GrooveParams::default()).unwrap()
    }

    /// `pts` measured as a single bevel whose (left) bevel lies within `tol`
    /// of `deg` degrees.
    fn assert_single_bevel(pts: &[Point2<f64>], deg: f64, tol: f64) {
        let got = measure_profile(pts, &GrooveParams::default()).unwrap();
        assert_eq!(got.class, JointClass::SingleBevel);
        let b = got.left_bevel.to_degrees();
        assert!((b - deg).abs() < tol, "bevel {b}");
    }

    /// The depth within 0.1 mm, the gap within 0.2 and the root face within
    /// 0.1 of a Y's.
    fn assert_root(got: &GrooveMeasurement, depth: f64, g: f64, c: f64) {
        assert_root_within(got, (depth, g, c), 0.1);
    }

    /// The depth and the root face within `tol` mm, the gap within 0.2 of
    /// a Y's `(depth, gap, root face)`.
    fn assert_root_within(got: &GrooveMeasurement, (depth, g, c): (f64, f64, f64), tol: f64) {
        assert!((got.depth - depth).abs() < tol, "depth {}", got.depth);
        assert!((got.root_gap - g).abs() < 0.2, "gap {}", got.root_gap);
        assert!(
            got.root_face.is_some_and(|f| (f - c).abs() < tol),
            "root face {:?}",
            got.root_face
        );
    }

    /// A single bevel (15° flank, 30 mm deep, a 1 mm gap over a hole, the
    /// square face at s = 0) whose steep flank is seen in runs of four
    /// samples with four columns missed between them (3.7 mm along the
    /// flank), its lowest 6 mm not seen: the walk down the flank ends at
    /// the first hole, 8 mm from the face, the piece's lowest sample lies
    /// 2.6 mm from it. A single bevel with its flank's angle whose root is
    /// not seen: no depth, area, root gap or root face (before: "one
    /// sloping flank that does not reach the other plate's face").
    #[test]
    fn a_steep_flank_seen_in_runs_reaches_its_square_face() {
        let (t, depth, gap) = (15f64.to_radians().tan(), 30.0, 1.0);
        let edge = -gap - depth * t;
        let pts = rays(|s| {
            let column = ((s + 60.0) / 0.19).round() as i64;
            let h = -(s - edge) / t;
            if s <= edge || s >= 0.0 {
                Some(0.0)
            } else {
                (s < -gap && h > 6.0 - depth && column % 8 < 4).then_some(h)
            }
        });
        let got = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(got.class, JointClass::SingleBevel);
        assert!(
            (got.left_bevel.to_degrees() - 15.0).abs() < 0.5,
            "bevel {}",
            got.left_bevel.to_degrees()
        );
        for p in [
            GrooveParameter::Depth,
            GrooveParameter::Area,
            GrooveParameter::RootGap,
            GrooveParameter::RootFace,
        ] {
            assert_eq!(got.value(p), None, "{p:?}");
        }
    }

    /// An X's upper V (30° bevels) with 2 mm hi-lo, its flanks ending 1.5
    /// mm apart over a hole: each half is half its plate, so the right
    /// flank ends 1 mm (half the hi-lo) higher than the left one. The ends
    /// are a root gap (before, only ends at one level were: the V's root
    /// 1.3 mm below them was taken, gap 0) and the depth is their
    /// midpoint's, 6 − 0.5 mm.
    #[test]
    fn an_x_with_hi_lo_keeps_its_root_gap_over_a_hole() {
        let (t, g, m) = (30f64.to_radians().tan(), 1.5, 2.0);
        let (el, er) = (-0.5 * g - 6.0 * t, 0.5 * g + 5.0 * t + m * t);
        let pts = rays(|s| {
            if s <= el {
                Some(0.0)
            } else if s < -0.5 * g {
                Some(-(s - el) / t)
            } else if s <= 0.5 * g {
                None
            } else if s < er {
                Some(-5.0 + (s - 0.5 * g) / t)
            } else {
                Some(m)
            }
        });
        let got = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(got.class, JointClass::SingleV);
        assert!((got.root_gap - g).abs() < 0.2, "gap {}", got.root_gap);
        assert!((got.depth - 5.5).abs() < 0.1, "depth {}", got.depth);
    }

    /// A Y (30° bevels, 12 mm deep) whose root faces stand 0.26 mm apart,
    /// narrower than `min_root_gap_mm` and than two sample spacings: one
    /// ray passes between them onto the floor 1 mm lower, or onto the
    /// table 30 mm lower through a hole, below the flanks' crossing and
    /// off both flank lines, where a closed root shows nothing. The ends
    /// are a root gap: depth 12, the gap to a sample (before: the flanks'
    /// crossing 0.23 mm lower, gap 0). The same Y closed (gap 0) keeps
    /// gap 0 and its depth.
    #[test]
    fn a_narrow_gap_seen_below_the_crossing_is_a_gap_and_a_closed_root_is_none() {
        let (t, g, depth) = (30f64.to_radians().tan(), 0.26, 12.0);
        for c in [1.0, 30.0] {
            let got = measure_y(t, g, c, depth, 0.0);
            assert_eq!(got.class, JointClass::SingleV);
            assert!(
                got.root_gap > 0.0 && (got.root_gap - g).abs() < 0.2,
                "c {c}: gap {}",
                got.root_gap
            );
            assert!((got.depth - depth).abs() < 0.1, "c {c}: depth {}", got.depth);
            let closed = measure_y(t, 0.0, c, depth, 0.0);
            assert_eq!(closed.root_gap, 0.0, "c {c}: closed");
            assert!(
                (closed.depth - depth).abs() < 0.1,
                "c {c}: closed depth {}",
                closed.depth
            );
        }
    }

    /// A Y (20° bevels, 12 mm deep) whose root faces stand 0.45 mm apart
    /// over a hole: nothing is seen through the gap, narrower than
    /// `min_root_gap_mm`, but its two or three columns are missed between
    /// the flank ends, where a V's flanks meet. The ends are a root gap:
    /// depth 12, the gap to a sample (before: the flanks' crossing 0.62 mm
    /// lower, gap 0).
    #[test]
    fn a_y_whose_narrow_gap_hides_columns_keeps_its_root_faces() {
        let (t, g, depth) = (20f64.to_radians().tan(), 0.45, 12.0);
        let edge = 0.5 * g + depth * t;
        let pts = rays(|s| {
            if s.abs() >= edge {
                Some(0.0)
            } else if s.abs() > 0.5 * g {
                Some(-(edge - s.abs()) / t)
            } else {
                None
            }
        });
        let got = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(got.class, JointClass::SingleV);
        assert!((got.root_gap - g).abs() < 0.2, "gap {}", got.root_gap);
        assert!((got.depth - depth).abs() < 0.1, "depth {}", got.depth);
    }

    /// A Y (37.5° bevels, 1.5 mm root faces, 2.15 mm gap) on a table 30 mm
    /// below its tops, the table seen through the gap: the flank lines
    /// cross 0.1 mm above the table, so the table's samples near their
    /// crossing join the flank pieces and no floor piece remains. The ends
    /// stand over what is seen through the gap, below them: depth 28.5,
    /// the gap and the root face (before: the V's crossing, depth 29.9, no
    /// gap).
    #[test]
    fn a_y_whose_floor_samples_join_its_flanks_keeps_its_root_faces() {
        let (t, g, c, depth) = (37.5f64.to_radians().tan(), 2.15, 1.5, 28.5);
        let got = measure_y(t, g, c, depth, 0.0);
        assert_eq!(got.class, JointClass::SingleV);
        assert_root(&got, depth, g, c);
    }

    /// A Y (30° bevels, 1.5 mm root faces, a 3 mm gap) whose floor, seen
    /// through the gap as a piece, leans 0.002 rad off the plate tops, in a
    /// frame whose `s` lies 777 mm out: the floor line's distance from the
    /// origin is 1.55 mm off its level under the gap. The gap model starts
    /// from the level under the gap and keeps the floor (root face 1.5, depth
    /// 20).
    #[test]
    fn a_leaning_floor_far_from_the_origin_starts_at_its_level_under_the_gap() {
        let (t, g, c, depth) = (30f64.to_radians().tan(), 3.0, 1.5, 20.0);
        let got = measure_y(t, g, c, depth, 0.002);
        assert_root(&got, depth, g, c);
    }

    /// A Y (37.5° bevels, 2.15 mm gap) whose root faces (1.1 mm) are
    /// shorter than the flank lines' drop to their crossing (1.4 mm): the
    /// floor seen through the gap lies 0.3 mm above the crossing, its
    /// samples near the middle within the line threshold of both flank
    /// lines. They make a flat floor, which is what is seen through a gap
    /// (before, they stood in the gap as flank samples and the V's
    /// crossing was taken).
    #[test]
    fn a_flat_floor_above_the_flank_lines_crossing_is_seen_through_the_gap() {
        let (t, g, c, depth) = (37.5f64.to_radians().tan(), 2.15, 1.1, 28.5);
        let got = measure_y(t, g, c, depth, 0.0);
        assert_root(&got, depth, g, c);
    }

    /// A Y with steep flanks (15° bevels, 2 mm root faces over a 3 mm gap,
    /// 20 mm deep) whose right flank is not seen over 2.5 mm along `s`
    /// above its lowest 0.5 mm: its piece ends at that hole, about 10 mm above
    /// the root face's top, with the floor seen through the gap below.
    /// The end is put where the floor begins on that side, on the flank
    /// line: the root faces, the depth and the gap are kept, to a sample
    /// along the steep flank (before, its end stayed at the hole).
    #[test]
    fn a_flank_whose_walk_stops_at_a_hole_ends_where_the_floor_begins() {
        let (t, g, c, depth) = (15f64.to_radians().tan(), 3.0, 2.0, 20.0);
        let edge = 0.5 * g + depth * t;
        let pts = rays(|s: f64| {
            if s > 0.5 * g + 0.5 * t && s < 0.5 * g + 0.5 * t + 2.5 {
                None
            } else if s.abs() >= edge {
                Some(0.0)
            } else if s.abs() > 0.5 * g {
                Some(-(edge - s.abs()) / t)
            } else {
                Some(-depth - c)
            }
        });
        let got = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(got.class, JointClass::SingleV);
        // A sample (0.19 mm) along `s` of a 15° flank is 0.7 mm of height.
        assert_root_within(&got, (depth, g, c), 0.4);
    }

    /// A thin X's upper V (42° bevels) with the lower plate 1.3 mm down
    /// (hi-lo), filled to 2.65 mm below the higher top: the fill lies within
    /// `top_band_mm` of both tops and the lower plate's flank (1.35 mm, six
    /// samples) is too short for a piece. The fill is no plate top (it lies
    /// lower than a top on each side): the groove opens between the plates,
    /// one flank a piece and the other a short wall, a V (before, the fill
    /// ended the opening at the higher plate's flank: a single bevel).
    #[test]
    fn a_fill_lower_than_both_tops_is_no_top_of_its_own() {
        let t = 42f64.to_radians().tan();
        let (el, fill, lo) = (-5.9, -2.65, -1.3);
        let (fl, fr) = (el - fill * t, 0.5);
        let er = fr + (lo - fill) * t;
        let pts = rays(|s| {
            Some(if s <= el {
                0.0
            } else if s < fl {
                -(s - el) / t
            } else if s <= fr {
                fill
            } else if s < er {
                fill + (s - fr) / t
            } else {
                lo
            })
        });
        let got = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(got.class, JointClass::SingleV);
        for b in [got.left_bevel, got.right_bevel] {
            assert!((b.to_degrees() - 42.0).abs() < 2.0, "bevel {}", b.to_degrees());
        }
    }

    /// A single bevel (24° bevel, 18 mm down to a fill) whose fill slopes
    /// down by 12° to the square face at s = 0: the fill is a second piece
    /// sloping the same way as the flank, but its line meets the left top
    /// far from its edge, so it lies inside the opening, not a flank. A
    /// single bevel (before: "the flanks slope the same way", no groove).
    #[test]
    fn a_fill_sloping_down_to_the_square_face_is_no_second_flank() {
        let t = 24f64.to_radians().tan();
        let (edge, down) = (-12.4, 12f64.to_radians().tan());
        let foot = edge + 18.0 * t;
        let pts = rays(|s| {
            Some(if s <= edge {
                0.0
            } else if s < foot {
                -(s - edge) / t
            } else if s < 0.0 {
                -18.0 - (s - foot) * down
            } else {
                -0.5
            })
        });
        assert_single_bevel(&pts, 24.0, 0.5);
    }

    /// A square butt (4.9 mm gap over a hole, the tops level) whose gap
    /// holds a bead crowned 5 mm down: each side of the bead (2.45 mm,
    /// sloping 30°) is a piece, a rising one before a falling one. Their
    /// lines meet neither top near its edge: no flanks, the bead is the
    /// gap's contents. A square butt of gap 4.9 (before: the bead's sides
    /// were taken for the flanks).
    #[test]
    fn a_bead_crowned_in_a_square_butts_gap_is_no_flank() {
        let (half, slope) = (2.45, 30f64.to_radians().tan());
        let pts = rays(|s| Some(if s.abs() >= half { 0.0 } else { -5.0 - slope * s.abs() }));
        let got = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(got.class, JointClass::SquareButt);
        assert!((got.root_gap - 2.0 * half).abs() < 0.2, "gap {}", got.root_gap);
    }

    /// A square butt (3.58 mm gap, the right top 1.71 mm higher) whose gap
    /// holds a bead crowned 4.6 mm below the left top, between the square
    /// faces; the camera looks past the right face, which hides the bead's
    /// last 0.9 mm (a hole). The bead's falling side is the one sloping
    /// piece between the tops, its line meeting neither top near its edge,
    /// and nothing stands above the bead's fall towards either face: a
    /// square butt of gap 3.6 (before: a single bevel of 72°, groove sweep
    /// seed 370). A filled single bevel alike but for one sample of its
    /// steep flank seen past the hole at the bevel's side, above the
    /// bead's fall there (`groove_scene_filled_bevels` seed 0): a single
    /// bevel still.
    #[test]
    fn a_bead_in_a_square_butts_gap_with_one_side_hidden_is_no_flank() {
        let butt = testdata(include_str!("testdata/i_bead_one_side_hidden.txt"));
        let got = measure_profile(&butt, &GrooveParams::default()).unwrap();
        assert_eq!(got.class, JointClass::SquareButt);
        assert!((got.root_gap - 3.58).abs() < 0.2, "gap {}", got.root_gap);
        let bevel = testdata(include_str!("testdata/bevel_bead_wall_sample.txt"));
        let got = measure_profile(&bevel, &GrooveParams::default()).unwrap();
        assert_eq!(got.class, JointClass::SingleBevel);
    }

    /// A thin single bevel (16° bevel, 7.4 mm deep, 0.25 mm gap over a
    /// hole, the right top 0.3 mm higher) whose flank's upper samples are
    /// missed (nothing seen above 4.4 mm down): the five lower ones are too
    /// few for a piece and lie lower than `top_band_mm`, as a square butt's
    /// gap contents would. They make a wall from the left top's edge: a
    /// single bevel (before: a square butt of gap 2.4).
    #[test]
    fn a_steep_flanks_lower_samples_in_a_gap_are_a_bevel() {
        let t = 16f64.to_radians().tan();
        let (edge, depth, gap) = (-2.0, 7.4, 0.25);
        let foot = edge + depth * t;
        let pts = rays(|s| {
            if s <= edge {
                Some(0.0)
            } else if s < foot {
                let h = -(s - edge) / t;
                (h < -4.4).then_some(h)
            } else if s < foot + gap {
                None
            } else {
                Some(0.3)
            }
        });
        assert_single_bevel(&pts, 16.0, 2.0);
    }

    /// A groove 20 mm wide at the top filled flat 8 mm deep, its flanks
    /// `bevel` from the plate normal, the rest hidden under the fill; the
    /// plates 20 mm thick on a table seen beyond ±45 mm, or no support in
    /// view. Above the fill a V's flanks (30°: they meet 17.3 mm deep) and a
    /// U's walls (15°: continued, they pass the plates' underside 9.3 mm
    /// apart) look alike: with the table in view the thickness tells them
    /// apart (a V, a U), without it the class is undecided, the flank
    /// reading named (a single V, or a U). Before, both read as decided V's
    /// without the table (a filled U on bars: seeds 424, 444, 554 of the
    /// groove sweep).
    #[test]
    fn a_fill_over_the_root_without_the_thickness_leaves_v_or_u_undecided() {
        let profile = |bevel: f64, table: bool| {
            let t = bevel.to_radians().tan();
            rays(|s| {
                if s.abs() > 45.0 {
                    table.then_some(-20.0)
                } else if s.abs() >= 10.0 {
                    Some(0.0)
                } else {
                    Some((-(10.0 - s.abs()) / t).max(-8.0))
                }
            })
        };
        let undecided = Some(ClassUndecided::RootUnderFill { or: JointClass::U });
        for (bevel, table, class, open) in [
            (30.0, false, JointClass::SingleV, undecided),
            (15.0, false, JointClass::SingleV, undecided),
            (30.0, true, JointClass::SingleV, None),
            (15.0, true, JointClass::U, None),
        ] {
            let got = measure_profile(&profile(bevel, table), &GrooveParams::default()).unwrap();
            assert_eq!(
                (got.class, got.class_undecided()),
                (class, open),
                "{bevel}°, table {table}"
            );
            assert!(got.fill_surface().is_some());
            let b = got.left_bevel.to_degrees();
            assert!((b - bevel).abs() < 0.2, "{bevel}°: bevel {b}");
        }
    }

    /// An empty J (R 3 mm, 36.5 mm deep, the square face 0.2 mm beyond the
    /// arc's bottom, 0.47 mm hi-lo) whose wall is not seen (the camera's
    /// view of it is blocked): only the arc's lower part is, from 2.8 mm
    /// beside its bottom, at the sensor's spacing (0.19 mm; sampled every
    /// 0.05 mm, rounded.rs's `a_j_seen_only_near_its_arcs_bottom_is_a_j`
    /// holds more): nine samples above its lowest points' band, too
    /// few and too short to curve by half `min_arc_sagitta_mm` apart from
    /// that band. The circle is searched all the same: a J, its depth and
    /// radius the arc's (before: no circle was searched, the arc was taken
    /// for a straight flank, a single bevel).
    #[test]
    fn a_j_seen_only_near_its_bottom_is_a_j() {
        let (r, depth, xb, face) = (3.0, 36.5, -1.75, -1.55);
        let pts = rays(|s| {
            if s <= -11.4 {
                Some(0.0)
            } else if s < -4.55 {
                None
            } else if s <= -1.85 {
                Some(-depth + r - (r * r - (s - xb).powi(2)).sqrt())
            } else if s < face {
                None
            } else {
                Some(-0.47)
            }
        });
        let got = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(got.class, JointClass::J);
        assert!((got.depth - depth).abs() < 0.2, "depth {}", got.depth);
        assert!(
            got.bottom_radius.is_some_and(|b| (b - r).abs() < 0.3),
            "radius {:?}",
            got.bottom_radius
        );
    }

    /// A J (left bevel 12.4°) filled to 0.9 mm below its wall's foot whose
    /// wall the sensor sees at two samples only (a simulated scene of the
    /// groove sweep): the flank piece holds them and three samples of the
    /// arc and fill beyond them, too few for the corner trim's refit. Its
    /// line is the wall's without the three (main: 15.85°, 3.4° off).
    #[test]
    fn a_steep_wall_seen_at_a_few_samples_over_a_fill_is_read_without_them() {
        let profile = testdata(include_str!("testdata/j_steep_wall_over_fill.txt"));
        let m = measure_profile(&profile, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::J);
        assert!(m.fill_surface().is_some());
        let truth = 12.415f64;
        assert!(
            (m.left_bevel.to_degrees() - truth).abs() < 0.5,
            "left bevel {:.3} deg",
            m.left_bevel.to_degrees()
        );
    }
}
