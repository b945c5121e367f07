//! What every simulation reports, for both models: the samples and energies of a state, the
//! summary of a run, when a run stops, and the one detector of its two events ($t_p$ and the
//! first maximum of $y(1/2, t)$), so the events are defined, ordered and bounded alike in the
//! small-amplitude ([`crate::small::dynamics`]) and the nonlinear ([`crate::finite::dynamics`])
//! stepper.
//!
//! The events (DESIGN.md):
//! * $t_p$: the first local minimum of the sheet's bending energy $E^p_{sh}$ after it has fallen
//!   below $(E^p_{sh}(0) + \pi^2\Delta)/2$ (so round-off wiggles at the start never count);
//! * the first maximum of $y(1/2, t)$ with $y(1/2, t) > y(1/2, 0)$.
//!
//! Each stepper brackets a sign change of the event's rate within one step, locates it by
//! Brent's method on its own interpolant ([`locate`]) and asks [`EventDetector`] whether it
//! counts; the events of one step are then taken in time order.
//!
//! ```
//! use fluttering_runtime::run::{stop_time, Until};
//! use fluttering_runtime::{Excess, InitialVolume};
//! let v0 = InitialVolume::from_ratio(Excess::new(0.01)?, 0.01)?;
//! // Events must occur within 4 (ln(Delta^(1/2)/v_du(0)) + 10)/sigma.
//! let bound = stop_time(Until::Peak, v0, 10.0)?;
//! assert!((bound - 4.0 * ((0.1 / v0.get()).ln() + 10.0) / 10.0).abs() < 1e-12);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::error::Event;
use crate::{Error, InitialVolume};
use std::f64::consts::PI;

/// Energies of a state: the sheet's kinetic $E^k_{sh}$ and potential (bending) $E^p_{sh}$
/// energy, the fluid's kinetic energy $E_f$, and the total $E$.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Energies {
    /// $E^k_{sh}$.
    pub sheet_kinetic: f64,
    /// $E^p_{sh}$.
    pub sheet_potential: f64,
    /// $E_f$.
    pub fluid: f64,
    /// $E$.
    pub total: f64,
}

/// When a simulation stops.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Until {
    /// At $t_p$ (the default).
    Peak,
    /// At the first maximum of $y(1/2, t)$.
    FirstMax,
    /// Once both events are located (the later of $t_p$ and the first maximum).
    Both,
    /// At a fixed time.
    Time(f64),
}

impl Until {
    /// Whether a run with this stop rule stops at `event`, given what `summary` has reached
    /// before it.
    pub fn stops_at(self, summary: &Summary, event: Event) -> bool {
        match self {
            Until::Peak => event == Event::Peak,
            Until::FirstMax => event == Event::FirstMax,
            Until::Both => match event {
                Event::Peak => summary.reached(Event::FirstMax),
                Event::FirstMax => summary.reached(Event::Peak),
            },
            Until::Time(_) => false,
        }
    }

    /// The event this rule still waits for, given `summary` (`None` for a fixed time).
    pub fn awaited(self, summary: &Summary) -> Option<Event> {
        match self {
            Until::Peak => Some(Event::Peak),
            Until::FirstMax => Some(Event::FirstMax),
            Until::Both if !summary.reached(Event::Peak) => Some(Event::Peak),
            Until::Both => Some(Event::FirstMax),
            Until::Time(_) => None,
        }
    }
}

/// A recorded state with its derived quantities.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// The state's coordinates ($A_n$ of the small-amplitude model, the cosine coefficients of
    /// $\theta$ of the nonlinear one).
    pub a: Vec<f64>,
    /// Their rates.
    pub da: Vec<f64>,
    /// $F_x$.
    pub fx: f64,
    /// Energies.
    pub energies: Energies,
    /// $\bar p_{ud}$.
    pub p_bar: f64,
    /// $v_{du}$.
    pub v_du: f64,
    /// $y(1/2, t)$.
    pub y_mid: f64,
}

/// The summary of one run (JSON keys of `fluttering simulate`).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Summary {
    /// Highest growth rate about the second mode at the same resolution.
    pub sigma: f64,
    /// $t_p$, if reached.
    pub t_peak: Option<f64>,
    /// $\sigma t_p$.
    pub sigma_t_peak: Option<f64>,
    /// $E^k_{sh}(t_p)$.
    pub e_sheet_kinetic_peak: Option<f64>,
    /// $E_f(t_p)$.
    pub e_fluid_peak: Option<f64>,
    /// $E^p_{sh}(t_p)$.
    pub e_sheet_potential_peak: Option<f64>,
    /// $\bar p_{ud}(t_p)$.
    pub p_bar_peak: Option<f64>,
    /// Time of the first maximum of $y(1/2, t)$.
    pub midpoint_max_t: Option<f64>,
    /// The first maximum of $y(1/2, t)$.
    pub midpoint_max: Option<f64>,
    /// $\max |E - E_0|/E_0$ over the steps.
    pub energy_drift: f64,
    /// The largest relative violation of the end constraints over the steps, before projection.
    pub constraint_drift: f64,
    /// Final time.
    pub t_end: f64,
    /// Accepted steps.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
    /// The integrator that ran: `dop853` or `gauss-legendre-8` (small amplitude), `rk4` (the
    /// nonlinear model's fixed-step stepper).
    pub integrator: &'static str,
    /// What the extensions' losses did by $t_p$: absent in the paper's loss-free model (its
    /// keys then are not in the JSON at all).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub losses: Option<LossReport>,
}

/// What the extensions' losses did by $t_p$ (one optional block of [`Summary`]).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct LossReport {
    /// The channel's pressure drop $\Delta p_{ch}(t_p)$ (extension A; absent without a
    /// channel).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub channel_pressure_drop_peak: Option<f64>,
    /// The energy dissipated by $t_p$ over the released $3\pi^2\Delta$.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dissipated_fraction: Option<f64>,
    /// The work taken by the Stokes layers by $t_p$, $W_v(t_p)/(3\pi^2\Delta)$ (extension B).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub viscous_work_fraction: Option<f64>,
    /// The part of it still stored in the layers' kinetic energy at $t_p$, $K(t_p)/(3\pi^2\Delta)$;
    /// the heat is the difference (extension B, method B5).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub layer_energy_fraction: Option<f64>,
}

impl Summary {
    /// A run at growth rate `sigma` that has reached nothing yet (a new model starts its
    /// summary here and hands it to [`drive`]).
    pub fn new(sigma: f64) -> Summary {
        Summary {
            sigma,
            t_peak: None,
            sigma_t_peak: None,
            e_sheet_kinetic_peak: None,
            e_fluid_peak: None,
            e_sheet_potential_peak: None,
            p_bar_peak: None,
            midpoint_max_t: None,
            midpoint_max: None,
            energy_drift: 0.0,
            constraint_drift: 0.0,
            t_end: 0.0,
            steps: 0,
            evaluations: 0,
            integrator: "dop853",
            losses: None,
        }
    }

    /// The recorded sample at $t_p$ (a run records one there when it records and reaches it).
    pub fn sample_at_peak<'a>(&self, samples: &'a [Sample]) -> Option<&'a Sample> {
        let tp = self.t_peak?;
        samples.iter().rev().find(|s| s.t == tp)
    }

    /// Record the peak time `t` with the energies and $\bar p_{ud}$ there.
    pub(crate) fn record_peak(&mut self, t: f64, energies: Energies, p_bar: f64) {
        self.t_peak = Some(t);
        self.sigma_t_peak = Some(self.sigma * t);
        self.e_sheet_kinetic_peak = Some(energies.sheet_kinetic);
        self.e_fluid_peak = Some(energies.fluid);
        self.e_sheet_potential_peak = Some(energies.sheet_potential);
        self.p_bar_peak = Some(p_bar);
    }

    /// Record the first maximum `y_mid` of $y(1/2, t)$ at `t`.
    pub(crate) fn record_max(&mut self, t: f64, y_mid: f64) {
        self.midpoint_max_t = Some(t);
        self.midpoint_max = Some(y_mid);
    }

    /// The losses' block, `None` in the paper's model.
    pub fn loss(&self, pick: impl Fn(&LossReport) -> Option<f64>) -> Option<f64> {
        self.losses.as_ref().and_then(pick)
    }

    /// Whether `event` has been recorded.
    pub fn reached(&self, event: Event) -> bool {
        match event {
            Event::Peak => self.t_peak.is_some(),
            Event::FirstMax => self.midpoint_max_t.is_some(),
        }
    }
}

/// When a run stops at the latest: the time of [`Until::Time`], or for the events the bound
/// $4(\ln(\Delta^{1/2}/v_{du}(0)) + 10)/\sigma$ ($\sigma t_p \sim \ln(c\Delta^{1/2}/v_{du}(0))$ with
/// $c \sim 3$: four times that, plus margin). $v_{du}(0) = 0$ is the second-mode equilibrium and
/// never peaks: [`Error::AtEquilibrium`].
pub fn stop_time(until: Until, v0: InitialVolume, sigma: f64) -> Result<f64, Error> {
    match until {
        Until::Time(t) if t.is_finite() && t > 0.0 => Ok(t),
        Until::Time(t) => Err(Error::out_of_range(
            "until",
            t,
            "a finite time > 0, or peak, or first-max",
        )),
        _ if v0.get() == 0.0 => Err(Error::AtEquilibrium),
        _ => {
            let log = (v0.delta().get().sqrt() / v0.get()).ln().max(1.0);
            Ok(4.0 * (log + 10.0) / sigma)
        }
    }
}

/// Brent's stopping rule for event times: converged to 4 ulp.
struct RootTolerance;
impl roots::Convergency<f64> for RootTolerance {
    fn is_root_found(&mut self, y: f64) -> bool {
        y == 0.0
    }
    fn is_converged(&mut self, a: f64, b: f64) -> bool {
        (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs())
    }
    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter >= 200
    }
}

/// The root of `g` in `[a, b]` (a sign change) by Brent's method, to 4 ulp: the one event
/// locator of both steppers, each passing its own interpolant of the step as `g`.
pub fn locate(a: f64, b: f64, g: impl FnMut(f64) -> f64) -> Result<f64, Error> {
    roots::find_root_brent(a, b, g, &mut RootTolerance).map_err(|e| Error::RootFinding {
        what: "event location",
        source: crate::error::Foreign::new(e),
    })
}

/// The rates whose sign changes bracket the events: $dE^p_{sh}/dt$ (from $-$ to $+$ at $t_p$)
/// and $dy(1/2)/dt$ (from $+$ to $-$ at the first maximum).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rates {
    /// $dE^p_{sh}/dt$ (or any positive multiple of it).
    pub potential: f64,
    /// $dy(1/2, t)/dt$ (or any positive multiple of it).
    pub midpoint: f64,
}

/// The one detector of both events, fixed at the run's start.
#[derive(Clone, Copy, Debug)]
pub struct EventDetector {
    /// $E^p_{sh}$ must be below $(E^p_{sh}(0) + \pi^2\Delta)/2$ at $t_p$.
    threshold: f64,
    /// $y(1/2)$ must exceed $y(1/2, 0)$ at the first maximum.
    mid0: f64,
}

impl EventDetector {
    /// For a run that starts from bending energy `potential0` and midpoint height `mid0` at
    /// excess length `delta`.
    pub fn new(potential0: f64, mid0: f64, delta: f64) -> EventDetector {
        EventDetector {
            threshold: (potential0 + PI * PI * delta) / 2.0,
            mid0,
        }
    }

    /// The events still to be found whose rate changes sign in a step from `r0` to `r1`.
    pub fn bracketed(&self, summary: &Summary, r0: Rates, r1: Rates) -> Vec<Event> {
        let mut out = Vec::new();
        if !summary.reached(Event::Peak) && r0.potential < 0.0 && r1.potential >= 0.0 {
            out.push(Event::Peak);
        }
        if !summary.reached(Event::FirstMax) && r0.midpoint > 0.0 && r1.midpoint <= 0.0 {
            out.push(Event::FirstMax);
        }
        out
    }

    /// Whether a located extremum counts as the event: $t_p$ needs the bending energy below
    /// the threshold, the first maximum a midpoint above its start.
    pub fn counts(&self, event: Event, potential: f64, y_mid: f64) -> bool {
        match event {
            Event::Peak => potential < self.threshold,
            Event::FirstMax => y_mid > self.mid0,
        }
    }
}

/// Sort the located events of one step by time (ties: $t_p$ first); `key` gives each item's
/// time and event (the steppers carry different payloads with them).
pub fn in_time_order<T>(events: &mut [T], key: impl Fn(&T) -> (f64, Event)) {
    events.sort_by(|a, b| {
        let (a, b) = (key(a), key(b));
        a.0.total_cmp(&b.0)
            .then_with(|| (a.1 == Event::FirstMax).cmp(&(b.1 == Event::FirstMax)))
    });
}

/// An event located inside the pending step of an [`Integration`], with what the detector
/// reads there and the model's own state at it.
pub struct Located<S> {
    /// Its time.
    pub t: f64,
    /// Which event.
    pub event: Event,
    /// $E^p_{sh}$ there.
    pub potential: f64,
    /// $y(1/2)$ there.
    pub midpoint: f64,
    /// The model's state there.
    pub state: S,
}

/// One model's time integration as the run driver [`drive`] sees it: a step that stays
/// pending until it is accepted, the event rates at both of its ends, event location inside it,
/// and what the model records at an event and at an accepted step. A new model (or a new
/// integrator of an existing one) implements this and runs under the same loop, stop rules and
/// event detector as the others.
pub trait Integration {
    /// The state an event is located at.
    type State;
    /// The integrator's name, for errors.
    fn name(&self) -> &'static str;
    /// The time of the accepted state.
    fn time(&self) -> f64;
    /// Whether the accepted state has reached the bound `t_end` (a fixed-step integrator may
    /// count a time within round-off of it).
    fn reached(&self, t_end: f64) -> bool {
        self.time() >= t_end
    }
    /// Accepted steps so far.
    fn steps(&self) -> usize;
    /// Take one step towards `t_end` (never past it) and update the drifts in `summary`; the
    /// step's end stays pending until [`Integration::accept`].
    fn step(&mut self, t_end: f64, summary: &mut Summary) -> Result<(), Error>;
    /// The event rates at the accepted state and at the pending step's end.
    fn rates(&self) -> (Rates, Rates);
    /// Locate `event`, whose rate changes sign in the pending step.
    fn locate(&mut self, event: Event) -> Result<Located<Self::State>, Error>;
    /// Record a counted event in `summary` (and a sample with `record`); `stops`: the run ends
    /// at it.
    fn observe(
        &mut self,
        at: Located<Self::State>,
        stops: bool,
        record: bool,
        summary: &mut Summary,
        samples: &mut Vec<Sample>,
    ) -> Result<(), Error>;
    /// Accept the pending step: project it onto the constraints, record its samples.
    fn accept(&mut self, record: bool, samples: &mut Vec<Sample>) -> Result<(), Error>;
}

/// When the driver stops: the rule, the time within which it must be met ([`stop_time`]), the
/// bound on steps, and whether samples are recorded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stop {
    /// The rule.
    pub until: Until,
    /// The bounded time.
    pub bound: f64,
    /// Record samples at the steps and events.
    pub record: bool,
    /// The bound on accepted steps.
    pub max_steps: usize,
}

/// The one run loop of every model: step, detect and locate the events of the step in time
/// order, stop at the one the rule asks for, else accept the step; calls `progress(t, bound)`
/// after every accepted step. `summary` and `samples` are filled in place (the model's
/// integrator fills in its counts afterwards).
pub fn drive<I: Integration>(
    model: &mut I,
    stop: Stop,
    detector: EventDetector,
    summary: &mut Summary,
    samples: &mut Vec<Sample>,
    progress: &mut dyn FnMut(f64, f64),
) -> Result<(), Error> {
    loop {
        if model.steps() >= stop.max_steps {
            return Err(Error::TooManySteps {
                what: model.name(),
                steps: stop.max_steps,
                t: model.time(),
            });
        }
        if model.reached(stop.bound) {
            match stop.until.awaited(summary) {
                None => break,
                Some(event) => {
                    return Err(Error::NeverPeaks {
                        event,
                        t_end: stop.bound,
                    })
                }
            }
        }
        model.step(stop.bound, summary)?;
        let (r0, r1) = model.rates();
        let mut events = Vec::new();
        for event in detector.bracketed(summary, r0, r1) {
            let at = model.locate(event)?;
            if detector.counts(event, at.potential, at.midpoint) {
                events.push(at);
            }
        }
        in_time_order(&mut events, |e| (e.t, e.event));
        for at in events {
            let stops = stop.until.stops_at(summary, at.event);
            let t = at.t;
            model.observe(at, stops, stop.record, summary, samples)?;
            if stops {
                summary.t_end = t;
                return Ok(());
            }
        }
        model.accept(stop.record, samples)?;
        summary.t_end = model.time();
        progress(model.time(), stop.bound);
    }
    summary.t_end = model.time();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brackets_and_counts() {
        let d = EventDetector::new(4.0 * PI * PI * 0.01, 0.0, 0.01);
        let s = Summary::new(1.0);
        let down = Rates {
            potential: -1.0,
            midpoint: 1.0,
        };
        let up = Rates {
            potential: 1.0,
            midpoint: -1.0,
        };
        assert_eq!(
            d.bracketed(&s, down, up),
            vec![Event::Peak, Event::FirstMax]
        );
        assert!(d.bracketed(&s, up, down).is_empty());
        // The threshold is halfway between the start's energy and the first mode's.
        assert!(d.counts(Event::Peak, 2.4 * PI * PI * 0.01, 0.0));
        assert!(!d.counts(Event::Peak, 2.6 * PI * PI * 0.01, 0.0));
        assert!(!d.counts(Event::FirstMax, 0.0, -1e-3));
    }

    #[test]
    fn locates_to_four_ulp() {
        let t = locate(0.0, 2.0, |t| t * t - 2.0).unwrap();
        assert!((t - 2f64.sqrt()).abs() <= 4.0 * f64::EPSILON * 2.0);
    }

    #[test]
    fn equal_times_put_the_peak_first() {
        let mut e = vec![
            (1.0, Event::FirstMax),
            (1.0, Event::Peak),
            (0.5, Event::FirstMax),
        ];
        in_time_order(&mut e, |x| *x);
        assert_eq!(
            e,
            vec![
                (0.5, Event::FirstMax),
                (1.0, Event::Peak),
                (1.0, Event::FirstMax)
            ]
        );
    }
}
