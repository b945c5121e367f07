//! The mutation guard: every counted check must be able to fail.
//!
//! For each counted check that holds (or holds approximately), and each of the project's own
//! closed forms checked beyond the paper, each closed form it cites
//! ([`Entry::cites`]) is multiplied by a factor beyond the check's rule
//! ([`crate::closed_form::with_mutation`]: the closed-form *function* is perturbed, wherever it
//! is called), the check's claim is run again on the same case, and the verdict must change. A
//! numeric side that secretly evaluates the same closed form moves with it and keeps its
//! verdict: the check *survives* its mutation, which is a defect.
//!
//! The factors, fixed by the rule (so the perturbation is always beyond the tolerance):
//! * identity (`rtol`) and vanishing residuals: $1 + \max(10^{-3}, 100\,\mathrm{rtol})$;
//! * printed decimals (last digit $u$): $1 + 3u/|c|$ on the printed value $c$;
//! * qualitative: 1.05 for a check that holds (below 1%), 1.3 for one that holds
//!   approximately (below 10%);
//! * the paper's own bound $b$: $0.5\,x/b$ for a numeric value $x > 0$ under $b > 0$ (the
//!   bound is moved below the value).
//!
//! Checks that fail are findings: they have shown that they can fail and are not perturbed.
//! A check that cites no closed form must be marked as a statement ([`Entry::statement`]: a
//! sign, a trend, or the agreement of two computations), which the guard lists and leaves to
//! its rule; an unmarked one is listed as `uncited`, a defect.

use super::{registry, run_one, Case, Claim, Entry, Kind, Rule, Verdict};
use crate::closed_form::with_mutation;

/// One perturbation of one check.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Mutant {
    /// The check (`id | case | what`).
    pub check: String,
    /// The closed form perturbed.
    pub closed_form: &'static str,
    /// The factor applied to it.
    pub factor: f64,
    /// The verdict before.
    pub before: Verdict,
    /// The verdict under the mutation (`None`: the check could not be computed, which counts
    /// as caught: the mutation reached the computation).
    pub after: Option<Verdict>,
}

/// What the guard found.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct GuardReport {
    /// Mutations whose check changed verdict.
    pub caught: Vec<Mutant>,
    /// Mutations whose check kept its verdict: defects.
    pub survived: Vec<Mutant>,
    /// Counted checks that hold, cite no closed form and are not marked as statements.
    pub uncited: Vec<String>,
    /// Statements without a closed form (signs, trends, two computations that must agree),
    /// judged by their rule alone.
    pub statements: Vec<String>,
}

fn key(e: &Entry) -> String {
    format!("{} | {} | {}", e.id, e.case, e.what)
}

/// The factor that moves `e`'s closed form beyond its rule, if there is one.
fn factor(e: &Entry) -> Option<f64> {
    match e.judged_by {
        Rule::Identity { rtol, .. } => Some(1.0 + (100.0 * rtol).max(1e-3)),
        Rule::Zero { .. } => Some(1.0 + 1e-3),
        Rule::Decimal { unit } => Some(1.0 + 3.0 * unit / e.closed_form.abs()),
        Rule::Qualitative => Some(if e.verdict == Verdict::Holds {
            1.05
        } else {
            1.3
        }),
        Rule::Bound if e.closed_form > 0.0 && e.numeric > 0.0 => {
            Some(0.5 * e.numeric / e.closed_form)
        }
        Rule::Bound => None,
    }
}

/// Run the guard over the registry (or the claims `only` selects) on `cases`.
pub fn guard(cases: &[Case], only: Option<&str>) -> GuardReport {
    let claims: Vec<Claim> = registry()
        .into_iter()
        .filter(|c| super::selected(c, only))
        .collect();
    guard_claims(&claims, cases)
}

/// Run the guard over `claims` (the registry's, or a downstream crate's own) on `cases`.
pub fn guard_claims(claims: &[Claim], cases: &[Case]) -> GuardReport {
    use rayon::prelude::*;
    // One job per (claim, case), each on one thread: the mutation is thread-local and set
    // inside the job, so jobs run in parallel without seeing each other's perturbations.
    let jobs: Vec<(&Claim, Case)> = claims
        .iter()
        .flat_map(|c| {
            super::cases_of(c, cases)
                .into_iter()
                .map(move |case| (c, case))
        })
        .collect();
    let parts: Vec<GuardReport> = jobs
        .par_iter()
        .with_max_len(1)
        .map(|(claim, case)| guard_one(claim, case))
        .collect();
    let mut out = GuardReport::default();
    for p in parts {
        out.caught.extend(p.caught);
        out.survived.extend(p.survived);
        out.uncited.extend(p.uncited);
        out.statements.extend(p.statements);
    }
    out
}

/// The guard on one claim and case.
fn guard_one(claim: &Claim, case: &Case) -> GuardReport {
    let mut out = GuardReport::default();
    let Ok(entries) = run_one(claim, case) else {
        return out;
    };
    // One re-run per (closed form, factor) of this claim and case.
    let mut runs: Vec<(&'static str, f64, Option<Vec<Entry>>)> = Vec::new();
    for (i, e) in entries.iter().enumerate() {
        // Counted checks, and the project's own closed forms checked beyond the paper.
        let guarded = e.kind == Kind::Check || (e.kind == Kind::Beyond && !e.cites.is_empty());
        if !guarded || e.verdict == Verdict::Fails {
            continue;
        }
        if e.cites.is_empty() {
            if e.statement {
                out.statements.push(key(e));
            } else {
                out.uncited.push(key(e));
            }
            continue;
        }
        let Some(f) = factor(e) else {
            out.statements.push(key(e));
            continue;
        };
        for &id in &e.cites {
            if !runs.iter().any(|(k, g, _)| *k == id && *g == f) {
                let mutated = with_mutation(id, f, || run_one(claim, case)).ok();
                runs.push((id, f, mutated));
            }
            let after = runs
                .iter()
                .find(|(k, g, _)| *k == id && *g == f)
                .and_then(|(_, _, m)| m.as_ref())
                .and_then(|m| m.get(i).filter(|m| m.id == e.id).map(|m| m.verdict));
            let mutant = Mutant {
                check: key(e),
                closed_form: id,
                factor: f,
                before: e.verdict,
                after,
            };
            if after == Some(e.verdict) {
                out.survived.push(mutant);
            } else {
                out.caught.push(mutant);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::{entry, Scope};
    use crate::closed_form::claimed;

    /// The closed form under test: sigma = sqrt(3) pi^2 (a stand-in).
    fn closed() -> f64 {
        claimed("guard-test", 3f64.sqrt() * std::f64::consts::PI.powi(2))
    }

    fn honest(_: &Case) -> Result<Vec<Entry>, crate::Error> {
        let independent = 3f64.sqrt() * 9.869604401089358; // computed another way
        Ok(vec![entry(
            "T-1",
            "test",
            "c",
            "honest",
            Rule::Qualitative,
            closed(),
            independent,
        )
        .route("test")
        .cites(&["guard-test"])])
    }

    fn reuses(_: &Case) -> Result<Vec<Entry>, crate::Error> {
        // The numeric side secretly evaluates the closed form again.
        Ok(vec![entry(
            "T-2",
            "test",
            "c",
            "reuses",
            Rule::Identity {
                rtol: 1e-10,
                why: "",
            },
            closed(),
            closed() * (1.0 + 1e-14),
        )
        .route("test")
        .cites(&["guard-test"])])
    }

    fn uncited(_: &Case) -> Result<Vec<Entry>, crate::Error> {
        Ok(vec![entry(
            "T-3",
            "test",
            "c",
            "uncited",
            Rule::Qualitative,
            1.0,
            1.0,
        )])
    }

    #[test]
    fn catches_a_numeric_side_that_reuses_the_closed_form() {
        let claim = |id, run: fn(&Case) -> Result<Vec<Entry>, crate::Error>| Claim {
            id,
            labels: "test",
            statement: "test",
            scope: Scope::Global,
            run: std::sync::Arc::new(run),
        };
        let claims = [
            claim("T-1", honest),
            claim("T-2", reuses),
            claim("T-3", uncited),
        ];
        let g = guard_claims(&claims, &[Case::default()]);
        assert_eq!(g.caught.len(), 1, "{g:?}");
        assert_eq!(g.caught[0].check, "T-1 | c | honest");
        assert_eq!(g.survived.len(), 1);
        assert_eq!(g.survived[0].check, "T-2 | c | reuses");
        assert_eq!(g.uncited, vec!["T-3 | c | uncited".to_string()]);
    }
}
