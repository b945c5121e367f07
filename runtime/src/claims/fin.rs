//! FIN: the finite-excess-length model (Rayleigh–Ritz linear stability of [`crate::finite`]).
//! FIN-3..5 need the nonlinear time stepper and stay out of reach.

use super::{entry, Case, Claim, Entry, Rule, Scope, Verdict};
use crate::finite::stability::{rayleigh_ritz, Kinematics, Resolution};
use crate::stability::About;
use crate::{Chamber, Error, Excess};

const DELTAS: [f64; 4] = [0.001, 0.01, 0.05, 0.1];
const LAMBDAS: [f64; 4] = [0.01, 0.1, 10.0, 100.0];

pub(super) fn claims() -> Vec<Claim> {
    vec![
        Claim { id: "FIN-1", labels: "sigma-2nd-mode", statement: "growth rate around the second mode increases with Delta at fixed lambda", scope: Scope::Global, run: fin1 },
        Claim { id: "FIN-2", labels: "sigma-1st-mode", statement: "first-mode frequency decreases with Delta, strongly for lambda >> 1", scope: Scope::Global, run: fin2 },
        Claim { id: "FIN-3", labels: "scaling-sigma-tp", statement: "the nonlinear model's best fit gives c ~ 2.0", scope: Scope::Global, run: |_| Ok(out_of_reach("FIN-3")) },
        Claim { id: "FIN-4", labels: "ysh-half-two-lambda", statement: "the two-mode solution tracks the nonlinear model up to the first maximum", scope: Scope::Global, run: |_| Ok(out_of_reach("FIN-4")) },
        Claim { id: "FIN-5", labels: "energies-Ek-Ef, maximum-ave-pud", statement: "nonlinear energies and pbar at t_p agree with the closed forms", scope: Scope::Global, run: |_| Ok(out_of_reach("FIN-5")) },
        Claim { id: "FIN-6", labels: "bc-fluid-chamber1", statement: "the appendix's linearized kinematic condition (sigma y_hat + phi_x y_x = phi_y) is consistent", scope: Scope::Global, run: fin6 },
    ]
}

fn out_of_reach(id: &str) -> Vec<Entry> {
    vec![Entry {
        id: id.to_string(),
        label: String::new(),
        case: "global".into(),
        what: "needs the nonlinear finite-amplitude time stepper (not built yet)".into(),
        verdict: Verdict::OutOfReach,
        closed_form: f64::NAN,
        numeric: f64::NAN,
        abs_err: f64::NAN,
        rel_err: f64::NAN,
        tolerance: f64::NAN,
        rule: "out of reach".into(),
    }]
}

fn rates(about: About, lambda: f64, kin: Kinematics) -> Result<Vec<f64>, Error> {
    DELTAS
        .iter()
        .map(|&d| {
            Ok(rayleigh_ritz(
                Excess::new(d)?,
                Chamber::new(lambda, 2.0)?,
                about,
                Resolution::default(),
                kin,
            )?
            .rate)
        })
        .collect()
}

/// The smallest step of `v` along increasing Delta (negative if not increasing).
fn min_increment(v: &[f64]) -> f64 {
    v.windows(2)
        .map(|w| w[1] - w[0])
        .fold(f64::INFINITY, f64::min)
}

fn fin1(_: &Case) -> Result<Vec<Entry>, Error> {
    LAMBDAS
        .iter()
        .map(|&lambda| {
            let r = rates(About::Second, lambda, Kinematics::Consistent)?;
            Ok(entry("FIN-1", "sigma-2nd-mode", &format!("lambda={lambda}, L_y=2, Delta in {DELTAS:?}"), &format!("sigma increases with Delta: -(smallest increment) <= 0 (sigma = {:.5} .. {:.5})", r[0], r[3]), Rule::Bound, 0.0, -min_increment(&r)))
        })
        .collect()
}

fn fin2(_: &Case) -> Result<Vec<Entry>, Error> {
    let mut out = Vec::new();
    let mut drops = Vec::new();
    for &lambda in &LAMBDAS {
        let r = rates(About::First, lambda, Kinematics::Consistent)?;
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
        ));
    }
    out.push(entry("FIN-2b", "sigma-1st-mode", "L_y=2, Delta 0.001 -> 0.1", &format!("'strongly for lambda >> 1': relative drop at lambda = 0.01 ({:.4}) at most that at lambda = 100", drops[0]), Rule::Bound, drops[3], drops[0]));
    Ok(out)
}

fn fin6(_: &Case) -> Result<Vec<Entry>, Error> {
    let (d, lambda) = (Excess::new(0.1)?, 0.01);
    let run = |k| {
        rayleigh_ritz(
            d,
            Chamber::new(lambda, 2.0)?,
            About::First,
            Resolution::default(),
            k,
        )
    };
    let (c, p) = (run(Kinematics::Consistent)?, run(Kinematics::Printed)?);
    let printed = rates(About::First, lambda, Kinematics::Printed)?;
    let label = "Delta=0.1, lambda=0.01, L_y=2";
    Ok(vec![
        entry("FIN-6a", "bc-fluid-chamber1", label, &format!("reciprocity of the added mass with the printed condition: max|M_f - M_f^T|/max|M_f| (consistent form: {:.1e})", c.mass_asymmetry), Rule::Zero { atol: 1e-9, why: "the consistent form is symmetric to 1e-12" }, 0.0, p.mass_asymmetry),
        entry("FIN-6b", "bc-fluid-chamber1", "lambda=0.01, L_y=2, Delta in [0.001, 0.1]", &format!("with the printed condition omega must still fall with Delta (paper's figure sigma-1st-mode): it rises {:.4} -> {:.4}", printed[0], printed[3]), Rule::Bound, 0.0, -min_increment(&printed.iter().map(|x| -x).collect::<Vec<_>>())),
    ])
}
