//! Errors of the coefficient library and the generator.

/// What went wrong, with the offending value and the allowed range.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Error {
    /// The number of sheet modes N is outside `1..=MAX_SHEET_MODES`.
    #[error("sheet modes N = {n} is out of range: N must be in 1..={max}")]
    SheetModes {
        /// The value given.
        n: usize,
        /// The largest allowed N.
        max: usize,
    },
    /// The number of fluid modes M is outside `0..=MAX_FLUID_MODES`.
    #[error("fluid modes M = {m} is out of range: M must be in 0..={max}")]
    FluidModes {
        /// The value given.
        m: usize,
        /// The largest allowed M.
        max: usize,
    },
    /// The emitted table W would have more than `MAX_EMITTED_W_ENTRIES` entries.
    #[error(
        "truncation N = {n}, M = {m} would emit N*(M+1) = {entries} entries of W, above the \
         generator's limit of {max} entries (about 16 MB of source per million entries)"
    )]
    TooLarge {
        /// Sheet modes.
        n: usize,
        /// Fluid modes.
        m: usize,
        /// N * (M + 1).
        entries: usize,
        /// The limit.
        max: usize,
    },
    /// The emitted tokens did not parse back as Rust (a generator bug, reported rather than panicking).
    #[error("generated code does not parse: {0}")]
    Syntax(String),
    /// Writing the generated file failed.
    #[error("cannot write {path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
}
