//! JSON of plans in the hierarchy (seam →) layer → bead, the shape of a
//! WelDX multi-pass weld description. Lengths mm, areas mm², angles in
//! degrees (the field names say `_deg`), speeds mm/s.

use serde_json::{Value, json};

use crate::plan::{Bead, Layer, PassPlan};
use crate::seam::SeamPlan;
use crate::section::{JointSection, Side};
use crate::{IdealJoint, PassError, PassParams, plan_section};

/// The plans of a joint's sides, front first.
#[derive(Debug, Clone, PartialEq)]
pub struct JointPlan {
    /// Each side's section and plan, in weld order.
    pub sides: Vec<(JointSection, PassPlan)>,
}

impl JointPlan {
    /// Plans every side of an ideal joint.
    pub fn ideal(joint: &IdealJoint, params: &PassParams) -> Result<Self, PassError> {
        let sides = joint
            .sections()?
            .into_iter()
            .map(|s| plan_section(&s.section, params).map(|p| (s, p)))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self { sides })
    }

    /// A single-sided plan of a measured section.
    pub fn single(section: crate::CrossSection, plan: PassPlan) -> Self {
        Self {
            sides: vec![(
                JointSection {
                    side: Side::Front,
                    section,
                    origin_up_mm: 0.0,
                },
                plan,
            )],
        }
    }

    /// Beads over all sides.
    pub fn passes(&self) -> usize {
        self.sides.iter().map(|(_, p)| p.passes()).sum()
    }

    /// One JSON object: `groove_area_mm2` (remaining area to fill),
    /// `cap_area_mm2`, `planned_area_mm2`, `passes` (bead count),
    /// `nominal_bead_area_mm2` and `layers: [{layer, kind, side, bottom_mm,
    /// top_mm, beads: [{bead, order, area_mm2, width_mm, height_mm,
    /// target_mm: [across, up], work_angle_deg, travel_mm_s, polygon_mm}]}]`.
    /// Layers and orders run on over the sides; targets are in each side's
    /// own section frame (up towards its torch).
    ///
    /// ```
    /// use weldscan_passes::{IdealJoint, JointPlan, PassParams};
    /// let y = IdealJoint::V { thickness: 20.0, angle: 60f64.to_radians(), gap: 2.0, root_face: 1.5 };
    /// let j = JointPlan::ideal(&y, &PassParams::default())?.to_json();
    /// assert_eq!(j["layers"][0]["beads"][0]["order"], 1);
    /// assert!(j["planned_area_mm2"].as_f64().unwrap() > j["groove_area_mm2"].as_f64().unwrap());
    /// # Ok::<(), weldscan_passes::PassError>(())
    /// ```
    pub fn to_json(&self) -> Value {
        let sum = |f: fn(&PassPlan) -> f64| self.sides.iter().map(|(_, p)| f(p)).sum::<f64>();
        let mut layers = Vec::new();
        let (mut layer_offset, mut order_offset) = (0, 0);
        for (s, p) in &self.sides {
            for l in &p.layers {
                let mut v = layer_json(l, layer_offset, order_offset);
                v["side"] = json!(s.side.key());
                layers.push(v);
            }
            layer_offset += p.layers.len();
            order_offset += p.passes();
        }
        json!({
            "groove_area_mm2": sum(|p| p.groove_area_mm2),
            "cap_area_mm2": sum(|p| p.cap_area_mm2),
            "planned_area_mm2": sum(|p| p.planned_area_mm2),
            "nominal_bead_area_mm2": self.sides.first().map_or(0.0, |(_, p)| p.nominal_bead_area_mm2),
            "passes": self.passes(),
            "layers": layers,
        })
    }
}

fn layer_json(l: &Layer, layer_offset: usize, order_offset: usize) -> Value {
    json!({
        "layer": l.layer + layer_offset,
        "kind": l.kind.key(),
        "bottom_mm": l.bottom_mm,
        "top_mm": l.top_mm,
        "beads": l.beads.iter().map(|b| bead_json(b, order_offset)).collect::<Vec<_>>(),
    })
}

fn bead_json(b: &Bead, order_offset: usize) -> Value {
    let polygon: Vec<[f64; 2]> = b.polygon.contours().next().cloned().unwrap_or_default();
    json!({
        "bead": b.bead,
        "order": b.order + order_offset,
        "area_mm2": b.area_mm2,
        "width_mm": b.width_mm,
        "height_mm": b.height_mm,
        "target_mm": [b.target.x, b.target.y],
        "work_angle_deg": b.work_angle.to_degrees(),
        "travel_mm_s": b.travel_speed_mm_s,
        "polygon_mm": polygon,
    })
}

impl SeamPlan {
    /// One JSON object, seam → layer → bead → path: the reference
    /// section's figures as in [`JointPlan::to_json`], `seam: {sections,
    /// reference_snap, section_areas_mm2}`, and per bead a `path` of
    /// stations `{snap, area_mm2, target_mm: [x, y, z] (base frame),
    /// torch_axis: [x, y, z], work_angle_deg, travel_mm_s}`.
    pub fn to_json(&self) -> Value {
        let snaps: Vec<usize> = self
            .stations
            .first()
            .and_then(|l| l.first())
            .map(|b| b.iter().map(|s| s.snap).collect())
            .unwrap_or_default();
        let mut v = json!({
            "seam": {
                "sections": self.section_areas_mm2.len(),
                "snaps": snaps,
                "reference_snap": snaps.get(self.reference),
                "section_areas_mm2": self.section_areas_mm2,
            },
            "groove_area_mm2": self.plan.groove_area_mm2,
            "cap_area_mm2": self.plan.cap_area_mm2,
            "planned_area_mm2": self.plan.planned_area_mm2,
            "nominal_bead_area_mm2": self.plan.nominal_bead_area_mm2,
            "passes": self.plan.passes(),
        });
        let layers: Vec<Value> = self
            .plan
            .layers
            .iter()
            .zip(&self.stations)
            .map(|(l, st)| {
                let mut lj = layer_json(l, 0, 0);
                for (bj, path) in lj["beads"].as_array_mut().into_iter().flatten().zip(st) {
                    bj["path"] = path
                        .iter()
                        .map(|s| {
                            json!({
                                "snap": s.snap,
                                "area_mm2": s.area_mm2,
                                "target_mm": [s.target_base.x, s.target_base.y, s.target_base.z],
                                "torch_axis": [s.torch_axis_base.x, s.torch_axis_base.y, s.torch_axis_base.z],
                                "work_angle_deg": s.work_angle.to_degrees(),
                                "travel_mm_s": s.travel_speed_mm_s,
                            })
                        })
                        .collect();
                }
                lj
            })
            .collect();
        v["layers"] = json!(layers);
        v
    }
}
