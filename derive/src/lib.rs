//! # fluttering-derive
//!
//! Exact modal coefficients of the small-amplitude fluttering model (the paper's
//! eq. TVC-matrices) and a generator that emits them for any truncation as Rust source: `const`
//! and `static` tables sized by N and M, usable without allocation, with the exact form
//! ($\frac{p}{q}\pi^k$) kept as data, plus functions that assemble the mass matrix T.
//!
//! The same library serves at run time: [`Coefficients`] tabulates any truncation in `f64`
//! from the same exact values, so generated and run-time numbers are bit-identical.
//!
//! ## Use from a build script
//!
//! A downstream crate adds `fluttering-derive` to `[build-dependencies]` and writes
//!
//! ```no_run
//! // build.rs: fn main() { ... }
//! let out = std::path::PathBuf::from(std::env::var("OUT_DIR").unwrap());
//! fluttering_derive::Generator::new(8)
//!     .fluid_modes(7)
//!     .write_to(out.join("modal_n8.rs"))
//!     .expect("generate the modal constants");
//! ```
//!
//! and includes the result in a module of its own:
//!
//! ```ignore
//! pub mod modal {
//!     include!(concat!(env!("OUT_DIR"), "/modal_n8.rs"));
//! }
//! let mut t = [[0.0; modal::N]; modal::N];
//! modal::assemble_t(0.1, 2.0, &mut t); // T(lambda = 0.1, L_y = 2)
//! assert_eq!(modal::w_exact(1, 0), Some(modal::Exact::new(2, 1, -1))); // W(1,0) = 2/pi
//! ```
//!
//! `fluttering-runtime`'s own `build.rs` does exactly this for `FLUTTERING_N` (default 8).
//!
//! ## What is emitted
//!
//! For N sheet modes and M fluid modes: `N`, `M`; the exact tables `H_EXACT` ($h(k)$, which
//! determines $W(n,m) = (h(n-m)+h(n+m))/\pi$), `FLUID_WEIGHTS_EXACT` ($d_m = 2/(\pi m)$),
//! `V_EXACT`, `C_EXACT`, `SHEET_MASS_EXACT`, `UNIFORM_FLOW_WEIGHT_EXACT` and their `f64`
//! twins; `W` as a `static [[f64; M + 1]; N]`; `w_exact(n, m)`; `added_mass(ly, g)` and
//! `assemble_t(lambda, ly, t)`. The source grows as O(N M) (the `W` table); T is never
//! emitted as a tensor.
//!
//! ## Limits
//!
//! N is in `1..=`[`MAX_SHEET_MODES`], M in `0..=`[`MAX_FLUID_MODES`], and the generator emits
//! at most [`MAX_EMITTED_W_ENTRIES`] entries of W; anything else is an [`Error`] naming the
//! value and the bound.

mod coefficients;
mod error;
mod exact;
mod generator;
pub mod proofs;
pub mod symbolic;

pub use coefficients::{
    c, fluid_mode_weight, h, sheet_mass, t_fluid_piece, t_uniform_piece, uniform_flow_weight, v, w,
    Coefficients, Truncation, MAX_FLUID_MODES, MAX_SHEET_MODES,
};
pub use error::Error;
pub use exact::Exact;
pub use generator::{Generator, MAX_EMITTED_W_ENTRIES};
