//! The two integrators of the small-amplitude dynamics behind one interface, and the choice
//! between them.
//!
//! * [`Method::Explicit`]: DOP853 ([`crate::integrator`]), adaptive, 8th order. Its step is
//!   bounded by the stiffest mode, $h \lesssim 3/\omega_{max}$ with $\omega_{max}^2$ the largest
//!   eigenvalue of $T^{-1}(V - 4\pi^2C)$, $\approx \pi^4N^4/(4T_{NN})$: the cost grows like $N^4$
//!   although the high modes carry almost nothing.
//! * [`Method::Implicit`]: the 4-stage Gauss-Legendre collocation (order 8,
//!   [`crate::gauss_legendre`]), with the constant step $h = \kappa\,\mathrm{rtol}^{1/8}/\sigma$
//!   set by the accuracy of the growth at rate $\sigma$ (the slowest time scale of the run, which
//!   also sets the snap-through's). $\kappa = 0.25$ is calibrated so that $t_p$ and
//!   $\bar p(t_p)$ match DOP853's at the same rtol as far as the high modes allow (below;
//!   `tests/integrators.rs` measures it for N = 2..32 and $\lambda$ = 0.01..100).
//! * [`Method::Auto`] (the default) takes the implicit method when its estimated cost is below
//!   half the explicit one's: explicit $\approx 1.15\,\omega_{max}$ steps per unit time
//!   (measured at rtol $10^{-12}$) of 12 right-hand sides, each $\sum_b 4m_b^2$ flops over the
//!   parity blocks $m_b$; implicit $1/h$ steps of 6 Newton iterations (measured), each 4 stages'
//!   right-hand sides and one block solve, $\sum_b 2(4m_b)^2$ flops. Both are per unit of
//!   simulated time, so the choice does not depend on when the run stops. At rtol $10^{-12}$
//!   Auto keeps DOP853 for N up to about 24 (the paper's N = 2..8 runs are DOP853's, bit for
//!   bit) and takes Gauss-Legendre from about N = 32.
//!
//! What the implicit method cannot do: follow the phase of the free oscillations (released
//! from the static shape, undamped) of every mode with $h\omega \gtrsim 1$. Their amplitudes in
//! the state are within the tolerance, but $\bar p_{ud}$ weighs them by $\omega^2$: against
//! DOP853 at rtol $10^{-12}$, $\bar p(t_p)$ differs by up to $1.1\times10^{-5}$ (relative;
//! $10^{-13}$ at N = 4), $t_p$ by up to $2.1\times10^{-8}$ and $E_f(t_p)$ by up to
//! $6.6\times10^{-8}$ for N = 16..64, $\lambda$ = 0.01..100. At N = 64, $\lambda$ = 0.1 the
//! oscillations in $\bar p(t)$ are at $\omega \approx 300$-$1600$ (the fluid-loaded modes;
//! $h\omega \approx 0.6$-$3$ at the step below), relative amplitude $7\times10^{-5}$; the
//! difference falls only once $h\omega \lesssim 0.1$: $8.3\times10^{-7}$ at 683 steps,
//! $6.2\times10^{-7}$ at 5 464, $2.2\times10^{-8}$ at 10 927 (0.51 s, a third of DOP853's
//! time). This is below the truncation's own effect on $\bar p(t_p)$ from N = 32 to 64
//! ($2.5\times10^{-5}$ at $\lambda$ = 0.01); where it matters, `--integrator dop853` resolves
//! every mode. With losses (a dissipating channel or
//!   Stokes layers) the state has more than $(A, \dot A)$ and only the explicit method applies.

use crate::error::Event;
use crate::gauss_legendre::{GaussLegendre, SecondOrder, StiffnessBlock};
use crate::integrator::Dop853;
use crate::run;
use crate::small::system::ModalSystem;
use crate::Error;

/// Which integrator a run uses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// The cheaper of the two by the cost model of the module docs.
    #[default]
    Auto,
    /// DOP853.
    Explicit,
    /// 4-stage Gauss-Legendre collocation.
    Implicit,
}

impl Method {
    /// The name the CLI and the summaries use.
    pub fn name(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::Explicit => "dop853",
            Method::Implicit => "gauss-legendre-8",
        }
    }
}

/// Stages of the implicit method.
pub const STAGES: usize = 4;
/// $\kappa$ of the step $h = \kappa\,\mathrm{rtol}^{1/(2s)}/\sigma$.
pub const KAPPA: f64 = 0.25;

/// The implicit method's step for growth rate `sigma` at `rtol`.
pub fn implicit_step(sigma: f64, rtol: f64) -> f64 {
    KAPPA * rtol.powf(1.0 / (2 * STAGES) as f64) / sigma
}

/// DOP853's accepted steps per unit time over $\omega_{max}$ at rtol $10^{-12}$ (measured:
/// 1.14 at N = 32, $\lambda$ = 0.1; 1.20 at N = 64, $\lambda$ = 100).
const EXPLICIT_STEPS: f64 = 1.15;
/// Newton iterations per implicit step (measured: 5.6 to 5.9 for N = 32 to 256 with the block
/// Jacobians alone; 4.5 to 4.7 since the rank-one rest is in the iteration matrix). Kept at 6:
/// the choice, and so the runs that Auto makes from N ~ 24 up, stay where they were calibrated
/// and tested; at 4.6 the crossover would move to about N = 20, where either method takes a
/// few hundredths of a second.
const ITERATIONS: f64 = 6.0;

/// The largest eigenvalue of $T^{-1}(V - 4\pi^2C)$ over the blocks, by power iteration
/// (30 products per block; an estimate for the cost model only).
pub fn stiffest(blocks: &[StiffnessBlock]) -> f64 {
    let mut best = 0.0f64;
    for b in blocks {
        let m = b.indices.len();
        let mut x = vec![1.0; m];
        let mut y = vec![0.0; m];
        let mut lambda = 0.0;
        for _ in 0..30 {
            for (i, yi) in y.iter_mut().enumerate() {
                *yi = (0..m).map(|j| b.matrix[i * m + j] * x[j]).sum();
            }
            let norm = y.iter().map(|v| v * v).sum::<f64>().sqrt();
            if !(norm.is_finite() && norm > 0.0) {
                break;
            }
            lambda = norm / x.iter().map(|v| v * v).sum::<f64>().sqrt();
            x.iter_mut().zip(&y).for_each(|(x, y)| *x = y / norm);
        }
        best = best.max(lambda);
    }
    best
}

/// Resolve [`Method::Auto`] for a system whose stiffness blocks are `blocks`, growth rate
/// `sigma`, tolerance `rtol` (the cost model of the module docs).
pub fn choose(method: Method, blocks: &[StiffnessBlock], sigma: f64, rtol: f64) -> Method {
    if method != Method::Auto {
        return method;
    }
    let rhs: f64 = blocks
        .iter()
        .map(|b| 4.0 * (b.indices.len() as f64).powi(2))
        .sum();
    let solve: f64 = blocks
        .iter()
        .map(|b| 2.0 * (STAGES as f64 * b.indices.len() as f64).powi(2))
        .sum();
    let explicit = 12.0 * EXPLICIT_STEPS * stiffest(blocks).sqrt() * rhs;
    let implicit = ITERATIONS * (STAGES as f64 * rhs + solve) / implicit_step(sigma, rtol);
    if implicit < 0.5 * explicit {
        Method::Implicit
    } else {
        Method::Explicit
    }
}

/// What the dynamics' loop asks of an integrator.
pub(crate) enum Stepper {
    Explicit(Box<Dop853>),
    Implicit(Box<Implicit>),
}

/// The implicit method with its constant step.
pub(crate) struct Implicit {
    gl: GaussLegendre,
    h: f64,
}

impl SecondOrder for ModalSystem {
    fn acceleration(&mut self, q: &[f64], qdot: &[f64], out: &mut [f64]) {
        ModalSystem::acceleration(self, q, qdot, out);
    }
    fn stiffness(&mut self, q: &[f64], qdot: &[f64]) -> Vec<StiffnessBlock> {
        let f = self.fx(q, qdot);
        self.stiffness_at(f)
    }
    fn accelerations(&mut self, _n: usize, q: &[f64], qdot: &[f64], out: &mut [f64]) {
        ModalSystem::accelerations(self, q, qdot, out);
    }
    fn rank_one(&mut self, q: &[f64], qdot: &[f64]) -> Option<crate::gauss_legendre::RankOne> {
        Some(ModalSystem::rank_one(self, q, qdot))
    }
}

impl Stepper {
    /// Start `method` (resolved: not Auto) at state `y` of `model`.
    pub fn new(
        method: Method,
        model: &mut ModalSystem,
        y: &[f64],
        rtol: f64,
        atol: f64,
        max_steps: usize,
        sigma: f64,
    ) -> Result<Stepper, Error> {
        let n = model.sheet_modes();
        match method {
            Method::Implicit if y.len() == 2 * n => {
                let gl = GaussLegendre::new(model, STAGES, 0.0, &y[..n], &y[n..], 1e-3 * rtol)?;
                Ok(Stepper::Implicit(Box::new(Implicit {
                    gl,
                    h: implicit_step(sigma, rtol),
                })))
            }
            Method::Implicit => Err(Error::out_of_range(
                "integrator",
                f64::NAN,
                "dop853 (or auto) with losses: the implicit method integrates (A, A') only",
            )),
            _ => Ok(Stepper::Explicit(Box::new(Dop853::new(
                model, 0.0, y, rtol, atol, max_steps,
            )?))),
        }
    }

    /// The method.
    pub fn method(&self) -> Method {
        match self {
            Stepper::Explicit(_) => Method::Explicit,
            Stepper::Implicit(_) => Method::Implicit,
        }
    }

    /// Current time.
    pub fn x(&self) -> f64 {
        match self {
            Stepper::Explicit(s) => s.x(),
            Stepper::Implicit(s) => s.gl.t(),
        }
    }

    /// One accepted step, never beyond `x_limit`; at most `max_steps` in all.
    pub fn step(
        &mut self,
        model: &mut ModalSystem,
        x_limit: f64,
        max_steps: usize,
    ) -> Result<(), Error> {
        match self {
            Stepper::Explicit(s) => s.step(model, x_limit),
            Stepper::Implicit(s) => {
                if s.gl.steps >= max_steps {
                    return Err(Error::TooManySteps {
                        what: "Gauss-Legendre",
                        steps: max_steps,
                        t: s.gl.t(),
                    });
                }
                let left = x_limit - s.gl.t();
                let h = if left <= 1.01 * s.h { left } else { s.h };
                s.gl.step(model, h)
            }
        }
    }

    /// The current state.
    pub fn y(&self) -> Vec<f64> {
        match self {
            Stepper::Explicit(s) => s.y().to_vec(),
            Stepper::Implicit(s) => [s.gl.position(), s.gl.velocity()].concat(),
        }
    }

    /// Make the last step's dense output available ([`Stepper::dense`] needs it; DOP853
    /// evaluates its last three stages only for the steps that are asked).
    pub fn prepare_dense(&mut self, model: &mut ModalSystem) -> Result<(), Error> {
        match self {
            Stepper::Explicit(s) => s.prepare_dense(model),
            Stepper::Implicit(_) => Ok(()),
        }
    }

    /// The state at `t` in the last step from the dense output (after
    /// [`Stepper::prepare_dense`]).
    pub fn dense(&self, t: f64, out: &mut [f64]) {
        match self {
            Stepper::Explicit(s) => s.dense(t, out),
            Stepper::Implicit(s) => {
                let n = out.len() / 2;
                let (q, v) = out.split_at_mut(n);
                s.gl.dense(t, q, v);
            }
        }
    }

    /// The root of `g(model, state)` in the last step and the state there: Brent's method on
    /// the dense output; the implicit method then polishes the root by stepping exactly to it
    /// from the step's start (secant iterations on the step), so the event has the method's
    /// full order, not the interpolant's.
    pub fn event(
        &mut self,
        model: &mut ModalSystem,
        len: usize,
        g: impl Fn(&ModalSystem, &[f64]) -> f64,
    ) -> Result<(f64, Vec<f64>), Error> {
        let mut buf = vec![0.0; len];
        let (a, b) = match self {
            Stepper::Explicit(s) => (s.x_old(), s.x()),
            Stepper::Implicit(s) => (s.gl.t_before(), s.gl.t()),
        };
        self.prepare_dense(model)?;
        let t = run::locate(a, b, |t| {
            self.dense(t, &mut buf);
            g(model, &buf)
        })?;
        self.dense(t, &mut buf);
        let Stepper::Implicit(s) = self else {
            return Ok((t, buf));
        };
        // Secant iterations on the step from the last step's start: g(h) from exact steps.
        let mut at = |h: f64, model: &mut ModalSystem| -> Result<(f64, Vec<f64>), Error> {
            let trial = s.gl.trial_from_start(model, h)?;
            let y = [trial.q, trial.v].concat();
            Ok((g(model, &y), y))
        };
        let span = b - a;
        let mut h = (t - a).clamp(1e-3 * span, span);
        let (mut gh, mut y) = at(h, model)?;
        let mut h_prev = (h - 1e-6 * span).max(0.5 * h);
        let (mut g_prev, _) = at(h_prev, model)?;
        for _ in 0..10 {
            if gh == 0.0 || gh == g_prev {
                break;
            }
            let next = (h - gh * (h - h_prev) / (gh - g_prev)).clamp(1e-6 * span, span);
            if !next.is_finite() {
                break;
            }
            let done = (next - h).abs() <= 8.0 * f64::EPSILON * (a + h).abs();
            (h_prev, g_prev) = (h, gh);
            h = next;
            (gh, y) = at(h, model)?;
            if done {
                break;
            }
        }
        Ok((a + h, y))
    }

    /// Replace the current state (after a projection) and re-evaluate what depends on it.
    pub fn replace_state(&mut self, model: &mut ModalSystem, y: &[f64]) {
        match self {
            Stepper::Explicit(s) => s.replace_state(model, y),
            Stepper::Implicit(s) => {
                let n = y.len() / 2;
                s.gl.replace_state(model, &y[..n], &y[n..]);
            }
        }
    }

    /// Accepted steps and right-hand-side evaluations.
    pub fn counts(&self) -> (usize, usize) {
        match self {
            Stepper::Explicit(s) => (s.steps, s.evaluations),
            Stepper::Implicit(s) => (s.gl.steps, s.gl.evaluations),
        }
    }
}

/// The event functions of the loop, as functions of a state.
pub(crate) fn event_rate(event: Event, model: &ModalSystem, s: &[f64]) -> f64 {
    let n = model.sheet_modes();
    match event {
        Event::Peak => model.potential_rate(&s[..n], &s[n..2 * n]),
        Event::FirstMax => model.midpoint_rate(&s[n..2 * n]),
    }
}
