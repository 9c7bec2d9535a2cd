//! Groove figures: cross-sections, the seam from above, the cloud as a
//! height map.

use svg::node::element::Rectangle;

use crate::plot::{FIT, LEFT_OUT, Plot, Range, USED, canvas, label, ramp};
use crate::{Figure, ReportError};

/// One measured cross-section.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ProfileData {
    /// Name (e.g. `profile 12`); used in the file name as given by the index
    /// in [`GrooveData::profiles`].
    pub label: String,
    /// Points `(s, h)` of the cross-section (mm).
    pub points: Vec<[f64; 2]>,
    /// Fitted flanks and plate tops as segments (mm).
    pub flanks: Vec<[[f64; 2]; 2]>,
    /// Groove edges (mm).
    pub edges: Vec<[f64; 2]>,
    /// The root point (mm), when found.
    pub root: Option<[f64; 2]>,
    /// The root gap's two ends (mm), when there is one.
    pub gap: Option<[[f64; 2]; 2]>,
    /// Parameters written on the picture: name and value with unit.
    pub parameters: Vec<(String, String)>,
}

/// One point of the seam path.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SeamSample {
    /// Position seen from above: base-frame `(x, y)` (mm).
    pub position: [f64; 2],
    /// Text written at this point (e.g. `w 20.1 mm, d 9.9 mm`); empty for
    /// none.
    pub annotation: String,
}

/// What the groove figures show.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GrooveData {
    /// Cross-sections to draw, one picture each.
    pub profiles: Vec<ProfileData>,
    /// The seam path along the part.
    pub seam: Vec<SeamSample>,
    /// The point cloud, base frame `(x, y, z)` (mm).
    pub cloud: Vec<[f64; 3]>,
    /// Cells across the longer side of the height map, 2 to 2000 (the
    /// other side gets as many as keep the cells square).
    pub height_map_cells: usize,
}

/// Largest [`GrooveData::height_map_cells`].
pub const MAX_HEIGHT_MAP_CELLS: usize = 2000;

fn finite2(pts: &[[f64; 2]], what: &'static str) -> Result<(), ReportError> {
    if pts.iter().flatten().any(|v| !v.is_finite()) {
        return Err(ReportError::NonFinite { what });
    }
    Ok(())
}

fn profile_figure(i: usize, pr: &ProfileData) -> Result<Figure, ReportError> {
    finite2(&pr.points, "profile points")?;
    let extra: Vec<[f64; 2]> = pr
        .flanks
        .iter()
        .flatten()
        .chain(&pr.edges)
        .chain(pr.root.iter())
        .chain(pr.gap.iter().flatten())
        .copied()
        .collect();
    finite2(&extra, "profile features")?;
    let x = Range::of(pr.points.iter().chain(&extra).map(|p| p[0]), 0.04, "profile points")?;
    let y = Range::of(pr.points.iter().chain(&extra).map(|p| p[1]), 0.15, "profile points")?;
    let (w, ph) = (760.0, 330.0);
    let rows = pr.parameters.len().div_ceil(3);
    let h = 40.0 + ph + 60.0 + 16.0 * rows as f64 + 10.0;
    let p = Plot::new([70.0, 40.0, w - 90.0, ph], x, y, true, false);
    let title = format!("Groove cross-section: {}", pr.label);
    let mut doc = canvas(w, h, &title).add(p.axes("s, across the seam (mm)", "h, height (mm)"));
    for [a, b] in &pr.flanks {
        doc = doc.add(p.segment(*a, *b, FIT, 3.0).set("class", "flank"));
    }
    for q in &pr.points {
        doc = doc.add(p.dot(*q, 1.0, "#333333").set("class", "point"));
    }
    for (k, e) in pr.edges.iter().enumerate() {
        doc = doc.add(p.dot(*e, 4.0, USED).set("class", "edge")).add(
            p.text([e[0], e[1]], &format!("edge {}", k + 1), 10.0, "middle")
                .set("dy", -8),
        );
    }
    if let Some(r) = pr.root {
        doc = doc
            .add(p.dot(r, 4.0, "black").set("class", "root"))
            .add(p.text(r, "root", 10.0, "middle").set("dy", 16));
    }
    if let Some([a, b]) = pr.gap {
        doc = doc.add(p.segment(a, b, LEFT_OUT, 3.0).set("class", "gap")).add(
            p.text([0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])], "gap", 10.0, "middle")
                .set("dy", 28),
        );
    }
    for (k, (name, value)) in pr.parameters.iter().enumerate() {
        let (col, row) = (k % 3, k / 3);
        doc = doc.add(
            label(
                [70.0 + 230.0 * col as f64, 40.0 + ph + 56.0 + 16.0 * row as f64],
                &format!("{name} = {value}"),
                11.0,
                "start",
            )
            .set("class", "parameter"),
        );
    }
    Ok(Figure {
        file_name: format!("groove_profile_{i:03}.svg"),
        caption: format!(
            "{}: points (grey), fitted lines (orange), edges, root and gap, with the measured parameters",
            pr.label
        ),
        svg: doc.to_string(),
    })
}

fn seam_figure(seam: &[SeamSample]) -> Result<Figure, ReportError> {
    let pts: Vec<[f64; 2]> = seam.iter().map(|s| s.position).collect();
    finite2(&pts, "seam path")?;
    let x = Range::of(pts.iter().map(|p| p[0]), 0.1, "seam path")?;
    let y = Range::of(pts.iter().map(|p| p[1]), 0.1, "seam path")?;
    let (w, ph) = (760.0, 420.0);
    let p = Plot::new([70.0, 40.0, w - 90.0, ph], x, y, true, false);
    let mut doc = canvas(w, ph + 90.0, "Groove: seam path seen from above")
        .add(p.axes("x, robot base (mm)", "y, robot base (mm)"))
        .add(p.polyline(&pts, USED, 2.0).set("class", "seam"));
    for s in seam.iter().filter(|s| !s.annotation.is_empty()) {
        doc = doc.add(p.dot(s.position, 3.0, FIT).set("class", "annotated")).add(
            p.text(s.position, &s.annotation, 10.0, "start")
                .set("dx", 6)
                .set("dy", -6),
        );
    }
    if let (Some(a), Some(b)) = (pts.first(), pts.last()) {
        doc = doc
            .add(p.text(*a, "start", 10.0, "end").set("dx", -6))
            .add(p.text(*b, "end", 10.0, "start").set("dx", 6));
    }
    Ok(Figure {
        file_name: "groove_seam.svg".into(),
        caption: "The seam path in the robot base frame from above, with the parameters measured along it".into(),
        svg: doc.to_string(),
    })
}

fn height_map_figure(cloud: &[[f64; 3]], cells: usize) -> Result<Figure, ReportError> {
    if !(2..=MAX_HEIGHT_MAP_CELLS).contains(&cells) {
        return Err(ReportError::OutOfRange {
            what: "height_map_cells",
            value: cells as f64,
            expected: "2 to 2000",
        });
    }
    if cloud.iter().flatten().any(|v| !v.is_finite()) {
        return Err(ReportError::NonFinite { what: "point cloud" });
    }
    let x = Range::of(cloud.iter().map(|p| p[0]), 0.0, "point cloud")?;
    let y = Range::of(cloud.iter().map(|p| p[1]), 0.0, "point cloud")?;
    // Colours span the 2nd to 98th percentile of z, so a few stray points
    // do not flatten the picture; heights beyond take the end colours.
    let mut zs: Vec<f64> = cloud.iter().map(|p| p[2]).collect();
    zs.sort_by(f64::total_cmp);
    let at = |q: f64| zs[((zs.len() - 1) as f64 * q).round() as usize];
    let z = Range::of([at(0.02), at(0.98)], 0.0, "point cloud")?;
    let cell = x.span().max(y.span()) / cells as f64;
    let (nx, ny) = (
        ((x.span() / cell).ceil() as usize).max(1),
        ((y.span() / cell).ceil() as usize).max(1),
    );
    let mut sum = vec![(0.0f64, 0usize); nx * ny];
    for q in cloud {
        let i = (((q[0] - x.lo) / cell) as usize).min(nx - 1);
        let j = (((q[1] - y.lo) / cell) as usize).min(ny - 1);
        let s = &mut sum[j * nx + i];
        s.0 += q[2];
        s.1 += 1;
    }
    let (w, ph) = (760.0, 420.0);
    let xr = Range {
        lo: x.lo,
        hi: x.lo + nx as f64 * cell,
    };
    let yr = Range {
        lo: y.lo,
        hi: y.lo + ny as f64 * cell,
    };
    let p = Plot::new([70.0, 40.0, w - 170.0, ph], xr, yr, true, false);
    let mut doc = canvas(w, ph + 90.0, "Groove: point cloud as a height map")
        .add(p.axes("x, robot base (mm)", "y, robot base (mm)"));
    let zspan = if z.span() > 0.0 { z.span() } else { 1.0 };
    for j in 0..ny {
        for i in 0..nx {
            let (s, n) = sum[j * nx + i];
            if n == 0 {
                continue;
            }
            let (x0, y1) = (p.px(x.lo + i as f64 * cell), p.py(y.lo + (j + 1) as f64 * cell));
            let size = cell * p.scale_x();
            doc = doc.add(
                Rectangle::new()
                    .set("class", "cell")
                    .set("x", format!("{x0:.2}"))
                    .set("y", format!("{y1:.2}"))
                    .set("width", format!("{:.2}", size + 0.3))
                    .set("height", format!("{:.2}", size + 0.3))
                    .set("fill", ramp((s / n as f64 - z.lo) / zspan)),
            );
        }
    }
    // Colour bar with its z axis.
    let bar = Plot::new([w - 70.0, 40.0, 18.0, ph], Range { lo: 0.0, hi: 1.0 }, z, false, false);
    let steps = 50;
    for k in 0..steps {
        let t0 = k as f64 / steps as f64;
        let (ya, yb) = (
            bar.py(z.lo + t0 * z.span()),
            bar.py(z.lo + (t0 + 1.0 / steps as f64) * z.span()),
        );
        doc = doc.add(
            Rectangle::new()
                .set("x", w - 70.0)
                .set("y", format!("{yb:.2}"))
                .set("width", 18)
                .set("height", format!("{:.2}", (ya - yb).abs() + 0.3))
                .set("fill", ramp(t0 + 0.5 / steps as f64)),
        );
    }
    doc = doc
        .add(label([w - 61.0, 34.0], &format!("{:.2} mm", z.hi), 10.0, "middle"))
        .add(label(
            [w - 61.0, 40.0 + ph + 14.0],
            &format!("{:.2} mm", z.lo),
            10.0,
            "middle",
        ))
        .add(label([w - 61.0, 40.0 + ph + 30.0], "z (mm)", 11.0, "middle"));
    Ok(Figure {
        file_name: "groove_height_map.svg".into(),
        caption: format!(
            "Mean height z per {cell:.2} mm cell of the cloud seen from above ({} points; colours span the 2nd-98th percentile of z)",
            cloud.len()
        ),
        svg: doc.to_string(),
    })
}

/// The groove figures: `groove_profile_NNN.svg` for each given
/// cross-section, `groove_seam.svg` (the seam from above with its
/// annotations) and `groove_height_map.svg` (the cloud as a height map).
pub fn groove_figures(data: &GrooveData) -> Result<Vec<Figure>, ReportError> {
    if data.profiles.is_empty() {
        return Err(ReportError::Empty {
            what: "groove profiles",
        });
    }
    let mut out: Vec<Figure> = data
        .profiles
        .iter()
        .enumerate()
        .map(|(i, pr)| profile_figure(i, pr))
        .collect::<Result<_, _>>()?;
    out.push(seam_figure(&data.seam)?);
    out.push(height_map_figure(&data.cloud, data.height_map_cells)?);
    Ok(out)
}
