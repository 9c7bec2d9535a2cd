//! Shared helpers of the integration tests.

use std::path::PathBuf;

/// The real-data folder: `$WELDSCAN_DATA` (default `../shared/data`, relative
/// paths taken from the repository root). Tests that need it carry
/// `#[cfg_attr(not(weldscan_data), ignore = "needs WELDSCAN_DATA")]`: the
/// facade's `build.rs` sets `weldscan_data` when the recording is there, so
/// without it they are reported as ignored, never as passed. When the
/// recording was found at build time (or `WELDSCAN_REQUIRE_DATA=1`, set by
/// `.ci/run`) a missing folder fails the test; otherwise (a test not marked
/// yet) it prints a `SKIP` line and gives `None`.
pub fn data_dir(test: &str) -> Option<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::var_os("WELDSCAN_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("../shared/data"));
    let dir = if dir.is_absolute() { dir } else { root.join(dir) };
    if dir.join("kr16-vgroove-2019").is_dir() {
        return Some(dir);
    }
    let message = format!(
        "SKIP {test}: real data not found at {} (set WELDSCAN_DATA to the folder holding kr16-vgroove-2019)",
        dir.display()
    );
    assert!(
        !cfg!(weldscan_data) && std::env::var("WELDSCAN_REQUIRE_DATA").as_deref() != Ok("1"),
        "{message}"
    );
    eprintln!("{message}");
    None
}

use std::sync::OnceLock;

use weldscan::camera::{
    Calibration, CalibrationParams, DetectParams, GrayImage, PlanarView, calibrate, detect_checkerboard,
};

/// The recording's camera calibration (18 images, 10 × 6 board, 20 mm,
/// k1 k2), computed once per test binary.
pub struct RecordingCamera {
    /// The planar views used (suspect corners left out).
    pub views: Vec<PlanarView>,
    /// The calibration.
    pub calibration: Calibration,
}

/// The shared camera calibration of the recording at `dir` (the folder
/// holding kr16-vgroove-2019).
pub fn recording_camera(dir: &std::path::Path) -> &'static RecordingCamera {
    static CELL: OnceLock<RecordingCamera> = OnceLock::new();
    CELL.get_or_init(|| {
        let cal_dir = dir.join("kr16-vgroove-2019/calibration");
        let mut views = Vec::new();
        for view in 1..=18 {
            let img = image::open(cal_dir.join(format!("images/{view:02}.png")))
                .unwrap()
                .into_luma8();
            let (w, h) = (img.width() as usize, img.height() as usize);
            let gray = GrayImage::new(img.as_raw(), w, h, w).unwrap();
            let board =
                detect_checkerboard(&gray, &DetectParams::new(10, 6)).unwrap_or_else(|e| panic!("view {view}: {e}"));
            let (object, image) = board.usable(20.0);
            views.push(PlanarView { object, image });
        }
        let calibration = calibrate(&views, (2048, 1088), &CalibrationParams::default()).unwrap();
        RecordingCamera { views, calibration }
    })
}

/// The camera's own stripe profile `laser/NN.csv` of view `view` (1-based):
/// `(u, v)` for columns with a stripe (`v ≠ 0`), rows as recorded.
pub fn camera_stripe(dir: &std::path::Path, view: usize) -> Vec<nalgebra::Point2<f64>> {
    let path = dir.join(format!("kr16-vgroove-2019/calibration/laser/{view:02}.csv"));
    weldscan::recording::read_stripe_csv(&path).unwrap()
}

/// The 18 laser views of the recording: board poses from
/// [`recording_camera`], stripes from [`camera_stripe`] (rows as recorded).
pub fn recording_laser_views(dir: &std::path::Path) -> Vec<weldscan::laser::LaserView> {
    let cal = &recording_camera(dir).calibration;
    (1..=18)
        .map(|v| weldscan::laser::LaserView {
            camera_from_board: cal.camera_from_board[v - 1],
            stripe: camera_stripe(dir, v),
        })
        .collect()
}

/// The stripe extractor the simulator tests use on rendered frames
/// (`weldscan::sim::stripe_extraction`).
pub fn sim_extractor() -> weldscan::profile::ProfileExtractor {
    weldscan::profile::ProfileExtractor::new(weldscan::sim::stripe_extraction()).unwrap()
}

/// Stripe pixels of each rendered scan frame, by [`sim_extractor`].
pub fn sim_profiles(snaps: &[weldscan::sim::ScanSnap]) -> Vec<Vec<nalgebra::Point2<f64>>> {
    use weldscan::profile::{ImageView, stripe_pixels};
    let images: Vec<Vec<u8>> = snaps.iter().map(|sn| sn.image.to_u8()).collect();
    let views: Vec<ImageView<'_, u8>> = snaps
        .iter()
        .zip(&images)
        .map(|(sn, img)| ImageView::new(img, sn.image.width, sn.image.height, sn.image.width).unwrap())
        .collect();
    sim_extractor()
        .extract_frames(&views)
        .unwrap()
        .iter()
        .map(|(out, _)| stripe_pixels(out))
        .collect()
}

/// The stripes of rendered `snaps` (by [`sim_profiles`]) assembled into the
/// base-frame cloud with `rig`'s exact calibration, and each snap's
/// `base_from_camera`.
pub fn sim_cloud(
    rig: &weldscan::sim::Rig,
    snaps: &[weldscan::sim::ScanSnap],
) -> (
    Result<weldscan::groove::PointCloud, weldscan::groove::GrooveError>,
    Vec<nalgebra::Isometry3<f64>>,
) {
    let profiles = sim_profiles(snaps);
    let poses: Vec<nalgebra::Isometry3<f64>> = snaps.iter().map(|s| s.base_from_flange).collect();
    let cloud = weldscan::groove::assemble(
        &weldscan::laser::LaserSensor::new(rig.camera, rig.laser_plane),
        &rig.flange_from_camera,
        &poses,
        &profiles,
    );
    let base_from_camera = poses.iter().map(|p| p * rig.flange_from_camera).collect();
    (cloud, base_from_camera)
}
