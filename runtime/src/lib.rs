//! # fluttering-runtime
//!
//! The models of *Fluttering induced flow in a closed chamber* and the claims registry that
//! checks the paper against them.
//!
//! * [`small`]: the small-amplitude model for any truncation (modal matrices, eq.
//!   TVC-matrices; statics; linear stability; the dynamics of eq. eom-An; fields);
//! * [`finite`]: the finite-amplitude model (elastica statics, boundary-integral fluid,
//!   finite-Δ stability, fully nonlinear dynamics);
//! * shared by both: validated parameters ([`Chamber`], [`Excess`], [`InitialVolume`],
//!   [`About`]), typed errors ([`Error`]), dense linear algebra ([`linalg`]), what a run reports
//!   and its events ([`run`]), the DOP853 integrator ([`integrator`]), SI units ([`units`]);
//! * [`claims`]: every statement of the paper against an independent route, with a verdict.
//!
//! Data flows one way: validated parameters -> matrices or operators -> solvers -> derived
//! quantities -> claims. The modules of [`small`] are also reachable at their former paths
//! (`fluttering_runtime::small::stability`, `::dynamics`, ...), so code written against them keeps
//! working.

pub mod claims;
pub mod closed_form;
mod dop853_tableau;
pub mod error;
pub mod finite;
pub mod gauss_legendre;
pub mod integrator;
pub mod linalg;
pub mod memo;
pub mod modal;
mod params;
pub mod quadrature;
#[cfg(test)]
mod reference;
pub mod run;
pub mod sampling;
pub mod small;
pub mod units;

pub use error::{Error, Event};
pub use fluttering_derive::{Coefficients, Truncation};
/// The linear-algebra crate of the public API (matrices are `nalgebra::DMatrix`).
pub use nalgebra;
pub use params::{About, Chamber, Excess, InitialVolume, SMALL_AMPLITUDE_DELTA_LIMIT};
