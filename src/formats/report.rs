//! Report data from calibration and scan results (feature `report`): each
//! `*_section` turns a result into the key figures and pictures of one
//! [`Report`] section; [`write_report`] writes the folder.
//!
//! ```
//! use weldscan::formats::report::{hand_eye_section, write_report};
//! # use weldscan::handeye::{HandEye, ViewStatus};
//! # let views = vec![ViewStatus { used: true, reason: None, turned: false, board_origin_deviation_mm: 0.3, board_rotation_deviation: 0.001 }];
//! # let he = HandEye { flange_from_camera: Default::default(), base_from_board: Default::default(), views, pairs: (1, 0), conditioning: 1.0 };
//! let section = hand_eye_section(&he, &["1".to_string()])?;
//! let dir = std::env::temp_dir().join(format!("weldscan-formats-report-{}", std::process::id()));
//! write_report(&dir, "hand-eye", vec![section])?;
//! assert!(dir.join("index.html").exists());
//! # std::fs::remove_dir_all(&dir).ok();
//! # Ok::<(), weldscan::Error>(())
//! ```

use std::path::Path;

use nalgebra::{Point2, Point3, Vector3};
use weldscan_report::{
    BoardOutline, CameraData, CornerResidual, FieldSample, Frustum, GrooveData, HandEyeData, LaserData, LaserViewData,
    ProfileData, SeamSample, ViewBar, camera_figures, groove_figures, hand_eye_figures, laser_figures,
};
pub use weldscan_report::{Figure, Report, ReportError};

use crate::Error;
use crate::camera::{Calibration, Camera, PlanarView};
use crate::groove::{GrooveParameter, Joint, PointCloud, SeamReport};
use crate::handeye::HandEye;
use crate::laser::PlaneCalibration;

/// One report section: heading, key figures (name, value with unit), pictures.
pub type Section = (String, Vec<(String, String)>, Vec<Figure>);

/// Settings of the report pictures.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportParams {
    /// Distortion-field samples across the image width (2 to 200); rows
    /// follow the aspect ratio.
    pub distortion_grid: usize,
    /// Cross-sections drawn, spread evenly over the measured profiles
    /// (1 to 100).
    pub profiles: usize,
    /// Seam points annotated with their parameters (0 to 50).
    pub seam_annotations: usize,
    /// Height-map cells across the longer side (2 to 2000).
    pub height_map_cells: usize,
}

impl Default for ReportParams {
    fn default() -> Self {
        ReportParams {
            distortion_grid: 16,
            profiles: 4,
            seam_annotations: 6,
            height_map_cells: 75,
        }
    }
}

impl ReportParams {
    /// Checks every field's range.
    pub fn validate(&self) -> Result<(), Error> {
        let check = |what: &'static str, v: usize, lo: usize, hi: usize, expected: &'static str| {
            if (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(Error::Report(ReportError::OutOfRange {
                    what,
                    value: v as f64,
                    expected,
                }))
            }
        };
        check("distortion_grid", self.distortion_grid, 2, 200, "2 to 200")?;
        check("profiles", self.profiles, 1, 100, "1 to 100")?;
        check("seam_annotations", self.seam_annotations, 0, 50, "0 to 50")?;
        check("height_map_cells", self.height_map_cells, 2, 2000, "2 to 2000")
    }
}

fn label_of(labels: &[String], i: usize) -> String {
    labels.get(i).cloned().unwrap_or_else(|| (i + 1).to_string())
}

/// The camera section: reprojection error per view (views flagged as
/// outliers marked left out), corner residuals, distortion field and board
/// outlines. `views` are the calibration's input views, `labels` their names
/// (view numbers from 1 when shorter).
pub fn camera_section(
    cal: &Calibration,
    views: &[PlanarView],
    labels: &[String],
    params: &ReportParams,
) -> Result<Section, Error> {
    params.validate()?;
    let cam = &cal.camera;
    let outlier = |i: usize| cal.outlier_views.contains(&i);
    let bars = cal
        .views
        .iter()
        .enumerate()
        .map(|(i, v)| ViewBar {
            label: label_of(labels, i),
            value: v.mean_error_px,
            left_out: outlier(i).then(|| "mean error stands out from the other views".to_string()),
        })
        .collect();
    let residuals = cal
        .views
        .iter()
        .zip(views)
        .enumerate()
        .flat_map(|(i, (r, v))| {
            r.residuals.iter().zip(&v.image).map(move |(res, px)| CornerResidual {
                view: i,
                pixel: [px.x, px.y],
                residual: [res.x, res.y],
            })
        })
        .collect();
    let mut boards = Vec::new();
    for (i, (pose, v)) in cal.camera_from_board.iter().zip(views).enumerate() {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for o in &v.object {
            lo = [lo[0].min(o.x), lo[1].min(o.y)];
            hi = [hi[0].max(o.x), hi[1].max(o.y)];
        }
        let corners: Vec<[f64; 2]> = [[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]]
            .iter()
            .filter_map(|c| cam.project(&(pose * Point3::new(c[0], c[1], 0.0))).ok())
            .map(|p| [p.x, p.y])
            .collect();
        if corners.len() == 4 {
            boards.push(BoardOutline {
                label: label_of(labels, i),
                corners,
                left_out: outlier(i),
            });
        }
    }
    let data = CameraData {
        image_size: cam.image_size,
        views: bars,
        residuals,
        distortion: distortion_field(cam, params.distortion_grid),
        boards,
    };
    let i = cam.intrinsics;
    let d = cam.distortion;
    let keys = vec![
        ("mean reprojection error".into(), format!("{:.3} px", cal.mean_error_px)),
        ("RMS reprojection error".into(), format!("{:.3} px", cal.rms_error_px)),
        (
            "views".into(),
            format!("{} ({} flagged)", cal.views.len(), cal.outlier_views.len()),
        ),
        ("fx, fy".into(), format!("{:.2}, {:.2} px", i.fx, i.fy)),
        ("cx, cy (0-based)".into(), format!("{:.2}, {:.2} px", i.cx, i.cy)),
        (
            "k1, k2, p1, p2, k3".into(),
            format!("{:.5}, {:.5}, {:.5}, {:.5}, {:.5}", d.k1, d.k2, d.p1, d.p2, d.k3),
        ),
    ];
    Ok(("Camera".into(), keys, camera_figures(&data)?))
}

/// The distortion field on a grid: where distortion moves each ideal pixel.
fn distortion_field(cam: &Camera, across: usize) -> Vec<FieldSample> {
    let (w, h) = (cam.image_size.0 as f64, cam.image_size.1 as f64);
    let down = ((across as f64 * h / w).round() as usize).max(2);
    let i = cam.intrinsics;
    let mut out = Vec::with_capacity(across * down);
    for r in 0..down {
        for c in 0..across {
            let u = (c as f64 + 0.5) * w / across as f64 - 0.5;
            let v = (r as f64 + 0.5) * h / down as f64 - 0.5;
            let y = (v - i.cy) / i.fy;
            let x = (u - i.cx - i.skew * y) / i.fx;
            let xd = cam.distort(x, y);
            let (ud, vd) = (i.fx * xd.x + i.skew * xd.y + i.cx, i.fy * xd.y + i.cy);
            out.push(FieldSample {
                pixel: [u, v],
                displacement: [ud - u, vd - v],
            });
        }
    }
    out
}

/// The laser section: signed residual per stripe point along the line per
/// view (views not used or flagged as outliers marked left out) and the
/// plane in the camera's field of view.
pub fn laser_section(cal: &PlaneCalibration, camera: &Camera, labels: &[String]) -> Result<Section, Error> {
    let n = cal.plane.normal.into_inner();
    // Position along the line: the camera x axis projected into the plane.
    let along = (Vector3::x() - n * n.x).try_normalize(1e-9).unwrap_or_else(Vector3::y);
    let views = cal
        .views
        .iter()
        .enumerate()
        .map(|(i, v)| LaserViewData {
            label: label_of(labels, i),
            left_out: if !v.used {
                Some(format!("too few points on the board ({})", v.points))
            } else if cal.outlier_views.contains(&i) {
                Some(format!("mean residual {:.3} mm stands out", v.mean_abs_residual_mm))
            } else {
                None
            },
            residuals: cal
                .points
                .iter()
                .filter(|(k, _)| *k == i)
                .map(|(_, p)| [p.coords.dot(&along), cal.plane.signed_distance(p)])
                .collect(),
        })
        .collect();
    let far = cal.points.iter().map(|(_, p)| p.z).fold(0.0, f64::max) * 1.3;
    let i = camera.intrinsics;
    let data = LaserData {
        views,
        frustum: Frustum {
            fx: i.fx,
            fy: i.fy,
            cx: i.cx,
            cy: i.cy,
            image_size: camera.image_size,
            depth_mm: (0.0, if far > 0.0 { far } else { 1000.0 }),
        },
        plane_normal: [n.x, n.y, n.z],
        plane_distance_mm: cal.plane.distance,
    };
    let s = &cal.inlier_stats;
    let keys = vec![
        (
            "plane normal (camera frame)".into(),
            format!("({:.5}, {:.5}, {:.5})", n.x, n.y, n.z),
        ),
        ("plane distance".into(), format!("{:.3} mm", cal.plane.distance)),
        (
            "inlier residual mean |r|, RMS, max |r|".into(),
            format!(
                "{:.4}, {:.4}, {:.4} mm ({} points)",
                s.mean_abs, s.rms, s.max_abs, s.count
            ),
        ),
        (
            "views".into(),
            format!("{} ({} flagged)", cal.views.len(), cal.outlier_views.len()),
        ),
    ];
    Ok(("Laser plane".into(), keys, laser_figures(&data)?))
}

/// The hand-eye section: board-origin deviation per view, left-out views
/// with their reasons.
pub fn hand_eye_section(he: &HandEye, labels: &[String]) -> Result<Section, Error> {
    let views = he
        .views
        .iter()
        .enumerate()
        .map(|(i, v)| ViewBar {
            label: label_of(labels, i),
            value: v.board_origin_deviation_mm,
            left_out: (!v.used).then(|| {
                v.reason
                    .as_ref()
                    .map_or_else(|| "left out".to_string(), ToString::to_string)
            }),
        })
        .collect();
    let t = he.flange_from_camera.translation.vector;
    let keys = vec![
        (
            "flange_from_camera translation".into(),
            format!("({:.3}, {:.3}, {:.3}) mm", t.x, t.y, t.z),
        ),
        (
            "views used".into(),
            format!("{} of {}", he.views.iter().filter(|v| v.used).count(), he.views.len()),
        ),
        ("pairs used, left out".into(), format!("{}, {}", he.pairs.0, he.pairs.1)),
    ];
    Ok(("Hand-eye".into(), keys, hand_eye_figures(&HandEyeData { views })?))
}

fn to2(p: &Point2<f64>) -> [f64; 2] {
    [p.x, p.y]
}

/// The groove section: a few cross-sections (points, fitted lines, edges,
/// root, gap, parameters), the seam from above with parameters along it,
/// and the cloud as a height map.
pub fn groove_section(report: &SeamReport, cloud: &PointCloud, params: &ReportParams) -> Result<Section, Error> {
    params.validate()?;
    let measured: Vec<(usize, &crate::groove::GrooveMeasurement)> = report
        .profiles
        .iter()
        .enumerate()
        .filter_map(|(i, p)| match p {
            Ok(Joint::Groove(m)) => Some((i, m)),
            _ => None,
        })
        .collect();
    let pick = |k: usize, of: usize, n: usize| if n <= 1 { 0 } else { k * (of - 1) / (n - 1) };
    let n_prof = params.profiles.min(measured.len());
    let profiles = (0..n_prof)
        .map(|k| {
            let (i, m) = measured[pick(k, measured.len(), n_prof)];
            let points: Vec<[f64; 2]> = m.segments.iter().flat_map(|s| s.points.iter().map(to2)).collect();
            let flanks = m
                .segments
                .iter()
                .filter_map(|s| {
                    let dir = s.line.direction();
                    let foot = |p: &Point2<f64>| {
                        p - s.line.normal.into_inner() * (s.line.normal.dot(&p.coords) - s.line.distance)
                    };
                    let (a, b) = s.points.iter().fold(
                        (None::<(f64, Point2<f64>)>, None::<(f64, Point2<f64>)>),
                        |(lo, hi), p| {
                            let t = dir.dot(&p.coords);
                            let lo = if lo.is_none_or(|(v, _)| t < v) {
                                Some((t, *p))
                            } else {
                                lo
                            };
                            let hi = if hi.is_none_or(|(v, _)| t > v) {
                                Some((t, *p))
                            } else {
                                hi
                            };
                            (lo, hi)
                        },
                    );
                    Some([to2(&foot(&a?.1)), to2(&foot(&b?.1))])
                })
                .collect();
            // Every parameter the joint shows, named and valued as in the
            // JSON (mm, mm², degrees), so new parameters appear here too.
            let mut parameters = vec![("class".to_string(), format!("{:?}", m.class))];
            parameters.extend(
                GrooveParameter::ALL
                    .iter()
                    .filter_map(|&p| m.value(p).map(|v| (p.to_string(), format!("{v:.2}")))),
            );
            ProfileData {
                label: format!("profile {i}"),
                points,
                flanks,
                edges: vec![to2(&m.left_edge), to2(&m.right_edge)],
                root: Some(to2(&m.root)),
                // The gap is drawn level at the flank ends' mid-depth, centred
                // between the edges (the measurement keeps its width, not its ends).
                gap: (m.root_gap > 0.0).then(|| {
                    let h = m.left_edge.y - m.depth;
                    [[m.centre.x - 0.5 * m.root_gap, h], [m.centre.x + 0.5 * m.root_gap, h]]
                }),
                parameters,
            }
        })
        .collect();
    let by_snap = |snap: usize| match report.profiles.get(snap) {
        Some(Ok(Joint::Groove(m))) => Some(m),
        _ => None,
    };
    let n_seam = report.seam.len();
    let n_ann = params.seam_annotations.min(n_seam);
    let annotated: Vec<usize> = (0..n_ann).map(|k| pick(k, n_seam, n_ann)).collect();
    let seam = report
        .seam
        .iter()
        .enumerate()
        .map(|(k, s)| SeamSample {
            position: [s.root.x, s.root.y],
            annotation: match by_snap(s.snap) {
                Some(m) if annotated.contains(&k) => {
                    let v = |p| m.value(p).map_or("-".to_string(), |v| format!("{v:.1}"));
                    format!(
                        "w {} mm, d {} mm",
                        v(GrooveParameter::TopWidth),
                        v(GrooveParameter::Depth)
                    )
                }
                _ => String::new(),
            },
        })
        .collect();
    let data = GrooveData {
        profiles,
        seam,
        cloud: cloud.points.iter().map(|p| [p.base.x, p.base.y, p.base.z]).collect(),
        height_map_cells: params.height_map_cells,
    };
    let mut keys = vec![(
        "profiles measured".into(),
        format!("{} of {}", measured.len(), report.profiles.len()),
    )];
    for (name, st) in &report.stats {
        keys.push((
            format!("{name} (median ± robust σ, JSON units)"),
            format!("{:.3} ± {:.3}", st.median, st.robust_sigma),
        ));
    }
    Ok(("Groove".into(), keys, groove_figures(&data)?))
}

/// Writes the sections as a report folder: every SVG and `index.html`.
pub fn write_report(dir: &Path, title: &str, sections: Vec<Section>) -> Result<(), Error> {
    let mut report = Report::new(title);
    for (heading, keys, figures) in sections {
        report.section(&heading, keys, figures);
    }
    Ok(report.write(dir)?)
}
