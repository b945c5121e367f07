//! The claims registry: every closed form of the paper (`docs/method/claims-and-verdicts.md`) against an
//! independent numerical route, with a verdict under rules fixed before measuring.
//!
//! Each claim is a [`Claim`]: an id, the equation labels, a statement, and a function that for
//! one parameter [`Case`] returns its [`Entry`]s (closed form, numeric value, errors, tolerance,
//! rule, verdict). The closed form is always the one function of the library that implements
//! it; the numeric route never calls it. Verdict rules ([`Rule`]):
//!
//! * `identity`: a closed form the paper derives; `holds` at relative error <= 1e-10, or at the
//!   stated tolerance of the numerical route (quadrature, ODE, spectral differentiation);
//!   otherwise `fails`;
//! * `decimal`: a printed decimal; `holds` if the value rounds to the printed digits,
//!   `holds approximately` within one unit of the last printed digit, else `fails`;
//! * `qualitative`: "almost", "agrees well", "~ 2.9": `holds` below 1% relative difference,
//!   `holds approximately` from 1% to 10%, `fails` above;
//! * `bound`: the paper states its own bound ("less than 5%"), used literally.
//!
//! A claim that splits into several checks reports each as its own entry (DYN-4a, DYN-4b, ...)
//! and gets the worst verdict of its entries. A claim whose entries all hold and whose every
//! statement is also proved as an exact identity from the generator's matrices
//! (`fluttering_derive::proofs::COMPLETE`, certificates in docs/proofs.md) gets `proved`, the
//! strongest verdict; a check is never `proved` by itself.
//!
//! ```
//! use fluttering_runtime::claims::{run, Case, Verdict};
//! let report = run(&[Case { lambda: 0.5, ..Case::default() }], Some("LIN-2"));
//! assert!(report.claims.iter().all(|e| e.verdict == Verdict::Holds));
//! ```

mod action;
mod dim;
mod dis;
#[path = "dyn.rs"]
mod dyn_claims;
pub use dyn_claims::{static_departure, NEAR_TRANSITION};
mod fin;
pub mod guard;
mod lin;
mod mat;
mod numerics;
mod sta;

use crate::Error;
use serde::Serialize;

/// The verdict of one check.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub enum Verdict {
    /// A claim (never a single check) whose every statement follows from the generator's exact
    /// matrices as a rational-function identity (`fluttering_derive::proofs`) and whose numerical
    /// checks hold: stronger than `holds`.
    #[serde(rename = "proved")]
    Proved,
    /// Agrees to the tolerance.
    #[serde(rename = "holds")]
    Holds,
    /// Agrees within the precision the paper states.
    #[serde(rename = "holds approximately")]
    HoldsApproximately,
    /// Does not agree.
    #[serde(rename = "fails")]
    Fails,
}

impl Verdict {
    /// As printed in tables.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Proved => "proved",
            Verdict::Holds => "holds",
            Verdict::HoldsApproximately => "holds approximately",
            Verdict::Fails => "fails",
        }
    }
}

/// How a check is judged (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rule {
    /// Relative error at most `rtol` (1e-10, or the numerical route's stated tolerance).
    Identity {
        /// The tolerance.
        rtol: f64,
        /// Why this tolerance.
        why: &'static str,
    },
    /// A quantity that must vanish: `|numeric| <= atol`, relative to `scale`.
    Zero {
        /// The tolerance (relative to the scale of the problem).
        atol: f64,
        /// Why this tolerance.
        why: &'static str,
    },
    /// A printed decimal whose last digit has the size `unit`.
    Decimal {
        /// The size of the last printed digit.
        unit: f64,
    },
    /// Qualitative agreement: 1% / 10%.
    Qualitative,
    /// The paper's own bound: `numeric <= bound` (the closed form holds the bound).
    Bound,
}

impl Rule {
    /// The rule as written in the table.
    pub fn describe(&self) -> String {
        match self {
            Rule::Identity { rtol, why } => format!("identity: rel <= {rtol:e} ({why})"),
            Rule::Zero { atol, why } => format!("vanishes: |numeric| <= {atol:e} ({why})"),
            Rule::Decimal { unit } => format!("printed decimal: last digit {unit:e}"),
            Rule::Qualitative => "qualitative: holds < 1%, approximately < 10%".to_string(),
            Rule::Bound => "the paper's own bound: numeric <= closed form".to_string(),
        }
    }

    fn tolerance(&self) -> f64 {
        match self {
            Rule::Identity { rtol, .. } => *rtol,
            Rule::Zero { atol, .. } => *atol,
            Rule::Decimal { unit } => *unit,
            Rule::Qualitative => 0.01,
            Rule::Bound => 0.0,
        }
    }

    /// Judge `numeric` against `closed_form`.
    pub fn judge(&self, closed_form: f64, numeric: f64) -> Verdict {
        if !(closed_form.is_finite() && numeric.is_finite()) {
            return Verdict::Fails;
        }
        let abs = (closed_form - numeric).abs();
        let rel = abs / closed_form.abs().max(f64::MIN_POSITIVE);
        match *self {
            Rule::Identity { rtol, .. } => {
                if rel <= rtol {
                    Verdict::Holds
                } else {
                    Verdict::Fails
                }
            }
            Rule::Zero { atol, .. } => {
                if numeric.abs() <= atol {
                    Verdict::Holds
                } else {
                    Verdict::Fails
                }
            }
            Rule::Decimal { unit } => {
                // Relative slack of 1e-9 so that exact halves are not decided by round-off.
                if abs <= 0.5 * unit * (1.0 + 1e-9) {
                    Verdict::Holds
                } else if abs <= unit * (1.0 + 1e-9) {
                    Verdict::HoldsApproximately
                } else {
                    Verdict::Fails
                }
            }
            Rule::Qualitative => {
                if rel < 0.01 {
                    Verdict::Holds
                } else if rel <= 0.10 {
                    Verdict::HoldsApproximately
                } else {
                    Verdict::Fails
                }
            }
            Rule::Bound => {
                if numeric <= closed_form {
                    Verdict::Holds
                } else {
                    Verdict::Fails
                }
            }
        }
    }
}

/// Largest N (and M) of a claims case.
pub const MAX_CASE_MODES: usize = 64;

/// One parameter case. Every field has the interface's default.
#[derive(Clone, Debug, PartialEq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Sheet modes N (default 8).
    #[serde(default = "defaults::n")]
    pub n: usize,
    /// Fluid modes M (default N - 1).
    #[serde(default)]
    pub fluid_modes: Option<usize>,
    /// $\lambda$ (default 1).
    #[serde(default = "defaults::lambda")]
    pub lambda: f64,
    /// $L_y$ (default 2).
    #[serde(default = "defaults::ly")]
    pub ly: f64,
    /// $\Delta$ (default 0.01).
    #[serde(default = "defaults::delta")]
    pub delta: f64,
    /// $v_{du}(0)/v_{du}^{cr}$ (default 0.01).
    #[serde(default = "defaults::v0_ratio")]
    pub v0_ratio: f64,
}

mod defaults {
    pub fn n() -> usize {
        8
    }
    pub fn lambda() -> f64 {
        1.0
    }
    pub fn ly() -> f64 {
        2.0
    }
    pub fn delta() -> f64 {
        0.01
    }
    pub fn v0_ratio() -> f64 {
        0.01
    }
}

impl Default for Case {
    fn default() -> Self {
        Case {
            n: defaults::n(),
            fluid_modes: None,
            lambda: defaults::lambda(),
            ly: defaults::ly(),
            delta: defaults::delta(),
            v0_ratio: defaults::v0_ratio(),
        }
    }
}

impl Case {
    /// A short label: `lambda=0.1 L_y=2 Delta=0.01 N=8`.
    pub fn label(&self) -> String {
        format!(
            "lambda={} L_y={} Delta={} v0/vcr={} N={}{}",
            self.lambda,
            self.ly,
            self.delta,
            self.v0_ratio,
            self.n,
            self.fluid_modes
                .map(|m| format!(" M={m}"))
                .unwrap_or_default()
        )
    }

    /// Validate into the library's typed parameters.
    pub fn truncation(&self) -> Result<crate::Truncation, Error> {
        Ok(match self.fluid_modes {
            None => crate::Truncation::new(self.n)?,
            Some(m) => crate::Truncation::with_fluid_modes(self.n, m)?,
        })
    }

    /// $(\lambda, L_y)$.
    pub fn chamber(&self) -> Result<crate::Chamber, Error> {
        crate::Chamber::new(self.lambda, self.ly)
    }

    /// $\Delta$.
    pub fn excess(&self) -> Result<crate::Excess, Error> {
        crate::Excess::new(self.delta)
    }

    /// $v_{du}(0)$.
    pub fn initial_volume(&self) -> Result<crate::InitialVolume, Error> {
        crate::InitialVolume::from_ratio(self.excess()?, self.v0_ratio)
    }

    /// Validate every field (N, M, lambda, L_y, Delta, v0_ratio). N and M are limited to
    /// [`MAX_CASE_MODES`]: some checks (the 2-D quadratures of MAT-2) grow like N^2 M^2.
    pub fn validate(&self) -> Result<(), Error> {
        self.truncation()?;
        let m = self.fluid_modes.unwrap_or(self.n.saturating_sub(1));
        if self.n > MAX_CASE_MODES || m > MAX_CASE_MODES {
            return Err(Error::OutOfRange {
                name: "n",
                value: self.n.max(m) as f64,
                range: format!("N and M at most {MAX_CASE_MODES} in a claims case"),
            });
        }
        self.chamber()?;
        self.initial_volume()?;
        Ok(())
    }

    /// The same case with another $\lambda$ / N.
    pub fn with(&self, lambda: f64, n: usize) -> Case {
        Case {
            lambda,
            n,
            fluid_modes: None,
            ..self.clone()
        }
    }
}

/// The default cases: the paper's ($\Delta = 0.01$, $L_y = 2$, $\lambda \in \{0.01, 0.1, 10, 100\}$,
/// $v_{du}(0) = 0.01 v_{du}^{cr}$) and a spread ($L_y$ from 0.5 to 5, $\lambda$ from 1e-3 to 1e3).
pub fn default_cases() -> Vec<Case> {
    let paper = [0.01, 0.1, 10.0, 100.0].map(|lambda| Case {
        lambda,
        ..Case::default()
    });
    let spread = [(1e-3, 0.5), (1.0, 1.0), (0.3, 3.3), (1e3, 5.0)].map(|(lambda, ly)| Case {
        lambda,
        ly,
        ..Case::default()
    });
    paper.into_iter().chain(spread).collect()
}

/// What an entry is: a check counted toward its claim's verdict, a diagnostic that cannot fail
/// by design (a constraint preserved by construction: reported, never counted), or a finding
/// beyond the paper (a comparison the paper does not make: reported apart, never counted).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Kind {
    /// Counted toward the claim's verdict.
    #[serde(rename = "check")]
    Check,
    /// Cannot fail by design; reported in `diagnostics`.
    #[serde(rename = "diagnostic")]
    Diagnostic,
    /// The project's own comparison; reported in `beyond_the_paper`.
    #[serde(rename = "beyond the paper")]
    Beyond,
}

/// One check's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Entry {
    /// Check id, e.g. `LIN-2a`.
    pub id: String,
    /// Equation label(s).
    pub label: String,
    /// The case (or `global`).
    pub case: String,
    /// What is compared.
    pub what: String,
    /// The verdict.
    pub verdict: Verdict,
    /// The paper's value (closed form evaluated, or the printed number).
    pub closed_form: f64,
    /// The independent numerical value.
    pub numeric: f64,
    /// |closed_form - numeric|.
    pub abs_err: f64,
    /// abs_err / |closed_form| (NaN, JSON null, where the closed form is 0).
    pub rel_err: f64,
    /// The tolerance of the rule.
    pub tolerance: f64,
    /// The rule, in words.
    pub rule: String,
    /// The independent route of the numeric side, in words.
    pub route: String,
    /// The closed forms ([`crate::closed_form::ids`]) the closed-form side evaluates: the
    /// mutation guard perturbs each and requires the verdict to change.
    pub cites: Vec<&'static str>,
    /// Check, diagnostic, or beyond the paper.
    pub kind: Kind,
    /// A statement with no closed form to perturb (a sign, a trend, or the agreement of two
    /// computations): the mutation guard lists it and judges it by its rule alone.
    pub statement: bool,
    /// The rule itself (for the guard).
    #[serde(skip)]
    pub judged_by: Rule,
}

impl Entry {
    /// Name the independent route of the numeric side.
    pub fn route(mut self, route: impl Into<String>) -> Entry {
        self.route = route.into();
        self
    }

    /// The closed forms the closed-form side evaluates.
    pub fn cites(mut self, ids: &[&'static str]) -> Entry {
        self.cites = ids.to_vec();
        self
    }

    /// A statement with no closed form (a sign, a trend, two computations that must agree).
    pub fn statement(mut self) -> Entry {
        self.statement = true;
        self
    }

    /// A diagnostic: cannot fail by design; `why` says why, and it is not counted.
    pub fn diagnostic(mut self, why: &str) -> Entry {
        self.kind = Kind::Diagnostic;
        self.route = format!("{} (diagnostic: {why})", self.route);
        self
    }

    /// A comparison the paper does not make: reported apart, sets no verdict.
    pub fn beyond_the_paper(mut self) -> Entry {
        self.kind = Kind::Beyond;
        self
    }
}

/// An asymptotic statement tested in its limit: `numeric(x)` against `limit(x)` along `xs`
/// (approaching the limit), the counted check at the last point, and the observed order
/// $p$ of the relative error, $e \propto x^{\pm p}$ from the last two points, reported beyond
/// the paper against the order of the expansion (1 for every limit here).
#[allow(clippy::too_many_arguments)]
fn in_the_limit(
    setting: &str,
    id: &str,
    order_id: &str,
    label: &str,
    what: &str,
    cite: &'static str,
    route: &str,
    xs: &[f64],
    limit: impl Fn(f64) -> f64,
    numeric: impl Fn(f64) -> Result<f64, Error>,
) -> Result<Vec<Entry>, Error> {
    let mut errors = Vec::new();
    let (mut c, mut v) = (f64::NAN, f64::NAN);
    for &x in xs {
        (c, v) = (limit(x), numeric(x)?);
        errors.push(((v - c) / c).abs());
    }
    let k = xs.len() - 1;
    let order = ((errors[k] / errors[k - 1]).ln() / (xs[k] / xs[k - 1]).ln()).abs();
    let seq: Vec<String> = xs
        .iter()
        .zip(&errors)
        .map(|(x, e)| format!("{x:e}: {e:.2e}"))
        .collect();
    Ok(vec![
        entry(
            id,
            label,
            &format!("x = {:e}, {setting}", xs[k]),
            &format!("{what}; relative error along x = {}", seq.join(", ")),
            Rule::Qualitative,
            c,
            v,
        )
        .route(route)
        .cites(&[cite]),
        entry(
            order_id,
            label,
            &format!("x = {:e} .. {:e}, {setting}", xs[0], xs[k]),
            &format!("{what}: observed order of the relative error in x"),
            Rule::Qualitative,
            1.0,
            order,
        )
        .route(format!("{route}, along the sequence"))
        .statement()
        .beyond_the_paper(),
    ])
}

/// Build an entry and judge it (add its route with [`Entry::route`] and the closed forms it
/// cites with [`Entry::cites`]).
pub fn entry(
    id: &str,
    label: &str,
    case: &str,
    what: &str,
    rule: Rule,
    closed_form: f64,
    numeric: f64,
) -> Entry {
    let abs_err = (closed_form - numeric).abs();
    Entry {
        id: id.to_string(),
        label: label.to_string(),
        case: case.to_string(),
        what: what.to_string(),
        verdict: rule.judge(closed_form, numeric),
        closed_form,
        numeric,
        abs_err,
        // Undefined (JSON null) where the closed form is 0: those checks are absolute.
        rel_err: if closed_form == 0.0 {
            f64::NAN
        } else {
            abs_err / closed_form.abs()
        },
        tolerance: rule.tolerance(),
        rule: rule.describe(),
        route: String::new(),
        cites: Vec::new(),
        kind: Kind::Check,
        statement: false,
        judged_by: rule,
    }
}

/// Whether a claim runs per case or once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scope {
    /// Once per parameter case.
    PerCase,
    /// Once, on cases of its own (sweeps, limits, fixed examples).
    Global,
}

/// A claim of the paper.
pub struct Claim {
    /// Id, e.g. `LIN-2`.
    pub id: &'static str,
    /// Equation labels.
    pub labels: &'static str,
    /// One-line statement.
    pub statement: &'static str,
    /// Per case or once.
    pub scope: Scope,
    /// The checks (for `Scope::Global` the case argument carries only N, Delta defaults).
    pub run: Checks,
}

/// The function that computes a claim's entries for one case.
pub type Checks = std::sync::Arc<dyn Fn(&Case) -> Result<Vec<Entry>, Error> + Send + Sync>;

/// A claim of your own, checked like the paper's (the registry is built from the same
/// [`Claim`]): `closed_form` evaluates your formula (report it through
/// [`crate::closed_form::claimed`] under an id listed in `cites`, so the mutation guard can
/// perturb it), `route` computes the same quantity by another road named `route_name`, and
/// `rule` judges them. `examples/own_claim.rs` is a whole example.
///
/// ```
/// use fluttering_runtime::claims::{self, Case, Rule, Scope, Verdict};
/// use fluttering_runtime::closed_form::claimed;
/// use fluttering_runtime::small::{matrices::ModalMatrices, stability};
/// use fluttering_runtime::{Chamber, Truncation};
/// use std::f64::consts::PI;
/// // sigma^2 (1 + 8 L_y/(pi^2 lambda)) = 3 pi^4 at N = 2.
/// let mine = claims::custom(
///     "MY-1",
///     "sigma^2 (1 + 8 L_y/(pi^2 lambda)) = 3 pi^4 at N = 2",
///     Scope::PerCase,
///     Rule::Identity { rtol: 1e-10, why: "exact" },
///     &["my-identity"],
///     |_| claimed("my-identity", 3.0 * PI.powi(4)),
///     "eigen-solve of the N = 2 pencil",
///     |c| {
///         let m = ModalMatrices::new(Truncation::new(2)?, Chamber::new(c.lambda, c.ly)?);
///         let s = stability::growth_rate(&m)?;
///         Ok(s * s * (1.0 + 8.0 * c.ly / (PI * PI * c.lambda)))
///     },
/// );
/// let cases = [Case { lambda: 0.3, ..Case::default() }];
/// let report = claims::run_claims(std::slice::from_ref(&mine), &cases);
/// assert_eq!(report.summary[0].verdict, Verdict::Holds);
/// let guard = claims::guard::guard_claims(&[mine], &cases);
/// assert!(guard.survived.is_empty() && guard.caught.len() == 1);
/// ```
#[allow(clippy::too_many_arguments)]
pub fn custom(
    id: &'static str,
    statement: &'static str,
    scope: Scope,
    rule: Rule,
    cites: &'static [&'static str],
    closed_form: impl Fn(&Case) -> f64 + Send + Sync + 'static,
    route_name: &'static str,
    route: impl Fn(&Case) -> Result<f64, Error> + Send + Sync + 'static,
) -> Claim {
    Claim {
        id,
        labels: "",
        statement,
        scope,
        run: std::sync::Arc::new(move |case: &Case| {
            let label = match scope {
                Scope::PerCase => case.label(),
                Scope::Global => "global".to_string(),
            };
            Ok(vec![entry(
                id,
                "",
                &label,
                statement,
                rule,
                closed_form(case),
                route(case)?,
            )
            .route(route_name)
            .cites(cites)])
        }),
    }
}

/// Every claim of the registry (`docs/method/claims-and-verdicts.md#claim-families`), in order.
pub fn registry() -> Vec<Claim> {
    let mut all = Vec::new();
    all.extend(mat::claims());
    all.extend(sta::claims());
    all.extend(lin::claims());
    all.extend(dyn_claims::claims());
    all.extend(dim::claims());
    all.extend(fin::claims());
    all.extend(dis::claims());
    all
}

/// One claim's line of the report: its worst verdict and worst check.
#[derive(Clone, Debug, Serialize)]
pub struct ClaimSummary {
    /// Claim id, e.g. `LIN-2`.
    pub id: String,
    /// The claim's statement.
    pub statement: String,
    /// The worst verdict of its counted checks.
    pub verdict: Verdict,
    /// Counted checks.
    pub checks: usize,
    /// The check with the largest error relative to its tolerance (id, case), and that ratio
    /// (for the `bound` rule, the amount by which the bound is exceeded, 0 when it holds).
    pub worst: Option<(String, String, f64)>,
}

/// The result of running claims.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Every counted (claim, case) check.
    pub claims: Vec<Entry>,
    /// One line per claim.
    pub summary: Vec<ClaimSummary>,
    /// Consistency checks that cannot fail by design: reported, never counted.
    pub diagnostics: Vec<Entry>,
    /// The project's own comparisons beyond the paper: reported apart, never counted.
    pub beyond_the_paper: Vec<Entry>,
    /// Checks that could not be computed: (claim id, case, error).
    pub errors: Vec<(String, String, String)>,
}

/// The claim id of an entry id (`LIN-2a` -> `LIN-2`).
pub fn claim_of(entry_id: &str) -> &str {
    entry_id.trim_end_matches(|c: char| c.is_ascii_lowercase())
}

/// Whether `claim` is selected by `only` (an id like `LIN-2` or a family like `LIN`).
fn selected(claim: &Claim, only: Option<&str>) -> bool {
    only.is_none_or(|prefix| {
        claim.id == prefix
            || claim.id.starts_with(&format!("{prefix}-"))
            || prefix == claim.id.split('-').next().unwrap_or("")
    })
}

/// The cases a claim runs on: every case, or its own (once).
pub fn cases_of(claim: &Claim, cases: &[Case]) -> Vec<Case> {
    match claim.scope {
        Scope::PerCase => cases.to_vec(),
        Scope::Global => vec![Case::default()],
    }
}

/// How far an entry is from its rule: error over tolerance (1 at the edge of `holds`).
fn severity(e: &Entry) -> f64 {
    match e.judged_by {
        Rule::Bound => (e.numeric - e.closed_form).max(0.0),
        Rule::Zero { atol, .. } => e.numeric.abs() / atol.max(f64::MIN_POSITIVE),
        Rule::Decimal { unit } => e.abs_err / (0.5 * unit),
        Rule::Identity { rtol, .. } => e.rel_err / rtol,
        Rule::Qualitative => e.rel_err / 0.01,
    }
}

/// Run the registry (or the claims whose id starts with `only`) on `cases`.
pub fn run(cases: &[Case], only: Option<&str>) -> Report {
    run_with_progress(cases, only, &|_, _| {})
}

/// [`run`], calling `progress(done, total)` after each (claim, case) (from whichever thread
/// finished it).
pub fn run_with_progress(
    cases: &[Case],
    only: Option<&str>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Report {
    let registry: Vec<Claim> = registry()
        .into_iter()
        .filter(|c| selected(c, only))
        .collect();
    run_claims_with_progress(&registry, cases, progress)
}

/// Run `claims` (your own, [`custom`], or a selection of the registry's) on `cases`.
pub fn run_claims(claims: &[Claim], cases: &[Case]) -> Report {
    run_claims_with_progress(claims, cases, &|_, _| {})
}

/// [`run_claims`] with progress.
///
/// The (claim, case) runs are independent and go to rayon's threads; each is computed whole
/// by one thread and the results are assembled in registry order, so the report is
/// bit-identical to a one-thread run (`RAYON_NUM_THREADS=1`; tested).
pub fn run_claims_with_progress(
    registry: &[Claim],
    cases: &[Case],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Report {
    use rayon::prelude::*;
    let total: usize = registry.iter().map(|c| cases_of(c, cases).len()).sum();
    let jobs: Vec<(usize, Case)> = registry
        .iter()
        .enumerate()
        .flat_map(|(i, c)| cases_of(c, cases).into_iter().map(move |case| (i, case)))
        .collect();
    let done = std::sync::atomic::AtomicUsize::new(0);
    // One job per leaf: a few jobs (the nonlinear runs of FIN-3..5) take most of the time, and
    // rayon's default splitting left them on one thread (3.4 s instead of 1.8 s). Started from
    // the end of the registry, where the long jobs are (FIN, DIS): begun last, they left one
    // thread idle at the end (verify 1.51 -> 1.42 s). Each job is still computed whole by one
    // thread, and the results are put back in the registry's order.
    let mut results: Vec<Result<Vec<Entry>, Error>> = jobs
        .par_iter()
        .rev()
        .with_max_len(1)
        .map(|(i, case)| {
            let r = run_one(&registry[*i], case);
            progress(
                done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1,
                total,
            );
            r
        })
        .collect();
    results.reverse();
    let mut results = results.drain(..);
    let mut report = Report {
        claims: Vec::new(),
        summary: Vec::new(),
        diagnostics: Vec::new(),
        beyond_the_paper: Vec::new(),
        errors: Vec::new(),
    };
    // The claims every statement of which is proved symbolically (a few milliseconds).
    let proved = fluttering_derive::proofs::proved_claims();
    for claim in registry {
        let mut counted: Vec<Entry> = Vec::new();
        for case in cases_of(claim, cases) {
            let result = results.next().expect("one result per job");
            match result {
                Ok(entries) => {
                    for e in entries {
                        match e.kind {
                            Kind::Check => counted.push(e),
                            Kind::Diagnostic => report.diagnostics.push(e),
                            Kind::Beyond => report.beyond_the_paper.push(e),
                        }
                    }
                }
                Err(e) => report
                    .errors
                    .push((claim.id.to_string(), case.label(), e.to_string())),
            }
        }
        if let Some(mut verdict) = counted.iter().map(|e| e.verdict).max() {
            if verdict == Verdict::Holds && proved.contains(&claim.id) {
                verdict = Verdict::Proved;
            }
            let worst = counted
                .iter()
                .max_by(|a, b| severity(a).total_cmp(&severity(b)))
                .map(|e| (e.id.clone(), e.case.clone(), severity(e)));
            report.summary.push(ClaimSummary {
                id: claim.id.to_string(),
                statement: claim.statement.to_string(),
                verdict,
                checks: counted.len(),
                worst,
            });
        }
        report.claims.extend(counted);
    }
    report
}

/// One claim on one case (every field of the case validated first, whether or not the claim
/// uses it).
pub fn run_one(claim: &Claim, case: &Case) -> Result<Vec<Entry>, Error> {
    case.validate()?;
    (claim.run)(case)
}
