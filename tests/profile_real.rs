//! Our COG extraction against the camera's own on-chip COG on the 18
//! calibration images of the kr16-vgroove-2019 recording.

use weldscan::profile::{Background, ColumnResult, ImageView, Method, PeakPolicy, ProfileExtractor, ProfileParams};

use crate::common::data_dir;

#[test]
#[cfg_attr(not(weldscan_data), ignore = "needs WELDSCAN_DATA (kr16-vgroove-2019)")]
fn cog_agrees_with_the_cameras_on_chip_cog() {
    let Some(dir) = data_dir("cog_agrees_with_the_cameras_on_chip_cog") else {
        return;
    };
    let cal = dir.join("kr16-vgroove-2019/calibration");
    // The PNGs are exposed for the board, not for the laser: board and
    // background reach 200-255 and white squares saturate. The stripe is the
    // narrow saturated run; wide saturated areas (white squares) are
    // rejected by `max_width`.
    let params = ProfileParams {
        method: Method::Cog {
            background: Background::None,
        },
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
        for p in crate::common::camera_stripe(&dir, view) {
            let (u, v_cam) = (p.x as usize, p.y);
            camera_valid += 1;
            if out[u].is_valid() {
                both_valid += 1;
                diffs.push(out[u].row - v_cam);
            }
        }
    }
    let mut sorted = diffs.clone();
    sorted.sort_by(f64::total_cmp);
    let offset = sorted[sorted.len() / 2];
    let centred: Vec<f64> = diffs.iter().map(|d| d - offset).collect();
    let mut abs: Vec<f64> = centred.iter().map(|d| d.abs()).collect();
    abs.sort_by(f64::total_cmp);
    let median_abs = abs[abs.len() / 2];
    let p90 = abs[abs.len() * 9 / 10];
    let within = abs.iter().filter(|d| **d <= 0.1).count() as f64 / abs.len() as f64;
    eprintln!(
        "camera COG vs ours: {both_valid}/{camera_valid} camera columns also valid here; \
         row offset (ours − camera) median {offset:.4} px; after it |diff| median {median_abs:.4}, \
         90th percentile {p90:.4} px, {:.1} % within 0.1 px",
        100.0 * within
    );
    // The PNG stripe is a saturated plateau (about 15 px of 255), the camera
    // measured unsaturated laser-exposure frames: agreement is bounded by
    // that, not by the extractor. These bounds catch a broken extractor or
    // a wrong row convention, not sub-pixel differences.
    assert!(
        both_valid as f64 >= 0.8 * camera_valid as f64,
        "{both_valid} of {camera_valid}"
    );
    assert!(median_abs < 0.5, "median |diff| {median_abs} px");
}
