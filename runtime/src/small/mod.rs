//! The small-amplitude model (sec. small-slope-formulation to sec. moderate-time): the modal
//! matrices, the static branches, linear stability and its λ sweeps, the constrained dynamics of
//! eq. eom-An, the N = 2 closed forms of the moderate-time section, the flow fields and the
//! convergence study in N and M.
//!
//! ```
//! use fluttering_runtime::small::{matrices::ModalMatrices, stability::growth_rate};
//! use fluttering_runtime::{Chamber, Truncation};
//! let m = ModalMatrices::new(Truncation::new(8)?, Chamber::new(0.1, 2.0)?);
//! assert!((growth_rate(&m)? - 4.0608).abs() < 1e-4); // sigma at lambda = 0.1, N = 8
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

pub mod channel;
pub mod convergence;
pub mod damped;
pub mod dynamics;
pub mod fields;
pub mod matrices;
pub mod moderate;
pub mod stability;
pub mod statics;
pub mod stepper;
pub mod stokes;
pub mod system;

#[cfg(test)]
mod generated_tests;
