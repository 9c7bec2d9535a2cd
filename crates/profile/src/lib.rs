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
//! See `tests/main.rs` (`accuracy_table`) for the RMS error of every method
//! on synthetic pixel-integrated Gaussian stripes; the table it prints is
//! reproduced in the README.

mod error;
mod extract;
mod image;
mod params;
mod subpixel;

pub use error::ProfileError;
pub use extract::{MAX_RUNS, ProfileExtractor, ProfileSummary};
pub use image::{Aoi, ImageView, Sample};
pub use params::{Background, ColumnResult, ColumnStatus, Method, PeakPolicy, ProfileParams};
pub use subpixel::MAX_FIT_WINDOW;
