//! Ground-truth accuracy, policies and bad input of weldscan-profile.

mod saturated;

use proptest::prelude::*;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};
use weldscan_profile::*;

fn gauss(rng: &mut Xoshiro256PlusPlus) -> f64 {
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Mean of a Gaussian beam of peak `amp` over the pixel `[v − ½, v + ½]`
/// (Simpson's rule, 64 intervals: error far below one DN).
fn pixel_integrated(v: f64, centre: f64, sigma: f64, amp: f64) -> f64 {
    let n = 64;
    let h = 1.0 / n as f64;
    let f = |x: f64| amp * (-0.5 * ((x - centre) / sigma).powi(2)).exp();
    let mut s = f(v - 0.5) + f(v + 0.5);
    for i in 1..n {
        let x = v - 0.5 + i as f64 * h;
        s += if i % 2 == 1 { 4.0 } else { 2.0 } * f(x);
    }
    s * h / 3.0
}

/// A `w × h` 8-bit image with one stripe per column at a random sub-pixel
/// row; returns the image and the true centres.
fn stripe_image(w: usize, h: usize, sigma: f64, noise: f64, seed: u64) -> (Vec<u8>, Vec<f64>) {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut img = vec![0u8; w * h];
    let mut truth = Vec::with_capacity(w);
    for u in 0..w {
        let centre = rng.random_range(20.0..(h as f64 - 20.0));
        truth.push(centre);
        for v in 0..h {
            let i = 10.0 + pixel_integrated(v as f64, centre, sigma, 220.0) + noise * gauss(&mut rng);
            img[v * w + u] = i.round().clamp(0.0, 255.0) as u8;
        }
    }
    (img, truth)
}

fn rms_error(method: Method, threshold: u32, sigma: f64, noise: f64) -> (f64, usize) {
    let (w, h) = (2000, 64);
    let (img, truth) = stripe_image(w, h, sigma, noise, 42 + (sigma * 10.0) as u64 + noise as u64);
    let image = ImageView::new(&img, w, h, w).unwrap();
    let params = ProfileParams {
        method,
        threshold,
        min_width: 2,
        ..Default::default()
    };
    let mut out = vec![ColumnResult::default(); w];
    ProfileExtractor::new(params)
        .unwrap()
        .extract(&image, &mut out)
        .unwrap();
    let errs: Vec<f64> = out
        .iter()
        .zip(&truth)
        .filter(|(c, _)| c.is_valid())
        .map(|(c, t)| c.row - t)
        .collect();
    let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
    (rms, errs.len())
}

const METHODS: [(&str, Method); 7] = [
    ("MAX", Method::Max { plateau_centre: false }),
    ("MAX plateau centre", Method::Max { plateau_centre: true }),
    ("TRSH", Method::Threshold),
    (
        "COG (camera semantics)",
        Method::Cog {
            background: Background::None,
        },
    ),
    (
        "COG − threshold",
        Method::Cog {
            background: Background::Threshold,
        },
    ),
    ("3-point log-parabola", Method::GaussianThreePoint),
    ("Gaussian least squares", Method::GaussianFit { margin: 3 }),
];

/// The accuracy table of the README and the crate docs (RMS error, px), in
/// the order of [`METHODS`] and of the cases of [`accuracy_table`].
const TABLE: [[f64; 6]; 7] = [
    [0.2884, 0.2900, 0.2880, 0.3191, 0.2871, 0.4137],
    [0.2860, 0.2882, 0.2721, 0.3113, 0.2546, 0.3996],
    [0.0394, 0.0658, 0.0116, 0.1005, 0.0092, 0.1504],
    [0.0709, 0.0777, 0.0733, 0.0821, 0.0747, 0.0920],
    [0.0076, 0.0310, 0.0027, 0.0400, 0.0029, 0.0487],
    [0.0026, 0.0326, 0.0058, 0.0989, 0.0129, 0.2123],
    [0.0015, 0.0266, 0.0020, 0.0344, 0.0023, 0.0427],
];

/// Computes and prints (as the README's markdown rows) the accuracy table
/// and checks every one of its 42 cells against [`TABLE`]: within 10 % +
/// 0.002 px (the draws are seeded, so the margin only absorbs harmless
/// floating-point changes); plus the two targets at σ = 2 px and 5 DN noise:
/// COG − threshold ≤ 0.05 px and Gaussian LSQ ≤ 0.04 px RMS.
#[test]
fn accuracy_table() {
    let threshold = 40;
    println!("RMS error (px), 8-bit, peak 220 DN on 10 DN background, threshold {threshold}, 2000 columns");
    let cases = [(1.0, 0.0), (1.0, 5.0), (2.0, 0.0), (2.0, 5.0), (3.0, 0.0), (3.0, 5.0)];
    let mut off = Vec::new();
    for ((name, method), expected) in METHODS.iter().zip(&TABLE) {
        let mut row = format!("| {name} |");
        for (&(sigma, noise), &want) in cases.iter().zip(expected) {
            let (rms, valid) = rms_error(*method, threshold, sigma, noise);
            assert!(valid > 1900, "{name}: only {valid} valid columns");
            row += &format!(" {rms:.4} |");
            if (rms - want).abs() > 0.1 * want + 0.002 {
                off.push(format!("{name}, σ {sigma}, {noise} DN: {rms:.4} px, table {want}"));
            }
            if sigma == 2.0 && noise == 5.0 {
                if *name == "COG − threshold" {
                    assert!(rms <= 0.05, "{name} RMS {rms} > 0.05 px");
                }
                if *name == "Gaussian least squares" {
                    assert!(rms <= 0.04, "{name} RMS {rms} > 0.04 px");
                }
            }
        }
        println!("{row}");
    }
    assert!(off.is_empty(), "cells off the table: {off:#?}");
}

/// One column, rows given; returns its result.
fn one_column<T: Sample>(col: &[T], params: ProfileParams) -> ColumnResult {
    let image = ImageView::new(col, 1, col.len(), 1).unwrap();
    let mut out = [ColumnResult::default()];
    ProfileExtractor::new(params)
        .unwrap()
        .extract(&image, &mut out)
        .unwrap();
    out[0]
}

#[test]
fn peak_policies_choose_the_right_stripe() {
    // A narrow strong reflection at rows 5..7 and a wide weaker stripe at 20..26.
    let mut col = vec![0u8; 40];
    col[5..7].copy_from_slice(&[250, 250]);
    for (i, v) in [100u8, 150, 180, 180, 150, 100].iter().enumerate() {
        col[20 + i] = *v;
    }
    let base = ProfileParams {
        threshold: 90,
        method: Method::Cog {
            background: Background::None,
        },
        ..Default::default()
    };
    let strong = one_column(&col, base);
    assert_eq!((strong.row, strong.peaks), (5.5, 2));
    let wide = one_column(
        &col,
        ProfileParams {
            peak_policy: PeakPolicy::Widest,
            ..base
        },
    );
    assert!((wide.row - 22.5).abs() < 1e-12);
    let narrow_rejected = one_column(&col, ProfileParams { min_width: 3, ..base });
    assert!((narrow_rejected.row - 22.5).abs() < 1e-12 && narrow_rejected.peaks == 2);
    let saturated = one_column(
        &col,
        ProfileParams {
            method: Method::Max { plateau_centre: false },
            ..base
        },
    );
    assert_eq!(saturated.row, 5.0);
    let plateau = one_column(
        &col,
        ProfileParams {
            method: Method::Max { plateau_centre: true },
            ..base
        },
    );
    assert_eq!(plateau.row, 5.5);
}

#[test]
fn tracking_follows_the_previous_column() {
    // Three columns: a stripe at row 10 in all, a stronger reflection at row 30 in column 1.
    let (w, h) = (3, 40);
    let mut img = vec![0u8; w * h];
    for u in 0..w {
        img[10 * w + u] = 150;
        img[11 * w + u] = 150;
    }
    img[30 * w + 1] = 255;
    img[31 * w + 1] = 255;
    let image = ImageView::new(&img, w, h, w).unwrap();
    let mut out = vec![ColumnResult::default(); w];
    let params = ProfileParams {
        threshold: 100,
        peak_policy: PeakPolicy::NearestToPrevious { max_jump: 5.0 },
        ..Default::default()
    };
    ProfileExtractor::new(params)
        .unwrap()
        .extract(&image, &mut out)
        .unwrap();
    assert!(out.iter().all(|c| c.row == 10.5), "{out:?}");
    let params = ProfileParams {
        threshold: 100,
        ..Default::default()
    };
    ProfileExtractor::new(params)
        .unwrap()
        .extract(&image, &mut out)
        .unwrap();
    assert_eq!(out[1].row, 30.5);
}

#[test]
fn sixteen_bit_aoi_and_stride() {
    let (w, h, stride) = (5, 30, 8);
    let mut img = vec![0u16; stride * h];
    for u in 0..w {
        for (k, v) in [1000u16, 4000, 1000].iter().enumerate() {
            img[(12 + k) * stride + u] = *v;
        }
    }
    // padding samples are bright: they must never be read
    for v in 0..h {
        for p in w..stride {
            img[v * stride + p] = u16::MAX;
        }
    }
    let image = ImageView::new(&img, w, h, stride).unwrap();
    let mut out = vec![ColumnResult::default(); w];
    let params = ProfileParams {
        threshold: 500,
        aoi: Some(Aoi {
            x: 1,
            y: 5,
            width: 3,
            height: 20,
        }),
        method: Method::Threshold,
        ..Default::default()
    };
    let summary = ProfileExtractor::new(params)
        .unwrap()
        .extract(&image, &mut out)
        .unwrap();
    assert_eq!(
        summary,
        ProfileSummary {
            valid: 3,
            columns: 3,
            multi_peak: 0
        }
    );
    assert_eq!(out[0].status, ColumnStatus::OutsideAoi);
    assert_eq!(out[4].status, ColumnStatus::OutsideAoi);
    // crossings at 11 + 500/1000 and 14 - 500/1000
    assert!((out[2].row - 13.0).abs() < 1e-12 && (out[2].width - 3.0).abs() < 1e-12);
    // AOI excluding the stripe rows
    let params = ProfileParams {
        threshold: 500,
        aoi: Some(Aoi {
            x: 0,
            y: 20,
            width: 5,
            height: 10,
        }),
        ..Default::default()
    };
    ProfileExtractor::new(params)
        .unwrap()
        .extract(&image, &mut out)
        .unwrap();
    assert!(out.iter().all(|c| c.status == ColumnStatus::NoStripe));
}

#[test]
fn invalid_columns_name_the_reason() {
    let wide: Vec<u8> = vec![200; 100];
    let r = one_column(
        &wide,
        ProfileParams {
            threshold: 100,
            max_width: 50,
            ..Default::default()
        },
    );
    assert_eq!(r.status, ColumnStatus::TooWide);
    let mut narrow = vec![0u8; 20];
    narrow[3] = 200;
    let r = one_column(
        &narrow,
        ProfileParams {
            threshold: 100,
            min_width: 2,
            ..Default::default()
        },
    );
    assert_eq!((r.status, r.peaks), (ColumnStatus::TooNarrow, 1));
    let r = one_column(&[0u8; 20], ProfileParams::default());
    assert_eq!(r.status, ColumnStatus::NoStripe);
    // a peak on the image border has no neighbour for the log-parabola
    let mut edge = vec![0u8; 20];
    edge[..2].copy_from_slice(&[200, 150]);
    let r = one_column(
        &edge,
        ProfileParams {
            threshold: 100,
            method: Method::GaussianThreePoint,
            ..Default::default()
        },
    );
    assert_eq!(r.status, ColumnStatus::FitFailed);
}

#[test]
fn bad_input_is_a_typed_error() {
    let buf = vec![0u8; 100];
    assert!(matches!(
        ImageView::new(&buf, 0, 10, 10),
        Err(ProfileError::EmptyImage { .. })
    ));
    assert!(matches!(
        ImageView::new(&buf, 10, 10, 9),
        Err(ProfileError::StrideTooSmall { .. })
    ));
    assert!(matches!(
        ImageView::new(&buf, 10, 11, 10),
        Err(ProfileError::BufferTooShort { need: 110, .. })
    ));
    let image = ImageView::new(&buf, 10, 10, 10).unwrap();
    let mut out = vec![ColumnResult::default(); 10];
    let mut ex = ProfileExtractor::new(ProfileParams {
        threshold: 256,
        ..Default::default()
    })
    .unwrap();
    assert!(matches!(
        ex.extract(&image, &mut out),
        Err(ProfileError::ThresholdAboveBitDepth { bits: 8, .. })
    ));
    let mut ex = ProfileExtractor::new(ProfileParams {
        aoi: Some(Aoi {
            x: 5,
            y: 0,
            width: 6,
            height: 10,
        }),
        ..Default::default()
    })
    .unwrap();
    assert!(matches!(
        ex.extract(&image, &mut out),
        Err(ProfileError::AoiOutsideImage { .. })
    ));
    let mut ex = ProfileExtractor::new(ProfileParams::default()).unwrap();
    assert!(matches!(
        ex.extract(&image, &mut out[..9]),
        Err(ProfileError::OutputLength { got: 9, width: 10 })
    ));
    for bad in [
        ProfileParams {
            threshold: 0,
            ..Default::default()
        },
        ProfileParams {
            min_width: 0,
            ..Default::default()
        },
        ProfileParams {
            min_width: 9,
            max_width: 8,
            ..Default::default()
        },
        ProfileParams {
            method: Method::GaussianFit { margin: 300 },
            ..Default::default()
        },
        ProfileParams {
            peak_policy: PeakPolicy::NearestToPrevious { max_jump: f64::NAN },
            ..Default::default()
        },
        ProfileParams {
            method: Method::Cog {
                background: Background::Level(f64::INFINITY),
            },
            ..Default::default()
        },
    ] {
        assert!(
            matches!(ProfileExtractor::new(bad), Err(ProfileError::InvalidParameter { .. })),
            "{bad:?}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A symmetric noise-free stripe is found at its centre by every method
    /// that is unbiased for symmetric data, and padding never changes results.
    #[test]
    fn symmetric_stripe_found_exactly(centre2 in 20u32..100, sigma in 1.0..3.0f64, pad in 0usize..5) {
        // centre on a pixel or half-pixel: the sampled stripe is exactly symmetric
        let centre = centre2 as f64 * 0.5;
        let h = 64;
        let w = 3;
        let stride = w + pad;
        let mut img = vec![0u8; stride * h];
        for v in 0..h {
            let i = (220.0 * (-0.5 * ((v as f64 - centre) / sigma).powi(2)).exp()).round() as u8;
            for u in 0..w { img[v * stride + u] = i; }
        }
        let image = ImageView::new(&img, w, h, stride).unwrap();
        for method in [Method::Threshold, Method::Cog { background: Background::None }, Method::Cog { background: Background::Threshold }, Method::GaussianFit { margin: 2 }] {
            let mut out = vec![ColumnResult::default(); w];
            ProfileExtractor::new(ProfileParams { method, threshold: 30, ..Default::default() }).unwrap().extract(&image, &mut out).unwrap();
            for c in &out {
                prop_assert!(c.is_valid());
                prop_assert!((c.row - centre).abs() < 1e-6, "{method:?}: {} vs {centre}", c.row);
            }
        }
    }
}

/// Any method, with any field values.
fn any_method() -> impl Strategy<Value = Method> {
    prop_oneof![
        any::<bool>().prop_map(|plateau_centre| Method::Max { plateau_centre }),
        Just(Method::Threshold),
        prop_oneof![
            Just(Background::None),
            Just(Background::Threshold),
            any::<f64>().prop_map(Background::Level),
        ]
        .prop_map(|background| Method::Cog { background }),
        Just(Method::GaussianThreePoint),
        (0usize..1000).prop_map(|margin| Method::GaussianFit { margin }),
    ]
}

/// Any settings, in and out of range.
fn any_params() -> impl Strategy<Value = ProfileParams> {
    (
        any_method(),
        prop_oneof![0u32..300, any::<u32>()],
        proptest::option::of((0usize..40, 0usize..40, 0usize..40, 0usize..40)),
        prop_oneof![
            Just(PeakPolicy::Strongest),
            Just(PeakPolicy::Widest),
            any::<f64>().prop_map(|max_jump| PeakPolicy::NearestToPrevious { max_jump }),
        ],
        0usize..80,
        prop_oneof![0usize..80, any::<usize>()],
    )
        .prop_map(
            |(method, threshold, aoi, peak_policy, min_width, max_width)| ProfileParams {
                method,
                threshold,
                aoi: aoi.map(|(x, y, width, height)| Aoi { x, y, width, height }),
                peak_policy,
                min_width,
                max_width,
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// No settings and no image (8- or 16-bit, any size, stride and buffer
    /// length, any output length) make the public entry points panic; a
    /// valid column's row lies within the image.
    #[test]
    fn never_panics(
        params in any_params(),
        (w, h, pad) in (0usize..24, 0usize..40, 0usize..3),
        short in 0usize..3,
        out_len_delta in -1isize..2,
        samples in proptest::collection::vec(any::<u16>(), 0..1200),
        sixteen in any::<bool>(),
    ) {
        let stride = w + pad;
        let need = (h.max(1) - 1) * stride + w;
        let len = need.saturating_sub(short).min(samples.len());
        let out_len = (w as isize + out_len_delta).max(0) as usize;
        let mut out = vec![ColumnResult::default(); out_len];
        let Ok(mut ex) = ProfileExtractor::new(params) else { return Ok(()) };
        let result = if sixteen {
            ImageView::new(&samples[..len], w, h, stride).and_then(|img| ex.extract(&img, &mut out))
        } else {
            let bytes: Vec<u8> = samples[..len].iter().map(|&s| (s >> 8) as u8).collect();
            ImageView::new(&bytes, w, h, stride).and_then(|img| ex.extract(&img, &mut out))
        };
        if result.is_ok() {
            for c in out.iter().filter(|c| c.is_valid()) {
                prop_assert!(c.row.is_finite() && c.row >= -1.0 && c.row <= h as f64, "{c:?}");
            }
        }
    }
}
