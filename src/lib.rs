//! `fluttering`: the command-line interface over `fluttering-runtime` (argument parsing, output
//! formatting, the docs generator) and a thin facade re-exporting the two library crates.
//!
//! ```
//! let out = fluttering::cli::run_args(["fluttering", "matrices", "--n", "2", "--format", "json"]);
//! assert_eq!(out.code, 0);
//! assert!(out.stdout.contains("\"fluid_modes\": 1"));
//! ```

pub mod cli;
mod commands;
#[cfg(feature = "docs")]
mod docs;
mod errors;
#[doc(hidden)]
pub mod fuzzing;
pub mod interrupt;
mod output;

pub use commands::verify::parse_cases;
pub use fluttering_derive as derive;
pub use fluttering_runtime as runtime;
