//! Where the session's files live. On the desktop: the file system (documents read with a size bound,
//! every write atomic). In the browser there is no file system: a file is what the page was given — picked
//! with the browser's file picker, dropped on the page or fetched by `?doc=` — kept here under its name
//! with [`provide`], and a write is a download of that name (kept too, so that reopening it works). The
//! session and the workspaces name files by path either way; only this module knows the difference.

use std::path::{Path, PathBuf};

use ratbez_core::document::Document;

/// A file the page was given: its name and its bytes, or why the browser could not read them.
pub type GivenFile = (String, Result<Vec<u8>, String>);

/// Read and validate the document file `p` (errors name the file).
pub fn read_document(p: &Path) -> Result<Document, String> {
    imp::read_document(p).map_err(|e| e.to_string())
}

/// The bytes of the file `p` (errors name the file).
pub fn read(p: &Path) -> Result<Vec<u8>, String> {
    imp::read(p)
}

/// Write `bytes` to `p`: atomically on the desktop, as a download in the browser.
pub fn write(p: &Path, bytes: &[u8]) -> Result<(), String> {
    imp::write(p, bytes)
}

/// The path the title and the recent files show for `p` (absolute on the desktop where it exists).
pub fn canonical(p: &Path) -> PathBuf {
    imp::canonical(p)
}

/// Keep a file the page was given (picked, dropped or fetched) under `name`, for [`read`]; the path to
/// open it by. A file the browser could not read is kept with the reason, which [`read`] then reports. On
/// the desktop files are on disk and nothing is kept: the name is returned as it is.
pub fn provide(name: &str, bytes: Result<Vec<u8>, String>) -> PathBuf {
    imp::provide(name, bytes)
}

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    use std::path::{Path, PathBuf};

    use ratbez_core::document::{save_atomic_bytes, Document};

    pub fn read_document(p: &Path) -> ratbez_core::Result<Document> {
        ratbez_core::document::read_document(p)
    }

    pub fn read(p: &Path) -> Result<Vec<u8>, String> {
        std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()))
    }

    pub fn write(p: &Path, bytes: &[u8]) -> Result<(), String> {
        save_atomic_bytes(p, bytes).map_err(|e| e.to_string())
    }

    pub fn canonical(p: &Path) -> PathBuf {
        std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
    }

    pub fn provide(name: &str, _bytes: Result<Vec<u8>, String>) -> PathBuf {
        PathBuf::from(name)
    }
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use std::cell::RefCell;
    use std::collections::HashMap;
    use std::io::BufReader;
    use std::path::{Path, PathBuf};

    use ratbez_core::document::Document;
    use ratbez_core::limits::MAX_DOCUMENT_BYTES;
    use ratbez_core::CoreError;

    thread_local! {
        /// The files the page was given or wrote, by name.
        static FILES: RefCell<HashMap<PathBuf, Result<Vec<u8>, String>>> = RefCell::new(HashMap::new());
    }

    fn io_error(p: &Path, reason: &str) -> CoreError {
        CoreError::Io { path: p.display().to_string(), reason: reason.into(), source: None }
    }

    pub fn read_document(p: &Path) -> ratbez_core::Result<Document> {
        let bytes = read(p).map_err(|e| io_error(p, &e))?;
        if bytes.len() as u64 > MAX_DOCUMENT_BYTES {
            return Err(io_error(p, "is larger than the largest document ratbez reads"));
        }
        Document::from_reader(BufReader::new(&bytes[..])).map_err(|e| e.in_file(p))
    }

    pub fn read(p: &Path) -> Result<Vec<u8>, String> {
        match FILES.with(|f| f.borrow().get(p).cloned()) {
            Some(Ok(bytes)) => Ok(bytes),
            Some(Err(why)) => Err(format!("{}: the browser could not read it: {why}", p.display())),
            None => Err(format!(
                "{}: not given to this page (open it with File > Open…, drop it on the page or name it in ?doc=)",
                p.display()
            )),
        }
    }

    pub fn write(p: &Path, bytes: &[u8]) -> Result<(), String> {
        let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "ratbez.json".into());
        download(&name, bytes).map_err(|e| format!("{}: the download failed: {e:?}", p.display()))?;
        FILES.with(|f| f.borrow_mut().insert(p.to_path_buf(), Ok(bytes.to_vec())));
        Ok(())
    }

    /// Hand `bytes` to the browser as a download named `name` (a link to a blob, clicked).
    fn download(name: &str, bytes: &[u8]) -> Result<(), wasm_bindgen::JsValue> {
        use wasm_bindgen::JsCast;
        let array = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
        let options = web_sys::BlobPropertyBag::new();
        options.set_type("application/octet-stream");
        let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&array, &options)?;
        let url = web_sys::Url::create_object_url_with_blob(&blob)?;
        let window = web_sys::window().ok_or("no window")?;
        let document = window.document().ok_or("no document")?;
        let a: web_sys::HtmlAnchorElement = document.create_element("a")?.dyn_into()?;
        a.set_href(&url);
        a.set_download(name);
        a.click();
        // The download reads the blob after this returns (in some browsers): the URL is freed later.
        let free = wasm_bindgen::closure::Closure::once_into_js(move || {
            let _ = web_sys::Url::revoke_object_url(&url);
        });
        window.set_timeout_with_callback_and_timeout_and_arguments_0(free.unchecked_ref(), 60_000)?;
        Ok(())
    }

    pub fn canonical(p: &Path) -> PathBuf {
        p.to_path_buf()
    }

    pub fn provide(name: &str, bytes: Result<Vec<u8>, String>) -> PathBuf {
        let p = PathBuf::from(name);
        FILES.with(|f| f.borrow_mut().insert(p.clone(), bytes));
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_written_file_reads_back_and_a_missing_one_names_itself() {
        let dir = std::env::temp_dir().join(format!("ratbez-storage-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("a.json");
        let doc = crate::session::default_document();
        write(&p, doc.to_json().as_bytes()).unwrap();
        assert_eq!(read_document(&p).unwrap(), doc);
        assert_eq!(read(&p).unwrap(), doc.to_json().into_bytes());
        let missing = dir.join("missing.json");
        assert!(read_document(&missing).unwrap_err().contains("missing.json"));
        assert!(read(&missing).unwrap_err().contains("missing.json"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
