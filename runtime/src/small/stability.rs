//! Linear stability about the first and second buckling modes (sec. early-time, eq. lin-eqn-app).
//!
//! About an equilibrium $(A^0, F^0)$ of eq. lin-eqn-app-epsilon0, perturbations
//! $\bar A e^{\sigma t}$, $\bar F_x e^{\sigma t}$ solve
//! $(\sigma^2 T + K)\bar A - c\,\bar F_x = 0$, $c^T\bar A = 0$, with $K = V - F^0 C$ and
//! $c = C A^0$. On the constraint's tangent space $Z$ ($Z^T c = 0$, $Z^T Z = I$) this is the
//! symmetric-definite pencil $Z^T K Z\,y = \mu\, Z^T T Z\,y$ with $\mu = -\sigma^2$; $\bar F_x$
//! follows from the component along $c$.
//!
//! T couples only modes of equal parity and K, C are diagonal, so the pencil splits into the odd
//! and even blocks whenever $c$ lies in one of them (true about either buckling mode). Each block
//! is solved on its own (Cholesky of $T$, then a symmetric eigen-solve); nothing assumes which
//! block carries the instability. By Sylvester's law of inertia the number of negative $\mu$ in a
//! block equals the number of negative eigenvalues of its $Z^T K Z$, which lets a sweep for the
//! growth rate skip blocks that cannot be unstable ([`growth_rate`]).
//!
//! ```
//! use fluttering_runtime::small::matrices::ModalMatrices;
//! use fluttering_runtime::small::stability::{growth_rate, growth_rate_n2, About, Spectrum};
//! use fluttering_runtime::{Chamber, Excess, Truncation};
//! let m = ModalMatrices::new(Truncation::new(2)?, Chamber::new(0.1, 2.0)?);
//! assert!((growth_rate(&m)? - growth_rate_n2(0.1, 2.0)).abs() < 1e-12);
//! let s = Spectrum::new(&m, About::First, Excess::new(0.01)?)?;
//! assert!(s.principal().unwrap().sigma.im > 0.0); // oscillation about the first mode
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::closed_form::{claimed, ids};
use crate::linalg::{graded_pencil, relative_error_bounds, symmetric_pencil, tangent_basis};
use crate::small::fields;
use crate::small::matrices::{AddedMass, ModalMatrices, Parity};
use crate::{Error, Excess};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::PI;

pub use crate::params::About;

/// The base states in the sheet modes of the small-amplitude model.
impl About {
    /// $A^0_n = \frac{2\sqrt\Delta}{\pi j}\delta_{nj}$: the buckled mode with $C A^0\cdot A^0 = \Delta$.
    pub fn base_amplitudes(self, n: usize, delta: f64) -> Vec<f64> {
        let j = self.mode();
        (1..=n)
            .map(|k| {
                if k == j {
                    2.0 * delta.sqrt() / (PI * j as f64)
                } else {
                    0.0
                }
            })
            .collect()
    }
}

/// The error for a truncation with fewer than the two sheet modes linear stability needs (the
/// constraint leaves N - 1).
pub(crate) fn too_few_modes(n: usize) -> Error {
    Error::out_of_range(
        "N",
        n as f64,
        format!(
            "in 2..={} for linear stability (the constraint leaves N - 1 modes)",
            fluttering_derive::MAX_SHEET_MODES
        ),
    )
}

/// One eigenmode of the linearized problem.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Eigenmode {
    /// $\mu = -\sigma^2$.
    pub mu: f64,
    /// $\sigma = \sqrt{-\mu}$ (real: growth; imaginary: oscillation $\sigma = i\omega$).
    pub sigma: Complex64,
    /// Parity of the modes it involves.
    pub class: Parity,
    /// $\bar A_n$, normalized as in the paper (see [`About::normalization_point`]); where the
    /// eigenfunction vanishes there, normalized to unit largest amplitude instead.
    pub amplitudes: Vec<f64>,
    /// $\bar F_x$ for those amplitudes.
    pub fx_bar: f64,
    /// A bound on the relative error of $\mu$ from the pair's residual on the constraint's
    /// tangent space (see [`crate::linalg::relative_error_bounds`]).
    pub error_bound: f64,
}

/// All eigenmodes about one base state, ascending in $\mu$ (largest growth rate first).
#[derive(Clone, Debug, PartialEq)]
pub struct Spectrum {
    about: About,
    modes: Vec<Eigenmode>,
    certificate: Certificate,
}

/// The blocks of the pencil: index sets (0-based mode indices) and whether $c$ lies in them.
fn blocks(c: &[f64]) -> Vec<(Option<Parity>, Vec<usize>)> {
    let n = c.len();
    let support = |p: Parity| p.indices(n).any(|i| c[i] != 0.0);
    if support(Parity::Odd) && support(Parity::Even) {
        vec![(None, (0..n).collect())]
    } else {
        [Parity::Odd, Parity::Even]
            .into_iter()
            .map(|p| (Some(p), p.indices(n).collect::<Vec<_>>()))
            .filter(|(_, idx)| !idx.is_empty())
            .collect()
    }
}

/// The tangent space of $c^T x = 0$ for one block's `c` ([`tangent_basis`]).
fn tangent_of(c: &DVector<f64>) -> DMatrix<f64> {
    tangent_basis(&DMatrix::from_column_slice(c.len(), 1, c.as_slice()))
}

/// One block's eigenpairs $(\mu, x)$, $x$ in the block's full coordinates, $\mu$ the Rayleigh
/// quotient of $x$, with the block's certificate data.
struct BlockSolution {
    pairs: Vec<(f64, DVector<f64>)>,
    /// The relative error bound of each pair (same order).
    error_bounds: Vec<f64>,
    /// Negative stiffnesses on the block's tangent space: by Sylvester's law of inertia the
    /// number of negative $\mu$ the block must have.
    negative_stiffness: usize,
}

/// Solve one block. About a buckling mode $c$ is a multiple of one coordinate vector $e_j$, so
/// the tangent space is the other coordinates and the reduced stiffness stays diagonal: solved
/// by [`graded_pencil`], accurate at any N. A general $c$ (not produced by this model, kept for
/// the contract) goes through the Householder reduction and the direct route.
fn solve_block(
    t: &DMatrix<f64>,
    k: &DVector<f64>,
    c: &DVector<f64>,
) -> Result<BlockSolution, Error> {
    let n = c.len();
    let support: Vec<usize> = (0..n).filter(|&i| c[i] != 0.0).collect();
    if support.len() <= 1 {
        let keep: Vec<usize> = (0..n).filter(|i| !support.contains(i)).collect();
        if keep.is_empty() {
            return Ok(BlockSolution {
                pairs: Vec::new(),
                error_bounds: Vec::new(),
                negative_stiffness: 0,
            });
        }
        let kr: Vec<f64> = keep.iter().map(|&i| k[i]).collect();
        let tr = t.select_rows(&keep).select_columns(&keep);
        let eig = graded_pencil(&kr, &tr, "linear stability")?;
        let values: Vec<f64> = eig.values.iter().copied().collect();
        let error_bounds =
            relative_error_bounds(&kr, &tr, &values, &eig.vectors, "linear stability")?;
        let pairs = values
            .iter()
            .enumerate()
            .map(|(j, &mu)| {
                let mut x = DVector::zeros(n);
                for (r, &i) in keep.iter().enumerate() {
                    x[i] = eig.vectors[(r, j)];
                }
                (mu, x)
            })
            .collect();
        return Ok(BlockSolution {
            pairs,
            error_bounds,
            negative_stiffness: kr.iter().filter(|&&v| v < 0.0).count(),
        });
    }
    let norm = c.norm();
    // The tangent space of c . x = 0: the columns 2..n of the Householder reflector
    // H = I - 2vv^T that maps c to a multiple of e_1. H's structure makes the reduced matrices
    // (H D H)[1:, 1:] and (H T H)[1:, 1:] rank-two updates and the lift x = H [0; y] a rank-one
    // one: O(n^2) where a dense basis takes five n^3 matrix products.
    let mut v = c / norm;
    v[0] += if v[0] >= 0.0 { 1.0 } else { -1.0 };
    let vn = v.norm();
    v /= vn;
    // H A H = A - 2 v w^T - 2 w v^T with w = A v - (v^T A v) v (no product of the huge
    // v^T A v with v_i v_j: T ~ 1/lambda reaches 1e308 in the massless limit).
    let reduce = |a: &DMatrix<f64>| {
        let av = a * &v;
        let vav = v.dot(&av);
        let w = &av - &v * vav;
        DMatrix::from_fn(n - 1, n - 1, |i, j| {
            let (i, j) = (i + 1, j + 1);
            a[(i, j)] - 2.0 * (v[i] * w[j] + w[i] * v[j])
        })
    };
    let kr = reduce(&DMatrix::from_diagonal(k));
    let tr = reduce(t);
    let eig = symmetric_pencil(&kr, &tr, "linear stability")?;
    let m = eig.vectors.ncols();
    let mut x = DMatrix::zeros(n, m);
    x.rows_mut(1, n - 1).copy_from(&eig.vectors);
    for j in 0..m {
        let proj: f64 = (1..n).map(|i| v[i] * x[(i, j)]).sum();
        for i in 0..n {
            x[(i, j)] -= 2.0 * v[i] * proj;
        }
    }
    let tx = t * &x;
    let pairs: Vec<(f64, DVector<f64>)> = (0..m)
        .map(|j| {
            let col = x.column(j);
            let kxx: f64 = (0..n).map(|i| k[i] * col[i] * col[i]).sum();
            (kxx / col.dot(&tx.column(j)), col.into_owned())
        })
        .collect();
    // The error bounds on the tangent space (the reduced pencil's own residuals).
    let values: Vec<f64> = pairs.iter().map(|p| p.0).collect();
    let kd: Vec<f64> = kr.diagonal().iter().copied().collect();
    let off = &kr - DMatrix::from_diagonal(&kr.diagonal());
    let error_bounds = if off.amax() == 0.0 {
        relative_error_bounds(&kd, &tr, &values, &eig.vectors, "linear stability")?
    } else {
        // A full reduced stiffness: the linear residual bound, the residual formed densely.
        let r = &kr * &eig.vectors
            - &tr * &eig.vectors * DMatrix::from_diagonal(&DVector::from_column_slice(&values));
        let chol = tr.clone().cholesky().ok_or(Error::NotPositiveDefinite {
            what: "linear stability",
        })?;
        let lr = chol
            .l()
            .solve_lower_triangular(&r)
            .ok_or(Error::NotPositiveDefinite {
                what: "linear stability",
            })?;
        (0..m)
            .map(|j| lr.column(j).norm() / values[j].abs())
            .collect()
    };
    let negative_stiffness = symmetric_pencil(&kr, &DMatrix::identity(n - 1, n - 1), "inertia")?
        .values
        .iter()
        .filter(|&&v| v < 0.0)
        .count();
    Ok(BlockSolution {
        pairs,
        error_bounds,
        negative_stiffness,
    })
}

/// How far a [`Spectrum`] can be trusted, computed with it (never assumed).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Certificate {
    /// The bound on the principal eigenvalue's relative error from its residual in the
    /// pencil's own norm (see [`crate::linalg::relative_error_bounds`]); refused above
    /// [`ERROR_BOUND`].
    pub residual: f64,
    /// The largest such bound over all modes (reported; a warning above [`ERROR_BOUND`]).
    pub max_residual: f64,
    /// Negative stiffnesses on the constraint's tangent space: by Sylvester's law of inertia
    /// exactly the number of unstable modes ($\mu < 0$); a mismatch is refused.
    pub negative_stiffness: usize,
    /// The number of modes with $\mu < 0$ returned.
    pub negative_modes: usize,
}

/// The largest relative error bound accepted for a principal eigenvalue: far above the
/// $O(N\epsilon)$ a sound solve reaches, far below the order one of a wrong one.
pub const ERROR_BOUND: f64 = 1e-8;

impl Spectrum {
    /// Every eigenmode of eq. lin-eqn-app about `about` for the matrices `m`, with $\bar F_x$
    /// scaled for the excess length `delta` (the eigenvalues do not depend on it), certified
    /// ([`Certificate`]): refused with [`Error::CertificateFailed`] when the count of unstable
    /// modes differs from the stiffness's inertia or the principal eigenvalue's error bound
    /// exceeds [`ERROR_BOUND`].
    pub fn new(m: &ModalMatrices, about: About, delta: Excess) -> Result<Spectrum, Error> {
        let n = m.truncation().sheet_modes();
        if n < 2 {
            return Err(too_few_modes(n));
        }
        let a0 = about.base_amplitudes(n, delta.get());
        let c_full: Vec<f64> = (0..n).map(|i| m.c()[i] * a0[i]).collect();
        let k_full: Vec<f64> = (0..n).map(|i| m.v()[i] - about.fx() * m.c()[i]).collect();
        let mut modes = Vec::with_capacity(n);
        let cc: f64 = c_full.iter().map(|c| c * c).sum();
        let tc = m.t() * DVector::from_column_slice(&c_full);
        let x0 = about.normalization_point();
        let sines: Vec<f64> = (0..n)
            .map(|i| (std::f64::consts::PI * (i + 1) as f64 * x0).sin())
            .collect();
        // The parity blocks are independent: from N = 128 solved on two threads (each block by
        // one, collected in block order, so the spectrum does not depend on the scheduling).
        // Scoped OS threads, not rayon's pool: with a par_iter here, CI's pytest hung in
        // check_claim, whose Python callbacks call the stability solve from the registry's
        // rayon tasks; with scoped threads it passes.
        let parts = blocks(&c_full);
        let solve = |idx: &[usize]| {
            let t = m.t().select_rows(idx).select_columns(idx);
            let k = DVector::from_iterator(idx.len(), idx.iter().map(|&i| k_full[i]));
            let c = DVector::from_iterator(idx.len(), idx.iter().map(|&i| c_full[i]));
            solve_block(&t, &k, &c)
        };
        // (A caller on a one-thread rayon pool, as the one-core benchmark, gets one thread.)
        let two = rayon::current_num_threads() > 1;
        let solved: Vec<BlockSolution> = if two && n >= 128 && parts.len() == 2 {
            let (a, b) = std::thread::scope(|scope| {
                let other = scope.spawn(|| solve(&parts[1].1));
                (solve(&parts[0].1), other.join())
            });
            let b = b.map_err(|_| Error::Panicked {
                what: "linear stability",
            })?;
            vec![a?, b?]
        } else {
            parts
                .iter()
                .map(|(_, idx)| solve(idx))
                .collect::<Result<_, Error>>()?
        };
        let mut certificate = Certificate {
            residual: f64::NAN,
            max_residual: 0.0,
            negative_stiffness: 0,
            negative_modes: 0,
        };
        let mut errors = Vec::with_capacity(n);
        for ((parity, idx), block) in parts.into_iter().zip(solved) {
            certificate.negative_stiffness += block.negative_stiffness;
            errors.extend(block.error_bounds.iter().copied());
            for (mu, x) in block.pairs {
                let mut amplitudes = vec![0.0; n];
                for (j, &i) in idx.iter().enumerate() {
                    amplitudes[i] = x[j];
                }
                let class = parity.unwrap_or_else(|| {
                    let odd: f64 = Parity::Odd.indices(n).map(|i| amplitudes[i].powi(2)).sum();
                    let even: f64 = Parity::Even.indices(n).map(|i| amplitudes[i].powi(2)).sum();
                    if odd >= even {
                        Parity::Odd
                    } else {
                        Parity::Even
                    }
                });
                // Normalize: y_hat(x0) = 1, else unit largest amplitude (y_hat(x0) by the sines
                // tabulated once, the terms and their order those of fields::sheet_height).
                let at: f64 = amplitudes.iter().zip(&sines).map(|(a, s)| a * s).sum();
                let largest = amplitudes.iter().fold(0.0f64, |a, b| a.max(b.abs()));
                let scale = if at.abs() > 1e-9 * largest {
                    at
                } else {
                    let i = amplitudes.iter().enumerate().fold(0, |best, (i, a)| {
                        if a.abs() > amplitudes[best].abs() {
                            i
                        } else {
                            best
                        }
                    });
                    amplitudes[i]
                };
                for a in amplitudes.iter_mut() {
                    *a /= scale;
                }
                // F_bar from the component along c: c^T (K - mu T) x / c^T c, with T c formed
                // once (T is symmetric), so each mode costs O(N).
                let kx: f64 = (0..n).map(|i| c_full[i] * k_full[i] * amplitudes[i]).sum();
                let tcx: f64 = (0..n).map(|i| tc[i] * amplitudes[i]).sum();
                let fx_bar = (kx - mu * tcx) / cc;
                modes.push(Eigenmode {
                    mu,
                    sigma: Complex64::new(-mu, 0.0).sqrt(),
                    class,
                    amplitudes,
                    fx_bar,
                    error_bound: f64::NAN,
                });
            }
        }
        for (mode, e) in modes.iter_mut().zip(errors) {
            mode.error_bound = e;
        }
        modes.sort_by(|a, b| a.mu.total_cmp(&b.mu));
        certificate.negative_modes = modes.iter().filter(|m| m.mu < 0.0).count();
        certificate.max_residual = modes
            .iter()
            .map(|m| m.error_bound)
            .fold(0.0, crate::linalg::max_error);
        let mut spectrum = Spectrum {
            about,
            modes,
            certificate,
        };
        spectrum.certificate.residual = spectrum.principal().map_or(f64::NAN, |p| p.error_bound);
        spectrum.certify()?;
        Ok(spectrum)
    }

    /// Refuse a spectrum whose certificate fails: the count of unstable modes against
    /// Sylvester's inertia (a root cannot be skipped or invented), and the principal
    /// eigenvalue's error bound against [`ERROR_BOUND`].
    fn certify(&self) -> Result<(), Error> {
        let c = &self.certificate;
        if c.negative_modes != c.negative_stiffness {
            return Err(Error::CertificateFailed {
                what: "linear stability",
                quantity: "unstable modes found against the stiffness's inertia",
                value: c.negative_modes as f64,
                bound: c.negative_stiffness as f64,
            });
        }
        if c.residual.is_nan() || c.residual > ERROR_BOUND {
            return Err(Error::CertificateFailed {
                what: "linear stability",
                quantity: "the principal eigenvalue's relative error bound",
                value: c.residual,
                bound: ERROR_BOUND,
            });
        }
        Ok(())
    }

    /// The spectrum's certificate.
    pub fn certificate(&self) -> Certificate {
        self.certificate
    }

    /// The base state.
    pub fn about(&self) -> About {
        self.about
    }

    /// All modes, ascending in $\mu$.
    pub fn modes(&self) -> &[Eigenmode] {
        &self.modes
    }

    /// The mode the paper reports: the highest growth rate (smallest $\mu$) about the second
    /// mode; the lowest frequency (smallest positive $\mu$) about the first.
    pub fn principal(&self) -> Option<&Eigenmode> {
        match self.about {
            About::Second => self.modes.first(),
            About::First => self.modes.iter().find(|m| m.mu > 0.0),
        }
    }
}

/// The compressibility $\beta = \hat v_{du}/\hat{\bar p}_{ud}$ of an eigenmode, from the fields:
/// $\hat v_{du} = 2\int_0^1\hat y$ and $\hat{\bar p}_{ud}$ the mean pressure jump of the flow
/// driven by the acceleration $\sigma^2\bar A = -\mu\bar A$ (both by quadrature, see
/// [`crate::small::fields`]). `None` where $\hat{\bar p}_{ud}$ vanishes (even modes).
pub fn compressibility(m: &ModalMatrices, mode: &Eigenmode) -> Option<f64> {
    let coefficients = fluttering_derive::Coefficients::new(m.truncation());
    let (ly, lambda) = (m.chamber().ly(), m.chamber().lambda());
    let accel: Vec<f64> = mode.amplitudes.iter().map(|a| -mode.mu * a).collect();
    let p = fields::mean_pressure_difference(&coefficients, ly, lambda, &accel);
    let v = fields::volume_difference(&mode.amplitudes);
    let scale: f64 = accel.iter().map(|a| a.abs()).sum::<f64>() * ly.max(1.0) / lambda;
    (p.abs() > 1e-12 * scale).then(|| v / p)
}

/// Growth rate $\sigma$ about the second mode: $\sqrt{-\mu_{min}}$ (0 if no block is unstable),
/// by [`GrowthRates`] at the matrices' own $\lambda$.
pub fn growth_rate(m: &ModalMatrices) -> Result<f64, Error> {
    let sheet = fluttering_derive::sheet_mass().to_f64();
    let mut g = m.t().clone();
    for i in 0..g.nrows() {
        g[(i, i)] -= sheet;
    }
    GrowthRates::from_parts(m.v(), m.c(), &g)?.at(1.0)
}

/// One unstable block of the second-mode pencil on its tangent space:
/// $K_r y = \mu(\frac14 I + G_r/\lambda)y$, stored row-major with work space.
#[derive(Clone, Debug)]
struct UnstableBlock {
    n: usize,
    /// With $K_r$ diagonal and one negative entry (the odd block about the second mode: no
    /// constraint there), that entry's index: the secular equation then gives $\mu$.
    secular: Option<usize>,
    k: Vec<f64>,
    g: Vec<f64>,
    x: Vec<f64>,
    t: Vec<f64>,
    a: Vec<f64>,
    rhs: Vec<f64>,
}

/// $y = A x$ for row-major $n\times n$ $A$.
fn matvec(n: usize, a: &[f64], x: &[f64], y: &mut [f64]) {
    for (i, yi) in y.iter_mut().enumerate().take(n) {
        *yi = dot(&a[i * n..(i + 1) * n], &x[..n]);
    }
}

/// $a\cdot b$ with four partial sums, so the compiler can keep them in vector registers (a
/// plain `sum()` is one serial chain: the sweep's factorizations ran 3x slower).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for l in 0..4 {
            acc[l] += x[l] * y[l];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Solve $A y = b$ in place (row-major, destroyed) by Gaussian elimination with partial
/// pivoting; `false` if a pivot vanishes.
fn lu_solve(n: usize, a: &mut [f64], b: &mut [f64]) -> bool {
    for col in 0..n {
        let p = (col..n).fold(col, |best, r| {
            if a[r * n + col].abs() > a[best * n + col].abs() {
                r
            } else {
                best
            }
        });
        if a[p * n + col] == 0.0 {
            return false;
        }
        if p != col {
            for j in 0..n {
                a.swap(col * n + j, p * n + j);
            }
            b.swap(col, p);
        }
        for r in col + 1..n {
            let f = a[r * n + col] / a[col * n + col];
            if f != 0.0 {
                for j in col..n {
                    a[r * n + j] -= f * a[col * n + j];
                }
                b[r] -= f * b[col];
            }
        }
    }
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i * n + j] * b[j]).sum();
        b[i] = (b[i] - s) / a[i * n + i];
    }
    b.iter().all(|v| v.is_finite())
}

/// Whether the row-major symmetric $A$ is positive definite (Cholesky in place).
fn positive_definite(n: usize, a: &mut [f64]) -> bool {
    for j in 0..n {
        let row = &a[j * n..j * n + j];
        let d = a[j * n + j] - dot(row, row);
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let s = a[i * n + j] - dot(&a[i * n..i * n + j], &a[j * n..j * n + j]);
            a[i * n + j] = s / d;
        }
    }
    true
}

impl UnstableBlock {
    /// $\mu < 0$ of $Kx = \mu Tx$ for diagonal $K$ whose only negative entry is
    /// $k_{i_0} = -\kappa$: with $\tilde K = K + \kappa e_{i_0}e_{i_0}^T \succeq 0$,
    /// $\det(K - \mu T) = \det(\tilde K - \mu T)(1 - \kappa g(\mu))$,
    /// $g(\mu) = e_{i_0}^T(\tilde K - \mu T)^{-1}e_{i_0}$. On $\mu < 0$, $\tilde K - \mu T$ is
    /// definite and $g$ rises from 0 (at $-\infty$) to $\infty$ (at $0^-$, $\tilde K$ being
    /// singular along $e_{i_0}$), so $\varphi = 1/g - \kappa$ has exactly one root, the pencil's
    /// only negative eigenvalue: Newton on $\varphi$ ($g' = u^TTu$, $u = (\tilde K - \mu
    /// T)^{-1}e_{i_0}$) kept inside a bracket, from the Rayleigh quotient of $e_{i_0}$ (an upper
    /// bound). Each iteration is one Cholesky factorization, which also certifies the
    /// definiteness the argument needs; about 4 iterations against the Rayleigh-quotient
    /// iteration's 4 LU factorizations and a certificate. `None` if a factorization fails (the
    /// caller then takes the general route).
    fn secular_root(&mut self, i0: usize) -> Option<f64> {
        let n = self.n;
        let kappa = -self.k[i0 * n + i0];
        let (mut lo, mut hi) = (f64::NEG_INFINITY, 0.0f64);
        let mut mu = -kappa / self.t[i0 * n + i0];
        for _ in 0..60 {
            // The lower triangle of K~ - mu T (all the factorization reads).
            for i in 0..n {
                let (row, t) = (
                    &mut self.a[i * n..i * n + i + 1],
                    &self.t[i * n..i * n + i + 1],
                );
                for (a, t) in row.iter_mut().zip(t) {
                    *a = -mu * t;
                }
                if i != i0 {
                    self.a[i * n + i] += self.k[i * n + i];
                }
            }
            if !positive_definite(n, &mut self.a) {
                return None;
            }
            // u = A^-1 e_i0 by the two triangular solves of the factor (lower, row-major).
            let l = &self.a;
            let u = &mut self.x;
            for i in 0..n {
                let rhs = if i == i0 { 1.0 } else { 0.0 };
                let s = dot(&l[i * n..i * n + i], &u[..i]);
                u[i] = (rhs - s) / l[i * n + i];
            }
            for i in (0..n).rev() {
                let s: f64 = (i + 1..n).map(|j| l[j * n + i] * u[j]).sum();
                u[i] = (u[i] - s) / l[i * n + i];
            }
            let g = u[i0];
            matvec(n, &self.t, u, &mut self.rhs);
            let dg: f64 = u.iter().zip(&self.rhs).map(|(a, b)| a * b).sum();
            let phi = 1.0 / g - kappa;
            // Newton, phi' = -g'/g^2; converged when the step is at round-off.
            let newton = mu + phi * g * g / dg;
            // The iteration converges quadratically (phi is smooth and monotone near its simple
            // root), so a step below 1e-9 leaves the next one near 1e-18: taken as converged
            // without the factorization that would confirm it.
            if phi == 0.0 || (newton - mu).abs() <= 1e-9 * mu.abs() {
                return Some(newton);
            }
            if phi > 0.0 {
                lo = mu;
            } else {
                hi = mu;
            }
            let next = if newton.is_finite() && newton > lo && newton < hi {
                newton
            } else if lo.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * mu
            };
            mu = next;
        }
        None
    }

    fn rayleigh(&mut self) -> f64 {
        let n = self.n;
        matvec(n, &self.k, &self.x, &mut self.rhs);
        let kxx: f64 = self.x.iter().zip(&self.rhs).map(|(a, b)| a * b).sum();
        matvec(n, &self.t, &self.x, &mut self.rhs);
        let txx: f64 = self.x.iter().zip(&self.rhs).map(|(a, b)| a * b).sum();
        kxx / txx
    }

    /// The smallest $\mu$ at $\lambda$ by Rayleigh-quotient iteration, certified by a Cholesky factorization of $K_r - (\mu - \delta)T_r$ (no
    /// eigenvalue below $\mu - \delta$); a full eigen-solve when the certificate fails.
    fn smallest(&mut self, lambda: f64, sheet: f64) -> Result<f64, Error> {
        let n = self.n;
        for (t, g) in self.t.iter_mut().zip(&self.g) {
            *t = g / lambda;
        }
        for i in 0..n {
            self.t[i * n + i] += sheet;
        }
        if let Some(mu) = self.secular.and_then(|i0| self.secular_root(i0)) {
            return Ok(mu);
        }
        // Start from the mode of the most negative diagonal entry of K_r, every time: the result
        // is then a function of lambda alone (bit-identical however a sweep is split or ordered).
        {
            let i0 = (0..n).fold(0, |b, i| {
                if self.k[i * n + i] < self.k[b * n + b] {
                    i
                } else {
                    b
                }
            });
            self.x
                .iter_mut()
                .enumerate()
                .for_each(|(i, v)| *v = if i == i0 { 1.0 } else { 0.0 });
        }
        let mut mu = self.rayleigh();
        for _ in 0..30 {
            for i in 0..n * n {
                self.a[i] = self.k[i] - mu * self.t[i];
            }
            matvec(n, &self.t, &self.x, &mut self.rhs);
            if !lu_solve(n, &mut self.a, &mut self.rhs) {
                break; // mu is an eigenvalue to working precision
            }
            let norm = self.rhs.iter().map(|v| v * v).sum::<f64>().sqrt();
            self.x
                .iter_mut()
                .zip(&self.rhs)
                .for_each(|(x, y)| *x = y / norm);
            let next = self.rayleigh();
            let done = (next - mu).abs() <= 4.0 * f64::EPSILON * mu.abs();
            mu = next;
            if done {
                break;
            }
        }
        let shift = mu - 1e-9 * mu.abs();
        for i in 0..n * n {
            self.a[i] = self.k[i] - shift * self.t[i];
        }
        if mu < 0.0 && positive_definite(n, &mut self.a) {
            return Ok(mu);
        }
        // Certificate failed: solve the block fully and restart the continuation from there.
        let k = DMatrix::from_row_slice(n, n, &self.k);
        let t = DMatrix::from_row_slice(n, n, &self.t);
        let eig = symmetric_pencil(&k, &t, "linear stability")?;
        self.x.copy_from_slice(eig.vectors.column(0).as_slice());
        Ok(eig.values[0])
    }
}

/// Growth rates about the second mode for many $\lambda$ at one $L_y$.
///
/// Everything but $T$'s $1/\lambda$ is fixed: the blocks, the tangent spaces, $K_r$, $G_r$, and
/// (by Sylvester's law) which blocks can be unstable. Per $\lambda$ only the unstable blocks are
/// solved, for their smallest eigenvalue only, by Rayleigh-quotient iteration started from the
/// mode of the most negative stiffness (the same start for every $\lambda$, so results do not
/// depend on the order or split of a sweep) and certified by a Cholesky factorization; nothing is
/// allocated per $\lambda$. Written here because no eigen-solver crate offers a certified extreme
/// eigenvalue of a small definite pencil without a full decomposition.
#[derive(Clone, Debug)]
pub struct GrowthRates {
    blocks: Vec<UnstableBlock>,
    sheet: f64,
}

impl GrowthRates {
    /// Prepare for the chamber height of `added`.
    pub fn new(added: &AddedMass) -> Result<GrowthRates, Error> {
        let c = added.coefficients();
        let v = DVector::from_column_slice(c.v());
        let cc = DVector::from_column_slice(c.c());
        GrowthRates::from_parts(&v, &cc, added.g())
    }

    fn from_parts(
        v: &DVector<f64>,
        cdiag: &DVector<f64>,
        g: &DMatrix<f64>,
    ) -> Result<GrowthRates, Error> {
        let n = v.len();
        if n < 2 {
            return Err(too_few_modes(n));
        }
        let about = About::Second;
        let a0 = about.base_amplitudes(n, 1.0);
        let c_full: Vec<f64> = (0..n).map(|i| cdiag[i] * a0[i]).collect();
        let k_full: Vec<f64> = (0..n).map(|i| v[i] - about.fx() * cdiag[i]).collect();
        let mut out = Vec::new();
        for (_, idx) in blocks(&c_full) {
            let c = DVector::from_iterator(idx.len(), idx.iter().map(|&i| c_full[i]));
            let kd = DVector::from_iterator(idx.len(), idx.iter().map(|&i| k_full[i]));
            let z = tangent_of(&c);
            if z.ncols() == 0 {
                continue;
            }
            let kr = z.transpose() * DMatrix::from_diagonal(&kd) * &z;
            if kr.clone().cholesky().is_some() {
                continue;
            }
            let gr = z.transpose() * g.select_rows(&idx).select_columns(&idx) * &z;
            let nb = z.ncols();
            let row_major = |m: &DMatrix<f64>| {
                (0..nb)
                    .flat_map(|i| (0..nb).map(move |j| (i, j)))
                    .map(|(i, j)| m[(i, j)])
                    .collect::<Vec<f64>>()
            };
            let negative: Vec<usize> = (0..nb).filter(|&i| kr[(i, i)] < 0.0).collect();
            let diagonal = (0..nb).all(|i| (0..nb).all(|j| i == j || kr[(i, j)] == 0.0));
            out.push(UnstableBlock {
                n: nb,
                secular: (diagonal && negative.len() == 1).then(|| negative[0]),
                k: row_major(&kr),
                g: row_major(&gr),
                x: vec![0.0; nb],
                t: vec![0.0; nb * nb],
                a: vec![0.0; nb * nb],
                rhs: vec![0.0; nb],
            });
        }
        Ok(GrowthRates {
            blocks: out,
            sheet: fluttering_derive::sheet_mass().to_f64(),
        })
    }

    /// $\sigma(\lambda)$; `lambda` must be finite and > 0.
    pub fn at(&mut self, lambda: f64) -> Result<f64, Error> {
        let lambda = crate::params::positive("lambda", lambda)?;
        let mut best = 0.0f64;
        for b in &mut self.blocks {
            best = best.max(-b.smallest(lambda, self.sheet)?);
        }
        Ok(best.sqrt())
    }
}

/// $\sigma = \sqrt3\pi^2/\sqrt{1 + 8L_y/(\pi^2\lambda)}$: the $N = 2$ growth rate about the
/// second mode (eq. growth-rate-2nd-app).
pub fn growth_rate_n2(lambda: f64, ly: f64) -> f64 {
    let sigma = 3f64.sqrt() * PI * PI / (1.0 + 8.0 * ly / (PI * PI * lambda)).sqrt();
    claimed(ids::GROWTH_RATE_N2, sigma)
}

/// Limits of eq. growth-rate-2nd-app: $\sqrt3\pi^2$ for $\lambda/L_y \gg 1$ and
/// $\sqrt{3\pi^6/8}(\lambda/L_y)^{1/2}$ for $\lambda/L_y \ll 1$ (sec. LS-2nd-mode).
pub fn growth_rate_limits(lambda: f64, ly: f64) -> (f64, f64) {
    (
        claimed(ids::GROWTH_RATE_SOLID, 3f64.sqrt() * PI * PI),
        claimed(
            ids::GROWTH_RATE_FLUID,
            (3.0 * PI.powi(6) / 8.0).sqrt() * (lambda / ly).sqrt(),
        ),
    )
}

/// $\omega = 2\sqrt3\pi^2/\sqrt{1 + \frac{128}{9\pi^3}\frac{\tanh(\pi L_y/2)}{\lambda}}$: the
/// $N = 2$ frequency about the first mode (eq. omega-1st-mode-N2).
pub fn frequency_n2(lambda: f64, ly: f64) -> f64 {
    let omega = 2.0 * 3f64.sqrt() * PI * PI
        / (1.0 + 128.0 / (9.0 * PI.powi(3)) * (PI * ly / 2.0).tanh() / lambda).sqrt();
    claimed(ids::FREQUENCY_N2, omega)
}

/// Limits of eq. omega-1st-mode-N2: $2\sqrt3\pi^2$ and
/// $\sqrt{27\pi^7/32}\,[\lambda/\tanh(\pi L_y/2)]^{1/2}$.
pub fn frequency_limits(lambda: f64, ly: f64) -> (f64, f64) {
    (
        claimed(ids::FREQUENCY_SOLID, 2.0 * 3f64.sqrt() * PI * PI),
        claimed(
            ids::FREQUENCY_FLUID,
            (27.0 * PI.powi(7) / 32.0).sqrt() * (lambda / (PI * ly / 2.0).tanh()).sqrt(),
        ),
    )
}

/// $\beta = 2\lambda/(\sigma^2 L_y)$ (eq. compressibility-N2).
pub fn compressibility_n2(lambda: f64, sigma: f64, ly: f64) -> f64 {
    claimed(ids::COMPRESSIBILITY_N2, 2.0 * lambda / (sigma * sigma * ly))
}

/// Limits of eq. compressibility-N2 with eq. growth-rate-2nd-app: $2\lambda/(3\pi^4 L_y)$
/// (solid-dominated) and $16/(3\pi^6)$ (fluid-dominated), and the quasi-static
/// $(3+\pi^2)/(24\pi^4)$ of eq. asym-branch-static-2 (sec. LS-2nd-mode).
pub fn compressibility_limits(lambda: f64, ly: f64) -> (f64, f64, f64) {
    (
        claimed(
            ids::COMPRESSIBILITY_SOLID,
            2.0 * lambda / (3.0 * PI.powi(4) * ly),
        ),
        claimed(ids::COMPRESSIBILITY_FLUID, 16.0 / (3.0 * PI.powi(6))),
        claimed(
            ids::COMPRESSIBILITY_STATIC,
            (3.0 + PI * PI) / (24.0 * PI.powi(4)),
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Chamber, Truncation};

    #[test]
    fn continuation_matches_the_full_eigen_solve() {
        for n in [3, 8, 33] {
            let tr = Truncation::new(n).unwrap();
            let added = AddedMass::new(fluttering_derive::Coefficients::new(tr), 2.0).unwrap();
            let mut sweep = GrowthRates::new(&added).unwrap();
            for lambda in crate::sampling::logspace(1e-3, 1e3, 40) {
                let m = ModalMatrices::from_added_mass(&added, Chamber::new(lambda, 2.0).unwrap());
                let full = Spectrum::new(&m, About::Second, Excess::new(0.01).unwrap()).unwrap();
                let sigma = full.principal().unwrap().sigma.re;
                let fast = sweep.at(lambda).unwrap();
                assert!(
                    (fast - sigma).abs() <= 1e-12 * sigma,
                    "N={n} lambda={lambda}: {fast} vs {sigma}"
                );
            }
        }
    }

    fn matrices(n: usize, lambda: f64, ly: f64) -> ModalMatrices {
        ModalMatrices::new(
            Truncation::new(n).unwrap(),
            Chamber::new(lambda, ly).unwrap(),
        )
    }

    #[test]
    fn n2_growth_rate_and_frequency_from_the_characteristic_polynomial() {
        // N = 2 about mode 2: the tangent space is e_1 alone, so det(K_11 - mu T_11) = 0 gives
        // mu = K_11/T_11; about mode 1: mu = K_22/T_22. These are the 1x1 characteristic roots.
        let delta = Excess::new(0.01).unwrap();
        for (lambda, ly) in [(0.01, 2.0), (1.0, 0.5), (100.0, 5.0)] {
            let m = matrices(2, lambda, ly);
            let s = Spectrum::new(&m, About::Second, delta).unwrap();
            let k11 = m.v()[0] - 4.0 * PI * PI * m.c()[0];
            let mu = k11 / m.t()[(0, 0)];
            let p = s.principal().unwrap();
            assert!((p.mu - mu).abs() <= 1e-13 * mu.abs());
            assert_eq!(p.class, Parity::Odd);
            assert!((fields::sheet_height(&p.amplitudes, 0.5) - 1.0).abs() < 1e-14);
            assert!(p.fx_bar.abs() < 1e-12);
            let s1 = Spectrum::new(&m, About::First, delta).unwrap();
            let k22 = m.v()[1] - PI * PI * m.c()[1];
            let mu1 = k22 / m.t()[(1, 1)];
            let p1 = s1.principal().unwrap();
            assert!((p1.mu - mu1).abs() <= 1e-13 * mu1);
            assert_eq!(p1.class, Parity::Even);
            assert!((growth_rate(&m).unwrap() - (-mu).sqrt()).abs() < 1e-12 * (-mu).sqrt());
            assert!((growth_rate_n2(lambda, ly) - (-mu).sqrt()).abs() < 1e-12 * (-mu).sqrt());
        }
    }

    #[test]
    fn eigenvectors_solve_the_bordered_system() {
        // (K - mu T) x - c F_bar = 0 and c^T x = 0 in full coordinates, for every mode.
        let delta = Excess::new(0.01).unwrap();
        let m = matrices(9, 0.1, 2.0);
        for about in [About::First, About::Second] {
            let s = Spectrum::new(&m, about, delta).unwrap();
            assert_eq!(s.modes().len(), 8);
            let n = 9;
            let a0 = about.base_amplitudes(n, 0.01);
            for mode in s.modes() {
                let x = DVector::from_column_slice(&mode.amplitudes);
                let mut r = -(m.t() * &x) * mode.mu;
                for i in 0..n {
                    r[i] +=
                        (m.v()[i] - about.fx() * m.c()[i]) * x[i] - m.c()[i] * a0[i] * mode.fx_bar;
                }
                let scale = m.v()[n - 1] * x.amax();
                assert!(r.amax() <= 1e-11 * scale, "residual {:e}", r.amax());
                let cx: f64 = (0..n).map(|i| m.c()[i] * a0[i] * x[i]).sum();
                assert!(cx.abs() <= 1e-12 * x.amax());
            }
        }
    }

    #[test]
    fn compressibility_is_two_lambda_over_sigma_squared_ly_for_any_n() {
        // p_bar = sigma^2 a0 L_y/lambda and v = 2 a0 (a0 = sum W(n,0) A_n), so beta = 2 lambda/(sigma^2 L_y)
        // holds beyond N = 2; the fields route (quadrature of phi) must agree.
        let delta = Excess::new(0.01).unwrap();
        for (n, lambda, ly) in [(2, 0.1, 2.0), (8, 0.1, 2.0), (8, 100.0, 1.0)] {
            let m = matrices(n, lambda, ly);
            let s = Spectrum::new(&m, About::Second, delta).unwrap();
            let p = s.principal().unwrap();
            let beta = compressibility(&m, p).unwrap();
            let closed = 2.0 * lambda / (-p.mu * ly);
            assert!(
                (beta - closed).abs() <= 1e-12 * closed,
                "{beta} vs {closed}"
            );
            let s1 = Spectrum::new(&m, About::First, delta).unwrap();
            assert!(compressibility(&m, s1.principal().unwrap()).is_none());
        }
    }
}
