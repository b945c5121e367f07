//! Errors of both models: every failure is a value that carries its data, so a caller can match
//! on it and a CLI can print it without parsing strings.
//!
//! ```
//! use fluttering_runtime::Error;
//! let e = fluttering_runtime::Chamber::new(-1.0, 2.0).unwrap_err();
//! assert_eq!(e.to_string(), "lambda = -1 is out of range: lambda must be finite and > 0");
//! assert!(matches!(e, Error::OutOfRange { name: "lambda", .. }));
//! assert!(e.is_input());
//! ```

/// Which event of a run (see [`crate::run`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Event {
    /// $t_p$: the first minimum of the sheet's bending energy after it has fallen below the
    /// threshold.
    Peak,
    /// The first maximum of $y(1/2, t)$.
    FirstMax,
}

impl std::fmt::Display for Event {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Event::Peak => "peak of the sheet's energy release",
            Event::FirstMax => "maximum of y(1/2, t)",
        })
    }
}

/// What went wrong. New kinds may be added: match with a wildcard arm.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter outside its allowed range (bad input).
    #[error("{name} = {value} is out of range: {name} must be {range}")]
    OutOfRange {
        /// Parameter name as the paper writes it (`lambda`, `L_y`, `Delta`, ...); the CLI maps
        /// it to its flag.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range in words, e.g. `finite and > 0`.
        range: String,
    },
    /// An invalid truncation (N, M) (bad input).
    #[error(transparent)]
    Truncation(#[from] fluttering_derive::Error),
    /// A mass matrix (or a matrix that must be definite) is not positive definite.
    #[error("{what} failed: the mass matrix is not positive definite")]
    NotPositiveDefinite {
        /// The procedure.
        what: &'static str,
    },
    /// A linear system of the procedure is singular.
    #[error("{what} failed: singular {matrix}")]
    Singular {
        /// The procedure.
        what: &'static str,
        /// Which matrix.
        matrix: &'static str,
    },
    /// An iteration ran out of its bound.
    #[error("{what} failed: not converged in {iterations} iterations")]
    NotConverged {
        /// The procedure.
        what: &'static str,
        /// The bound reached.
        iterations: usize,
    },
    /// The integrator's step fell below round-off of the time.
    #[error("{what} failed: step size underflow at t = {t}")]
    StepSizeTooSmall {
        /// The integrator.
        what: &'static str,
        /// Where.
        t: f64,
    },
    /// A run reached its bound on steps.
    #[error("{what} failed: no stop condition reached within {steps} steps (t = {t:.4})")]
    TooManySteps {
        /// The integrator.
        what: &'static str,
        /// The bound.
        steps: usize,
        /// The time reached.
        t: f64,
    },
    /// A run reached its bounded time without the event it was asked to stop at.
    #[error(
        "simulation failed: no {event} by t = {t_end} (4 (ln(Delta^(1/2)/v_du(0)) + 10)/sigma)"
    )]
    NeverPeaks {
        /// The event.
        event: Event,
        /// The bound.
        t_end: f64,
    },
    /// $v_{du}(0) = 0$: the second-mode equilibrium, which never moves.
    #[error("simulation failed: v_du(0) = 0 is the second-mode equilibrium: it never peaks")]
    AtEquilibrium,
    /// The sheet left the chamber: its $y$ excursion reached $L_y$ or its ends the walls.
    #[error("{what} failed: the sheet left the chamber (y spans {span:.4} of L_y = {ly}, x in [{x_min:e}, {x_max}] of [0, {lx}]){}", at_time(*t))]
    LeftChamber {
        /// The procedure.
        what: &'static str,
        /// The time, for a run.
        t: Option<f64>,
        /// The sheet's excursion in $y$.
        span: f64,
        /// $L_y$.
        ly: f64,
        /// The sheet's smallest $x$.
        x_min: f64,
        /// The sheet's largest $x$.
        x_max: f64,
        /// $L_x = 1 - \Delta$.
        lx: f64,
    },
    /// A sheet given to the fluid operator is not parametrized by arclength on $[0, 1]$ (bad
    /// input).
    #[error(
        "the sheet is not parametrized by arclength: |x'(s)| differs from 1 by {speed_error:e}"
    )]
    NotArclength {
        /// The largest $||x'(s)| - 1|$ measured.
        speed_error: f64,
    },
    /// A sheet given to the fluid operator does not end on the walls $x = 0$, $x = L_x$ (bad
    /// input).
    #[error("the sheet's ends x = {x0}, {x1} are not on the walls x = 0, {lx}")]
    EndsOffTheWalls {
        /// $x(0)$.
        x0: f64,
        /// $x(1)$.
        x1: f64,
        /// $L_x$.
        lx: f64,
    },
    /// The spectrum has no mode of the kind the base state asks for (a growing mode about the
    /// second buckling mode, an oscillation about the first).
    #[error("{what} failed: no {} mode about the {} buckling mode", if *about == crate::About::Second { "growing" } else { "oscillating" }, if *about == crate::About::Second { "second" } else { "first" })]
    NoPrincipalMode {
        /// The procedure.
        what: &'static str,
        /// The base state.
        about: crate::About,
    },
    /// A result's own certificate failed: the value it would have returned cannot be trusted
    /// (a numerical failure, never passed off as a result).
    #[error("{what} failed its certificate: {quantity} is {value:e}, the bound is {bound:e}")]
    CertificateFailed {
        /// The procedure.
        what: &'static str,
        /// What was measured.
        quantity: &'static str,
        /// The measured value.
        value: f64,
        /// The bound it had to meet.
        bound: f64,
    },
    /// A file or folder could not be read or written (the CLI's `--out`): the caller's path,
    /// not a numerical failure (bad input, exit 2).
    #[error("{option} {path}: {source}")]
    Io {
        /// The option or role of the path (`--out`).
        option: &'static str,
        /// The path.
        path: String,
        /// The operating system's error.
        #[source]
        source: IoError,
    },
    /// A value a computation was given or produced is not finite (and where).
    #[error("{what} failed: non-finite {quantity}{}", at_time(*t))]
    NonFinite {
        /// The procedure.
        what: &'static str,
        /// Which value.
        quantity: &'static str,
        /// The time, for a run.
        t: Option<f64>,
    },
    /// An iteration stopped short of its tolerance, with the residual it reached.
    #[error("{what} failed: {quantity} did not converge{} (residual {residual:e}, tolerance {tolerance:e})", at_time(*t))]
    NoConvergence {
        /// The procedure.
        what: &'static str,
        /// What was iterated.
        quantity: &'static str,
        /// The time, for a run.
        t: Option<f64>,
        /// The residual reached.
        residual: f64,
        /// The tolerance it had to meet.
        tolerance: f64,
    },
    /// A root finder failed (not bracketed, not converged), its own error kept as the source.
    #[error("{what} failed: root finding: {source}")]
    RootFinding {
        /// The procedure.
        what: &'static str,
        /// The root finder's error.
        #[source]
        source: Foreign,
    },
    /// A quadrature's error estimate is above its tolerance.
    #[error("{what} failed: quadrature error estimate {estimate:e} on [{a}, {b}] is above {tolerance:e}")]
    Quadrature {
        /// The procedure.
        what: &'static str,
        /// The error estimate.
        estimate: f64,
        /// The tolerance.
        tolerance: f64,
        /// The interval's ends.
        a: f64,
        /// The interval's ends.
        b: f64,
    },
    /// The values have no solution of the kind asked for (a quantity beyond its bound).
    #[error("{what} failed: {quantity} is {value:e}, beyond {bound:e}")]
    Infeasible {
        /// The procedure.
        what: &'static str,
        /// What is out of bounds.
        quantity: &'static str,
        /// Its value.
        value: f64,
        /// The bound.
        bound: f64,
    },
    /// The losses make the second mode stable: a run to $t_p$ has nothing to grow.
    #[error(
        "simulation failed: the second mode is not unstable with these losses (sigma = {sigma:e})"
    )]
    NotUnstable {
        /// The growth rate with the losses.
        sigma: f64,
    },
    /// A run ended without the sample or event a result needs.
    #[error("{what} failed: {event} not reached")]
    NotReached {
        /// The procedure.
        what: &'static str,
        /// The sample or event.
        event: &'static str,
    },
    /// A quantity a result divides by vanishes.
    #[error("{what} failed: {quantity} vanishes")]
    Vanishes {
        /// The procedure.
        what: &'static str,
        /// The quantity.
        quantity: &'static str,
    },
    /// A worker thread of the procedure panicked.
    #[error("{what} failed: a worker thread panicked")]
    Panicked {
        /// The procedure.
        what: &'static str,
    },
    /// Stopped by the user (Ctrl-C, a Python KeyboardInterrupt).
    #[error("{what} interrupted")]
    Interrupted {
        /// The procedure.
        what: &'static str,
    },
    /// An error raised by code the caller supplied (a Python callback), kept as the source.
    #[error("{what} failed: {source}")]
    Callback {
        /// The procedure.
        what: &'static str,
        /// The caller's error.
        #[source]
        source: Foreign,
    },
    /// An API used out of its order (a programming error of the caller).
    #[error("{what} misused: {rule}")]
    Misuse {
        /// The procedure.
        what: &'static str,
        /// The rule broken.
        rule: &'static str,
    },
}

/// An [`std::io::Error`] kept as the source of [`Error::Io`], shared so that [`Error`] stays
/// `Clone`; two compare equal when their kinds and messages do.
#[derive(Debug, Clone)]
pub struct IoError(pub std::sync::Arc<std::io::Error>);

impl PartialEq for IoError {
    fn eq(&self, other: &IoError) -> bool {
        self.0.kind() == other.0.kind() && self.0.to_string() == other.0.to_string()
    }
}

impl std::fmt::Display for IoError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for IoError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&*self.0)
    }
}

/// A foreign error (a root finder's, a Python exception) kept as a source, shared so that
/// [`Error`] stays `Clone`; two compare equal when their messages do.
#[derive(Debug, Clone)]
pub struct Foreign(pub std::sync::Arc<dyn std::error::Error + Send + Sync>);

impl Foreign {
    /// Wrap `e`.
    pub fn new(e: impl std::error::Error + Send + Sync + 'static) -> Foreign {
        Foreign(std::sync::Arc::new(e))
    }
}

impl PartialEq for Foreign {
    fn eq(&self, other: &Foreign) -> bool {
        self.0.to_string() == other.0.to_string()
    }
}

impl std::fmt::Display for Foreign {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for Foreign {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&*self.0)
    }
}

fn at_time(t: Option<f64>) -> String {
    t.map(|t| format!(" at t = {t:.6}")).unwrap_or_default()
}

impl Error {
    pub(crate) fn out_of_range(name: &'static str, value: f64, range: impl Into<String>) -> Error {
        Error::OutOfRange {
            name,
            value,
            range: range.into(),
        }
    }

    /// [`Error::Io`] for the path given as `option`.
    pub fn io(option: &'static str, path: &std::path::Path, source: std::io::Error) -> Error {
        Error::Io {
            option,
            path: path.display().to_string(),
            source: IoError(std::sync::Arc::new(source)),
        }
    }

    /// Whether the error is bad input (a parameter or truncation out of range, a path that
    /// cannot be written), as opposed to a numerical failure on valid input. The CLI exits 2
    /// for the first, 3 for the second.
    pub fn is_input(&self) -> bool {
        matches!(
            self,
            Error::OutOfRange { .. }
                | Error::Io { .. }
                | Error::Truncation(_)
                | Error::NotArclength { .. }
                | Error::EndsOffTheWalls { .. }
        )
    }
}
