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
pub(crate) use crate::small::fields::unit_rule as rule;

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
