//! `fluttering verify` (and `fluttering` alone): run the claims registry and print the table.

use crate::output::{num, render, short, Format, Table};
use fluttering_runtime::claims::{self, Case, Report};
use serde::Serialize;

/// `--only`, `--cases`, `--checks`.
#[derive(clap::Args, Debug, Default)]
pub struct Args {
    /// List every check (one row per check and case) instead of one line per claim.
    #[arg(long)]
    pub checks: bool,
    /// Run only this claim (`LIN-2`) or family (`LIN`).
    #[arg(long)]
    pub only: Option<String>,
    /// Parameter cases, TOML or JSON: a list of tables with any of n, fluid_modes, lambda, ly,
    /// delta, v0_ratio (TOML: `[[case]]` tables).
    #[arg(long)]
    pub cases: Option<std::path::PathBuf>,
}

#[derive(Serialize)]
struct Json<'a> {
    cases: &'a [Case],
    /// Every counted check.
    claims: &'a [claims::Entry],
    /// Claim id -> worst verdict.
    summary: std::collections::BTreeMap<&'a str, &'a str>,
    /// One line per claim: statement, verdict, number of checks, worst check.
    claims_summary: &'a [claims::ClaimSummary],
    diagnostics: &'a [claims::Entry],
    beyond_the_paper: &'a [claims::Entry],
    errors: Vec<serde_json::Value>,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct TomlCases {
    case: Vec<Case>,
}

/// Parse a `--cases` file; errors name the line and field where the parser knows them.
pub fn load_cases(path: &std::path::Path) -> Result<Vec<Case>, String> {
    let text =
        std::fs::read_to_string(path).map_err(|e| format!("--cases {}: {e}", path.display()))?;
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
    parse_cases(&text, &path.display().to_string(), ext)
}

/// Parse the text of a `--cases` file named `name` with extension `ext` (`json`, `toml`, or
/// anything else: JSON if it parses as JSON, else TOML) and validate every case.
pub fn parse_cases(text: &str, name: &str, ext: &str) -> Result<Vec<Case>, String> {
    let is_json =
        ext == "json" || (ext != "toml" && serde_json::from_str::<serde_json::Value>(text).is_ok());
    let cases: Vec<Case> = if is_json {
        serde_json::from_str(text).map_err(|e| {
            format!(
                "--cases {name}: line {}, column {}: {e}",
                e.line(),
                e.column()
            )
        })?
    } else {
        let t: TomlCases = toml::from_str(text).map_err(|e| {
            // The parser's span covers the offending table; point at the named field if the
            // message names one (`unknown field `x``), else at the span's first line.
            let line = e.span().map(|s| {
                let field = e.message().split('`').nth(1).filter(|f| !f.is_empty());
                let at = field
                    .and_then(|f| {
                        text.get(s.start..)
                            .and_then(|rest| rest.find(f))
                            .map(|i| s.start + i)
                    })
                    .unwrap_or(s.start);
                text.get(..at).unwrap_or(text).matches('\n').count() + 1
            });
            format!(
                "--cases {name}{}: {}",
                line.map(|l| format!(": line {l}")).unwrap_or_default(),
                e.message()
            )
        })?;
        t.case
    };
    if cases.is_empty() {
        return Err(format!("--cases {name}: no cases"));
    }
    for (i, c) in cases.iter().enumerate() {
        if let Err(e) = c.validate() {
            return Err(format!("--cases {name}: case {}: {e}", i + 1));
        }
    }
    Ok(cases)
}

/// Run and render; the bool says whether every check could be computed.
pub fn run(args: &Args, format: Format) -> Result<(String, bool), String> {
    let cases = match &args.cases {
        Some(p) => load_cases(p)?,
        None => claims::default_cases(),
    };
    if let Some(only) = &args.only {
        let known = claims::registry()
            .iter()
            .any(|c| c.id == only || c.id.starts_with(&format!("{only}-")));
        if !known {
            // The families from the registry itself, so the message cannot go stale.
            let mut families: Vec<&str> = claims::registry()
                .iter()
                .filter_map(|c| c.id.split('-').next())
                .collect();
            families.dedup();
            return Err(format!(
                "--only: no claim or family {only:?} (ids look like MAT-1, LIN-2; families {})",
                families.join(", ")
            ));
        }
    }
    let report = progress_run(&cases, args.only.as_deref());
    Ok((
        render_report(&report, &cases, format, args.checks),
        report.errors.is_empty(),
    ))
}

/// Run the registry with a progress line on stderr when it is a terminal.
fn progress_run(cases: &[Case], only: Option<&str>) -> Report {
    use std::io::IsTerminal;
    if !std::io::stderr().is_terminal() {
        return claims::run(cases, only);
    }
    let bar = indicatif::ProgressBar::new(0).with_style(
        indicatif::ProgressStyle::with_template(
            "verify {bar:30} {pos}/{len} (claim, case) runs, {elapsed}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let report = claims::run_with_progress(cases, only, &|done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    });
    bar.finish_and_clear();
    report
}

/// At most `n` characters, cut at a word with an ellipsis.
fn clip(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        return s.to_string();
    }
    let cut: String = s.chars().take(n - 1).collect();
    let cut = cut.rsplit_once(' ').map_or(cut.as_str(), |(a, _)| a);
    format!("{cut}…")
}

fn render_report(report: &Report, cases: &[Case], format: Format, checks: bool) -> String {
    let summary: std::collections::BTreeMap<&str, &str> = report
        .summary
        .iter()
        .map(|c| (c.id.as_str(), c.verdict.as_str()))
        .collect();
    let json = Json {
        cases,
        claims: &report.claims,
        summary,
        claims_summary: &report.summary,
        diagnostics: &report.diagnostics,
        beyond_the_paper: &report.beyond_the_paper,
        errors: report
            .errors
            .iter()
            .map(|(id, case, e)| serde_json::json!({"id": id, "case": case, "error": e}))
            .collect(),
    };
    let show = |x: f64| {
        if x.is_nan() {
            "-".to_string()
        } else {
            short(x)
        }
    };
    let full = |x: f64| if x.is_nan() { String::new() } else { num(x) };
    let mut tables = Vec::new();
    if checks || format == Format::Csv {
        let mut t = Table::new(
            format!(
                "Every check of 'Fluttering induced flow in a closed chamber': {} checks on {} cases",
                report.claims.len(),
                cases.len()
            ),
            &[
                "id",
                "verdict",
                "closed_form",
                "numeric",
                "rel_err",
                "tolerance",
                "case",
                "what",
                "route",
            ],
        )
        .align_left(&[0, 1, 6, 7, 8]);
        for e in &report.claims {
            let n = if format == Format::Csv { full } else { show };
            t.push(vec![
                e.id.clone(),
                e.verdict.as_str().into(),
                n(e.closed_form),
                n(e.numeric),
                n(e.rel_err),
                n(e.tolerance),
                e.case.clone(),
                e.what.clone(),
                e.route.clone(),
            ]);
        }
        tables.push(t);
    } else {
        let counted: usize = report.summary.iter().map(|c| c.checks).sum();
        let mut t = Table::new(
            format!(
                "Claims of 'Fluttering induced flow in a closed chamber': {} claims, {counted} checks on {} cases (--checks lists every check)",
                report.summary.len(),
                cases.len()
            ),
            &["claim", "statement", "verdict", "worst check", "err/tol"],
        )
        .align_left(&[0, 1, 2, 3]);
        for c in &report.summary {
            let (worst, ratio) = match &c.worst {
                Some((id, _, r)) => (
                    id.clone(),
                    if format == Format::Csv {
                        num(*r)
                    } else {
                        short(*r)
                    },
                ),
                None => (String::new(), String::new()),
            };
            let statement = if format == Format::Table {
                clip(&c.statement, 60)
            } else {
                c.statement.clone()
            };
            t.push(vec![
                c.id.clone(),
                statement,
                c.verdict.as_str().into(),
                worst,
                ratio,
            ]);
        }
        tables.push(t);
    }
    if format != Format::Csv && !report.beyond_the_paper.is_empty() {
        let mut b = Table::new(
            "Beyond the paper (the project's own comparisons; they set no verdict)",
            &["id", "closed_form", "numeric", "rel_err", "case", "what"],
        )
        .align_left(&[0, 4, 5]);
        let text = |s: &str, n: usize| {
            if format == Format::Table {
                clip(s, n)
            } else {
                s.to_string()
            }
        };
        for e in &report.beyond_the_paper {
            b.push(vec![
                e.id.clone(),
                show(e.closed_form),
                show(e.numeric),
                show(e.rel_err),
                text(&e.case, 28),
                text(&e.what, 36),
            ]);
        }
        tables.push(b);
    }
    if format != Format::Csv && !report.errors.is_empty() {
        let mut e = Table::new(
            "Checks that could not be computed",
            &["claim", "case", "error"],
        )
        .align_left(&[0, 1, 2]);
        for (id, case, err) in &report.errors {
            e.push(vec![id.clone(), case.clone(), err.clone()]);
        }
        tables.push(e);
    }
    render(format, &json, &tables)
}
