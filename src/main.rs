//! The `ratbez` command-line tool: thin argument parsing over the library, JSON on stdout, errors on
//! stderr with exit code 1.

use std::process::ExitCode;

use ratbez::cli;

/// mimalloc: with two threads glibc's allocator put 0.1-0.3 s of system time into `ratbez fair` on 10⁵
/// segments (its per-thread arenas), mimalloc 0.06 s; the `--jobs 2` run 0.69-0.78 s against 0.76-1.03 s
/// (six interleaved runs each).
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
