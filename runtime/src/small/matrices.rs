//! The modal matrices T, V, C of eq. TVC-matrices for any truncation, at run time.
//!
//! $$T = \tfrac14 I + \frac{G(L_y)}{\lambda},\qquad G_{nk} = \frac{L_y}{2} W(n,0)W(k,0) + \sum_{m=1}^{M} \frac{2}{\pi m}\tanh\frac{\pi m L_y}{2}\, W(n,m)W(k,m),$$
//! $V = \mathrm{diag}(\pi^4 n^4/4)$, $C = \mathrm{diag}(\pi^2 n^2/4)$. The coefficients come
//! from `fluttering-derive` (the same exact values the build-time constants hold). $G$ does not
//! depend on $\lambda$, so a sweep in $\lambda$ builds it once per $L_y$.
//!
//! ```
//! use fluttering_runtime::{small::matrices::ModalMatrices, Chamber, Truncation};
//! let m = ModalMatrices::new(Truncation::new(2)?, Chamber::new(100.0, 2.0)?);
//! // N = 2: T_11 = 1/4 + 2 L_y/(pi^2 lambda), the added mass of growth-rate-2nd-app.
//! let t11 = 0.25 + 2.0 * 2.0 / (std::f64::consts::PI.powi(2) * 100.0);
//! assert!((m.t()[(0, 0)] - t11).abs() < 1e-15);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::{Chamber, Truncation};
use fluttering_derive::Coefficients;
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// Parity of a sheet mode $n$: T couples only modes of equal parity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Parity {
    /// $n = 1, 3, 5, \dots$ (symmetric about $x = 1/2$).
    Odd,
    /// $n = 2, 4, 6, \dots$ (antisymmetric about $x = 1/2$).
    Even,
}

impl Parity {
    /// The parity of mode `n`.
    pub fn of(n: usize) -> Parity {
        if n % 2 == 1 {
            Parity::Odd
        } else {
            Parity::Even
        }
    }

    /// Zero-based indices `n - 1` of the modes of this parity among `1..=n_modes`.
    pub fn indices(self, n_modes: usize) -> impl Iterator<Item = usize> {
        let first = match self {
            Parity::Odd => 0,
            Parity::Even => 1,
        };
        (first..n_modes).step_by(2)
    }
}

/// Weight of the rank-one fluid piece of mode `m` in $G(L_y)$: $L_y/2$ for $m = 0$ and
/// $d_m \tanh(\pi m L_y/2)$ for $m \ge 1$.
pub fn fluid_piece_weight(coefficients: &Coefficients, m: usize, ly: f64) -> f64 {
    if m == 0 {
        fluttering_derive::uniform_flow_weight().to_f64() * ly
    } else {
        coefficients.fluid_weights()[m - 1] * (PI * m as f64 * ly / 2.0).tanh()
    }
}

/// The lambda-independent added mass $G(L_y)$ of one truncation, so $T = \frac14 I + G/\lambda$.
#[derive(Clone, Debug)]
pub struct AddedMass {
    coefficients: Coefficients,
    ly: f64,
    g: DMatrix<f64>,
}

impl AddedMass {
    /// Assemble $G(L_y)$ from the rank-one pieces, one parity block per fluid mode:
    /// O(N^2 M / 4) work. `ly` must be finite and > 0.
    pub fn new(coefficients: Coefficients, ly: f64) -> Result<AddedMass, crate::Error> {
        Ok(AddedMass::assemble(
            coefficients,
            crate::params::positive("L_y", ly)?,
        ))
    }

    fn assemble(coefficients: Coefficients, ly: f64) -> AddedMass {
        let t = coefficients.truncation();
        let (n, m_max) = (t.sheet_modes(), t.fluid_modes());
        // G = W diag(weight) W^T with W(n, m) the modal weights, by matrix products (faer's, at
        // BLAS speed) instead of M + 1 rank-one updates. W(n, m) = 0 exactly for n + m even, so
        // G is block-diagonal by the parity of n: one product per block over the fluid modes of
        // the other parity (a quarter of the full product's work), the odd-even entries exact
        // zeros.
        let weights: Vec<f64> = (0..=m_max)
            .map(|m| fluid_piece_weight(&coefficients, m, ly))
            .collect();
        let mut g = DMatrix::zeros(n, n);
        for first in [1usize, 2] {
            let rows: Vec<usize> = (first..=n).step_by(2).collect();
            let cols: Vec<usize> = (0..=m_max).filter(|m| (first + m) % 2 == 1).collect();
            if rows.is_empty() || cols.is_empty() {
                continue;
            }
            let w = faer::Mat::<f64>::from_fn(rows.len(), cols.len(), |i, j| {
                coefficients.w(rows[i], cols[j])
            });
            let wc = faer::Mat::<f64>::from_fn(rows.len(), cols.len(), |i, j| {
                w[(i, j)] * weights[cols[j]]
            });
            let product = crate::linalg::faer_call(|| &wc * w.transpose());
            for (a, &r) in rows.iter().enumerate() {
                for (b, &c) in rows.iter().enumerate() {
                    g[(r - 1, c - 1)] = product[(a, b)];
                }
            }
        }
        // Exactly symmetric: the lower triangle is the upper one.
        g.fill_lower_triangle_with_upper_triangle();
        AddedMass {
            coefficients,
            ly,
            g,
        }
    }

    /// $G(L_y)$.
    pub fn g(&self) -> &DMatrix<f64> {
        &self.g
    }

    /// $L_y$ it was built for.
    pub fn ly(&self) -> f64 {
        self.ly
    }

    /// The coefficient tables it was built from.
    pub fn coefficients(&self) -> &Coefficients {
        &self.coefficients
    }

    /// $T(\lambda) = \frac14 I + G/\lambda$ (eq. TVC-matrices-1).
    pub fn mass_matrix(&self, lambda: f64) -> DMatrix<f64> {
        let sheet = fluttering_derive::sheet_mass().to_f64();
        let mut t = &self.g / lambda;
        for i in 0..t.nrows() {
            t[(i, i)] += sheet;
        }
        t
    }
}

/// T, V and C for one truncation and chamber.
#[derive(Clone, Debug)]
pub struct ModalMatrices {
    truncation: Truncation,
    chamber: Chamber,
    t: DMatrix<f64>,
    v: DVector<f64>,
    c: DVector<f64>,
}

impl ModalMatrices {
    /// Build T, V, C (eq. TVC-matrices).
    pub fn new(truncation: Truncation, chamber: Chamber) -> ModalMatrices {
        let added = AddedMass::assemble(Coefficients::new(truncation), chamber.ly());
        ModalMatrices::from_added_mass(&added, chamber)
    }

    /// Build T, V, C reusing an added mass already assembled for `chamber.ly()`.
    pub fn from_added_mass(added: &AddedMass, chamber: Chamber) -> ModalMatrices {
        let coefficients = added.coefficients();
        ModalMatrices {
            truncation: coefficients.truncation(),
            chamber,
            t: added.mass_matrix(chamber.lambda()),
            v: DVector::from_column_slice(coefficients.v()),
            c: DVector::from_column_slice(coefficients.c()),
        }
    }

    /// The same chamber with `extra` added to T (an inertia of the extensions, e.g. a
    /// channel's [`crate::small::channel::Channel::matrices`]); `extra` must be symmetric
    /// positive semi-definite and N x N.
    pub fn with_added_mass(&self, extra: &DMatrix<f64>) -> ModalMatrices {
        ModalMatrices {
            t: &self.t + extra,
            ..self.clone()
        }
    }

    /// The truncation.
    pub fn truncation(&self) -> Truncation {
        self.truncation
    }

    /// The chamber parameters.
    pub fn chamber(&self) -> Chamber {
        self.chamber
    }

    /// The mass matrix T (symmetric positive definite).
    pub fn t(&self) -> &DMatrix<f64> {
        &self.t
    }

    /// Diagonal of the stiffness V.
    pub fn v(&self) -> &DVector<f64> {
        &self.v
    }

    /// Diagonal of the constraint matrix C.
    pub fn c(&self) -> &DVector<f64> {
        &self.c
    }
}

/// The modal Lagrangian of eq. lag11 for arbitrary fluid coefficients $a_0$, $a_m$, $c_m$
/// ($m = 1..M$, index `m - 1`):
/// $$\mathcal L = \sum_n \tfrac14[\dot A_n^2 + \pi^2n^2(F_x - \pi^2n^2)A_n^2] - F_x\Delta
///   + \frac{L_y}{\lambda}a_0\sum_n W(n,0)\dot A_n
///   + \sum_{n,m}\frac2\lambda W(n,m)\sinh\frac{\pi mL_y}{2}(a_m - c_m)\dot A_n
///   - \frac{L_y}{2\lambda}a_0^2 - \sum_m\frac{\pi m}{2\lambda}\sinh(\pi mL_y)(a_m^2 + c_m^2).$$
#[allow(clippy::too_many_arguments)]
pub fn modal_lagrangian(
    coefficients: &Coefficients,
    chamber: Chamber,
    delta: f64,
    fx: f64,
    a: &[f64],
    adot: &[f64],
    a0: f64,
    am: &[f64],
    cm: &[f64],
) -> f64 {
    let (lambda, ly) = (chamber.lambda(), chamber.ly());
    let n = coefficients.truncation().sheet_modes();
    let mut l = -fx * delta;
    for i in 0..n {
        let k2 = PI * PI * ((i + 1) * (i + 1)) as f64;
        l += 0.25 * (adot[i] * adot[i] + k2 * (fx - k2) * a[i] * a[i]);
        l += ly / lambda * a0 * coefficients.w(i + 1, 0) * adot[i];
    }
    l -= ly / (2.0 * lambda) * a0 * a0;
    for (j, (&am, &cm)) in am.iter().zip(cm).enumerate() {
        let m = j + 1;
        let k = PI * m as f64;
        let proj: f64 = (0..n).map(|i| coefficients.w(i + 1, m) * adot[i]).sum();
        l += 2.0 / lambda * proj * (k * ly / 2.0).sinh() * (am - cm);
        l -= k / (2.0 * lambda) * (k * ly).sinh() * (am * am + cm * cm);
    }
    crate::closed_form::claimed(crate::closed_form::ids::LAG11, l)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// T_nk summed term by term exactly as printed in eq. TVC-matrices-1, from the exact pieces.
    fn t_as_printed(tr: Truncation, lambda: f64, ly: f64) -> DMatrix<f64> {
        let n = tr.sheet_modes();
        DMatrix::from_fn(n, n, |i, k| {
            let (a, b) = (i + 1, k + 1);
            let mut t = if a == b { 0.25 } else { 0.0 };
            t += ly / lambda * fluttering_derive::t_uniform_piece(a, b).to_f64();
            for m in 1..=tr.fluid_modes() {
                t += (PI * m as f64 * ly / 2.0).tanh() / lambda
                    * fluttering_derive::t_fluid_piece(m, a, b).to_f64();
            }
            t
        })
    }

    #[test]
    fn rank_one_assembly_equals_the_printed_sum() {
        for (n, m, lambda, ly) in [
            (2, 1, 0.1, 2.0),
            (8, 7, 1e-3, 0.5),
            (33, 32, 10.0, 5.0),
            (5, 40, 1.0, 1.0),
        ] {
            let tr = Truncation::with_fluid_modes(n, m).unwrap();
            let t = ModalMatrices::new(tr, Chamber::new(lambda, ly).unwrap())
                .t()
                .clone();
            let reference = t_as_printed(tr, lambda, ly);
            let scale = reference.amax();
            assert!((&t - &reference).amax() <= 1e-14 * scale, "N={n} M={m}");
            assert_eq!(t, t.transpose());
        }
    }

    #[test]
    fn n2_closed_forms() {
        // N = 2: T = diag(1/4 + 2 L_y/(pi^2 lambda), 1/4 + 32 tanh(pi L_y/2)/(9 pi^3 lambda)),
        // the added masses of growth-rate-2nd-app and omega-1st-mode-N2 (times 4).
        let (lambda, ly) = (0.3, 1.7);
        let m = ModalMatrices::new(
            Truncation::new(2).unwrap(),
            Chamber::new(lambda, ly).unwrap(),
        );
        let t = m.t();
        let t11 = 0.25 * (1.0 + 8.0 * ly / (PI * PI * lambda));
        let t22 = 0.25 * (1.0 + 128.0 * (PI * ly / 2.0).tanh() / (9.0 * PI.powi(3) * lambda));
        assert!((t[(0, 0)] - t11).abs() < 1e-15 * t11);
        assert!((t[(1, 1)] - t22).abs() < 1e-15 * t22);
        assert_eq!(t[(0, 1)], 0.0);
    }
}
