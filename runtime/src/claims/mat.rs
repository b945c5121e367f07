//! MAT: the modal reduction (sec. small-slope-formulation, appendix lag-derivation).

use super::{entry, Case, Claim, Entry, Rule, Scope};
use crate::closed_form::{claimed, ids};
use crate::small::dynamics::{simulate, Options};
use crate::small::fields::{Flow, Side};
use crate::small::matrices::{modal_lagrangian, ModalMatrices};
use crate::{Coefficients, Error, Truncation};
use std::f64::consts::PI;

const QUAD: Rule = Rule::Identity {
    rtol: 1e-10,
    why: "2-D quadrature run at 1e-13 of the energy scale",
};

pub(super) fn claims() -> Vec<Claim> {
    vec![
        Claim { id: "MAT-1", labels: "TVC-matrices", statement: "W(n,m) equals the integral of sin(pi n x) cos(pi m x) over [0,1]", scope: Scope::Global, run: std::sync::Arc::new(mat1) },
        Claim { id: "MAT-2", labels: "lag11", statement: "the Lagrangian of the modal fields, integrated over the chamber, equals the modal expression", scope: Scope::PerCase, run: std::sync::Arc::new(mat2) },
        Claim { id: "MAT-3", labels: "am-sol, TVC-matrices-1, lag-app2", statement: "a_0, a_m = -c_m make the Lagrangian stationary ('minimize'); substituting them gives eq. lag-app2", scope: Scope::Global, run: std::sync::Arc::new(mat3) },
        Claim { id: "MAT-4", labels: "phi-i-after-min", statement: "the minimizing potentials vanish on y = +-L_y/2 and have no x-velocity there", scope: Scope::Global, run: std::sync::Arc::new(mat4) },
        Claim { id: "MAT-5", labels: "TVC-matrices-1", statement: "T is symmetric positive definite and couples only modes of equal parity", scope: Scope::PerCase, run: std::sync::Arc::new(mat5) },
        Claim { id: "MAT-7", labels: "var-L, var-L1", statement: "the first variation of the action is eq. var-L; with harmonic potentials and the wall conditions it reduces to eq. var-L1", scope: Scope::Global, run: std::sync::Arc::new(|_| super::action::mat7()) },
        Claim { id: "MAT-6", labels: "eom-An", statement: "E = A'TA' + AVA is conserved and C A A = Delta preserved along solutions", scope: Scope::PerCase, run: std::sync::Arc::new(mat6) },
    ]
}

/// $\int_0^1 \sin(\pi n x)\cos(\pi m x)dx$ on pieces of at most one oscillation.
fn w_quadrature(n: usize, m: usize) -> f64 {
    let pieces = (n + m).div_ceil(2).max(1);
    (0..pieces)
        .map(|p| {
            quadrature::double_exponential::integrate(
                |x| (PI * n as f64 * x).sin() * (PI * m as f64 * x).cos(),
                p as f64 / pieces as f64,
                (p + 1) as f64 / pieces as f64,
                1e-16,
            )
            .integral
        })
        .sum()
}

fn mat1(_: &Case) -> Result<Vec<Entry>, Error> {
    let n = 24;
    let c = Coefficients::new(Truncation::new(n)?);
    let w = |i: usize, j: usize| claimed(ids::W, c.w(i, j));
    let (mut worst, mut at) = (0.0f64, (1, 0));
    for i in 1..=n {
        for j in 0..n {
            let d = (w(i, j) - w_quadrature(i, j)).abs();
            if d > worst {
                worst = d;
                at = (i, j);
            }
        }
    }
    let (i, j) = at;
    Ok(vec![entry(
        "MAT-1",
        "TVC-matrices",
        "global",
        &format!("every W(n,m), N = {n}; worst entry W({i},{j}) against split double-exponential quadrature"),
        Rule::Identity { rtol: 1e-12, why: "quadrature at 1e-16 per piece" },
        w(i, j),
        w_quadrature(i, j),
    )
        .route("split double-exponential quadrature of sin(pi n x) cos(pi m x) on pieces of one oscillation")
        .cites(&[ids::W])])
}

/// A test state: amplitudes and velocities with every mode present.
fn test_state(n: usize) -> (Vec<f64>, Vec<f64>) {
    let a = (0..n)
        .map(|i| 0.03 / (1.0 + i as f64).powi(2) * if i % 2 == 0 { 1.0 } else { -0.7 })
        .collect();
    let adot = (0..n)
        .map(|i| 0.5 / (1.0 + i as f64) * if i % 3 == 1 { -1.0 } else { 1.0 })
        .collect();
    (a, adot)
}

/// The general potential of eq. phi-exp (arbitrary $a_m$, $c_m$) and its gradient.
fn phi_general(
    a0: f64,
    am: &[f64],
    cm: &[f64],
    ly: f64,
    x: f64,
    y: f64,
    side: Side,
) -> (f64, [f64; 2]) {
    let s = match side {
        Side::Lower => y + ly / 2.0,
        Side::Upper => y - ly / 2.0,
    };
    let (mut phi, mut u, mut v) = (a0 * s, 0.0, a0);
    for (j, (&a, &c)) in am.iter().zip(cm).enumerate() {
        let k = PI * (j + 1) as f64;
        let (ep, em) = ((k * s).exp(), (-k * s).exp());
        let (cx, sx) = ((k * x).cos(), (k * x).sin());
        phi += cx * (a * ep + c * em);
        u -= k * sx * (a * ep + c * em);
        v += k * cx * (a * ep - c * em);
    }
    (phi, [u, v])
}

/// $\int_0^1\int |\nabla\phi|^2$ over both halves by nested Gauss-Legendre (x: 4M + 24 nodes,
/// y: split at $\pm L_y/4$ and 64 nodes per piece; the integrands are entire).
fn grad_squared(f: &dyn Fn(f64, f64, Side) -> [f64; 2], m: usize, ly: f64) -> f64 {
    let rx = super::numerics::rule(4 * m + 24);
    let ry = super::numerics::rule(64);
    let mut total = 0.0;
    for (side, a, b) in [
        (Side::Lower, -ly / 2.0, -ly / 4.0),
        (Side::Lower, -ly / 4.0, 0.0),
        (Side::Upper, 0.0, ly / 4.0),
        (Side::Upper, ly / 4.0, ly / 2.0),
    ] {
        for &(ty, wy) in &ry {
            let y = a + (b - a) * ty;
            for &(x, wx) in &rx {
                let [u, v] = f(x, y, side);
                total += (b - a) * wy * wx * (u * u + v * v);
            }
        }
    }
    total
}

/// The Lagrangian of eq. lagrangian by quadrature, for modal fields.
#[allow(clippy::too_many_arguments)]
fn lagrangian_by_quadrature(
    case: &Case,
    n: usize,
    m: usize,
    fx: f64,
    a: &[f64],
    adot: &[f64],
    a0: f64,
    am: &[f64],
    cm: &[f64],
) -> f64 {
    let (lambda, ly, delta) = (case.lambda, case.ly, case.delta);
    let sheet = |x: f64| {
        let (mut yt, mut yx, mut yxx) = (0.0, 0.0, 0.0);
        for i in 0..n {
            let k = PI * (i + 1) as f64;
            yt += adot[i] * (k * x).sin();
            yx += a[i] * k * (k * x).cos();
            yxx -= a[i] * k * k * (k * x).sin();
        }
        let (pd, _) = phi_general(a0, am, cm, ly, x, 0.0, Side::Lower);
        let (pu, _) = phi_general(a0, am, cm, ly, x, 0.0, Side::Upper);
        0.5 * yt * yt - 0.5 * yxx * yxx + fx * (0.5 * yx * yx - delta) + (pd - pu) * yt / lambda
    };
    let line = super::numerics::integrate(sheet, 4 * (n + m) + 32);
    let grad = grad_squared(&|x, y, s| phi_general(a0, am, cm, ly, x, y, s).1, m, ly);
    line - grad / (2.0 * lambda)
}

fn mat2(case: &Case) -> Result<Vec<Entry>, Error> {
    let tr = case.truncation()?;
    let (n, m) = (tr.sheet_modes(), tr.fluid_modes());
    let ch = case.chamber()?;
    let coefficients = Coefficients::new(tr);
    let (a, adot) = test_state(n);
    // Arbitrary fluid coefficients of natural size (scaled by the wall exponentials).
    let a0 = 0.37;
    let am: Vec<f64> = (1..=m)
        .map(|j| 0.2 * (-1f64).powi(j as i32) / (j as f64 * (PI * j as f64 * case.ly / 2.0).cosh()))
        .collect();
    let cm: Vec<f64> = (1..=m)
        .map(|j| -0.13 / (j as f64 * (PI * j as f64 * case.ly / 2.0).cosh()))
        .collect();
    let fx = 30.0;
    let label = case.label();
    let modal = modal_lagrangian(&coefficients, ch, case.delta, fx, &a, &adot, a0, &am, &cm);
    let quad = lagrangian_by_quadrature(case, n, m, fx, &a, &adot, a0, &am, &cm);
    // With the minimizing coefficients, the fluid kinetic energy against A'(T - I/4)A'.
    let mm = ModalMatrices::new(tr, ch);
    let q = crate::nalgebra::DVector::from_column_slice(&adot);
    let modal_ef = claimed(ids::T_MATRIX, (q.transpose() * mm.t() * &q)[(0, 0)]) - 0.25 * q.dot(&q);
    let flow = Flow::new(&coefficients, case.ly, &adot);
    let ef = grad_squared(&|x, y, s| flow.velocity(x, y, s), m, case.ly) / (2.0 * case.lambda);
    Ok(vec![
        entry(
            "MAT-2a",
            "lag11",
            &label,
            "modal Lagrangian (arbitrary a_m, c_m, F_x) vs 2-D quadrature of eq. lagrangian",
            QUAD,
            modal,
            quad,
        )
            .route("2-D Gauss-Legendre quadrature of eq. lagrangian over both halves of the chamber (x: 4M + 24 nodes, y: 4 pieces of 64) for the fields of eqs. phi-exp and ysh-exp, with arbitrary a_m, c_m, F_x")
            .cites(&[ids::LAG11]),
        entry(
            "MAT-2b",
            "lag11, am-sol",
            &label,
            "fluid kinetic energy with eq. am-sol: A'(T - I/4)A' vs 2-D quadrature",
            QUAD,
            modal_ef,
            ef,
        )
            .route("2-D Gauss-Legendre quadrature of |grad phi|^2/(2 lambda) of the pointwise potentials of eq. phi-i-after-min")
            .cites(&[ids::T_MATRIX]),
    ])
}

fn mat3(_: &Case) -> Result<Vec<Entry>, Error> {
    let case = Case {
        n: 4,
        lambda: 0.1,
        ly: 2.0,
        ..Case::default()
    };
    let tr = case.truncation()?;
    let (n, m) = (tr.sheet_modes(), tr.fluid_modes());
    let coefficients = Coefficients::new(tr);
    let (a, adot) = test_state(n);
    let zero = vec![0.0; n];
    let flow = Flow::new(&coefficients, case.ly, &adot);
    let a0 = claimed(ids::AM_SOL, flow.a0());
    let am: Vec<f64> = (1..=m).map(|j| claimed(ids::AM_SOL, flow.a(j))).collect();
    let cm: Vec<f64> = am.iter().map(|x| -x).collect();
    let l_full = lagrangian_by_quadrature;
    let l = |a0: f64, am: &[f64], cm: &[f64]| {
        lagrangian_by_quadrature(&case, n, m, 0.0, &zero, &adot, a0, am, cm)
    };
    let base = l(a0, &am, &cm);
    // Central differences in every fluid coefficient (2M + 1 of them), each scaled to its size.
    let (mut grad, mut dmin, mut dmax) = (0.0f64, f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..(2 * m + 1) {
        let scale = if k == 0 {
            a0.abs().max(1e-3)
        } else {
            am[(k - 1) % m].abs().max(1e-6)
        };
        let h = 1e-3 * scale;
        let shifted = |sign: f64| {
            let (mut b0, mut bm, mut bc) = (a0, am.clone(), cm.clone());
            if k == 0 {
                b0 += sign * h;
            } else if k <= m {
                bm[k - 1] += sign * h;
            } else {
                bc[k - 1 - m] += sign * h;
            }
            l(b0, &bm, &bc)
        };
        let (lp, lm) = (shifted(1.0), shifted(-1.0));
        grad = grad.max(((lp - lm) / (2.0 * h) * scale).abs());
        let second = (lp - 2.0 * base + lm) / (h * h) * scale * scale;
        dmin = dmin.min(second);
        dmax = dmax.max(second);
    }
    let label = case.label();
    let mm = ModalMatrices::new(tr, case.chamber()?);
    let q = crate::nalgebra::DVector::from_column_slice(&adot);
    let tqq = claimed(ids::T_MATRIX, (q.transpose() * mm.t() * &q)[(0, 0)]);
    let _ = dmin;
    // Eq. lag-app2: the quadrature Lagrangian at the stationary coefficients, with the sheet
    // displaced and compressed (arbitrary A, F_x), against T A'A' - V A A + F_x C A A - Delta F_x.
    let fx = 30.0;
    let reduced = l_full(&case, n, m, fx, &a, &adot, a0, &am, &cm);
    let p = crate::nalgebra::DVector::from_column_slice(&a);
    let quad_form = |d: &crate::nalgebra::DVector<f64>| p.dot(&d.component_mul(&p));
    let lag_app2 = claimed(
        ids::LAG_APP2,
        (q.transpose() * mm.t() * &q)[(0, 0)] - quad_form(mm.v()) + fx * quad_form(mm.c())
            - case.delta * fx,
    );
    Ok(vec![
        entry("MAT-3a", "am-sol", &label, "gradient of the quadrature Lagrangian in (a_0, a_m, c_m) at eq. am-sol (central differences, scaled)", Rule::Zero { atol: 1e-8 * base.abs(), why: "central differences of a quadratic: round-off eps |L| / h" }, 0.0, grad)
            .route("central differences of the 2-D quadrature Lagrangian in each of the 2M + 1 fluid coefficients")
            .cites(&[ids::AM_SOL]),
        // The paper's "minimize" is the least-action idiom; the stationary point is a maximum in
        // the fluid coefficients (the fluid's kinetic energy enters L with a minus sign: the
        // concavity of Luke-type principles). A note on wording, not a verdict.
        entry("MAT-3b", "am-sol", &label, "nature of the stationary point (note on the word 'minimize'): the largest second difference in the fluid coefficients, negative for a maximum", Rule::Bound, 0.0, dmax)
            .route("second differences of the 2-D quadrature Lagrangian in each fluid coefficient")
            .beyond_the_paper(),
        entry("MAT-3d", "TVC-matrices-1", &label, "the stationary value (A = 0, F_x = 0) equals T A'A'", QUAD, tqq, base)
            .route("the 2-D quadrature Lagrangian at the stationary coefficients, A = 0, F_x = 0")
            .cites(&[ids::T_MATRIX]),
        entry("MAT-3e", "lag-app2", &label, "the stationary value with A != 0, F_x = 30: eq. lag-app2, T A'A' - V A A + F_x C A A - Delta F_x", QUAD, lag_app2, reduced)
            .route("the 2-D quadrature Lagrangian of eq. lagrangian at the stationary coefficients, sheet displaced and compressed")
            .cites(&[ids::LAG_APP2]),
    ])
}

/// MAT-4 by a road that does not assume eq. am-sol: the quadrature Lagrangian is quadratic in
/// the fluid coefficients $\theta = (a_0, a_m, c_m)$, so its stationary point solves
/// $H\theta = -g$ with $g$ and $H$ from central differences at $\theta = 0$ (exact for a
/// quadratic up to round-off); the potentials of eq. phi-exp with that $\theta$ are then
/// evaluated on the walls.
fn mat4(_: &Case) -> Result<Vec<Entry>, Error> {
    let case = Case {
        n: 4,
        lambda: 0.1,
        ly: 2.0,
        ..Case::default()
    };
    let tr = case.truncation()?;
    let (n, m) = (tr.sheet_modes(), tr.fluid_modes());
    let (_, adot) = test_state(n);
    let zero = vec![0.0; n];
    let k = 2 * m + 1;
    let l = |theta: &[f64]| {
        let (am, cm) = theta[1..].split_at(m);
        lagrangian_by_quadrature(&case, n, m, 0.0, &zero, &adot, theta[0], am, cm)
    };
    let h = 0.1;
    let at = |shifts: &[(usize, f64)]| {
        let mut t = vec![0.0; k];
        for &(i, d) in shifts {
            t[i] += d;
        }
        l(&t)
    };
    let l0 = at(&[]);
    let mut g = crate::nalgebra::DVector::zeros(k);
    let mut hess = crate::nalgebra::DMatrix::zeros(k, k);
    for i in 0..k {
        g[i] = (at(&[(i, h)]) - at(&[(i, -h)])) / (2.0 * h);
        hess[(i, i)] = (at(&[(i, h)]) - 2.0 * l0 + at(&[(i, -h)])) / (h * h);
        for j in 0..i {
            let d = (at(&[(i, h), (j, h)]) - at(&[(i, h), (j, -h)]) - at(&[(i, -h), (j, h)])
                + at(&[(i, -h), (j, -h)]))
                / (4.0 * h * h);
            hess[(i, j)] = d;
            hess[(j, i)] = d;
        }
    }
    let theta = hess.lu().solve(&(-g)).ok_or(Error::Singular {
        what: "MAT-4",
        matrix: "Hessian of the quadrature Lagrangian",
    })?;
    let (a0, am, cm) = (
        theta[0],
        &theta.as_slice()[1..=m],
        &theta.as_slice()[m + 1..],
    );
    let ly = case.ly;
    let (mut phi_wall, mut u_wall, mut scale) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..=200 {
        let x = i as f64 / 200.0;
        let up = phi_general(a0, am, cm, ly, x, ly / 2.0, Side::Upper);
        let down = phi_general(a0, am, cm, ly, x, -ly / 2.0, Side::Lower);
        let sheet = phi_general(a0, am, cm, ly, x, 0.0, Side::Lower);
        phi_wall = phi_wall.max(up.0.abs()).max(down.0.abs());
        u_wall = u_wall.max(up.1[0].abs()).max(down.1[0].abs());
        scale = scale.max(sheet.0.abs()).max(sheet.1[1].abs());
    }
    let label = format!("{}, numerically stationary coefficients", case.label());
    let zero = Rule::Zero {
        atol: 1e-9 * scale,
        why: "the stationary point from difference quotients of a quadrature: round-off eps |L|/h^2 ~ 1e-12, amplified by the Hessian's conditioning",
    };
    let route = "the stationary point of the 2-D quadrature Lagrangian found numerically (gradient and Hessian of the quadratic by central differences, one LU solve; eq. am-sol not used), its potentials of eq. phi-exp evaluated at 201 points of each wall";
    Ok(vec![
        entry(
            "MAT-4a",
            "phi-i-after-min",
            &label,
            "max |phi_i| on y = +-L_y/2",
            zero,
            0.0,
            phi_wall,
        )
        .route(route)
        .statement(),
        entry(
            "MAT-4b",
            "phi-i-after-min",
            &label,
            "max |d phi_i/dx| on y = +-L_y/2",
            zero,
            0.0,
            u_wall,
        )
        .route(route)
        .statement(),
    ])
}

fn mat5(case: &Case) -> Result<Vec<Entry>, Error> {
    let mm = ModalMatrices::new(case.truncation()?, case.chamber()?);
    let t = mm.t();
    let n = t.nrows();
    let min_eig = t.clone().symmetric_eigen().eigenvalues.min();
    let mut odd_even = 0.0f64;
    let mut asym = 0.0f64;
    for i in 0..n {
        for k in 0..n {
            if (i + k) % 2 == 1 {
                odd_even = odd_even.max(t[(i, k)].abs());
            }
            asym = asym.max((t[(i, k)] - t[(k, i)]).abs());
        }
    }
    let label = case.label();
    let chol = t.clone().cholesky().is_some();
    Ok(vec![
        entry(
            "MAT-5a",
            "TVC-matrices-1",
            &label,
            &format!(
                "T positive definite: -(smallest eigenvalue) <= 0 (Cholesky {})",
                if chol { "succeeds" } else { "fails" }
            ),
            Rule::Bound,
            0.0,
            -min_eig,
        )
            .route("symmetric eigen-solve of the assembled T (nalgebra), independent of the pencil solver")
            .statement(),
        entry(
            "MAT-5b",
            "TVC-matrices-1",
            &label,
            "T symmetric: max |T_nk - T_kn|",
            Rule::Zero {
                atol: 0.0,
                why: "assembled symmetric by construction; must be exact",
            },
            0.0,
            asym,
        )
            .route("entrywise comparison of the assembled T with its transpose")
            .diagnostic("T is assembled from symmetric products, so it is symmetric by construction"),
        entry(
            "MAT-5c",
            "TVC-matrices-1",
            &label,
            "parity: max |T_nk| over n + k odd",
            Rule::Zero {
                atol: 0.0,
                why: "W(n,m) = 0 for n + m even exactly",
            },
            0.0,
            odd_even,
        )
            .route("the entries of T with n + k odd")
            .diagnostic("the generator's W(n, m) carries the factor 1 - (-1)^(n+m), so odd-even entries are exact zeros by construction"),
    ])
}

fn mat6(case: &Case) -> Result<Vec<Entry>, Error> {
    let mm = ModalMatrices::new(case.truncation()?, case.chamber()?);
    let (s, _) = simulate(&mm, case.initial_volume()?, Options::default())?;
    let label = case.label();
    Ok(vec![
        entry(
            "MAT-6a",
            "eom-An",
            &label,
            "max |E - E0|/E0 up to t_p (DOP853, rtol 1e-12)",
            Rule::Zero {
                atol: 1e-10,
                why: "integration at rtol 1e-12 over the run",
            },
            0.0,
            s.energy_drift,
        )
        .route("DOP853 integration of eq. eom-An (rtol 1e-12), E measured at every step")
        .statement(),
        entry(
            "MAT-6b",
            "eom-An-2",
            &label,
            "max |C A A - Delta|/Delta up to t_p (before each projection)",
            Rule::Zero {
                atol: 1e-12,
                why: "integration at rtol 1e-12, projected each step",
            },
            0.0,
            s.constraint_drift,
        )
        .route(
            "DOP853 integration of eq. eom-An, C A A measured at every step before the projection",
        )
        .statement(),
    ])
}
