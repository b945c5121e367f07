//! Gauss-Legendre collocation for stiff, undamped second-order systems $\ddot q = F(q, \dot q)$.
//!
//! The $s$-stage Gauss method (order $2s$) is A-stable and symplectic, and it conserves every
//! quadratic first integral of the system to the Newton tolerance (Hairer, Lubich & Wanner,
//! *Geometric Numerical Integration*, sec. II.1.3 and IV.2.1). Its step is therefore set by the
//! accuracy of the slow motion, not by the stiffest mode: a mode with $h\omega \gg 1$ keeps its
//! (small) amplitude, since $|R(i\omega h)| = 1$, and only its phase is wrong.
//!
//! The stage equations are solved for the stage displacements $Z_i = Q_i - q_0$,
//! $Z = hc\,\dot q_0 + h^2A^2F(Q, \dot Q)$ with $\dot Q = \dot q_0 + h^{-1}A^{-1}(Z - hc\,\dot q_0)$,
//! by simplified Newton with the Jacobian $\partial F/\partial q \approx -M$
//! frozen, $M$ supplied by the system in its own blocks (the small-amplitude model: the parity
//! blocks of $T^{-1}(V - F_xC)$). The iteration matrix $I + h^2A^2\otimes M$ is factored once
//! per block and kept while the iteration contracts fast; it is refactored at the current
//! state when it contracts slowly or the step changes. A block given as a symmetric-definite
//! pencil ($M = T^{-1}K$, the small-amplitude model's) is diagonalized, $KX = TXD$, which splits
//! the matrix into one $s \times s$ system per eigenvalue (measured at N = 256: the run
//! 0.99 -> 0.55 s); any other block by faer's partial-pivoting LU of the whole matrix. A system may
//! add the rank-one rest of its Jacobians ([`RankOne`]; the small-amplitude model: the
//! dependence of $F_x$ on $q$ and $\dot q$, which couples the parity blocks), applied by the
//! Woodbury identity: the iteration then contracts quadratically (measured at N = 256: the
//! increments 1e-7, 1e-11, 1e-16, three iterations for most steps, 4.7 on average; with the
//! blocks alone a linear rate of 0.02 and 6.3 a step: the run 1.56 -> 1.19 s). The iteration
//! stops when the increment is at round-off (so the invariants hold to about $10^{-15}$), and
//! the predictor is the previous step's stage polynomial extrapolated.
//!
//! Written here because no crate offers a Gauss collocation integrator with a second-order
//! structure, block Jacobians and a step interface: `diffsol` (the Rust anchor for implicit
//! solvers) provides BDF, SDIRK and Radau-type methods for first-order systems $M y' = f(y)$ with
//! sparse or dense Jacobians, but no symplectic method; its methods damp the undamped high modes
//! (BDF, SDIRK are L-stable) and its first-order form doubles the linear systems' size.
//!
//! The step size is the caller's (the dynamics choose it from the growth rate and the tolerance:
//! see [`crate::small::dynamics`]); events are located on the quintic Hermite interpolant of
//! $(q, \dot q, \ddot q)$ at both ends of a step and then polished by stepping exactly to them
//! ([`GaussLegendre::trial`]).
//!
//! ```
//! use fluttering_runtime::gauss_legendre::{GaussLegendre, SecondOrder, StiffnessBlock};
//! // q'' = -w^2 q with w = 1e4 (stiff) and w = 1: one step of h = 0.1 each.
//! struct Oscillators;
//! impl SecondOrder for Oscillators {
//!     fn acceleration(&mut self, q: &[f64], _: &[f64], out: &mut [f64]) {
//!         out[0] = -1e8 * q[0];
//!         out[1] = -q[1];
//!     }
//!     fn stiffness(&mut self, _: &[f64], _: &[f64]) -> Vec<StiffnessBlock> {
//!         vec![StiffnessBlock { indices: vec![0, 1], matrix: vec![1e8, 0.0, 0.0, 1.0], pencil: None }]
//!     }
//! }
//! let mut s = GaussLegendre::new(&mut Oscillators, 4, 0.0, &[1e-6, 1.0], &[0.0, 0.0], 1e-14)?;
//! for _ in 0..10 { s.step(&mut Oscillators, 0.1)?; }
//! assert!((s.position()[1] - 1f64.cos()).abs() < 1e-11); // order 8 on the slow mode
//! // The stiff mode keeps its energy (|R(i w h)| = 1) although h w = 1000.
//! let e = 1e8 * s.position()[0].powi(2) + s.velocity()[0].powi(2);
//! assert!((e / 1e-4 - 1.0).abs() < 1e-12);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

use crate::linalg::{faer_call, mul};
use crate::Error;
use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{Mat, MatMut};

/// One diagonal block of the stiffness $M \approx -\partial F/\partial q$: the coordinates it
/// couples and the block itself, row-major.
#[derive(Clone, Debug)]
pub struct StiffnessBlock {
    /// The coordinates of the block, in the system's numbering.
    pub indices: Vec<usize>,
    /// The block, row-major (`indices.len()` squared entries).
    pub matrix: Vec<f64>,
    /// The block as a symmetric-definite pencil, when the system has it ($M = T^{-1}K$): the
    /// iteration matrix is then diagonalized instead of factored (see [`GaussLegendre`]).
    pub pencil: Option<Pencil>,
}

/// $M = T^{-1}K$ for a symmetric $K$ and a symmetric positive definite $T$ (row-major).
#[derive(Clone, Debug)]
pub struct Pencil {
    /// $K$.
    pub k: Vec<f64>,
    /// $T$.
    pub t: Vec<f64>,
}

/// A rank-one part of the Jacobians that the blocks leave out (it may couple them):
/// $\partial F/\partial q = -M + w\,g^T$ and $\partial F/\partial\dot q = w\,d^T$.
#[derive(Clone, Debug)]
pub struct RankOne {
    /// $w$.
    pub w: Vec<f64>,
    /// $g$.
    pub dq: Vec<f64>,
    /// $d$.
    pub dv: Vec<f64>,
}

/// A second-order system $\ddot q = F(q, \dot q)$ with a block-diagonal stiffness.
pub trait SecondOrder {
    /// Writes $F(q, \dot q)$ into `out`.
    fn acceleration(&mut self, q: &[f64], qdot: &[f64], out: &mut [f64]);
    /// The blocks of $M \approx -\partial F/\partial q$ at $(q, \dot q)$; together they cover
    /// every coordinate once.
    fn stiffness(&mut self, q: &[f64], qdot: &[f64]) -> Vec<StiffnessBlock>;
    /// $F$ at `q.len() / n` points at once (stage-major in `q`, `qdot`, `out`, `n` coordinates
    /// each); by default one by one. A system may share work between the points, with the same
    /// result for each as [`SecondOrder::acceleration`].
    fn accelerations(&mut self, n: usize, q: &[f64], qdot: &[f64], out: &mut [f64]) {
        for t in 0..q.len() / n.max(1) {
            let span = t * n..(t + 1) * n;
            self.acceleration(&q[span.clone()], &qdot[span.clone()], &mut out[span]);
        }
    }
    /// The rank-one rest of the Jacobians at $(q, \dot q)$, if the system has one (the Newton
    /// iteration then uses the whole Jacobian: it contracts quadratically, not at the rate of
    /// what the blocks miss).
    fn rank_one(&mut self, _q: &[f64], _qdot: &[f64]) -> Option<RankOne> {
        None
    }
}

/// The Butcher tableau of the $s$-stage Gauss method.
#[derive(Clone, Debug)]
struct Tableau {
    s: usize,
    /// Nodes $c_i$ in (0, 1), ascending.
    c: Vec<f64>,
    /// Weights $b_i$ (read by the tests; the steps use $d$, $e$).
    #[cfg_attr(not(test), allow(dead_code))]
    b: Vec<f64>,
    /// $a_{ij}$, row-major (the velocity part of the iteration matrix).
    a: Vec<f64>,
    /// $(A^2)_{ij}$, row-major.
    aa: Vec<f64>,
    /// $(A^{-1})_{ij}$, row-major.
    ainv: Vec<f64>,
    /// $d = b^TA^{-1}$ and $e = b^TA^{-2}$ (the step's end from the stage displacements).
    d: Vec<f64>,
    e: Vec<f64>,
}

impl Tableau {
    /// The nodes are those of the $s$-point Gauss-Legendre rule on $[0, 1]$ (the project's
    /// `crate::quadrature::unit_rule`), and
    /// $a_{ij} = \int_0^{c_i}\ell_j$ with $\ell_j$ the Lagrange basis on the nodes, integrated
    /// exactly by the same rule on $[0, c_i]$.
    fn new(s: usize) -> Tableau {
        let mut rule = crate::quadrature::unit_rule(s);
        rule.sort_by(|x, y| x.0.total_cmp(&y.0));
        let c: Vec<f64> = rule.iter().map(|r| r.0).collect();
        let b: Vec<f64> = rule.iter().map(|r| r.1).collect();
        let lagrange = |j: usize, t: f64| {
            (0..s)
                .filter(|&m| m != j)
                .map(|m| (t - c[m]) / (c[j] - c[m]))
                .product::<f64>()
        };
        let am = nalgebra::DMatrix::from_fn(s, s, |i, j| {
            rule.iter()
                .map(|&(t, w)| c[i] * w * lagrange(j, c[i] * t))
                .sum::<f64>()
        });
        let ainv = am
            .clone()
            .try_inverse()
            .unwrap_or_else(|| nalgebra::DMatrix::from_element(s, s, f64::NAN));
        let bt = nalgebra::RowDVector::from_row_slice(&b);
        let (dt, aa) = (&bt * &ainv, &am * &am);
        let et = &dt * &ainv;
        let row_major = |m: &nalgebra::DMatrix<f64>| -> Vec<f64> {
            (0..s * s).map(|x| m[(x / s, x % s)]).collect()
        };
        let (a, aa, ainv) = (row_major(&am), row_major(&aa), row_major(&ainv));
        let d: Vec<f64> = dt.iter().copied().collect();
        let e: Vec<f64> = et.iter().copied().collect();
        Tableau {
            s,
            c,
            b,
            a,
            aa,
            ainv,
            d,
            e,
        }
    }
}

/// One block of the iteration matrix $I + h^2A^2\otimes M_b$, ready to solve.
struct Factored {
    indices: Vec<usize>,
    solver: BlockSolver,
}

/// How a block's iteration matrix is solved.
enum BlockSolver {
    /// LU of the whole $sm \times sm$ matrix.
    Lu(PartialPivLu<f64>),
    /// With $M = T^{-1}K = XDX^{-1}$ ($KX = TXD$, $X^TTX = I$, so $X^{-1} = X^TT$) the matrix is
    /// $(I \otimes X)(I + h^2A^2\otimes D)(I \otimes X^{-1})$: one $s \times s$ system per
    /// eigenvalue $d_p$. Two $m \times m$ by $m \times s$ products and $m$ small solves per
    /// iteration instead of an $sm \times sm$ triangular pair, and a symmetric eigen-solve of
    /// size $m$ instead of an LU of size $sm$ (at N = 256, 128 against 512).
    Modal {
        x: nalgebra::DMatrix<f64>,
        x_inv: nalgebra::DMatrix<f64>,
        /// $(I + h^2d_pA^2)^{-1}$ for every $p$, row-major $s \times s$.
        small: Vec<Vec<f64>>,
    },
}

/// The iteration matrix with a system's [`RankOne`]: $J = B - UV^T$, $B$ the blocks' matrix
/// $I + h^2A^2\otimes M$, $U = [h^2A^2\otimes w,\ hA\otimes w]$ and $V = [I\otimes g,\ I\otimes d]$
/// ($2s$ columns), so that $J^{-1} = B^{-1} + Y S^{-1} V^TB^{-1}$ with $Y = B^{-1}U$ and
/// $S = I - V^TY$ (Woodbury): $2s$ more block solves per factorization, $2s$ dot products and a
/// $2s\times2s$ solve per iteration.
struct Woodbury {
    /// $Y$, column by column (stage-major, as the residual).
    y: Vec<Vec<f64>>,
    g: Vec<f64>,
    d: Vec<f64>,
    s_lu: PartialPivLu<f64>,
}

impl std::fmt::Debug for Woodbury {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Woodbury({} columns)", self.y.len())
    }
}

impl Woodbury {
    /// $V^T x$: $g\cdot x_k$ then $d\cdot x_k$ for every stage $k$.
    fn project(&self, x: &[f64], s: usize) -> Vec<f64> {
        project(&self.g, &self.d, x, s)
    }
}

/// [`Woodbury::project`] for the vectors `g` and `d`.
fn project(g: &[f64], d: &[f64], x: &[f64], s: usize) -> Vec<f64> {
    let n = g.len();
    let dot = |u: &[f64], k: usize| -> f64 {
        u.iter()
            .zip(&x[k * n..(k + 1) * n])
            .map(|(a, b)| a * b)
            .sum()
    };
    (0..s)
        .map(|k| dot(g, k))
        .chain((0..s).map(|k| dot(d, k)))
        .collect()
}

impl std::fmt::Debug for Factored {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let how = match self.solver {
            BlockSolver::Lu(_) => "LU",
            BlockSolver::Modal { .. } => "modal",
        };
        write!(f, "Factored({} coordinates, {how})", self.indices.len())
    }
}

/// The modal form of a block's iteration matrix, if the pencil allows it (a failed
/// eigen-solve or a non-finite entry leaves the block to the LU).
fn modal_solver(pencil: &Pencil, m: usize, s: usize, aa: &[f64], h: f64) -> Option<BlockSolver> {
    use nalgebra::DMatrix;
    let (k, t) = (
        DMatrix::from_row_slice(m, m, &pencil.k),
        DMatrix::from_row_slice(m, m, &pencil.t),
    );
    let eig = crate::linalg::symmetric_pencil(&k, &t, "Gauss-Legendre").ok()?;
    let x = eig.vectors;
    let x_inv = x.transpose() * &t;
    let mut small = Vec::with_capacity(m);
    for &d in eig.values.iter() {
        let mat = DMatrix::from_fn(s, s, |i, j| {
            (if i == j { 1.0 } else { 0.0 }) + h * h * d * aa[i * s + j]
        });
        let inv = mat.try_inverse()?;
        small.push((0..s * s).map(|r| inv[(r / s, r % s)]).collect());
    }
    let finite = |a: &DMatrix<f64>| a.iter().all(|v| v.is_finite());
    (finite(&x) && finite(&x_inv) && small.iter().flatten().all(|v: &f64| v.is_finite()))
        .then_some(BlockSolver::Modal { x, x_inv, small })
}

/// The end of a step: time, position, velocity, acceleration.
#[derive(Clone, Debug)]
struct Point {
    t: f64,
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
}

/// The stepper's state: the current point, the previous one (for the interpolant), the last
/// stage displacements (for the predictor), the factored iteration matrix, counters.
#[derive(Debug)]
pub struct GaussLegendre {
    tab: Tableau,
    n: usize,
    /// Newton stops when the increment relative to the state is below this (or at round-off).
    tol: f64,
    now: Point,
    before: Point,
    /// The stage displacements of the last step (stage-major) and its step.
    z: Vec<f64>,
    z_h: f64,
    factored: Vec<Factored>,
    /// The rank-one rest of the iteration matrix, when the system has one.
    woodbury: Option<Woodbury>,
    /// The step the factorization belongs to (0 when none).
    h_factored: f64,
    /// Accepted steps.
    pub steps: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
    /// Factorizations of the iteration matrix.
    pub factorizations: usize,
    /// Newton iterations in all.
    pub iterations: usize,
}

/// The outcome of solving the stage equations for one step (not yet taken).
#[derive(Clone, Debug)]
pub struct Trial {
    /// The step.
    pub h: f64,
    /// Position and velocity at the step's end.
    pub q: Vec<f64>,
    /// Velocity at the step's end.
    pub v: Vec<f64>,
    z: Vec<f64>,
}

/// Newton iterations before the iteration matrix is refactored at the current state.
const MAX_ITERATIONS: usize = 12;
/// A contraction slower than this refactors the matrix at the current state.
const SLOW_CONTRACTION: f64 = 0.25;

impl GaussLegendre {
    /// Start at `(t0, q0, qdot0)` with the `s`-stage method (order `2s`, `s` in 1..=8);
    /// `tol` is the Newton tolerance relative to the size of the state.
    pub fn new(
        f: &mut impl SecondOrder,
        s: usize,
        t0: f64,
        q0: &[f64],
        qdot0: &[f64],
        tol: f64,
    ) -> Result<GaussLegendre, Error> {
        if !(1..=8).contains(&s) {
            return Err(Error::out_of_range(
                "stages",
                s as f64,
                "an integer in 1..=8",
            ));
        }
        if !(tol.is_finite() && tol > 0.0) {
            return Err(Error::out_of_range("tol", tol, "finite and > 0"));
        }
        let n = q0.len();
        if qdot0.len() != n {
            return Err(Error::out_of_range(
                "qdot0",
                qdot0.len() as f64,
                "as long as q0",
            ));
        }
        let mut a = vec![0.0; n];
        f.acceleration(q0, qdot0, &mut a);
        if a.iter().chain(q0).chain(qdot0).any(|x| !x.is_finite()) {
            return Err(Error::NonFinite {
                what: "Gauss-Legendre",
                quantity: "initial state or acceleration",
                t: Some(t0),
            });
        }
        let now = Point {
            t: t0,
            q: q0.to_vec(),
            v: qdot0.to_vec(),
            a,
        };
        let tab = Tableau::new(s);
        Ok(GaussLegendre {
            tab,
            n,
            tol,
            before: now.clone(),
            now,
            z: vec![0.0; s * n],
            z_h: 0.0,
            factored: Vec::new(),
            woodbury: None,
            h_factored: 0.0,
            steps: 0,
            evaluations: 1,
            factorizations: 0,
            iterations: 0,
        })
    }

    /// The current time.
    pub fn t(&self) -> f64 {
        self.now.t
    }

    /// The time at the start of the last step.
    pub fn t_before(&self) -> f64 {
        self.before.t
    }

    /// The current position.
    pub fn position(&self) -> &[f64] {
        &self.now.q
    }

    /// The current velocity.
    pub fn velocity(&self) -> &[f64] {
        &self.now.v
    }

    /// Factor $I + h^2A^2\otimes M_b$ for every block of the stiffness at the current point.
    fn factor(&mut self, f: &mut impl SecondOrder, h: f64, at: &Point) -> Result<(), Error> {
        let s = self.tab.s;
        let blocks = f.stiffness(&at.q, &at.v);
        self.factored.clear();
        for b in blocks {
            let m = b.indices.len();
            let aa = &self.tab.aa;
            if let Some(solver) = b.pencil.as_ref().and_then(|p| modal_solver(p, m, s, aa, h)) {
                self.factored.push(Factored {
                    indices: b.indices,
                    solver,
                });
                continue;
            }
            let mat = Mat::<f64>::from_fn(s * m, s * m, |r, c| {
                let (i, p) = (r / m, r % m);
                let (j, q) = (c / m, c % m);
                let id = if r == c { 1.0 } else { 0.0 };
                id + h * h * aa[i * s + j] * b.matrix[p * m + q]
            });
            if mat.col_iter().any(|col| col.iter().any(|x| !x.is_finite())) {
                return Err(Error::NonFinite {
                    what: "Gauss-Legendre",
                    quantity: "stiffness",
                    t: None,
                });
            }
            self.factored.push(Factored {
                indices: b.indices,
                solver: BlockSolver::Lu(faer_call(|| mat.partial_piv_lu())),
            });
        }
        self.woodbury = None;
        if let Some(r1) = f.rank_one(&at.q, &at.v) {
            let (n, a, aa) = (self.n, self.tab.a.clone(), self.tab.aa.clone());
            let mut y: Vec<Vec<f64>> = Vec::with_capacity(2 * s);
            for (scale, coef) in [(h * h, &aa), (h, &a)] {
                for k in 0..s {
                    let mut col = vec![0.0; s * n];
                    for i in 0..s {
                        let f = scale * coef[i * s + k];
                        for (c, w) in col[i * n..(i + 1) * n].iter_mut().zip(&r1.w) {
                            *c = f * w;
                        }
                    }
                    self.solve_blocks(&mut col);
                    y.push(col);
                }
            }
            let vty: Vec<Vec<f64>> = y
                .iter()
                .map(|col| project(&r1.dq, &r1.dv, col, s))
                .collect();
            let m = Mat::<f64>::from_fn(2 * s, 2 * s, |r, c| {
                (if r == c { 1.0 } else { 0.0 }) - vty[c][r]
            });
            if m.col_iter().all(|col| col.iter().all(|x| x.is_finite())) {
                self.woodbury = Some(Woodbury {
                    y,
                    g: r1.dq,
                    d: r1.dv,
                    s_lu: faer_call(|| m.partial_piv_lu()),
                });
            }
        }
        self.h_factored = h;
        self.factorizations += 1;
        Ok(())
    }

    /// $x \leftarrow B^{-1}x$, block by block (`x` stage-major).
    fn solve_blocks(&self, r: &mut [f64]) {
        let (s, n) = (self.tab.s, self.n);
        for b in &self.factored {
            let m = b.indices.len();
            match &b.solver {
                BlockSolver::Lu(lu) => {
                    let mut x = vec![0.0; s * m];
                    for i in 0..s {
                        for (p, &g) in b.indices.iter().enumerate() {
                            x[i * m + p] = r[i * n + g];
                        }
                    }
                    faer_call(|| {
                        lu.solve_in_place(MatMut::from_column_major_slice_mut(&mut x, s * m, 1))
                    });
                    for i in 0..s {
                        for (p, &g) in b.indices.iter().enumerate() {
                            r[i * n + g] = x[i * m + p];
                        }
                    }
                }
                BlockSolver::Modal { x, x_inv, small } => {
                    // Column i: stage i's coordinates of the block.
                    let rb = nalgebra::DMatrix::from_fn(m, s, |p, i| r[i * n + b.indices[p]]);
                    let mut y = mul(x_inv, &rb);
                    let mut row = vec![0.0; s];
                    for (p, inv) in small.iter().enumerate() {
                        row.iter_mut().enumerate().for_each(|(i, v)| *v = y[(p, i)]);
                        for i in 0..s {
                            y[(p, i)] = (0..s).map(|j| inv[i * s + j] * row[j]).sum();
                        }
                    }
                    let out = mul(x, &y);
                    for i in 0..s {
                        for (p, &g) in b.indices.iter().enumerate() {
                            r[i * n + g] = out[(p, i)];
                        }
                    }
                }
            }
        }
    }

    /// $x \leftarrow J^{-1}x$: the blocks, then the rank-one rest (see [`Woodbury`]).
    fn solve_iteration(&self, r: &mut [f64]) {
        self.solve_blocks(r);
        if let Some(w) = &self.woodbury {
            let mut t = w.project(r, self.tab.s);
            faer_call(|| {
                w.s_lu.solve_in_place(MatMut::from_column_major_slice_mut(
                    &mut t,
                    2 * self.tab.s,
                    1,
                ))
            });
            // A singular S (no system here has one) would give a non-finite correction: the
            // iteration then goes on with the blocks alone.
            if t.iter().all(|c| c.is_finite()) {
                for (col, c) in w.y.iter().zip(&t) {
                    r.iter_mut().zip(col).for_each(|(x, y)| *x += c * y);
                }
            }
        }
    }

    /// The predictor: the last step's collocation polynomial (through its start and its stage
    /// positions) extrapolated to the new stages, as displacements from the current point
    /// (zero displacements, i.e. the current velocity only, at the first step).
    fn predict(&self, h: f64, redo: bool) -> Vec<f64> {
        let (s, n) = (self.tab.s, self.n);
        let c = &self.tab.c;
        let mut out = vec![0.0; s * n];
        if self.z_h == 0.0 {
            for i in 0..s {
                for r in 0..n {
                    out[i * n + r] = h * c[i] * self.now.v[r];
                }
            }
            return out;
        }
        for i in 0..s {
            // The new stage i at t + c_i h, in units of the old step from its start (a redo of
            // the last step starts where it started).
            let tau = if redo { 0.0 } else { 1.0 } + c[i] * h / self.z_h;
            for r in 0..n {
                out[i * n + r] = if redo {
                    0.0
                } else {
                    self.before.q[r] - self.now.q[r]
                };
            }
            for j in 0..s {
                // The Lagrange basis on the nodes {0, c_1, .., c_s} for c_j.
                let l = tau / c[j]
                    * (0..s)
                        .filter(|&m| m != j)
                        .map(|m| (tau - c[m]) / (c[j] - c[m]))
                        .product::<f64>();
                for r in 0..n {
                    out[i * n + r] += l * self.z[j * n + r];
                }
            }
        }
        out
    }

    /// Solve the stage equations of a step `h` from the current point (nothing is taken):
    /// simplified Newton, refactoring when the contraction is slow or the step changed.
    pub fn trial(&mut self, f: &mut impl SecondOrder, h: f64) -> Result<Trial, Error> {
        let start = self.now.clone();
        let refactor = self.h_factored != h;
        self.solve(f, h, start, false, refactor)
    }

    /// Solve the last step again with step `h` from its start (to land on an event): the
    /// present factorization is kept when its step is within 10% of `h`.
    pub fn trial_from_start(&mut self, f: &mut impl SecondOrder, h: f64) -> Result<Trial, Error> {
        let start = self.before.clone();
        let refactor = (self.h_factored - h).abs() > 0.1 * h;
        self.solve(f, h, start, true, refactor)
    }

    fn solve(
        &mut self,
        f: &mut impl SecondOrder,
        h: f64,
        start: Point,
        redo: bool,
        refactor: bool,
    ) -> Result<Trial, Error> {
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::StepSizeTooSmall {
                what: "Gauss-Legendre",
                t: start.t,
            });
        }
        if refactor {
            self.factor(f, h, &start)?;
        }
        let guess = self.predict(h, redo);
        for attempt in 0..2 {
            let mut z = guess.clone();
            if self.newton(f, h, &start, &mut z)? {
                let (q, v) = self.advance(h, &start, &z);
                return Ok(Trial { h, q, v, z });
            }
            if attempt == 0 {
                self.factor(f, h, &start)?;
            }
        }
        Err(Error::NoConvergence {
            what: "Gauss-Legendre",
            quantity: "the stage equations (after a refactorization)",
            t: Some(start.t),
            residual: f64::NAN,
            tolerance: self.tol,
        })
    }

    /// Stage positions and velocities of the stage displacements `z`:
    /// $Q_i = q_0 + Z_i$, $\dot Q_i = \dot q_0 + h^{-1}\sum_j(A^{-1})_{ij}(Z_j - c_jh\dot q_0)$.
    fn stages(&self, h: f64, p: &Point, z: &[f64], q: &mut [f64], v: &mut [f64]) {
        let (s, n, tab) = (self.tab.s, self.n, &self.tab);
        for i in 0..s {
            for r in 0..n {
                let mut y = 0.0;
                for j in 0..s {
                    y += tab.ainv[i * s + j] * (z[j * n + r] - tab.c[j] * h * p.v[r]);
                }
                q[i * n + r] = p.q[r] + z[i * n + r];
                v[i * n + r] = p.v[r] + y / h;
            }
        }
    }

    /// Simplified Newton on the stage displacements for
    /// $G(Z) = Z - h c\,\dot q_0 - h^2A^2F(Q, \dot Q) = 0$; `false` when it does not contract
    /// fast enough with the present factorization. The unknowns are displacements, not
    /// accelerations, so that a stiff mode's large $h^2F$ never enters the step's end by a
    /// cancellation (Hairer & Wanner, *Solving ODEs II*, sec. IV.8).
    fn newton(
        &mut self,
        f: &mut impl SecondOrder,
        h: f64,
        p: &Point,
        z: &mut [f64],
    ) -> Result<bool, Error> {
        let (s, n) = (self.tab.s, self.n);
        let mut q = vec![0.0; s * n];
        let mut v = vec![0.0; s * n];
        let mut fq = vec![0.0; s * n];
        let mut r = vec![0.0; s * n];
        let mut previous = f64::INFINITY;
        // The size of the state the tolerance is relative to: the position's; at a position of
        // exactly zero (a start at rest position with a velocity) the step's displacement, which
        // the stage increments are measured against (with MIN_POSITIVE there, no step from
        // q = 0 converged: found by the integrator harness).
        let q_size = p.q.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let scale = if q_size > 0.0 {
            q_size
        } else {
            h * p.v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
        }
        .max(f64::MIN_POSITIVE);
        let aa = &self.tab.aa;
        for it in 0..MAX_ITERATIONS {
            self.stages(h, p, z, &mut q, &mut v);
            f.accelerations(n, &q, &v, &mut fq);
            for i in 0..s {
                for j in 0..n {
                    let acc: f64 = (0..s).map(|m| aa[i * s + m] * fq[m * n + j]).sum();
                    r[i * n + j] = -(z[i * n + j] - self.tab.c[i] * h * p.v[j] - h * h * acc);
                }
            }
            self.evaluations += s;
            self.iterations += 1;
            if r.iter().any(|x| !x.is_finite()) {
                return Err(Error::NonFinite {
                    what: "Gauss-Legendre",
                    quantity: "stage",
                    t: Some(p.t),
                });
            }
            // delta = J^-1 (-G): the blocks' (I + h^2 A^2 (x) M)^-1 and the rank-one rest.
            self.solve_iteration(&mut r);
            let size = r.iter().fold(0.0f64, |m, x| m.max(x.abs())) / scale;
            z.iter_mut().zip(&r).for_each(|(z, d)| *z += d);
            // Converged: the increment is at the tolerance, or at round-off (it stopped falling
            // after reaching a few ulps).
            if size <= self.tol || (size <= 1e3 * f64::EPSILON && size >= 0.5 * previous) {
                return Ok(true);
            }
            if it >= 2 && size > SLOW_CONTRACTION * previous && size > 1e3 * f64::EPSILON {
                return Ok(false);
            }
            previous = size;
        }
        Ok(false)
    }

    /// The step's end from its stage displacements: with $W_j = Z_j - c_jh\dot q_0$,
    /// $q_1 = q_0 + h\dot q_0 + \sum_j(b^TA^{-1})_jW_j$ and
    /// $\dot q_1 = \dot q_0 + h^{-1}\sum_j(b^TA^{-2})_jW_j$.
    fn advance(&self, h: f64, p: &Point, z: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let (s, n, tab) = (self.tab.s, self.n, &self.tab);
        let mut q = vec![0.0; n];
        let mut v = vec![0.0; n];
        for r in 0..n {
            let (mut x, mut y) = (0.0, 0.0);
            for j in 0..s {
                let w = z[j * n + r] - tab.c[j] * h * p.v[r];
                x += tab.d[j] * w;
                y += tab.e[j] * w;
            }
            q[r] = p.q[r] + h * p.v[r] + x;
            v[r] = p.v[r] + y / h;
        }
        (q, v)
    }

    /// Take a solved trial as the step (with the end state `q, v`, possibly projected by the
    /// caller after the trial).
    pub fn accept(&mut self, f: &mut impl SecondOrder, trial: Trial, q: &[f64], v: &[f64]) {
        let mut a = vec![0.0; self.n];
        f.acceleration(q, v, &mut a);
        self.evaluations += 1;
        let next = Point {
            t: self.now.t + trial.h,
            q: q.to_vec(),
            v: v.to_vec(),
            a,
        };
        self.before = std::mem::replace(&mut self.now, next);
        self.z = trial.z;
        self.z_h = trial.h;
        self.steps += 1;
    }

    /// One step of `h` (solve and accept, without projection).
    pub fn step(&mut self, f: &mut impl SecondOrder, h: f64) -> Result<(), Error> {
        let trial = self.trial(f, h)?;
        let (q, v) = (trial.q.clone(), trial.v.clone());
        self.accept(f, trial, &q, &v);
        Ok(())
    }

    /// The quintic Hermite interpolant of $(q, \dot q, \ddot q)$ at both ends of the last step,
    /// at `t` in it: position into `q`, velocity into `v` (errors $O(h^6)$ and $O(h^5)$).
    pub fn dense(&self, t: f64, q: &mut [f64], v: &mut [f64]) {
        let (p0, p1) = (&self.before, &self.now);
        let h = p1.t - p0.t;
        if h <= 0.0 {
            q.copy_from_slice(&p1.q);
            v.copy_from_slice(&p1.v);
            return;
        }
        let x = (t - p0.t) / h;
        let (x2, x3) = (x * x, x * x * x);
        // The quintic Hermite basis on [0, 1] and its derivatives.
        let h00 = 1.0 - 10.0 * x3 + 15.0 * x3 * x - 6.0 * x3 * x2;
        let h10 = x - 6.0 * x3 + 8.0 * x3 * x - 3.0 * x3 * x2;
        let h20 = 0.5 * x2 - 1.5 * x3 + 1.5 * x3 * x - 0.5 * x3 * x2;
        let h01 = 10.0 * x3 - 15.0 * x3 * x + 6.0 * x3 * x2;
        let h11 = -4.0 * x3 + 7.0 * x3 * x - 3.0 * x3 * x2;
        let h21 = 0.5 * x3 - x3 * x + 0.5 * x3 * x2;
        let d00 = -30.0 * x2 + 60.0 * x3 - 30.0 * x3 * x;
        let d10 = 1.0 - 18.0 * x2 + 32.0 * x3 - 15.0 * x3 * x;
        let d20 = x - 4.5 * x2 + 6.0 * x3 - 2.5 * x3 * x;
        let d01 = -d00;
        let d11 = -12.0 * x2 + 28.0 * x3 - 15.0 * x3 * x;
        let d21 = 1.5 * x2 - 4.0 * x3 + 2.5 * x3 * x;
        for r in 0..self.n {
            q[r] = h00 * p0.q[r]
                + h * (h10 * p0.v[r] + h * h20 * p0.a[r])
                + h01 * p1.q[r]
                + h * (h11 * p1.v[r] + h * h21 * p1.a[r]);
            v[r] = (d00 * p0.q[r] + d01 * p1.q[r]) / h
                + d10 * p0.v[r]
                + h * d20 * p0.a[r]
                + d11 * p1.v[r]
                + h * d21 * p1.a[r];
        }
    }

    /// Replace the current point (after a projection by the caller).
    pub fn replace_state(&mut self, f: &mut impl SecondOrder, q: &[f64], v: &[f64]) {
        self.now.q.copy_from_slice(q);
        self.now.v.copy_from_slice(v);
        f.acceleration(q, v, &mut self.now.a);
        self.evaluations += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// $\ddot q = -\omega^2 q$ for several $\omega$ (diagonal).
    struct Diagonal(Vec<f64>);
    impl SecondOrder for Diagonal {
        fn acceleration(&mut self, q: &[f64], _: &[f64], out: &mut [f64]) {
            for i in 0..q.len() {
                out[i] = -self.0[i] * q[i];
            }
        }
        fn stiffness(&mut self, _: &[f64], _: &[f64]) -> Vec<StiffnessBlock> {
            let n = self.0.len();
            let mut m = vec![0.0; n * n];
            for i in 0..n {
                m[i * n + i] = self.0[i];
            }
            vec![StiffnessBlock {
                indices: (0..n).collect(),
                matrix: m,
                pencil: None,
            }]
        }
    }

    #[test]
    fn tableau_is_the_gauss_method() {
        // s = 2: c = 1/2 -+ sqrt3/6, a = [[1/4, 1/4 - sqrt3/6], [1/4 + sqrt3/6, 1/4]].
        let t = Tableau::new(2);
        let r = 3f64.sqrt() / 6.0;
        let want = [0.25, 0.25 - r, 0.25 + r, 0.25];
        for (a, w) in t.a.iter().zip(want) {
            assert!((a - w).abs() < 1e-15, "{a} {w}");
        }
        assert!((t.c[0] - (0.5 - r)).abs() < 1e-15);
        assert!((t.b[0] - 0.5).abs() < 1e-15 && (t.b[1] - 0.5).abs() < 1e-15);
        // Simplifying conditions C(s): sum_j a_ij c_j^(q-1) = c_i^q / q, for s = 6.
        let t = Tableau::new(6);
        for i in 0..6 {
            for q in 1..=6 {
                let lhs: f64 = (0..6).map(|j| t.a[i * 6 + j] * t.c[j].powi(q - 1)).sum();
                assert!((lhs - t.c[i].powi(q) / q as f64).abs() < 1e-14);
            }
        }
    }

    /// The global error at t = 1 of q'' = -q from q = 1 falls as h^(2s).
    #[test]
    fn order_is_2s() {
        for s in [2usize, 3, 4] {
            let err = |steps: usize| {
                let mut f = Diagonal(vec![1.0]);
                let mut g = GaussLegendre::new(&mut f, s, 0.0, &[1.0], &[0.0], 1e-16).unwrap();
                for _ in 0..steps {
                    g.step(&mut f, 2.0 / steps as f64).unwrap();
                }
                (g.position()[0] - 2f64.cos()).abs()
            };
            let (e1, e2) = (err(4), err(8));
            let order = (e1 / e2).log2();
            assert!(
                (order - 2.0 * s as f64).abs() < 0.3,
                "s = {s}: order {order} ({e1:e}, {e2:e})"
            );
        }
    }

    /// Quadratic invariants: each oscillator's energy to round-off at h w up to 1e4.
    #[test]
    fn energies_conserved_at_any_stiffness() {
        let w2 = vec![1.0, 1e4, 1e8];
        let mut f = Diagonal(w2.clone());
        let q0 = [1.0, 1e-3, 1e-6];
        let mut g = GaussLegendre::new(&mut f, 4, 0.0, &q0, &[0.0; 3], 1e-15).unwrap();
        for _ in 0..100 {
            g.step(&mut f, 0.1).unwrap();
        }
        for i in 0..3 {
            let e = w2[i] * g.position()[i].powi(2) + g.velocity()[i].powi(2);
            let e0 = w2[i] * q0[i] * q0[i];
            assert!(((e - e0) / e0).abs() < 1e-12, "mode {i}: {e} vs {e0}");
        }
    }

    /// $\ddot q = -Kq + w(g\cdot q + d\cdot\dot q)$ with a diagonal $K$ in two 1x1 blocks and a
    /// rank-one rest that couples them (linear: with the whole Jacobian one Newton step solves
    /// the stage equations exactly).
    struct Coupled {
        with_rest: bool,
    }
    const W: [f64; 2] = [0.3, -0.2];
    const G: [f64; 2] = [2.0, 1.5];
    const D: [f64; 2] = [0.4, -0.7];
    impl SecondOrder for Coupled {
        fn acceleration(&mut self, q: &[f64], v: &[f64], out: &mut [f64]) {
            let s = G[0] * q[0] + G[1] * q[1] + D[0] * v[0] + D[1] * v[1];
            out[0] = -4.0 * q[0] + W[0] * s;
            out[1] = -9.0 * q[1] + W[1] * s;
        }
        fn stiffness(&mut self, _: &[f64], _: &[f64]) -> Vec<StiffnessBlock> {
            vec![
                StiffnessBlock {
                    indices: vec![0],
                    matrix: vec![4.0],
                    pencil: None,
                },
                StiffnessBlock {
                    indices: vec![1],
                    matrix: vec![9.0],
                    pencil: None,
                },
            ]
        }
        fn rank_one(&mut self, _: &[f64], _: &[f64]) -> Option<RankOne> {
            self.with_rest.then(|| RankOne {
                w: W.to_vec(),
                dq: G.to_vec(),
                dv: D.to_vec(),
            })
        }
    }

    /// $T\ddot q = -Kq$ with a full symmetric positive definite $T$ and a stiff symmetric $K$,
    /// its block given as the matrix $T^{-1}K$ and, with `pencil`, as the pencil $(K, T)$.
    struct Pencilled {
        pencil: bool,
    }
    const T3: [f64; 9] = [2.0, 0.3, 0.1, 0.3, 1.5, -0.2, 0.1, -0.2, 1.0];
    const K3: [f64; 9] = [4.0, 1.0, 0.0, 1.0, 1e4, 2.0, 0.0, 2.0, 1e6];
    fn t_inv_k() -> nalgebra::DMatrix<f64> {
        let t = nalgebra::DMatrix::from_row_slice(3, 3, &T3);
        t.try_inverse().unwrap() * nalgebra::DMatrix::from_row_slice(3, 3, &K3)
    }
    impl SecondOrder for Pencilled {
        fn acceleration(&mut self, q: &[f64], _: &[f64], out: &mut [f64]) {
            let a = -(t_inv_k() * nalgebra::DVector::from_column_slice(q));
            out.copy_from_slice(a.as_slice());
        }
        fn stiffness(&mut self, _: &[f64], _: &[f64]) -> Vec<StiffnessBlock> {
            let m = t_inv_k();
            vec![StiffnessBlock {
                indices: vec![0, 1, 2],
                matrix: (0..9).map(|r| m[(r / 3, r % 3)]).collect(),
                pencil: self.pencil.then(|| Pencil {
                    k: K3.to_vec(),
                    t: T3.to_vec(),
                }),
            }]
        }
    }

    #[test]
    fn the_modal_solve_agrees_with_the_lu() {
        let run = |pencil: bool| {
            let mut f = Pencilled { pencil };
            let mut g =
                GaussLegendre::new(&mut f, 4, 0.0, &[1.0, 1e-2, 1e-3], &[0.0; 3], 1e-15).unwrap();
            for _ in 0..50 {
                g.step(&mut f, 0.02).unwrap();
            }
            let how = format!("{:?}", g.factored[0]);
            (g.position().to_vec(), g.iterations, how)
        };
        let (q_lu, it_lu, how_lu) = run(false);
        let (q_modal, it_modal, how_modal) = run(true);
        assert!(
            how_lu.contains("LU") && how_modal.contains("modal"),
            "{how_lu}, {how_modal}"
        );
        // The same iteration matrix, two ways: the same iterates to round-off (which can move
        // the stop at round-off by an iteration: measured 100 and 102 in 50 steps).
        assert!(
            it_lu.abs_diff(it_modal) <= it_lu / 20,
            "{it_lu} vs {it_modal} iterations"
        );
        for (a, b) in q_lu.iter().zip(&q_modal) {
            assert!((a - b).abs() < 1e-13 * a.abs().max(1e-6), "{a} vs {b}");
        }
    }

    #[test]
    fn the_rank_one_rest_makes_newton_exact_on_a_linear_system() {
        let run = |with_rest: bool| {
            let mut f = Coupled { with_rest };
            let mut g =
                GaussLegendre::new(&mut f, 4, 0.0, &[1.0, 0.5], &[0.0, 0.2], 1e-15).unwrap();
            for _ in 0..20 {
                g.step(&mut f, 0.05).unwrap();
            }
            (g.iterations as f64 / g.steps as f64, g.position().to_vec())
        };
        let (with, q1) = run(true);
        let (without, q2) = run(false);
        // One iteration solves the linear stage equations, the second sees an increment at
        // round-off; the blocks alone contract at the rate of the coupling (measured: 2 and 5).
        assert!(
            with <= 2.0,
            "{with} iterations a step with the rank-one rest"
        );
        assert!(without >= 3.0, "{without} iterations a step without it");
        // The same solution either way (the iteration matrix changes the path, not the limit).
        for (a, b) in q1.iter().zip(&q2) {
            assert!((a - b).abs() < 1e-13, "{a} vs {b}");
        }
    }

    /// The Hermite interpolant inside a step against the exact solution: errors O(h^6).
    #[test]
    fn dense_output_is_quintic() {
        let err = |h: f64| {
            let mut f = Diagonal(vec![1.0]);
            let mut g = GaussLegendre::new(&mut f, 4, 0.0, &[1.0], &[0.0], 1e-16).unwrap();
            g.step(&mut f, h).unwrap();
            let (mut q, mut v) = ([0.0], [0.0]);
            g.dense(0.37 * h, &mut q, &mut v);
            (
                (q[0] - (0.37 * h).cos()).abs(),
                (v[0] + (0.37 * h).sin()).abs(),
            )
        };
        let (a, b) = (err(0.4), err(0.2));
        assert!((a.0 / b.0).log2() > 5.5, "position {:e} {:e}", a.0, b.0);
        assert!((a.1 / b.1).log2() > 4.5, "velocity {:e} {:e}", a.1, b.1);
    }

    #[test]
    fn bad_input_is_an_error() {
        let mut f = Diagonal(vec![1.0]);
        assert!(GaussLegendre::new(&mut f, 0, 0.0, &[1.0], &[0.0], 1e-14).is_err());
        assert!(GaussLegendre::new(&mut f, 2, 0.0, &[1.0], &[0.0, 1.0], 1e-14).is_err());
        assert!(GaussLegendre::new(&mut f, 2, 0.0, &[f64::NAN], &[0.0], 1e-14).is_err());
        let mut g = GaussLegendre::new(&mut f, 2, 0.0, &[1.0], &[0.0], 1e-14).unwrap();
        assert!(g.step(&mut f, -1.0).is_err());
    }
}
