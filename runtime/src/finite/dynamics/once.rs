//! Nonlinear runs computed once per process: [`simulate_once`].
//!
//! The claims registry (FIN-3..5) and the documentation's figures run the same nonlinear runs
//! (Delta = 0.01, L_y = 2, the coarse resolution), a second each; `fluttering docs` computes
//! both side by side. A run is a deterministic function of its parameters, so a cache keyed by
//! all of them ([`crate::memo::Memo`]) is invisible in the results: the first caller computes
//! the run on its own thread (bit for bit what [`super::simulate`] returns) and a concurrent
//! caller with the same key waits for it. Errors are cached like results.
//!
//! Only callers that name this function use the cache (the registry's fixed runs and the
//! figures: a few dozen runs, each a summary and at most a few thousand samples); a key with a
//! NaN never equals itself and is computed each time.

use super::Options;
use super::{simulate, Resolution, Run};
use crate::memo::Memo;
use crate::run::Until;
use crate::{Chamber, Error, Excess, InitialVolume};

/// Everything that decides a run.
#[derive(Clone, Copy, PartialEq)]
struct Key {
    chamber: Chamber,
    v0: InitialVolume,
    res: Resolution,
    options: Options,
}

static RUNS: Memo<Key, Result<Run, Error>> = Memo::new();

/// [`simulate`], computed at most once per process for each set of parameters.
pub fn simulate_once(
    chamber: Chamber,
    v0: InitialVolume,
    res: Resolution,
    options: Options,
) -> Result<Run, Error> {
    let key = Key {
        chamber,
        v0,
        res,
        options,
    };
    RUNS.get(key, || simulate(chamber, v0, res, options))
}

/// Delta of the paper's nonlinear runs.
pub const PAPER_DELTA: f64 = 0.01;

/// The paper's nonlinear runs (its figures of the nonlinear model): Delta = 0.01, L_y = 2, the
/// coarse resolution, v_du(0) = `ratio` v_cr, at `lambda`, stopping by `until`, the states
/// recorded with `record`; through [`simulate_once`], so the claims (FIN-3..7) and the
/// documentation's figures share them.
pub fn paper_run(lambda: f64, ratio: f64, until: Until, record: bool) -> Result<Run, Error> {
    let options = Options {
        until,
        record,
        ..Options::default()
    };
    simulate_once(
        Chamber::new(lambda, 2.0)?,
        InitialVolume::from_ratio(Excess::new(PAPER_DELTA)?, ratio)?,
        Resolution::COARSE,
        options,
    )
}

/// Compute these [`paper_run`]s `(lambda, ratio, until, record)` on rayon's threads, each whole
/// on one thread, before a caller reads them in its own order (so what it reads does not
/// depend on the scheduling); a run's error is cached too and surfaces at the reading.
pub fn prefetch_paper_runs(runs: &[(f64, f64, Until, bool)]) {
    use rayon::prelude::*;
    runs.par_iter()
        .with_max_len(1)
        .for_each(|&(lambda, ratio, until, record)| {
            let _ = paper_run(lambda, ratio, until, record);
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cached_run_is_the_run() {
        let res = Resolution {
            modes: 6,
            panels: 32,
            grid: 32,
        };
        let chamber = Chamber::new(100.0, 2.0).unwrap();
        let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), 0.01).unwrap();
        let options = Options {
            until: crate::run::Until::Time(0.05),
            ..Options::default()
        };
        let direct = simulate(chamber, v0, res, options).unwrap();
        // Two threads at once: one computes, the other waits; both get the same bits.
        let (a, b) = std::thread::scope(|s| {
            let a = s.spawn(|| simulate_once(chamber, v0, res, options).unwrap());
            let b = s.spawn(|| simulate_once(chamber, v0, res, options).unwrap());
            (a.join().unwrap(), b.join().unwrap())
        });
        for run in [&a, &b] {
            assert_eq!(run.summary.steps, direct.summary.steps);
            assert_eq!(
                run.summary.energy_drift.to_bits(),
                direct.summary.energy_drift.to_bits()
            );
            assert_eq!(run.summary.t_end.to_bits(), direct.summary.t_end.to_bits());
        }
        // Other parameters are another run.
        let later = Options {
            until: crate::run::Until::Time(0.06),
            ..options
        };
        let c = simulate_once(chamber, v0, res, later).unwrap();
        assert!(c.summary.steps > direct.summary.steps);
        // Errors are returned (and cached) as errors.
        let bad = Options {
            dt: Some(-1.0),
            ..options
        };
        assert!(simulate_once(chamber, v0, res, bad).is_err());
        assert!(simulate_once(chamber, v0, res, bad).is_err());
    }
}
