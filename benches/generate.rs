//! Benchmark: generating and writing the modal constants for N = 8, 64, 256, 1024 (M = N - 1),
//! the emitted file size, and the time rustc takes to compile the N = 256 file.
//!
//! Run: `cargo bench --bench generate`. Plain `Instant` timing (median of repeats): the numbers
//! are seconds-scale, and a statistics harness would add nothing but build time.

use fluttering_derive::Generator;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let dir = std::env::temp_dir().join("fluttering-bench-generate");
    std::fs::create_dir_all(&dir).expect("temp dir");
    println!("{:>6} {:>12} {:>14}", "N", "time [s]", "size [bytes]");
    for n in [8usize, 64, 256, 1024] {
        let path = dir.join(format!("modal_n{n}.rs"));
        let repeats = if n >= 1024 { 3 } else { 7 };
        let times: Vec<f64> = (0..repeats)
            .map(|_| {
                let _ = std::fs::remove_file(&path);
                let start = Instant::now();
                Generator::new(n).write_to(&path).expect("generate");
                start.elapsed().as_secs_f64()
            })
            .collect();
        let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        println!("{n:>6} {:>12.4} {size:>14}", median(times));
    }
    // Compile time of the N = 256 file as a library, in the release profile's opt-level.
    let src = dir.join("modal_n256.rs");
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".to_string());
    for opt in ["0", "3"] {
        let start = Instant::now();
        let status = std::process::Command::new(&rustc)
            .args(["--edition", "2021", "--crate-type", "lib", "-C"])
            .arg(format!("opt-level={opt}"))
            .arg("--out-dir")
            .arg(&dir)
            .arg(&src)
            .status();
        match status {
            Ok(s) if s.success() => println!(
                "compile N = 256 (opt-level={opt}): {:.2} s",
                start.elapsed().as_secs_f64()
            ),
            other => println!("compile N = 256 failed: {other:?}"),
        }
    }
}
