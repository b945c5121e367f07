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

/// Run faer's dense kernels (products, eigen-solves) on one thread (`true`) or on rayon's
/// pool (`false`, faer's default). One thread is what a fair benchmark against one-thread
/// LAPACK needs, and what a caller that parallelizes over independent solves itself wants.
pub fn single_threaded(on: bool) {
    faer::set_global_parallelism(if on {
        faer::Par::Seq
    } else {
        faer::Par::rayon(0)
    });
}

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
/// its eigen-decomposition, and $x = L^{-T}y$ by one more. The dense steps are faer's (its
/// Cholesky, triangular solves and self-adjoint eigen-solver run at LAPACK's speed in pure Rust;
/// the eigen-solve is [`symmetric_eigen`], not faer's default). `what` names the caller in the
/// typed errors: [`Error::NotPositiveDefinite`] when $M$ is not definite,
/// [`Error::NotConverged`] when the eigen-solve fails. Its eigenvalues carry the absolute error
/// $\epsilon\max|\mu|$: for graded diagonal stiffnesses use [`graded_pencil`].
pub fn symmetric_pencil(
    k: &DMatrix<f64>,
    mass: &DMatrix<f64>,
    what: &'static str,
) -> Result<PencilEigen, Error> {
    faer_call(|| symmetric_pencil_by_faer(k, mass, what))
}

fn symmetric_pencil_by_faer(
    k: &DMatrix<f64>,
    mass: &DMatrix<f64>,
    what: &'static str,
) -> Result<PencilEigen, Error> {
    use faer::linalg::triangular_solve::{
        solve_lower_triangular_in_place, solve_upper_triangular_in_place,
    };
    use faer::{Mat, Par, Side};
    let n = k.nrows();
    if mass.iter().chain(k.iter()).any(|v| !v.is_finite()) {
        return Err(Error::NotPositiveDefinite { what });
    }
    let to_faer = |m: &DMatrix<f64>| Mat::<f64>::from_fn(n, n, |i, j| m[(i, j)]);
    let llt = to_faer(mass)
        .llt(Side::Lower)
        .map_err(|_| Error::NotPositiveDefinite { what })?;
    let l = llt.L();
    // A = L^-1 K L^-T: solve L Y = K, then L A = Y^T.
    let mut y = to_faer(k);
    solve_lower_triangular_in_place(l, y.as_mut(), Par::Seq);
    let mut a = y.transpose().to_owned();
    solve_lower_triangular_in_place(l, a.as_mut(), Par::Seq);
    let a = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let (s, mut x) = symmetric_eigen(a.as_ref()).map_err(|_| Error::NotConverged {
        what,
        iterations: MAX_SWEEPS,
    })?;
    // x = L^-T y, eigenvalues already ascending.
    solve_upper_triangular_in_place(l.transpose(), x.as_mut(), Par::Seq);
    let values = DVector::from_vec(s);
    if values.iter().any(|v| !v.is_finite()) {
        return Err(Error::NotConverged {
            what,
            iterations: MAX_SWEEPS,
        });
    }
    Ok(PencilEigen {
        values,
        vectors: DMatrix::from_fn(n, n, |i, j| x[(i, j)]),
    })
}

/// The eigen-decomposition of the symmetric `a` (lower triangle read): eigenvalues ascending,
/// orthonormal eigenvectors. faer's tridiagonalization, then its implicit QR algorithm on the
/// tridiagonal matrix at every size. Not faer's default divide-and-conquer (taken from 128
/// rows): on this project's graded pencils it returns eigenpairs with a relative residual
/// $\|Cy - \mu y\|/\|C\|$ of 3e-3 at 512 rows (1e-14 with QR; nalgebra's QR gives the same
/// 1e-14 at 4.4x the time of faer's divide-and-conquer, faer's QR 2x), a backward error far
/// above round-off that no eigenvalue test of a well-separated spectrum shows. The
/// residual bound [`relative_error_bounds`] is what caught it.
pub fn symmetric_eigen(
    a: faer::MatRef<'_, f64>,
) -> Result<(Vec<f64>, faer::Mat<f64>), faer::linalg::evd::EvdError> {
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::evd::{self, ComputeEigenvectors, SelfAdjointEvdParams};
    let n = a.nrows();
    let par = faer::get_global_parallelism();
    let mut params: SelfAdjointEvdParams = faer::Auto::<f64>::auto();
    params.recursion_threshold = usize::MAX;
    let mut s = faer::diag::Diag::<f64>::zeros(n);
    let mut u = faer::Mat::<f64>::zeros(n, n);
    let mut mem = MemBuffer::new(evd::self_adjoint_evd_scratch::<f64>(
        n,
        ComputeEigenvectors::Yes,
        par,
        params.into(),
    ));
    evd::self_adjoint_evd(
        a,
        s.as_mut(),
        Some(u.as_mut()),
        par,
        MemStack::new(&mut mem),
        params.into(),
    )?;
    Ok(((0..n).map(|i| s[i]).collect(), u))
}

/// $\mathrm{diag}(k)\,x = \mu M x$ for a diagonal stiffness $k$ of widely graded magnitude
/// (the sheet's $(n\pi)^4$ reaches $10^{15}$ at N = 2048) and symmetric positive definite $M$,
/// every eigenvalue to a relative accuracy that does not degrade with the grading.
///
/// The route of [`symmetric_pencil`] carries an absolute error of order $\epsilon\max|\mu|$
/// (times a modest factor of the size) into every eigenvalue: at N = 2048 $\epsilon\max|\mu|$
/// alone is 1.5, and the unstable $\mu \approx -16.5$ of the second mode came out positive. Here the pencil is first scaled by its own
/// stiffness, $S = \mathrm{diag}(|k|^{-1/2})$, $J = SKS = \mathrm{diag}(\pm1)$,
/// $M' = SMS = LL^T$ (Cholesky of a matrix whose diagonal scaling is well conditioned: accurate
/// row by row), and the inverse problem $L^TJL\,z = \nu z$, $\nu = 1/\mu$, is solved: a symmetric
/// matrix whose absolute error $\epsilon\max|\nu|$ is small against the large $|\nu|$, i.e. the
/// small $|\mu|$, the modes that matter. The large $|\mu|$ are taken from the direct route,
/// whose absolute error is small against them: each mode from the route with the smaller error
/// bound, the direct route's for $|\mu| \ge (\min|\mu|\max|\mu|)^{1/2}$ and the inverse route's
/// for as many of the smallest $|\mu|$ as remain (by set: at the crossover both routes are
/// accurate to about $\epsilon(\max|\mu|/\min|\mu|)^{1/2}$ relative). Every returned $\mu$ is
/// the Rayleigh quotient of its vector, and [`relative_error_bounds`] certifies each.
///
/// Falls back to [`symmetric_pencil`] alone when some $k_i = 0$ ($\mu = 0$ is then an exact
/// eigenvalue and $J$ does not exist). Written here because no crate offers a
/// relative-accuracy solver for graded pencils (a one-sided Jacobi method would, at several
/// times the cost).
pub fn graded_pencil(
    k: &[f64],
    mass: &DMatrix<f64>,
    what: &'static str,
) -> Result<PencilEigen, Error> {
    let n = k.len();
    let kd = DMatrix::from_diagonal(&DVector::from_column_slice(k));
    let direct = symmetric_pencil(&kd, mass, what)?;
    if n == 0 || k.contains(&0.0) {
        return Ok(direct);
    }
    let s: Vec<f64> = k.iter().map(|v| 1.0 / v.abs().sqrt()).collect();
    let inverse = faer_call(|| -> Result<(Vec<f64>, DMatrix<f64>), Error> {
        use faer::linalg::triangular_solve::solve_upper_triangular_in_place;
        use faer::{Mat, Par, Side};
        let scaled = Mat::<f64>::from_fn(n, n, |i, j| s[i] * mass[(i, j)] * s[j]);
        let llt = scaled
            .llt(Side::Lower)
            .map_err(|_| Error::NotPositiveDefinite { what })?;
        let l = llt.L();
        // M = L^T J L, symmetrized.
        let jl = Mat::<f64>::from_fn(n, n, |i, j| k[i].signum() * l[(i, j)]);
        let m = l.transpose() * &jl;
        let m = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]));
        let (nu, mut y) = symmetric_eigen(m.as_ref()).map_err(|_| Error::NotConverged {
            what,
            iterations: MAX_SWEEPS,
        })?;
        // y = L^-T z, x = S y.
        solve_upper_triangular_in_place(l.transpose(), y.as_mut(), Par::Seq);
        Ok((nu, DMatrix::from_fn(n, n, |i, j| s[i] * y[(i, j)])))
    })?;
    let (nu, xs) = inverse;
    // Ascending mu = 1/nu: the negative nu (ascending mu among them), then the positive ones
    // in descending nu.
    let mut order: Vec<usize> = (0..n)
        .filter(|&j| nu[j] != 0.0 && nu[j].is_finite())
        .collect();
    if order.len() != n {
        return Ok(direct);
    }
    // Each mode from the route with the smaller error bound, chosen by set, not by position:
    // the direct route's modes with |mu| >= cut, and as many of the inverse route's as remain,
    // smallest |mu| first. (A high mode whose tiny nu the inverse route gets with the wrong
    // sign, possible once max|mu|/min|mu| nears 1/eps, would sort among the negative mu and
    // shift every later index; by |mu| it is simply not taken.)
    order.sort_by(|&a, &b| (1.0 / nu[a]).abs().total_cmp(&(1.0 / nu[b]).abs()));
    let lo = (1.0 / nu[order[0]]).abs();
    let hi = direct.values.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let cut = (lo * hi).sqrt();
    let high: Vec<usize> = (0..n).filter(|&i| direct.values[i].abs() >= cut).collect();
    let mut vectors = DMatrix::zeros(n, n);
    for (c, &j) in order.iter().take(n - high.len()).enumerate() {
        vectors.set_column(c, &xs.column(j));
    }
    for (c, &i) in high.iter().enumerate() {
        vectors.set_column(n - high.len() + c, &direct.vectors.column(i));
    }
    // Rayleigh quotients and M-normalization; the quotient's error is quadratic in the
    // vector's.
    let mx = mul(mass, &vectors);
    let mut values = DVector::zeros(n);
    for j in 0..n {
        let x = vectors.column(j);
        let kxx: f64 = (0..n).map(|i| k[i] * x[i] * x[i]).sum();
        let mxx = x.dot(&mx.column(j));
        if !(mxx > 0.0 && kxx.is_finite()) {
            return Err(Error::NotConverged {
                what,
                iterations: MAX_SWEEPS,
            });
        }
        values[j] = kxx / mxx;
        vectors.column_mut(j).scale_mut(1.0 / mxx.sqrt());
    }
    // Keep the ascending order the contract promises (the quotients can reorder only
    // eigenvalues equal to working precision).
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    Ok(PencilEigen {
        values: DVector::from_iterator(n, idx.iter().map(|&j| values[j])),
        vectors: DMatrix::from_fn(n, n, |i, j| vectors[(i, idx[j])]),
    })
}

/// A posteriori relative error estimates of approximate eigenpairs $(\mu_j, x_j)$ of
/// $\mathrm{diag}(k)x = \mu Mx$ ($M$ symmetric positive definite), in the pencil's own norm.
/// With $\rho_j = \min_\theta\|kx_j - \theta Mx_j\|_{M^{-1}}/\|x_j\|_M$ (attained at the
/// Rayleigh quotient $\theta_j$), some eigenvalue lies within $\rho_j$ of $\theta_j$ (the
/// residual bound of $M^{-1/2}KM^{-1/2}$ in the variable $M^{1/2}x$), and, when the other
/// eigenvalues are at least $g_j$ away, within $\rho_j^2/g_j$ (Kato-Temple). $g_j$ is taken
/// from the computed neighbours, $\min_{i\ne j}|\theta_i - \theta_j| - \rho_i$: an estimate,
/// exact when every eigenvalue has a computed pair near it (which the inertia count of the
/// caller checks for the unstable ones). Returned: $(|\mu_j - \theta_j| + \min(\rho_j,
/// \rho_j^2/g_j))/|\mu_j|$. A low mode computed with the absolute error of the largest
/// eigenvalue (the failure [`graded_pencil`] exists for) shows a value of order one.
/// $\|r\|_{M^{-1}} = \|L^{-1}r\|$ by one Cholesky factorization and one triangular solve for
/// all columns; pass every computed pair for the gaps (a single pair gets the linear bound).
pub fn relative_error_bounds(
    k: &[f64],
    mass: &DMatrix<f64>,
    values: &[f64],
    x: &DMatrix<f64>,
    what: &'static str,
) -> Result<Vec<f64>, Error> {
    let kx = DMatrix::from_fn(k.len(), x.ncols(), |i, j| k[i] * x[(i, j)]);
    pencil_error_bounds(&kx, mass, values, x, what)
}

/// [`relative_error_bounds`] for any symmetric stiffness, given as the product `kx` $= KX$.
pub fn pencil_error_bounds(
    kx: &DMatrix<f64>,
    mass: &DMatrix<f64>,
    values: &[f64],
    x: &DMatrix<f64>,
    what: &'static str,
) -> Result<Vec<f64>, Error> {
    let n = x.nrows();
    let m = x.ncols();
    if n == 0 || m == 0 {
        return Ok(Vec::new());
    }
    let mx = mul(mass, x);
    let xmx: Vec<f64> = (0..m).map(|j| x.column(j).dot(&mx.column(j))).collect();
    let theta: Vec<f64> = (0..m)
        .map(|j| x.column(j).dot(&kx.column(j)) / xmx[j])
        .collect();
    let mut r = faer::Mat::<f64>::from_fn(n, m, |i, j| kx[(i, j)] - theta[j] * mx[(i, j)]);
    faer_call(|| -> Result<(), Error> {
        use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
        let f = faer::Mat::<f64>::from_fn(n, n, |i, j| mass[(i, j)]);
        let llt = f
            .llt(faer::Side::Lower)
            .map_err(|_| Error::NotPositiveDefinite { what })?;
        solve_lower_triangular_in_place(llt.L(), r.as_mut(), faer::Par::Seq);
        Ok(())
    })?;
    let rho: Vec<f64> = (0..m)
        .map(|j| (0..n).map(|i| r[(i, j)] * r[(i, j)]).sum::<f64>().sqrt() / xmx[j].sqrt())
        .collect();
    // The gaps from the neighbours in ascending order (the values are sorted by the callers;
    // sorting here keeps the cost O(m log m) for any order).
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| theta[a].total_cmp(&theta[b]));
    let mut gap = vec![f64::INFINITY; m];
    for w in 0..m {
        let j = order[w];
        for v in [w.wrapping_sub(1), w + 1] {
            if let Some(&i) = order.get(v) {
                gap[j] = gap[j].min((theta[i] - theta[j]).abs() - rho[i]);
            }
        }
    }
    Ok((0..m)
        .map(|j| {
            let temple = if gap[j] > rho[j] && gap[j].is_finite() {
                rho[j] * rho[j] / gap[j]
            } else {
                rho[j]
            };
            let bound = ((values[j] - theta[j]).abs() + rho[j].min(temple)) / values[j].abs();
            if bound.is_nan() {
                f64::INFINITY
            } else {
                bound
            }
        })
        .collect())
}

/// The larger of an error and the largest so far, a NaN counting as infinite (`f64::max` would
/// skip it): the fold of every error estimate here, so a NaN can never pass a certificate.
pub fn max_error(largest: f64, e: f64) -> f64 {
    if e.is_nan() {
        f64::INFINITY
    } else {
        largest.max(e)
    }
}

/// The finite eigenpairs of the matrix polynomial $P(\mu) = \sum_{k=0}^{d}\mu^k A_k$, $d \ge 1$,
/// with $A_d$ symmetric positive definite (so every eigenvalue is finite): $d\,n$ pairs
/// $(\mu, z)$ with $P(\mu)z = 0$, $z$ of unit largest entry.
///
/// The block companion linearization $\mu\,[z; \mu z; \dots] = L\,[z; \mu z; \dots]$ with
/// the last block row $-A_d^{-1}[A_0, \dots, A_{d-1}]$ (Cholesky solves, no inverse), solved by
/// faer's real non-symmetric eigen-decomposition (Hessenberg QR), $z$ the first block of the
/// eigenvector. This is the one solver of the damped linear stabilities (a quadratic pencil
/// for a channel's resistance, a quartic in $s^{1/2}$ for Stokes layers); the undamped problem
/// keeps the symmetric [`symmetric_pencil`].
pub fn polynomial_eigen(
    coefficients: &[DMatrix<f64>],
    what: &'static str,
) -> Result<
    Vec<(
        num_complex::Complex64,
        nalgebra::DVector<num_complex::Complex64>,
    )>,
    Error,
> {
    let d = coefficients.len().saturating_sub(1);
    let Some(lead) = coefficients.last().filter(|_| d >= 1) else {
        return Err(Error::out_of_range(
            "degree",
            d as f64,
            format!("at least 1 for a matrix polynomial ({what})"),
        ));
    };
    let n = lead.nrows();
    if coefficients
        .iter()
        .flat_map(|a| a.iter())
        .any(|v| !v.is_finite())
    {
        return Err(Error::NotPositiveDefinite { what });
    }
    let chol = lead
        .clone()
        .cholesky()
        .ok_or(Error::NotPositiveDefinite { what })?;
    let size = d * n;
    let mut l = faer::Mat::<f64>::zeros(size, size);
    for b in 0..d - 1 {
        for i in 0..n {
            l[(b * n + i, (b + 1) * n + i)] = 1.0;
        }
    }
    for (k, a) in coefficients[..d].iter().enumerate() {
        let block = chol.solve(a);
        for i in 0..n {
            for j in 0..n {
                l[((d - 1) * n + i, k * n + j)] = -block[(i, j)];
            }
        }
    }
    let eig = faer_call(|| l.eigen()).map_err(|_| Error::NotConverged {
        what,
        iterations: MAX_SWEEPS,
    })?;
    let (u, values) = (eig.U(), eig.S());
    let mut out = Vec::with_capacity(size);
    for j in 0..size {
        let v = values[j];
        let mu = num_complex::Complex64::new(v.re, v.im);
        let mut z = nalgebra::DVector::from_fn(n, |i, _| {
            let c = u[(i, j)];
            num_complex::Complex64::new(c.re, c.im)
        });
        let big = z
            .iter()
            .fold(num_complex::Complex64::new(0.0, 0.0), |b, c| {
                if c.norm() > b.norm() {
                    *c
                } else {
                    b
                }
            });
        if !(mu.re.is_finite() && mu.im.is_finite()) || big.norm() == 0.0 {
            return Err(Error::NotConverged {
                what,
                iterations: MAX_SWEEPS,
            });
        }
        z /= big;
        out.push((mu, z));
    }
    Ok(out)
}

/// Refine an approximate eigenpair $(\mu, z)$ of the matrix polynomial
/// $P(\mu) = \sum_k \mu^k A_k$ (real symmetric $A_k$) by Newton's method on the pair (the
/// nonlinear inverse iteration: $P(\mu)u = P'(\mu)z$, $\mu \leftarrow \mu - 1/v^Tu$,
/// $z \leftarrow u/v^Tu$ with $v$ the unit vector of the start's largest entry, quadratic
/// convergence from a simple root), and return
/// it with its row-wise backward error
/// $\eta = \max_i |(P(\mu)z)_i| / (\sum_k |\mu|^k(|A_k|\mathbf 1)_i\,\|z\|_\infty)$: the smallest
/// relative perturbation of each row of the coefficients that makes the pair exact, so the
/// largest stiffness does not hide a wrong low root (the companion solve's error is absolute,
/// $\epsilon$ times its largest root). At most 8 steps,
/// each one complex LU; the pair with the smallest $\eta$ met is returned.
pub fn refine_polynomial_eigenpair(
    coefficients: &[DMatrix<f64>],
    mu: num_complex::Complex64,
    z: &DVector<num_complex::Complex64>,
) -> (num_complex::Complex64, DVector<num_complex::Complex64>, f64) {
    use num_complex::Complex64 as C;
    let n = z.len();
    let eval = |mu: C, derivative: bool| -> DMatrix<C> {
        let mut p = DMatrix::<C>::zeros(n, n);
        for (k, a) in coefficients.iter().enumerate() {
            let w = if derivative {
                if k == 0 {
                    continue;
                }
                mu.powu(k as u32 - 1) * k as f64
            } else {
                mu.powu(k as u32)
            };
            p.zip_apply(a, |pv, av| *pv += w * av);
        }
        p
    };
    let backward = |mu: C, z: &DVector<C>| -> f64 {
        let r = eval(mu, false) * z;
        // Each row against its own coefficients' size times the vector's largest entry: not
        // against |A||z| row by row, which a row whose true eigenvector entry is exactly zero
        // (a decoupled block) makes O(1) for every computed vector.
        let zmax = z.iter().fold(0.0f64, |m, c| m.max(c.norm()));
        let ones = DVector::<f64>::from_element(n, zmax);
        let mut scale = DVector::<f64>::zeros(n);
        for (k, a) in coefficients.iter().enumerate() {
            scale += a.abs() * &ones * mu.norm().powi(k as i32);
        }
        (0..n)
            .map(|i| {
                if scale[i] == 0.0 {
                    if r[i].norm() == 0.0 {
                        0.0
                    } else {
                        f64::INFINITY
                    }
                } else {
                    r[i].norm() / scale[i]
                }
            })
            .fold(0.0, max_error)
    };
    // The normalization v^T z = 1 with v = e_i0, i0 the largest entry of the start.
    let i0 = z.icamax();
    if z[i0].norm() == 0.0 {
        return (mu, z.clone(), f64::INFINITY);
    }
    if z.iter().any(|c| !(c.re.is_finite() && c.im.is_finite())) {
        return (mu, z.clone(), f64::INFINITY);
    }
    let (mut mu, mut z) = (mu, z / z[i0]);
    let mut best = (mu, z.clone(), backward(mu, &z));
    for _ in 0..8 {
        if best.2 <= 4.0 * f64::EPSILON {
            break;
        }
        let Some(u) = eval(mu, false).lu().solve(&(eval(mu, true) * &z)) else {
            break; // mu is a root to working precision
        };
        if u[i0].norm() == 0.0 {
            break;
        }
        mu -= C::new(1.0, 0.0) / u[i0];
        z = &u / u[i0];
        let finite = |c: &C| c.re.is_finite() && c.im.is_finite();
        if !finite(&mu) || !z.iter().all(finite) {
            break;
        }
        let eta = backward(mu, &z);
        if eta < best.2 {
            best = (mu, z.clone(), eta);
        }
    }
    best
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

/// Run `f`, a call into faer, and then clear the upper halves of the vector registers
/// (`vzeroupper`). faer picks AVX2 or AVX-512 kernels at run time and returns with those
/// halves dirty; the rest of this build targets baseline x86-64, whose SSE instructions then
/// each pay a transition penalty (a false dependency on the whole register) until something
/// clears them. Measured on the nonlinear run at lambda = 0.1 to the first maximum: 2.94 s
/// with faer's products and no clearing, 1.11 s with it (1.38 s with nalgebra's products).
/// Every faer call whose caller goes on with numerics goes through here. It clears the calling
/// thread only: with faer's parallel kernels (`single_threaded(false)`) the pool's threads
/// that ran them are not cleared (the CLI and the Python module run faer on one thread).
pub fn faer_call<T>(f: impl FnOnce() -> T) -> T {
    let out = f();
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx") {
        // SAFETY: the instruction exists on every processor with AVX, checked just above; it
        // changes no architectural state that compiled code relies on between calls.
        unsafe { std::arch::x86_64::_mm256_zeroupper() };
    }
    out
}

/// A product $AB$ or $A^TB$ (see [`mul`]).
fn product(a: faer::MatRef<'_, f64>, b: faer::MatRef<'_, f64>) -> Vec<f64> {
    assert_eq!(a.ncols(), b.nrows(), "product: inner dimensions differ");
    let (m, n) = (a.nrows(), b.ncols());
    let mut out = vec![0.0; m * n];
    let dst = faer::MatMut::from_column_major_slice_mut(&mut out, m, n);
    faer_call(|| {
        faer::linalg::matmul::matmul(dst, faer::Accum::Replace, a, b, 1.0, faer::Par::Seq)
    });
    out
}

/// faer's view of a contiguous nalgebra matrix or vector.
fn view<R: nalgebra::Dim, C: nalgebra::Dim, S>(
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> faer::MatRef<'_, f64>
where
    S: nalgebra::RawStorage<f64, R, C> + nalgebra::IsContiguous,
{
    faer::MatRef::from_column_major_slice(m.as_slice(), m.nrows(), m.ncols())
}

/// $AB$ through faer's kernel, on views of nalgebra's column-major storage (no copies in, one
/// allocation out), on the calling thread; [`mul_tr`], [`mul_vec`] and [`mul_tr_vec`] likewise.
/// At the nonlinear model's sizes (tens of rows by a dozen columns, dozens of products per
/// right-hand side) faer's small-matrix kernel takes about half of nalgebra's time, which packs
/// both operands for matrixmultiply at every call (measured 63 x 48 by 48 x 12: 2.6 against
/// 5.1 us; 12 x 63 by 63 x 12: 0.65 against 0.96 us). Callers that parallelize do so over
/// independent runs, so the product itself stays sequential.
pub fn mul(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_vec(a.nrows(), b.ncols(), product(view(a), view(b)))
}

/// $A^TB$, the transpose only a view.
pub fn mul_tr(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_vec(a.ncols(), b.ncols(), product(view(a).transpose(), view(b)))
}

/// $Av$.
pub fn mul_vec(a: &DMatrix<f64>, v: &DVector<f64>) -> DVector<f64> {
    DVector::from_vec(product(view(a), view(v)))
}

/// $A^Tv$.
pub fn mul_tr_vec(a: &DMatrix<f64>, v: &DVector<f64>) -> DVector<f64> {
    DVector::from_vec(product(view(a).transpose(), view(v)))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The faer products against nalgebra's on shapes of the nonlinear model, transposed
    /// and not: the same numbers to the size-scaled round-off.
    #[test]
    fn products_agree_with_nalgebra() {
        let f = |r: usize, c: usize, s: usize| {
            DMatrix::from_fn(r, c, |i, j| (((i * 7 + j * 3 + s) % 13) as f64 - 6.0) / 7.0)
        };
        let (a, b, v) = (
            f(63, 48, 0),
            f(48, 12, 1),
            DVector::from_fn(48, |i, _| (i as f64).sin()),
        );
        let w = DVector::from_fn(63, |i, _| (i as f64).cos());
        let tol = 1e-13 * 48.0;
        assert_eq!(mul(&a, &b).shape(), (63, 12));
        assert!((mul(&a, &b) - &a * &b).amax() < tol);
        assert!((mul_tr(&a, &f(63, 5, 2)) - a.transpose() * f(63, 5, 2)).amax() < tol);
        assert!((mul_vec(&a, &v) - &a * &v).amax() < tol);
        assert!((mul_tr_vec(&a, &w) - a.transpose() * &w).amax() < tol);
        // Empty inner dimension: zeros of the right shape.
        let z = mul(&DMatrix::zeros(3, 0), &DMatrix::zeros(0, 2));
        assert_eq!((z.shape(), z.amax()), ((3, 2), 0.0));
    }

    /// A pencil with known eigenvalues mu = -3.5 .. 4.5: K = L diag(mu) L^T with M = L L^T a
    /// random-ish definite matrix (n = 9); returns (n, K, M, mu, L).
    fn constructed_pencil() -> (usize, DMatrix<f64>, DMatrix<f64>, Vec<f64>, DMatrix<f64>) {
        let n = 9;
        let b = DMatrix::from_fn(n, n, |i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
        let mass = &b * b.transpose() + DMatrix::identity(n, n);
        let mu: Vec<f64> = (0..n).map(|i| i as f64 - 3.5).collect();
        let l = mass.clone().cholesky().unwrap().l();
        let k = &l * DMatrix::from_diagonal(&DVector::from_vec(mu.clone())) * l.transpose();
        (n, k, mass, mu, l)
    }

    /// The constructed pencil: the solve must return mu and M-orthonormal vectors, with
    /// residuals at the size-scaled round-off eps sqrt(8 n).
    #[test]
    fn recovers_a_constructed_pencil() {
        let (n, k, mass, mu, _) = constructed_pencil();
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

    /// A quadratic with known roots: diagonal A_2 = diag(1, 2), A_1 = diag(3, 0), A_0 =
    /// diag(2, -8) has mu^2 + 3 mu + 2 = 0 (-1, -2) and 2 mu^2 - 8 = 0 (+-2), each with a
    /// unit vector; every residual |P(mu) z| at round-off.
    #[test]
    fn recovers_a_known_quadratic() {
        let diag = |a: f64, b: f64| DMatrix::from_diagonal(&DVector::from_vec(vec![a, b]));
        let coefficients = [diag(2.0, -8.0), diag(3.0, 0.0), diag(1.0, 2.0)];
        let pairs = polynomial_eigen(&coefficients, "test").unwrap();
        let mut roots: Vec<f64> = pairs.iter().map(|(m, _)| m.re).collect();
        roots.sort_by(f64::total_cmp);
        for (r, want) in roots.iter().zip([-2.0, -2.0, -1.0, 2.0]) {
            assert!((r - want).abs() < 1e-14, "{roots:?}");
        }
        for (mu, z) in &pairs {
            assert!(mu.im.abs() < 1e-14);
            let p = |a: &DMatrix<f64>| a.map(|v| num_complex::Complex64::new(v, 0.0));
            let res =
                (p(&coefficients[0]) + p(&coefficients[1]) * *mu + p(&coefficients[2]) * *mu * *mu)
                    * z;
            assert!(res.camax() < 1e-13, "residual {}", res.camax());
        }
    }

    /// The error estimates see an eigenvalue error: on the constructed pencil with exact vectors, the bound of a value moved by 1e-6 is at
    /// least that move and of the exact values at round-off; a vector mixed with another mode
    /// by 1e-4 has a Rayleigh quotient within its Kato-Temple estimate.
    #[test]
    fn error_bounds_see_the_error_they_bound() {
        let (n, k, mass, mu, l) = constructed_pencil();
        // The exact M-orthonormal vectors: x = L^-T e_i.
        let x = l.transpose().try_inverse().unwrap();
        let kx = &k * &x;
        let exact = pencil_error_bounds(&kx, &mass, &mu, &x, "test").unwrap();
        assert!(exact.iter().all(|&e| e < 1e-13), "{exact:?}");
        let moved: Vec<f64> = mu.iter().map(|m| m * (1.0 + 1e-6)).collect();
        let bounds = pencil_error_bounds(&kx, &mass, &moved, &x, "test").unwrap();
        for (j, b) in bounds.iter().enumerate() {
            let truth = (moved[j] - mu[j]).abs() / moved[j].abs();
            assert!(
                *b >= truth * (1.0 - 1e-6) && *b < 2.0 * truth,
                "mode {j}: {b:e} vs {truth:e}"
            );
        }
        // Mix mode 2 with mode 5 by 1e-4: its quotient moves by ~1e-8 (quadratic), and the
        // estimate must hold it.
        let mut mixed = x.clone();
        let extra = x.column(5) * 1e-4;
        mixed.column_mut(2).axpy(1.0, &extra, 1.0);
        let kxm = &k * &mixed;
        let q =
            mixed.column(2).dot(&kxm.column(2)) / mixed.column(2).dot(&(&mass * mixed.column(2)));
        let values: Vec<f64> = (0..n).map(|j| if j == 2 { q } else { mu[j] }).collect();
        let est = pencil_error_bounds(&kxm, &mass, &values, &mixed, "test").unwrap()[2];
        let truth = (q - mu[2]).abs() / q.abs();
        assert!(
            truth > 1e-10 && est >= truth,
            "estimate {est:e} vs true {truth:e}"
        );
    }

    /// Newton on a matrix polynomial converges to the root it starts near, with a round-off
    /// backward error; a non-finite start is an infinite error, not a pass.
    #[test]
    fn refinement_converges_and_refuses_non_finite_starts() {
        use num_complex::Complex64 as C;
        let diag = |a: f64, b: f64| DMatrix::from_diagonal(&DVector::from_vec(vec![a, b]));
        // mu^2 + 3 mu + 2 (roots -1, -2) and 2 mu^2 - 8 (roots +-2).
        let coefficients = [diag(2.0, -8.0), diag(3.0, 0.0), diag(1.0, 2.0)];
        let z = DVector::from_vec(vec![C::new(0.01, 0.0), C::new(1.0, 0.0)]);
        let (mu, _, eta) = refine_polynomial_eigenpair(&coefficients, C::new(2.1, 0.0), &z);
        assert!(
            (mu - C::new(2.0, 0.0)).norm() < 1e-14 && eta < 1e-15,
            "{mu} {eta:e}"
        );
        let bad = DVector::from_vec(vec![C::new(f64::NAN, 0.0), C::new(1.0, 0.0)]);
        let (_, _, eta) = refine_polynomial_eigenpair(&coefficients, C::new(2.1, 0.0), &bad);
        assert!(eta.is_infinite());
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
