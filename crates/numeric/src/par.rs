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

#[cfg(all(test, feature = "parallel"))]
mod tests {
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
