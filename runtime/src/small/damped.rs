//! Linear stability with dissipation: the quadratic eigenproblem of a Rayleigh damping
//! (a connecting channel's resistance, `shared/EXTENSIONS-METHOD.md` A4).
//!
//! About a base state $A_0$ ($F_0 = \pi^2$ or $4\pi^2$), $A = A_0 + xe^{st}$,
//! $F_x = F_0 + \bar Fe^{st}$ gives $(s^2T + sR + K)x = b\bar F$, $b^Tx = 0$, with
//! $K = V - F_0C$ and $b = CA_0$. On an orthonormal basis $Q_b$ of $b^\perp$, $x = Q_bz$:
//! $$(s^2T_p + sR_p + K_p)z = 0,\qquad (\cdot)_p = Q_b^T(\cdot)Q_b,$$
//! a polynomial eigenproblem with the definite leading $T_p$ ([`polynomial_eigen`]: all
//! $2(N-1)$ roots finite). With $R = 0$ its roots are $\pm\sqrt{-\mu}$ of the symmetric pencil of
//! [`crate::small::stability`] (a test), which stays the solver of the undamped model.
//!
//! ```
//! use fluttering_runtime::small::{channel::Channel, damped::DampedSpectrum, matrices::ModalMatrices};
//! use fluttering_runtime::{About, Chamber, Excess, Truncation};
//! let m = ModalMatrices::new(Truncation::new(2)?, Chamber::new(0.1, 2.0)?);
//! let ch = Channel::new(0.0, 5.0, 0.0)?;
//! let s = DampedSpectrum::new(&m, &ch.rayleigh(&m), About::Second, Excess::new(0.01)?)?;
//! let closed = fluttering_runtime::small::channel::growth_rate_n2(0.1, 2.0, ch);
//! assert!((s.growth_rate() - closed).abs() < 1e-12 * closed);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::linalg::{polynomial_eigen, tangent_basis};
use crate::small::matrices::{ModalMatrices, Parity};
use crate::small::{fields, stability};
use crate::{About, Error, Excess};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// The basis $Q_b$ of the constraint's tangent space at the base state and $K = V - F_0C$.
fn tangent_problem(
    m: &ModalMatrices,
    about: About,
    delta: Excess,
) -> Result<(DMatrix<f64>, DMatrix<f64>), Error> {
    let n = m.truncation().sheet_modes();
    if n < 2 {
        return Err(stability::too_few_modes(n));
    }
    let a0 = about.base_amplitudes(n, delta.get());
    let b = DVector::from_fn(n, |i, _| m.c()[i] * a0[i]);
    let q = tangent_basis(&DMatrix::from_column_slice(n, 1, b.as_slice()));
    let k = DMatrix::from_diagonal(&DVector::from_fn(n, |i, _| {
        m.v()[i] - about.fx() * m.c()[i]
    }));
    Ok((q, k))
}

/// One root of the damped problem.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct DampedMode {
    /// $s$: growth ($s > 0$ real), decay, or a damped oscillation $s = -\gamma \pm i\omega$.
    pub s: Complex64,
    /// Parity of the modes it mostly involves.
    pub class: Parity,
    /// $\bar A_n$ (complex), normalized like the undamped modes: $\hat y(x_0) = 1$ at the
    /// base state's normalization point, else unit largest amplitude.
    pub amplitudes: Vec<Complex64>,
}

/// Every root about one base state, in descending real part.
#[derive(Clone, Debug, PartialEq)]
pub struct DampedSpectrum {
    about: About,
    modes: Vec<DampedMode>,
}

impl DampedSpectrum {
    /// The roots of $(s^2T + sR + K)x = b\bar F$, $b^Tx = 0$ for the matrices `m` (with any
    /// added inertia already in T) and the Rayleigh matrix `rayleigh` (N x N, symmetric,
    /// semi-definite). `delta` only fixes the base state's amplitude (the roots do not
    /// depend on it).
    pub fn new(
        m: &ModalMatrices,
        rayleigh: &DMatrix<f64>,
        about: About,
        delta: Excess,
    ) -> Result<DampedSpectrum, Error> {
        let n = m.truncation().sheet_modes();
        let (q, k) = tangent_problem(m, about, delta)?;
        let project = |a: &DMatrix<f64>| {
            let p = q.transpose() * a * &q;
            // Exactly symmetric.
            (&p + p.transpose()) * 0.5
        };
        let pairs = polynomial_eigen(
            &[project(&k), project(rayleigh), project(m.t())],
            "damped linear stability",
        )?;
        let qc = q.map(|v| Complex64::new(v, 0.0));
        let mut modes: Vec<DampedMode> = pairs
            .into_iter()
            .map(|(s, z)| {
                let x = &qc * z;
                let mut amplitudes: Vec<Complex64> = x.iter().copied().collect();
                let odd: f64 = Parity::Odd
                    .indices(n)
                    .map(|i| amplitudes[i].norm_sqr())
                    .sum();
                let even: f64 = Parity::Even
                    .indices(n)
                    .map(|i| amplitudes[i].norm_sqr())
                    .sum();
                let class = if odd >= even {
                    Parity::Odd
                } else {
                    Parity::Even
                };
                let x0 = about.normalization_point();
                let at: Complex64 = amplitudes
                    .iter()
                    .enumerate()
                    .map(|(i, a)| a * (std::f64::consts::PI * (i + 1) as f64 * x0).sin())
                    .sum();
                let largest = amplitudes.iter().fold(Complex64::new(0.0, 0.0), |b, a| {
                    if a.norm() > b.norm() {
                        *a
                    } else {
                        b
                    }
                });
                let scale = if at.norm() > 1e-9 * largest.norm() {
                    at
                } else {
                    largest
                };
                amplitudes.iter_mut().for_each(|a| *a /= scale);
                DampedMode {
                    s,
                    class,
                    amplitudes,
                }
            })
            .collect();
        modes.sort_by(|a, b| b.s.re.total_cmp(&a.s.re).then(b.s.im.total_cmp(&a.s.im)));
        Ok(DampedSpectrum { about, modes })
    }

    /// The base state.
    pub fn about(&self) -> About {
        self.about
    }

    /// All roots, descending in real part.
    pub fn modes(&self) -> &[DampedMode] {
        &self.modes
    }

    /// The mode the paper would report: about the second mode the fastest growing one
    /// (largest real part); about the first the lowest damped oscillation (smallest
    /// $\omega = \mathrm{Im}\,s > 0$).
    pub fn principal(&self) -> Option<&DampedMode> {
        match self.about {
            About::Second => self.modes.first(),
            About::First => self
                .modes
                .iter()
                .filter(|m| m.s.im > 1e-9 * m.s.norm())
                .min_by(|a, b| a.s.im.total_cmp(&b.s.im)),
        }
    }

    /// The growth rate about the second mode: the largest real part, 0 if no root grows.
    pub fn growth_rate(&self) -> f64 {
        self.modes.first().map_or(0.0, |m| m.s.re.max(0.0))
    }
}

/// The creeping root of a rank-one damping $R = \frac12 r\,ww^T$ as $r \to \infty$, any N (derived
/// here, beyond the method note, which gives the N = 2 value $3\pi^6/(8r)$): for small $s$ the
/// problem is $(K_p + sR_p)z = 0$, and $\det(K_p + \frac{s r}{2}w_pw_p^T) = 0$ gives
/// $1 + \frac{sr}{2}w_p^TK_p^{-1}w_p = 0$, so $\sigma r \to -2/(w_p^TK_p^{-1}w_p)$ with
/// $w_p = Q_b^Tw$. Returns $\sigma r$ in the limit (positive when the flux-carrying direction is
/// unstable). One linear solve: a road apart from the companion eigen-solve.
pub fn creeping_rate_times_resistance(
    m: &ModalMatrices,
    w: &DVector<f64>,
    about: About,
    delta: Excess,
) -> Result<f64, Error> {
    let (q, k) = tangent_problem(m, about, delta)?;
    let kp = q.transpose() * k * &q;
    let wp = q.transpose() * w;
    let x = kp.lu().solve(&wp).ok_or(Error::Singular {
        what: "creeping limit",
        matrix: "K_p",
    })?;
    Ok(-2.0 / wp.dot(&x))
}

/// $y$ of a complex eigenfunction at `x` (its real part is the physical shape at $t = 0$).
pub fn sheet_height(mode: &DampedMode, x: f64) -> Complex64 {
    let re: Vec<f64> = mode.amplitudes.iter().map(|a| a.re).collect();
    let im: Vec<f64> = mode.amplitudes.iter().map(|a| a.im).collect();
    Complex64::new(fields::sheet_height(&re, x), fields::sheet_height(&im, x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::small::channel::{growth_rate_n2, overdamped_growth_rate, Channel};
    use crate::small::stability::Spectrum;
    use crate::{Chamber, Truncation};

    fn matrices(n: usize, lambda: f64, ly: f64) -> ModalMatrices {
        ModalMatrices::new(
            Truncation::new(n).unwrap(),
            Chamber::new(lambda, ly).unwrap(),
        )
    }

    /// With R = 0 the roots are +-sqrt(-mu) of the undamped symmetric pencil, any N.
    #[test]
    fn no_damping_is_the_undamped_spectrum() {
        let d = Excess::new(0.01).unwrap();
        for (n, about) in [(4, About::Second), (7, About::First), (8, About::Second)] {
            let m = matrices(n, 0.3, 2.0);
            let damped = DampedSpectrum::new(&m, &DMatrix::zeros(n, n), about, d).unwrap();
            let plain = Spectrum::new(&m, about, d).unwrap();
            for mode in plain.modes() {
                let want = mode.sigma;
                let best = damped
                    .modes()
                    .iter()
                    .map(|r| (r.s - want).norm())
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    best < 1e-9 * want.norm().max(1.0),
                    "N={n}: {want} missing ({best:e})"
                );
            }
        }
    }

    /// Method A8.3: the quadratic eigenproblem against the closed form (A.5) at N = 2 over
    /// lambda in [1e-3, 1e3] and iota, r in [0, 50].
    #[test]
    fn matches_the_n2_closed_form() {
        let d = Excess::new(0.01).unwrap();
        let mut worst = 0.0f64;
        for lambda in [1e-3, 0.1, 1.0, 10.0, 1e3] {
            for (iota, r) in [(0.0, 0.0), (0.0, 3.0), (5.0, 0.0), (2.0, 50.0), (50.0, 0.5)] {
                let ch = Channel::new(iota, r, 0.0).unwrap();
                let m = ch.matrices(&matrices(2, lambda, 2.0));
                let s = DampedSpectrum::new(&m, &ch.rayleigh(&m), About::Second, d).unwrap();
                let closed = growth_rate_n2(lambda, 2.0, ch);
                worst = worst.max((s.growth_rate() - closed).abs() / closed);
            }
        }
        assert!(worst < 1e-12, "worst relative difference {worst:e}");
    }

    /// Method A8.4: sigma 8 r/(3 pi^6) -> 1 as r -> inf at N = 2; at N = 8 sigma r tends to
    /// the creeping constant -2/(w_p^T K_p^-1 w_p), which at N = 2 is 3 pi^6/8 exactly.
    #[test]
    fn overdamped_limit() {
        let d = Excess::new(0.01).unwrap();
        let m2 = matrices(2, 0.1, 2.0);
        let c2 = creeping_rate_times_resistance(
            &m2,
            &crate::small::channel::flux_weights(&m2),
            About::Second,
            d,
        )
        .unwrap();
        assert!(
            (c2 / (3.0 * std::f64::consts::PI.powi(6) / 8.0) - 1.0).abs() < 1e-14,
            "{c2}"
        );
        for n in [2, 8] {
            let m = matrices(n, 0.1, 2.0);
            let limit = creeping_rate_times_resistance(
                &m,
                &crate::small::channel::flux_weights(&m),
                About::Second,
                d,
            )
            .unwrap();
            let mut last = f64::INFINITY;
            // The limit needs b = 4 r lambda/(pi^2 lambda + 8 L_y) >> sigma_iota (b = 23.5,
            // 235, 2350 here, sigma_iota = 4.1): relative departures ~ sigma_iota^2/b^2.
            for r in [1e3, 1e4, 1e5] {
                let ch = Channel::new(0.0, r, 0.0).unwrap();
                let s = DampedSpectrum::new(&m, &ch.rayleigh(&m), About::Second, d).unwrap();
                let e = (s.growth_rate() * r / limit - 1.0).abs();
                if n == 2 {
                    let closed = (s.growth_rate() / overdamped_growth_rate(r) - 1.0).abs();
                    let b = 4.0 * r * 0.1 / (std::f64::consts::PI.powi(2) * 0.1 + 16.0);
                    assert!(closed < 2.0 * 17.0 / (b * b), "N=2 r={r}: {closed:e}");
                }
                assert!(
                    e < 0.2 * last,
                    "N={n} r={r}: not converging ({e:e} after {last:e})"
                );
                last = e;
            }
            assert!(last < 1e-4, "N={n}: {last:e}");
        }
    }

    /// Method A8.5: omega about mode 1 is unchanged by (iota, r) to round-off, any N: its
    /// eigenvector is even and carries no flux.
    #[test]
    fn first_mode_frequency_is_unchanged() {
        let d = Excess::new(0.01).unwrap();
        for n in [2, 5, 8] {
            let m = matrices(n, 0.1, 2.0);
            let plain = Spectrum::new(&m, About::First, d).unwrap();
            let omega = plain.principal().unwrap().sigma.im;
            let ch = Channel::new(3.0, 7.0, 0.0).unwrap();
            let mi = ch.matrices(&m);
            let damped = DampedSpectrum::new(&mi, &ch.rayleigh(&mi), About::First, d).unwrap();
            let p = damped.principal().unwrap();
            assert_eq!(p.class, Parity::Even);
            assert!(
                (p.s.im - omega).abs() < 1e-10 * omega,
                "N={n}: {} vs {omega}",
                p.s.im
            );
            assert!(p.s.re.abs() < 1e-9 * omega, "N={n}: decay {}", p.s.re);
        }
    }
}
