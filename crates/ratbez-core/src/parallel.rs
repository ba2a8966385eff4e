//! Independent per-element work (segments, patches) on rayon's pool when there is enough of it, with results
//! and errors exactly as a sequential loop gives them.

/// Elements from which [`in_order`] works in parallel.
pub const PARALLEL_SEGMENTS: usize = 256;

/// `f(0), …, f(n − 1)` with the first error in index order: on rayon's pool from [`PARALLEL_SEGMENTS`]
/// items, each alone, so the result never depends on the thread count.
pub fn in_order<T: Send, E: Send>(
    n: usize,
    f: impl Fn(usize) -> std::result::Result<T, E> + Sync + Send,
) -> std::result::Result<Vec<T>, E> {
    if n < PARALLEL_SEGMENTS {
        return (0..n).map(f).collect();
    }
    use rayon::prelude::*;
    let all: Vec<std::result::Result<T, E>> = (0..n).into_par_iter().with_min_len(16).map(f).collect();
    all.into_iter().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_error_in_index_order_whatever_the_threads() {
        let f = |i: usize| if i % 300 == 299 { Err(i) } else { Ok(i * 2) };
        for n in [10, 1000] {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
            let r = pool.install(|| in_order(n, f));
            assert_eq!(r, (0..n).map(f).collect::<Result<Vec<_>, _>>());
        }
        assert_eq!(in_order(1000, f), Err(299));
        assert_eq!(in_order(290, f).unwrap().len(), 290);
    }
}
