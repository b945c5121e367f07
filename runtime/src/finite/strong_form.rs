//! Linear stability at finite Δ in strong form (`docs/method/finite-amplitude.md#strong-form`, the paper's appendix
//! LS-finite-Delta with the consistent kinematic condition): the second, independent sheet
//! discretization, by Chebyshev collocation of $\hat\theta$, checked against the Rayleigh–Ritz
//! solve of [`super::stability`].
//!
//! With $\mathbf F = (F_x, 0)$ at rest and $e^{\sigma t}$, the force balance integrates to
//! $\hat F_x(s) = \hat F_x(0) + \sigma^2X(s)$, $\hat F_y(s) = \hat F_y(0) + \sigma^2Y(s)$,
//!
//! $$X = -\int_0^s\hat x - \frac1\lambda\int_0^s\sin\theta_0\,\mu[\hat\eta],\qquad
//!   Y = -\int_0^s\hat y + \frac1\lambda\int_0^s\cos\theta_0\,\mu[\hat\eta],$$
//!
//! and the linearized $\theta'' = -F_x\sin\theta + F_y\cos\theta$ reads
//! $\hat\theta'' + F_x\cos\theta_0\hat\theta + \hat F_x(0)\sin\theta_0 - \hat F_y(0)\cos\theta_0
//! = \sigma^2(Y\cos\theta_0 - X\sin\theta_0)$ at the interior points, with
//! $\hat\theta'(0) = \hat\theta'(1) = 0$ and $\hat x(1) = \hat y(1) = 0$: a generalized
//! eigenproblem $A z = \sigma^2 B z$. The four conditions and the two forces are eliminated
//! first (null-space basis and row projection), which removes $B$'s singular part, and the
//! reduced pencil is solved as the eigenvalues $\nu = 1/\sigma^2$ of $A^{-1}B$. The fluid integrals are done on the
//! graded fluid nodes ([`FluidOperator::antiderivative`]), where $\mu$'s wall-contact
//! singularities are resolved, not on the Chebyshev grid.
//!
//! ```
//! use fluttering_runtime::finite::stability::Resolution;
//! use fluttering_runtime::finite::strong_form::strong_form;
//! use fluttering_runtime::small::stability::About;
//! use fluttering_runtime::{Chamber, Excess};
//! let s = strong_form(Excess::new(0.1)?, Chamber::new(0.1, 2.0)?, About::Second, 48, Resolution::STABILITY)?;
//! assert!((s.rate - 4.72935714872).abs() < 1e-9);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use super::chebyshev::Grid;
use super::fluid::FluidOperator;
use super::inertia::InertiaScale;
use super::sheet::elastica_inside;
use super::stability::{jumps, Resolution};
use super::statics::Elastica;
use crate::linalg::{tangent_basis, MAX_SWEEPS};
use crate::{About, Chamber, Error, Excess};
use nalgebra::{DMatrix, DVector};

/// The strong-form spectrum.
#[derive(Clone, Debug)]
pub struct StrongSpectrum {
    /// The real $\mu = -\sigma^2$ of the finite eigenvalues, ascending.
    pub mu: Vec<f64>,
    /// $\sigma$ (about mode 2) or $\omega$ (about mode 1).
    pub rate: f64,
    /// $\hat y(s)$ of the principal mode at $s = i/40$, normalized as the paper.
    pub shape: Vec<(f64, f64)>,
}

/// The strong-form solve with `degree` Chebyshev intervals for $\hat\theta$ (measured at
/// Delta = 0.1: 3e-10 at 32, 1e-11 at 48 to 64) and the base state and fluid resolution of `res` (its `basis` is
/// not used here). `degree` must be in 8..=256; `res.panels` in 16..=2048.
pub fn strong_form(
    delta: Excess,
    chamber: Chamber,
    about: About,
    degree: usize,
    res: Resolution,
) -> Result<StrongSpectrum, Error> {
    let (lambda, ly) = (chamber.lambda(), chamber.ly());
    if !(8..=256).contains(&degree) {
        return Err(Error::out_of_range(
            "collocation degree",
            degree as f64,
            "in 8..=256",
        ));
    }
    // The strong form has no cosine basis: check the fluid and base against the smallest one.
    let res = Resolution { modes: 4, ..res }.check_stability()?;
    let base = Elastica::mode(delta, about.mode(), res.grid)?;
    elastica_inside("finite stability (strong form)", &base, ly)?;
    let lx = 1.0 - delta.get();
    let grid = Grid::new(degree);
    let n1 = grid.len();
    let (sn, cs): (Vec<f64>, Vec<f64>) = grid.s.iter().map(|&s| base.angle(s).sin_cos()).unzip();
    let xh = -(&grid.int * DMatrix::from_diagonal(&DVector::from_column_slice(&sn)));
    let yh = &grid.int * DMatrix::from_diagonal(&DVector::from_column_slice(&cs));
    let eta = DMatrix::from_fn(n1, n1, |i, j| -sn[i] * xh[(i, j)] + cs[i] * yh[(i, j)]);
    // mu[eta] on the fluid nodes for each nodal unit theta_hat.
    let op = FluidOperator::new(|s| base.position(s), lx, ly, res.panels, 6.0)?;
    let nf = op.s.len();
    let mu = jumps(&op, &grid, &grid.interpolation_matrix(&op.s), &eta)?;
    let anti = op.antiderivative(&grid.s);
    let (snf, csf): (Vec<f64>, Vec<f64>) = op.s.iter().map(|&s| base.angle(s).sin_cos()).unzip();
    let weighted = |w: &[f64]| DMatrix::from_fn(nf, n1, |i, j| w[i] * mu[(i, j)]);
    // X and Y in the units of InertiaScale: the eigenvalues below are then mu/s.
    let scale = InertiaScale::new(lambda);
    let x_big = -(&grid.int * &xh) * scale.sheet - &anti * weighted(&snf) * scale.fluid;
    let y_big = -(&grid.int * &yh) * scale.sheet + &anti * weighted(&csf) * scale.fluid;
    // theta_hat = N w on the null space of the four conditions theta_hat'(0) = theta_hat'(1) =
    // x_hat(1) = y_hat(1) = 0; the interior equations projected (P^T) off the span of the two
    // reaction columns sin(theta_0), -cos(theta_0): the forces drop out, and with them the
    // infinite eigenvalues of the bordered pencil (whose saddle-point Jordan blocks otherwise
    // leave spurious finite ones of size 1/sqrt(eps)).
    let conditions = DMatrix::from_fn(n1, 4, |j, r| match r {
        0 => grid.d1[(0, j)],
        1 => grid.d1[(n1 - 1, j)],
        2 => xh[(n1 - 1, j)],
        _ => yh[(n1 - 1, j)],
    });
    let null = tangent_basis(&conditions);
    let ni = n1 - 2;
    let reactions = DMatrix::from_fn(ni, 2, |i, r| if r == 0 { sn[i + 1] } else { -cs[i + 1] });
    let proj = tangent_basis(&reactions);
    let fx = base.fx0;
    let a_full = DMatrix::from_fn(ni, n1, |i, j| {
        grid.d2[(i + 1, j)] + if j == i + 1 { fx * cs[i + 1] } else { 0.0 }
    });
    let b_full = DMatrix::from_fn(ni, n1, |i, j| {
        cs[i + 1] * y_big[(i + 1, j)] - sn[i + 1] * x_big[(i + 1, j)]
    });
    let a = proj.transpose() * a_full * &null;
    let b = proj.transpose() * b_full * &null;
    let c = a.clone().lu().solve(&b).ok_or(Error::Singular {
        what: "finite stability (strong form)",
        matrix: "static operator (a neutral base state)",
    })?;
    if !c.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite {
            what: "finite stability (strong form)",
            quantity: "operator (is the sheet inside the chamber?)",
            t: None,
        });
    }
    let mut mus: Vec<f64> = nalgebra::Schur::try_new(c, f64::EPSILON, MAX_SWEEPS)
        .ok_or(Error::NotConverged {
            what: "finite stability (strong form): Schur decomposition",
            iterations: MAX_SWEEPS,
        })?
        .complex_eigenvalues()
        .iter()
        .filter(|nu| nu.re != 0.0 && nu.im.abs() <= 1e-8 * nu.norm())
        .map(|nu| -1.0 / nu.re)
        .collect();
    mus.sort_by(f64::total_cmp);
    let principal = match about {
        About::Second => mus.first().copied().filter(|&m| m < 0.0),
        About::First => mus.iter().copied().find(|&m| m > 0.0),
    }
    .ok_or(Error::NoPrincipalMode {
        what: "finite stability (strong form)",
        about,
    })?;
    // The eigenvector: the null vector of A - sigma^2 B (B and mu both in units of s).
    let svd = (&a + &b * principal)
        .try_svd(false, true, f64::EPSILON, MAX_SWEEPS)
        .ok_or(Error::NotConverged {
            what: "finite stability (strong form): SVD of the eigenvector",
            iterations: MAX_SWEEPS,
        })?;
    let v_t = svd.v_t.ok_or(Error::NotConverged {
        what: "finite stability (strong form): SVD",
        iterations: MAX_SWEEPS,
    })?;
    let k = svd.singular_values.imin();
    let theta = &null * v_t.row(k).transpose();
    let yhat = &yh * &theta;
    let norm = grid.interpolate(&yhat, about.normalization_point());
    let shape = (0..=40)
        .map(|i| i as f64 / 40.0)
        .map(|s| (s, grid.interpolate(&yhat, s) / norm))
        .collect();
    Ok(StrongSpectrum {
        mu: mus.iter().map(|m| m * scale.sheet).collect(),
        rate: scale.rate(principal),
        shape,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::finite::stability::{rayleigh_ritz, Kinematics};

    /// Measured (strong form, degree 64, against Rayleigh–Ritz with 64 cosines, fluid n = 256):
    /// sigma 4.72935714865 vs 4.72935715093 (rel 4.8e-10) at Delta = 0.1, lambda = 0.1;
    /// 15.8694955008 vs ...5025 (1.1e-10) at 0.01, 10; omega 12.5754120726 vs ...0795 (5.5e-10);
    /// 32.9698934972 vs ...4965 (2.3e-11).
    #[test]
    fn agrees_with_rayleigh_ritz() {
        for about in [About::Second, About::First] {
            for (delta, lambda) in [(0.1, 0.1), (0.01, 10.0)] {
                let (d, ch) = (
                    Excess::new(delta).unwrap(),
                    Chamber::new(lambda, 2.0).unwrap(),
                );
                let res = Resolution {
                    modes: 64,
                    panels: 256,
                    grid: 64,
                };
                let rr = rayleigh_ritz(d, ch, about, res, Kinematics::Consistent).unwrap();
                let sf = strong_form(d, ch, about, 64, res).unwrap();
                let rel = (sf.rate - rr.rate).abs() / rr.rate;
                assert!(
                    rel < 1e-8,
                    "{about:?} Delta={delta} lambda={lambda}: {} vs {}",
                    sf.rate,
                    rr.rate
                );
                let shape = sf
                    .shape
                    .iter()
                    .zip(&rr.shape)
                    .map(|(a, b)| (a.1 - b.1).abs())
                    .fold(0.0, f64::max);
                assert!(
                    shape < 1e-6,
                    "{about:?}: eigenfunctions differ by {shape:e}"
                );
            }
        }
    }
}
