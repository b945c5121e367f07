//! Output formats shared by every subcommand: `table` (for people), `json`, `csv`, `md`.

use serde::Serialize;

/// `--format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Aligned plain-text tables.
    Table,
    /// One JSON document, snake_case keys.
    Json,
    /// Comma-separated rows with a header.
    Csv,
    /// Markdown tables.
    Md,
}

/// A titled table of rows, rendered in any of the formats.
pub struct Table {
    pub title: String,
    pub header: Vec<String>,
    pub rows: Vec<Vec<String>>,
    /// Columns aligned left in the plain form (text); the rest align right (numbers).
    pub left: Vec<usize>,
    /// The file stem under `--out DIR` (`DIR/NAME.csv`).
    pub name: String,
    /// Cells shown as written, not shortened to 6 digits (a table whose point is in the last
    /// digits, as a convergence study's).
    pub exact: bool,
}

impl Table {
    pub fn new(title: impl Into<String>, header: &[&str]) -> Table {
        Table {
            title: title.into(),
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
            left: Vec::new(),
            name: "table".into(),
            exact: false,
        }
    }

    /// Show the cells as written ([`Table::exact`]).
    pub fn exact(mut self) -> Table {
        self.exact = true;
        self
    }

    /// Name the table's file under `--out DIR`.
    pub fn named(mut self, name: &str) -> Table {
        self.name = name.to_string();
        self
    }

    /// A tidy table of one row: `columns` as header, `values` as the row (a summary of
    /// quantities as one observation).
    pub fn one_row(name: &str, title: impl Into<String>, pairs: &[(&str, String)]) -> Table {
        let mut t =
            Table::new(title, &pairs.iter().map(|(k, _)| *k).collect::<Vec<_>>()).named(name);
        t.push(pairs.iter().map(|(_, v)| v.clone()).collect());
        t
    }

    /// Align the columns `cols` left in the plain form.
    pub fn align_left(mut self, cols: &[usize]) -> Table {
        self.left = cols.to_vec();
        self
    }

    pub fn push(&mut self, row: Vec<String>) {
        self.rows.push(row);
    }

    fn widths(&self) -> Vec<usize> {
        let mut w: Vec<usize> = self.header.iter().map(|h| h.chars().count()).collect();
        for row in &self.rows {
            for (i, cell) in row.iter().enumerate() {
                if i < w.len() {
                    w[i] = w[i].max(cell.chars().count());
                }
            }
        }
        w
    }

    pub fn plain(&self) -> String {
        let w = self.widths();
        let line = |cells: &[String]| -> String {
            cells
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    if self.left.contains(&i) {
                        format!("{:<width$}", c, width = w[i])
                    } else {
                        format!("{:>width$}", c, width = w[i])
                    }
                })
                .collect::<Vec<_>>()
                .join("  ")
                .trim_end()
                .to_string()
        };
        let mut s = format!("{}\n{}\n", self.title, line(&self.header));
        for row in &self.rows {
            s.push_str(&line(row));
            s.push('\n');
        }
        s
    }

    pub fn markdown(&self) -> String {
        let mut s = format!("### {}\n\n| {} |\n|", self.title, self.header.join(" | "));
        for _ in &self.header {
            s.push_str("---|");
        }
        s.push('\n');
        for row in &self.rows {
            s.push_str(&format!("| {} |\n", row.join(" | ")));
        }
        s
    }

    pub fn csv(&self) -> String {
        let quote = |c: &String| {
            if c.contains([',', '"', '\n']) {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c.clone()
            }
        };
        let mut s = self.header.iter().map(quote).collect::<Vec<_>>().join(",");
        s.push('\n');
        for row in &self.rows {
            s.push_str(&row.iter().map(quote).collect::<Vec<_>>().join(","));
            s.push('\n');
        }
        s
    }
}

thread_local! {
    static WARNINGS: std::cell::RefCell<Vec<String>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// Note warnings for stderr (one line each, in every format) and return them for the JSON
/// `warnings` field.
pub fn warnings(found: impl IntoIterator<Item = String>) -> Vec<String> {
    let found: Vec<String> = found.into_iter().collect();
    WARNINGS.with(|w| w.borrow_mut().extend(found.iter().cloned()));
    found
}

/// The warnings noted since the last call (the CLI prints them on stderr).
pub fn take_warnings() -> Vec<String> {
    WARNINGS.with(|w| std::mem::take(&mut *w.borrow_mut()))
}

/// A numeric token written for people: the cell or word `s` with about 6 significant digits
/// when it is a number with more digits than that (`1e308` stays short, `4.729357126985619`
/// becomes `4.72936`); anything else unchanged. Every table and title of every command passes
/// through here in the `table` and `md` formats, so the rule lives in one place; CSV and JSON
/// keep full precision.
fn humanize(s: &str) -> String {
    let core = s.trim_matches(|c: char| matches!(c, ',' | ';' | '(' | ')' | ':'));
    match core.parse::<f64>() {
        Ok(x) if core.len() > 8 && !core.contains(['i', 'n']) => s.replacen(core, &short(x), 1),
        _ => s.to_string(),
    }
}

/// [`humanize`] every word of `text`.
fn humanize_words(text: &str) -> String {
    text.split(' ').map(humanize).collect::<Vec<_>>().join(" ")
}

impl Table {
    /// The table as people read it: numbers with about 6 significant digits.
    fn for_people(&self) -> Table {
        Table {
            title: humanize_words(&self.title),
            header: self.header.clone(),
            rows: self
                .rows
                .iter()
                .map(|r| {
                    r.iter()
                        .map(|c| {
                            if self.exact {
                                c.clone()
                            } else {
                                humanize_words(c)
                            }
                        })
                        .collect()
                })
                .collect(),
            left: self.left.clone(),
            name: self.name.clone(),
            exact: self.exact,
        }
    }
}

/// `--out DIR`: every tidy table of a command written as `DIR/NAME.csv` (one header, numeric
/// columns, the parameters repeated on every row), through temporary files and a rename.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct OutDir {
    /// Also write every table of the output as one tidy CSV file in this folder.
    #[arg(long)]
    pub out: Option<std::path::PathBuf>,
}

/// The output of a command with several tables: `human` tables for `table`/`md`, the first of
/// the `tidy` ones for `csv` (one tidy table per output), JSON for `json`; with `--out DIR`
/// every tidy table is also written to its own file.
pub fn emit<T: Serialize>(
    format: Format,
    json_value: &T,
    human: &[Table],
    tidy: &[Table],
    out: &OutDir,
) -> Result<String, fluttering_runtime::Error> {
    if let Some(dir) = &out.out {
        let fail = |e: std::io::Error| fluttering_runtime::Error::io("--out", dir, e);
        crate::interrupt::create_dirs(dir).map_err(fail)?;
        for t in tidy {
            crate::interrupt::write_atomically(&dir.join(format!("{}.csv", t.name)), &t.csv())
                .map_err(fail)?;
        }
    }
    Ok(match format {
        Format::Csv => tidy.first().map(Table::csv).unwrap_or_default(),
        _ => render(format, json_value, human),
    })
}

/// Render `tables` (table/md/csv) or `json_value` (json) in `format`.
pub fn render<T: Serialize>(format: Format, json_value: &T, tables: &[Table]) -> String {
    let people: Vec<Table> = match format {
        Format::Table | Format::Md => tables.iter().map(Table::for_people).collect(),
        _ => Vec::new(),
    };
    let tables = if people.is_empty() { tables } else { &people };
    match format {
        Format::Json => {
            let mut s = serde_json::to_string_pretty(json_value)
                .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
            s.push('\n');
            s
        }
        Format::Table => tables
            .iter()
            .map(Table::plain)
            .collect::<Vec<_>>()
            .join("\n"),
        Format::Md => tables
            .iter()
            .map(Table::markdown)
            .collect::<Vec<_>>()
            .join("\n"),
        // One tidy table per output: commands with several pass them through [`emit`].
        Format::Csv => tables.first().map(Table::csv).unwrap_or_default(),
    }
}

/// A number for people: about 6 significant digits (`4.72936`, `1.23457e-7`), `0` for zero.
/// JSON and CSV keep full precision ([`num`]).
pub fn short(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if !x.is_finite() {
        format!("{x}")
    } else if x.abs() >= 1e-4 && x.abs() < 1e6 {
        let digits = (5 - x.abs().log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{x:.5e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        format!("{m}e{e}")
    }
}

/// `x` with `d` significant digits, in fixed notation where that is short (`1.329557857`,
/// `-146.4752264`), else in scientific.
pub fn digits(x: f64, d: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let exp = x.abs().log10().floor() as i32;
    if (-4..6).contains(&exp) {
        let decimals = (d as i32 - 1 - exp).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.*e}", d.saturating_sub(1))
    }
}

/// `values` for people: those below the round-off of their scale (1e-13 of the largest) shown
/// as 0, as an amplitude that vanishes by symmetry comes out ~1e-18 (tables only; JSON and CSV
/// keep every digit).
pub fn chop(values: &[f64]) -> Vec<f64> {
    let scale = values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    values
        .iter()
        .map(|&v| if v.abs() <= 1e-13 * scale { 0.0 } else { v })
        .collect()
}

/// A number as printed in tables: shortest round-trip form.
pub fn num(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if x.abs() >= 1e-4 && x.abs() < 1e6 {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
