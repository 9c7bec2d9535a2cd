//! `extract_frames` gives the same results on one thread and on several,
//! and the same as extracting the frames one by one.

use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan_profile::*;

#[test]
fn frames_are_the_same_on_one_and_three_threads() {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(21);
    let (w, h) = (300, 120);
    let frames: Vec<Vec<u8>> = (0..9)
        .map(|_| {
            let (row, slope) = (rng.random_range(20.0..100.0), rng.random_range(-0.1..0.1));
            (0..w * h)
                .map(|i| {
                    let d = (i / w) as f64 - (row + slope * (i % w) as f64);
                    let v: f64 = 10.0 + 200.0 * (-0.5 * d * d / 2.0).exp() + rng.random_range(-4.0..4.0);
                    v.clamp(0.0, 255.0) as u8
                })
                .collect()
        })
        .collect();
    let views: Vec<ImageView<'_, u8>> = frames.iter().map(|f| ImageView::new(f, w, h, w).unwrap()).collect();
    let params = ProfileParams {
        method: Method::GaussianFit { margin: 2 },
        threshold: 60,
        ..Default::default()
    };
    let mut one_by_one = ProfileExtractor::new(params).unwrap();
    let serial: Vec<(Vec<ColumnResult>, ProfileSummary)> = views
        .iter()
        .map(|v| {
            let mut out = vec![ColumnResult::default(); w];
            let summary = one_by_one.extract(v, &mut out).unwrap();
            (out, summary)
        })
        .collect();
    assert!(serial.iter().all(|(_, s)| s.valid > w / 2));
    let extractor = ProfileExtractor::new(params).unwrap();
    for threads in [1, 3] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let got = pool.install(|| extractor.extract_frames(&views).unwrap());
        assert_eq!(got, serial, "{threads} threads");
    }
    // An error names the first bad frame's problem.
    let wide = ProfileExtractor::new(ProfileParams {
        threshold: 300,
        ..Default::default()
    })
    .unwrap();
    assert!(matches!(
        wide.extract_frames(&views),
        Err(ProfileError::ThresholdAboveBitDepth { threshold: 300, .. })
    ));
}
