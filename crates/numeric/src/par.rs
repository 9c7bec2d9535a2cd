//! The one switch between rayon and a plain loop for the crates' per-item
//! work (views, frames, snaps): with the `parallel` feature the items are
//! processed on rayon's pool, without it one after the other. Either way
//! the results come back in input order and each item's result depends on
//! that item only, so both paths give the same bits.
//!
//! The feature is shared: a crate that enables `weldscan-numeric/parallel`
//! (the camera, profile, groove and facade crates do by default) turns it
//! on for every user of this module in the build.

use crate::NumericError;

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

/// `items.iter().flat_map(…)` with per-worker state: `fill(state, item,
/// buf)` writes the item's outputs into `buf` (cleared before each call),
/// and the outputs of all items come back joined in item order, with each
/// item's count. With the `parallel` feature on all cores and written
/// straight into the result (no per-item vectors kept: a scan's cloud is
/// allocated once); for that `fill` runs twice per item, once to count and
/// once (or twice, for an item split between two workers) to copy, and
/// must give the same outputs each time: an item whose count changes gives
/// [`NumericError::ItemCountChanged`] (the first such item; never a panic).
///
/// ```
/// let (all, counts) = weldscan_numeric::par::flat_map_with(&[2, 0, 3], || (), |_, &n, buf: &mut Vec<u32>| {
///     buf.extend(0..n);
/// })?;
/// assert_eq!(all, vec![0, 1, 0, 1, 2]);
/// assert_eq!(counts, vec![2, 0, 3]);
/// # Ok::<(), weldscan_numeric::NumericError>(())
/// ```
#[cfg(feature = "parallel")]
pub fn flat_map_with<T: Sync, S, R: Clone + Send + Sync>(
    items: &[T],
    init: impl Fn() -> S + Sync + Send,
    fill: impl Fn(&mut S, &T, &mut Vec<R>) + Sync + Send,
) -> Result<(Vec<R>, Vec<usize>), NumericError> {
    use rayon::prelude::*;
    use std::sync::OnceLock;
    use std::sync::atomic::{AtomicUsize, Ordering};
    // One output of the first pass, written where a changed count leaves
    // an output missing (the result is an error then, but the copy needs
    // a value to write without a panic).
    let any_output: OnceLock<R> = OnceLock::new();
    let counts: Vec<usize> = items
        .par_iter()
        .map_init(
            || (init(), Vec::new()),
            |(state, buf), item| {
                buf.clear();
                fill(state, item, buf);
                if let Some(first) = buf.first()
                    && any_output.get().is_none()
                {
                    let _ = any_output.set(first.clone());
                }
                buf.len()
            },
        )
        .collect();
    // Where each item's outputs start in the result.
    let starts: Vec<usize> = counts
        .iter()
        .scan(0, |at, &c| {
            let start = *at;
            *at += c;
            Some(start)
        })
        .collect();
    let total: usize = counts.iter().sum();
    // Without outputs there is nothing to copy (and no count to change).
    let Some(any_output) = any_output.get() else {
        return Ok((Vec::new(), counts));
    };
    // The first item whose count changed (`usize::MAX`: none).
    let changed = AtomicUsize::new(usize::MAX);
    // Per worker the item whose outputs it holds: made again (its start
    // found by a binary search, the last of equal starts being the item
    // with outputs) only when an output lies outside its count. Pieces of
    // at least an eighth of a worker's share: an item split between two
    // pieces is made once more, so few pieces make few items twice.
    let min_len = (total / (8 * rayon::current_num_threads())).max(4096);
    let all = (0..total)
        .into_par_iter()
        .with_min_len(min_len)
        .map_init(
            || (init(), Vec::new(), None::<usize>),
            |(state, buf, held), i| {
                let k = match *held {
                    Some(k) if i >= starts[k] && i < starts[k] + counts[k] => k,
                    _ => {
                        let k = starts.partition_point(|&s| s <= i) - 1;
                        buf.clear();
                        fill(state, &items[k], buf);
                        if buf.len() != counts[k] {
                            changed.fetch_min(k, Ordering::Relaxed);
                        }
                        *held = Some(k);
                        k
                    }
                };
                buf.get(i - starts[k]).unwrap_or(any_output).clone()
            },
        )
        .collect();
    match changed.into_inner() {
        usize::MAX => Ok((all, counts)),
        item => {
            // The count it gives when called again (for the error).
            let (mut state, mut buf) = (init(), Vec::new());
            fill(&mut state, &items[item], &mut buf);
            Err(NumericError::ItemCountChanged {
                item,
                counted: counts[item],
                got: buf.len(),
            })
        }
    }
}

/// `items.iter().flat_map(…)` with per-worker state: `fill(state, item,
/// buf)` writes the item's outputs into `buf` (cleared before each call),
/// and the outputs of all items come back joined in item order, with each
/// item's count. With the `parallel` feature on all cores and written
/// straight into the result (no per-item vectors kept: a scan's cloud is
/// allocated once); for that `fill` runs twice per item, once to count and
/// once (or twice, for an item split between two workers) to copy, and
/// must give the same outputs each time: an item whose count changes gives
/// [`NumericError::ItemCountChanged`] (the first such item; never a panic).
///
/// ```
/// let (all, counts) = weldscan_numeric::par::flat_map_with(&[2, 0, 3], || (), |_, &n, buf: &mut Vec<u32>| {
///     buf.extend(0..n);
/// })?;
/// assert_eq!(all, vec![0, 1, 0, 1, 2]);
/// assert_eq!(counts, vec![2, 0, 3]);
/// # Ok::<(), weldscan_numeric::NumericError>(())
/// ```
#[cfg(not(feature = "parallel"))]
pub fn flat_map_with<T: Sync, S, R: Clone + Send + Sync>(
    items: &[T],
    init: impl Fn() -> S + Sync + Send,
    fill: impl Fn(&mut S, &T, &mut Vec<R>) + Sync + Send,
) -> Result<(Vec<R>, Vec<usize>), NumericError> {
    let mut state = init();
    let (mut all, mut counts) = (Vec::new(), Vec::with_capacity(items.len()));
    let mut buf = Vec::new();
    for item in items {
        buf.clear();
        fill(&mut state, item, &mut buf);
        counts.push(buf.len());
        all.extend_from_slice(&buf);
    }
    Ok((all, counts))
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
    fn flat_map_with_joins_in_order_on_any_thread_count() {
        // Items of many output counts, none among them, past a worker's share.
        let items: Vec<u64> = (0..300).collect();
        let fill = |calls: &mut usize, &k: &u64, buf: &mut Vec<u64>| {
            *calls += 1;
            buf.extend((0..(k * 37) % 211).map(|j| k * 1000 + j));
        };
        let serial: Vec<u64> = items
            .iter()
            .flat_map(|&k| (0..(k * 37) % 211).map(move |j| k * 1000 + j))
            .collect();
        let counts: Vec<usize> = items.iter().map(|&k| ((k * 37) % 211) as usize).collect();
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let out = pool.install(|| super::flat_map_with(&items, || 0usize, fill));
            assert_eq!(out, Ok((serial.clone(), counts.clone())), "{threads} threads");
        }
        assert_eq!(
            super::flat_map_with(&[] as &[u64], || 0usize, fill),
            Ok((vec![], vec![]))
        );
    }

    #[test]
    fn a_count_that_changes_between_calls_is_an_error_not_a_panic() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        // Item 150 gives one output fewer, one more, or none from its
        // second call on; every other item 40 outputs each time.
        for change in [-1i64, 1, -40] {
            let calls = AtomicUsize::new(0);
            let items: Vec<u64> = (0..300).collect();
            let fill = |_: &mut (), &k: &u64, buf: &mut Vec<u64>| {
                let mut n = 40i64;
                if k == 150 && calls.fetch_add(1, Ordering::Relaxed) > 0 {
                    n += change;
                }
                buf.extend((0..n as u64).map(|j| k * 1000 + j));
            };
            for threads in [1, 2, 3] {
                calls.store(0, Ordering::Relaxed);
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
                let out = pool.install(|| super::flat_map_with(&items, || (), fill));
                let expected = crate::NumericError::ItemCountChanged {
                    item: 150,
                    counted: 40,
                    got: (40 + change) as usize,
                };
                assert_eq!(out, Err(expected), "{threads} threads, change {change}");
            }
        }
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
