//! # weldscan-report
//!
//! Pictures people check a calibration or a groove scan by: SVG figures and
//! an `index.html` that shows them beside the key figures. The crate takes
//! plain data ([`CameraData`], [`LaserData`], [`HandEyeData`],
//! [`GrooveData`]), so it depends on no other weldscan crate; the facade
//! (`weldscan::formats::report`, feature `report`) fills them from
//! calibration and scan results.
//!
//! Conventions: pixels are 0-based with v down (images are drawn as seen);
//! lengths in mm; angles already formatted by the caller where they appear
//! as text. Every figure has axes with units; left-out views are drawn in
//! red and named with their reason.
//!
//! ```
//! use weldscan_report::{HandEyeData, Report, ViewBar, hand_eye_figures};
//! let data = HandEyeData {
//!     views: vec![
//!         ViewBar { label: "1".into(), value: 0.21, left_out: None },
//!         ViewBar { label: "2".into(), value: 3.5, left_out: Some("board origin 3.5 mm off".into()) },
//!     ],
//! };
//! let mut report = Report::new("hand-eye");
//! report.section("Hand-eye", vec![("views used".into(), "1 of 2".into())], hand_eye_figures(&data)?);
//! let dir = std::env::temp_dir().join(format!("weldscan-report-doc-{}", std::process::id()));
//! report.write(&dir)?;
//! assert!(dir.join("index.html").exists() && dir.join("hand_eye_deviation.svg").exists());
//! # std::fs::remove_dir_all(&dir).ok();
//! # Ok::<(), weldscan_report::ReportError>(())
//! ```

mod camera;
mod groove;
mod hand_eye;
mod html;
mod laser;
mod plot;

use std::path::PathBuf;

pub use camera::{BoardOutline, CameraData, CornerResidual, FieldSample, camera_figures};
pub use groove::{GrooveData, ProfileData, SeamSample, groove_figures};
pub use hand_eye::{HandEyeData, hand_eye_figures};
pub use html::Report;
pub use laser::{Frustum, LaserData, LaserViewData, laser_figures};

/// Errors of the report crate.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Nothing to draw.
    #[error("nothing to draw: {what} is empty")]
    Empty {
        /// What was empty.
        what: &'static str,
    },
    /// A value is NaN or infinite.
    #[error("{what} holds a value that is not finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// A size or count is out of range.
    #[error("{what} = {value} is out of range ({expected})")]
    OutOfRange {
        /// Which input.
        what: &'static str,
        /// The value given.
        value: f64,
        /// What is accepted.
        expected: &'static str,
    },
    /// A file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

/// One SVG picture.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// File name inside the report folder (`camera_reprojection.svg`).
    pub file_name: String,
    /// Caption shown under the picture.
    pub caption: String,
    /// The SVG text.
    pub svg: String,
}

/// One bar of a per-view chart: the view's value and, when the calibration
/// left it out, why.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewBar {
    /// View name (its number or image file).
    pub label: String,
    /// The value (unit given by the chart).
    pub value: f64,
    /// Why the view was left out; `None` when used.
    pub left_out: Option<String>,
}

/// The bar chart of one value per view, left-out views in red with their
/// reasons listed under the chart.
pub(crate) fn view_bars(
    title: &str,
    y_label: &str,
    views: &[ViewBar],
    what: &'static str,
) -> Result<String, ReportError> {
    use plot::{LEFT_OUT, Plot, Range, USED, canvas, label, legend};
    if views.is_empty() {
        return Err(ReportError::Empty { what });
    }
    let reasons: Vec<String> = views
        .iter()
        .filter_map(|v| v.left_out.as_ref().map(|r| format!("view {}: {r}", v.label)))
        .collect();
    let (w, plot_h) = (760.0, 300.0);
    let h = 40.0 + plot_h + 60.0 + 16.0 * reasons.len() as f64 + 20.0;
    let x = Range {
        lo: 0.0,
        hi: views.len() as f64,
    };
    let y = Range::of(views.iter().map(|v| v.value), 0.0, what)?.with(0.0);
    let y = Range {
        lo: y.lo,
        hi: y.hi + 0.08 * y.span(),
    };
    let p = Plot::new([70.0, 40.0, w - 90.0, plot_h], x, y, false, false);
    let mut doc = canvas(w, h, title).add(p.axes_categorical("view", y_label));
    let bw = 0.7 * p.scale_x();
    for (i, v) in views.iter().enumerate() {
        let colour = if v.left_out.is_some() { LEFT_OUT } else { USED };
        let (top, base) = (p.py(v.value.max(0.0)), p.py(v.value.min(0.0)));
        doc = doc.add(
            svg::node::element::Rectangle::new()
                .set("class", "bar")
                .set("x", format!("{:.2}", p.px(i as f64 + 0.5) - 0.5 * bw))
                .set("y", format!("{top:.2}"))
                .set("width", format!("{bw:.2}"))
                .set("height", format!("{:.2}", (base - top).max(0.5)))
                .set("fill", colour)
                .add(svg::node::element::Title::new(format!(
                    "view {}: {:.4}",
                    v.label, v.value
                ))),
        );
        if views.len() <= 40 {
            let x = p.px(i as f64 + 0.5);
            doc = doc
                .add(label([x, 40.0 + plot_h + 16.0], &v.label, 10.0, "middle"))
                .add(label([x, top - 3.0], &format!("{:.3}", v.value), 8.0, "middle").set("class", "value"));
        }
    }
    let ly = 40.0 + plot_h + 52.0;
    doc = doc
        .add(legend([70.0, ly], USED, "used"))
        .add(legend([140.0, ly], LEFT_OUT, "left out"));
    for (k, r) in reasons.iter().enumerate() {
        doc = doc.add(label([70.0, ly + 18.0 + 16.0 * k as f64], r, 11.0, "start").set("class", "reason"));
    }
    Ok(doc.to_string())
}
