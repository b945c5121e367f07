//! `fluttering matrices`: W, T, V, C of one truncation (eq. TVC-matrices), optionally exact.

use crate::output::{num, render, Format, Table};
use fluttering_derive::Exact;
use fluttering_runtime::small::matrices::ModalMatrices;
use fluttering_runtime::{Chamber, Coefficients, Error, Truncation};
use serde::Serialize;

/// `--n`, `--fluid-modes`, `--lambda`, `--ly`, `--exact`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Number of sheet modes N.
    #[arg(long)]
    pub n: usize,
    /// Number of fluid modes M (default N - 1, the paper's choice).
    #[arg(long)]
    pub fluid_modes: Option<usize>,
    /// Mass ratio lambda; T is printed only when it is given.
    #[arg(long)]
    pub lambda: Option<f64>,
    /// Chamber height L_y.
    #[arg(long, default_value_t = 2.0)]
    pub ly: f64,
    /// Also print the exact forms (rational times a power of pi).
    #[arg(long)]
    pub exact: bool,
}

#[derive(Serialize)]
struct ExactJson {
    num: String,
    den: String,
    pi_power: i32,
}

impl From<Exact> for ExactJson {
    fn from(e: Exact) -> Self {
        // Strings: JSON numbers lose integers above 2^53.
        ExactJson {
            num: e.num().to_string(),
            den: e.den().to_string(),
            pi_power: e.pi_power(),
        }
    }
}

/// The rank-one pieces of T: $T = s I + \frac{L_y}{\lambda} u\, w_0 w_0^T +
/// \sum_m \frac{\tanh(\pi m L_y/2)}{\lambda} d_m w_m w_m^T$, with $w_m$ the columns of W.
#[derive(Serialize)]
struct TExact {
    sheet_mass: ExactJson,
    uniform_flow_weight: ExactJson,
    fluid_weights: Vec<ExactJson>,
}

#[derive(Serialize)]
struct Output {
    n: usize,
    fluid_modes: usize,
    lambda: Option<f64>,
    ly: f64,
    w: Vec<Vec<f64>>,
    t: Option<Vec<Vec<f64>>>,
    v: Vec<f64>,
    c: Vec<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    w_exact: Option<Vec<Vec<ExactJson>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    t_exact: Option<TExact>,
    #[serde(skip_serializing_if = "Option::is_none")]
    v_exact: Option<Vec<ExactJson>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    c_exact: Option<Vec<ExactJson>>,
}

pub fn run(args: &Args, format: Format) -> Result<String, Error> {
    let truncation = match args.fluid_modes {
        None => Truncation::new(args.n)?,
        Some(m) => Truncation::with_fluid_modes(args.n, m)?,
    };
    let (n, m) = (truncation.sheet_modes(), truncation.fluid_modes());
    let chamber = match args.lambda {
        Some(lambda) => Some(Chamber::new(lambda, args.ly)?),
        None => {
            Chamber::new(1.0, args.ly)?;
            None
        }
    };
    let coefficients = Coefficients::new(truncation);
    let w: Vec<Vec<f64>> = (1..=n)
        .map(|i| (0..=m).map(|j| coefficients.w(i, j)).collect())
        .collect();
    let t = chamber.map(|ch| {
        let mm = ModalMatrices::new(truncation, ch);
        (0..n)
            .map(|i| (0..n).map(|k| mm.t()[(i, k)]).collect::<Vec<f64>>())
            .collect::<Vec<_>>()
    });
    let exact = |f: fn(usize) -> Exact| (1..=n).map(|i| f(i).into()).collect::<Vec<ExactJson>>();
    let out = Output {
        n,
        fluid_modes: m,
        lambda: args.lambda,
        ly: args.ly,
        w: w.clone(),
        t: t.clone(),
        v: coefficients.v().to_vec(),
        c: coefficients.c().to_vec(),
        w_exact: args.exact.then(|| {
            (1..=n)
                .map(|i| (0..=m).map(|j| fluttering_derive::w(i, j).into()).collect())
                .collect()
        }),
        t_exact: args.exact.then(|| TExact {
            sheet_mass: fluttering_derive::sheet_mass().into(),
            uniform_flow_weight: fluttering_derive::uniform_flow_weight().into(),
            fluid_weights: (1..=m)
                .map(|j| fluttering_derive::fluid_mode_weight(j).into())
                .collect(),
        }),
        v_exact: args.exact.then(|| exact(fluttering_derive::v)),
        c_exact: args.exact.then(|| exact(fluttering_derive::c)),
    };

    let echo = match args.lambda {
        Some(l) => format!("N = {n}, M = {m}, lambda = {l}, L_y = {}", args.ly),
        None => format!(
            "N = {n}, M = {m} (no --lambda: T not shown), L_y = {}",
            args.ly
        ),
    };
    let mut tables = Vec::new();
    let mut wt = Table::new(
        format!("W(n, m), {echo}"),
        &std::iter::once("n".to_string())
            .chain((0..=m).map(|j| format!("m={j}")))
            .collect::<Vec<_>>()
            .iter()
            .map(String::as_str)
            .collect::<Vec<_>>(),
    );
    for (i, row) in w.iter().enumerate() {
        let mut cells = vec![(i + 1).to_string()];
        for (j, x) in row.iter().enumerate() {
            cells.push(if args.exact {
                fluttering_derive::w(i + 1, j).to_string()
            } else {
                num(*x)
            });
        }
        wt.push(cells);
    }
    tables.push(wt);
    if let Some(t) = &t {
        let header: Vec<String> = std::iter::once("n".to_string())
            .chain((1..=n).map(|k| format!("k={k}")))
            .collect();
        let mut tt = Table::new(
            format!("T(n, k), {echo}"),
            &header.iter().map(String::as_str).collect::<Vec<_>>(),
        );
        for (i, row) in t.iter().enumerate() {
            tt.push(
                std::iter::once((i + 1).to_string())
                    .chain(row.iter().map(|x| num(*x)))
                    .collect(),
            );
        }
        tables.push(tt);
    }
    let mut diag = Table::new(
        format!("diagonals of V and C, {echo}"),
        &["n", "V_nn", "C_nn"],
    );
    for i in 1..=n {
        let (v, c) = if args.exact {
            (
                fluttering_derive::v(i).to_string(),
                fluttering_derive::c(i).to_string(),
            )
        } else {
            (num(coefficients.v()[i - 1]), num(coefficients.c()[i - 1]))
        };
        diag.push(vec![i.to_string(), v, c]);
    }
    tables.push(diag);
    if args.exact {
        let mut pieces = Table::new(
            "pieces of T: T = s I + (L_y/lambda) u w_0 w_0^T + sum_m tanh(pi m L_y/2)/lambda d_m w_m w_m^T",
            &["piece", "exact"],
        );
        pieces.push(vec![
            "s".into(),
            fluttering_derive::sheet_mass().to_string(),
        ]);
        pieces.push(vec![
            "u".into(),
            fluttering_derive::uniform_flow_weight().to_string(),
        ]);
        for j in 1..=m {
            pieces.push(vec![
                format!("d_{j}"),
                fluttering_derive::fluid_mode_weight(j).to_string(),
            ]);
        }
        tables.push(pieces);
    }
    if format == Format::Csv {
        // One long table: matrix, row, col, value (rows and columns 1-based; W's col is m).
        let mut long = Table::new("", &["matrix", "row", "col", "value"]);
        for (i, row) in w.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                long.push(vec![
                    "w".into(),
                    (i + 1).to_string(),
                    j.to_string(),
                    x.to_string(),
                ]);
            }
        }
        for (i, row) in t.iter().flatten().enumerate() {
            for (k, x) in row.iter().enumerate() {
                long.push(vec![
                    "t".into(),
                    (i + 1).to_string(),
                    (k + 1).to_string(),
                    x.to_string(),
                ]);
            }
        }
        for i in 0..n {
            let idx = (i + 1).to_string();
            long.push(vec![
                "v".into(),
                idx.clone(),
                idx.clone(),
                coefficients.v()[i].to_string(),
            ]);
            long.push(vec![
                "c".into(),
                idx.clone(),
                idx,
                coefficients.c()[i].to_string(),
            ]);
        }
        return Ok(long.csv());
    }
    Ok(render(format, &out, &tables))
}
