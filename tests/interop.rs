//! Files other tools read: OpenCV FileStorage and ROS camera_info YAML
//! (golden files written by OpenCV itself, tests/golden/), hand-eye YAML,
//! quaternion pose files, PCD point clouds.

use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Point3, Vector3};
use rand::rngs::Xoshiro256PlusPlus as StdRng;
use rand::{RngExt, SeedableRng};
use weldscan::calibration_file::CameraFile;
use weldscan::formats::{
    CameraFormat, camera_to_string, hand_eye_from_yaml, hand_eye_to_yaml, parse_camera, parse_quaternion_poses,
    to_opencv_yaml, to_ros_yaml,
};
use weldscan::groove::{PcdEncoding, PointCloud, ScanPoint, parse_pcd};
use weldscan::recording::{PoseLayout, parse_robot_poses_scaled};

fn golden(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name)
}

/// The camera `tests/golden/make_opencv_golden.py` writes.
fn golden_camera() -> CameraFile {
    CameraFile {
        format: "weldscan-camera".into(),
        version: 1,
        image_size: [2048, 1088],
        fx: 3026.4127,
        fy: 3029.8123,
        cx: 1038.7781,
        cy: 569.4512,
        skew: 0.25,
        distortion: [-0.046812, 0.370345, 0.000123, -0.000456, -1.234567],
        mean_reprojection_error_px: Some(0.1934),
    }
}

#[test]
fn opencv_golden_files_read_back() {
    // Written by cv2.FileStorage (OpenCV 4: `%YAML:1.0`; OpenCV 5: `%YAML 1.2`),
    // distortion as 1x5 and 5x1; OpenCV prints 17 significant digits, which
    // parse back to the same f64.
    for name in [
        "opencv4_camera.yml",
        "opencv4_camera_5x1.yml",
        "opencv5_camera.yml",
        "opencv5_camera_5x1.yml",
    ] {
        let path = golden(name);
        let file = CameraFile::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(file, golden_camera(), "{name}");
        assert_eq!(
            CameraFormat::detect(&std::fs::read_to_string(&path).unwrap()),
            CameraFormat::OpenCv
        );
        file.camera().unwrap();
    }
}

/// Rewrites the writer's golden files; run by hand when the writer changes
/// on purpose (`cargo test --test main bless_writer_golden -- --ignored`),
/// then check them in OpenCV (`make_opencv_golden.py --check`).
#[test]
#[ignore]
fn bless_writer_golden() {
    std::fs::write(golden("weldscan_camera.yml"), to_opencv_yaml(&golden_camera())).unwrap();
    std::fs::write(golden("ros_camera_info.yaml"), to_ros_yaml(&golden_camera())).unwrap();
}

#[test]
fn opencv_writer_matches_golden() {
    // `weldscan_camera.yml` is what the OpenCV script loads with cv2.FileStorage
    // (`make_opencv_golden.py --check`); it must stay what the writer writes.
    let text = to_opencv_yaml(&golden_camera());
    assert_eq!(text, std::fs::read_to_string(golden("weldscan_camera.yml")).unwrap());
    assert!(
        text.starts_with("%YAML:1.0\n---\nimage_width: 2048\nimage_height: 1088\ncamera_matrix: !!opencv-matrix\n")
    );
    assert_eq!(parse_camera(&text, Path::new("w.yml")).unwrap(), golden_camera());
    let ros = to_ros_yaml(&golden_camera());
    assert_eq!(ros, std::fs::read_to_string(golden("ros_camera_info.yaml")).unwrap());
}

#[test]
fn ros_camera_info_has_the_ros_fields_and_round_trips() {
    let text = to_ros_yaml(&golden_camera());
    // A generic YAML parser sees the ROS camera_info field names and shapes.
    let doc = &yaml_rust2::YamlLoader::load_from_str(&text).unwrap()[0];
    assert_eq!(doc["image_width"].as_i64(), Some(2048));
    assert_eq!(doc["image_height"].as_i64(), Some(1088));
    assert_eq!(doc["camera_name"].as_str(), Some("weldscan_camera"));
    assert_eq!(doc["distortion_model"].as_str(), Some("plumb_bob"));
    for (key, rows, cols) in [
        ("camera_matrix", 3, 3),
        ("distortion_coefficients", 1, 5),
        ("rectification_matrix", 3, 3),
        ("projection_matrix", 3, 4),
    ] {
        assert_eq!(doc[key]["rows"].as_i64(), Some(rows), "{key}");
        assert_eq!(doc[key]["cols"].as_i64(), Some(cols), "{key}");
        assert_eq!(
            doc[key]["data"].as_vec().map(Vec::len),
            Some((rows * cols) as usize),
            "{key}"
        );
    }
    assert_eq!(CameraFormat::detect(&text), CameraFormat::Ros);
    let back = parse_camera(&text, Path::new("c.yaml")).unwrap();
    // ROS keeps no reprojection error.
    assert_eq!(
        back,
        CameraFile {
            mean_reprojection_error_px: None,
            ..golden_camera()
        }
    );
}

#[test]
fn every_camera_input_format_is_detected_by_content() {
    let dir = std::env::temp_dir().join(format!("weldscan-interop-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cam = golden_camera();
    for format in CameraFormat::ALL {
        // A misleading extension: detection reads the content.
        let path = dir.join(format!("camera_{format}.txt"));
        std::fs::write(&path, camera_to_string(&cam, format).unwrap()).unwrap();
        let back = CameraFile::load(&path).unwrap();
        assert_eq!(back.camera().unwrap(), cam.camera().unwrap(), "{format}");
    }
    std::fs::remove_dir_all(&dir).ok();
    assert_eq!(CameraFormat::from_path(Path::new("a.JSON")), Some(CameraFormat::Json));
    assert_eq!(CameraFormat::from_path(Path::new("a.yaml")), Some(CameraFormat::OpenCv));
    assert_eq!(CameraFormat::from_path(Path::new("a.txt")), None);
    assert_eq!(
        weldscan::formats::output_format(Path::new("a.yml"), Some(CameraFormat::Ros)),
        CameraFormat::Ros
    );
    assert!("matlab".parse::<CameraFormat>().is_err());
}

#[test]
fn bad_camera_yaml_is_refused_with_a_reason() {
    let good = to_opencv_yaml(&golden_camera());
    let cases = [
        ("", "empty"),
        ("%YAML:1.0\n---\n[unclosed", "YAML"),
        (&good.replace("image_width: 2048\n", ""), "image_width"),
        (
            &good.replace("rows: 3\n   cols: 3", "rows: 2\n   cols: 3"),
            "values for a 2x3",
        ),
        (&good.replace("3026.4127", ".nan"), "finite"),
        (&good.replace("dt: d", "dt: u"), "dt"),
        (
            &good.replace("cols: 5", "cols: 3").replace(
                "[ -0.046812, 0.370345, 0.000123, -0.000456, -1.234567 ]",
                "[ 0.1, 0.2, 0.0 ]",
            ),
            "at least 4",
        ),
        (&good.replace("0.0, 0.0, 1.0 ]", "0.0, 0.0, 2.0 ]"), "0 0 1"),
        (
            &good
                .replace("cols: 5", "cols: 8")
                .replace("-1.234567 ]", "-1.234567, 0.5, 0.0, 0.0 ]"),
            "beyond k3",
        ),
    ];
    for (text, expect) in cases {
        let err = parse_camera(text, Path::new("bad.yml")).expect_err(expect).to_string();
        assert!(err.contains(expect), "{expect:?} not in {err:?}");
    }
    let ros = to_ros_yaml(&golden_camera()).replace("plumb_bob", "equidistant");
    assert!(
        parse_camera(&ros, Path::new("r.yaml"))
            .unwrap_err()
            .to_string()
            .contains("plumb_bob")
    );
    // A camera file with an impossible focal length parses but does not
    // become a camera.
    let neg = good.replace("3026.4127", "-3026.4127");
    assert!(parse_camera(&neg, Path::new("n.yml")).unwrap().camera().is_err());
}

#[test]
fn opencv_rational_model_with_zero_extra_terms_is_read() {
    let text = to_opencv_yaml(&golden_camera())
        .replace("cols: 5", "cols: 8")
        .replace("-1.234567 ]", "-1.234567, 0.0, 0.0, 0.0 ]");
    assert_eq!(parse_camera(&text, Path::new("r8.yml")).unwrap(), golden_camera());
}

fn random_pose(rng: &mut StdRng) -> Isometry3<f64> {
    let t = Vector3::new(
        rng.random_range(-500.0..500.0),
        rng.random_range(-500.0..500.0),
        rng.random_range(-500.0..500.0),
    );
    let axis = Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    );
    Isometry3::new(t, axis * rng.random_range(0.0..3.1))
}

#[test]
fn hand_eye_yaml_round_trips_to_1e_9() {
    let mut rng = StdRng::seed_from_u64(18);
    let mut worst: f64 = 0.0;
    for _ in 0..500 {
        let x = random_pose(&mut rng);
        let text = hand_eye_to_yaml(&x, "flange", "camera");
        let back = hand_eye_from_yaml(&text, Path::new("he.yaml")).unwrap();
        assert_eq!(
            (back.parent_frame.as_str(), back.child_frame.as_str()),
            ("flange", "camera")
        );
        worst = worst.max(
            (back.parent_from_child.to_homogeneous() - x.to_homogeneous())
                .abs()
                .max(),
        );
    }
    eprintln!("hand-eye YAML round trip: worst matrix entry difference {worst:.2e} over 500 seeded poses");
    assert!(worst < 1e-9, "{worst}");
    // easy_handeye's layout, metres.
    let easy = "eye_on_hand: true\ntransformation:\n  qw: 1.0\n  qx: 0.0\n  qy: 0.0\n  qz: 0.0\n  x: 0.01\n  y: -0.02\n  z: 0.15\n";
    let he = hand_eye_from_yaml(easy, Path::new("easy.yaml")).unwrap();
    assert!((he.parent_from_child.translation.vector - Vector3::new(10.0, -20.0, 150.0)).norm() < 1e-12);
    for bad in [
        "translation: {x: 0, y: 0, z: 0}\nrotation: {x: 0, y: 0, z: 0, w: 2}\n",
        "translation: {x: 0, y: 0}\nrotation: {x: 0, y: 0, z: 0, w: 1}\n",
        "rotation: {x: 0, y: 0, z: 0, w: 1}\n",
        "translation: {x: .nan, y: 0, z: 0}\nrotation: {x: 0, y: 0, z: 0, w: 1}\n",
    ] {
        assert!(hand_eye_from_yaml(bad, Path::new("bad.yaml")).is_err(), "{bad}");
    }
}

#[test]
fn quaternion_pose_files_match_the_matrix_layout() {
    let mut rng = StdRng::seed_from_u64(7);
    let poses: Vec<Isometry3<f64>> = (0..20).map(|_| random_pose(&mut rng)).collect();
    let mut quat = String::from("view,x,y,z,qx,qy,qz,qw\n");
    let mut matrix = String::from("view,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n");
    for (i, p) in poses.iter().enumerate() {
        let (t, q) = (p.translation.vector / 1000.0, p.rotation.coords);
        quat.push_str(&format!(
            "{},{},{},{},{},{},{},{}\n",
            i + 1,
            t.x,
            t.y,
            t.z,
            q.x,
            q.y,
            q.z,
            q.w
        ));
        let r = p.rotation.to_rotation_matrix();
        let m = r.matrix();
        matrix.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
            i + 1,
            m[(0, 0)],
            m[(0, 1)],
            m[(0, 2)],
            t.x,
            m[(1, 0)],
            m[(1, 1)],
            m[(1, 2)],
            t.y,
            m[(2, 0)],
            m[(2, 1)],
            m[(2, 2)],
            t.z
        ));
    }
    let a = parse_quaternion_poses(&quat, Path::new("q.csv"), 1000.0).unwrap();
    let b = parse_robot_poses_scaled(&matrix, Path::new("m.csv"), 1000.0).unwrap();
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.id, y.id);
        assert!(
            (x.base_from_flange.to_homogeneous() - y.base_from_flange.to_homogeneous())
                .abs()
                .max()
                < 1e-9
        );
    }
    // Header-less, space separated, 7 columns: rows numbered from 1.
    let bare: String = quat
        .lines()
        .skip(1)
        .map(|l| l.split(',').skip(1).collect::<Vec<_>>().join(" ") + "\n")
        .collect();
    let c = parse_quaternion_poses(&bare, Path::new("bare.txt"), 1000.0).unwrap();
    assert_eq!(c.len(), 20);
    assert_eq!(c[19].id, 20);
    assert!(
        (c[3].base_from_flange.to_homogeneous() - a[3].base_from_flange.to_homogeneous())
            .abs()
            .max()
            < 1e-12
    );
    assert_eq!("quaternion".parse::<PoseLayout>(), Ok(PoseLayout::Quaternion));
    assert!("euler".parse::<PoseLayout>().is_err());
    for bad in [
        "",
        "x,y,z,qx,qy,qz\n0,0,0,0,0,0\n",
        "x,y,z,qx,qy,qz,qw\n",
        "x,y,z,qx,qy,qz,qw\n0,0,0,0,0,0,2\n",
        "x,y,z,qx,qy,qz,qw\n0,0,0,0,0,nan,1\n",
        "x,y,z,qx,qy,qz,qw\n0,0,0,0,0,1\n",
        "1 2 3\n",
    ] {
        assert!(
            parse_quaternion_poses(bad, Path::new("bad.csv"), 1000.0).is_err(),
            "{bad:?}"
        );
    }
    assert!(parse_quaternion_poses(&quat, Path::new("q.csv"), 0.0).is_err());
}

fn sample_cloud(n: usize, seed: u64) -> PointCloud {
    let mut rng = StdRng::seed_from_u64(seed);
    let points = (0..n)
        .map(|i| {
            let p = Point3::new(
                rng.random_range(800.0..1600.0),
                rng.random_range(-400.0..400.0),
                rng.random_range(0.0..900.0),
            );
            ScanPoint {
                base: p,
                camera: p,
                snap: i / 50,
                column: rng.random_range(0.0..2047.0),
            }
        })
        .collect();
    PointCloud {
        points,
        dropouts: vec![0; n.div_ceil(50)],
    }
}

#[test]
fn pcd_round_trips_ascii_and_binary_with_and_without_intensity() {
    let cloud = sample_cloud(400, 3);
    let intensity: Vec<f32> = (0..400).map(|i| (i % 256) as f32).collect();
    for encoding in [PcdEncoding::Ascii, PcdEncoding::Binary] {
        for inten in [None, Some(intensity.as_slice())] {
            let bytes = cloud.to_pcd(encoding, inten).unwrap();
            let text = String::from_utf8_lossy(&bytes).to_string();
            let head = &text[..text.find("DATA").unwrap()];
            assert!(head.contains("VERSION 0.7") && head.contains("WIDTH 400") && head.contains("POINTS 400"));
            assert_eq!(head.contains("intensity"), inten.is_some());
            let back = parse_pcd(&bytes, Path::new("c.pcd")).unwrap();
            assert_eq!(back.len(), 400);
            for (k, (a, b)) in cloud.points.iter().zip(&back).enumerate() {
                // f32 storage: relative 6e-8 of ~1.6 m.
                assert!((a.base - b.base).norm() < 2e-4, "{encoding:?} point {k}");
                assert_eq!(a.snap, b.snap);
                assert!((a.column - b.column).abs() < 1e-3);
                assert_eq!(b.intensity, inten.map(|i| i[k]));
            }
        }
    }
    assert!(cloud.to_pcd(PcdEncoding::Ascii, Some(&[1.0])).is_err());
    let dir = std::env::temp_dir().join(format!("weldscan-pcd-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("c.pcd");
    cloud.write_pcd(&path, PcdEncoding::Binary, None).unwrap();
    assert_eq!(weldscan::groove::read_pcd(&path).unwrap().len(), 400);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn malformed_pcd_is_refused() {
    let good = String::from_utf8(sample_cloud(3, 1).to_pcd(PcdEncoding::Ascii, None).unwrap()).unwrap();
    for (text, expect) in [
        ("", "header ends"),
        (&good.replace("DATA ascii", "DATA binary_compressed"), "DATA"),
        (&good.replace("FIELDS x y z", "FIELDS a b c"), "x, y or z"),
        (&good.replace("POINTS 3", "POINTS 4"), "points for POINTS 4"),
        (&good.replace("SIZE 4 4 4 4 4", "SIZE 4 4 4"), "entries"),
        (&good.replace("TYPE F F F U F", "TYPE F F F X F"), "not read"),
        (&good.replace("COUNT 1 1 1 1 1", "COUNT 1 1 1 3 1"), "COUNT"),
    ] {
        let err = parse_pcd(text.as_bytes(), Path::new("bad.pcd"))
            .expect_err(expect)
            .to_string();
        assert!(err.contains(expect), "{expect:?} not in {err:?}");
    }
    let bin = sample_cloud(3, 1).to_pcd(PcdEncoding::Binary, None).unwrap();
    assert!(parse_pcd(&bin[..bin.len() - 3], Path::new("short.pcd")).is_err());
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    #[test]
    fn readers_never_panic(text in "(%YAML:1.0\n---\n)?[a-z_: \\[\\],.0-9\n-]{0,200}") {
        let _ = parse_camera(&text, Path::new("p.yml"));
        let _ = hand_eye_from_yaml(&text, Path::new("p.yaml"));
        let _ = parse_quaternion_poses(&text, Path::new("p.csv"), 1000.0);
        let _ = parse_pcd(text.as_bytes(), Path::new("p.pcd"));
    }
}
