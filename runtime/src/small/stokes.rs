//! Viscous losses to first order: Stokes layers on the no-slip boundaries (the Discussion's
//! second caveat), the method of `docs/method/extensions.md#part-b-stokes-layers-to-first-order`.
//!
//! With $\varepsilon = Re_*^{-1/2} = (\nu t_\star)^{1/2}/L$, a thin laminar Stokes layer on every
//! no-slip boundary (both faces of the sheet, the side walls $x = 0, 1$, optionally the front
//! and back walls of a chamber of span $W$) displaces the outer potential flow; to first order
//! the modal equations gain a fractional term,
//! $$T_\iota\ddot A + (V - F_xC)A + \dots + \frac{\varepsilon}{2\lambda}D\,D^{1/2}[\dot A] = 0,
//!   \qquad D^{1/2}U(t) = \frac{1}{\sqrt\pi}\int_0^t\frac{\dot U(s)}{\sqrt{t-s}}ds \qquad\text{(B.3)}$$
//! with the slip Gram matrix $D_{nk} = \oint g_ng_k\,ds$ of the modal slip velocities
//! ([`slip_gram`]). The energy taken from the inviscid motion is
//! $W_v = \frac{\varepsilon}{\lambda}\int_0^t\dot A^TD\,D^{1/2}[\dot A]\,dt$ (B.4).
//!
//! The half-derivative is integrated in time by a sum of exponentials ([`Kernel`]):
//! $1/\sqrt{\pi\tau} = \frac2\pi\int_0^\infty e^{-u^2\tau}du$ by the trapezoid rule in $\ln u$, so
//! $D^{1/2}[\dot A] \approx \sum_j w_jz_j + m_\infty\ddot A$ with $\dot z_j = \ddot A - \beta_jz_j$ (B.7).
//!
//! ```
//! use fluttering_runtime::small::stokes::Kernel;
//! let k = Kernel::default();
//! // The kernel 1/sqrt(pi tau) to 2e-7 relative over the times of a run.
//! for tau in [1e-2, 1.0, 1e2] {
//!     let exact = 1.0 / (std::f64::consts::PI * tau).sqrt();
//!     assert!((k.kernel(tau) / exact - 1.0).abs() < 2e-7);
//! }
//! ```

use crate::closed_form::{claimed, ids};
use crate::small::matrices::ModalMatrices;
use crate::{Error, Truncation};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// The viscous extension's parameters: $\varepsilon = Re_*^{-1/2}$ and, optionally, the span $W$
/// (in sheet lengths) of a chamber whose front and back walls also carry Stokes layers.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Viscous {
    eps: f64,
    span: Option<f64>,
}

impl Viscous {
    /// $\varepsilon \ge 0$ (0: the inviscid paper), `span` finite and $> 0$ when given.
    pub fn new(eps: f64, span: Option<f64>) -> Result<Viscous, Error> {
        if !(eps.is_finite() && eps >= 0.0) {
            return Err(Error::out_of_range("viscous_eps", eps, "finite and >= 0"));
        }
        if let Some(w) = span {
            if !(w.is_finite() && w > 0.0) {
                return Err(Error::out_of_range("viscous_span", w, "finite and > 0"));
            }
        }
        Ok(Viscous { eps, span })
    }

    /// The paper's inviscid fluid.
    pub const fn none() -> Viscous {
        Viscous {
            eps: 0.0,
            span: None,
        }
    }

    /// $\varepsilon$.
    pub fn eps(&self) -> f64 {
        self.eps
    }

    /// The span of the front and back walls, if they count.
    pub fn span(&self) -> Option<f64> {
        self.span
    }

    /// True for the inviscid model.
    pub fn is_none(&self) -> bool {
        self.eps == 0.0
    }

    /// The coefficient $c = \varepsilon/(2\lambda)$ of the halved equation (B.3).
    pub fn coefficient(&self, lambda: f64) -> f64 {
        self.eps / (2.0 * lambda)
    }

    /// The slip Gram matrix of the chamber `m` with fluid modes converged for D
    /// ([`slip_modes`]), the front and back walls included when a span is given.
    pub fn slip_gram(&self, m: &ModalMatrices) -> Result<DMatrix<f64>, Error> {
        let n = m.truncation().sheet_modes();
        let mut d = slip_gram(n, slip_modes(n), m.chamber().ly())?;
        if let Some(w) = self.span {
            d += front_back_gram(m, w);
        }
        Ok(d)
    }
}

/// The fluid modes used for D: D converges like $M^{-3}$ (method B3), and the paper's cut
/// $M = N - 1$ leaves the slip at the hinges wrong (at $M = 1$ mode 1 has no slip along the sheet
/// at all). $\max(1024, 32N)$, capped at the generator's limit: measured $1.8\cdot10^{-8}$
/// relative at N = 4 (M = 512: $1.3\cdot10^{-7}$).
pub fn slip_modes(n: usize) -> usize {
    (32 * n).clamp(1024, fluttering_derive::MAX_FLUID_MODES)
}

/// $D = D^{sheet} + D^{side}$ for N sheet modes and M fluid modes (method B3):
/// $D^{sheet} = 4\sum_m\tau_m^2W_mW_m^T$ (both faces of the sheet),
/// $D^{side} = 2(c^LGc^{LT} + c^RGc^{RT})$ (both halves of both side walls) with
/// $c^L = [w_0, 2W_1, \dots, 2W_M]$, $c^R = c^L\,\mathrm{diag}(1, -1, 1, \dots)$ and the Gram matrix
/// $G_{ab} = \int_0^{L_y/2}f_af_b\,d\zeta$ of the wall profiles $f_0 = 1$,
/// $f_m = \cosh(m\pi(L_y/2 - \zeta))/\cosh(m\pi L_y/2)$:
/// $G_{00} = L_y/2$, $G_{0m} = \tau_m/(m\pi)$, $G_{mp} = (m\tau_m - p\tau_p)/(\pi(m^2 - p^2))$,
/// $G_{mm} = \frac{L_y}{4}\mathrm{sech}^2(m\pi L_y/2) + \tau_m/(2m\pi)$, $\tau_m = \tanh(m\pi L_y/2)$.
pub fn slip_gram(n: usize, m_modes: usize, ly: f64) -> Result<DMatrix<f64>, Error> {
    let coefficients =
        fluttering_derive::Coefficients::new(Truncation::with_fluid_modes(n, m_modes)?);
    let tau: Vec<f64> = (0..=m_modes)
        .map(|m| (PI * m as f64 * ly / 2.0).tanh())
        .collect();
    let sech2 = |m: usize| {
        let x = PI * m as f64 * ly / 2.0;
        // sech^2 x = 4 e^{-2x}/(1 + e^{-2x})^2, clamped: no overflow of cosh.
        let e = (-2.0 * x).exp();
        4.0 * e / ((1.0 + e) * (1.0 + e))
    };
    let g = DMatrix::from_fn(m_modes + 1, m_modes + 1, |a, b| match (a, b) {
        (0, 0) => ly / 2.0,
        (0, m) | (m, 0) => tau[m] / (m as f64 * PI),
        (m, p) if m == p => ly / 4.0 * sech2(m) + tau[m] / (2.0 * m as f64 * PI),
        (m, p) => {
            let (mf, pf) = (m as f64, p as f64);
            (mf * tau[m] - pf * tau[p]) / (PI * (mf * mf - pf * pf))
        }
    });
    let cl = DMatrix::from_fn(n, m_modes + 1, |i, m| {
        let w = coefficients.w(i + 1, m);
        if m == 0 {
            w
        } else {
            2.0 * w
        }
    });
    let sign = DVector::from_fn(m_modes + 1, |m, _| if m % 2 == 0 { 1.0 } else { -1.0 });
    let cr = DMatrix::from_fn(n, m_modes + 1, |i, m| cl[(i, m)] * sign[m]);
    let side = (&cl * &g * cl.transpose() + &cr * &g * cr.transpose()) * 2.0;
    let wm = DMatrix::from_fn(n, m_modes, |i, m| coefficients.w(i + 1, m + 1) * tau[m + 1]);
    let sheet = &wm * wm.transpose() * 4.0;
    let mut d = sheet + side;
    d.fill_lower_triangle_with_upper_triangle();
    Ok(d)
}

/// The front and back walls of a chamber of span $W$: $D^{fb} = (4\lambda/W)(T - \frac14I)$,
/// the slip being the whole in-plane velocity and $\iint\nabla\phi_n\cdot\nabla\phi_k = 2\lambda
/// (T - \frac14 I)_{nk}$ (the chamber's T, without a channel's inertance).
pub fn front_back_gram(m: &ModalMatrices, span: f64) -> DMatrix<f64> {
    let n = m.truncation().sheet_modes();
    let sheet = fluttering_derive::sheet_mass().to_f64();
    (m.t() - DMatrix::identity(n, n) * sheet) * (4.0 * m.chamber().lambda() / span)
}

/// The N = 2, M = 1 slip Gram matrix (method B3): $D_{11} = 8L_y/\pi^2$ (the uniform slip on the
/// walls; none on the sheet), $D_{22} = \frac{64}{9\pi^2}[\tau_1^2 + L_y\,\mathrm{sech}^2(\pi L_y/2)
/// + \frac2\pi\tau_1]$, $D_{12} = 0$.
pub fn slip_gram_n2(ly: f64) -> [f64; 2] {
    let t1 = (PI * ly / 2.0).tanh();
    let sech2 = 1.0 / (PI * ly / 2.0).cosh().powi(2);
    [
        claimed(ids::SLIP_GRAM_N2, 8.0 * ly / (PI * PI)),
        claimed(
            ids::SLIP_GRAM_N2,
            64.0 / (9.0 * PI * PI) * (t1 * t1 + ly * sech2 + 2.0 / PI * t1),
        ),
    ]
}

/// The N = 2 ($M = 1$) first-order growth-rate change about the second mode (method B6):
/// $\delta\sigma/\sigma = -\varepsilon\sigma^{-1/2}a_1'/(1 + a_1)$, $a_1 = 8(L_y + \iota)/(\pi^2\lambda)$,
/// $a_1' = 8L_y/(\pi^2\lambda)$, with $\sigma$ the inviscid rate (with the inertance).
pub fn growth_shift_n2(lambda: f64, ly: f64, iota: f64, eps: f64, sigma: f64) -> f64 {
    let a1 = 8.0 * (ly + iota) / (PI * PI * lambda);
    let a1p = 8.0 * ly / (PI * PI * lambda);
    claimed(
        ids::VISCOUS_GROWTH_N2,
        -eps / sigma.sqrt() * a1p / (1.0 + a1),
    )
}

/// The N = 2 ($M = 1$) first-order decay rate of the first-mode oscillation (method B6):
/// $\gamma = \varepsilon(\omega/2)^{1/2}\frac{a_2}{1 + a_2}\left[\frac\pi2\tau_1 + 1 + \frac{\pi L_y}{\sinh\pi L_y}\right]$,
/// $a_2 = 128\tau_1/(9\pi^3\lambda)$, $\omega = 2\sqrt3\pi^2/(1 + a_2)^{1/2}$.
pub fn decay_rate_n2(lambda: f64, ly: f64, eps: f64) -> f64 {
    let t1 = (PI * ly / 2.0).tanh();
    let a2 = 128.0 * t1 / (9.0 * PI.powi(3) * lambda);
    let omega = 2.0 * 3f64.sqrt() * PI * PI / (1.0 + a2).sqrt();
    let bracket = PI / 2.0 * t1 + 1.0 + PI * ly / (PI * ly).sinh();
    claimed(
        ids::VISCOUS_DECAY_N2,
        eps * (omega / 2.0).sqrt() * a2 / (1.0 + a2) * bracket,
    )
}

/// The sum-of-exponentials kernel of the half-derivative (method B7): nodes $u_j = e^{\xi_j}$ on
/// $[\ln u_{min}, \ln u_{max}]$ with step h, weights $w_j = \frac2\pi hu_j$, rates $\beta_j = u_j^2$,
/// and the mass $m_\infty$ of the missing fast part (a near-delta kernel, taken at $\tau_1 = 1$).
#[derive(Clone, Debug, PartialEq)]
pub struct Kernel {
    /// $w_j$.
    pub weights: Vec<f64>,
    /// $\beta_j$.
    pub rates: Vec<f64>,
    /// $m_\infty$.
    pub fast_mass: f64,
}

impl Default for Kernel {
    /// $u_{min} = 10^{-8}$, $u_{max} = 100$, $h = 0.25$ (93 nodes; the method's $h = 0.35$ leaves
    /// the trapezoid's aliasing error $e^{-\pi^2/(2h)} \approx 10^{-6}$, measured $2\cdot10^{-6}$): the
    /// kernel to $1.1\cdot10^{-7}$ relative for $10^{-2} \le \tau \le 10^2$ (tested; the worst at
    /// $\tau = 10^2$ from the cut at $u_{min}$; at $\tau = 10^{-3}$ the
    /// cut at $u_{max}$ leaves $\mathrm{erfc}(u_{max}\sqrt\tau) \approx 10^{-5}$, and below it the
    /// fast mass $m_\infty$ stands in for the kernel, beyond $10^2$ the cut at $u_{min}$ costs
    /// $(2/\pi)u_{min}\sqrt{\pi\tau}$), the fast part's first neglected moment
    /// $2/(3\pi u_{max}^3)\,\dddot A \approx 2\cdot10^{-7}\dddot A$.
    fn default() -> Kernel {
        Kernel::new(1e-8, 100.0, 0.25)
    }
}

impl Kernel {
    /// The kernel for nodes from `u_min` to `u_max` at step `h` in $\ln u$.
    pub fn new(u_min: f64, u_max: f64, h: f64) -> Kernel {
        let count = ((u_max / u_min).ln() / h).round() as usize + 1;
        let (mut weights, mut rates) = (Vec::with_capacity(count), Vec::with_capacity(count));
        for j in 0..count {
            let u = (u_min.ln() + j as f64 * h).exp();
            weights.push(2.0 / PI * h * u);
            rates.push(u * u);
        }
        let tau1 = 1.0;
        let tail: f64 = weights
            .iter()
            .zip(&rates)
            .map(|(w, b)| w * (1.0 - (-b * tau1).exp()) / b)
            .sum();
        Kernel {
            weights,
            rates,
            fast_mass: 2.0 * (tau1 / PI).sqrt() - tail,
        }
    }

    /// $\sum_jw_je^{-\beta_j\tau} \approx 1/\sqrt{\pi\tau}$.
    pub fn kernel(&self, tau: f64) -> f64 {
        self.weights
            .iter()
            .zip(&self.rates)
            .map(|(w, b)| w * (-b * tau).exp())
            .sum()
    }

    /// Number of nodes J.
    pub fn len(&self) -> usize {
        self.weights.len()
    }

    /// True when there are no nodes.
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }
}

/// The kinetic energy stored in the Stokes layers at time `t` (method B5):
/// $K = \frac{2}{\sqrt\pi}\iint_0^t\ddot A(s)^T(cD)\ddot A(s')\,[\sqrt{t-s} + \sqrt{t-s'} - \sqrt{2t-s-s'}]\,ds\,ds'$
/// ($2c = \varepsilon/\lambda$), from the accelerations `history` $(t_i, \ddot A(t_i))$ in time
/// order, interpolated linearly between them (the steps of a run are small against the
/// time scale of $\ddot A$), by Gauss-Legendre on 24 pieces of 16 nodes in each variable (the
/// kernel is continuous; its square-root cusps at $s, s' = t$ cost $10^{-5}$ relative, measured
/// against 48 pieces).
pub fn layer_energy(history: &[(f64, Vec<f64>)], t: f64, cd: &DMatrix<f64>) -> f64 {
    layer_energy_on(history, t, cd, 24)
}

fn layer_energy_on(history: &[(f64, Vec<f64>)], t: f64, cd: &DMatrix<f64>, pieces: usize) -> f64 {
    if history.len() < 2 || cd.nrows() == 0 {
        return 0.0;
    }
    let n = cd.nrows();
    let rule = crate::quadrature::unit_rule(16);
    let mut nodes = Vec::with_capacity(pieces * rule.len());
    for k in 0..pieces {
        for &(x, w) in &rule {
            let s = (k as f64 + x) / pieces as f64 * t;
            let seg = history
                .partition_point(|h| h.0 < s)
                .clamp(1, history.len() - 1)
                - 1;
            let ((t0, a0), (t1, a1)) = (&history[seg], &history[seg + 1]);
            let f = if t1 > t0 {
                ((s - t0) / (t1 - t0)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let acc = DVector::from_fn(n, |i, _| a0[i] + f * (a1[i] - a0[i]));
            nodes.push((s, w * t / pieces as f64, acc));
        }
    }
    let images: Vec<DVector<f64>> = nodes.iter().map(|(_, _, a)| cd * a).collect();
    let mut total = 0.0;
    for (i, (s, ws, _)) in nodes.iter().enumerate() {
        for (sp, wsp, ap) in &nodes {
            let kernel = (t - s).sqrt() + (t - sp).sqrt() - (2.0 * t - s - sp).sqrt();
            total += ws * wsp * kernel * images[i].dot(ap);
        }
    }
    2.0 / PI.sqrt() * total
}

/// $D^{1/2}U(t)$ on a uniform grid by the L1 product-integration rule (method B7, the
/// cross-check): $\frac{2}{\sqrt\pi\Delta t}\sum_{j<n}(U_{j+1} - U_j)[\sqrt{t_n - t_j} - \sqrt{t_n - t_{j+1}}]$
/// for samples $U_j = U(j\Delta t)$, at the last sample. Order 3/2 for smooth U.
pub fn half_derivative_l1(samples: &[f64], dt: f64) -> f64 {
    let n = samples.len().saturating_sub(1);
    let tn = n as f64 * dt;
    (0..n)
        .map(|j| {
            let (a, b) = (j as f64 * dt, (j + 1) as f64 * dt);
            (samples[j + 1] - samples[j]) * ((tn - a).sqrt() - (tn - b).sqrt())
        })
        .sum::<f64>()
        * 2.0
        / (PI.sqrt() * dt)
}

/// $D^{1/2}U(t)$ for a known smooth $\dot U$ (method B7, post-processing): the substitution
/// $s = t - \theta^2$ gives $\frac{2}{\sqrt\pi}\int_0^{\sqrt t}\dot U(t - \theta^2)\,d\theta$, a smooth
/// integrand, by Gauss-Legendre on `pieces` pieces of 16 nodes.
pub fn half_derivative_quadrature(u_dot: impl Fn(f64) -> f64, t: f64, pieces: usize) -> f64 {
    let rule = crate::quadrature::unit_rule(16);
    let r = t.sqrt();
    let h = r / pieces as f64;
    let mut total = 0.0;
    for k in 0..pieces {
        for &(x, w) in &rule {
            let theta = (k as f64 + x) * h;
            total += w * h * u_dot(t - theta * theta);
        }
    }
    2.0 / PI.sqrt() * total
}

/// The exact $D^{1/2}$ of $U = e^{\sigma t} - 1$: $\sigma^{1/2}e^{\sigma t}\mathrm{erf}((\sigma t)^{1/2})$
/// (method B10.3), for $\sigma > 0$.
pub fn half_derivative_of_exponential(sigma: f64, t: f64) -> f64 {
    sigma.sqrt() * (sigma * t).exp() * libm::erf((sigma * t).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::unit_rule;
    use crate::small::fields::{Flow, Side};
    use crate::{Chamber, Truncation};

    /// Method B10.1: D from its closed form against Gauss-Legendre quadrature of the slip of the
    /// modal potentials' gradient (the sheet's faces: u at y = 0+-, the side walls: v at x = 0, 1
    /// over the whole height), several (N, L_y, M).
    #[test]
    fn slip_gram_by_quadrature() {
        for (n, ly, m) in [(2, 2.0, 1), (3, 1.0, 6), (6, 2.0, 12), (5, 0.7, 30)] {
            let tr = Truncation::with_fluid_modes(n, m).unwrap();
            let c = fluttering_derive::Coefficients::new(tr);
            let d = slip_gram(n, m, ly).unwrap();
            let flows: Vec<Flow> = (0..n)
                .map(|i| {
                    let mut e = vec![0.0; n];
                    e[i] = 1.0;
                    Flow::new(&c, ly, &e)
                })
                .collect();
            // Pieces of at most one wavelength of the highest fluid mode.
            let pieces = (2 * m).max(4);
            let rule = unit_rule(20);
            let mut q = DMatrix::zeros(n, n);
            for k in 0..pieces {
                for &(s, w) in &rule {
                    let x = (k as f64 + s) / pieces as f64;
                    let wx = w / pieces as f64;
                    let (yy, wy) = (
                        (k as f64 + s) / pieces as f64 * ly / 2.0,
                        w / pieces as f64 * ly / 2.0,
                    );
                    for a in 0..n {
                        for b in 0..n {
                            let mut sum = 0.0;
                            // Sheet faces.
                            for side in [Side::Upper, Side::Lower] {
                                sum += wx
                                    * flows[a].velocity(x, 0.0, side)[0]
                                    * flows[b].velocity(x, 0.0, side)[0];
                            }
                            // Side walls, both halves.
                            for (side, sign) in [(Side::Upper, 1.0), (Side::Lower, -1.0)] {
                                for wall in [0.0, 1.0] {
                                    sum += wy
                                        * flows[a].velocity(wall, sign * yy, side)[1]
                                        * flows[b].velocity(wall, sign * yy, side)[1];
                                }
                            }
                            q[(a, b)] += sum;
                        }
                    }
                }
            }
            let err = (&q - &d).amax() / d.amax();
            assert!(err < 1e-12, "N={n} L_y={ly} M={m}: {err:e}\n{q}\n{d}");
        }
        // N = 2, M = 1 against the closed forms.
        let d = slip_gram(2, 1, 2.0).unwrap();
        let [d11, d22] = slip_gram_n2(2.0);
        assert!((d[(0, 0)] / d11 - 1.0).abs() < 1e-14 && (d[(1, 1)] / d22 - 1.0).abs() < 1e-14);
        assert_eq!(d[(0, 1)], 0.0);
    }

    /// Method B3: D converges like M^-3 as the fluid sum grows.
    #[test]
    fn slip_gram_converges_like_m_cubed() {
        let reference = slip_gram(4, 4096, 2.0).unwrap();
        let err = |m| (slip_gram(4, m, 2.0).unwrap() - &reference).amax() / reference.amax();
        let (e1, e2) = (err(64), err(128));
        let order = (e1 / e2).log2();
        assert!(
            (2.5..3.5).contains(&order),
            "order {order} ({e1:e}, {e2:e})"
        );
        assert!(err(slip_modes(4)) < 3e-8);
    }

    /// Method B3: the front and back walls' D against the 2-D quadrature of grad phi_n . grad
    /// phi_k over the chamber, times 2/W (both walls).
    #[test]
    fn front_back_gram_by_quadrature() {
        let (n, lambda, ly, span) = (3, 0.3, 1.5, 2.0);
        let tr = Truncation::new(n).unwrap();
        let m = ModalMatrices::new(tr, Chamber::new(lambda, ly).unwrap());
        let d = front_back_gram(&m, span);
        let c = fluttering_derive::Coefficients::new(tr);
        let flow = |i: usize| {
            let mut e = vec![0.0; n];
            e[i] = 1.0;
            Flow::new(&c, ly, &e)
        };
        let rule = unit_rule(40);
        for a in 0..n {
            for b in 0..n {
                let (fa, fb) = (flow(a), flow(b));
                let mut q = 0.0;
                for (side, sign) in [(Side::Upper, 1.0), (Side::Lower, -1.0)] {
                    for &(x, wx) in &rule {
                        for &(s, wy) in &rule {
                            let y = sign * s * ly / 2.0;
                            let (u, v) = (fa.velocity(x, y, side), fb.velocity(x, y, side));
                            q += wx * wy * ly / 2.0 * (u[0] * v[0] + u[1] * v[1]);
                        }
                    }
                }
                let want = 2.0 / span * q;
                assert!(
                    (d[(a, b)] - want).abs() < 1e-10 * d.amax(),
                    "({a},{b}): {} vs {want}",
                    d[(a, b)]
                );
            }
        }
    }

    /// Method B10.3: the kernel over the range of a run, and the SOE response to e^{sigma t} - 1
    /// and to sin(omega t) from rest against their exact half-derivatives.
    #[test]
    fn sum_of_exponentials_against_exact_responses() {
        let k = Kernel::default();
        for tau in [1e-2, 0.1, 1.0, 10.0, 1e2] {
            let exact = 1.0 / (PI * tau).sqrt();
            assert!((k.kernel(tau) / exact - 1.0).abs() < 2e-7, "tau = {tau}");
        }
        // Integrate z_j' = U'' ... for U = e^{sigma t} - 1: z_j(t) = int_0^t e^{-beta_j (t-s)} U'(s) ds
        // in closed form, then D^{1/2}U = sum w_j z_j + m_inf U'.
        let sigma = 16.0;
        for t in [0.2, 0.5, 1.0] {
            let z: f64 = k
                .weights
                .iter()
                .zip(&k.rates)
                .map(|(w, b)| w * sigma * ((sigma * t).exp() - (-b * t).exp()) / (sigma + b))
                .sum();
            let soe = z + k.fast_mass * sigma * (sigma * t).exp();
            let exact = half_derivative_of_exponential(sigma, t);
            // The fast part's first neglected moment: 2/(3 pi u_max^3) sigma^(3/2) = 1.4e-5
            // relative at the largest growth rate of the model (sigma ~ sqrt3 pi^2 = 17).
            let moment = 2.0 / (3.0 * PI * 100f64.powi(3)) * sigma.powf(1.5);
            assert!(
                (soe / exact - 1.0).abs() < 1.2 * moment,
                "t = {t}: {soe} vs {exact}"
            );
        }
        // sin(omega t): the response to U' = omega cos(omega t) against the quadrature of the
        // half-derivative, and its approach to omega^(1/2) sin(omega t + pi/4).
        let omega: f64 = 14.0;
        for t in [0.3f64, 2.0, 30.0] {
            let z: f64 = k
                .weights
                .iter()
                .zip(&k.rates)
                .map(|(w, b)| {
                    // int_0^t e^{-b(t-s)} omega cos(omega s) ds
                    let (c, s) = ((omega * t).cos(), (omega * t).sin());
                    w * omega * (b * c + omega * s - b * (-b * t).exp()) / (b * b + omega * omega)
                })
                .sum();
            let soe = z + k.fast_mass * omega * (omega * t).cos();
            let quad = half_derivative_quadrature(
                |s| omega * (omega * s).cos(),
                t,
                64 + (8.0 * t) as usize * 8,
            );
            // Bounded by the fast part's neglected moment, 2/(3 pi u_max^3) omega^3 = 5.8e-4 here.
            let moment = 2.0 / (3.0 * PI * 100f64.powi(3)) * omega.powi(3);
            assert!((soe - quad).abs() < moment, "t = {t}: {soe} vs {quad}");
        }
        let t = 200.0;
        let quad = half_derivative_quadrature(|s| omega * (omega * s).cos(), t, 4096);
        let limit = omega.sqrt() * (omega * t + PI / 4.0).sin();
        // The approach is algebraic: the difference is O(t^-1/2)/omega.
        assert!((quad - limit).abs() < 0.02, "{quad} vs {limit}");
    }

    /// Method B5: the layers' stored energy for an exponentially growing slip (the shape of a
    /// run's growth), on 24 pieces against 48, and against the direct double integral of the
    /// profile: K = (1/2) int w^2 deta with w the layer's defect under U' = e^{sigma s}.
    #[test]
    fn layer_energy_converges() {
        let (sigma, t) = (4.0, 1.5);
        let history: Vec<(f64, Vec<f64>)> = (0..=30000)
            .map(|i| i as f64 * t / 30000.0)
            .map(|s| (s, vec![(sigma * s).exp()]))
            .collect();
        let cd = DMatrix::from_element(1, 1, 0.5);
        let (k24, k48) = (
            layer_energy_on(&history, t, &cd, 24),
            layer_energy_on(&history, t, &cd, 48),
        );
        assert!((k24 / k48 - 1.0).abs() < 1e-5, "{k24} vs {k48}");
        // c = 1/2 is the coefficient of rho = nu = 1 (eps/lambda = 1): K = (1/2) int w^2, with
        // w(eta, t) = int_0^t U''(s) erfc(eta/(2 sqrt(t - s))) ds, U'' = sigma e^{sigma s}:
        // here the slip is A' with A'' = e^{sigma s}, so U' = e^{sigma s}.
        let rule = unit_rule(24);
        let mut direct = 0.0;
        let top = 20.0 * t.sqrt();
        for pe in 0..40 {
            for &(x, we) in &rule {
                let eta = (pe as f64 + x) / 40.0 * top;
                let mut w = 0.0;
                // s = t - t q^2 clusters the nodes at s = t, where erfc changes fastest.
                for pq in 0..40 {
                    for &(q, wq) in &rule {
                        let qq = (pq as f64 + q) / 40.0;
                        let s = t - t * qq * qq;
                        let r = (t - s).max(1e-300).sqrt();
                        w += wq / 40.0
                            * 2.0
                            * t
                            * qq
                            * (sigma * s).exp()
                            * libm::erfc(eta / (2.0 * r));
                    }
                }
                direct += 0.5 * we * top / 40.0 * w * w;
            }
        }
        assert!((k48 / direct - 1.0).abs() < 1e-4, "{k48} vs {direct}");
    }

    /// Method B10.4: the L1 rule has order 3/2.
    #[test]
    fn l1_rule_has_order_three_halves() {
        let sigma = 2.0;
        let t = 1.0;
        let exact = half_derivative_of_exponential(sigma, t);
        let err = |steps: usize| {
            let dt = t / steps as f64;
            let u: Vec<f64> = (0..=steps)
                .map(|j| (sigma * j as f64 * dt).exp() - 1.0)
                .collect();
            (half_derivative_l1(&u, dt) - exact).abs()
        };
        let order = (err(200) / err(400)).log2();
        assert!((1.35..1.65).contains(&order), "order {order}");
    }

    /// Method B10.2: the wall shear of a Stokes layer under a growing slip, from a Crank-Nicolson
    /// solution of w_t = w_etaeta (nu = 1), equals D^{1/2}U; the impulsive closed forms hold.
    #[test]
    fn stokes_layer_against_crank_nicolson() {
        let sigma = 4.0;
        let t_end = 0.8;
        let (cells, length) = (4000usize, 8.0);
        let h = length / cells as f64;
        let steps = 4000usize;
        let dt = t_end / steps as f64;
        // w = U - u: w(0, t) = U(t), w(L, t) = 0, w(eta, 0) = 0; interior unknowns 1..cells-1.
        let u_wall = |t: f64| (sigma * t).exp() - 1.0;
        let k = cells - 1;
        let r = dt / (2.0 * h * h);
        let mut w = vec![0.0; k];
        // Thomas algorithm for (1 + 2r) w_i - r w_{i-1} - r w_{i+1} = rhs.
        let (a, b) = (-r, 1.0 + 2.0 * r);
        for step in 0..steps {
            let (t0, t1) = (step as f64 * dt, (step + 1) as f64 * dt);
            let mut rhs: Vec<f64> = (0..k)
                .map(|i| {
                    let left = if i == 0 { u_wall(t0) } else { w[i - 1] };
                    let right = if i + 1 == k { 0.0 } else { w[i + 1] };
                    (1.0 - 2.0 * r) * w[i] + r * (left + right)
                })
                .collect();
            rhs[0] += r * u_wall(t1);
            let mut cp = vec![0.0; k];
            let mut dp = vec![0.0; k];
            cp[0] = a / b;
            dp[0] = rhs[0] / b;
            for i in 1..k {
                let m = b - a * cp[i - 1];
                cp[i] = a / m;
                dp[i] = (rhs[i] - a * dp[i - 1]) / m;
            }
            w[k - 1] = dp[k - 1];
            for i in (0..k - 1).rev() {
                w[i] = dp[i] - cp[i] * w[i + 1];
            }
        }
        // Wall shear -w_eta(0) by a second-order one-sided difference.
        let shear = -(-3.0 * u_wall(t_end) + 4.0 * w[0] - w[1]) / (2.0 * h);
        let exact = half_derivative_of_exponential(sigma, t_end);
        assert!((shear / exact - 1.0).abs() < 1e-4, "{shear} vs {exact}");
        // Impulsive start (Stokes' first problem, U0 = 1, nu = rho = 1): the stored energy
        // K_s = (1/2) int w^2 and the heat Phi_s = int int w_eta^2 by quadrature of the exact
        // profile w = erfc(eta/(2 sqrt t)), against (2 - sqrt2)(t/pi)^(1/2) and sqrt2 (t/pi)^(1/2),
        // and W_s = int tau U dt = 2 (t/pi)^(1/2) = K_s + Phi_s.
        let t: f64 = 0.7;
        let rule = unit_rule(32);
        // K_s: one quadrature in eta over [0, 20 sqrt t].
        let top = 20.0 * t.sqrt();
        let mut k_s = 0.0;
        for piece in 0..40 {
            for &(x, wq) in &rule {
                let eta = (piece as f64 + x) / 40.0 * top;
                let we = libm::erfc(eta / (2.0 * t.sqrt()));
                k_s += 0.5 * wq * top / 40.0 * we * we;
            }
        }
        // Phi_s = int_0^t ds int_0^inf w_eta^2 deta, w_eta^2 = exp(-eta^2/(2s))/(pi s): the
        // inner integral over [0, 20 sqrt s] at each s, the outer with s = t q^2 (smooth in q).
        let mut phi_s = 0.0;
        for &(q, wt) in &rule {
            let s = t * q * q;
            let top = 20.0 * s.sqrt();
            let mut inner = 0.0;
            for piece in 0..20 {
                for &(x, wq) in &rule {
                    let eta = (piece as f64 + x) / 20.0 * top;
                    inner += wq * top / 20.0 * (-eta * eta / (2.0 * s)).exp() / (PI * s);
                }
            }
            phi_s += wt * 2.0 * t * q * inner;
        }
        let root = (t / PI).sqrt();
        assert!(
            (k_s / ((2.0 - 2f64.sqrt()) * root) - 1.0).abs() < 1e-10,
            "K_s = {k_s}"
        );
        assert!(
            (phi_s / (2f64.sqrt() * root) - 1.0).abs() < 1e-10,
            "Phi_s = {phi_s}"
        );
        assert!(((k_s + phi_s) / (2.0 * root) - 1.0).abs() < 1e-10);
    }
}
