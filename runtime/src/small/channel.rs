//! A connecting channel between the two halves (the Discussion's first caveat), as a lumped
//! element: the method of `docs/method/extensions.md#part-a-a-connecting-channel`.
//!
//! Fluid leaves the upper half uniformly through $y = L_y/2$, passes a one-dimensional channel
//! and re-enters the lower half through $y = -L_y/2$; the paper's periodic condition is the
//! channel of zero length and zero loss. With the net flux through the sheet
//! $Q = \int_0^1 \partial_t y\,dx = w_0\cdot\dot A$ ($w_{0,n} = W(n, 0)$), the channel's
//! pressure drop in the flow direction is
//! $$\Delta p_{ch} = \frac{\iota}{\lambda}\dot Q + rQ + kQ|Q| \qquad\text{(A.0)}$$
//! with the inertance $\iota$ (kinetic energy $\frac{\iota}{2\lambda}Q^2$), the linear
//! resistance $r$ and the quadratic loss $k$. The equations of motion, halved as the paper's
//! are (its $T$ is half the mass matrix), become
//! $$T_\iota\ddot A + (V - F_xC)A + \tfrac12(rQ + kQ|Q|)w_0 = 0,\qquad
//!   T_\iota = T + \frac{\iota}{2\lambda}w_0w_0^T, \qquad\text{(A.1)}$$
//! i.e. $L_y \to L_y + \iota$ in the uniform-flow term of $T$ only, and the energy budget is
//! $E + W_r + W_k = E(0)$ with $W_r = \int rQ^2$, $W_k = \int k|Q|^3$ (A.3). The linear
//! stability is the quadratic eigenproblem of [`crate::small::damped`]; the dynamics carry the
//! channel in [`crate::small::dynamics`].
//!
//! ```
//! use fluttering_runtime::small::channel::{growth_rate_n2, Channel};
//! // No channel: the paper's eq. growth-rate-2nd-app.
//! let paper = fluttering_runtime::small::stability::growth_rate_n2(0.1, 2.0);
//! assert!((growth_rate_n2(0.1, 2.0, Channel::none()) - paper).abs() < 1e-15);
//! // A resistance lowers the growth rate.
//! let slow = growth_rate_n2(0.1, 2.0, Channel::new(0.0, 5.0, 0.0)?);
//! assert!(slow < paper);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::closed_form::{claimed, ids};
use crate::small::matrices::ModalMatrices;
use crate::Error;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// The lumped channel: inertance $\iota$, linear resistance $r$, quadratic loss $k$ (all
/// nondimensional, $\ge 0$; all zero is the paper's model).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Channel {
    inertance: f64,
    resistance: f64,
    loss: f64,
}

fn non_negative(name: &'static str, value: f64) -> Result<f64, Error> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(Error::out_of_range(name, value, "finite and >= 0"))
    }
}

impl Channel {
    /// A channel; each value finite and $\ge 0$ (an [`Error::OutOfRange`] naming the flag
    /// otherwise).
    pub fn new(inertance: f64, resistance: f64, loss: f64) -> Result<Channel, Error> {
        Ok(Channel {
            inertance: non_negative("channel_inertance", inertance)?,
            resistance: non_negative("channel_resistance", resistance)?,
            loss: non_negative("channel_loss", loss)?,
        })
    }

    /// No channel: the paper's periodic walls.
    pub const fn none() -> Channel {
        Channel {
            inertance: 0.0,
            resistance: 0.0,
            loss: 0.0,
        }
    }

    /// $\iota$.
    pub fn inertance(&self) -> f64 {
        self.inertance
    }

    /// $r$.
    pub fn resistance(&self) -> f64 {
        self.resistance
    }

    /// $k$.
    pub fn loss(&self) -> f64 {
        self.loss
    }

    /// True for the paper's model (every value zero).
    pub fn is_none(&self) -> bool {
        *self == Channel::none()
    }

    /// True when the channel dissipates energy ($r > 0$ or $k > 0$).
    pub fn dissipates(&self) -> bool {
        self.resistance > 0.0 || self.loss > 0.0
    }

    /// Eq. (A.0): $\Delta p_{ch} = (\iota/\lambda)\dot Q + rQ + kQ|Q|$.
    pub fn pressure_drop(&self, lambda: f64, q: f64, q_dot: f64) -> f64 {
        self.inertance / lambda * q_dot + self.resistance * q + self.loss * q * q.abs()
    }

    /// The generalized force's amplitude $g = \frac12(rQ + kQ|Q|)$ of the halved equation
    /// (A.1): the force on the modes is $g\,w_0$.
    pub fn damping_amplitude(&self, q: f64) -> f64 {
        0.5 * (self.resistance * q + self.loss * q * q.abs())
    }

    /// The dissipated powers $(rQ^2, k|Q|^3)$ (A.3).
    pub fn dissipation(&self, q: f64) -> (f64, f64) {
        (self.resistance * q * q, self.loss * q.abs().powi(3))
    }

    /// The matrices of the chamber with this channel's inertance: $T_\iota = T +
    /// \frac{\iota}{2\lambda}w_0w_0^T$ (V and C unchanged). The paper's matrices, unchanged
    /// (bit for bit), when $\iota = 0$.
    pub fn matrices(&self, m: &ModalMatrices) -> ModalMatrices {
        if self.inertance == 0.0 {
            return m.clone();
        }
        let w0 = flux_weights(m);
        let scale = fluttering_derive::uniform_flow_weight().to_f64() * self.inertance
            / m.chamber().lambda();
        m.with_added_mass(&(&w0 * w0.transpose() * scale))
    }

    /// The Rayleigh matrix of the linear stability, $R = \frac12 r\,w_0w_0^T$ ($k$ is
    /// quadratic in $Q$ and drops out of the linearization).
    pub fn rayleigh(&self, m: &ModalMatrices) -> DMatrix<f64> {
        let w0 = flux_weights(m);
        &w0 * w0.transpose() * (0.5 * self.resistance)
    }
}

/// $w_{0,n} = W(n, 0) = \int_0^1\sin(n\pi x)dx$ ($2/(n\pi)$ for odd n, 0 for even), so the net
/// flux through the sheet is $Q = w_0\cdot\dot A$.
pub fn flux_weights(m: &ModalMatrices) -> DVector<f64> {
    let c = fluttering_derive::Coefficients::new(m.truncation());
    DVector::from_fn(m.truncation().sheet_modes(), |i, _| c.w(i + 1, 0))
}

/// The $N = 2$ ($M = 1$) growth rate with a channel, eq. (A.5): on the tangent space $e_1$,
/// $T_{11}s^2 + (2r/\pi^2)s - 3\pi^4/4 = 0$ with $T_{11} = \frac14(1 + a_1)$,
/// $a_1 = 8(L_y + \iota)/(\pi^2\lambda)$, so
/// $$\sigma = \sqrt{\sigma_\iota^2 + b^2} - b,\quad \sigma_\iota = \frac{\sqrt3\pi^2}{\sqrt{1 + a_1}},
///   \quad b = \frac{4r\lambda}{\pi^2\lambda + 8(L_y + \iota)}.$$
/// With $\iota = r = 0$ it is the paper's eq. growth-rate-2nd-app. Evaluated as
/// $\sigma_\iota^2/(\sqrt{\sigma_\iota^2 + b^2} + b)$, the same number without the cancellation of
/// the difference when $b \gg \sigma_\iota$.
pub fn growth_rate_n2(lambda: f64, ly: f64, channel: Channel) -> f64 {
    let l = ly + channel.inertance;
    let s2 = 3.0 * PI.powi(4) / (1.0 + 8.0 * l / (PI * PI * lambda));
    let b = 4.0 * channel.resistance * lambda / (PI * PI * lambda + 8.0 * l);
    claimed(ids::CHANNEL_GROWTH_N2, s2 / ((s2 + b * b).sqrt() + b))
}

/// The overdamped limit of eq. (A.5): $\sigma \to 3\pi^6/(8r)$ as $r \to \infty$, independent of
/// $\lambda$, $L_y$ and $\iota$ (creep through the resistance).
pub fn overdamped_growth_rate(resistance: f64) -> f64 {
    claimed(
        ids::CHANNEL_OVERDAMPED,
        3.0 * PI.powi(6) / (8.0 * resistance),
    )
}

/// Eq. (A.6): the mean pressure jump at $t_p$ of the $N = 2$ dynamics with a channel, given
/// the fraction $w_d = (W_r + W_k)(t_p)/(3\pi^2\Delta)$ of the released energy lost by $t_p$:
/// $$\bar p_{ud}(t_p) = -\frac{432\pi^5(L_y + \iota)\Delta^{1/2}(1 - w_d)}{9\pi^3\lambda + 128\tanh(\pi L_y/2)}.$$
/// With no channel it is the paper's eq. maximum-ave-pud.
pub fn peak_pressure_n2(lambda: f64, ly: f64, delta: f64, channel: Channel, w_d: f64) -> f64 {
    let p = -432.0 * PI.powi(5) * (ly + channel.inertance) * delta.sqrt() * (1.0 - w_d)
        / (9.0 * PI.powi(3) * lambda + 128.0 * (PI * ly / 2.0).tanh());
    claimed(ids::CHANNEL_PEAK_PRESSURE, p)
}

/// The ratio of the channel's pressure drop to the load on the sheet at $t_p$ (method A5.3):
/// $R = \Delta p_{ch}(t_p)/\bar p_{ud}(t_p) = \iota/(L_y + \iota)$ at $N = 2$, independent of
/// $r$ and $k$ (they vanish with $Q(t_p) = 0$); for a pure inertance at all times and every N.
pub fn pressure_drop_ratio(ly: f64, channel: Channel) -> f64 {
    claimed(
        ids::CHANNEL_PRESSURE_RATIO,
        channel.inertance / (ly + channel.inertance),
    )
}

/// The channel of a physical device: a slit of length $l_c$, gap $h_c$ and width $W_c$ with a
/// loss coefficient $K$ on its mean velocity (entry + exit + bends), in SI units.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SlitChannel {
    /// Channel length $l_c$ (m).
    pub length: f64,
    /// Gap $h_c$ (m).
    pub gap: f64,
    /// Width $W_c$ (m).
    pub width: f64,
    /// Loss coefficient $K$ (dimensionless, $\ge 0$).
    pub loss_coefficient: f64,
}

/// The nondimensional channel of a [`SlitChannel`] (method A6) and the Womersley number that
/// decides whether the quasi-steady (Poiseuille) resistance applies.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ChannelParameters {
    /// $\iota = (l_c/L)(L W/a_c)$, $a_c = h_cW_c$.
    pub inertance: f64,
    /// $r = (12\varepsilon^2/\lambda)(l_c/L)(L/h_c)^3(W/W_c)$ (plane Poiseuille).
    pub resistance: f64,
    /// $k = \frac{K}{2\lambda}(LW/a_c)^2$.
    pub loss: f64,
    /// $\alpha = (h_c/2)(\tilde\sigma/\nu)^{1/2}$ at the given growth rate: $\alpha \lesssim 1$
    /// for the quasi-steady $r$; above it the slit impedance of eq. (A.8) applies (Stokes
    /// layers on the slit's walls).
    pub womersley: f64,
    /// True when $\alpha \le 1$.
    pub quasi_steady: bool,
}

impl SlitChannel {
    /// The nondimensional $\iota$, $r$, $k$ for a sheet of length $L$ (m) in a chamber of
    /// width $W$ (m), with the time scale $t_\star$ (s), $\lambda$, the kinematic viscosity
    /// $\nu$ (m^2/s) and the growth rate $\sigma$ (nondimensional) at which the Womersley number
    /// is evaluated.
    #[allow(clippy::too_many_arguments)]
    pub fn parameters(
        &self,
        sheet_length: f64,
        chamber_width: f64,
        t_star: f64,
        lambda: f64,
        kinematic_viscosity: f64,
        sigma: f64,
    ) -> Result<ChannelParameters, Error> {
        use crate::params::positive;
        let lc = positive("channel_length", self.length)?;
        let hc = positive("channel_gap", self.gap)?;
        let wc = positive("channel_width", self.width)?;
        let k = non_negative("channel_loss_coefficient", self.loss_coefficient)?;
        let nu = positive("viscosity", kinematic_viscosity)?;
        let (l, w) = (sheet_length, chamber_width);
        let area = hc * wc;
        let eps2 = nu * t_star / (l * l);
        Ok(ChannelParameters {
            inertance: lc / l * (l * w / area),
            resistance: 12.0 * eps2 / lambda * (lc / l) * (l / hc).powi(3) * (w / wc),
            loss: k / (2.0 * lambda) * (l * w / area).powi(2),
            womersley: hc / 2.0 * (sigma / t_star / nu).sqrt(),
            quasi_steady: hc / 2.0 * (sigma / t_star / nu).sqrt() <= 1.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Chamber, Truncation};

    #[test]
    fn bad_values_name_the_flag() {
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            let e = Channel::new(bad, 0.0, 0.0).unwrap_err();
            assert!(e.to_string().starts_with("channel_inertance = "), "{e}");
            let e = Channel::new(0.0, bad, 0.0).unwrap_err();
            assert!(e.to_string().starts_with("channel_resistance = "), "{e}");
            let e = Channel::new(0.0, 0.0, bad).unwrap_err();
            assert!(e.to_string().starts_with("channel_loss = "), "{e}");
        }
        assert!(Channel::new(0.0, 0.0, 0.0).unwrap().is_none());
    }

    /// Method A8.1: T_iota is T built with L_y + iota in the uniform-flow term only: at N = 2,
    /// M = 1, T_11 = (1 + 8(L_y + iota)/(pi^2 lambda))/4 (mode 1 has no m = 1 piece: W(1,1) = 0),
    /// and every entry with an even index is untouched, bit for bit.
    #[test]
    fn the_inertance_moves_only_the_uniform_term() {
        let (lambda, ly, iota) = (0.3, 2.0, 1.7);
        let m = ModalMatrices::new(
            Truncation::new(2).unwrap(),
            Chamber::new(lambda, ly).unwrap(),
        );
        let mi = Channel::new(iota, 0.0, 0.0).unwrap().matrices(&m);
        let t11 = 0.25 * (1.0 + 8.0 * (ly + iota) / (PI * PI * lambda));
        assert!((mi.t()[(0, 0)] - t11).abs() < 1e-14 * t11);
        assert_eq!(mi.t()[(1, 1)], m.t()[(1, 1)]);
        assert_eq!(mi.t()[(0, 1)], m.t()[(0, 1)]);
        let m8 = ModalMatrices::new(
            Truncation::new(8).unwrap(),
            Chamber::new(lambda, ly).unwrap(),
        );
        let m8i = Channel::new(iota, 0.0, 0.0).unwrap().matrices(&m8);
        for i in 0..8 {
            for k in 0..8 {
                if i % 2 == 1 || k % 2 == 1 {
                    assert_eq!(m8i.t()[(i, k)], m8.t()[(i, k)], "({i}, {k})");
                }
            }
        }
        // No inertance: the same matrices, bit for bit.
        assert_eq!(Channel::none().matrices(&m8).t(), m8.t());
    }

    /// Method A8.2: the uniform part of the modal flow (its x-average, by quadrature of the
    /// pointwise velocity of eq. phi-i-after-min) carries the flux Q = w0 . A' at every height,
    /// and its energy by 2-D quadrature, (1/(2 lambda)) int int <v>^2, equals the uniform-flow
    /// piece of T, (L_y/(2 lambda)) Q^2: the factor 1/2 that makes iota enter as L_y + iota.
    #[test]
    fn uniform_flow_energy_by_quadrature() {
        use crate::quadrature::unit_rule;
        use crate::small::fields::{Flow, Side};
        let (lambda, ly) = (0.7, 1.5);
        let tr = Truncation::new(5).unwrap();
        let m = ModalMatrices::new(tr, Chamber::new(lambda, ly).unwrap());
        let adot = [0.9, -0.3, 0.4, 0.2, -0.6];
        let q: f64 = flux_weights(&m).iter().zip(&adot).map(|(w, a)| w * a).sum();
        let flow = Flow::new(&fluttering_derive::Coefficients::new(tr), ly, &adot);
        let (rx, ry) = (unit_rule(48), unit_rule(16));
        let mut energy = 0.0;
        for (side, sign) in [(Side::Upper, 1.0), (Side::Lower, -1.0)] {
            for &(s, wy) in &ry {
                let y = sign * s * ly / 2.0;
                let mean: f64 = rx
                    .iter()
                    .map(|&(x, wx)| wx * flow.velocity(x, y, side)[1])
                    .sum();
                assert!((mean - q).abs() < 1e-13, "<v>({y}) = {mean}, Q = {q}");
                energy += wy * ly / 2.0 * mean * mean / (2.0 * lambda);
            }
        }
        let piece = ly / (2.0 * lambda) * q * q;
        assert!(
            (energy - piece).abs() < 1e-13 * piece,
            "{energy} vs {piece}"
        );
    }

    #[test]
    fn closed_form_limits() {
        // iota, r -> 0: the paper's formula exactly.
        for (l, ly) in [(1e-3, 2.0), (0.1, 2.0), (1e3, 0.5)] {
            let p = crate::small::stability::growth_rate_n2(l, ly);
            assert!((growth_rate_n2(l, ly, Channel::none()) - p).abs() < 1e-14 * p);
        }
        // r -> inf: 3 pi^6/(8 r), independent of lambda, L_y, iota (A8.4).
        for (l, ly, iota) in [(0.1, 2.0, 0.0), (10.0, 1.0, 3.0)] {
            let r = 1e7;
            let s = growth_rate_n2(l, ly, Channel::new(iota, r, 0.0).unwrap());
            assert!((s / overdamped_growth_rate(r) - 1.0).abs() < 1e-6, "{s}");
        }
    }

    #[test]
    fn slit_parameters_scale_as_written() {
        let slit = SlitChannel {
            length: 1e-3,
            gap: 1e-4,
            width: 5e-3,
            loss_coefficient: 1.5,
        };
        let p = slit
            .parameters(5.5e-3, 5e-3, 1e-3, 0.027, 1e-6, 3.0)
            .unwrap();
        // iota = l_c W/a_c = 1e-3 * 5e-3/(1e-4 * 5e-3) = 10.
        assert!((p.inertance - 10.0).abs() < 1e-12);
        // alpha = (h_c/2) sqrt(sigma/(t* nu)) = 5e-5 sqrt(3e9) = 2.739.
        assert!((p.womersley - 5e-5 * 3e9f64.sqrt()).abs() < 1e-12);
        assert!(!p.quasi_steady);
        let bad = SlitChannel { gap: 0.0, ..slit };
        assert!(bad
            .parameters(5.5e-3, 5e-3, 1e-3, 0.027, 1e-6, 3.0)
            .unwrap_err()
            .to_string()
            .starts_with("channel_gap"));
    }
}
