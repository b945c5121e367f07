//! The fully nonlinear dynamics at finite Δ (the paper's eqs. continuity-benoulli to bc-sheet,
//! energy eq. energy-tot) by the Lagrangian route of ../shared/NONLINEAR-METHOD.md.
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

use super::chebyshev::Grid;
use super::fluid::{KernelGradients, Panels};
use super::inertia::{InertiaScale, Pencil};
use super::sheet::inside_the_chamber;
use super::statics::Elastica;
use crate::error::Event;
use crate::linalg::tangent_basis;
use crate::run::{self, stop_time, Energies, EventDetector, Rates, Sample, Summary};
pub use crate::run::{Options, Until};
use crate::{Chamber, Error, Excess, InitialVolume};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Grading order of the fluid panels (FINITE-METHOD §3).
const GRADING: f64 = 6.0;

pub use super::resolution::Resolution;

/// The shape quantities of one $q$ on the grid.
struct Geometry {
    q: DVector<f64>,
    cos: DVector<f64>,
    sin: DVector<f64>,
    x: DVector<f64>,
    y: DVector<f64>,
    /// $\mathbf J_k$ components, one column per mode.
    jx: DMatrix<f64>,
    jy: DMatrix<f64>,
    /// $\eta_k = \mathbf n\cdot\mathbf J_k$.
    eta: DMatrix<f64>,
}

/// The fluid's part of the equations on one state.
#[derive(Clone, Debug)]
pub struct FluidTerms {
    /// $M_f$ as assembled (symmetric to round-off by reciprocity).
    pub mass: DMatrix<f64>,
    /// $\dot M_f\dot q$.
    pub mass_rate: DVector<f64>,
    /// $\partial_q(\dot q^TM_f\dot q)$.
    pub energy_gradient: DVector<f64>,
    /// $Q_k(1) = \int\eta_k$, so $Q(1) = Q_k(1)\dot q_k$.
    flux: DVector<f64>,
    /// $\dot q_k\,\partial_t Q_k(1)$ at fixed $\ddot q$: $dQ(1)/dt = Q_k(1)\ddot q_k$ + this.
    flux_rate: f64,
    /// For the pressure jump at the nodes, $p_u - p_d = -(\dot\mu + \gamma(\bar v_t - \dot{\mathbf x}\cdot\mathbf t))/\lambda$
    /// with $\dot\mu = \mu_k\ddot q_k$ + `mu_rate`: the jumps $\mu_k$ per mode (columns), the
    /// rate of $\mu$ at fixed $\ddot q$, and $\gamma(\bar v_t - \dot{\mathbf x}\cdot\mathbf t)$.
    mu: DMatrix<f64>,
    mu_rate: DVector<f64>,
    slip: DVector<f64>,
}

/// Everything derived from one state $(q, \dot q)$.
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// $\ddot q$.
    pub qdd: DVector<f64>,
    /// The multipliers $\Lambda$ of the end conditions $x(1) = L_x$, $y(1) = 0$: $\Lambda_1$ is the
    /// compressive end load at the wall $x = L_x$ (the $F_x$ of the statics, constant along a
    /// static sheet).
    pub multipliers: [f64; 2],
    /// The energies.
    pub energies: Energies,
    /// $\bar p_{ud} = (L_y/\lambda)\,dQ(1)/dt$.
    pub p_bar: f64,
    /// $v_{du} = 2\int y\cos\theta\,ds$.
    pub v_du: f64,
    /// $y(s = 1/2)$.
    pub y_mid: f64,
    /// $|g|$ (before any projection).
    pub constraint: f64,
    /// The pointwise pressure jump $p_u - p_d$ at the fluid nodes ([`Model::nodes`]) by the
    /// Bernoulli route, $-(\dot\mu + \gamma(\bar v_t - \dot{\mathbf x}\cdot\mathbf t))/\lambda$.
    pub pressure_jump: DVector<f64>,
}

/// The discretized nonlinear model at one $(\Delta, \lambda, L_y)$ and resolution: everything
/// that does not depend on the state.
#[derive(Clone, Debug)]
pub struct Model {
    delta: f64,
    lx: f64,
    ly: f64,
    lambda: f64,
    nb: usize,
    grid: Grid,
    w: DVector<f64>,
    /// The last row of the cumulative integral: $\int_0^1$ as the constraints see it.
    end: DVector<f64>,
    phi: DMatrix<f64>,
    k: DVector<f64>,
    /// Grid values to fluid nodes, and grid values to their integrals $\int_0^{s_j}$ at the nodes.
    to_nodes: DMatrix<f64>,
    int_nodes: DMatrix<f64>,
    /// $\phi_k$ and $\phi_k'$ at the fluid nodes (angle and curvature there).
    phi_nodes: DMatrix<f64>,
    dphi_nodes: DMatrix<f64>,
    /// Grid values to the value at $s = 1/2$.
    mid: DVector<f64>,
    panels: Panels,
    wf: DVector<f64>,
}

fn numerical(why: impl Into<String>) -> Error {
    Error::Numerical {
        what: "nonlinear dynamics",
        why: why.into(),
    }
}

/// $\mathrm{diag}(v)\,M$.
fn scale_rows(v: &DVector<f64>, m: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, k| v[i] * m[(i, k)])
}

impl Model {
    /// Assemble for excess length `delta` in `chamber` at resolution `res`.
    pub fn new(delta: Excess, chamber: Chamber, res: Resolution) -> Result<Model, Error> {
        let res = res.check_dynamics()?;
        let (d, ly, lambda) = (delta.get(), chamber.ly(), chamber.lambda());
        let lx = 1.0 - d;
        let grid = Grid::new(res.grid);
        let nb = res.modes;
        let phi = DMatrix::from_fn(grid.len(), nb, |i, k| (k as f64 * PI * grid.s[i]).cos());
        let k = DVector::from_fn(nb, |j, _| (j as f64 * PI).powi(2) / 2.0);
        let panels = Panels::new(lx, ly, res.panels, GRADING);
        let to_nodes = grid.interpolation_matrix(&panels.s);
        let int_nodes = &to_nodes * &grid.int;
        let phi_nodes =
            DMatrix::from_fn(panels.len(), nb, |i, k| (k as f64 * PI * panels.s[i]).cos());
        let dphi_nodes = DMatrix::from_fn(panels.len(), nb, |i, k| {
            -(k as f64 * PI) * (k as f64 * PI * panels.s[i]).sin()
        });
        let mid = grid.interpolation_matrix(&[0.5]).row(0).transpose();
        let end = grid.int.row(grid.len() - 1).transpose();
        Ok(Model {
            delta: d,
            lx,
            ly,
            lambda,
            nb,
            w: DVector::from_column_slice(&grid.w),
            end,
            phi,
            k,
            to_nodes,
            int_nodes,
            phi_nodes,
            dphi_nodes,
            mid,
            wf: DVector::from_vec(panels.weights()),
            panels,
            grid,
        })
    }

    /// Sheet modes $N_b$.
    pub fn modes(&self) -> usize {
        self.nb
    }

    /// The fluid nodes' arclengths $s_j$ and quadrature weights.
    pub fn nodes(&self) -> (&[f64], &DVector<f64>) {
        (&self.panels.s, &self.wf)
    }

    fn geometry(&self, q: &DVector<f64>) -> Geometry {
        let theta = &self.phi * q;
        let (cos, sin) = (theta.map(f64::cos), theta.map(f64::sin));
        let x = &self.grid.int * &cos;
        let y = &self.grid.int * &sin;
        let jx = -(&self.grid.int * scale_rows(&sin, &self.phi));
        let jy = &self.grid.int * scale_rows(&cos, &self.phi);
        let eta = scale_rows(&cos, &jy) - scale_rows(&sin, &jx);
        Geometry {
            q: q.clone(),
            cos,
            sin,
            x,
            y,
            jx,
            jy,
            eta,
        }
    }

    /// $g(q)$ and $G(q)$.
    fn constraints(&self, q: &DVector<f64>) -> (DVector<f64>, DMatrix<f64>) {
        let theta = &self.phi * q;
        let (c, s) = (theta.map(f64::cos), theta.map(f64::sin));
        let g = DVector::from_vec(vec![self.end.dot(&c) - self.lx, self.end.dot(&s)]);
        let gm = DMatrix::from_fn(2, self.nb, |r, k| {
            (0..c.len())
                .map(|i| {
                    let v = if r == 0 { -s[i] } else { c[i] };
                    self.end[i] * v * self.phi[(i, k)]
                })
                .sum()
        });
        (g, gm)
    }

    /// The sheet at `q` (on the constraint manifold) must stay inside the chamber (at time `t`
    /// of a run): [`inside_the_chamber`] on the grid.
    fn inside(&self, q: &DVector<f64>, t: Option<f64>) -> Result<(), Error> {
        let geo = self.geometry(q);
        let points = geo.x.iter().copied().zip(geo.y.iter().copied());
        inside_the_chamber("nonlinear dynamics", points, self.lx, self.ly, t)
    }

    fn node_positions(&self, geo: &Geometry) -> Vec<(f64, f64)> {
        let (xn, yn) = (&self.to_nodes * &geo.x, &self.to_nodes * &geo.y);
        xn.iter().zip(yn.iter()).map(|(&a, &b)| (a, b)).collect()
    }

    /// The fluid mass matrix on the shape $q$, re-assembled.
    pub fn fluid_mass(&self, q: &DVector<f64>) -> Result<DMatrix<f64>, Error> {
        Ok(self.fluid_terms(q, &DVector::zeros(self.nb))?.mass)
    }

    /// $M_f$, $\dot M_f\dot q$ and $\partial_q(\dot q^TM_f\dot q)$ at $(q, \dot q)$ (see the module
    /// docs). With $u = E\dot q$ the nodes' normal velocity, $\mu_v$ its jump and $\psi_v$ its
    /// BIE solution, for each mode $m$ (the shape moving along $\phi_m$ at fixed $\dot q$):
    /// $\partial_m\eta\,\dot q = -\phi_m(\mathbf t\cdot\dot{\mathbf x}) - \mathbf n\cdot\int_0^s\phi_m\dot\theta\mathbf t$,
    /// $\partial_m\psi_v = A^{-1}(\partial_mf - \partial_mA\,\psi_v)$ and
    /// $\partial_m\mu_v = \Gamma\partial_m\psi_v + \partial_m\mu_0$; then
    /// $\partial_m(\dot q^TM_f\dot q) = -\langle\partial_m\eta\,\dot q, \mu_v\rangle - \langle u, \partial_m\mu_v\rangle$
    /// and $\dot M_f\dot q = -(D_{\dot q}E)^TW\mu_v - E^TW\,(\partial\mu_v\,\dot q)$ with
    /// $D_{\dot q}\eta_k = -\dot\theta(\mathbf t\cdot\mathbf J_k) - \mathbf n\cdot\int_0^s\phi_k\dot\theta\mathbf t$.
    pub fn fluid_terms(&self, q: &DVector<f64>, qd: &DVector<f64>) -> Result<FluidTerms, Error> {
        self.fluid_terms_on(&self.geometry(q), qd)
    }

    fn fluid_terms_on(&self, geo: &Geometry, qd: &DVector<f64>) -> Result<FluidTerms, Error> {
        let nb = self.nb;
        let xs = self.node_positions(geo);
        let mut grads = KernelGradients::default();
        let lu = self.panels.matrix(&xs, Some(&mut grads)).lu();
        let solve = |f: &DMatrix<f64>| {
            lu.solve(f).ok_or(Error::Singular {
                what: "nonlinear dynamics",
                matrix: "fluid operator",
            })
        };
        let e = &self.to_nodes * &geo.eta;
        let flux_v = geo.eta.transpose() * &self.end;
        let flux: Vec<f64> = flux_v.iter().copied().collect();
        let psi = solve(&self.panels.rhs(&xs, &(&self.int_nodes * &geo.eta), &flux))?;
        let mu = self.panels.mu_from_psi(&xs, &psi, &flux);
        let mass = -(e.transpose() * scale_rows(&self.wf, &mu));
        // The actual motion.
        let (psi_v, mu_v, u) = (&psi * qd, &mu * qd, &e * qd);
        let q1v = flux_v.dot(qd);
        let thd = &self.phi * qd;
        let (xd, yd) = (&geo.jx * qd, &geo.jy * qd);
        let t_xdot = geo.cos.component_mul(&xd) + geo.sin.component_mul(&yd);
        // n . int_0^s phi_m thetadot t: symmetric in the roles of the two modes.
        let ic = &self.grid.int * scale_rows(&thd.component_mul(&geo.cos), &self.phi);
        let is = &self.grid.int * scale_rows(&thd.component_mul(&geo.sin), &self.phi);
        let n_int = scale_rows(&geo.cos, &is) - scale_rows(&geo.sin, &ic);
        let t_j = scale_rows(&geo.cos, &geo.jx) + scale_rows(&geo.sin, &geo.jy);
        let d_eta_dir = -scale_rows(&thd, &t_j) - &n_int; // column k: D_qd eta_k
        let d_eta_qd = -scale_rows(&t_xdot, &self.phi) - &n_int; // column m: (d_m eta) qd
        let de = &self.to_nodes * &d_eta_qd;
        let dq1_v = d_eta_qd.transpose() * &self.end;
        let dq1: Vec<f64> = dq1_v.iter().copied().collect();
        let (dxn, dyn_) = (&self.to_nodes * &geo.jx, &self.to_nodes * &geo.jy);
        let mut df = self.panels.rhs(&xs, &(&self.int_nodes * &d_eta_qd), &dq1);
        df += dxn.scale(q1v / self.lx) - grads.apply(&dxn, &dyn_, &psi_v);
        let dpsi = solve(&df)?;
        let mut dmu = self.panels.mu_from_psi(&xs, &dpsi, &dq1);
        for m in 0..nb {
            let moment = self
                .panels
                .x_moment(dxn.column(m).iter().copied(), psi_v.iter().copied());
            dmu.column_mut(m).add_scalar_mut(moment / self.lx);
        }
        let wmu = self.wf.component_mul(&mu_v);
        let wu = self.wf.component_mul(&u);
        let energy_gradient = -(de.transpose() * &wmu) - dmu.transpose() * &wu;
        let mass_rate = -((&self.to_nodes * &d_eta_dir).transpose() * &wmu)
            - e.transpose() * self.wf.component_mul(&(&dmu * qd));
        let flux_rate = (d_eta_dir.transpose() * &self.end).dot(qd);
        // Bernoulli: the mean tangential velocity relative to the sheet's own.
        let theta = &self.phi_nodes * &geo.q;
        let normals: Vec<(f64, f64)> = theta.iter().map(|t| (-t.sin(), t.cos())).collect();
        let kappa: Vec<f64> = (&self.dphi_nodes * &geo.q).iter().copied().collect();
        let vt = self
            .panels
            .mean_tangential_velocity(&grads, &normals, &kappa, &psi_v, q1v);
        let own = &self.to_nodes * &t_xdot;
        let slip = self.panels.strength(&psi_v).component_mul(&(vt - own));
        let mu_rate = &dmu * qd;
        Ok(FluidTerms {
            mass,
            mass_rate,
            energy_gradient,
            flux: flux_v,
            flux_rate,
            mu,
            mu_rate,
            slip,
        })
    }

    /// The pressure's generalized force $\int(p_u - p_d)\,\eta_k\,ds$ on the shape $q$ for the jump
    /// `jump` at the nodes. By Lagrange it equals $(M_f\ddot q + c_f)/\lambda$ along the
    /// constraint manifold: the cross-check of the Bernoulli route.
    pub fn pressure_force(&self, q: &DVector<f64>, jump: &DVector<f64>) -> DVector<f64> {
        let eta = &self.to_nodes * self.geometry(q).eta;
        eta.transpose() * self.wf.component_mul(jump)
    }

    /// $\int(p_u - p_d)\cos\theta\,ds = \int(p_u - p_d)\,dx$ along the sheet, for the jump at the nodes.
    pub fn mean_pressure(&self, q: &DVector<f64>, jump: &DVector<f64>) -> f64 {
        let cos = (&self.phi_nodes * q).map(f64::cos);
        self.wf.component_mul(jump).dot(&cos)
    }

    /// The sheet mass $M_s$ on a shape.
    fn sheet_mass(&self, geo: &Geometry) -> DMatrix<f64> {
        geo.jx.transpose() * scale_rows(&self.w, &geo.jx)
            + geo.jy.transpose() * scale_rows(&self.w, &geo.jy)
    }

    /// Bending energy $\frac12 q^TKq$.
    pub fn bending(&self, q: &DVector<f64>) -> f64 {
        0.5 * q.dot(&self.k.component_mul(q))
    }

    /// The right-hand side and everything derived from the state $(q, \dot q)$.
    pub fn evaluate(&self, q: &DVector<f64>, qd: &DVector<f64>) -> Result<Evaluation, Error> {
        let nb = self.nb;
        if q.len() != nb || qd.len() != nb || q.iter().chain(qd.iter()).any(|v| !v.is_finite()) {
            return Err(numerical(
                "the state is not finite (the step diverged: reduce dt)",
            ));
        }
        let geo = self.geometry(q);
        let fl = self.fluid_terms_on(&geo, qd)?;
        let ms = self.sheet_mass(&geo);
        let thd = &self.phi * qd;
        let th2 = thd.component_mul(&thd);
        let acx = -(&self.grid.int * th2.component_mul(&geo.cos));
        let acy = -(&self.grid.int * th2.component_mul(&geo.sin));
        let cs = geo.jx.transpose() * self.w.component_mul(&acx)
            + geo.jy.transpose() * self.w.component_mul(&acy);
        let (g, gm) = self.constraints(q);
        let mf_sym = (&fl.mass + fl.mass.transpose()) * 0.5;
        // KKT: [M G^T; G 0][qdd; Lambda] = [-Kq - c_s - c_f/lambda; -a_c(1)], its first block
        // row in the units of InertiaScale (times s), so that M_f/lambda cannot overflow.
        let scale = InertiaScale::new(self.lambda);
        let cf = &fl.mass_rate - &fl.energy_gradient * 0.5;
        let mut kkt = DMatrix::zeros(nb + 2, nb + 2);
        kkt.view_mut((0, 0), (nb, nb))
            .copy_from(&(&ms * scale.sheet + &mf_sym * scale.fluid));
        kkt.view_mut((0, nb), (nb, 2)).copy_from(&gm.transpose());
        kkt.view_mut((nb, 0), (2, nb)).copy_from(&gm);
        let mut rhs = DVector::zeros(nb + 2);
        rhs.rows_mut(0, nb)
            .copy_from(&(-(self.k.component_mul(q) + cs) * scale.sheet - cf * scale.fluid));
        let last = acx.len() - 1;
        rhs[nb] = -acx[last];
        rhs[nb + 1] = -acy[last];
        let sol = kkt.lu().solve(&rhs).ok_or(Error::Singular {
            what: "nonlinear dynamics",
            matrix: "KKT system (mass matrix or constraints degenerate)",
        })?;
        let qdd = sol.rows(0, nb).into_owned();
        let sheet_kinetic = 0.5 * qd.dot(&(&ms * qd));
        let fluid = 0.5 * qd.dot(&(&mf_sym * qd)) / self.lambda;
        let sheet_potential = self.bending(q);
        // Divided last: L_y/lambda alone overflows for subnormal lambda.
        let p_bar = self.ly * ((fl.flux.dot(&qdd) + fl.flux_rate) / self.lambda);
        let pressure_jump = -(&fl.mu * &qdd + &fl.mu_rate + &fl.slip) / self.lambda;
        let v_du = 2.0 * self.w.dot(&geo.y.component_mul(&geo.cos));
        Ok(Evaluation {
            qdd,
            multipliers: [sol[nb] / scale.sheet, sol[nb + 1] / scale.sheet],
            energies: Energies {
                sheet_kinetic,
                sheet_potential,
                fluid,
                total: sheet_kinetic + sheet_potential + fluid,
            },
            p_bar,
            v_du,
            y_mid: self.mid.dot(&geo.y),
            constraint: g.amax(),
            pressure_jump,
        })
    }

    /// $y(1/2)$ and its rate $\dot y(1/2) = \int_0^{1/2}\cos\theta\,\dot\theta$.
    fn midpoint(&self, q: &DVector<f64>, qd: &DVector<f64>) -> (f64, f64) {
        let theta = &self.phi * q;
        let thd = &self.phi * qd;
        let y = &self.grid.int * theta.map(f64::sin);
        let yd = &self.grid.int * theta.map(f64::cos).component_mul(&thd);
        (self.mid.dot(&y), self.mid.dot(&yd))
    }

    /// Project $q$ onto $g = 0$ (Gauss–Newton) and $\dot q$ onto $G\dot q = 0$.
    fn project(&self, q: &mut DVector<f64>, qd: &mut DVector<f64>) -> Result<(), Error> {
        let step = |gm: &DMatrix<f64>, r: &DVector<f64>| -> Result<DVector<f64>, Error> {
            let ggt = gm * gm.transpose();
            let l = ggt
                .cholesky()
                .ok_or_else(|| numerical("degenerate constraints"))?
                .solve(r);
            Ok(gm.transpose() * l)
        };
        for _ in 0..3 {
            let (g, gm) = self.constraints(q);
            *q -= step(&gm, &g)?;
        }
        let (g, gm) = self.constraints(q);
        let converged = g.amax() <= 1e-10 * self.lx; // false for NaN too
        if !converged {
            return Err(numerical(format!(
                "the constraint projection did not converge (|g| = {:e} after 3 Gauss-Newton steps): reduce dt",
                g.amax()
            )));
        }
        *qd -= step(&gm, &(&gm * &*qd))?;
        Ok(())
    }

    /// The discrete equilibrium in this basis holding $v_{du} = $ `v0`:
    /// $Kq + G^T\Lambda + p_{ud}\nabla_qA = 0$, $g = 0$, $2A = v_0$ with $A = \int y\cos\theta$,
    /// by Newton (difference Jacobian; no fluid enters) from the cosine projection of `start`
    /// (a Chebyshev elastica): a projected Chebyshev shape is not an equilibrium of the
    /// truncated model (NONLINEAR-METHOD §5.2). Returns $q$ and $p_{ud}$.
    pub fn equilibrium(&self, start: &Elastica, v0: f64) -> Result<(DVector<f64>, f64), Error> {
        let nb = self.nb;
        let theta =
            DVector::from_iterator(self.grid.len(), self.grid.s.iter().map(|&s| start.angle(s)));
        let q0 = DVector::from_fn(nb, |k, _| {
            let f = if k == 0 { 1.0 } else { 2.0 };
            f * self.w.dot(&theta.component_mul(&self.phi.column(k)))
        });
        let area_gradient = |q: &DVector<f64>| {
            let geo = self.geometry(q);
            let area = self.w.dot(&geo.y.component_mul(&geo.cos));
            let grad = geo.jy.transpose() * self.w.component_mul(&geo.cos)
                - self.phi.transpose() * self.w.component_mul(&geo.y.component_mul(&geo.sin));
            (area, grad)
        };
        let residual = |z: &DVector<f64>| {
            let q = z.rows(0, nb).into_owned();
            let (g, gm) = self.constraints(&q);
            let (area, ga) = area_gradient(&q);
            let mut r = DVector::zeros(nb + 3);
            r.rows_mut(0, nb).copy_from(
                &(self.k.component_mul(&q) + gm.transpose() * z.rows(nb, 2) + ga * z[nb + 2]),
            );
            r.rows_mut(nb, 2).copy_from(&g);
            r[nb + 2] = 2.0 * area - v0;
            r
        };
        // Multipliers by least squares at the start, p from the Chebyshev solution.
        let (_, gm) = self.constraints(&q0);
        let (_, ga) = area_gradient(&q0);
        let f = -(self.k.component_mul(&q0) + &ga * start.p_ud);
        let lam = (&gm * gm.transpose())
            .lu()
            .solve(&(&gm * f))
            .ok_or_else(|| numerical("degenerate constraints at the start"))?;
        let mut z = DVector::zeros(nb + 3);
        z.rows_mut(0, nb).copy_from(&q0);
        z.rows_mut(nb, 2).copy_from(&lam);
        z[nb + 2] = start.p_ud;
        let scale = self.k.amax() * q0.amax().max(self.delta.sqrt());
        for _ in 0..40 {
            let r = residual(&z);
            if r.amax() < 1e-13 * scale {
                return Ok((z.rows(0, nb).into_owned(), z[nb + 2]));
            }
            let mut jac = DMatrix::zeros(nb + 3, nb + 3);
            for j in 0..nb + 3 {
                let h = 1e-7 * z[j].abs().max(1e-3 * self.delta.sqrt());
                let (mut zp, mut zm) = (z.clone(), z.clone());
                zp[j] += h;
                zm[j] -= h;
                jac.set_column(j, &((residual(&zp) - residual(&zm)) / (2.0 * h)));
            }
            z -= jac.lu().solve(&r).ok_or(Error::Singular {
                what: "discrete equilibrium",
                matrix: "Newton Jacobian",
            })?;
        }
        Err(Error::NotConverged {
            what: "discrete equilibrium",
            iterations: 40,
        })
    }

    /// The largest frequency of the linearized motion on the constraint manifold at `q`
    /// (bending stiffness against $\mathbb M$ restricted to the null space of $G$): it sets
    /// RK4's stable step.
    pub fn top_frequency(&self, q: &DVector<f64>) -> Result<f64, Error> {
        let geo = self.geometry(q);
        let fl = self.fluid_terms_on(&geo, &DVector::zeros(self.nb))?;
        let (_, gm) = self.constraints(q);
        let z = tangent_basis(&gm.transpose());
        let reduce = |m: &DMatrix<f64>| z.transpose() * m * &z;
        let pencil = Pencil::new(
            &reduce(&DMatrix::from_diagonal(&self.k)),
            &reduce(&self.sheet_mass(&geo)),
            &reduce(&((&fl.mass + fl.mass.transpose()) * 0.5)),
            self.lambda,
            "nonlinear dynamics",
        )?;
        Ok(pencil.scale.rate(pencil.nu.max().max(0.0)))
    }

    /// The spectrum of the stepper's own linearization about the equilibrium `q0` (at rest):
    /// central differences of $\ddot q$ along an orthonormal basis $Z$ of the constraints'
    /// tangent space (perturbations off it give spurious zero eigenvalues,
    /// NONLINEAR-METHOD §5.3), the eigenvalues of $Z^T\partial\ddot q/\partial q\,Z$ ascending
    /// ($\sigma^2 > 0$ for growth, $-\omega^2$ for oscillation).
    pub fn linearized_spectrum(&self, q0: &DVector<f64>) -> Result<Vec<f64>, Error> {
        let (_, gm) = self.constraints(q0);
        let z = tangent_basis(&gm.transpose());
        let zero = DVector::zeros(self.nb);
        let h = 1e-5 * self.delta.sqrt();
        let mut d = DMatrix::zeros(z.ncols(), z.ncols());
        for j in 0..z.ncols() {
            let dir = z.column(j);
            let plus = self.evaluate(&(q0 + dir * h), &zero)?.qdd;
            let minus = self.evaluate(&(q0 - dir * h), &zero)?.qdd;
            d.set_column(j, &(z.transpose() * (plus - minus) / (2.0 * h)));
        }
        let mut eig: Vec<f64> = d.complex_eigenvalues().iter().map(|c| c.re).collect();
        eig.sort_by(f64::total_cmp);
        Ok(eig)
    }

    /// The growth rate $\sigma$ of [`Self::linearized_spectrum`] (its largest eigenvalue).
    pub fn linearized_rate(&self, q0: &DVector<f64>) -> Result<f64, Error> {
        let top = self.linearized_spectrum(q0)?.last().copied().unwrap_or(0.0);
        Ok(top.max(0.0).sqrt())
    }
}

/// One step's end: state and its evaluation.
#[derive(Clone, Debug)]
struct Point {
    t: f64,
    q: DVector<f64>,
    qd: DVector<f64>,
    ev: Evaluation,
}

/// The quintic Hermite interpolant of $q$ (and its derivative) between `a` and `b` at `t`.
fn hermite(a: &Point, b: &Point, t: f64) -> (DVector<f64>, DVector<f64>) {
    let h = b.t - a.t;
    let s = (t - a.t) / h;
    let (s2, s3, s4, s5) = (s * s, s * s * s, s.powi(4), s.powi(5));
    // Basis for values, first and second derivatives at both ends (and their s-derivatives).
    let h0 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;
    let h1 = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;
    let h2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5;
    let h3 = 10.0 * s3 - 15.0 * s4 + 6.0 * s5;
    let h4 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
    let h5 = 0.5 * s3 - s4 + 0.5 * s5;
    let d0 = -30.0 * s2 + 60.0 * s3 - 30.0 * s4;
    let d1 = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4;
    let d2 = s - 4.5 * s2 + 6.0 * s3 - 2.5 * s4;
    let d3 = 30.0 * s2 - 60.0 * s3 + 30.0 * s4;
    let d4 = -12.0 * s2 + 28.0 * s3 - 15.0 * s4;
    let d5 = 1.5 * s2 - 4.0 * s3 + 2.5 * s4;
    let q = &a.q * h0
        + &a.qd * (h * h1)
        + &a.ev.qdd * (h * h * h2)
        + &b.q * h3
        + &b.qd * (h * h4)
        + &b.ev.qdd * (h * h * h5);
    let qd = (&a.q * d0 + &b.q * d3) / h
        + &a.qd * d1
        + &a.ev.qdd * (h * d2)
        + &b.qd * d4
        + &b.ev.qdd * (h * d5);
    (q, qd)
}

/// The root of `f(q, qd)` on the interpolant of the step `a` to `b`.
fn locate(
    a: &Point,
    b: &Point,
    f: impl Fn(&DVector<f64>, &DVector<f64>) -> f64,
) -> Result<f64, Error> {
    let g = |t: f64| {
        let (q, qd) = hermite(a, b, t);
        f(&q, &qd)
    };
    run::locate(a.t, b.t, g)
}

fn sample(p: &Point) -> Sample {
    Sample {
        t: p.t,
        a: p.q.iter().copied().collect(),
        da: p.qd.iter().copied().collect(),
        fx: p.ev.multipliers[0],
        energies: p.ev.energies,
        p_bar: p.ev.p_bar,
        v_du: p.ev.v_du,
        y_mid: p.ev.y_mid,
    }
}

/// One RK4 step of size `dt` from `p`.
fn rk4(model: &Model, p: &Point, dt: f64) -> Result<(DVector<f64>, DVector<f64>), Error> {
    let (q, qd, a1) = (&p.q, &p.qd, &p.ev.qdd);
    let stage = |dq: &DVector<f64>, dv: &DVector<f64>, f: f64| {
        model.evaluate(&(q + dq * f), &(qd + dv * f)).map(|e| e.qdd)
    };
    let (k1q, k1v) = (qd.clone(), a1.clone());
    let k2v = stage(&k1q, &k1v, dt / 2.0)?;
    let k2q = qd + &k1v * (dt / 2.0);
    let k3v = stage(&k2q, &k2v, dt / 2.0)?;
    let k3q = qd + &k2v * (dt / 2.0);
    let k4v = stage(&k3q, &k3v, dt)?;
    let k4q = qd + &k3v * dt;
    let q1 = q + (k1q + &k2q * 2.0 + &k3q * 2.0 + k4q) * (dt / 6.0);
    let v1 = qd + (k1v + &k2v * 2.0 + &k3v * 2.0 + k4v) * (dt / 6.0);
    Ok((q1, v1))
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
    let mut cur = Point {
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
    summary.evaluations = 1;
    let bending_rate = |q: &DVector<f64>, qd: &DVector<f64>| q.dot(&model.k.component_mul(qd));
    let mid_rate = |q: &DVector<f64>, qd: &DVector<f64>| model.midpoint(q, qd).1;
    let rates = |p: &Point| Rates {
        potential: bending_rate(&p.q, &p.qd),
        midpoint: mid_rate(&p.q, &p.qd),
    };
    loop {
        if summary.steps >= options.max_steps {
            return Err(Error::TooManySteps {
                what: "nonlinear dynamics",
                steps: options.max_steps,
                t: cur.t,
            });
        }
        if cur.t >= t_end * (1.0 - 1e-12) {
            match options.until.event() {
                None => break,
                Some(event) => return Err(Error::NeverPeaks { event, t_end }),
            }
        }
        let h = dt.min(t_end - cur.t);
        let (mut q, mut qd) = rk4(&model, &cur, h)?;
        let drift = model.constraints(&q).0.amax() / delta.get();
        summary.constraint_drift = summary.constraint_drift.max(drift);
        model.project(&mut q, &mut qd)?;
        model.inside(&q, Some(cur.t + h))?;
        let ev = model.evaluate(&q, &qd)?;
        summary.evaluations += 4;
        summary.steps += 1;
        let next = Point {
            t: cur.t + h,
            q,
            qd,
            ev,
        };
        summary.energy_drift = summary
            .energy_drift
            .max((next.ev.energies.total - e0).abs() / e0);
        // Events in (cur, next], in time order.
        let mut events: Vec<(f64, Event, DVector<f64>, DVector<f64>)> = Vec::new();
        for event in detector.bracketed(&summary, rates(&cur), rates(&next)) {
            let t = match event {
                Event::Peak => locate(&cur, &next, bending_rate)?,
                Event::FirstMax => locate(&cur, &next, mid_rate)?,
            };
            let (q, qd) = hermite(&cur, &next, t);
            if detector.counts(event, model.bending(&q), model.midpoint(&q, &qd).0) {
                events.push((t, event, q, qd));
            }
        }
        events.sort_by(|a, b| {
            a.0.total_cmp(&b.0)
                .then_with(|| (a.1 == Event::FirstMax).cmp(&(b.1 == Event::FirstMax)))
        });
        let mut stop = None;
        for (t, event, q, qd) in events {
            let stops = options.until.stops_at(event);
            if event == Event::FirstMax && !stops && !options.record {
                // Only the midpoint is needed: no fluid solve.
                summary.record_max(t, model.midpoint(&q, &qd).0);
                continue;
            }
            let ev = model.evaluate(&q, &qd)?;
            summary.evaluations += 1;
            match event {
                Event::Peak => summary.record_peak(t, ev.energies, ev.p_bar),
                Event::FirstMax => summary.record_max(t, ev.y_mid),
            }
            let p = Point { t, q, qd, ev };
            if options.record {
                samples.push(sample(&p));
            }
            if stops {
                stop = Some(p);
                break;
            }
        }
        if let Some(p) = stop {
            summary.t_end = p.t;
            return Ok(Run {
                summary,
                samples,
                dt,
            });
        }
        if options.record {
            samples.push(sample(&next));
        }
        cur = next;
        progress(cur.t, t_end);
    }
    summary.t_end = cur.t;
    Ok(Run {
        summary,
        samples,
        dt,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(delta: f64, lambda: f64, res: Resolution) -> Model {
        Model::new(
            Excess::new(delta).unwrap(),
            Chamber::new(lambda, 2.0).unwrap(),
            res,
        )
        .unwrap()
    }

    fn asymmetric_state(m: &Model, delta: f64, ratio: f64) -> DVector<f64> {
        let v0 = InitialVolume::from_ratio(Excess::new(delta).unwrap(), ratio).unwrap();
        let e = Elastica::with_volume(v0, 64).unwrap();
        m.equilibrium(&e, v0.get()).unwrap().0
    }

    #[test]
    fn shape_derivative_matches_differences_of_the_reassembled_operator() {
        // Along the constraint manifold: an unconstrained direction moves the sheet's end
        // through the wall, past the graded end nodes (1e-10 from it), where the discrete
        // operator is not smooth; the dynamics only sees tangent directions (the normal ones
        // are absorbed by the multipliers). Central differences along the projected curve
        // q(h) = P(q + h z) have error O(h^2).
        let res = Resolution {
            modes: 8,
            panels: 48,
            grid: 48,
        };
        let m = model(0.1, 1.0, res);
        let q = asymmetric_state(&m, 0.1, 0.5);
        let (_, gm) = m.constraints(&q);
        let z = tangent_basis(&gm.transpose());
        let qd = &z * DVector::from_fn(z.ncols(), |k, _| 0.3 / (1.0 + k as f64));
        let terms = m.fluid_terms(&q, &qd).unwrap();
        let grad = z.transpose() * &terms.energy_gradient;
        let scale = grad.amax().max(terms.mass_rate.amax());
        let along = |dir: &DVector<f64>, h: f64| {
            let mut qp = &q + dir * h;
            let mut v = DVector::zeros(8);
            m.project(&mut qp, &mut v).unwrap();
            m.fluid_mass(&qp).unwrap()
        };
        let mut errors = Vec::new();
        for h in [1e-3, 1e-4] {
            let mut fd = DVector::zeros(z.ncols());
            for k in 0..z.ncols() {
                let dir = z.column(k).into_owned();
                let (p, n) = (along(&dir, h), along(&dir, -h));
                fd[k] = (qd.dot(&(&p * &qd)) - qd.dot(&(&n * &qd))) / (2.0 * h);
            }
            let rate = (along(&qd, h) - along(&qd, -h)) * &qd / (2.0 * h);
            let err = (&fd - &grad).amax().max((&rate - &terms.mass_rate).amax()) / scale;
            errors.push(err);
        }
        println!("shape derivative vs differences: {errors:?}");
        assert!(errors[1] < 1e-7, "{errors:?}");
        // The difference error falls as h^2.
        assert!(errors[0] / errors[1] > 30.0, "{errors:?}");
    }

    fn quick() -> Resolution {
        Resolution::COARSE
    }

    fn run(delta: f64, lambda: f64, res: Resolution, options: Options) -> Summary {
        let v0 = InitialVolume::from_ratio(Excess::new(delta).unwrap(), 0.01).unwrap();
        simulate(Chamber::new(lambda, 2.0).unwrap(), v0, res, options)
            .unwrap()
            .summary
    }

    #[test]
    fn tiny_mass_ratios_reach_the_massless_sheet_limit() {
        // As lambda -> 0 time scales as lambda^(-1/2): sigma t_p and pbar(t_p) tend to limits
        // with O(lambda) corrections. The first block row of the KKT system is scaled by
        // min(1, lambda) (unscaled, M_f/lambda overflowed: dt and sigma came out inf and NaN at
        // subnormal lambda). Measured: sigma t_p 5.383267560556938 at 1e-12, 5.383267560557885 at
        // 1e-300; pbar -169.0715615458 and -169.0715615461 (2e-12).
        let res = Resolution {
            modes: 6,
            panels: 32,
            grid: 32,
        };
        let peak = |lambda: f64| {
            let s = run(0.01, lambda, res, Options::default());
            (s.sigma_t_peak.unwrap(), s.p_bar_peak.unwrap())
        };
        let (t0, p0) = peak(1e-12);
        for lambda in [1e-300, f64::MIN_POSITIVE / 4.0] {
            let (t, p) = peak(lambda);
            assert!((t / t0 - 1.0).abs() < 1e-9, "{lambda:e}: {t} vs {t0}");
            assert!((p / p0 - 1.0).abs() < 1e-9, "{lambda:e}: {p} vs {p0}");
        }
    }

    /// The finite Rayleigh–Ritz rate in the default resolution's basis.
    fn rayleigh_ritz_rate(d: Excess, ch: Chamber, about: crate::small::stability::About) -> f64 {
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

    #[test]
    fn the_linearized_stepper_gives_the_finite_stability_growth_rate() {
        // Measured: 1.4e-12 (lambda = 100) and 1.6e-11 (lambda = 0.1) at 12 modes, 64 panels.
        // The second mode at Delta = 0.01, the first at Delta = 0.1.
        let d = Excess::new(0.01).unwrap();
        for lambda in [100.0, 0.1] {
            let ch = Chamber::new(lambda, 2.0).unwrap();
            let m = Model::new(d, ch, Resolution::DYNAMICS).unwrap();
            let (q2, p2) = m
                .equilibrium(&Elastica::mode(d, 2, 64).unwrap(), 0.0)
                .unwrap();
            assert!(p2.abs() < 1e-12, "the second mode holds no pressure: {p2}");
            let jac = m.linearized_rate(&q2).unwrap();
            let rr = rayleigh_ritz_rate(d, ch, crate::small::stability::About::Second);
            assert!(
                ((jac - rr) / rr).abs() < 1e-10,
                "lambda = {lambda}: {jac} vs {rr}"
            );
            // About the first mode at a larger Delta: the lowest frequency (measured 2.9e-11 at
            // lambda = 100, 1.5e-10 at 0.1; omega = 30.3959, 12.5754 at Delta = 0.1).
            let d1 = Excess::new(0.1).unwrap();
            let m1 = Model::new(d1, ch, Resolution::DYNAMICS).unwrap();
            let e1 = Elastica::mode(d1, 1, 64).unwrap();
            let (q1, p1) = m1.equilibrium(&e1, e1.volume()).unwrap();
            assert!(p1.abs() < 1e-8, "the first mode holds no pressure: {p1}");
            let spec = m1.linearized_spectrum(&q1).unwrap();
            let omega = (-spec.last().copied().unwrap()).sqrt();
            let rr1 = rayleigh_ritz_rate(d1, ch, crate::small::stability::About::First);
            assert!(
                ((omega - rr1) / rr1).abs() < 1e-8,
                "lambda = {lambda}: omega {omega} vs {rr1}"
            );
            // The multiplier is the compressive end load of the elastica.
            let ev = m.evaluate(&q2, &DVector::zeros(12)).unwrap();
            let e2 = Elastica::mode(d, 2, 64).unwrap();
            assert!((ev.multipliers[0] - e2.fx0).abs() < 1e-9 * e2.fx0);
        }
    }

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

    #[test]
    fn bernoulli_pressure_matches_the_lagrangian_force_and_the_mean_pressure_identity() {
        // A state near t_p (large velocity and acceleration), lambda = 1: fluid and sheet both
        // matter. The Bernoulli pressure [p] = -(mu_dot + gamma (v_t - x_dot . t))/lambda is
        // independent of the Lagrangian c_f (it needs the mean tangential velocity, which the
        // Lagrangian route never computes).
        let d = Excess::new(0.05).unwrap();
        let ch = Chamber::new(1.0, 2.0).unwrap();
        let v0 = InitialVolume::from_ratio(d, 0.01).unwrap();
        let res = Resolution::DYNAMICS;
        let run = simulate(
            ch,
            v0,
            res,
            Options {
                record: true,
                ..Options::default()
            },
        )
        .unwrap();
        let m = Model::new(d, ch, res).unwrap();
        let mut worst = (0.0f64, 0.0f64);
        for s in run.samples.iter().rev().step_by(40).take(4) {
            let (q, qd) = (
                DVector::from_vec(s.a.clone()),
                DVector::from_vec(s.da.clone()),
            );
            let ev = m.evaluate(&q, &qd).unwrap();
            let fl = m.fluid_terms(&q, &qd).unwrap();
            let lagrange = (&fl.mass * &ev.qdd + &fl.mass_rate - &fl.energy_gradient * 0.5) / 1.0;
            let bernoulli = m.pressure_force(&q, &ev.pressure_jump);
            let (_, gm) = m.constraints(&q);
            let z = tangent_basis(&gm.transpose());
            let (a, b) = (z.transpose() * &lagrange, z.transpose() * &bernoulli);
            worst.0 = worst.0.max((&a - &b).amax() / a.amax());
            let pbar = m.mean_pressure(&q, &ev.pressure_jump);
            worst.1 = worst.1.max((pbar - ev.p_bar).abs() / ev.p_bar.abs());
        }
        println!(
            "Bernoulli vs Lagrange: force {:e}, mean pressure {:e}",
            worst.0, worst.1
        );
        // Measured: 1.0e-10 for both (12 modes, 64 panels, Delta = 0.05).
        assert!(worst.0 < 1e-8 && worst.1 < 1e-8, "{worst:?}");
    }

    #[test]
    fn the_event_interpolant_is_exact_for_quintics() {
        // q(t) = t^5 - 2 t^3 + t on [0.3, 0.7], both components.
        let f = |t: f64| t.powi(5) - 2.0 * t.powi(3) + t;
        let df = |t: f64| 5.0 * t.powi(4) - 6.0 * t * t + 1.0;
        let ddf = |t: f64| 20.0 * t.powi(3) - 12.0 * t;
        let m = model(0.01, 1.0, Resolution::COARSE);
        let q0 = asymmetric_state(&m, 0.01, 0.5);
        let ev = m.evaluate(&q0, &DVector::zeros(8)).unwrap();
        let at = |t: f64| Point {
            t,
            q: DVector::from_element(2, f(t)),
            qd: DVector::from_element(2, df(t)),
            ev: Evaluation {
                qdd: DVector::from_element(2, ddf(t)),
                ..ev.clone()
            },
        };
        let (a, b) = (at(0.3), at(0.7));
        for t in [0.3, 0.41, 0.5, 0.66, 0.7] {
            let (q, qd) = hermite(&a, &b, t);
            assert!(
                (q[0] - f(t)).abs() < 1e-14 && (qd[1] - df(t)).abs() < 1e-13,
                "t = {t}"
            );
        }
    }

    #[test]
    fn the_discrete_equilibrium_matches_the_chebyshev_elastica() {
        // The cosine-basis equilibrium holding v_du(0) against the Chebyshev solution of
        // finite::statics (itself O(Delta) from the small-amplitude branch, tested there).
        // Measured relative differences in p_ud at 8 / 12 / 16 modes: 9.2e-6 / 1.2e-6 / 3.0e-7
        // (Delta = 0.01, v0 = 0.01 v_cr), 1.1e-5 / 1.6e-6 / 3.8e-7 (Delta = 0.1, 0.3 v_cr): the
        // algebraic convergence of a cosine series whose third derivative does not vanish at
        // the ends under pressure. Bending energy and shape follow (2.9e-7, 3.8e-6 Delta^(1/2)
        // at 12 modes).
        for (delta, ratio) in [(0.01, 0.01), (0.01, 0.5), (0.1, 0.3)] {
            let v0 = InitialVolume::from_ratio(Excess::new(delta).unwrap(), ratio).unwrap();
            let e = Elastica::with_volume(v0, 64).unwrap();
            let solve = |modes: usize| {
                let m = model(
                    delta,
                    1.0,
                    Resolution {
                        modes,
                        panels: 64,
                        grid: 64,
                    },
                );
                let (q, p) = m.equilibrium(&e, v0.get()).unwrap();
                (m, q, p)
            };
            let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
            let (m, q, p) = solve(12);
            assert!(
                rel(p, e.p_ud) < 1e-5,
                "Delta {delta}, ratio {ratio}: p {p} vs {}",
                e.p_ud
            );
            assert!(rel(m.bending(&q), e.energy()) < 2e-6);
            let ev = m.evaluate(&q, &DVector::zeros(12)).unwrap();
            assert!((ev.v_du - v0.get()).abs() < 1e-13);
            for s in [0.1, 0.37, 0.5, 0.81] {
                let theta = (&m.phi * &q).map(f64::sin);
                let y = (m.grid.interpolation_matrix(&[s]) * (&m.grid.int * theta))[0];
                assert!((y - e.position(s).1).abs() < 2e-5 * delta.sqrt(), "s = {s}");
            }
            let (p8, p16) = (solve(8).2, solve(16).2);
            assert!(rel(p16, e.p_ud) < rel(p8, e.p_ud) / 10.0);
        }
    }
}
