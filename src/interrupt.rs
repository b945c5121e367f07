//! Ctrl-C and output that must not be lost: the interrupt flag a cooperating command polls,
//! files written whole or not at all, folders removed again when a run is interrupted before
//! it filled them, and stdout writes whose failure is an error. The commands, the output layer
//! and the docs generator all use it; it uses none of them.

use std::io::Write;

/// Install the Ctrl-C handler (the binary's entry point does, once). Without signal support
/// Ctrl-C simply ends the process.
pub fn install() {
    let _ = ctrlc::set_handler(on_interrupt);
}

/// Set by Ctrl-C when the running command stops by itself at a safe point ([`cooperate`]):
/// `sweep` stops after the row in progress, keeping every row already written, and exits 130.
/// The handler is installed by [`main`] only.
pub fn interrupt_flag() -> &'static std::sync::atomic::AtomicBool {
    static FLAG: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    &FLAG
}

fn cooperative() -> &'static std::sync::atomic::AtomicBool {
    static FLAG: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
    &FLAG
}

/// The running command checks [`interrupt_flag`] itself and stops at a safe point.
pub fn cooperate() {
    cooperative().store(true, std::sync::atomic::Ordering::SeqCst);
}

/// Files being written (temporary names, renamed into place when complete): removed if Ctrl-C
/// ends the process first, so an interrupted command leaves no half-written file.
fn pending() -> &'static std::sync::Mutex<Vec<std::path::PathBuf>> {
    static FILES: std::sync::Mutex<Vec<std::path::PathBuf>> = std::sync::Mutex::new(Vec::new());
    &FILES
}

/// Write `text` to `path` through a temporary file in the same folder and a rename, so `path`
/// is either the old file or the whole new one, also under Ctrl-C.
pub fn write_atomically(path: &std::path::Path, text: &str) -> std::io::Result<()> {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    if let Ok(mut p) = pending().lock() {
        p.push(tmp.clone());
    }
    let result = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    if let Ok(mut p) = pending().lock() {
        p.retain(|f| f != &tmp);
    }
    result
}

/// Ctrl-C: a cooperating command is told through [`interrupt_flag`]; any other command ends at
/// once with status 130, after removing the files it had not finished writing.
fn on_interrupt() {
    use std::sync::atomic::Ordering;
    interrupt_flag().store(true, Ordering::SeqCst);
    if cooperative().load(Ordering::SeqCst) {
        return;
    }
    if let Ok(p) = pending().lock() {
        for f in p.iter() {
            let _ = std::fs::remove_file(f);
        }
    }
    if let Ok(d) = created_dirs().lock() {
        // Deepest first; remove_dir removes only empty folders, so a folder that received a
        // finished file stays.
        for dir in d.iter().rev() {
            let _ = std::fs::remove_dir(dir);
        }
    }
    eprintln!("\ninterrupted");
    std::process::exit(130);
}

/// Folders this process created ([`create_dirs`]), shallowest first.
fn created_dirs() -> &'static std::sync::Mutex<Vec<std::path::PathBuf>> {
    static DIRS: std::sync::Mutex<Vec<std::path::PathBuf>> = std::sync::Mutex::new(Vec::new());
    &DIRS
}

/// `create_dir_all`, remembering each folder it creates so that Ctrl-C removes those left
/// empty (an interrupted `docs --out new/folder` leaves nothing behind).
pub fn create_dirs(path: &std::path::Path) -> std::io::Result<()> {
    let mut missing = Vec::new();
    let mut p = Some(path);
    while let Some(dir) = p {
        if dir.as_os_str().is_empty() || dir.exists() {
            break;
        }
        missing.push(dir.to_path_buf());
        p = dir.parent();
    }
    std::fs::create_dir_all(path)?;
    if let Ok(mut d) = created_dirs().lock() {
        d.extend(missing.into_iter().rev());
    }
    Ok(())
}

/// Write `text` to stdout as a streaming command goes (`sweep`), mapping a lost write to the
/// error a user sees: a closed pipe ends the stream quietly (`Ok(false)`), any other failure
/// (a full device) is an error (exit 1).
pub fn write_stdout(text: &str) -> Result<bool, (String, u8)> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(true),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(false),
        Err(e) => Err((format!("the output could not be written to stdout: {e}"), 1)),
    }
}
