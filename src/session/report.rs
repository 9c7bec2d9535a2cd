//! The main job on a session: calibrate (or load a calibration), scan,
//! measure, and the JSON / text report of `scan_groove`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use nalgebra::Isometry3;
use serde_json::json;
use weldscan_groove::{ClassUndecided, GrooveError, GrooveParameter, Joint, PointCloud, SeamReport};

use super::{CalibrateParams, PlausibilityParams, Session, SessionOverrides, calibrate_session};
use crate::Error;
use crate::pipeline::{Calibration, Scanner};

/// Known groove values to print beside the measurement.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Where they come from.
    pub source: String,
    /// By JSON name (`thickness_mm`, `left_bevel_deg`, …).
    pub values: BTreeMap<String, f64>,
}

impl Reference {
    /// `{"source": …, name: value, …}`.
    pub fn to_json(&self) -> serde_json::Value {
        let mut m = serde_json::Map::new();
        m.insert("source".into(), json!(self.source));
        for (k, v) in &self.values {
            m.insert(k.clone(), json!(v));
        }
        serde_json::Value::Object(m)
    }
}

/// A measured scan of a session.
#[derive(Debug, Clone)]
pub struct SessionScan {
    /// The snaps' numbers, in the order of the cloud's and report's snaps.
    pub snap_ids: Vec<usize>,
    /// The assembled cloud.
    pub cloud: PointCloud,
    /// The groove per snap and over the scan.
    pub report: SeamReport,
}

impl SessionScan {
    /// Snaps that gave a groove or fillet.
    pub fn measured(&self) -> usize {
        self.report.profiles.iter().filter(|p| p.is_ok()).count()
    }
}

impl Scanner {
    /// Reads a session's scan (poses and profiles from its source, paired
    /// by number), assembles and measures it. Errors with
    /// [`Error::NoProfileMeasured`] when no snap gives a groove, and with
    /// [`Error::ImageSizeMismatch`] when the scan images are not the
    /// calibrated camera's size ([`Error::PointsCameraMismatch`] for the
    /// camera that made scan points).
    pub fn scan_session(&self, session: &Session) -> Result<SessionScan, Error> {
        self.scan_session_checked(session, &PlausibilityParams::default(), Path::new("the calibration"))
    }

    /// [`Scanner::scan_session`] with the flange-translation gate's
    /// settings and the calibration's file named in image-size errors.
    pub fn scan_session_checked(
        &self,
        session: &Session,
        plausibility: &PlausibilityParams,
        calibration_file: &Path,
    ) -> Result<SessionScan, Error> {
        let snaps = session.scan_snaps(plausibility)?;
        let profiles = session.scan_profiles(&snaps, &self.calibration.sensor.camera, calibration_file)?;
        let poses: Vec<Isometry3<f64>> = snaps.iter().map(|s| s.base_from_flange).collect();
        let cloud = self.assemble(&poses, &profiles)?;
        if cloud.points.is_empty() {
            return Err(Error::NoProfileMeasured {
                snaps: snaps.len(),
                first_error: "no stripe pixel gave a point".into(),
            });
        }
        let report = self.measure(&cloud, &poses)?;
        let scan = SessionScan {
            snap_ids: snaps.iter().map(|s| s.id).collect(),
            cloud,
            report,
        };
        if scan.measured() == 0 {
            let first_error = scan
                .report
                .profiles
                .iter()
                .find_map(|p| p.as_ref().err().map(|e| e.to_string()))
                .unwrap_or_else(|| "none".into());
            return Err(Error::NoProfileMeasured {
                snaps: scan.report.profiles.len(),
                first_error,
            });
        }
        Ok(scan)
    }
}

/// What `scan_groove --data DIR` does, as settings.
#[derive(Debug, Clone, Default)]
pub struct ScanGrooveOptions {
    /// The session folder.
    pub data: PathBuf,
    /// Flags overriding the manifest.
    pub overrides: SessionOverrides,
    /// Scan with this saved calibration (bundle) instead of calibrating.
    pub calibration: Option<PathBuf>,
    /// Calibration settings.
    pub params: CalibrateParams,
}

/// The outcome of [`scan_groove`].
#[derive(Debug, Clone)]
pub struct GrooveRun {
    /// The calibration used.
    pub calibration: Calibration,
    /// The `calibration` block of the JSON report.
    pub figures: serde_json::Value,
    /// The measured scan.
    pub scan: SessionScan,
    /// Known values, if the session has any.
    pub reference: Option<Reference>,
}

/// The main job on a session folder: calibrates from its board views (or
/// loads `options.calibration`), scans and measures.
pub fn scan_groove(options: &ScanGrooveOptions) -> Result<GrooveRun, Error> {
    let session = Session::open(&options.data, &options.overrides)?;
    let (calibration, figures, file) = match &options.calibration {
        Some(path) => {
            let c = Calibration::load(path)?;
            let i = c.sensor.camera.intrinsics;
            let n = c.sensor.plane.normal;
            let t = c.flange_from_camera.translation.vector;
            let figures = json!({"source": path.display().to_string(),
                "camera": {"fx": i.fx, "fy": i.fy, "cx": i.cx, "cy": i.cy, "distortion": c.sensor.camera.distortion.to_array(),
                           "image_size": [c.sensor.camera.image_size.0, c.sensor.camera.image_size.1]},
                "laser_plane": {"normal": [n.x, n.y, n.z], "distance_mm": c.sensor.plane.distance},
                "hand_eye": {"translation_mm": [t.x, t.y, t.z]}});
            (c, figures, path.clone())
        }
        None => {
            let cal = calibrate_session(&session, &options.params)?;
            (cal.calibration, cal.figures(), session.dir.join("calibration"))
        }
    };
    let scanner = Scanner::new(calibration);
    let scan = scanner.scan_session_checked(&session, &options.params.plausibility, &file)?;
    Ok(GrooveRun {
        calibration,
        figures,
        scan,
        reference: session.reference()?,
    })
}

/// A parameter's name for the text report: `thickness (mm)`, `left bevel (°)`.
fn label(p: GrooveParameter) -> String {
    let key = p.key();
    let (name, unit) = [("_mm2", "mm²"), ("_mm", "mm"), ("_deg", "°")]
        .into_iter()
        .find_map(|(suffix, unit)| key.strip_suffix(suffix).map(|n| (n, unit)))
        .unwrap_or((key, ""));
    format!("{} ({unit})", name.replace('_', " "))
}

/// The median fields of the report: (parameter, median in its JSON unit).
fn medians(report: &SeamReport) -> impl Iterator<Item = (GrooveParameter, Option<f64>)> + '_ {
    GrooveParameter::ALL
        .into_iter()
        .map(|p| (p, report.stats.get(&p).map(|s| s.median)))
}

impl GrooveRun {
    /// The median over the profiles of a parameter, by JSON name
    /// (`thickness_mm`, `left_bevel_deg`, …; degrees for angles).
    pub fn median(&self, key: &str) -> Option<f64> {
        let p = GrooveParameter::from_key(key)?;
        self.scan.report.stats.get(&p).map(|s| s.median)
    }

    /// The JSON report of `scan_groove --json`.
    pub fn to_json(&self) -> serde_json::Value {
        let r = &self.scan;
        let ids = &r.snap_ids;
        let per: Vec<_> = r
            .report
            .profiles
            .iter()
            .enumerate()
            .map(|(k, p)| profile_json(ids[k], p))
            .collect();
        let v3 = |v: &nalgebra::Vector3<f64>| [v.x, v.y, v.z];
        let seam: Vec<_> = r
            .report
            .seam
            .iter()
            .map(|p| {
                json!({"snap": ids.get(p.snap).copied().unwrap_or(p.snap + 1), "root_mm": v3(&p.root.coords), "smoothed_root_mm": v3(&p.smoothed_root.coords),
                    "centre_mm": v3(&p.centre.coords), "tangent": v3(&p.tangent), "normal": v3(&p.normal),
                    "bisector": v3(&p.bisector), "off_seam": p.off_seam})
            })
            .collect();
        let mut m = serde_json::Map::new();
        for (p, v) in medians(&r.report) {
            m.insert(p.key().into(), json!(v));
        }
        m.insert("profiles_measured".into(), json!(r.measured()));
        m.insert("profiles".into(), json!(per));
        m.insert("seam".into(), json!(seam));
        m.insert("points".into(), json!(r.cloud.points.len()));
        m.insert("calibration".into(), self.figures.clone());
        m.insert(
            "reference".into(),
            self.reference
                .as_ref()
                .map_or(serde_json::Value::Null, Reference::to_json),
        );
        serde_json::Value::Object(m)
    }

    /// The text report of `scan_groove` (without `--json`).
    pub fn to_text(&self) -> String {
        use std::fmt::Write as _;
        let r = &self.scan;
        let mut s = String::new();
        let _ = writeln!(s, "calibration: {}", self.figures);
        let _ = writeln!(
            s,
            "{} of {} profiles with a groove, {} points",
            r.measured(),
            r.report.profiles.len(),
            r.cloud.points.len()
        );
        let _ = writeln!(
            s,
            "{:<20} {:>12} {:>12}",
            "median over profiles", "measured", "reference"
        );
        let fmt = |v: Option<f64>| v.map_or("-".to_string(), |x| format!("{x:.3}"));
        for (p, v) in medians(&r.report) {
            let reference = self.reference.as_ref().and_then(|x| x.values.get(p.key()).copied());
            if v.is_some() || reference.is_some() {
                let _ = writeln!(s, "{:<20} {:>12} {:>12}", label(p), fmt(v), fmt(reference));
            }
        }
        if let Some(x) = &self.reference {
            let _ = writeln!(s, "reference: {}", x.source);
        }
        s
    }
}

/// One profile of `scan_groove --json`: its snap id, class and parameters
/// (or its error).
fn profile_json(snap: usize, p: &Result<Joint, GrooveError>) -> serde_json::Value {
    match p {
        Ok(Joint::Fillet(f)) => {
            json!({"snap": snap, "class": "Fillet", "corner_mm": [f.corner.x, f.corner.y],
            "included_angle_deg": f.included_angle.to_degrees(), "bisector": [f.bisector.x, f.bisector.y],
            "standard_errors": {"corner_mm": f.corner_standard_error,
                                "included_angle_deg": f.included_angle_standard_error.to_degrees()}})
        }
        Ok(Joint::Groove(m)) => {
            let mut o = serde_json::Map::new();
            o.insert("snap".into(), json!(snap));
            o.insert("class".into(), json!(format!("{:?}", m.class)));
            if let Some(ClassUndecided::RootUnderFill { or }) = m.class_undecided() {
                o.insert(
                    "class_undecided".into(),
                    json!({"reason": "root_under_fill", "or": format!("{or:?}")}),
                );
            }
            let mut se = serde_json::Map::new();
            for p in GrooveParameter::ALL {
                o.insert(p.key().into(), json!(m.value(p)));
                if let Some(e) = m.standard_error(p) {
                    se.insert(p.key().into(), json!(e));
                }
            }
            o.insert("standard_errors".into(), serde_json::Value::Object(se));
            serde_json::Value::Object(o)
        }
        Err(e) => json!({"snap": snap, "error": e.to_string()}),
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::Point2;
    use weldscan_groove::{GrooveParams, measure_profile};

    use super::*;

    /// A groove 20 mm wide at the top, flanks 30° from the plate normal,
    /// filled flat 8 mm deep, sampled every 0.19 mm; the plates 20 mm thick
    /// on a table seen beyond ±45 mm, or with no support in view.
    fn filled_v(table: bool) -> Joint {
        let t = 30f64.to_radians().tan();
        let pts: Vec<Point2<f64>> = (0..632)
            .map(|k| -60.0 + 0.19 * k as f64)
            .filter_map(|s: f64| {
                let h = if s.abs() > 45.0 {
                    table.then_some(-20.0)?
                } else if s.abs() >= 10.0 {
                    0.0
                } else {
                    (-(10.0 - s.abs()) / t).max(-8.0)
                };
                Some(Point2::new(s, h))
            })
            .collect();
        Joint::Groove(measure_profile(&pts, &GrooveParams::default()).unwrap())
    }

    #[test]
    fn an_undecided_class_is_in_the_profiles_json_and_a_decided_one_is_not() {
        let open = profile_json(3, &Ok(filled_v(false)));
        assert_eq!(open["snap"], 3);
        assert_eq!(open["class"], "SingleV");
        assert_eq!(open["class_undecided"]["reason"], "root_under_fill");
        assert_eq!(open["class_undecided"]["or"], "U");
        let decided = profile_json(4, &Ok(filled_v(true)));
        assert_eq!(decided["class"], "SingleV");
        assert!(decided.get("class_undecided").is_none(), "{decided}");
        assert!(decided["top_width_mm"].as_f64().is_some_and(|w| (w - 20.0).abs() < 0.2));
    }
}
