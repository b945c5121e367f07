//! Harnesses shared by the cargo-fuzz targets (`fuzz/`, nightly) and their replay over the
//! committed corpora as ordinary stable tests (`tests/fuzz_corpus.rs`). Each must return, never
//! panic, on any bytes.

use crate::cli::Cli;
use clap::Parser;

/// Command-line parsing: the bytes, split on NUL, newline and space, as arguments after
/// `fluttering`. Parsing only (running arbitrary commands could write files or take minutes).
pub fn cli_args(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let args = std::iter::once("fluttering")
        .chain(text.split(['\0', '\n', ' ']).filter(|s| !s.is_empty()));
    if let Ok(cli) = Cli::try_parse_from(args) {
        // Validation of what parsed: the typed parameters, never a panic.
        let _ = format!("{cli:?}");
    }
}

/// `--cases` file parsing, as JSON, TOML and by content.
pub fn cases_file(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    for ext in ["json", "toml", ""] {
        if let Ok(cases) = crate::parse_cases(&text, "fuzz", ext) {
            assert!(cases.iter().all(|c| c.validate().is_ok()));
        }
    }
}

/// The generator's input: (N, M) from the first bytes (kept below 48 so a run stays fast); the
/// emitted code must parse as Rust whenever generation succeeds.
pub fn generator(data: &[u8]) {
    let (n, m) = match data {
        [a, b, ..] => ((*a as usize) % 48, (*b as usize) % 48),
        [a] => ((*a as usize) % 48, 0),
        [] => (0, 0),
    };
    let g = fluttering_derive::Generator::new(n);
    let g = if data.len() > 2 && data[2] % 2 == 1 {
        g.fluid_modes(m)
    } else {
        g
    };
    if let Ok(code) = g.generate() {
        assert!(
            syn::parse_file(&code).is_ok(),
            "N = {n}, M = {m}: emitted code does not parse"
        );
    }
}
