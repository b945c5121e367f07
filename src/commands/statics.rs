//! `fluttering statics`: the static equilibrium holding a volume difference (sec. recap-static).

use super::Volume;
use crate::output::{num, render, Format, Table};
use fluttering_runtime::statics::{v_critical, Branch, StaticState};
use fluttering_runtime::{Error, Truncation};
use serde::Serialize;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub volume: Volume,
    /// Sheet modes N of the projection.
    #[arg(long, default_value_t = 8)]
    pub n: usize,
}

#[derive(Serialize)]
struct Output {
    delta: f64,
    v0: f64,
    n: usize,
    branch: Branch,
    fx: f64,
    p_ud: f64,
    energy: f64,
    v_cr: f64,
    amplitudes: Vec<f64>,
    warning: Option<String>,
}

pub fn run(args: &Args, format: Format) -> Result<String, Error> {
    let v0 = args.volume.initial()?;
    let state = StaticState::solve(v0)?;
    let amplitudes = state.amplitudes(Truncation::new(args.n)?)?;
    let out = Output {
        delta: v0.delta().get(),
        v0: v0.get(),
        n: args.n,
        branch: state.branch(),
        fx: state.fx(),
        p_ud: state.p_ud(),
        energy: state.energy(),
        v_cr: v_critical(v0.delta().get()),
        amplitudes,
        warning: v0.delta().warning(),
    };
    let mut t = Table::new(
        format!(
            "static state, Delta = {}, v_du(0) = {}, N = {}",
            out.delta, out.v0, out.n
        ),
        &["quantity", "value"],
    );
    t.push(vec![
        "branch".into(),
        format!("{:?}", out.branch).to_lowercase(),
    ]);
    for (k, v) in [
        ("F_x", out.fx),
        ("p_ud", out.p_ud),
        ("bending energy", out.energy),
        ("v_du^cr", out.v_cr),
    ] {
        t.push(vec![k.into(), num(v)]);
    }
    for (i, a) in out.amplitudes.iter().enumerate() {
        t.push(vec![format!("A_{}", i + 1), num(*a)]);
    }
    if let Some(w) = &out.warning {
        t.push(vec!["warning".into(), w.clone()]);
    }
    Ok(render(format, &out, &[t]))
}
