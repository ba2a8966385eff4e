//! Argument parsing and dispatch.

mod analyse;
mod eval;
mod exchange;
mod fairing;
mod progress;

pub use fairing::NOT_CONVERGED;

use std::ffi::OsString;
use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// Why the tool stopped without a plain result: help text to print, an error, or a fairing that ran but
/// left segments short of a verified local minimum (report on stdout, the segments on stderr).
pub enum Failure {
    Help(String),
    Error(String),
    NotConverged { report: String, segments: Vec<String> },
}

impl<E: std::fmt::Display> From<E> for Failure {
    fn from(e: E) -> Self {
        Failure::Error(e.to_string())
    }
}

#[derive(Parser)]
#[command(
    name = "ratbez",
    version,
    about = "Variational design of rational Bézier curves: evaluate documents, compute fairing energies, fair weights.",
    long_about = "Variational design of rational Bézier curves.\n\n\
        Every command reads a ratbez document (JSON, version 1; see README.md) and prints one JSON object on \
        stdout. Errors go to stderr, naming the element that is wrong, with exit code 1."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Threads for curves of many segments (`fair`, `energy`, `eval`; default: all cores); the output is the
    /// same for every count.
    #[arg(long, global = true, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    jobs: Option<u16>,
}

#[derive(Subcommand)]
enum Command {
    /// Evaluate every segment of every curve at local parameters t in [0, 1]: point, derivatives d1..d3
    /// (with respect to the segment's parameter u on its interval), curvature and torsion; every curve at
    /// its own parameters u; and every tensor-product patch at (u, v), every triangular patch at
    /// barycentric (u, v, w).
    Eval {
        /// The document.
        file: PathBuf,
        /// Comma-separated local curve parameters, e.g. 0,0.25,0.5,1.
        #[arg(long = "at", value_name = "T1,T2,...", allow_hyphen_values = true)]
        at: Option<String>,
        /// Comma-separated parameters of each whole curve: a B-spline's knot domain, a composite curve's
        /// segment intervals, e.g. 0,0.5,1.5.
        #[arg(long = "at-u", value_name = "U1,U2,...", allow_hyphen_values = true)]
        at_u: Option<String>,
        /// Tensor-patch parameters U:V in [0, 1]², comma-separated, e.g. 0:0,0.5:0.25.
        #[arg(long = "at-uv", value_name = "U:V,...", allow_hyphen_values = true)]
        at_uv: Option<String>,
        /// Triangle barycentric coordinates U:V:W (summing to 1), comma-separated.
        #[arg(long = "at-bary", value_name = "U:V:W,...", allow_hyphen_values = true)]
        at_bary: Option<String>,
    },
    /// Evaluate each curve's fairing criterion on the document's weights (after the normalisation the
    /// criterion uses). Curves without a `fairing` object use `stiffness` with its defaults.
    Energy {
        /// The document.
        file: PathBuf,
    },
    /// Analyse every curve: the inflection points of planar segments (exact roots of det[P, P', P''] in
    /// Bernstein form) and, at every joint, the gap, tangent angle and curvature jump (absolute and
    /// relative) with the G0/G1/G2/C1/C2 verdicts; for grids of patches, the G1 report across every shared
    /// boundary.
    Analyse {
        /// The document.
        file: PathBuf,
    },
    /// Fair the weights of every segment (control points stay) and report, per segment, the criterion
    /// before and after, iterations, convergence and whether the result is a local minimum. Exit code 2
    /// if some segment did not reach a verified local minimum.
    Fair {
        /// The document.
        file: PathBuf,
        /// Write the whole document with the new weights here (atomically). Segments that did not reach a
        /// verified local minimum keep their weights.
        #[arg(short = 'o', long = "output", value_name = "OUT")]
        output: Option<PathBuf>,
        /// Newton iteration budget per segment.
        #[arg(long, default_value_t = 100, value_name = "N")]
        max_iters: u64,
        /// No progress bar (it is shown on stderr, when stderr is a terminal, for runs over half a second).
        #[arg(long)]
        quiet: bool,
    },
    /// Read a CAD file (format from the extension: .step/.stp, .igs/.iges, .dxf, .svg) into a ratbez
    /// document: B-spline curves kept as B-splines (their knots and poles; `--split` for Bézier segments),
    /// surfaces split exactly into rational Bézier patches, lengths in millimetres. Prints what was read and what was skipped (and why) as JSON.
    Import {
        /// The CAD file.
        file: PathBuf,
        /// The document to write (JSON, atomically).
        #[arg(short = 'o', long = "output", value_name = "OUT.json")]
        output: PathBuf,
        /// Write every B-spline curve as its Bézier segments (by default a B-spline stays one, with its
        /// own knots and poles).
        #[arg(long)]
        split: bool,
    },
    /// Write a document as a CAD file (format from the output's extension): each curve as one rational
    /// B-spline, each surface as B-spline surfaces (faces in STEP).
    Export {
        /// The document.
        file: PathBuf,
        /// The file to write (atomically).
        #[arg(short = 'o', long = "output", value_name = "OUT")]
        output: PathBuf,
        /// SVG: the bound on the distance of the cubics written for rational segments SVG cannot hold, as
        /// a fraction of the drawing's size (stated in the file).
        #[arg(long, default_value_t = 1e-4, value_name = "REL")]
        tolerance: f64,
    },
}

/// What a successful run prints: the report on stdout, warnings on stderr.
#[derive(Debug, Default)]
pub struct Output {
    pub stdout: String,
    pub warnings: Vec<String>,
}

impl From<String> for Output {
    fn from(stdout: String) -> Self {
        Output { stdout, warnings: Vec::new() }
    }
}

/// Run the tool on `args` (including the program name); returns what to print.
pub fn run(args: impl IntoIterator<Item = OsString>) -> Result<Output, Failure> {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            return match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => Err(Failure::Help(e.to_string())),
                ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand | ErrorKind::MissingSubcommand => {
                    Err(Failure::Error(
                        "no command given: use eval, energy, fair, analyse, import or export (ratbez --help lists them)".into(),
                    ))
                }
                _ => Err(Failure::Error(e.to_string().trim_start_matches("error: ").trim_end().to_string())),
            };
        }
    };
    // Errors about an element of the document name the file too (reading errors already do).
    let in_file = |file: &std::path::Path| {
        let name = file.display().to_string();
        move |f: Failure| match f {
            Failure::Error(m) if m.starts_with("curves[") || m.starts_with("surfaces[") => {
                Failure::Error(format!("{name}: {m}"))
            }
            other => other,
        }
    };
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = cli.jobs {
        pool = pool.num_threads(n as usize);
    }
    let pool = pool.build().map_err(|e| Failure::Error(format!("--jobs: cannot start the threads: {e}")))?;
    pool.install(|| dispatch(cli.command, in_file))
}

/// Run one command (on the caller's thread pool).
fn dispatch<F, G>(command: Command, in_file: F) -> Result<Output, Failure>
where
    F: Fn(&std::path::Path) -> G,
    G: FnOnce(Failure) -> Failure,
{
    match command {
        Command::Eval { file, at, at_u, at_uv, at_bary } => {
            let flags = eval::EvalFlags {
                at: at.as_deref(),
                at_u: at_u.as_deref(),
                at_uv: at_uv.as_deref(),
                at_bary: at_bary.as_deref(),
            };
            eval::run(&file, flags).map_err(in_file(&file))
        }
        Command::Energy { file } => fairing::energy(&file).map(Output::from).map_err(in_file(&file)),
        Command::Import { file, output, split } => exchange::run_import(&file, &output, split),
        Command::Export { file, output, tolerance } => {
            exchange::run_export(&file, &output, tolerance).map_err(in_file(&file))
        }
        Command::Analyse { file } => analyse::run(&file).map(Output::from).map_err(in_file(&file)),
        Command::Fair { file, output, max_iters, quiet } => {
            let (report, failed) = fairing::fair(&file, output.as_deref(), max_iters, quiet).map_err(in_file(&file))?;
            if failed.is_empty() {
                Ok(report.into())
            } else {
                Err(Failure::NotConverged { report, segments: failed })
            }
        }
    }
}

/// Serialise a report as indented JSON (arrays of numbers on one line, `json_format`) with a final newline.
pub(crate) fn to_json<T: serde::Serialize>(v: &T) -> String {
    to_json_sized(v, 4096)
}

/// [`to_json`] into a string of capacity `bytes` to begin with (an upper estimate of a large report's size;
/// see `json_format::to_string_with_capacity`).
pub(crate) fn to_json_sized<T: serde::Serialize>(v: &T, bytes: usize) -> String {
    let mut s =
        ratbez_core::document::json_format::to_string_with_capacity(v, bytes).expect("reports always serialise");
    s.push('\n');
    s
}

/// Most values one of `--at`, `--at-uv`, `--at-bary` takes.
pub const MAX_PARAMETERS: usize = 10_000;

/// A piece of the user's input as it may be echoed: escaped, at most 40 characters.
pub(crate) fn echo(s: &str) -> String {
    let e: String = s.trim().escape_debug().collect();
    if e.chars().count() > 40 {
        format!("{}…", e.chars().take(40).collect::<String>())
    } else {
        e
    }
}

fn check_count(text: &str, flag: &str) -> Result<(), Failure> {
    let count = text.split(',').count();
    if count > MAX_PARAMETERS {
        return Err(Failure::Error(format!("{flag}: {count} values; at most {MAX_PARAMETERS} are accepted")));
    }
    Ok(())
}

/// Parse a comma-separated list of `:`-separated tuples of `k` finite numbers.
pub(crate) fn parse_tuples(text: &str, k: usize, flag: &str) -> Result<Vec<Vec<f64>>, Failure> {
    check_count(text, flag)?;
    text.split(',')
        .map(|item| {
            let v = parse_list(&item.replace(':', ","), flag)?;
            if v.len() != k {
                return Err(Failure::Error(format!("{flag}: '{}' needs {k} numbers separated by ':'", echo(item))));
            }
            Ok(v)
        })
        .collect()
}

/// Parse a comma-separated list of finite numbers; `flag` names the option in errors.
pub(crate) fn parse_list(text: &str, flag: &str) -> Result<Vec<f64>, Failure> {
    check_count(text, flag)?;
    text.split(',')
        .map(|s| {
            let s = s.trim();
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| Failure::Error(format!("{flag}: '{}' is not a finite number", echo(s))))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The capacity a report is written into changes nothing of what is written.
    #[test]
    fn a_sized_report_is_the_report() {
        let v = serde_json::json!({"segments": [{"weights": [1.0, 0.5, 1.0], "termination": "Solver converged"}]});
        let plain = to_json(&v);
        assert!(plain.ends_with("]\n}\n"), "{plain}");
        for bytes in [0, 3, 1 << 20] {
            assert_eq!(to_json_sized(&v, bytes), plain);
        }
    }
}
