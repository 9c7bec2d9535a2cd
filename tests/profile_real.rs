//! Our COG extraction against the camera's own on-chip COG on the 18
//! calibration images of the kr16-vgroove-2019 recording, with MAX as the
//! control that a loose bound would also pass.

use std::path::Path;

use weldscan::numeric::median;
use weldscan::profile::{Background, ColumnResult, ImageView, Method, PeakPolicy, ProfileExtractor, ProfileParams};

use crate::common::data_dir;

/// How one extraction method agrees with the camera's rows.
struct Agreement {
    camera_valid: usize,
    both_valid: usize,
    /// Median row offset, ours − camera (px).
    offset: f64,
    /// Median |difference| after removing the offset (px).
    median_abs: f64,
    /// 90th percentile of it (px).
    p90: f64,
}

fn agreement(dir: &Path, method: Method) -> Agreement {
    let cal = dir.join("kr16-vgroove-2019/calibration");
    // The PNGs are exposed for the board, not for the laser: board and
    // background reach 200-255 and white squares saturate. The stripe is the
    // narrow saturated run; wide saturated areas (white squares) are
    // rejected by `max_width`.
    let params = ProfileParams {
        method,
        threshold: 250,
        min_width: 3,
        max_width: 40,
        peak_policy: PeakPolicy::NearestToPrevious { max_jump: 4.0 },
        ..Default::default()
    };
    let mut extractor = ProfileExtractor::new(params).unwrap();
    let mut diffs = Vec::new();
    let (mut camera_valid, mut both_valid) = (0usize, 0usize);
    for view in 1..=18 {
        let img = image::open(cal.join(format!("images/{view:02}.png")))
            .unwrap()
            .into_luma8();
        let (w, h) = (img.width() as usize, img.height() as usize);
        let image = ImageView::new(img.as_raw(), w, h, w).unwrap();
        let mut out = vec![ColumnResult::default(); w];
        extractor.extract(&image, &mut out).unwrap();
        for p in crate::common::camera_stripe(dir, view) {
            let (u, v_cam) = (p.x as usize, p.y);
            camera_valid += 1;
            if out[u].is_valid() {
                both_valid += 1;
                diffs.push(out[u].row - v_cam);
            }
        }
    }
    let offset = median(&mut diffs.clone()).unwrap();
    let mut abs: Vec<f64> = diffs.iter().map(|d| (d - offset).abs()).collect();
    abs.sort_by(f64::total_cmp);
    let p90 = abs[abs.len() * 9 / 10];
    Agreement {
        camera_valid,
        both_valid,
        offset,
        median_abs: median(&mut abs).unwrap(),
        p90,
    }
}

#[test]
#[cfg_attr(not(weldscan_data), ignore = "needs WELDSCAN_DATA (kr16-vgroove-2019)")]
fn cog_agrees_with_the_cameras_on_chip_cog() {
    let Some(dir) = data_dir("cog_agrees_with_the_cameras_on_chip_cog") else {
        return;
    };
    let cog = agreement(
        &dir,
        Method::Cog {
            background: Background::None,
        },
    );
    let max = agreement(&dir, Method::Max { plateau_centre: false });
    for (name, a) in [("COG", &cog), ("MAX", &max)] {
        eprintln!(
            "camera COG vs our {name}: {}/{} camera columns also valid here; row offset (ours − camera) median {:.4} px; \
             after it |diff| median {:.4}, 90th percentile {:.4} px",
            a.both_valid, a.camera_valid, a.offset, a.median_abs, a.p90
        );
    }
    // The PNG stripe is a saturated plateau (about 15 px of 255), the camera
    // measured unsaturated laser-exposure frames: agreement is bounded by
    // that, not by the extractor.
    assert!(
        cog.both_valid as f64 >= 0.8 * cog.camera_valid as f64,
        "{} of {}",
        cog.both_valid,
        cog.camera_valid
    );
    // README (stripe extraction section): COG agrees with the camera to a
    // median 0.34 px after a -1.19 px offset, where MAX is 1.5 px off: a
    // bound MAX would pass proves nothing.
    assert_eq!((cog.both_valid, cog.camera_valid), (17897, 20504));
    assert!((cog.offset + 1.1875).abs() < 0.01, "offset {} px", cog.offset);
    assert!(
        (cog.median_abs - 0.3375).abs() < 0.005,
        "median |diff| {} px",
        cog.median_abs
    );
    assert!(max.median_abs > 4.0 * cog.median_abs, "MAX {} px", max.median_abs);
}
