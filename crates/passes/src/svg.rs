//! SVG drawing of a plan: the plates, every bead numbered in weld order,
//! axes in mm.

use std::fmt::Write;

use nalgebra::Point2;

use crate::json::JointPlan;
use crate::polygon::Region;
use crate::seam::SeamPlan;

/// Drawing scale and margins.
const PX_PER_MM: f64 = 12.0;
const MARGIN_PX: f64 = 50.0;
/// Fill colours of successive layers.
const LAYER_FILLS: [&str; 4] = ["#f6c177", "#eb9f6e", "#f2d49b", "#e8a87c"];

impl JointPlan {
    /// An SVG of the joint in its frame (mm; front up): plates grey, beads
    /// coloured by layer with their weld order, torch targets as dots, axes
    /// with ticks every 5 mm.
    ///
    /// ```
    /// use weldscan_passes::{IdealJoint, JointPlan, PassParams};
    /// let y = IdealJoint::V { thickness: 20.0, angle: 60f64.to_radians(), gap: 2.0, root_face: 1.5 };
    /// let svg = JointPlan::ideal(&y, &PassParams::default())?.to_svg("Y groove");
    /// assert!(svg.starts_with("<svg") && svg.contains(">1</text>"));
    /// # Ok::<(), weldscan_passes::PassError>(())
    /// ```
    pub fn to_svg(&self, title: &str) -> String {
        // Everything in the joint frame.
        let mut beads: Vec<(usize, usize, Region, Point2<f64>)> = Vec::new();
        let mut airs = Vec::new();
        let (mut layer_base, mut order_base) = (0, 0);
        for (s, p) in &self.sides {
            let map = |q: Point2<f64>| s.joint_from_section(&q);
            for l in &p.layers {
                for b in &l.beads {
                    beads.push((
                        l.layer + layer_base,
                        b.order + order_base,
                        b.polygon.mapped(map),
                        map(b.target),
                    ));
                }
            }
            airs.push(p.regions.air.mapped(map));
            layer_base += p.layers.len();
            order_base += p.passes();
        }
        let mut lo = Point2::new(f64::MAX, f64::MAX);
        let mut hi = Point2::new(f64::MIN, f64::MIN);
        for (_, _, r, _) in &beads {
            if let Some((a, b)) = r.bounds() {
                lo = lo.inf(&a);
                hi = hi.sup(&b);
            }
        }
        if lo.x > hi.x {
            lo = Point2::new(-10.0, 0.0);
            hi = Point2::new(10.0, 10.0);
        }
        // Plates: a band around the beads minus every side's air.
        let pad = 8.0;
        let plate_lo = Point2::new(lo.x - pad, self.plate_bottom().min(lo.y) - 1.0);
        let mut plates = Region::rectangle(plate_lo.x, hi.x + pad, plate_lo.y, hi.y);
        for a in &airs {
            plates = plates.difference(a);
        }
        let (x0, x1, y0, y1) = (plate_lo.x, hi.x + pad, plate_lo.y, hi.y + 2.0);
        let w = (x1 - x0) * PX_PER_MM + 2.0 * MARGIN_PX;
        let h = (y1 - y0) * PX_PER_MM + 2.0 * MARGIN_PX;
        let px = |p: [f64; 2]| ((p[0] - x0) * PX_PER_MM + MARGIN_PX, (y1 - p[1]) * PX_PER_MM + MARGIN_PX);
        let path = |r: &Region| {
            let mut d = String::new();
            for c in r.contours() {
                for (i, p) in c.iter().enumerate() {
                    let (x, y) = px(*p);
                    let _ = write!(d, "{}{x:.1},{y:.1} ", if i == 0 { "M" } else { "L" });
                }
                d.push_str("Z ");
            }
            d
        };
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif">"#
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(
            s,
            r##"<text x="{MARGIN_PX}" y="24" font-size="16">{}</text>"##,
            escape(title)
        );
        let _ = writeln!(
            s,
            r##"<path d="{}" fill="#c8ccd2" stroke="#555" stroke-width="1" fill-rule="nonzero"/>"##,
            path(&plates)
        );
        for (layer, order, r, target) in &beads {
            let fill = LAYER_FILLS[(layer - 1) % LAYER_FILLS.len()];
            let _ = writeln!(
                s,
                r##"<path d="{}" fill="{fill}" stroke="#7a3b10" stroke-width="1"/>"##,
                path(r)
            );
            if let Some(c) = r.centroid() {
                let (x, y) = px([c.x, c.y]);
                let _ = writeln!(
                    s,
                    r#"<text x="{x:.1}" y="{:.1}" font-size="12" text-anchor="middle">{order}</text>"#,
                    y + 4.0
                );
            }
            let (tx, ty) = px([target.x, target.y]);
            let _ = writeln!(s, r##"<circle cx="{tx:.1}" cy="{ty:.1}" r="2" fill="#1f4e79"/>"##);
        }
        // Axes: across along the bottom, up along the left, ticks every 5 mm.
        let (ax0, ay0) = px([x0, y0]);
        let (ax1, ay1) = px([x1, y1]);
        let _ = writeln!(
            s,
            r##"<path d="M{ax0:.1},{ay0:.1} L{ax1:.1},{ay0:.1} M{ax0:.1},{ay0:.1} L{ax0:.1},{ay1:.1}" stroke="black"/>"##
        );
        let tick = |v: f64| (v / 5.0).ceil() as i64 * 5;
        for t in (tick(x0)..=x1.floor() as i64).step_by(5) {
            let (x, _) = px([t as f64, y0]);
            let _ = writeln!(
                s,
                r#"<path d="M{x:.1},{ay0:.1} L{x:.1},{:.1}" stroke="black"/><text x="{x:.1}" y="{:.1}" font-size="11" text-anchor="middle">{t}</text>"#,
                ay0 + 5.0,
                ay0 + 18.0
            );
        }
        for t in (tick(y0)..=y1.floor() as i64).step_by(5) {
            let (_, y) = px([x0, t as f64]);
            let _ = writeln!(
                s,
                r#"<path d="M{ax0:.1},{y:.1} L{:.1},{y:.1}" stroke="black"/><text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{t}</text>"#,
                ax0 - 5.0,
                ax0 - 8.0,
                y + 4.0
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="end">across (mm)</text>"#,
            ax1,
            ay0 + 34.0
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="12">up (mm)</text>"#,
            ax0 + 6.0,
            ay1 - 8.0
        );
        s.push_str("</svg>\n");
        s
    }

    /// Lowest point of the sections' surfaces in the joint frame.
    fn plate_bottom(&self) -> f64 {
        self.sides
            .iter()
            .flat_map(|(s, _)| s.section.surface.iter().map(|p| s.joint_from_section(p).y))
            .fold(f64::MAX, f64::min)
    }
}

impl SeamPlan {
    /// An SVG chart of the area to fill (mm²) per section along the seam,
    /// by snap, the reference section (whose layers and beads every section
    /// shares) marked red.
    ///
    /// ```
    /// use nalgebra::{Point3, Vector3};
    /// use weldscan_passes::{IdealJoint, PassParams, SeamSection, plan_seam};
    /// let sections: Vec<SeamSection> = (0..4)
    ///     .map(|i| {
    ///         let v = IdealJoint::V { thickness: 10.0 + i as f64, angle: 1.0, gap: 1.0, root_face: 1.0 };
    ///         let section = v.sections().unwrap().remove(0).section;
    ///         SeamSection { snap: i, origin: Point3::new(0.0, 5.0 * i as f64, 0.0), across: Vector3::x(), up: Vector3::z(), section }
    ///     })
    ///     .collect();
    /// let svg = plan_seam(&sections, &PassParams::default())?.areas_svg("seam");
    /// assert!(svg.starts_with("<svg") && svg.matches("<circle").count() == 4);
    /// # Ok::<(), weldscan_passes::PassError>(())
    /// ```
    pub fn areas_svg(&self, title: &str) -> String {
        let snaps: Vec<usize> = self
            .stations
            .first()
            .and_then(|l| l.first())
            .map(|b| b.iter().map(|st| st.snap).collect())
            .unwrap_or_else(|| (0..self.section_areas_mm2.len()).collect());
        let (w, h, m) = (640.0, 320.0, 60.0);
        let (s0, s1) = snaps.iter().fold((usize::MAX, 0), |(a, b), &k| (a.min(k), b.max(k)));
        let (s0, s1) = (s0.min(s1) as f64, s1 as f64);
        let a_hi = self.section_areas_mm2.iter().copied().fold(0.0, f64::max).max(1e-9) * 1.1;
        let px = |snap: f64| m + (snap - s0) / (s1 - s0).max(1.0) * (w - 2.0 * m);
        let py = |a: f64| h - m - a / a_hi * (h - 2.0 * m);
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#
        );
        let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
        let _ = writeln!(s, r#"<text x="{m}" y="24" font-size="16">{}</text>"#, escape(title));
        let _ = writeln!(
            s,
            r##"<path d="M{m},{y0} L{x1},{y0} M{m},{y0} L{m},{m}" stroke="black"/>"##,
            y0 = h - m,
            x1 = w - m
        );
        for k in 0..=4 {
            let a = a_hi * k as f64 / 4.0;
            let _ = writeln!(
                s,
                r#"<text x="{:.1}" y="{:.1}" font-size="11" text-anchor="end">{a:.0}</text>"#,
                m - 6.0,
                py(a) + 4.0
            );
        }
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="12" text-anchor="end">snap</text><text x="{m}" y="{:.1}" font-size="12">area to fill (mm²)</text>"#,
            w - m,
            h - m + 34.0,
            m - 10.0
        );
        let pts: Vec<String> = snaps
            .iter()
            .zip(&self.section_areas_mm2)
            .map(|(&k, &a)| format!("{:.1},{:.1}", px(k as f64), py(a)))
            .collect();
        let _ = writeln!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#1f4e79" stroke-width="1.5"/>"##,
            pts.join(" ")
        );
        for (i, (&k, &a)) in snaps.iter().zip(&self.section_areas_mm2).enumerate() {
            let colour = if i == self.reference { "#c0392b" } else { "#1f4e79" };
            let _ = writeln!(
                s,
                r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{colour}"/><text x="{:.1}" y="{:.1}" font-size="10" text-anchor="middle">{k}</text>"#,
                px(k as f64),
                py(a),
                px(k as f64),
                h - m + 16.0
            );
        }
        s.push_str("</svg>\n");
        s
    }
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}
