//! Beyond the paper: convergence of $\sigma$ and $\omega$ in the truncation, and what the
//! paper's cut of the fluid sum at $m \le N - 1$ (eq. TVC-matrices-1) changes.
//!
//! For a given N the fluid sum converges like $m^{-5}$ once $m \gg N$; "converged" means M is
//! doubled from $2N$ until $\sigma$ changes by less than 1e-13 relative (bounded by
//! [`crate::Truncation`]'s largest M).
//!
//! ```
//! let r = fluttering_runtime::small::convergence::rates(8, 7, 0.1, 2.0)?;
//! assert!((r.sigma - 4.0607523).abs() < 1e-6);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::small::matrices::{AddedMass, ModalMatrices};
use crate::small::stability::{compressibility, About, GrowthRates, Spectrum};
use crate::{Chamber, Coefficients, Error, Excess, Truncation};

/// The smallest M (doubling from 2N) past which sigma changes by less than 1e-13.
pub fn converged_fluid_modes(n: usize, lambda: f64, ly: f64) -> Result<usize, Error> {
    let sigma = |m: usize| -> Result<f64, Error> {
        let added = AddedMass::new(Coefficients::new(Truncation::with_fluid_modes(n, m)?), ly)?;
        GrowthRates::new(&added)?.at(lambda)
    };
    let mut m = 2 * n;
    let mut prev = sigma(m)?;
    while 2 * m <= fluttering_derive::MAX_FLUID_MODES {
        let next = sigma(2 * m)?;
        if (next - prev).abs() <= 1e-13 * next.abs() {
            return Ok(m);
        }
        m *= 2;
        prev = next;
    }
    Ok(m)
}

/// $\sigma$ (about mode 2), $\omega$ (about mode 1) and $\beta$ for one truncation.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Rates {
    /// N.
    pub n: usize,
    /// M.
    pub m: usize,
    /// Highest growth rate about the second mode.
    pub sigma: f64,
    /// Lowest frequency about the first mode.
    pub omega: f64,
    /// Compressibility of the unstable mode.
    pub beta: f64,
}

/// The rates for N sheet and M fluid modes.
pub fn rates(n: usize, m: usize, lambda: f64, ly: f64) -> Result<Rates, Error> {
    let mm = ModalMatrices::new(
        Truncation::with_fluid_modes(n, m)?,
        Chamber::new(lambda, ly)?,
    );
    let d = Excess::new(0.01)?;
    let second = Spectrum::new(&mm, About::Second, d)?;
    let unstable = second.principal().ok_or(Error::NoPrincipalMode {
        what: "convergence",
        about: About::Second,
    })?;
    let first = Spectrum::new(&mm, About::First, d)?;
    Ok(Rates {
        n,
        m,
        sigma: unstable.sigma.re,
        omega: first.principal().map(|e| e.sigma.im).unwrap_or(f64::NAN),
        beta: compressibility(&mm, unstable).unwrap_or(f64::NAN),
    })
}

/// One row of the convergence table in N.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ConvergenceRow {
    /// $\lambda$.
    pub lambda: f64,
    /// With the paper's M = N - 1.
    pub paper: Rates,
    /// With the fluid sum converged.
    pub converged: Rates,
}

/// $\sigma$, $\omega$, $\beta$ for each N in `ns` at $(\lambda, L_y)$, with M = N - 1 and with M
/// converged.
///
/// The rows run in parallel (rayon; each by one thread, collected in the order of `ns`).
pub fn in_n(ns: &[usize], lambda: f64, ly: f64) -> Result<Vec<ConvergenceRow>, Error> {
    use rayon::prelude::*;
    ns.par_iter()
        .map(|&n| {
            let m = converged_fluid_modes(n, lambda, ly)?;
            Ok(ConvergenceRow {
                lambda,
                paper: rates(n, n - 1, lambda, ly)?,
                converged: rates(n, m, lambda, ly)?,
            })
        })
        .collect()
}

/// One row of the dynamics' convergence in N: the run to $t_p$ from $v_{du}(0) = 0.01v_{cr}$,
/// $\Delta = 0.01$, with the fluid sum converged.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DynamicsRow {
    /// $\lambda$.
    pub lambda: f64,
    /// N.
    pub n: usize,
    /// M (converged for $\sigma$, [`converged_fluid_modes`]).
    pub m: usize,
    /// The run's summary (its `integrator` names the method [`crate::small::stepper`] chose).
    pub summary: crate::run::Summary,
    /// Wall time of the run in seconds (not part of any comparison).
    pub seconds: f64,
}

/// The dynamics to $t_p$ for each N in `ns` and each $\lambda$ in `lambdas` at $L_y$ with the
/// fluid sum converged, ordered by $\lambda$ then N; the rows run in parallel (rayon), each by
/// one thread, so the results do not depend on the scheduling.
pub fn dynamics_in_n(ns: &[usize], lambdas: &[f64], ly: f64) -> Result<Vec<DynamicsRow>, Error> {
    use rayon::prelude::*;
    let v0 = crate::InitialVolume::from_ratio(Excess::new(0.01)?, 0.01)?;
    // The largest N first: the longest runs start at once.
    let mut pairs: Vec<(usize, f64)> = ns
        .iter()
        .flat_map(|&n| lambdas.iter().map(move |&l| (n, l)))
        .collect();
    pairs.sort_by_key(|p| std::cmp::Reverse(p.0));
    let mut rows: Vec<DynamicsRow> = pairs
        .par_iter()
        .map(|&(n, lambda)| {
            let m = converged_fluid_modes(n, lambda, ly)?;
            let mm = ModalMatrices::new(
                Truncation::with_fluid_modes(n, m)?,
                Chamber::new(lambda, ly)?,
            );
            let start = std::time::Instant::now();
            let (summary, _) = crate::small::dynamics::simulate(
                &mm,
                v0,
                crate::small::dynamics::Options::default(),
            )?;
            Ok(DynamicsRow {
                lambda,
                n,
                m,
                summary,
                seconds: start.elapsed().as_secs_f64(),
            })
        })
        .collect::<Result<_, Error>>()?;
    let rank = |l: f64| lambdas.iter().position(|&x| x == l).unwrap_or(0);
    rows.sort_by_key(|r| (rank(r.lambda), r.n));
    Ok(rows)
}

/// What the cut $m \le N - 1$ changes at one $(\lambda, L_y)$ for a given N.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct TruncationEffect {
    /// $\lambda$.
    pub lambda: f64,
    /// $L_y$.
    pub ly: f64,
    /// $\|T_{M=N-1} - T_\infty\|_{max}/\|T_\infty\|_{max}$.
    pub t: f64,
    /// Relative change of $\sigma$.
    pub sigma: f64,
    /// Relative change of $\omega$.
    pub omega: f64,
    /// Relative change of $\beta$.
    pub beta: f64,
}

/// The effect of the fluid-sum cut for N sheet modes over a grid of $(\lambda, L_y)$.
pub fn truncation_effect(
    n: usize,
    lambdas: &[f64],
    lys: &[f64],
) -> Result<Vec<TruncationEffect>, Error> {
    let mut out = Vec::new();
    for &ly in lys {
        for &lambda in lambdas {
            let m = converged_fluid_modes(n, lambda, ly)?;
            let ch = Chamber::new(lambda, ly)?;
            let t_cut = ModalMatrices::new(Truncation::new(n)?, ch);
            let t_inf = ModalMatrices::new(Truncation::with_fluid_modes(n, m)?, ch);
            let dt = (t_cut.t() - t_inf.t()).amax() / t_inf.t().amax();
            let (a, b) = (rates(n, n - 1, lambda, ly)?, rates(n, m, lambda, ly)?);
            let rel = |x: f64, y: f64| ((x - y) / y).abs();
            out.push(TruncationEffect {
                lambda,
                ly,
                t: dt,
                sigma: rel(a.sigma, b.sigma),
                omega: rel(a.omega, b.omega),
                beta: rel(a.beta, b.beta),
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn converged_fluid_sum_is_converged() {
        let m = converged_fluid_modes(8, 0.1, 2.0).unwrap();
        let a = rates(8, m, 0.1, 2.0).unwrap();
        let b = rates(8, 2 * m, 0.1, 2.0).unwrap();
        assert!((a.sigma - b.sigma).abs() <= 1e-12 * a.sigma);
        assert!((a.omega - b.omega).abs() <= 1e-9 * a.omega);
    }
}
