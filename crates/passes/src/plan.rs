//! Layers and beads of one cross-section, root to cap.

use nalgebra::Point2;

use crate::polygon::{self, Axis, Cut, Region};
use crate::section::{CrossSection, FillRegions};
use crate::{LayerOrder, PassError, PassParams};

/// Most beads one plan may hold (region area over bead area).
pub const MAX_BEADS: usize = 10_000;

/// The role of a layer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LayerKind {
    /// The first layer, at the root.
    Root,
    /// Between root and cap.
    Fill,
    /// The last layer, up to the reinforcement.
    Cap,
}

impl LayerKind {
    /// `"root"`, `"fill"` or `"cap"`.
    pub fn key(&self) -> &'static str {
        match self {
            LayerKind::Root => "root",
            LayerKind::Fill => "fill",
            LayerKind::Cap => "cap",
        }
    }
}

/// One planned bead. Points in the section's `(across, up)` frame (mm).
#[derive(Debug, Clone, PartialEq)]
pub struct Bead {
    /// Position in its layer, 1 = leftmost.
    pub bead: usize,
    /// Weld order over the plan, 1 = first.
    pub order: usize,
    /// Its cross-section (empty when planned without polygons, along a seam).
    pub polygon: Region,
    /// Area (mm²).
    pub area_mm2: f64,
    /// Extent along across (mm).
    pub width_mm: f64,
    /// Extent along up (mm).
    pub height_mm: f64,
    /// Centroid (mm).
    pub centroid: Point2<f64>,
    /// Torch aim: the point of the surface it is laid on below its centroid (mm).
    pub target: Point2<f64>,
    /// Work angle (rad): the torch axis, from the target towards the torch,
    /// tilted from `up` towards `+across` by this angle.
    pub work_angle: f64,
    /// Travel speed (mm/s) that lays this area with the process, when the
    /// deposit is given by a process.
    pub travel_speed_mm_s: Option<f64>,
}

/// One layer: a horizontal slab of the region to fill.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    /// 1 = root.
    pub layer: usize,
    /// Its role.
    pub kind: LayerKind,
    /// Lower level (mm, along up).
    pub bottom_mm: f64,
    /// Upper level (mm); the cap layer's is the crown's top.
    pub top_mm: f64,
    /// Beads from left to right.
    pub beads: Vec<Bead>,
}

/// The plan of one cross-section.
#[derive(Debug, Clone, PartialEq)]
pub struct PassPlan {
    /// Area of the groove still to fill, below the edge chord (mm²).
    pub groove_area_mm2: f64,
    /// Area of the cap above it (mm²).
    pub cap_area_mm2: f64,
    /// Sum of the planned beads' areas (mm²).
    pub planned_area_mm2: f64,
    /// The process's (or given) bead area (mm²).
    pub nominal_bead_area_mm2: f64,
    /// Layers, root first.
    pub layers: Vec<Layer>,
    /// The regions planned in.
    pub regions: FillRegions,
}

impl PassPlan {
    /// Number of beads (passes).
    pub fn passes(&self) -> usize {
        self.layers.iter().map(|l| l.beads.len()).sum()
    }

    /// The beads in weld order.
    pub fn beads_in_order(&self) -> Vec<&Bead> {
        let mut b: Vec<&Bead> = self.layers.iter().flat_map(|l| &l.beads).collect();
        b.sort_by_key(|b| b.order);
        b
    }
}

/// The layer levels and bead counts of a plan (what a seam keeps along its
/// sections).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Layout {
    /// `levels[k]..levels[k + 1]` is layer k; the last level is the top.
    pub levels: Vec<f64>,
    /// Beads per layer.
    pub counts: Vec<usize>,
}

/// Plans the layers and beads that fill `section` up to the cap (see
/// [`PassParams`] for the bead model).
///
/// ```
/// use weldscan_passes::{IdealJoint, PassParams, plan_section};
/// let y = IdealJoint::V { thickness: 20.0, angle: 60f64.to_radians(), gap: 2.0, root_face: 1.5 };
/// let plan = plan_section(&y.sections()?[0].section, &PassParams::default())?;
/// let want = plan.groove_area_mm2 + plan.cap_area_mm2;
/// assert!((plan.planned_area_mm2 - want).abs() < 0.01 * want);
/// assert_eq!(plan.layers[0].beads.len(), 1); // the root pass
/// # Ok::<(), weldscan_passes::PassError>(())
/// ```
pub fn plan_section(section: &CrossSection, params: &PassParams) -> Result<PassPlan, PassError> {
    params.validate()?;
    let regions = section.regions(params.reinforcement_mm, params.cap_overhang_mm, params.crown_points)?;
    let layout = layout(&regions, params)?;
    let layers = layers_from_layout(&regions.fill, &layout, params, true);
    Ok(assemble(regions, layers, params))
}

pub(crate) fn assemble(regions: FillRegions, layers: Vec<Layer>, params: &PassParams) -> PassPlan {
    let groove = regions.groove.area();
    PassPlan {
        groove_area_mm2: groove,
        cap_area_mm2: regions.fill.area() - groove,
        planned_area_mm2: layers.iter().flat_map(|l| &l.beads).map(|b| b.area_mm2).sum(),
        nominal_bead_area_mm2: params.bead_area_mm2(),
        layers,
        regions,
    }
}

/// Chooses the layers. The cap layer holds as many nominal beads as the
/// cap width takes; below it, layers of equal beads whose count follows the
/// layer's mean width, the bead area (close to nominal) chosen among the
/// whole bead counts next to the fill area over the nominal bead area
/// (nearest first, a neighbour when it makes the last fill layer as full as
/// its width asks).
pub(crate) fn layout(regions: &FillRegions, params: &PassParams) -> Result<Layout, PassError> {
    let contours = regions.fill.cut_contours(&[]);
    let total = polygon::area_of(&contours);
    let a = params.bead_area_mm2();
    if total.is_nan() || total <= 1e-3 * a {
        return Err(PassError::NothingToFill { area_mm2: total });
    }
    if total / a > MAX_BEADS as f64 {
        return Err(PassError::BadParameter {
            name: "beads (area to fill / bead area)",
            value: total / a,
            range: "at most MAX_BEADS = 10000",
        });
    }
    let Some((lo, hi)) = polygon::bounds_of(contours.iter()) else {
        return Err(PassError::NothingToFill { area_mm2: total });
    };
    let cap_width = (regions.crown[regions.crown.len() - 1] - regions.crown[0]).norm();
    let n_cap = params.beads_for_width(cap_width);
    let fill = total - n_cap as f64 * a;
    if fill < params.cap_slack_beads * a {
        // One layer: the cap alone.
        let n = ((total / a).round() as usize).clamp(1, n_cap);
        return Ok(Layout {
            levels: vec![lo.y, hi.y],
            counts: vec![n],
        });
    }
    let y_cap = polygon::level_for_area(&contours, Axis::Up, fill);
    let n0 = ((fill / a).round() as usize).max(1);
    let mut best: Option<(f64, Layout)> = None;
    for n_fill in n0.saturating_sub(1).max(1)..=n0 + 1 {
        let bead = fill / n_fill as f64;
        let (mut levels, counts, fullness) = fill_layers(&contours, lo.y, y_cap, n_fill, bead, params);
        let score = (bead / a - 1.0).abs() + params.fullness_weight * (1.0 - fullness);
        levels.push(hi.y);
        let mut counts = counts;
        counts.push(n_cap);
        if best.as_ref().is_none_or(|(s, _)| score < *s) {
            best = Some((score, Layout { levels, counts }));
        }
    }
    best.map(|(_, l)| l).ok_or(PassError::NothingToFill { area_mm2: total })
}

/// Fill layers from `y0` up to `y_top` with `beads` beads of `bead` mm²:
/// the levels (from `y0`, ending at `y_top`), the counts, and how full the
/// last layer is (its count over what its width asks).
fn fill_layers(
    contours: &[Vec<[f64; 2]>],
    y0: f64,
    y_top: f64,
    beads: usize,
    bead: f64,
    params: &PassParams,
) -> (Vec<f64>, Vec<usize>, f64) {
    let (h_bead, _) = params.bead_size(bead);
    let below = |y: f64| polygon::area_below(contours, Axis::Up, y);
    let (mut levels, mut counts) = (vec![y0], Vec::new());
    let (mut left, mut fullness) = (beads, 1.0);
    while left > 0 {
        let y = levels[levels.len() - 1];
        let done = below(y);
        // Bead count from the mean width of a slab one bead high, then of
        // the slab that holds that many beads, until the count settles.
        let mut n = params.beads_for_width((below((y + h_bead).min(y_top)) - done) / h_bead.min(y_top - y).max(1e-9));
        for _ in 0..6 {
            let y1 = polygon::level_for_area(contours, Axis::Up, done + n as f64 * bead);
            let m = params.beads_for_width(n as f64 * bead / (y1 - y).max(1e-9));
            if m == n {
                break;
            }
            n = n.min(m);
        }
        let wanted = n;
        let n = n.min(left);
        left -= n;
        let y1 = if left == 0 {
            fullness = n as f64 / wanted as f64;
            y_top
        } else {
            polygon::level_for_area(contours, Axis::Up, done + n as f64 * bead)
        };
        levels.push(y1);
        counts.push(n);
    }
    // A last layer at most half as full as its width asks joins the one
    // below (one taller layer rather than a thin wide bead).
    if fullness <= 0.5 && counts.len() >= 2 {
        let r = counts.pop().unwrap_or(0);
        levels.pop();
        let k = counts.len() - 1;
        counts[k] += r;
        levels[k + 1] = y_top;
        fullness = 1.0 - fullness;
    }
    (levels, counts, fullness)
}

/// Splits each layer of `layout` into equal-area beads by vertical cuts,
/// with targets, work angles and (with `polygons`) their cross-sections.
pub(crate) fn layers_from_layout(fill: &Region, layout: &Layout, params: &PassParams, polygons: bool) -> Vec<Layer> {
    let n_layers = layout.counts.len();
    let mut layers = Vec::with_capacity(n_layers);
    let mut order = 0;
    let span = fill
        .bounds()
        .map(|(lo, hi)| (lo.x - 1.0, hi.x + 1.0))
        .unwrap_or((-1.0, 1.0));
    for (k, &n) in layout.counts.iter().enumerate() {
        let (y0, y1) = (layout.levels[k], layout.levels[k + 1]);
        let last = k + 1 == n_layers;
        let top = if last { f64::INFINITY } else { y1 };
        let mut cuts = vec![Cut {
            axis: Axis::Up,
            value: y0,
            below: false,
        }];
        if !last {
            cuts.push(Cut {
                axis: Axis::Up,
                value: y1,
                below: true,
            });
        }
        let slab = fill.cut_contours(&cuts);
        let slab_area = polygon::area_of(&slab);
        let mut xs = vec![span.0];
        xs.extend((1..n).map(|i| polygon::level_for_area(&slab, Axis::Across, slab_area * i as f64 / n as f64)));
        xs.push(span.1);
        let (wall_l, wall_r) = wall_angles(&slab, y0, y1);
        let mut beads: Vec<Bead> = (0..n)
            .map(|i| {
                let strip = [
                    Cut {
                        axis: Axis::Across,
                        value: xs[i],
                        below: false,
                    },
                    Cut {
                        axis: Axis::Across,
                        value: xs[i + 1],
                        below: true,
                    },
                ];
                let cell = polygon::cut_all(slab.iter(), &strip);
                let area = polygon::area_of(&cell);
                let centroid = polygon::centroid_of(cell.iter()).unwrap_or(Point2::new(0.5 * (xs[i] + xs[i + 1]), y0));
                let (lo, hi) = polygon::bounds_of(cell.iter()).unwrap_or((centroid, centroid));
                let floor = polygon::crossings(cell.iter(), Axis::Across, centroid.x).map_or(y0, |(l, _)| l);
                let angle = if n == 1 {
                    0.5 * (wall_r - wall_l)
                } else if i == 0 {
                    params.wall_tilt * (std::f64::consts::FRAC_PI_4 - 0.5 * wall_l)
                } else if i + 1 == n {
                    -params.wall_tilt * (std::f64::consts::FRAC_PI_4 - 0.5 * wall_r)
                } else {
                    0.0
                };
                let polygon = if polygons {
                    let y_top = if top.is_finite() { top } else { hi.y + 1.0 };
                    fill.intersection(&Region::rectangle(xs[i], xs[i + 1], y0, y_top))
                } else {
                    Region::default()
                };
                Bead {
                    bead: i + 1,
                    order: 0,
                    polygon,
                    area_mm2: area,
                    width_mm: hi.x - lo.x,
                    height_mm: hi.y - lo.y,
                    centroid,
                    target: Point2::new(centroid.x, floor),
                    work_angle: angle.clamp(-params.max_work_angle, params.max_work_angle),
                    travel_speed_mm_s: params.deposit.process().map(|p| p.travel_speed_for_area(area)),
                }
            })
            .collect();
        for i in weld_sequence(n, params.order) {
            order += 1;
            beads[i].order = order;
        }
        let kind = if last {
            LayerKind::Cap
        } else if k == 0 {
            LayerKind::Root
        } else {
            LayerKind::Fill
        };
        layers.push(Layer {
            layer: k + 1,
            kind,
            bottom_mm: y0,
            top_mm: if last {
                polygon::bounds_of(slab.iter()).map_or(y1, |(_, h)| h.y)
            } else {
                y1
            },
            beads,
        });
    }
    layers
}

/// The flanks' angles from `up` within a slab, positive leaning away from
/// the groove, from the slab's width at a quarter and three quarters of its
/// height.
fn wall_angles(slab: &[Vec<[f64; 2]>], y0: f64, y1: f64) -> (f64, f64) {
    let top = polygon::bounds_of(slab.iter()).map_or(y1, |(_, h)| h.y.min(y1));
    let (ya, yb) = (y0 + 0.25 * (top - y0), y0 + 0.75 * (top - y0));
    match (
        polygon::crossings(slab.iter(), Axis::Up, ya),
        polygon::crossings(slab.iter(), Axis::Up, yb),
    ) {
        (Some((la, ra)), Some((lb, rb))) if yb > ya => ((la - lb).atan2(yb - ya), (rb - ra).atan2(yb - ya)),
        _ => (0.0, 0.0),
    }
}

/// Indices of a layer's beads in weld order.
fn weld_sequence(n: usize, order: LayerOrder) -> Vec<usize> {
    match order {
        LayerOrder::LeftToRight => (0..n).collect(),
        LayerOrder::SidesToCentre => {
            let (mut l, mut r) = (0usize, n);
            let mut out = Vec::with_capacity(n);
            while l < r {
                out.push(l);
                l += 1;
                if l < r {
                    r -= 1;
                    out.push(r);
                }
            }
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sides_to_centre() {
        assert_eq!(weld_sequence(5, LayerOrder::SidesToCentre), vec![0, 4, 1, 3, 2]);
        assert_eq!(weld_sequence(2, LayerOrder::SidesToCentre), vec![0, 1]);
        assert_eq!(weld_sequence(3, LayerOrder::LeftToRight), vec![0, 1, 2]);
    }
}
