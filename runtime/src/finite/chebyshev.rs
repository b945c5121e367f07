//! Chebyshev–Lobatto collocation on $[0, 1]$: nodes, differentiation and integration matrices,
//! Clenshaw–Curtis weights, and barycentric interpolation.
//!
//! Written here (about 100 lines) because the crates that offer Chebyshev tools work on
//! coefficients or `[-1, 1]` only, and the Newton solver needs the dense matrices themselves.
//!
//! ```
//! use fluttering_runtime::finite::chebyshev::Grid;
//! use nalgebra::DVector;
//! let g = Grid::new(32);
//! let f = DVector::from_iterator(g.len(), g.s.iter().map(|s| s.exp()));
//! let integral: f64 = g.w.iter().zip(f.iter()).map(|(w, f)| w * f).sum();
//! assert!((integral - (1f64.exp() - 1.0)).abs() < 1e-14);
//! ```

use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// A Chebyshev–Lobatto grid of `n + 1` points on $[0, 1]$, ordered from $s = 0$ to $s = 1$.
#[derive(Clone, Debug)]
pub struct Grid {
    /// Nodes $s_j = (1 - \cos(\pi j/n))/2$.
    pub s: Vec<f64>,
    /// First-derivative matrix.
    pub d1: DMatrix<f64>,
    /// Second-derivative matrix.
    pub d2: DMatrix<f64>,
    /// Indefinite integral from 0: $(I f)_i = \int_0^{s_i} f$.
    pub int: DMatrix<f64>,
    /// Clenshaw–Curtis weights: $\sum_j w_j f_j = \int_0^1 f$.
    pub w: Vec<f64>,
}

/// The grids built so far in this process, by degree ([`Grid::new`]).
static GRIDS: crate::memo::Memo<usize, std::sync::Arc<Grid>> = crate::memo::Memo::new();

impl Grid {
    /// The grid of degree `n` (>= 2).
    ///
    /// Built once per degree and process ([`crate::memo::Memo`]), then cloned: its
    /// integration matrix costs O(n^3) (1.7 ms at degree 96, 35 ms at 256), while every
    /// finite-Delta stability problem, nonlinear model and elastica builds one (a clone of the
    /// degree-96 grid copies 0.2 MB).
    pub fn new(n: usize) -> Grid {
        let n = n.max(2);
        GRIDS
            .get(n, || std::sync::Arc::new(Grid::build(n)))
            .as_ref()
            .clone()
    }

    /// [`Grid::new`] without the cache.
    fn build(n: usize) -> Grid {
        let s: Vec<f64> = (0..=n)
            .map(|j| 0.5 * (1.0 - (PI * j as f64 / n as f64).cos()))
            .collect();
        // Differentiation on [-1, 1] at t_j = -cos(pi j/n) (Trefethen's cheb, reordered), then
        // scaled by dt/ds = 2.
        let t: Vec<f64> = s.iter().map(|x| 2.0 * x - 1.0).collect();
        let c = |j: usize| if j == 0 || j == n { 2.0 } else { 1.0 };
        let mut d = DMatrix::zeros(n + 1, n + 1);
        for i in 0..=n {
            for j in 0..=n {
                if i != j {
                    let sign = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
                    d[(i, j)] = c(i) / c(j) * sign / (t[i] - t[j]);
                }
            }
            let row: f64 = (0..=n).filter(|&j| j != i).map(|j| d[(i, j)]).sum();
            d[(i, i)] = -row; // negative-sum trick: rows of D annihilate constants exactly
        }
        let d1 = d * 2.0;
        let d2 = &d1 * &d1;
        // Integration: values -> Chebyshev coefficients -> antiderivative vanishing at s = 0.
        let to_coeffs = DMatrix::from_fn(n + 1, n + 1, |k, j| {
            let wj = if j == 0 || j == n { 0.5 } else { 1.0 };
            let wk = if k == 0 || k == n { 0.5 } else { 1.0 };
            // T_k(t_j) with t_j = -cos(pi j/n): T_k(-x) = (-1)^k T_k(x).
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            2.0 * wk * wj * sign * (PI * (j * k) as f64 / n as f64).cos() / n as f64
        });
        let mut int = DMatrix::zeros(n + 1, n + 1);
        for col in 0..=n {
            let a: Vec<f64> = (0..=n).map(|k| to_coeffs[(k, col)]).collect();
            // Antiderivative coefficients on [-1, 1]: b_k = (a_{k-1} - a_{k+1})/(2k), k >= 1.
            let mut b = vec![0.0; n + 2];
            for k in 1..=n + 1 {
                let am1 = if k == 1 { 2.0 * a[0] } else { a[k - 1] };
                let ap1 = if k < n { a[k + 1] } else { 0.0 };
                b[k] = (am1 - ap1) / (2.0 * k as f64);
            }
            let eval = |tt: f64| -> f64 {
                let (mut tkm1, mut tk) = (1.0, tt);
                let mut v = 0.0;
                for (k, bk) in b.iter().enumerate().skip(1) {
                    if k > 1 {
                        let next = 2.0 * tt * tk - tkm1;
                        tkm1 = tk;
                        tk = next;
                    }
                    v += bk * tk;
                }
                v
            };
            let at0 = eval(-1.0);
            for i in 0..=n {
                // ds = dt/2.
                int[(i, col)] = 0.5 * (eval(t[i]) - at0);
            }
        }
        let w: Vec<f64> = (0..=n).map(|j| int[(n, j)]).collect();
        Grid { s, d1, d2, int, w }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.s.len()
    }

    /// Whether the grid is empty (never).
    pub fn is_empty(&self) -> bool {
        self.s.is_empty()
    }

    /// The interpolant of nodal `values` at `x` (barycentric formula, weights $(-1)^j$ halved at
    /// the ends).
    pub fn interpolate(&self, values: &DVector<f64>, x: f64) -> f64 {
        self.cardinal(x).dot(values)
    }

    /// The matrix taking nodal values to the interpolant's values at `xs`.
    pub fn interpolation_matrix(&self, xs: &[f64]) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(xs.len(), self.len());
        for (i, &x) in xs.iter().enumerate() {
            m.set_row(i, &self.cardinal(x).transpose());
        }
        m
    }

    /// The cardinal functions $\ell_j(x)$ at `x`: $w_j/(x - s_j)$ normalized to sum 1.
    fn cardinal(&self, x: f64) -> DVector<f64> {
        let n = self.len() - 1;
        let mut l = DVector::zeros(n + 1);
        for j in 0..=n {
            let diff = x - self.s[j];
            if diff == 0.0 {
                l.fill(0.0);
                l[j] = 1.0;
                return l;
            }
            let mut wj = if j % 2 == 0 { 1.0 } else { -1.0 };
            if j == 0 || j == n {
                wj *= 0.5;
            }
            l[j] = wj / diff;
        }
        let den = l.sum();
        l / den
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cached_grid_is_the_grid() {
        // Twice from the cache (and from threads at once) the same bits as a fresh build.
        let fresh = Grid::build(37);
        let (a, b) = std::thread::scope(|s| {
            let a = s.spawn(|| Grid::new(37));
            let b = s.spawn(|| Grid::new(37));
            (a.join().unwrap(), b.join().unwrap())
        });
        for g in [&a, &b, &Grid::new(37)] {
            assert_eq!(g.s, fresh.s);
            assert_eq!(g.w, fresh.w);
            assert_eq!(g.int, fresh.int);
            assert_eq!(g.d2, fresh.d2);
        }
        assert_eq!(Grid::new(38).len(), 39);
    }

    #[test]
    fn differentiates_integrates_and_interpolates() {
        let g = Grid::new(40);
        let f = DVector::from_iterator(41, g.s.iter().map(|s| (3.0 * s).sin()));
        let d = &g.d1 * &f;
        let dd = &g.d2 * &f;
        let i = &g.int * &f;
        for (k, s) in g.s.iter().enumerate() {
            assert!((d[k] - 3.0 * (3.0 * s).cos()).abs() < 1e-11);
            assert!((dd[k] + 9.0 * (3.0 * s).sin()).abs() < 1e-8);
            assert!((i[k] - (1.0 - (3.0 * s).cos()) / 3.0).abs() < 1e-14);
        }
        let q: f64 = g.w.iter().zip(f.iter()).map(|(w, f)| w * f).sum();
        assert!((q - (1.0 - 3f64.cos()) / 3.0).abs() < 1e-15);
        assert!((g.interpolate(&f, 0.3141) - (3.0 * 0.3141f64).sin()).abs() < 1e-14);
    }
}
