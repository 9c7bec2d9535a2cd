//! Flank pairing: plate tops with sloping flanks between them, and where
//! each flank ends.

use nalgebra::{Point2, Vector2};
use weldscan_geometry::{Line2, median};

use super::lines::{half_step_beyond, mean_height};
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

/// Finds the plate tops (the flat pieces within `top_band_mm` of the
/// highest flat level) with sloping flanks between them; the widest such
/// opening.
/// The pieces' flat flags (within `flat_angle` of the longest piece:
/// tops, table, floor) and the plate tops among them (flat pieces within
/// `top_band_mm` of the highest flat level), in `s` order.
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
    let tops = (0..segments.len())
        .filter(|&i| flat[i] && mean_height(&segments[i]) > top_floor)
        .collect();
    Ok((flat, tops, reference))
}

/// Finds the plate tops ([`tops`]) with sloping flanks between them; the
/// widest such opening.
pub(super) fn flank_pair(segments: &[Segment], params: &GrooveParams) -> Result<Pair, GrooveError> {
    let no = GrooveError::no;
    let (flat, top_list, reference) = tops(segments, params)?;
    let is_top = |i: usize| top_list.contains(&i);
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
    let (l, fl, fr, r) = best.ok_or_else(|| no(NoGrooveReason::NoFlankBetweenTops))?;
    if let (Some(a), Some(b)) = (fl, fr) {
        let (sl, sr) = (segments[a].slope() - reference, segments[b].slope() - reference);
        if sl * sr >= 0.0 {
            return Err(no(NoGrooveReason::FlanksSlopeSameWay));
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
pub(super) fn flank_end(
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
