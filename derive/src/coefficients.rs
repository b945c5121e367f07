//! The modal coefficients of the small-amplitude model (sec. small-slope-formulation), exact.
//!
//! With the sheet expanded in $\sin(\pi n x)$, $n = 1..N$, and the fluid potentials in
//! $\cos(\pi m x)$, $m = 0..M$ (eq. phi-exp, ysh-exp), the Lagrangian reduces to
//! $T_{nk}\dot A_n \dot A_k - V_{nk} A_n A_k + F_x C_{nk} A_n A_k - \Delta F_x$ (eq. lag-app2) with
//!
//! $$T_{nk} = \tfrac14\delta_{nk} + \frac{L_y}{\lambda}\,\tfrac12 W(n,0)W(k,0) + \sum_{m=1}^{M} \frac{\tanh(\pi m L_y/2)}{\lambda}\, d_m W(n,m) W(k,m), \qquad d_m = \frac{2}{\pi m},$$
//!
//! $V_{nk} = \frac{\pi^4}{4} n^4 \delta_{nk}$, $C_{nk} = \frac{\pi^2}{4} n^2 \delta_{nk}$
//! (eq. TVC-matrices), where
//! $W(n,m) = \frac{n}{\pi}\frac{1-(-1)^{n+m}}{n^2-m^2} = \frac{h(n-m)+h(n+m)}{\pi}$ with
//! $h(k) = 1/k$ for odd $k$ and $0$ for even $k$.
//!
//! Every function here returns an [`Exact`] value; nothing is a float until [`Exact::to_f64`].

use crate::{Error, Exact};

/// Largest number of sheet modes N accepted (the exact entries of T stay far inside `i64`).
pub const MAX_SHEET_MODES: usize = 4096;
/// Largest number of fluid modes M accepted.
pub const MAX_FLUID_MODES: usize = 4096;

/// A validated truncation: N sheet modes and M fluid modes (the paper's choice is M = N - 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Truncation {
    n: usize,
    m: usize,
}

impl Truncation {
    /// N sheet modes with the paper's M = N - 1 fluid modes.
    pub fn new(n: usize) -> Result<Truncation, Error> {
        Truncation::with_fluid_modes(n, n.saturating_sub(1))
    }

    /// N sheet modes and M fluid modes.
    pub fn with_fluid_modes(n: usize, m: usize) -> Result<Truncation, Error> {
        if !(1..=MAX_SHEET_MODES).contains(&n) {
            return Err(Error::SheetModes {
                n,
                max: MAX_SHEET_MODES,
            });
        }
        if m > MAX_FLUID_MODES {
            return Err(Error::FluidModes {
                m,
                max: MAX_FLUID_MODES,
            });
        }
        Ok(Truncation { n, m })
    }

    /// N, the number of sheet modes.
    pub fn sheet_modes(&self) -> usize {
        self.n
    }

    /// M, the number of fluid modes (cosine modes m = 1..M besides the uniform mode m = 0).
    pub fn fluid_modes(&self) -> usize {
        self.m
    }
}

fn exact(num: i128, den: i128, pi_power: i32) -> Exact {
    // Every caller passes den != 0.
    Exact::new(num, den, pi_power).unwrap_or(Exact::ZERO)
}

/// $h(k) = 1/k$ for odd $k$ (either sign), $0$ for even $k$ (including $0$).
pub fn h(k: i64) -> Exact {
    h_wide(k as i128)
}

fn h_wide(k: i128) -> Exact {
    if k % 2 == 0 {
        Exact::ZERO
    } else {
        exact(1, k, 0)
    }
}

/// $W(n,m) = \int_0^1 \sin(\pi n x)\cos(\pi m x)\,dx = \frac{h(n-m)+h(n+m)}{\pi}$
/// (eq. TVC-matrices); zero unless $n + m$ is odd. Exact for every $n, m < 2^{63}$ (the sum
/// is formed in `i128`); beyond that the rational addition would overflow and the result is 0.
pub fn w(n: usize, m: usize) -> Exact {
    let (n, m) = (n as i128, m as i128);
    let rational = h_wide(n - m)
        .checked_add(&h_wide(n + m))
        .unwrap_or(Exact::ZERO);
    exact(rational.num(), rational.den(), -1)
}

/// [`w`]`(n, m).to_f64()` without the exact arithmetic (the tables at N = 512 hold 262 144
/// entries): $W = 2n/(\pi(n^2 - m^2))$ for $n + m$ odd, else 0, evaluated as
/// $(2n/(n^2 - m^2))/\pi$. Both integers are exact in f64 (below $2^{53}$ for every allowed N),
/// so the quotient is the correctly rounded value of the exact rational, as `to_f64` gives it,
/// and the division by $\pi$ is the same one: bit-identical (tested against [`w`]).
pub fn w_f64(n: usize, m: usize) -> f64 {
    if (n + m) % 2 == 0 {
        return 0.0;
    }
    let (n, m) = (n as i128, m as i128);
    let q = (2 * n) as f64 / (n * n - m * m) as f64;
    q / std::f64::consts::PI
}

/// The sheet's own mass in T: $\frac14$ on the diagonal (eq. TVC-matrices-1).
pub fn sheet_mass() -> Exact {
    exact(1, 4, 0)
}

/// Weight of the uniform-flow piece: $T_{nk} \mathrel{+}= \frac{L_y}{\lambda}\,c_0\,W(n,0)W(k,0)$,
/// $c_0 = \frac12$ (eq. TVC-matrices-1, from $a_0$ of eq. am-sol-1).
pub fn uniform_flow_weight() -> Exact {
    exact(1, 2, 0)
}

/// Weight of fluid mode $m \ge 1$:
/// $T_{nk} \mathrel{+}= \frac{\tanh(\pi m L_y/2)}{\lambda}\, d_m W(n,m)W(k,m)$,
/// $d_m = \frac{2}{\pi m}$ (eq. TVC-matrices-1, from $a_m = -c_m$ of eq. am-sol-2).
/// Zero for $m = 0$, which is the uniform-flow piece instead.
pub fn fluid_mode_weight(m: usize) -> Exact {
    if m == 0 {
        Exact::ZERO
    } else {
        exact(2, m as i128, -1)
    }
}

/// The uniform-flow piece of $T_{nk}$, coefficient of $L_y/\lambda$:
/// $\frac12 W(n,0)W(k,0)$ (a rational times $\pi^{-2}$).
pub fn t_uniform_piece(n: usize, k: usize) -> Exact {
    uniform_flow_weight()
        .checked_mul(&w(n, 0))
        .and_then(|p| p.checked_mul(&w(k, 0)))
        .unwrap_or(Exact::ZERO)
}

/// The piece of $T_{nk}$ from fluid mode $m \ge 1$, coefficient of $\tanh(\pi m L_y/2)/\lambda$:
/// $d_m W(n,m)W(k,m)$ (a rational times $\pi^{-3}$).
pub fn t_fluid_piece(m: usize, n: usize, k: usize) -> Exact {
    fluid_mode_weight(m)
        .checked_mul(&w(n, m))
        .and_then(|p| p.checked_mul(&w(k, m)))
        .unwrap_or(Exact::ZERO)
}

/// Diagonal of the bending stiffness, $V_{nn} = \frac{\pi^4}{4} n^4$ (eq. TVC-matrices-2).
/// Exact for $n < 2^{31}$; the numerator saturates at `i128::MAX` beyond.
pub fn v(n: usize) -> Exact {
    exact((n as i128).saturating_pow(4), 4, 4)
}

/// Diagonal of the constraint matrix, $C_{nn} = \frac{\pi^2}{4} n^2$ (eq. TVC-matrices-2).
/// Exact for $n < 2^{63}$.
pub fn c(n: usize) -> Exact {
    exact((n as i128).saturating_pow(2), 4, 2)
}

/// The coefficients of one truncation as `f64` tables, for run-time use at any N.
///
/// `w` is row-major `N x (M+1)`: `w[(n-1)*(M+1) + m] = W(n, m)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Coefficients {
    truncation: Truncation,
    w: Vec<f64>,
    fluid_weights: Vec<f64>,
    v: Vec<f64>,
    c: Vec<f64>,
}

impl Coefficients {
    /// Tabulate W, d_m, V and C for `truncation` (O(N M) work and memory).
    pub fn new(truncation: Truncation) -> Coefficients {
        let (n, m) = (truncation.sheet_modes(), truncation.fluid_modes());
        let w = (1..=n)
            .flat_map(|i| (0..=m).map(move |j| w_f64(i, j)))
            .collect();
        Coefficients {
            truncation,
            w,
            fluid_weights: (1..=m).map(|j| fluid_mode_weight(j).to_f64()).collect(),
            v: (1..=n).map(|i| v(i).to_f64()).collect(),
            c: (1..=n).map(|i| c(i).to_f64()).collect(),
        }
    }

    /// The truncation tabulated.
    pub fn truncation(&self) -> Truncation {
        self.truncation
    }

    /// $W(n, m)$ for $1 \le n \le N$, $0 \le m \le M$ (zero outside).
    pub fn w(&self, n: usize, m: usize) -> f64 {
        let cols = self.truncation.fluid_modes() + 1;
        if n == 0 || n > self.truncation.sheet_modes() || m >= cols {
            return 0.0;
        }
        self.w[(n - 1) * cols + m]
    }

    /// Row-major `N x (M+1)` table of W.
    pub fn w_table(&self) -> &[f64] {
        &self.w
    }

    /// $d_m$ for $m = 1..M$ (index `m - 1`).
    pub fn fluid_weights(&self) -> &[f64] {
        &self.fluid_weights
    }

    /// Diagonal of V, index `n - 1`.
    pub fn v(&self) -> &[f64] {
        &self.v
    }

    /// Diagonal of C, index `n - 1`.
    pub fn c(&self) -> &[f64] {
        &self.c
    }
}

#[cfg(test)]
mod tests {

    #[test]
    fn the_fast_w_is_bit_identical_to_the_exact_one() {
        for n in 1..=200 {
            for m in 0..=200 {
                assert_eq!(
                    w_f64(n, m).to_bits(),
                    w(n, m).to_f64().to_bits(),
                    "W({n},{m})"
                );
            }
        }
        for (n, m) in [(4096, 4095), (4095, 0), (4096, 1), (3001, 2998)] {
            assert_eq!(
                w_f64(n, m).to_bits(),
                w(n, m).to_f64().to_bits(),
                "W({n},{m})"
            );
        }
    }

    use super::*;

    #[test]
    fn w_closed_form_of_the_paper() {
        // W(n,m) = (n/pi)(1-(-1)^(n+m))/(n^2-m^2), zero for n = m, in exact arithmetic.
        for n in 1..40usize {
            for m in 0..40usize {
                let expected = if n == m || (n + m) % 2 == 0 {
                    Exact::ZERO
                } else {
                    let (ni, mi) = (n as i128, m as i128);
                    Exact::new(2 * ni, ni * ni - mi * mi, -1).unwrap()
                };
                assert_eq!(w(n, m), expected, "W({n},{m})");
            }
        }
        assert_eq!(w(1, 0).to_f64(), std::f64::consts::FRAC_2_PI);
    }

    #[test]
    fn pieces_are_exact_and_parity_blocked() {
        assert_eq!(t_uniform_piece(1, 3), Exact::new(2, 3, -2).unwrap());
        assert_eq!(t_uniform_piece(2, 2), Exact::ZERO);
        // d_1 W(2,1) W(2,1) = (2/pi)(4/(3pi))^2 = 32/(9 pi^3): the N = 2 added mass of mode 2.
        assert_eq!(t_fluid_piece(1, 2, 2), Exact::new(32, 9, -3).unwrap());
        for m in 1..9 {
            for n in 1..9 {
                for k in 1..9 {
                    if (n + k) % 2 == 1 {
                        assert!(t_fluid_piece(m, n, k).is_zero());
                    }
                }
            }
        }
        assert_eq!(v(3), Exact::new(81, 4, 4).unwrap());
        assert_eq!(c(3), Exact::new(9, 4, 2).unwrap());
    }

    #[test]
    fn largest_exact_entries_fit_i64() {
        // The largest denominator is m (n^2 - m^2)(k^2 - m^2) at the smallest n, k and largest m.
        let piece = t_fluid_piece(MAX_FLUID_MODES, 1, 3);
        assert!(!piece.is_zero());
        assert!(piece.den() < i64::MAX as i128 && piece.num().abs() < i64::MAX as i128);
        assert!(v(MAX_SHEET_MODES).num() < i64::MAX as i128);
    }

    #[test]
    fn truncation_bounds() {
        assert_eq!(
            Truncation::new(0),
            Err(Error::SheetModes {
                n: 0,
                max: MAX_SHEET_MODES
            })
        );
        assert!(matches!(
            Truncation::with_fluid_modes(4, MAX_FLUID_MODES + 1),
            Err(Error::FluidModes { .. })
        ));
        assert_eq!(Truncation::new(1).unwrap().fluid_modes(), 0);
        assert_eq!(Truncation::new(8).unwrap().fluid_modes(), 7);
    }
}
