//! `fluttering dimensional`: a physical chamber in SI units (sec. discussion).

use crate::output::{num, render, Format, Table};
use fluttering_runtime::dynamics::{simulate, Options};
use fluttering_runtime::matrices::ModalMatrices;
use fluttering_runtime::stability::{growth_rate, About, Spectrum};
use fluttering_runtime::units::{reynolds, Physical};
use fluttering_runtime::{Chamber, Error, Excess, InitialVolume, Truncation};
use serde::Serialize;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Sheet length L (m).
    #[arg(long)]
    pub sheet_length: f64,
    /// Chamber length L_x (m).
    #[arg(long)]
    pub chamber_length: f64,
    /// Chamber height (m).
    #[arg(long)]
    pub chamber_height: f64,
    /// Chamber width W (m).
    #[arg(long)]
    pub chamber_width: f64,
    /// Sheet thickness h (m).
    #[arg(long)]
    pub thickness: f64,
    /// Young's modulus E (Pa).
    #[arg(long)]
    pub youngs_modulus: f64,
    /// Poisson ratio nu.
    #[arg(long)]
    pub poisson_ratio: f64,
    /// Sheet density (kg/m^3).
    #[arg(long)]
    pub sheet_density: f64,
    /// Fluid density (kg/m^3).
    #[arg(long)]
    pub fluid_density: f64,
    /// Fluid viscosity (Pa s), for the Reynolds number.
    #[arg(long)]
    pub viscosity: Option<f64>,
    /// v_du(0)/v_du^cr for t_peak and pbar(t_peak).
    #[arg(long, default_value_t = 0.01)]
    pub v0_ratio: f64,
    /// Sheet modes N of the model.
    #[arg(long, default_value_t = 8)]
    pub n: usize,
    /// A connecting channel (extension A, docs/extensions.md): its length (m); with
    /// --channel-gap, --channel-width and --viscosity.
    #[arg(long, requires_all = ["channel_gap", "channel_width", "viscosity"])]
    pub channel_length: Option<f64>,
    /// The channel's gap h_c (m) (a slit of gap h_c and width W_c).
    #[arg(long, requires = "channel_length")]
    pub channel_gap: Option<f64>,
    /// The channel's width W_c (m).
    #[arg(long, requires = "channel_length")]
    pub channel_width: Option<f64>,
    /// The channel's loss coefficient K on its mean velocity (entry + exit + bends).
    #[arg(long, default_value_t = 0.0, requires = "channel_length")]
    pub channel_loss_coefficient: f64,
}

/// The channel's nondimensional parameters and its effect, in SI units.
#[derive(Serialize)]
struct ChannelOutput {
    #[serde(flatten)]
    parameters: fluttering_runtime::small::channel::ChannelParameters,
    sigma_si: f64,
    t_peak_si: f64,
    p_bar_peak_si: f64,
    pressure_drop_peak_si: f64,
    dissipated_fraction: f64,
}

#[derive(Serialize)]
struct Output {
    n: usize,
    v0_ratio: f64,
    lambda: f64,
    ly: f64,
    delta: f64,
    bending_modulus: f64,
    t_star: f64,
    sigma_si: f64,
    omega_si: f64,
    t_peak_si: f64,
    p_bar_peak_si: f64,
    reynolds: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    channel: Option<ChannelOutput>,
    warnings: Vec<String>,
}

pub fn run(a: &Args, format: Format) -> Result<String, Error> {
    let p = Physical {
        sheet_length: a.sheet_length,
        chamber_length: a.chamber_length,
        chamber_height: a.chamber_height,
        chamber_width: a.chamber_width,
        thickness: a.thickness,
        youngs_modulus: a.youngs_modulus,
        poisson_ratio: a.poisson_ratio,
        sheet_density: a.sheet_density,
        fluid_density: a.fluid_density,
    };
    let s = p.scales()?;
    let delta = Excess::new(s.delta)?;
    let m = ModalMatrices::new(Truncation::new(a.n)?, Chamber::new(s.lambda, s.ly)?);
    let sigma = growth_rate(&m)?;
    let omega = Spectrum::new(&m, About::First, delta)?
        .principal()
        .map(|e| e.sigma.im)
        .unwrap_or(f64::NAN);
    let (sim, _) = simulate(
        &m,
        InitialVolume::from_ratio(delta, a.v0_ratio)?,
        Options::default(),
    )?;
    let missing = || Error::Numerical {
        what: "simulation",
        why: "t_p not reached".into(),
    };
    let channel = match (
        a.channel_length,
        a.channel_gap,
        a.channel_width,
        a.viscosity,
    ) {
        (Some(length), Some(gap), Some(width), Some(mu)) => {
            use fluttering_runtime::dynamics::{growth_rate_with_channel, simulate_with_channel};
            use fluttering_runtime::small::channel::{Channel, SlitChannel};
            let slit = SlitChannel {
                length,
                gap,
                width,
                loss_coefficient: a.channel_loss_coefficient,
            };
            // SlitChannel::parameters checks the viscosity (finite, > 0).
            let nu = mu / p.fluid_density;
            // The Womersley number at the paper's growth rate (the rate of the flow the
            // channel must pass).
            let cp = slit.parameters(
                p.sheet_length,
                p.chamber_width,
                s.t_star,
                s.lambda,
                nu,
                sigma,
            )?;
            let ch = Channel::new(cp.inertance, cp.resistance, cp.loss)?;
            let (run, _) = simulate_with_channel(
                &m,
                ch,
                InitialVolume::from_ratio(delta, a.v0_ratio)?,
                Options::default(),
                &mut |_, _| {},
            )?;
            Some(ChannelOutput {
                parameters: cp,
                sigma_si: growth_rate_with_channel(&m, ch)? / s.t_star,
                t_peak_si: run.t_peak.ok_or_else(missing)? * s.t_star,
                p_bar_peak_si: run.p_bar_peak.ok_or_else(missing)? * s.pressure,
                pressure_drop_peak_si: run.channel_pressure_drop_peak.unwrap_or(0.0) * s.pressure,
                dissipated_fraction: run.dissipated_fraction.unwrap_or(0.0),
            })
        }
        _ => None,
    };
    let out = Output {
        channel,
        n: a.n,
        v0_ratio: a.v0_ratio,
        lambda: s.lambda,
        ly: s.ly,
        delta: s.delta,
        bending_modulus: s.bending_modulus,
        t_star: s.t_star,
        sigma_si: sigma / s.t_star,
        omega_si: omega / s.t_star,
        t_peak_si: sim.t_peak.ok_or_else(missing)? * s.t_star,
        p_bar_peak_si: sim.p_bar_peak.ok_or_else(missing)? * s.pressure,
        reynolds: a.viscosity.map(|mu| reynolds(&p, &s, mu)).transpose()?,
        warnings: crate::output::warnings(delta.warning()),
    };
    let mut t = Table::new(
        format!(
            "dimensional results (N = {}, v_du(0) = {} v_du^cr)",
            a.n, a.v0_ratio
        ),
        &["quantity", "value", "unit"],
    );
    let rows = [
        ("lambda", out.lambda, ""),
        ("L_y", out.ly, ""),
        ("Delta", out.delta, ""),
        ("B", out.bending_modulus, "J"),
        ("t_star", out.t_star, "s"),
        ("sigma", out.sigma_si, "1/s"),
        ("omega", out.omega_si, "1/s"),
        ("t_peak", out.t_peak_si, "s"),
        ("pbar_ud(t_peak)", out.p_bar_peak_si, "Pa"),
    ];
    for (k, v, u) in rows {
        t.push(vec![k.into(), num(v), u.into()]);
    }
    t.push(vec![
        "Re".into(),
        out.reynolds
            .map(num)
            .unwrap_or_else(|| "null (no --viscosity)".into()),
        "".into(),
    ]);
    let mut tables = vec![t];
    if let Some(c) = &out.channel {
        let mut ct = Table::new(
            "with the connecting channel (extension A)",
            &["quantity", "value", "unit"],
        );
        for (k, v, u) in [
            ("iota", c.parameters.inertance, ""),
            ("r", c.parameters.resistance, ""),
            ("k", c.parameters.loss, ""),
            ("Womersley number", c.parameters.womersley, ""),
            ("sigma", c.sigma_si, "1/s"),
            ("t_peak", c.t_peak_si, "s"),
            ("pbar_ud(t_peak)", c.p_bar_peak_si, "Pa"),
            (
                "channel pressure drop at t_peak",
                c.pressure_drop_peak_si,
                "Pa",
            ),
            (
                "dissipated by t_peak / (3 pi^2 Delta)",
                c.dissipated_fraction,
                "",
            ),
        ] {
            ct.push(vec![k.into(), num(v), u.into()]);
        }
        ct.push(vec![
            "resistance".into(),
            if c.parameters.quasi_steady {
                "quasi-steady (Womersley <= 1)".into()
            } else {
                "Womersley > 1: the slit impedance (A.8) applies, r is an underestimate".into()
            },
            "".into(),
        ]);
        tables.push(ct);
    }
    Ok(render(format, &out, &tables))
}
