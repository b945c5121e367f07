//! Linear stability at finite Δ by Rayleigh–Ritz (`docs/method/finite-amplitude.md#rayleigh-ritz`): about a buckled elastica
//! $\theta_0$ with $\mathbf F = (F_x, 0)$, perturbations $\hat\theta = \sum_k c_k\cos(k\pi s)$ (natural
//! hinged conditions built in) solve $K c = \mu\,(M_s + M_f/\lambda)\,c$, $\mu = -\sigma^2$, on the
//! null space of the end conditions $\hat x(1) = \hat y(1) = 0$:
//!
//! * $K_{jk} = \int(\phi_j'\phi_k' - F_x\cos\theta_0\,\phi_j\phi_k)$,
//! * $M_{s,jk} = \int(\hat x_j\hat x_k + \hat y_j\hat y_k)$, $\hat x_k = -\int_0^s\sin\theta_0\phi_k$,
//!   $\hat y_k = \int_0^s\cos\theta_0\phi_k$,
//! * $M_{f,jk} = -\int\hat\eta_j\,\mu[\hat\eta_k]$ with the normal displacement
//!   $\hat\eta = -\sin\theta_0\hat x + \cos\theta_0\hat y$ and the fluid operator of
//!   [`super::fluid`].
//!
//! [`Kinematics::Consistent`] uses $u_n = \sigma\hat\eta$; [`Kinematics::Printed`] the appendix's
//! $\partial\phi/\partial n = \sigma\hat y\cos\theta_0$, kept to measure what the printed form changes.
//!
//! ```
//! use fluttering_runtime::finite::stability::{FiniteProblem, Kinematics, Resolution};
//! use fluttering_runtime::small::stability::About;
//! use fluttering_runtime::Excess;
//! // Assembled once per (Delta, L_y); each lambda is then one small eigen-solve.
//! let p = FiniteProblem::new(Excess::new(0.1)?, 2.0, About::First, Resolution::STABILITY, Kinematics::Consistent)?;
//! let (a, b) = (p.at(0.1)?.rate, p.at(10.0)?.rate);
//! assert!(a < b); // omega grows with the mass ratio
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use super::chebyshev::Grid;
use super::fluid::FluidOperator;
use super::inertia::Pencil;
use super::sheet::elastica_inside;
use super::statics::Elastica;
use crate::linalg::{pencil_error_bounds, tangent_basis, MAX_SWEEPS};
use crate::{About, Chamber, Error, Excess};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Which linearized kinematic condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kinematics {
    /// $\partial\phi/\partial n = \sigma(\hat y\cos\theta_0 - \hat x\sin\theta_0)$.
    Consistent,
    /// The appendix's $\sigma\hat y + \hat\phi_x y_x = \hat\phi_y$, i.e. $\sigma\hat y\cos\theta_0$.
    Printed,
}

pub use super::resolution::Resolution;

/// The result: eigenvalues ascending in $\mu$, and the principal mode.
#[derive(Clone, Debug)]
pub struct FiniteSpectrum {
    /// All $\mu = -\sigma^2$, ascending.
    pub mu: Vec<f64>,
    /// $\mu$ of the principal mode: $-\sigma^2$ about mode 2, $\omega^2$ about mode 1.
    pub principal: f64,
    /// $\sigma$ (about mode 2) or $\omega$ (about mode 1).
    pub rate: f64,
    /// $\hat y(s)$ of the principal mode at 41 points $s = i/40$, normalized as the paper.
    pub shape: Vec<(f64, f64)>,
    /// The principal eigenvalue's relative error bound from its residual in the pencil's own
    /// norm ([`crate::linalg::pencil_error_bounds`]); refused above 1e-8.
    pub residual: f64,
    /// $\max|M_f - M_f^T|/\max|M_f|$ of the discrete added mass before symmetrization: round-off
    /// for the consistent kinematics (reciprocity), O(Delta) for the printed one.
    pub mass_asymmetry: f64,
    /// Compressibility $\hat v_{du}/\hat{\bar p}_{ud}$ of the principal mode; `None` where the
    /// mean pressure difference vanishes (first-mode oscillations).
    pub beta: Option<f64>,
    /// Cosine coefficients $c_k$ of $\hat\theta$ of the principal mode, normalized as `shape`.
    pub coefficients: DVector<f64>,
}

/// The lambda-independent parts of the Rayleigh–Ritz problem at one $(\Delta, L_y)$: the base
/// state, the reduced stiffness and the reduced sheet and fluid masses. The fluid operator and
/// $M_f$ do not depend on $\lambda$, so a sweep in $\lambda$ costs one small eigen-solve each.
#[derive(Clone, Debug)]
pub struct FiniteProblem {
    about: About,
    grid: Grid,
    z: DMatrix<f64>,
    yh: DMatrix<f64>,
    /// Normal displacement and potential jump of each basis function on the fluid nodes,
    /// with the nodes' weights and cos(theta_0): for beta of the eigenmode.
    eta_nodes: DMatrix<f64>,
    mu_nodes: DMatrix<f64>,
    fluid_w: Vec<f64>,
    /// The fluid operator and the unit normals $(-\sin\theta_0, \cos\theta_0)$ at its nodes:
    /// for beta and the eigenmodes' fields.
    op: FluidOperator,
    normals: Vec<(f64, f64)>,
    /// The reference point of the pressure, $((1 - \Delta)/2, -L_y/2)$.
    reference: (f64, f64),
    kr: DMatrix<f64>,
    msr: DMatrix<f64>,
    mfr: DMatrix<f64>,
    mass_asymmetry: f64,
}

impl FiniteProblem {
    /// Assemble for `about` at excess length `delta` and chamber height `ly`.
    pub fn new(
        delta: Excess,
        ly: f64,
        about: About,
        res: Resolution,
        kin: Kinematics,
    ) -> Result<FiniteProblem, Error> {
        let ly = crate::params::positive("L_y", ly)?;
        let res = res.check_stability()?;
        let base = Elastica::mode(delta, about.mode(), res.grid)?;
        let lx = 1.0 - delta.get();
        elastica_inside("finite stability", &base, ly)?;
        let grid = Grid::new((4 * res.modes).clamp(96, 256));
        let n1 = grid.len();
        let nb = res.modes;
        let th = DVector::from_iterator(n1, grid.s.iter().map(|&s| base.angle(s)));
        let (sn, cs) = (th.map(f64::sin), th.map(f64::cos));
        let phi = DMatrix::from_fn(n1, nb, |i, k| (k as f64 * PI * grid.s[i]).cos());
        let dphi = DMatrix::from_fn(n1, nb, |i, k| {
            -(k as f64 * PI) * (k as f64 * PI * grid.s[i]).sin()
        });
        let xh = -(&grid.int * DMatrix::from_fn(n1, nb, |i, k| sn[i] * phi[(i, k)]));
        let yh = &grid.int * DMatrix::from_fn(n1, nb, |i, k| cs[i] * phi[(i, k)]);
        let eta = DMatrix::from_fn(n1, nb, |i, k| -sn[i] * xh[(i, k)] + cs[i] * yh[(i, k)]);
        let fluid_input = match kin {
            Kinematics::Consistent => eta.clone(),
            Kinematics::Printed => DMatrix::from_fn(n1, nb, |i, k| cs[i] * yh[(i, k)]),
        };
        let w = DVector::from_column_slice(&grid.w);
        let gram = |a: &DMatrix<f64>, b: &DMatrix<f64>| {
            DMatrix::from_fn(nb, nb, |j, k| {
                (0..n1).map(|i| w[i] * a[(i, j)] * b[(i, k)]).sum::<f64>()
            })
        };
        let fx = base.fx0;
        let k_mat = gram(&dphi, &dphi)
            - gram(
                &DMatrix::from_fn(n1, nb, |i, k| fx * cs[i] * phi[(i, k)]),
                &phi,
            );
        let ms = gram(&xh, &xh) + gram(&yh, &yh);
        // Fluid: mu[u_n] on the graded nodes, u_n interpolated from the Chebyshev grid.
        let op = FluidOperator::new(|s| base.position(s), lx, ly, res.panels, 6.0)?;
        let wf = op.weights();
        let to_nodes = grid.interpolation_matrix(&op.s);
        let mu_nodes = jumps(&op, &grid, &to_nodes, &fluid_input)?;
        let eta_nodes = &to_nodes * &eta;
        let mut mf = DMatrix::from_fn(nb, nb, |j, k| {
            -(0..wf.len())
                .map(|i| wf[i] * eta_nodes[(i, j)] * mu_nodes[(i, k)])
                .sum::<f64>()
        });
        let mass_asymmetry = (&mf - mf.transpose()).amax() / mf.amax();
        if kin == Kinematics::Consistent {
            mf = (&mf + mf.transpose()) * 0.5;
        }
        // End conditions x_hat(1) = y_hat(1) = 0: null space of G by SVD and a completed basis.
        let g = DMatrix::from_fn(2, nb, |r, k| {
            if r == 0 {
                xh[(n1 - 1, k)]
            } else {
                yh[(n1 - 1, k)]
            }
        });
        let (u, singular_values) = g
            .transpose()
            .try_svd(true, false, f64::EPSILON, MAX_SWEEPS)
            .and_then(|svd| Some((svd.u?, svd.singular_values)))
            .ok_or(Error::NotConverged {
                what: "finite stability: SVD of the end conditions",
                iterations: MAX_SWEEPS,
            })?;
        let smax = singular_values.max();
        let mut order: Vec<usize> = (0..singular_values.len()).collect();
        order.sort_by(|&a, &b| singular_values[b].total_cmp(&singular_values[a]));
        let rank = singular_values
            .iter()
            .filter(|&&s| s > 1e-12 * smax)
            .count();
        let range = DMatrix::from_fn(nb, rank, |r, c| u[(r, order[c])]);
        let z = tangent_basis(&range);
        let sym = |m: DMatrix<f64>| (&m + m.transpose()) * 0.5;
        let normals =
            op.s.iter()
                .map(|&s| {
                    let (sn, cs) = base.angle(s).sin_cos();
                    (-sn, cs)
                })
                .collect();
        Ok(FiniteProblem {
            about,
            op,
            normals,
            reference: (lx / 2.0, -ly / 2.0),
            eta_nodes,
            mu_nodes,
            fluid_w: wf,
            kr: sym(z.transpose() * &k_mat * &z),
            msr: sym(z.transpose() * &ms * &z),
            mfr: sym(z.transpose() * &mf * &z),
            z,
            yh,
            grid,
            mass_asymmetry,
        })
    }

    /// The spectrum at mass ratio `lambda`.
    pub fn at(&self, lambda: f64) -> Result<FiniteSpectrum, Error> {
        let lambda = crate::params::positive("lambda", lambda)?;
        let pencil = Pencil::new(&self.kr, &self.msr, &self.mfr, lambda, "finite stability")?;
        let pairs: Vec<(f64, DVector<f64>)> = (0..pencil.nu.len())
            .map(|i| (pencil.nu[i], &self.z * pencil.vectors.column(i)))
            .collect();
        let index = match self.about {
            About::Second => (!pairs.is_empty()).then_some(0),
            About::First => pairs.iter().position(|p| p.0 > 0.0),
        }
        .ok_or(Error::NoPrincipalMode {
            what: "finite stability",
            about: self.about,
        })?;
        // The principal eigenvalue as the Rayleigh quotient of its vector (its error quadratic
        // in the vector's), and its certificate: the error estimate in the pencil's own norm.
        let x = &pencil.vectors;
        let mass = &self.msr * pencil.scale.sheet + &self.mfr * pencil.scale.fluid;
        let kx = crate::linalg::mul(&self.kr, x);
        let mut nu: Vec<f64> = pencil.nu.iter().copied().collect();
        nu[index] = x.column(index).dot(&kx.column(index))
            / x.column(index).dot(&(&mass * x.column(index)));
        let residual = pencil_error_bounds(&kx, &mass, &nu, x, "finite stability")?[index];
        let principal = &(nu[index], pairs[index].1.clone());
        if residual.is_nan() || residual > crate::small::stability::ERROR_BOUND {
            return Err(Error::CertificateFailed {
                what: "finite stability",
                quantity: "the principal eigenvalue's relative error bound",
                value: residual,
                bound: crate::small::stability::ERROR_BOUND,
            });
        }
        let rate = pencil.scale.rate(principal.0);
        // beta = v_hat/pbar_hat: v_hat = 2 int eta ds, pbar = int (p_u - p_d) dx along the sheet
        // with p_u - p_d = -(sigma^2/lambda) mu[eta] = (mu_eig/lambda) mu[eta], mu_eig/lambda =
        // nu s/lambda.
        let nu_l = principal.0 * pencil.scale.fluid;
        let eta = &self.eta_nodes * &principal.1;
        let mu = &self.mu_nodes * &principal.1;
        let v: f64 = (0..eta.len()).map(|i| 2.0 * self.fluid_w[i] * eta[i]).sum();
        let pbar: f64 = (0..eta.len())
            .map(|i| self.fluid_w[i] * self.normals[i].1 * nu_l * mu[i])
            .sum();
        let scale: f64 = (0..eta.len())
            .map(|i| self.fluid_w[i] * (nu_l * mu[i]).abs())
            .sum();
        let beta = (pbar.abs() > 1e-10 * scale).then(|| v / pbar);
        let yhat = &self.yh * &principal.1;
        let norm = self
            .grid
            .interpolate(&yhat, self.about.normalization_point());
        let coefficients = &principal.1 / norm;
        let shape = (0..=40)
            .map(|i| i as f64 / 40.0)
            .map(|s| (s, self.grid.interpolate(&yhat, s) / norm))
            .collect();
        Ok(FiniteSpectrum {
            mu: nu.iter().map(|v| v * pencil.scale.sheet).collect(),
            principal: principal.0 * pencil.scale.sheet,
            rate,
            shape,
            mass_asymmetry: self.mass_asymmetry,
            beta,
            coefficients,
            residual,
        })
    }

    /// The sheet's points at the fluid nodes (the base shape).
    pub fn sheet(&self) -> &[(f64, f64)] {
        &self.op.x
    }

    /// The flow and pressure of the principal eigenmode of `spectrum` (computed by [`Self::at`]
    /// at this `lambda`) at `points` in the chamber, off the sheet, with the convention of
    /// [`crate::small::fields::grid`]: $\phi$, $u$, $v$ per unit $\sigma$ ($u_n = \hat\eta$), and
    /// $p = -(\sigma^2/\lambda)[\phi - \phi(\mathbf x_{ref})]$ with the reference point
    /// $((1 - \Delta)/2, -L_y/2)$ of `docs/method/finite-amplitude.md#model-and-conventions` (the potential's constant is arbitrary
    /// here, unlike the small-amplitude Fourier solution). Accurate a few panel lengths away from
    /// the sheet; closer, the nodes' quadrature of the double layer is not.
    pub fn fields(
        &self,
        spectrum: &FiniteSpectrum,
        lambda: f64,
        points: &[(f64, f64)],
    ) -> Vec<crate::small::fields::FieldPoint> {
        let mu_jump = &self.mu_nodes * &spectrum.coefficients;
        let sigma2 = -spectrum.principal;
        let layer = self.op.double_layer(mu_jump.as_slice(), &self.normals);
        let (phi_ref, _) = layer.at(self.reference);
        // Each point is independent: evaluated on rayon's threads, collected in order (the
        // same values as one thread).
        use rayon::prelude::*;
        points
            .par_iter()
            .map(|&(x, y)| {
                let (phi, [u, v]) = layer.at((x, y));
                crate::small::fields::FieldPoint {
                    x,
                    y,
                    phi,
                    u,
                    v,
                    p: -sigma2 / lambda * (phi - phi_ref),
                }
            })
            .collect()
    }
}

/// $\mu$ on the nodes of `op` for each column of `un` (normal velocities on `grid`): the fluxes
/// $Q = \int_0^s u_n$ integrated on the grid, taken to the nodes by `to_nodes` (the grid's
/// [`Grid::interpolation_matrix`] at the nodes), and solved for all columns at once.
pub(crate) fn jumps(
    op: &FluidOperator,
    grid: &Grid,
    to_nodes: &DMatrix<f64>,
    un: &DMatrix<f64>,
) -> Result<DMatrix<f64>, Error> {
    let q = &grid.int * un;
    let q1: Vec<f64> = q.row(q.nrows() - 1).iter().copied().collect();
    op.mu_columns(&(to_nodes * &q), &q1).ok_or(Error::Singular {
        what: "finite stability",
        matrix: "fluid operator",
    })
}

/// Rayleigh–Ritz linear stability at finite Δ about `about` (one $\lambda$).
pub fn rayleigh_ritz(
    delta: Excess,
    chamber: Chamber,
    about: About,
    res: Resolution,
    kin: Kinematics,
) -> Result<FiniteSpectrum, Error> {
    FiniteProblem::new(delta, chamber.ly(), about, res, kin)?.at(chamber.lambda())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::small::matrices::ModalMatrices;
    use crate::Truncation;

    /// The rate's limits are in [`crate::reference`]; beta stays finite there too.
    #[test]
    fn beta_is_finite_at_extreme_mass_ratios() {
        let res = Resolution {
            modes: 6,
            panels: 32,
            grid: 32,
        };
        let d = Excess::new(0.3).unwrap();
        let p = FiniteProblem::new(d, 2.0, About::Second, res, Kinematics::Consistent).unwrap();
        for lambda in [1e-300, f64::MIN_POSITIVE / 4.0, 1e300, f64::MAX] {
            assert!(
                p.at(lambda).unwrap().beta.is_some_and(f64::is_finite),
                "{lambda:e}"
            );
        }
    }

    #[test]
    fn compressibility_approaches_the_small_amplitude_value() {
        for lambda in [0.1, 10.0] {
            let m = ModalMatrices::new(
                Truncation::with_fluid_modes(32, 512).unwrap(),
                Chamber::new(lambda, 2.0).unwrap(),
            );
            let s = crate::small::stability::Spectrum::new(
                &m,
                About::Second,
                Excess::new(0.01).unwrap(),
            )
            .unwrap();
            let small =
                crate::small::stability::compressibility(&m, s.principal().unwrap()).unwrap();
            let fin = rayleigh_ritz(
                Excess::new(1e-3).unwrap(),
                Chamber::new(lambda, 2.0).unwrap(),
                About::Second,
                Resolution::STABILITY,
                Kinematics::Consistent,
            )
            .unwrap();
            let b = fin.beta.unwrap();
            assert!(
                ((b - small) / small).abs() < 2e-2,
                "lambda={lambda}: {b} vs {small}"
            );
            let first = rayleigh_ritz(
                Excess::new(0.01).unwrap(),
                Chamber::new(lambda, 2.0).unwrap(),
                About::First,
                Resolution::STABILITY,
                Kinematics::Consistent,
            )
            .unwrap();
            assert!(
                first.beta.is_none(),
                "first-mode oscillation carries no mean pressure"
            );
        }
    }

    #[test]
    fn eigenmode_fields() {
        let lambda = 0.1;
        let about = About::Second;
        let p = FiniteProblem::new(
            Excess::new(1e-3).unwrap(),
            2.0,
            about,
            Resolution::STABILITY,
            Kinematics::Consistent,
        )
        .unwrap();
        let spec = p.at(lambda).unwrap();
        // (1) The net flux through the sheet, int eta ds, returns through y = +-Ly/2.
        let rule = crate::quadrature::unit_rule(40);
        let lx = 1.0 - 1e-3;
        let top: Vec<(f64, f64)> = rule.iter().map(|&(x, _)| (lx * x, 1.0)).collect();
        let across: f64 = p
            .fields(&spec, lambda, &top)
            .iter()
            .zip(&rule)
            .map(|(f, (_, w))| lx * w * f.v)
            .sum();
        let eta = &p.eta_nodes * &spec.coefficients;
        let through: f64 = (0..eta.len()).map(|i| p.fluid_w[i] * eta[i]).sum();
        assert!(
            (across - through).abs() < 1e-9 * through.abs(),
            "flux {across} vs {through}"
        );
        // (2) Delta -> 0: the small-amplitude eigenmode's flow (N = 32, M = 512), to O(Delta)
        // (measured: relative differences 7e-4 to 3.4e-3 at Delta = 1e-3).
        let m = ModalMatrices::new(
            Truncation::with_fluid_modes(32, 512).unwrap(),
            Chamber::new(lambda, 2.0).unwrap(),
        );
        let mode = crate::small::stability::Spectrum::new(&m, about, Excess::new(1e-3).unwrap())
            .unwrap()
            .principal()
            .unwrap()
            .clone();
        let c = crate::Coefficients::new(Truncation::with_fluid_modes(32, 512).unwrap());
        let flow = crate::small::fields::Flow::new(&c, 2.0, &mode.amplitudes);
        let pts = [(0.3, 0.5), (0.6, -0.4), (0.1, 0.9), (0.8, -0.8)];
        let fin = p.fields(&spec, lambda, &pts);
        for (f, &(x, y)) in fin.iter().zip(&pts) {
            let side = if y > 0.0 {
                crate::small::fields::Side::Upper
            } else {
                crate::small::fields::Side::Lower
            };
            let [u, v] = flow.velocity(x, y, side);
            let scale = u.hypot(v);
            let err = (f.u - u).hypot(f.v - v) / scale;
            assert!(err < 1e-2, "({x}, {y}): ({}, {}) vs ({u}, {v})", f.u, f.v);
        }
        // The pressure vanishes at the reference point and follows -(sigma^2/lambda) phi.
        let r = p.fields(&spec, lambda, &[(lx / 2.0, -1.0)]);
        assert!(r[0].p.abs() < 1e-12);
    }

    #[test]
    fn bad_input_is_a_typed_error() {
        let d = Excess::new(0.1).unwrap();
        // A chamber lower than the sheet's excursion.
        assert!(FiniteProblem::new(
            d,
            0.05,
            About::First,
            Resolution::STABILITY,
            Kinematics::Consistent
        )
        .is_err());
        assert!(FiniteProblem::new(
            d,
            f64::NAN,
            About::First,
            Resolution::STABILITY,
            Kinematics::Consistent
        )
        .is_err());
        let p = FiniteProblem::new(
            d,
            2.0,
            About::Second,
            Resolution::STABILITY,
            Kinematics::Consistent,
        )
        .unwrap();
        assert!(p.at(-1.0).is_err() && p.at(0.3).is_ok());
    }

    #[test]
    fn printed_kinematics_break_reciprocity() {
        let run = |k| {
            rayleigh_ritz(
                Excess::new(0.1).unwrap(),
                Chamber::new(0.01, 2.0).unwrap(),
                About::First,
                Resolution::STABILITY,
                k,
            )
            .unwrap()
        };
        let (c, p) = (run(Kinematics::Consistent), run(Kinematics::Printed));
        assert!(
            c.mass_asymmetry < 1e-9,
            "consistent: {:e}",
            c.mass_asymmetry
        );
        assert!(p.mass_asymmetry > 1e-3, "printed: {:e}", p.mass_asymmetry);
        // Measured: omega 4.3207 (consistent) against 5.0140 (printed) at Delta = 0.1, lambda = 0.01.
        assert!(p.rate > c.rate);
    }
}
