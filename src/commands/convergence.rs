//! `fluttering convergence`: sigma, omega and beta as N grows (M = N - 1 and M converged), and
//! the effect of the paper's fluid-sum cut over lambda and L_y.

use crate::output::{num, Format, Table};
use fluttering_runtime::small::convergence::{dynamics_in_n, in_n, truncation_effect};
use fluttering_runtime::Error;

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Largest N (powers of two from 2).
    #[arg(long, default_value_t = 256)]
    pub n_max: usize,
    /// Chamber height L_y of the N study.
    #[arg(long, default_value_t = 2.0)]
    pub ly: f64,
    #[command(flatten)]
    pub out: crate::output::OutDir,
}

/// The largest `--n-max`: the study solves every power of two up to it at four lambdas with
/// the fluid sum converged; N = 1024 takes about a minute, N = 4096 over an hour.
pub const N_MAX: usize = 1024;

/// The largest N of the dynamics' part of the study.
pub const DYNAMICS_N_MAX: usize = 256;

pub fn run(args: &Args, format: Format) -> Result<String, Error> {
    if !(2..=N_MAX).contains(&args.n_max) {
        return Err(Error::OutOfRange {
            name: "n_max",
            value: args.n_max as f64,
            range: format!(
                "in 2..={N_MAX} (the study's time grows like N^3: N = 1024 takes about a minute)"
            ),
        });
    }
    let mut ns = vec![2usize];
    while ns[ns.len() - 1] * 2 <= args.n_max.min(fluttering_derive::MAX_SHEET_MODES) {
        let next = ns[ns.len() - 1] * 2;
        ns.push(next);
    }
    let mut rows = Vec::new();
    let mut tables = Vec::new();
    let mut tidy = Table::new(
        "convergence in N",
        &[
            "lambda",
            "ly",
            "n",
            "sigma_paper_m",
            "sigma_m_converged",
            "m_converged",
            "omega_paper_m",
            "omega_m_converged",
            "beta_paper_m",
            "beta_m_converged",
        ],
    )
    .named("convergence");
    let on_terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    for (i, lambda) in [1e-3, 0.1, 10.0, 1e3].into_iter().enumerate() {
        if on_terminal {
            eprint!(
                "\rconvergence: lambda {} of 4, N up to {}",
                i + 1,
                ns[ns.len() - 1]
            );
        }
        let r = in_n(&ns, lambda, args.ly)?;
        let mut t = Table::new(
            format!("convergence in N, lambda = {lambda}, L_y = {}", args.ly),
            &[
                "N",
                "sigma (M=N-1)",
                "sigma (M conv.)",
                "M conv.",
                "omega (M=N-1)",
                "omega (M conv.)",
                "beta (M=N-1)",
                "beta (M conv.)",
            ],
        );
        for row in &r {
            tidy.push(vec![
                num(lambda),
                num(args.ly),
                row.paper.n.to_string(),
                num(row.paper.sigma),
                num(row.converged.sigma),
                row.converged.m.to_string(),
                num(row.paper.omega),
                num(row.converged.omega),
                num(row.paper.beta),
                num(row.converged.beta),
            ]);
            t.push(vec![
                row.paper.n.to_string(),
                num(row.paper.sigma),
                num(row.converged.sigma),
                row.converged.m.to_string(),
                num(row.paper.omega),
                num(row.converged.omega),
                num(row.paper.beta),
                num(row.converged.beta),
            ]);
        }
        tables.push(t);
        rows.extend(r);
    }
    if on_terminal {
        eprint!("\rconvergence: the fluid-sum cut at N = 8{:20}\r", "");
    }
    let lambdas = [1e-3, 1e-2, 1e-1, 1.0, 10.0, 100.0, 1e3];
    let lys = [0.5, 1.0, 2.0, 5.0];
    let effect = truncation_effect(8, &lambdas, &lys)?;
    let mut t = Table::new(
        "effect of the fluid-sum cut m <= N - 1 at N = 8 (relative changes against M converged)",
        &["L_y", "lambda", "T (max-norm)", "sigma", "omega", "beta"],
    )
    .named("truncation_effect");
    for e in &effect {
        t.push(vec![
            num(e.ly),
            num(e.lambda),
            num(e.t),
            num(e.sigma),
            num(e.omega),
            num(e.beta),
        ]);
    }
    let mut effect_tidy = Table::new(
        t.title.clone(),
        &["n", "ly", "lambda", "t_max_norm", "sigma", "omega", "beta"],
    )
    .named("truncation_effect");
    for e in &effect {
        effect_tidy.push(vec![
            "8".into(),
            num(e.ly),
            num(e.lambda),
            num(e.t),
            num(e.sigma),
            num(e.omega),
            num(e.beta),
        ]);
    }
    tables.push(t);
    // The dynamics in N (up to N = 256: the run to t_p takes 3 s there with the implicit
    // integrator; beyond, the study would be dominated by it).
    let dyn_ns: Vec<usize> = ns
        .iter()
        .copied()
        .filter(|&n| n <= DYNAMICS_N_MAX)
        .collect();
    let mut dynamics = Vec::new();
    let mut dyn_tidy = Table::new(
        "dynamics in N",
        &[
            "lambda",
            "ly",
            "n",
            "m",
            "integrator",
            "t_peak",
            "sigma_t_peak",
            "p_bar_peak",
            "e_sheet_kinetic_peak",
            "e_fluid_peak",
            "e_sheet_potential_peak",
            "energy_drift",
            "steps",
        ],
    )
    .named("dynamics");
    if on_terminal {
        eprint!("\rconvergence: the dynamics in N{:30}", "");
    }
    let lambdas = [0.01, 0.1, 100.0];
    let all = dynamics_in_n(&dyn_ns, &lambdas, args.ly)?;
    for lambda in lambdas {
        let r: Vec<_> = all.iter().filter(|r| r.lambda == lambda).cloned().collect();
        let mut t = Table::new(
            format!(
                "dynamics in N to t_p, lambda = {lambda}, L_y = {}, Delta = 0.01, v_du(0) = 0.01 v_cr, M converged",
                args.ly
            ),
            &[
                "N",
                "M",
                "integrator",
                "t_p",
                "sigma t_p",
                "pbar(t_p)",
                "E_sh^k(t_p)",
                "E_f(t_p)",
                "E_sh^p(t_p)",
                "energy drift",
                "steps",
            ],
        )
        .exact();
        for row in &r {
            let s = &row.summary;
            // Ten significant digits in the table (the convergence is in the last ones); the
            // tidy CSV and JSON carry every digit.
            let o = |x: Option<f64>| x.map_or("-".to_string(), |x| crate::output::digits(x, 10));
            let full = |x: Option<f64>| x.map_or("-".to_string(), num);
            t.push(vec![
                row.n.to_string(),
                row.m.to_string(),
                s.integrator.to_string(),
                o(s.t_peak),
                o(s.sigma_t_peak),
                o(s.p_bar_peak),
                o(s.e_sheet_kinetic_peak),
                o(s.e_fluid_peak),
                o(s.e_sheet_potential_peak),
                format!("{:.1e}", s.energy_drift),
                s.steps.to_string(),
            ]);
            dyn_tidy.push(vec![
                num(lambda),
                num(args.ly),
                row.n.to_string(),
                row.m.to_string(),
                s.integrator.to_string(),
                full(s.t_peak),
                full(s.sigma_t_peak),
                full(s.p_bar_peak),
                full(s.e_sheet_kinetic_peak),
                full(s.e_fluid_peak),
                full(s.e_sheet_potential_peak),
                num(s.energy_drift),
                s.steps.to_string(),
            ]);
        }
        tables.push(t);
        dynamics.extend(r);
    }
    if on_terminal {
        eprint!("\r{:60}\r", "");
    }
    #[derive(serde::Serialize)]
    struct Out<'a> {
        ly: f64,
        convergence: &'a [fluttering_runtime::small::convergence::ConvergenceRow],
        truncation_effect: &'a [fluttering_runtime::small::convergence::TruncationEffect],
        dynamics: &'a [fluttering_runtime::small::convergence::DynamicsRow],
    }
    crate::output::emit(
        format,
        &Out {
            ly: args.ly,
            convergence: &rows,
            truncation_effect: &effect,
            dynamics: &dynamics,
        },
        &tables,
        &[tidy, effect_tidy, dyn_tidy],
        &args.out,
    )
}
