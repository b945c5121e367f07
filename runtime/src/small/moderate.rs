//! Closed forms of the moderate-time analysis (sec. moderate-time): the two-mode energy, the
//! energies and pressure at the peak time, the peak-time integral and its logarithmic law.
//!
//! ```
//! use fluttering_runtime::small::moderate::{derived_peak_constant, discussion_peak_constant};
//! assert!((derived_peak_constant() - 1.8912436).abs() < 1e-6);
//! assert!((discussion_peak_constant() - 2.0).abs() < 1e-14);
//! ```

use crate::closed_form::{claimed, ids};
use crate::Error;
use std::f64::consts::PI;

/// $\frac{128\tanh(\pi L_y/2)}{9\pi^3\lambda}$: the added mass of mode 2 at $N = 2$ (relative to
/// the sheet's $\frac14$).
fn added_mass_2(lambda: f64, ly: f64) -> f64 {
    128.0 * (PI * ly / 2.0).tanh() / (9.0 * PI.powi(3) * lambda)
}

/// $E$ at $N = 2$ (eq. two-modes-approx):
/// $\frac14(1 + \frac{8L_y}{\pi^2\lambda})\dot A_1^2 + \frac14(1 + \frac{128\tanh(\pi L_y/2)}{9\pi^3\lambda})\dot A_2^2 + \frac{\pi^4}{4}A_1^2 + 4\pi^4 A_2^2$.
pub fn two_mode_energy(lambda: f64, ly: f64, a: [f64; 2], adot: [f64; 2]) -> f64 {
    let e = 0.25 * (1.0 + 8.0 * ly / (PI * PI * lambda)) * adot[0] * adot[0]
        + 0.25 * (1.0 + added_mass_2(lambda, ly)) * adot[1] * adot[1]
        + PI.powi(4) / 4.0 * a[0] * a[0]
        + 4.0 * PI.powi(4) * a[1] * a[1];
    claimed(ids::TWO_MODE_ENERGY, e)
}

/// $E^k_{sh}(t_p)/(3\pi^2\Delta) = 1/(1 + \frac{128\tanh(\pi L_y/2)}{9\pi^3\lambda})$ (eq. energies-Ek-Ef-1).
pub fn peak_kinetic_fraction(lambda: f64, ly: f64) -> f64 {
    claimed(ids::PEAK_KINETIC, 1.0 / (1.0 + added_mass_2(lambda, ly)))
}

/// $E_f(t_p)/(3\pi^2\Delta) = 1/(1 + \frac{9\pi^3\lambda}{128\tanh(\pi L_y/2)})$ (eq. energies-Ek-Ef-2).
pub fn peak_fluid_fraction(lambda: f64, ly: f64) -> f64 {
    claimed(
        ids::PEAK_FLUID,
        1.0 / (1.0 + 1.0 / added_mass_2(lambda, ly)),
    )
}

/// $\delta_1 = 128\Delta\tanh(\pi L_y/2)/(3\pi\lambda)$ and
/// $\delta_2 = 27\pi^5\Delta\lambda/[128\tanh(\pi L_y/2)]$ (sec. elasto-hydrodynamic-energetic-interplay).
pub fn peak_energy_limits(delta: f64, lambda: f64, ly: f64) -> (f64, f64) {
    let th = (PI * ly / 2.0).tanh();
    (
        claimed(ids::DELTA_1, 128.0 * delta * th / (3.0 * PI * lambda)),
        claimed(
            ids::DELTA_2,
            27.0 * PI.powi(5) * delta * lambda / (128.0 * th),
        ),
    )
}

/// $\bar p_{ud}(t_p) \simeq -\frac{432\pi^5 L_y\Delta^{1/2}}{9\pi^3\lambda + 128\tanh(\pi L_y/2)}$
/// (eq. maximum-ave-pud).
pub fn peak_pressure(delta: f64, lambda: f64, ly: f64) -> f64 {
    let p = -432.0 * PI.powi(5) * ly * delta.sqrt()
        / (9.0 * PI.powi(3) * lambda + 128.0 * (PI * ly / 2.0).tanh());
    claimed(ids::PEAK_PRESSURE, p)
}

/// Limits of eq. maximum-ave-pud: $-48\pi^2 L_y\Delta^{1/2}/\lambda$ ($\lambda \gg 1$) and
/// $-(27\pi^5/8)L_y\Delta^{1/2}/\tanh(\pi L_y/2)$ ($\lambda \ll 1$).
pub fn peak_pressure_limits(delta: f64, lambda: f64, ly: f64) -> (f64, f64) {
    (
        claimed(
            ids::PEAK_PRESSURE_SOLID,
            -48.0 * PI * PI * ly * delta.sqrt() / lambda,
        ),
        claimed(
            ids::PEAK_PRESSURE_FLUID,
            -27.0 * PI.powi(5) / 8.0 * ly * delta.sqrt() / (PI * ly / 2.0).tanh(),
        ),
    )
}

/// $A_1(0) = 32 v_{du}(0)/(3\pi + \pi^3)$: the first-mode projection of the asymmetric static
/// shape (footnote of sec. moderate-time).
pub fn initial_first_amplitude(v0: f64) -> f64 {
    claimed(ids::INITIAL_A1, 32.0 * v0 / (3.0 * PI + PI.powi(3)))
}

/// $A_2(0) = \sqrt{\Delta/\pi^2 - A_1(0)^2/4}$, which puts the two-mode state on eq. eom-An-2
/// (footnote of sec. moderate-time).
pub fn initial_second_amplitude(delta: f64, v0: f64) -> f64 {
    let a1 = initial_first_amplitude(v0);
    claimed(
        ids::INITIAL_A2,
        (delta / (PI * PI) - a1 * a1 / 4.0).max(0.0).sqrt(),
    )
}

/// $\sqrt{432\pi^3\Delta + [9\pi(\sigma^2 - 12\pi^4) + 16(3\pi^4 - \sigma^2)\tanh(\pi L_y/2)/L_y]A_1^2}\,/\,(6\sqrt3\pi^{3/2})$:
/// the numerator of eq. sigma-tp-analytic.
fn peak_time_numerator(delta: f64, ly: f64, sigma: f64, a1: f64) -> f64 {
    let s2 = sigma * sigma;
    let num = 432.0 * PI.powi(3) * delta
        + (9.0 * PI * (-12.0 * PI.powi(4) + s2)
            + 16.0 * (3.0 * PI.powi(4) - s2) / (ly / (PI * ly / 2.0).tanh()))
            * a1
            * a1;
    num.sqrt() / (6.0 * 3f64.sqrt() * PI.powf(1.5))
}

/// $\sigma t_p = \int_{A_1(0)}^{2\Delta^{1/2}/\pi} \frac{\sqrt{432\pi^3\Delta + [9\pi(\sigma^2 - 12\pi^4) + 16(3\pi^4 - \sigma^2)\tanh(\pi L_y/2)/L_y]A_1^2}}{6\sqrt3\pi^{3/2}\sqrt{(A_1^2 - a_*^2)(4\Delta - \pi^2A_1^2)}}\,dA_1$,
/// $a_*^2 = \frac{8v_{du}(0)^2}{3+\pi^2}$ (eq. sigma-tp-analytic), by tanh-sinh quadrature.
///
/// Both ends are singular or nearly so: $a_*$ sits 0.4% below $A_1(0)$ and the upper end has an
/// inverse square root. The lower half is integrated in $r = \sqrt{A_1^2 - a_*^2}$
/// ($dA_1/\sqrt{A_1^2 - a_*^2} = dr/A_1$) on geometric pieces (the integrand varies like
/// $1/A_1$ over as many decades as $\Delta^{1/2}/v_{du}(0)$); the upper half in
/// $t = \sqrt{2\Delta^{1/2}/\pi - A_1}$, where $4\Delta - \pi^2A_1^2 = \pi^2 t^2(2\Delta^{1/2}/\pi + A_1)$
/// cancels without round-off.
pub fn peak_time_integral(delta: f64, ly: f64, sigma: f64, v0: f64) -> Result<f64, Error> {
    let lo = initial_first_amplitude(v0);
    let hi = 2.0 * delta.sqrt() / PI;
    let mid = hi / 2.0;
    let a_star2 = 8.0 * v0 * v0 / (3.0 + PI * PI);
    if !(lo > 0.0 && lo < mid) {
        return Err(Error::out_of_range(
            "v_du(0)",
            v0,
            "in (0, v_du^cr) for the peak-time integral",
        ));
    }
    let check = |out: quadrature::Output, a: f64, b: f64| -> Result<f64, Error> {
        if !out.integral.is_finite() || out.error_estimate > 1e-11 * out.integral.abs().max(1.0) {
            return Err(Error::Quadrature {
                what: "peak-time integral",
                estimate: out.error_estimate,
                tolerance: 1e-11 * out.integral.abs().max(1.0),
                a,
                b,
            });
        }
        Ok(out.integral)
    };
    let (r_lo, r_mid) = ((lo * lo - a_star2).sqrt(), (mid * mid - a_star2).sqrt());
    // At most 600 geometric pieces (a ratio of 4^600 between the ends): a bound on the work.
    if !(r_lo > 0.0 && r_mid.is_finite() && r_mid > r_lo && (r_mid / r_lo).log(4.0) < 600.0) {
        return Err(Error::Infeasible {
            what: "peak-time integral",
            quantity: "the decades (base 4) its range spans",
            value: (r_mid / r_lo).log(4.0),
            bound: 600.0,
        });
    }
    let mut edges = vec![r_lo];
    while edges[edges.len() - 1] * 4.0 < r_mid {
        let next = edges[edges.len() - 1] * 4.0;
        edges.push(next);
    }
    edges.push(r_mid);
    let mut total = 0.0;
    for w in edges.windows(2) {
        let out = quadrature::double_exponential::integrate(
            |r| {
                let a1 = (a_star2 + r * r).sqrt();
                peak_time_numerator(delta, ly, sigma, a1)
                    / (a1 * (4.0 * delta - PI * PI * a1 * a1).sqrt())
            },
            w[0],
            w[1],
            1e-14,
        );
        total += check(out, w[0], w[1])?;
    }
    let t_max = (hi - mid).sqrt();
    let out = quadrature::double_exponential::integrate(
        |t| {
            let a1 = hi - t * t;
            // 2t dt times 1/(t pi sqrt(hi + a1) sqrt(a1^2 - a*^2)).
            2.0 * peak_time_numerator(delta, ly, sigma, a1)
                / (PI * (hi + a1).sqrt() * (a1 * a1 - a_star2).sqrt())
        },
        0.0,
        t_max,
        1e-14,
    );
    total += check(out, mid, hi)?;
    Ok(claimed(ids::PEAK_TIME_INTEGRAL, total))
}

/// $\sigma t_p \simeq \ln(c\,\Delta^{1/2}/v_{du}(0))$ (eq. scaling-sigma-tp).
pub fn peak_time_law(c: f64, delta: f64, v0: f64) -> f64 {
    claimed(ids::PEAK_TIME_LAW, (c * delta.sqrt() / v0).ln())
}

/// The paper's constant in eq. scaling-sigma-tp: $c \simeq 2.9$.
pub const PAPER_PEAK_CONSTANT: f64 = 2.9;

/// $\bar p_{ud} = \frac{2L_y}{\pi\lambda}\ddot A_1$: the mean pressure difference at $N = 2$
/// (sec. moderate-time, from eqs. benuolli-kin-1, phi-exp and am-sol).
pub fn mean_pressure_n2(lambda: f64, ly: f64, a1_ddot: f64) -> f64 {
    claimed(ids::PBAR_N2, 2.0 * ly / (PI * lambda) * a1_ddot)
}

/// $v_{du} = 4A_1/\pi$: the volume difference at $N = 2$ (sec. moderate-time, eq. ysh-exp).
pub fn volume_n2(a1: f64) -> f64 {
    claimed(ids::VDU_N2, 4.0 * a1 / PI)
}

/// The constant implied by eq. exp-sigma-tp-2:
/// $\frac{\pi\sqrt{3(15+2\pi^2)}}{3+\pi^2}v_{du}^{cr} = 2\Delta^{1/2}$, i.e. $c = 2$ exactly.
pub fn discussion_peak_constant() -> f64 {
    let c = PI * (3.0 * (15.0 + 2.0 * PI * PI)).sqrt() / (3.0 + PI * PI)
        * crate::small::statics::v_critical(1.0);
    claimed(ids::DISCUSSION_PEAK_CONSTANT, c)
}

/// The constant $c$ of eq. scaling-sigma-tp derived here from eq. sigma-tp-analytic in the
/// solid-dominated limit $\sigma = \sqrt3\pi^2$ as $v_{du}(0) \to 0$ (docs/claims.md, DYN-4):
/// with $s = \pi A_1/(2\Delta^{1/2})$ the integral is
/// $\int_{s_0}^1 \sqrt{4-3s^2}\,/\,(\sqrt{1-s^2}\sqrt{4s^2-\epsilon^2})\,ds$,
/// $\epsilon = \pi\sqrt{8/(3+\pi^2)}\,v_{du}(0)/\Delta^{1/2}$, $s_0 = 16 v_{du}(0)/((3+\pi^2)\Delta^{1/2})$,
/// whose expansion is $\ln(4/\epsilon) - \operatorname{arccosh}(2s_0/\epsilon) + I$ with
/// $I = \int_0^1 \frac{f(s)-2}{2s}ds = 2\ln2 + \frac{\sqrt3}{2}\ln(2-\sqrt3)$, so
/// $$c = \frac4\pi\sqrt{\frac{3+\pi^2}{8}}\;4(2-\sqrt3)^{\sqrt3/2}\;
///   e^{-\operatorname{arccosh}\left(32/(\pi\sqrt{8(3+\pi^2)})\right)} = 1.8912\ldots$$
pub fn derived_peak_constant() -> f64 {
    let sq3 = 3f64.sqrt();
    let q = 3.0 + PI * PI;
    let c = 4.0 / PI
        * (q / 8.0).sqrt()
        * 4.0
        * (2.0 - sq3).powf(sq3 / 2.0)
        * (-(32.0 / (PI * (8.0 * q).sqrt())).acosh()).exp();
    claimed(ids::INTEGRAL_PEAK_CONSTANT, c)
}

/// The exact constant $c$ of the $N = 2$ dynamics,
/// $\sigma t_p = \ln(c\,\Delta^{1/2}/v_{du}(0)) + O(v_{du}(0)^2/\Delta)$ as $v_{du}(0) \to 0$ (derived here; docs/derivations.md section 1):
/// on the constraint ellipse $A_1 = (2\Delta^{1/2}/\pi)\sin\varphi$,
/// $A_2 = (\Delta^{1/2}/\pi)\cos\varphi$ eq. eom-An is one degree of freedom with inertia
/// $\propto \cos^2\varphi + r\sin^2\varphi$, $r = T_{22}/(4T_{11}) = (1 + g_2)/(4(1 + g_1))$,
/// $g_1 = 8L_y/(\pi^2\lambda)$, $g_2 = 128\tanh(\pi L_y/2)/(9\pi^3\lambda)$, and potential
/// $\pi^2\Delta(1 + 3\cos^2\varphi)$; energy conservation from rest at
/// $\sin\varphi_0 = \pi A_1(0)/(2\Delta^{1/2}) = 16v_{du}(0)/((3+\pi^2)\Delta^{1/2})$ gives
/// $\sigma t_p = \int_{\varphi_0}^{\pi/2}\sqrt{\cos^2\varphi + r\sin^2\varphi}\,/\sqrt{\sin^2\varphi - \sin^2\varphi_0}\,d\varphi
/// = \ln(4/\varphi_0) + J(r) + o(1)$, so
/// $$c = \frac{3+\pi^2}{4}e^{J(r)},\qquad J(r) = -\sqrt{1-r}\,u_1 + 2\operatorname{artanh}\Big(\sqrt{\tfrac{1-\sqrt r}{1+\sqrt r}}\tanh\tfrac{u_1}{2}\Big),\quad u_1 = \operatorname{arcsinh}\sqrt{(1-r)/r}$$
/// for $r < 1$ (every $L_y \gtrsim 0.05$); $J = -(1-r)\int_0^1 dc/(1 + \sqrt{r + (1-r)c^2})$
/// in general, used by Gauss-Legendre for $r \ge 1$. Solid-dominated ($r = 1/4$):
/// $c = \frac{3+\pi^2}{2}(2-\sqrt3)^{\sqrt3/2} = 2.05690$.
pub fn peak_constant(lambda: f64, ly: f64) -> f64 {
    peak_constant_with_inertance(lambda, ly, 0.0)
}

/// [`peak_constant`] with a channel's inertance $\iota$ (extension A, method A5.4): the
/// uniform-flow inertia $g_1 = 8(L_y + \iota)/(\pi^2\lambda)$, the $\tanh$ term keeps $L_y$;
/// then $\sigma_\iota t_p = \ln(c\,\Delta^{1/2}/v_{du}(0)) + O(v_{du}(0)^2)$ with
/// $\sigma_\iota$ the growth rate with the inertance. $\iota = 0$ is [`peak_constant`].
pub fn peak_constant_with_inertance(lambda: f64, ly: f64, iota: f64) -> f64 {
    let g1 = 8.0 * (ly + iota) / (PI * PI * lambda);
    let g2 = added_mass_2(lambda, ly);
    let r = (1.0 + g2) / (4.0 * (1.0 + g1));
    let j = if r < 1.0 {
        let q = 1.0 - r;
        let u1 = (q / r).sqrt().asinh();
        -q.sqrt() * u1
            + 2.0 * (((1.0 - r.sqrt()) / (1.0 + r.sqrt())).sqrt() * (u1 / 2.0).tanh()).atanh()
    } else {
        let q = 1.0 - r;
        -q * crate::quadrature::unit_rule(40)
            .iter()
            .map(|&(c, w)| w / (1.0 + (r + q * c * c).sqrt()))
            .sum::<f64>()
    };
    claimed(ids::EXACT_PEAK_CONSTANT, (3.0 + PI * PI) / 4.0 * j.exp())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fractions_sum_to_one() {
        for (l, ly) in [(0.01, 2.0), (10.0, 0.5)] {
            assert!(
                (peak_kinetic_fraction(l, ly) + peak_fluid_fraction(l, ly) - 1.0).abs() < 1e-15
            );
        }
    }

    #[test]
    fn discussion_constant_is_two() {
        assert!((discussion_peak_constant() - 2.0).abs() < 1e-14);
    }

    #[test]
    fn derived_constant_matches_the_integral_as_v0_vanishes() {
        // sigma t_p - ln(Delta^(1/2)/v0) -> ln c; the O(v0^2) remainder is negligible at 1e-9.
        let delta = 0.01;
        let v0 = 1e-9 * crate::small::statics::v_critical(delta);
        let st = peak_time_integral(delta, 2.0, 3f64.sqrt() * PI * PI, v0).unwrap();
        let c = (st - (delta.sqrt() / v0).ln()).exp();
        assert!(
            (c - derived_peak_constant()).abs() < 1e-6,
            "{c} vs {}",
            derived_peak_constant()
        );
    }
}
