//! Independent numerical tools of the claims: Chebyshev interpolation on [0, 1] (for derivatives
//! and integrals of shapes given only pointwise), Gauss-Legendre sums, and sine projections.

use std::f64::consts::PI;

/// Chebyshev series on $[0, 1]$ of a function sampled at $n + 1$ Chebyshev-Lobatto points.
///
/// Differentiation multiplies round-off by about $n^2$ per derivative, which is why the
/// claims that use second derivatives state a tolerance of 1e-9 rather than 1e-10.
#[derive(Clone, Debug)]
pub struct Chebyshev {
    c: Vec<f64>,
}

impl Chebyshev {
    /// Interpolate `f` at $x_j = (1 + \cos(\pi j/n))/2$, $j = 0..n$ (coefficients by the
    /// direct cosine sum; n is small).
    pub fn fit(f: impl Fn(f64) -> f64, n: usize) -> Chebyshev {
        let values: Vec<f64> = (0..=n)
            .map(|j| f(0.5 * (1.0 + (PI * j as f64 / n as f64).cos())))
            .collect();
        let c = (0..=n)
            .map(|k| {
                let mut s = 0.0;
                for (j, v) in values.iter().enumerate() {
                    let w = if j == 0 || j == n { 0.5 } else { 1.0 };
                    s += w * v * (PI * (j * k) as f64 / n as f64).cos();
                }
                let w = if k == 0 || k == n { 0.5 } else { 1.0 };
                2.0 * w * s / n as f64
            })
            .collect();
        Chebyshev { c }
    }

    /// The derivative's series (d/dx on [0, 1] = 2 d/dt on [-1, 1]).
    pub fn derivative(&self) -> Chebyshev {
        let n = self.c.len() - 1;
        let mut b = vec![0.0; n + 2];
        for k in (1..=n).rev() {
            b[k - 1] = b[k + 1] + 2.0 * k as f64 * self.c[k];
        }
        b[0] *= 0.5;
        b.truncate(n.max(1));
        Chebyshev {
            c: b.into_iter().map(|x| 2.0 * x).collect(),
        }
    }

    /// Value at $x \in [0, 1]$ (Clenshaw).
    pub fn eval(&self, x: f64) -> f64 {
        let t = 2.0 * x - 1.0;
        let (mut b1, mut b2) = (0.0, 0.0);
        for &ck in self.c.iter().skip(1).rev() {
            let b0 = 2.0 * t * b1 - b2 + ck;
            b2 = b1;
            b1 = b0;
        }
        t * b1 - b2 + self.c[0]
    }
}

/// Gauss-Legendre rule on $[0, 1]$ with `q` nodes (the fields module's).
pub(crate) use crate::quadrature::unit_rule as rule;

/// $\int_0^1 f$ by a `q`-node Gauss-Legendre rule.
pub fn integrate(f: impl Fn(f64) -> f64, q: usize) -> f64 {
    rule(q).iter().map(|&(x, w)| w * f(x)).sum()
}

/// $A_k = 2\int_0^1 f(x)\sin(\pi k x)\,dx$ for $k = 1..=kmax$.
pub fn sine_coefficients(f: impl Fn(f64) -> f64, kmax: usize) -> Vec<f64> {
    let r = rule(2 * kmax + 64);
    let samples: Vec<(f64, f64, f64)> = r.iter().map(|&(x, w)| (x, w, f(x))).collect();
    (1..=kmax)
        .map(|k| {
            2.0 * samples
                .iter()
                .map(|&(x, w, y)| w * y * (PI * k as f64 * x).sin())
                .sum::<f64>()
        })
        .collect()
}

/// The static branches computed in sine modes, without the paper's closed forms: the road of
/// STA-1d and STA-3. With $y = \sum_k A_k\sin(\pi kx)$ the hinged static equation
/// $y'' + Fy = p\,x(1-x)/2$ (the twice-integrated $y'''' + Fy'' + p = 0$) is diagonal:
/// $A_k = 2p(1 - (-1)^k)/(\pi^3k^3(F - \pi^2k^2))$ for the load, plus a free $A_j$ where
/// $F = \pi^2j^2$ (the second mode on the asymmetric branch). The volume is
/// $v = 2\int y = \sum_k A_k\,2(1 - (-1)^k)/(\pi k)$ and the excess length
/// $\frac12\int y'^2 = \sum_k\pi^2k^2A_k^2/4$. Only odd $k$ carry the load; the sums run to
/// $k = 20001$ (terms fall like $k^{-6}$ and $k^{-8}$: the tail is below $10^{-20}$).
pub struct ModalStatics;

impl ModalStatics {
    const KMAX: usize = 20_001;

    /// Load amplitude per unit $p$: $a_k = A_k/p$ (odd $k$) at compression $F$.
    fn a(k: usize, f: f64) -> f64 {
        let k = k as f64;
        4.0 / (PI.powi(3) * k.powi(3) * (f - PI * PI * k * k))
    }

    /// $(\sum b_k a_k, \sum \pi^2k^2a_k^2/4)$ over odd $k$: volume and excess length per unit
    /// $p$ and $p^2$.
    fn sums(f: f64) -> (f64, f64) {
        let (mut v, mut c) = (0.0, 0.0);
        // Summed from the small terms up, so the tail is not lost against the first term.
        for k in (1..=Self::KMAX).rev().step_by(2) {
            let a = Self::a(k, f);
            v += a * 4.0 / (PI * k as f64);
            c += PI * PI * (k * k) as f64 * a * a / 4.0;
        }
        (v, c)
    }

    /// The asymmetric branch ($F = 4\pi^2$): $p$ for the volume `v`.
    pub fn asymmetric_pressure(v: f64) -> f64 {
        v / Self::sums(4.0 * PI * PI).0
    }

    /// Where the asymmetric branch ends: the volume at which the load modes alone use up the
    /// excess length `delta` (the free $\sin 2\pi x$ amplitude reaches zero), and $p$ there.
    pub fn critical(delta: f64) -> (f64, f64) {
        let (v1, c1) = Self::sums(4.0 * PI * PI);
        let p = (delta / c1).sqrt();
        (p * v1, p)
    }

    /// The symmetric branch at volume `v`: the compression $F \in (\pi^2, 4\pi^2)$ at which the
    /// load modes hold the excess length `delta` (Brent), and $p$.
    pub fn symmetric(delta: f64, v: f64) -> Option<(f64, f64)> {
        let excess = |f: f64| {
            let (vs, cs) = Self::sums(f);
            let p = v / vs;
            p * p * cs - delta
        };
        let mut conv = roots::SimpleConvergency {
            eps: 1e-15,
            max_iter: 200,
        };
        let f = roots::find_root_brent(
            1.0001 * PI * PI,
            4.0 * PI * PI * (1.0 - 1e-15),
            excess,
            &mut conv,
        )
        .ok()?;
        Some((f, v / Self::sums(f).0))
    }

    /// The shape $\sum_k pa_k\sin(\pi kx)$ of the load modes at compression `f`.
    pub fn shape(f: f64, p: f64, x: f64) -> f64 {
        (1..=2001)
            .step_by(2)
            .map(|k| p * Self::a(k, f) * (PI * k as f64 * x).sin())
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chebyshev_derivatives_of_a_known_function() {
        let f = |x: f64| (3.0 * x).sin() * x;
        let c = Chebyshev::fit(f, 40);
        let d1 = c.derivative();
        let d2 = d1.derivative();
        for x in [0.0, 0.3, 0.77, 1.0] {
            assert!((c.eval(x) - f(x)).abs() < 1e-14);
            let e1 = (3.0 * x).cos() * 3.0 * x + (3.0 * x).sin();
            let e2 = -9.0 * (3.0 * x).sin() * x + 6.0 * (3.0 * x).cos();
            assert!((d1.eval(x) - e1).abs() < 1e-12, "{}", d1.eval(x) - e1);
            assert!((d2.eval(x) - e2).abs() < 1e-9, "{}", d2.eval(x) - e2);
        }
    }
}
