//! `fluttering verify` (and `fluttering` alone): run the claims registry and print the table.

use crate::output::{num, render, Format, Table};
use fluttering_runtime::claims::{self, Case, Report};
use serde::Serialize;

/// `--only`, `--cases`.
#[derive(clap::Args, Debug, Default)]
pub struct Args {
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
    claims: &'a [claims::Entry],
    summary: std::collections::BTreeMap<&'a str, &'a str>,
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
            return Err(format!("--only: no claim or family {only:?} (ids look like MAT-1, LIN-2; families MAT, STA, LIN, DYN, DIM, FIN)"));
        }
    }
    let report = claims::run(&cases, args.only.as_deref());
    Ok((
        render_report(&report, &cases, format),
        report.errors.is_empty(),
    ))
}

fn render_report(report: &Report, cases: &[Case], format: Format) -> String {
    let summary: std::collections::BTreeMap<&str, &str> = report
        .summary
        .iter()
        .map(|(id, v)| (id.as_str(), v.as_str()))
        .collect();
    let json = Json {
        cases,
        claims: &report.claims,
        summary: summary.clone(),
        errors: report
            .errors
            .iter()
            .map(|(id, case, e)| serde_json::json!({"id": id, "case": case, "error": e}))
            .collect(),
    };
    let mut t = Table::new(
        format!(
            "Claims of 'Fluttering induced flow in a closed chamber': {} checks on {} cases",
            report.claims.len(),
            cases.len()
        ),
        &[
            "id",
            "verdict",
            "closed_form",
            "numeric",
            "rel_err",
            "case",
            "what",
        ],
    );
    for e in &report.claims {
        let show = |x: f64| if x.is_nan() { "-".to_string() } else { num(x) };
        t.push(vec![
            e.id.clone(),
            e.verdict.as_str().into(),
            show(e.closed_form),
            show(e.numeric),
            show(e.rel_err),
            e.case.clone(),
            e.what.clone(),
        ]);
    }
    let mut s = Table::new("Summary: worst verdict per claim", &["claim", "verdict"]);
    for (id, v) in &report.summary {
        s.push(vec![id.clone(), v.as_str().into()]);
    }
    let mut tables = vec![t, s];
    if !report.errors.is_empty() {
        let mut e = Table::new(
            "Checks that could not be computed",
            &["claim", "case", "error"],
        );
        for (id, case, err) in &report.errors {
            e.push(vec![id.clone(), case.clone(), err.clone()]);
        }
        tables.push(e);
    }
    render(format, &json, &tables)
}
