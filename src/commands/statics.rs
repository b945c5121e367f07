//! `fluttering statics`: the static equilibrium holding a volume difference (sec. recap-static).

use super::Volume;
use crate::output::{num, Format, Table};
use fluttering_runtime::small::statics::{v_critical, Branch, StaticState};
use fluttering_runtime::{Error, Truncation};
use serde::Serialize;

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub volume: Volume,
    /// Sheet modes N of the projection.
    #[arg(long, default_value_t = 8)]
    pub n: usize,
    /// `--model finite`: the finite-Delta elastica (Chebyshev collocation and Newton, on the
    /// branch the small-amplitude model picks for v_du(0)) instead of the small-amplitude
    /// model.
    #[command(flatten)]
    pub choice: super::ModelChoice,
    #[command(flatten)]
    pub out: crate::output::OutDir,
}

#[derive(Serialize)]
struct FiniteOutput {
    model: &'static str,
    delta: f64,
    v0: f64,
    degree: usize,
    branch: Branch,
    fx: f64,
    fy: f64,
    p_ud: f64,
    energy: f64,
    v_du: f64,
    newton_iterations: usize,
    shape: Vec<[f64; 3]>,
}

fn run_finite(args: &Args, format: Format) -> Result<String, Error> {
    use fluttering_runtime::finite::statics::{Elastica, DEFAULT_DEGREE};
    let v0 = args.volume.initial()?;
    let e = Elastica::with_volume(v0, DEFAULT_DEGREE)?;
    let shape: Vec<[f64; 3]> = (0..=20)
        .map(|i| i as f64 / 20.0)
        .map(|s| {
            let (x, y) = e.position(s);
            [s, x, y]
        })
        .collect();
    let out = FiniteOutput {
        model: "finite",
        delta: e.delta,
        v0: v0.get(),
        degree: DEFAULT_DEGREE,
        branch: e.branch(),
        fx: e.fx0,
        fy: e.fy0,
        p_ud: e.p_ud,
        energy: e.energy(),
        v_du: e.volume(),
        newton_iterations: e.iterations,
        shape,
    };
    let mut t = Table::new(
        format!(
            "finite-Delta elastica, Delta = {}, v_du(0) = {}, Chebyshev degree {}, {:?} branch",
            out.delta, out.v0, out.degree, out.branch
        ),
        &["quantity", "value"],
    );
    for (k, v) in [
        ("F_x(0)", out.fx),
        ("F_y(0)", out.fy),
        ("p_ud", out.p_ud),
        ("bending energy", out.energy),
        ("v_du", out.v_du),
    ] {
        t.push(vec![k.into(), num(v)]);
    }
    let mut sh = Table::new("shape", &["s", "x", "y"]);
    for [s, x, y] in &out.shape {
        sh.push(vec![num(*s), num(*x), num(*y)]);
    }
    let branch = format!("{:?}", out.branch).to_lowercase();
    let meta = [
        num(out.delta),
        num(out.v0),
        out.degree.to_string(),
        branch.clone(),
    ];
    let mut shape =
        Table::new("shape", &["delta", "v0", "degree", "branch", "s", "x", "y"]).named("shape");
    for [s, x, y] in &out.shape {
        shape.push(
            meta.iter()
                .cloned()
                .chain([num(*s), num(*x), num(*y)])
                .collect(),
        );
    }
    let summary = Table::one_row(
        "summary",
        "summary",
        &[
            ("delta", num(out.delta)),
            ("v0", num(out.v0)),
            ("degree", out.degree.to_string()),
            ("branch", branch),
            ("fx", num(out.fx)),
            ("fy", num(out.fy)),
            ("p_ud", num(out.p_ud)),
            ("energy", num(out.energy)),
            ("v_du", num(out.v_du)),
            ("newton_iterations", out.newton_iterations.to_string()),
        ],
    );
    crate::output::emit(format, &out, &[t, sh], &[shape, summary], &args.out)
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
    warnings: Vec<String>,
}

pub fn run(args: &Args, format: Format) -> Result<String, Error> {
    if args.choice.kind() == super::ModelKind::Finite {
        return run_finite(args, format);
    }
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
        warnings: crate::output::warnings(v0.delta().warning()),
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
    for (i, a) in crate::output::chop(&out.amplitudes).iter().enumerate() {
        t.push(vec![format!("A_{}", i + 1), num(*a)]);
    }
    let branch = format!("{:?}", out.branch).to_lowercase();
    let meta = [
        num(out.delta),
        num(out.v0),
        out.n.to_string(),
        branch.clone(),
    ];
    let mut amp = Table::new(
        "amplitudes",
        &["delta", "v0", "n", "branch", "k", "amplitude"],
    )
    .named("amplitudes");
    for (i, a) in out.amplitudes.iter().enumerate() {
        amp.push(
            meta.iter()
                .cloned()
                .chain([(i + 1).to_string(), num(*a)])
                .collect(),
        );
    }
    let summary = Table::one_row(
        "summary",
        "summary",
        &[
            ("delta", num(out.delta)),
            ("v0", num(out.v0)),
            ("n", out.n.to_string()),
            ("branch", branch),
            ("fx", num(out.fx)),
            ("p_ud", num(out.p_ud)),
            ("energy", num(out.energy)),
            ("v_cr", num(out.v_cr)),
        ],
    );
    crate::output::emit(format, &out, &[t], &[summary, amp], &args.out)
}
