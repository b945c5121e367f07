//! The finite-amplitude model (the paper's eqs. continuity-benoulli to bc-sheet), as
//! `docs/method/finite-amplitude.md` describes it: the finite-Δ statics (#static-base-states),
//! the boundary-integral fluid operator (#the-fluid-operator) and linear stability by
//! Rayleigh–Ritz and in strong form (#linear-stability).
//!
//! ```
//! use fluttering_runtime::finite::stability::{rayleigh_ritz, Kinematics, Resolution};
//! use fluttering_runtime::finite::statics::{Elastica, ExactElastica};
//! use fluttering_runtime::small::stability::About;
//! use fluttering_runtime::{Chamber, Excess};
//! let d = Excess::new(0.1)?;
//! // The buckled elastica against the exact elliptic-integral one.
//! let (e, exact) = (Elastica::mode(d, 2, 64)?, ExactElastica::new(d, 2)?);
//! assert!((e.fx0 - exact.fx).abs() < 1e-10);
//! // Finite-Delta growth rate about the second mode: larger than at Delta -> 0 (claim FIN-1).
//! let s = rayleigh_ritz(d, Chamber::new(0.1, 2.0)?, About::Second, Resolution::STABILITY, Kinematics::Consistent)?;
//! assert!((s.rate - 4.7293571).abs() < 1e-6);
//! # Ok::<(), fluttering_runtime::Error>(())
//! ```

pub mod chebyshev;
pub mod dynamics;
pub mod elliptic;
pub mod fluid;
mod inertia;
pub mod resolution;
mod sheet;
pub mod stability;
pub mod statics;
pub mod strong_form;
