//! The command line: parsing, dispatch to the subcommands, exit statuses.

use crate::commands;
#[cfg(feature = "docs")]
use crate::docs;
use crate::errors::{exit_code, flagged};
use crate::output::Format;
use clap::{Parser, Subcommand};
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
pub struct Cli {
    /// Output format (default: table; for `sweep`, csv rows streamed as they are computed).
    #[arg(long, global = true, value_enum)]
    pub format: Option<Format>,
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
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
    /// Write the documentation pages and figures (or check that they are fresh).
    #[cfg(feature = "docs")]
    Docs(docs::Args),
    /// Beyond the paper: convergence in N and the effect of the fluid-sum cut.
    Convergence(commands::convergence::Args),
    /// A physical chamber in SI units (sec. discussion).
    #[command(allow_negative_numbers = true)]
    Dimensional(commands::dimensional::Args),
}

#[derive(Subcommand, Debug)]
pub enum Sweep {
    /// sigma (about 2) or omega (about 1) for log-spaced lambdas, as CSV rows flushed one by one.
    #[command(allow_negative_numbers = true)]
    Stability(commands::stability::SweepArgs),
}

/// What a command printed and how it ended.
pub struct Outcome {
    pub stdout: String,
    pub stderr: Option<String>,
    pub code: u8,
}

impl Outcome {
    fn ok(stdout: String) -> Outcome {
        Outcome {
            stdout,
            stderr: None,
            code: 0,
        }
    }

    fn error(message: String, code: u8) -> Outcome {
        Outcome {
            stdout: String::new(),
            stderr: Some(format!("error: {message}")),
            code,
        }
    }
}

/// Run a parsed command line. Exit statuses by kind: 2 bad input (a value out of range, a path
/// that cannot be written), 3 a numerical failure on valid input (a certificate that failed, no
/// convergence: never a default value passed off as a result), 1 output that could not be
/// written, 130 interrupted. `verify` exits 0 when every check ran (a claim that fails is a
/// result) and 1 when a check could not be computed. `sweep` and `docs` write as they go.
pub fn execute(cli: &Cli) -> Outcome {
    let model = |r: Result<String, fluttering_runtime::Error>| match r {
        Ok(text) => Outcome::ok(text),
        Err(e) => Outcome::error(flagged(&e), exit_code(&e)),
    };
    let format = cli.format.unwrap_or(Format::Table);
    let verify = |args: &commands::verify::Args| match commands::verify::run(args, format) {
        Ok((text, true)) => Outcome::ok(text),
        Ok((text, false)) => Outcome {
            stdout: text,
            stderr: Some("error: some checks could not be computed (listed at the end)".into()),
            code: 1,
        },
        Err(e) => Outcome::error(e, 2),
    };
    let _ = crate::output::take_warnings();
    let mut out = match &cli.command {
        Some(Command::Matrices(args)) => model(commands::matrices::run(args, format)),
        Some(Command::Statics(args)) => model(commands::statics::run(args, format)),
        Some(Command::Stability(args)) => model(commands::stability::run(args, format)),
        Some(Command::Simulate(args)) => model(commands::simulate::run(args, format)),
        Some(Command::Dimensional(args)) => model(commands::dimensional::run(args, format)),
        Some(Command::Convergence(args)) => model(commands::convergence::run(args, format)),
        Some(Command::Sweep(Sweep::Stability(args))) => {
            match commands::stability::sweep(args, cli.format.unwrap_or(Format::Csv)) {
                Ok(()) => Outcome::ok(String::new()),
                Err((e, code)) => Outcome::error(e, code),
            }
        }
        #[cfg(feature = "docs")]
        Some(Command::Docs(args)) => match docs::run(args, &in_process) {
            Ok(text) => Outcome::ok(text),
            Err((e, code)) => Outcome::error(e, code),
        },
        Some(Command::Verify(args)) => verify(args),
        None => verify(&commands::verify::Args::default()),
    };
    // Warnings reach the user in every format: one line each on stderr, before any error.
    let warnings = crate::output::take_warnings();
    if !warnings.is_empty() {
        let lines: Vec<String> = warnings.iter().map(|w| format!("warning: {w}")).collect();
        out.stderr = Some(match out.stderr {
            Some(e) => format!("{}\n{e}", lines.join("\n")),
            None => lines.join("\n"),
        });
    }
    out
}

/// Run the command line `args` (as typed after `fluttering`) in-process: its stdout, or its
/// error message. The docs generator gets this to render the commands it documents.
#[cfg(feature = "docs")]
fn in_process(args: &[&str]) -> Result<String, String> {
    let argv = std::iter::once("fluttering").chain(args.iter().copied());
    let parsed = Cli::try_parse_from(argv).map_err(|e| format!("{args:?}: {e}"))?;
    let out = execute(&parsed);
    if out.code != 0 {
        return Err(format!("{args:?}: {}", out.stderr.unwrap_or_default()));
    }
    Ok(out.stdout)
}

/// Parse `args` (with the program name first) and run; clap's own errors (unknown flags,
/// malformed values) exit 2 with the first line of its message.
pub fn run_args<I, T>(args: I) -> Outcome
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    match Cli::try_parse_from(args) {
        Ok(cli) => execute(&cli),
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let text = e.render().to_string();
            if code == 0 {
                Outcome {
                    stdout: text,
                    stderr: None,
                    code,
                }
            } else {
                // One line: clap's first paragraph names the flag, the value and (for choices)
                // the allowed values; the usage block after it is available through --help.
                let one_line = |p: &str| p.split_whitespace().collect::<Vec<_>>().join(" ");
                let mut first = one_line(
                    text.split("\n\n")
                        .next()
                        .unwrap_or("error: invalid arguments"),
                );
                // Keep clap's "did you mean" for a misspelled flag or subcommand.
                if let Some(tip) = text
                    .split("\n\n")
                    .map(str::trim)
                    .find(|p| p.starts_with("tip:"))
                {
                    first = format!("{first} ({})", one_line(tip));
                }
                Outcome {
                    stdout: String::new(),
                    stderr: Some(first),
                    code,
                }
            }
        }
    }
}

/// The binary's entry point.
pub fn main() -> ExitCode {
    // Without a handler (e.g. no signal support) Ctrl-C simply ends the process; rows already
    // written are flushed either way.
    crate::interrupt::install();
    let outcome = run_args(std::env::args_os());
    let written = {
        let mut out = std::io::stdout().lock();
        out.write_all(outcome.stdout.as_bytes())
            .and_then(|()| out.flush())
    };
    if let Some(e) = outcome.stderr {
        eprintln!("{e}");
    }
    match written {
        // A closed pipe (e.g. `| head`) is the reader's choice, not a failure.
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            eprintln!("error: the output could not be written to stdout: {e}");
            ExitCode::from(outcome.code.max(1))
        }
        _ => ExitCode::from(outcome.code),
    }
}
