//! The `ratbez` command-line tool: thin argument parsing over the library, JSON on stdout, errors on
//! stderr with exit code 1.

use std::process::ExitCode;

use ratbez::cli;

/// mimalloc: with two threads glibc's per-thread arenas spend much of a large `ratbez fair` in system time
/// (docs/performance.md).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    match cli::run(std::env::args_os()) {
        Ok(out) => {
            print!("{}", out.stdout);
            for w in out.warnings {
                eprintln!("ratbez: warning: {w}");
            }
            ExitCode::SUCCESS
        }
        Err(cli::Failure::Help(text)) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(cli::Failure::Error(msg)) => {
            eprintln!("ratbez: error: {msg}");
            ExitCode::from(1)
        }
        Err(cli::Failure::NotConverged { report, segments }) => {
            print!("{report}");
            for s in segments {
                eprintln!("ratbez: warning: no verified local minimum for {s}");
            }
            ExitCode::from(cli::NOT_CONVERGED)
        }
    }
}
