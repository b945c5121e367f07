//! The fully nonlinear dynamics at finite Δ (the paper's eqs. continuity-benoulli to bc-sheet,
//! energy eq. energy-tot) by the Lagrangian route of `docs/method/nonlinear-dynamics.md`.
//!
//! The sheet angle is $\theta = \sum_{k<N_b} q_k\cos(k\pi s)$ (moment-free ends built in) and the
//! sheet $\mathbf x = \int_0^s(\cos\theta, \sin\theta)$ on a Chebyshev grid. With
//! $\mathbf J_k = \partial\mathbf x/\partial q_k = \int_0^s\phi_k\mathbf n$,
//! $\mathbf n = (-\sin\theta, \cos\theta)$, $\mathbf t = (\cos\theta, \sin\theta)$:
//!
//! * kinetic energy $T = \frac12\dot q^T(M_s + M_f/\lambda)\dot q$, $M_{s,jk} = \int\mathbf J_j\cdot\mathbf J_k$,
//!   $M_{f,jk} = -\int\eta_j\,\mu[\eta_k]$ with $\eta_k = \mathbf n\cdot\mathbf J_k$ and the fluid
//!   operator of [`super::fluid`] **re-assembled on the current shape at every stage**;
//! * bending energy $\Pi = \frac12\int\theta'^2 = \frac12 q^TKq$, $K = \mathrm{diag}((k\pi)^2/2)$;
//! * constraints $g = (\int\cos\theta - L_x, \int\sin\theta) = 0$, $G = \partial g/\partial q$.
//!
//! Lagrange's equations with multipliers $\Lambda$ (one KKT solve per stage):
//! $$\mathbb M\ddot q + G^T\Lambda = -Kq - c_s - c_f/\lambda,\qquad G\ddot q = -\dot G\dot q,$$
//! $c_{s,k} = \int\mathbf J_k\cdot\mathbf a_c$ with $\mathbf a_c = -\int_0^s\dot\theta^2\mathbf t$
//! (so $\ddot{\mathbf x} = J\ddot q + \mathbf a_c$ and $\dot G\dot q = \mathbf a_c(1)$), and
//! $c_f = \dot M_f\dot q - \frac12\partial_q(\dot q^TM_f\dot q)$ from the **analytic shape
//! derivative** of the discrete $M_f$ (forward mode through the BIE: the kernel gradients of
//! [`super::fluid::KernelGradients`], $\delta A^{-1} = -A^{-1}\delta A A^{-1}$, and the explicit
//! $q$-dependence of $\eta_k$, of the nodes in the right-hand side and in $\mu_0$); a test checks
//! it against central differences of the re-assembled operator. $\Lambda_1$ is the
//! compressive end load.
//!
//! Time stepping is classical RK4 at a fixed step (by default $1/\omega_{max}$ of the initial
//! state: the stiff top bending mode sets it), each step followed by the Euclidean projection
//! of $q$ onto $g = 0$ (three Gauss–Newton steps) and of $\dot q$ onto $G\dot q = 0$; the drifts
//! reported are measured before it. Events are located on the quintic Hermite interpolant of
//! $q$ from $(q, \dot q, \ddot q)$ at both ends of a step (error $O(\Delta t^6)$, below RK4's own,
//! with no extra right-hand sides), by Brent's method. $\bar p_{ud} = \int(p_u - p_d)\,dx$ along the
//! sheet is the exact identity $\bar p_{ud} = (L_y/\lambda)\,dQ(1)/dt$, $Q(1) = \int u_n$; the
//! pointwise jump $p_u - p_d = -(\dot\mu + \gamma(\bar v_t - \dot{\mathbf x}\cdot\mathbf t))/\lambda$
//! (Bernoulli with the mean tangential velocity, [`Evaluation::pressure_jump`]) is an
//! independent route: its generalized force equals $(M_f\ddot q + c_f)/\lambda$ and its integral
//! $\bar p_{ud}$, both to 1e-10 (tested).
//!
//! Convergence (measured; Delta = 0.01, L_y = 2, v_du(0) = 0.01 v_cr, sigma t_p):
//!
//! | modes / panels / grid, dt | lambda = 100 | lambda = 0.1 |
//! |---|---|---|
//! | 8 / 48 / 48, $1/\omega_{max}$ | 5.52758531 | 5.39362111 |
//! | 12 / 64 / 64, $1/\omega_{max}$ (default) | 5.52757694 | 5.39339390 |
//! | 12 / 64 / 64, $1/(2\omega_{max})$ | 5.52757694 | 5.39339403 |
//! | 12 / 96 / 64 and 12 / 64 / 96 | 5.52757694 | 5.39339390 |
//! | 16 / 64 / 64 | 5.52757601 | 5.39335230 |
//!
//! Energy drift over a run to t_p: 9.5e-8 (default) and 6.2e-9 at half the step (RK4's
//! $\Delta t^4$); constraint drift before projection 3e-9.
//!
//! ```
//! use fluttering_runtime::finite::dynamics::{Model, Resolution};
//! use fluttering_runtime::{Chamber, Excess};
//! let res = Resolution { modes: 8, panels: 32, grid: 32 };
//! let model = Model::new(Excess::new(0.01)?, Chamber::new(100.0, 2.0)?, res)?;
//! // The discrete second-mode equilibrium is at rest: zero acceleration.
//! let (q, _) = model.equilibrium(&fluttering_runtime::finite::statics::Elastica::mode(Excess::new(0.01)?, 2, 64)?, 0.0)?;
//! let e = model.evaluate(&q, &nalgebra::DVector::zeros(8))?;
//! assert!(e.qdd.amax() < 1e-9);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

mod equilibrium;
mod model;
mod once;
mod stepper;

pub use crate::finite::resolution::Resolution;
pub use model::{Evaluation, FluidTerms, Model};
pub use once::{paper_run, prefetch_paper_runs, simulate_once, PAPER_DELTA};
use stepper::{hermite, locate, rk4, sample, Point};

use super::statics::Elastica;
use crate::error::Event;
pub use crate::run::Until;
use crate::run::{self, stop_time, EventDetector, Rates, Sample, Summary};
use crate::{Chamber, Error, InitialVolume};
use nalgebra::DVector;

/// How a nonlinear run is stepped and when it stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Stop condition (default: at $t_p$).
    pub until: Until,
    /// Record the state at every step and event.
    pub record: bool,
    /// Bound on steps (default $10^6$).
    pub max_steps: usize,
    /// The fixed RK4 step; `None` for $1/\omega_{max}$ of the initial state.
    pub dt: Option<f64>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            until: Until::Peak,
            record: false,
            max_steps: 1_000_000,
            dt: None,
        }
    }
}

impl Options {
    /// The driver's stop within the bounded time `bound`.
    fn stop(&self, bound: f64) -> run::Stop {
        run::Stop {
            until: self.until,
            bound,
            record: self.record,
            max_steps: self.max_steps,
        }
    }
}

/// A finished run.
#[derive(Clone, Debug)]
pub struct Run {
    /// The summary (the keys of the small-amplitude `simulate`).
    pub summary: Summary,
    /// With `Options::record`, every step and event.
    pub samples: Vec<Sample>,
    /// The RK4 step used.
    pub dt: f64,
}

/// Run the nonlinear model from the discrete equilibrium holding `v0`, at rest, with the
/// finite-$\Delta$ growth rate about the second mode (Rayleigh–Ritz in the same basis) as
/// `sigma`.
pub fn simulate(
    chamber: Chamber,
    v0: InitialVolume,
    res: Resolution,
    options: Options,
) -> Result<Run, Error> {
    simulate_with_progress(chamber, v0, res, options, &mut |_, _| {})
}

/// [`simulate`], calling `progress(t, bound)` after every step (`bound` is the stop time, or
/// for the events the bounded time within which they must occur).
pub fn simulate_with_progress(
    chamber: Chamber,
    v0: InitialVolume,
    res: Resolution,
    options: Options,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<Run, Error> {
    let delta = v0.delta();
    let model = Model::new(delta, chamber, res)?;
    let sigma = super::stability::rayleigh_ritz(
        delta,
        chamber,
        crate::small::stability::About::Second,
        res,
        super::stability::Kinematics::Consistent,
    )?
    .rate;
    let t_end = stop_time(options.until, v0, sigma)?;
    let start = Elastica::with_volume(v0, super::statics::DEFAULT_DEGREE)?;
    let (q0, _) = model.equilibrium(&start, v0.get())?;
    let qd0 = DVector::zeros(model.modes());
    let dt = match options.dt {
        Some(dt) if dt.is_finite() && dt > 0.0 => dt,
        Some(dt) => return Err(Error::out_of_range("dt", dt, "a finite step > 0")),
        None => 1.0 / model.top_frequency(&q0)?,
    };
    model.inside(&q0, None)?;
    let ev0 = model.evaluate(&q0, &qd0)?;
    let e0 = ev0.energies.total;
    let detector = EventDetector::new(ev0.energies.sheet_potential, ev0.y_mid, delta.get());
    let cur = Point {
        t: 0.0,
        q: q0,
        qd: qd0,
        ev: ev0,
    };
    let mut samples = Vec::new();
    if options.record {
        samples.push(sample(&cur));
    }
    let mut summary = Summary::new(sigma);
    summary.integrator = "rk4";
    summary.evaluations = 1;
    let mut integration = Rk4Run {
        model: &model,
        dt,
        e0,
        delta: delta.get(),
        cur,
        next: None,
        steps: 0,
    };
    let stop = options.stop(t_end);
    run::drive(
        &mut integration,
        stop,
        detector,
        &mut summary,
        &mut samples,
        progress,
    )?;
    Ok(Run {
        summary,
        samples,
        dt,
    })
}

/// The nonlinear model under the run driver: fixed-step RK4 with projection, events on the
/// quintic Hermite interpolant of the step.
struct Rk4Run<'a> {
    model: &'a Model,
    dt: f64,
    /// The energy at the start, for the drift.
    e0: f64,
    delta: f64,
    /// The accepted state.
    cur: Point,
    /// The pending step's end (projected and evaluated).
    next: Option<Point>,
    steps: usize,
}

impl Rk4Run<'_> {
    fn pending(&self) -> &Point {
        self.next.as_ref().unwrap_or(&self.cur)
    }

    fn bending_rate(&self, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
        q.dot(&self.model.k.component_mul(qd))
    }

    fn point_rates(&self, p: &Point) -> Rates {
        Rates {
            potential: self.bending_rate(&p.q, &p.qd),
            midpoint: self.model.midpoint(&p.q, &p.qd).1,
        }
    }
}

impl run::Integration for Rk4Run<'_> {
    type State = (DVector<f64>, DVector<f64>);

    fn name(&self) -> &'static str {
        "nonlinear dynamics"
    }

    fn time(&self) -> f64 {
        self.cur.t
    }

    /// Within 1e-12 of the bound counts as reached (the fixed steps sum to it in round-off).
    fn reached(&self, t_end: f64) -> bool {
        self.cur.t >= t_end * (1.0 - 1e-12)
    }

    fn steps(&self) -> usize {
        self.steps
    }

    fn step(&mut self, t_end: f64, summary: &mut Summary) -> Result<(), Error> {
        let model = self.model;
        let cur = &self.cur;
        let h = self.dt.min(t_end - cur.t);
        let (mut q, mut qd) = rk4(model, cur, h)?;
        let drift = model.constraints(&q).0.amax() / self.delta;
        summary.constraint_drift = summary.constraint_drift.max(drift);
        model.project(&mut q, &mut qd)?;
        model.inside(&q, Some(cur.t + h))?;
        let ev = model.evaluate(&q, &qd)?;
        summary.evaluations += 4;
        summary.steps += 1;
        self.steps += 1;
        let next = Point {
            t: cur.t + h,
            q,
            qd,
            ev,
        };
        summary.energy_drift = summary
            .energy_drift
            .max((next.ev.energies.total - self.e0).abs() / self.e0);
        self.next = Some(next);
        Ok(())
    }

    fn rates(&self) -> (Rates, Rates) {
        (
            self.point_rates(&self.cur),
            self.point_rates(self.pending()),
        )
    }

    fn locate(&mut self, event: Event) -> Result<run::Located<Self::State>, Error> {
        let (cur, next) = (&self.cur, self.pending());
        let t = match event {
            Event::Peak => locate(cur, next, |q, qd| self.bending_rate(q, qd))?,
            Event::FirstMax => locate(cur, next, |q, qd| self.model.midpoint(q, qd).1)?,
        };
        let (q, qd) = hermite(cur, next, t);
        Ok(run::Located {
            t,
            event,
            potential: self.model.bending(&q),
            midpoint: self.model.midpoint(&q, &qd).0,
            state: (q, qd),
        })
    }

    fn observe(
        &mut self,
        at: run::Located<Self::State>,
        stops: bool,
        record: bool,
        summary: &mut Summary,
        samples: &mut Vec<Sample>,
    ) -> Result<(), Error> {
        let (q, qd) = at.state;
        if at.event == Event::FirstMax && !stops && !record {
            // Only the midpoint is needed: no fluid solve.
            summary.record_max(at.t, self.model.midpoint(&q, &qd).0);
            return Ok(());
        }
        let ev = self.model.evaluate(&q, &qd)?;
        summary.evaluations += 1;
        match at.event {
            Event::Peak => summary.record_peak(at.t, ev.energies, ev.p_bar),
            Event::FirstMax => summary.record_max(at.t, ev.y_mid),
        }
        if record {
            samples.push(sample(&Point { t: at.t, q, qd, ev }));
        }
        Ok(())
    }

    fn accept(&mut self, record: bool, samples: &mut Vec<Sample>) -> Result<(), Error> {
        if let Some(next) = self.next.take() {
            if record {
                samples.push(sample(&next));
            }
            self.cur = next;
        }
        Ok(())
    }
}

#[cfg(test)]
mod testing {
    use crate::finite::dynamics::*;
    use crate::finite::statics::Elastica;

    use crate::run::Summary;
    use crate::{Chamber, Excess, InitialVolume};
    use nalgebra::DVector;

    pub(crate) fn model(delta: f64, lambda: f64, res: Resolution) -> Model {
        Model::new(
            Excess::new(delta).unwrap(),
            Chamber::new(lambda, 2.0).unwrap(),
            res,
        )
        .unwrap()
    }

    pub(crate) fn asymmetric_state(m: &Model, delta: f64, ratio: f64) -> DVector<f64> {
        let v0 = InitialVolume::from_ratio(Excess::new(delta).unwrap(), ratio).unwrap();
        let e = Elastica::with_volume(v0, 64).unwrap();
        m.equilibrium(&e, v0.get()).unwrap().0
    }

    pub(crate) fn quick() -> Resolution {
        Resolution::COARSE
    }

    pub(crate) fn run(delta: f64, lambda: f64, res: Resolution, options: Options) -> Summary {
        let v0 = InitialVolume::from_ratio(Excess::new(delta).unwrap(), 0.01).unwrap();
        simulate(Chamber::new(lambda, 2.0).unwrap(), v0, res, options)
            .unwrap()
            .summary
    }

    /// The finite Rayleigh–Ritz rate in the default resolution's basis.
    pub(crate) fn rayleigh_ritz_rate(
        d: Excess,
        ch: Chamber,
        about: crate::small::stability::About,
    ) -> f64 {
        let res = Resolution::DYNAMICS;
        super::super::stability::rayleigh_ritz(
            d,
            ch,
            about,
            res,
            super::super::stability::Kinematics::Consistent,
        )
        .unwrap()
        .rate
    }
}

#[cfg(test)]
mod tests {
    use crate::finite::dynamics::*;
    use crate::finite::statics::Elastica;

    use crate::run::Summary;
    use crate::{Chamber, Excess, InitialVolume};

    use super::testing::*;

    #[test]
    fn energy_is_conserved_with_the_rk4_order() {
        let m = model(0.01, 100.0, quick());
        let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), 0.01).unwrap();
        let q0 = m
            .equilibrium(&Elastica::with_volume(v0, 64).unwrap(), v0.get())
            .unwrap()
            .0;
        let dt = 1.0 / m.top_frequency(&q0).unwrap();
        let drift = |dt: f64| {
            run(
                0.01,
                100.0,
                quick(),
                Options {
                    dt: Some(dt),
                    ..Options::default()
                },
            )
        };
        let (a, b) = (drift(dt), drift(dt / 2.0));
        // Measured: 3.1e-6 and 2.0e-7 (8 modes; 9.5e-8 at the default 12).
        assert!(
            a.energy_drift < 1e-5 && b.energy_drift < 1e-6,
            "{a:?} {b:?}"
        );
        assert!(
            a.energy_drift / b.energy_drift > 10.0,
            "dt^4: {} -> {}",
            a.energy_drift,
            b.energy_drift
        );
        assert!(a.constraint_drift < 1e-6 && b.constraint_drift < a.constraint_drift);
        // The peak time has converged in dt.
        let (ta, tb) = (a.sigma_t_peak.unwrap(), b.sigma_t_peak.unwrap());
        assert!((ta - tb).abs() < 1e-5, "{ta} vs {tb}");
    }

    #[test]
    fn converged_in_the_resolution() {
        // Measured at lambda = 100: sigma t_p 5.52758531 (8/48/48), 5.52757694 (12/64/64),
        // 5.52757601 (16/64/64); the fluid panels and the grid change it below 1e-9.
        let a = run(0.01, 100.0, quick(), Options::default());
        let b = run(0.01, 100.0, Resolution::DYNAMICS, Options::default());
        let (ta, tb) = (a.sigma_t_peak.unwrap(), b.sigma_t_peak.unwrap());
        assert!((ta - tb).abs() < 1e-4, "{ta} vs {tb}");
        assert!(
            (a.e_sheet_kinetic_peak.unwrap() / b.e_sheet_kinetic_peak.unwrap() - 1.0).abs() < 1e-4
        );
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let d = Excess::new(0.1).unwrap();
        let v0 = InitialVolume::from_ratio(d, 0.01).unwrap();
        // A chamber lower than the sheet.
        assert!(simulate(
            Chamber::new(1.0, 0.05).unwrap(),
            v0,
            quick(),
            Options::default()
        )
        .is_err());
        // Resolutions out of range.
        for res in [
            Resolution {
                modes: 2,
                ..quick()
            },
            Resolution {
                panels: 20,
                ..quick()
            },
            Resolution {
                grid: 4000,
                ..quick()
            },
        ] {
            assert!(Model::new(d, Chamber::new(1.0, 2.0).unwrap(), res).is_err());
        }
        // A step far beyond RK4's stability diverges into a typed error, not a panic or hang.
        let e = simulate(
            Chamber::new(100.0, 2.0).unwrap(),
            v0,
            quick(),
            Options {
                dt: Some(0.05),
                ..Options::default()
            },
        );
        assert!(e.is_err(), "{e:?}");
        assert!(simulate(
            Chamber::new(100.0, 2.0).unwrap(),
            v0,
            quick(),
            Options {
                dt: Some(f64::NAN),
                ..Options::default()
            }
        )
        .is_err());
        // Rest at the second mode never peaks.
        let zero = InitialVolume::new(d, 0.0).unwrap();
        assert!(simulate(
            Chamber::new(100.0, 2.0).unwrap(),
            zero,
            quick(),
            Options::default()
        )
        .is_err());
    }

    #[test]
    fn small_delta_approaches_the_small_amplitude_model_linearly() {
        // Against eq. eom-An converged in N and M (N = 12, M = 256; N = 16 changes the
        // first maximum by < 1e-5). Measured, lambda = 100: the time of the first maximum of
        // y(1/2) differs by 1.21e-4, 4.83e-4, 1.21e-3 at Delta = 0.001, 0.004, 0.01, and the
        // maximum / Delta^(1/2) by 2.9e-4, 1.15e-3, 2.9e-3; lambda = 0.1: 2.07e-3, 8.25e-3,
        // 2.06e-2 in time.
        for lambda in [100.0, 0.1] {
            let ch = Chamber::new(lambda, 2.0).unwrap();
            let m = crate::small::matrices::ModalMatrices::new(
                crate::Truncation::with_fluid_modes(12, 256).unwrap(),
                ch,
            );
            let diff = |delta: f64| {
                let v0 = InitialVolume::from_ratio(Excess::new(delta).unwrap(), 0.01).unwrap();
                let until = Until::FirstMax;
                let small = crate::small::dynamics::simulate(
                    &m,
                    v0,
                    crate::small::dynamics::Options {
                        until,
                        ..Default::default()
                    },
                )
                .unwrap()
                .0;
                let fin = run(
                    delta,
                    lambda,
                    Resolution::DYNAMICS,
                    Options {
                        until,
                        ..Options::default()
                    },
                );
                let t = |s: &Summary| s.midpoint_max_t.unwrap();
                let y = |s: &Summary| s.midpoint_max.unwrap() / delta.sqrt();
                ((t(&fin) - t(&small)) / t(&small), y(&fin) - y(&small))
            };
            let (a, b) = (diff(1e-3), diff(4e-3));
            assert!(
                a.0.abs() < 3e-3 && a.1.abs() < 3e-3,
                "lambda {lambda}: {a:?}"
            );
            for (x, y) in [(a.0, b.0), (a.1, b.1)] {
                assert!(
                    (y / x - 4.0).abs() < 0.6,
                    "lambda {lambda}: O(Delta)? {x} -> {y}"
                );
            }
        }
    }
}
