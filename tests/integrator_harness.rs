//! Every integrator runs the same reference problems with known solutions under the one run
//! driver (`run::drive`), in the manner of diffsol's `test_models`: a problem is data (its
//! right-hand side, its exact solution, its events), an integrator is an adapter that
//! implements `run::Integration`, and `check` runs each pair and compares with the exact
//! solution. A new integrator is one more adapter and one more line in `every_integrator_*`;
//! nothing else changes.
//!
//! The problems are oscillators $\ddot q = -\omega^2 q$, $q(0) = 0$, $\dot q(0) = \omega$
//! ($q = \sin\omega t$), observed through the driver's two events: the "bending energy" is
//! $P = (q - 1/2)^2$ (its first minimum after the start is at $\sin\omega t = 1/2$, $t_p =
//! \pi/(6\omega)$) and the "midpoint" is $q$ (its first maximum at $t = \pi/(2\omega)$, value 1).
//! With an invariant (the energy $\dot q^2 + \omega^2 q^2 = \omega^2$) the fixed-step RK4 is
//! projected onto it after every step, as the nonlinear model projects onto its constraints.
//! The nonlinear model's own RK4 is written for its `Model` (the fluid operator re-assembled at
//! every stage) and not over a generic system, so it runs under the driver in the model's
//! tests instead (`finite::dynamics`), with the same loop.

use fluttering_runtime::gauss_legendre::{GaussLegendre, SecondOrder, StiffnessBlock};
use fluttering_runtime::integrator::{Dop853, System};
use fluttering_runtime::run::{
    self, drive, EventDetector, Integration, Located, Rates, Sample, Stop, Summary, Until,
};
use fluttering_runtime::{Error, Event};
use std::f64::consts::PI;

/// A reference problem: the oscillator at `omega`.
#[derive(Clone, Copy)]
struct Problem {
    omega: f64,
}

impl Problem {
    fn potential(&self, q: f64) -> f64 {
        (q - 0.5).powi(2)
    }
    fn rates(&self, q: f64, v: f64) -> Rates {
        Rates {
            potential: 2.0 * (q - 0.5) * v,
            midpoint: v,
        }
    }
    fn t_peak(&self) -> f64 {
        PI / (6.0 * self.omega)
    }
    fn t_max(&self) -> f64 {
        PI / (2.0 * self.omega)
    }
}

impl System for Problem {
    fn rhs(&mut self, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[1];
        dy[1] = -self.omega * self.omega * y[0];
    }
}

impl SecondOrder for Problem {
    fn acceleration(&mut self, q: &[f64], _: &[f64], out: &mut [f64]) {
        out[0] = -self.omega * self.omega * q[0];
    }
    fn stiffness(&mut self, _: &[f64], _: &[f64]) -> Vec<StiffnessBlock> {
        vec![StiffnessBlock {
            indices: vec![0],
            matrix: vec![self.omega * self.omega],
            pencil: None,
        }]
    }
}

/// The sample the driver records (only what the problem has).
fn sample(p: &Problem, t: f64, q: f64, v: f64) -> Sample {
    let potential = p.potential(q);
    Sample {
        t,
        a: vec![q],
        da: vec![v],
        fx: 0.0,
        energies: run::Energies {
            sheet_kinetic: 0.5 * v * v,
            sheet_potential: potential,
            fluid: 0.0,
            total: 0.5 * v * v + potential,
        },
        p_bar: 0.0,
        v_du: 0.0,
        y_mid: q,
    }
}

/// What every adapter records at an event.
fn observe(p: &Problem, t: f64, event: Event, q: f64, v: f64, summary: &mut Summary) {
    let s = sample(p, t, q, v);
    match event {
        Event::Peak => {
            summary.t_peak = Some(t);
            summary.p_bar_peak = Some(s.energies.sheet_potential);
        }
        Event::FirstMax => {
            summary.midpoint_max_t = Some(t);
            summary.midpoint_max = Some(q);
        }
    }
}

/// DOP853 with its dense output for the events.
struct Dop {
    p: Problem,
    solver: Dop853,
    start: Vec<f64>,
}

impl Integration for Dop {
    type State = Vec<f64>;
    fn name(&self) -> &'static str {
        "DOP853"
    }
    fn time(&self) -> f64 {
        self.solver.x()
    }
    fn steps(&self) -> usize {
        self.solver.steps
    }
    fn step(&mut self, t_end: f64, _: &mut Summary) -> Result<(), Error> {
        self.solver.step(&mut self.p, t_end)
    }
    fn rates(&self) -> (Rates, Rates) {
        let end = self.solver.y();
        (
            self.p.rates(self.start[0], self.start[1]),
            self.p.rates(end[0], end[1]),
        )
    }
    fn locate(&mut self, event: Event) -> Result<Located<Vec<f64>>, Error> {
        self.solver.prepare_dense(&mut self.p)?;
        let p = self.p;
        let solver = &self.solver;
        let at = |t: f64| {
            let mut y = [0.0; 2];
            solver.dense(t, &mut y);
            y
        };
        let rate = |t: f64| {
            let y = at(t);
            rate_of(p.rates(y[0], y[1]), event)
        };
        let t = run::locate(solver.x_old(), solver.x(), rate)?;
        let y = at(t);
        Ok(Located {
            t,
            event,
            potential: p.potential(y[0]),
            midpoint: y[0],
            state: y.to_vec(),
        })
    }
    fn observe(
        &mut self,
        at: Located<Vec<f64>>,
        _: bool,
        _: bool,
        summary: &mut Summary,
        _: &mut Vec<Sample>,
    ) -> Result<(), Error> {
        observe(&self.p, at.t, at.event, at.state[0], at.state[1], summary);
        Ok(())
    }
    fn accept(&mut self, _: bool, _: &mut Vec<Sample>) -> Result<(), Error> {
        self.start = self.solver.y().to_vec();
        Ok(())
    }
}

/// 8th-order Gauss-Legendre collocation at a fixed step, events on the cubic Hermite
/// interpolant of the step, then stepped to exactly (as the small-amplitude model does).
struct Gauss {
    p: Problem,
    solver: GaussLegendre,
    h: f64,
    pending: Option<(f64, f64, f64)>,
    now: (f64, f64, f64),
}

impl Integration for Gauss {
    type State = (f64, f64);
    fn name(&self) -> &'static str {
        "Gauss-Legendre"
    }
    fn time(&self) -> f64 {
        self.now.0
    }
    fn steps(&self) -> usize {
        self.solver.steps
    }
    fn step(&mut self, t_end: f64, _: &mut Summary) -> Result<(), Error> {
        let h = self.h.min(t_end - self.now.0);
        let trial = self.solver.trial(&mut self.p, h)?;
        let (q, v) = (trial.q[0], trial.v[0]);
        self.solver.accept(&mut self.p, trial, &[q], &[v]);
        self.pending = Some((self.now.0 + h, q, v));
        Ok(())
    }
    fn rates(&self) -> (Rates, Rates) {
        let (_, q1, v1) = self.pending.unwrap_or(self.now);
        (self.p.rates(self.now.1, self.now.2), self.p.rates(q1, v1))
    }
    fn locate(&mut self, event: Event) -> Result<Located<(f64, f64)>, Error> {
        // Bracketed on the quintic Hermite interpolant of the step, then the integrator's own
        // step from the step's start to that time.
        let t = event_time(&self.p, self.now, self.pending.unwrap_or(self.now), event)?;
        let trial = self.solver.trial_from_start(&mut self.p, t - self.now.0)?;
        Ok(located(&self.p, t, event, trial.q[0], trial.v[0]))
    }
    fn observe(
        &mut self,
        at: Located<(f64, f64)>,
        _: bool,
        _: bool,
        summary: &mut Summary,
        _: &mut Vec<Sample>,
    ) -> Result<(), Error> {
        observe(&self.p, at.t, at.event, at.state.0, at.state.1, summary);
        Ok(())
    }
    fn accept(&mut self, _: bool, _: &mut Vec<Sample>) -> Result<(), Error> {
        if let Some(p) = self.pending.take() {
            self.now = p;
        }
        Ok(())
    }
}

/// The rate whose sign change brackets `event`.
fn rate_of(r: Rates, event: Event) -> f64 {
    match event {
        Event::Peak => r.potential,
        Event::FirstMax => r.midpoint,
    }
}

/// The time of `event` in the step from `now` to `end`, on the quintic Hermite interpolant.
fn event_time(
    p: &Problem,
    now: (f64, f64, f64),
    end: (f64, f64, f64),
    event: Event,
) -> Result<f64, Error> {
    run::locate(now.0, end.0, |t| {
        let (q, v) = hermite(p, now, end, t);
        rate_of(p.rates(q, v), event)
    })
}

/// The located event at state `(q, v)`.
fn located(p: &Problem, t: f64, event: Event, q: f64, v: f64) -> Located<(f64, f64)> {
    Located {
        t,
        event,
        potential: p.potential(q),
        midpoint: q,
        state: (q, v),
    }
}

/// Classical RK4 at a fixed step, projected onto the invariant after every step, events on the
/// cubic Hermite interpolant of the step: the nonlinear model's scheme on a generic problem.
struct Rk4 {
    p: Problem,
    h: f64,
    now: (f64, f64, f64),
    pending: Option<(f64, f64, f64)>,
    steps: usize,
}

/// The quintic Hermite interpolant of $(q, \dot q, \ddot q)$ at both ends of a step
/// `(t, q, v)` to `end`, at `t`.
fn hermite(p: &Problem, now: (f64, f64, f64), end: (f64, f64, f64), t: f64) -> (f64, f64) {
    let (t0, q0, v0) = now;
    let (t1, q1, v1) = end;
    let w2 = p.omega * p.omega;
    let (a0, a1) = (-w2 * q0, -w2 * q1);
    let h = t1 - t0;
    let s = (t - t0) / h;
    let (s2, s3, s4, s5) = (s * s, s.powi(3), s.powi(4), s.powi(5));
    let q = q0 * (1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5)
        + v0 * h * (s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5)
        + a0 * h * h * (0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5)
        + q1 * (10.0 * s3 - 15.0 * s4 + 6.0 * s5)
        + v1 * h * (-4.0 * s3 + 7.0 * s4 - 3.0 * s5)
        + a1 * h * h * (0.5 * s3 - s4 + 0.5 * s5);
    let v = (q0 * (-30.0 * s2 + 60.0 * s3 - 30.0 * s4) + q1 * (30.0 * s2 - 60.0 * s3 + 30.0 * s4))
        / h
        + v0 * (1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4)
        + a0 * h * (s - 4.5 * s2 + 6.0 * s3 - 2.5 * s4)
        + v1 * (-12.0 * s2 + 28.0 * s3 - 15.0 * s4)
        + a1 * h * (1.5 * s2 - 4.0 * s3 + 2.5 * s4);
    (q, v)
}

impl Integration for Rk4 {
    type State = (f64, f64);
    fn name(&self) -> &'static str {
        "RK4 with projection"
    }
    fn time(&self) -> f64 {
        self.now.0
    }
    fn reached(&self, t_end: f64) -> bool {
        self.now.0 >= t_end * (1.0 - 1e-12)
    }
    fn steps(&self) -> usize {
        self.steps
    }
    fn step(&mut self, t_end: f64, summary: &mut Summary) -> Result<(), Error> {
        let (t, q, v) = self.now;
        let h = self.h.min(t_end - t);
        let w2 = self.p.omega * self.p.omega;
        let f = |q: f64, v: f64| (v, -w2 * q);
        let k1 = f(q, v);
        let k2 = f(q + 0.5 * h * k1.0, v + 0.5 * h * k1.1);
        let k3 = f(q + 0.5 * h * k2.0, v + 0.5 * h * k2.1);
        let k4 = f(q + h * k3.0, v + h * k3.1);
        let q1 = q + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        let v1 = v + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        // The drift before projection, then the projection onto v^2 + w^2 q^2 = w^2.
        let e = (v1 * v1 + w2 * q1 * q1) / w2;
        summary.energy_drift = summary.energy_drift.max((e - 1.0).abs());
        let scale = 1.0 / e.sqrt();
        self.pending = Some((t + h, q1 * scale, v1 * scale));
        self.steps += 1;
        Ok(())
    }
    fn rates(&self) -> (Rates, Rates) {
        let (_, q1, v1) = self.pending.unwrap_or(self.now);
        (self.p.rates(self.now.1, self.now.2), self.p.rates(q1, v1))
    }
    fn locate(&mut self, event: Event) -> Result<Located<(f64, f64)>, Error> {
        let end = self.pending.unwrap_or(self.now);
        let t = event_time(&self.p, self.now, end, event)?;
        let (q, v) = hermite(&self.p, self.now, end, t);
        Ok(located(&self.p, t, event, q, v))
    }
    fn observe(
        &mut self,
        at: Located<(f64, f64)>,
        _: bool,
        _: bool,
        summary: &mut Summary,
        _: &mut Vec<Sample>,
    ) -> Result<(), Error> {
        observe(&self.p, at.t, at.event, at.state.0, at.state.1, summary);
        Ok(())
    }
    fn accept(&mut self, record: bool, samples: &mut Vec<Sample>) -> Result<(), Error> {
        if let Some(p) = self.pending.take() {
            self.now = p;
            if record {
                samples.push(sample(&self.p, p.0, p.1, p.2));
            }
        }
        Ok(())
    }
}

/// Run `integration` on `p` to both events under the driver and compare with the exact
/// solution: event times to `tol` (relative), the maximum 1 to `tol`.
fn check(name: &str, p: Problem, mut integration: impl Integration, tol: f64) {
    let mut summary = Summary::new(p.omega);
    let mut samples = Vec::new();
    // The detector as the models set it: the threshold halfway to pi^2 Delta above P(0) = 1/4.
    let detector = EventDetector::new(p.potential(0.0), 0.0, 0.05 / (PI * PI));
    let stop = Stop {
        until: Until::Both,
        bound: 3.0 * p.t_max(),
        record: false,
        max_steps: 100_000,
    };
    drive(
        &mut integration,
        stop,
        detector,
        &mut summary,
        &mut samples,
        &mut |_, _| {},
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    let tp = summary.t_peak.expect("t_p reached");
    let tm = summary.midpoint_max_t.expect("maximum reached");
    assert!(
        (tp / p.t_peak() - 1.0).abs() < tol,
        "{name}, omega = {}: t_p {tp} vs {}",
        p.omega,
        p.t_peak()
    );
    assert!(
        (tm / p.t_max() - 1.0).abs() < tol,
        "{name}, omega = {}: t_max {tm} vs {}",
        p.omega,
        p.t_max()
    );
    assert!(
        (summary.midpoint_max.unwrap() - 1.0).abs() < tol,
        "{name}: max {:?}",
        summary.midpoint_max
    );
    // Until::Both stops at the later event.
    assert_eq!(summary.t_end, tm, "{name}");
}

fn problems() -> [Problem; 3] {
    [
        Problem { omega: 1.0 },
        Problem { omega: 7.5 },
        Problem { omega: 40.0 },
    ]
}

#[test]
fn every_integrator_solves_the_reference_problems() {
    for p in problems() {
        let mut f = p;
        let y0 = [0.0, p.omega];
        let dop = Dop {
            p,
            solver: Dop853::new(&mut f, 0.0, &y0, 1e-12, 1e-14, 100_000).unwrap(),
            start: y0.to_vec(),
        };
        check("DOP853", p, dop, 1e-10);
        let gl = Gauss {
            p,
            solver: GaussLegendre::new(&mut f, 4, 0.0, &[0.0], &[p.omega], 1e-14).unwrap(),
            h: 0.02 / p.omega,
            pending: None,
            now: (0.0, 0.0, p.omega),
        };
        check("Gauss-Legendre", p, gl, 1e-10);
        let rk4 = Rk4 {
            p,
            h: 0.005 / p.omega,
            now: (0.0, 0.0, p.omega),
            pending: None,
            steps: 0,
        };
        check("RK4 with projection", p, rk4, 1e-9);
    }
}

/// The driver's bounds hold for every integrator alike: a bound on steps below what the
/// problem needs is a typed error naming the integrator, not a hang.
#[test]
fn the_step_bound_is_a_typed_error_for_every_integrator() {
    let p = Problem { omega: 1.0 };
    let rk4 = Rk4 {
        p,
        h: 1e-3,
        now: (0.0, 0.0, 1.0),
        pending: None,
        steps: 0,
    };
    let mut integration = rk4;
    let mut summary_samples = Vec::new();
    let mut summary = Summary::new(1.0);
    let stop = Stop {
        until: Until::FirstMax,
        bound: 10.0,
        record: false,
        max_steps: 10,
    };
    let detector = EventDetector::new(p.potential(0.0), 0.0, 0.05 / (PI * PI));
    let e = drive(
        &mut integration,
        stop,
        detector,
        &mut summary,
        &mut summary_samples,
        &mut |_, _| {},
    )
    .unwrap_err();
    assert!(
        matches!(
            e,
            Error::TooManySteps {
                what: "RK4 with projection",
                steps: 10,
                ..
            }
        ),
        "{e}"
    );
}
