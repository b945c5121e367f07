//! Parameter grids: log-spaced points, the one definition used by the sweeps, the claims, the
//! figures and the benchmarks.
//!
//! ```
//! use fluttering_runtime::sampling::logspace;
//! let l = logspace(1e-3, 1e3, 7);
//! assert_eq!(l.len(), 7);
//! assert!((l[3] - 1.0).abs() < 1e-15 && l[0] == 1e-3 && l[6] == 1e3);
//! ```

/// The `i`-th of `k` log-spaced points from `a` to `b`, both ends included (exactly `a` at
/// `i = 0` and `b` at `i = k - 1`); `a` for `k = 1`. Each point is computed from its index
/// alone, so a sweep split into shards yields the same values as the whole.
pub fn logspace_point(a: f64, b: f64, k: usize, i: usize) -> f64 {
    if k <= 1 || i == 0 {
        a
    } else if i == k - 1 {
        b
    } else {
        a * (b / a).powf(i as f64 / (k - 1) as f64)
    }
}

/// `k` log-spaced points from `a` to `b`, both ends included.
pub fn logspace(a: f64, b: f64, k: usize) -> Vec<f64> {
    (0..k).map(|i| logspace_point(a, b, k, i)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ratios_are_constant_and_ends_exact() {
        let l = logspace(2.0, 2e4, 9);
        for w in l.windows(2) {
            assert!((w[1] / w[0] - 10f64.sqrt()).abs() < 1e-14);
        }
        assert_eq!((l[0], l[8]), (2.0, 2e4));
        assert_eq!(logspace(5.0, 7.0, 1), vec![5.0]);
        assert!(logspace(1.0, 2.0, 0).is_empty());
    }
}
