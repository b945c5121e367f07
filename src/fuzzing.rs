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

/// The two growth-rate routes of the small-amplitude model on one drawn case: the certified
/// dense spectrum and the sweep's secular equation must agree to 1e-10 relative wherever both
/// return (a refusal is a typed error, checked for no panic only). N from the first byte (2..=97, fast enough for a fuzzer), M from the second (1..=2N),
/// lambda over 1e-6..1e6 and L_y over 1e-2..10^1.5 from the next bytes.
pub fn stability_routes(data: &[u8]) {
    use fluttering_runtime::small::matrices::{AddedMass, ModalMatrices};
    use fluttering_runtime::small::stability::{About, GrowthRates, Spectrum};
    let byte = |i: usize| data.get(i).copied().unwrap_or(0) as f64 / 255.0;
    let n = 2 + data.first().map_or(0, |b| (*b as usize) % 96);
    let m = 1 + (byte(1) * (2 * n - 1) as f64) as usize;
    let lambda = 10f64.powf(-6.0 + 12.0 * byte(2));
    let ly = 10f64.powf(-2.0 + 3.5 * byte(3));
    let Ok(tr) = fluttering_runtime::Truncation::with_fluid_modes(n, m) else {
        return;
    };
    let Ok(chamber) = fluttering_runtime::Chamber::new(lambda, ly) else {
        return;
    };
    let Ok(added) = AddedMass::new(fluttering_runtime::Coefficients::new(tr), ly) else {
        return;
    };
    let spectrum = Spectrum::new(
        &ModalMatrices::from_added_mass(&added, chamber),
        About::Second,
        fluttering_runtime::Excess::new(0.01).expect("0.01 is in range"),
    );
    let sweep = GrowthRates::new(&added).and_then(|mut g| g.at(lambda));
    if let (Ok(s), Ok(g)) = (spectrum, sweep) {
        let sigma = s.principal().map_or(0.0, |p| p.sigma.re);
        assert!(
            (sigma - g).abs() <= 1e-10 * sigma.max(g),
            "N={n} M={m} lambda={lambda:e} L_y={ly}: spectrum {sigma} vs sweep {g}"
        );
    }
}
