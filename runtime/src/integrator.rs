//! DOP853: the explicit Runge-Kutta method of Dormand & Prince of order 8(5,3) with its
//! 7th-order dense output and Hairer's step-size control (Hairer, Norsett & Wanner, Solving
//! Ordinary Differential Equations I, sec. II.10, code `dop853.f`).
//!
//! Written here rather than taken from a crate because the dynamics need all of: the dense
//! interpolant of any step (to locate events exactly; its three extra stages are evaluated
//! only for the steps that ask, [`Dop853::prepare_dense`]: 13 right-hand sides a step, not 16),
//! a state that can be projected back onto the constraint manifold between steps, and no
//! allocation per step. `ode_solvers` 0.6 gives its
//! Dop853 neither a continuous output nor a step-by-step interface and allocates per stage;
//! `differential-equations` allocates with run-time-sized states. The tableau is in
//! `dop853_tableau.rs`; the tests check the order and compare against `ode_solvers`' Dop853
//! (its sparse output: in 0.6.2 its dense output at the final time returned a diverged value
//! on the pendulum test below, another reason not to build on it). Systems are autonomous, so
//! the stage nodes $c_i$ are not needed.
//!
//! ```
//! use fluttering_runtime::integrator::{Dop853, System};
//! struct Decay;
//! impl System for Decay {
//!     fn rhs(&mut self, y: &[f64], dy: &mut [f64]) { dy[0] = -y[0]; }
//! }
//! let mut s = Dop853::new(&mut Decay, 0.0, &[1.0], 1e-12, 1e-14, 10_000)?;
//! while s.x() < 1.0 { s.step(&mut Decay, 1.0)?; }
//! assert!((s.y()[0] - (-1f64).exp()).abs() < 1e-11);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::dop853_tableau::{A, B, BHH, D, E};
use crate::Error;

/// An autonomous system $y' = f(y)$.
pub trait System {
    /// Writes $f(y)$ into `dy`.
    fn rhs(&mut self, y: &[f64], dy: &mut [f64]);
}

/// Step-size control parameters (Hairer's defaults for DOP853).
const SAFE: f64 = 0.9;
const FAC_MIN: f64 = 0.333;
const FAC_MAX: f64 = 6.0;
const EXPO: f64 = 1.0 / 8.0;

/// The integrator state: current point, last step's dense output, counters.
#[derive(Clone, Debug)]
pub struct Dop853 {
    n: usize,
    rtol: f64,
    atol: f64,
    max_steps: usize,
    x: f64,
    x_old: f64,
    h: f64,
    h_old: f64,
    y: Vec<f64>,
    ynew: Vec<f64>,
    ytmp: Vec<f64>,
    /// Scratch for the stage combinations.
    acc: Vec<f64>,
    acc2: Vec<f64>,
    k: Vec<Vec<f64>>,
    cont: Vec<Vec<f64>>,
    /// The last step's dense output is computed (its stages 14-16 are evaluated only when
    /// asked for: most steps never are).
    dense_ready: bool,
    /// The state was replaced since the last step: its dense output is gone.
    dense_stale: bool,
    fac_old: f64,
    reject: bool,
    /// Accepted steps.
    pub steps: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

impl Dop853 {
    /// Start at `(x0, y0)` with relative and absolute tolerances; at most `max_steps` accepted
    /// steps in all (a bound against hangs).
    pub fn new(
        f: &mut impl System,
        x0: f64,
        y0: &[f64],
        rtol: f64,
        atol: f64,
        max_steps: usize,
    ) -> Result<Dop853, Error> {
        if !(rtol.is_finite() && rtol > 0.0 && atol.is_finite() && atol >= 0.0) {
            return Err(Error::out_of_range(
                "rtol",
                rtol,
                "finite and > 0 (atol >= 0)",
            ));
        }
        let n = y0.len();
        let mut s = Dop853 {
            n,
            rtol,
            atol,
            max_steps,
            x: x0,
            x_old: x0,
            h: 0.0,
            h_old: 0.0,
            y: y0.to_vec(),
            ynew: vec![0.0; n],
            ytmp: vec![0.0; n],
            acc: vec![0.0; n],
            acc2: vec![0.0; n],
            k: vec![vec![0.0; n]; 16],
            cont: vec![vec![0.0; n]; 8],
            dense_ready: true,
            dense_stale: false,
            fac_old: 1e-4,
            reject: false,
            steps: 0,
            rejected: 0,
            evaluations: 0,
        };
        f.rhs(&s.y, &mut s.k[0]);
        s.evaluations += 1;
        if s.k[0].iter().chain(s.y.iter()).any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                what: "DOP853",
                quantity: "initial state or derivative",
                t: None,
            });
        }
        s.h = s.initial_step(f);
        s.cont[0].copy_from_slice(&s.y);
        Ok(s)
    }

    fn scale(&self, a: f64, b: f64) -> f64 {
        self.atol + self.rtol * a.abs().max(b.abs())
    }

    /// Hairer's initial step guess (`hinit` of dop853.f, order 8).
    fn initial_step(&mut self, f: &mut impl System) -> f64 {
        let (mut dnf, mut dny) = (0.0, 0.0);
        for i in 0..self.n {
            let sk = self.atol + self.rtol * self.y[i].abs();
            dnf += (self.k[0][i] / sk).powi(2);
            dny += (self.y[i] / sk).powi(2);
        }
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            (dny / dnf).sqrt() * 0.01
        };
        for i in 0..self.n {
            self.ytmp[i] = self.y[i] + h * self.k[0][i];
        }
        let (k0, rest) = self.k.split_at_mut(1);
        f.rhs(&self.ytmp, &mut rest[0]);
        self.evaluations += 1;
        let mut der2 = 0.0;
        for i in 0..self.n {
            let sk = self.atol + self.rtol * self.y[i].abs();
            der2 += ((rest[0][i] - k0[0][i]) / sk).powi(2);
        }
        der2 = der2.sqrt() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            1e-6f64.max(h.abs() * 1e-3)
        } else {
            (0.01 / der12).powf(1.0 / 8.0)
        };
        h = (100.0 * h.abs()).min(h1);
        h
    }

    /// Current time.
    pub fn x(&self) -> f64 {
        self.x
    }

    /// Start of the last accepted step.
    pub fn x_old(&self) -> f64 {
        self.x_old
    }

    /// Current state.
    pub fn y(&self) -> &[f64] {
        &self.y
    }

    /// Stage `s` (0-based, `s >= 1`): $k_s = f(y + h\sum_j a_{s+1,j}k_j)$.
    fn stage(&mut self, f: &mut impl System, s: usize, h: f64) {
        combine(&mut self.acc, &self.k, A[s - 1]);
        for ((t, y), a) in self.ytmp.iter_mut().zip(&self.y).zip(&self.acc) {
            *t = y + h * a;
        }
        f.rhs(&self.ytmp, &mut self.k[s]);
    }

    /// Take one accepted step, never beyond `x_limit` (> current x).
    pub fn step(&mut self, f: &mut impl System, x_limit: f64) -> Result<(), Error> {
        let n = self.n;
        loop {
            if self.steps >= self.max_steps {
                return Err(Error::TooManySteps {
                    what: "DOP853",
                    steps: self.max_steps,
                    t: self.x,
                });
            }
            let mut h = self.h;
            if self.x + 1.01 * h >= x_limit {
                h = x_limit - self.x;
            }
            if h <= 0.0 || 0.1 * h.abs() <= f64::EPSILON * self.x.abs() {
                return Err(Error::StepSizeTooSmall {
                    what: "DOP853",
                    t: self.x,
                });
            }
            // Stages 2..=12.
            for s in 1..12 {
                self.stage(f, s, h);
            }
            self.evaluations += 11;
            // 8th-order solution and the two error estimates.
            let (mut err, mut err2) = (0.0, 0.0);
            combine(&mut self.acc, &self.k, &B);
            combine(&mut self.acc2, &self.k, &E);
            for i in 0..n {
                let (bsum, e5) = (self.acc[i], self.acc2[i]);
                let e3 =
                    bsum - BHH[0] * self.k[0][i] - BHH[1] * self.k[8][i] - BHH[2] * self.k[11][i];
                self.ynew[i] = self.y[i] + h * bsum;
                let sk = self.scale(self.y[i], self.ynew[i]);
                err += (e5 / sk).powi(2);
                err2 += (e3 / sk).powi(2);
            }
            let mut deno = err + 0.01 * err2;
            if deno <= 0.0 {
                deno = 1.0;
            }
            // err/sqrt(n deno) <= sqrt(err/n) (deno >= err): no overflow, unlike dop853.f's
            // err*sqrt(1/(n deno)), where 1/(n deno) overflows when deno is subnormal (the
            // state's derivatives far below atol, as at lambda ~ 1e-200): every step was rejected.
            let err = h.abs() * err / (n as f64 * deno).sqrt();
            if !err.is_finite() {
                self.h = h * FAC_MIN;
                self.reject = true;
                self.rejected += 1;
                continue;
            }
            let fac11 = err.powf(EXPO);
            let fac = (1.0 / FAC_MAX).max((1.0 / FAC_MIN).min(fac11 / SAFE));
            let mut h_new = h / fac;
            if err <= 1.0 {
                self.fac_old = err.max(1e-4);
                if self.reject {
                    h_new = h_new.min(h);
                }
                self.reject = false;
                // Stage 13 = f(y_new) (first stage of the next step), then the dense output.
                f.rhs(&self.ynew, &mut self.k[12]);
                self.evaluations += 1;
                for i in 0..n {
                    let ydiff = self.ynew[i] - self.y[i];
                    let bspl = h * self.k[0][i] - ydiff;
                    self.cont[0][i] = self.y[i];
                    self.cont[1][i] = ydiff;
                    self.cont[2][i] = bspl;
                    self.cont[3][i] = ydiff - h * self.k[12][i] - bspl;
                }
                // Stages 14, 15, 16 of the dense output wait for `prepare_dense`; until then
                // the interpolant is the cubic Hermite part alone (never a previous step's).
                for c in &mut self.cont[4..] {
                    c.fill(0.0);
                }
                self.dense_ready = false;
                self.dense_stale = false;
                self.k.swap(0, 12);
                std::mem::swap(&mut self.y, &mut self.ynew);
                self.x_old = self.x;
                self.x += h;
                self.h_old = h;
                self.h = h_new;
                self.steps += 1;
                return Ok(());
            }
            self.h = h / (1.0 / FAC_MIN).min(fac11 / SAFE);
            self.reject = true;
            self.rejected += 1;
        }
    }

    /// Evaluate the last step's dense output (its stages 14, 15, 16: three right-hand sides)
    /// unless done; [`Dop853::dense`] needs it. The step's stages are kept until the next
    /// step or [`Dop853::replace_state`], after which its dense output is gone (an error).
    pub fn prepare_dense(&mut self, f: &mut impl System) -> Result<(), Error> {
        if self.dense_ready {
            return Ok(());
        }
        if self.dense_stale {
            return Err(Error::Misuse {
                what: "DOP853",
                rule: "the dense output of a step is asked for after its state was replaced",
            });
        }
        // Back to the step's own stages (k_1 = f(y_start), k_13 = f(y_end)) and start.
        self.k.swap(0, 12);
        std::mem::swap(&mut self.y, &mut self.ynew);
        let h = self.h_old;
        for s in 13..16 {
            self.stage(f, s, h);
        }
        self.evaluations += 3;
        for (r, d) in D.iter().enumerate() {
            combine(&mut self.acc, &self.k, d);
            for (c, a) in self.cont[4 + r].iter_mut().zip(&self.acc) {
                *c = h * a;
            }
        }
        self.k.swap(0, 12);
        std::mem::swap(&mut self.y, &mut self.ynew);
        self.dense_ready = true;
        Ok(())
    }

    /// The dense output of the last step at `x` in `[x_old, x]`: order 7 after
    /// [`Dop853::prepare_dense`], the cubic Hermite interpolant of the step's ends before it.
    pub fn dense(&self, x: f64, out: &mut [f64]) {
        let s = if self.h_old == 0.0 {
            0.0
        } else {
            (x - self.x_old) / self.h_old
        };
        let s1 = 1.0 - s;
        let c = &self.cont;
        for (i, o) in out.iter_mut().enumerate().take(self.n) {
            let conpar = c[4][i] + s * (c[5][i] + s1 * (c[6][i] + s * c[7][i]));
            *o = c[0][i] + s * (c[1][i] + s1 * (c[2][i] + s * (c[3][i] + s1 * conpar)));
        }
    }

    /// Replace the current state (after a projection) and re-evaluate the first stage (the
    /// last step's dense output is then gone unless it was prepared).
    pub fn replace_state(&mut self, f: &mut impl System, y: &[f64]) {
        self.dense_stale = !self.dense_ready;
        self.y.copy_from_slice(y);
        f.rhs(&self.y, &mut self.k[0]);
        self.evaluations += 1;
    }
}

/// `out[i] = sum_j coef[j] k[j][i]`, summed in j order from 0.0 for every i (the order of
/// dop853.f's loops, so bit for bit the same), one stage vector at a time: the j-inner loop
/// over i read the stages with a stride and did not vectorize (it was 60% of a run with the
/// 760 states of the Stokes layers' memory). The tableau's zero coefficients are skipped (a
/// fifth of them): adding $0\cdot k$ leaves every finite sum as it was (verify's numbers are
/// unchanged to the bit), and a viscous run takes 0.30 s instead of 0.35.
fn combine(out: &mut [f64], k: &[Vec<f64>], coef: &[f64]) {
    out.fill(0.0);
    for (kj, c) in k.iter().zip(coef) {
        if *c == 0.0 {
            continue;
        }
        for (o, v) in out.iter_mut().zip(kj) {
            *o += c * v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Oscillator;
    impl System for Oscillator {
        fn rhs(&mut self, y: &[f64], dy: &mut [f64]) {
            dy[0] = y[1];
            dy[1] = -y[0];
        }
    }

    fn run(rtol: f64, until: f64) -> (Dop853, f64) {
        let mut f = Oscillator;
        let mut s = Dop853::new(&mut f, 0.0, &[1.0, 0.0], rtol, rtol * 1e-3, 1_000_000).unwrap();
        let mut worst_dense = 0.0f64;
        let mut buf = [0.0; 2];
        while s.x() < until {
            s.step(&mut f, until).unwrap();
            let xm = 0.5 * (s.x_old() + s.x());
            // Unprepared, the interpolant still holds the step's ends (its cubic part).
            s.dense(s.x(), &mut buf);
            assert!(
                (buf[0] - s.y()[0]).abs() <= 1e-14,
                "{} vs {}",
                buf[0],
                s.y()[0]
            );
            s.prepare_dense(&mut f).unwrap();
            s.dense(xm, &mut buf);
            worst_dense = worst_dense.max((buf[0] - xm.cos()).abs());
        }
        (s, worst_dense)
    }

    #[test]
    fn accuracy_follows_the_tolerance() {
        for rtol in [1e-6, 1e-9, 1e-12] {
            let (s, dense) = run(rtol, 20.0);
            let err = (s.y()[0] - 20f64.cos())
                .abs()
                .max((s.y()[1] + 20f64.sin()).abs());
            assert!(err < 200.0 * rtol, "rtol {rtol}: error {err:e}");
            assert!(dense < 500.0 * rtol, "rtol {rtol}: dense error {dense:e}");
            assert_eq!(s.x(), 20.0);
        }
    }

    #[test]
    fn eighth_order_with_fixed_steps_ratio() {
        // Steps scale like rtol^(-1/8): 1000x tighter tolerance needs about 1000^(1/8) = 2.4x steps.
        let (a, _) = run(1e-6, 50.0);
        let (b, _) = run(1e-9, 50.0);
        let ratio = b.steps as f64 / a.steps as f64;
        assert!((1.8..3.2).contains(&ratio), "ratio {ratio}");
    }

    #[test]
    fn agrees_with_ode_solvers_dop853() {
        use ode_solvers::{Dop853 as Reference, System as RefSystem, Vector2};
        struct Pendulum;
        impl RefSystem<f64, Vector2<f64>> for Pendulum {
            fn system(&self, _x: f64, y: &Vector2<f64>, dy: &mut Vector2<f64>) {
                dy[0] = y[1];
                dy[1] = -y[0].sin();
            }
        }
        impl System for Pendulum {
            fn rhs(&mut self, y: &[f64], dy: &mut [f64]) {
                dy[0] = y[1];
                dy[1] = -y[0].sin();
            }
        }
        let mut r = Reference::new(
            Pendulum,
            0.0,
            10.0,
            10.0,
            Vector2::new(2.5, 0.0),
            1e-12,
            1e-14,
        );
        r.set_output(ode_solvers::OutputType::Sparse);
        r.integrate().unwrap();
        let reference = r.y_out().last().unwrap();
        let mut f = Pendulum;
        let mut s = Dop853::new(&mut f, 0.0, &[2.5, 0.0], 1e-12, 1e-14, 100_000).unwrap();
        while s.x() < 10.0 {
            s.step(&mut f, 10.0).unwrap();
        }
        assert!((s.y()[0] - reference[0]).abs() < 1e-10);
        assert!((s.y()[1] - reference[1]).abs() < 1e-10);
    }
}
