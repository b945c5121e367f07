//! Check a formula of your own the way the registry checks the paper's, with a verdict and the
//! mutation guard: `cargo run --release --example own_claim`.
//!
//! The formula is not in the paper: the next order of the fluid-dominated limit of eq.
//! growth-rate-2nd-app, $\sigma \simeq \sqrt{3\pi^6\lambda/(8L_y)}\,(1 - \pi^2\lambda/(16L_y))$
//! for $\lambda/L_y \ll 1$ (expand $(1 + \pi^2\lambda/(8L_y))^{-1/2}$). Its relative error is
//! $O((\lambda/L_y)^2)$, so at $\lambda/L_y = 10^{-3}$ it must agree with the N = 2 eigen-solve
//! to better than $10^{-5}$; the rule says so, and the guard shows the check can fail.

use fluttering_runtime::claims::{self, guard, Case, Rule, Scope};
use fluttering_runtime::closed_form::claimed;
use fluttering_runtime::small::{matrices::ModalMatrices, stability};
use fluttering_runtime::{Chamber, Truncation};
use std::f64::consts::PI;

const ID: &str = "my fluid-dominated sigma to next order";

fn main() -> Result<(), fluttering_runtime::Error> {
    let mine = claims::custom(
        "OWN-1",
        "sigma ~ sqrt(3 pi^6 lambda/(8 L_y)) (1 - pi^2 lambda/(16 L_y)) for lambda/L_y << 1",
        Scope::PerCase,
        Rule::Identity {
            rtol: 1e-5,
            why: "the expansion's O((lambda/L_y)^2) remainder at lambda/L_y = 1e-3",
        },
        &[ID],
        |c| {
            let x = c.lambda / c.ly;
            claimed(
                ID,
                (3.0 * PI.powi(6) * x / 8.0).sqrt() * (1.0 - PI * PI * x / 16.0),
            )
        },
        "eigen-solve of the projected N = 2 pencil",
        |c| {
            let m = ModalMatrices::new(Truncation::new(2)?, Chamber::new(c.lambda, c.ly)?);
            stability::growth_rate(&m)
        },
    );
    let cases: Vec<Case> = [(2e-3, 2.0), (5e-4, 0.5), (5e-3, 5.0)]
        .map(|(lambda, ly)| Case {
            lambda,
            ly,
            ..Case::default()
        })
        .to_vec();
    let report = claims::run_claims(std::slice::from_ref(&mine), &cases);
    for e in &report.claims {
        println!(
            "{} [{}] {}: formula {:.12} vs eigen-solve {:.12} (rel. {:.2e})",
            e.id,
            e.verdict.as_str(),
            e.case,
            e.closed_form,
            e.numeric,
            e.rel_err
        );
    }
    let g = guard::guard_claims(&[mine], &cases);
    println!(
        "mutation guard: {} perturbations caught, {} survived",
        g.caught.len(),
        g.survived.len()
    );
    assert!(g.survived.is_empty());
    Ok(())
}
