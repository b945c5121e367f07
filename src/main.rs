//! `fluttering`: see the crate docs of the library part.

fn main() -> std::process::ExitCode {
    // faer's dense kernels on one thread: the results are then the same bits on any machine
    // (its parallel kernels split sums by the thread count: sigma at N = 1024 moved by 5e-11),
    // and the CLI parallelizes over independent solves itself (rayon). Measured no slower.
    fluttering_runtime::linalg::single_threaded(true);
    fluttering::cli::main()
}
