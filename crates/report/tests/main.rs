//! The figures from plain data: element counts, and typed errors on bad
//! input.

mod never_panics;

use weldscan_report::{
    BoardOutline, CameraData, CornerResidual, FieldSample, Frustum, GrooveData, HandEyeData, LaserData, LaserViewData,
    ProfileData, ReportError, SeamSample, ViewBar, camera_figures, groove_figures, hand_eye_figures, laser_figures,
};

fn count(svg: &str, class: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("SVG is XML");
    doc.descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .count()
}

fn bars(n: usize) -> Vec<ViewBar> {
    (0..n)
        .map(|i| ViewBar {
            label: (i + 1).to_string(),
            value: 0.1 + 0.01 * i as f64,
            left_out: (i == 2).then(|| "too far off".to_string()),
        })
        .collect()
}

fn camera() -> CameraData {
    CameraData {
        image_size: (640, 480),
        views: bars(4),
        residuals: (0..40)
            .map(|k| CornerResidual {
                view: k % 4,
                pixel: [10.0 * k as f64, 5.0 * k as f64],
                residual: [0.1, -0.05],
            })
            .collect(),
        distortion: vec![FieldSample {
            pixel: [100.0, 100.0],
            displacement: [-2.0, -1.5],
        }],
        boards: vec![BoardOutline {
            label: "1".into(),
            corners: vec![[10.0, 10.0], [200.0, 10.0], [200.0, 150.0], [10.0, 150.0]],
            left_out: false,
        }],
    }
}

#[test]
fn camera_and_hand_eye_figures_hold_their_elements() {
    let f = camera_figures(&camera()).unwrap();
    assert_eq!(f.len(), 4);
    assert_eq!(count(&f[0].svg, "bar"), 4);
    assert_eq!(count(&f[0].svg, "reason"), 1);
    assert_eq!(count(&f[1].svg, "arrow"), 40);
    assert_eq!(count(&f[1].svg, "scale-bar"), 1);
    assert_eq!(count(&f[2].svg, "arrow"), 1);
    assert_eq!(count(&f[3].svg, "board"), 1);
    let h = hand_eye_figures(&HandEyeData { views: bars(7) }).unwrap();
    assert_eq!(count(&h[0].svg, "bar"), 7);
    assert_eq!(count(&h[0].svg, "value"), 7);
}

#[test]
fn laser_and_groove_figures_hold_their_elements() {
    let data = LaserData {
        views: (0..3)
            .map(|i| LaserViewData {
                label: i.to_string(),
                left_out: (i == 1).then(|| "outlier".to_string()),
                residuals: (0..50).map(|k| [k as f64, 0.01 * (k as f64).sin()]).collect(),
            })
            .collect(),
        frustum: Frustum {
            fx: 1000.0,
            fy: 1000.0,
            cx: 320.0,
            cy: 240.0,
            image_size: (640, 480),
            depth_mm: (0.0, 600.0),
        },
        plane_normal: [0.0, -0.5f64.sqrt(), 0.5f64.sqrt()],
        plane_distance_mm: 300.0,
    };
    let f = laser_figures(&data).unwrap();
    assert_eq!(count(&f[0].svg, "view"), 3);
    assert_eq!(count(&f[0].svg, "reason"), 1);
    assert_eq!(count(&f[1].svg, "plane"), 2);
    let g = groove_figures(&GrooveData {
        profiles: vec![ProfileData {
            label: "p".into(),
            points: (0..100)
                .map(|k| [k as f64 - 50.0, -(10.0 - (k as f64 - 50.0).abs()).max(0.0)])
                .collect(),
            flanks: vec![[[-10.0, 0.0], [0.0, -10.0]], [[0.0, -10.0], [10.0, 0.0]]],
            edges: vec![[-10.0, 0.0], [10.0, 0.0]],
            root: Some([0.0, -10.0]),
            gap: Some([[-1.0, -9.0], [1.0, -9.0]]),
            parameters: vec![("top width".into(), "20.00 mm".into())],
        }],
        seam: (0..10)
            .map(|k| SeamSample {
                position: [0.0, k as f64],
                annotation: if k == 5 { "w 20".into() } else { String::new() },
            })
            .collect(),
        cloud: (0..400)
            .map(|k| [(k % 20) as f64, (k / 20) as f64, (k % 7) as f64])
            .collect(),
        height_map_cells: 20,
    })
    .unwrap();
    assert_eq!(g.len(), 3);
    assert_eq!(count(&g[0].svg, "point"), 100);
    assert_eq!(count(&g[0].svg, "flank"), 2);
    assert_eq!(count(&g[0].svg, "gap"), 1);
    assert_eq!(count(&g[1].svg, "annotated"), 1);
    assert_eq!(count(&g[2].svg, "cell"), 400);
}

#[test]
fn bad_input_gives_typed_errors() {
    assert!(matches!(
        hand_eye_figures(&HandEyeData::default()),
        Err(ReportError::Empty { .. })
    ));
    let mut nan = bars(3);
    nan[1].value = f64::NAN;
    assert!(matches!(
        hand_eye_figures(&HandEyeData { views: nan }),
        Err(ReportError::NonFinite { .. })
    ));
    let mut c = camera();
    c.image_size = (0, 480);
    assert!(matches!(camera_figures(&c), Err(ReportError::OutOfRange { .. })));
    let mut c = camera();
    c.residuals[3].residual[0] = f64::INFINITY;
    assert!(matches!(camera_figures(&c), Err(ReportError::NonFinite { .. })));
    let mut c = camera();
    c.distortion.clear();
    assert!(matches!(camera_figures(&c), Err(ReportError::Empty { .. })));
    let empty = GrooveData::default();
    assert!(matches!(groove_figures(&empty), Err(ReportError::Empty { .. })));
    let g = GrooveData {
        profiles: vec![ProfileData {
            label: "p".into(),
            points: vec![[0.0, 0.0], [1.0, 1.0]],
            ..Default::default()
        }],
        seam: vec![SeamSample {
            position: [0.0, 0.0],
            annotation: String::new(),
        }],
        cloud: vec![[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]],
        height_map_cells: 1,
    };
    assert!(matches!(groove_figures(&g), Err(ReportError::OutOfRange { .. })));
    let frustum = Frustum {
        fx: -1.0,
        fy: 1.0,
        cx: 0.0,
        cy: 0.0,
        image_size: (10, 10),
        depth_mm: (0.0, 1.0),
    };
    let l = LaserData {
        views: vec![LaserViewData {
            label: "1".into(),
            left_out: None,
            residuals: vec![[0.0, 0.0]],
        }],
        frustum,
        plane_normal: [0.0, 0.0, 1.0],
        plane_distance_mm: 1.0,
    };
    assert!(matches!(laser_figures(&l), Err(ReportError::OutOfRange { .. })));
}
