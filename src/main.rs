//! The `rollsweep` command line: parse → run the command (`app`) → map errors to exit codes
//! (0 success, 1 failure of the run itself, 2 bad input — with file, field and reason — and 130
//! for an interrupted sweep).

mod app;

use std::process::ExitCode;

use clap::Parser;

/// A closed pipe downstream (`rollsweep check … | head`) ends the process quietly, as it does for
/// any Unix filter, instead of a panic inside `println!`.
fn restore_default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called once at start-up, before any thread exists; SIG_DFL is a valid disposition.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    restore_default_sigpipe();
    match app::Cli::parse().run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("rollsweep: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
