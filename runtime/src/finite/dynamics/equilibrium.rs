//! The discrete equilibrium holding a volume difference, and the linearized spectrum about a
//! state (the stepper's top frequency, the growth rate in the same basis).

use crate::finite::inertia::Pencil;
use crate::finite::statics::Elastica;
use crate::linalg::tangent_basis;
use crate::Error;
use nalgebra::{DMatrix, DVector};

use super::model::{degenerate_constraints, Model};

impl Model {
    /// The discrete equilibrium in this basis holding $v_{du} = $ `v0`:
    /// $Kq + G^T\Lambda + p_{ud}\nabla_qA = 0$, $g = 0$, $2A = v_0$ with $A = \int y\cos\theta$,
    /// by Newton (difference Jacobian; no fluid enters) from the cosine projection of `start`
    /// (a Chebyshev elastica): a projected Chebyshev shape is not an equilibrium of the
    /// truncated model (`docs/method/nonlinear-dynamics.md#initial-state`). Returns $q$ and $p_{ud}$.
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
            .ok_or_else(degenerate_constraints)?;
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
    /// `docs/method/nonlinear-dynamics.md#pitfalls`, item 3), the eigenvalues of $Z^T\partial\ddot q/\partial q\,Z$ ascending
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

#[cfg(test)]
mod tests {
    use crate::finite::dynamics::*;
    use crate::finite::statics::Elastica;

    use crate::{Chamber, Excess, InitialVolume};
    use nalgebra::DVector;

    use super::super::testing::*;
    use super::*;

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
