//! The native side of the page's drag-event comparison: `window.ratbezBench` times
//! [`ratbez_editor::app::workloads::drag_event_ms`] in the browser, this times it natively, with the same number
//! of runs, so that `web/test.sh` reports both figures from one run on one machine.
//!
//!     cargo run --release -p ratbez-editor --example drag_event_ms -- [EVENTS] [RUNS]
//!
//! prints `{"runs": [ms per event, …], "best": ms}` on stdout.

/// The editor binary's allocator, so the figure is the one a user's editor has.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<u32>());
    let (events, runs) = match (args.next().unwrap_or(Ok(400)), args.next().unwrap_or(Ok(20))) {
        (Ok(e), Ok(r)) if e > 0 && r > 0 => (e, r),
        _ => {
            eprintln!("usage: drag_event_ms [EVENTS > 0] [RUNS > 0]");
            std::process::exit(2);
        }
    };
    let times: Vec<f64> = (0..runs).map(|_| ratbez_editor::app::workloads::drag_event_ms(events)).collect();
    let best = times.iter().copied().fold(f64::INFINITY, f64::min);
    let list: Vec<String> = times.iter().map(|t| format!("{t:.6}")).collect();
    println!("{{\"runs\": [{}], \"best\": {best:.6}}}", list.join(", "));
}
