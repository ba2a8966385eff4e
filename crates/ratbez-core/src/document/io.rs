//! Reading documents and writing files atomically.

use std::io::Write;
use std::path::Path;

use super::Document;
use crate::error::{CoreError, Result};

/// Read and validate a document file.
pub fn read_document(path: &Path) -> Result<Document> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CoreError::Io { path: path.display().to_string(), reason: e.to_string() })?;
    Document::from_json(&text).map_err(|e| match e {
        CoreError::Parse(m) => CoreError::Parse(format!("{}: {m}", path.display())),
        other => other,
    })
}

/// Write `contents` to `path` atomically: a temporary file in the same directory, flushed to disk, then
/// renamed over the target, so a crash leaves either the old file or the new one, never a torn one.
pub fn save_atomic(path: &Path, contents: &str) -> Result<()> {
    save_atomic_bytes(path, contents.as_bytes())
}

/// [`save_atomic`] for bytes (images, exports).
pub fn save_atomic_bytes(path: &Path, contents: &[u8]) -> Result<()> {
    let io_err = |e: std::io::Error| CoreError::Io { path: path.display().to_string(), reason: e.to_string() };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| CoreError::Io { path: path.display().to_string(), reason: "not a file name".into() })?;
    let tmp = dir.join(format!(".{}.{}.tmp", name.to_string_lossy(), std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(contents)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io_err)
}
