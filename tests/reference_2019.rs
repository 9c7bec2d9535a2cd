//! Our hand-eye and point cloud against the 2019 ones shipped with the
//! recording (`calibration/thesis_hand_eye_flange_from_camera.csv`,
//! `scan/thesis_point_cloud_base_mm.csv`). The 2019 cloud is the 2019
//! camera-frame profiles taken to the base with the 2019 hand-eye; ours
//! re-triangulates the same camera pixels with our camera and laser plane
//! and takes them to the base with our hand-eye. Rebuilding the 2019 cloud
//! from its own parts, then swapping in our hand-eye, then our whole
//! calibration, separates the causes of the difference (README, hand-eye
//! section).

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Isometry3, Matrix4, Point3};
use weldscan::calibration_file::load_camera;
use weldscan::groove::assemble;
use weldscan::handeye::{HandEyeParams, board_half_turn, calibrate_hand_eye};
use weldscan::kinematics::{geodesic_angle, pose_from_matrix};
use weldscan::laser::{LaserSensor, PlaneCalibrationParams, calibrate_plane};
use weldscan::recording::{read_profile_pixels, read_robot_poses};

use crate::common::{data_dir, recording_camera, recording_laser_views};

fn numbers(line: &str) -> Vec<f64> {
    line.split(',').map(|v| v.trim().parse::<f64>().unwrap()).collect()
}

/// The 2019 `flange_from_camera` (4 × 4 rows, `#` comments).
fn thesis_hand_eye(path: &Path) -> Isometry3<f64> {
    let rows: Vec<Vec<f64>> = std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(numbers)
        .collect();
    let m = Matrix4::from_fn(|r, c| rows[r][c]);
    // The 2019 rotation is orthonormal to ~1e-5 only: project it.
    pose_from_matrix(&m, 1e-4).unwrap()
}

/// `x,y,z` rows after a header.
fn xyz(path: &Path) -> Vec<Point3<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v = numbers(l);
            Point3::new(v[0], v[1], v[2])
        })
        .collect()
}

/// Nearest-neighbour distances from each of `queries` to `cloud` (exact:
/// a 2 mm grid searched ring by ring until the ring is farther than the best
/// distance found), capped at 20 mm.
fn nearest_distances(queries: &[Point3<f64>], cloud: &[Point3<f64>]) -> Vec<f64> {
    let cell = 2.0;
    let key = |p: &Point3<f64>| {
        (
            (p.x / cell).floor() as i64,
            (p.y / cell).floor() as i64,
            (p.z / cell).floor() as i64,
        )
    };
    let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for (i, p) in cloud.iter().enumerate() {
        grid.entry(key(p)).or_default().push(i);
    }
    queries
        .iter()
        .map(|q| {
            let (kx, ky, kz) = key(q);
            let mut best = 20.0f64;
            for r in 0..=10i64 {
                if (r - 1) as f64 * cell > best {
                    break;
                }
                for dx in -r..=r {
                    for dy in -r..=r {
                        for dz in -r..=r {
                            if dx.abs().max(dy.abs()).max(dz.abs()) != r {
                                continue;
                            }
                            if let Some(ids) = grid.get(&(kx + dx, ky + dy, kz + dz)) {
                                for &i in ids {
                                    best = best.min((cloud[i] - q).norm());
                                }
                            }
                        }
                    }
                }
            }
            best
        })
        .collect()
}

/// Median and 95th percentile.
fn summary(mut d: Vec<f64>) -> (f64, f64) {
    d.sort_by(f64::total_cmp);
    let p95 = d[(d.len() * 95 / 100).min(d.len() - 1)];
    (weldscan::numeric::median(&mut d).unwrap(), p95)
}

fn hand_eye_difference(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        geodesic_angle(&a.rotation.to_rotation_matrix(), &b.rotation.to_rotation_matrix()).to_degrees(),
        (a.translation.vector - b.translation.vector).norm(),
    )
}

#[test]
#[cfg_attr(not(weldscan_data), ignore = "needs WELDSCAN_DATA (kr16-vgroove-2019)")]
fn our_hand_eye_and_cloud_against_the_2019_ones() {
    let Some(dir) = data_dir("our_hand_eye_and_cloud_against_the_2019_ones") else {
        return;
    };
    let root = dir.join("kr16-vgroove-2019");
    let x_2019 = thesis_hand_eye(&root.join("calibration/thesis_hand_eye_flange_from_camera.csv"));
    let rec = recording_camera(&dir);
    let cal = &rec.calibration;
    let robot = read_robot_poses(&root.join("calibration/robot_poses.csv")).unwrap();
    let a: Vec<_> = robot.iter().map(|r| r.base_from_flange).collect();
    let params = HandEyeParams {
        board_turn: Some(board_half_turn(10, 6, 20.0)),
        ..Default::default()
    };
    let ours = calibrate_hand_eye(&a, &cal.camera_from_board, &params, None).unwrap();
    let x = ours.flange_from_camera;
    // As in 2019: views 1-8 only.
    let first8 = calibrate_hand_eye(&a[..8], &cal.camera_from_board[..8], &params, None)
        .unwrap()
        .flange_from_camera;
    let (rot, tra) = hand_eye_difference(&x, &x_2019);
    let (rot8, tra8) = hand_eye_difference(&first8, &x_2019);
    let (rot_self, tra_self) = hand_eye_difference(&first8, &x);
    let t = x_2019.translation.vector;
    eprintln!(
        "hand-eye vs 2019 (t = ({:.2}, {:.2}, {:.2}) mm): ours (13 views) {rot:.3}° / {tra:.2} mm; ours on views 1-8 {rot8:.3}° / {tra8:.2} mm; \
         ours 1-8 vs ours 13 views {rot_self:.3}° / {tra_self:.2} mm",
        t.x, t.y, t.z
    );

    // Clouds. The 2019 one rebuilt from the shipped camera-frame profiles
    // and the 2019 hand-eye; the same profiles with our hand-eye; ours.
    let scan = read_robot_poses(&root.join("scan/flange_poses.csv")).unwrap();
    let poses: Vec<_> = scan.iter().map(|r| r.base_from_flange).collect();
    let camera_points: Vec<Vec<Point3<f64>>> = (1..=44)
        .map(|k| xyz(&root.join(format!("scan/profiles/{k:02}.csv"))))
        .collect();
    let through = |x: &Isometry3<f64>| -> Vec<Point3<f64>> {
        poses
            .iter()
            .zip(&camera_points)
            .flat_map(|(p, pts)| pts.iter().map(move |c| p * x * c))
            .collect()
    };
    let rebuilt_2019 = through(&x_2019);
    let with_our_hand_eye = through(&x);
    // The camera that made the recorded profiles (MATLAB's pixels, as written).
    let matlab = load_camera(&root.join("calibration/matlab_reference.json"), 0.0).unwrap();
    let pixels: Vec<_> = (1..=44)
        .map(|k| read_profile_pixels(&root.join(format!("scan/profiles/{k:02}.csv")), &matlab).unwrap())
        .collect();
    let plane = calibrate_plane(
        &cal.camera,
        &recording_laser_views(&dir),
        &PlaneCalibrationParams::for_checkerboard(10, 6, 20.0),
    )
    .unwrap()
    .plane;
    let our_cloud: Vec<Point3<f64>> = assemble(&LaserSensor::new(cal.camera, plane), &x, &poses, &pixels)
        .unwrap()
        .points
        .iter()
        .map(|p| p.base)
        .collect();
    let thesis = xyz(&root.join("scan/thesis_point_cloud_base_mm.csv"));
    let (reb_med, reb_p95) = summary(nearest_distances(&thesis, &rebuilt_2019));
    let (he_med, he_p95) = summary(nearest_distances(&thesis, &with_our_hand_eye));
    let (our_med, our_p95) = summary(nearest_distances(&thesis, &our_cloud));
    eprintln!(
        "2019 cloud ({} points) to the nearest point of: the 2019 parts rebuilt: median {reb_med:.3} mm, p95 {reb_p95:.3}; \
         2019 profiles with our hand-eye: {he_med:.3} / {he_p95:.3} mm; our cloud ({} points): {our_med:.3} / {our_p95:.3} mm",
        thesis.len(),
        our_cloud.len()
    );
    // The README's figures (hand-eye section), to their last stated digit.
    assert!(
        (rot - 0.242).abs() < 0.002 && (tra - 7.19).abs() < 0.01,
        "{rot}° {tra} mm"
    );
    assert!(
        (rot8 - 0.202).abs() < 0.002 && (tra8 - 6.31).abs() < 0.01,
        "{rot8}° {tra8} mm"
    );
    assert!(
        reb_med < 0.001 && reb_p95 < 0.001,
        "the 2019 cloud is not its own parts: {reb_med} mm"
    );
    assert!(
        (he_med - 3.36).abs() < 0.01 && (he_p95 - 3.72).abs() < 0.01,
        "{he_med} {he_p95}"
    );
    assert!(
        (our_med - 3.134).abs() < 0.005 && (our_p95 - 3.554).abs() < 0.005,
        "{our_med} {our_p95}"
    );
}
