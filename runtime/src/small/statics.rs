//! Static branches of the small-amplitude model (sec. recap-static).
//!
//! A hinged sheet under a uniform pressure difference $p_{ud}$ solves
//! $y'''' + F_x y'' + p_{ud} = 0$, $y = y'' = 0$ at $x = 0, 1$, with the excess length
//! $\frac12\int_0^1 y'^2 = \Delta$ (eq. constraint-app) and the volume difference
//! $v_{du} = 2\int_0^1 y$.
//!
//! * Asymmetric branch ($0 \le v_{du} \le v_{du}^{cr}$): $F_x = 4\pi^2$ (eq. asym-branch-static).
//! * Symmetric branch ($v_{du}^{cr} \le v_{du} < \sqrt{2\Delta/3}$): the parametric solution of
//!   eq. sym-branch-static in $u = \sqrt{F_x}/2$. It is evaluated here in $z = u^2 = F_x/4$,
//!   in which every quantity is an entire function: with $C = \cos u$, $S = \sin u/u$,
//!   $$v_{du} = -\frac{2\sqrt2}{\sqrt3}\frac{q(z)}{\sqrt{r(z)}}\Delta^{1/2},\quad
//!   p_{ud} = -\frac{16\sqrt6\,C}{\sqrt{r(z)}}\Delta^{1/2},\quad
//!   y = -\frac{2\sqrt6\,\Delta^{1/2}}{\sqrt{r(z)}}\,x(1-x)\,E(z,x),$$
//!   $q = ((3+z)C - 3S)/z^2$, $r = (6 + 4(6+z)C^2 - 30 S C)/z^3$,
//!   $E = (C - S(zx^2)\,S(z(1-x)^2))/z$ (with $S(w) = \sin\sqrt w/\sqrt w$).
//!   These equal the printed formulas for real $u$ (multiply out $\sqrt{u}$ and $\cos u$), need
//!   no special case at the first mode ($C = 0$), continue to tension $F_x < 0$
//!   ($\cos \to \cosh$), and are summed as power series for $|z| \le 4$, where the printed
//!   form cancels catastrophically (at $u = 10^{-3}$ it loses 12 digits).
//!
//! The branches meet at $u = \pi$ exactly (STA-3). The bending energy of either branch is
//! $E = \frac12\int y''^2 = F_x\Delta - p_{ud} v_{du}/4$: multiply the static equation by $y$ and
//! integrate by parts (hinged ends), then use the constraint and $\int y = v_{du}/2$.
//!
//! ```
//! use fluttering_runtime::small::statics::{Branch, StaticState};
//! use fluttering_runtime::{Excess, InitialVolume};
//! let v0 = InitialVolume::from_ratio(Excess::new(0.01)?, 0.5)?;
//! let s = StaticState::solve(v0)?;
//! assert_eq!(s.branch(), Branch::Asymmetric);
//! assert!((s.fx() - 4.0 * std::f64::consts::PI.powi(2)).abs() < 1e-12);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::closed_form::{claimed, ids};
use crate::params::{Excess, InitialVolume};
use crate::{Error, Truncation};
use gauss_quad::GaussLegendre;
use std::f64::consts::PI;
use std::num::NonZeroUsize;

/// $v_{du}^{cr}$ (defined with the parameters, where `--v0-ratio` needs it).
pub use crate::params::v_critical;

/// $\sqrt{2\Delta/3}$: the largest volume difference a hinged sheet of excess length $\Delta$
/// can enclose (a parabola), approached as $F_x \to -\infty$.
pub fn v_limit(delta: f64) -> f64 {
    claimed(ids::V_LIMIT, (2.0 * delta / 3.0).sqrt())
}

/// $p_{ud} = \frac{24\pi^4}{3+\pi^2} v_{du}$ on the asymmetric branch (eq. asym-branch-static-2).
pub fn asymmetric_pressure(v_du: f64) -> f64 {
    claimed(
        ids::ASYM_PRESSURE,
        24.0 * PI.powi(4) / (3.0 + PI * PI) * v_du,
    )
}

/// $E_{as} = 4\pi^2\Delta - \frac{6\pi^4}{3+\pi^2} v_{du}^2$ (eq. energy-as-static).
pub fn asymmetric_energy(delta: f64, v_du: f64) -> f64 {
    let e = 4.0 * PI * PI * delta - 6.0 * PI.powi(4) / (3.0 + PI * PI) * v_du * v_du;
    claimed(ids::ASYM_ENERGY, e)
}

/// Coefficient of $\sin 2\pi x$ on the asymmetric branch:
/// $\frac1\pi\sqrt{\Delta - \frac{15+2\pi^2}{768\pi^6}p_{ud}^2}$ (eq. asym-branch-static-1;
/// clamped at 0 where round-off makes the radicand negative at $v_{du}^{cr}$).
pub fn asymmetric_second_mode(delta: f64, p_ud: f64) -> f64 {
    let radicand = delta - (15.0 + 2.0 * PI * PI) / (768.0 * PI.powi(6)) * p_ud * p_ud;
    radicand.max(0.0).sqrt() / PI
}

/// $y(x)$ on the asymmetric branch (eq. asym-branch-static-1).
pub fn asymmetric_shape(delta: f64, p_ud: f64, x: f64) -> f64 {
    let y = p_ud / (16.0 * PI.powi(4))
        * (2.0 * PI * PI * (1.0 - x) * x + 1.0 - (2.0 * PI * x).cos())
        + asymmetric_second_mode(delta, p_ud) * (2.0 * PI * x).sin();
    claimed(ids::ASYM_SHAPE, y)
}

/// Power series in $z$ of the symmetric-branch functions, and their direct forms.
mod series {
    /// Terms kept; the tail at $|z| \le 4$ is below $10^{-30}$ of the sum.
    pub const TERMS: usize = 40;
    /// Radius below which the series are used.
    pub const RADIUS: f64 = 4.0;

    /// The Taylor coefficients, computed once.
    pub struct Tables {
        /// $(-1)^k/(2k)!$: $\cos\sqrt z$.
        pub c: [f64; TERMS + 4],
        /// $(-1)^k/(2k+1)!$: $\sin\sqrt z/\sqrt z$.
        pub s: [f64; TERMS + 4],
        /// $q(z) = ((3+z)C - 3S)/z^2$: $q_k = 3c_{k+2} + c_{k+1} - 3s_{k+2}$.
        pub q: [f64; TERMS],
        /// $r(z) = (6 + 4(6+z)C^2 - 30SC)/z^3$, from $C^2 = (1 + \cos 2u)/2$ and
        /// $SC = \sin 2u/(2u)$.
        pub r: [f64; TERMS],
    }

    pub fn tables() -> &'static Tables {
        static TABLES: std::sync::OnceLock<Tables> = std::sync::OnceLock::new();
        TABLES.get_or_init(|| {
            let mut c = [0.0; TERMS + 4];
            let mut s = [0.0; TERMS + 4];
            let mut fact = 1.0; // (2k)!
            for k in 0..TERMS + 4 {
                if k > 0 {
                    fact *= (2 * k - 1) as f64 * (2 * k) as f64;
                }
                let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                c[k] = sign / fact;
                s[k] = sign / (fact * (2 * k + 1) as f64);
            }
            let pow4 = |k: usize| 4f64.powi(k as i32);
            let c2 = |k: usize| (if k == 0 { 0.5 } else { 0.0 }) + 0.5 * c[k] * pow4(k);
            let n = |k: usize| {
                (if k == 0 { 6.0 } else { 0.0 })
                    + 24.0 * c2(k)
                    + if k > 0 { 4.0 * c2(k - 1) } else { 0.0 }
                    - 30.0 * s[k] * pow4(k)
            };
            let q = std::array::from_fn(|k| 3.0 * c[k + 2] + c[k + 1] - 3.0 * s[k + 2]);
            let r = std::array::from_fn(|k| n(k + 3));
            Tables { c, s, q, r }
        })
    }

    pub fn horner(coefficients: &[f64], z: f64) -> f64 {
        coefficients.iter().rev().fold(0.0, |acc, c| acc * z + c)
    }
}

/// $C = \cos\sqrt z$ and $S = \sin\sqrt z/\sqrt z$, continued to $z < 0$ as $\cosh$, $\sinh$.
fn cos_sinc(z: f64) -> (f64, f64) {
    if z > 0.0 {
        let u = z.sqrt();
        (u.cos(), u.sin() / u)
    } else if z < 0.0 {
        let k = (-z).sqrt();
        (k.cosh(), k.sinh() / k)
    } else {
        (1.0, 1.0)
    }
}

/// The symmetric-branch functions at one $z$: either plain ($|z| \le 4$ by series, $z > 4$
/// directly) or, for $z < -4$, reduced so that nothing overflows: with $\kappa = \sqrt{-z}$,
/// $t = \tanh\kappa/\kappa$, $q = \frac{C}{z}(1 + \frac{3 - 3t}{z})$ and
/// $r = \frac{C^2}{z^2}(4 + \frac{6\,\mathrm{sech}^2\kappa + 24 - 30t}{z})$.
#[derive(Clone, Copy, Debug)]
enum Branchwise {
    Plain { q: f64, r: f64, c: f64 },
    Reduced { q: f64, r: f64 },
}

fn q_r(z: f64) -> Branchwise {
    if z.abs() <= series::RADIUS {
        let t = series::tables();
        Branchwise::Plain {
            q: series::horner(&t.q, z),
            r: series::horner(&t.r, z),
            c: cos_sinc(z).0,
        }
    } else if z > 0.0 {
        let (c, s) = cos_sinc(z);
        Branchwise::Plain {
            q: ((3.0 + z) * c - 3.0 * s) / (z * z),
            r: (6.0 + 4.0 * (6.0 + z) * c * c - 30.0 * s * c) / (z * z * z),
            c,
        }
    } else {
        let k = (-z).sqrt();
        let t = k.tanh() / k;
        let sech = 1.0 / k.cosh();
        Branchwise::Reduced {
            q: 1.0 + (3.0 - 3.0 * t) / z,
            r: 4.0 + (6.0 * sech * sech + 24.0 - 30.0 * t) / z,
        }
    }
}

/// $v_{du}/\Delta^{1/2}$ on the symmetric branch at $z = F_x/4$ (eq. sym-branch-static-3).
pub fn symmetric_volume(z: f64) -> f64 {
    let k = 2.0 * 2f64.sqrt() / 3f64.sqrt();
    let value = match q_r(z) {
        Branchwise::Plain { q, r, .. } => -k * q / r.sqrt(),
        // q/sqrt(r) = (q_red/z) |z| / sqrt(r_red) = -q_red/sqrt(r_red) for z < 0.
        Branchwise::Reduced { q, r } => k * q / r.sqrt(),
    };
    claimed(ids::SYM_VOLUME, value)
}

/// $p_{ud}/\Delta^{1/2}$ on the symmetric branch at $z = F_x/4$ (eq. sym-branch-static-2).
pub fn symmetric_pressure(z: f64) -> f64 {
    let k = -16.0 * 6f64.sqrt();
    let value = match q_r(z) {
        Branchwise::Plain { r, c, .. } => k * c / r.sqrt(),
        Branchwise::Reduced { r, .. } => k * z.abs() / r.sqrt(),
    };
    claimed(ids::SYM_PRESSURE, value)
}

/// $y(x)$ on the symmetric branch at $z = F_x/4$ (eq. sym-branch-static-1), for $\Delta$.
pub fn symmetric_shape(delta: f64, z: f64, x: f64) -> f64 {
    let k = -2.0 * 6f64.sqrt() * delta.sqrt();
    let xc = x * (1.0 - x);
    let value = match q_r(z) {
        Branchwise::Plain { r, c, .. } => {
            let kernel = if z.abs() <= series::RADIUS {
                // x(1-x) E(z, x) = x(1-x) sum_k z^(k-1) (c_k - sum_j s_j s_(k-j) x^2j (1-x)^2(k-j)).
                let (cc, s) = (&series::tables().c, &series::tables().s);
                let (a, b) = (x * x, (1.0 - x) * (1.0 - x));
                let mut sum = 0.0;
                let mut zk = 1.0;
                for kk in 1..series::TERMS {
                    let mut p = 0.0;
                    let mut aj = 1.0;
                    for j in 0..=kk {
                        p += s[j] * s[kk - j] * aj * b.powi((kk - j) as i32);
                        aj *= a;
                    }
                    sum += zk * (cc[kk] - p);
                    zk *= z;
                }
                xc * sum
            } else {
                let u = z.sqrt();
                (xc * c - (u * x).sin() * (u * (1.0 - x)).sin() / z) / z
            };
            k * kernel / r.sqrt()
        }
        Branchwise::Reduced { r, .. } => {
            // x(1-x)E/C = (x(1-x) + (1 - rho)/(2z))/z, rho = cosh(kappa(1-2x))/cosh(kappa),
            // and sqrt(r)/C = sqrt(r_red)/|z|.
            let kappa = (-z).sqrt();
            let a = (kappa * (1.0 - 2.0 * x)).abs();
            let rho = (a - kappa).exp() * (1.0 + (-2.0 * a).exp()) / (1.0 + (-2.0 * kappa).exp());
            -k * (xc + (1.0 - rho) / (2.0 * z)) / r.sqrt()
        }
    };
    claimed(ids::SYM_SHAPE, value)
}

/// Which static branch a state is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Branch {
    /// $0 \le v_{du} \le v_{du}^{cr}$, $F_x = 4\pi^2$.
    Asymmetric,
    /// $v_{du}^{cr} < v_{du} < \sqrt{2\Delta/3}$.
    Symmetric,
}

/// A static equilibrium for a given $(\Delta, v_{du})$.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticState {
    delta: f64,
    v_du: f64,
    branch: Branch,
    /// $z = F_x/4$ (so $4\pi^2$ on the asymmetric branch has $z = \pi^2$).
    z: f64,
    p_ud: f64,
}

/// Bracketed root finding (Brent, `roots` crate) with a relative tolerance on $z$.
struct RelativeTolerance {
    rtol: f64,
    max_iter: usize,
}

impl roots::Convergency<f64> for RelativeTolerance {
    fn is_root_found(&mut self, y: f64) -> bool {
        y == 0.0
    }
    fn is_converged(&mut self, a: f64, b: f64) -> bool {
        (a - b).abs() <= self.rtol * a.abs().max(b.abs()).max(1.0)
    }
    fn is_iteration_limit_reached(&mut self, iter: usize) -> bool {
        iter >= self.max_iter
    }
}

impl StaticState {
    /// The equilibrium holding the volume difference `v0`.
    ///
    /// On the symmetric branch $z$ is found by Brent's method on $[z_{lo}, \pi^2]$, where
    /// $z_{lo} = -4^k$ is the first power that brackets the target (at most 60 tries: beyond
    /// $z = -4^{60}$ the volume is within $10^{-17}$ relative of the limit).
    pub fn solve(v0: InitialVolume) -> Result<StaticState, Error> {
        let delta = v0.delta().get();
        let v = v0.get();
        let vcr = v_critical(delta);
        if v <= vcr {
            return Ok(StaticState {
                delta,
                v_du: v,
                branch: Branch::Asymmetric,
                z: PI * PI,
                p_ud: asymmetric_pressure(v),
            });
        }
        let target = v / delta.sqrt();
        let g = |z: f64| symmetric_volume(z) - target;
        let mut lo = -1.0;
        let mut tries = 0;
        while g(lo) < 0.0 {
            lo *= 4.0;
            tries += 1;
            if tries > 60 {
                return Err(Error::out_of_range(
                    "v_du(0)",
                    v,
                    format!(
                        "below the limit sqrt(2 Delta/3) = {} by more than round-off",
                        v_limit(delta)
                    ),
                ));
            }
        }
        let mut conv = RelativeTolerance {
            rtol: 4.0 * f64::EPSILON,
            max_iter: 400,
        };
        let z =
            roots::find_root_brent(lo, PI * PI, g, &mut conv).map_err(|e| Error::RootFinding {
                what: "symmetric static branch: F_x",
                source: crate::error::Foreign::new(e),
            })?;
        Ok(StaticState {
            delta,
            v_du: v,
            branch: Branch::Symmetric,
            z,
            p_ud: symmetric_pressure(z) * delta.sqrt(),
        })
    }

    /// The branch.
    pub fn branch(&self) -> Branch {
        self.branch
    }

    /// The lateral compression $F_x = 4u^2$ (negative: tension).
    pub fn fx(&self) -> f64 {
        4.0 * self.z
    }

    /// $u^2 = F_x/4$.
    pub fn z(&self) -> f64 {
        self.z
    }

    /// The uniform pressure difference $p_{ud}$.
    pub fn p_ud(&self) -> f64 {
        self.p_ud
    }

    /// $v_{du}$.
    pub fn v_du(&self) -> f64 {
        self.v_du
    }

    /// $\Delta$.
    pub fn delta(&self) -> f64 {
        self.delta
    }

    /// $y(x)$, $0 \le x \le 1$.
    pub fn shape(&self, x: f64) -> f64 {
        match self.branch {
            Branch::Asymmetric => asymmetric_shape(self.delta, self.p_ud, x),
            Branch::Symmetric => symmetric_shape(self.delta, self.z, x),
        }
    }

    /// Bending energy $\frac12\int_0^1 y''^2 = F_x\Delta - p_{ud}v_{du}/4$ (equal to
    /// eq. energy-as-static on the asymmetric branch).
    pub fn energy(&self) -> f64 {
        self.fx() * self.delta - self.p_ud * self.v_du / 4.0
    }

    /// The N-mode amplitudes of the shape, $A_n = 2\int_0^1 y\sin(\pi n x)\,dx$ by
    /// Gauss-Legendre quadrature ($2N + 64$ nodes; the shape is entire), then put on the
    /// constraint $C A\cdot A = \Delta$ (eq. eom-An-2): on the asymmetric branch by solving it
    /// for $A_2$ (the N-mode form of the footnote in sec. moderate-time), on the symmetric branch
    /// by zeroing the even amplitudes and rescaling the odd ones.
    pub fn amplitudes(&self, truncation: Truncation) -> Result<Vec<f64>, Error> {
        let n = truncation.sheet_modes();
        if n < 2 {
            return Err(Error::out_of_range(
                "N",
                n as f64,
                ">= 2 (the second mode is needed)",
            ));
        }
        let nodes = NonZeroUsize::new(2 * n + 64).unwrap_or(NonZeroUsize::MIN);
        let rule = GaussLegendre::new(nodes);
        let samples: Vec<(f64, f64, f64)> = rule
            .as_node_weight_pairs()
            .iter()
            .map(|&(t, w)| {
                let x = 0.5 * (t + 1.0);
                (x, 0.5 * w, self.shape(x))
            })
            .collect();
        let mut a: Vec<f64> = (1..=n)
            .map(|k| {
                2.0 * samples
                    .iter()
                    .map(|&(x, w, y)| w * y * (PI * k as f64 * x).sin())
                    .sum::<f64>()
            })
            .collect();
        let c = |k: usize| PI * PI * (k * k) as f64 / 4.0;
        match self.branch {
            Branch::Asymmetric => {
                let rest: f64 = (1..=n)
                    .filter(|&k| k != 2)
                    .map(|k| c(k) * a[k - 1] * a[k - 1])
                    .sum();
                let radicand = (self.delta - rest) / c(2);
                if radicand < 0.0 {
                    return Err(Error::Infeasible {
                        what: "static projection",
                        quantity: "the odd modes' share C A A of the excess length",
                        value: rest,
                        bound: self.delta,
                    });
                }
                a[1] = radicand.sqrt();
            }
            Branch::Symmetric => {
                for k in (2..=n).step_by(2) {
                    a[k - 1] = 0.0;
                }
                let caa: f64 = (1..=n).map(|k| c(k) * a[k - 1] * a[k - 1]).sum();
                let scale = (self.delta / caa).sqrt();
                for x in a.iter_mut() {
                    *x *= scale;
                }
            }
        }
        Ok(a)
    }
}

/// The static $p_{ud}$ at volume difference `v` (both branches), for the $p$-$v$ relation
/// (figure static-evolution).
pub fn static_pressure(delta: Excess, v: f64) -> Result<f64, Error> {
    Ok(StaticState::solve(InitialVolume::new(delta, v)?)?.p_ud())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The printed eqs. sym-branch-static-1..3 in u, transcribed literally (real u only).
    mod printed {
        pub fn d(u: f64) -> f64 {
            6.0 * u + 4.0 * u * (6.0 + u * u) * u.cos().powi(2) - 15.0 * (2.0 * u).sin()
        }
        pub fn p(u: f64) -> f64 {
            -16.0 * 6f64.sqrt() * u.powf(3.5) * u.cos() / d(u).sqrt()
        }
        pub fn v(u: f64) -> f64 {
            -2.0 * 2f64.sqrt() * (u * (3.0 + u * u) - 3.0 * u.tan()) * u.cos()
                / (3f64.sqrt() * u.powf(1.5) * d(u).sqrt())
        }
        pub fn y(u: f64, p: f64, x: f64) -> f64 {
            p / (8.0 * u * u) * (1.0 - x) * x
                + p / (16.0 * u.powi(4)) * (1.0 - (2.0 * u * (x - 0.5)).cos() / u.cos())
        }
    }

    #[test]
    fn continued_forms_equal_the_printed_ones_where_those_are_accurate() {
        for u in [0.7, 1.0, 1.4, 2.0, 2.5, 3.0, PI] {
            let z = u * u;
            let (p, v) = (symmetric_pressure(z), symmetric_volume(z));
            assert!(
                (p - printed::p(u)).abs() <= 1e-12 * p.abs().max(1.0),
                "p at u={u}"
            );
            assert!((v - printed::v(u)).abs() <= 1e-12, "v at u={u}");
            for x in [0.1, 0.3, 0.5, 0.77] {
                let y = symmetric_shape(1.0, z, x);
                let yp = printed::y(u, p, x);
                assert!(
                    (y - yp).abs() <= 1e-11 * yp.abs().max(1e-3),
                    "y at u={u}, x={x}: {y} vs {yp}"
                );
            }
        }
    }

    #[test]
    fn printed_form_cancels_at_small_u_and_the_series_does_not() {
        // At u = 1e-3 the printed y loses about 12 digits; the series form matches the
        // F_x -> 0 limit (uniformly loaded hinged beam scaled to the constraint).
        let u: f64 = 1e-3;
        let z = u * u;
        let x = 0.3;
        let y = symmetric_shape(1.0, z, x);
        let y0 = symmetric_shape(1.0, 0.0, x);
        assert!((y - y0).abs() < 1e-6 * y0.abs());
        let yp = printed::y(u, symmetric_pressure(z), x);
        assert!(
            (yp - y).abs() > 1e-6 * y.abs(),
            "printed form is unexpectedly accurate"
        );
        // v(F_x = 0) = 0.81168 Delta^(1/2): (4 sqrt 2/(5 sqrt 3)) sqrt(105/68).
        let v0 = 4.0 * 2f64.sqrt() / (5.0 * 3f64.sqrt()) * (105.0f64 / 68.0).sqrt();
        assert!((symmetric_volume(0.0) - v0).abs() < 1e-15);
        assert!((v0 - 0.81168).abs() < 5e-6);
    }

    #[test]
    fn series_and_direct_forms_agree_at_the_switch() {
        for z in [-4.0, 4.0] {
            let eps = 1e-12;
            let (a, b) = (
                symmetric_volume(z * (1.0 - eps)),
                symmetric_volume(z * (1.0 + eps)),
            );
            assert!((a - b).abs() < 1e-12, "v at {z}");
            let (a, b) = (
                symmetric_pressure(z * (1.0 - eps)),
                symmetric_pressure(z * (1.0 + eps)),
            );
            assert!((a - b).abs() < 1e-9 * a.abs(), "p at {z}");
            let (a, b) = (
                symmetric_shape(1.0, z * (1.0 - eps), 0.3),
                symmetric_shape(1.0, z * (1.0 + eps), 0.3),
            );
            assert!((a - b).abs() < 1e-11, "y at {z}");
        }
    }

    #[test]
    fn tension_side_reaches_the_limit_without_overflow() {
        for z in [-10.0, -1e3, -1e6, -1e12, -1e300] {
            let v = symmetric_volume(z);
            assert!(
                v.is_finite() && v <= v_limit(1.0) * (1.0 + 4.0 * f64::EPSILON) && v > 0.81168,
                "z = {z}: {v}"
            );
            assert!(z < -1e7 || v < v_limit(1.0));
            assert!(symmetric_pressure(z).is_finite());
            assert!(symmetric_shape(1.0, z, 0.5).is_finite());
        }
        assert!((symmetric_volume(-1e12) - v_limit(1.0)).abs() < 1e-5);
    }

    #[test]
    fn first_mode_is_the_zero_pressure_point() {
        let z = PI * PI / 4.0;
        assert!(symmetric_pressure(z).abs() < 1e-14);
        assert!((symmetric_volume(z) - 8.0 / (PI * PI)).abs() < 1e-15);
        let y = symmetric_shape(0.01, z, 0.37);
        assert!((y - 0.2 / PI * (PI * 0.37).sin()).abs() < 1e-15);
    }

    #[test]
    fn branches_meet_at_u_pi() {
        let delta = 0.01;
        let vcr = v_critical(delta);
        assert!((symmetric_volume(PI * PI) * delta.sqrt() - vcr).abs() < 1e-15);
        assert!(
            (symmetric_pressure(PI * PI) * delta.sqrt() - asymmetric_pressure(vcr)).abs() < 1e-10
        );
        for x in [0.2, 0.5, 0.9] {
            let (a, s) = (
                asymmetric_shape(delta, asymmetric_pressure(vcr), x),
                symmetric_shape(delta, PI * PI, x),
            );
            assert!((a - s).abs() < 1e-9, "x = {x}: {a} vs {s}");
        }
    }

    #[test]
    fn solve_round_trips_the_volume() {
        let d = Excess::new(0.01).unwrap();
        let limit = v_limit(0.01);
        for v in [
            0.0,
            0.3 * v_critical(0.01),
            v_critical(0.01) * 1.001,
            0.08106,
            0.0812,
            limit * (1.0 - 1e-9),
        ] {
            let s = StaticState::solve(InitialVolume::new(d, v).unwrap()).unwrap();
            let back = match s.branch() {
                Branch::Asymmetric => s.v_du(),
                Branch::Symmetric => symmetric_volume(s.z()) * 0.1,
            };
            assert!((back - v).abs() <= 1e-13, "v = {v}");
        }
    }
}
