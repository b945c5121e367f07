//! The fluid added-mass operator on a fixed curved sheet (`docs/method/finite-amplitude.md#the-fluid-operator`): normal velocity
//! $u_n(s)$ on the sheet $\mapsto$ potential jump $\mu = \phi_u - \phi_d$, by the first-kind
//! log-kernel boundary integral equation for the vortex-sheet strength $\gamma = \mu'$ with the
//! walled ($x = 0$, $x = L_x$), $y$-periodic Green's function and Dirichlet wall images,
//! discretized with Kress' graded quadrature at the two wall contacts.
//!
//! $$\int_0^1 \gamma(s')\,G_A(x(s), x(s'))\,ds' = -Q(s) + x(s)\,Q(1)/L_x,\qquad Q(s) = \int_0^s u_n,$$
//! $G_A(x, y) = G(x - y) - G(x - Ry)$, $R(x, y) = (-x, y)$, and
//! $\mu = \mu_0 + \int_0^s\gamma$, $\mu_0 = [-L_yQ(1) - L_x\Gamma(1) + \int_0^1 x\gamma]/L_x$.
//! Written here: no crate offers this Green's function or Kress' graded log quadrature.
//!
//! ```
//! use fluttering_runtime::finite::fluid::FluidOperator;
//! // A flat sheet moving up uniformly: mu = -L_y v.
//! let op = FluidOperator::new(|s| (s, 0.0), 1.0, 2.0, 64, 6.0)?;
//! let mu = op.mu_of(|_| 1.0).unwrap();
//! assert!(mu.iter().all(|m| (m + 2.0).abs() < 1e-12));
//! // Not an arclength parametrization (speed 0.99): a typed error, not a wrong added mass.
//! let bad = FluidOperator::new(|s| (0.99 * s, 0.0), 0.99, 2.0, 64, 6.0);
//! assert!(matches!(bad, Err(fluttering_runtime::Error::NotArclength { .. })));
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::linalg::{mul, mul_tr_vec, mul_vec};
use crate::Error;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Terms kept in the exponentially convergent series of $G$ (1e-16 needs ~20 at $L_y = 2$;
/// the loop also stops early once a term is below 1e-18 of the first).
const SERIES_TERMS: usize = 200;

/// Where the addition formulas give a node pair's $\sin a$ (and $\sinh b$): they are exact to
/// ~2 ulp absolute, below 1e-13 relative wherever $|\sin a| \ge$ this; closer pairs, whose
/// $\ln D$ needs $\sin a$ to relative accuracy, take their own calls.
const ADDITION_FLOOR: f64 = 1e-2;

/// A sine and cosine (or sinh and cosh) of one angle.
type Pair = (f64, f64);

/// The lowest and highest of `heights` (NaN-free heights give a finite span).
fn height_span(heights: impl Iterator<Item = f64>) -> (f64, f64) {
    heights.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
        (lo.min(y), hi.max(y))
    })
}

/// The doubly periodic Green's function of the reflected strip (period $P = 2L_x$ in $x$,
/// $L_y$ in $y$), $\nabla^2 G = \delta - 1/(PL_y)$.
#[derive(Clone, Debug)]
pub struct Green {
    p: f64,
    ly: f64,
    /// $k_p$ and $1/(k_p(e^{k_pL_y} - 1))$.
    series: Vec<(f64, f64)>,
    /// The regular part at $r \to 0$: $G = \frac{1}{2\pi}\ln r + G_0$.
    pub g0: f64,
}

impl Green {
    /// For a chamber of length `lx` and height `ly`.
    pub fn new(lx: f64, ly: f64) -> Green {
        let p = 2.0 * lx;
        let mut series: Vec<(f64, f64)> = Vec::new();
        for q in 1..=SERIES_TERMS {
            let k = 2.0 * PI * q as f64 / p;
            let c = 1.0 / (k * (k * ly).exp_m1());
            if c == 0.0 || (!series.is_empty() && c < 1e-18 * series[0].1) {
                break;
            }
            series.push((k, c));
        }
        let g0 = (2.0 * PI / p).ln() / (2.0 * PI)
            - ly / (12.0 * p)
            - 2.0 / p * series.iter().map(|(_, c)| c).sum::<f64>();
        Green { p, ly, series, g0 }
    }

    /// $G(r_x, r_y)$.
    pub fn eval(&self, rx: f64, ry: f64) -> f64 {
        self.kernel::<false>(rx, ry).0
    }

    /// $G$ and $\nabla G$ at $(r_x, r_y)$, $r \ne 0$, in one pass (the nonlinear stepper's
    /// shape derivative needs both for every node pair).
    pub fn value_and_gradient(&self, rx: f64, ry: f64) -> (f64, [f64; 2]) {
        self.kernel::<true>(rx, ry)
    }

    /// With $a = \pi r_x/P$, $b = \pi r_y/P$ (after wrapping $r_y$ into $[-L_y/2, L_y/2]$) and
    /// $D = \sinh^2b + \sin^2a$ (never $\cosh 2b - \cos 2a$, which cancels for the close node
    /// pairs of the grading):
    /// $G = \frac{\ln 4D}{4\pi} - \frac{r_y^2}{2PL_y} - \frac{L_y}{12P} - \frac2P\sum_q c_q\cos(k_qr_x)\cosh(k_qr_y)$,
    /// $\nabla G$ term by term. $k_q r = q\,(2a, 2b)$, so $\cos, \sin, \cosh, \sinh$ of every term
    /// come from three-term recurrences seeded by $\cos 2a = 1 - 2\sin^2a$,
    /// $\cosh 2b = 1 + 2\sinh^2b$: three transcendental calls per evaluation instead of four per
    /// term; the kernel is the assembly's hot path.
    fn kernel<const GRAD: bool>(&self, rx: f64, ry: f64) -> (f64, [f64; 2]) {
        let ry = self.wrap(ry);
        let (sa, ca) = (PI * rx / self.p).sin_cos();
        let shb = (PI * ry / self.p).sinh();
        self.kernel_of::<GRAD>(sa, ca, shb, ry)
    }

    /// The nodes' $(\sin, \cos)(\pi x/P)$ and $(\sinh, \cosh)(\pi y/P)$, from which the node
    /// pairs (and field points) take theirs by the addition formulas.
    fn node_tables(&self, x: &[(f64, f64)]) -> (Vec<Pair>, Vec<Pair>) {
        let trig = x.iter().map(|q| (PI * q.0 / self.p).sin_cos()).collect();
        let hyp = x
            .iter()
            .map(|q| {
                let b = PI * q.1 / self.p;
                (b.sinh(), b.cosh())
            })
            .collect();
        (trig, hyp)
    }

    /// $r_y$ wrapped into $[-L_y/2, L_y/2]$.
    fn wrap(&self, ry: f64) -> f64 {
        // Within half a period (every node pair of a sheet not near both floor and roof) there is
        // nothing to wrap, and no call to `round` (a library call on baseline x86-64).
        let t = ry / self.ly;
        if t.abs() < 0.5 {
            ry
        } else {
            ry - self.ly * t.round()
        }
    }

    /// The kernel from $(\sin a, \cos a)$, $\sinh b$ and the wrapped $r_y$ (so a pair's direct
    /// and image terms share $\sinh b$, and the sines may come from the nodes' own).
    fn kernel_of<const GRAD: bool>(&self, sa: f64, ca: f64, shb: f64, ry: f64) -> (f64, [f64; 2]) {
        let p = self.p;
        let d = shb * shb + sa * sa;
        let mut g =
            (4.0 * d).ln() / (4.0 * PI) - ry * ry / (2.0 * p * self.ly) - self.ly / (12.0 * p);
        let [c1, s1, h1, sh1] = double_angles(sa, ca, shb);
        let mut grad = if GRAD {
            [s1 / (4.0 * p * d), sh1 / (4.0 * p * d) - ry / (p * self.ly)]
        } else {
            [0.0; 2]
        };
        let (mut sum, mut gx, mut gy) = (0.0, 0.0, 0.0);
        for (&(k, coef), [c, s, h, sh]) in self.series.iter().zip(harmonics([c1, s1, h1, sh1])) {
            sum += coef * c * h;
            if GRAD {
                gx += coef * k * s * h;
                gy += coef * k * c * sh;
            }
        }
        g -= 2.0 / p * sum;
        if GRAD {
            grad[0] += 2.0 / p * gx;
            grad[1] -= 2.0 / p * gy;
        }
        (g, grad)
    }

    /// A node pair's direct and image terms together, $G_d - G_i$ with
    /// $G_d = G(x_i - x_j, r_y)$, $G_i = G(x_i + x_j, r_y)$ (sharing $r_y$ and $\sinh b$), and
    /// with `GRAD` both gradients; `direct` is `None` on the diagonal (its direct term is in the
    /// fixed matrix), where the value is $-G_i$. Fused where they share work: the $r_y^2$ and
    /// constant terms cancel in the difference, the logarithms make one,
    /// $\ln(D_d/D_i)/(4\pi)$, and the series' $\cosh, \sinh(2qb)$ recurrences are common; the
    /// assembly's hot path (one logarithm per pair instead of two). Without `series` the
    /// series' terms are left out (the assembly then adds them for all pairs at once, by
    /// [`Green::separable_series`]).
    #[inline(always)]
    fn pair<const GRAD: bool>(
        &self,
        direct: Option<(f64, f64)>,
        image: (f64, f64),
        shb: f64,
        ry: f64,
        series: bool,
    ) -> (f64, [f64; 2], [f64; 2]) {
        let p = self.p;
        let d_i = shb * shb + image.0 * image.0;
        let [ci1, si1, h1, sh1] = double_angles(image.0, image.1, shb);
        let (cd1, sd1, d_d) = match direct {
            Some((sa, ca)) => (1.0 - 2.0 * sa * sa, 2.0 * sa * ca, shb * shb + sa * sa),
            None => (1.0, 0.0, 0.0),
        };
        // The series of both terms, q = 1, 2, ...: cos/sin(2qa) of each, cosh/sinh(2qb) once.
        let (mut sum_d, mut sum_i) = (0.0, 0.0);
        let (mut gx_d, mut gy_d, mut gx_i, mut gy_i) = (0.0, 0.0, 0.0, 0.0);
        let (mut cd, mut sd, mut ci, mut si, mut h, mut sh) = (cd1, sd1, ci1, si1, h1, sh1);
        let (mut cd0, mut sd0, mut ci0, mut si0, mut h0, mut sh0) = (1.0, 0.0, 1.0, 0.0, 1.0, 0.0);
        let terms = if series { &self.series[..] } else { &[] };
        for &(k, coef) in terms {
            sum_i += coef * ci * h;
            if direct.is_some() {
                sum_d += coef * cd * h;
            }
            if GRAD {
                gx_i += coef * k * si * h;
                gy_i += coef * k * ci * sh;
                gx_d += coef * k * sd * h;
                gy_d += coef * k * cd * sh;
            }
            (cd, cd0) = (2.0 * cd1 * cd - cd0, cd);
            (sd, sd0) = (2.0 * cd1 * sd - sd0, sd);
            (ci, ci0) = (2.0 * ci1 * ci - ci0, ci);
            (si, si0) = (2.0 * ci1 * si - si0, si);
            (h, h0) = (2.0 * h1 * h - h0, h);
            (sh, sh0) = (2.0 * h1 * sh - sh0, sh);
        }
        let value = match direct {
            Some(_) => (d_d / d_i).ln() / (4.0 * PI) - 2.0 / p * (sum_d - sum_i),
            None => {
                -((4.0 * d_i).ln() / (4.0 * PI)
                    - ry * ry / (2.0 * p * self.ly)
                    - self.ly / (12.0 * p)
                    - 2.0 / p * sum_i)
            }
        };
        if !GRAD {
            return (value, [0.0; 2], [0.0; 2]);
        }
        let wall = ry / (p * self.ly);
        let gi = [
            si1 / (4.0 * p * d_i) + 2.0 / p * gx_i,
            sh1 / (4.0 * p * d_i) - wall - 2.0 / p * gy_i,
        ];
        let gd = match direct {
            Some(_) => [
                sd1 / (4.0 * p * d_d) + 2.0 / p * gx_d,
                sh1 / (4.0 * p * d_d) - wall - 2.0 / p * gy_d,
            ],
            None => [0.0; 2],
        };
        (value, gd, gi)
    }

    /// The series' part of the assembly's matrices for all node pairs at once, as products:
    /// with $S_q = \sin k_qx$, $C_q = \cos k_qx$, $\mathrm{Ch}_q = \cosh k_qy$,
    /// $\mathrm{Sh}_q = \sinh k_qy$ at each node, $\cos k_q(x_i - x_j) - \cos k_q(x_i + x_j) =
    /// 2S_q(i)S_q(j)$ and $\cosh k_q(y_i - y_j) = \mathrm{Ch}_q(i)\mathrm{Ch}_q(j) -
    /// \mathrm{Sh}_q(i)\mathrm{Sh}_q(j)$, so a pair's series in $G_d - G_i$ is
    /// $-\frac4P\sum_qc_q[(S\mathrm{Ch})_i(S\mathrm{Ch})_j - (S\mathrm{Sh})_i(S\mathrm{Sh})_j]$,
    /// one product of an $n\times 2Q$ by a $2Q\times n$ matrix; likewise the gradients'
    /// combinations, $X_- = -\frac4P[C\mathrm{Ch}\,|\,C\mathrm{Sh}]\,R$ and
    /// $Y = -\frac4P[S\mathrm{Sh}\,|\,S\mathrm{Ch}]\,R$ with
    /// $R = [k_qc_q(S\mathrm{Ch})_j;\ -k_qc_q(S\mathrm{Sh})_j]$, and $X_+ = -X_-^T$. The pair loop
    /// keeps the logarithms (cost per pair: one logarithm and the double angles, instead of
    /// the series' six recurrences and six sums per term).
    ///
    /// The values are the series of [`Green::pair`] (their sum in another order), which
    /// wraps $r_y$ into $[-L_y/2, L_y/2]$; the products need the unwrapped $y_i - y_j$, so
    /// they are used only where no pair wraps: `None` when the nodes' heights span
    /// $0.45L_y$ or more (there each pair keeps its own series). The terms grow at most like
    /// $\cosh k_q(|y_i| + |y_j|)$ against $\cosh k_q(y_i - y_j)$, so within that span the
    /// cancellation costs at most $e^{0.45k_qL_y}$ ulps of a term of size $e^{-k_qL_y}$.
    /// `trig` and `hyp` are the nodes' $(\sin, \cos)(\pi x/P)$ and $(\sinh, \cosh)(\pi y/P)$.
    fn separable_series(
        &self,
        trig: &[(f64, f64)],
        hyp: &[(f64, f64)],
        heights: impl Iterator<Item = f64>,
        grad: bool,
    ) -> Option<SeparableSeries> {
        let (lo, hi) = height_span(heights);
        let fits = hi - lo < 0.45 * self.ly; // false for NaN heights too
        if !fits {
            return None;
        }
        let (n, nq) = (trig.len(), self.series.len());
        // Column q of each: S Ch, S Sh, C Ch, C Sh at every node.
        let (mut sc, mut ss, mut cc, mut cs) = (
            DMatrix::zeros(n, nq),
            DMatrix::zeros(n, nq),
            DMatrix::zeros(n, nq),
            DMatrix::zeros(n, nq),
        );
        for i in 0..n {
            let ((sa, ca), (shb, _)) = (trig[i], hyp[i]);
            for (q, [c, s, ch, sh]) in harmonics(double_angles(sa, ca, shb)).take(nq).enumerate() {
                sc[(i, q)] = s * ch;
                ss[(i, q)] = s * sh;
                cc[(i, q)] = c * ch;
                cs[(i, q)] = c * sh;
            }
        }
        let f = -4.0 / self.p;
        // The right factors, transposed (2Q x n): value's with c_q, the gradients' with k_q c_q.
        let right = |weight: &dyn Fn(f64, f64) -> f64| {
            DMatrix::from_fn(2 * nq, n, |r, j| {
                let (k, c) = self.series[r % nq];
                let w = f * weight(k, c);
                if r < nq {
                    w * sc[(j, r)]
                } else {
                    -w * ss[(j, r - nq)]
                }
            })
        };
        let hstack = |a: &DMatrix<f64>, b: &DMatrix<f64>| {
            DMatrix::from_fn(
                n,
                2 * nq,
                |i, r| if r < nq { a[(i, r)] } else { b[(i, r - nq)] },
            )
        };
        let value = mul(&hstack(&sc, &ss), &right(&|_, c| c));
        let gradients = grad.then(|| {
            let r = right(&|k, c| k * c);
            (mul(&hstack(&cc, &cs), &r), mul(&hstack(&ss, &sc), &r))
        });
        Some(SeparableSeries {
            value,
            diagonal: 2.0 / self.p * self.series.iter().map(|(_, c)| c).sum::<f64>(),
            gradients,
        })
    }

    /// $\nabla G$ and the Hessian $(G_{xx}, G_{xy}, G_{yy})$ at $(r_x, r_y)$, $r \ne 0$: with
    /// $a = \pi r_x/P$, $b = \pi r_y/P$, $D = \sinh^2b + \sin^2a$, the log part has
    /// $\nabla = (\sin 2a, \sinh 2b)/(4PD)$ and
    /// $\partial_{xx} = \frac{\pi}{4P^2}\frac{2D\cos 2a - \sin^2 2a}{D^2}$,
    /// $\partial_{yy} = \frac{\pi}{4P^2}\frac{2D\cosh 2b - \sinh^2 2b}{D^2}$,
    /// $\partial_{xy} = -\frac{\pi}{4P^2}\frac{\sin 2a\sinh 2b}{D^2}$; the series term by term.
    pub fn derivatives(&self, rx: f64, ry: f64) -> ([f64; 2], [f64; 3]) {
        let ry = self.wrap(ry);
        let p = self.p;
        let (a, b) = (PI * rx / p, PI * ry / p);
        // Two transcendental calls: the double angles from sin a, cos a, sinh b (as in the
        // kernel), and every series term from three-term recurrences in q (k_q r = q (2a, 2b)),
        // where each term took three calls.
        let (sa, ca) = a.sin_cos();
        let shb = b.sinh();
        let (mut grad, mut hess) = self.log_derivatives(sa, ca, shb, ry);
        for (&(k, c), [cx, sx, chy, shy]) in self
            .series
            .iter()
            .zip(harmonics(double_angles(sa, ca, shb)))
        {
            let f = 2.0 / p * c;
            grad[0] += f * k * sx * chy;
            grad[1] -= f * k * cx * shy;
            hess[0] += f * k * k * cx * chy;
            hess[1] += f * k * k * sx * shy;
            hess[2] -= f * k * k * cx * chy;
        }
        (grad, hess)
    }

    /// The part of [`Green::derivatives`] without the series (the logarithm's and the
    /// $r_y^2$ term's), from $\sin a$, $\cos a$, $\sinh b$ and $r_y$.
    fn log_derivatives(&self, sa: f64, ca: f64, shb: f64, ry: f64) -> ([f64; 2], [f64; 3]) {
        let p = self.p;
        let d = shb * shb + sa * sa;
        let [c2a, s2a, ch2b, sh2b] = double_angles(sa, ca, shb);
        let h = PI / (4.0 * p * p * d * d);
        let grad = [
            s2a / (4.0 * p * d),
            sh2b / (4.0 * p * d) - ry / (p * self.ly),
        ];
        let hess = [
            h * (2.0 * d * c2a - s2a * s2a),
            -h * s2a * sh2b,
            h * (2.0 * d * ch2b - sh2b * sh2b) - 1.0 / (p * self.ly),
        ];
        (grad, hess)
    }
}

/// The series' part of the assembly's matrices ([`Green::separable_series`]).
struct SeparableSeries {
    /// The series in $G_d - G_i$ for every pair, the diagonal included as if its direct term
    /// were a pair's.
    value: DMatrix<f64>,
    /// What the diagonal's value needs added: its direct term's series at $r = 0$ is in $G_0$
    /// (in the fixed matrix), and `value` holds $-\frac2P\sum_qc_q$ of it.
    diagonal: f64,
    /// The series in $X_-$ and in $Y$ ($X_+ = -X_-^T$).
    gradients: Option<(DMatrix<f64>, DMatrix<f64>)>,
}

/// $(\cos 2a, \sin 2a, \cosh 2b, \sinh 2b)$ from $\sin a$, $\cos a$, $\sinh b$, without the
/// cancellation of $\cosh 2b - \cos 2a$ for the close node pairs.
fn double_angles(sa: f64, ca: f64, shb: f64) -> [f64; 4] {
    [
        1.0 - 2.0 * sa * sa,
        2.0 * sa * ca,
        1.0 + 2.0 * shb * shb,
        2.0 * shb * (1.0 + shb * shb).sqrt(),
    ]
}

/// $(\cos, \sin)(2qa)$ and $(\cosh, \sinh)(2qb)$ for $q = 1, 2, \dots$ from their values at
/// $q = 1$ by the three-term recurrences $f_{q+1} = 2f_1f_q - f_{q-1}$ (cos, cosh of $2a$, $2b$
/// as the factor): the series terms $k_q r = q\,(2a, 2b)$ of the kernel and its derivatives
/// without a transcendental call each.
fn harmonics(first: [f64; 4]) -> impl Iterator<Item = [f64; 4]> {
    let [c1, _, h1, _] = first;
    let (mut now, mut prev) = (first, [1.0, 0.0, 1.0, 0.0]);
    std::iter::from_fn(move || {
        let out = now;
        let factor = [c1, c1, h1, h1];
        let next: [f64; 4] = std::array::from_fn(|i| 2.0 * factor[i] * now[i] - prev[i]);
        (prev, now) = (now, next);
        Some(out)
    })
}

/// Kress' sigmoid grading of order `p` on $[0, 2\pi]$ and its derivative.
fn grading(tau: f64, p: f64) -> (f64, f64) {
    let v = |t: f64| (1.0 / p - 0.5) * ((PI - t) / PI).powi(3) + (1.0 / p) * (t - PI) / PI + 0.5;
    let dv = |t: f64| -3.0 * (1.0 / p - 0.5) * (PI - t).powi(2) / PI.powi(3) + 1.0 / (p * PI);
    let (a, b) = (v(tau), v(2.0 * PI - tau));
    let (ap, bp) = (a.powf(p), b.powf(p));
    let w = 2.0 * PI * ap / (ap + bp);
    let dw =
        2.0 * PI * p * (a.powf(p - 1.0) * dv(tau) * bp + ap * b.powf(p - 1.0) * dv(2.0 * PI - tau))
            / (ap + bp).powi(2);
    (w, dw)
}

/// The shape-independent part of the discretization on `n` panels: the graded nodes, the Kress
/// log weights with the parametric log subtractions, and the antiderivative matrices of $\gamma$.
/// Built once; [`Panels::operator`] (or the nonlinear stepper, at every stage) then assembles
/// only the shape-dependent kernel.
#[derive(Clone, Debug)]
pub struct Panels {
    n: usize,
    green: Green,
    /// Grading order.
    p: f64,
    lx: f64,
    ly: f64,
    /// Arclengths $s_j = u(t_j)/\pi$.
    pub s: Vec<f64>,
    /// $u'(t_j)$.
    du: Vec<f64>,
    /// The matrix without the shape-dependent kernel values.
    fixed: DMatrix<f64>,
    /// $\Gamma(s_i) = \sum_j P_{ij}\psi_j$ (the cosine-series antiderivative of the sine
    /// series of $\psi$) and $\Gamma(1) = g_1\cdot\psi$.
    gamma: DMatrix<f64>,
    gamma1: DVector<f64>,
}

/// The kernel's gradients on one shape, combined for the shape derivative of the matrix:
/// with $\mathbf g^d_{ij} = \nabla G(\mathbf x_i - \mathbf x_j)$ ($0$ on the diagonal, whose
/// direct term is shape independent because $|\mathbf x'| = 1$) and
/// $\mathbf g^i_{ij} = \nabla G(x_i + x_j, y_i - y_j)$,
/// $\delta A_{ij} = \frac{\pi}{n}[\mathbf g^d_{ij}\cdot(\delta\mathbf x_i - \delta\mathbf x_j) -
/// \mathbf g^i_{ij}\cdot(\delta x_i + \delta x_j, \delta y_i - \delta y_j)]$, so
/// $\delta A\,\psi = \frac{\pi}{n}[\delta x\circ(X_-\psi) + \delta y\circ(Y\psi) -
/// X_+(\delta x\circ\psi) - Y(\delta y\circ\psi)]$ with the matrices below.
#[derive(Clone, Debug, Default)]
pub struct KernelGradients {
    /// $X_- = g^d_x - g^i_x$.
    pub x_minus: DMatrix<f64>,
    /// $X_+ = g^d_x + g^i_x$.
    pub x_plus: DMatrix<f64>,
    /// $Y = g^d_y - g^i_y$.
    pub y: DMatrix<f64>,
}

impl KernelGradients {
    /// The adjoint of [`KernelGradients::apply`] for one $\psi$: the node vectors $(r_x, r_y)$
    /// with $w\cdot(\delta A\,\psi) = \delta x\cdot r_x + \delta y\cdot r_y$ for every
    /// displacement, $r_x = \frac{\pi}{n}[w\circ(X_-\psi) - \psi\circ(X_+^Tw)]$,
    /// $r_y = \frac{\pi}{n}[w\circ(Y\psi) - \psi\circ(Y^Tw)]$: the displacements' directions
    /// then meet the kernel only through two vectors.
    pub fn adjoint(&self, psi: &DVector<f64>, w: &DVector<f64>) -> (DVector<f64>, DVector<f64>) {
        let m = psi.len();
        let scale = PI / (m + 1) as f64;
        let (xm, yp) = (mul_vec(&self.x_minus, psi), mul_vec(&self.y, psi));
        let (xpt, yt) = (mul_tr_vec(&self.x_plus, w), mul_tr_vec(&self.y, w));
        (
            DVector::from_fn(m, |i, _| scale * (w[i] * xm[i] - psi[i] * xpt[i])),
            DVector::from_fn(m, |i, _| scale * (w[i] * yp[i] - psi[i] * yt[i])),
        )
    }

    /// $\delta A\,\psi$ for the node displacements in the columns of `dx`, `dy` (one direction
    /// per column) and one vector $\psi$: four matrix products for all directions at once.
    pub fn apply(&self, dx: &DMatrix<f64>, dy: &DMatrix<f64>, psi: &DVector<f64>) -> DMatrix<f64> {
        let m = psi.len();
        let scale = PI / (m + 1) as f64;
        let (xm, yp) = (mul_vec(&self.x_minus, psi), mul_vec(&self.y, psi));
        let dxp = DMatrix::from_fn(m, dx.ncols(), |i, k| dx[(i, k)] * psi[i]);
        let dyp = DMatrix::from_fn(m, dy.ncols(), |i, k| dy[(i, k)] * psi[i]);
        let mut out = mul(&self.x_plus, &dxp) + mul(&self.y, &dyp);
        for k in 0..dx.ncols() {
            for i in 0..m {
                out[(i, k)] = scale * (dx[(i, k)] * xm[i] + dy[(i, k)] * yp[i] - out[(i, k)]);
            }
        }
        out
    }
}

impl Panels {
    /// `n` panels (n - 1 nodes) with grading order `p` (5 to 6 recommended) for a chamber
    /// `lx` by `ly`.
    pub fn new(lx: f64, ly: f64, n: usize, p: f64) -> Panels {
        let n = n.max(4);
        let green = Green::new(lx, ly);
        let t: Vec<f64> = (1..n).map(|j| j as f64 * PI / n as f64).collect();
        let (s, du): (Vec<f64>, Vec<f64>) = t
            .iter()
            .map(|&tj| {
                let (w, dw) = grading(2.0 * tj, p);
                (w / 2.0 / PI, dw)
            })
            .unzip();
        // Kress weights R_k, k = 0..2n.
        let r: Vec<f64> = (0..2 * n)
            .map(|k| {
                let sum: f64 = (1..n)
                    .map(|m| (m as f64 * k as f64 * PI / n as f64).cos() / m as f64)
                    .sum();
                -2.0 * PI / n as f64 * sum
                    - PI / (n * n) as f64 * if k % 2 == 0 { 1.0 } else { -1.0 }
            })
            .collect();
        let m = n - 1;
        let log4sin2 = |d: f64| (4.0 * (d / 2.0).sin().powi(2)).ln();
        let fixed = DMatrix::from_fn(m, m, |i, j| {
            let (ii, jj) = (i + 1, j + 1); // loop indices
            let kress = (r[ii.abs_diff(jj)] - r[(ii + jj) % (2 * n)]) / (4.0 * PI);
            let ld = if i == j {
                ((du[i] / PI).powi(2)).ln() / (4.0 * PI) + green.g0
            } else {
                -log4sin2(t[i] - t[j]) / (4.0 * PI)
            };
            let lm = -log4sin2(t[i] + t[j]) / (4.0 * PI);
            kress + PI / n as f64 * (ld - lm)
        });
        // b_k = (2/n) sum_j psi_j sin(k t_j); Gamma(t) = sum_k b_k (1 - cos k t)/k.
        let sine = DMatrix::from_fn(m, m, |k, j| 2.0 / n as f64 * ((k + 1) as f64 * t[j]).sin());
        let anti = DMatrix::from_fn(m, m, |i, k| {
            (1.0 - ((k + 1) as f64 * t[i]).cos()) / (k + 1) as f64
        });
        let end = DVector::from_fn(m, |k, _| {
            if (k + 1) % 2 == 1 {
                2.0 / (k + 1) as f64
            } else {
                0.0
            }
        });
        let gamma = &anti * &sine;
        let gamma1 = sine.transpose() * end;
        Panels {
            n,
            green,
            p,
            lx,
            ly,
            s,
            du,
            fixed,
            gamma,
            gamma1,
        }
    }

    /// Nodes.
    pub fn len(&self) -> usize {
        self.s.len()
    }

    /// Never empty (at least 3 nodes).
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }

    /// Chamber length $L_x$.
    pub fn lx(&self) -> f64 {
        self.lx
    }

    /// The symmetric BIE matrix on the node positions `x`, and with `gradients` (any, e.g.
    /// `KernelGradients::default()`; resized here) also the kernel gradients for its shape
    /// derivative. $G$ is even in each argument, so each pair
    /// is evaluated once.
    pub fn matrix(
        &self,
        x: &[(f64, f64)],
        gradients: Option<&mut KernelGradients>,
    ) -> DMatrix<f64> {
        self.assemble(x, gradients, true)
    }

    /// [`Panels::matrix`], with the series by products where `separable` and the heights allow
    /// it ([`Green::separable_series`]), else pair by pair (the tests compare the two).
    fn assemble(
        &self,
        x: &[(f64, f64)],
        mut gradients: Option<&mut KernelGradients>,
        separable: bool,
    ) -> DMatrix<f64> {
        let m = self.len();
        let h = PI / self.n as f64;
        let mut a = self.fixed.clone();
        if let Some(g) = gradients.as_deref_mut() {
            for mat in [&mut g.x_minus, &mut g.x_plus, &mut g.y] {
                if mat.shape() != (m, m) {
                    *mat = DMatrix::zeros(m, m);
                }
            }
        }
        // (sin, cos)(pi x_i / P) of every node once: a pair's a = pi (x_i -+ x_j)/P then has its
        // sine and cosine by the addition formulas where |sin a| >= ADDITION_FLOOR, else by
        // sin_cos. sinh b is shared by the direct and the image term. Measured: the assembly
        // 1.5x faster, entries within 1e-14.
        let p = self.green.p;
        let (trig, hyp) = self.green.node_tables(x);
        let pair = |i: usize, j: usize, plus: bool| -> (f64, f64) {
            let ((si, ci), (sj, cj)) = (trig[i], trig[j]);
            let (sa, ca) = if plus {
                (si * cj + ci * sj, ci * cj - si * sj)
            } else {
                (si * cj - ci * sj, ci * cj + si * sj)
            };
            if sa.abs() >= ADDITION_FLOOR {
                (sa, ca)
            } else {
                let rx = if plus {
                    x[i].0 + x[j].0
                } else {
                    x[i].0 - x[j].0
                };
                (PI * rx / p).sin_cos()
            }
        };
        let separable = separable
            .then(|| {
                self.green
                    .separable_series(&trig, &hyp, x.iter().map(|p| p.1), gradients.is_some())
            })
            .flatten();
        let series = separable.is_none();
        for i in 0..m {
            for j in i..m {
                let (xi, xj) = (x[i], x[j]);
                let ry = self.green.wrap(xi.1 - xj.1);
                let (si, ci) = pair(i, j, true);
                // The direct term's (sin a, cos a), once per pair (none on the diagonal).
                let direct_sc = (i != j).then(|| pair(i, j, false));
                // sinh b likewise, where both sines are >= ADDITION_FLOOR: there
                // D = sinh^2 b + sin^2 a is held by sin^2 a and sinh b's ~2 ulp absolute
                // error moves it below 1e-14.
                let far = si.abs() >= ADDITION_FLOOR
                    && direct_sc.is_none_or(|(sd, _)| sd.abs() >= ADDITION_FLOOR);
                let shb = if far && ry == xi.1 - xj.1 {
                    let ((shi, chi), (shj, chj)) = (hyp[i], hyp[j]);
                    shi * chj - chi * shj
                } else {
                    (PI * ry / p).sinh()
                };
                match gradients.as_deref_mut() {
                    None => {
                        let v = h * self
                            .green
                            .pair::<false>(direct_sc, (si, ci), shb, ry, series)
                            .0;
                        a[(i, j)] += v;
                        if i != j {
                            a[(j, i)] += v;
                        }
                    }
                    Some(g) => {
                        let (value, gd, gi) =
                            self.green
                                .pair::<true>(direct_sc, (si, ci), shb, ry, series);
                        let v = h * value;
                        a[(i, j)] += v;
                        // g^d is odd under i <-> j; g^i_x even, g^i_y odd.
                        g.x_minus[(i, j)] = gd[0] - gi[0];
                        g.x_plus[(i, j)] = gd[0] + gi[0];
                        g.y[(i, j)] = gd[1] - gi[1];
                        if i != j {
                            a[(j, i)] += v;
                            g.x_minus[(j, i)] = -gd[0] - gi[0];
                            g.x_plus[(j, i)] = -gd[0] + gi[0];
                            g.y[(j, i)] = -(gd[1] - gi[1]);
                        }
                    }
                }
            }
        }
        if let Some(sep) = separable {
            // The upper triangle mirrored, as in the pair loop: the matrix stays exactly
            // symmetric (the product's two triangles differ at round-off).
            for j in 0..m {
                for i in 0..=j {
                    let v = h * sep.value[(i, j)];
                    a[(i, j)] += v;
                    if i != j {
                        a[(j, i)] += v;
                    }
                }
                a[(j, j)] += h * sep.diagonal;
            }
            if let (Some(g), Some((xm, y))) = (gradients, sep.gradients) {
                g.x_minus += &xm;
                g.x_plus -= xm.transpose();
                g.y += y;
            }
        }
        a
    }

    /// The right-hand sides $f = -Q + x\,Q(1)/L_x$ at the nodes `x`.
    pub fn rhs(&self, x: &[(f64, f64)], q: &DMatrix<f64>, q1: &[f64]) -> DMatrix<f64> {
        DMatrix::from_fn(self.len(), q1.len(), |i, k| {
            -q[(i, k)] + x[i].0 * q1[k] / self.lx
        })
    }

    /// $\mu = \Gamma\psi + \mu_0$ from the solutions $\psi$ of the BIE (one per column) and the net
    /// fluxes `q1`, with $\mu_0 = [-L_yQ(1) - L_x\Gamma(1) + \int_0^1 x\gamma]/L_x$.
    pub fn mu_from_psi(&self, x: &[(f64, f64)], psi: &DMatrix<f64>, q1: &[f64]) -> DMatrix<f64> {
        let mut mu = mul(&self.gamma, psi);
        for (k, &flux) in q1.iter().enumerate() {
            let col = psi.column(k);
            let gamma1 = self.gamma1.dot(&col);
            let xgamma = self.x_moment(x.iter().map(|p| p.0), col.iter().copied());
            let mu0 = (-self.ly * flux - self.lx * gamma1 + xgamma) / self.lx;
            mu.column_mut(k).add_scalar_mut(mu0);
        }
        mu
    }

    /// The adjoint of [`Panels::mu_from_psi`] for one weight vector $w$: $(z, c)$ with
    /// $w\cdot\mu = z\cdot\psi + c\,Q(1)$ for every $\psi$ and flux, so
    /// $z = \Gamma^Tw + \sigma(\frac{\pi}{n}x - L_xg_1)/L_x$ and $c = -\sigma L_y/L_x$,
    /// $\sigma = \sum w$ (the constant $\mu_0$ meets $w$ through its sum).
    pub fn mu_adjoint(&self, x: &[(f64, f64)], w: &DVector<f64>) -> (DVector<f64>, f64) {
        let sigma = w.sum();
        let h = self.moment_weight();
        let mut z = mul_tr_vec(&self.gamma, w);
        for (i, zi) in z.iter_mut().enumerate() {
            *zi += sigma * (h * x[i].0 - self.lx * self.gamma1[i]) / self.lx;
        }
        (z, -sigma * self.ly / self.lx)
    }

    /// $\int_0^1 x\gamma\,ds = \frac{\pi}{n}\sum_j x_j\psi_j$ for the nodes' abscissae `x`.
    pub fn x_moment(&self, x: impl Iterator<Item = f64>, psi: impl Iterator<Item = f64>) -> f64 {
        self.moment_weight() * x.zip(psi).map(|(xj, p)| xj * p).sum::<f64>()
    }

    /// The weight $\pi/n$ of [`Panels::x_moment`] (the trapezoid rule of $\gamma\,ds = \psi\,dt$).
    pub fn moment_weight(&self) -> f64 {
        PI / self.n as f64
    }

    /// Quadrature weights of the nodes: $\int_0^1 g\,ds \approx \sum_j g(s_j)\,u'(t_j)/n$.
    pub fn weights(&self) -> Vec<f64> {
        self.du.iter().map(|d| d / self.n as f64).collect()
    }

    /// The vortex-sheet strength $\gamma = \mu'$ at the nodes from a BIE solution $\psi$
    /// ($\psi_j = \gamma_j\,ds/dt = \gamma_j u'(t_j)/\pi$).
    pub fn strength(&self, psi: &DVector<f64>) -> DVector<f64> {
        DVector::from_fn(psi.len(), |j, _| PI * psi[j] / self.du[j])
    }

    /// The mean tangential velocity $\bar v_t = \frac12(v_{t,u} + v_{t,d})$ on the sheet at the
    /// nodes, for the BIE solution $\psi$ with net flux `q1` on the shape of `gradients`. The flow
    /// is the vortex sheet's, $\mathbf u = \nabla^\perp S = (S_y, -S_x)$ with
    /// $S = \int\gamma G_A\,ds'$, plus the uniform returning flux $(0, Q(1)/L_x)$, so
    /// $\bar v_t = \mathrm{PV}\,\mathbf n\cdot\nabla S + \frac{Q(1)}{L_x}\sin\theta$. The kernel
    /// $\mathbf n\cdot\nabla G(\mathbf x_i - \mathbf x_j)$ is regular on the sheet, with the limit
    /// $-\kappa_i/(4\pi)$ at $j = i$ (curvature $\kappa = \theta'$; the smooth part of $G$ has no
    /// gradient at 0), so the nodes' trapezoid rule applies: `normals` $(-\sin\theta, \cos\theta)$
    /// and `curvature` at the nodes.
    pub fn mean_tangential_velocity(
        &self,
        gradients: &KernelGradients,
        normals: &[(f64, f64)],
        curvature: &[f64],
        psi: &DVector<f64>,
        q1: f64,
    ) -> DVector<f64> {
        let h = PI / self.n as f64;
        let (gx, gy) = (mul_vec(&gradients.x_minus, psi), mul_vec(&gradients.y, psi));
        DVector::from_fn(psi.len(), |i, _| {
            let (nx, ny) = normals[i];
            h * (nx * gx[i] + ny * gy[i] - psi[i] * curvature[i] / (4.0 * PI)) - q1 / self.lx * nx
        })
    }

    /// The operator on the sheet whose node positions are `x`: one assembly and one LU.
    pub fn operator(self, x: Vec<(f64, f64)>) -> FluidOperator {
        let lu = self.matrix(&x, None).lu();
        FluidOperator {
            s: self.s.clone(),
            x,
            lu,
            panels: self,
        }
    }
}

/// The discretized operator on one sheet shape: $n - 1$ graded nodes.
#[derive(Clone, Debug)]
pub struct FluidOperator {
    panels: Panels,
    /// Arclengths $s_j$ of the nodes.
    pub s: Vec<f64>,
    /// Positions $x(s_j)$.
    pub x: Vec<(f64, f64)>,
    lu: nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
}

impl FluidOperator {
    /// Assemble on the sheet `position(s)` with `n` panels (n - 1 nodes) and grading order `p`
    /// (5 to 6 recommended). O(n^2) kernel evaluations and one LU.
    ///
    /// `position` must be the arclength parametrization of a sheet of length 1, $s \in [0, 1]$,
    /// ending on $x = 0$ and $x = L_x$: the weights and the flux $Q(s) = \int_0^s u_n$ assume
    /// it. Checked, so a wrong parametrization is a typed error instead of a silently wrong
    /// added mass: the speed $|x'(s)|$ by central differences ($h = 10^{-5}$, truncation error
    /// $\kappa^2h^2/6$) at 256 points must be 1 within $10^{-5}$
    /// ([`Error::NotArclength`]), and the ends must be on the walls within $10^{-6}L_x$.
    pub fn new(
        position: impl Fn(f64) -> (f64, f64),
        lx: f64,
        ly: f64,
        n: usize,
        p: f64,
    ) -> Result<FluidOperator, Error> {
        let h = 1e-5;
        let mut worst: f64 = 0.0;
        for i in 0..256 {
            let s = (i as f64 + 0.5) / 256.0;
            let (a, b) = (position(s - h), position(s + h));
            let speed = (b.0 - a.0).hypot(b.1 - a.1) / (2.0 * h);
            worst = worst.max((speed - 1.0).abs());
        }
        if worst.is_nan() || worst > 1e-5 {
            return Err(Error::NotArclength { speed_error: worst });
        }
        let (x0, x1) = (position(0.0).0, position(1.0).0);
        if !(x0.abs() <= 1e-6 * lx && (x1 - lx).abs() <= 1e-6 * lx) {
            return Err(Error::EndsOffTheWalls { x0, x1, lx });
        }
        let panels = Panels::new(lx, ly, n, p);
        let x = panels.s.iter().map(|&sj| position(sj)).collect();
        Ok(panels.operator(x))
    }

    /// Quadrature weights of the nodes: $\int_0^1 g\,ds \approx \sum_j g(s_j)\,u'(t_j)/n$.
    pub fn weights(&self) -> Vec<f64> {
        self.panels.weights()
    }

    /// The loop parameter $t \in [0, \pi]$ of arclength `s`: the inverse of $s = u(t)/\pi$
    /// (monotone), by bisection to round-off.
    pub fn parameter(&self, s: f64) -> f64 {
        let (mut a, mut b) = (0.0, PI);
        for _ in 0..64 {
            let m = 0.5 * (a + b);
            if grading(2.0 * m, self.panels.p).0 / (2.0 * PI) < s {
                a = m;
            } else {
                b = m;
            }
        }
        0.5 * (a + b)
    }

    /// The matrix $P$ with $\int_0^{s_i} h\,ds \approx \sum_j P_{ij} h(s_j)$ for the targets
    /// $s_i$ and nodal values $h(s_j)$: the cosine-series antiderivative of the even loop function
    /// $g(t) = h(s(t))\,u'(t)/\pi$, whose coefficients $a_m = \frac{2}{n}\sum_j g_j\cos(mt_j)$ are
    /// exact trapezoid sums because $u'$ vanishes to high order at the corners,
    /// $\int_0^s h = \frac{a_0}{2}t + \sum_{m=1}^{n} c_m a_m \sin(mt)/m$ ($c_n = \frac12$).
    pub fn antiderivative(&self, targets: &[f64]) -> DMatrix<f64> {
        let n = self.panels.n;
        let t: Vec<f64> = targets
            .iter()
            .map(|&s| self.parameter(s.clamp(0.0, 1.0)))
            .collect();
        // sin(m t_i)/m (c_m folded in) times cos(m t_j) u'(t_j): one matrix product.
        let sines = DMatrix::from_fn(targets.len(), n, |i, m| {
            let mf = (m + 1) as f64;
            let c = if m + 1 == n { 0.5 } else { 1.0 };
            c * (mf * t[i]).sin() / mf
        });
        let cosines = DMatrix::from_fn(n, n - 1, |m, j| {
            ((m + 1) as f64 * (j + 1) as f64 * PI / n as f64).cos()
        });
        let mut p = sines * cosines;
        for i in 0..targets.len() {
            for j in 0..n - 1 {
                p[(i, j)] = 2.0 / n as f64 * self.panels.du[j] / PI * (t[i] / 2.0 + p[(i, j)]);
            }
        }
        p
    }

    /// $\mu$ at the nodes from $Q(s_j) = \int_0^{s_j}u_n$ and the net flux $Q(1)$.
    pub fn mu(&self, q: &[f64], q1: f64) -> Option<Vec<f64>> {
        let q = DMatrix::from_column_slice(self.s.len(), 1, q);
        Some(self.mu_columns(&q, &[q1])?.as_slice().to_vec())
    }

    /// [`Self::mu`] for several normal velocities at once: column $k$ of `q` holds $Q(s_j)$ of
    /// the $k$-th, `q1[k]` its net flux; one multi-right-hand-side solve.
    pub fn mu_columns(&self, q: &DMatrix<f64>, q1: &[f64]) -> Option<DMatrix<f64>> {
        let psi = self.lu.solve(&self.panels.rhs(&self.x, q, q1))?;
        Some(self.panels.mu_from_psi(&self.x, &psi, q1))
    }

    /// The potential (up to a constant) and velocity at a point `at` off the sheet, from the jump
    /// `mu` and the unit normals at the nodes: the double layer
    /// $\phi(\mathbf x) = -\int_0^1\mu\,\partial_{n'}G_N(\mathbf x, \mathbf x(s'))\,ds'
    /// = \int_0^1\mu\,[\nabla G(\mathbf x - \mathbf x')\cdot\mathbf n' +
    /// \nabla G(\mathbf x - R\mathbf x')\cdot R\mathbf n']\,ds'$ and its gradient (the Hessian of
    /// $G$), by the nodes' quadrature: accurate a few panel lengths away from the sheet (closer,
    /// it would need product integration).
    pub fn field(&self, mu: &[f64], normals: &[(f64, f64)], at: (f64, f64)) -> (f64, [f64; 2]) {
        self.double_layer(mu, normals).at(at)
    }

    /// The double layer of [`FluidOperator::field`] for one jump `mu`, prepared for
    /// evaluation at many points ([`DoubleLayer::at`]).
    pub fn double_layer<'a>(&'a self, mu: &[f64], normals: &'a [(f64, f64)]) -> DoubleLayer<'a> {
        let g = &self.panels.green;
        let w = self.weights();
        let c: Vec<f64> = w.iter().zip(mu).map(|(w, m)| w * m).collect();
        let (trig, hyp) = g.node_tables(&self.x);
        let mut sums = vec![[0.0; 4]; g.series.len()];
        for j in 0..self.x.len() {
            let ((sa, ca), (shb, _)) = (trig[j], hyp[j]);
            let (u, v) = (c[j] * normals[j].0, c[j] * normals[j].1);
            for (sum, [cx, sx, ch, sh]) in
                sums.iter_mut().zip(harmonics(double_angles(sa, ca, shb)))
            {
                sum[0] += u * sx * ch;
                sum[1] += u * sx * sh;
                sum[2] += v * cx * ch;
                sum[3] += v * cx * sh;
            }
        }
        let heights = height_span(self.x.iter().map(|q| q.1));
        DoubleLayer {
            op: self,
            c,
            normals,
            trig,
            hyp,
            sums,
            heights,
        }
    }

    /// $\mu$ for a normal velocity given as a function of $s$, its cumulative flux computed by
    /// Gauss-Legendre quadrature between consecutive nodes.
    pub fn mu_of(&self, un: impl Fn(f64) -> f64) -> Option<Vec<f64>> {
        let rule = crate::quadrature::unit_rule(16);
        let mut q = Vec::with_capacity(self.s.len());
        let mut acc = 0.0;
        let mut prev = 0.0;
        for &sj in self.s.iter().chain(std::iter::once(&1.0)) {
            acc += rule
                .iter()
                .map(|&(x, w)| w * (sj - prev) * un(prev + (sj - prev) * x))
                .sum::<f64>();
            q.push(acc);
            prev = sj;
        }
        let q1 = q.pop().unwrap_or(0.0);
        self.mu(&q, q1)
    }
}

/// The double layer of one jump on the sheet ([`FluidOperator::double_layer`]): the nodes'
/// tables and the series' node sums, built once, so that each point costs one pass over the
/// nodes for the logarithms and one over the series' terms.
///
/// With $S_q, C_q = \sin, \cos k_qx_j$ and $\mathrm{Ch}_q, \mathrm{Sh}_q = \cosh, \sinh k_qy_j$
/// at the nodes, the direct and image terms of a node combine as
/// $\sin k(X - x) \mp \sin k(X + x)$, $\cos k(X - x) \mp \cos k(X + x)$ $= -2\cos kX\,S$,
/// $2\sin kX\,C$, $2\sin kX\,S$, $2\cos kX\,C$, and
/// $\cosh k(Y - y) = \cosh kY\,\mathrm{Ch} - \sinh kY\,\mathrm{Sh}$ (likewise $\sinh$),
/// so the series part of the potential and velocity needs only four sums over the nodes for
/// each term: $\sum c\,n_xS\,(\mathrm{Ch}, \mathrm{Sh})$ and $\sum c\,n_yC\,(\mathrm{Ch},
/// \mathrm{Sh})$, $c = w\mu$. Like the assembly's separable series, this needs $Y - y_j$ as
/// [`Green::derivatives`] takes it, unwrapped: a point $L_y/2$ or more in height from some
/// node is evaluated node by node with [`Green::derivatives`] instead (beyond $L_y/2$ the
/// unwrapped series would still converge, but its velocity's first omitted term,
/// $k^2e^{-k_{Q+1}(L_y - |r_y|)}$, reaches 1e-10 at $0.55L_y$). The logarithms' $\sin a$,
/// $\cos a$ and $\sinh b$ come from the point's and the nodes' by the addition formulas where
/// the term's $|\sin a|$ is at least 1e-2 (as in [`Panels::matrix`]), else from their own calls.
pub struct DoubleLayer<'a> {
    op: &'a FluidOperator,
    /// $c_j = w_j\mu_j$.
    c: Vec<f64>,
    normals: &'a [(f64, f64)],
    /// $(\sin, \cos)(\pi x_j/P)$ and $(\sinh, \cosh)(\pi y_j/P)$.
    trig: Vec<(f64, f64)>,
    hyp: Vec<(f64, f64)>,
    /// Per series term: $\sum c\,n_xS\mathrm{Ch}$, $\sum c\,n_xS\mathrm{Sh}$,
    /// $\sum c\,n_yC\mathrm{Ch}$, $\sum c\,n_yC\mathrm{Sh}$.
    sums: Vec<[f64; 4]>,
    /// The nodes' lowest and highest $y$.
    heights: (f64, f64),
}

/// One node term of the double layer: weight `c` (= w mu), the mirrored normal `m`, and the
/// gradient and Hessian of G there, into the potential and the velocity.
fn add_term(
    (phi, vel): (&mut f64, &mut [f64; 2]),
    c: f64,
    (mx, my): (f64, f64),
    (gr, h): ([f64; 2], [f64; 3]),
) {
    *phi += c * (gr[0] * mx + gr[1] * my);
    vel[0] += c * (h[0] * mx + h[1] * my);
    vel[1] += c * (h[1] * mx + h[2] * my);
}

impl DoubleLayer<'_> {
    /// The potential (up to a constant) and velocity at `at` (see [`FluidOperator::field`]).
    pub fn at(&self, at: (f64, f64)) -> (f64, [f64; 2]) {
        let g = &self.op.panels.green;
        let (nodes, p) = (&self.op.x, g.p);
        let reach = (at.1 - self.heights.0)
            .abs()
            .max((self.heights.1 - at.1).abs());
        let reached = reach < 0.5 * g.ly; // false for NaN too
        if !reached {
            return self.node_by_node(at);
        }
        let (sx, cx) = (PI * at.0 / p).sin_cos();
        let by = PI * at.1 / p;
        let (shy, chy) = (by.sinh(), by.cosh());
        let (mut phi, mut vel) = (0.0, [0.0; 2]);
        for (j, node) in nodes.iter().enumerate() {
            let ((sj, cj), (shj, chj)) = (self.trig[j], self.hyp[j]);
            let ry = at.1 - node.1;
            let (nx, ny) = self.normals[j];
            // Direct (x - x_j, mirror +1) and image (x + x_j, mirror -1) terms.
            for (rx, sa, ca, mx) in [
                (at.0 - node.0, sx * cj - cx * sj, cx * cj + sx * sj, nx),
                (at.0 + node.0, sx * cj + cx * sj, cx * cj - sx * sj, -nx),
            ] {
                let far = sa.abs() >= ADDITION_FLOOR;
                let (sa, ca) = if far {
                    (sa, ca)
                } else {
                    (PI * rx / p).sin_cos()
                };
                let shb = if far {
                    shy * chj - chy * shj
                } else {
                    (PI * ry / p).sinh()
                };
                let (gr, h) = g.log_derivatives(sa, ca, shb, ry);
                add_term((&mut phi, &mut vel), self.c[j], (mx, ny), (gr, h));
            }
        }
        // The series, all nodes at once.
        for ((&(k, cq), sum), [cxq, sxq, chq, shq]) in g
            .series
            .iter()
            .zip(&self.sums)
            .zip(harmonics(double_angles(sx, cx, shy)))
        {
            let [u_ch, u_sh, v_ch, v_sh] = *sum;
            let (uc, us) = (chq * u_ch - shq * u_sh, shq * u_ch - chq * u_sh);
            let (vc, vs) = (chq * v_ch - shq * v_sh, shq * v_ch - chq * v_sh);
            let f = 4.0 / p * cq * k;
            phi -= f * cxq * (uc + vs);
            vel[0] += f * k * sxq * (uc + vs);
            vel[1] -= f * k * cxq * (us + vc);
        }
        (phi, vel)
    }

    /// [`DoubleLayer::at`] node by node, each term by [`Green::derivatives`] (which wraps
    /// $r_y$): for points beyond the products' reach.
    fn node_by_node(&self, at: (f64, f64)) -> (f64, [f64; 2]) {
        let g = &self.op.panels.green;
        let (mut phi, mut vel) = (0.0, [0.0; 2]);
        for (j, &(xj, yj)) in self.op.x.iter().enumerate() {
            let (nx, ny) = self.normals[j];
            for (rx, ry, mx) in [(at.0 - xj, at.1 - yj, nx), (at.0 + xj, at.1 - yj, -nx)] {
                add_term(
                    (&mut phi, &mut vel),
                    self.c[j],
                    (mx, ny),
                    g.derivatives(rx, ry),
                );
            }
        }
        (phi, vel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The projected shape s -> (s L_x, y(s L_x)) of an elastica is not its arclength
    /// parametrization: rejected (it gave an energy 2% wrong when accepted), while the elastica's
    /// own parametrization passes.
    #[test]
    fn only_arclength_parametrizations_are_accepted() {
        let d = crate::Excess::new(0.1).unwrap();
        let e = crate::finite::statics::Elastica::mode(d, 1, 64).unwrap();
        let lx = 0.9;
        assert!(FluidOperator::new(|s| e.position(s), lx, 2.0, 64, 6.0).is_ok());
        let projected = |s: f64| (s * lx, e.position(s * lx).1);
        match FluidOperator::new(projected, lx, 2.0, 64, 6.0) {
            Err(Error::NotArclength { speed_error }) => assert!(speed_error > 1e-2),
            other => panic!("accepted: {:?}", other.map(|_| ())),
        }
        let shifted = |s: f64| (e.position(s).0 + 0.01, e.position(s).1);
        let off = FluidOperator::new(shifted, lx, 2.0, 64, 6.0);
        assert!(matches!(off, Err(Error::EndsOffTheWalls { .. })));
    }

    #[test]
    fn flat_sheet_matches_the_fourier_solution() {
        // Flat sheet y = 0, Lx = 1: u_n = v0 + v1 cos(pi x) + v2 cos(2 pi x) gives
        // mu = -Ly v0 - sum_m (2/(pi m)) tanh(pi m Ly/2) v_m cos(pi m x).
        let (lx, ly) = (1.0, 2.0);
        // Spectral convergence (measured): 1.3e-4 at n = 16, 6e-9 at 32, 1.5e-14 at 64.
        let op = FluidOperator::new(|s| (s, 0.0), lx, ly, 64, 6.0).unwrap();
        let (v0, v1, v2) = (0.3, 1.0, -0.4);
        let un = |x: f64| v0 + v1 * (PI * x).cos() + v2 * (2.0 * PI * x).cos();
        let mu = op.mu_of(un).unwrap();
        let mut worst = 0.0f64;
        for (i, &(x, _)) in op.x.iter().enumerate() {
            let exact = -ly * v0
                - 2.0 / PI * (PI * ly / 2.0).tanh() * v1 * (PI * x).cos()
                - 1.0 / PI * (PI * ly).tanh() * v2 * (2.0 * PI * x).cos();
            worst = worst.max((mu[i] - exact).abs());
        }
        assert!(worst < 1e-12, "flat sheet: max error {worst:e}");
    }

    #[test]
    fn antiderivative_on_the_graded_nodes() {
        let op = FluidOperator::new(|s| (s, 0.0), 1.0, 2.0, 128, 6.0).unwrap();
        for s in [0.0, 0.013, 0.5, 0.77, 1.0] {
            assert!((op.parameter(s) / PI - s).abs() < 0.5, "t(s) in [0, pi]");
        }
        let targets = [0.013, 0.31, 0.5, 0.93, 1.0];
        let p = op.antiderivative(&targets);
        // A smooth h and a corner-singular one (the wedge exponent 0.43 of Delta = 0.1).
        type Pair = (fn(f64) -> f64, fn(f64) -> f64);
        let cases: [Pair; 2] = [
            (|s| (3.0 * s).cos(), |s| (3.0 * s).sin() / 3.0),
            (|s| s.powf(0.43), |s| s.powf(1.43) / 1.43),
        ];
        for (h, exact) in cases {
            let hv = DVector::from_iterator(op.s.len(), op.s.iter().map(|&s| h(s)));
            let got = &p * hv;
            for (i, &s) in targets.iter().enumerate() {
                assert!(
                    (got[i] - exact(s)).abs() < 1e-10,
                    "s = {s}: {} vs {}",
                    got[i],
                    exact(s)
                );
            }
        }
    }

    #[test]
    fn green_derivatives_match_differences() {
        let g = Green::new(0.9, 2.0);
        let h = 1e-5;
        for (x, y) in [(0.3, 0.2), (-1.1, 0.9), (0.05, -0.7)] {
            let (grad, hess) = g.derivatives(x, y);
            // The one-pass value and gradient (recurrences) against the direct evaluations.
            let (v, gr) = g.value_and_gradient(x, y);
            assert!((v - g.eval(x, y)).abs() < 1e-14);
            assert!((gr[0] - grad[0]).abs() < 1e-12 && (gr[1] - grad[1]).abs() < 1e-12);
            let dx = (g.eval(x + h, y) - g.eval(x - h, y)) / (2.0 * h);
            let dy = (g.eval(x, y + h) - g.eval(x, y - h)) / (2.0 * h);
            let gx = |x: f64, y: f64| g.derivatives(x, y).0;
            let dxx = (gx(x + h, y)[0] - gx(x - h, y)[0]) / (2.0 * h);
            let dxy = (gx(x, y + h)[0] - gx(x, y - h)[0]) / (2.0 * h);
            let dyy = (gx(x, y + h)[1] - gx(x, y - h)[1]) / (2.0 * h);
            for (a, b) in [
                (grad[0], dx),
                (grad[1], dy),
                (hess[0], dxx),
                (hess[1], dxy),
                (hess[2], dyy),
            ] {
                assert!((a - b).abs() < 1e-8, "({x}, {y}): {a} vs {b}");
            }
            // Laplace's equation with the background: G_xx + G_yy = -1/(P L_y).
            assert!((hess[0] + hess[2] + 1.0 / (1.8 * 2.0)).abs() < 1e-12);
        }
    }

    #[test]
    fn off_sheet_field_of_a_flat_sheet() {
        // Above the flat sheet (0 < y < Ly, periodic): u_n = v0 + v1 cos(pi x) gives
        // phi = v0 y + v1 cos(pi x) sinh(pi (y - Ly/2))/(pi cosh(pi Ly/2)) + const.
        let (lx, ly) = (1.0, 2.0);
        let op = FluidOperator::new(|s| (s, 0.0), lx, ly, 128, 6.0).unwrap();
        let (v0, v1) = (0.3, 1.0);
        let mu = op.mu_of(|x| v0 + v1 * (PI * x).cos()).unwrap();
        let normals = vec![(0.0, 1.0); mu.len()];
        let k = PI;
        let exact = |x: f64, y: f64| {
            let a = v1 / (k * (k * ly / 2.0).cosh());
            let phi = v0 * y + a * (k * x).cos() * (k * (y - ly / 2.0)).sinh();
            let u = -a * k * (k * x).sin() * (k * (y - ly / 2.0)).sinh();
            let v = v0 + a * k * (k * x).cos() * (k * (y - ly / 2.0)).cosh();
            (phi, [u, v])
        };
        let reference = (0.5, 1.0);
        let (p_ref, _) = op.field(&mu, &normals, reference);
        let (e_ref, _) = exact(reference.0, reference.1);
        let mut worst = 0.0f64;
        for (x, y) in [(0.2, 0.4), (0.7, 1.5), (0.05, 1.0), (0.9, -0.3)] {
            let (phi, vel) = op.field(&mu, &normals, (x, y));
            let yy = if y < 0.0 { y + ly } else { y };
            let (e, ev) = exact(x, yy);
            worst = worst
                .max(((phi - p_ref) - (e - e_ref)).abs())
                .max((vel[0] - ev[0]).abs())
                .max((vel[1] - ev[1]).abs());
        }
        assert!(worst < 1e-10, "off-sheet field: max error {worst:e}");
    }

    #[test]
    fn rigid_translation_of_a_curved_sheet() {
        // u_n = cos(theta) (a vertical translation) gives mu = -Ly on any sheet.
        let d = crate::Excess::new(0.1).unwrap();
        let e = crate::finite::statics::Elastica::mode(d, 1, 64).unwrap();
        let op = FluidOperator::new(|s| e.position(s), 1.0 - 0.1, 2.0, 128, 6.0).unwrap();
        let mu = op.mu_of(|s| e.angle(s).cos()).unwrap();
        let worst = mu.iter().map(|m| (m + 2.0).abs()).fold(0.0, f64::max);
        assert!(
            worst < 1e-12,
            "rigid translation: max |mu + Ly| = {worst:e}"
        );
    }

    #[test]
    fn the_fused_pair_is_the_difference_of_two_kernels() {
        // Green::pair (the assembly's fused form) against kernel_of twice, on pairs near and far,
        // and on the diagonal (image only, negated).
        let g = Green::new(0.9, 2.0);
        let p = g.p;
        for &(xi, yi, xj, yj) in &[
            (0.3, 0.05, 0.31, 0.052),
            (0.1, -0.2, 0.8, 0.3),
            (0.45, 0.0, 0.05, -0.4),
            (0.7, 0.1, 0.7, 0.1),
        ] {
            let ry = g.wrap(yi - yj);
            let shb = (PI * ry / p).sinh();
            let image = (PI * (xi + xj) / p).sin_cos();
            let direct = (xi != xj || yi != yj).then(|| (PI * (xi - xj) / p).sin_cos());
            let (value, gd, gi) = g.pair::<true>(direct, image, shb, ry, true);
            let (vi, wi) = g.kernel_of::<true>(image.0, image.1, shb, ry);
            let (vd, wd) =
                direct.map_or((0.0, [0.0; 2]), |(s, c)| g.kernel_of::<true>(s, c, shb, ry));
            let scale = vi.abs().max(vd.abs()).max(1.0);
            assert!(
                (value - (vd - vi)).abs() < 1e-13 * scale,
                "{value} vs {}",
                vd - vi
            );
            for k in 0..2 {
                assert!(
                    (gi[k] - wi[k]).abs() < 1e-12 * wi[k].abs().max(1.0),
                    "image gradient {k}"
                );
                assert!(
                    (gd[k] - wd[k]).abs() < 1e-12 * wd[k].abs().max(1.0),
                    "direct gradient {k}"
                );
            }
            let (plain, _, _) = g.pair::<false>(direct, image, shb, ry, true);
            assert_eq!(plain.to_bits(), value.to_bits());
        }
    }

    #[test]
    fn the_separable_series_is_the_pairs_series() {
        // The series part of each pair (the pair with its series minus the pair without) against
        // the products, for nodes spread over x and over 0.4 L_y in y; and no products once the
        // heights span 0.45 L_y.
        let (lx, ly) = (0.93, 2.0);
        let g = Green::new(lx, ly);
        let p = g.p;
        let nodes: Vec<(f64, f64)> = (0..23)
            .map(|i| {
                let t = i as f64 / 22.0;
                (lx * (0.02 + 0.96 * t), 0.4 * ly * ((7.0 * t).sin() * 0.5))
            })
            .collect();
        let (trig, hyp) = g.node_tables(&nodes);
        let sep = g
            .separable_series(&trig, &hyp, nodes.iter().map(|q| q.1), true)
            .unwrap();
        let (xm, y) = sep.gradients.as_ref().unwrap();
        let mut worst = 0.0f64;
        for i in 0..nodes.len() {
            for j in 0..nodes.len() {
                let ((xi, yi), (xj, yj)) = (nodes[i], nodes[j]);
                let ry = g.wrap(yi - yj);
                let shb = (PI * ry / p).sinh();
                let image = (PI * (xi + xj) / p).sin_cos();
                let direct = (i != j).then(|| (PI * (xi - xj) / p).sin_cos());
                let (v1, gd1, gi1) = g.pair::<true>(direct, image, shb, ry, true);
                let (v0, gd0, gi0) = g.pair::<true>(direct, image, shb, ry, false);
                let diag = if i == j { sep.diagonal } else { 0.0 };
                let d_xm = (gd1[0] - gi1[0]) - (gd0[0] - gi0[0]);
                let d_xp = (gd1[0] + gi1[0]) - (gd0[0] + gi0[0]);
                let d_y = (gd1[1] - gi1[1]) - (gd0[1] - gi0[1]);
                for (want, got) in [
                    (v1 - v0, sep.value[(i, j)] + diag),
                    (d_xm, xm[(i, j)]),
                    (d_xp, -xm[(j, i)]),
                    (d_y, y[(i, j)]),
                ] {
                    worst = worst.max((want - got).abs());
                }
            }
        }
        // The series parts are O(1e-2 .. 1); measured 4e-16.
        println!("separable series vs pairs: {worst:e}");
        assert!(worst < 1e-14, "{worst:e}");
        let tall: Vec<f64> = nodes.iter().map(|q| q.1 * 1.2).collect();
        assert!(g
            .separable_series(&trig, &hyp, tall.iter().copied(), true)
            .is_none());
    }

    #[test]
    fn the_assembly_by_products_is_the_assembly_pair_by_pair() {
        // The whole matrix and its gradients on a curved sheet, the series by products against
        // each pair's own: the same entries to round-off, and exactly symmetric both ways.
        let d = crate::Excess::new(0.05).unwrap();
        let e = crate::finite::statics::Elastica::mode(d, 2, 64).unwrap();
        let panels = Panels::new(0.95, 2.0, 48, 6.0);
        let x: Vec<(f64, f64)> = panels.s.iter().map(|&s| e.position(s)).collect();
        let (mut g1, mut g0) = (KernelGradients::default(), KernelGradients::default());
        let a1 = panels.assemble(&x, Some(&mut g1), true);
        let a0 = panels.assemble(&x, Some(&mut g0), false);
        let rel = |p: &DMatrix<f64>, q: &DMatrix<f64>| (p - q).amax() / q.amax();
        let worst = [
            rel(&a1, &a0),
            rel(&g1.x_minus, &g0.x_minus),
            rel(&g1.x_plus, &g0.x_plus),
            rel(&g1.y, &g0.y),
        ];
        // Measured 4e-18 .. 5e-16.
        println!("assembly by products vs pair by pair: {worst:?}");
        assert!(worst.iter().all(|w| *w < 1e-14), "{worst:?}");
        assert_eq!(a1, a1.transpose());
        assert_eq!(a0, a0.transpose());
        assert_eq!(panels.matrix(&x, None), panels.assemble(&x, None, true));
    }

    #[test]
    fn the_double_layer_matches_node_by_node() {
        // The products' evaluation against each node's terms by Green::derivatives (which wraps
        // r_y), at points over the whole chamber height that the products reach, close to the
        // sheet and far from it; and a point beyond their reach takes the node-by-node route.
        let d = crate::Excess::new(0.05).unwrap();
        let e = crate::finite::statics::Elastica::mode(d, 2, 64).unwrap();
        let op = FluidOperator::new(|s| e.position(s), 0.95, 2.0, 64, 6.0).unwrap();
        let normals: Vec<(f64, f64)> =
            op.s.iter()
                .map(|&s| {
                    let t = e.angle(s);
                    (-t.sin(), t.cos())
                })
                .collect();
        let mu: Vec<f64> = op.s.iter().map(|s| (PI * s).sin() + 0.2 * s).collect();
        let layer = op.double_layer(&mu, &normals);
        let mut worst = 0.0f64;
        for i in 0..40 {
            for &y in &[-0.85, -0.6, -0.2, 0.15, 0.3, 0.7, 0.85] {
                let x = 0.95 * (i as f64 + 0.5) / 40.0;
                let (phi, vel) = layer.at((x, y));
                let (phi0, vel0) = layer.node_by_node((x, y));
                let scale = phi0.abs().max(vel0[0].abs()).max(vel0[1].abs()).max(1e-3);
                for (a, b) in [(phi, phi0), (vel[0], vel0[0]), (vel[1], vel0[1])] {
                    worst = worst.max((a - b).abs() / scale);
                }
            }
        }
        // Measured 2.4e-15 of the field's size.
        println!("double layer vs node by node: {worst:e}");
        assert!(worst < 1e-13, "{worst:e}");
        let far = (0.3, 0.99);
        let (a, b) = (layer.at(far), layer.node_by_node(far));
        assert_eq!(
            (a.0.to_bits(), a.1[1].to_bits()),
            (b.0.to_bits(), b.1[1].to_bits())
        );
    }

    #[test]
    fn the_operator_is_symmetric() {
        let d = crate::Excess::new(0.1).unwrap();
        let e = crate::finite::statics::Elastica::mode(d, 2, 64).unwrap();
        let op = FluidOperator::new(|s| e.position(s), 0.9, 2.0, 128, 6.0).unwrap();
        let w = op.weights();
        let u1 = |s: f64| (PI * s).sin() + 0.3;
        let u2 = |s: f64| (2.0 * PI * s).sin() * s;
        let (m1, m2) = (op.mu_of(u1).unwrap(), op.mu_of(u2).unwrap());
        let a: f64 = (0..w.len()).map(|j| w[j] * u1(op.s[j]) * m2[j]).sum();
        let b: f64 = (0..w.len()).map(|j| w[j] * u2(op.s[j]) * m1[j]).sum();
        assert!(
            (a - b).abs() < 1e-10 * a.abs().max(b.abs()),
            "reciprocity {a} vs {b}"
        );
    }

    #[test]
    fn quadratic_forms_converge_on_a_curved_sheet() {
        // Measured: -0.923296465175 (n = 32), -0.923296466019331 (64), ...364 (128 and 256).
        let d = crate::Excess::new(0.1).unwrap();
        let e = crate::finite::statics::Elastica::mode(d, 1, 64).unwrap();
        let form = |n: usize| {
            let op = FluidOperator::new(|s| e.position(s), 0.9, 2.0, n, 6.0).unwrap();
            let w = op.weights();
            let u = |s: f64| (PI * s).sin();
            let m = op.mu_of(u).unwrap();
            (0..w.len()).map(|j| w[j] * u(op.s[j]) * m[j]).sum::<f64>()
        };
        let (a, b) = (form(128), form(256));
        assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        assert!(a < 0.0, "the added mass -<u, mu[u]> is positive");
    }
}
