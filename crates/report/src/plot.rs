//! The plotting layer every figure shares: a data-to-pixel mapping, axes
//! with ticks, labels and units, and the few marks the figures draw.

use svg::Document;
use svg::node::element::{Circle, Group, Line, Polygon, Polyline, Rectangle, Text, Title};

use crate::ReportError;

/// Colour of values that were used.
pub(crate) const USED: &str = "#1f77b4";
/// Colour of values that were left out.
pub(crate) const LEFT_OUT: &str = "#d62728";
/// Colour of fitted geometry.
pub(crate) const FIT: &str = "#ff7f0e";
/// Colour of secondary marks.
pub(crate) const GREY: &str = "#7f7f7f";

/// A closed interval of data values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Range {
    pub lo: f64,
    pub hi: f64,
}

impl Range {
    /// The range of `values` (finite ones), widened by `pad` of its span on
    /// each side; a single value gets a span of 1.
    pub fn of(values: impl IntoIterator<Item = f64>, pad: f64, what: &'static str) -> Result<Self, ReportError> {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values {
            if !v.is_finite() {
                return Err(ReportError::NonFinite { what });
            }
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if lo > hi {
            return Err(ReportError::Empty { what });
        }
        let span = if hi - lo > 0.0 { hi - lo } else { 1.0 };
        Ok(Range {
            lo: lo - pad * span,
            hi: hi + pad * span,
        })
    }

    /// This range extended to hold `v`.
    pub fn with(self, v: f64) -> Self {
        Range {
            lo: self.lo.min(v),
            hi: self.hi.max(v),
        }
    }

    pub fn span(&self) -> f64 {
        self.hi - self.lo
    }
}

/// A "nice" tick step (1, 2 or 5 × 10ⁿ) giving about `target` ticks.
fn tick_step(span: f64, target: f64) -> f64 {
    let raw = span / target;
    let mag = 10f64.powf(raw.log10().floor());
    let r = raw / mag;
    let nice = if r < 1.5 {
        1.0
    } else if r < 3.5 {
        2.0
    } else if r < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// Tick values inside `r`.
fn ticks(r: Range, target: f64) -> Vec<f64> {
    let step = tick_step(r.span(), target);
    let first = (r.lo / step).ceil();
    let last = (r.hi / step).floor();
    // A zero, overflowing or non-finite span has no ticks to draw.
    if !(step.is_finite() && step > 0.0 && first.is_finite() && last.is_finite() && last - first <= 1000.0) {
        return Vec::new();
    }
    (first as i64..=last as i64).map(|i| i as f64 * step).collect()
}

/// A tick label without noise digits.
pub(crate) fn fmt_tick(v: f64, step_hint: f64) -> String {
    // At most 15 decimals (f64 holds no more; a zero or NaN hint gives 0).
    let decimals = (-step_hint.log10().floor()).clamp(0.0, 15.0) as usize;
    let s = format!("{v:.decimals$}");
    if s == "-0" || s.starts_with("-0.") && s.trim_start_matches(['-', '0', '.']).is_empty() {
        s[1..].to_string()
    } else {
        s
    }
}

/// One plot area on a canvas: data ranges mapped to pixels.
#[derive(Debug, Clone)]
pub(crate) struct Plot {
    /// Left, top, width, height of the plot area (px).
    pub area: [f64; 4],
    pub x: Range,
    pub y: Range,
    /// `true` when y grows downwards (image rows).
    pub y_down: bool,
}

impl Plot {
    /// A plot area; with `equal` the ranges are widened so one data unit has
    /// the same length along x and y.
    pub fn new(area: [f64; 4], mut x: Range, mut y: Range, equal: bool, y_down: bool) -> Self {
        if equal {
            let sx = area[2] / x.span();
            let sy = area[3] / y.span();
            if sx > sy {
                let w = area[2] / sy;
                let c = 0.5 * (x.lo + x.hi);
                x = Range {
                    lo: c - 0.5 * w,
                    hi: c + 0.5 * w,
                };
            } else {
                let h = area[3] / sx;
                let c = 0.5 * (y.lo + y.hi);
                y = Range {
                    lo: c - 0.5 * h,
                    hi: c + 0.5 * h,
                };
            }
        }
        Plot { area, x, y, y_down }
    }

    pub fn px(&self, x: f64) -> f64 {
        self.area[0] + (x - self.x.lo) / self.x.span() * self.area[2]
    }

    pub fn py(&self, y: f64) -> f64 {
        let t = (y - self.y.lo) / self.y.span();
        if self.y_down {
            self.area[1] + t * self.area[3]
        } else {
            self.area[1] + (1.0 - t) * self.area[3]
        }
    }

    /// Pixels per data unit along x.
    pub fn scale_x(&self) -> f64 {
        self.area[2] / self.x.span()
    }

    /// The frame, ticks, tick labels and axis titles (with units).
    pub fn axes(&self, x_label: &str, y_label: &str) -> Group {
        self.axes_ticked(x_label, y_label, true)
    }

    /// [`Self::axes`] without x ticks (categories label the x axis).
    pub fn axes_categorical(&self, x_label: &str, y_label: &str) -> Group {
        self.axes_ticked(x_label, y_label, false)
    }

    fn axes_ticked(&self, x_label: &str, y_label: &str, x_ticks: bool) -> Group {
        let [l, t, w, h] = self.area;
        let mut g = Group::new()
            .set("class", "axes")
            .set("font-size", 11)
            .set("font-family", "sans-serif");
        g = g.add(
            Rectangle::new()
                .set("x", l)
                .set("y", t)
                .set("width", w)
                .set("height", h)
                .set("fill", "none")
                .set("stroke", "black"),
        );
        let xs = if x_ticks { ticks(self.x, 6.0) } else { Vec::new() };
        let xstep = tick_step(self.x.span(), 6.0);
        for v in xs {
            let p = self.px(v);
            g = g
                .add(
                    Line::new()
                        .set("x1", p)
                        .set("x2", p)
                        .set("y1", t + h)
                        .set("y2", t + h + 5.0)
                        .set("stroke", "black"),
                )
                .add(
                    Line::new()
                        .set("x1", p)
                        .set("x2", p)
                        .set("y1", t)
                        .set("y2", t + h)
                        .set("stroke", "#e0e0e0"),
                )
                .add(
                    Text::new(fmt_tick(v, xstep))
                        .set("x", p)
                        .set("y", t + h + 17.0)
                        .set("text-anchor", "middle"),
                );
        }
        let ys = ticks(self.y, 5.0);
        let ystep = tick_step(self.y.span(), 5.0);
        for v in ys {
            let p = self.py(v);
            g = g
                .add(
                    Line::new()
                        .set("x1", l - 5.0)
                        .set("x2", l)
                        .set("y1", p)
                        .set("y2", p)
                        .set("stroke", "black"),
                )
                .add(
                    Line::new()
                        .set("x1", l)
                        .set("x2", l + w)
                        .set("y1", p)
                        .set("y2", p)
                        .set("stroke", "#e0e0e0"),
                )
                .add(
                    Text::new(fmt_tick(v, ystep))
                        .set("x", l - 8.0)
                        .set("y", p + 4.0)
                        .set("text-anchor", "end"),
                );
        }
        g.add(
            Text::new(x_label)
                .set("x", l + 0.5 * w)
                .set("y", t + h + 36.0)
                .set("text-anchor", "middle")
                .set("font-size", 12),
        )
        .add(
            Text::new(y_label)
                .set(
                    "transform",
                    format!("translate({} {}) rotate(-90)", l - 48.0, t + 0.5 * h),
                )
                .set("text-anchor", "middle")
                .set("font-size", 12),
        )
    }

    /// A polyline through data points.
    pub fn polyline(&self, pts: &[[f64; 2]], colour: &str, width: f64) -> Polyline {
        let coords: Vec<String> = pts
            .iter()
            .map(|p| format!("{:.2},{:.2}", self.px(p[0]), self.py(p[1])))
            .collect();
        Polyline::new()
            .set("points", coords.join(" "))
            .set("fill", "none")
            .set("stroke", colour)
            .set("stroke-width", width)
    }

    /// A filled polygon through data points.
    pub fn polygon(&self, pts: &[[f64; 2]], fill: &str, stroke: &str) -> Polygon {
        let coords: Vec<String> = pts
            .iter()
            .map(|p| format!("{:.2},{:.2}", self.px(p[0]), self.py(p[1])))
            .collect();
        Polygon::new()
            .set("points", coords.join(" "))
            .set("fill", fill)
            .set("fill-opacity", 0.25)
            .set("stroke", stroke)
    }

    /// A dot at a data point.
    pub fn dot(&self, p: [f64; 2], r: f64, colour: &str) -> Circle {
        Circle::new()
            .set("cx", format!("{:.2}", self.px(p[0])))
            .set("cy", format!("{:.2}", self.py(p[1])))
            .set("r", r)
            .set("fill", colour)
    }

    /// A segment between data points.
    pub fn segment(&self, a: [f64; 2], b: [f64; 2], colour: &str, width: f64) -> Line {
        Line::new()
            .set("x1", format!("{:.2}", self.px(a[0])))
            .set("y1", format!("{:.2}", self.py(a[1])))
            .set("x2", format!("{:.2}", self.px(b[0])))
            .set("y2", format!("{:.2}", self.py(b[1])))
            .set("stroke", colour)
            .set("stroke-width", width)
    }

    /// Text at a data point.
    pub fn text(&self, p: [f64; 2], s: &str, size: f64, anchor: &str) -> Text {
        label([self.px(p[0]), self.py(p[1])], s, size, anchor)
    }
}

/// Text at a pixel position.
pub(crate) fn label(p: [f64; 2], s: &str, size: f64, anchor: &str) -> Text {
    Text::new(s)
        .set("x", format!("{:.2}", p[0]))
        .set("y", format!("{:.2}", p[1]))
        .set("font-size", size)
        .set("font-family", "sans-serif")
        .set("text-anchor", anchor)
}

/// A canvas of `width` × `height` px with a white background, a title and an
/// accessible `<title>`.
pub(crate) fn canvas(width: f64, height: f64, title: &str) -> Document {
    Document::new()
        .set("width", width)
        .set("height", height)
        .set("viewBox", (0, 0, width, height))
        .add(Title::new(title))
        .add(
            Rectangle::new()
                .set("width", width)
                .set("height", height)
                .set("fill", "white"),
        )
        .add(label([width / 2.0, 22.0], title, 15.0, "middle").set("font-weight", "bold"))
}

/// A colour of the ramp from dark blue (`t = 0`) over green to yellow
/// (`t = 1`), close to viridis; `t` is clamped to [0, 1].
pub(crate) fn ramp(t: f64) -> String {
    const STOPS: [[f64; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let f = t * (STOPS.len() - 1) as f64;
    let i = (f.floor() as usize).min(STOPS.len() - 2);
    let a = f - i as f64;
    let c: Vec<u8> = (0..3)
        .map(|k| (STOPS[i][k] + a * (STOPS[i + 1][k] - STOPS[i][k])).round() as u8)
        .collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// A legend entry: a swatch and its text at a pixel position.
pub(crate) fn legend(p: [f64; 2], colour: &str, text: &str) -> Group {
    Group::new()
        .add(
            Rectangle::new()
                .set("x", p[0])
                .set("y", p[1] - 9.0)
                .set("width", 12)
                .set("height", 10)
                .set("fill", colour),
        )
        .add(label([p[0] + 16.0, p[1]], text, 11.0, "start"))
}

/// A length that reads well on a scale bar: 1, 2 or 5 × 10ⁿ not above `max`.
pub(crate) fn nice_length(max: f64) -> f64 {
    let mag = 10f64.powf(max.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|v| *v <= max)
        .unwrap_or(mag)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_nice_and_inside() {
        let t = ticks(Range { lo: -0.13, hi: 2.7 }, 6.0);
        assert_eq!(t, vec![0.0, 0.5, 1.0, 1.5, 2.0, 2.5]);
        assert_eq!(fmt_tick(0.5, 0.5), "0.5");
        assert_eq!(fmt_tick(-0.0, 1.0), "0");
    }

    #[test]
    fn equal_aspect_keeps_units_square() {
        let p = Plot::new(
            [0.0, 0.0, 400.0, 100.0],
            Range { lo: 0.0, hi: 10.0 },
            Range { lo: 0.0, hi: 10.0 },
            true,
            false,
        );
        let sx = p.scale_x();
        let sy = p.area[3] / p.y.span();
        assert!((sx - sy).abs() < 1e-9);
    }

    #[test]
    fn ramp_ends() {
        assert_eq!(ramp(0.0), "#440154");
        assert_eq!(ramp(1.0), "#fde725");
        assert_eq!(ramp(f64::NAN), "#440154");
        assert_eq!(nice_length(3.7), 2.0);
    }
}
