//! Finite-Δ statics: the inextensible hinged elastica between $x = 0$ and $x = 1 - \Delta$
//! under a uniform pressure difference $p_{ud}$ (`docs/method/finite-amplitude.md#static-base-states`), by Chebyshev collocation
//! and Newton's method with the analytic Jacobian.
//!
//! With $\mathbf F(s) = (F_{0x} + p\,y,\; F_{0y} - p\,x)$ (from $\mathbf F' = -p_{ud}\mathbf n$), the
//! unknowns $\theta(s_i)$, $F_{0x}$, $F_{0y}$ (and $p_{ud}$ on a prescribed volume) solve
//! $\theta'' + F_x\sin\theta - F_y\cos\theta = 0$ at the interior nodes, $\theta'(0) = \theta'(1) = 0$,
//! $\int\cos\theta = 1 - \Delta$, $\int\sin\theta = 0$ (and $2\int y\cos\theta = v_{du}$).
//!
//! ```
//! use fluttering_runtime::finite::statics::{volume_limit, Elastica};
//! use fluttering_runtime::{Excess, InitialVolume};
//! let d = Excess::new(0.01)?;
//! let v0 = InitialVolume::from_ratio(d, 0.5)?;
//! let e = Elastica::with_volume(v0, 64)?;
//! assert!((e.volume() - v0.get()).abs() < 1e-13);
//! assert!(volume_limit(d).unwrap() < (2.0 * 0.01f64 / 3.0).sqrt()); // the circular arc
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use super::chebyshev::Grid;
use crate::params::{Excess, InitialVolume};
use crate::Error;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Default collocation degree (48–64 converge to 1e-12: `docs/method/finite-amplitude.md#static-base-states`).
pub const DEFAULT_DEGREE: usize = 64;
/// Newton iterations at most.
pub const MAX_NEWTON: usize = 60;

/// A static elastica.
#[derive(Clone, Debug)]
pub struct Elastica {
    grid: Grid,
    theta: DVector<f64>,
    x: DVector<f64>,
    y: DVector<f64>,
    /// $F_x(0)$.
    pub fx0: f64,
    /// $F_y(0)$.
    pub fy0: f64,
    /// The uniform pressure difference.
    pub p_ud: f64,
    /// $\Delta$.
    pub delta: f64,
    /// Newton iterations used.
    pub iterations: usize,
}

/// $x - \sin x$ without cancellation (its Taylor series below $x = 1/2$).
fn x_minus_sin(x: f64) -> f64 {
    if x.abs() < 0.5 {
        // x^3/3! - x^5/5! + ...: terms to x^17 leave < 1e-20 relative.
        let (mut term, mut sum) = (x * x * x / 6.0, 0.0);
        for k in 1..=8 {
            sum += term;
            term *= -x * x / ((2 * k + 2) * (2 * k + 3)) as f64;
        }
        sum
    } else {
        x - x.sin()
    }
}

/// The largest volume difference $v_{du} = 2\int y\,dx$ an inextensible sheet of length 1
/// between walls $1 - \Delta$ apart can hold: the circular arc (Dido's problem), half-angle
/// $\alpha$ with $\sin\alpha/\alpha = 1 - \Delta$,
/// $v_{max} = (2\alpha - \sin 2\alpha)/(4\alpha^2) = \sqrt{2\Delta/3}\,(1 - 1.05\Delta + \dots)$,
/// below the small-amplitude limit. `None` for $\Delta > 1 - 2/\pi$, where the arc would pass the
/// walls. It falls below $v_{du}^{cr}$ from $\Delta = 0.0163$ ($0.964\,v_{du}^{cr}$ at
/// $\Delta = 0.05$): beyond that the small-amplitude symmetric branch is out of reach.
pub fn volume_limit(delta: Excess) -> Option<f64> {
    let d = delta.get();
    if d > 1.0 - 2.0 / PI {
        return None;
    }
    // Delta(alpha) = (alpha - sin alpha)/alpha increases on (0, pi/2]: bisection.
    let (mut lo, mut hi) = (0.0, PI / 2.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if x_minus_sin(mid) / mid < d {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let a = 0.5 * (lo + hi);
    Some(x_minus_sin(2.0 * a) / (4.0 * a * a))
}

/// What is held fixed.
#[derive(Clone, Copy, Debug)]
enum Fixed {
    Pressure(f64),
    Volume(f64),
}

fn solve(
    grid: Grid,
    delta: f64,
    fixed: Fixed,
    mut theta: DVector<f64>,
    mut fx0: f64,
    mut fy0: f64,
    mut p: f64,
) -> Result<Elastica, Error> {
    let n1 = grid.len();
    let with_p = matches!(fixed, Fixed::Volume(_));
    let unknowns = n1 + 2 + usize::from(with_p);
    if let Fixed::Pressure(p0) = fixed {
        p = p0;
    }
    let mut previous = f64::INFINITY;
    for it in 0..MAX_NEWTON {
        let c = theta.map(f64::cos);
        let s = theta.map(f64::sin);
        let x = &grid.int * &c;
        let y = &grid.int * &s;
        let d2t = &grid.d2 * &theta;
        let d1t = &grid.d1 * &theta;
        let mut r = DVector::zeros(unknowns);
        let mut jac = DMatrix::zeros(unknowns, unknowns);
        let mut row = 0;
        for i in 1..n1 - 1 {
            let fx = fx0 + p * y[i];
            let fy = fy0 - p * x[i];
            r[row] = d2t[i] + fx * s[i] - fy * c[i];
            for j in 0..n1 {
                jac[(row, j)] =
                    grid.d2[(i, j)] + p * grid.int[(i, j)] * (s[i] * c[j] - c[i] * s[j]);
            }
            jac[(row, i)] += fx * c[i] + fy * s[i];
            jac[(row, n1)] = s[i];
            jac[(row, n1 + 1)] = -c[i];
            if with_p {
                jac[(row, n1 + 2)] = y[i] * s[i] + x[i] * c[i];
            }
            row += 1;
        }
        for (end, k) in [(0usize, 0usize), (n1 - 1, 1)] {
            let _ = k;
            r[row] = d1t[end];
            for j in 0..n1 {
                jac[(row, j)] = grid.d1[(end, j)];
            }
            row += 1;
        }
        r[row] = grid.w.iter().zip(c.iter()).map(|(w, c)| w * c).sum::<f64>() - (1.0 - delta);
        for j in 0..n1 {
            jac[(row, j)] = -grid.w[j] * s[j];
        }
        row += 1;
        r[row] = grid.w.iter().zip(s.iter()).map(|(w, s)| w * s).sum::<f64>();
        for j in 0..n1 {
            jac[(row, j)] = grid.w[j] * c[j];
        }
        row += 1;
        if let Fixed::Volume(v) = fixed {
            r[row] = 2.0 * (0..n1).map(|i| grid.w[i] * y[i] * c[i]).sum::<f64>() - v;
            for k in 0..n1 {
                let a: f64 = (0..n1).map(|i| grid.w[i] * grid.int[(i, k)] * c[i]).sum();
                jac[(row, k)] = 2.0 * (a * c[k] - grid.w[k] * y[k] * s[k]);
            }
        }
        if !r.amax().is_finite() {
            return Err(Error::NonFinite {
                what: "finite statics",
                quantity: "Newton residual (diverged)",
                t: None,
            });
        }
        let step = jac.lu().solve(&r).ok_or(Error::Singular {
            what: "finite statics",
            matrix: "Newton Jacobian",
        })?;
        // Converged once the step is small and has stopped shrinking quadratically: the
        // collocation residual has a round-off floor of ~n^4 eps |theta| (the second-derivative
        // matrix), so the steps settle at ~1e-12 instead of reaching zero.
        let scale = 1.0 + fx0.abs() + fy0.abs() + p.abs();
        let size = step.amax();
        if size <= 1e-10 * scale && (size >= previous / 4.0 || size <= 1e-15 * scale) {
            return Ok(Elastica {
                grid,
                theta,
                x,
                y,
                fx0,
                fy0,
                p_ud: p,
                delta,
                iterations: it,
            });
        }
        previous = size;
        for j in 0..n1 {
            theta[j] -= step[j];
        }
        fx0 -= step[n1];
        fy0 -= step[n1 + 1];
        if with_p {
            p -= step[n1 + 2];
        }
    }
    Err(Error::NotConverged {
        what: "finite statics",
        iterations: MAX_NEWTON,
    })
}

impl Elastica {
    /// The p = 0 buckling mode `mode` (1 or 2) for $\Delta$, on a grid of degree `degree`.
    pub fn mode(delta: Excess, mode: usize, degree: usize) -> Result<Elastica, Error> {
        if !(1..=2).contains(&mode) {
            return Err(Error::out_of_range("mode", mode as f64, "1 or 2"));
        }
        let grid = Grid::new(degree.clamp(8, 256));
        let d = delta.get();
        let m = mode as f64;
        let theta = DVector::from_iterator(
            grid.len(),
            grid.s.iter().map(|s| 2.0 * d.sqrt() * (m * PI * s).cos()),
        );
        solve(
            grid,
            d,
            Fixed::Pressure(0.0),
            theta,
            m * m * PI * PI,
            0.0,
            0.0,
        )
    }

    /// The equilibrium holding the volume difference $v_{du}(0) = 2\int y\cos\theta$, on the
    /// branch the small-amplitude model picks for it (asymmetric for $v_{du} \le v_{du}^{cr}$,
    /// symmetric above), by Newton on $(\theta, F_0, p_{ud})$ from that branch's small-amplitude
    /// shape (eqs. asym-branch-static, sym-branch-static-1): $F_0 = (4\pi^2, p/2)$ on the
    /// asymmetric branch, $(F_x, pL_x/2)$ on the symmetric one ($F_y$ antisymmetric about the
    /// middle). Close to $v_{du}^{cr}$, where the finite-$\Delta$ branch point has moved by
    /// O($\Delta$), Newton may land on the other branch: [`Self::branch`] says which it found.
    pub fn with_volume(v0: InitialVolume, degree: usize) -> Result<Elastica, Error> {
        if let Some(limit) = volume_limit(v0.delta()) {
            if v0.get() >= limit {
                return Err(Error::out_of_range(
                    "v_du(0)",
                    v0.get(),
                    format!(
                        "below {limit}, the circular arc's volume at this Delta (finite model)"
                    ),
                ));
            }
        }
        let grid = Grid::new(degree.clamp(8, 256));
        let d = v0.delta().get();
        let small = crate::small::statics::StaticState::solve(v0)?;
        let p = small.p_ud();
        let (fx, fy) = match small.branch() {
            crate::small::statics::Branch::Asymmetric => (4.0 * PI * PI, p / 2.0),
            crate::small::statics::Branch::Symmetric => (small.fx(), p * (1.0 - d) / 2.0),
        };
        let ys = DVector::from_iterator(
            grid.len(),
            grid.s.iter().map(|&s| match small.branch() {
                crate::small::statics::Branch::Asymmetric => {
                    crate::small::statics::asymmetric_shape(d, p, s)
                }
                crate::small::statics::Branch::Symmetric => {
                    crate::small::statics::symmetric_shape(d, small.z(), s)
                }
            }),
        );
        let theta = (&grid.d1 * ys).map(f64::atan);
        solve(grid, d, Fixed::Volume(v0.get()), theta, fx, fy, p)
    }

    /// Which branch this equilibrium is on: symmetric when $y(1 - s) = y(s)$ (to 1e-8 of the
    /// crest), asymmetric otherwise.
    pub fn branch(&self) -> crate::small::statics::Branch {
        let crest = self.y.amax().max(f64::MIN_POSITIVE);
        let odd = (0..=20)
            .map(|i| i as f64 / 40.0)
            .map(|s| (self.position(s).1 - self.position(1.0 - s).1).abs())
            .fold(0.0, f64::max);
        if odd <= 1e-8 * crest {
            crate::small::statics::Branch::Symmetric
        } else {
            crate::small::statics::Branch::Asymmetric
        }
    }

    /// $\theta$ at the nodes.
    pub fn theta(&self) -> &DVector<f64> {
        &self.theta
    }

    /// The nodes.
    pub fn nodes(&self) -> &[f64] {
        &self.grid.s
    }

    /// $(x(s), y(s))$.
    pub fn position(&self, s: f64) -> (f64, f64) {
        (
            self.grid.interpolate(&self.x, s),
            self.grid.interpolate(&self.y, s),
        )
    }

    /// $\theta(s)$.
    pub fn angle(&self, s: f64) -> f64 {
        self.grid.interpolate(&self.theta, s)
    }

    /// Bending energy $\frac12\int_0^1\theta'^2$.
    pub fn energy(&self) -> f64 {
        let d = &self.grid.d1 * &self.theta;
        0.5 * self
            .grid
            .w
            .iter()
            .zip(d.iter())
            .map(|(w, t)| w * t * t)
            .sum::<f64>()
    }

    /// $v_{du} = 2\int_0^1 y\cos\theta\,ds$.
    pub fn volume(&self) -> f64 {
        2.0 * (0..self.grid.len())
            .map(|i| self.grid.w[i] * self.y[i] * self.theta[i].cos())
            .sum::<f64>()
    }

    /// $x(1) - (1 - \Delta)$ and $y(1)$: the end conditions as solved.
    pub fn end_error(&self) -> (f64, f64) {
        let n = self.grid.len() - 1;
        (self.x[n] - (1.0 - self.delta), self.y[n])
    }
}

/// The exact Euler elastica for buckling mode `mode` at excess length $\Delta$:
/// $\Delta = 2 - 2E(k)/K(k)$, $F_x = (2mK)^2$, end angle $2\arcsin k$, crest height $k/(mK)$,
/// bending energy $F_x(2k^2 - \Delta)$.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactElastica {
    /// The modulus $k$.
    pub k: f64,
    /// $F_x$.
    pub fx: f64,
    /// $\theta(0)$.
    pub end_angle: f64,
    /// The crest height.
    pub crest: f64,
    /// $\frac12\int\theta'^2$.
    pub energy: f64,
}

impl ExactElastica {
    /// Solve $\Delta = 2 - 2E/K$ for $k$ (Brent) and evaluate the closed forms.
    pub fn new(delta: Excess, mode: usize) -> Result<ExactElastica, Error> {
        let d = delta.get();
        let g = |k: f64| {
            let (kk, e) = super::elliptic::complete(k);
            2.0 - 2.0 * e / kk - d
        };
        let mut conv = roots::SimpleConvergency {
            eps: 1e-16,
            max_iter: 200,
        };
        let k = roots::find_root_brent(1e-12, 1.0 - 1e-15, g, &mut conv).map_err(|e| {
            Error::RootFinding {
                what: "exact elastica",
                source: crate::error::Foreign::new(e),
            }
        })?;
        let (kk, _) = super::elliptic::complete(k);
        let m = mode as f64;
        let fx = (2.0 * m * kk).powi(2);
        Ok(ExactElastica {
            k,
            fx,
            end_angle: 2.0 * k.asin(),
            crest: k / (m * kk),
            energy: fx * (2.0 * k * k - d),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_exact_elastica() {
        for d in [0.001, 0.01, 0.1, 0.3] {
            for mode in [1, 2] {
                let e = Elastica::mode(Excess::new(d).unwrap(), mode, 64).unwrap();
                let x = ExactElastica::new(Excess::new(d).unwrap(), mode).unwrap();
                let crest = if mode == 1 {
                    e.position(0.5).1
                } else {
                    e.position(0.25).1
                };
                assert!(
                    (e.fx0 - x.fx).abs() < 1e-10 * x.fx,
                    "Delta={d} mode {mode}: F_x {} vs {}",
                    e.fx0,
                    x.fx
                );
                assert!(e.fy0.abs() < 1e-10);
                assert!((e.angle(0.0) - x.end_angle).abs() < 1e-10, "end angle");
                assert!(
                    (crest - x.crest).abs() < 1e-10,
                    "crest {crest} vs {}",
                    x.crest
                );
                assert!((e.energy() - x.energy).abs() < 1e-10 * x.energy, "energy");
                let (ex, ey) = e.end_error();
                assert!(ex.abs() < 1e-13 && ey.abs() < 1e-13);
            }
        }
    }

    #[test]
    fn small_delta_approaches_the_small_amplitude_shape_linearly() {
        // max |y - y_small| / A ~ 0.31 Delta (`docs/method/finite-amplitude.md#static-base-states`): the ratio at two Deltas.
        let dev = |d: f64| {
            let e = Elastica::mode(Excess::new(d).unwrap(), 1, 64).unwrap();
            let a = 2.0 * d.sqrt() / PI;
            (0..=50)
                .map(|i| i as f64 / 50.0)
                .map(|s| {
                    let (x, y) = e.position(s);
                    (y - a * (PI * x / (1.0 - d)).sin()).abs() / a
                })
                .fold(0.0, f64::max)
        };
        let (a, b) = (dev(0.01), dev(0.001));
        assert!(
            (a / b - 10.0).abs() < 1.0,
            "deviation {a:e} vs {b:e}: not linear in Delta"
        );
    }

    #[test]
    fn symmetric_branch_approaches_the_small_amplitude_one_linearly() {
        // Halfway between v_cr and v_lim is on the symmetric branch. Compared as a curve: at the
        // finite F_x, eqs. sym-branch-static-2/3 give v_du and p_ud with O(Delta) relative
        // corrections. (At fixed v_du the F_x itself moves by about 300 Delta: v_du(F_x) is
        // flat on this branch.)
        let rel = |delta: f64| {
            let d = Excess::new(delta).unwrap();
            let (cr, lim) = (
                crate::small::statics::v_critical(delta),
                crate::small::statics::v_limit(delta),
            );
            let v = 0.5 * (cr + lim);
            let v0 = InitialVolume::new(d, v).unwrap();
            let small = crate::small::statics::StaticState::solve(v0).unwrap();
            assert_eq!(small.branch(), crate::small::statics::Branch::Symmetric);
            let e = Elastica::with_volume(v0, 64).unwrap();
            assert_eq!(e.branch(), crate::small::statics::Branch::Symmetric);
            assert!((e.volume() - v).abs() < 1e-13);
            let z = e.fx0 / 4.0;
            let (vs, ps) = (
                crate::small::statics::symmetric_volume(z) * delta.sqrt(),
                crate::small::statics::symmetric_pressure(z) * delta.sqrt(),
            );
            ((v - vs) / vs, (e.p_ud - ps) / ps)
        };
        // Measured: v -1.07e-4, -1.06e-3; p 2.4e-4, -5.1e-4 at Delta = 1e-4, 1e-3 (the p
        // coefficient changes because the two Delta sit at different F_x on the branch).
        for delta in [1e-4, 1e-3] {
            let (ev, ep) = rel(delta);
            assert!(
                ev.abs() < 3.0 * delta && ep.abs() < 3.0 * delta,
                "Delta = {delta}: {ev:e}, {ep:e}"
            );
        }
    }

    #[test]
    fn the_volume_limit_is_the_circular_arc() {
        // Against scipy's brentq on the direct sin(a)/a = 1 - Delta (same session; its
        // cancellation and xtol = 2e-12 limit it to ~1e-12 relative at Delta = 1e-4).
        for (d, v) in [
            (1e-4, 0.00816410850442719),
            (0.01, 0.08079399666563765),
            (0.1, 0.23161940675704012),
        ] {
            let got = volume_limit(Excess::new(d).unwrap()).unwrap();
            assert!((got - v).abs() < 1e-10 * v, "{d}: {got} vs {v}");
        }
        // Below the small-amplitude sqrt(2 Delta/3) by about 1.05 Delta.
        let d = 1e-6;
        let r = volume_limit(Excess::new(d).unwrap()).unwrap() / (2.0 * d / 3.0).sqrt();
        assert!(((1.0 - r) / d - 1.05).abs() < 0.01, "{r}");
        assert!(volume_limit(Excess::new(0.5).unwrap()).is_none());
        // The elastica reaches close to it, and beyond it is a typed error.
        let dd = Excess::new(0.01).unwrap();
        let lim = volume_limit(dd).unwrap();
        let near = Elastica::with_volume(InitialVolume::new(dd, 0.995 * lim).unwrap(), 64).unwrap();
        assert!(
            near.fx0 < 0.0,
            "strong tension near the arc: F_x = {}",
            near.fx0
        );
        assert!(Elastica::with_volume(InitialVolume::new(dd, 1.001 * lim).unwrap(), 64).is_err());
    }

    #[test]
    fn prescribed_volume_on_the_asymmetric_branch() {
        let d = Excess::new(0.01).unwrap();
        let v0 = InitialVolume::from_ratio(d, 0.5).unwrap();
        let e = Elastica::with_volume(v0, 64).unwrap();
        assert!((e.volume() - v0.get()).abs() < 1e-14);
        // Close to the small-amplitude p_ud (O(Delta) correction).
        let ps = crate::small::statics::asymmetric_pressure(v0.get());
        assert!((e.p_ud - ps).abs() < 0.05 * ps, "{} vs {ps}", e.p_ud);
        assert_eq!(e.branch(), crate::small::statics::Branch::Asymmetric);
    }
}
