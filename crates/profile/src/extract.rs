//! The two-pass extractor.
//!
//! Pass 1 streams the area of interest row by row, as it lies in memory, and
//! keeps per column the runs of pixels at or above the threshold (start,
//! end, peak and its row, `Σ I`, `Σ I·v` in exact integers). Chunks of 32
//! columns with no open run are skipped with one vectorisable maximum when
//! none of their pixels reaches the threshold, so rows away from the stripe
//! cost a fraction of a nanosecond per pixel. Pass 2 picks one run per column
//! by the [`PeakPolicy`] and computes the sub-pixel row, reading back only
//! the handful of pixels the [`Method`] needs.

use crate::subpixel::MAX_FIT_WINDOW;
use crate::subpixel::{gaussian_fit, log_parabola_offset};
use crate::{
    Aoi, Background, ColumnResult, ColumnStatus, ImageView, Method, PeakPolicy, ProfileError, ProfileParams, Sample,
};

/// Runs kept per column (the strongest, or widest, by the peak policy); more
/// are counted in [`ColumnResult::peaks`] but not kept.
pub const MAX_RUNS: usize = 4;

/// Columns skipped together when no pixel in them reaches the threshold.
const CHUNK: usize = 32;

#[derive(Debug, Clone, Copy, Default)]
struct Run {
    start: u32,
    end: u32,
    peak: u32,
    peak_row: u32,
    last_peak_row: u32,
    sum: u64,
    sum_v: u64,
}

impl Run {
    fn len(&self) -> u32 {
        self.end - self.start
    }

    fn cog(&self) -> f64 {
        self.sum_v as f64 / self.sum as f64
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct Column {
    open: bool,
    current: Run,
    runs: [Run; MAX_RUNS],
    kept: u8,
    seen: u16,
    narrow: bool,
    wide: bool,
}

/// Counts of one extraction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ProfileSummary {
    /// Columns with a valid stripe.
    pub valid: usize,
    /// Columns inside the area of interest.
    pub columns: usize,
    /// Columns that held more than one run above threshold.
    pub multi_peak: usize,
}

/// Extracts the laser stripe of every image column. Holds its scratch
/// memory, so that repeated calls on frames of one size allocate nothing.
///
/// ```
/// use weldscan_profile::{ColumnResult, ImageView, ProfileExtractor, ProfileParams};
/// // 4 columns, 10 rows, a stripe centred on row 4.5 in every column.
/// let mut buf = vec![0u8; 4 * 10];
/// for u in 0..4 { buf[4 * 4 + u] = 200; buf[5 * 4 + u] = 200; }
/// let img = ImageView::new(&buf, 4, 10, 4)?;
/// let mut ex = ProfileExtractor::new(ProfileParams { threshold: 100, ..Default::default() })?;
/// let mut out = vec![ColumnResult::default(); 4];
/// let summary = ex.extract(&img, &mut out)?;
/// assert_eq!(summary.valid, 4);
/// assert_eq!(out[2].row, 4.5);
/// # Ok::<(), weldscan_profile::ProfileError>(())
/// ```
#[derive(Debug, Clone)]
pub struct ProfileExtractor {
    params: ProfileParams,
    columns: Vec<Column>,
    chunk_open: Vec<u32>,
}

impl ProfileExtractor {
    /// An extractor with validated settings.
    ///
    /// # Errors
    ///
    /// [`ProfileError::InvalidParameter`] from [`ProfileParams::validate`].
    pub fn new(params: ProfileParams) -> Result<Self, ProfileError> {
        params.validate()?;
        Ok(Self {
            params,
            columns: Vec::new(),
            chunk_open: Vec::new(),
        })
    }

    /// The settings.
    pub fn params(&self) -> &ProfileParams {
        &self.params
    }

    /// Finds the stripe in every column of `image`; `out` (one entry per
    /// image column) receives the results, columns outside the area of
    /// interest marked [`ColumnStatus::OutsideAoi`].
    pub fn extract<T: Sample>(
        &mut self,
        image: &ImageView<'_, T>,
        out: &mut [ColumnResult],
    ) -> Result<ProfileSummary, ProfileError> {
        let p = self.params;
        if p.threshold > T::MAX {
            return Err(ProfileError::ThresholdAboveBitDepth {
                threshold: p.threshold,
                bits: T::BITS,
                max: T::MAX,
            });
        }
        if out.len() != image.width() {
            return Err(ProfileError::OutputLength {
                got: out.len(),
                width: image.width(),
            });
        }
        if image.height() > u32::MAX as usize / 2 {
            return Err(ProfileError::TooTall {
                height: image.height(),
                max: u32::MAX as usize / 2,
            });
        }
        let aoi = p.aoi.unwrap_or(Aoi::full(image.width(), image.height()));
        aoi.check(image.width(), image.height())?;
        self.scan_runs(image, &aoi);
        Ok(self.resolve(image, &aoi, out))
    }

    /// [`ProfileExtractor::extract`] on many frames (the snaps of a scan):
    /// one result list per frame (one entry per image column) with its
    /// summary, in frame order; the first frame's error (in frame order)
    /// otherwise. On all cores with the crate's `parallel` feature
    /// (default), each worker with its own copy of the extractor's scratch
    /// memory: the same results as extracting the frames one by one.
    ///
    /// ```
    /// use weldscan_profile::*;
    /// let (w, h) = (8, 6);
    /// let frames: Vec<Vec<u8>> = (0..3).map(|k| {
    ///     (0..w * h).map(|i| if i / w == k + 1 { 200 } else { 5 }).collect()
    /// }).collect();
    /// let views: Vec<ImageView<'_, u8>> = frames.iter().map(|f| ImageView::new(f, w, h, w)).collect::<Result<_, _>>()?;
    /// let extractor = ProfileExtractor::new(ProfileParams { threshold: 100, ..Default::default() })?;
    /// let results = extractor.extract_frames(&views)?;
    /// assert!(results.iter().enumerate().all(|(k, (cols, _))| cols.iter().all(|c| c.row == (k + 1) as f64)));
    /// # Ok::<(), ProfileError>(())
    /// ```
    pub fn extract_frames<T: Sample>(
        &self,
        frames: &[ImageView<'_, T>],
    ) -> Result<Vec<(Vec<ColumnResult>, ProfileSummary)>, ProfileError> {
        weldscan_numeric::par::map_with(
            frames,
            || self.clone(),
            |extractor, frame| {
                let mut out = vec![ColumnResult::default(); frame.width()];
                let summary = extractor.extract(frame, &mut out)?;
                Ok((out, summary))
            },
        )
        .into_iter()
        .collect()
    }

    /// Pass 1: runs per column, streaming rows.
    fn scan_runs<T: Sample>(&mut self, image: &ImageView<'_, T>, aoi: &Aoi) {
        let p = self.params;
        let t = p.threshold;
        self.columns.clear();
        self.columns.resize(aoi.width, Column::default());
        self.chunk_open.clear();
        self.chunk_open.resize(aoi.width.div_ceil(CHUNK), 0);
        let key_widest = matches!(p.peak_policy, PeakPolicy::Widest);
        // Widths beyond u32 cannot occur in an image of supported height.
        let clamp = |w: usize| u32::try_from(w).unwrap_or(u32::MAX);
        let (min_w, max_w) = (clamp(p.min_width), clamp(p.max_width));
        for y in aoi.y..aoi.y + aoi.height {
            let yv = y as u32;
            // The area of interest was checked against the image.
            let Some(row) = image.row(y).and_then(|r| r.get(aoi.x..aoi.x + aoi.width)) else {
                continue;
            };
            for ((chunk, cols), open) in row
                .chunks(CHUNK)
                .zip(self.columns.chunks_mut(CHUNK))
                .zip(self.chunk_open.iter_mut())
            {
                if *open == 0 {
                    let m: u32 = chunk.iter().fold(T::default(), |a, &b| a.max(b)).into();
                    if m < t {
                        continue;
                    }
                }
                let mut still_open = 0;
                for (&s, col) in chunk.iter().zip(cols.iter_mut()) {
                    let v: u32 = s.into();
                    if v >= t {
                        if !col.open {
                            col.open = true;
                            col.current = Run {
                                start: yv,
                                end: yv,
                                peak: v,
                                peak_row: yv,
                                last_peak_row: yv,
                                sum: 0,
                                sum_v: 0,
                            };
                        } else if v > col.current.peak {
                            col.current.peak = v;
                            col.current.peak_row = yv;
                            col.current.last_peak_row = yv;
                        } else if v == col.current.peak {
                            col.current.last_peak_row = yv;
                        }
                        col.current.sum += v as u64;
                        col.current.sum_v += v as u64 * yv as u64;
                        still_open += 1;
                    } else if col.open {
                        close_run(col, yv, min_w, max_w, key_widest);
                    }
                }
                *open = still_open;
            }
        }
        let end = (aoi.y + aoi.height) as u32;
        for col in self.columns.iter_mut().filter(|c| c.open) {
            close_run(col, end, min_w, max_w, key_widest);
        }
    }

    /// Pass 2: one run per column, sub-pixel row.
    fn resolve<T: Sample>(&self, image: &ImageView<'_, T>, aoi: &Aoi, out: &mut [ColumnResult]) -> ProfileSummary {
        let p = self.params;
        out.fill(ColumnResult::default());
        let mut summary = ProfileSummary {
            columns: aoi.width,
            ..Default::default()
        };
        let mut previous: Option<f64> = None;
        for (k, col) in self.columns.iter().enumerate() {
            let u = aoi.x + k;
            let result = &mut out[u];
            result.peaks = col.seen;
            if col.seen > 1 {
                summary.multi_peak += 1;
            }
            if col.kept == 0 {
                result.status = match (col.seen, col.narrow, col.wide) {
                    (0, _, _) => ColumnStatus::NoStripe,
                    (_, true, false) => ColumnStatus::TooNarrow,
                    _ => ColumnStatus::TooWide,
                };
                continue;
            }
            let runs = &col.runs[..col.kept as usize];
            let run = select(runs, p.peak_policy, previous);
            result.intensity = run.peak as f64;
            result.width = run.len() as f64;
            match subpixel_row(image, u, aoi, run, &p, result) {
                Some(row) if row.is_finite() && row >= run.start as f64 - 1.0 && row <= run.end as f64 => {
                    result.row = row;
                    result.status = ColumnStatus::Valid;
                    previous = Some(row);
                    summary.valid += 1;
                }
                _ => {
                    result.status = ColumnStatus::FitFailed;
                    result.row = 0.0;
                }
            }
        }
        summary
    }
}

fn close_run(col: &mut Column, end: u32, min_w: u32, max_w: u32, key_widest: bool) {
    col.open = false;
    col.current.end = end;
    col.seen = col.seen.saturating_add(1);
    let run = col.current;
    let len = run.len();
    if len < min_w {
        col.narrow = true;
        return;
    }
    if len > max_w {
        col.wide = true;
        return;
    }
    let key = |r: &Run| {
        if key_widest {
            (r.len() as u64, r.peak as u64)
        } else {
            (r.peak as u64, r.sum)
        }
    };
    if (col.kept as usize) < MAX_RUNS {
        col.runs[col.kept as usize] = run;
        col.kept += 1;
    } else if let Some(weakest) = (0..MAX_RUNS).min_by_key(|&i| key(&col.runs[i]))
        && key(&run) > key(&col.runs[weakest])
    {
        col.runs[weakest] = run;
    }
}

fn select(runs: &[Run], policy: PeakPolicy, previous: Option<f64>) -> &Run {
    let strongest = || runs.iter().max_by_key(|r| (r.peak, r.sum)).unwrap_or(&runs[0]);
    match policy {
        PeakPolicy::Strongest => strongest(),
        PeakPolicy::Widest => runs.iter().max_by_key(|r| (r.len(), r.peak)).unwrap_or(&runs[0]),
        PeakPolicy::NearestToPrevious { max_jump } => previous
            .and_then(|prev| {
                runs.iter()
                    .map(|r| (r, (r.cog() - prev).abs()))
                    .filter(|(_, d)| *d <= max_jump)
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .map(|(r, _)| r)
            })
            .unwrap_or_else(strongest),
    }
}

fn subpixel_row<T: Sample>(
    image: &ImageView<'_, T>,
    u: usize,
    aoi: &Aoi,
    run: &Run,
    p: &ProfileParams,
    result: &mut ColumnResult,
) -> Option<f64> {
    let px = |v: u32| -> f64 { image.get(u, v as usize).map_or(0.0, |s| Into::<u32>::into(s) as f64) };
    let (top, bottom) = (aoi.y as u32, (aoi.y + aoi.height) as u32);
    let t = p.threshold as f64;
    match p.method {
        Method::Max { plateau_centre: false } => Some(run.peak_row as f64),
        Method::Max { plateau_centre: true } => Some(0.5 * (run.peak_row + run.last_peak_row) as f64),
        Method::Threshold => {
            let left = if run.start > top {
                let (a, b) = (px(run.start - 1), px(run.start));
                (run.start - 1) as f64 + (t - a) / (b - a)
            } else {
                run.start as f64
            };
            let right = if run.end < bottom {
                let (a, b) = (px(run.end - 1), px(run.end));
                (run.end - 1) as f64 + (a - t) / (a - b)
            } else {
                (run.end - 1) as f64
            };
            result.width = right - left;
            Some(0.5 * (left + right))
        }
        Method::Cog { background } => {
            let b = match background {
                Background::None => 0.0,
                Background::Threshold => t,
                Background::Level(b) => b,
            };
            let n = run.len() as f64;
            let sum_rows = n * (run.start + run.end - 1) as f64 * 0.5;
            let den = run.sum as f64 - b * n;
            if den <= 0.0 {
                return None;
            }
            Some((run.sum_v as f64 - b * sum_rows) / den)
        }
        // A maximum held by several pixels (a saturated or flat top) is no
        // peak the parabola can fit: report the plateau centre.
        Method::GaussianThreePoint if run.last_peak_row > run.peak_row => {
            Some(0.5 * (run.peak_row + run.last_peak_row) as f64)
        }
        Method::GaussianThreePoint => {
            let c = run.peak_row;
            if c <= top || c + 1 >= bottom {
                return None;
            }
            log_parabola_offset(px(c - 1), px(c), px(c + 1)).map(|d| c as f64 + d)
        }
        Method::GaussianFit { margin } => {
            let first = run.start.saturating_sub(margin as u32).max(top);
            let last = (run.end + margin as u32).min(bottom);
            let mut window = [0.0f64; MAX_FIT_WINDOW];
            let n = (last - first) as usize;
            for (i, w) in window[..n].iter_mut().enumerate() {
                *w = px(first + i as u32);
            }
            let (mu, s, _) = gaussian_fit(&window[..n], first as f64, run.cog())?;
            result.width = 2.0 * (2.0 * std::f64::consts::LN_2).sqrt() * s;
            Some(mu)
        }
    }
}
