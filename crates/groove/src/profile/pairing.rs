//! Flank pairing: plate tops with sloping flanks between them, and where
//! each flank ends.

use nalgebra::{Point2, Vector2};
use weldscan_geometry::{Line2, median};

use super::lines::{half_step_beyond, height_above, mean_height};
use super::{GrooveParams, Segment};
use crate::{GrooveError, NoGrooveReason};

/// The groove's pieces: plate tops `l` and `r` around the flanks `fl`
/// (falling) and `fr` (rising); a single bevel has one of them only.
pub(super) struct Pair {
    pub(super) l: usize,
    pub(super) fl: Option<usize>,
    pub(super) fr: Option<usize>,
    pub(super) r: usize,
    /// Per piece: within `flat_angle` of the longest piece (tops, table,
    /// floor).
    pub(super) flat: Vec<bool>,
}

impl Pair {
    /// Two neighbouring plate tops `l`, `r` with no flank piece between
    /// them named (the pair a rounded root, a square butt or the supports
    /// beside the plates are judged on).
    pub(super) fn neighbours(l: usize, r: usize, flat: &[bool]) -> Pair {
        Pair {
            l,
            fl: None,
            fr: None,
            r,
            flat: flat.to_vec(),
        }
    }
}

/// The pieces' flat flags (within `flat_angle` of the longest piece:
/// tops, table, floor) and the plate tops among them (flat pieces within
/// `top_band_mm` of the highest flat level, but for those lying in an
/// opening: lower than a top on each side by more than
/// `line_threshold_mm`), in `s` order.
pub(super) fn tops(segments: &[Segment], params: &GrooveParams) -> Result<(Vec<bool>, Vec<usize>, f64), GrooveError> {
    // Reference direction: the longest piece.
    let longest = segments
        .iter()
        .max_by(|a, b| (a.s_range().1 - a.s_range().0).total_cmp(&(b.s_range().1 - b.s_range().0)))
        .ok_or_else(|| GrooveError::no(NoGrooveReason::NoStraightPiece))?;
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
    let band: Vec<usize> = (0..segments.len())
        .filter(|&i| flat[i] && mean_height(&segments[i]) > top_floor)
        .collect();
    // A flat piece lower than a plate top on each side of it lies in the
    // groove's opening between them: a fill or a floor within `top_band_mm`
    // of the tops (a thin plate's X or a shallow groove filled nearly to
    // the lower plate's top with hi-lo), no plate top of its own (taken
    // for one, it ends the opening there: one flank, a single bevel).
    let below =
        |k: usize, i: usize| height_above(&segments[i].line, &centroid(&segments[k])) < -params.line_threshold_mm;
    let inside = |k: usize| band.iter().any(|&i| i < k && below(k, i)) && band.iter().any(|&j| j > k && below(k, j));
    let tops = band.iter().copied().filter(|&k| !inside(k)).collect();
    Ok((flat, tops, reference))
}

/// The mean of a piece's points.
fn centroid(sg: &Segment) -> Point2<f64> {
    let n = sg.points.len().max(1) as f64;
    Point2::from(sg.points.iter().map(|p| p.coords).sum::<Vector2<f64>>() / n)
}

/// Finds the plate tops ([`tops`]) with sloping flanks between them; the
/// widest such opening. `points` are the profile's samples (a single
/// sloping piece from neither top's edge is a flank only where a wall is
/// seen: [`wall_seen`]).
pub(super) fn flank_pair(
    points: &[Point2<f64>],
    segments: &[Segment],
    params: &GrooveParams,
) -> Result<Pair, GrooveError> {
    let no = GrooveError::no;
    let (flat, top_list, reference) = tops(segments, params)?;
    let is_top = |i: usize| top_list.contains(&i);
    // A falling piece followed (in s) by a rising one, between tops. A
    // single sloping piece is a single-bevel joint: its square face is
    // (nearly) parallel to the view and stands in as a virtual flank.
    let mut best: Option<(usize, Option<usize>, Option<usize>, usize)> = None;
    let mut crossed = false;
    for l in 0..segments.len() {
        if !is_top(l) {
            continue;
        }
        let Some(r) = (l + 1..segments.len()).find(|&r| is_top(r)) else {
            continue;
        };
        let inclined: Vec<usize> = (l + 1..r).filter(|&k| !flat[k]).collect();
        let (fl, fr) = match edge_flanks(segments, &flat, (l, r), reference, params) {
            // A single sloping piece is a single-bevel joint's flank, from
            // the edge or not (a fill may hide the flank's upper part and
            // lean the piece's line): only among two or more are the
            // flanks told from the opening's contents. From neither edge
            // it is one side of a crowned bead unless a wall is seen
            // between the tops (a square butt's gap holds a bead between
            // two square faces, whose samples lie under the tops' edges).
            (None, None) if inclined.len() == 1 && !wall_seen(points, segments, (l, r), params) => continue,
            (None, None) if inclined.len() == 1 => match segments[inclined[0]].slope() - reference < 0.0 {
                true => (Some(inclined[0]), None),
                false => (None, Some(inclined[0])),
            },
            (None, None) => continue,
            // Each piece slopes away from the other: no opening.
            (Some(a), Some(b)) if a > b => {
                crossed = true;
                continue;
            }
            pair => pair,
        };
        let width = segments[r].s_range().0 - segments[l].s_range().1;
        if best.is_none_or(|b| width > segments[b.3].s_range().0 - segments[b.0].s_range().1) {
            best = Some((l, fl, fr, r));
        }
    }
    let (l, fl, fr, r) = best.ok_or_else(|| {
        no(if crossed {
            NoGrooveReason::FlanksSlopeSameWay
        } else {
            NoGrooveReason::NoFlankBetweenTops
        })
    })?;
    Ok(Pair { l, fl, fr, r, flat })
}

/// Whether the samples between the plate tops `(l, r)` (lower than both
/// by more than `line_threshold_mm`) show a wall: at an end of the
/// opening, its sample nearest a top stands higher than the next one
/// inwards by more than `line_threshold_mm` (the surface falls away from
/// the top: a flank's lower samples seen past the hole its upper part
/// leaves). A bead between two square faces falls towards each face from
/// its crown (the far side of the face the camera looks past is hidden,
/// a hole): its samples show no wall.
fn wall_seen(points: &[Point2<f64>], segments: &[Segment], (l, r): (usize, usize), params: &GrooveParams) -> bool {
    let (a, b) = (segments[l].s_range().1, segments[r].s_range().0);
    let below = |p: &Point2<f64>| {
        [&segments[l].line, &segments[r].line]
            .iter()
            .all(|t| height_above(t, p) < -params.line_threshold_mm)
    };
    let mut inside: Vec<Point2<f64>> = points
        .iter()
        .copied()
        .filter(|p| p.x > a && p.x < b && below(p))
        .collect();
    inside.sort_by(|p, q| p.x.total_cmp(&q.x));
    let falls = |p: &Point2<f64>, q: &Point2<f64>| {
        height_above(&segments[l].line, p) - height_above(&segments[l].line, q) > params.line_threshold_mm
    };
    match inside.as_slice() {
        [p, q, .., y, z] => falls(p, q) || falls(z, y),
        _ => false,
    }
}

/// The flanks between the neighbouring plate tops `(l, r)`: the first
/// piece sloping down from the left top's edge and the last one sloping up
/// to the right top's (more than `flat_angle` from `reference`, the
/// pieces' flat slope), `None` where there is none. A flank runs down from
/// its top's edge: its line meets the top's between the top's facing end
/// and the piece's upper end (within `max_gap_mm` beyond either; the
/// samples near the corner may belong to neither piece). An inclined
/// piece whose line does not (the side of a bead crowned in a square
/// butt's gap, a fill sloping down to a single bevel's square face) lies
/// inside the opening, between the flanks.
pub(super) fn edge_flanks(
    segments: &[Segment],
    flat: &[bool],
    (l, r): (usize, usize),
    reference: f64,
    params: &GrooveParams,
) -> (Option<usize>, Option<usize>) {
    let from_edge = |k: usize, top: usize, (a, b): (f64, f64)| {
        segments[k]
            .line
            .intersection(&segments[top].line)
            .is_some_and(|e| e.x >= a.min(b) - params.max_gap_mm && e.x <= a.max(b) + params.max_gap_mm)
    };
    let slope = |k: usize| segments[k].slope() - reference;
    let falling = (l + 1..r)
        .find(|&k| !flat[k] && slope(k) < 0.0 && from_edge(k, l, (segments[l].s_range().1, segments[k].s_range().0)));
    let rising = (l + 1..r)
        .rev()
        .find(|&k| !flat[k] && slope(k) > 0.0 && from_edge(k, r, (segments[k].s_range().1, segments[r].s_range().0)));
    (falling, rising)
}

/// The lower end of a flank, walking down its points from the top edge
/// (from the first step along its line), and the sample spacing there. It ends at a hole wider than
/// `end_hole_mm` and than `end_hole_steps` of its mean step so far, where the samples turn more than `end_turn_angle` away
/// from its line (floor points near the corner lie within the threshold
/// of the flank line too), or before a step over samples of `profile` off
/// its line (between the two along `s`): a floor sample in line with the
/// flank reached over the floor seen below an unseen root face, the
/// piece's last. The flank goes on past its last sample by half a spacing
/// on average (the next column's ray misses it), so the end is put there,
/// but no farther along `s` than half way to the next sample of `profile`
/// beyond it, when that one lies within `max_root_face_mm` below the last
/// (that column's ray passed the flank's end).
pub(super) fn flank_end(
    line: &Line2,
    pts: &mut dyn Iterator<Item = Point2<f64>>,
    profile: &[Point2<f64>],
    params: &GrooveParams,
) -> Option<(Point2<f64>, f64)> {
    let along = line.direction();
    let mut last = pts.next()?;
    let mut steps: Vec<f64> = Vec::new();
    let mut dir = Vector2::zeros();
    // The point and direction before the last step.
    let mut before = (last, dir);
    for p in pts {
        let step = p - last;
        let n = step.norm();
        let turns = n > 0.0 && step.dot(&along).abs() < n * params.end_turn_angle.cos();
        // Plate-top samples near the edge lie within the threshold of the
        // flank line too: the walk starts where the steps follow the line.
        if turns && steps.is_empty() && n <= params.end_hole_mm {
            last = p;
            continue;
        }
        // A hole: a step longer than `end_hole_mm` and than
        // `end_hole_steps` of the walk's mean step so far (a steep flank
        // seen from above holds its samples a millimetre and more apart
        // along it, short and long steps mixed: one missed sample is no
        // end).
        let mean = steps.iter().sum::<f64>() / steps.len().max(1) as f64;
        let hole = n > params.end_hole_mm && n > params.end_hole_steps * mean;
        if hole || turns {
            // A sample reached over missed ones (a step longer than one and
            // a half of the usual) that the walk leaves by a turn is no
            // flank sample: a floor sample in line with the flank below an
            // unseen root face. The flank ends before it.
            if turns && steps.len() >= 3 {
                let jump = steps[steps.len() - 1];
                let usual = median(&mut steps[..steps.len() - 1].to_vec()).unwrap_or(jump);
                if jump > 1.5 * usual {
                    steps.pop();
                    (last, dir) = before;
                }
            }
            break;
        }
        // Only a step longer than the one before can pass over samples
        // (checked on those alone: the profile is searched).
        let (s0, s1) = (last.x.min(p.x), last.x.max(p.x));
        if steps.last().is_some_and(|&before| n > 1.5 * before)
            && profile
                .iter()
                .any(|q| q.x > s0 && q.x < s1 && line.signed_distance(q).abs() > params.line_threshold_mm)
        {
            break;
        }
        steps.push(n);
        before = (last, dir);
        dir = step;
        last = p;
    }
    let step = median(&mut steps);
    let end = half_step_beyond(last, dir, step);
    // The next column's ray hit what lies beyond near the flank's foot
    // (the floor seen through the gap beside an unseen root face, the
    // other flank): the flank ended before that sample's column, half way
    // there on average. A sample lower (along `h`) than the last by more
    // than a root face's height (`max_root_face_mm`: a table seen through
    // the gap below an X's or a K's other side) tells less: its column
    // runs through the gap obliquely.
    let next = profile
        .iter()
        .filter(|q| q.y - last.y >= -params.max_root_face_mm)
        .map(|q| (q.x - last.x) * dir.x.signum())
        .filter(|&ds| ds > 0.0)
        .fold(f64::INFINITY, f64::min);
    let reach = (end.x - last.x).abs();
    let end = match reach > 0.5 * next {
        true => last + (end - last) * (0.5 * next / reach),
        false => end,
    };
    Some((end, step.unwrap_or(0.0)))
}

/// The pieces with the steep or short walls between neighbouring plate
/// tops added, or `None` when there are none. A wall seen from above at a
/// steep angle, or a short flank (a small groove, a double-V's upper V),
/// holds fewer samples than a piece needs (`min_segment_points`), so the
/// line search leaves it out. From each top's facing end the samples not
/// in any piece are followed down while they stay within
/// `line_threshold_mm` of their own line; `min_wall_points` or more of
/// them that slope more than `flat_angle` from the tops, on a line that
/// meets the top within `max_gap_mm` of its end, make a wall (when
/// a side's samples make none, that opening is left as it is). The
/// groove is then found by the same pairing as with long flanks.
pub(super) fn with_short_walls(
    points: &[Point2<f64>],
    segments: &[Segment],
    params: &GrooveParams,
) -> Option<Vec<Segment>> {
    let (_, top_list, reference) = tops(segments, params).ok()?;
    let mut sorted: Vec<Point2<f64>> = points.to_vec();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x));
    let mut added = Vec::new();
    for w in top_list.windows(2) {
        let (l, r) = (w[0], w[1]);
        // Unassigned samples next to each top: up to the next piece. Those
        // next to the top's end that lie on its line (within
        // `line_threshold_mm`) are the top's (the line search left them to
        // no piece, a run too short on its own): a wall grown from them
        // would be a fragment of the top, its slope set by a corner sample
        // and the noise of a few, and not the wall below them. The wall is
        // grown from the first sample off the top's line; the last one on
        // it (the corner, near both lines) joins it when it lies on the
        // wall's line.
        let after_l = segments[l].s_range().1;
        let before_next = segments.get(l + 1).map_or(f64::INFINITY, |s| s.s_range().0);
        let before_r = segments[r].s_range().0;
        let after_prev = segments[r - 1].s_range().1;
        let left: Vec<Point2<f64>> = sorted
            .iter()
            .copied()
            .filter(|p| p.x > after_l && p.x < before_next)
            .collect();
        let right: Vec<Point2<f64>> = sorted
            .iter()
            .rev()
            .copied()
            .filter(|p| p.x < before_r && p.x > after_prev)
            .collect();
        let on_top = |run: &[Point2<f64>], top: usize| {
            let line = &segments[top].line;
            run.iter()
                .take_while(|p| line.signed_distance(p).abs() <= params.line_threshold_mm)
                .count()
        };
        let (left, right) = ((&left[..], on_top(&left, l)), (&right[..], on_top(&right, r)));
        // A side whose samples make no wall has some other shape: no walls
        // are added between these tops.
        let walls = [left, right].map(|(run, k)| grow_wall(&run[k..], k.checked_sub(1).map(|c| run[c]), params));
        if [left, right]
            .iter()
            .zip(&walls)
            .any(|((run, k), w)| w.is_none() && run.len() - k >= params.min_wall_points)
        {
            continue;
        }
        for (wall, (top, end)) in walls.into_iter().zip([(l, after_l), (r, before_r)]) {
            let Some(wall) = wall else {
                continue;
            };
            // A wall grown over samples an added one holds (the left and
            // the right wall meeting at a narrow bottom) keeps the rest
            // when that still makes a wall.
            let mut wall: Vec<Point2<f64>> = wall.into_iter().filter(|p| !held_by(&added, p)).collect();
            if wall.len() < params.min_wall_points {
                continue;
            }
            wall.sort_by(|a, b| a.x.total_cmp(&b.x));
            let sg = match Segment::from_points(wall) {
                Ok(sg) => sg,
                Err(_) => continue,
            };
            // A wall runs down from its top's edge: its line meets the top
            // within `max_gap_mm` of the top's end (a surface reached far
            // below the end, such as a fill rising to a square face it
            // meets under a lower plate, is no wall of that top).
            let from_edge = sg
                .line
                .intersection(&segments[top].line)
                .is_some_and(|e| (e.x - end).abs() <= params.max_gap_mm);
            if from_edge && (sg.slope() - reference).abs() >= params.flat_angle {
                added.push(sg);
            }
        }
    }
    if added.is_empty() {
        return None;
    }
    let mut all: Vec<Segment> = segments.to_vec();
    all.extend(added);
    all.sort_by(|a, b| a.s_range().0.total_cmp(&b.s_range().0));
    Some(all)
}

/// Whether the sample `p` lies within the span of one of `added` (the left
/// and the right wall grown towards each other over the same samples).
fn held_by(added: &[Segment], p: &Point2<f64>) -> bool {
    added.iter().any(|o| {
        let (b0, b1) = o.s_range();
        p.x >= b0 && p.x <= b1
    })
}

/// The samples of `run` (ordered away from a top's end) from its start
/// while they lie within `line_threshold_mm` of the line through them and
/// no hole wider than `max_gap_mm` along `s` parts them (a steep wall's
/// samples lie far apart in height, close in `s`); `None` with fewer than
/// `min_wall_points`. The `corner` sample before the run (the last on the
/// top's line) leads the wall when the wall's line refit with it still
/// holds every sample within the threshold.
fn grow_wall(run: &[Point2<f64>], corner: Option<Point2<f64>>, params: &GrooveParams) -> Option<Vec<Point2<f64>>> {
    let k = params.min_wall_points;
    if run.len() < k {
        return None;
    }
    let fits = |pts: &[Point2<f64>]| {
        weldscan_geometry::fit_line2_tls(pts).ok().is_some_and(|l| {
            pts.iter()
                .all(|p| l.signed_distance(p).abs() <= params.line_threshold_mm)
        })
    };
    let joined = |pts: &[Point2<f64>]| pts.windows(2).all(|w| (w[1].x - w[0].x).abs() <= params.max_gap_mm);
    if !(fits(&run[..k]) && joined(&run[..k])) {
        return None;
    }
    let mut n = k;
    while n < run.len() && (run[n].x - run[n - 1].x).abs() <= params.max_gap_mm && fits(&run[..=n]) {
        n += 1;
    }
    let mut wall = Vec::with_capacity(n + 1);
    wall.extend(corner);
    wall.extend_from_slice(&run[..n]);
    Some(match fits(&wall) && joined(&wall) {
        true => wall,
        false => run[..n].to_vec(),
    })
}

/// Whether `p` lies inside a groove opening: between the facing ends of
/// two neighbouring plate tops ([`tops`]) and lower than both by more than
/// `top_band_mm`. A concave corner there is where a fill meets a flank,
/// or a groove's root, not a fillet joint's corner.
pub(crate) fn inside_opening(segments: &[Segment], p: &Point2<f64>, params: &GrooveParams) -> bool {
    let Ok((_, top_list, _)) = tops(segments, params) else {
        return false;
    };
    top_list.windows(2).any(|w| {
        let (a, b) = (&segments[w[0]], &segments[w[1]]);
        let below = |sg: &Segment| height_above(&sg.line, p) < -params.top_band_mm;
        p.x > a.s_range().1 && p.x < b.s_range().0 && below(a) && below(b)
    })
}

/// Whether the neighbouring pieces `a` < `b` (a corner between them) are a
/// floor and a flank of a groove running out of the view rather than a
/// fillet's legs: both lie beyond the outermost plate top on one side, the
/// one nearer the tops is flat, lower than them by more than `top_band_mm`
/// and no wider than a root gap (`max_root_gap_mm`: the floor seen through
/// the gap), the farther one slopes (the flank rising out of the view). A
/// fillet's legs are longer (a T's web end is as wide as the web).
pub(crate) fn floor_then_flank(segments: &[Segment], a: usize, b: usize, params: &GrooveParams) -> bool {
    let Ok((flat, top_list, _)) = tops(segments, params) else {
        return false;
    };
    let (Some(&first), Some(&last)) = (top_list.first(), top_list.last()) else {
        return false;
    };
    let level = top_list
        .iter()
        .map(|&k| mean_height(&segments[k]))
        .fold(f64::INFINITY, f64::min);
    let low = |k: usize| {
        let (s0, s1) = segments[k].s_range();
        flat[k] && mean_height(&segments[k]) < level - params.top_band_mm && s1 - s0 <= params.max_root_gap_mm
    };
    (a > last && low(a) && !flat[b]) || (b < first && low(b) && !flat[a])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small V (12° bevels, 6 mm deep) seen by vertical rays every 0.19
    /// mm at several column phases: each flank holds five or six samples,
    /// too few for a piece, and the walls grown down from the tops meet at
    /// the bottom, the first one grown over the other's lowest samples. The
    /// second wall keeps its other samples (before, it was dropped and the
    /// V read as a single bevel or not at all).
    #[test]
    fn short_walls_meeting_at_a_narrow_bottom_are_both_kept() {
        let t = 12f64.to_radians().tan();
        let edge = 6.0 * t;
        for phase in [0.0, 0.05, 0.1, 0.15] {
            let pts: Vec<Point2<f64>> = (0..400)
                .map(|k| -38.0 + phase + 0.19 * k as f64)
                .map(|s: f64| Point2::new(s, if s.abs() >= edge { 0.0 } else { -(edge - s.abs()) / t }))
                .collect();
            let m = crate::measure_profile(&pts, &GrooveParams::default()).unwrap();
            assert_eq!(m.class, crate::JointClass::SingleV, "phase {phase}");
            assert!(
                (m.included_angle.to_degrees() - 24.0).abs() < 1.0,
                "phase {phase}: {}",
                m.included_angle.to_degrees()
            );
        }
    }

    /// A Y (bevels 16.1°, 12.4 mm deep; a simulated scene of the groove
    /// sweep, its laser-plane profile) whose right flank is seen at eight
    /// samples in runs of one or two over missed columns (0.2–0.75 mm
    /// apart in `s`), too few for a piece, and whose right top's first
    /// three samples are in no piece either. The wall is grown from the
    /// first sample off the top's line: the flank (before, the three top
    /// samples and the flank's highest made a 4-sample "wall" sloping
    /// 13°, and the V read right bevel 89.8°, 0.6 mm deep).
    #[test]
    fn a_wall_is_grown_below_the_samples_on_its_tops_line() {
        let profile =
            crate::profile::template::testing::testdata(include_str!("testdata/y_steep_flank_missed_columns.txt"));
        let m = crate::measure_profile(&profile, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, crate::JointClass::SingleV);
        let (left, right) = (m.left_bevel.to_degrees(), m.right_bevel.to_degrees());
        assert!((right - left).abs() < 1.5, "bevels {left:.2} {right:.2} deg");
        assert!((m.depth - 12.379).abs() < 1.0, "depth {:.3}", m.depth);
    }

    /// A Y's left flank (45°, ending 1 mm above the floor at −15 over an
    /// unseen root face at s = −1.5) sampled by vertical rays every 0.2 mm
    /// at several column phases, with the floor samples that lie within the
    /// line threshold of the flank's extension, as a piece holds them: the
    /// walk reaches one over the root face and turns along the floor. The
    /// end stays at the flank's last sample (h −14 within a sample), not
    /// on the floor (h −15).
    #[test]
    fn a_flank_ends_before_a_floor_sample_reached_over_its_root_face() {
        let params = GrooveParams::default();
        let h = |s: f64| if s < -1.5 { -(15.5 + s) } else { -15.0 };
        let line = Line2::from_point_direction(&Point2::new(-15.5, 0.0), &Vector2::new(1.0, -1.0)).unwrap();
        for phase in [0.0, 0.05, 0.1, 0.15] {
            let piece: Vec<Point2<f64>> = (0..80)
                .map(|i| -15.5 + phase + 0.2 * i as f64)
                .map(|s| Point2::new(s, h(s)))
                .filter(|p| line.signed_distance(p).abs() <= params.line_threshold_mm)
                .collect();
            let (end, _) = flank_end(&line, &mut piece.iter().copied(), &piece, &params).unwrap();
            assert!(end.y > -14.0 - 0.2, "phase {phase}: end {end:?}");
        }
    }

    /// A steep flank (75° from the plate top, 15 mm high) sampled every
    /// 0.3 mm along `s`, 1.16 mm apart along it, one sample missed halfway
    /// down (a step of 2.3 mm, longer than `end_hole_mm` but within
    /// `end_hole_steps` of the walk's mean step): the walk goes on to the
    /// flank's foot (before, it ended at the missed sample, 7 mm up).
    #[test]
    fn a_steep_flank_walks_on_over_one_missed_sample() {
        let params = GrooveParams::default();
        let slope = 75f64.to_radians().tan();
        let line = Line2::from_point_direction(&Point2::new(0.0, 0.0), &Vector2::new(1.0, -slope)).unwrap();
        let foot = 15.0 / slope;
        let piece: Vec<Point2<f64>> = (0..40)
            .map(|i| 0.3 * i as f64 + 0.05)
            .filter(|&s| s < foot && (s - 0.5 * foot).abs() > 0.15)
            .map(|s| Point2::new(s, -slope * s))
            .collect();
        assert!(piece.windows(2).any(|w| (w[1] - w[0]).norm() > params.end_hole_mm));
        let (end, _) = flank_end(&line, &mut piece.iter().copied(), &piece, &params).unwrap();
        assert!(end.y < -14.0, "end {end:?}");
    }

    /// A flank 65° from the plate top over a root face 1 mm high (its top
    /// at h −10), the floor at h −11 seen through the gap, sampled every
    /// 0.25 mm along `s`: the floor sample in line with the flank's
    /// extension is its piece's last, reached (1.14 mm, within
    /// `end_hole_mm`) over a floor sample that is not in it, and no turn
    /// follows. The walk stops before that step (before, the flank ended
    /// on the floor: no root face).
    #[test]
    fn a_flank_stops_before_a_step_over_floor_samples() {
        let params = GrooveParams::default();
        let slope = 65f64.to_radians().tan();
        let line = Line2::from_point_direction(&Point2::new(0.0, 0.0), &Vector2::new(1.0, -slope)).unwrap();
        let face = 10.0 / slope;
        let profile: Vec<Point2<f64>> = (0..30)
            .map(|i| 0.25 * i as f64 + 0.15)
            .map(|s| Point2::new(s, if s < face { -slope * s } else { -11.0 }))
            .collect();
        let piece: Vec<Point2<f64>> = profile
            .iter()
            .copied()
            .filter(|p| line.signed_distance(p).abs() <= params.line_threshold_mm)
            .collect();
        assert!(piece.last().is_some_and(|p| p.y == -11.0), "{piece:?}");
        let (end, _) = flank_end(&line, &mut piece.iter().copied(), &profile, &params).unwrap();
        assert!(end.y > -10.5, "end {end:?}");
    }

    /// A Y's steep left flank (75° from the plate top) down to its root
    /// face's top at h −10, sampled every 0.19 mm along `s` at three of
    /// five columns (steps of 0.73 and 1.47 mm along it, as a steep flank
    /// seen from above: its median step two columns), the floor at h
    /// −12.6 seen from the first column past the unseen root face on, at
    /// several column phases. The end lies before the column that saw the
    /// floor (half way there from the flank's last sample); before, half
    /// the median step past the last sample put it on that column when the
    /// last sample was the column before, 0.7 mm below it.
    #[test]
    fn a_flank_end_stays_before_the_column_that_sees_the_floor() {
        let params = GrooveParams::default();
        let slope = 75f64.to_radians().tan();
        let line = Line2::from_point_direction(&Point2::new(0.0, 0.0), &Vector2::new(1.0, -slope)).unwrap();
        let face = 10.0 / slope;
        let mut last_column_before = 0;
        for phase in [0.0, 0.04, 0.08, 0.12, 0.16] {
            let profile: Vec<Point2<f64>> = (0..30)
                .map(|i| (i, 0.05 + phase + 0.19 * i as f64))
                .filter(|&(i, s)| s >= face || [0, 2, 4].contains(&(i % 5)))
                .map(|(_, s)| Point2::new(s, if s < face { -slope * s } else { -12.6 }))
                .collect();
            let piece: Vec<Point2<f64>> = profile.iter().copied().filter(|p| p.x < face).collect();
            let floor = profile.iter().find(|p| p.x >= face).unwrap();
            let last = piece.last().unwrap();
            if floor.x - last.x < 0.2 {
                last_column_before += 1;
            }
            let (end, _) = flank_end(&line, &mut piece.iter().copied(), &profile, &params).unwrap();
            assert!(
                end.x < floor.x - 0.09,
                "phase {phase}: end {end:?}, floor from {floor:?}"
            );
            assert!(end.y > -10.0 - 0.19 * slope, "phase {phase}: end {end:?}");
        }
        assert!(last_column_before > 0);
    }

    /// The same flank over a K's other side: the table seen through the
    /// gap lies 12 mm below its end, farther than a root face's height
    /// (`max_root_face_mm`), and its columns run through the gap
    /// obliquely: the end is put half the median step past the last
    /// sample (here the column before the table's first), as over a
    /// hole.
    #[test]
    fn a_table_far_below_the_flank_end_does_not_stop_it_short() {
        let params = GrooveParams::default();
        let slope = 75f64.to_radians().tan();
        let line = Line2::from_point_direction(&Point2::new(0.0, 0.0), &Vector2::new(1.0, -slope)).unwrap();
        let face = 10.0 / slope;
        let profile: Vec<Point2<f64>> = (0..30)
            .map(|i| (i, 0.01 + 0.19 * i as f64))
            .filter(|&(i, s)| s >= face || [0, 2, 4].contains(&(i % 5)))
            .map(|(_, s)| Point2::new(s, if s < face { -slope * s } else { -22.0 }))
            .collect();
        let piece: Vec<Point2<f64>> = profile.iter().copied().filter(|p| p.x < face).collect();
        let table = profile.iter().find(|p| p.x >= face).unwrap();
        assert!(table.x - piece.last().unwrap().x < 0.2);
        let over_hole = flank_end(&line, &mut piece.iter().copied(), &piece, &params).unwrap();
        let over_table = flank_end(&line, &mut piece.iter().copied(), &profile, &params).unwrap();
        assert_eq!(over_table, over_hole);
    }
}
