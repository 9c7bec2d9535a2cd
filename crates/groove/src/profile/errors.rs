//! First-order standard errors from the line fits.

use nalgebra::{Point2, Vector2};
use weldscan_geometry::Line2;

use super::Segment;
use super::derive::{Derived, Lines, derive};
use super::lines::perturbed;
use super::measurement::ParameterValues;
use crate::GrooveParameter;

/// The parameters whose errors propagate from the key lines (all but a
/// U's radius, which comes from the circle fit).
pub(super) const PROPAGATED: [GrooveParameter; 10] = [
    GrooveParameter::Thickness,
    GrooveParameter::TopWidth,
    GrooveParameter::Depth,
    GrooveParameter::LeftBevel,
    GrooveParameter::RightBevel,
    GrooveParameter::IncludedAngle,
    GrooveParameter::RootGap,
    GrooveParameter::RootFace,
    GrooveParameter::Area,
    GrooveParameter::Misalignment,
];

/// The [`PROPAGATED`] parameters of `d` (internal units; absent ones 0).
pub(super) fn propagated_values(d: &Derived) -> [f64; PROPAGATED.len()] {
    PROPAGATED.map(|p| match p {
        GrooveParameter::Thickness => d.thickness.unwrap_or(0.0),
        GrooveParameter::TopWidth => d.top_width,
        GrooveParameter::Depth => d.depth,
        GrooveParameter::LeftBevel => d.left_bevel,
        GrooveParameter::RightBevel => d.right_bevel,
        GrooveParameter::IncludedAngle => d.included,
        GrooveParameter::RootGap => d.root_gap,
        GrooveParameter::RootFace => d.root_face.unwrap_or(0.0),
        GrooveParameter::Area => d.area,
        GrooveParameter::Misalignment => d.misalignment,
        GrooveParameter::BottomRadius => 0.0,
    })
}

/// First-order standard errors of the groove's parameters from each key
/// line's angle and offset errors (`key`: left top, left flank, right
/// flank, right top as fitted; a virtual square face has none).
pub(super) fn propagated_errors(lines: &Lines, key: &[Option<Segment>; 4], d: &Derived) -> ParameterValues {
    let fitted: Vec<(usize, &Segment)> = key
        .iter()
        .enumerate()
        .filter_map(|(k, s)| Some((k, s.as_ref()?)))
        .collect();
    let four = [lines.top_l, lines.flank_l, lines.flank_r, lines.top_r];
    let se = line_error_propagation(&fitted, four, &propagated_values(d), |l| {
        derive(&Lines {
            top_l: l[0],
            flank_l: l[1],
            flank_r: l[2],
            top_r: l[3],
            ..*lines
        })
        .map(|d| propagated_values(&d))
    });
    let mut out = ParameterValues::default();
    for (p, e) in PROPAGATED.into_iter().zip(se) {
        out.set(p, Some(e));
    }
    out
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
