//! The discretized nonlinear model: the sheet on its grid, the constraints, the fluid operator
//! re-assembled on the current shape with its analytic shape derivative, and the Lagrangian
//! accelerations (one KKT solve).

use crate::finite::chebyshev::Grid;
use crate::finite::fluid::{KernelGradients, Panels};
use crate::finite::inertia::InertiaScale;
use crate::finite::resolution::Resolution;
use crate::finite::sheet::inside_the_chamber;
use crate::linalg::{faer_call, mul, mul_tr, mul_tr_vec, mul_vec};
use crate::run::Energies;
use crate::{Chamber, Error, Excess};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Grading order of the fluid panels (`docs/method/finite-amplitude.md#discretization`).
const GRADING: f64 = 6.0;

/// The shape quantities of one $q$ on the grid.
pub(super) struct Geometry {
    pub(super) q: DVector<f64>,
    pub(super) cos: DVector<f64>,
    pub(super) sin: DVector<f64>,
    pub(super) x: DVector<f64>,
    pub(super) y: DVector<f64>,
    /// $\mathbf J_k$ components, one column per mode.
    pub(super) jx: DMatrix<f64>,
    pub(super) jy: DMatrix<f64>,
    /// $\eta_k = \mathbf n\cdot\mathbf J_k$.
    pub(super) eta: DMatrix<f64>,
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
    pub(super) flux: DVector<f64>,
    /// $\dot q_k\,\partial_t Q_k(1)$ at fixed $\ddot q$: $dQ(1)/dt = Q_k(1)\ddot q_k$ + this.
    pub(super) flux_rate: f64,
    /// For the pressure jump at the nodes, $p_u - p_d = -(\dot\mu + \gamma(\bar v_t - \dot{\mathbf x}\cdot\mathbf t))/\lambda$
    /// with $\dot\mu = \mu_k\ddot q_k$ + `mu_rate`: the jumps $\mu_k$ per mode (columns), the
    /// rate of $\mu$ at fixed $\ddot q$, and $\gamma(\bar v_t - \dot{\mathbf x}\cdot\mathbf t)$.
    pub(super) mu: DMatrix<f64>,
    pub(super) mu_rate: DVector<f64>,
    pub(super) slip: DVector<f64>,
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
    pub(super) delta: f64,
    pub(super) lx: f64,
    pub(super) ly: f64,
    pub(super) lambda: f64,
    pub(super) nb: usize,
    pub(super) grid: Grid,
    pub(super) w: DVector<f64>,
    /// The last row of the cumulative integral: $\int_0^1$ as the constraints see it.
    pub(super) end: DVector<f64>,
    pub(super) phi: DMatrix<f64>,
    pub(super) k: DVector<f64>,
    /// Grid values to fluid nodes, and grid values to their integrals $\int_0^{s_j}$ at the nodes.
    pub(super) to_nodes: DMatrix<f64>,
    pub(super) int_nodes: DMatrix<f64>,
    /// $\phi_k$ and $\phi_k'$ at the fluid nodes (angle and curvature there).
    pub(super) phi_nodes: DMatrix<f64>,
    pub(super) dphi_nodes: DMatrix<f64>,
    /// Grid values to the value at $s = 1/2$.
    pub(super) mid: DVector<f64>,
    pub(super) panels: Panels,
    pub(super) wf: DVector<f64>,
}

/// The constraints' Gram matrix is singular (the sheet's configuration is degenerate).
pub(super) fn degenerate_constraints() -> Error {
    Error::Singular {
        what: "nonlinear dynamics",
        matrix: "constraint Gram matrix (degenerate constraints)",
    }
}

/// $\mathrm{diag}(v)\,M$.
pub(super) fn scale_rows(v: &DVector<f64>, m: &DMatrix<f64>) -> DMatrix<f64> {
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

    pub(super) fn geometry(&self, q: &DVector<f64>) -> Geometry {
        let theta = mul_vec(&self.phi, q);
        let (cos, sin) = (theta.map(f64::cos), theta.map(f64::sin));
        let x = mul_vec(&self.grid.int, &cos);
        let y = mul_vec(&self.grid.int, &sin);
        let jx = -mul(&self.grid.int, &scale_rows(&sin, &self.phi));
        let jy = mul(&self.grid.int, &scale_rows(&cos, &self.phi));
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
    pub(super) fn constraints(&self, q: &DVector<f64>) -> (DVector<f64>, DMatrix<f64>) {
        let theta = mul_vec(&self.phi, q);
        self.constraints_at(&theta.map(f64::cos), &theta.map(f64::sin))
    }

    /// [`Model::constraints`] from $\cos\theta$ and $\sin\theta$ on the grid: $g = (\int\cos\theta - L_x,
    /// \int\sin\theta)$ and its rows $G = (-\int\sin\theta\,\phi_k, \int\cos\theta\,\phi_k)$.
    fn constraints_at(&self, c: &DVector<f64>, s: &DVector<f64>) -> (DVector<f64>, DMatrix<f64>) {
        let g = DVector::from_vec(vec![self.end.dot(c) - self.lx, self.end.dot(s)]);
        let rows = [
            mul_tr_vec(&self.phi, &(-s.component_mul(&self.end))),
            mul_tr_vec(&self.phi, &c.component_mul(&self.end)),
        ];
        (g, DMatrix::from_fn(2, self.nb, |r, k| rows[r][k]))
    }

    /// The sheet at `q` (on the constraint manifold) must stay inside the chamber (at time `t`
    /// of a run): [`inside_the_chamber`] on the grid.
    pub(super) fn inside(&self, q: &DVector<f64>, t: Option<f64>) -> Result<(), Error> {
        let geo = self.geometry(q);
        let points = geo.x.iter().copied().zip(geo.y.iter().copied());
        inside_the_chamber("nonlinear dynamics", points, self.lx, self.ly, t)
    }

    pub(super) fn node_positions(&self, geo: &Geometry) -> Vec<(f64, f64)> {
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

    pub(super) fn fluid_terms_on(
        &self,
        geo: &Geometry,
        qd: &DVector<f64>,
    ) -> Result<FluidTerms, Error> {
        let xs = self.node_positions(geo);
        let mut grads = KernelGradients::default();
        // faer's partial-pivoting LU and its blocked triangular solves (nalgebra's unblocked
        // ones were a seventh of a right-hand side at 47-63 nodes).
        let a = self.panels.matrix(&xs, Some(&mut grads));
        let lu = faer_call(|| {
            faer::Mat::<f64>::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)]).partial_piv_lu()
        });
        let singular = || Error::Singular {
            what: "nonlinear dynamics",
            matrix: "fluid operator",
        };
        // A^-1 f (or A^-T f), every column.
        let solve = |f: &DMatrix<f64>, transpose: bool| {
            use faer::linalg::solvers::Solve;
            let mut x = faer::Mat::<f64>::from_fn(f.nrows(), f.ncols(), |i, j| f[(i, j)]);
            faer_call(|| match transpose {
                false => lu.solve_in_place(x.as_mut()),
                true => lu.solve_transpose_in_place(x.as_mut()),
            });
            let out = DMatrix::from_fn(f.nrows(), f.ncols(), |i, j| x[(i, j)]);
            match out.iter().all(|v| v.is_finite()) {
                true => Ok(out),
                false => Err(singular()),
            }
        };
        let column = |v: DVector<f64>| DMatrix::from_column_slice(v.len(), 1, v.as_slice());
        let e = mul(&self.to_nodes, &geo.eta);
        let flux_v = mul_tr_vec(&geo.eta, &self.end);
        let flux: Vec<f64> = flux_v.iter().copied().collect();
        let psi = solve(
            &self.panels.rhs(&xs, &mul(&self.int_nodes, &geo.eta), &flux),
            false,
        )?;
        let mu = self.panels.mu_from_psi(&xs, &psi, &flux);
        let mass = -mul_tr(&e, &scale_rows(&self.wf, &mu));
        // The actual motion.
        let (psi_v, mu_v, u) = (mul_vec(&psi, qd), mul_vec(&mu, qd), mul_vec(&e, qd));
        let q1v = flux_v.dot(qd);
        let thd = mul_vec(&self.phi, qd);
        let (xd, yd) = (mul_vec(&geo.jx, qd), mul_vec(&geo.jy, qd));
        let t_xdot = geo.cos.component_mul(&xd) + geo.sin.component_mul(&yd);
        // The shape derivative, matrix-free: each mode's column of d eta, dA psi and dpsi is
        // met only in a product with qd or in a dot product with one of a few vectors, so those
        // are taken instead, through transposes (a vector's work for each, not N_b columns').
        // The columns, for the record (m: the shape moving along phi_m, k: the mode):
        // n_int = n . int_0^s phi_m thetadot t (symmetric in the two modes' roles),
        // (d_m eta) qd = -t_xdot phi_m - n_int, D_qd eta_k = -thetadot t . J_k - n_int,
        // d_m psi = A^-1 d_m f with d_m f = rhs(int (d_m eta) qd, dq1_m) + dx_m Q(1)/L_x
        // - d_m A psi_v, d_m mu = mu_from_psi(d_m psi, dq1_m) + x_moment(dx_m, psi_v)/L_x.
        // n_int^T v:
        let n_int_tr = |v: &DVector<f64>| {
            let a = mul_tr_vec(&self.grid.int, &geo.cos.component_mul(v));
            let b = mul_tr_vec(&self.grid.int, &geo.sin.component_mul(v));
            let r = geo.sin.component_mul(&a) - geo.cos.component_mul(&b);
            mul_tr_vec(&self.phi, &thd.component_mul(&r))
        };
        // ((d eta) qd)^T v and (D_qd eta)^T v, given n_int^T v.
        let d_eta_qd_tr = |v: &DVector<f64>, n: &DVector<f64>| {
            -mul_tr_vec(&self.phi, &t_xdot.component_mul(v)) - n
        };
        let d_eta_dir_tr = |v: &DVector<f64>, n: &DVector<f64>| {
            let w = thd.component_mul(v);
            -(mul_tr_vec(&geo.jx, &geo.cos.component_mul(&w))
                + mul_tr_vec(&geo.jy, &geo.sin.component_mul(&w)))
                - n
        };
        let n_end = n_int_tr(&self.end);
        let dq1 = d_eta_qd_tr(&self.end, &n_end);
        let flux_rate = d_eta_dir_tr(&self.end, &n_end).dot(qd);
        // (to_nodes X)^T w = X^T (to_nodes^T w): the nodes' weighted jumps moved to the grid.
        let wmu = mul_tr_vec(&self.to_nodes, &self.wf.component_mul(&mu_v));
        let n_wmu = n_int_tr(&wmu);
        // dmu qd = mu_from_psi(dpsi qd, dq1 . qd) + x_moment(dx qd, psi_v)/L_x, with
        // dpsi qd = A^-1 (df qd) and n_int qd = C int(thd S thd) - S int(thd C thd).
        let th2 = thd.component_mul(&thd);
        let n_qd = geo
            .cos
            .component_mul(&mul_vec(&self.grid.int, &geo.sin.component_mul(&th2)))
            - geo
                .sin
                .component_mul(&mul_vec(&self.grid.int, &geo.cos.component_mul(&th2)));
        let d_eta_qd_qd = -t_xdot.component_mul(&thd) - n_qd;
        let (dx_qd, dy_qd) = (mul_vec(&self.to_nodes, &xd), mul_vec(&self.to_nodes, &yd));
        let dq1_qd = dq1.dot(qd);
        let mut df_qd = self.panels.rhs(
            &xs,
            &column(mul_vec(&self.int_nodes, &d_eta_qd_qd)),
            &[dq1_qd],
        );
        df_qd += column(dx_qd.scale(q1v / self.lx))
            - grads.apply(&column(dx_qd.clone()), &column(dy_qd), &psi_v);
        let dpsi_qd = solve(&df_qd, false)?;
        let mut mu_rate = self
            .panels
            .mu_from_psi(&xs, &dpsi_qd, &[dq1_qd])
            .column(0)
            .into_owned();
        let moment_qd = self
            .panels
            .x_moment(dx_qd.iter().copied(), psi_v.iter().copied());
        mu_rate.add_scalar_mut(moment_qd / self.lx);
        // dmu^T wu = dpsi^T z + c dq1 + sigma x_moment(dx_m, psi_v)/L_x by the adjoint of
        // mu_from_psi (sigma = sum wu), and dpsi^T z = df^T A^-T z.
        let wu = self.wf.component_mul(&u);
        let (z, c) = self.panels.mu_adjoint(&xs, &wu);
        let y = solve(&column(z), true)?.column(0).into_owned();
        let (rx, ry) = grads.adjoint(&psi_v, &y);
        let x_dot_y: f64 = xs.iter().zip(y.iter()).map(|(p, v)| p.0 * v).sum();
        let iy = mul_tr_vec(&self.int_nodes, &y);
        let df_tr_y = -d_eta_qd_tr(&iy, &n_int_tr(&iy))
            + dq1.scale(x_dot_y / self.lx)
            + mul_tr_vec(
                &geo.jx,
                &mul_tr_vec(&self.to_nodes, &(y.scale(q1v / self.lx) - rx)),
            )
            - mul_tr_vec(&geo.jy, &mul_tr_vec(&self.to_nodes, &ry));
        // The moments x_moment(dx_m, psi_v), all modes: dx^T psi_v times the weight.
        let moments = mul_tr_vec(&geo.jx, &mul_tr_vec(&self.to_nodes, &psi_v));
        let dmu_tr_wu = df_tr_y
            + dq1.scale(c)
            + moments.scale(self.panels.moment_weight() * wu.sum() / self.lx);
        let energy_gradient = -d_eta_qd_tr(&wmu, &n_wmu) - dmu_tr_wu;
        let mass_rate =
            -d_eta_dir_tr(&wmu, &n_wmu) - mul_tr_vec(&e, &self.wf.component_mul(&mu_rate));
        // Bernoulli: the mean tangential velocity relative to the sheet's own.
        let theta = mul_vec(&self.phi_nodes, &geo.q);
        let normals: Vec<(f64, f64)> = theta.iter().map(|t| (-t.sin(), t.cos())).collect();
        let kappa: Vec<f64> = mul_vec(&self.dphi_nodes, &geo.q).iter().copied().collect();
        let vt = self
            .panels
            .mean_tangential_velocity(&grads, &normals, &kappa, &psi_v, q1v);
        let own = mul_vec(&self.to_nodes, &t_xdot);
        let slip = self.panels.strength(&psi_v).component_mul(&(vt - own));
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
    pub(super) fn sheet_mass(&self, geo: &Geometry) -> DMatrix<f64> {
        mul_tr(&geo.jx, &scale_rows(&self.w, &geo.jx))
            + mul_tr(&geo.jy, &scale_rows(&self.w, &geo.jy))
    }

    /// Bending energy $\frac12 q^TKq$.
    pub fn bending(&self, q: &DVector<f64>) -> f64 {
        0.5 * q.dot(&self.k.component_mul(q))
    }

    /// The right-hand side and everything derived from the state $(q, \dot q)$.
    pub fn evaluate(&self, q: &DVector<f64>, qd: &DVector<f64>) -> Result<Evaluation, Error> {
        let nb = self.nb;
        if q.len() != nb || qd.len() != nb || q.iter().chain(qd.iter()).any(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                what: "nonlinear dynamics",
                quantity: "state (the step diverged: reduce dt)",
                t: None,
            });
        }
        let geo = self.geometry(q);
        let fl = self.fluid_terms_on(&geo, qd)?;
        let ms = self.sheet_mass(&geo);
        let thd = mul_vec(&self.phi, qd);
        let th2 = thd.component_mul(&thd);
        let acx = -mul_vec(&self.grid.int, &th2.component_mul(&geo.cos));
        let acy = -mul_vec(&self.grid.int, &th2.component_mul(&geo.sin));
        let cs = mul_tr_vec(&geo.jx, &self.w.component_mul(&acx))
            + mul_tr_vec(&geo.jy, &self.w.component_mul(&acy));
        let (g, gm) = self.constraints_at(&geo.cos, &geo.sin);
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
    pub(super) fn midpoint(&self, q: &DVector<f64>, qd: &DVector<f64>) -> (f64, f64) {
        let theta = &self.phi * q;
        let thd = &self.phi * qd;
        let y = &self.grid.int * theta.map(f64::sin);
        let yd = &self.grid.int * theta.map(f64::cos).component_mul(&thd);
        (self.mid.dot(&y), self.mid.dot(&yd))
    }

    /// Project $q$ onto $g = 0$ (Gauss–Newton) and $\dot q$ onto $G\dot q = 0$.
    pub(super) fn project(&self, q: &mut DVector<f64>, qd: &mut DVector<f64>) -> Result<(), Error> {
        let step = |gm: &DMatrix<f64>, r: &DVector<f64>| -> Result<DVector<f64>, Error> {
            let ggt = gm * gm.transpose();
            let l = ggt.cholesky().ok_or_else(degenerate_constraints)?.solve(r);
            Ok(gm.transpose() * l)
        };
        for _ in 0..3 {
            let (g, gm) = self.constraints(q);
            *q -= step(&gm, &g)?;
        }
        let (g, gm) = self.constraints(q);
        let converged = g.amax() <= 1e-10 * self.lx; // false for NaN too
        if !converged {
            return Err(Error::NoConvergence {
                what: "nonlinear dynamics",
                quantity: "the constraint projection (3 Gauss-Newton steps: reduce dt)",
                t: None,
                residual: g.amax(),
                tolerance: 1e-10 * self.lx,
            });
        }
        *qd -= step(&gm, &(&gm * &*qd))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::finite::dynamics::*;

    use crate::linalg::tangent_basis;

    use crate::{Chamber, Excess, InitialVolume};
    use nalgebra::DVector;

    use super::super::testing::*;
    use super::*;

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
}
