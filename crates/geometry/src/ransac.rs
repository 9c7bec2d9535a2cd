//! A generic robust estimator: RANSAC (Fischler & Bolles 1981) and MSAC
//! (Torr & Zisserman 2000) scoring, an adaptive number of iterations from a
//! confidence level, and local optimisation of each new best model on its
//! inliers (LO-RANSAC, Chum, Matas & Kittler 2003).
//!
//! A model implements [`Model`]: a minimal-sample constructor, a
//! least-squares fit to many data and a residual. [`ransac`] does the rest.
//!
//! On large data sets a pass over the data is what costs (a million points
//! are 24 MB): hypotheses are scored and optimised on a random subset
//! ([`RansacParams::preemptive_subset`]) and only the winners on all the
//! data; scoring is branch-free, in chunks on all cores (`parallel`
//! feature) summed in a fixed order; and a model with [`Model::Sums`] (a
//! plane) refits from sums its inliers' pass accumulates, so a refit costs
//! no pass of its own and inlier indices are collected only by the final
//! passes.

use nalgebra::Point3;
use rand::rngs::Xoshiro256PlusPlus;
use rand::{RngExt, SeedableRng};

use crate::{GeometryError, PointMoments, ResidualStats};

/// A model that can be estimated robustly.
pub trait Model: Sized + Sync {
    /// One datum (a point, a correspondence, …).
    type Datum: Clone + Sync;
    /// Sums over data from which [`Model::fit_sums`] fits the model without
    /// the data (a plane's [`PointMoments`](crate::PointMoments)): the
    /// scoring passes accumulate them over each hypothesis's inliers, so a
    /// refit costs no pass of its own. [`NoSums`] for a model without such
    /// sums: [`ransac`] then collects the inliers' indices and refits with
    /// [`Model::fit`] / [`Model::fit_indices`].
    type Sums: FitSums<Self::Datum>;
    /// Size of a minimal sample.
    const SAMPLE_SIZE: usize;
    /// The model through a minimal sample (`SAMPLE_SIZE` data); `None` when
    /// the sample is degenerate.
    fn from_sample(sample: &[Self::Datum]) -> Option<Self>;
    /// Least-squares fit to at least `SAMPLE_SIZE` data; `None` when
    /// degenerate.
    fn fit(data: &[Self::Datum]) -> Option<Self>;
    /// Non-negative residual of one datum (e.g. a distance, mm).
    fn residual(&self, datum: &Self::Datum) -> f64;
    /// Least-squares fit to the data at `indices` (see [`Model::fit`]). The
    /// default gathers them; a model that can fit from the indexed data
    /// directly overrides it to save the copy.
    fn fit_indices(data: &[Self::Datum], indices: &[usize]) -> Option<Self> {
        let gathered: Vec<Self::Datum> = indices.iter().map(|&i| data[i].clone()).collect();
        Self::fit(&gathered)
    }
    /// The least-squares fit ([`Model::fit`]) of the data whose sums are
    /// `sums`; `None` when degenerate or too few, and always for a model
    /// whose sums are [`NoSums`] (the default).
    fn fit_sums(sums: &Self::Sums) -> Option<Self> {
        let _ = sums;
        None
    }
}

/// Sums over data that a model's least-squares fit follows from (see
/// [`Model::Sums`]), accumulated one datum at a time and merged in data
/// order (so the result does not depend on how a pass is split into
/// chunks or threads).
pub trait FitSums<D>: Default + Send + Sync {
    /// Whether the sums are kept: `false` only for [`NoSums`].
    const KEPT: bool = true;
    /// Empty sums of data that will include `datum` (sums about a datum of
    /// the set lose less precision than sums about the origin); the
    /// default is empty sums about nothing in particular.
    fn about(datum: &D) -> Self;
    /// Adds `datum` if `mask` has all bits set, leaves the sums unchanged
    /// (even for a non-finite datum) if it has none: a datum masked, not
    /// skipped, so that a scoring loop needs no branch.
    fn add_masked(&mut self, datum: &D, mask: u64);
    /// Adds the sums of data that come after the data of `self`.
    fn merge(&mut self, later: &Self);
}

/// The [`Model::Sums`] of a model that keeps none.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct NoSums;

impl<D> FitSums<D> for NoSums {
    const KEPT: bool = false;
    fn about(_datum: &D) -> Self {
        NoSums
    }
    #[inline(always)]
    fn add_masked(&mut self, _datum: &D, _mask: u64) {}
    fn merge(&mut self, _later: &Self) {}
}

impl FitSums<Point3<f64>> for PointMoments {
    fn about(datum: &Point3<f64>) -> Self {
        PointMoments::about(datum)
    }
    #[inline(always)]
    fn add_masked(&mut self, datum: &Point3<f64>, mask: u64) {
        PointMoments::add_masked(self, datum, mask);
    }
    fn merge(&mut self, later: &Self) {
        PointMoments::merge(self, later);
    }
}

/// How the inlier threshold is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Threshold {
    /// A fixed residual bound (same unit as the residual).
    Fixed(f64),
    /// `mean |r| + sigmas · std(|r|)` of the residuals of a least-squares
    /// fit to all the data, as in the 2019 study. Suited to data with few
    /// outliers; with many, a fixed threshold is safer.
    MeanPlusSigma {
        /// Number of standard deviations.
        sigmas: f64,
    },
}

/// How hypotheses are scored.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scoring {
    /// Inlier count; ties broken by the inliers' squared residuals.
    Ransac,
    /// Truncated quadratic cost `Σ min(r², t²)`, lower is better.
    Msac,
}

/// Settings of [`ransac`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RansacParams {
    /// Inlier threshold.
    pub threshold: Threshold,
    /// Scoring of hypotheses.
    pub scoring: Scoring,
    /// Probability (0, 1) of drawing at least one outlier-free sample, which
    /// sets the adaptive iteration count `log(1 − p) / log(1 − wˢ)`.
    pub confidence: f64,
    /// Upper bound of iterations (samples drawn, degenerate ones included).
    pub max_iterations: usize,
    /// Lower bound of iterations, whatever the adaptive count says.
    pub min_iterations: usize,
    /// Refits on the inliers after each new best model (0 disables local
    /// optimisation; the final model is still refitted once).
    pub local_optimization: usize,
    /// Largest number of inliers each local-optimisation refit of a model
    /// without [`Model::Sums`] uses (a random subset when there are more;
    /// Lebeda, Matas & Chum 2012). A model with sums (a plane) refits on
    /// all its inliers from their sums, at no extra cost. The final refit
    /// always uses every inlier.
    pub lo_max_points: usize,
    /// Least-squares refits of the final model on its inliers (until the
    /// inlier set settles, at most this many).
    pub final_refits: usize,
    /// Inliers a model needs to be accepted; at least the sample size.
    pub min_inliers: usize,
    /// Size of the random subset (drawn with replacement) on which every
    /// hypothesis is scored and locally optimised (a bail-out test in the
    /// spirit of Capel 2005 and Chum & Matas 2008): only an optimised
    /// hypothesis that beats the best model's score on the subset is scored
    /// on all the data, and becomes the best model if it beats it there
    /// too; the final refits use all the data. 0, or a subset at least as
    /// large as the data, scores and optimises every hypothesis on all the
    /// data. Typical 500–5000.
    pub preemptive_subset: usize,
    /// Seed of the random sampler.
    pub seed: u64,
}

impl Default for RansacParams {
    /// 1 mm fixed threshold, MSAC, 99.9 % confidence, 10–10 000 iterations,
    /// 3 local refits on at most 5000 inliers each, up to 3 final refits,
    /// hypotheses pre-scored on 2000 data, seed 0.
    fn default() -> Self {
        Self {
            threshold: Threshold::Fixed(1.0),
            scoring: Scoring::Msac,
            confidence: 0.999,
            max_iterations: 10_000,
            min_iterations: 10,
            local_optimization: 3,
            lo_max_points: 5000,
            final_refits: 3,
            min_inliers: 0,
            preemptive_subset: 2000,
            seed: 0,
        }
    }
}

/// The outcome of [`ransac`].
#[derive(Debug, Clone, PartialEq)]
pub struct RansacResult<M> {
    /// The model refitted on its inliers.
    pub model: M,
    /// Indices of the inliers, increasing.
    pub inliers: Vec<usize>,
    /// The inlier threshold used.
    pub threshold: f64,
    /// Samples drawn.
    pub iterations: usize,
}

impl<M: Model> RansacResult<M> {
    /// Statistics of the inliers' residuals under [`RansacResult::model`],
    /// computed on demand (a pass over the inliers that a caller reading
    /// only the model and the inliers does not pay for). `data` must be
    /// the data [`ransac`] was given; errors if it is shorter than the
    /// inliers' indices need ([`GeometryError::TooFewPoints`]) or there are
    /// no inliers.
    pub fn inlier_stats(&self, data: &[M::Datum]) -> Result<ResidualStats, GeometryError> {
        let need = self.inliers.last().map_or(0, |&i| i + 1);
        if need > data.len() {
            return Err(GeometryError::TooFewPoints {
                what: "data of the inlier statistics",
                got: data.len(),
                need,
            });
        }
        inlier_stats(&self.model, data, &self.inliers)
    }
}

#[derive(Debug, Clone, Copy)]
struct Score {
    inliers: usize,
    cost: f64,
}

impl Score {
    const ZERO: Score = Score { inliers: 0, cost: 0.0 };

    fn add(self, other: Score) -> Score {
        Score {
            inliers: self.inliers + other.inliers,
            cost: self.cost + other.cost,
        }
    }

    fn better_than(&self, other: &Score, scoring: Scoring) -> bool {
        match scoring {
            Scoring::Ransac => {
                self.inliers > other.inliers || (self.inliers == other.inliers && self.cost < other.cost)
            }
            Scoring::Msac => self.cost < other.cost,
        }
    }
}

/// The inlier threshold and what an outlier costs under a scoring.
#[derive(Debug, Clone, Copy)]
struct Scorer {
    /// The bits of the threshold, plus one.
    t_bits_next: i64,
    outlier_cost: f64,
}

impl Scorer {
    fn new(t: f64, scoring: Scoring) -> Self {
        let outlier_cost = match scoring {
            Scoring::Msac => t * t,
            Scoring::Ransac => 0.0,
        };
        Self {
            // t is finite and > 0 (or MIN_POSITIVE): no overflow.
            t_bits_next: t.to_bits() as i64 + 1,
            outlier_cost,
        }
    }

    /// Whether a residual is an inlier (`r ≤ t`; a NaN residual is not), as
    /// a mask (all bits set for an inlier, none for an outlier), and its
    /// cost, both without a comparison: inliers and outliers alternate at
    /// random in a cloud, and from a comparison the compiler makes branches
    /// (to select the cost and the data to sum). Non-negative floats, and a
    /// NaN with its sign cleared, are in the order of their bits.
    #[inline(always)]
    fn judge(&self, r: f64) -> (u64, f64) {
        let r = r.abs();
        let mask = ((r.to_bits() as i64).wrapping_sub(self.t_bits_next) >> 63) as u64;
        let cost = ((r * r).to_bits() & mask) | (self.outlier_cost.to_bits() & !mask);
        (mask, f64::from_bits(cost))
    }

    /// The cost at or above which a hypothesis cannot beat `best` (MSAC
    /// compares costs alone; RANSAC counts inliers first, so no cost bounds
    /// it).
    fn bound(best: &Score, scoring: Scoring) -> f64 {
        match scoring {
            Scoring::Msac => best.cost,
            Scoring::Ransac => f64::INFINITY,
        }
    }

    /// The pass a refit needs: the sums of the inliers of a model that
    /// keeps them, the inliers' indices (in `out`) for one that does not.
    fn refit_pass<M: Model>(
        &self,
        model: &M,
        data: &[M::Datum],
        out: &mut Inliers,
        bound: f64,
    ) -> Option<(Score, M::Sums)> {
        if M::Sums::KEPT {
            self.pass::<M, false, true>(model, data, out, bound)
        } else {
            self.pass::<M, true, false>(model, data, out, bound)
        }
    }

    /// One pass of `model` over all `data`: its score, if `SUMS` the
    /// [`FitSums`] of its inliers and, if `COLLECT`, their indices in `out`
    /// (left unspecified when it gives up). Chunks of [`CHUNK`] data are scored
    /// on all cores and their scores and sums added in chunk order, so the
    /// serial and the parallel path give the same bits. The serial path
    /// gives up (`None`) once the cost reaches `bound` (see
    /// [`Scorer::pass_chunk`]).
    fn pass<M: Model, const COLLECT: bool, const SUMS: bool>(
        &self,
        model: &M,
        data: &[M::Datum],
        out: &mut Inliers,
        bound: f64,
    ) -> Option<(Score, M::Sums)> {
        let slots: &mut [usize] = if COLLECT {
            out.reset(data.len());
            &mut out.slots[..data.len()]
        } else {
            &mut []
        };
        if data.len() <= CHUNK {
            // One chunk (a profile's line, a small cloud): as below, without
            // the list of parts.
            let (part, part_sums) = self.pass_chunk::<M, COLLECT, SUMS>(model, data, 0, slots, 0.0, bound)?;
            if COLLECT {
                out.len = part.inliers;
            }
            let mut sums = M::Sums::default();
            sums.merge(&part_sums);
            return Some((Score::ZERO.add(part), sums));
        }
        // Each chunk writes its inliers at the start of its own slots.
        #[cfg(feature = "parallel")]
        let parts: Vec<(Score, M::Sums)> = if data.len() >= PARALLEL_MIN {
            use rayon::prelude::*;
            let chunk = |k: usize, c: &[M::Datum], s: &mut [usize]| {
                self.pass_chunk::<M, COLLECT, SUMS>(model, c, k * CHUNK, s, 0.0, f64::INFINITY)
            };
            let parts: Vec<Option<(Score, M::Sums)>> = if COLLECT {
                data.par_chunks(CHUNK)
                    .zip(slots.par_chunks_mut(CHUNK))
                    .enumerate()
                    .map(|(k, (c, s))| chunk(k, c, s))
                    .collect()
            } else {
                data.par_chunks(CHUNK)
                    .enumerate()
                    .map(|(k, c)| chunk(k, c, &mut []))
                    .collect()
            };
            parts.into_iter().collect::<Option<_>>()?
        } else {
            self.pass_serial::<M, COLLECT, SUMS>(model, data, slots, bound)?
        };
        #[cfg(not(feature = "parallel"))]
        let parts: Vec<(Score, M::Sums)> = self.pass_serial::<M, COLLECT, SUMS>(model, data, slots, bound)?;
        if COLLECT {
            // Close the gaps between the chunks' inliers.
            let mut len = 0;
            for (k, (part, _)) in parts.iter().enumerate() {
                out.slots.copy_within(k * CHUNK..k * CHUNK + part.inliers, len);
                len += part.inliers;
            }
            out.len = len;
        }
        let (mut score, mut sums) = (Score::ZERO, M::Sums::default());
        for (part, part_sums) in parts {
            score = score.add(part);
            sums.merge(&part_sums);
        }
        Some((score, sums))
    }

    /// The chunks of [`Scorer::pass`] one after the other, giving up once
    /// the cost reaches `bound`.
    fn pass_serial<M: Model, const COLLECT: bool, const SUMS: bool>(
        &self,
        model: &M,
        data: &[M::Datum],
        slots: &mut [usize],
        bound: f64,
    ) -> Option<Vec<(Score, M::Sums)>> {
        let mut parts = Vec::with_capacity(data.len().div_ceil(CHUNK));
        let mut total = Score::ZERO;
        for (k, chunk) in data.chunks(CHUNK).enumerate() {
            let first = k * CHUNK;
            let s = if COLLECT {
                &mut slots[first..first + chunk.len()]
            } else {
                &mut []
            };
            let part = self.pass_chunk::<M, COLLECT, SUMS>(model, chunk, first, s, total.cost, bound)?;
            total = total.add(part.0);
            parts.push(part);
        }
        Some(parts)
    }

    /// One chunk's score, if `SUMS` the sums of its inliers and, if `COLLECT`, its
    /// inliers' indices (the data's from `first`, written from the start of
    /// `slots`). Gives up (`None`) once `before` plus the cost so far
    /// reaches `bound`, checked every [`BOUND_STRIDE`] data: costs are
    /// non-negative and rounding never makes a sum of them smaller, so the
    /// full cost would reach it too and the hypothesis could not win.
    fn pass_chunk<M: Model, const COLLECT: bool, const SUMS: bool>(
        &self,
        model: &M,
        data: &[M::Datum],
        first: usize,
        slots: &mut [usize],
        before: f64,
        bound: f64,
    ) -> Option<(Score, M::Sums)> {
        let (mut k, mut cost) = (0usize, 0.0);
        // The sums are taken about the chunk's first inlier (see FitSums::about).
        let first_inlier = || data.iter().find(|d| self.judge(model.residual(d)).0 != 0);
        let mut sums = match SUMS.then(first_inlier).flatten() {
            Some(d) => M::Sums::about(d),
            None => M::Sums::default(),
        };
        for (b, block) in data.chunks(BOUND_STRIDE).enumerate() {
            let start = first + b * BOUND_STRIDE;
            for (i, d) in block.iter().enumerate() {
                let (inlier, c) = self.judge(model.residual(d));
                if COLLECT {
                    // Branch-free compaction: always write, advance on inliers.
                    slots[k] = start + i;
                }
                k += (inlier & 1) as usize;
                cost += c;
                if SUMS {
                    sums.add_masked(d, inlier);
                }
            }
            if before + cost >= bound {
                return None;
            }
        }
        Some((Score { inliers: k, cost }, sums))
    }
}

impl Scorer {
    /// The scores of two hypotheses on `data` (at most [`CHUNK`] data) in
    /// one pass, each as [`Scorer::pass`] without sums or indices gives it
    /// (`None` once its cost reaches `bound`): two independent chains of
    /// additions, each hypothesis's in data order as in
    /// [`Scorer::pass_chunk`], so each score and each giving up is bit for
    /// bit the one of its own pass, while the two chains' latencies overlap.
    fn pre_score_pair<M: Model>(&self, models: [&M; 2], data: &[M::Datum], bound: f64) -> [Option<Score>; 2] {
        debug_assert!(data.len() <= CHUNK);
        let (mut k, mut cost, mut alive) = ([0usize; 2], [0.0f64; 2], [true; 2]);
        for block in data.chunks(BOUND_STRIDE) {
            match alive {
                [true, true] => {
                    for d in block {
                        let (in0, c0) = self.judge(models[0].residual(d));
                        let (in1, c1) = self.judge(models[1].residual(d));
                        k[0] += (in0 & 1) as usize;
                        k[1] += (in1 & 1) as usize;
                        cost[0] += c0;
                        cost[1] += c1;
                    }
                }
                [false, false] => return [None, None],
                _ => {
                    let h = usize::from(alive[1]);
                    for d in block {
                        let (inlier, c) = self.judge(models[h].residual(d));
                        k[h] += (inlier & 1) as usize;
                        cost[h] += c;
                    }
                }
            }
            for h in 0..2 {
                // As pass_chunk's check with nothing before the chunk.
                alive[h] &= 0.0 + cost[h] < bound;
            }
        }
        [0, 1].map(|h| {
            alive[h].then(|| {
                Score::ZERO.add(Score {
                    inliers: k[h],
                    cost: cost[h],
                })
            })
        })
    }
}

/// A hypothesis drawn ahead of its iteration of [`ransac`], pre-scored
/// beside the one before it (see [`Scorer::pre_score_pair`]).
enum Drawn<M> {
    /// Its sample was degenerate.
    Degenerate,
    /// The model and its pre-score against a bar at least as loose as the
    /// best score when its iteration comes (`None`: it gave up).
    Scored(M, Option<Score>),
}

/// Data between two checks of a scoring pass against the bound of the
/// best score (16: a line hypothesis on a few hundred points gives up
/// sooner than with 64, for 8 % fewer scoring instructions in the scanner
/// bench; the decisions are the same at any stride).
const BOUND_STRIDE: usize = 16;

/// Data per chunk of a scoring pass: the unit of work of the parallel path
/// and of the summation order of both paths.
const CHUNK: usize = 16_384;

/// Smallest data set scored in parallel (smaller ones are not worth the
/// threads' start-up).
#[cfg(feature = "parallel")]
const PARALLEL_MIN: usize = 4 * CHUNK;

/// Inlier indices in a buffer as long as the data (so they can be written
/// without a branch); the first `len` slots are the inliers.
#[derive(Debug, Default)]
struct Inliers {
    slots: Vec<usize>,
    len: usize,
}

impl Inliers {
    fn reset(&mut self, n: usize) {
        if self.slots.len() < n {
            // A fresh zeroed buffer (its pages come zeroed from the system)
            // rather than `resize`, which would write the zeros.
            self.slots = vec![0; n];
        }
        self.len = 0;
    }

    fn as_slice(&self) -> &[usize] {
        &self.slots[..self.len]
    }
}

fn check_params(p: &RansacParams) -> Result<(), GeometryError> {
    let invalid = |name, value, reason| Err(GeometryError::InvalidParameter { name, value, reason });
    match p.threshold {
        Threshold::Fixed(t) if !(t.is_finite() && t > 0.0) => return invalid("threshold", t, "must be finite and > 0"),
        Threshold::MeanPlusSigma { sigmas } if !(sigmas.is_finite() && sigmas >= 0.0) => {
            return invalid("sigmas", sigmas, "must be finite and ≥ 0");
        }
        _ => {}
    }
    if !(p.confidence > 0.0 && p.confidence < 1.0) {
        return invalid("confidence", p.confidence, "must be in (0, 1)");
    }
    if p.max_iterations == 0 || p.min_iterations > p.max_iterations {
        return invalid(
            "max_iterations",
            p.max_iterations as f64,
            "must be ≥ 1 and ≥ min_iterations",
        );
    }
    Ok(())
}

/// Iterations needed for `confidence` given inlier ratio `w` and sample size `s`.
fn needed_iterations(confidence: f64, w: f64, s: usize) -> usize {
    let ws = w.powi(s as i32);
    if ws >= 1.0 - 1e-12 {
        return 1;
    }
    if ws <= 0.0 {
        return usize::MAX;
    }
    let n = (1.0 - confidence).ln() / (1.0 - ws).ln();
    if n.is_finite() {
        n.ceil().max(1.0) as usize
    } else {
        usize::MAX
    }
}

fn derived_threshold<M: Model>(data: &[M::Datum], sigmas: f64) -> Result<f64, GeometryError> {
    let model = M::fit(data).ok_or(GeometryError::Degenerate {
        what: "least-squares fit to all data (for the threshold) failed",
        measure: 0.0,
    })?;
    let stats = ResidualStats::from_values(data.iter().map(|d| model.residual(d)))?;
    // The residuals are non-negative, so `mean` is mean |r|.
    let t = stats.mean + sigmas * stats.std_dev;
    if t > 0.0 {
        Ok(t)
    } else {
        // A perfect fit: every datum is an inlier at any positive threshold.
        Ok(f64::MIN_POSITIVE)
    }
}

/// Scratch buffers of [`ransac`]: the inliers of the current hypothesis
/// and of a trial refit (when collected), and gathered data.
struct Scratch<D> {
    current: Inliers,
    trial: Inliers,
    gathered: Vec<D>,
}

impl<D> Default for Scratch<D> {
    fn default() -> Self {
        Self {
            current: Inliers::default(),
            trial: Inliers::default(),
            gathered: Vec::new(),
        }
    }
}

/// Local optimisation (LO-RANSAC) of `fit` (a model, its score on `set`
/// and the sums of its inliers there, or their indices in
/// `scratch.current`): refits on the inliers while that improves the score
/// on `set`, at most `params.local_optimization` times.
fn local_optimization<M: Model>(
    scorer: &Scorer,
    params: &RansacParams,
    set: &[M::Datum],
    fit: (M, Score, M::Sums),
    scratch: &mut Scratch<M::Datum>,
    rng: &mut Xoshiro256PlusPlus,
) -> (M, Score, M::Sums) {
    let s = M::SAMPLE_SIZE;
    let better = |a: &Score, b: &Score| a.better_than(b, params.scoring);
    let (mut model, mut sc, mut sums) = fit;
    for _ in 0..params.local_optimization {
        if sc.inliers < s {
            break;
        }
        let refit = if M::Sums::KEPT {
            M::fit_sums(&sums)
        } else if scratch.current.len > params.lo_max_points.max(s) {
            let k = params.lo_max_points.max(s);
            let inl = scratch.current.as_slice();
            scratch.gathered.clear();
            scratch
                .gathered
                .extend((0..k).map(|_| set[inl[rng.random_range(0..inl.len())]].clone()));
            M::fit(&scratch.gathered)
        } else {
            M::fit_indices(set, scratch.current.as_slice())
        };
        let Some(refit) = refit else { break };
        let Some((rs, refit_sums)) =
            scorer.refit_pass(&refit, set, &mut scratch.trial, Scorer::bound(&sc, params.scoring))
        else {
            break;
        };
        if !better(&rs, &sc) {
            break;
        }
        (model, sc, sums) = (refit, rs, refit_sums);
        std::mem::swap(&mut scratch.current, &mut scratch.trial);
    }
    (model, sc, sums)
}

/// Statistics of the residuals of `model` at `inliers`: per chunk of
/// [`CHUNK`] inliers (on all cores), merged in order, so the serial and the
/// parallel path give the same bits.
fn inlier_stats<M: Model>(model: &M, data: &[M::Datum], inliers: &[usize]) -> Result<ResidualStats, GeometryError> {
    let chunk = |c: &[usize]| ResidualStats::from_values(c.iter().map(|&i| model.residual(&data[i])));
    #[cfg(feature = "parallel")]
    let parts: Vec<ResidualStats> = if inliers.len() >= PARALLEL_MIN {
        use rayon::prelude::*;
        inliers.par_chunks(CHUNK).map(chunk).collect::<Result<_, _>>()?
    } else {
        inliers.chunks(CHUNK).map(chunk).collect::<Result<_, _>>()?
    };
    #[cfg(not(feature = "parallel"))]
    let parts: Vec<ResidualStats> = inliers.chunks(CHUNK).map(chunk).collect::<Result<_, _>>()?;
    let mut parts = parts.into_iter();
    let first = parts.next().ok_or(GeometryError::TooFewPoints {
        what: "residual statistics",
        got: 0,
        need: 1,
    })?;
    Ok(parts.fold(first, |all, part| all.merge(&part)))
}

/// Robust estimation of a [`Model`] from `data`.
///
/// Errors: fewer data than `max(SAMPLE_SIZE, min_inliers)`, invalid
/// parameters, or no hypothesis with `min_inliers` inliers
/// ([`GeometryError::NoConsensus`]).
///
/// ```
/// use nalgebra::Point3;
/// use weldscan_geometry::{ransac, PlaneModel, RansacParams, Threshold};
/// let mut pts: Vec<Point3<f64>> = (0..100)
///     .map(|i| Point3::new((i % 10) as f64, (i / 10) as f64, 2.0))
///     .collect();
/// pts.push(Point3::new(0.0, 0.0, 50.0)); // an outlier
/// let params = RansacParams { threshold: Threshold::Fixed(0.1), ..Default::default() };
/// let result = ransac::<PlaneModel>(&pts, &params)?;
/// assert_eq!(result.inliers.len(), 100);
/// assert!((result.model.distance - 2.0).abs() < 1e-9);
/// # Ok::<(), weldscan_geometry::GeometryError>(())
/// ```
pub fn ransac<M: Model>(data: &[M::Datum], params: &RansacParams) -> Result<RansacResult<M>, GeometryError> {
    check_params(params)?;
    let s = M::SAMPLE_SIZE;
    let min_inliers = params.min_inliers.max(s);
    if data.len() < min_inliers {
        return Err(GeometryError::TooFewPoints {
            what: "robust estimation",
            got: data.len(),
            need: min_inliers,
        });
    }
    let t = match params.threshold {
        Threshold::Fixed(t) => t,
        Threshold::MeanPlusSigma { sigmas } => derived_threshold::<M>(data, sigmas)?,
    };
    let scorer = Scorer::new(t, params.scoring);
    let better = |a: &Score, b: &Score| a.better_than(b, params.scoring);
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(params.seed);
    // The pre-scoring subset (drawn with replacement), if it is smaller
    // than the data.
    let subset: Vec<M::Datum> = if params.preemptive_subset > 0 && params.preemptive_subset < data.len() {
        (0..params.preemptive_subset)
            .map(|_| data[rng.random_range(0..data.len())].clone())
            .collect()
    } else {
        Vec::new()
    };
    let mut sample: Vec<M::Datum> = Vec::with_capacity(s);
    let mut indices: Vec<usize> = Vec::with_capacity(s);
    let mut scratch = Scratch::default();
    let mut best_inliers = Inliers::default();
    // A hypothesis is scored and locally optimised on the subset when there
    // is one (and then scored on all data only if it still beats the best
    // model there), otherwise on all data.
    let on_subset = !subset.is_empty();
    let set: &[M::Datum] = if on_subset { &subset } else { data };
    // The best model, its score on all data and on the subset (zero without
    // one), and the sums of its inliers.
    let mut best: Option<(M, Score, Score)> = None;
    let mut best_sums = M::Sums::default();
    let mut needed = params.max_iterations;
    let mut iterations = 0;

    let go_on = |iterations: usize, needed: usize| {
        iterations < params.max_iterations && (iterations < params.min_iterations || iterations < needed)
    };
    // A hypothesis is drawn one iteration ahead and pre-scored in the pass
    // of the one before it when nothing between the two draws uses the
    // random generator (the local optimisation draws only when it gathers
    // more inliers than `lo_max_points`, impossible on a set no larger) and
    // the set is one chunk. Its iteration then decides as its own pass
    // would: a new best between the two only lowers the bar (MSAC costs
    // only fall), and a pass that gave up against the looser bar would
    // have given up against the lower one; one that did not has the same
    // score. It is dropped unused if the loop ends first (the generator
    // draws nothing after the loop).
    let pairs = set.len() <= CHUNK && (M::Sums::KEPT || set.len() <= params.lo_max_points.max(s));
    let mut ahead: Option<Drawn<M>> = None;
    let draw = |rng: &mut Xoshiro256PlusPlus, indices: &mut Vec<usize>, sample: &mut Vec<M::Datum>| {
        indices.clear();
        while indices.len() < s {
            let i = rng.random_range(0..data.len());
            if !indices.contains(&i) {
                indices.push(i);
            }
        }
        sample.clear();
        sample.extend(indices.iter().map(|&i| data[i].clone()));
        M::from_sample(sample)
    };

    while go_on(iterations, needed) {
        iterations += 1;
        let (model, pre_score) = match ahead.take() {
            Some(Drawn::Degenerate) => continue,
            Some(Drawn::Scored(model, pre)) => (model, Some(pre)),
            None => match draw(&mut rng, &mut indices, &mut sample) {
                Some(model) => (model, None),
                None => continue,
            },
        };
        // Scoring gives up once the cost shows the hypothesis cannot win.
        let bound = |b: Option<&Score>| b.map_or(f64::INFINITY, |b| Scorer::bound(b, params.scoring));
        let bar = best.as_ref().map(|(_, full, sub)| if on_subset { sub } else { full });
        // On the subset, most hypotheses lose: they are first scored alone,
        // and only the others again with the sums (or indices) of their
        // inliers. The same on all data for a model without sums (its
        // inliers' indices cost a write per datum); both passes give the
        // same score.
        if (on_subset || !M::Sums::KEPT)
            && let Some(b) = bar
        {
            let pre = match pre_score {
                Some(pre) => pre,
                None if pairs && go_on(iterations, needed) => {
                    // Draw the next hypothesis now and score both in one pass.
                    match draw(&mut rng, &mut indices, &mut sample) {
                        Some(next) => {
                            let [pre, next_pre] = scorer.pre_score_pair([&model, &next], set, bound(Some(b)));
                            ahead = Some(Drawn::Scored(next, next_pre));
                            pre
                        }
                        None => {
                            ahead = Some(Drawn::Degenerate);
                            scorer
                                .pass::<M, false, false>(&model, set, &mut scratch.trial, bound(Some(b)))
                                .map(|(sc, _)| sc)
                        }
                    }
                }
                None => scorer
                    .pass::<M, false, false>(&model, set, &mut scratch.trial, bound(Some(b)))
                    .map(|(sc, _)| sc),
            };
            if !pre.is_some_and(|sc| better(&sc, b)) {
                continue;
            }
        }
        let Some((sc, sums)) = scorer.refit_pass(&model, set, &mut scratch.current, bound(bar)) else {
            continue;
        };
        if bar.is_some_and(|b| !better(&sc, b)) {
            continue;
        }
        let (model, sc, sums) = local_optimization(&scorer, params, set, (model, sc, sums), &mut scratch, &mut rng);
        let (full, sums, subset_score) = if on_subset {
            let best_full = best.as_ref().map(|b| &b.1);
            let Some((full, sums)) = scorer.refit_pass(&model, data, &mut scratch.current, bound(best_full)) else {
                continue;
            };
            if best_full.is_some_and(|b| !better(&full, b)) {
                continue;
            }
            (full, sums, sc)
        } else {
            (sc, sums, Score::ZERO)
        };
        let w = full.inliers as f64 / data.len() as f64;
        needed = needed_iterations(params.confidence, w, s);
        std::mem::swap(&mut best_inliers, &mut scratch.current);
        best_sums = sums;
        best = Some((model, full, subset_score));
    }

    let Some((mut model, mut sc, _)) = best else {
        return Err(GeometryError::NoConsensus {
            best_inliers: 0,
            need: min_inliers,
        });
    };
    // Final least-squares refit on all inliers, repeated until the inlier
    // set settles. It is not judged by the truncated score: a model tilted
    // within the threshold band can score marginally better while fitting
    // the inliers worse. These passes collect the inliers' indices.
    // A model with sums writes a refit's inliers over the best model's (if
    // the refit is not kept, the best model's are collected again below);
    // one without needs them for its refit and keeps them until then.
    let mut collected = !M::Sums::KEPT;
    for _ in 0..params.final_refits {
        if sc.inliers < s {
            break;
        }
        let refit = if M::Sums::KEPT {
            M::fit_sums(&best_sums)
        } else {
            M::fit_indices(data, best_inliers.as_slice())
        };
        let Some(refit) = refit else {
            break;
        };
        let out = if M::Sums::KEPT {
            collected = false;
            &mut best_inliers
        } else {
            &mut scratch.trial
        };
        let Some((rs, refit_sums)) = scorer.pass::<M, true, true>(&refit, data, out, f64::INFINITY) else {
            break;
        };
        // Keep the refit unless it lost a noticeable share of the inliers.
        if (rs.inliers as f64) < 0.99 * sc.inliers as f64 {
            break;
        }
        let before = sc.inliers;
        (model, sc, best_sums) = (refit, rs, refit_sums);
        if !M::Sums::KEPT {
            std::mem::swap(&mut best_inliers, &mut scratch.trial);
        }
        collected = true;
        if sc.inliers == before {
            break;
        }
    }
    // The model kept its sums only: one more pass for its inliers' indices
    // (the same inliers as its score's, so it cannot give up).
    if !collected
        && scorer
            .pass::<M, true, false>(&model, data, &mut best_inliers, f64::INFINITY)
            .is_none()
    {
        return Err(GeometryError::NoConsensus {
            best_inliers: 0,
            need: min_inliers,
        });
    }
    if sc.inliers < min_inliers {
        return Err(GeometryError::NoConsensus {
            best_inliers: sc.inliers,
            need: min_inliers,
        });
    }
    let mut inlier_idx = best_inliers.slots;
    inlier_idx.truncate(best_inliers.len);
    inlier_idx.shrink_to_fit();
    Ok(RansacResult {
        model,
        inliers: inlier_idx,
        threshold: t,
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use nalgebra::Point2;
    use rand::rngs::Xoshiro256PlusPlus;
    use rand::{RngExt, SeedableRng};

    use super::{BOUND_STRIDE, Inliers, Model, Scorer};
    use crate::{Line2, Scoring};

    /// Two hypotheses scored in one pass give, each, the bits and the
    /// giving up of its own pass, at bounds that stop neither, one or both
    /// (and a pass shorter than a block), under both scorings.
    #[test]
    fn a_pair_scores_as_two_passes() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
        let point =
            |rng: &mut Xoshiro256PlusPlus| Point2::new(rng.random_range(-50.0..50.0), rng.random_range(-5.0..5.0));
        let mut gave_up = [0usize; 2];
        for trial in 0..400 {
            let n = [BOUND_STRIDE / 2, 300, 1000][trial % 3];
            let data: Vec<Point2<f64>> = (0..n)
                .map(|_| {
                    let p = point(&mut rng);
                    Point2::new(p.x, if rng.random_bool(0.6) { 0.01 * p.y } else { p.y })
                })
                .collect();
            let models: Vec<Line2> = (0..2)
                .map(|_| Line2::from_sample(&[point(&mut rng), point(&mut rng)]).unwrap())
                .collect();
            let scoring = if trial % 2 == 0 { Scoring::Msac } else { Scoring::Ransac };
            let scorer = Scorer::new(rng.random_range(0.05..1.0), scoring);
            let bound = match trial % 5 {
                0 => f64::INFINITY,
                _ => rng.random_range(0.0..(n as f64)),
            };
            let pair = scorer.pre_score_pair([&models[0], &models[1]], &data, bound);
            for (h, m) in models.iter().enumerate() {
                let alone = scorer
                    .pass::<Line2, false, false>(m, &data, &mut Inliers::default(), bound)
                    .map(|(sc, _)| (sc.inliers, sc.cost.to_bits()));
                assert_eq!(
                    pair[h].map(|sc| (sc.inliers, sc.cost.to_bits())),
                    alone,
                    "trial {trial}, hypothesis {h}"
                );
                gave_up[h] += usize::from(alone.is_none());
            }
        }
        // Both hypotheses gave up in some trials and not in others.
        assert!(gave_up.iter().all(|&g| g > 20 && g < 380), "{gave_up:?}");
    }
}
