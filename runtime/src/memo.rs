//! Process-wide memo tables for deterministic functions: [`Memo`].
//!
//! A value that is a deterministic function of its key (a nonlinear run of its parameters, a
//! Chebyshev grid of its degree) is computed once per process and handed out as clones, which
//! is invisible in the results. The first caller of a key computes it on its own thread; a
//! concurrent caller of the same key waits for it instead of computing it again. A key that
//! never equals itself (a NaN in it) is computed each time.

use std::sync::{Arc, Mutex, OnceLock};

/// A table from keys to values computed at most once each (see the module docs).
pub struct Memo<K, V> {
    entries: Mutex<Vec<(K, Arc<OnceLock<V>>)>>,
}

impl<K: PartialEq, V: Clone> Memo<K, V> {
    /// An empty table (usable in a `static`).
    pub const fn new() -> Memo<K, V> {
        Memo {
            entries: Mutex::new(Vec::new()),
        }
    }

    /// The value of `key`, computed by `compute` if no caller has computed it before.
    pub fn get(&self, key: K, compute: impl FnOnce() -> V) -> V {
        let cell = {
            // A poisoned lock only means another caller panicked while holding it; the list
            // itself is always whole (one push), so it is used as it is.
            let mut entries = self.entries.lock().unwrap_or_else(|p| p.into_inner());
            match entries.iter().find(|(k, _)| *k == key) {
                Some((_, cell)) => Arc::clone(cell),
                None => {
                    let cell = Arc::new(OnceLock::new());
                    entries.push((key, Arc::clone(&cell)));
                    cell
                }
            }
        };
        cell.get_or_init(compute).clone()
    }
}

impl<K: PartialEq, V: Clone> Default for Memo<K, V> {
    fn default() -> Self {
        Memo::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    #[test]
    fn each_key_is_computed_once_even_from_two_threads() {
        let memo: Memo<u32, u64> = Memo::new();
        let calls = AtomicUsize::new(0);
        let slow = |k: u32| {
            calls.fetch_add(1, Ordering::SeqCst);
            std::thread::sleep(std::time::Duration::from_millis(20));
            u64::from(k) * 3
        };
        let (a, b) = std::thread::scope(|s| {
            let a = s.spawn(|| memo.get(7, || slow(7)));
            let b = s.spawn(|| memo.get(7, || slow(7)));
            (a.join().unwrap(), b.join().unwrap())
        });
        assert_eq!((a, b), (21, 21));
        assert_eq!(memo.get(7, || unreachable!()), 21);
        assert_eq!(calls.load(Ordering::SeqCst), 1);
        assert_eq!(memo.get(8, || slow(8)), 24);
        assert_eq!(calls.load(Ordering::SeqCst), 2);
        // A NaN key never equals itself: computed each time.
        let nan: Memo<f64, u8> = Memo::new();
        assert_eq!(nan.get(f64::NAN, || 1), 1);
        assert_eq!(nan.get(f64::NAN, || 2), 2);
    }
}
