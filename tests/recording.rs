//! The recording readers on synthetic text: units and errors.

use std::path::Path;

use weldscan::Error;
use weldscan::recording::{list_images, parse_robot_poses, read_stripe_csv};

const HEADER: &str = "view,q1,q2,q3,q4,q5,q6,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz";

#[test]
fn metres_become_millimetres() {
    let text = format!("{HEADER}\n3,0,0,0,0,0,0,1,0,0,0.5,0,1,0,-0.25,0,0,1,1.5\n");
    let poses = parse_robot_poses(&text, Path::new("mem")).unwrap();
    assert_eq!(poses[0].id, 3);
    assert_eq!(
        poses[0].base_from_flange.translation.vector,
        nalgebra::Vector3::new(500.0, -250.0, 1500.0)
    );
}

#[test]
fn malformed_files_name_the_problem() {
    let path = Path::new("mem");
    assert!(matches!(parse_robot_poses("", path), Err(Error::Parse { line: 1, .. })));
    assert!(matches!(
        parse_robot_poses("view,r11\n1,0\n", path),
        Err(Error::Parse { line: 1, .. })
    ));
    let short = format!("{HEADER}\n1,0,0\n");
    assert!(matches!(
        parse_robot_poses(&short, path),
        Err(Error::Parse { line: 2, .. })
    ));
    let bad_num = format!("{HEADER}\n1,0,0,0,0,0,0,1,0,0,x,0,1,0,0,0,0,1,0\n");
    assert!(matches!(
        parse_robot_poses(&bad_num, path),
        Err(Error::Parse { line: 2, .. })
    ));
    let not_rotation = format!("{HEADER}\n1,0,0,0,0,0,0,2,0,0,0,0,1,0,0,0,0,1,0\n");
    let err = parse_robot_poses(&not_rotation, path).unwrap_err();
    assert!(err.to_string().contains("not a rotation"), "{err}");
}

#[test]
fn stripe_csv_skips_empty_columns_and_names_bad_lines() {
    let dir = std::env::temp_dir().join(format!("weldscan-stripe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let good = file("good.csv", "u,v\n0,0\n1,512.25\n\n2,513.5\n");
    let points = read_stripe_csv(&good).unwrap();
    assert_eq!(
        points,
        vec![nalgebra::Point2::new(1.0, 512.25), nalgebra::Point2::new(2.0, 513.5)]
    );
    let bad_num = file("bad_num.csv", "u,v\n0,1\n1,x\n");
    assert!(matches!(read_stripe_csv(&bad_num), Err(Error::Parse { line: 3, .. })));
    let short = file("short.csv", "u,v\n7\n");
    let err = read_stripe_csv(&short).unwrap_err();
    assert!(
        err.to_string().contains("short.csv:2") && err.to_string().contains("expected u,v"),
        "{err}"
    );
    assert!(matches!(
        read_stripe_csv(&dir.join("missing.csv")),
        Err(Error::Io { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn image_listing_is_sorted_and_an_empty_folder_is_an_error() {
    let dir = std::env::temp_dir().join(format!("weldscan-images-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    assert!(matches!(list_images(&dir), Err(Error::NoImages { .. })));
    for name in ["02.png", "01.JPG", "notes.txt", "03.jpeg"] {
        std::fs::write(dir.join(name), b"").unwrap();
    }
    let names: Vec<String> = list_images(&dir)
        .unwrap()
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["01.JPG", "02.png", "03.jpeg"]);
    assert!(matches!(list_images(&dir.join("absent")), Err(Error::Io { .. })));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn files_pair_by_the_number_in_their_stem_not_sort_order() {
    use weldscan::recording::{numbered_files, stem_number};
    assert_eq!(stem_number(Path::new("img10.png")), Some(10));
    assert_eq!(stem_number(Path::new("view_3_left.csv")), Some(3));
    assert_eq!(stem_number(Path::new("notes.png")), None);
    let dir = std::env::temp_dir().join(format!("weldscan-numbered-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for name in ["img10.png", "img2.png", "img1.PNG", "readme.txt"] {
        std::fs::write(dir.join(name), b"").unwrap();
    }
    let files = numbered_files(&dir, &["png"]).unwrap();
    let keys: Vec<usize> = files.keys().copied().collect();
    assert_eq!(keys, [1, 2, 10]);
    assert!(files[&10].ends_with("img10.png"));
    std::fs::write(dir.join("02.png"), b"").unwrap();
    assert!(matches!(
        numbered_files(&dir, &["png"]),
        Err(Error::DuplicateNumber { number: 2, .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn quaternion_pose_files_and_units() {
    use weldscan::recording::{LengthUnit, PoseLayout, parse_pose_file};
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let text = format!("snap,x,y,z,qx,qy,qz,qw\n7,0.1,0.2,0.3,0,0,{h},{h}\n");
    let p = parse_pose_file(&text, Path::new("mem"), LengthUnit::Metres, PoseLayout::Quaternion).unwrap();
    assert_eq!(p[0].id, 7);
    assert!((p[0].base_from_flange.translation.vector - nalgebra::Vector3::new(100.0, 200.0, 300.0)).norm() < 1e-12);
    let x = p[0].base_from_flange.rotation * nalgebra::Vector3::x();
    assert!((x - nalgebra::Vector3::y()).norm() < 1e-12, "90° about z");
    let bad = "snap,x,y,z,qx,qy,qz,qw\n1,0,0,0,0,0,0,2\n";
    let err = parse_pose_file(bad, Path::new("mem"), LengthUnit::Millimetres, PoseLayout::Quaternion).unwrap_err();
    assert!(err.to_string().contains("quaternion norm"), "{err}");
}

#[test]
fn hand_eye_files_and_bundles_serve_where_a_calibration_is_needed() {
    use nalgebra::{Isometry3, Vector3};
    use weldscan::calibration_file::{HandEyeFile, load_camera, load_hand_eye};
    let dir = std::env::temp_dir().join(format!("weldscan-handeye-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let x = Isometry3::new(Vector3::new(57.0, 136.4, 104.9), Vector3::new(0.01, 1.57, -0.02));
    let path = dir.join("handeye.json");
    HandEyeFile::from_pose(&x).save(&path).unwrap();
    let back = load_hand_eye(&path).unwrap();
    // Bit for bit, through the quaternion written beside the matrix.
    assert_eq!(back, x);
    // Without it (other writers' files) the matrix serves, to rounding.
    let mut f = HandEyeFile::from_pose(&x);
    f.flange_from_camera.quaternion_xyzw = None;
    let from_matrix = f.flange_from_camera.pose().unwrap();
    assert!((from_matrix.to_homogeneous() - x.to_homogeneous()).norm() < 1e-12);
    // A quaternion that disagrees with the matrix is refused, by name.
    f.flange_from_camera.quaternion_xyzw = Some([0.0, 0.0, 0.0, 1.0]);
    let err = f.flange_from_camera.pose().unwrap_err();
    assert!(err.to_string().contains("quaternion_xyzw"), "{err}");
    assert!(load_camera(&path, 0.0).is_err(), "a hand-eye file holds no camera");
    std::fs::write(
        dir.join("matlab.json"),
        r#"{"image_size": [640, 480], "camera_matrix": [[500, 0, 320.5], [0, 501, 240.5], [0, 0, 1]],
            "radial_distortion_k1_k2": [-0.1, 0.2]}"#,
    )
    .unwrap();
    let cam = load_camera(&dir.join("matlab.json"), 1.0).unwrap();
    assert_eq!(
        (cam.intrinsics.cx, cam.intrinsics.cy, cam.distortion.k2),
        (319.5, 239.5, 0.2)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
