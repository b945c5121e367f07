//! `fluttering simulate`: the constrained dynamics of eq. eom-An from the static shape, at rest;
//! with `--finite`, the fully nonlinear finite-Delta model from its discrete equilibrium.

use super::{ModelFlags, Volume};
use crate::output::{num, render, Format, Table};
use fluttering_runtime::finite::dynamics as finite;
use fluttering_runtime::small::dynamics::{simulate_with_losses, Options, Sample, Summary, Until};
use fluttering_runtime::small::matrices::ModalMatrices;
use fluttering_runtime::small::stepper::Method;
use fluttering_runtime::Error;
use std::io::IsTerminal;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Mass ratio lambda.
    #[arg(long)]
    pub lambda: f64,
    #[command(flatten)]
    pub model: ModelFlags,
    #[command(flatten)]
    pub volume: Volume,
    #[command(flatten)]
    pub channel: super::ChannelFlags,
    #[command(flatten)]
    pub viscous: super::ViscousFlags,
    /// Stop at the peak time t_p (`peak`), at the first maximum of y(1/2, t) (`first-max`), or
    /// at a time T.
    #[arg(long, default_value = "peak", value_parser = parse_until)]
    pub until: String,
    /// Relative tolerance of the integrator (small-amplitude model; default 1e-12).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Integrator of the small-amplitude model: `auto` (DOP853 at small N, 8th-order
    /// Gauss-Legendre collocation where its cost model says it is cheaper), `dop853` or
    /// `gauss-legendre`.
    #[arg(long, value_parser = ["auto", "dop853", "gauss-legendre"])]
    pub integrator: Option<String>,
    /// CSV rows every T in time, from the integrator's dense output (small-amplitude model;
    /// default: one row per accepted step).
    #[arg(long)]
    pub sample_dt: Option<f64>,
    /// `--model finite`: the fully nonlinear finite-Delta model (elastica, boundary-integral
    /// fluid re-assembled every stage, RK4) instead of eq. eom-An; `--n` and `--fluid-modes`
    /// do not apply. Flags of one model given to the other warn or are refused by one table
    /// (`commands/mod.rs`).
    #[command(flatten)]
    pub choice: super::ModelChoice,
    /// Cosine modes of theta in the finite model, 4 to 48 (default 12).
    #[arg(long)]
    pub modes: Option<usize>,
    /// Fluid panels of the finite model, 4 x modes to 512 (default 64).
    #[arg(long)]
    pub panels: Option<usize>,
    /// Chebyshev degree of the finite model's sheet grid, 2 x modes to 256 (default 64).
    #[arg(long)]
    pub grid: Option<usize>,
    /// Fixed RK4 step of the finite model (default 1/omega_max of the initial state).
    #[arg(long)]
    pub dt: Option<f64>,
}

/// clap's check of `--until`, so a bad value is reported as clap reports any bad value.
fn parse_until(s: &str) -> Result<String, String> {
    match s {
        "peak" | "first-max" => Ok(s.to_string()),
        t => match t.parse::<f64>() {
            Ok(t) if t.is_finite() && t > 0.0 => Ok(s.to_string()),
            _ => Err("expected peak, first-max or a finite time > 0".into()),
        },
    }
}

/// `--until`: `peak` runs on until both events of the summary are located (the time series
/// is cut at t_p), so the default run reports the first maximum of y(1/2, t) too.
fn until(s: &str) -> Result<Until, Error> {
    match s {
        "peak" => Ok(Until::Both),
        "first-max" => Ok(Until::FirstMax),
        t => match t.parse::<f64>() {
            Ok(t) if t.is_finite() && t > 0.0 => Ok(Until::Time(t)),
            _ => Err(Error::OutOfRange {
                name: "until",
                value: f64::NAN,
                range: format!("peak, first-max or a finite time > 0 (got {t:?})"),
            }),
        },
    }
}

/// The time series of `--until peak`: cut at t_p (the run went on to the first maximum).
fn to_peak(until: &str, summary: &Summary, mut samples: Vec<Sample>) -> Vec<Sample> {
    if let (true, Some(tp)) = (until == "peak", summary.t_peak) {
        samples.retain(|s| s.t <= tp);
    }
    samples
}

/// The flags of this command that one model takes and the other does not.
fn given(args: &Args) -> Vec<(&'static str, Option<f64>)> {
    let size = |v: Option<usize>| v.map(|v| v as f64);
    let mut g = vec![
        ("--sample-dt", args.sample_dt),
        ("--rtol", args.rtol),
        ("--integrator", args.integrator.as_ref().map(|_| 1.0)),
        ("--modes", size(args.modes)),
        ("--panels", size(args.panels)),
        ("--grid", size(args.grid)),
        ("--dt", args.dt),
    ];
    g.extend(args.channel.given());
    g.extend(args.viscous.given());
    g
}

pub fn run(args: &Args, format: Format) -> Result<String, Error> {
    let kind = args.choice.kind();
    let ignored = super::check_model_flags(kind, &given(args))?;
    if kind == super::ModelKind::Finite {
        return run_finite(args, format, ignored);
    }
    let losses = args.viscous.losses(&args.channel)?;
    let channel = losses.channel;
    let rtol = args.rtol.unwrap_or(1e-12);
    let tr = args.model.truncation()?;
    let m = ModalMatrices::new(tr, args.model.chamber(args.lambda)?);
    let v0 = args.volume.initial()?;
    if !(rtol.is_finite() && (1e-14..=1e-3).contains(&rtol)) {
        return Err(Error::OutOfRange {
            name: "rtol",
            value: rtol,
            range: "in [1e-14, 1e-3]".into(),
        });
    }
    let options = Options {
        until: until(&args.until)?,
        rtol,
        record: format == Format::Csv,
        sample_dt: args.sample_dt,
        method: match args.integrator.as_deref().unwrap_or("auto") {
            "dop853" => Method::Explicit,
            "gauss-legendre" => Method::Implicit,
            _ => Method::Auto,
        },
        ..Options::default()
    };
    let n_modes = tr.sheet_modes();
    // The explicit step is bounded by the stiffest bending mode (~pi^2 N^2): measured 3.6 s to
    // t_p at N = 64, lambda = 0.1, growing like N^4 (Auto takes the implicit method there).
    let estimate = 3.6 * (n_modes as f64 / 64.0).powi(4);
    let mut warnings = Vec::new();
    if estimate > 30.0 && args.until.parse::<f64>().is_err() && options.method == Method::Explicit {
        warnings.push(format!(
            "N = {n_modes}: expect about {} s to the event with dop853 (its step is bounded by the stiffest bending mode, ~pi^2 N^2; 3.6 s at N = 64, growing like N^4); --integrator auto takes Gauss-Legendre collocation",
            crate::output::short(estimate.round())
        ));
    }
    let warnings = crate::output::warnings(warnings);
    let on_terminal = std::io::stderr().is_terminal();
    let mut last = std::time::Instant::now();
    let mut progress = |t: f64, bound: f64| {
        if on_terminal && last.elapsed().as_secs_f64() > 0.25 {
            eprint!("\rsimulation: t = {t:.4} (bound {bound:.4})");
            last = std::time::Instant::now();
        }
    };
    let result = simulate_with_losses(&m, losses, v0, options, &mut progress);
    if on_terminal {
        eprint!("\r{:60}\r", "");
    }
    let (summary, samples) = result?;
    let samples = to_peak(&args.until, &summary, samples);
    let drifts = crate::output::warnings(drift_warnings(&summary, 1e3 * rtol + 1e-12));
    let n = tr.sheet_modes();
    let setup = Setup {
        model: "small-amplitude",
        n: Some(n),
        fluid_modes: Some(tr.fluid_modes()),
        modes: None,
        panels: None,
        grid: None,
        dt: None,
        lambda: args.lambda,
        ly: args.model.ly,
        delta: v0.delta().get(),
        v0: v0.get(),
        until: &args.until,
        rtol: Some(rtol),
        channel: (!channel.is_none()).then_some(channel),
        viscous: (!losses.viscous.is_none()).then_some(losses.viscous),
        warnings: ignored
            .into_iter()
            .chain(warnings)
            .chain(crate::output::warnings(v0.delta().warning()))
            .chain(drifts)
            .collect(),
    };
    let title = format!(
        "simulation, N = {n}, lambda = {}, L_y = {}, Delta = {}, v_du(0) = {}",
        args.lambda, args.model.ly, setup.delta, setup.v0
    );
    Ok(report(format, &setup, &summary, &samples, ("a", 1), title))
}

fn run_finite(args: &Args, format: Format, ignored: Vec<String>) -> Result<String, Error> {
    let chamber = args.model.chamber(args.lambda)?;
    let v0 = args.volume.initial()?;
    let res = finite::Resolution {
        modes: args.modes.unwrap_or(12),
        panels: args.panels.unwrap_or(64),
        grid: args.grid.unwrap_or(64),
    }
    .check_dynamics()?;
    let options = finite::Options {
        until: until(&args.until)?,
        dt: args.dt,
        record: format == Format::Csv,
        ..finite::Options::default()
    };
    // Progress on a terminal (a fine run takes minutes): the time reached, a few times a second.
    let on_terminal = std::io::stderr().is_terminal();
    let mut last = std::time::Instant::now();
    let mut progress = |t: f64, bound: f64| {
        if on_terminal && last.elapsed().as_secs_f64() > 0.25 {
            eprint!("\rnonlinear run: t = {t:.4} (bound {bound:.4})");
            last = std::time::Instant::now();
        }
    };
    let run = finite::simulate_with_progress(chamber, v0, res, options, &mut progress);
    if on_terminal {
        eprint!("\r{:60}\r", "");
    }
    let run = run?;
    let samples = to_peak(&args.until, &run.summary, run.samples);
    let summary = run.summary;
    let drifts = crate::output::warnings(drift_warnings(&summary, FINITE_DRIFT_BOUND));
    let setup = Setup {
        model: "finite",
        n: None,
        fluid_modes: None,
        modes: Some(res.modes),
        panels: Some(res.panels),
        grid: Some(res.grid),
        dt: Some(run.dt),
        lambda: args.lambda,
        ly: args.model.ly,
        delta: v0.delta().get(),
        v0: v0.get(),
        until: &args.until,
        rtol: None,
        channel: None,
        viscous: None,
        warnings: ignored.into_iter().chain(drifts).collect(),
    };
    let title = format!(
        "finite-Delta nonlinear simulation, {} modes, {} panels, lambda = {}, L_y = {}, Delta = {}, v_du(0) = {}",
        res.modes, res.panels, args.lambda, args.model.ly, setup.delta, setup.v0
    );
    Ok(report(format, &setup, &summary, &samples, ("q", 0), title))
}

/// The relative energy-budget and constraint drift above which a nonlinear run's result is
/// flagged: RK4 at the default step keeps both near 1e-8 (measured 4e-8 and 6e-10 at lambda =
/// 0.1), and 1e-5 still leaves the reported energies their four digits.
const FINITE_DRIFT_BOUND: f64 = 1e-5;

/// A run's own certificate: its energy budget and its constraint held to `bound` (for the
/// small-amplitude model 1e3 rtol, the step controller's tolerance with room for the steps'
/// accumulation). Above it, a warning on stderr and in JSON: the values are still the run's,
/// but less accurate than asked.
fn drift_warnings(summary: &Summary, bound: f64) -> Vec<String> {
    let mut out = Vec::new();
    for (what, value) in [
        ("energy budget", summary.energy_drift),
        ("constraint", summary.constraint_drift),
    ] {
        if value.is_nan() || value > bound {
            out.push(format!(
                "the {what} drifted by {value:e} relative over the run, above its bound {bound:e}: the results are less accurate than requested (tighten --rtol or --dt)"
            ));
        }
    }
    out
}

/// The run's parameters in the JSON output.
#[derive(serde::Serialize)]
struct Setup<'a> {
    model: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    n: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    fluid_modes: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    modes: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    panels: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    grid: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    dt: Option<f64>,
    lambda: f64,
    ly: f64,
    delta: f64,
    v0: f64,
    until: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    rtol: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    channel: Option<fluttering_runtime::small::channel::Channel>,
    #[serde(skip_serializing_if = "Option::is_none")]
    viscous: Option<fluttering_runtime::small::stokes::Viscous>,
    warnings: Vec<String>,
}

/// The summary table (or JSON), or with `--format csv` the time series, whose coordinate
/// columns are named `{prefix}_{first}..` (`a_1..a_N` for the modal amplitudes, `q_0..` for the
/// finite model's cosine coefficients of theta).
fn report(
    format: Format,
    setup: &Setup,
    summary: &Summary,
    samples: &[Sample],
    (prefix, first): (&str, usize),
    title: String,
) -> String {
    if format == Format::Csv {
        let n = samples.first().map_or(0, |s| s.a.len());
        let mut header: Vec<String> = vec!["t".into()];
        header.extend((first..first + n).map(|i| format!("{prefix}_{i}")));
        header.extend((first..first + n).map(|i| format!("d{prefix}_{i}")));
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
        for s in samples {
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
        return t.csv();
    }
    #[derive(serde::Serialize)]
    struct Out<'a> {
        #[serde(flatten)]
        setup: &'a Setup<'a>,
        #[serde(flatten)]
        summary: &'a Summary,
    }
    let out = Out { setup, summary };
    let opt = |x: Option<f64>| x.map(num).unwrap_or_else(|| "not reached".into());
    let mut t = Table::new(title, &["quantity", "value"]);
    let rows: Vec<(&str, String)> = vec![
        ("sigma (same resolution)", num(summary.sigma)),
        ("t_peak", opt(summary.t_peak)),
        ("sigma t_peak", opt(summary.sigma_t_peak)),
        ("E_sh^k(t_p)", opt(summary.e_sheet_kinetic_peak)),
        ("E_f(t_p)", opt(summary.e_fluid_peak)),
        ("E_sh^p(t_p)", opt(summary.e_sheet_potential_peak)),
        ("pbar_ud(t_p)", opt(summary.p_bar_peak)),
        ("first max of y(1/2,t) at t", opt(summary.midpoint_max_t)),
        ("first max of y(1/2,t)", opt(summary.midpoint_max)),
        ("energy drift", num(summary.energy_drift)),
    ];
    let mut rows = rows;
    if let Some(d) = summary.loss(|l| l.channel_pressure_drop_peak) {
        rows.push(("channel pressure drop at t_p", num(d)));
    }
    if let Some(w) = summary.loss(|l| l.dissipated_fraction) {
        rows.push(("dissipated by t_p / (3 pi^2 Delta)", num(w)));
    }
    if let Some(w) = summary.loss(|l| l.viscous_work_fraction) {
        rows.push(("  of it by the Stokes layers", num(w)));
    }
    if let Some(k) = summary.loss(|l| l.layer_energy_fraction) {
        rows.push(("  still in the layers' kinetic energy", num(k)));
    }
    rows.extend([
        ("constraint drift", num(summary.constraint_drift)),
        ("steps", summary.steps.to_string()),
        ("integrator", summary.integrator.to_string()),
    ]);
    for (k, v) in rows {
        t.push(vec![k.into(), v]);
    }
    render(format, &out, &[t])
}
