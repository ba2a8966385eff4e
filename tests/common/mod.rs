//! Helpers shared by the workspace's integration tests.

use std::path::{Path, PathBuf};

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
