//! `fluttering`: the command-line interface. Argument parsing and output formatting only; the
//! physics lives in `fluttering-runtime`.

mod commands;
mod output;

use clap::{Parser, Subcommand};
use output::Format;
use std::io::Write;
use std::process::ExitCode;

/// Fluttering induced flow in a closed chamber: verified small-amplitude model.
#[derive(Parser, Debug)]
#[command(
    name = "fluttering",
    version,
    about,
    args_conflicts_with_subcommands = true
)]
struct Cli {
    /// Output format.
    #[arg(long, global = true, value_enum, default_value_t = Format::Table)]
    format: Format,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Check every claim of the paper against independent numerics (the default).
    Verify(commands::verify::Args),
    /// The modal matrices W, T, V, C of one truncation (eq. TVC-matrices).
    #[command(allow_negative_numbers = true)]
    Matrices(commands::matrices::Args),
    /// The static equilibrium for a volume difference (sec. recap-static).
    #[command(allow_negative_numbers = true)]
    Statics(commands::statics::Args),
    /// Linear stability about the first or second buckling mode (eq. lin-eqn-app).
    #[command(allow_negative_numbers = true)]
    Stability(commands::stability::Args),
    /// Sweeps over many parameter values.
    #[command(subcommand)]
    Sweep(Sweep),
    /// The constrained dynamics from the static shape (eq. eom-An).
    #[command(allow_negative_numbers = true)]
    Simulate(commands::simulate::Args),
    /// Beyond the paper: convergence in N and the effect of the fluid-sum cut.
    Convergence(commands::convergence::Args),
    /// A physical chamber in SI units (sec. discussion).
    #[command(allow_negative_numbers = true)]
    Dimensional(commands::dimensional::Args),
}

#[derive(Subcommand, Debug)]
enum Sweep {
    /// sigma (about 2) or omega (about 1) for log-spaced lambdas, as CSV rows flushed one by one.
    #[command(allow_negative_numbers = true)]
    Stability(commands::stability::SweepArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.command {
        Some(Command::Matrices(args)) => commands::matrices::run(args, cli.format),
        Some(Command::Statics(args)) => commands::statics::run(args, cli.format),
        Some(Command::Stability(args)) => commands::stability::run(args, cli.format),
        Some(Command::Simulate(args)) => commands::simulate::run(args, cli.format),
        Some(Command::Dimensional(args)) => commands::dimensional::run(args, cli.format),
        Some(Command::Convergence(args)) => commands::convergence::run(args, cli.format),
        Some(Command::Sweep(Sweep::Stability(args))) => {
            return match commands::stability::sweep(args) {
                Ok(()) => ExitCode::SUCCESS,
                Err((e, code)) => {
                    eprintln!("error: {e}");
                    ExitCode::from(code)
                }
            };
        }
        Some(Command::Verify(args)) => return verify(args, cli.format),
        None => return verify(&commands::verify::Args::default(), cli.format),
    };
    match result {
        Ok(text) => {
            let mut out = std::io::stdout().lock();
            // A closed pipe (e.g. `| head`) is not an error worth a panic.
            let _ = out.write_all(text.as_bytes());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {}", flagged(&e));
            ExitCode::from(2)
        }
    }
}

/// Exit status 0 when every check ran (a claim that fails is a result), 1 when a check could
/// not be computed, 2 on bad input.
fn verify(args: &commands::verify::Args, format: Format) -> ExitCode {
    match commands::verify::run(args, format) {
        Ok((text, complete)) => {
            let _ = std::io::stdout().lock().write_all(text.as_bytes());
            if complete {
                ExitCode::SUCCESS
            } else {
                eprintln!("error: some checks could not be computed (listed at the end)");
                ExitCode::from(1)
            }
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

/// The error in one line, led by the flag it concerns.
fn flagged(e: &fluttering_runtime::Error) -> String {
    use fluttering_derive::Error as Derive;
    use fluttering_runtime::Error;
    let flag = match e {
        Error::Parameter { name, .. } => match *name {
            "lambda" => "--lambda",
            "L_y" => "--ly",
            "Delta" => "--delta",
            "v_du(0)" => "--v0",
            "v0_ratio" => "--v0-ratio",
            _ => "",
        },
        Error::Truncation(Derive::SheetModes { .. }) => "--n",
        Error::Truncation(Derive::FluidModes { .. }) => "--fluid-modes",
        Error::Truncation(Derive::TooLarge { .. }) => "--n",
        _ => "",
    };
    if flag.is_empty() {
        e.to_string()
    } else {
        format!("{flag}: {e}")
    }
}
