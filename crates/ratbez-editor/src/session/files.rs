//! The recent-files list, kept in a small JSON file (by default `$XDG_CONFIG_HOME/ratbez/recent.json`,
//! else `~/.config/ratbez/recent.json`), written atomically. A missing or unreadable list is an empty one:
//! it is a convenience, never a reason to refuse to start.

use std::path::{Path, PathBuf};

/// How many files the list keeps.
pub const RECENT: usize = 10;

/// The recent files, newest first, and where the list is stored (`None`: not stored).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recent {
    pub files: Vec<PathBuf>,
    pub store: Option<PathBuf>,
}

impl Recent {
    /// The default store for this user.
    pub fn default_store() -> Option<PathBuf> {
        let base = std::env::var_os("XDG_CONFIG_HOME")
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".config")))?;
        Some(base.join("ratbez").join("recent.json"))
    }

    /// Load the list from `store` (empty if it is missing or unreadable).
    pub fn load(store: Option<PathBuf>) -> Self {
        let files = store
            .as_ref()
            .and_then(|s| std::fs::read_to_string(s).ok())
            .and_then(|t| serde_json::from_str::<Vec<PathBuf>>(&t).ok())
            .unwrap_or_default();
        Recent { files, store }
    }

    /// Put `p` first and store the list (a failure to store is ignored: the list is a convenience).
    pub fn add(&mut self, p: &Path) {
        let p = super::storage::canonical(p);
        self.files.retain(|f| *f != p);
        self.files.insert(0, p);
        self.files.truncate(RECENT);
        if let Some(s) = &self.store {
            if let Some(dir) = s.parent() {
                let _ = std::fs::create_dir_all(dir);
            }
            if let Ok(text) = serde_json::to_string_pretty(&self.files) {
                let _ = ratbez_core::document::save_atomic(s, &text);
            }
        }
    }
}

/// The `.json` files in the folder of `path` (or `path` itself when it is a folder), sorted.
pub fn json_files_near(path: &str) -> Vec<PathBuf> {
    let p = Path::new(path);
    let dir = if p.is_dir() { p } else { p.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new(".")) };
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|e| e.eq_ignore_ascii_case("json")))
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}
