//! Camera-calibration figures.

use svg::Document;
use svg::node::element::Group;

use crate::plot::{FIT, GREY, LEFT_OUT, Plot, Range, USED, canvas, label, legend, nice_length};
use crate::{Figure, ReportError, ViewBar, view_bars};

/// One detected corner and its reprojection residual.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerResidual {
    /// Index of its view in [`CameraData::views`].
    pub view: usize,
    /// Detected corner (px).
    pub pixel: [f64; 2],
    /// Reprojected minus detected (px), as the calibration reports it.
    pub residual: [f64; 2],
}

/// One sample of the lens distortion field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldSample {
    /// Where an undistorted (ideal pinhole) point lands without distortion (px).
    pub pixel: [f64; 2],
    /// Distorted minus undistorted position (px).
    pub displacement: [f64; 2],
}

/// A board's outline as the camera sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct BoardOutline {
    /// View name.
    pub label: String,
    /// The outline's corners in the image (px), in order.
    pub corners: Vec<[f64; 2]>,
    /// Whether the calibration left this view out.
    pub left_out: bool,
}

/// What the camera figures show.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CameraData {
    /// Image `(width, height)` in px.
    pub image_size: (usize, usize),
    /// Mean reprojection error per view (px) and left-out reasons.
    pub views: Vec<ViewBar>,
    /// Every corner's residual.
    pub residuals: Vec<CornerResidual>,
    /// The distortion field on a grid over the image.
    pub distortion: Vec<FieldSample>,
    /// Each view's board outline in the image.
    pub boards: Vec<BoardOutline>,
}

fn image_plot(size: (usize, usize), width: f64, top: f64) -> Result<(Plot, f64), ReportError> {
    let (w, h) = (size.0 as f64, size.1 as f64);
    if !(w >= 1.0 && h >= 1.0) {
        return Err(ReportError::OutOfRange {
            what: "image width",
            value: w.min(h),
            expected: "at least 1 px per side",
        });
    }
    let pw = width - 100.0;
    let ph = pw * h / w;
    let p = Plot::new(
        [70.0, top, pw, ph],
        Range { lo: -0.5, hi: w - 0.5 },
        Range { lo: -0.5, hi: h - 0.5 },
        true,
        true,
    );
    Ok((p, ph))
}

/// Arrows from `from` along `vector × scale` (data units), and the scale bar.
fn arrows(p: &Plot, items: &[([f64; 2], [f64; 2], &str)], unit: &str, bar_at: [f64; 2]) -> Result<Group, ReportError> {
    let mut lengths: Vec<f64> = items.iter().map(|(_, v, _)| v[0].hypot(v[1])).collect();
    if lengths.iter().any(|l| !l.is_finite()) {
        return Err(ReportError::NonFinite { what: "arrow vectors" });
    }
    lengths.sort_by(f64::total_cmp);
    let p95 = lengths
        .get(((lengths.len() as f64 * 0.95) as usize).min(lengths.len().saturating_sub(1)))
        .copied()
        .unwrap_or(0.0);
    let reference = if p95 > 0.0 { p95 } else { 1.0 };
    // The 95th-percentile arrow spans 6 % of the image width.
    let scale = 0.06 * p.x.span() / reference;
    let mut g = Group::new().set("class", "arrows");
    for (from, v, colour) in items {
        let to = [from[0] + scale * v[0], from[1] + scale * v[1]];
        g = g
            .add(p.segment(*from, to, colour, 1.0).set("class", "arrow"))
            .add(p.dot(*from, 1.2, colour));
    }
    let bar = nice_length(reference);
    let bar_px = bar * scale * p.scale_x();
    let [bx, by] = bar_at;
    g = g
        .add(
            svg::node::element::Line::new()
                .set("class", "scale-bar")
                .set("x1", bx)
                .set("y1", by)
                .set("x2", bx + bar_px)
                .set("y2", by)
                .set("stroke", "black")
                .set("stroke-width", 2),
        )
        .add(label(
            [bx + bar_px + 8.0, by + 4.0],
            &format!("= {bar} {unit} (arrows × {:.0})", scale),
            11.0,
            "start",
        ));
    Ok(g)
}

fn finish(doc: Document) -> String {
    doc.to_string()
}

/// The camera figures: `camera_reprojection.svg` (mean error per view),
/// `camera_residuals.svg` (corner residual vectors over the image, scaled,
/// with the scale drawn), `camera_distortion.svg` (the distortion field) and
/// `camera_boards.svg` (every board outline as the camera saw it).
pub fn camera_figures(data: &CameraData) -> Result<Vec<Figure>, ReportError> {
    let mut out = vec![Figure {
        file_name: "camera_reprojection.svg".into(),
        caption: "Mean reprojection error per view (px); red views were left out".into(),
        svg: view_bars(
            "Camera: reprojection error per view",
            "mean reprojection error (px)",
            &data.views,
            "camera views",
        )?,
    }];
    let width = 760.0;
    let (p, ph) = image_plot(data.image_size, width, 40.0)?;
    let height = 40.0 + ph + 90.0;

    if data.residuals.is_empty() {
        return Err(ReportError::Empty {
            what: "corner residuals",
        });
    }
    let items: Vec<([f64; 2], [f64; 2], &str)> = data
        .residuals
        .iter()
        .map(|r| {
            let out = data.views.get(r.view).is_some_and(|v| v.left_out.is_some());
            (r.pixel, r.residual, if out { LEFT_OUT } else { USED })
        })
        .collect();
    let doc = canvas(width, height, "Camera: corner residuals over the image")
        .add(p.axes("u (px)", "v (px)"))
        .add(arrows(&p, &items, "px", [70.0, 40.0 + ph + 70.0])?)
        .add(legend([width - 200.0, 40.0 + ph + 74.0], USED, "used"))
        .add(legend([width - 130.0, 40.0 + ph + 74.0], LEFT_OUT, "left out"));
    out.push(Figure {
        file_name: "camera_residuals.svg".into(),
        caption: "Reprojected minus detected corner, drawn at each corner, magnified (scale bar below)".into(),
        svg: finish(doc),
    });

    if data.distortion.is_empty() {
        return Err(ReportError::Empty {
            what: "distortion samples",
        });
    }
    let items: Vec<([f64; 2], [f64; 2], &str)> =
        data.distortion.iter().map(|s| (s.pixel, s.displacement, FIT)).collect();
    let max = data
        .distortion
        .iter()
        .map(|s| s.displacement[0].hypot(s.displacement[1]))
        .fold(0.0, f64::max);
    let doc = canvas(width, height, "Camera: lens distortion field")
        .add(p.axes("u (px)", "v (px)"))
        .add(arrows(&p, &items, "px", [70.0, 40.0 + ph + 70.0])?)
        .add(label(
            [width - 30.0, 40.0 + ph + 74.0],
            &format!("largest shift {max:.1} px"),
            11.0,
            "end",
        ));
    out.push(Figure {
        file_name: "camera_distortion.svg".into(),
        caption: "Where distortion moves an ideal pinhole pixel (arrows magnified, scale bar below)".into(),
        svg: finish(doc),
    });

    if data.boards.is_empty() {
        return Err(ReportError::Empty { what: "board outlines" });
    }
    let mut doc = canvas(width, height, "Camera: board poses seen from the camera").add(p.axes("u (px)", "v (px)"));
    for b in &data.boards {
        if b.corners.iter().flatten().any(|v| !v.is_finite()) {
            return Err(ReportError::NonFinite { what: "board outline" });
        }
        if b.corners.is_empty() {
            continue;
        }
        let colour = if b.left_out { LEFT_OUT } else { USED };
        let n = b.corners.len() as f64;
        let c = b
            .corners
            .iter()
            .fold([0.0, 0.0], |a, q| [a[0] + q[0] / n, a[1] + q[1] / n]);
        doc = doc
            .add(p.polygon(&b.corners, colour, colour).set("class", "board"))
            .add(p.dot(b.corners[0], 3.0, GREY))
            .add(p.text(c, &b.label, 10.0, "middle"));
    }
    doc = doc
        .add(legend([70.0, 40.0 + ph + 74.0], USED, "used"))
        .add(legend([140.0, 40.0 + ph + 74.0], LEFT_OUT, "left out"))
        .add(label(
            [230.0, 40.0 + ph + 74.0],
            "grey dot: board origin corner",
            11.0,
            "start",
        ));
    out.push(Figure {
        file_name: "camera_boards.svg".into(),
        caption: "Every view's board outline projected into the image (label: view)".into(),
        svg: finish(doc),
    });
    Ok(out)
}
