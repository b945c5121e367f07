//! Emits the modal constants for the truncation in `FLUTTERING_N` (default 8, M = N - 1) into
//! `OUT_DIR/modal.rs`, included by `src/modal.rs`; plus the truncations the tests compile
//! (N in {1, 2, 3, 8, 33}).

use fluttering_derive::Generator;
use std::path::PathBuf;

const DEFAULT_N: usize = 8;
const TESTED_N: [usize; 5] = [1, 2, 3, 8, 33];

fn main() {
    println!("cargo:rerun-if-env-changed=FLUTTERING_N");
    println!("cargo:rerun-if-changed=build.rs");
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let n = match std::env::var("FLUTTERING_N") {
        Err(_) => DEFAULT_N,
        Ok(text) => match text.trim().parse::<usize>() {
            Ok(n) => n,
            Err(_) => fail(&format!(
                "FLUTTERING_N = {text:?} is not a whole number of sheet modes (1..={})",
                fluttering_derive::MAX_SHEET_MODES
            )),
        },
    };
    if let Err(e) = Generator::new(n).write_to(out.join("modal.rs")) {
        fail(&format!("FLUTTERING_N = {n}: {e}"));
    }
    for n in TESTED_N {
        if let Err(e) = Generator::new(n).write_to(out.join(format!("modal_n{n}.rs"))) {
            fail(&format!("N = {n}: {e}"));
        }
    }
}

fn fail(message: &str) -> ! {
    eprintln!("error: {message}");
    println!("cargo:warning={message}");
    std::process::exit(1);
}
