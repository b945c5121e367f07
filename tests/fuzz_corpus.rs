//! Replays the committed cargo-fuzz corpora (`fuzz/corpus/<target>/`) through the same
//! harnesses as ordinary stable tests, so CI exercises every input the fuzzer ever kept without
//! a nightly toolchain.

use std::path::Path;

fn replay(target: &str, harness: fn(&[u8])) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/corpus")
        .join(target);
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
        let path = entry.unwrap().path();
        let data = std::fs::read(&path).unwrap();
        harness(&data);
        count += 1;
    }
    assert!(count > 0, "empty corpus {}", dir.display());
    count
}

#[test]
fn cli_args_corpus() {
    replay("cli_args", fluttering::fuzzing::cli_args);
}

#[test]
fn cases_file_corpus() {
    replay("cases_file", fluttering::fuzzing::cases_file);
}

#[test]
fn generator_corpus() {
    replay("generator", fluttering::fuzzing::generator);
}

#[test]
fn stability_routes_corpus() {
    replay("stability_routes", fluttering::fuzzing::stability_routes);
}
