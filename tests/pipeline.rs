//! The calibration bundle round trip.

use nalgebra::{Isometry3, Point3, Vector3};
use weldscan::camera::{Camera, Distortion, Intrinsics};
use weldscan::geometry::Plane;
use weldscan::laser::LaserSensor;
use weldscan::pipeline::Calibration;

#[test]
fn calibration_bundle_round_trips_and_checks_its_version() {
    let camera = Camera::new(
        Intrinsics {
            fx: 3026.2,
            fy: 3029.4,
            cx: 1038.3,
            cy: 570.5,
            skew: 0.1,
        },
        Distortion {
            k1: -0.0467,
            k2: 0.387,
            p1: 1e-4,
            p2: -2e-4,
            k3: 0.01,
        },
        (2048, 1088),
    )
    .unwrap();
    let plane = Plane::from_point_normal(&Point3::new(0.0, 0.0, 678.0), &Vector3::new(0.007, 0.916, 0.401)).unwrap();
    let cal = Calibration {
        sensor: LaserSensor::new(camera, plane),
        flange_from_camera: Isometry3::new(Vector3::new(57.0, 136.4, 104.9), Vector3::new(0.01, 1.57, -0.02)),
    };
    let dir = std::env::temp_dir().join(format!("weldscan-bundle-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("calibration.json");
    cal.save(&path).unwrap();
    let back = Calibration::load(&path).unwrap();
    // Bit for bit (serde_json's `float_roundtrip`: without it a parsed
    // number may land one ulp off, and a groove scanned with the saved
    // bundle differed from the calibrating run's by 2e-9°).
    assert_eq!(back.sensor.camera, cal.sensor.camera);
    assert_eq!(back.sensor.plane, cal.sensor.plane);
    assert_eq!(back.flange_from_camera, cal.flange_from_camera);
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("\"version\": 1", "\"version\": 9");
    std::fs::write(&path, text).unwrap();
    let err = Calibration::load(&path).unwrap_err();
    assert!(err.to_string().contains("version 9"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Any laser plane reads back bit for bit: its written unit normal is not
/// renormalised (which moves the last bits of some normals, and a seam
/// scanned with the saved bundle then differed from the calibrating run's
/// by 8.5e-9 mm in depth on a session of the sweep).
#[test]
fn every_laser_plane_reads_back_bit_for_bit() {
    let camera = Camera::new(
        Intrinsics {
            fx: 2000.0,
            fy: 2000.0,
            cx: 1023.5,
            cy: 543.5,
            skew: 0.0,
        },
        Distortion::default(),
        (2048, 1088),
    )
    .unwrap();
    let mut renormalised = 0;
    for i in 0..500 {
        let (t, p) = (0.013 * i as f64, 0.4 + 0.0021 * i as f64);
        let n = Vector3::new(p.sin() * t.cos(), p.sin() * t.sin(), p.cos());
        let plane = Plane::from_point_normal(&Point3::new(0.0, 0.0, 300.0 + i as f64), &n).unwrap();
        renormalised += usize::from(plane.normal.into_inner().normalize() != plane.normal.into_inner());
        let cal = Calibration {
            sensor: LaserSensor::new(camera, plane),
            flange_from_camera: Isometry3::identity(),
        };
        let text = cal.to_json_string().unwrap();
        let back = Calibration::parse(&text, std::path::Path::new("mem")).unwrap();
        assert_eq!(back.sensor.plane, plane, "plane {i}");
    }
    // The case the test is about occurs among these normals.
    assert!(renormalised > 0);
}
