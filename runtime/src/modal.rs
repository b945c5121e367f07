//! The modal constants of the build-time truncation, emitted by `fluttering-derive` from the
//! environment variable `FLUTTERING_N` (default 8, with M = N - 1): `N`, `M`, `W`, the exact
//! tables and `assemble_t`, all without allocation. The file for the default truncation is
//! committed as `runtime/src/generated/modal_n8.rs` for readers; a test keeps it fresh.
//!
//! ```
//! use fluttering_runtime::modal;
//! let mut t = [[0.0; modal::N]; modal::N];
//! modal::assemble_t(100.0, 2.0, &mut t);
//! assert!(t[0][0] > 0.25); // the sheet's 1/4 plus the added mass
//! ```

include!(concat!(env!("OUT_DIR"), "/modal.rs"));
