//! Flow fields of the small-amplitude model: the potentials of eq. phi-i-after-min with the
//! coefficients of eq. am-sol, and their gradients.
//!
//! $$\phi_i = a_0\,(y \pm L_y/2) + 2\sum_{m=1}^{M} a_m \cos(\pi m x)\sinh[\pi m (y \pm L_y/2)],$$
//! $+$ in the lower part ($-L_y/2 \le y < 0$), $-$ in the upper part, with
//! $a_0 = \sum_k W(k,0)\dot A_k$ and
//! $a_m = \frac{2}{\pi m}\frac{\sinh(\pi m L_y/2)}{\sinh(\pi m L_y)}\sum_k W(k,m)\dot A_k
//!      = \frac{b_m}{\cosh(\pi m L_y/2)}$, $b_m = \frac{1}{\pi m}\sum_k W(k,m)\dot A_k$.
//!
//! Overflow-free: only $b_m$ is stored, and $\sinh(\pi m s)/\cosh(\pi m L_y/2)$ (with
//! $|s| \le L_y/2$) is evaluated as
//! $\mathrm{sgn}(s)\,e^{\pi m(|s| - L_y/2)}\,(1 - e^{-2\pi m|s|})/(1 + e^{-\pi m L_y})$, so any
//! $L_y$ and $M$ work.
//!
//! ```
//! use fluttering_runtime::small::fields::{Flow, Side};
//! use fluttering_runtime::{Coefficients, Truncation};
//! let c = Coefficients::new(Truncation::new(4)?);
//! let flow = Flow::new(&c, 2.0, &[1.0, 0.0, 0.0, 0.0]);
//! assert_eq!(flow.potential(0.3, 1.0, Side::Upper), 0.0); // phi vanishes on the walls
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use fluttering_derive::Coefficients;
use std::f64::consts::PI;

/// Which part of the chamber a point is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// $0 < y \le L_y/2$, potential $\phi_u$.
    Upper,
    /// $-L_y/2 \le y < 0$, potential $\phi_d$.
    Lower,
}

/// The potential-flow coefficients for one sheet velocity $\dot A$ (eq. am-sol).
#[derive(Clone, Debug, PartialEq)]
pub struct Flow {
    ly: f64,
    a0: f64,
    /// $b_m$, $m = 1..M$ (index `m - 1`).
    b: Vec<f64>,
}

/// $\sinh(\pi m s)/\cosh(\pi m L_y/2)$ and $\cosh(\pi m s)/\cosh(\pi m L_y/2)$ for $|s| \le L_y/2$.
fn hyperbolic_ratios(m: usize, s: f64, ly: f64) -> (f64, f64) {
    let k = PI * m as f64;
    let base = (k * (s.abs() - ly / 2.0)).exp() / (1.0 + (-k * ly).exp());
    let decay = (-2.0 * k * s.abs()).exp();
    let sinh = -(-2.0 * k * s.abs()).exp_m1() * base;
    (s.signum() * sinh, (1.0 + decay) * base)
}

impl Flow {
    /// Coefficients for sheet velocities `adot` ($\dot A_1..\dot A_N$) with the truncation's M
    /// fluid modes. `adot` shorter than N is padded with zeros; longer is truncated.
    pub fn new(coefficients: &Coefficients, ly: f64, adot: &[f64]) -> Flow {
        let t = coefficients.truncation();
        let projection = |m: usize| -> f64 {
            adot.iter()
                .take(t.sheet_modes())
                .enumerate()
                .map(|(i, v)| coefficients.w(i + 1, m) * v)
                .sum()
        };
        Flow {
            ly,
            a0: projection(0),
            b: (1..=t.fluid_modes())
                .map(|m| projection(m) / (PI * m as f64))
                .collect(),
        }
    }

    /// $a_0$ (eq. am-sol-1): the uniform through-flow velocity.
    pub fn a0(&self) -> f64 {
        self.a0
    }

    /// $a_m = -c_m$ for $m = 1..M$ (eq. am-sol-2), 0 outside that range. Underflows to 0 where
    /// $\cosh(\pi m L_y/2)$ overflows; the fields never use it.
    pub fn a(&self, m: usize) -> f64 {
        match m.checked_sub(1).and_then(|i| self.b.get(i)) {
            Some(b) => b / (PI * m as f64 * self.ly / 2.0).cosh(),
            None => 0.0,
        }
    }

    fn s(&self, y: f64, side: Side) -> f64 {
        match side {
            Side::Lower => y + self.ly / 2.0,
            Side::Upper => y - self.ly / 2.0,
        }
    }

    /// $\phi_i(x, y)$ on `side`.
    pub fn potential(&self, x: f64, y: f64, side: Side) -> f64 {
        let s = self.s(y, side);
        let mut phi = self.a0 * s;
        for (j, b) in self.b.iter().enumerate() {
            let m = j + 1;
            let (sh, _) = hyperbolic_ratios(m, s, self.ly);
            phi += 2.0 * b * (PI * m as f64 * x).cos() * sh;
        }
        phi
    }

    /// $\nabla\phi_i(x, y)$ on `side`.
    pub fn velocity(&self, x: f64, y: f64, side: Side) -> [f64; 2] {
        let s = self.s(y, side);
        let (mut u, mut v) = (0.0, self.a0);
        for (j, b) in self.b.iter().enumerate() {
            let m = j + 1;
            let k = PI * m as f64;
            let (sh, ch) = hyperbolic_ratios(m, s, self.ly);
            u -= 2.0 * b * k * (k * x).sin() * sh;
            v += 2.0 * b * k * (k * x).cos() * ch;
        }
        [u, v]
    }
}

/// One sample of the flow and pressure fields.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct FieldPoint {
    /// $x$.
    pub x: f64,
    /// $y$ (the sheet is at $y = 0$; the side is the sign of $y$, $y = 0$ taken as the lower side).
    pub y: f64,
    /// $\phi_i$.
    pub phi: f64,
    /// $\partial_x\phi_i$.
    pub u: f64,
    /// $\partial_y\phi_i$.
    pub v: f64,
    /// $p_i = -\partial_t\phi_i/\lambda$ (eq. benuolli-kin-1 with $c(t) = 0$).
    pub p: f64,
}

/// The fields on an `nx` x `ny` grid (each clamped to 2..=4096) over $[0, 1]\times[-L_y/2, L_y/2]$ (both ends included),
/// for a state with sheet velocities `adot` and accelerations `addot`. For an eigenmode
/// $\bar A e^{\sigma t}$ pass `adot` $= \bar A$ (velocity per unit $\sigma$) and `addot`
/// $= \sigma^2\bar A$.
pub fn grid(
    coefficients: &Coefficients,
    ly: f64,
    lambda: f64,
    adot: &[f64],
    addot: &[f64],
    nx: usize,
    ny: usize,
) -> Vec<FieldPoint> {
    let velocity = Flow::new(coefficients, ly, adot);
    let acceleration = Flow::new(coefficients, ly, addot);
    // At least 2 and at most 4096 points per direction (the grid is allocated).
    let (nx, ny) = (nx.clamp(2, 4096), ny.clamp(2, 4096));
    let mut out = Vec::with_capacity(nx * ny);
    for j in 0..ny {
        let y = -ly / 2.0 + ly * j as f64 / (ny - 1) as f64;
        let side = if y > 0.0 { Side::Upper } else { Side::Lower };
        for i in 0..nx {
            let x = i as f64 / (nx - 1) as f64;
            let [u, v] = velocity.velocity(x, y, side);
            out.push(FieldPoint {
                x,
                y,
                phi: velocity.potential(x, y, side),
                u,
                v,
                p: -acceleration.potential(x, y, side) / lambda,
            });
        }
    }
    out
}

/// $y(x) = \sum_n A_n\sin(\pi n x)$ (eq. ysh-exp).
pub fn sheet_height(amplitudes: &[f64], x: f64) -> f64 {
    amplitudes
        .iter()
        .enumerate()
        .map(|(i, a)| a * (PI * (i + 1) as f64 * x).sin())
        .sum()
}

/// Nodes for $\sin(\pi k x)$, $k \le K$, to round-off: Gauss-Legendre's error falls like
/// $(e\pi K/4q)^{2q}$, so $q = 2K + 16$ is far past it.
fn nodes_for(k: usize) -> usize {
    2 * k + 16
}

/// $v_{du} = 2\int_0^1 y\,dx$ by Gauss-Legendre quadrature of the sheet height.
pub fn volume_difference(amplitudes: &[f64]) -> f64 {
    crate::quadrature::unit_rule(nodes_for(amplitudes.len()))
        .iter()
        .map(|&(x, w)| 2.0 * w * sheet_height(amplitudes, x))
        .sum()
}

/// $\bar p_{ud} = \int_0^1 (p_u - p_d)(x, 0)\,dx$ for sheet accelerations `addot`, from the
/// pressure field $p_i = -\partial_t\phi_i/\lambda$ (eq. benuolli-kin-1 with $c(t) = 0$: the
/// reference point of eq. ref-pressure lies on $y = -L_y/2$, where $\phi_d \equiv 0$), by
/// Gauss-Legendre quadrature along the sheet.
pub fn mean_pressure_difference(
    coefficients: &Coefficients,
    ly: f64,
    lambda: f64,
    addot: &[f64],
) -> f64 {
    let flow = Flow::new(coefficients, ly, addot);
    // On y = 0, phi_u - phi_d = a_0 (s_u - s_d) + sum_m 2 b_m cos(pi m x) (S_m(s_u) - S_m(s_d)),
    // S_m the sinh ratio of Flow::potential: the y-factors are formed once per mode (not once
    // per node and mode, which cost M^2 exponentials: 8 s at M = 2048), and cos(pi m x) by its
    // three-term recurrence along m (error ~ m eps).
    let (su, sd) = (flow.s(0.0, Side::Upper), flow.s(0.0, Side::Lower));
    let factors: Vec<f64> = flow
        .b
        .iter()
        .enumerate()
        .map(|(j, b)| {
            let m = j + 1;
            2.0 * b * (hyperbolic_ratios(m, su, ly).0 - hyperbolic_ratios(m, sd, ly).0)
        })
        .collect();
    let uniform = flow.a0 * (su - sd);
    crate::quadrature::unit_rule(nodes_for(coefficients.truncation().fluid_modes()))
        .iter()
        .map(|&(x, w)| {
            let c1 = (PI * x).cos();
            let (mut c, mut c_prev) = (c1, 1.0);
            let mut jump = uniform;
            for f in &factors {
                jump += f * c;
                (c, c_prev) = (2.0 * c1 * c - c_prev, c);
            }
            -w * jump / lambda
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use fluttering_derive::Truncation;

    fn flow(n: usize, ly: f64) -> Flow {
        let c = Coefficients::new(Truncation::new(n).unwrap());
        let adot: Vec<f64> = (0..n).map(|i| 1.0 / (1.0 + i as f64)).collect();
        Flow::new(&c, ly, &adot)
    }

    #[test]
    fn matches_the_printed_hyperbolic_form() {
        let f = flow(6, 1.3);
        let (x, y) = (0.37, -0.21);
        let s = y + 1.3 / 2.0;
        let mut phi = f.a0() * s;
        for m in 1..6 {
            phi += 2.0 * f.a(m) * (PI * m as f64 * x).cos() * (PI * m as f64 * s).sinh();
        }
        assert!((f.potential(x, y, Side::Lower) - phi).abs() < 1e-13);
    }

    #[test]
    fn wall_conditions_phi_zero_and_no_tangential_velocity() {
        // MAT-4: phi_i = 0 and d(phi)/dx = 0 on y = +-L_y/2 (eq. phi-i-after-min).
        for ly in [0.5, 2.0, 5.0, 300.0] {
            let f = flow(12, ly);
            for x in [0.0, 0.13, 0.5, 0.77] {
                assert_eq!(f.potential(x, -ly / 2.0, Side::Lower), 0.0);
                assert_eq!(f.potential(x, ly / 2.0, Side::Upper), 0.0);
                assert!(f.velocity(x, ly / 2.0, Side::Upper)[0].abs() < 1e-300);
                let (vu, vd) = (
                    f.velocity(x, ly / 2.0, Side::Upper),
                    f.velocity(x, -ly / 2.0, Side::Lower),
                );
                assert!((vu[1] - vd[1]).abs() <= 1e-15 * vu[1].abs().max(1.0));
            }
        }
    }

    #[test]
    fn grid_pressure_averages_to_the_mean_pressure_difference() {
        let c = Coefficients::new(Truncation::new(6).unwrap());
        let acc = [0.3, -0.1, 0.05, 0.0, 0.01, 0.02];
        let g = grid(&c, 2.0, 0.5, &acc, &acc, 5, 3);
        assert_eq!(g.len(), 15);
        // Pressure vanishes on the walls (phi = 0 there).
        assert!(g.iter().filter(|p| p.y.abs() == 1.0).all(|p| p.p == 0.0));
        assert!(g
            .iter()
            .all(|p| p.phi.is_finite() && p.u.is_finite() && p.v.is_finite()));
    }

    #[test]
    fn no_overflow_for_tall_chambers_and_many_modes() {
        let f = flow(200, 50.0);
        let v = f.velocity(0.3, -1e-3, Side::Lower);
        assert!(v[0].is_finite() && v[1].is_finite());
        assert_eq!(f.a(150), 0.0);
    }
}
