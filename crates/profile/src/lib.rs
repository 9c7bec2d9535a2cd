//! # weldscan-profile
//!
//! Sub-pixel laser-stripe extraction per image column, in software, the way
//! laser-triangulation cameras do it on chip: within an area of interest and
//! above an intensity threshold, find the stripe in every column and report
//! its row.
//!
//! ## Conventions
//!
//! * Images are row-major 8-bit or 16-bit buffers with explicit width,
//!   height and stride ([`ImageView`]); `(u, v)` = (column, row).
//! * Rows are pixel-centred and 0-based: `v = 0` is the centre of the top
//!   row, `v = 0.5` the border between the first two rows (OpenCV's
//!   convention, and the rest of weldscan's).
//! * A *run* is a maximal vertical sequence of pixels `≥ threshold` in one
//!   column. Methods ([`Method`]): MAX, TRSH (threshold midpoint), COG,
//!   3-point log-parabola, least-squares Gaussian.
//! * Results go into a caller-provided `&mut [ColumnResult]`, one per image
//!   column; [`ProfileExtractor`] keeps its scratch memory between frames, so
//!   the per-frame work allocates nothing.
//!
//! ## Example
//!
//! ```
//! use weldscan_profile::*;
//! let (w, h) = (64, 48);
//! let mut img = vec![10u8; w * h];
//! for u in 0..w {
//!     for v in 0..h {
//!         let d = v as f64 - 20.25; // stripe centre at row 20.25
//!         img[v * w + u] = (10.0 + 200.0 * (-0.5 * d * d / 4.0).exp()).round() as u8;
//!     }
//! }
//! let image = ImageView::new(&img, w, h, w)?;
//! let params = ProfileParams {
//!     method: Method::GaussianFit { margin: 2 },
//!     threshold: 60,
//!     ..Default::default()
//! };
//! let mut out = vec![ColumnResult::default(); w];
//! ProfileExtractor::new(params)?.extract(&image, &mut out)?;
//! assert!(out.iter().all(|c| c.is_valid() && (c.row - 20.25).abs() < 0.01));
//! # Ok::<(), ProfileError>(())
//! ```
//!
//! ## Accuracy
//!
//! RMS error (px) on synthetic stripes: pixel-integrated Gaussian beam of
//! peak 220 DN on a 10 DN background, 8-bit, Gaussian noise 0 or 5 DN,
//! threshold 40, 2000 columns at random sub-pixel rows. Computed, printed and
//! checked cell by cell (within 10 % + 0.002 px) by `accuracy_table` in this
//! crate's `tests/main.rs`:
//!
//! | method | σ 1, 0 DN | σ 1, 5 DN | σ 2, 0 DN | σ 2, 5 DN | σ 3, 0 DN | σ 3, 5 DN |
//! | --- | --- | --- | --- | --- | --- | --- |
//! | MAX | 0.2884 | 0.2900 | 0.2880 | 0.3191 | 0.2871 | 0.4137 |
//! | MAX plateau centre | 0.2860 | 0.2882 | 0.2721 | 0.3113 | 0.2546 | 0.3996 |
//! | TRSH | 0.0394 | 0.0658 | 0.0116 | 0.1005 | 0.0092 | 0.1504 |
//! | COG (camera semantics) | 0.0709 | 0.0777 | 0.0733 | 0.0821 | 0.0747 | 0.0920 |
//! | COG − threshold | 0.0076 | 0.0310 | 0.0027 | 0.0400 | 0.0029 | 0.0487 |
//! | 3-point log-parabola | 0.0026 | 0.0326 | 0.0058 | 0.0989 | 0.0129 | 0.2123 |
//! | Gaussian least squares | 0.0015 | 0.0266 | 0.0020 | 0.0344 | 0.0023 | 0.0427 |
//!
//! ## Saturated and flat-topped stripes
//!
//! A stripe brighter than the sensor's full scale is clipped: its top is a
//! plateau of equal samples. Every method then reports the plateau centre
//! (or, for TRSH, COG and the Gaussian fit, which use the whole run, the
//! centre of the symmetric run they see), except [`Method::Max`] with
//! `plateau_centre: false`, which keeps the camera's first maximum. On a
//! flat 30-row stripe every other method is exact; on a Gaussian beam of
//! σ 3 px clipped at 255 (peak 800 DN, 200 random centres) the largest
//! errors are ≤ 0.37 px for the 3-point log-parabola and MAX plateau centre
//! and ≤ 0.06 px for TRSH, COG and the Gaussian fit: checked by
//! `saturated::clipped_stripes_give_the_plateau_centre` in `tests/main.rs`.
//!
//! Plain COG keeps the background pedestal and the asymmetric cut at the
//! threshold in its weights (≈ 0.07 px bias here); [`Background::Threshold`]
//! removes most of it.

mod error;
mod extract;
mod image;
mod params;
mod stripe;
mod subpixel;

pub use error::ProfileError;
pub use extract::{MAX_RUNS, ProfileExtractor, ProfileSummary};
pub use image::{Aoi, ImageView, Sample};
pub use params::{Background, ColumnResult, ColumnStatus, Method, PeakPolicy, ProfileParams};
pub use stripe::{stripe_pixels, stripe_rows};
pub use subpixel::MAX_FIT_WINDOW;
