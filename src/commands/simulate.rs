//! `fluttering simulate`: the constrained dynamics of eq. eom-An from the static shape, at rest.

use super::{Model, Volume};
use crate::output::{num, render, Format, Table};
use fluttering_runtime::dynamics::{simulate, Options, Until};
use fluttering_runtime::matrices::ModalMatrices;
use fluttering_runtime::Error;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Mass ratio lambda.
    #[arg(long)]
    pub lambda: f64,
    #[command(flatten)]
    pub model: Model,
    #[command(flatten)]
    pub volume: Volume,
    /// Stop at the peak time t_p (`peak`), at the first maximum of y(1/2, t) (`first-max`), or
    /// at a time T.
    #[arg(long, default_value = "peak")]
    pub until: String,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-12)]
    pub rtol: f64,
}

fn until(s: &str) -> Result<Until, Error> {
    match s {
        "peak" => Ok(Until::Peak),
        "first-max" => Ok(Until::FirstMax),
        t => match t.parse::<f64>() {
            Ok(t) if t.is_finite() && t > 0.0 => Ok(Until::Time(t)),
            _ => Err(Error::Parameter {
                name: "until",
                value: f64::NAN,
                range: format!("peak, first-max or a finite time > 0 (got {t:?})"),
            }),
        },
    }
}

pub fn run(args: &Args, format: Format) -> Result<String, Error> {
    let tr = args.model.truncation()?;
    let m = ModalMatrices::new(tr, args.model.chamber(args.lambda)?);
    let v0 = args.volume.initial()?;
    if !(args.rtol.is_finite() && (1e-14..=1e-3).contains(&args.rtol)) {
        return Err(Error::Parameter {
            name: "rtol",
            value: args.rtol,
            range: "in [1e-14, 1e-3]".into(),
        });
    }
    let options = Options {
        until: until(&args.until)?,
        rtol: args.rtol,
        record: format == Format::Csv,
        ..Options::default()
    };
    let (summary, samples) = simulate(&m, v0, options)?;
    let n = tr.sheet_modes();
    if format == Format::Csv {
        let mut header: Vec<String> = vec!["t".into()];
        header.extend((1..=n).map(|i| format!("a_{i}")));
        header.extend((1..=n).map(|i| format!("da_{i}")));
        header.extend(
            [
                "fx",
                "e_sheet_kinetic",
                "e_sheet_potential",
                "e_fluid",
                "p_bar",
                "v_du",
                "y_mid",
            ]
            .map(String::from),
        );
        let mut t = Table::new("", &header.iter().map(String::as_str).collect::<Vec<_>>());
        for s in &samples {
            let mut row = vec![format!("{:e}", s.t)];
            row.extend(s.a.iter().chain(&s.da).map(|x| format!("{x:e}")));
            row.extend(
                [
                    s.fx,
                    s.energies.sheet_kinetic,
                    s.energies.sheet_potential,
                    s.energies.fluid,
                    s.p_bar,
                    s.v_du,
                    s.y_mid,
                ]
                .map(|x| format!("{x:e}")),
            );
            t.push(row);
        }
        return Ok(t.csv());
    }
    #[derive(serde::Serialize)]
    struct Out<'a> {
        n: usize,
        fluid_modes: usize,
        lambda: f64,
        ly: f64,
        delta: f64,
        v0: f64,
        until: &'a str,
        rtol: f64,
        #[serde(flatten)]
        summary: &'a fluttering_runtime::dynamics::Summary,
        warning: Option<String>,
    }
    let out = Out {
        n,
        fluid_modes: tr.fluid_modes(),
        lambda: args.lambda,
        ly: args.model.ly,
        delta: v0.delta().get(),
        v0: v0.get(),
        until: &args.until,
        rtol: args.rtol,
        summary: &summary,
        warning: v0.delta().warning(),
    };
    let opt = |x: Option<f64>| x.map(num).unwrap_or_else(|| "not reached".into());
    let mut t = Table::new(
        format!(
            "simulation, N = {n}, lambda = {}, L_y = {}, Delta = {}, v_du(0) = {}",
            args.lambda, args.model.ly, out.delta, out.v0
        ),
        &["quantity", "value"],
    );
    let rows: Vec<(&str, String)> = vec![
        ("sigma (same N, M)", num(summary.sigma)),
        ("t_peak", opt(summary.t_peak)),
        ("sigma t_peak", opt(summary.sigma_t_peak)),
        ("E_sh^k(t_p)", opt(summary.e_sheet_kinetic_peak)),
        ("E_f(t_p)", opt(summary.e_fluid_peak)),
        ("E_sh^p(t_p)", opt(summary.e_sheet_potential_peak)),
        ("pbar_ud(t_p)", opt(summary.p_bar_peak)),
        ("first max of y(1/2,t) at t", opt(summary.midpoint_max_t)),
        ("first max of y(1/2,t)", opt(summary.midpoint_max)),
        ("energy drift", num(summary.energy_drift)),
        ("constraint drift", num(summary.constraint_drift)),
        ("steps", summary.steps.to_string()),
    ];
    for (k, v) in rows {
        t.push(vec![k.into(), v]);
    }
    Ok(render(format, &out, &[t]))
}
