//! A groove partly outside the view: which of its parts the profile does
//! not show.

use super::lines::mean_height;
use super::{GrooveParams, Segment};
use crate::{MissingParts, NoGrooveReason};

/// What is missing when no flank pair lies between two plate tops
/// ([`NoGrooveReason::NoFlankBetweenTops`]): sloping pieces beyond the
/// outermost plate top with no top after them mean the groove goes on
/// past the profile's end (or a dropout, or a flank in shadow) on that
/// side. Left of the first top: the left top is missing, each flank not
/// among those pieces (falling: left, rising: right) and the root unless
/// both are; right of the last top likewise.
/// `None` when the pieces show no such groove (a flat or unrelated
/// profile).
pub(super) fn missing_parts(segments: &[Segment], params: &GrooveParams) -> Option<NoGrooveReason> {
    let longest = segments
        .iter()
        .max_by(|a, b| (a.s_range().1 - a.s_range().0).total_cmp(&(b.s_range().1 - b.s_range().0)))?;
    let reference = longest.slope();
    let flat: Vec<bool> = segments
        .iter()
        .map(|s| (s.slope() - reference).abs() < params.flat_angle)
        .collect();
    let level = segments
        .iter()
        .zip(&flat)
        .filter(|(_, f)| **f)
        .map(|(s, _)| mean_height(s))
        .fold(f64::NEG_INFINITY, f64::max);
    let top: Vec<bool> = segments
        .iter()
        .zip(&flat)
        .map(|(s, f)| *f && mean_height(s) > level - params.top_band_mm)
        .collect();
    // Falling (towards growing s) and rising sloping pieces among `range`.
    let slopes = |range: std::ops::Range<usize>| {
        let inclined: Vec<f64> = range
            .filter(|&k| !flat[k])
            .map(|k| segments[k].slope() - reference)
            .collect();
        (inclined.iter().any(|&a| a < 0.0), inclined.iter().any(|&a| a > 0.0))
    };
    // The longest piece is flat by definition, so some piece is a top.
    let first = top.iter().position(|t| *t)?;
    let last = top.iter().rposition(|t| *t)?;
    let mut missing = MissingParts::default();
    let (fall_l, rise_l) = slopes(0..first);
    if fall_l || rise_l {
        // Part of a groove left of the first top: the left top is out of
        // view, and whichever flank is not among the pieces.
        missing.left_top = true;
        missing.left_flank = !fall_l;
        missing.right_flank = !rise_l;
        missing.root = !(fall_l && rise_l);
    }
    let (fall_r, rise_r) = slopes(last + 1..segments.len());
    if fall_r || rise_r {
        missing.right_top = true;
        missing.left_flank |= !fall_r;
        missing.right_flank |= !rise_r;
        missing.root |= !(fall_r && rise_r);
    }
    (!missing.is_empty()).then_some(NoGrooveReason::OutsideView { missing })
}
