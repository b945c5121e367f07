//! Errors of the model: every invalid input is a value naming what was wrong.
//!
//! ```
//! let e = fluttering_runtime::Chamber::new(-1.0, 2.0).unwrap_err();
//! assert_eq!(e.to_string(), "lambda = -1 is out of range: lambda must be finite and > 0");
//! ```

/// What went wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A parameter outside its allowed range.
    #[error("{name} = {value} is out of range: {name} must be {range}")]
    Parameter {
        /// Parameter name as the paper writes it (`lambda`, `L_y`, `Delta`, ...).
        name: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range in words, e.g. `finite and > 0`.
        range: String,
    },
    /// An invalid truncation (N, M).
    #[error(transparent)]
    Truncation(#[from] fluttering_derive::Error),
    /// A numerical procedure that did not converge or could not be computed.
    #[error("{what} failed: {why}")]
    Numerical {
        /// The procedure.
        what: &'static str,
        /// The reason.
        why: String,
    },
}

impl Error {
    pub(crate) fn parameter(name: &'static str, value: f64, range: impl Into<String>) -> Error {
        Error::Parameter {
            name,
            value,
            range: range.into(),
        }
    }
}
