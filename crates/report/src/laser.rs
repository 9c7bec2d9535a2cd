//! Laser-plane calibration figures.

use crate::plot::{FIT, GREY, LEFT_OUT, Plot, Range, canvas, label, legend, ramp};
use crate::{Figure, ReportError};

/// One calibration view's stripe residuals.
#[derive(Debug, Clone, PartialEq)]
pub struct LaserViewData {
    /// View name.
    pub label: String,
    /// Why the calibration left the view out; `None` when used.
    pub left_out: Option<String>,
    /// Per stripe point: position along the laser line (mm) and signed
    /// distance to the fitted plane (mm).
    pub residuals: Vec<[f64; 2]>,
}

/// The camera's field of view, for drawing the plane in it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frustum {
    /// Focal lengths and principal point (px).
    pub fx: f64,
    /// Focal length along v (px).
    pub fy: f64,
    /// Principal point column (px).
    pub cx: f64,
    /// Principal point row (px).
    pub cy: f64,
    /// Image `(width, height)` (px).
    pub image_size: (usize, usize),
    /// Nearest and farthest distance drawn along the optical axis (mm).
    pub depth_mm: (f64, f64),
}

/// What the laser figures show.
#[derive(Debug, Clone, PartialEq)]
pub struct LaserData {
    /// Per view residuals.
    pub views: Vec<LaserViewData>,
    /// The camera's field of view.
    pub frustum: Frustum,
    /// The plane `normal · x = distance_mm` in the camera frame.
    pub plane_normal: [f64; 3],
    /// Its distance from the camera centre (mm).
    pub plane_distance_mm: f64,
}

/// The laser figures: `laser_residuals.svg` (signed residual of every stripe
/// point along the line, per view, left-out views red and named) and
/// `laser_plane.svg` (the plane where it cuts the camera's field of view,
/// seen from above and from the side).
pub fn laser_figures(data: &LaserData) -> Result<Vec<Figure>, ReportError> {
    if data.views.iter().all(|v| v.residuals.is_empty()) {
        return Err(ReportError::Empty {
            what: "laser residuals",
        });
    }
    let all = || data.views.iter().flat_map(|v| v.residuals.iter());
    let x = Range::of(all().map(|r| r[0]), 0.02, "laser residuals")?;
    let y = Range::of(all().map(|r| r[1]), 0.08, "laser residuals")?.with(0.0);
    let rows = data.views.len().div_ceil(4);
    let (w, ph) = (760.0, 320.0);
    let h = 40.0
        + ph
        + 60.0
        + 16.0 * rows as f64
        + 16.0 * data.views.iter().filter(|v| v.left_out.is_some()).count() as f64
        + 10.0;
    let p = Plot::new([70.0, 40.0, w - 90.0, ph], x, y, false, false);
    let mut doc = canvas(w, h, "Laser plane: residual per stripe point, per view")
        .add(p.axes("position along the laser line (mm)", "distance to the plane (mm)"))
        .add(p.segment([x.lo, 0.0], [x.hi, 0.0], "black", 0.8));
    let n = data.views.len().max(2) as f64 - 1.0;
    let mut ly = 40.0 + ph + 52.0;
    for (i, v) in data.views.iter().enumerate() {
        let colour = if v.left_out.is_some() {
            LEFT_OUT.to_string()
        } else {
            ramp(0.85 * i as f64 / n)
        };
        let mut pts = v.residuals.clone();
        pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
        let mut line = p.polyline(&pts, &colour, 1.0).set("class", "view");
        if v.left_out.is_some() {
            line = line.set("stroke-dasharray", "4 2");
        }
        doc = doc.add(line);
        let (col, row) = (i % 4, i / 4);
        doc = doc.add(legend(
            [70.0 + 170.0 * col as f64, ly + 16.0 * row as f64],
            &colour,
            &format!("view {}", v.label),
        ));
    }
    ly += 16.0 * rows as f64;
    for v in data.views.iter().filter(|v| v.left_out.is_some()) {
        let reason = v.left_out.as_deref().unwrap_or_default();
        doc = doc.add(
            label(
                [70.0, ly + 6.0],
                &format!("view {} left out: {reason}", v.label),
                11.0,
                "start",
            )
            .set("class", "reason"),
        );
        ly += 16.0;
    }
    let mut out = vec![Figure {
        file_name: "laser_residuals.svg".into(),
        caption:
            "Signed distance of each stripe point to the fitted plane along the line; dashed red views were left out"
                .into(),
        svg: doc.to_string(),
    }];
    out.push(Figure {
        file_name: "laser_plane.svg".into(),
        caption: "The laser plane (orange) where it cuts the camera's field of view, from above (x-z) and from the side (y-z)".into(),
        svg: plane_in_frustum(data)?,
    });
    Ok(out)
}

fn plane_in_frustum(data: &LaserData) -> Result<String, ReportError> {
    let f = data.frustum;
    let vals = [
        f.fx,
        f.fy,
        f.cx,
        f.cy,
        f.depth_mm.0,
        f.depth_mm.1,
        data.plane_distance_mm,
    ];
    if vals.iter().chain(data.plane_normal.iter()).any(|v| !v.is_finite()) {
        return Err(ReportError::NonFinite {
            what: "frustum or plane",
        });
    }
    if !(f.fx > 0.0 && f.fy > 0.0 && f.depth_mm.0 >= 0.0 && f.depth_mm.1 > f.depth_mm.0) {
        return Err(ReportError::OutOfRange {
            what: "frustum focal length or depth range",
            value: f.fx.min(f.fy),
            expected: "positive focal lengths and 0 <= near < far",
        });
    }
    let (iw, ih) = (f.image_size.0 as f64 - 1.0, f.image_size.1 as f64 - 1.0);
    let corners = [[0.0, 0.0], [iw, 0.0], [iw, ih], [0.0, ih]];
    let rays: Vec<[f64; 3]> = corners
        .iter()
        .map(|c| [(c[0] - f.cx) / f.fx, (c[1] - f.cy) / f.fy, 1.0])
        .collect();
    let n = data.plane_normal;
    let (near, far) = f.depth_mm;
    // The plane where each corner ray meets it; the drawn depth grows to
    // show hits up to 4 × the given far distance.
    let hits: Vec<[f64; 3]> = rays
        .iter()
        .filter_map(|r| {
            let t = data.plane_distance_mm / (n[0] * r[0] + n[1] * r[1] + n[2] * r[2]);
            (t.is_finite() && t > near && t <= 4.0 * far).then(|| [t * r[0], t * r[1], t * r[2]])
        })
        .collect();
    let far = hits.iter().map(|q| 1.05 * q[2]).fold(far, f64::max);
    let (w, ph) = (760.0, 330.0);
    let mut doc = canvas(w, ph + 110.0, "Laser plane in the camera's field of view");
    for (k, (axis, name)) in [(0usize, "x (mm)"), (1usize, "y (mm)")].into_iter().enumerate() {
        let side: Vec<f64> = rays.iter().map(|r| r[axis] * far).chain([0.0]).collect();
        let xr = Range::of([0.0, far], 0.03, "frustum")?;
        let yr = Range::of(side.iter().copied(), 0.05, "frustum")?;
        let p = Plot::new([70.0 + 360.0 * k as f64, 40.0, 300.0, ph], xr, yr, true, axis == 1);
        doc = doc.add(p.axes("z, along the optical axis (mm)", name));
        for r in &rays {
            doc = doc.add(
                p.segment([0.0, 0.0], [far * r[2], far * r[axis]], GREY, 1.0)
                    .set("class", "frustum"),
            );
        }
        if hits.len() >= 2 {
            let pts: Vec<[f64; 2]> = hits.iter().map(|q| [q[2], q[axis]]).collect();
            doc = doc.add(p.polygon(&pts, FIT, FIT).set("class", "plane"));
        }
        doc = doc.add(p.dot([0.0, 0.0], 3.0, "black")).add(label(
            [p.area[0] + 0.5 * p.area[2], ph + 95.0],
            if axis == 0 {
                "from above (y hidden)"
            } else {
                "from the side (x hidden), y down"
            },
            11.0,
            "middle",
        ));
    }
    if hits.len() < 2 {
        doc = doc.add(
            label(
                [w / 2.0, ph + 105.0],
                "the plane does not cut the field of view in the drawn depth",
                11.0,
                "middle",
            )
            .set("fill", LEFT_OUT),
        );
    }
    Ok(doc.to_string())
}
