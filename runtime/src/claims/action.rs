//! MAT-7: the first variation of the action (appendix lag-mini, eqs. var-L and var-L1).
//!
//! The appendix integrates the variation of $\mathcal S = \int_0^T\mathcal L\,dt$ (eq.
//! lagrangian) by parts into the seven terms of eq. var-L, for arbitrary fields, and reduces
//! it to eq. var-L1 when the potentials are harmonic, have no flux through the side walls and
//! vanish, with their variations, on $y = \pm L_y/2$. Both steps are checked here on fields
//! that satisfy none of the paper's equations (var-L) or only the assumptions the appendix
//! names (var-L1):
//! * the numeric side is the Gateaux derivative $\frac{d}{d\varepsilon}\mathcal S[f +
//!   \varepsilon\,\delta f]$ at $\varepsilon = 0$, from the action evaluated by 3-D
//!   Gauss-Legendre quadrature at $\varepsilon = \pm h, \pm 2h$: $\mathcal S$ is a polynomial
//!   of degree 3 in $\varepsilon$ (the $F_x\,y_x^2$ term), for which the five-point stencil is
//!   exact, so the only error is round-off;
//! * the closed-form side is the appendix's expression, each term evaluated by quadrature of
//!   the fields' analytic derivatives (no finite differences, no action).
//!
//! Every field is a product of one-variable functions [`Wave`] with analytic derivatives.

use super::{entry, Entry, Rule};
use crate::closed_form::{claimed, ids};
use crate::Error;
use std::f64::consts::PI;

/// $a\sin(ks + c) + b\,e^{qs} + b_2 e^{q_2 s} + p_0 + p_1 s + p_2 s^2$ and its derivatives.
#[derive(Clone, Copy)]
struct Wave {
    a: f64,
    k: f64,
    c: f64,
    b: f64,
    q: f64,
    b2: f64,
    q2: f64,
    p: [f64; 3],
}

const ZERO: Wave = Wave::new(0.0, 0.0, 0.0, 0.0, 0.0, [0.0; 3]);
const ONE: Wave = Wave::poly([1.0, 0.0, 0.0]);

impl Wave {
    const fn new(a: f64, k: f64, c: f64, b: f64, q: f64, p: [f64; 3]) -> Wave {
        Wave {
            a,
            k,
            c,
            b,
            q,
            b2: 0.0,
            q2: 0.0,
            p,
        }
    }

    const fn poly(p: [f64; 3]) -> Wave {
        Wave::new(0.0, 0.0, 0.0, 0.0, 0.0, p)
    }

    /// $\cos(ks)$.
    const fn cos(k: f64) -> Wave {
        Wave::new(1.0, k, PI / 2.0, 0.0, 0.0, [0.0; 3])
    }

    /// $\sinh(k(L/2 - \sigma s))$, $\sigma = \pm 1$: harmonic partner of $\cos(ks)$ in x,
    /// vanishing on the wall $s = \sigma L/2$.
    fn sinh_to_wall(k: f64, l: f64, sigma: f64) -> Wave {
        Wave {
            b: 0.5 * (k * l / 2.0).exp(),
            q: -sigma * k,
            b2: -0.5 * (-k * l / 2.0).exp(),
            q2: sigma * k,
            ..ZERO
        }
    }

    /// The `n`-th derivative at `s`.
    fn d(&self, n: u32, s: f64) -> f64 {
        let trig =
            self.a * self.k.powi(n as i32) * (self.k * s + self.c + n as f64 * PI / 2.0).sin();
        let exp = self.b * self.q.powi(n as i32) * (self.q * s).exp()
            + self.b2 * self.q2.powi(n as i32) * (self.q2 * s).exp();
        let [p0, p1, p2] = self.p;
        let poly = match n {
            0 => p0 + p1 * s + p2 * s * s,
            1 => p1 + 2.0 * p2 * s,
            2 => 2.0 * p2,
            _ => 0.0,
        };
        trig + exp + poly
    }
}

/// A field of (t, x) or (t, x, y): the product of one wave per variable.
#[derive(Clone, Copy)]
struct Field {
    t: Wave,
    x: Wave,
    y: Wave,
}

impl Field {
    /// $\partial_t^i\partial_x^j\partial_y^k$ at (t, x, y).
    fn d(&self, (i, j, k): (u32, u32, u32), t: f64, x: f64, y: f64) -> f64 {
        self.t.d(i, t) * self.x.d(j, x) * self.y.d(k, y)
    }
}

/// One set of fields of the action: sheet, compression force, the two potentials.
#[derive(Clone, Copy)]
struct Fields {
    sheet: Field,
    force: Wave,
    upper: Field,
    lower: Field,
}

/// The problem: fields, their variations, the chamber.
struct Variation {
    f: Fields,
    df: Fields,
    lambda: f64,
    ly: f64,
    delta: f64,
    t_end: f64,
}

/// Gauss-Legendre rule of `q` nodes on [a, b].
fn on(a: f64, b: f64, q: usize) -> Vec<(f64, f64)> {
    super::numerics::rule(q)
        .into_iter()
        .map(|(s, w)| (a + (b - a) * s, (b - a) * w))
        .collect()
}

const Q: usize = 24;

impl Variation {
    /// The action of eq. lagrangian at f + eps df, by quadrature.
    fn action(&self, eps: f64) -> f64 {
        let (f, df) = (&self.f, &self.df);
        let y = |o, t, x| f.sheet.d(o, t, x, 0.0) + eps * df.sheet.d(o, t, x, 0.0);
        let fx = |t| f.force.d(0, t) + eps * df.force.d(0, t);
        let phi = |up: bool, o, t, x, yy| {
            let (a, b) = if up {
                (f.upper, df.upper)
            } else {
                (f.lower, df.lower)
            };
            a.d(o, t, x, yy) + eps * b.d(o, t, x, yy)
        };
        let (ts, xs) = (on(0.0, self.t_end, Q), on(0.0, 1.0, Q));
        let mut total = 0.0;
        for &(t, wt) in &ts {
            for &(x, wx) in &xs {
                let (yt, yx, yxx) = (y((1, 0, 0), t, x), y((0, 1, 0), t, x), y((0, 2, 0), t, x));
                let jump = phi(false, (0, 0, 0), t, x, 0.0) - phi(true, (0, 0, 0), t, x, 0.0);
                total += wt
                    * wx
                    * (0.5 * yt * yt - 0.5 * yxx * yxx
                        + fx(t) * (0.5 * yx * yx - self.delta)
                        + jump * yt / self.lambda);
                for (up, a, b) in [(true, 0.0, self.ly / 2.0), (false, -self.ly / 2.0, 0.0)] {
                    for &(yy, wy) in &on(a, b, Q) {
                        let gx = phi(up, (0, 1, 0), t, x, yy);
                        let gy = phi(up, (0, 0, 1), t, x, yy);
                        total -= wt * wx * wy * (gx * gx + gy * gy) / (2.0 * self.lambda);
                    }
                }
            }
        }
        total
    }

    /// $d\mathcal S/d\varepsilon$ at 0: five-point stencil, exact for the cubic in eps.
    fn gateaux(&self) -> f64 {
        let h = 0.5;
        let s = |e| self.action(e);
        (8.0 * (s(h) - s(-h)) - (s(2.0 * h) - s(-2.0 * h))) / (12.0 * h)
    }

    /// The seven terms of eq. var-L, in the order of its lines (line 6 split into its
    /// perimeter and volume parts).
    fn var_l_terms(&self) -> [f64; 7] {
        let (f, df) = (&self.f, &self.df);
        let y = |o, t, x| f.sheet.d(o, t, x, 0.0);
        let dy = |o, t, x| df.sheet.d(o, t, x, 0.0);
        let phi = |up: bool, o, t, x, yy| {
            if up {
                f.upper.d(o, t, x, yy)
            } else {
                f.lower.d(o, t, x, yy)
            }
        };
        let dphi = |up: bool, t, x, yy| {
            if up {
                df.upper.d((0, 0, 0), t, x, yy)
            } else {
                df.lower.d((0, 0, 0), t, x, yy)
            }
        };
        let l = self.lambda;
        let (ts, xs) = (on(0.0, self.t_end, Q), on(0.0, 1.0, Q));
        let mut terms = [0.0; 7];
        // Line 1: [(y_t + (phi_d - phi_u)/lambda) dy] from t = 0 to T, over x.
        for &(x, wx) in &xs {
            for (t, sign) in [(self.t_end, 1.0), (0.0, -1.0)] {
                let jump = phi(false, (0, 0, 0), t, x, 0.0) - phi(true, (0, 0, 0), t, x, 0.0);
                terms[0] += sign * wx * (y((1, 0, 0), t, x) + jump / l) * dy((0, 0, 0), t, x);
            }
        }
        for &(t, wt) in &ts {
            let fx = f.force.d(0, t);
            // Line 2: [-y_xx dy_x + (y_xxx + F_x y_x) dy] from x = 0 to 1, over t.
            for (x, sign) in [(1.0, 1.0), (0.0, -1.0)] {
                terms[1] += sign
                    * wt
                    * (-y((0, 2, 0), t, x) * dy((0, 1, 0), t, x)
                        + (y((0, 3, 0), t, x) + fx * y((0, 1, 0), t, x)) * dy((0, 0, 0), t, x));
            }
            for &(x, wx) in &xs {
                // p_u - p_d from eq. benuolli-kin-1: lambda p_i + phi_i,t = c(t).
                let dp = (phi(false, (1, 0, 0), t, x, 0.0) - phi(true, (1, 0, 0), t, x, 0.0)) / l;
                let balance =
                    y((2, 0, 0), t, x) + y((0, 4, 0), t, x) + fx * y((0, 2, 0), t, x) + dp;
                terms[2] -= wt * wx * balance * dy((0, 0, 0), t, x);
                let yx = y((0, 1, 0), t, x);
                terms[3] += wt * wx * (0.5 * yx * yx - self.delta) * df.force.d(0, t);
                terms[4] +=
                    wt * wx * (dphi(false, t, x, 0.0) - dphi(true, t, x, 0.0)) * y((1, 0, 0), t, x)
                        / l;
            }
            // Line 6: -(1/lambda) sum_i (oint grad phi_i . n_i dphi_i - int lap phi_i dphi_i).
            for (up, a, b) in [(true, 0.0, self.ly / 2.0), (false, -self.ly / 2.0, 0.0)] {
                let ys = on(a, b, Q);
                let mut perimeter = 0.0;
                for &(x, wx) in &xs {
                    // Bottom (y = a, n = -y) and top (y = b, n = +y) edges.
                    perimeter += wx
                        * (phi(up, (0, 0, 1), t, x, b) * dphi(up, t, x, b)
                            - phi(up, (0, 0, 1), t, x, a) * dphi(up, t, x, a));
                }
                for &(yy, wy) in &ys {
                    // Side walls x = 1 (n = +x) and x = 0 (n = -x).
                    perimeter += wy
                        * (phi(up, (0, 1, 0), t, 1.0, yy) * dphi(up, t, 1.0, yy)
                            - phi(up, (0, 1, 0), t, 0.0, yy) * dphi(up, t, 0.0, yy));
                    for &(x, wx) in &xs {
                        let lap = phi(up, (0, 2, 0), t, x, yy) + phi(up, (0, 0, 2), t, x, yy);
                        terms[6] += wt * wx * wy * lap * dphi(up, t, x, yy) / l;
                    }
                }
                terms[5] -= wt * perimeter / l;
            }
        }
        terms
    }

    /// Eq. var-L1: the sheet terms that remain once the potentials are harmonic with the wall
    /// conditions.
    fn var_l1(&self) -> f64 {
        let (f, df) = (&self.f, &self.df);
        let l = self.lambda;
        let mut total = 0.0;
        for &(t, wt) in &on(0.0, self.t_end, Q) {
            for &(x, wx) in &on(0.0, 1.0, Q) {
                let (du, dd) = (
                    df.upper.d((0, 0, 0), t, x, 0.0),
                    df.lower.d((0, 0, 0), t, x, 0.0),
                );
                let yt = f.sheet.d((1, 0, 0), t, x, 0.0);
                let (gu, gd) = (
                    f.upper.d((0, 0, 1), t, x, 0.0),
                    f.lower.d((0, 0, 1), t, x, 0.0),
                );
                total += wt * wx * ((dd - du) * yt / l - (gd * dd - gu * du) / l);
            }
        }
        total
    }
}

/// Arbitrary fields: no equation of the paper holds for them, no boundary term vanishes.
fn arbitrary(lambda: f64, ly: f64, delta: f64) -> Variation {
    let sheet = Field {
        t: Wave::new(0.3, 1.1, 0.2, 0.05, 0.7, [0.1, 0.0, 0.02]),
        x: Wave::new(0.08, 2.3, 0.3, 0.01, -0.9, [0.0, 0.02, -0.01]),
        y: ONE,
    };
    let dsheet = Field {
        t: Wave::new(0.0, 0.0, 0.0, 0.0, 0.0, [1.0, 0.5, 0.0]),
        x: Wave::new(1.0, 1.3, -0.4, 0.0, 0.0, [0.0, 0.0, 0.0]),
        y: ONE,
    };
    let upper = Field {
        t: Wave::new(0.0, 0.0, 0.0, 0.0, 0.0, [1.0, 0.5, 0.0]),
        x: Wave::new(0.3, 1.7, 0.2, 0.0, 0.0, [0.0, 0.0, 0.1]),
        y: Wave::new(0.0, 0.0, 0.0, 1.0, 0.6, [0.0, 0.0, 0.0]),
    };
    let lower = Field {
        t: Wave::new(0.0, 0.0, 0.0, 0.0, 0.0, [0.8, 0.0, -0.3]),
        x: Wave::new(0.4, 2.1, 0.0, 0.0, 0.0, [0.05, 0.0, 0.0]),
        y: Wave::new(0.2, 0.9, 1.2, 0.3, -0.5, [0.1, 0.0, 0.0]),
    };
    let dupper = Field {
        t: Wave::new(0.0, 0.0, 0.0, 0.0, 0.0, [1.0, -0.4, 0.0]),
        x: Wave::new(1.0, 0.9, PI / 2.0, 0.0, 0.0, [0.0, 0.0, 0.0]),
        y: Wave::new(0.0, 0.0, 0.0, 0.0, 0.0, [1.0, 0.0, 0.3]),
    };
    let dlower = Field {
        t: Wave::new(0.0, 0.0, 0.0, 0.0, 0.0, [0.0, 1.0, 0.0]),
        x: Wave::new(1.0, 1.1, 0.5, 0.0, 0.0, [0.0, 0.0, 0.0]),
        y: Wave::new(0.0, 0.0, 0.0, 1.0, -0.4, [0.0, 0.0, 0.0]),
    };
    Variation {
        f: Fields {
            sheet,
            force: Wave::new(0.0, 0.0, 0.0, 0.0, 0.0, [20.0, 3.0, 0.0]),
            upper,
            lower,
        },
        df: Fields {
            sheet: dsheet,
            force: Wave::new(0.0, 0.0, 0.0, 0.0, 0.0, [1.0, 0.0, -1.0]),
            upper: dupper,
            lower: dlower,
        },
        lambda,
        ly,
        delta,
        t_end: 1.0,
    }
}

/// Potentials with the appendix's assumptions, varied alone: $\cos(\pi m x)\sinh(\pi m
/// (L_y/2 \mp y))$ times a function of t is harmonic, has no flux through the side walls and
/// vanishes on $y = \pm L_y/2$; the variations are of the same kind (another m, another time
/// dependence). The sheet and the force are those of [`arbitrary`] and are not varied.
fn harmonic(lambda: f64, ly: f64, delta: f64) -> Variation {
    let mode = |m: f64, sigma: f64, t: Wave| Field {
        t,
        x: Wave::cos(PI * m),
        y: Wave::sinh_to_wall(PI * m, ly, sigma),
    };
    let base = arbitrary(lambda, ly, delta);
    let still = Field {
        t: ZERO,
        x: ZERO,
        y: ZERO,
    };
    Variation {
        f: Fields {
            upper: mode(1.0, 1.0, Wave::poly([0.02, 0.03, 0.0])),
            lower: mode(2.0, -1.0, Wave::new(0.01, 1.4, 0.3, 0.0, 0.0, [0.0; 3])),
            ..base.f
        },
        df: Fields {
            sheet: still,
            force: ZERO,
            upper: mode(2.0, 1.0, Wave::poly([1.0, -0.7, 0.0])),
            lower: mode(1.0, -1.0, Wave::poly([0.5, 0.0, 0.4])),
        },
        ..base
    }
}

/// MAT-7 (global): eqs. var-L and var-L1.
pub(super) fn mat7() -> Result<Vec<Entry>, Error> {
    let (lambda, ly, delta) = (0.1, 2.0, 0.01);
    let route = "Gateaux derivative of the action of eq. lagrangian: 3-D Gauss-Legendre quadrature (24 nodes per variable) at eps = +-0.5, +-1, five-point stencil exact for the action's cubic dependence on eps";
    let rule = |scale: f64, value: f64| {
        Rule::Identity {
        rtol: 1e-11 * scale / value.abs(),
        why: "quadrature of smooth fields to round-off; the stencil adds round-off of the largest term",
    }
    };
    let v = arbitrary(lambda, ly, delta);
    let terms = v.var_l_terms();
    let var_l = claimed(ids::VAR_L, terms.iter().sum());
    let numeric = v.gateaux();
    let scale = terms
        .iter()
        .map(|t| t.abs())
        .fold(v.action(1.0).abs(), f64::max);
    let h = harmonic(lambda, ly, delta);
    let var_l1 = claimed(ids::VAR_L1, h.var_l1());
    let numeric1 = h.gateaux();
    let scale1 = h.action(1.0).abs().max(var_l1.abs());
    let case = format!("lambda={lambda} L_y={ly} Delta={delta}, T = 1");
    Ok(vec![
        entry(
            "MAT-7a",
            "var-L",
            &format!("{case}, arbitrary fields"),
            &format!(
                "first variation of the action: eq. var-L (its lines: {}) vs dS/d eps",
                terms.map(|t| format!("{t:.4}")).join(", ")
            ),
            rule(scale, numeric),
            var_l,
            numeric,
        )
        .route(route)
        .cites(&[ids::VAR_L]),
        entry(
            "MAT-7b",
            "var-L1",
            &format!("{case}, harmonic potentials vanishing on the walls, varied alone"),
            "the variation reduced to the sheet: eq. var-L1 vs dS/d eps",
            rule(scale1, numeric1),
            var_l1,
            numeric1,
        )
        .route(route)
        .cites(&[ids::VAR_L1]),
    ])
}
