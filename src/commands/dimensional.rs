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
    let out = Output {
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
    Ok(render(format, &out, &[t]))
}
