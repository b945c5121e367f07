//! `fluttering`: see the crate docs of the library part.

fn main() -> std::process::ExitCode {
    fluttering::cli::main()
}
