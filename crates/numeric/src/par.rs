//! The one switch between rayon and a plain loop for the crates' per-item
//! work (views, frames, snaps): with the `parallel` feature the items are
//! processed on rayon's pool, without it one after the other. Either way
//! the results come back in input order and each item's result depends on
//! that item only, so both paths give the same bits.
//!
//! The feature is shared: a crate that enables `weldscan-numeric/parallel`
//! (the camera, profile, groove and facade crates do by default) turns it
//! on for every user of this module in the build.

/// `items.iter().map(f).collect()`, on all cores with the `parallel` feature.
///
/// ```
/// let squares = weldscan_numeric::par::map(&[1, 2, 3], |x| x * x);
/// assert_eq!(squares, vec![1, 4, 9]);
/// ```
#[cfg(feature = "parallel")]
pub fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    use rayon::prelude::*;
    items.par_iter().map(f).collect()
}

/// `items.iter().map(f).collect()`, on all cores with the `parallel` feature.
///
/// ```
/// let squares = weldscan_numeric::par::map(&[1, 2, 3], |x| x * x);
/// assert_eq!(squares, vec![1, 4, 9]);
/// ```
#[cfg(not(feature = "parallel"))]
pub fn map<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync + Send) -> Vec<R> {
    items.iter().map(f).collect()
}

/// [`map`] with per-worker state made by `init` (scratch memory such as a
/// stripe extractor's): `f` must not let the state change its results.
///
/// ```
/// let lens = weldscan_numeric::par::map_with(&["ab", "c"], Vec::new, |buf: &mut Vec<char>, s| {
///     buf.clear();
///     buf.extend(s.chars());
///     buf.len()
/// });
/// assert_eq!(lens, vec![2, 1]);
/// ```
#[cfg(feature = "parallel")]
pub fn map_with<T: Sync, S, R: Send>(
    items: &[T],
    init: impl Fn() -> S + Sync + Send,
    f: impl Fn(&mut S, &T) -> R + Sync + Send,
) -> Vec<R> {
    use rayon::prelude::*;
    items.par_iter().map_init(init, f).collect()
}

/// [`map`] with per-worker state made by `init` (scratch memory such as a
/// stripe extractor's): `f` must not let the state change its results.
///
/// ```
/// let lens = weldscan_numeric::par::map_with(&["ab", "c"], Vec::new, |buf: &mut Vec<char>, s| {
///     buf.clear();
///     buf.extend(s.chars());
///     buf.len()
/// });
/// assert_eq!(lens, vec![2, 1]);
/// ```
#[cfg(not(feature = "parallel"))]
pub fn map_with<T: Sync, S, R: Send>(
    items: &[T],
    init: impl Fn() -> S + Sync + Send,
    f: impl Fn(&mut S, &T) -> R + Sync + Send,
) -> Vec<R> {
    let mut state = init();
    items.iter().map(|t| f(&mut state, t)).collect()
}

/// `parts.concat()`: the parts joined in order, copied on all cores with
/// the `parallel` feature (a scan's per-snap points into one cloud: a
/// serial copy of ~100 MB would hold up the other cores).
///
/// ```
/// let joined = weldscan_numeric::par::concat(&[vec![1, 2], vec![], vec![3]]);
/// assert_eq!(joined, vec![1, 2, 3]);
/// ```
#[cfg(feature = "parallel")]
pub fn concat<T: Clone + Send + Sync>(parts: &[Vec<T>]) -> Vec<T> {
    use rayon::prelude::*;
    // Where each part starts in the output.
    let starts: Vec<usize> = parts
        .iter()
        .scan(0, |at, p| {
            let start = *at;
            *at += p.len();
            Some(start)
        })
        .collect();
    let total = parts.iter().map(Vec::len).sum();
    // Per worker the part that held its last item: found again (a binary
    // search, the last of equal starts being the non-empty one) only when
    // an item lies outside it.
    (0..total)
        .into_par_iter()
        .with_min_len(4096)
        .map_init(
            || 0usize,
            |part, i| {
                if i < starts[*part] || i >= starts[*part] + parts[*part].len() {
                    *part = starts.partition_point(|&s| s <= i) - 1;
                }
                parts[*part][i - starts[*part]].clone()
            },
        )
        .collect()
}

/// `parts.concat()`: the parts joined in order, copied on all cores with
/// the `parallel` feature (a scan's per-snap points into one cloud: a
/// serial copy of ~100 MB would hold up the other cores).
///
/// ```
/// let joined = weldscan_numeric::par::concat(&[vec![1, 2], vec![], vec![3]]);
/// assert_eq!(joined, vec![1, 2, 3]);
/// ```
#[cfg(not(feature = "parallel"))]
pub fn concat<T: Clone + Send + Sync>(parts: &[Vec<T>]) -> Vec<T> {
    parts.concat()
}

#[cfg(all(test, feature = "parallel"))]
mod tests {
    #[test]
    fn concat_joins_in_order_on_any_thread_count() {
        // Parts of many sizes, empty ones among them, past a worker's share.
        let parts: Vec<Vec<u64>> = (0..300u64)
            .map(|k| (0..(k * 37) % 211).map(|j| k * 1000 + j).collect())
            .collect();
        let serial = parts.concat();
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            assert_eq!(pool.install(|| super::concat(&parts)), serial, "{threads} threads");
        }
        assert!(super::concat::<u64>(&[]).is_empty());
        assert!(super::concat::<u64>(&[vec![], vec![]]).is_empty());
    }

    #[test]
    fn one_and_three_threads_agree() {
        let items: Vec<f64> = (0..1000).map(|i| i as f64 * 0.37).collect();
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| super::map(&items, |x| (x.sin() * 1e3).exp_m1()))
        };
        assert_eq!(run(1), run(3));
    }
}
