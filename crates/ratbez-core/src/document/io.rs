//! Reading documents (with a size bound) and writing files atomically.
//!
//! Saving. The contents go to a temporary file created exclusively (`create_new`, so a planted file or
//! symlink at that name is never followed or reused) with a random suffix in the target's directory, with
//! the target's permissions (and owner, where the process may); it is flushed, renamed over the target
//! and the directory is synced, so a crash leaves either the old file or the new one. The temporary file
//! is removed on every error path. A target that is a symlink is written through: the file it points to is replaced (in its own
//! directory), the link stays. A target that exists but is not a regular file (a device, a FIFO, a
//! directory) and a read-only target are refused, not replaced.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use super::{Built, Document};
use crate::error::{CoreError, Result};
use crate::limits::MAX_DOCUMENT_BYTES;

fn io_error(path: &Path, reason: impl std::fmt::Display) -> CoreError {
    CoreError::Io { path: path.display().to_string(), reason: reason.to_string(), source: None }
}

/// An I/O error of the operating system, kept as the source.
fn os_error(path: &Path, e: std::io::Error) -> CoreError {
    CoreError::Io { path: path.display().to_string(), reason: e.to_string(), source: Some(std::sync::Arc::new(e)) }
}

fn too_large(subject: &str, limit: u64) -> String {
    format!("{subject} is larger than {limit} bytes, the largest document ratbez reads")
}

/// A reader that fails once more than `left` bytes have been asked of it.
struct Bounded<R> {
    inner: R,
    left: u64,
    limit: u64,
}

impl<R: Read> Read for Bounded<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        if n as u64 > self.left {
            return Err(std::io::Error::other(too_large("the document", self.limit)));
        }
        self.left -= n as u64;
        Ok(n)
    }
}

/// Read and validate a document file. Errors name the file; files (or streams) above
/// [`MAX_DOCUMENT_BYTES`] are refused before they are read, or as soon as the bound is passed.
pub fn read_document(path: &Path) -> Result<Document> {
    read_document_limited(path, MAX_DOCUMENT_BYTES)
}

/// [`read_document`] with another size bound (tests use a small one).
pub fn read_document_limited(path: &Path, limit: u64) -> Result<Document> {
    read_built(path, limit).map(|(doc, _)| doc)
}

/// [`read_document`] with the curves and surfaces its validation built.
pub fn read_document_built(path: &Path) -> Result<(Document, Built)> {
    read_built(path, MAX_DOCUMENT_BYTES)
}

fn read_built(path: &Path, limit: u64) -> Result<(Document, Built)> {
    let file = File::open(path).map_err(|e| os_error(path, e))?;
    let meta = file.metadata().map_err(|e| os_error(path, e))?;
    if meta.is_dir() {
        return Err(io_error(path, "is a directory, not a document"));
    }
    if meta.is_file() && meta.len() > limit {
        return Err(io_error(path, too_large(&format!("the file ({} bytes)", meta.len()), limit)));
    }
    let reader = BufReader::with_capacity(1 << 16, Bounded { inner: file, left: limit, limit });
    // A regular file's size is known: read into a buffer of that size rather than one grown by doubling.
    let size = if meta.is_file() { meta.len() as usize } else { 0 };
    Document::read_built(reader, size).map_err(|e| e.in_file(path))
}

impl Document {
    /// Parse and validate a document from a reader (read whole; a bounded reader stops it); see
    /// [`Document::from_json`].
    pub fn from_reader<R: Read>(reader: BufReader<R>) -> Result<Document> {
        Document::from_reader_built(reader).map(|(doc, _)| doc)
    }

    /// [`Document::from_reader`] with the curves and surfaces its validation built.
    pub fn from_reader_built<R: Read>(reader: BufReader<R>) -> Result<(Document, Built)> {
        Document::read_built(reader, 0)
    }

    /// [`Document::from_reader_built`] of a stream of about `size` bytes (0: not known).
    fn read_built<R: Read>(mut reader: BufReader<R>, size: usize) -> Result<(Document, Built)> {
        // What is not a JSON object is refused at its first byte (a device streaming zeros is not read to
        // the bound).
        let first = loop {
            let buf = reader.fill_buf().map_err(|e| CoreError::parse(e.to_string()))?;
            match buf.iter().position(|b| !b.is_ascii_whitespace()) {
                Some(k) => break Some(buf[k]),
                None if buf.is_empty() => break None,
                None => {
                    let n = buf.len();
                    reader.consume(n);
                }
            }
        };
        starts_an_object(first)?;
        // Then read whole (the bound stops it) and parsed from the bytes: serde_json reads a slice several
        // times faster than a stream.
        let mut bytes = Vec::with_capacity(size);
        reader.read_to_end(&mut bytes).map_err(|e| CoreError::parse(e.to_string()))?;
        Document::from_slice_built(&bytes)
    }

    /// Parse and validate a document from its bytes; see [`Document::from_json`].
    pub(super) fn from_slice(bytes: &[u8]) -> Result<Document> {
        Document::from_slice_built(bytes).map(|(doc, _)| doc)
    }

    /// [`Document::from_slice`] with the curves and surfaces its validation built.
    fn from_slice_built(bytes: &[u8]) -> Result<(Document, Built)> {
        starts_an_object(bytes.iter().copied().find(|b| !b.is_ascii_whitespace()))?;
        let parsed = super::parse_parallel::parse(bytes).map_or_else(|| serde_json::from_slice::<Document>(bytes), Ok);
        let doc = match parsed {
            Ok(doc) => doc,
            // The path of the field an error is in is found by parsing again, only when there is an error
            // (tracking it for every value and reading a stream together cost a third of the parse).
            Err(_) => {
                let mut de = serde_json::Deserializer::from_slice(bytes);
                let doc: Document = serde_path_to_error::deserialize(&mut de).map_err(parse_error)?;
                de.end().map_err(|e| CoreError::Parse {
                    reason: format!("after the document: {e}"),
                    source: Some(e.into()),
                })?;
                doc
            }
        };
        let built = doc.build()?;
        Ok((doc, built))
    }
}

/// Whether `first`, a document's first byte that is not white space, can start it.
fn starts_an_object(first: Option<u8>) -> Result<()> {
    match first {
        None => Err(CoreError::parse("the document is empty (EOF before any JSON)")),
        Some(b'{') => Ok(()),
        Some(c) => {
            let c = if c.is_ascii_graphic() { format!("'{}'", c as char) } else { format!("byte 0x{c:02x}") };
            Err(CoreError::parse(format!(
                "a document is a JSON object {{ \"ratbez\": 1, \"curves\": [...] }}, but it starts with {c}"
            )))
        }
    }
}

/// A serde error with the path of the field it happened in (`curves[0].segments[1].interval: …`).
pub(super) fn parse_error(e: serde_path_to_error::Error<serde_json::Error>) -> CoreError {
    let path = e.path().to_string();
    let inner = e.into_inner();
    let reason = if path == "." || path.is_empty() { inner.to_string() } else { format!("{path}: {inner}") };
    CoreError::Parse { reason, source: Some(std::sync::Arc::new(inner)) }
}

/// Write `contents` to `path` atomically (see the module documentation).
pub fn save_atomic(path: &Path, contents: &str) -> Result<()> {
    save_atomic_bytes(path, contents.as_bytes())
}

/// [`save_atomic`] for bytes (images, exports).
pub fn save_atomic_bytes(path: &Path, contents: &[u8]) -> Result<()> {
    save_atomic_with(path, |w| w.write_all(contents))
}

/// [`save_atomic`] of what `write` writes (through a buffer), without the whole text in memory first:
/// `ratbez fair -o` writes large documents this way instead of building them as one string, whose growth by
/// doubling would touch several times the document's size of fresh memory. An error of `write` leaves the
/// target as it was.
pub fn save_atomic_with(path: &Path, write: impl FnOnce(&mut BufWriter<&File>) -> std::io::Result<()>) -> Result<()> {
    let target = resolve_target(path)?;
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = target.file_name().ok_or_else(|| io_error(path, "not a file name"))?.to_string_lossy().into_owned();
    let existing = std::fs::metadata(&target).ok();
    if let Some(m) = &existing {
        if !m.is_file() {
            return Err(io_error(&target, "exists and is not a regular file; refusing to replace it"));
        }
        if m.permissions().readonly() {
            return Err(io_error(&target, "is read-only; refusing to replace it"));
        }
    }
    let (tmp, file) = create_temporary(&dir, &name)?;
    let result = (|| -> std::io::Result<()> {
        if let Some(m) = &existing {
            file.set_permissions(m.permissions())?;
            keep_owner(&tmp, m);
        }
        // A concrete writer, not `dyn Write`: serde_json writes token by token, and through a virtual call
        // each the document took twice as long to write as the report of the same size.
        let mut buffered = BufWriter::with_capacity(1 << 18, &file);
        write(&mut buffered)?;
        buffered.flush()?;
        drop(buffered);
        file.sync_all()?;
        // Closed before the rename (on wasm32 a `File` is a stub with nothing to close).
        #[cfg_attr(target_arch = "wasm32", allow(clippy::drop_non_drop))]
        drop(file);
        std::fs::rename(&tmp, &target)?;
        sync_dir(&dir)
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(os_error(&target, e));
    }
    Ok(())
}

/// Give the new file the old one's owner and group where this process may (as root, or its own group);
/// where it may not, the new file is the saver's, as any editor's save is.
fn keep_owner(tmp: &Path, old: &std::fs::Metadata) {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let _ = std::os::unix::fs::chown(tmp, Some(old.uid()), Some(old.gid()));
    }
    #[cfg(not(unix))]
    let _ = (tmp, old);
}

/// The file a save replaces: `path` itself, or what a symlink at `path` points to (written through).
fn resolve_target(path: &Path) -> Result<PathBuf> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => match std::fs::canonicalize(path) {
            Ok(t) => Ok(t),
            // A dangling link: resolve it one step and create its target.
            Err(_) => {
                let link = std::fs::read_link(path).map_err(|e| os_error(path, e))?;
                Ok(if link.is_absolute() { link } else { path.parent().unwrap_or(Path::new(".")).join(link) })
            }
        },
        _ => Ok(path.to_path_buf()),
    }
}

/// A new file `.NAME.RANDOM.tmp` in `dir`, created exclusively (never an existing file or link).
fn create_temporary(dir: &Path, name: &str) -> Result<(PathBuf, File)> {
    let mut last = None;
    for attempt in 0..16u64 {
        let tmp = dir.join(format!(".{name}.{:016x}.tmp", random_suffix(attempt)));
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => {
                let msg = format!("cannot create a temporary file {} for the save: {e}", tmp.display());
                return Err(io_error(&dir.join(name), msg));
            }
        }
    }
    Err(io_error(dir, last.map_or_else(|| "no temporary file".into(), |e| e.to_string())))
}

/// 64 random bits from the standard library's per-process random hasher keys.
fn random_suffix(attempt: u64) -> u64 {
    use std::hash::{BuildHasher, Hasher};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u64(attempt);
    h.write_u32(std::process::id());
    if let Ok(t) = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH) {
        h.write_u128(t.as_nanos());
    }
    h.finish()
}

/// Make the rename durable: fsync the directory that holds the entry (a no-op where directories cannot
/// be opened, as on Windows).
fn sync_dir(dir: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        File::open(dir)?.sync_all()?;
    }
    #[cfg(not(unix))]
    let _ = dir;
    Ok(())
}
