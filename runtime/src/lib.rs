//! # fluttering-runtime
//!
//! The small-amplitude model of *Fluttering induced flow in a closed chamber* for any
//! truncation: modal matrices (eq. TVC-matrices), flow fields (eq. phi-i-after-min), and the
//! build-time constants of the default truncation ([`modal`]).
//!
//! Data flows one way: validated parameters ([`Chamber`], [`Truncation`]) ->
//! [`matrices::ModalMatrices`] -> solvers -> derived quantities.

pub mod claims;
pub mod convergence;
mod dop853_tableau;
pub mod dynamics;
pub mod error;
pub mod fields;
pub mod finite;
pub mod integrator;
pub mod matrices;
pub mod modal;
pub mod moderate;
mod params;
pub mod stability;
pub mod statics;
pub mod units;

pub use error::Error;
pub use fluttering_derive::{Coefficients, Truncation};
/// The linear-algebra crate of the public API (matrices are `nalgebra::DMatrix`).
pub use nalgebra;
pub use params::{Chamber, Excess, InitialVolume, SMALL_AMPLITUDE_DELTA_LIMIT};

#[cfg(test)]
mod generated_tests;
