//! Constrained nonlinear dynamics at moderate times (sec. moderate-time, eq. eom-An).
//!
//! $T\ddot A + (V - F_x C)A = 0$ with $C A\cdot A = \Delta$. Differentiating the constraint twice
//! eliminates $F_x$:
//! $$F_x = \frac{(CA)^T T^{-1} V A - \dot A^T C \dot A}{(CA)^T T^{-1} C A},$$
//! so the state $(A, \dot A)$ evolves by an ODE. $T$ is constant and block-diagonal by parity,
//! so $T^{-1}V$ and $T^{-1}C$ are formed once per block and each right-hand side costs two
//! block matrix-vector products, without allocation. The same [`ModalMatrices`] feed this and
//! the eigen-solve of [`crate::small::stability`].
//!
//! With a connecting channel ([`Channel`], extension A) $T$ is $T_\iota$ and the force
//! $g\,w_0$, $g = \frac12(rQ + kQ|Q|)$, $Q = w_0\cdot\dot A$, joins the equation:
//! $F_x = [(CA)^TT^{-1}(VA + g w_0) - \dot A^TC\dot A]/(CA)^TT^{-1}CA$ and
//! $\ddot A = -T^{-1}[(V - F_xC)A + g w_0]$; the dissipated works $W_r = \int rQ^2$,
//! $W_k = \int k|Q|^3$ are two more states, and the energy drift reported is that of the
//! budget $E + W_r + W_k = E(0)$. Without a channel the system is the paper's, bit for bit.
//!
//! After every accepted step the state is projected back onto the constraint manifold
//! ($A \to A\sqrt{\Delta/CA\cdot A}$, then $\dot A$ projected in the $T$-metric onto
//! $(CA)^T\dot A = 0$); the drifts reported are measured before each projection.
//!
//! The integrator is DOP853 or, at large N, the Gauss-Legendre collocation, chosen by
//! [`crate::small::stepper`]. Events, located by Brent's method on the integrator's dense output
//! (DOP853's of order 7; for Gauss-Legendre its quintic Hermite interpolant, then polished by
//! exact steps to the root):
//! * $t_p$: the first local minimum of $E^p_{sh} = V A\cdot A$ after $E^p_{sh}$ has fallen below
//!   $(E(0) + \pi^2\Delta)/2$ (so round-off wiggles at the start never count);
//! * the first maximum of $y(1/2, t)$ with $y(1/2, t) > y(1/2, 0)$.
//!
//! ```
//! use fluttering_runtime::small::dynamics::{simulate, Options};
//! use fluttering_runtime::small::matrices::ModalMatrices;
//! use fluttering_runtime::{Chamber, Excess, InitialVolume, Truncation};
//! let m = ModalMatrices::new(Truncation::new(2)?, Chamber::new(100.0, 2.0)?);
//! let v0 = InitialVolume::from_ratio(Excess::new(0.01)?, 0.01)?;
//! let (summary, _) = simulate(&m, v0, Options::default())?;
//! assert!(summary.sigma_t_peak.unwrap() > 5.0 && summary.energy_drift < 1e-10);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::error::Event;
use crate::run::{self, stop_time, EventDetector, Rates};
pub use crate::run::{Energies, Sample, Summary, Until};
use crate::small::channel::Channel;
pub use crate::small::damped::Losses;
use crate::small::matrices::ModalMatrices;
use crate::small::stability;
use crate::small::statics::StaticState;
use crate::small::stepper::{self, Method, Stepper};
pub use crate::small::system::ModalSystem;
use crate::{Error, InitialVolume};

/// Run eq. eom-An from the projected static shape for `v0`, at rest.
pub fn simulate(
    m: &ModalMatrices,
    v0: InitialVolume,
    options: Options,
) -> Result<(Summary, Vec<Sample>), Error> {
    simulate_with_progress(m, v0, options, &mut |_, _| {})
}

/// [`simulate`], calling `progress(t, bound)` after every accepted step (`bound` is the stop
/// time, or for the events the bounded time within which they must occur).
pub fn simulate_with_progress(
    m: &ModalMatrices,
    v0: InitialVolume,
    options: Options,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<(Summary, Vec<Sample>), Error> {
    simulate_with_channel(m, Channel::none(), v0, options, progress)
}

/// The growth rate about the second mode with a channel ([`Losses::growth_rate`]).
pub fn growth_rate_with_channel(m: &ModalMatrices, channel: Channel) -> Result<f64, Error> {
    Losses {
        channel,
        ..Losses::none()
    }
    .growth_rate(m)
}

/// [`simulate_with_progress`] with a connecting channel (extension A): `m` are the chamber's
/// matrices, the channel's inertance is added here. The summary adds
/// `channel_pressure_drop_peak` and `dissipated_fraction` ($(W_r + W_k)(t_p)/(3\pi^2\Delta)$),
/// and `energy_drift` is that of the budget $E + W_r + W_k = E(0)$. With
/// [`Channel::none`] this is the paper's model, bit for bit.
pub fn simulate_with_channel(
    m: &ModalMatrices,
    channel: Channel,
    v0: InitialVolume,
    options: Options,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<(Summary, Vec<Sample>), Error> {
    let losses = Losses {
        channel,
        ..Losses::none()
    };
    simulate_with_losses(m, losses, v0, options, progress)
}

/// [`simulate_with_channel`] with the Stokes layers too (extension B): the summary's
/// `dissipated_fraction` then includes $W_v$, reported apart as `viscous_work_fraction`, with
/// the part of it stored in the layers' kinetic energy at $t_p$, `layer_energy_fraction`
/// (method B5: $K$; the heat is $W_v - K$). `energy_drift` is that of the budget
/// $E + W_r + W_k + W_v = E(0)$.
pub fn simulate_with_losses(
    m: &ModalMatrices,
    losses: Losses,
    v0: InitialVolume,
    options: Options,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<(Summary, Vec<Sample>), Error> {
    let delta = v0.delta();
    let mut model = ModalSystem::with_losses(m, delta, losses)?;
    let n = model.sheet_modes();
    let sigma = if losses.is_none() {
        stability::growth_rate(m)?
    } else {
        losses.growth_rate(m)?
    };
    if sigma.is_nan() || sigma <= 0.0 {
        return Err(Error::NotUnstable { sigma });
    }
    // The accelerations at the accepted steps, for the layers' stored energy at t_p.
    let mut history: Vec<(f64, Vec<f64>)> = Vec::new();
    let t_end = stop_time(options.until, v0, sigma)?;
    let a0 = StaticState::solve(v0)?.amplitudes(m.truncation())?;
    let len = model.state_len();
    let mut y = vec![0.0; len];
    y[..n].copy_from_slice(&a0);
    let e0 = model.energies(&y[..n], &y[n..2 * n]).total;
    let detector = EventDetector::new(e0, model.midpoint(&y[..n]), delta.get());
    if !losses.viscous.is_none() {
        history.push((0.0, model.state_acceleration(&y)));
    }
    let atol = options.atol_scale * delta.get().sqrt();
    let method = if losses.dissipates() {
        match options.method {
            Method::Implicit => Method::Implicit, // refused by Stepper::new with its reason
            _ => Method::Explicit,
        }
    } else {
        // The stiffness the implicit method would factor first (its Jacobian at the start).
        let blocks =
            crate::gauss_legendre::SecondOrder::stiffness(&mut model, &y[..n], &y[n..2 * n]);
        stepper::choose(options.method, &blocks, sigma, options.rtol)
    };
    let solver = Stepper::new(
        method,
        &mut model,
        &y,
        options.rtol,
        atol,
        options.max_steps,
        sigma,
    )?;

    if let Some(dt) = options.sample_dt {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::out_of_range(
                "sample_dt",
                dt,
                "a finite time step > 0",
            ));
        }
    }
    let mut samples = Vec::new();
    let mut summary = Summary::new(sigma);
    let mut run = ModalRun {
        model: &mut model,
        solver,
        n,
        len,
        losses,
        delta: delta.get(),
        e0,
        options,
        history,
        next_sample: 1,
        start: y.clone(),
        end: y,
        buf: vec![0.0; len],
    };
    if options.record {
        let y0 = run.start.clone();
        run.record(0.0, &y0, &mut samples);
    }
    let stop = options.stop(t_end);
    run::drive(
        &mut run,
        stop,
        detector,
        &mut summary,
        &mut samples,
        progress,
    )?;
    (summary.steps, summary.evaluations) = run.solver.counts();
    summary.integrator = run.solver.method().name();
    Ok((summary, samples))
}

/// How a small-amplitude run is integrated and when it stops (the nonlinear model has its own,
/// [`crate::finite::dynamics::Options`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Stop condition (default: at $t_p$).
    pub until: Until,
    /// Record the state at every accepted step and event.
    pub record: bool,
    /// Bound on accepted steps (default $10^6$: a paper-size run takes 50 to 5000; the bound turns
    /// a run that cannot finish, e.g. very large N at a tiny tolerance, into an error, not a hang).
    pub max_steps: usize,
    /// Relative tolerance of the integrator (default $10^{-12}$).
    pub rtol: f64,
    /// Absolute tolerance relative to $\sqrt\Delta$ (default $10^{-14}$).
    pub atol_scale: f64,
    /// With `record`: samples at $t = k\,\Delta t$ from the integrator's dense output (and at the
    /// events) instead of at its accepted steps.
    pub sample_dt: Option<f64>,
    /// The integrator ([`Method`]; default `Auto`: DOP853 at small N, Gauss-Legendre
    /// collocation where it is cheaper).
    pub method: Method,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            until: Until::Peak,
            record: false,
            max_steps: 1_000_000,
            rtol: 1e-12,
            atol_scale: 1e-14,
            sample_dt: None,
            method: Method::Auto,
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

/// The small-amplitude model under the run driver: DOP853 or Gauss-Legendre collocation
/// ([`Stepper`]), the state projected onto the constraint after every step, the extensions'
/// works carried in the state, dense samples at `sample_dt` from the step's interpolant.
struct ModalRun<'a> {
    model: &'a mut ModalSystem,
    solver: Stepper,
    n: usize,
    len: usize,
    losses: Losses,
    delta: f64,
    e0: f64,
    options: Options,
    /// The accelerations at the accepted steps, for the layers' stored energy at $t_p$.
    history: Vec<(f64, Vec<f64>)>,
    /// The index of the next dense sample.
    next_sample: u64,
    /// The accepted state and the pending step's end (before projection).
    start: Vec<f64>,
    end: Vec<f64>,
    buf: Vec<f64>,
}

impl ModalRun<'_> {
    /// The works of the losses carried in the state (zero without dissipation).
    fn works(&self, y: &[f64]) -> f64 {
        let n = self.n;
        if self.losses.dissipates() {
            y[2 * n..2 * n + 3].iter().sum()
        } else {
            0.0
        }
    }

    /// The sample of state `y` at `t`.
    fn record(&mut self, t: f64, y: &[f64], out: &mut Vec<Sample>) {
        let n = self.n;
        self.model.set_memory(y);
        let (a, da) = y[..2 * n].split_at(n);
        let fx = self.model.fx(a, da);
        let (p_bar, v_du) = self.model.pressure_and_volume(a, da);
        out.push(Sample {
            t,
            a: a.to_vec(),
            da: da.to_vec(),
            fx,
            energies: self.model.energies(a, da),
            p_bar,
            v_du,
            y_mid: self.model.midpoint(a),
        });
    }

    fn rates_at(&self, s: &[f64]) -> Rates {
        let n = self.n;
        Rates {
            potential: self.model.potential_rate(&s[..n], &s[n..2 * n]),
            midpoint: self.model.midpoint_rate(&s[n..2 * n]),
        }
    }

    /// Dense samples at $k\,\Delta t$ up to `upto` (inclusive), from the step's interpolant.
    fn flush(&mut self, upto: f64, samples: &mut Vec<Sample>) -> Result<(), Error> {
        let Some(dt) = self.options.sample_dt.filter(|_| self.options.record) else {
            return Ok(());
        };
        if (self.next_sample as f64) * dt <= upto {
            // Allocated only in the steps that hold a sample.
            let mut b = vec![0.0; self.len];
            self.solver.prepare_dense(self.model)?;
            while (self.next_sample as f64) * dt <= upto {
                let t = self.next_sample as f64 * dt;
                self.solver.dense(t, &mut b);
                self.record(t, &b, samples);
                self.next_sample += 1;
            }
        }
        Ok(())
    }
}

impl run::Integration for ModalRun<'_> {
    type State = Vec<f64>;

    fn name(&self) -> &'static str {
        self.solver.method().name()
    }

    fn time(&self) -> f64 {
        self.solver.x()
    }

    fn steps(&self) -> usize {
        self.solver.counts().0
    }

    fn step(&mut self, t_end: f64, summary: &mut Summary) -> Result<(), Error> {
        self.solver
            .step(self.model, t_end, self.options.max_steps)?;
        let n = self.n;
        let end = self.solver.y();
        // Drifts, before projection: the budget E + W_r + W_k + W_v.
        let e = self.model.energies(&end[..n], &end[n..2 * n]).total + self.works(&end);
        summary.energy_drift = summary.energy_drift.max(((e - self.e0) / self.e0).abs());
        let cd = ((self.model.constraint(&end[..n]) - self.delta) / self.delta).abs();
        summary.constraint_drift = summary.constraint_drift.max(cd);
        self.end = end;
        Ok(())
    }

    fn rates(&self) -> (Rates, Rates) {
        (self.rates_at(&self.start), self.rates_at(&self.end))
    }

    fn locate(&mut self, event: Event) -> Result<run::Located<Vec<f64>>, Error> {
        let n = self.n;
        let (t, state) = self.solver.event(self.model, self.len, |m, s| {
            stepper::event_rate(event, m, s)
        })?;
        let potential = self
            .model
            .energies(&state[..n], &state[n..2 * n])
            .sheet_potential;
        let midpoint = self.model.midpoint(&state[..n]);
        Ok(run::Located {
            t,
            event,
            potential,
            midpoint,
            state,
        })
    }

    fn observe(
        &mut self,
        at: run::Located<Vec<f64>>,
        _stops: bool,
        record: bool,
        summary: &mut Summary,
        samples: &mut Vec<Sample>,
    ) -> Result<(), Error> {
        let (n, t) = (self.n, at.t);
        self.flush(t * (1.0 - 4.0 * f64::EPSILON), samples)?;
        self.buf.copy_from_slice(&at.state);
        let buf = self.buf.clone();
        self.model.set_memory(&buf);
        let (a, da) = buf[..2 * n].split_at(n);
        match at.event {
            Event::Peak => {
                let en = self.model.energies(a, da);
                let (p, _) = self.model.pressure_and_volume(a, da);
                summary.record_peak(t, en, p);
                let scale = 3.0 * std::f64::consts::PI.powi(2) * self.delta;
                let mut acc = vec![0.0; n];
                self.model.acceleration(a, da, &mut acc);
                if !self.losses.is_none() {
                    summary.losses = Some(run::LossReport {
                        dissipated_fraction: Some(self.works(&buf) / scale),
                        ..run::LossReport::default()
                    });
                }
                if !self.losses.channel.is_none() {
                    let drop = self.model.channel_pressure_drop(da, &acc);
                    if let Some(l) = summary.losses.as_mut() {
                        l.channel_pressure_drop_peak = Some(drop);
                    }
                }
                if let (false, Some(l)) = (self.losses.viscous.is_none(), summary.losses.as_mut()) {
                    l.viscous_work_fraction = Some(buf[2 * n + 2] / scale);
                    self.history.push((t, acc.clone()));
                    l.layer_energy_fraction = Some(
                        crate::small::stokes::layer_energy(
                            &self.history,
                            t,
                            self.model.stokes_matrix(),
                        ) / scale,
                    );
                }
            }
            Event::FirstMax => summary.record_max(t, self.model.midpoint(a)),
        }
        if record {
            self.record(t, &buf, samples);
        }
        Ok(())
    }

    fn accept(&mut self, record: bool, samples: &mut Vec<Sample>) -> Result<(), Error> {
        let step_end = self.solver.x();
        self.flush(step_end, samples)?;
        let mut projected = std::mem::take(&mut self.end);
        self.model.project(&mut projected);
        self.solver.replace_state(self.model, &projected);
        if !self.losses.viscous.is_none() {
            self.history
                .push((self.solver.x(), self.model.state_acceleration(&projected)));
        }
        if record && self.options.sample_dt.is_none() {
            let t = self.solver.x();
            self.record(t, &projected, samples);
        }
        self.start = projected;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Chamber, Excess, Truncation};
    use std::f64::consts::PI;

    fn run(n: usize, lambda: f64, ratio: f64, options: Options) -> (Summary, Vec<Sample>) {
        let m = ModalMatrices::new(
            Truncation::new(n).unwrap(),
            Chamber::new(lambda, 2.0).unwrap(),
        );
        let d = Excess::new(0.01).unwrap();
        simulate(&m, InitialVolume::from_ratio(d, ratio).unwrap(), options).unwrap()
    }

    /// The energy (or budget) drift below `energy`, the constraint's at round-off.
    fn assert_drifts(s: &Summary, energy: f64, what: &str) {
        assert!(
            s.energy_drift < energy,
            "{what}: energy drift {:e}",
            s.energy_drift
        );
        assert!(
            s.constraint_drift < 1e-12,
            "{what}: constraint drift {:e}",
            s.constraint_drift
        );
    }

    #[test]
    fn peaks_conserve_energy_and_constraint() {
        for (n, lambda) in [(2, 100.0), (2, 0.1), (3, 0.1), (8, 1.0)] {
            let (s, _) = run(n, lambda, 0.01, Options::default());
            let tp = s.t_peak.unwrap();
            assert!(tp > 0.0);
            assert_drifts(&s, 1e-10, &format!("N={n} lambda={lambda}"));
            // At t_p most of 3 pi^2 Delta has left the sheet's potential energy.
            let ep = s.e_sheet_potential_peak.unwrap();
            assert!(ep < 1.5 * PI * PI * 0.01, "E_p(t_p) = {ep}");
        }
    }

    #[test]
    fn a_second_tolerance_gives_the_same_peak() {
        let (a, _) = run(3, 0.1, 0.01, Options::default());
        let (b, _) = run(
            3,
            0.1,
            0.01,
            Options {
                rtol: 1e-9,
                ..Options::default()
            },
        );
        let (ta, tb) = (a.t_peak.unwrap(), b.t_peak.unwrap());
        assert!((ta - tb).abs() < 1e-6 * ta, "{ta} vs {tb}");
    }

    #[test]
    fn v0_zero_never_peaks_and_says_so() {
        let m = ModalMatrices::new(Truncation::new(2).unwrap(), Chamber::new(1.0, 2.0).unwrap());
        let d = Excess::new(0.01).unwrap();
        let e = simulate(&m, InitialVolume::new(d, 0.0).unwrap(), Options::default()).unwrap_err();
        assert!(e.to_string().contains("never peaks"), "{e}");
    }

    fn recorded() -> Options {
        Options {
            record: true,
            ..Options::default()
        }
    }

    fn run_channel(
        n: usize,
        lambda: f64,
        ratio: f64,
        channel: Channel,
        options: Options,
    ) -> (Summary, Vec<Sample>) {
        let m = ModalMatrices::new(
            Truncation::new(n).unwrap(),
            Chamber::new(lambda, 2.0).unwrap(),
        );
        let d = Excess::new(0.01).unwrap();
        let v0 = InitialVolume::from_ratio(d, ratio).unwrap();
        simulate_with_channel(&m, channel, v0, options, &mut |_, _| {}).unwrap()
    }

    /// Method A8.1: without a channel the run is the paper's, bit for bit; a vanishing channel
    /// (1e-12) moves t_p, E and pbar only at round-off.
    #[test]
    fn no_channel_is_the_paper_bit_for_bit() {
        let (paper, _) = run(3, 0.1, 0.01, Options::default());
        let (none, _) = run_channel(3, 0.1, 0.01, Channel::none(), Options::default());
        assert_eq!(paper, none);
        let tiny = Channel::new(1e-12, 1e-12, 1e-12).unwrap();
        let (t, _) = run_channel(3, 0.1, 0.01, tiny, Options::default());
        let rel = |a: Option<f64>, b: Option<f64>| (a.unwrap() / b.unwrap() - 1.0).abs();
        assert!(rel(t.t_peak, paper.t_peak) < 1e-9);
        assert!(rel(t.p_bar_peak, paper.p_bar_peak) < 1e-9);
        assert!(t.loss(|l| l.dissipated_fraction).unwrap() < 1e-11);
    }

    /// Method A8.6: the energy budget E + W_r + W_k = E(0) closes at the integrator's
    /// tolerance and the constraint at round-off, N = 2 and N = 8, every kind of channel.
    #[test]
    fn channel_energy_budget_closes() {
        for (n, ch) in [
            (2, (1.0, 2.0, 3.0)),
            (8, (0.5, 4.0, 10.0)),
            (8, (0.0, 0.0, 30.0)),
        ] {
            let channel = Channel::new(ch.0, ch.1, ch.2).unwrap();
            let (s, _) = run_channel(n, 0.1, 0.01, channel, Options::default());
            assert_drifts(&s, 1e-9, &format!("N={n} {ch:?}"));
            let w = s.loss(|l| l.dissipated_fraction).unwrap();
            assert!(w > 1e-3 && w < 1.0, "N={n} {ch:?}: dissipated fraction {w}");
        }
    }

    /// Method A8.7: at N = 2, Q(t_p) = 0 and E_p(t_p) = pi^2 Delta, the pressure-drop ratio at
    /// t_p is iota/(L_y + iota) whatever r and k, and pbar(t_p) is eq. (A.6) with the run's
    /// w_d: all to O(v0^2) (1e-4 at v0 = 0.01 v_cr).
    #[test]
    fn n2_peak_statements_with_a_channel() {
        use crate::small::channel::{peak_pressure_n2, pressure_drop_ratio};
        let delta = 0.01;
        for (iota, r, k) in [(1.5, 0.0, 0.0), (1.5, 3.0, 0.0), (0.7, 2.0, 20.0)] {
            let ch = Channel::new(iota, r, k).unwrap();
            let (s, samples) = run_channel(2, 0.1, 0.01, ch, recorded());
            let at = samples.last().unwrap();
            assert_eq!(Some(at.t), s.t_peak);
            let q = at.da[0] * 2.0 / PI;
            let scale = at.da.iter().map(|x| x.abs()).fold(0.0, f64::max);
            assert!(q.abs() < 1e-4 * scale, "{ch:?}: Q(t_p) = {q:e}");
            let ep = s.e_sheet_potential_peak.unwrap();
            assert!(
                (ep / (PI * PI * delta) - 1.0).abs() < 1e-4,
                "{ch:?}: E_p = {ep}"
            );
            let ratio = s.loss(|l| l.channel_pressure_drop_peak).unwrap() / s.p_bar_peak.unwrap();
            assert!(
                (ratio / pressure_drop_ratio(2.0, ch) - 1.0).abs() < 1e-4,
                "{ch:?}: R = {ratio}"
            );
            let closed = peak_pressure_n2(
                0.1,
                2.0,
                delta,
                ch,
                s.loss(|l| l.dissipated_fraction).unwrap(),
            );
            assert!(
                (s.p_bar_peak.unwrap() / closed - 1.0).abs() < 3e-4,
                "{ch:?}: {} vs {closed}",
                s.p_bar_peak.unwrap()
            );
        }
    }

    /// Method A8.8: with a pure inertance, sigma_iota t_p - ln(Delta^(1/2)/v0) -> ln c(lambda,
    /// L_y, iota) as v0 -> 0, the residual falling like v0^2.
    #[test]
    fn peak_time_constant_with_inertance() {
        let (lambda, iota) = (0.1, 2.5);
        let c = crate::small::moderate::peak_constant_with_inertance(lambda, 2.0, iota);
        let mut last = f64::INFINITY;
        for ratio in [1e-2, 1e-3] {
            let ch = Channel::new(iota, 0.0, 0.0).unwrap();
            let (s, _) = run_channel(2, lambda, ratio, ch, Options::default());
            let v0 = ratio * crate::small::statics::v_critical(0.01);
            let lhs = s.sigma_t_peak.unwrap() - (0.1 / v0).ln();
            let e = (lhs - c.ln()).abs();
            assert!(e < 2.0 * ratio * ratio, "v0/vcr = {ratio}: {e:e}");
            assert!(e < last);
            last = e;
        }
    }

    /// Method A8.9: at N = 8 a pure inertance carries Delta p_ch/pbar = iota/(L_y + iota) at all
    /// times (the channel's column is accelerated with the chamber's uniform flow).
    #[test]
    fn pure_inertance_ratio_at_all_times() {
        let iota = 3.0;
        let ch = Channel::new(iota, 0.0, 0.0).unwrap();
        let m = ModalMatrices::new(Truncation::new(8).unwrap(), Chamber::new(0.1, 2.0).unwrap());
        let mut model = ModalSystem::with_channel(&m, Excess::new(0.01).unwrap(), ch).unwrap();
        let (_, samples) = run_channel(8, 0.1, 0.01, ch, recorded());
        let want = iota / (2.0 + iota);
        for s in samples.iter().skip(1) {
            let mut acc = vec![0.0; 8];
            model.acceleration(&s.a, &s.da, &mut acc);
            let drop = model.channel_pressure_drop(&s.da, &acc);
            assert!(
                (drop / s.p_bar - want).abs() < 1e-10,
                "t = {}: {}",
                s.t,
                drop / s.p_bar
            );
        }
    }

    fn run_viscous(
        n: usize,
        lambda: f64,
        ratio: f64,
        eps: f64,
        options: Options,
    ) -> (Summary, Vec<Sample>) {
        let m = ModalMatrices::new(
            Truncation::new(n).unwrap(),
            Chamber::new(lambda, 2.0).unwrap(),
        );
        let losses = Losses {
            viscous: crate::small::stokes::Viscous::new(eps, None).unwrap(),
            ..Losses::none()
        };
        let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), ratio).unwrap();
        simulate_with_losses(&m, losses, v0, options, &mut |_, _| {}).unwrap()
    }

    /// Method B10.6 and B10.7: with Stokes layers the budget E + W_v = E(0) closes at the
    /// integrator's tolerance; W_v recomputed from the recorded A' by the L1 rule (another road
    /// to the half-derivative) matches the run's sum-of-exponentials value; W_v/eps converges
    /// as eps -> 0 (linearly in eps), and eps -> 0 recovers the inviscid run.
    #[test]
    fn viscous_budget_and_dissipation() {
        use crate::small::stokes::{half_derivative_l1, slip_gram, slip_modes};
        let (lambda, n) = (0.1, 3);
        let dt = 5e-4;
        let options = Options {
            record: true,
            sample_dt: Some(dt),
            ..Options::default()
        };
        let (s, samples) = run_viscous(n, lambda, 0.01, 1e-3, options);
        assert_drifts(&s, 1e-9, "viscous eps = 1e-3");
        // W_v = (eps/lambda) int A'^T D D^(1/2)[A'] dt by the L1 rule on the samples (uniform
        // from t = 0, cut at the last grid point before t_p) and the trapezoid in time.
        let d = slip_gram(n, slip_modes(n), 2.0).unwrap();
        let grid: Vec<&Sample> = samples
            .iter()
            .filter(|x| ((x.t / dt).round() * dt - x.t).abs() < 1e-12)
            .collect();
        let mut w_v = 0.0;
        let mut last = 0.0;
        for k in 1..grid.len() {
            let half: Vec<f64> = (0..n)
                .map(|i| {
                    half_derivative_l1(&grid[..=k].iter().map(|x| x.da[i]).collect::<Vec<_>>(), dt)
                })
                .collect();
            let power: f64 = (0..n)
                .map(|i| {
                    (0..n)
                        .map(|j| grid[k].da[i] * d[(i, j)] * half[j])
                        .sum::<f64>()
                })
                .sum::<f64>()
                * 1e-3
                / lambda;
            w_v += 0.5 * dt * (power + last);
            last = power;
        }
        let t_cut = grid.last().unwrap().t;
        // The run's W_v at t_p, less the last bit of the interval (t_cut, t_p].
        let scale = 3.0 * PI * PI * 0.01;
        let run_wv = s.loss(|l| l.viscous_work_fraction).unwrap() * scale;
        let tail = last * (s.t_peak.unwrap() - t_cut);
        assert!(
            ((w_v + tail) / run_wv - 1.0).abs() < 2e-3,
            "L1 {} vs run {run_wv}",
            w_v + tail
        );
        // W_v/eps as eps -> 0.
        let w = |eps: f64| {
            run_viscous(n, lambda, 0.01, eps, Options::default())
                .0
                .loss(|l| l.viscous_work_fraction)
                .unwrap()
                / eps
        };
        let (w3, w4, w5) = (w(1e-3), w(1e-4), w(1e-5));
        assert!(((w4 - w5) / (w3 - w5)).abs() < 0.2, "{w3} {w4} {w5}");
        // eps -> 0: the inviscid run.
        let (tiny, _) = run_viscous(n, lambda, 0.01, 1e-12, Options::default());
        let (plain, _) = run(n, lambda, 0.01, Options::default());
        assert!((tiny.t_peak.unwrap() / plain.t_peak.unwrap() - 1.0).abs() < 1e-9);
        // The layers' stored energy is a part of W_v, positive.
        let k = s.loss(|l| l.layer_energy_fraction).unwrap();
        assert!(
            k > 0.0 && k < s.loss(|l| l.viscous_work_fraction).unwrap(),
            "K = {k}"
        );
    }

    /// Method B10.6: the growth rate measured in the linear phase of a viscous run (v0 = 1e-6
    /// v_cr, N = 2) equals the real root of the quartic (B.5).
    #[test]
    fn viscous_growth_rate_from_the_linear_phase() {
        let (lambda, eps) = (0.1, 3e-3);
        let m = ModalMatrices::new(
            Truncation::new(2).unwrap(),
            Chamber::new(lambda, 2.0).unwrap(),
        );
        let losses = Losses {
            viscous: crate::small::stokes::Viscous::new(eps, None).unwrap(),
            ..Losses::none()
        };
        let sigma = losses.growth_rate(&m).unwrap();
        let inviscid = stability::growth_rate(&m).unwrap();
        assert!(sigma < inviscid);
        let (t1, t2) = (8.0 / sigma, 10.0 / sigma);
        let options = Options {
            until: Until::Time(t2 * 1.01),
            record: true,
            sample_dt: Some(t2 - t1),
            ..Options::default()
        };
        let v0 = InitialVolume::from_ratio(Excess::new(0.01).unwrap(), 1e-6).unwrap();
        let (_, samples) = simulate_with_losses(&m, losses, v0, options, &mut |_, _| {}).unwrap();
        let at = |t: f64| {
            samples
                .iter()
                .find(|s| (s.t - t).abs() < 1e-9 * t)
                .unwrap()
                .v_du
        };
        let measured = (at(t2) / at(t1)).ln() / (t2 - t1);
        // The fractional problem's branch cut adds an algebraically decaying transient: at
        // sigma t = 8..10 it is below 1e-4 of the mode.
        assert!(
            (measured / sigma - 1.0).abs() < 1e-4,
            "{measured} vs {sigma} (inviscid {inviscid})"
        );
    }
}
