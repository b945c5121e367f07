//! `fluttering docs`: the documentation pages and figures, generated deterministically from the
//! registry and the model (same bytes on every run), or `--check`ed against the files on disk.

mod figures;
mod pages;
mod plot;

use std::path::{Path, PathBuf};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Directory to write (or check).
    #[arg(long, default_value = "docs")]
    pub out: PathBuf,
    /// Regenerate in memory and exit 1 naming every stale page, writing nothing.
    #[arg(long)]
    pub check: bool,
}

/// Every generated file: (path relative to the docs directory, contents).
pub fn generate(cli: pages::Cli) -> Result<Vec<(String, String)>, String> {
    let figures = figures::all().map_err(|e| format!("figures: {e}"))?;
    let mut files = pages::pages(&figures, cli)?;
    for f in figures {
        files.push((format!("figures/{}", f.file), f.svg));
    }
    Ok(files)
}

fn stale(dir: &Path, files: &[(String, String)]) -> Vec<String> {
    files
        .iter()
        .filter(|(path, text)| {
            std::fs::read_to_string(dir.join(path)).map_or(true, |old| &old != text)
        })
        .map(|(p, _)| p.clone())
        .collect()
}

/// Write (or `--check`) the pages; `cli` runs a command line in-process for the guide's and
/// the convergence page's outputs.
pub fn run(args: &Args, cli: pages::Cli) -> Result<String, (String, u8)> {
    let files = generate(cli).map_err(|e| (e, 1))?;
    if args.check {
        let stale = stale(&args.out, &files);
        if stale.is_empty() {
            return Ok(format!(
                "docs are fresh: {} files in {}\n",
                files.len(),
                args.out.display()
            ));
        }
        return Err((
            format!(
                "stale docs in {} (regenerate with `cargo run --release -- docs`): {}",
                args.out.display(),
                stale.join(", ")
            ),
            1,
        ));
    }
    for (path, text) in &files {
        let p = args.out.join(path);
        if let Some(parent) = p.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| (format!("cannot create {}: {e}", parent.display()), 1))?;
        }
        if std::fs::read_to_string(&p).map_or(true, |old| &old != text) {
            std::fs::write(&p, text)
                .map_err(|e| (format!("cannot write {}: {e}", p.display()), 1))?;
        }
    }
    Ok(format!(
        "wrote {} files to {}\n",
        files.len(),
        args.out.display()
    ))
}
