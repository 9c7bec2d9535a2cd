//! No data make the figure builders panic (issue #17): NaN, infinite,
//! zero, negative and huge values; empty, single and identical points;
//! any image size and height-map cell count; labels with markup.

use proptest::prelude::*;
use weldscan_report::*;
use weldscan_testkit::wild;

fn xy() -> impl Strategy<Value = [f64; 2]> {
    prop_oneof![(wild(), wild()).prop_map(|(x, y)| [x, y]), Just([1.0, 1.0])]
}

fn xys(max: usize) -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop::collection::vec(xy(), 0..max)
}

fn label() -> impl Strategy<Value = String> {
    prop_oneof![Just(String::new()), Just("<b>&\"'</b>".to_string()), "[ -~]{0,8}"]
}

fn bars() -> impl Strategy<Value = Vec<ViewBar>> {
    prop::collection::vec(
        (label(), wild(), prop::option::of(label())).prop_map(|(label, value, left_out)| ViewBar {
            label,
            value,
            left_out,
        }),
        0..5,
    )
}

fn size() -> impl Strategy<Value = (usize, usize)> {
    prop_oneof![
        Just((640usize, 480usize)),
        (0usize..5, 0usize..5),
        Just((usize::MAX, 1))
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn camera_and_hand_eye_figures_never_panic(
        image_size in size(),
        views in bars(),
        residuals in prop::collection::vec((0usize..6, xy(), xy()), 0..6),
        distortion in prop::collection::vec((xy(), xy()), 0..4),
        boards in prop::collection::vec((label(), xys(5), any::<bool>()), 0..3),
    ) {
        let data = CameraData {
            image_size,
            views: views.clone(),
            residuals: residuals.into_iter().map(|(view, pixel, residual)| CornerResidual { view, pixel, residual }).collect(),
            distortion: distortion.into_iter().map(|(pixel, displacement)| FieldSample { pixel, displacement }).collect(),
            boards: boards.into_iter().map(|(label, corners, left_out)| BoardOutline { label, corners, left_out }).collect(),
        };
        let _ = camera_figures(&data);
        let _ = hand_eye_figures(&HandEyeData { views });
    }

    #[test]
    fn laser_figures_never_panic(
        views in prop::collection::vec((label(), prop::option::of(label()), xys(6)), 0..4),
        f in prop::collection::vec(wild(), 6),
        image_size in size(),
        normal in (wild(), wild(), wild()),
        distance in wild(),
    ) {
        let data = LaserData {
            views: views.into_iter().map(|(label, left_out, residuals)| LaserViewData { label, left_out, residuals }).collect(),
            frustum: Frustum { fx: f[0], fy: f[1], cx: f[2], cy: f[3], image_size, depth_mm: (f[4], f[5]) },
            plane_normal: [normal.0, normal.1, normal.2],
            plane_distance_mm: distance,
        };
        let _ = laser_figures(&data);
    }

    #[test]
    fn groove_figures_never_panic(
        profiles in prop::collection::vec(
            (label(), xys(8), prop::collection::vec((xy(), xy()), 0..3), xys(3), prop::option::of(xy()), prop::option::of((xy(), xy()))),
            0..3,
        ),
        seam in prop::collection::vec((xy(), label()), 0..5),
        cloud in prop::collection::vec((wild(), wild(), wild()), 0..8),
        height_map_cells in prop_oneof![0usize..5, Just(2000usize), Just(usize::MAX)],
        (title, heading) in (label(), label()),
    ) {
        let data = GrooveData {
            profiles: profiles
                .into_iter()
                .map(|(label, points, flanks, edges, root, gap)| ProfileData {
                    label,
                    points,
                    flanks: flanks.into_iter().map(|(a, b)| [a, b]).collect(),
                    edges,
                    root,
                    gap: gap.map(|(a, b)| [a, b]),
                    parameters: vec![("w".into(), "<1>".into())],
                })
                .collect(),
            seam: seam.into_iter().map(|(position, annotation)| SeamSample { position, annotation }).collect(),
            cloud: cloud.into_iter().map(|(x, y, z)| [x, y, z]).collect(),
            height_map_cells,
        };
        let figures = groove_figures(&data).unwrap_or_default();
        let mut report = Report::new(&title);
        report.section(&heading, vec![(title.clone(), heading.clone())], figures);
        let _ = report.index_html();
        let _ = report.figures().count();
    }
}
