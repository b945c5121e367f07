//! Linear stability with dissipation: the quadratic eigenproblem of a Rayleigh damping (a
//! connecting channel's resistance, `docs/method/extensions.md#a4-linear-stability-with-damping`)
//! and the quartic one of Stokes layers (B6). The companion solve gives every root; the
//! principal one is then refined by Newton on the polynomial and certified by its backward
//! error (`docs/method/extensions.md#the-damped-eigenproblems`).
//!
//! About a base state $A_0$ ($F_0 = \pi^2$ or $4\pi^2$), $A = A_0 + xe^{st}$,
//! $F_x = F_0 + \bar Fe^{st}$ gives $(s^2T + sR + K)x = b\bar F$, $b^Tx = 0$, with
//! $K = V - F_0C$ and $b = CA_0$. On an orthonormal basis $Q_b$ of $b^\perp$, $x = Q_bz$:
//! $$(s^2T_p + sR_p + K_p)z = 0,\qquad (\cdot)_p = Q_b^T(\cdot)Q_b,$$
//! a polynomial eigenproblem with the definite leading $T_p$ ([`polynomial_eigen`]: all
//! $2(N-1)$ roots finite). With $R = 0$ its roots are $\pm\sqrt{-\mu}$ of the symmetric pencil of
//! [`crate::small::stability`] (a test), which stays the solver of the undamped model.
//!
//! With the Stokes layers' fractional term $c\,s^{3/2}D$ ($c = \varepsilon/(2\lambda)$) the
//! problem is exact as a quartic in $\mu = s^{1/2}$ on the principal branch
//! ($\mathrm{Re}\,\mu > 0$): $(\mu^4T_p + \mu^3cD_p + \mu^2R_p + K_p)z = 0$, $s = \mu^2$; the roots
//! with $\mathrm{Re}\,\mu \le 0$ lie on the unphysical sheet and are dropped.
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

use crate::linalg::{polynomial_eigen, refine_polynomial_eigenpair, tangent_basis};
use crate::small::matrices::{ModalMatrices, Parity};
use crate::small::stability::{Spectrum, ERROR_BOUND};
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

/// The losses of the extensions together: a connecting channel (part A) and Stokes layers
/// (part B). [`Losses::default`] is the paper's loss-free model.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Losses {
    /// The connecting channel.
    pub channel: crate::small::channel::Channel,
    /// The Stokes layers.
    pub viscous: crate::small::stokes::Viscous,
}

impl Losses {
    /// The paper's model.
    pub fn none() -> Losses {
        Losses::default()
    }

    /// True for the paper's model.
    pub fn is_none(&self) -> bool {
        self.channel.is_none() && self.viscous.is_none()
    }

    /// True when energy leaves the modes (a resistance, a loss, or Stokes layers).
    pub fn dissipates(&self) -> bool {
        self.channel.dissipates() || !self.viscous.is_none()
    }

    /// The spectrum about `about` with these losses, for the chamber's matrices `m` (the
    /// channel's inertance is added here): the quadratic problem without Stokes layers, the
    /// quartic in $s^{1/2}$ with them. Also returns the matrices with the inertance, the
    /// Rayleigh matrix and $cD$ (zero without Stokes layers), for [`first_order_shift`].
    pub fn spectrum(
        &self,
        m: &ModalMatrices,
        about: About,
        delta: Excess,
    ) -> Result<(DampedSpectrum, ModalMatrices, DMatrix<f64>, DMatrix<f64>), Error> {
        let mi = self.channel.matrices(m);
        let rayleigh = self.channel.rayleigh(&mi);
        let n = m.truncation().sheet_modes();
        let cd = if self.viscous.is_none() {
            DMatrix::zeros(n, n)
        } else {
            self.viscous.slip_gram(m)? * self.viscous.coefficient(m.chamber().lambda())
        };
        let fractional = (!self.viscous.is_none()).then_some(&cd);
        let s = DampedSpectrum::with_stokes(&mi, &rayleigh, fractional, about, delta)?;
        Ok((s, mi, rayleigh, cd))
    }

    /// The growth rate about the second mode: the symmetric pencil of
    /// [`stability::growth_rate`] when nothing dissipates (on $T_\iota$), else the largest
    /// real root of the damped problem.
    pub fn growth_rate(&self, m: &ModalMatrices) -> Result<f64, Error> {
        if self.dissipates() {
            Ok(self
                .spectrum(m, About::Second, Excess::new(0.01)?)?
                .0
                .growth_rate())
        } else {
            stability::growth_rate(&self.channel.matrices(m))
        }
    }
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

/// The parity class of the lifted eigenvector `x` (full coordinates) and its amplitudes
/// normalized like the undamped modes': $\hat y(x_0) = 1$ at the base state's normalization
/// point, else unit largest amplitude.
fn normalized(x: &DVector<Complex64>, about: About) -> (Parity, Vec<Complex64>) {
    let n = x.len();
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
    (class, amplitudes)
}

/// Every root about one base state, in descending real part.
#[derive(Clone, Debug, PartialEq)]
pub struct DampedSpectrum {
    about: About,
    modes: Vec<DampedMode>,
    /// The refined, certified principal root's index in `modes`.
    principal: Option<usize>,
    residual: f64,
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
        DampedSpectrum::with_stokes(m, rayleigh, None, about, delta)
    }

    /// [`DampedSpectrum::new`] with the Stokes layers' term $c\,s^{3/2}D$ (`fractional` is the
    /// N x N matrix $cD$; `None` is the quadratic problem).
    pub fn with_stokes(
        m: &ModalMatrices,
        rayleigh: &DMatrix<f64>,
        fractional: Option<&DMatrix<f64>>,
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
        // The coefficients of the polynomial in its own variable: s for the quadratic,
        // s^(1/2) for the quartic of the Stokes layers.
        let coefficients: Vec<DMatrix<f64>> = match fractional {
            None => vec![project(&k), project(rayleigh), project(m.t())],
            Some(cd) => vec![
                project(&k),
                DMatrix::zeros(n - 1, n - 1),
                project(rayleigh),
                project(cd),
                project(m.t()),
            ],
        };
        let what = if fractional.is_none() {
            "damped linear stability"
        } else {
            "viscous linear stability"
        };
        let quartic = fractional.is_some();
        let pairs: Vec<(Complex64, DVector<Complex64>)> = polynomial_eigen(&coefficients, what)?
            .into_iter()
            // The principal branch of s^(1/2); a root on the imaginary axis of mu (a negative
            // real s, no mode of this problem) is dropped with the rest.
            .filter(|(mu, _)| !quartic || mu.re > 0.0)
            .collect();
        let qc = q.map(|v| Complex64::new(v, 0.0));
        let mode_of = |variable: Complex64, z: &DVector<Complex64>| {
            let s = if quartic {
                variable * variable
            } else {
                variable
            };
            let (class, amplitudes) = normalized(&(&qc * z), about);
            DampedMode {
                s,
                class,
                amplitudes,
            }
        };
        let mut order: Vec<usize> = (0..pairs.len()).collect();
        let mut modes: Vec<DampedMode> = pairs.iter().map(|(v, z)| mode_of(*v, z)).collect();
        order.sort_by(|&a, &b| {
            let (a, b) = (&modes[a].s, &modes[b].s);
            b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im))
        });
        modes = order.iter().map(|&j| modes[j].clone()).collect();
        let mut spectrum = DampedSpectrum {
            about,
            modes,
            principal: None,
            residual: f64::NAN,
        };
        // The principal root refined on the polynomial itself and certified by its backward
        // error. Two starts: the companion solve's principal root, and the undamped mode of
        // the same matrices (the certified stiffness-scaled solve) continued into the losses.
        // The companion's error is absolute (its largest roots'), so at large N its low roots
        // can be wrong (with Stokes layers at N = 256 its largest real root was s = 3.3e6, no
        // root at all). Both starts are refined; among the certified roots of the requested
        // kind the principal rule picks (the largest real root about the second mode, the
        // smallest frequency about the first); none certified is refused.
        let undamped = Spectrum::new(m, about, delta)?;
        let plain = undamped
            .principal()
            .ok_or(Error::NoPrincipalMode { what, about })?;
        let s0 = if about == About::Second {
            Complex64::new(plain.sigma.re, 0.0)
        } else {
            Complex64::new(0.0, plain.sigma.im)
        };
        let v0 = if quartic { s0.sqrt() } else { s0 };
        let z0 = qc.transpose()
            * DVector::from_iterator(n, plain.amplitudes.iter().map(|&a| Complex64::new(a, 0.0)));
        let mut starts = Vec::new();
        if let Some(p) = spectrum.companion_principal() {
            let (v, z) = &pairs[order[p]];
            starts.push((*v, z.clone()));
        }
        starts.push((v0, z0));
        let mut best_eta = f64::INFINITY;
        let mut found: Option<(DampedMode, f64)> = None;
        for (start, z) in &starts {
            let (v, z, eta) = refine_polynomial_eigenpair(&coefficients, *start, z);
            let mode = mode_of(v, &z);
            let kind = match about {
                About::Second => mode.s.im.abs() <= 1e-9 * mode.s.norm() && mode.s.re > 0.0,
                About::First => mode.s.im > 1e-9 * mode.s.norm(),
            };
            if !kind {
                continue;
            }
            best_eta = best_eta.min(eta);
            if eta > ERROR_BOUND {
                continue;
            }
            let better = match &found {
                None => true,
                Some((m, _)) => match about {
                    About::Second => mode.s.re > m.s.re * (1.0 + 1e-9),
                    About::First => mode.s.im < m.s.im * (1.0 - 1e-9),
                },
            };
            if better {
                found = Some((mode, eta));
            }
        }
        let Some((mode, eta)) = found else {
            if best_eta.is_infinite() {
                return Err(Error::NoPrincipalMode { what, about });
            }
            return Err(Error::CertificateFailed {
                what,
                quantity: "the principal root's backward error",
                value: best_eta,
                bound: ERROR_BOUND,
            });
        };
        // In the list, the refined root replaces the companion's nearest one when that is the
        // same root (within 1e-6); otherwise it is added, and the list re-sorted.
        let near = spectrum
            .modes
            .iter()
            .enumerate()
            .map(|(i, m)| (i, (m.s - mode.s).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let target = mode.s;
        match near {
            Some((i, d)) if d <= 1e-6 * mode.s.norm() => spectrum.modes[i] = mode,
            _ => spectrum.modes.push(mode),
        }
        spectrum
            .modes
            .sort_by(|a, b| b.s.re.total_cmp(&a.s.re).then(b.s.im.total_cmp(&a.s.im)));
        spectrum.principal = spectrum.modes.iter().position(|m| m.s == target);
        spectrum.residual = eta;
        Ok(spectrum)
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
        self.principal.map(|i| &self.modes[i])
    }

    /// The principal root among the companion solve's, before refinement: a start.
    fn companion_principal(&self) -> Option<usize> {
        match self.about {
            // The fastest growing real root. A dissipative system keeps its unstable roots real
            // (one negative stiffness, definite inertia, semi-definite losses), so a complex
            // root with a positive real part is a high mode the companion solve resolved only
            // to its absolute error (seen at N = 128 with Stokes layers: s = 1514 - 1.6e5 i), not
            // the instability.
            About::Second => self
                .modes
                .iter()
                .position(|m| m.s.im.abs() <= 1e-9 * m.s.norm()),
            About::First => self
                .modes
                .iter()
                .enumerate()
                .filter(|(_, m)| m.s.im > 1e-9 * m.s.norm())
                .min_by(|(_, a), (_, b)| a.s.im.total_cmp(&b.s.im))
                .map(|(i, _)| i),
        }
    }

    /// The principal root's backward error on its polynomial after refinement (see
    /// [`refine_polynomial_eigenpair`]); NaN when there is no principal root.
    pub fn residual(&self) -> f64 {
        self.residual
    }

    /// The growth rate about the second mode: the principal (fastest growing real) root, 0 if
    /// no real root grows.
    pub fn growth_rate(&self) -> f64 {
        self.principal().map_or(0.0, |m| m.s.re.max(0.0))
    }
}

/// The first-order change of a root by the Stokes layers (method B6): for a mode of the
/// problem without them ($s_0$, $x$), $\delta s = -s_0^{3/2}\,x^T(cD)x\,/\,x^T(2s_0T + R)x$
/// (symmetric matrices: the left eigenvector is $x$, unconjugated; $s_0^{3/2}$ on the principal
/// branch). About the second mode $\delta s = \delta\sigma$; about the first, $s_0 = i\omega_0$ and
/// $\delta s = -\gamma + i\,\delta\omega$.
pub fn first_order_shift(
    m: &ModalMatrices,
    rayleigh: &DMatrix<f64>,
    fractional: &DMatrix<f64>,
    mode: &DampedMode,
) -> Complex64 {
    let x = DVector::from_column_slice(&mode.amplitudes);
    let c = |a: &DMatrix<f64>| a.map(|v| Complex64::new(v, 0.0));
    let quad = |a: &nalgebra::DMatrix<Complex64>| (x.transpose() * a * &x)[(0, 0)];
    let s0 = mode.s;
    let num = quad(&c(fractional));
    let den = quad(&(c(m.t()) * (s0 * 2.0) + c(rayleigh)));
    -(s0 * s0.sqrt()) * num / den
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

    fn stokes_parts(
        n: usize,
        m_fluid: Option<usize>,
        lambda: f64,
        eps: f64,
    ) -> (ModalMatrices, DMatrix<f64>) {
        use crate::small::stokes::slip_gram;
        let tr = match m_fluid {
            Some(m) => Truncation::with_fluid_modes(n, m).unwrap(),
            None => Truncation::new(n).unwrap(),
        };
        let m = ModalMatrices::new(tr, Chamber::new(lambda, 2.0).unwrap());
        let d = slip_gram(
            n,
            m_fluid.unwrap_or(crate::small::stokes::slip_modes(n)),
            2.0,
        )
        .unwrap();
        (m, d * (eps / (2.0 * lambda)))
    }

    /// Method B10.5: the exact root of the quartic against the first-order correction as
    /// eps -> 0: their ratio tends to 1 linearly in eps (growth about mode 2; decay and
    /// frequency shift about mode 1), N = 8.
    #[test]
    fn quartic_against_first_order() {
        let d = Excess::new(0.01).unwrap();
        for about in [About::Second, About::First] {
            let mut last = f64::INFINITY;
            for eps in [1e-3, 1e-4] {
                let (m, cd) = stokes_parts(8, None, 0.1, eps);
                let zero = DMatrix::zeros(8, 8);
                let inviscid = DampedSpectrum::new(&m, &zero, about, d).unwrap();
                let p0 = inviscid.principal().unwrap().clone();
                let exact = DampedSpectrum::with_stokes(&m, &zero, Some(&cd), about, d).unwrap();
                let p = exact.principal().unwrap();
                let delta = p.s - p0.s;
                let first = first_order_shift(&m, &zero, &cd, &p0);
                let err = ((delta - first) / first).norm();
                assert!(
                    err < 50.0 * eps,
                    "{about:?} eps={eps}: exact {delta}, first order {first}"
                );
                assert!(
                    err < 0.2 * last,
                    "{about:?}: not linear in eps ({err:e} after {last:e})"
                );
                last = err;
                if about == About::First {
                    // A damped oscillation: gamma > 0 and the frequency lowered.
                    assert!(p.s.re < 0.0 && first.re < 0.0 && first.im < 0.0, "{first}");
                }
            }
        }
    }

    /// Method B10.5: the N = 2 (M = 1) closed forms of the growth-rate change and of the decay
    /// rate against the first-order correction of the general-N code at N = 2, M = 1; and the
    /// exact root against the scalar quartic T11 mu^4 + c D11 mu^3 - 3 pi^4/4 = 0 by bisection.
    #[test]
    fn n2_viscous_closed_forms() {
        use crate::small::stokes::{decay_rate_n2, growth_shift_n2, slip_gram_n2};
        let d = Excess::new(0.01).unwrap();
        let (lambda, eps) = (0.3, 1e-3);
        let (m, cd) = stokes_parts(2, Some(1), lambda, eps);
        let zero = DMatrix::zeros(2, 2);
        let s2 = DampedSpectrum::new(&m, &zero, About::Second, d).unwrap();
        let p2 = s2.principal().unwrap();
        let sigma = p2.s.re;
        let shift = first_order_shift(&m, &zero, &cd, p2).re / sigma;
        let closed = growth_shift_n2(lambda, 2.0, 0.0, eps, sigma);
        assert!((shift / closed - 1.0).abs() < 1e-12, "{shift} vs {closed}");
        let s1 = DampedSpectrum::new(&m, &zero, About::First, d).unwrap();
        let gamma = -first_order_shift(&m, &zero, &cd, s1.principal().unwrap()).re;
        let closed = decay_rate_n2(lambda, 2.0, eps);
        assert!((gamma / closed - 1.0).abs() < 1e-12, "{gamma} vs {closed}");
        // Exact root: T11 mu^4 + c D11 mu^3 - 3 pi^4/4, positive real mu.
        let pi = std::f64::consts::PI;
        let t11 = m.t()[(0, 0)];
        let c_d11 = eps / (2.0 * lambda) * slip_gram_n2(2.0)[0];
        let f = |mu: f64| t11 * mu.powi(4) + c_d11 * mu.powi(3) - 3.0 * pi.powi(4) / 4.0;
        let (mut lo, mut hi) = (0.0f64, 10.0f64);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) < 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let exact = DampedSpectrum::with_stokes(&m, &zero, Some(&cd), About::Second, d).unwrap();
        let root = 0.5 * (lo + hi);
        assert!(
            (exact.growth_rate() / (root * root) - 1.0).abs() < 1e-12,
            "{} vs {}",
            exact.growth_rate(),
            root * root
        );
    }

    /// Method B6 (classical form): the decay rate from the first-order formula equals the
    /// mean dissipation over twice the energy, computed from the mode's own fields:
    /// gamma = (eps/(4 lambda)) (omega/2)^(1/2) oint |U|^2 / (int int |u|^2/(2 lambda) x 2 ... ),
    /// i.e. gamma = (eps/(4 lambda)) (omega/2)^(1/2) x^T D x / x^T T x with x^T D x the slip's
    /// integral over the no-slip boundaries and 2 lambda x^T T x = int int |grad phi|^2 +
    /// lambda int y_t^2, both by quadrature of the mode's flow (N = 4, M = 12).
    #[test]
    fn decay_rate_is_dissipation_over_energy() {
        use crate::quadrature::unit_rule;
        use crate::small::fields::{Flow, Side};
        let (n, mf, lambda, eps) = (4, 12, 0.2, 1e-3);
        let d = Excess::new(0.01).unwrap();
        let (m, cd) = stokes_parts(n, Some(mf), lambda, eps);
        let zero = DMatrix::zeros(n, n);
        let mode = DampedSpectrum::new(&m, &zero, About::First, d)
            .unwrap()
            .principal()
            .unwrap()
            .clone();
        let gamma = -first_order_shift(&m, &zero, &cd, &mode).re;
        let omega = mode.s.im;
        let x: Vec<f64> = mode.amplitudes.iter().map(|a| a.re).collect();
        assert!(mode.amplitudes.iter().all(|a| a.im.abs() < 1e-12));
        let tr = Truncation::with_fluid_modes(n, mf).unwrap();
        let flow = Flow::new(&fluttering_derive::Coefficients::new(tr), 2.0, &x);
        let (rule, pieces) = (unit_rule(20), 2 * mf);
        let (mut slip, mut kinetic) = (0.0, 0.0);
        for k in 0..pieces {
            for &(s, w) in &rule {
                let t = (k as f64 + s) / pieces as f64;
                let wt = w / pieces as f64;
                for side in [Side::Upper, Side::Lower] {
                    slip += wt * flow.velocity(t, 0.0, side)[0].powi(2);
                }
                for (side, sign) in [(Side::Upper, 1.0), (Side::Lower, -1.0)] {
                    for wall in [0.0, 1.0] {
                        slip += wt * flow.velocity(wall, sign * t, side)[1].powi(2);
                    }
                    for &(s2, w2) in &rule {
                        let [u, v] = flow.velocity(t, sign * s2, side);
                        kinetic += wt * w2 * (u * u + v * v);
                    }
                }
                let yt = crate::small::fields::sheet_height(&x, t);
                kinetic += wt * lambda * yt * yt;
            }
        }
        // 2 lambda x^T T x = int int |grad phi|^2 + lambda int y_t^2 (the area per half is 1 x 1 = L_y/2).
        let classical =
            eps / (4.0 * lambda) * (omega / 2.0).sqrt() * slip / (kinetic / (2.0 * lambda));
        assert!(
            (gamma / classical - 1.0).abs() < 1e-8,
            "{gamma} vs {classical}"
        );
    }
}
