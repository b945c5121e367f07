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
//! After every accepted step the state is projected back onto the constraint manifold
//! ($A \to A\sqrt{\Delta/CA\cdot A}$, then $\dot A$ projected in the $T$-metric onto
//! $(CA)^T\dot A = 0$); the drifts reported are measured before each projection.
//!
//! Events, located on the 7th-order dense output by Brent's method:
//! * $t_p$: the first local minimum of $E^p_{sh} = V A\cdot A$ after $E^p_{sh}$ has fallen below
//!   $(E(0) + \pi^2\Delta)/2$ (so round-off wiggles at the start never count);
//! * the first maximum of $y(1/2, t)$ with $y(1/2, t) > y(1/2, 0)$.
//!
//! ```
//! use fluttering_runtime::dynamics::{simulate, Options};
//! use fluttering_runtime::matrices::ModalMatrices;
//! use fluttering_runtime::{Chamber, Excess, InitialVolume, Truncation};
//! let m = ModalMatrices::new(Truncation::new(2)?, Chamber::new(100.0, 2.0)?);
//! let v0 = InitialVolume::from_ratio(Excess::new(0.01)?, 0.01)?;
//! let (summary, _) = simulate(&m, v0, Options::default())?;
//! assert!(summary.sigma_t_peak.unwrap() > 5.0 && summary.energy_drift < 1e-10);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::error::Event;
use crate::integrator::{Dop853, System};
use crate::run::{self, stop_time, EventDetector, Rates};
pub use crate::run::{Energies, Options, Sample, Summary, Until};
use crate::small::matrices::{ModalMatrices, Parity};
use crate::small::statics::StaticState;
use crate::small::{fields, stability};
use crate::{Error, Excess, InitialVolume};
use fluttering_derive::Coefficients;
use nalgebra::DMatrix;

/// One parity block of $T^{-1}V$ and $T^{-1}C$ (row-major).
#[derive(Clone, Debug)]
struct Block {
    idx: Vec<usize>,
    tinv_v: Vec<f64>,
    tinv_c: Vec<f64>,
}

/// The ODE of eq. eom-An with $F_x$ eliminated, and the quantities derived from a state.
#[derive(Clone, Debug)]
pub struct ModalSystem {
    n: usize,
    delta: f64,
    ly: f64,
    lambda: f64,
    v: Vec<f64>,
    c: Vec<f64>,
    t: DMatrix<f64>,
    blocks: Vec<Block>,
    coefficients: Coefficients,
    u: Vec<f64>,
    w: Vec<f64>,
}

impl ModalSystem {
    /// Build from the modal matrices and the excess length.
    pub fn new(m: &ModalMatrices, delta: Excess) -> Result<ModalSystem, Error> {
        let n = m.truncation().sheet_modes();
        let mut blocks = Vec::new();
        for parity in [Parity::Odd, Parity::Even] {
            let idx: Vec<usize> = parity.indices(n).collect();
            if idx.is_empty() {
                continue;
            }
            let tb = m.t().select_rows(&idx).select_columns(&idx);
            let chol = tb
                .cholesky()
                .ok_or(Error::NotPositiveDefinite { what: "dynamics" })?;
            let k = idx.len();
            let vb = DMatrix::from_fn(k, k, |i, j| if i == j { m.v()[idx[i]] } else { 0.0 });
            let cb = DMatrix::from_fn(k, k, |i, j| if i == j { m.c()[idx[i]] } else { 0.0 });
            let tv = chol.solve(&vb);
            let tc = chol.solve(&cb);
            let row_major = |x: &DMatrix<f64>| {
                (0..k)
                    .flat_map(|i| (0..k).map(move |j| (i, j)))
                    .map(|(i, j)| x[(i, j)])
                    .collect()
            };
            blocks.push(Block {
                tinv_v: row_major(&tv),
                tinv_c: row_major(&tc),
                idx,
            });
        }
        Ok(ModalSystem {
            n,
            delta: delta.get(),
            ly: m.chamber().ly(),
            lambda: m.chamber().lambda(),
            v: m.v().iter().copied().collect(),
            c: m.c().iter().copied().collect(),
            t: m.t().clone(),
            blocks,
            coefficients: Coefficients::new(m.truncation()),
            u: vec![0.0; n],
            w: vec![0.0; n],
        })
    }

    /// N.
    pub fn sheet_modes(&self) -> usize {
        self.n
    }

    /// $u = T^{-1}VA$ and $w = T^{-1}CA$ into the scratch vectors.
    fn products(&mut self, a: &[f64]) {
        for b in &self.blocks {
            let k = b.idx.len();
            for (r, &i) in b.idx.iter().enumerate() {
                let (mut u, mut w) = (0.0, 0.0);
                for (s, &j) in b.idx.iter().enumerate() {
                    u += b.tinv_v[r * k + s] * a[j];
                    w += b.tinv_c[r * k + s] * a[j];
                }
                self.u[i] = u;
                self.w[i] = w;
            }
        }
    }

    /// The lateral force $F_x$ of a state (from the twice-differentiated constraint).
    pub fn fx(&mut self, a: &[f64], adot: &[f64]) -> f64 {
        self.products(a);
        self.fx_from_products(a, adot)
    }

    fn fx_from_products(&self, a: &[f64], adot: &[f64]) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..self.n {
            let ca = self.c[i] * a[i];
            num += ca * self.u[i] - self.c[i] * adot[i] * adot[i];
            den += ca * self.w[i];
        }
        num / den
    }

    /// $\ddot A = -T^{-1}(V - F_x C)A$.
    pub fn acceleration(&mut self, a: &[f64], adot: &[f64], out: &mut [f64]) -> f64 {
        self.products(a);
        let f = self.fx_from_products(a, adot);
        for ((o, u), w) in out.iter_mut().zip(&self.u).zip(&self.w) {
            *o = -(u - f * w);
        }
        f
    }

    /// $C A\cdot A$.
    pub fn constraint(&self, a: &[f64]) -> f64 {
        (0..self.n).map(|i| self.c[i] * a[i] * a[i]).sum()
    }

    /// The energies of a state (sec. elasto-hydrodynamic-energetic-interplay).
    pub fn energies(&self, a: &[f64], adot: &[f64]) -> Energies {
        let sheet_kinetic = 0.25 * adot.iter().map(|x| x * x).sum::<f64>();
        let sheet_potential: f64 = (0..self.n).map(|i| self.v[i] * a[i] * a[i]).sum();
        let mut tqq = 0.0;
        for i in 0..self.n {
            for k in 0..self.n {
                tqq += adot[i] * self.t[(i, k)] * adot[k];
            }
        }
        Energies {
            sheet_kinetic,
            sheet_potential,
            fluid: tqq - sheet_kinetic,
            total: tqq + sheet_potential,
        }
    }

    /// $y(1/2, t) = \sum_n A_n\sin(n\pi/2)$.
    pub fn midpoint(&self, a: &[f64]) -> f64 {
        fields::sheet_height(a, 0.5)
    }

    /// $\frac{d}{dt}y(1/2, t)$.
    fn midpoint_rate(&self, adot: &[f64]) -> f64 {
        fields::sheet_height(adot, 0.5)
    }

    /// $\frac{d}{dt}E^p_{sh} = 2 V A\cdot\dot A$.
    fn potential_rate(&self, a: &[f64], adot: &[f64]) -> f64 {
        2.0 * (0..self.n).map(|i| self.v[i] * a[i] * adot[i]).sum::<f64>()
    }

    /// $\bar p_{ud}$ and $v_{du}$ of a state, from the fields.
    pub fn pressure_and_volume(&mut self, a: &[f64], adot: &[f64]) -> (f64, f64) {
        let mut acc = vec![0.0; self.n];
        self.acceleration(a, adot, &mut acc);
        let p = fields::mean_pressure_difference(&self.coefficients, self.ly, self.lambda, &acc);
        (p, fields::volume_difference(a))
    }

    /// Put a state back on the constraint manifold (see the module docs).
    fn project(&mut self, y: &mut [f64]) {
        let (a, adot) = y.split_at_mut(self.n);
        let s = (self.delta / self.constraint(a)).sqrt();
        a.iter_mut().for_each(|x| *x *= s);
        self.products(a);
        let (mut cq, mut cw) = (0.0, 0.0);
        for i in 0..self.n {
            let ca = self.c[i] * a[i];
            cq += ca * adot[i];
            cw += ca * self.w[i];
        }
        let k = cq / cw;
        for (q, w) in adot.iter_mut().zip(&self.w) {
            *q -= k * w;
        }
    }
}

impl System for ModalSystem {
    fn rhs(&mut self, y: &[f64], dy: &mut [f64]) {
        let n = self.n;
        let (a, adot) = y.split_at(n);
        dy[..n].copy_from_slice(adot);
        self.products(a);
        let f = self.fx_from_products(a, adot);
        for i in 0..n {
            dy[n + i] = -(self.u[i] - f * self.w[i]);
        }
    }
}

/// Locate the root of `g(state)` in the last step by Brent's method on the dense output.
fn locate_in_step(solver: &Dop853, n2: usize, g: impl Fn(&[f64]) -> f64) -> Result<f64, Error> {
    let mut buf = vec![0.0; n2];
    run::locate(solver.x_old(), solver.x(), |t| {
        solver.dense(t, &mut buf);
        g(&buf)
    })
}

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
    let delta = v0.delta();
    let mut model = ModalSystem::new(m, delta)?;
    let n = model.sheet_modes();
    let sigma = stability::growth_rate(m)?;
    let t_end = stop_time(options.until, v0, sigma)?;
    let a0 = StaticState::solve(v0)?.amplitudes(m.truncation())?;
    let mut y = vec![0.0; 2 * n];
    y[..n].copy_from_slice(&a0);
    let e0 = model.energies(&y[..n], &y[n..]).total;
    let detector = EventDetector::new(e0, model.midpoint(&y[..n]), delta.get());
    let atol = options.atol_scale * delta.get().sqrt();
    let mut solver = Dop853::new(&mut model, 0.0, &y, options.rtol, atol, options.max_steps)?;

    let mut samples = Vec::new();
    let record = |model: &mut ModalSystem, t: f64, y: &[f64], out: &mut Vec<Sample>| {
        let (a, da) = y.split_at(n);
        let fx = model.fx(a, da);
        let (p_bar, v_du) = model.pressure_and_volume(a, da);
        out.push(Sample {
            t,
            a: a.to_vec(),
            da: da.to_vec(),
            fx,
            energies: model.energies(a, da),
            p_bar,
            v_du,
            y_mid: model.midpoint(a),
        });
    };
    if options.record {
        record(&mut model, 0.0, &y, &mut samples);
    }
    let rates = |model: &ModalSystem, s: &[f64]| Rates {
        potential: model.potential_rate(&s[..n], &s[n..]),
        midpoint: model.midpoint_rate(&s[n..]),
    };
    let mut summary = Summary::new(sigma);
    if let Some(dt) = options.sample_dt {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::out_of_range(
                "sample_dt",
                dt,
                "a finite time step > 0",
            ));
        }
    }
    let mut next_sample: u64 = 1;
    let mut start = y.clone();
    let mut buf = vec![0.0; 2 * n];
    let mut done = false;
    while !done {
        if solver.x() >= t_end {
            match options.until.awaited(&summary) {
                None => break,
                Some(event) => return Err(Error::NeverPeaks { event, t_end }),
            }
        }
        solver.step(&mut model, t_end)?;
        progress(solver.x(), t_end);
        let end = solver.y().to_vec();
        // Drifts, before projection.
        let e = model.energies(&end[..n], &end[n..]).total;
        summary.energy_drift = summary.energy_drift.max(((e - e0) / e0).abs());
        let cd = ((model.constraint(&end[..n]) - delta.get()) / delta.get()).abs();
        summary.constraint_drift = summary.constraint_drift.max(cd);

        let mut events: Vec<(f64, Event)> = Vec::new();
        for event in detector.bracketed(&summary, rates(&model, &start), rates(&model, &end)) {
            let t = locate_in_step(&solver, 2 * n, |s| match event {
                Event::Peak => model.potential_rate(&s[..n], &s[n..]),
                Event::FirstMax => model.midpoint_rate(&s[n..]),
            })?;
            solver.dense(t, &mut buf);
            let potential = model.energies(&buf[..n], &buf[n..]).sheet_potential;
            if detector.counts(event, potential, model.midpoint(&buf[..n])) {
                events.push((t, event));
            }
        }
        run::in_time_order(&mut events, |e| *e);
        // Dense samples at k sample_dt up to `upto` (inclusive), from the step's interpolant.
        let mut flush = |model: &mut ModalSystem, upto: f64, samples: &mut Vec<Sample>| {
            let Some(dt) = options.sample_dt.filter(|_| options.record) else {
                return;
            };
            if (next_sample as f64) * dt <= upto {
                // Allocated only in the steps that hold a sample.
                let mut b = vec![0.0; 2 * n];
                while (next_sample as f64) * dt <= upto {
                    let t = next_sample as f64 * dt;
                    solver.dense(t, &mut b);
                    record(model, t, &b, samples);
                    next_sample += 1;
                }
            }
        };
        for (t, event) in events {
            flush(&mut model, t * (1.0 - 4.0 * f64::EPSILON), &mut samples);
            solver.dense(t, &mut buf);
            let (a, da) = buf.split_at(n);
            match event {
                Event::Peak => {
                    let en = model.energies(a, da);
                    let (p, _) = model.pressure_and_volume(a, da);
                    summary.record_peak(t, en, p);
                }
                Event::FirstMax => summary.record_max(t, model.midpoint(a)),
            }
            if options.record {
                let state = buf.clone();
                record(&mut model, t, &state, &mut samples);
            }
            if options.until.stops_at(&summary, event) {
                summary.t_end = t;
                done = true;
                break;
            }
        }
        if done {
            break;
        }
        flush(&mut model, solver.x(), &mut samples);
        let mut projected = end;
        model.project(&mut projected);
        solver.replace_state(&mut model, &projected);
        if options.record && options.sample_dt.is_none() {
            record(&mut model, solver.x(), &projected, &mut samples);
        }
        start = projected;
        summary.t_end = solver.x();
    }
    summary.steps = solver.steps;
    summary.evaluations = solver.evaluations;
    Ok((summary, samples))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Chamber, Truncation};
    use std::f64::consts::PI;

    fn run(n: usize, lambda: f64, ratio: f64, options: Options) -> (Summary, Vec<Sample>) {
        let m = ModalMatrices::new(
            Truncation::new(n).unwrap(),
            Chamber::new(lambda, 2.0).unwrap(),
        );
        let d = Excess::new(0.01).unwrap();
        simulate(&m, InitialVolume::from_ratio(d, ratio).unwrap(), options).unwrap()
    }

    #[test]
    fn peaks_conserve_energy_and_constraint() {
        for (n, lambda) in [(2, 100.0), (2, 0.1), (3, 0.1), (8, 1.0)] {
            let (s, _) = run(n, lambda, 0.01, Options::default());
            let tp = s.t_peak.unwrap();
            assert!(tp > 0.0);
            assert!(
                s.energy_drift < 1e-10,
                "N={n} lambda={lambda}: energy drift {:e}",
                s.energy_drift
            );
            assert!(
                s.constraint_drift < 1e-12,
                "constraint drift {:e}",
                s.constraint_drift
            );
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
}
