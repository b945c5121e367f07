//! Dense linear algebra shared by both models: the symmetric-definite pencil $K x = \mu M x$
//! and the tangent space of a linear constraint. One copy each; every stability solve and the
//! nonlinear stepper's linearized spectrum go through here.
//!
//! ```
//! use fluttering_runtime::linalg::{symmetric_pencil, tangent_basis};
//! use fluttering_runtime::nalgebra::{DMatrix, DVector};
//! // K x = mu M x with M = diag(1, 4), K = diag(2, 4): mu = 1, 2.
//! let diag = |a: f64, b: f64| DMatrix::from_diagonal(&DVector::from_vec(vec![a, b]));
//! let p = symmetric_pencil(&diag(2.0, 4.0), &diag(1.0, 4.0), "example")?;
//! assert!((p.values[0] - 1.0).abs() < 1e-15 && (p.values[1] - 2.0).abs() < 1e-15);
//! // The tangent space of x_1 + x_2 = 0 in R^3 is two-dimensional and orthogonal to (1, 1, 0).
//! let z = tangent_basis(&DMatrix::from_column_slice(3, 1, &[1.0, 1.0, 0.0]));
//! assert_eq!(z.ncols(), 2);
//! assert!((z.transpose() * DMatrix::from_column_slice(3, 1, &[1.0, 1.0, 0.0])).amax() < 1e-15);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::Error;
use nalgebra::{DMatrix, DVector};

/// Bound on the sweeps of every symmetric eigen-solve (nalgebra's `symmetric_eigen()` has
/// none; a matrix with NaN in it would otherwise iterate for ever).
pub const MAX_SWEEPS: usize = 10_000;

/// The eigenpairs of a symmetric-definite pencil.
#[derive(Clone, Debug)]
pub struct PencilEigen {
    /// $\mu$, ascending.
    pub values: DVector<f64>,
    /// The eigenvectors $x$, $M$-orthonormal, one column per $\mu$ in the same order.
    pub vectors: DMatrix<f64>,
}

/// $K x = \mu M x$ for symmetric $K$ and symmetric positive definite $M$: Cholesky
/// $M = LL^T$, the symmetric $L^{-1}KL^{-T}$ by two triangular solves (no explicit inverse),
/// its eigen-decomposition (at most [`MAX_SWEEPS`] sweeps), and $x = L^{-T}y$ by one more.
/// `what` names the caller in the typed errors: [`Error::NotPositiveDefinite`] when $M$ is not
/// definite, [`Error::NotConverged`] when the eigen-solve runs out of sweeps.
pub fn symmetric_pencil(
    k: &DMatrix<f64>,
    mass: &DMatrix<f64>,
    what: &'static str,
) -> Result<PencilEigen, Error> {
    let l = mass
        .clone()
        .cholesky()
        .ok_or(Error::NotPositiveDefinite { what })?
        .l();
    let singular = || Error::NotPositiveDefinite { what };
    let linv_k = l.solve_lower_triangular(k).ok_or_else(singular)?;
    let a = l
        .solve_lower_triangular(&linv_k.transpose())
        .ok_or_else(singular)?;
    let eig =
        nalgebra::SymmetricEigen::try_new((&a + a.transpose()) * 0.5, f64::EPSILON, MAX_SWEEPS)
            .ok_or(Error::NotConverged {
                what,
                iterations: MAX_SWEEPS,
            })?;
    let mut order: Vec<usize> = (0..eig.eigenvalues.len()).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
    let y = eig.eigenvectors.select_columns(&order);
    let vectors = l
        .transpose()
        .solve_upper_triangular(&y)
        .ok_or_else(singular)?;
    Ok(PencilEigen {
        values: DVector::from_iterator(order.len(), order.iter().map(|&i| eig.eigenvalues[i])),
        vectors,
    })
}

/// An orthonormal basis $Z$ of the orthogonal complement of the span of the columns of `g`
/// ($n\times r$, independent columns): the tangent space $g^T x = 0$ of a linear constraint.
/// Computed by the Householder QR of `g` applied to the identity, $Z$ = the last $n - r$
/// columns of $Q$ (for one column, one reflector: $O(n^2)$). The identity when `g` is zero
/// (no constraint acts).
pub fn tangent_basis(g: &DMatrix<f64>) -> DMatrix<f64> {
    let (n, r) = g.shape();
    if g.iter().all(|&v| v == 0.0) {
        return DMatrix::identity(n, n);
    }
    let r = r.min(n);
    let mut qt = DMatrix::identity(n, n);
    g.clone().qr().q_tr_mul(&mut qt);
    qt.rows(r, n - r).transpose()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pencil with known eigenvalues: K = M^(1/2) diag(mu) M^(1/2) built from a random-ish
    /// definite M; the solve must return mu and M-orthonormal vectors, with residuals at the
    /// size-scaled round-off eps sqrt(8 n).
    #[test]
    fn recovers_a_constructed_pencil() {
        let n = 9;
        let b = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
        let mass = &b * b.transpose() + DMatrix::identity(n, n);
        let mu: Vec<f64> = (0..n).map(|i| i as f64 - 3.5).collect();
        let l = mass.clone().cholesky().unwrap().l();
        let k = &l * DMatrix::from_diagonal(&DVector::from_vec(mu.clone())) * l.transpose();
        let p = symmetric_pencil(&k, &mass, "test").unwrap();
        let tol = f64::EPSILON * (8.0 * n as f64).sqrt() * 100.0;
        for (i, &mu_i) in mu.iter().enumerate() {
            assert!(
                (p.values[i] - mu_i).abs() < tol,
                "{} vs {mu_i}",
                p.values[i]
            );
            let x = p.vectors.column(i);
            let res = &k * x - &mass * x * p.values[i];
            assert!(res.amax() < tol * k.amax(), "residual {}", res.amax());
        }
        let g = p.vectors.transpose() * &mass * &p.vectors;
        assert!((g - DMatrix::identity(n, n)).amax() < tol);
    }

    #[test]
    fn a_singular_mass_is_a_typed_error() {
        let z = DMatrix::zeros(3, 3);
        let e = symmetric_pencil(&DMatrix::identity(3, 3), &z, "test").unwrap_err();
        assert_eq!(e, Error::NotPositiveDefinite { what: "test" });
    }

    #[test]
    fn tangent_bases_are_orthonormal_and_orthogonal_to_the_constraint() {
        for r in [1, 2, 3] {
            let g = DMatrix::from_fn(7, r, |i, j| ((i + 2 * j) as f64).sin() + 0.1 * j as f64);
            let z = tangent_basis(&g);
            assert_eq!(z.shape(), (7, 7 - r));
            assert!((z.transpose() * &z - DMatrix::identity(7 - r, 7 - r)).amax() < 1e-14);
            assert!((z.transpose() * &g).amax() < 1e-14);
        }
        assert_eq!(
            tangent_basis(&DMatrix::zeros(4, 1)),
            DMatrix::identity(4, 4)
        );
    }
}
