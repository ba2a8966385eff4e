//! The browser's file picker, in place of the operating system's dialogs: Open… and Import… show it; the
//! file chosen is read (asynchronously) and kept under its name (`session::storage::provide`), then opened
//! like a file on disk. Saving and exporting ask for a name in the in-window dialog and download the file.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::closure::Closure;
use wasm_bindgen::JsCast;

use crate::app::Action;
use crate::session::interchange::CAD_EXTENSIONS;
use crate::session::{storage, Dialog, ShellAction};

/// What the picker gave: a file's name and bytes, or nothing (cancelled).
type Answer = Rc<RefCell<Option<Option<storage::GivenFile>>>>;

/// The browser's file picker.
pub struct NativeDialogs {
    ctx: egui::Context,
    waiting: Option<(Answer, Dialog)>,
}

impl NativeDialogs {
    /// The picker (every browser has one).
    pub fn available(ctx: &egui::Context) -> Option<Self> {
        Some(NativeDialogs { ctx: ctx.clone(), waiting: None })
    }

    /// Always: a new request replaces one the browser never answered (some do not report a cancel).
    pub fn usable(&self) -> bool {
        true
    }

    /// The picker opens files; a save or an export asks for the download's name in the window instead.
    pub fn shows(&self, d: &Dialog) -> bool {
        matches!(d, Dialog::Open { .. } | Dialog::Import { .. })
    }

    /// Show the picker for `d`.
    pub fn ask(&mut self, d: &Dialog) {
        let answer: Answer = Rc::new(RefCell::new(None));
        let cad = CAD_EXTENSIONS.iter().map(|e| format!(".{e}")).collect::<Vec<_>>().join(",");
        // Open… takes documents and CAD files alike (a CAD file is imported).
        let accept = if matches!(d, Dialog::Import { .. }) { cad } else { format!(".json,{cad}") };
        if pick(&accept, answer.clone(), self.ctx.clone()).is_ok() {
            self.waiting = Some((answer, d.clone()));
        }
    }

    /// The action the picker's answer asks for, once it answered.
    pub fn poll(&mut self) -> Option<Action> {
        let (answer, dialog) = self.waiting.as_ref()?;
        let got = answer.borrow_mut().take()?;
        let dialog = dialog.clone();
        self.waiting = None;
        let (name, bytes) = got?;
        let p = storage::provide(&name, bytes);
        Some(match dialog {
            Dialog::Import { .. } => ShellAction::Import(p).into(),
            _ => ShellAction::Open(p).into(),
        })
    }
}

/// An `<input type="file">`, clicked; its choice is read into `answer` and a repaint asked for.
fn pick(accept: &str, answer: Answer, ctx: egui::Context) -> Result<(), wasm_bindgen::JsValue> {
    let document = web_sys::window().and_then(|w| w.document()).ok_or("no document")?;
    let input: web_sys::HtmlInputElement = document.create_element("input")?.dyn_into()?;
    input.set_type("file");
    input.set_accept(accept);
    let (on_change, on_cancel) = (answer.clone(), answer);
    let (ctx_change, ctx_cancel) = (ctx.clone(), ctx);
    let chosen = input.clone();
    let change = Closure::once_into_js(move || {
        let Some(file) = chosen.files().and_then(|f| f.get(0)) else {
            *on_change.borrow_mut() = Some(None);
            return;
        };
        wasm_bindgen_futures::spawn_local(async move {
            let read = wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await;
            let bytes = read.map(|b| js_sys::Uint8Array::new(&b).to_vec()).map_err(|e| format!("{e:?}"));
            *on_change.borrow_mut() = Some(Some((file.name(), bytes)));
            ctx_change.request_repaint();
        });
    });
    input.add_event_listener_with_callback("change", change.unchecked_ref())?;
    let cancel = Closure::once_into_js(move || {
        *on_cancel.borrow_mut() = Some(None);
        ctx_cancel.request_repaint();
    });
    input.add_event_listener_with_callback("cancel", cancel.unchecked_ref())?;
    input.click();
    Ok(())
}
