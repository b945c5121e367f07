//! The claims registry on its default cases: every entry's verdict and numbers against the
//! committed golden file `tests/golden/claims.json`, so a change in the numerics that flips a
//! verdict, either way, or moves a reported number fails here.
//!
//! Entries of the `vanishes` rule (a residual or drift that must be 0) are round-off-sized: for
//! those the verdict is asserted and the number must stay within the rule's tolerance.
//! Every other number must match the golden value to 1e-7 relative.
//!
//! To refresh after an intended change: `UPDATE_GOLDEN=1 cargo test --release --test claims`,
//! then review the diff of the golden file.

use fluttering_runtime::claims::{self, Verdict};
use serde_json::{json, Value};

const GOLDEN: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/claims.json");

fn key(e: &Value) -> String {
    format!(
        "{} | {} | {}",
        e["id"].as_str().unwrap_or(""),
        e["case"].as_str().unwrap_or(""),
        e["what"].as_str().unwrap_or("")
    )
}

fn close(a: f64, b: f64) -> bool {
    (a.is_nan() && b.is_nan()) || a == b || (a - b).abs() <= 1e-7 * a.abs().max(b.abs())
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

#[test]
fn every_verdict_and_number_matches_the_golden_file() {
    let report = claims::run(&claims::default_cases(), None);
    assert!(
        report.errors.is_empty(),
        "checks that could not be computed: {:?}",
        report.errors
    );
    let current: Vec<Value> = report
        .claims
        .iter()
        .chain(&report.beyond_the_paper)
        .chain(&report.diagnostics)
        .map(|e| json!({"id": e.id, "kind": e.kind, "case": e.case, "what": e.what, "verdict": e.verdict, "closed_form": e.closed_form, "numeric": e.numeric, "tolerance": e.tolerance, "rule": e.rule, "route": e.route, "cites": e.cites}))
        .collect();
    if std::env::var("UPDATE_GOLDEN").is_ok() {
        let text = serde_json::to_string_pretty(&current).unwrap() + "\n";
        std::fs::write(GOLDEN, text).unwrap();
        return;
    }
    let golden: Vec<Value> =
        serde_json::from_str(&std::fs::read_to_string(GOLDEN).expect("golden file")).unwrap();
    assert_eq!(golden.len(), current.len(), "number of entries changed");
    let mut problems = Vec::new();
    for (g, c) in golden.iter().zip(&current) {
        if key(g) != key(c) {
            problems.push(format!(
                "entry order/identity changed: {} vs {}",
                key(g),
                key(c)
            ));
            continue;
        }
        if g["verdict"] != c["verdict"] {
            problems.push(format!(
                "{}: verdict {} -> {}",
                key(c),
                g["verdict"],
                c["verdict"]
            ));
        }
        let (gc, cc) = (num(&g["closed_form"]), num(&c["closed_form"]));
        if !close(gc, cc) {
            problems.push(format!("{}: closed form {gc:e} -> {cc:e}", key(c)));
        }
        let cn = num(&c["numeric"]);
        let vanishes = c["rule"].as_str().unwrap_or("").starts_with("vanishes");
        if vanishes {
            let tol = num(&c["tolerance"]);
            if c["verdict"] == json!(Verdict::Holds) && cn.abs() > tol {
                problems.push(format!("{}: residual {cn:e} above {tol:e}", key(c)));
            }
        } else if !close(num(&g["numeric"]), cn) {
            problems.push(format!(
                "{}: numeric {:e} -> {cn:e}",
                key(c),
                num(&g["numeric"])
            ));
        }
    }
    assert!(
        problems.is_empty(),
        "{} differences:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

#[test]
fn the_known_findings_stay_found() {
    // The claims that fail, with both numbers (see docs/claims.md).
    let report = claims::run(&claims::default_cases(), None);
    let find = |id: &str| {
        report
            .claims
            .iter()
            .find(|e| e.id == id)
            .unwrap_or_else(|| panic!("{id}"))
    };
    // DYN-4: the paper's 2.9 against the exact N = 2 constant (3+pi^2)/2 (2-sqrt3)^(sqrt3/2),
    // computed by hand here: 6.434802200544679 * 0.319653...
    let exact =
        (3.0 + std::f64::consts::PI.powi(2)) / 2.0 * (2.0 - 3f64.sqrt()).powf(3f64.sqrt() / 2.0);
    let c = find("DYN-4a");
    assert_eq!(c.verdict, Verdict::Fails);
    // At lambda = 1e6 the constant sits O(1/lambda) = 4e-7 below its limit.
    assert!(
        (c.numeric / exact - 1.0).abs() < 1e-6,
        "c from the simulations: {} vs {exact}",
        c.numeric
    );
    assert!((exact - 2.0569043463).abs() < 1e-9);
    // MAT-3 holds: am-sol is the stationary point; that it is a maximum in the fluid
    // coefficients is a note on the word "minimize", reported beyond the paper.
    assert!(report
        .summary
        .iter()
        .any(|c| c.id == "MAT-3" && c.verdict == Verdict::Holds));
    let note = report
        .beyond_the_paper
        .iter()
        .find(|e| e.id == "MAT-3b")
        .expect("MAT-3b note");
    assert!(note.numeric < 0.0, "a maximum: {}", note.numeric);
    let b = find("LIN-7e");
    assert_eq!(
        b.verdict,
        Verdict::HoldsApproximately,
        "16/(3 pi^6) = 5.5475e-3 rounds to 5.55e-3"
    );
}

#[test]
fn only_filters_by_claim_and_family() {
    let cases = vec![claims::Case::default()];
    let one = claims::run(&cases, Some("LIN-2"));
    assert!(one
        .claims
        .iter()
        .all(|e| claims::claim_of(&e.id) == "LIN-2"));
    assert!(!one.claims.is_empty());
    let fam = claims::run(&cases, Some("STA"));
    assert!(fam.claims.iter().all(|e| e.id.starts_with("STA-")));
    assert_eq!(fam.summary.len(), 6);
}

/// The mutation guard: every counted check that holds must change its verdict when
/// the closed form it cites is perturbed beyond its rule; a check that survives its own
/// mutation, or that holds without citing a closed form, is a defect.
#[test]
fn every_check_fails_under_its_own_mutation() {
    let g = claims::guard::guard(&claims::default_cases(), None);
    println!(
        "mutation guard: {} perturbations caught, {} survived; {} sign/trend statements without a closed form",
        g.caught.len(),
        g.survived.len(),
        g.statements.len()
    );
    let survived: Vec<String> = g
        .survived
        .iter()
        .map(|m| format!("{} [{} x {}]", m.check, m.closed_form, m.factor))
        .collect();
    assert!(
        survived.is_empty(),
        "checks that survive their mutation:\n{}",
        survived.join("\n")
    );
    assert!(
        g.uncited.is_empty(),
        "counted checks with no closed form:\n{}",
        g.uncited.join("\n")
    );
}

/// The registry runs its (claim, case) jobs on rayon's threads; every result is computed by
/// one thread and assembled in order, so the report is bit-identical to a one-thread run.
#[test]
fn parallel_verdicts_are_bit_identical_to_one_thread() {
    let cases = claims::default_cases();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| claims::run(&cases, None));
    let many = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .unwrap()
        .install(|| claims::run(&cases, None));
    let text = |r: &claims::Report| serde_json::to_string(r).unwrap();
    assert_eq!(text(&one), text(&many));
}
