//! The finite-amplitude model (the paper's eqs. continuity-benoulli to bc-sheet), following
//! ../shared/FINITE-METHOD.md. So far: the finite-Δ statics (§2) and their exact checks.

pub mod chebyshev;
pub mod elliptic;
pub mod fluid;
pub mod stability;
pub mod statics;
pub mod strong_form;
