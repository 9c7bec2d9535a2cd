//! The facade's readers never panic (issue #17): every file parser fed
//! valid files of each kind with one value replaced by an odd token (NaN,
//! infinite, huge, negative, empty, a word), truncated, or with a stray
//! character, returns `Ok` or a typed error; what parses is then turned
//! into a camera, sensor or pose, again without a panic.

use std::path::Path;

use nalgebra::{Isometry3, Vector3};
use proptest::prelude::*;
use weldscan::calibration_file::{CameraFile, HandEyeFile, SensorFile};
use weldscan::camera::{Camera, Distortion, Intrinsics};
use weldscan::formats::{
    CameraFormat, camera_to_string, hand_eye_from_yaml, hand_eye_to_yaml, parse_camera, parse_quaternion_poses,
};
use weldscan::geometry::Plane;
use weldscan::laser::LaserSensor;
use weldscan::pipeline::Calibration;
use weldscan::recording::{LengthUnit, PoseLayout, parse_pose_file, parse_robot_poses, parse_stripe_csv};
use weldscan::session::Manifest;

/// Valid files of every kind the facade reads.
fn templates() -> Vec<String> {
    let camera = Camera::new(
        Intrinsics {
            fx: 3026.0,
            fy: 3029.0,
            cx: 1038.0,
            cy: 570.0,
            skew: 0.0,
        },
        Distortion::from_array([-0.05, 0.4, 0.001, -0.001, 0.0]),
        (2048, 1088),
    )
    .unwrap();
    let file = CameraFile::from_camera(&camera, Some(0.18));
    let plane = Plane::from_abcd([0.0, 0.917, 0.399, -270.8]).unwrap();
    let sensor = LaserSensor::new(camera, plane);
    let pose = Isometry3::new(Vector3::new(63.5, 134.8, 107.1), Vector3::new(0.1, 1.5, -0.2));
    let bundle = Calibration {
        sensor,
        flange_from_camera: pose,
    };
    vec![
        serde_json::to_string_pretty(&file).unwrap(),
        camera_to_string(&file, CameraFormat::OpenCv).unwrap(),
        camera_to_string(&file, CameraFormat::Ros).unwrap(),
        serde_json::to_string_pretty(&SensorFile::from_sensor(&sensor, Some(0.05))).unwrap(),
        serde_json::to_string_pretty(&HandEyeFile::from_pose(&pose)).unwrap(),
        hand_eye_to_yaml(&pose, "flange", "camera"),
        bundle.to_json_string().unwrap(),
        "view,r11,r12,r13,tx,r21,r22,r23,ty,r31,r32,r33,tz\n1,1,0,0,0.5,0,1,0,0.1,0,0,1,0.9\n2,0,-1,0,0.6,1,0,0,0.1,0,0,1,0.9\n".into(),
        "snap,x,y,z,qx,qy,qz,qw\n1,10,20,30,0,0,0,1\n2,11,20,30,0,0,0.7071068,0.7071068\n".into(),
        "u,v,intensity,width\n0,21.5,200,3\n1,21.25,180,3\n".into(),
        r#"{"format":"weldscan-session","version":1,"board":{"cols":9,"rows":6,"square_mm":20},"model":"auto"}"#.into(),
    ]
}

/// Odd values put where a value was.
const TOKENS: [&str; 12] = [
    "NaN",
    "inf",
    "-inf",
    "1e400",
    "-1",
    "0",
    "",
    "abc",
    "1e-300",
    "18446744073709551616",
    "\"x\"",
    "[]",
];

/// `text` with the number-like run at or after `at` replaced by `token`.
fn replace_number(text: &str, at: usize, token: &str) -> String {
    let bytes = text.as_bytes();
    let is_num = |b: u8| b.is_ascii_digit() || b == b'.' || b == b'-' || b == b'e';
    let Some(start) = (at.min(bytes.len())..bytes.len()).find(|&i| bytes[i].is_ascii_digit()) else {
        return text.to_string();
    };
    let start = (0..start)
        .rev()
        .take_while(|&i| is_num(bytes[i]))
        .last()
        .unwrap_or(start);
    let end = (start..bytes.len()).find(|&i| !is_num(bytes[i])).unwrap_or(bytes.len());
    format!("{}{token}{}", &text[..start], &text[end..])
}

/// A byte index of `text` at a character boundary, at or before `at`.
fn boundary(text: &str, at: usize) -> usize {
    let mut i = at.min(text.len());
    while !text.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn mutated() -> impl Strategy<Value = String> {
    let n = templates().len();
    (0..n, 0u8..4, any::<usize>(), 0..TOKENS.len(), any::<char>()).prop_map(|(k, kind, at, token, c)| {
        let t = &templates()[k];
        let at = at % (t.len() + 1);
        match kind {
            0 => replace_number(t, at, TOKENS[token]),
            1 => t[..boundary(t, at)].to_string(),
            2 => {
                let i = boundary(t, at);
                format!("{}{c}{}", &t[..i], &t[i..])
            }
            _ => t.replace(',', if token % 2 == 0 { ";" } else { ",," }),
        }
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn readers_never_panic(text in mutated()) {
        let p = Path::new("mutated");
        if let Ok(f) = CameraFile::parse(&text, p) {
            let _ = f.camera();
        }
        if let Ok(f) = parse_camera(&text, p) {
            let _ = f.camera();
        }
        if let Ok(f) = serde_json::from_str::<SensorFile>(&text) {
            let _ = f.sensor();
        }
        if let Ok(f) = HandEyeFile::parse(&text, p) {
            let _ = f.flange_from_camera.pose();
        }
        let _ = hand_eye_from_yaml(&text, p);
        let _ = Calibration::parse(&text, p);
        let _ = parse_robot_poses(&text, p);
        for unit in [LengthUnit::Metres, LengthUnit::Millimetres] {
            for layout in [PoseLayout::Matrix, PoseLayout::Quaternion] {
                let _ = parse_pose_file(&text, p, unit, layout);
            }
        }
        let _ = parse_quaternion_poses(&text, p, 1.0);
        let _ = parse_stripe_csv(&text, p);
        let _ = Manifest::parse(&text, p);
    }
}

/// Every template is read as what it is (so that the mutations start from
/// valid files).
#[test]
fn the_templates_are_valid() {
    let t = templates();
    let p = Path::new("template");
    for camera in &t[..3] {
        parse_camera(camera, p).unwrap().camera().unwrap();
    }
    serde_json::from_str::<SensorFile>(&t[3]).unwrap().sensor().unwrap();
    HandEyeFile::parse(&t[4], p).unwrap().flange_from_camera.pose().unwrap();
    hand_eye_from_yaml(&t[5], p).unwrap();
    Calibration::parse(&t[6], p).unwrap();
    assert_eq!(parse_robot_poses(&t[7], p).unwrap().len(), 2);
    assert_eq!(
        parse_pose_file(&t[8], p, LengthUnit::Millimetres, PoseLayout::Quaternion)
            .unwrap()
            .len(),
        2
    );
    assert_eq!(parse_stripe_csv(&t[9], p).unwrap().len(), 2);
    Manifest::parse(&t[10], p).unwrap();
}
