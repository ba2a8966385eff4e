//! Helpers shared by the workspace's integration tests (each test crate uses some of them).
#![allow(dead_code)]

pub mod fixtures;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Run the `ratbez` binary.
pub fn ratbez(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ratbez")).args(args).output().expect("runs")
}

/// Write `contents` to `name` in this test process's scratch folder `ratbez-{prefix}-{pid}`.
pub fn scratch_in(prefix: &str, name: &str, contents: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ratbez-{prefix}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, contents).unwrap();
    p
}

/// Every JSON document in `assets/`, sorted (the examples, and the fuzzing corpus).
pub fn assets() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    v.sort();
    assert!(v.len() >= 6);
    v
}

/// A curve's or surface's elements as `energy` and `fair` print them (and as a document holds them): its
/// `segments` or `patches`, or its one `bspline` entry.
pub fn elements(c: &serde_json::Value) -> Vec<serde_json::Value> {
    match c.get("bspline") {
        Some(b) => vec![b.clone()],
        None => c.get("segments").or_else(|| c.get("patches")).and_then(|v| v.as_array()).cloned().unwrap_or_default(),
    }
}
