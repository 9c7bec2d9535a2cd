//! scratch
use nalgebra::Point2;
use weldscan::camera::*;
use weldscan::laser::*;
fn main() {
    let dir = "../shared/data/kr16-vgroove-2019/calibration";
    let mut views = Vec::new();
    for k in 1..=18 {
        let img = image::open(format!("{dir}/images/{k:02}.png")).unwrap().into_luma8();
        let g = GrayImage::new(img.as_raw(), 2048, 1088, 2048).unwrap();
        let b = detect_checkerboard(&g, &DetectParams::new(10, 6)).unwrap();
        let (object, image) = b.usable(20.0);
        views.push(PlanarView { object, image });
    }
    let cal = calibrate(&views, (2048, 1088), &CalibrationParams::default()).unwrap();
    for offset in [0.0] {
        let lviews: Vec<LaserView> = (1..=18)
            .map(|k| {
                let text = std::fs::read_to_string(format!("{dir}/laser/{k:02}.csv")).unwrap();
                let stripe = text
                    .lines()
                    .skip(1)
                    .filter_map(|l| {
                        let (u, v) = l.split_once(',')?;
                        let v: f64 = v.parse().ok()?;
                        (v != 0.0).then(|| Point2::new(u.parse().unwrap(), v + offset))
                    })
                    .collect();
                LaserView {
                    camera_from_board: cal.camera_from_board[k - 1],
                    stripe,
                }
            })
            .collect();
        let p = PlaneCalibrationParams::for_checkerboard(10, 6, 20.0);
        let lc = calibrate_plane(&cal.camera, &lviews, &p).unwrap();
        let worst_loo = lc
            .views
            .iter()
            .filter(|v| v.used)
            .map(|v| v.held_out_mean_abs_residual_mm)
            .fold(0.0f64, f64::max);
        println!(
            "offset {offset}: n {:?} d {:.3} mean|r| {:.4} rms {:.4} max {:.4} inliers {} worst LOO {:.4} outliers {:?}",
            lc.plane.normal.as_slice(),
            lc.plane.distance,
            lc.inlier_stats.mean_abs,
            lc.inlier_stats.rms,
            lc.inlier_stats.max_abs,
            lc.inlier_stats.count,
            worst_loo,
            lc.outlier_views
        );
        if offset == 0.0 {
            for w in [0.01, 0.1, 1.0] {
                let t = std::time::Instant::now();
                let j = refine_jointly(
                    &cal.camera,
                    &views,
                    &lviews,
                    &lc.plane,
                    &p,
                    &JointParams {
                        stripe_weight: w,
                        ..Default::default()
                    },
                )
                .unwrap();
                println!(
                    "  joint w {w}: n {:?} d {:.3} corners {:.4} -> {:.4} px, stripes mean|r| {:.4} rms {:.4} mm, {} it, {:?}",
                    j.plane.normal.as_slice(),
                    j.plane.distance,
                    j.corner_error_px.0,
                    j.corner_error_px.1,
                    j.stripe_stats.mean_abs,
                    j.stripe_stats.rms,
                    j.iterations,
                    t.elapsed()
                );
            }
        }
        for (i, v) in lc.views.iter().enumerate() {
            if offset == 99.0 {
                println!(
                    "  view {} pts {} inl {} mean {:.4} loo {:.4}",
                    i + 1,
                    v.points,
                    v.inliers,
                    v.mean_abs_residual_mm,
                    v.held_out_mean_abs_residual_mm
                );
            }
        }
    }
}
