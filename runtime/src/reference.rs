//! Reference problems every route must solve, written once and run by one harness over every
//! solver (as diffsol's `test_models`): the massless-sheet limit $\lambda \to 0$, the in-vacuo
//! limit $\lambda \to \infty$, and the small-amplitude limit $\Delta \to 0$ of the finite-Δ
//! routes. A new solver joins by adding one entry to [`stability_routes`] or [`run_routes`].
//!
//! The limits, and why they must hold to 1e-9:
//! * $\lambda \to 0$: the fluid's inertia alone, so time scales as $\lambda^{1/2}$: the rate
//!   over $\sqrt\lambda$, $\sigma t_p$ and $\bar p_{ud}(t_p)$ reach limits with $O(\lambda)$
//!   corrections, so their values at $10^{-100}$ .. subnormal $\lambda$ equal those at
//!   $10^{-12}$ to ~1e-12 (a solve that lets $M_f/\lambda$ overflow gives 0, NaN or inf there);
//! * $\lambda \to \infty$: the sheet alone, the rate reaches its in-vacuo value with
//!   $O(1/\lambda)$ corrections, up to `f64::MAX`;
//! * $\Delta \to 0$: the finite-Δ rates approach the small-amplitude rate of the same chamber
//!   linearly in $\Delta$ (ten times the excess length, ten times the correction, within 20%).

use crate::finite::resolution::Resolution;
use crate::finite::{dynamics, stability, strong_form};
use crate::small::matrices::{AddedMass, ModalMatrices};
use crate::small::stability::{GrowthRates, Spectrum};
use crate::{About, Chamber, Error, Excess, InitialVolume, Truncation};

/// A route to the growth rate (about the second mode) or frequency (about the first) at
/// $(\lambda, \Delta)$, $L_y = 2$.
pub(crate) struct StabilityRoute {
    pub name: &'static str,
    pub about: &'static [About],
    /// Whether the route is a finite-Δ one (then it has the $\Delta \to 0$ limit).
    pub finite: bool,
    pub rate: fn(About, f64, f64) -> Result<f64, Error>,
}

/// A route to $(\sigma t_p, \bar p_{ud}(t_p))$ at $\lambda$ ($\Delta = 0.01$, $L_y = 2$,
/// $v_{du}(0) = 0.01 v_{du}^{cr}$).
pub(crate) struct RunRoute {
    pub name: &'static str,
    pub peak: fn(f64) -> Result<(f64, f64), Error>,
}

/// A coarse finite-Δ resolution: the limits are properties of every resolution.
const COARSE: Resolution = Resolution {
    modes: 6,
    panels: 32,
    grid: 32,
};

fn small_matrices(n: usize, lambda: f64) -> Result<ModalMatrices, Error> {
    Ok(ModalMatrices::new(
        Truncation::new(n)?,
        Chamber::new(lambda, 2.0)?,
    ))
}

/// Every stability solver of both models.
pub(crate) fn stability_routes() -> Vec<StabilityRoute> {
    vec![
        StabilityRoute {
            name: "small-amplitude eigen-solve (N = 8)",
            about: &[About::Second, About::First],
            finite: false,
            rate: |about, lambda, _| {
                let m = small_matrices(8, lambda)?;
                let s = Spectrum::new(&m, about, Excess::new(0.01)?)?;
                let p = s.principal().ok_or(Error::NoPrincipalMode {
                    what: "reference",
                    about,
                })?;
                Ok(p.sigma.re.max(p.sigma.im))
            },
        },
        StabilityRoute {
            name: "small-amplitude lambda sweep (N = 8)",
            about: &[About::Second],
            finite: false,
            rate: |_, lambda, _| {
                let tr = Truncation::new(8)?;
                let added = AddedMass::new(crate::Coefficients::new(tr), 2.0)?;
                GrowthRates::new(&added)?.at(lambda)
            },
        },
        StabilityRoute {
            name: "finite-Delta Rayleigh-Ritz",
            about: &[About::Second, About::First],
            finite: true,
            rate: |about, lambda, delta| {
                let p = stability::FiniteProblem::new(
                    Excess::new(delta)?,
                    2.0,
                    about,
                    COARSE,
                    stability::Kinematics::Consistent,
                )?;
                Ok(p.at(lambda)?.rate)
            },
        },
        StabilityRoute {
            name: "finite-Delta strong form",
            about: &[About::Second, About::First],
            finite: true,
            rate: |about, lambda, delta| {
                let ch = Chamber::new(lambda, 2.0)?;
                Ok(strong_form::strong_form(Excess::new(delta)?, ch, about, 24, COARSE)?.rate)
            },
        },
        StabilityRoute {
            name: "nonlinear stepper's linearization",
            about: &[About::Second],
            finite: true,
            rate: |_, lambda, delta| {
                let d = Excess::new(delta)?;
                let res = Resolution { grid: 48, ..COARSE };
                let m = dynamics::Model::new(d, Chamber::new(lambda, 2.0)?, res)?;
                let base = crate::finite::statics::Elastica::mode(d, 2, 64)?;
                let (q, _) = m.equilibrium(&base, 0.0)?;
                m.linearized_rate(&q)
            },
        },
    ]
}

/// Every simulator of both models.
pub(crate) fn run_routes() -> Vec<RunRoute> {
    fn v0() -> Result<InitialVolume, Error> {
        InitialVolume::from_ratio(Excess::new(0.01)?, 0.01)
    }
    fn need(x: Option<f64>) -> Result<f64, Error> {
        x.ok_or(Error::NeverPeaks {
            event: crate::Event::Peak,
            t_end: f64::NAN,
        })
    }
    vec![
        RunRoute {
            name: "small-amplitude DOP853 (N = 4)",
            peak: |lambda| {
                let m = small_matrices(4, lambda)?;
                let (s, _) = crate::small::dynamics::simulate(&m, v0()?, Default::default())?;
                Ok((need(s.sigma_t_peak)?, need(s.p_bar_peak)?))
            },
        },
        RunRoute {
            name: "nonlinear RK4",
            peak: |lambda| {
                let ch = Chamber::new(lambda, 2.0)?;
                let r = dynamics::simulate(ch, v0()?, COARSE, Default::default())?;
                Ok((need(r.summary.sigma_t_peak)?, need(r.summary.p_bar_peak)?))
            },
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    const TINY: [f64; 4] = [1e-100, 1e-200, 1e-300, f64::MIN_POSITIVE / 4.0];
    const HUGE: [f64; 3] = [1e100, 1e300, f64::MAX];

    fn close(a: f64, b: f64, tol: f64) -> bool {
        a.is_finite() && b.is_finite() && (a / b - 1.0).abs() < tol
    }

    #[test]
    fn every_stability_route_reaches_the_massless_and_in_vacuo_limits() {
        for route in stability_routes() {
            for &about in route.about {
                let delta = if route.finite { 0.3 } else { 0.01 };
                let rate = |lambda| (route.rate)(about, lambda, delta).unwrap();
                let r0 = rate(1e-12) / 1e-6;
                for lambda in TINY {
                    let r = rate(lambda) / lambda.sqrt();
                    assert!(
                        close(r, r0, 1e-9),
                        "{} {about:?} {lambda:e}: {r} vs {r0}",
                        route.name
                    );
                }
                let big = rate(1e12);
                for lambda in HUGE {
                    let r = rate(lambda);
                    assert!(
                        close(r, big, 1e-9),
                        "{} {about:?} {lambda:e}: {r} vs {big}",
                        route.name
                    );
                }
            }
        }
    }

    #[test]
    fn every_finite_route_reaches_the_small_amplitude_limit_linearly() {
        let routes = stability_routes();
        let small = &routes[0];
        for route in routes.iter().filter(|r| r.finite) {
            for &about in route.about {
                for lambda in [0.1, 10.0] {
                    let target = (small.rate)(about, lambda, 0.01).unwrap();
                    let rel = |d: f64| ((route.rate)(about, lambda, d).unwrap() - target) / target;
                    let (ea, eb) = (rel(1e-3), rel(1e-2));
                    assert!(ea.abs() < 2e-2, "{} {about:?} {lambda}: {ea:e}", route.name);
                    assert!(
                        (eb / ea - 10.0).abs() < 2.0,
                        "{} {about:?} {lambda}: {ea:e} -> {eb:e}",
                        route.name
                    );
                }
            }
        }
    }

    /// Each simulator's accepted steps and right-hand-side evaluations on the paper's cases, so
    /// a silent change of the stepping (a tolerance, an event rule, a step-size controller)
    /// shows as a snapshot diff (`cargo insta review` after an intended change).
    #[test]
    fn step_and_evaluation_counts_are_pinned() {
        #[derive(serde::Serialize)]
        struct Counts {
            run: String,
            steps: usize,
            evaluations: usize,
        }
        let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), 0.01).unwrap();
        let mut counts = Vec::new();
        for (n, lambda) in [(2, 0.01), (2, 100.0), (8, 0.1), (8, 10.0)] {
            let m = small_matrices(n, lambda).unwrap();
            let (s, _) = crate::small::dynamics::simulate(&m, v0, Default::default()).unwrap();
            counts.push(Counts {
                run: format!("small-amplitude DOP853, N = {n}, lambda = {lambda}, to t_p"),
                steps: s.steps,
                evaluations: s.evaluations,
            });
        }
        for lambda in [0.1, 100.0] {
            let ch = Chamber::new(lambda, 2.0).unwrap();
            let options = crate::finite::dynamics::Options {
                until: crate::run::Until::FirstMax,
                ..Default::default()
            };
            let s = dynamics::simulate(ch, v0, Resolution::COARSE, options)
                .unwrap()
                .summary;
            counts.push(Counts {
                run: format!("nonlinear RK4, 8/48/48, lambda = {lambda}, to the first maximum"),
                steps: s.steps,
                evaluations: s.evaluations,
            });
        }
        insta::assert_yaml_snapshot!(counts);
    }

    #[test]
    fn every_simulator_reaches_the_massless_sheet_limit() {
        for route in run_routes() {
            let (t0, p0) = (route.peak)(1e-12).unwrap();
            for lambda in [1e-300, f64::MIN_POSITIVE / 4.0] {
                let (t, p) = (route.peak)(lambda).unwrap();
                assert!(close(t, t0, 1e-9), "{} {lambda:e}: {t} vs {t0}", route.name);
                assert!(close(p, p0, 1e-9), "{} {lambda:e}: {p} vs {p0}", route.name);
            }
        }
    }
}
