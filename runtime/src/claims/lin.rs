//! LIN: linear stability (sec. early-time).

use super::{entry, Case, Claim, Entry, Rule, Scope};
use crate::closed_form::{claimed, ids};
use crate::sampling::logspace;
use crate::small::dynamics::{simulate, Options, Until};
use crate::small::fields;
use crate::small::matrices::{ModalMatrices, Parity};
use crate::small::stability::{self, About, Spectrum};
use crate::{Chamber, Coefficients, Error, Excess, Truncation};
use std::f64::consts::PI;

const EXACT: Rule = Rule::Identity {
    rtol: 1e-10,
    why: "exact identity",
};

pub(super) fn claims() -> Vec<Claim> {
    vec![
        Claim { id: "LIN-1", labels: "lin-eqn-app-epsilon0", statement: "the first and second modes are equilibria (F_x = pi^2, 4 pi^2)", scope: Scope::Global, run: std::sync::Arc::new(lin1) },
        Claim { id: "LIN-2", labels: "growth-rate-2nd-app", statement: "sigma = sqrt(3) pi^2/sqrt(1 + 8 L_y/(pi^2 lambda)) at N = 2; the unstable eigenvector has no even components and F_x-bar = 0", scope: Scope::PerCase, run: std::sync::Arc::new(lin2) },
        Claim { id: "LIN-3", labels: "sigma-2nd-mode", statement: "the N = 8 growth rate is 'almost not visible' apart from N = 2", scope: Scope::Global, run: std::sync::Arc::new(lin3) },
        Claim { id: "LIN-4", labels: "growth-rate-2nd-app", statement: "sigma -> sqrt(3) pi^2 for lambda/L_y >> 1 and sqrt(3 pi^6/8)(lambda/L_y)^(1/2) for << 1", scope: Scope::Global, run: std::sync::Arc::new(lin4) },
        Claim { id: "LIN-5", labels: "eigenfunctions-2nd-mode", statement: "solid-dominated: one mode up to O(1/lambda); fluid-dominated: all odd modes with |A_n/A_1| << 1", scope: Scope::Global, run: std::sync::Arc::new(lin5) },
        Claim { id: "LIN-6", labels: "eigenfunctions-2nd-mode", statement: "the fluid-dominated eigenfunction matches the linear-in-p part of the quasi-static shape", scope: Scope::Global, run: std::sync::Arc::new(lin6) },
        Claim { id: "LIN-7", labels: "compressibility-N2", statement: "beta = 2 lambda/(sigma^2 L_y), limits 2 lambda/(3 pi^4 L_y) and 16/(3 pi^6) = 5.54e-3, quasi-static 5.50e-3", scope: Scope::PerCase, run: std::sync::Arc::new(lin7) },
        Claim { id: "LIN-8", labels: "omega-1st-mode-N2", statement: "omega = 2 sqrt(3) pi^2/sqrt(1 + 128 tanh(pi L_y/2)/(9 pi^3 lambda)); N = 8 'almost does not alter' it; its limits", scope: Scope::PerCase, run: std::sync::Arc::new(lin8) },
        Claim { id: "LIN-9", labels: "LS-2nd-mode (footnote)", statement: "for L_y >> 1 the N = 2 frequency branch is preempted by another branch", scope: Scope::Global, run: std::sync::Arc::new(lin9) },
        Claim { id: "LIN-10", labels: "flow-pressure-1st-mode", statement: "the mean pressure difference vanishes for the lowest first-mode oscillation while it is even", scope: Scope::Global, run: std::sync::Arc::new(lin10) },
        Claim { id: "LIN-11", labels: "flow-pressures-2nd-mode", statement: "the maximum velocity of the fluid is obtained at the sheet's center (lambda = 0.1, N >= 3)", scope: Scope::Global, run: std::sync::Arc::new(lin11) },
        Claim { id: "LIN-12", labels: "flow-pressures-2nd-mode", statement: "the sheet moves upwards towards the higher pressure field", scope: Scope::Global, run: std::sync::Arc::new(lin12) },
        Claim { id: "LIN-14", labels: "flow-pressure-1st-mode", statement: "first mode: the flow's magnitude decreases monotonically towards the far walls, and is largest close to x = 1/2", scope: Scope::Global, run: std::sync::Arc::new(lin14) },
        Claim { id: "LIN-15", labels: "sigma-1st-mode", statement: "omega becomes independent of L_y as the chamber's height increases", scope: Scope::Global, run: std::sync::Arc::new(lin15) },
        Claim { id: "LIN-13", labels: "flow-pressures-2nd-mode", statement: "colour bars at Delta = 0.01, lambda = 0.1, L_y = 2: speed [0.98, 2.94], pressure [-78, 78]", scope: Scope::Global, run: std::sync::Arc::new(lin13) },
        Claim { id: "LIN-16", labels: "flow-pressure-1st-mode", statement: "colour bars of the first-mode oscillation at Delta = 0.01, lambda = 0.1, L_y = 2: speed [5.3, 26.5], pressure [-560, 560]", scope: Scope::Global, run: std::sync::Arc::new(lin16) },
    ]
}

fn matrices(n: usize, lambda: f64, ly: f64) -> Result<ModalMatrices, Error> {
    Ok(ModalMatrices::new(
        Truncation::new(n)?,
        Chamber::new(lambda, ly)?,
    ))
}

pub(super) fn principal(m: &ModalMatrices, about: About) -> Result<stability::Eigenmode, Error> {
    Spectrum::new(m, about, Excess::new(0.01)?)?
        .principal()
        .cloned()
        .ok_or(Error::NoPrincipalMode {
            what: "linear stability",
            about,
        })
}

fn lin1(_: &Case) -> Result<Vec<Entry>, Error> {
    let delta = 0.01;
    let m = matrices(8, 1.0, 2.0)?;
    let mut out = Vec::new();
    for about in [About::First, About::Second] {
        let a0 = about.base_amplitudes(8, delta);
        let residual = (0..8)
            .map(|i| ((m.v()[i] - about.fx() * m.c()[i]) * a0[i]).abs())
            .fold(0.0, f64::max);
        let scale = (0..8).map(|i| (m.v()[i] * a0[i]).abs()).fold(0.0, f64::max);
        let caa: f64 = (0..8).map(|i| m.c()[i] * a0[i] * a0[i]).sum();
        let label = format!("about mode {}", about.mode());
        out.push(
            entry(
                "LIN-1a",
                "lin-eqn-app-epsilon0-1",
                &label,
                "max |(V - F0 C) A0|",
                Rule::Zero {
                    atol: 1e-14 * scale,
                    why: "round-off of V A0",
                },
                0.0,
                residual,
            )
            .route("the residual (V - F0 C) A0 with V and C from the generator's exact tables")
            .cites(&[ids::BUCKLING_LOAD]),
        );
        out.push(entry(
            "LIN-1b",
            "lin-eqn-app-epsilon0-2",
            &label,
            "C A0 A0 = Delta",
            EXACT,
            delta,
            caa,
        )
            .route("C A0 A0 of the base amplitudes")
            .diagnostic("the base amplitudes are normalized by the constraint, so C A0 A0 = Delta holds by construction"));
    }
    Ok(out)
}

fn lin2(case: &Case) -> Result<Vec<Entry>, Error> {
    let label = case.label();
    let m2 = matrices(2, case.lambda, case.ly)?;
    let p2 = principal(&m2, About::Second)?;
    let mn = ModalMatrices::new(case.truncation()?, case.chamber()?);
    let pn = principal(&mn, About::Second)?;
    let n = pn.amplitudes.len();
    let even = Parity::Even
        .indices(n)
        .map(|i| pn.amplitudes[i].abs())
        .fold(0.0, f64::max);
    let odd = Parity::Odd
        .indices(n)
        .map(|i| pn.amplitudes[i].abs())
        .fold(0.0, f64::max);
    Ok(vec![
        entry("LIN-2a", "growth-rate-2nd-app", &label, "sigma (N = 2): closed form against the eigen-solve", EXACT, stability::growth_rate_n2(case.lambda, case.ly), p2.sigma.re)
            .route("eigen-solve of the constraint-projected pencil (general-N code, Cholesky and symmetric eigen-solve, Rayleigh quotient) at N = 2")
            .cites(&[ids::GROWTH_RATE_N2]),
        entry("LIN-2b", "lin-eqn-app", &label, &format!("unstable eigenvector (N = {n}, class {:?}) has no even components: max |even|/max |odd|", pn.class), Rule::Zero { atol: 0.0, why: "the parity blocks decouple exactly" }, 0.0, even / odd)
            .route("the unstable eigenvector's even components")
            .diagnostic("the pencil is solved per parity block, so the odd block's eigenvector has no even components by construction"),
        entry("LIN-2c", "lin-eqn-app", &label, "F_x-bar of the unstable mode (y_hat(1/2) = 1)", Rule::Zero { atol: 1e-12, why: "round-off of c^T (K - mu T) x" }, 0.0, pn.fx_bar.abs())
            .route("c^T (K - mu T) x / c^T c of the eigenvector")
            .statement(),
    ])
}

fn lin3(_: &Case) -> Result<Vec<Entry>, Error> {
    let ly = 2.0;
    let (mut worst, mut at) = (0.0f64, 1.0);
    let added = crate::small::matrices::AddedMass::new(Coefficients::new(Truncation::new(8)?), ly)?;
    let mut rates = stability::GrowthRates::new(&added)?;
    for lambda in logspace(1e-3, 1e3, 61) {
        let s2 = stability::growth_rate_n2(lambda, ly);
        let s8 = rates.at(lambda)?;
        let d = ((s8 - s2) / s2).abs();
        if d > worst {
            worst = d;
            at = lambda;
        }
    }
    let s2 = stability::growth_rate_n2(at, ly);
    let s8 = stability::growth_rate(&matrices(8, at, ly)?)?;
    let s64 = stability::growth_rate(&matrices(64, at, ly)?)?;
    let label = format!("L_y={ly}, worst of 61 lambdas in [1e-3, 1e3]: lambda={at:.4}");
    Ok(vec![
        entry(
            "LIN-3a",
            "sigma-2nd-mode",
            &label,
            "sigma: N = 2 (closed form) vs N = 8 at the largest relative difference",
            Rule::Qualitative,
            s2,
            s8,
        )
            .route("the lambda sweep (Rayleigh-quotient iteration certified by Cholesky, N = 8) over 61 log-spaced lambdas")
            .cites(&[ids::GROWTH_RATE_N2]),
        entry(
            "LIN-3b",
            "sigma-2nd-mode",
            &label,
            "convergence in N: N = 8 vs N = 64 at the same lambda",
            Rule::Qualitative,
            s64,
            s8,
        )
            .route("the same eigen-solve at N = 64")
            .beyond_the_paper(),
    ])
}

fn lin4(_: &Case) -> Result<Vec<Entry>, Error> {
    let ly = 2.0;
    let eig = "eigen-solve of the constraint-projected N = 2 pencil (general-N code)";
    let sigma = |x: f64| stability::growth_rate(&matrices(2, x * ly, ly)?);
    let mut out = super::in_the_limit(
        "N = 2",
        "LIN-4a",
        "LIN-4d",
        "growth-rate-2nd-app",
        "solid-dominated limit sqrt(3) pi^2 vs sigma, x = lambda/L_y -> inf",
        ids::GROWTH_RATE_SOLID,
        eig,
        &[1e3, 1e4, 1e5],
        |x| stability::growth_rate_limits(x * ly, ly).0,
        sigma,
    )?;
    out.extend(super::in_the_limit(
        "N = 2",
        "LIN-4b",
        "LIN-4e",
        "growth-rate-2nd-app",
        "fluid-dominated limit sqrt(3 pi^6/8)(lambda/L_y)^(1/2) vs sigma, x = lambda/L_y -> 0",
        ids::GROWTH_RATE_FLUID,
        eig,
        &[1e-3, 1e-4, 1e-5],
        |x| stability::growth_rate_limits(x * ly, ly).1,
        sigma,
    )?);
    Ok(out)
}

fn ratio_beyond_first(m: &ModalMatrices) -> Result<(f64, f64), Error> {
    let p = principal(m, About::Second)?;
    let a1 = p.amplitudes[0].abs();
    let rest: Vec<f64> = p
        .amplitudes
        .iter()
        .skip(2)
        .step_by(2)
        .map(|a| a.abs() / a1)
        .collect();
    Ok((
        rest.iter().cloned().fold(0.0, f64::max),
        rest.iter().cloned().fold(f64::INFINITY, f64::min),
    ))
}

fn lin5(_: &Case) -> Result<Vec<Entry>, Error> {
    let ly = 2.0;
    // "Up to O(1/lambda)": the largest |A_n/A_1| beyond the first mode falls like
    // lambda^-p with p -> 1, measured along lambda = 1e2 .. 1e5 (the slope of the last pair);
    // the sequence of lambda |A_n/A_1| is printed so its approach to a constant shows.
    let lambdas = [1e2, 1e3, 1e4, 1e5];
    let mut ratios = Vec::new();
    for &lambda in &lambdas {
        ratios.push(ratio_beyond_first(&matrices(8, lambda, ly)?)?.0);
    }
    let k = lambdas.len() - 1;
    let order = -(ratios[k] / ratios[k - 1]).ln() / (lambdas[k] / lambdas[k - 1]).ln();
    let seq: Vec<String> = lambdas
        .iter()
        .zip(&ratios)
        .map(|(l, r)| format!("{l:e}: {:.4}", l * r))
        .collect();
    let (r01, min01) = ratio_beyond_first(&matrices(8, 0.1, ly)?)?;
    Ok(vec![
        entry(
            "LIN-5d",
            "eigenfunctions-2nd-mode",
            "lambda = 1e4 .. 1e5, L_y = 2, N = 8",
            &format!("O(1/lambda): order p of max_n>=3 |A_n/A_1| ~ lambda^-p; lambda max|A_n/A_1| along lambda = {}", seq.join(", ")),
            Rule::Qualitative,
            1.0,
            order,
        )
            .route("eigen-solve of the constraint-projected pencil (general-N code, Cholesky and symmetric eigen-solve, Rayleigh quotient): amplitude ratios along lambda = 1e2 .. 1e5")
            .statement(),
        entry(
            "LIN-5b",
            "eigenfunctions-2nd-mode",
            "lambda=0.1, N=8",
            "every odd mode is excited: -min_odd n>=3 |A_n/A_1| < 0",
            Rule::Bound,
            0.0,
            -min01,
        )
            .route("eigen-solve of the constraint-projected pencil (general-N code, Cholesky and symmetric eigen-solve, Rayleigh quotient): amplitude ratios at lambda = 0.1")
            .statement(),
        entry(
            "LIN-5c",
            "eigenfunctions-2nd-mode",
            "lambda=0.1, N=8",
            "|A_n/A_1| << 1 (read as below 0.1): max_n>=3 |A_n/A_1|",
            Rule::Bound,
            0.1,
            r01,
        )
            .route("eigen-solve of the constraint-projected pencil (general-N code, Cholesky and symmetric eigen-solve, Rayleigh quotient): amplitude ratios at lambda = 0.1")
            .statement(),
    ])
}

fn lin6(_: &Case) -> Result<Vec<Entry>, Error> {
    // Linear-in-p part of eq. asym-branch-static-1: p/(16 pi^4)[2 pi^2 (1-x) x + 1 - cos 2 pi x]
    // (the sqrt term is even in p), normalized to 1 at x = 1/2.
    let q = |x: f64| {
        (2.0 * PI * PI * (1.0 - x) * x + 1.0 - (2.0 * PI * x).cos()) / (PI * PI / 2.0 + 2.0)
    };
    let mut out = Vec::new();
    for lambda in [0.1, 1e-3] {
        let p = principal(&matrices(8, lambda, 2.0)?, About::Second)?;
        let worst = (0..=100)
            .map(|i| i as f64 / 100.0)
            .map(|x| (fields::sheet_height(&p.amplitudes, x) - q(x)).abs())
            .fold(0.0, f64::max);
        out.push(entry(
            "LIN-6",
            "eigenfunctions-2nd-mode",
            &format!("lambda={lambda}, L_y=2, N=8"),
            "eigenfunction vs quasi-static linear shape: 1 + max |y_hat - q| (both 1 at x = 1/2)",
            Rule::Qualitative,
            1.0,
            1.0 + worst,
        )
            .route("eigen-solve of the constraint-projected pencil (general-N code, Cholesky and symmetric eigen-solve, Rayleigh quotient) (N = 8), eigenfunction sampled at 101 points against the linear-in-p part of eq. asym-branch-static-1")
            .statement());
    }
    Ok(out)
}

fn lin7(case: &Case) -> Result<Vec<Entry>, Error> {
    let label = case.label();
    let mn = ModalMatrices::new(case.truncation()?, case.chamber()?);
    let p = principal(&mn, About::Second)?;
    let beta = stability::compressibility(&mn, &p).ok_or(Error::Vanishes {
        what: "LIN-7",
        quantity: "the mean pressure jump",
    })?;
    let sigma = p.sigma.re;
    let mut out = vec![entry(
        "LIN-7a",
        "compressibility-N2",
        &label,
        "beta from the fields (N modes) vs 2 lambda/(sigma^2 L_y) with the same N's sigma",
        EXACT,
        stability::compressibility_n2(case.lambda, sigma, case.ly),
        beta,
    )
        .route("the eigenmode's fields: v_du = 2 int y_hat and the mean pressure jump of its potentials, by Gauss-Legendre (general N)")
        .cites(&[ids::COMPRESSIBILITY_N2])];
    out.push(
        entry(
            "LIN-7b",
            "compressibility-N2",
            &label,
            "beta at N vs the N = 2 closed form",
            Rule::Qualitative,
            stability::compressibility_n2(
                case.lambda,
                stability::growth_rate_n2(case.lambda, case.ly),
                case.ly,
            ),
            beta,
        )
        .route("the eigenmode's fields at N")
        .beyond_the_paper(),
    );
    if case.lambda == 0.1 && case.ly == 2.0 {
        // Global parts, attached to one paper case.
        let (_, fluid, quasi) = stability::compressibility_limits(1e4, 2.0);
        let beta2 = |lambda: f64| -> Result<f64, Error> {
            let m = matrices(2, lambda, 2.0)?;
            stability::compressibility(&m, &principal(&m, About::Second)?).ok_or(Error::Vanishes {
                what: "LIN-7",
                quantity: "the mean pressure jump",
            })
        };
        let fields = "the N = 2 eigenmode's fields: 2 int y_hat and the mean pressure jump by Gauss-Legendre";
        out.extend(super::in_the_limit(
            "N = 2",
            "LIN-7c",
            "LIN-7i",
            "compressibility-N2",
            "solid-dominated limit 2 lambda/(3 pi^4 L_y) vs beta, x = lambda -> inf (L_y = 2)",
            ids::COMPRESSIBILITY_SOLID,
            fields,
            &[1e2, 1e3, 1e4],
            |x| stability::compressibility_limits(x, 2.0).0,
            beta2,
        )?);
        out.extend(super::in_the_limit(
            "N = 2",
            "LIN-7d",
            "LIN-7j",
            "compressibility-N2",
            "fluid-dominated limit 16/(3 pi^6) vs beta, x = lambda -> 0 (L_y = 2)",
            ids::COMPRESSIBILITY_FLUID,
            fields,
            &[1e-4, 1e-5, 1e-6],
            |x| stability::compressibility_limits(x, 2.0).1,
            beta2,
        )?);
        out.push(
            entry(
                "LIN-7e",
                "compressibility-N2",
                "global",
                "16/(3 pi^6) against the printed 5.54e-3",
                Rule::Decimal { unit: 1e-5 },
                claimed(ids::PRINTED_BETA_FLUID, 5.54e-3),
                fluid,
            )
            .route("the closed form 16/(3 pi^6) of compressibility_limits evaluated")
            .cites(&[ids::PRINTED_BETA_FLUID]),
        );
        out.push(
            entry(
                "LIN-7f",
                "asym-branch-static-2",
                "global",
                "quasi-static (3+pi^2)/(24 pi^4) against the printed 5.50e-3",
                Rule::Decimal { unit: 1e-5 },
                claimed(ids::PRINTED_BETA_STATIC, 5.50e-3),
                quasi,
            )
            .route("the closed form (3+pi^2)/(24 pi^4) of compressibility_limits evaluated")
            .cites(&[ids::PRINTED_BETA_STATIC]),
        );
        out.push(
            entry(
                "LIN-7g",
                "compressibility-N2",
                "global",
                "'very close': fluid-dominated limit vs quasi-static value",
                Rule::Qualitative,
                quasi,
                fluid,
            )
            .route("the fluid-dominated limit 16/(3 pi^6) evaluated")
            .cites(&[ids::COMPRESSIBILITY_STATIC]),
        );
        // From a time simulation: dv/dp_bar while the perturbation grows exponentially (N = 2).
        let mm = matrices(2, 0.1, 2.0)?;
        let v0 = crate::InitialVolume::from_ratio(Excess::new(0.01)?, 1e-6)?;
        let s2 = stability::growth_rate_n2(0.1, 2.0);
        let (_, samples) = simulate(
            &mm,
            v0,
            Options {
                until: Until::Time(6.0 / s2),
                record: true,
                ..Options::default()
            },
        )?;
        let pick = |t: f64| {
            samples
                .iter()
                .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
                .cloned()
        };
        if let (Some(a), Some(b)) = (pick(4.0 / s2), pick(6.0 / s2)) {
            out.push(
                entry(
                    "LIN-7h",
                    "compressibility-N2",
                    "lambda=0.1, L_y=2, N=2, v0=1e-6 v_cr",
                    "beta from a simulation: (v(t2) - v(t1))/(p(t2) - p(t1)) at sigma t = 4, 6",
                    Rule::Qualitative,
                    stability::compressibility_n2(0.1, s2, 2.0),
                    (b.v_du - a.v_du) / (b.p_bar - a.p_bar),
                )
                .route(
                    "DOP853 integration of eq. eom-An (N = 2), dense samples at sigma t = 4 and 6",
                )
                .beyond_the_paper(),
            );
        }
    }
    Ok(out)
}

fn lin8(case: &Case) -> Result<Vec<Entry>, Error> {
    let label = case.label();
    let m2 = matrices(2, case.lambda, case.ly)?;
    let p2 = principal(&m2, About::First)?;
    let mn = ModalMatrices::new(case.truncation()?, case.chamber()?);
    let pn = principal(&mn, About::First)?;
    let closed = stability::frequency_n2(case.lambda, case.ly);
    let mut out = vec![
        entry(
            "LIN-8a",
            "omega-1st-mode-N2",
            &label,
            "omega (N = 2): closed form against the eigen-solve",
            EXACT,
            closed,
            p2.sigma.im,
        )
            .route("eigen-solve of the constraint-projected pencil (general-N code, Cholesky and symmetric eigen-solve, Rayleigh quotient) at N = 2")
            .cites(&[ids::FREQUENCY_N2]),
        entry(
            "LIN-8b",
            "omega-1st-mode-N2",
            &label,
            &format!(
                "'almost does not alter': N = 2 closed form vs lowest omega at N = {} (class {:?})",
                case.n, pn.class
            ),
            Rule::Qualitative,
            closed,
            pn.sigma.im,
        )
            .route("eigen-solve of the constraint-projected pencil (general-N code, Cholesky and symmetric eigen-solve, Rayleigh quotient) at N")
            .cites(&[ids::FREQUENCY_N2]),
    ];
    if case.lambda == 100.0 && case.ly == 2.0 {
        let omega2 = |lambda: f64| -> Result<f64, Error> {
            Ok(principal(&matrices(2, lambda, 2.0)?, About::First)?
                .sigma
                .im)
        };
        let eig = "eigen-solve of the constraint-projected N = 2 pencil about the first mode";
        out.extend(super::in_the_limit(
            "N = 2",
            "LIN-8c",
            "LIN-8e",
            "omega-1st-mode-N2",
            "solid-dominated limit 2 sqrt(3) pi^2 vs omega, x = lambda -> inf (L_y = 2)",
            ids::FREQUENCY_SOLID,
            eig,
            &[1e4, 1e5, 1e6],
            |x| stability::frequency_limits(x, 2.0).0,
            omega2,
        )?);
        out.extend(super::in_the_limit(
        "N = 2",
            "LIN-8d",
            "LIN-8f",
            "omega-1st-mode-N2",
            "fluid-dominated limit sqrt(27 pi^7/32)(lambda/tanh(pi L_y/2))^(1/2) vs omega, x = lambda -> 0 (L_y = 2)",
            ids::FREQUENCY_FLUID,
            eig,
            &[1e-4, 1e-5, 1e-6],
            |x| stability::frequency_limits(x, 2.0).1,
            omega2,
        )?);
    }
    Ok(out)
}

/// The class of the lowest first-mode oscillation at (lambda, L_y), N = 8.
fn lowest_class(lambda: f64, ly: f64) -> Result<Parity, Error> {
    Ok(principal(&matrices(8, lambda, ly)?, About::First)?.class)
}

/// Upper end of the search for the class switch.
const SWITCH_SEARCH_MAX: f64 = 1e6;

/// The $L_y$ where the lowest first-mode frequency changes class (bisection in $\ln L_y$ on
/// $[0.5, 10^6]$).
pub(super) fn preemption_height(lambda: f64) -> Result<Option<f64>, Error> {
    let (mut lo, mut hi) = (0.5f64, SWITCH_SEARCH_MAX);
    if lowest_class(lambda, lo)? != Parity::Even || lowest_class(lambda, hi)? == Parity::Even {
        return Ok(None);
    }
    for _ in 0..60 {
        let mid = (lo * hi).sqrt();
        if lowest_class(lambda, mid)? == Parity::Even {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Some((lo * hi).sqrt()))
}

fn lin9(_: &Case) -> Result<Vec<Entry>, Error> {
    let mut out = Vec::new();
    for lambda in [0.1, 1.0, 100.0] {
        let label = format!("lambda={lambda}, N=8");
        match preemption_height(lambda)? {
            Some(ly) => {
                out.push(entry("LIN-9a", "LS-2nd-mode (footnote)", &label, &format!("the lowest frequency switches from the even (N = 2) branch to an odd one at L_y = {ly:.6}: found below the search limit 1e6"), Rule::Bound, SWITCH_SEARCH_MAX, ly)
                    .route("bisection in ln L_y on the class of the lowest first-mode eigenvector (N = 8)")
                    .statement());
            }
            None => out.push(
                entry(
                    "LIN-9a",
                    "LS-2nd-mode (footnote)",
                    &label,
                    "no class switch of the lowest frequency for L_y in [0.5, 1e6]",
                    Rule::Bound,
                    SWITCH_SEARCH_MAX,
                    f64::INFINITY,
                )
                .route(
                    "bisection in ln L_y on the class of the lowest first-mode eigenvector (N = 8)",
                )
                .statement(),
            ),
        }
    }
    Ok(out)
}

fn lin10(_: &Case) -> Result<Vec<Entry>, Error> {
    let mut out = Vec::new();
    let lambda = 0.1;
    let c = Coefficients::new(Truncation::new(8)?);
    let pressure = |ly: f64| -> Result<(f64, f64, Parity), Error> {
        let m = matrices(8, lambda, ly)?;
        let p = principal(&m, About::First)?;
        let accel: Vec<f64> = p.amplitudes.iter().map(|a| -p.mu * a).collect();
        let pbar = fields::mean_pressure_difference(&c, ly, lambda, &accel);
        let scale = accel.iter().map(|a| a.abs()).sum::<f64>() * ly / lambda;
        Ok((pbar, scale, p.class))
    };
    let (pbar, scale, class) = pressure(2.0)?;
    out.push(
        entry(
            "LIN-10a",
            "flow-pressure-1st-mode",
            "lambda=0.1, L_y=2, N=8",
            &format!("|pbar_ud| of the lowest first-mode oscillation (class {class:?})"),
            Rule::Zero {
                atol: 1e-13 * scale,
                why: "round-off of the quadrature",
            },
            0.0,
            pbar.abs(),
        )
        .route("the mean pressure jump of the mode's potentials by Gauss-Legendre (N = 8)")
        .statement(),
    );
    if let Some(ly) = preemption_height(lambda)? {
        let (pbar, scale, class) = pressure(1.5 * ly)?;
        out.push(
            entry(
                "LIN-10b",
                "flow-pressure-1st-mode",
                &format!("lambda=0.1, L_y={:.3}, N=8", 1.5 * ly),
                &format!(
                "past the switch (class {class:?}) pbar_ud no longer vanishes: -|pbar|/scale < 0"
            ),
                Rule::Bound,
                0.0,
                -(pbar.abs() / scale),
            )
            .route("the mean pressure jump of the mode's potentials past the class switch")
            .statement(),
        );
    }
    Ok(out)
}

/// The unstable eigenmode's flow at N = 8 (lambda = 0.1, L_y = 2), normalized y_hat(1/2) = 1:
/// the potentials of the velocity sigma A and of the acceleration sigma^2 A.
fn eigenmode_flow(n: usize) -> Result<(fields::Flow, fields::Flow, f64), Error> {
    let tr = Truncation::new(n)?;
    let m = ModalMatrices::new(tr, Chamber::new(0.1, 2.0)?);
    let p = principal(&m, About::Second)?;
    let sigma = p.sigma.re;
    let c = Coefficients::new(tr);
    let v: Vec<f64> = p.amplitudes.iter().map(|a| sigma * a).collect();
    let acc: Vec<f64> = p.amplitudes.iter().map(|a| sigma * sigma * a).collect();
    Ok((
        fields::Flow::new(&c, 2.0, &v),
        fields::Flow::new(&c, 2.0, &acc),
        sigma,
    ))
}

fn lin11(_: &Case) -> Result<Vec<Entry>, Error> {
    let mut out = Vec::new();
    for n in [3, 8] {
        let (flow, _, _) = eigenmode_flow(n)?;
        let (mut best, mut at) = (0.0f64, (0.0, 0.0));
        for i in 0..=200 {
            for j in 0..=200 {
                let (x, y) = (i as f64 / 200.0, -1.0 + j as f64 / 100.0);
                let side = if y >= 0.0 {
                    fields::Side::Upper
                } else {
                    fields::Side::Lower
                };
                let [u, v] = flow.velocity(x, y, side);
                if u.hypot(v) > best {
                    best = u.hypot(v);
                    at = (x, y);
                }
            }
        }
        let distance = (at.0 - 0.5).hypot(at.1);
        out.push(
            entry("LIN-11", "flow-pressures-2nd-mode", &format!("lambda=0.1, L_y=2, N={n}, 201 x 201 grid"), &format!("distance of the fastest point ({:.3}, {:.3}) from the sheet's center (1/2, 0), at most one grid step", at.0, at.1), Rule::Bound, 0.01, distance)
                .route("the eigenmode's potentials of eq. phi-i-after-min (velocity sigma y_hat) sampled on the whole chamber")
                .statement(),
        );
    }
    Ok(out)
}

/// LIN-14: the first-mode oscillation's flow (figure flow-pressure-1st-mode: Delta = 0.01,
/// lambda = 0.1, L_y = 2; N = 8), sampled on a 201 x 201 grid of the chamber: the largest
/// speed over x at each height must fall as |y| grows towards the walls, on both sides, and
/// the fastest point must lie "close to the centre point x = 1/2" (read as within 0.1 of it
/// in x: the paper says close to, not at).
fn lin14(_: &Case) -> Result<Vec<Entry>, Error> {
    let m = matrices(8, 0.1, 2.0)?;
    let p = principal(&m, About::First)?;
    let flow = fields::Flow::new(&Coefficients::new(Truncation::new(8)?), 2.0, &p.amplitudes);
    let speed = |x: f64, y: f64| {
        let side = if y >= 0.0 {
            fields::Side::Upper
        } else {
            fields::Side::Lower
        };
        let [u, v] = flow.velocity(x, y, side);
        u.hypot(v)
    };
    let xs: Vec<f64> = (0..=200).map(|i| i as f64 / 200.0).collect();
    let (mut rise, mut best, mut at) = (f64::NEG_INFINITY, 0.0f64, 0.5);
    for sign in [1.0, -1.0] {
        let mut last = f64::INFINITY;
        for j in 0..=100 {
            let y = sign * j as f64 / 100.0;
            let (mut top, mut where_) = (0.0f64, 0.5);
            for &x in &xs {
                if speed(x, y) > top {
                    (top, where_) = (speed(x, y), x);
                }
            }
            if top > best {
                (best, at) = (top, where_);
            }
            // Relative rise of the row maximum from one row to the next towards the wall.
            rise = rise.max((top - last) / best.max(1e-300));
            last = top;
        }
    }
    let label = "Delta=0.01, lambda=0.1, L_y=2, N=8, 201 x 201 grid";
    let route =
        "the first-mode eigenmode's potentials of eq. phi-i-after-min sampled on the whole chamber";
    Ok(vec![
        entry("LIN-14a", "flow-pressure-1st-mode", label, "decreases monotonically towards the walls: the largest rise of max_x |u| from one row to the next towards y = +-L_y/2, relative to the fastest speed, <= 0", Rule::Bound, 0.0, rise)
            .route(route)
            .statement(),
        entry("LIN-14b", "flow-pressure-1st-mode", label, &format!("the fastest point (x = {at:.3}) is close to x = 1/2: |x - 1/2| <= 0.1"), Rule::Bound, 0.1, (at - 0.5).abs())
            .route(route)
            .statement(),
    ])
}

/// LIN-15: omega at N = 8 along L_y = 1, 2, 4, 8 (lambda = 0.1, where the fluid matters):
/// the relative change from one doubling of L_y to the next must fall, and be below 1% at the
/// last doubling ("becomes independent"; the N = 2 closed form's tanh(pi L_y/2) predicts
/// 4e-6 there, but the claim is about the solution, not the formula).
fn lin15(_: &Case) -> Result<Vec<Entry>, Error> {
    let mut omegas = Vec::new();
    for ly in [1.0, 2.0, 4.0, 8.0] {
        omegas.push(principal(&matrices(8, 0.1, ly)?, About::First)?.sigma.im);
    }
    let changes: Vec<f64> = omegas
        .windows(2)
        .map(|w| (w[1] / w[0] - 1.0).abs())
        .collect();
    let shrinks = changes.windows(2).all(|w| w[1] < w[0]);
    let seq: Vec<String> = changes.iter().map(|c| format!("{c:.2e}")).collect();
    Ok(vec![entry(
        "LIN-15",
        "sigma-1st-mode",
        "lambda=0.1, L_y = 1, 2, 4, 8, N=8",
        &format!("relative change of omega per doubling of L_y ({}; shrinking: {shrinks}), the last <= 1%", seq.join(", ")),
        Rule::Bound,
        0.01,
        if shrinks { changes[2] } else { f64::INFINITY },
    )
    .route("eigen-solve of the constraint-projected pencil about the first mode (general-N code) at four chamber heights")
    .statement()])
}

fn lin12(_: &Case) -> Result<Vec<Entry>, Error> {
    let (_, accel, _) = eigenmode_flow(8)?;
    // p_i = -phi_i,t/lambda; the sheet's y_hat(1/2) = 1 > 0 grows: it moves up.
    let p = |side| -accel.potential(0.5, 0.0, side) / 0.1;
    let (up, down) = (p(fields::Side::Upper), p(fields::Side::Lower));
    Ok(vec![entry("LIN-12", "flow-pressures-2nd-mode", "lambda=0.1, L_y=2, N=8, x = 1/2", &format!("the rising sheet's center has the higher pressure above it: -(p_u - p_d) <= 0 (p_u = {up:.2}, p_d = {down:.2})"), Rule::Bound, 0.0, -(up - down))
        .route("the eigenmode's pressures -phi_t/lambda on both faces of the sheet at x = 1/2")
        .statement()])
}

/// The extremes of the principal eigenmode's speed and pressure at finite Delta = 0.01,
/// lambda = 0.1, L_y = 2 (the model of the paper's colour bars), on a 99 x 101 grid of the
/// chamber off the base shape by 0.04 (the boundary integral's field is not resolved closer):
/// (slowest, fastest, lowest pressure, highest pressure). About mode 2 the mode grows, about
/// mode 1 it oscillates (the rate is omega); both as normalized by the paper.
fn colour_bar_extremes(about: About) -> Result<(f64, f64, f64, f64), Error> {
    use crate::finite::stability::{FiniteProblem, Kinematics, Resolution};
    let d = Excess::new(0.01)?;
    let problem = FiniteProblem::new(d, 2.0, about, Resolution::STABILITY, Kinematics::Consistent)?;
    let s = problem.at(0.1)?;
    let lx = 1.0 - d.get();
    let mut pts = Vec::new();
    for i in 1..100 {
        for j in 0..=100 {
            let (x, y) = (lx * i as f64 / 100.0, -1.0 + j as f64 / 50.0);
            let base = match about {
                About::Second => d.get().sqrt() / PI * (2.0 * PI * x / lx).sin(),
                About::First => 2.0 * d.get().sqrt() / PI * (PI * x / lx).sin(),
            };
            if (y - base).abs() > 0.04 {
                pts.push((x, y));
            }
        }
    }
    let f = problem.fields(&s, 0.1, &pts);
    let speed = |q: &crate::small::fields::FieldPoint| s.rate * q.u.hypot(q.v);
    let (lo, hi) = f.iter().fold((f64::INFINITY, 0.0f64), |(a, b), q| {
        (a.min(speed(q)), b.max(speed(q)))
    });
    let (plo, phi) = f
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| {
            (a.min(q.p), b.max(q.p))
        });
    Ok((lo, hi, plo, phi))
}

/// One colour-bar check of LIN-13 / LIN-16: the paper's printed value (cited by `cite`) to its
/// last printed digit (`unit`) against ours.
struct ColourBars {
    figure: &'static str,
    cite: &'static str,
    label: &'static str,
    route: &'static str,
}

impl ColourBars {
    fn check(&self, id: &str, what: &str, unit: f64, paper: f64, ours: f64) -> Entry {
        entry(
            id,
            self.figure,
            self.label,
            what,
            Rule::Decimal { unit },
            claimed(self.cite, paper),
            ours,
        )
        .route(self.route)
        .cites(&[self.cite])
    }
}

/// The colour-bar ranges of figure flow-pressures-2nd-mode, from the finite-Delta linear
/// stability (the caption's model) at Delta = 0.01 ([`colour_bar_extremes`]).
fn lin13(_: &Case) -> Result<Vec<Entry>, Error> {
    let (lo, hi, plo, phi) = colour_bar_extremes(About::Second)?;
    let bars = ColourBars {
        figure: "flow-pressures-2nd-mode",
        cite: ids::PRINTED_COLOUR_BARS,
        label: "Delta=0.01, lambda=0.1, L_y=2, finite-Delta Rayleigh-Ritz (32 modes, 160 panels), 9999-point grid off the sheet by 0.04",
        route: "finite-Delta linear stability (elastica base state, boundary-integral fluid), the principal eigenmode's flow sigma grad phi and pressure -(sigma^2/lambda)(phi - phi_ref) on a grid",
    };
    Ok(vec![
        bars.check(
            "LIN-13a",
            "speed colour bar, Low: the paper's 0.98 vs the slowest point",
            0.01,
            0.98,
            lo,
        ),
        bars.check(
            "LIN-13b",
            "speed colour bar, High: the paper's 2.94 vs the fastest point (off the sheet by 0.04)",
            0.01,
            2.94,
            hi,
        ),
        bars.check(
            "LIN-13c",
            "pressure colour bar, High: the paper's 78 vs the largest pressure",
            1.0,
            78.0,
            phi,
        ),
        bars.check(
            "LIN-13d",
            "pressure colour bar, Low: the paper's -78 vs the smallest pressure",
            1.0,
            -78.0,
            plo,
        ),
    ])
}

/// The colour-bar ranges of figure flow-pressure-1st-mode (speed [5.3, 26.5], pressure
/// [-560, 560]) from the finite-Delta linear stability about the first mode at Delta = 0.01,
/// normalized y_hat(1/4) = 1 as the caption says ([`colour_bar_extremes`]).
fn lin16(_: &Case) -> Result<Vec<Entry>, Error> {
    let (lo, hi, plo, phi) = colour_bar_extremes(About::First)?;
    let bars = ColourBars {
        figure: "flow-pressure-1st-mode",
        cite: ids::PRINTED_COLOUR_BARS_FIRST,
        label: "Delta=0.01, lambda=0.1, L_y=2, finite-Delta Rayleigh-Ritz about mode 1 (32 modes, 160 panels), 9999-point grid off the sheet by 0.04",
        route: "finite-Delta linear stability about the first mode (elastica base state, boundary-integral fluid), the lowest oscillation's flow omega grad phi and pressure (omega^2/lambda)(phi - phi_ref) on a grid",
    };
    Ok(vec![
        bars.check(
            "LIN-16a",
            "speed colour bar, Low: the paper's 5.3 vs the slowest point",
            0.1,
            5.3,
            lo,
        ),
        bars.check(
            "LIN-16b",
            "speed colour bar, High: the paper's 26.5 vs the fastest point (off the sheet by 0.04)",
            0.1,
            26.5,
            hi,
        ),
        bars.check(
            "LIN-16c",
            "pressure colour bar, High: the paper's 560 vs the largest pressure",
            10.0,
            560.0,
            phi,
        ),
        bars.check(
            "LIN-16d",
            "pressure colour bar, Low: the paper's -560 vs the smallest pressure",
            10.0,
            -560.0,
            plo,
        ),
    ])
}
