//! A square butt (I): a gap between two plate tops, no flanks.

use nalgebra::{Point2, Vector2};
use weldscan_geometry::{Line2, median};

use super::lines::{Project, half_step_beyond, sample_spacing};
use super::measurement::ParameterValues;
use super::pairing::{edge_flanks, tops};
use super::rounded::{Around, around, floor_between};
use super::thickness::Supports;
use super::{GrooveMeasurement, GrooveParams, JointClass, Segment, ThicknessUnseen};

/// The end of a plate top's samples at `edge` (its piece's end, half a
/// spacing beyond its last sample), towards `other` (the other top's
/// edge): the samples beyond `edge` within the line threshold of `top`,
/// each within `max_gap_mm` of the previous, the last one moved on by half
/// their spacing (`spacing`, the piece's, when one lies beyond); `edge`
/// when there are none.
fn top_end(
    points: &[Point2<f64>],
    top: &Line2,
    edge: Point2<f64>,
    other: Point2<f64>,
    spacing: Option<f64>,
    params: &GrooveParams,
) -> Point2<f64> {
    let side = (other.x - edge.x).signum();
    let mut beyond: Vec<Point2<f64>> = points
        .iter()
        .copied()
        .filter(|p| (p.x - edge.x) * side > 0.0 && (p.x - other.x) * side < 0.0)
        .filter(|p| top.signed_distance(p).abs() <= params.line_threshold_mm)
        .collect();
    beyond.sort_by(|a, b| ((a.x - edge.x) * side).total_cmp(&((b.x - edge.x) * side)));
    let mut run = vec![edge];
    for p in beyond {
        if (p.x - run[run.len() - 1].x).abs() > params.max_gap_mm {
            break;
        }
        run.push(p);
    }
    if run.len() < 2 {
        return edge;
    }
    let last = run[run.len() - 1];
    // The spacing of the samples beyond the edge; of the piece's own
    // samples when one lies beyond (the end moves on by half a spacing
    // either way, past the last sample).
    let step = sample_spacing(&run[1..]).or(spacing);
    top.project(&half_step_beyond(last, Vector2::new(side, 0.0), step))
}

/// How far below the plate tops a square butt's gap must show what it
/// shows ([`square_butt`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum GapContents {
    /// Lower than the left top by more than `top_band_mm` (a support, a
    /// fill well down): tried first, so that the samples of a wall near
    /// the tops (a bevel's flank too short to be a piece) are left to the
    /// flank search.
    BelowTopBand,
    /// Lower than the lower top by more than twice `line_threshold_mm` (a
    /// bead whose meniscus climbs the faces or whose crown bulges within
    /// `top_band_mm` of the tops): tried last, when no reading with flanks
    /// holds.
    BelowTops,
}

/// A square butt (I) between the tops `(l, r)` with no flank between
/// them ([`edge_flanks`]; flat pieces, a floor, or nothing): the gap between their edges, wider
/// than `min_root_gap_mm` and at most `max_root_gap_mm`, with nothing
/// between the edges higher than `contents` allows. Its depth
/// is the floor seen through the gap
/// (the support under the plates) or the thickness to the support beside
/// them; neither seen (the gap a hole, nothing beside): depth and area
/// unknown. `flat` and `reference` are the pieces' flatness and their flat
/// slope, as [`tops`] gives them; `supports` as for [`rounded_groove`].
pub(super) fn square_butt(
    points: &[Point2<f64>],
    segments: &[Segment],
    (flat, reference): (&[bool], f64),
    (l, r): (usize, usize),
    supports: Supports,
    contents: GapContents,
    params: &GrooveParams,
) -> Option<GrooveMeasurement> {
    // Inclined pieces inside the gap (a crowned bead's sides) are gap
    // contents; a flank from a top's edge is no square face.
    if edge_flanks(segments, flat, (l, r), reference, params) != (None, None) {
        return None;
    }
    let a = around(segments, l, r, supports, params);
    // The tops' own samples the pieces left out at the edges (a few points
    // off a piece's fit) belong to them.
    let a = Around {
        el: top_end(
            points,
            &a.top_l,
            a.el,
            a.er,
            sample_spacing(&segments[l].points),
            params,
        ),
        er: top_end(
            points,
            &a.top_r,
            a.er,
            a.el,
            sample_spacing(&segments[r].points),
            params,
        ),
        ..a
    };
    let top_l = a.top_l;
    let gap = (a.er - a.el).dot(&top_l.direction());
    if gap < params.min_root_gap_mm || gap > params.max_root_gap_mm {
        return None;
    }
    // Nothing between the edges as high as `contents` allows.
    let height = |top: &Line2, p: &Point2<f64>| top.signed_distance(p) * top.normal.y.signum();
    let too_high = |p: &Point2<f64>| match contents {
        GapContents::BelowTopBand => height(&a.top_l, p) > -params.top_band_mm,
        GapContents::BelowTops => height(&a.top_l, p).max(height(&a.top_r, p)) > -2.0 * params.line_threshold_mm,
    };
    if points.iter().any(|p| p.x > a.el.x && p.x < a.er.x && too_high(p)) {
        return None;
    }
    let floor = floor_between(points, a.el, a.er, &top_l, params);
    let centre = nalgebra::center(&a.el, &a.er);
    // The floor seen through the gap is the plates' underside; else the
    // support beside them, where they rest on it (their faces are not
    // seen: nothing lower than the edges is known).
    // Depths below the left top (the edges' midpoint lies half the hi-lo
    // off it).
    let floor_depth = floor.map(|f| top_l.signed_distance(&f.project(&centre)).abs());
    // A support beside the plates farther below that floor than
    // `max_unseen_root_mm` is what they rest on (bars over the table):
    // what shows in the gap is then no underside (a fill, a tack).
    let (thickness, thickness_unseen) = match floor_depth {
        Some(f) => match a.thickness(f, None, params) {
            (None, Some(ThicknessUnseen::NoSupportInView)) => (Some(f), None),
            seen => seen,
        },
        None => a.thickness(0.0, None, params),
    };
    let seen = floor_depth.or(thickness);
    let depth = seen.unwrap_or(0.0);
    Some(GrooveMeasurement {
        class: JointClass::SquareButt,
        left_edge: a.el,
        right_edge: a.er,
        root: top_l.project(&centre) - a.up * depth,
        top_width: (a.er - a.el).dot(&top_l.direction()).abs(),
        depth,
        left_bevel: 0.0,
        right_bevel: 0.0,
        included_angle: 0.0,
        root_gap: gap,
        root_face: None,
        bottom_radius: None,
        misalignment: a.misalignment,
        // Between the square faces: the left one `depth` high, the right
        // one higher by the hi-lo.
        area: gap * (depth + 0.5 * a.misalignment),
        thickness,
        thickness_unseen,
        fill: None,
        centre,
        standard_errors: ParameterValues::default(),
        depth_seen: seen.is_some(),
        walls_seen: true,
        root_seen: true,
        class_undecided: None,
        segments: segments.to_vec(),
    })
}

/// Whether the samples either side of a hole in a plate top, each fitted
/// with a line, lie apart by more than `line_threshold_mm` at the hole's
/// middle: two plates' tops, one higher than the other (the hi-lo), not
/// one top with a dropout (a dropout leaves one surface either side).
fn stepped(before: &[Point2<f64>], after: &[Point2<f64>], params: &GrooveParams) -> bool {
    let (Some(a), Some(b)) = (before.last(), after.first()) else {
        return false;
    };
    let (Ok(l), Ok(r)) = (
        Segment::from_points(before.to_vec()),
        Segment::from_points(after.to_vec()),
    ) else {
        return false;
    };
    let mid = nalgebra::center(a, b);
    l.line.signed_distance(&r.line.project(&mid)).abs() > params.line_threshold_mm
}

/// The pieces with each plate top split at a hole in its samples wider
/// than `min_root_gap_mm` through which a floor is seen (two samples or
/// more lower than the top by more than `top_band_mm`, within
/// `line_threshold_mm` of their median or half the hole's width, whichever
/// is larger; samples in the hole at the top's level are ignored; a narrow square
/// butt's gap with the floor under it: a piece bridges holes up to
/// `max_gap_mm`, and two plates meeting level make one piece), or that
/// holds no sample with the top's samples either side apart by more than
/// `line_threshold_mm` ([`stepped`]: a narrow gap over a hole between
/// plates with hi-lo); each part keeps at least `min_segment_points`.
/// `None` when no top splits.
pub(super) fn split_tops_at_gaps(
    points: &[Point2<f64>],
    segments: &[Segment],
    params: &GrooveParams,
) -> Option<Vec<Segment>> {
    let (_, top_list, _) = tops(segments, params).ok()?;
    let mut out = Vec::with_capacity(segments.len() + 1);
    let mut split = false;
    for (k, sg) in segments.iter().enumerate() {
        let level = |p: &Point2<f64>| sg.line.signed_distance(p) * sg.line.normal.y.signum();
        let at = top_list.contains(&k).then(|| {
            let n = params.min_segment_points;
            (n.max(1)..sg.points.len().saturating_sub(n - 1)).find(|&i| {
                let (a, b) = (sg.points[i - 1], sg.points[i]);
                if b.x - a.x <= params.min_root_gap_mm {
                    return false;
                }
                // A floor: the samples in the hole below the top band (those
                // above are the tops' own that the piece left out, over a
                // hi-lo), two or more, all within the line threshold of
                // their median or, for a surface sloping up to 45° across
                // the hole (a bead's meniscus or crown), within half the
                // hole's width.
                let mut below: Vec<f64> = points
                    .iter()
                    .filter(|p| p.x > a.x && p.x < b.x)
                    .map(level)
                    .filter(|h| *h < -params.top_band_mm)
                    .collect();
                let Some(floor) = (below.len() >= 2).then(|| median(&mut below)).flatten() else {
                    return below.is_empty() && stepped(&sg.points[..i], &sg.points[i..], params);
                };
                let spread = params.line_threshold_mm.max(0.5 * (b.x - a.x));
                below.iter().all(|h| (h - floor).abs() <= spread)
            })
        });
        match at.flatten() {
            Some(i) => {
                out.push(Segment::from_points(sg.points[..i].to_vec()).ok()?);
                out.push(Segment::from_points(sg.points[i..].to_vec()).ok()?);
                split = true;
            }
            None => out.push(sg.clone()),
        }
    }
    split.then_some(out)
}

#[cfg(test)]
mod tests {
    use crate::profile::template::testing::sampled;
    use crate::{GrooveParameter, GrooveParams, JointClass, measure_profile};

    #[test]
    fn a_square_butt_gap_over_a_floor_is_measured() {
        // Tops at h = 0 apart by 3 mm, the support seen 8 mm below in the gap.
        let pts = sampled(|s| Some(if s.abs() < 1.5 { -8.0 } else { 0.0 }));
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::SquareButt);
        assert!((m.root_gap - 3.0).abs() < 1e-9, "gap {}", m.root_gap);
        assert!((m.depth - 8.0).abs() < 1e-9 && (m.thickness.unwrap() - 8.0).abs() < 1e-9);
        assert!((m.area - 24.0).abs() < 1e-6);
    }

    #[test]
    fn a_square_butt_with_a_bead_just_below_the_tops_is_measured() {
        // Tops at h = 0 and 0.5 (two pieces) apart by 1.5 mm, sampled every
        // 0.2 mm (the gap's seven samples make no piece), a bead's crown
        // 2.7 mm down in the gap, falling to 3 mm at the faces: within
        // `top_band_mm` of the tops, lower than them by more than twice the
        // line threshold.
        let pts: Vec<nalgebra::Point2<f64>> = (0..300)
            .map(|i| -29.9 + 0.2 * i as f64)
            .map(|s: f64| {
                let h = if s.abs() < 0.75 {
                    -3.0 + 0.3 * (1.0 - (s / 0.75).powi(2))
                } else if s > 0.0 {
                    0.5
                } else {
                    0.0
                };
                nalgebra::Point2::new(s, h)
            })
            .collect();
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::SquareButt);
        // Each edge is known to a sample spacing (half a step past the
        // last top sample): 1.6 here.
        assert!((m.root_gap - 1.5).abs() <= 0.2 + 1e-9, "gap {}", m.root_gap);
    }

    #[test]
    fn a_square_butt_with_hi_lo_has_its_depth_below_the_left_top() {
        // The right top 1.2 mm above the left one, the floor 8 mm below the
        // left top in the 3 mm gap: depth 8 (not from the edges' midpoint),
        // area between the faces 3 × (8 + 1.2 / 2).
        let pts = sampled(|s| {
            Some(if s.abs() < 1.5 {
                -8.0
            } else if s > 0.0 {
                1.2
            } else {
                0.0
            })
        });
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::SquareButt);
        assert!((m.misalignment - 1.2).abs() < 1e-9, "hi-lo {}", m.misalignment);
        assert!((m.depth - 8.0).abs() < 1e-9, "depth {}", m.depth);
        assert!((m.area - 3.0 * 8.6).abs() < 1e-6, "area {}", m.area);
    }

    #[test]
    fn a_square_butt_over_a_hole_has_no_depth() {
        let pts = sampled(|s| (s.abs() >= 1.0).then_some(0.0));
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::SquareButt);
        assert!((m.root_gap - 2.0).abs() < 1e-9);
        assert_eq!(m.value(GrooveParameter::Depth), None);
        assert_eq!(m.value(GrooveParameter::Area), None);
        assert_eq!(m.thickness, None);
    }

    /// Plates 0.35 mm apart in height (hi-lo) over a 1.2 mm gap that
    /// shows nothing (a hole, nothing beside the plates): one piece
    /// bridges the gap (its line passes within `line_threshold_mm` of both
    /// tops), and no floor is seen through it. The tops either side step
    /// across the hole, which a dropout in one top does not: a square butt
    /// of gap 1.2 (before: no groove; groove sweep seed 500 snap 0). The
    /// same hole in one level top is a dropout still.
    #[test]
    fn plates_stepping_across_a_narrow_hole_are_a_square_butt() {
        let pts = sampled(|s| match s {
            s if s.abs() < 0.6 => None,
            s if s < 0.0 => Some(0.0),
            _ => Some(0.35),
        });
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::SquareButt);
        assert!((m.root_gap - 1.2).abs() < 0.06, "gap {}", m.root_gap);
        assert!((m.misalignment - 0.35).abs() < 0.01, "hi-lo {}", m.misalignment);
        let level = sampled(|s| (s.abs() >= 0.6).then_some(0.0));
        assert!(measure_profile(&level, &GrooveParams::default()).is_err());
        // A dropout off the crown of a pipe's top (radius 100 mm) is one
        // surface too (a top piece is a line: the crown is several).
        let pipe = sampled(|s| ((s - 15.0).abs() >= 0.6).then(|| (100f64.powi(2) - s * s).sqrt() - 100.0));
        assert!(measure_profile(&pipe, &GrooveParams::default()).is_err());
    }

    #[test]
    fn level_plates_over_a_narrow_gap_are_a_square_butt() {
        // Tops at h = 0 on both sides of a 1 mm gap (narrower than
        // `max_gap_mm`: one piece bridges it), the support 8 mm below
        // seen through it.
        let pts = sampled(|s| Some(if s.abs() < 0.5 { -8.0 } else { 0.0 }));
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::SquareButt);
        assert!((m.root_gap - 1.0).abs() < 1e-9, "gap {}", m.root_gap);
        assert!((m.depth - 8.0).abs() < 1e-9, "depth {}", m.depth);
    }

    /// The sweep rig's column spacing on the plate tops (mm).
    const SPACING: f64 = 0.185;
    /// Offsets of the sample grid tried, evenly across one spacing.
    const PHASES: usize = 40;

    /// `h(s)` sampled every [`SPACING`] over ±40 mm, the grid shifted by
    /// `k / PHASES` of a spacing, measured.
    fn at_phase(k: usize, h: impl Fn(f64) -> Option<f64>) -> crate::GrooveMeasurement {
        let phase = SPACING * k as f64 / PHASES as f64;
        let pts: Vec<nalgebra::Point2<f64>> = (0..430)
            .map(|i| -40.0 + phase + SPACING * i as f64)
            .filter_map(|s| h(s).map(|v| nalgebra::Point2::new(s, v)))
            .collect();
        measure_profile(&pts, &GrooveParams::default()).unwrap()
    }

    /// The mean of each column of `errors` (one row per phase) within
    /// `SPACING / 50`: a bias of a sample spacing (the last sample taken
    /// for the edge) gives half a spacing.
    fn assert_unbiased(errors: &[[f64; 3]], what: [&str; 3], at: &str) {
        for (j, name) in what.iter().enumerate() {
            let mean = errors.iter().map(|e| e[j]).sum::<f64>() / errors.len() as f64;
            assert!(mean.abs() <= SPACING / 50.0, "{at}: mean {name} error {mean}");
        }
    }

    #[test]
    fn square_butt_edges_are_unbiased_over_the_sample_phase() {
        // Column rays are point samples parallel to the square faces: each
        // edge lies somewhere between its top's last sample and the next
        // column, unseen. Half a spacing beyond the last sample is the
        // unbiased estimate: each edge within half a spacing of the truth,
        // the gap within a spacing (the two edges' errors add), the mean
        // signed error of each over the grid's phase near zero. Gaps 1–3.2
        // mm with hi-lo either way, over a floor and a hole.
        let d = SPACING;
        for g in [1.0, 1.53, 2.2, 3.23] {
            for (hilo, floor) in [(0.0, Some(-8.0)), (1.4, Some(-8.0)), (-1.4, None), (1.4, None)] {
                let (l, r) = (0.13 - 0.5 * g, 0.13 + 0.5 * g);
                let at = format!("gap {g} hi-lo {hilo} floor {floor:?}");
                let errors: Vec<[f64; 3]> = (0..PHASES)
                    .map(|k| {
                        let m = at_phase(k, |s| {
                            if s < l {
                                Some(0.0)
                            } else if s > r {
                                Some(hilo)
                            } else {
                                floor
                            }
                        });
                        assert_eq!(m.class, JointClass::SquareButt, "{at}");
                        let e = [m.root_gap - g, m.left_edge.x - l, m.right_edge.x - r];
                        assert!(
                            e[1].abs() <= 0.5 * d + 1e-9 && e[2].abs() <= 0.5 * d + 1e-9,
                            "{at} {k}: edges {e:?}"
                        );
                        assert!(e[0].abs() < d, "{at} {k}: gap error {}", e[0]);
                        e
                    })
                    .collect();
                assert_unbiased(&errors, ["gap", "left edge", "right edge"], &at);
            }
        }
    }

    #[test]
    fn a_single_bevels_square_face_edge_is_unbiased_over_the_sample_phase() {
        // A 45° bevel on the left plate (root face `c`, gap `b`), the right
        // plate's square face unseen: the top width (its square side's edge
        // half a spacing past the last sample) within half a spacing, the
        // gap (between two unseen vertical faces) within a spacing, both
        // unbiased over the grid's phase.
        let d = SPACING;
        for (t, c, b, hilo, floor) in [
            (12.0, 1.5, 2.0, 0.0, Some(-12.0)),
            (12.0, 0.0, 1.0, 1.2, None),
            (20.0, 2.0, 3.0, -1.0, Some(-20.0)),
        ] {
            let a = -4.93;
            let (foot, r) = (a + t - c, a + t - c + b);
            let at = format!("t {t} c {c} b {b} hi-lo {hilo} floor {floor:?}");
            let errors: Vec<[f64; 3]> = (0..PHASES)
                .map(|k| {
                    let m = at_phase(k, |s| {
                        if s < a {
                            Some(0.0)
                        } else if s < foot {
                            Some(a - s)
                        } else if s < r {
                            floor
                        } else {
                            Some(hilo)
                        }
                    });
                    assert_eq!(m.class, JointClass::SingleBevel, "{at}");
                    let e = [m.top_width - (r - a), m.root_gap - b, m.right_edge.x - r];
                    assert!(e[0].abs() <= 0.5 * d + 1e-6, "{at} {k}: top width error {}", e[0]);
                    assert!(e[1].abs() < d, "{at} {k}: gap error {}", e[1]);
                    e
                })
                .collect();
            assert_unbiased(&errors, ["top width", "gap", "right edge"], &at);
        }
    }

    #[test]
    fn a_fill_in_the_gap_of_plates_on_bars_is_no_thickness() {
        // A 3 mm gap with a surface 4 mm down in it, the support beside
        // the plates (beyond ±30 mm) 50 mm below their tops: the plates do
        // not rest on what shows in the gap.
        let pts = sampled(|s| {
            Some(if s.abs() > 30.0 {
                -50.0
            } else if s.abs() < 1.5 {
                -4.0
            } else {
                0.0
            })
        });
        let m = measure_profile(&pts, &GrooveParams::default()).unwrap();
        assert_eq!(m.class, JointClass::SquareButt);
        assert_eq!(m.thickness, None);
        assert!(matches!(
            m.thickness_unseen,
            Some(crate::ThicknessUnseen::SupportBelowGroove { .. })
        ));
    }
}
