//! The state of the small-amplitude system (eq. eom-An): the modal matrices prepared per
//! parity block, the constraint force $F_x$ eliminated, the right-hand side of the first-order
//! system and of its second-order form, the energies, the projection onto the constraint, and
//! the extensions' states (the channel's flux and works, the Stokes layers' memory). The run
//! loop that drives it is [`crate::small::dynamics`]; its integrators [`crate::small::stepper`].

use crate::integrator::System;
use crate::run::Energies;
use crate::small::channel::{flux_weights, Channel};
use crate::small::damped::Losses;
use crate::small::fields;
use crate::small::matrices::{ModalMatrices, Parity};
use crate::small::stokes::Kernel;
use crate::{Error, Excess};
use fluttering_derive::Coefficients;
use nalgebra::DMatrix;

/// One parity block of $T^{-1}V$ and $T^{-1}C$ (row-major).
#[derive(Clone, Debug)]
struct Block {
    idx: Vec<usize>,
    tinv_v: Vec<f64>,
    tinv_c: Vec<f64>,
}

/// $u = T^{-1}VA$ and $w = T^{-1}CA$ of `S` states at once (stage-major in `a`, `u`, `w`, `n`
/// coordinates each), block by block: one pass over each block's matrices for all of them, the
/// states' coordinates gathered side by side when `S > 1` (one load per column; for one state
/// the gather would only cost an allocation a block: the 200 N = 2 runs 10 -> 13 ms), each
/// entry summed in column order, so that every state's products are bit for bit those of
/// `S = 1`.
fn block_products<const S: usize>(
    blocks: &[Block],
    n: usize,
    a: &[f64],
    u: &mut [f64],
    w: &mut [f64],
) {
    for b in blocks {
        let k = b.idx.len();
        let gathered: Vec<[f64; S]> = match S {
            1 => Vec::new(),
            _ => b
                .idx
                .iter()
                .map(|&j| std::array::from_fn(|t| a[t * n + j]))
                .collect(),
        };
        let column = |q: usize| -> [f64; S] {
            match S {
                1 => [a[b.idx[q]]; S],
                _ => gathered[q],
            }
        };
        for (r, &i) in b.idx.iter().enumerate() {
            let (mut ut, mut wt) = ([0.0; S], [0.0; S]);
            let (rv, rc) = (&b.tinv_v[r * k..(r + 1) * k], &b.tinv_c[r * k..(r + 1) * k]);
            for (q, (mv, mc)) in rv.iter().zip(rc).enumerate() {
                let xq = column(q);
                for t in 0..S {
                    ut[t] += mv * xq[t];
                    wt[t] += mc * xq[t];
                }
            }
            for t in 0..S {
                u[t * n + i] = ut[t];
                w[t * n + i] = wt[t];
            }
        }
    }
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
    channel: Channel,
    /// $w_0$ and $T^{-1}w_0$ (used only with a dissipating channel).
    flux: Vec<f64>,
    tinv_flux: Vec<f64>,
    /// Any dissipation (then $W_r, W_k, W_v$ are states).
    dissipates: bool,
    /// Stokes layers: $cD$, $T^{-1}cD$, the sum-of-exponentials kernel, the memory
    /// $\zeta = \sum_jw_jz_j$ of the state being evaluated and $T^{-1}cD\zeta$ (empty without).
    viscous: bool,
    cd: DMatrix<f64>,
    tinv_cd: DMatrix<f64>,
    kernel: Kernel,
    zeta: nalgebra::DVector<f64>,
    memory: nalgebra::DVector<f64>,
}

impl ModalSystem {
    /// Build from the modal matrices and the excess length.
    pub fn new(m: &ModalMatrices, delta: Excess) -> Result<ModalSystem, Error> {
        ModalSystem::with_channel(m, delta, Channel::none())
    }

    /// Build from the chamber's modal matrices (without the channel's inertance: it is added
    /// here), the excess length and a connecting channel.
    pub fn with_channel(
        chamber: &ModalMatrices,
        delta: Excess,
        channel: Channel,
    ) -> Result<ModalSystem, Error> {
        ModalSystem::with_losses(
            chamber,
            delta,
            Losses {
                channel,
                ..Losses::none()
            },
        )
    }

    /// Build with the losses of the extensions: the channel's inertance joins T; with Stokes
    /// layers the fast part of the half-derivative's kernel joins it too,
    /// $T_{eff} = T_\iota + c\,m_\infty D$ (method B7), and the slow part is carried by the
    /// states $z_j$, $\dot z_j = \ddot A - \beta_jz_j$.
    pub fn with_losses(
        chamber: &ModalMatrices,
        delta: Excess,
        losses: Losses,
    ) -> Result<ModalSystem, Error> {
        let channel = losses.channel;
        let energy = channel.matrices(chamber);
        let n = energy.truncation().sheet_modes();
        let viscous = !losses.viscous.is_none();
        let kernel = if viscous {
            Kernel::default()
        } else {
            Kernel {
                weights: Vec::new(),
                rates: Vec::new(),
                fast_mass: 0.0,
            }
        };
        let cd = if viscous {
            losses.viscous.slip_gram(chamber)?
                * losses.viscous.coefficient(chamber.chamber().lambda())
        } else {
            DMatrix::zeros(0, 0)
        };
        let m = &if viscous {
            energy.with_added_mass(&(&cd * kernel.fast_mass))
        } else {
            energy.clone()
        };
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
        let flux: Vec<f64> = flux_weights(m).iter().copied().collect();
        let chol = || {
            m.t()
                .clone()
                .cholesky()
                .ok_or(Error::NotPositiveDefinite { what: "dynamics" })
        };
        let tinv_flux = if channel.dissipates() {
            let x = chol()?.solve(&nalgebra::DVector::from_column_slice(&flux));
            x.iter().copied().collect()
        } else {
            vec![0.0; n]
        };
        let tinv_cd = if viscous {
            chol()?.solve(&cd)
        } else {
            DMatrix::zeros(0, 0)
        };
        Ok(ModalSystem {
            n,
            delta: delta.get(),
            ly: m.chamber().ly(),
            lambda: m.chamber().lambda(),
            v: m.v().iter().copied().collect(),
            c: m.c().iter().copied().collect(),
            t: energy.t().clone(),
            blocks,
            coefficients: Coefficients::new(m.truncation()),
            u: vec![0.0; n],
            w: vec![0.0; n],
            channel,
            flux,
            tinv_flux,
            dissipates: losses.dissipates(),
            viscous,
            cd,
            tinv_cd,
            zeta: nalgebra::DVector::zeros(if viscous { n } else { 0 }),
            memory: nalgebra::DVector::zeros(if viscous { n } else { 0 }),
            kernel,
        })
    }

    /// The length of the ODE state: $(A, \dot A)$; with any dissipation the works
    /// $(W_r, W_k, W_v)$; with Stokes layers the memory states $z_1..z_J$ ($J$ vectors of N).
    pub fn state_len(&self) -> usize {
        2 * self.n + if self.dissipates { 3 } else { 0 } + self.kernel.len() * self.n
    }

    /// Where the memory states start.
    fn memory_offset(&self) -> usize {
        2 * self.n + 3
    }

    /// $\ddot A$ of a full state (its Stokes-layer memory included).
    pub fn state_acceleration(&mut self, y: &[f64]) -> Vec<f64> {
        self.set_memory(y);
        let mut acc = vec![0.0; self.n];
        let (a, adot) = (y[..self.n].to_vec(), y[self.n..2 * self.n].to_vec());
        self.acceleration(&a, &adot, &mut acc);
        acc
    }

    /// $cD$ of the Stokes layers (0 x 0 without them).
    pub fn stokes_matrix(&self) -> &DMatrix<f64> {
        &self.cd
    }

    /// Take the Stokes-layer memory $\zeta = \sum_jw_jz_j$ (and $T^{-1}cD\zeta$) from a full
    /// state; [`ModalSystem::acceleration`] and the quantities derived from it then belong to
    /// that state (a no-op without Stokes layers).
    pub fn set_memory(&mut self, y: &[f64]) {
        if !self.viscous {
            return;
        }
        let (n, off) = (self.n, self.memory_offset());
        self.zeta.fill(0.0);
        let zeta = self.zeta.as_mut_slice();
        for (z, w) in y[off..].chunks_exact(n).zip(&self.kernel.weights) {
            for (o, zi) in zeta.iter_mut().zip(z) {
                *o += w * zi;
            }
        }
        self.memory.gemv(1.0, &self.tinv_cd, &self.zeta, 0.0);
    }

    /// The net flux through the sheet, $Q = w_0\cdot\dot A$.
    pub fn flux(&self, adot: &[f64]) -> f64 {
        self.flux.iter().zip(adot).map(|(w, q)| w * q).sum()
    }

    /// The channel.
    pub fn channel(&self) -> Channel {
        self.channel
    }

    /// The channel's force amplitude $g$ for a state (0 without dissipation).
    fn damping(&self, adot: &[f64]) -> f64 {
        if self.channel.dissipates() {
            self.channel.damping_amplitude(self.flux(adot))
        } else {
            0.0
        }
    }

    /// N.
    pub fn sheet_modes(&self) -> usize {
        self.n
    }

    /// $u = T^{-1}VA$ and $w = T^{-1}CA$ into the scratch vectors.
    fn products(&mut self, a: &[f64]) {
        block_products::<1>(&self.blocks, self.n, a, &mut self.u, &mut self.w);
    }

    /// [`ModalSystem::acceleration`] of the paper's model (no losses) for `s` states at once
    /// (stage-major in `a`, `adot`, `out`): the products $T^{-1}VA$, $T^{-1}CA$ of all of them
    /// in one pass over each matrix, each entry's sum in the same order as one state's, so
    /// every acceleration is bit for bit [`ModalSystem::acceleration`]'s. The implicit
    /// method's Newton iteration evaluates its four stages so (the products were a third of
    /// its time at N = 256, one matrix pass per stage).
    pub fn accelerations(&mut self, a: &[f64], adot: &[f64], out: &mut [f64]) {
        // Four states (the implicit method's stages) at once; otherwise one by one.
        const S: usize = 4;
        let n = self.n;
        let s = a.len() / n;
        if self.dissipates || s != S {
            for t in 0..s {
                let span = t * n..(t + 1) * n;
                self.acceleration(&a[span.clone()], &adot[span.clone()], &mut out[span]);
            }
            return;
        }
        let (mut u, mut w) = (vec![0.0; s * n], vec![0.0; s * n]);
        block_products::<S>(&self.blocks, n, a, &mut u, &mut w);
        for t in 0..s {
            let span = t * n..(t + 1) * n;
            let (ut, wt) = (&u[span.clone()], &w[span.clone()]);
            let f = self.fx_of(&a[span.clone()], &adot[span.clone()], ut, wt);
            for ((o, u), w) in out[span].iter_mut().zip(ut).zip(wt) {
                *o = -(u - f * w);
            }
        }
    }

    /// The lateral force $F_x$ of a state (from the twice-differentiated constraint).
    pub fn fx(&mut self, a: &[f64], adot: &[f64]) -> f64 {
        self.products(a);
        self.fx_from_products(a, adot)
    }

    fn fx_from_products(&self, a: &[f64], adot: &[f64]) -> f64 {
        self.fx_of(a, adot, &self.u, &self.w)
    }

    /// $F_x$ from the products $u = T^{-1}VA$, $w = T^{-1}CA$ of a state.
    fn fx_of(&self, a: &[f64], adot: &[f64], u: &[f64], w: &[f64]) -> f64 {
        let (mut num, mut den) = (0.0, 0.0);
        for i in 0..self.n {
            let ca = self.c[i] * a[i];
            num += ca * u[i] - self.c[i] * adot[i] * adot[i];
            den += ca * w[i];
        }
        if self.channel.dissipates() {
            let g = self.damping(adot);
            num += g
                * (0..self.n)
                    .map(|i| self.c[i] * a[i] * self.tinv_flux[i])
                    .sum::<f64>();
        }
        if self.viscous {
            num += (0..self.n)
                .map(|i| self.c[i] * a[i] * self.memory[i])
                .sum::<f64>();
        }
        num / den
    }

    /// $\ddot A = -T^{-1}[(V - F_x C)A + g w_0]$ into `out`; returns $F_x$.
    pub fn acceleration(&mut self, a: &[f64], adot: &[f64], out: &mut [f64]) -> f64 {
        self.products(a);
        let f = self.fx_from_products(a, adot);
        for ((o, u), w) in out.iter_mut().zip(&self.u).zip(&self.w) {
            *o = -(u - f * w);
        }
        if self.channel.dissipates() {
            let g = self.damping(adot);
            for (o, t) in out.iter_mut().zip(&self.tinv_flux) {
                *o -= g * t;
            }
        }
        if self.viscous {
            for (o, m) in out.iter_mut().zip(self.memory.iter()) {
                *o -= m;
            }
        }
        f
    }

    /// The parity blocks of $M = T^{-1}(V - fC)$, the stiffness of $\ddot A = -MA$ at
    /// $F_x = f$ (the implicit integrator's Jacobian, [`crate::gauss_legendre`]).
    pub fn stiffness_at(&self, f: f64) -> Vec<crate::gauss_legendre::StiffnessBlock> {
        self.blocks
            .iter()
            .map(|b| {
                let k = b.idx.len();
                // The same block as the pencil (K, T): K = V - fC diagonal, T the block of T.
                let pencil = crate::gauss_legendre::Pencil {
                    k: (0..k * k)
                        .map(|r| {
                            let (p, q) = (r / k, r % k);
                            if p == q {
                                self.v[b.idx[p]] - f * self.c[b.idx[p]]
                            } else {
                                0.0
                            }
                        })
                        .collect(),
                    t: (0..k * k)
                        .map(|r| self.t[(b.idx[r / k], b.idx[r % k])])
                        .collect(),
                };
                crate::gauss_legendre::StiffnessBlock {
                    indices: b.idx.clone(),
                    matrix: b
                        .tinv_v
                        .iter()
                        .zip(&b.tinv_c)
                        .map(|(v, c)| v - f * c)
                        .collect(),
                    pencil: Some(pencil),
                }
            })
            .collect()
    }

    /// The rank-one rest of the acceleration's Jacobians beyond [`ModalSystem::stiffness_at`]
    /// (the paper's model, without losses): $F_x = \mathrm{num}/\mathrm{den}$ with
    /// $\mathrm{num} = A^TCT^{-1}VA - \dot A^TC\dot A$, $\mathrm{den} = A^TCT^{-1}CA$, so
    /// $\ddot A = -T^{-1}(V - F_xC)A$ has $\partial\ddot A/\partial A = -M + w\,(\partial F_x/\partial A)^T$
    /// and $\partial\ddot A/\partial\dot A = w\,(\partial F_x/\partial\dot A)^T$, $w = T^{-1}CA$, with
    /// $\partial F_x/\partial A = (Cu + Vw - 2F_xCw)/\mathrm{den}$ ($u = T^{-1}VA$; $V$, $C$
    /// diagonal, $T$ symmetric) and $\partial F_x/\partial\dot A = -2C\dot A/\mathrm{den}$.
    pub(crate) fn rank_one(&mut self, a: &[f64], adot: &[f64]) -> crate::gauss_legendre::RankOne {
        self.products(a);
        let f = self.fx_from_products(a, adot);
        let den: f64 = (0..self.n).map(|i| self.c[i] * a[i] * self.w[i]).sum();
        crate::gauss_legendre::RankOne {
            w: self.w.clone(),
            dq: (0..self.n)
                .map(|i| {
                    (self.c[i] * self.u[i] + self.v[i] * self.w[i]
                        - 2.0 * f * self.c[i] * self.w[i])
                        / den
                })
                .collect(),
            dv: (0..self.n)
                .map(|i| -2.0 * self.c[i] * adot[i] / den)
                .collect(),
        }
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
    pub(crate) fn midpoint_rate(&self, adot: &[f64]) -> f64 {
        fields::sheet_height(adot, 0.5)
    }

    /// $\frac{d}{dt}E^p_{sh} = 2 V A\cdot\dot A$.
    pub(crate) fn potential_rate(&self, a: &[f64], adot: &[f64]) -> f64 {
        2.0 * (0..self.n).map(|i| self.v[i] * a[i] * adot[i]).sum::<f64>()
    }

    /// $\bar p_{ud}$ and $v_{du}$ of a state, from the fields; with a channel $\bar p_{ud}$
    /// includes its uniform jump $\Delta p_{ch}$ (eq. A.2).
    pub fn pressure_and_volume(&mut self, a: &[f64], adot: &[f64]) -> (f64, f64) {
        let mut acc = vec![0.0; self.n];
        self.acceleration(a, adot, &mut acc);
        let mut p =
            fields::mean_pressure_difference(&self.coefficients, self.ly, self.lambda, &acc);
        if !self.channel.is_none() {
            p += self.channel_pressure_drop(adot, &acc);
        }
        (p, fields::volume_difference(a))
    }

    /// $\Delta p_{ch} = (\iota/\lambda)\dot Q + rQ + kQ|Q|$ (eq. A.0) for the rates and
    /// accelerations of a state.
    pub fn channel_pressure_drop(&self, adot: &[f64], acc: &[f64]) -> f64 {
        self.channel
            .pressure_drop(self.lambda, self.flux(adot), self.flux(acc))
    }

    /// Put a state back on the constraint manifold (see the module docs).
    pub(crate) fn project(&mut self, y: &mut [f64]) {
        let (a, adot) = y[..2 * self.n].split_at_mut(self.n);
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
        let (a, adot) = (&y[..n], &y[n..2 * n]);
        dy[..n].copy_from_slice(adot);
        if !self.dissipates {
            // The paper's model: the loop of the original code, bit for bit.
            self.products(a);
            let f = self.fx_from_products(a, adot);
            for i in 0..n {
                dy[n + i] = -(self.u[i] - f * self.w[i]);
            }
            return;
        }
        self.set_memory(y);
        let (head, tail) = dy.split_at_mut(2 * n);
        let acc = &mut head[n..];
        self.acceleration(a, adot, acc);
        let q = self.flux(adot);
        let (wr, wk) = self.channel.dissipation(q);
        tail[0] = wr;
        tail[1] = wk;
        tail[2] = if self.viscous {
            // W_v' = (eps/lambda) A'^T D D^(1/2)[A'] = 2 A'^T (cD)(zeta + m_inf A'').
            let slip: Vec<f64> = self
                .zeta
                .iter()
                .zip(acc.iter())
                .map(|(z, a)| z + self.kernel.fast_mass * a)
                .collect();
            let total: f64 = adot
                .iter()
                .enumerate()
                .map(|(i, q)| q * (0..n).map(|k| self.cd[(i, k)] * slip[k]).sum::<f64>())
                .sum();
            2.0 * total
        } else {
            0.0
        };
        let off = 3;
        let memory = &y[2 * n + off..];
        for ((rate, z), beta) in tail[off..]
            .chunks_exact_mut(n)
            .zip(memory.chunks_exact(n))
            .zip(&self.kernel.rates)
        {
            for ((r, zi), a) in rate.iter_mut().zip(z).zip(acc.iter()) {
                *r = a - beta * zi;
            }
        }
    }
}
