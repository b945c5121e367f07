//! FIN: the finite-excess-length model: Rayleigh–Ritz linear stability (FIN-1, 2, 6) and the
//! nonlinear dynamics (FIN-3..5) of [`crate::finite`], at [`dynamics::Resolution::COARSE`].

use super::dyn_claims::{first_maxima, need, sim};
use super::{entry, Case, Claim, Entry, Rule, Scope};
use crate::closed_form::{claimed, ids};
use crate::finite::dynamics;
use crate::finite::stability::{rayleigh_ritz, Kinematics, Resolution};
use crate::small::dynamics::{Summary, Until};
use crate::small::matrices::ModalMatrices;
use crate::small::stability::About;
use crate::small::{moderate as closed, statics};
use crate::{Chamber, Error, Excess, InitialVolume, Truncation};
use std::f64::consts::PI;

const DELTAS: [f64; 4] = [0.001, 0.01, 0.05, 0.1];
const LAMBDAS: [f64; 4] = [0.01, 0.1, 10.0, 100.0];

pub(super) fn claims() -> Vec<Claim> {
    vec![
        Claim { id: "FIN-1", labels: "sigma-2nd-mode", statement: "growth rate around the second mode increases with Delta at fixed lambda", scope: Scope::Global, run: std::sync::Arc::new(fin1) },
        Claim { id: "FIN-2", labels: "sigma-1st-mode", statement: "first-mode frequency decreases with Delta, strongly for lambda >> 1", scope: Scope::Global, run: std::sync::Arc::new(fin2) },
        Claim { id: "FIN-3", labels: "scaling-sigma-tp", statement: "the nonlinear model's best fit gives c ~ 2.0", scope: Scope::Global, run: std::sync::Arc::new(fin3) },
        Claim { id: "FIN-4", labels: "ysh-half-two-lambda", statement: "the two-mode solution tracks the nonlinear model up to the first maximum", scope: Scope::Global, run: std::sync::Arc::new(fin4) },
        Claim { id: "FIN-5", labels: "energies-Ek-Ef, maximum-ave-pud", statement: "nonlinear energies and pbar at t_p agree with the closed forms", scope: Scope::Global, run: std::sync::Arc::new(fin5) },
        Claim { id: "FIN-6", labels: "bc-fluid-chamber1", statement: "the appendix's linearized kinematic condition (sigma y_hat + phi_x y_x = phi_y) is consistent", scope: Scope::Global, run: std::sync::Arc::new(fin6) },
        Claim { id: "FIN-7", labels: "energy-der-1, energy-der-4", statement: "the fluid's energy changes at the rate int (p_u - p_d) x_t . n_d ds, and the sheet's at minus that rate", scope: Scope::Global, run: std::sync::Arc::new(fin7) },
    ]
}

/// Delta of the paper's nonlinear runs (L_y = 2).
const NONLINEAR_DELTA: f64 = dynamics::PAPER_DELTA;

/// The summary of [`dynamics::paper_run`] at `lambda`, `v_du(0) = ratio v_cr`.
fn nonlinear(lambda: f64, ratio: f64, until: Until) -> Result<Summary, Error> {
    Ok(dynamics::paper_run(lambda, ratio, until, false)?.summary)
}

/// c of eq. scaling-sigma-tp fitted with slope 1 (least squares in ln c) to nonlinear
/// sigma t_p at lambda = 100 over v_du(0)/v_cr in [1e-4, 1e-1], every half decade.
fn fin3(_: &Case) -> Result<Vec<Entry>, Error> {
    let vcr = statics::v_critical(NONLINEAR_DELTA);
    let ratios = crate::sampling::logspace(1e-4, 1e-1, 7);
    // The paper does not say which sigma scales t_p in figure tp-vs-lambda (b): both fits, with
    // the finite-Delta rate of the same basis (FIN-3) and with eq. growth-rate-2nd-app (FIN-3b,
    // the sigma of panel (a)).
    let sigma_n2 = crate::small::stability::growth_rate_n2(100.0, 2.0);
    let runs: Vec<_> = ratios
        .iter()
        .map(|&r| (100.0, r, Until::Peak, false))
        .collect();
    dynamics::prefetch_paper_runs(&runs);
    let (mut fin, mut n2) = (Vec::new(), Vec::new());
    for &r in &ratios {
        let s = nonlinear(100.0, r, Until::Peak)?;
        let log = (NONLINEAR_DELTA.sqrt() / (r * vcr)).ln();
        fin.push(need(s.sigma_t_peak, "t_p")? - log);
        n2.push(sigma_n2 * need(s.t_peak, "t_p")? - log);
    }
    let fit = |logs: &[f64]| {
        let c = (logs.iter().sum::<f64>() / logs.len() as f64).exp();
        let spread = logs.iter().fold(0.0f64, |m, l| m.max((l - c.ln()).abs()));
        (c, spread)
    };
    let ((c_fin, s_fin), (c_n2, s_n2)) = (fit(&fin), fit(&n2));
    let label = "lambda=100, L_y=2, Delta=0.01, nonlinear, v0/v_cr in [1e-4, 1e-1]";
    let route = "the nonlinear model (Lagrangian, fluid operator re-assembled each stage, RK4; 8 modes, 48 panels, grid 48), t_p on the quintic Hermite interpolant, seven v0 over three decades, least squares in ln c";
    Ok(vec![
        entry("FIN-3", "scaling-sigma-tp", label, &format!("the paper's nonlinear c ~ 2.0 vs c fitted to the nonlinear model, sigma = its finite-Delta growth rate (slope 1; largest residual in ln c: {s_fin:.4})"), Rule::Qualitative, claimed(ids::PRINTED_NONLINEAR_C, 2.0), c_fin)
            .route(route)
            .cites(&[ids::PRINTED_NONLINEAR_C]),
        entry("FIN-3b", "scaling-sigma-tp", label, &format!("the paper's nonlinear c ~ 2.0 vs c fitted to the nonlinear model, sigma = eq. growth-rate-2nd-app (slope 1; largest residual in ln c: {s_n2:.4})"), Rule::Qualitative, claimed(ids::PRINTED_NONLINEAR_C, 2.0), c_n2)
            .route(route)
            .cites(&[ids::PRINTED_NONLINEAR_C]),
    ])
}

/// The first maximum of y(1/2, t), height and time: N = 2 (M = 1, the paper's figure) against
/// the nonlinear model, lambda = 100 and 0.1, v_du(0) = 0.01 v_cr.
fn fin4(_: &Case) -> Result<Vec<Entry>, Error> {
    let mut out = Vec::new();
    dynamics::prefetch_paper_runs(&[
        (100.0, 0.01, Until::FirstMax, false),
        (0.1, 0.01, Until::FirstMax, false),
    ]);
    for lambda in [100.0, 0.1] {
        let fin = nonlinear(lambda, 0.01, Until::FirstMax)?;
        let two = sim(
            2,
            lambda,
            2.0,
            NONLINEAR_DELTA,
            0.01,
            Until::FirstMax,
            false,
        )?
        .0;
        let label = format!("lambda={lambda}, L_y=2, Delta=0.01, v0=0.01 v_cr");
        out.extend(first_maxima(
            ["FIN-4a", "FIN-4b"],
            &label,
            "N = 2 vs the nonlinear model",
            &two,
            &fin,
        )?);
    }
    Ok(out)
}

/// Energies and pbar at t_p of the nonlinear model against eqs. energies-Ek-Ef and
/// maximum-ave-pud (5a-c), and against eq. eom-An converged in N and M (5d-f: N = 12,
/// M = 256), which separates the closed forms' two-mode truncation from the nonlinearity;
/// v_du(0) = 0.01 v_cr. 5g: the nonlinear pbar(t_p) by its two routes, the exact identity
/// (L_y/lambda) dQ(1)/dt against the integral of the pointwise Bernoulli pressure.
fn fin5(_: &Case) -> Result<Vec<Entry>, Error> {
    let mut out = Vec::new();
    let scale = 3.0 * PI * PI * NONLINEAR_DELTA;
    let runs: Vec<_> = LAMBDAS
        .iter()
        .map(|&l| (l, 0.01, Until::Peak, true))
        .collect();
    dynamics::prefetch_paper_runs(&runs);
    for &lambda in &LAMBDAS {
        let run = dynamics::paper_run(lambda, 0.01, Until::Peak, true)?;
        let s = &run.summary;
        let at_peak = run.samples.last().ok_or(Error::NotReached {
            what: "claims",
            event: "a first sample (empty run)",
        })?;
        let model = dynamics::Model::new(
            Excess::new(NONLINEAR_DELTA)?,
            Chamber::new(lambda, 2.0)?,
            dynamics::Resolution::COARSE,
        )?;
        let (q, qd) = (
            nalgebra::DVector::from_vec(at_peak.a.clone()),
            nalgebra::DVector::from_vec(at_peak.da.clone()),
        );
        let bernoulli = model.mean_pressure(&q, &model.evaluate(&q, &qd)?.pressure_jump);
        let m = ModalMatrices::new(
            Truncation::with_fluid_modes(12, 256)?,
            Chamber::new(lambda, 2.0)?,
        );
        let v0 = InitialVolume::from_ratio(Excess::new(NONLINEAR_DELTA)?, 0.01)?;
        let conv =
            crate::small::dynamics::simulate(&m, v0, crate::small::dynamics::Options::default())?.0;
        let label = format!("lambda={lambda}, L_y=2, Delta=0.01, v0=0.01 v_cr, nonlinear");
        let (ek, ef, pb) = (
            need(s.e_sheet_kinetic_peak, "t_p")? / scale,
            need(s.e_fluid_peak, "t_p")? / scale,
            need(s.p_bar_peak, "t_p")?,
        );
        out.push(entry(
            "FIN-5a",
            "energies-Ek-Ef-1",
            &label,
            "E_sh^k(t_p)/(3 pi^2 Delta): eq. energies-Ek-Ef-1 vs the nonlinear model",
            Rule::Qualitative,
            closed::peak_kinetic_fraction(lambda, 2.0),
            ek,
        )
            .route("the nonlinear model (Lagrangian, fluid operator re-assembled each stage, RK4; 8 modes, 48 panels, grid 48), t_p on the quintic Hermite interpolant")
            .cites(&[ids::PEAK_KINETIC]));
        out.push(entry(
            "FIN-5b",
            "energies-Ek-Ef-2",
            &label,
            "E_f(t_p)/(3 pi^2 Delta): eq. energies-Ek-Ef-2 vs the nonlinear model",
            Rule::Qualitative,
            closed::peak_fluid_fraction(lambda, 2.0),
            ef,
        )
            .route("the nonlinear model (Lagrangian, fluid operator re-assembled each stage, RK4; 8 modes, 48 panels, grid 48), t_p on the quintic Hermite interpolant")
            .cites(&[ids::PEAK_FLUID]));
        out.push(entry(
            "FIN-5c",
            "maximum-ave-pud",
            &label,
            "pbar_ud(t_p): eq. maximum-ave-pud vs the nonlinear model",
            Rule::Qualitative,
            closed::peak_pressure(NONLINEAR_DELTA, lambda, 2.0),
            pb,
        )
            .route("the nonlinear model (Lagrangian, fluid operator re-assembled each stage, RK4; 8 modes, 48 panels, grid 48), t_p on the quintic Hermite interpolant")
            .cites(&[ids::PEAK_PRESSURE]));
        out.push(entry(
            "FIN-5d",
            "energies-Ek-Ef-1",
            &label,
            "E_sh^k(t_p)/(3 pi^2 Delta): the reference is eom-An converged (N = 12, M = 256), not a closed form, vs the nonlinear model",
            Rule::Qualitative,
            need(conv.e_sheet_kinetic_peak, "t_p")? / scale,
            ek,
        )
            .route("the nonlinear model (Lagrangian, fluid operator re-assembled each stage, RK4; 8 modes, 48 panels, grid 48), t_p on the quintic Hermite interpolant, against eom-An converged (N = 12, M = 256)")
            .beyond_the_paper());
        out.push(entry(
            "FIN-5e",
            "energies-Ek-Ef-2",
            &label,
            "E_f(t_p)/(3 pi^2 Delta): the reference is eom-An converged (N = 12, M = 256), not a closed form, vs the nonlinear model",
            Rule::Qualitative,
            need(conv.e_fluid_peak, "t_p")? / scale,
            ef,
        )
            .route("the nonlinear model (Lagrangian, fluid operator re-assembled each stage, RK4; 8 modes, 48 panels, grid 48), t_p on the quintic Hermite interpolant, against eom-An converged (N = 12, M = 256)")
            .beyond_the_paper());
        out.push(entry(
            "FIN-5f",
            "maximum-ave-pud",
            &label,
            "pbar_ud(t_p): the reference is eom-An converged (N = 12, M = 256), not a closed form, vs the nonlinear model",
            Rule::Qualitative,
            need(conv.p_bar_peak, "t_p")?,
            pb,
        )
            .route("the nonlinear model (Lagrangian, fluid operator re-assembled each stage, RK4; 8 modes, 48 panels, grid 48), t_p on the quintic Hermite interpolant, against eom-An converged (N = 12, M = 256)")
            .beyond_the_paper());
        out.push(entry("FIN-5g", "maximum-ave-pud", &label, "nonlinear pbar_ud(t_p): (L_y/lambda) dQ(1)/dt vs the integral of the Bernoulli pressure -(mu_t + gamma (v_t - x_t . t))/lambda", Rule::Identity { rtol: 1e-8, why: "two exact routes on one discretization (measured 5e-10 at t_p)" }, pb, bernoulli)
            .route("the nonlinear model at t_p: the flux rate against the Gauss-Legendre integral of the pointwise Bernoulli pressure jump")
            .statement());
    }
    Ok(out)
}

fn rates(about: About, lambda: f64, kin: Kinematics) -> Result<Vec<f64>, Error> {
    Ok(rate_table(about, &[lambda], kin)?.remove(0))
}

/// The rates at every Delta of [`DELTAS`] for each of `lambdas` (row per lambda): one
/// problem per Delta (its base state and fluid operator do not depend on lambda), solved at
/// each lambda, as [`rayleigh_ritz`] would one by one.
fn rate_table(about: About, lambdas: &[f64], kin: Kinematics) -> Result<Vec<Vec<f64>>, Error> {
    use crate::finite::stability::FiniteProblem;
    let mut table = vec![Vec::with_capacity(DELTAS.len()); lambdas.len()];
    for &d in &DELTAS {
        let problem = FiniteProblem::new(Excess::new(d)?, 2.0, about, Resolution::STABILITY, kin)?;
        for (row, &lambda) in table.iter_mut().zip(lambdas) {
            row.push(problem.at(lambda)?.rate);
        }
    }
    Ok(table)
}

/// The smallest step of `v` along increasing Delta (negative if not increasing).
fn min_increment(v: &[f64]) -> f64 {
    v.windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
}

fn fin1(_: &Case) -> Result<Vec<Entry>, Error> {
    let table = rate_table(About::Second, &LAMBDAS, Kinematics::Consistent)?;
    LAMBDAS
        .iter()
        .zip(table)
        .map(|(&lambda, r)| {
            Ok(entry("FIN-1", "sigma-2nd-mode", &format!("lambda={lambda}, L_y=2, Delta in {DELTAS:?}"), &format!("sigma increases with Delta: -(smallest increment) <= 0 (sigma = {:.5} .. {:.5})", r[0], r[3]), Rule::Bound, 0.0, -min_increment(&r))
                .route("finite-Delta Rayleigh-Ritz (elastica base state, boundary-integral fluid; 32 cosines, 160 panels) at four Delta")
                .statement())
        })
        .collect()
}

fn fin2(_: &Case) -> Result<Vec<Entry>, Error> {
    let mut out = Vec::new();
    let mut drops = Vec::new();
    let table = rate_table(About::First, &LAMBDAS, Kinematics::Consistent)?;
    for (&lambda, r) in LAMBDAS.iter().zip(table) {
        let neg: Vec<f64> = r.iter().map(|x| -x).collect();
        drops.push((r[0] - r[3]) / r[0]);
        out.push(entry(
            "FIN-2a",
            "sigma-1st-mode",
            &format!("lambda={lambda}, L_y=2, Delta in {DELTAS:?}"),
            &format!(
                "omega decreases with Delta: -(smallest decrement) <= 0 (omega = {:.5} .. {:.5})",
                r[0], r[3]
            ),
            Rule::Bound,
            0.0,
            -min_increment(&neg),
        )
            .route("finite-Delta Rayleigh-Ritz (elastica base state, boundary-integral fluid; 32 cosines, 160 panels) at four Delta")
            .statement());
    }
    out.push(entry("FIN-2b", "sigma-1st-mode", "L_y=2, Delta 0.001 -> 0.1", &format!("'strongly for lambda >> 1': relative drop at lambda = 0.01 ({:.4}) at most that at lambda = 100", drops[0]), Rule::Bound, drops[3], drops[0])
        .route("finite-Delta Rayleigh-Ritz (elastica base state, boundary-integral fluid; 32 cosines, 160 panels) at four Delta")
        .statement());
    Ok(out)
}

fn fin6(_: &Case) -> Result<Vec<Entry>, Error> {
    let (d, lambda) = (Excess::new(0.1)?, 0.01);
    let run = |k| {
        rayleigh_ritz(
            d,
            Chamber::new(lambda, 2.0)?,
            About::First,
            Resolution::STABILITY,
            k,
        )
    };
    let (c, p) = (run(Kinematics::Consistent)?, run(Kinematics::Printed)?);
    let printed = rates(About::First, lambda, Kinematics::Printed)?;
    let label = "Delta=0.1, lambda=0.01, L_y=2";
    Ok(vec![
        entry("FIN-6a", "bc-fluid-chamber1", label, &format!("reciprocity of the added mass with the printed condition: max|M_f - M_f^T|/max|M_f| (consistent form: {:.1e})", c.mass_asymmetry), Rule::Zero { atol: 1e-9, why: "the consistent form is symmetric to 1e-12" }, 0.0, p.mass_asymmetry)
            .route("the discrete added mass of the boundary-integral operator with the consistent condition, before symmetrization")
            .statement(),
        entry("FIN-6b", "bc-fluid-chamber1", "lambda=0.01, L_y=2, Delta in [0.001, 0.1]", &format!("with the printed condition omega must still fall with Delta (paper's figure sigma-1st-mode): it rises {:.4} -> {:.4}", printed[0], printed[3]), Rule::Bound, 0.0, -min_increment(&printed.iter().map(|x| -x).collect::<Vec<_>>()))
            .route("finite-Delta Rayleigh-Ritz with the printed kinematic condition at four Delta")
            .statement(),
    ])
}

/// Eqs. energy-der-4 and energy-der-1 in the nonlinear model, at the recorded step before the
/// end of a run to t = 0.65, about half of t_p (lambda = 0.1, where the fluid takes most of the
/// energy): the energy
/// rates by central differences of the run's energies over the neighbouring RK4 steps, against
/// the power of the pointwise Bernoulli pressure jump, q_dot . Q(p_u - p_d).
fn fin7(_: &Case) -> Result<Vec<Entry>, Error> {
    let lambda = 0.1;
    let run = dynamics::paper_run(lambda, 0.01, Until::Time(0.65), true)?;
    // Three steps of the full size (the last step is cut to end at t = 0.65).
    let k = run.samples.len() - 3;
    let (a, b, c) = (&run.samples[k - 1], &run.samples[k], &run.samples[k + 1]);
    let dt = c.t - a.t;
    let fluid_rate = (c.energies.fluid - a.energies.fluid) / dt;
    let sheet = |s: &crate::run::Sample| s.energies.sheet_kinetic + s.energies.sheet_potential;
    let sheet_rate = (sheet(c) - sheet(a)) / dt;
    let model = dynamics::Model::new(
        Excess::new(NONLINEAR_DELTA)?,
        Chamber::new(lambda, 2.0)?,
        dynamics::Resolution::COARSE,
    )?;
    let q = crate::nalgebra::DVector::from_column_slice(&b.a);
    let qd = crate::nalgebra::DVector::from_column_slice(&b.da);
    let ev = model.evaluate(&q, &qd)?;
    let power = qd.dot(&model.pressure_force(&q, &ev.pressure_jump));
    let label = format!(
        "lambda={lambda}, L_y=2, Delta=0.01, nonlinear (8/48/48), t = {:.4} (t_p = 1.31)",
        b.t
    );
    let route = "central differences of the nonlinear run's energies over two RK4 steps, against the power of the Bernoulli pressure jump at the middle step";
    let rule = Rule::Identity {
        rtol: 1e-3,
        why: "central differences over two steps: O(dt^2) with dt = 1/omega_max",
    };
    Ok(vec![
        entry(
            "FIN-7a",
            "energy-der-3, energy-der-4",
            &label,
            "dE_f/dt vs int (p_u - p_d) x_t . n_d ds",
            rule,
            power,
            fluid_rate,
        )
        .route(route)
        .statement(),
        entry(
            "FIN-7b",
            "energy-der-1",
            &label,
            "d(E_sh^k + E_sh^p)/dt vs -int (p_u - p_d) x_t . n_d ds",
            rule,
            -power,
            sheet_rate,
        )
        .route(route)
        .statement(),
    ])
}
