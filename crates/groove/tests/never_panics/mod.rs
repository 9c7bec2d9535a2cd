//! No argument values make the public functions panic (issue #17): any
//! settings (each field in turn NaN, infinite, zero, negative or huge);
//! profiles that are empty, one point, collinear, NaN or a real groove with
//! stray samples; clouds and pose lists that do not match; any PCD bytes.

use std::path::Path;

use nalgebra::{Isometry3, Point2, Vector3};
use proptest::prelude::*;
use weldscan_groove::*;
use weldscan_testkit::{wild, wild_point2 as p2, wild_pose_axis_angle};

/// The defaults with up to three fields set to odd values.
fn params() -> impl Strategy<Value = GrooveParams> {
    prop::collection::vec((0usize..24, wild(), 0usize..2000), 0..4).prop_map(|changes| {
        let mut p = GrooveParams::default();
        for (field, v, n) in changes {
            match field {
                0 => p.line_threshold_mm = v,
                1 => p.min_segment_points = n % 30,
                2 => p.max_gap_mm = v,
                3 => p.flat_angle = v,
                4 => p.max_segments = n % 30,
                5 => p.seed = n as u64,
                6 => p.corner_trim_mm = v,
                7 => p.end_hole_mm = v,
                8 => p.max_bevel_root_gap_mm = v,
                9 => p.min_root_gap_mm = v,
                10 => p.ransac_points = n,
                11 => p.support_band_mm = v,
                12 => p.rib_prominence_mm = v,
                13 => p.rib_window_mm = v,
                14 => p.seam_threshold_mm = v,
                15 => p.seam_window_mm = v,
                16 => p.top_band_mm = v,
                17 => p.end_turn_angle = v,
                18 => p.fillet_angle_range.0 = v,
                19 => p.fillet_angle_range.1 = v,
                20 => p.min_segment_points = n,
                21 => p.max_segments = n,
                _ => {}
            }
        }
        p
    })
}

/// A V groove (45° flanks, 10 mm deep) over a support, sampled every
/// `step` mm, offset and tilted.
fn v_groove(step: f64, shift: f64, tilt: f64) -> Vec<Point2<f64>> {
    let n = (120.0 / step) as usize;
    (0..=n)
        .map(|i| {
            let s = -60.0 + i as f64 * step;
            let h = if s.abs() > 40.0 {
                -15.0
            } else if s.abs() < 10.0 {
                -10.0 + s.abs()
            } else {
                0.0
            };
            Point2::new(s + shift, h + tilt * s)
        })
        .collect()
}

/// Profiles: odd point lists, or a groove with a few samples replaced.
fn profile() -> impl Strategy<Value = Vec<Point2<f64>>> {
    prop_oneof![
        prop::collection::vec(p2(), 0..6),
        (p2(), p2(), 0usize..200).prop_map(|(a, b, n)| (0..n).map(|i| a + (b - a) * (i as f64 / 200.0)).collect()),
        (p2(), 0usize..50).prop_map(|(a, n)| vec![a; n]),
        (
            0.1..2.0f64,
            -20.0..20.0f64,
            -0.3..0.3f64,
            prop::collection::vec((0usize..1200, p2()), 0..4)
        )
            .prop_map(|(step, shift, tilt, stray)| {
                let mut pts = v_groove(step, shift, tilt);
                for (i, p) in stray {
                    let k = i % pts.len();
                    pts[k] = p;
                }
                pts
            }),
    ]
}

fn pose() -> impl Strategy<Value = Isometry3<f64>> {
    prop_oneof![
        3 => (-100.0..100.0f64).prop_map(|x| Isometry3::translation(x, 0.0, 0.0)),
        1 => wild_pose_axis_angle(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn profile_measurement_never_panics(points in profile(), params in params()) {
        let _ = segment_profile(&points, &params);
        let _ = measure_profile(&points, &params);
        let _ = measure_fillet(&points, &params);
        let _ = classify_profile(&points, &params);
    }

    #[test]
    fn scans_never_panic(
        snaps in prop::collection::vec(
            (prop::collection::vec((0.0..2047.0f64, 0.0..1087.0f64), 0..40), prop::option::of(p2())),
            0..4,
        ),
        poses in prop::collection::vec(pose(), 0..5),
        flange_from_camera in pose(),
        params in params(),
        up in (wild(), wild(), wild()),
        planes in prop::collection::vec(wild(), 9),
        (min_points, max_planes) in (0usize..50, 0usize..4),
    ) {
        let profiles: Vec<Vec<Point2<f64>>> = snaps
            .iter()
            .map(|(px, bad)| px.iter().map(|&(u, v)| Point2::new(u, v)).chain(*bad).collect())
            .collect();
        let s = super::sensor();
        let Ok(cloud) = assemble(&s, &flange_from_camera, &poses, &profiles) else { return Ok(()) };
        let _ = (cloud.indices_by_snap(), cloud.snaps(), cloud.snap_points(poses.len()));
        let _ = measure_scan(&cloud, &s.plane, &poses, &params);
        let _ = measure_scan(&cloud, &s.plane, &poses[..poses.len() / 2], &params);
        let plane_params = PlaneMethodParams {
            threshold_mm: planes[0],
            min_points,
            max_planes,
            horizontal_angle: planes[1],
            max_flank_angle: planes[2],
            support_band_mm: planes[3],
            top_band_mm: planes[4],
            rib_prominence_mm: planes[5],
            rib_window_mm: planes[6],
        };
        let _ = measure_planes(&cloud, &Vector3::new(up.0, up.1, up.2), &plane_params);
        let _ = measure_planes(&cloud, &Vector3::new(up.0, up.1, up.2), &PlaneMethodParams::default());
    }

    /// A valid header with a mangled line, or any bytes.
    #[test]
    fn pcd_parsing_never_panics(
        bytes in prop::collection::vec(any::<u8>(), 0..200),
        line in 0usize..12,
        replacement in "[ -~]{0,20}",
        binary in any::<bool>(),
    ) {
        let _ = parse_pcd(&bytes, Path::new("random.pcd"));
        let mut header = vec![
            "# .PCD v0.7".to_string(),
            "VERSION 0.7".into(),
            "FIELDS x y z snap".into(),
            "SIZE 4 4 4 4".into(),
            "TYPE F F F U".into(),
            "COUNT 1 1 1 1".into(),
            "WIDTH 2".into(),
            "HEIGHT 1".into(),
            "VIEWPOINT 0 0 0 1 0 0 0".into(),
            "POINTS 2".into(),
            format!("DATA {}", if binary { "binary" } else { "ascii" }),
        ];
        if line < header.len() {
            header[line] = replacement.clone();
        }
        let mut file = header.join("\n").into_bytes();
        file.push(b'\n');
        if binary {
            file.extend(&bytes[..bytes.len().min(32)]);
        } else {
            file.extend(format!("1 2 3 0\n{replacement}\n").bytes());
        }
        let _ = parse_pcd(&file, Path::new("mangled.pcd"));
    }
}

#[cfg(feature = "cad")]
proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn cad_comparison_never_panics(
        points in prop::collection::vec((wild(), wild(), wild()), 0..6),
        vertices in prop::collection::vec((wild(), wild(), wild()), 0..5),
        triangles in prop::collection::vec((0u32..6, 0u32..6, 0u32..6), 0..4),
        pose in pose(),
        (iterations, trim_mm) in (0usize..5, wild()),
    ) {
        let p = |v: &[(f64, f64, f64)]| v.iter().map(|&(x, y, z)| nalgebra::Point3::new(x, y, z)).collect::<Vec<_>>();
        let t: Vec<[u32; 3]> = triangles.iter().map(|&(a, b, c)| [a, b, c]).collect();
        let _ = compare_with_mesh(&p(&points), &p(&vertices), &t, &pose, &CadParams { iterations, trim_mm });
    }
}
