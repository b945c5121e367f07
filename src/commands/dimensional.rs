//! `fluttering dimensional`: a physical chamber in SI units (sec. discussion).

use crate::output::{num, render, Format, Table};
use fluttering_runtime::small::dynamics::{simulate, Options};
use fluttering_runtime::small::matrices::ModalMatrices;
use fluttering_runtime::small::stability::{growth_rate, About, Spectrum};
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
    /// The ambient (absolute) pressure of the chamber's fluid (Pa), for the cavitation margin.
    #[arg(long, default_value_t = 101_325.0)]
    pub ambient_pressure: f64,
    /// The liquid's vapour pressure (Pa); the default is water at 20 C.
    #[arg(long, default_value_t = 2339.0)]
    pub vapour_pressure: f64,
}

/// The Stokes layers of a device (extension B, with --viscosity).
#[derive(Serialize)]
struct ViscousOutput {
    /// $\varepsilon = Re_*^{-1/2} = (\nu t_\star)^{1/2}/L$.
    eps: f64,
    /// $Re_* = L^2/(\nu t_\star)$ (the model's unit velocity $L/t_\star$).
    reynolds_model: f64,
    sigma_si: f64,
    sigma_change: f64,
    t_peak_si: f64,
    t_peak_change: f64,
    dissipated_fraction: f64,
    layer_thickness_at_peak_si: f64,
    /// The layer's thickness $(\nu\tilde t_p)^{1/2}$ against the decay length $L/\pi$ and the
    /// half-height $\tilde L_y/2$.
    thickness_over_decay_length: f64,
    thickness_over_half_height: f64,
    /// $\varepsilon\sigma^{-1/2}$: the relative size of the neglected terms (method B9).
    expansion_parameter: f64,
    first_order_valid: bool,
}

/// Whether the pressure spike at t_p cavitates the liquid.
#[derive(Serialize)]
struct Cavitation {
    /// The lowest pressure of the field at t_p below the walls' (the reference), Pa.
    lowest_pressure_si: f64,
    ambient_pressure: f64,
    vapour_pressure: f64,
    /// ambient + lowest - vapour (Pa): negative means the liquid cavitates.
    margin_si: f64,
    cavitates: bool,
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
    #[serde(skip_serializing_if = "Option::is_none")]
    viscous: Option<ViscousOutput>,
    cavitation: Cavitation,
    warnings: Vec<String>,
}

/// The lowest pressure of the flow field at the peak time, relative to the walls' (where the
/// modal potentials vanish), from the run's recorded state at t_p: $p = -\partial_t\phi/\lambda$
/// on a 101 x 101 grid of each half, the sheet's faces included.
fn lowest_pressure_at_peak(
    m: &ModalMatrices,
    delta: Excess,
    summary: &fluttering_runtime::small::dynamics::Summary,
    samples: &[fluttering_runtime::small::dynamics::Sample],
) -> Result<f64, Error> {
    use fluttering_runtime::small::dynamics::ModalSystem;
    use fluttering_runtime::small::fields::{Flow, Side};
    let at = summary.sample_at_peak(samples).ok_or(Error::NotReached {
        what: "simulation",
        event: "a sample at t_p",
    })?;
    let mut model = ModalSystem::new(m, delta)?;
    let mut acc = vec![0.0; at.a.len()];
    model.acceleration(&at.a, &at.da, &mut acc);
    let ly = m.chamber().ly();
    let flow = Flow::new(
        &fluttering_runtime::Coefficients::new(m.truncation()),
        ly,
        &acc,
    );
    let mut lowest = f64::INFINITY;
    for (side, sign) in [(Side::Upper, 1.0), (Side::Lower, -1.0)] {
        for i in 0..=100 {
            for j in 0..=100 {
                let (x, y) = (i as f64 / 100.0, sign * j as f64 / 100.0 * ly / 2.0);
                lowest = lowest.min(-flow.potential(x, y, side) / m.chamber().lambda());
            }
        }
    }
    Ok(lowest)
}

/// A (quantity, value, unit) table with a closing verdict row.
fn quantities(
    title: impl Into<String>,
    rows: &[(&str, f64, &str)],
    verdict: Option<(&str, String)>,
) -> Table {
    let mut t = Table::new(title, &["quantity", "value", "unit"]);
    for (k, v, u) in rows {
        t.push(vec![k.to_string(), num(*v), u.to_string()]);
    }
    if let Some((k, v)) = verdict {
        t.push(vec![k.into(), v, "".into()]);
    }
    t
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
    // Recorded: the state at t_p gives the pressure field of the cavitation margin.
    let (sim, samples) = simulate(
        &m,
        InitialVolume::from_ratio(delta, a.v0_ratio)?,
        Options {
            record: true,
            ..Options::default()
        },
    )?;
    let missing = || Error::NotReached {
        what: "simulation",
        event: "t_p",
    };
    let channel = match (
        a.channel_length,
        a.channel_gap,
        a.channel_width,
        a.viscosity,
    ) {
        (Some(length), Some(gap), Some(width), Some(mu)) => {
            use fluttering_runtime::small::channel::{Channel, SlitChannel};
            use fluttering_runtime::small::dynamics::{
                growth_rate_with_channel, simulate_with_channel,
            };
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
                pressure_drop_peak_si: run.loss(|l| l.channel_pressure_drop_peak).unwrap_or(0.0)
                    * s.pressure,
                dissipated_fraction: run.loss(|l| l.dissipated_fraction).unwrap_or(0.0),
            })
        }
        _ => None,
    };
    let viscous = match a.viscosity {
        Some(mu) => {
            use fluttering_runtime::small::dynamics::{simulate_with_losses, Losses};
            use fluttering_runtime::small::stokes::Viscous;
            // reynolds() checks the viscosity (finite, > 0).
            let _ = reynolds(&p, &s, mu)?;
            let nu = mu / p.fluid_density;
            let re = p.sheet_length * p.sheet_length / (nu * s.t_star);
            let eps = re.powf(-0.5);
            let losses = Losses {
                viscous: Viscous::new(eps, None)?,
                ..Losses::none()
            };
            let (run, _) = simulate_with_losses(
                &m,
                losses,
                InitialVolume::from_ratio(delta, a.v0_ratio)?,
                Options::default(),
                &mut |_, _| {},
            )?;
            let tp = run.t_peak.ok_or_else(missing)?;
            let tp0 = sim.t_peak.ok_or_else(missing)?;
            let thickness = (nu * tp * s.t_star).sqrt();
            let sv = losses.growth_rate(&m)?;
            let expansion = eps / sv.sqrt();
            // "Much smaller" read as below 0.1 for each of the three ratios (method B9).
            let (over_l, over_h) = (
                thickness / (p.sheet_length / std::f64::consts::PI),
                thickness / (p.chamber_height / 2.0),
            );
            Some(ViscousOutput {
                eps,
                reynolds_model: re,
                sigma_si: sv / s.t_star,
                sigma_change: sv / sigma - 1.0,
                t_peak_si: tp * s.t_star,
                t_peak_change: tp / tp0 - 1.0,
                dissipated_fraction: run.loss(|l| l.dissipated_fraction).unwrap_or(0.0),
                layer_thickness_at_peak_si: thickness,
                thickness_over_decay_length: over_l,
                thickness_over_half_height: over_h,
                expansion_parameter: expansion,
                first_order_valid: over_l < 0.1 && over_h < 0.1 && expansion < 0.1,
            })
        }
        None => None,
    };
    for (name, v) in [
        ("ambient_pressure", a.ambient_pressure),
        ("vapour_pressure", a.vapour_pressure),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(Error::OutOfRange {
                name,
                value: v,
                range: "finite and >= 0 (Pa)".into(),
            });
        }
    }
    let lowest = lowest_pressure_at_peak(&m, delta, &sim, &samples)? * s.pressure;
    let margin = a.ambient_pressure + lowest - a.vapour_pressure;
    let cavitation = Cavitation {
        lowest_pressure_si: lowest,
        ambient_pressure: a.ambient_pressure,
        vapour_pressure: a.vapour_pressure,
        margin_si: margin,
        cavitates: margin < 0.0,
    };
    let out = Output {
        viscous,
        cavitation,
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
    let t = quantities(
        format!(
            "dimensional results (N = {}, v_du(0) = {} v_du^cr)",
            a.n, a.v0_ratio
        ),
        &[
            ("lambda", out.lambda, ""),
            ("L_y", out.ly, ""),
            ("Delta", out.delta, ""),
            ("B", out.bending_modulus, "J"),
            ("t_star", out.t_star, "s"),
            ("sigma", out.sigma_si, "1/s"),
            ("omega", out.omega_si, "1/s"),
            ("t_peak", out.t_peak_si, "s"),
            ("pbar_ud(t_peak)", out.p_bar_peak_si, "Pa"),
        ],
        Some((
            "Re",
            out.reynolds
                .map(num)
                .unwrap_or_else(|| "null (no --viscosity)".into()),
        )),
    );
    let mut tables = vec![t];
    if let Some(v) = &out.viscous {
        let valid = if v.first_order_valid {
            "valid (each ratio below 0.1)"
        } else {
            "outside its range (a ratio above 0.1)"
        };
        tables.push(quantities(
            "with Stokes layers (extension B)",
            &[
                ("eps = Re_*^(-1/2)", v.eps, ""),
                ("Re_* = L^2/(nu t_star)", v.reynolds_model, ""),
                ("sigma", v.sigma_si, "1/s"),
                ("relative change of sigma", v.sigma_change, ""),
                ("t_peak", v.t_peak_si, "s"),
                ("relative change of t_peak", v.t_peak_change, ""),
                (
                    "dissipated by t_peak / (3 pi^2 Delta)",
                    v.dissipated_fraction,
                    "",
                ),
                (
                    "layer thickness (nu t_peak)^(1/2)",
                    v.layer_thickness_at_peak_si,
                    "m",
                ),
                (
                    "  over the decay length L/pi",
                    v.thickness_over_decay_length,
                    "",
                ),
                ("  over the half-height", v.thickness_over_half_height, ""),
                ("eps sigma^(-1/2)", v.expansion_parameter, ""),
            ],
            Some(("first-order theory", valid.into())),
        ));
    }
    let c = &out.cavitation;
    tables.push(quantities(
        "cavitation at t_peak (inviscid, no channel)",
        &[
            (
                "lowest pressure below the walls'",
                c.lowest_pressure_si,
                "Pa",
            ),
            ("ambient pressure", c.ambient_pressure, "Pa"),
            ("vapour pressure", c.vapour_pressure, "Pa"),
            ("margin (ambient + lowest - vapour)", c.margin_si, "Pa"),
        ],
        Some((
            "the liquid",
            if c.cavitates {
                "cavitates"
            } else {
                "does not cavitate"
            }
            .into(),
        )),
    ));
    if let Some(c) = &out.channel {
        let steady = if c.parameters.quasi_steady {
            "quasi-steady (Womersley <= 1)"
        } else {
            "Womersley > 1: the slit impedance (A.8) applies, r is an underestimate"
        };
        tables.push(quantities(
            "with the connecting channel (extension A)",
            &[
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
            ],
            Some(("resistance", steady.into())),
        ));
    }
    Ok(render(format, &out, &tables))
}
