//! The editor as a web page (wasm32): started on the page's `<canvas id="ratbez">`, on the document named
//! by `?doc=URL` (fetched; relative to the page) or the default one. Everything else is the desktop code;
//! files go through `session::storage` (the picker, drops and downloads).
//!
//! For tests, `?probe=1` publishes [`crate::app::probe::state`] as the JSON string `window.ratbezState`
//! after each frame that changed it, with `firstFrameMs` (the end of the first frame, by
//! `performance.now()`, from the start of navigation) and `refairMs` (the wall time of every re-fair so
//! far); `window.ratbezBench(events)` times the drag-event workload the native bench times
//! ([`crate::app::workloads::DragEvent`]) and returns milliseconds per event.

use std::cell::RefCell;

use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;

use crate::app::{probe, workloads, EditorApp};
use crate::session::{storage, Recent, ShellAction, Status};

/// What the page publishes for tests (only with `?probe=1`).
#[derive(Default)]
struct Probe {
    on: bool,
    first_frame_ms: Option<f64>,
    refairs_seen: u64,
    refair_ms: Vec<f64>,
    last: String,
}

thread_local! {
    static PROBE: RefCell<Probe> = RefCell::new(Probe::default());
    static FRAMES: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
    /// Dropped files read so far: (name, bytes) or why one could not be read.
    static DROPPED: RefCell<Vec<storage::GivenFile>> = const { RefCell::new(Vec::new()) };
}

/// Start the editor on the page (the entry point of the wasm binary); a failure is shown on the page.
pub async fn start() {
    if let Err(e) = run().await {
        let text = e.as_string().unwrap_or_else(|| format!("{e:?}"));
        show_message(&format!("ratbez could not start: {text}"));
    }
}

async fn run() -> Result<(), JsValue> {
    let window = web_sys::window().ok_or("no window")?;
    let document = window.document().ok_or("no document")?;
    let canvas: web_sys::HtmlCanvasElement =
        document.get_element_by_id("ratbez").ok_or("the page has no <canvas id=\"ratbez\">")?.dyn_into()?;
    let params = web_sys::UrlSearchParams::new_with_str(&window.location().search()?)?;
    if params.get("probe").is_some_and(|v| v != "0") {
        PROBE.with(|p| p.borrow_mut().on = true);
        install_bench(&window)?;
    }
    // The document of `?doc=`, fetched before the first frame (the page opens on it).
    let mut failed = None;
    let path = match params.get("doc") {
        Some(url) => match fetch(&window, &url).await {
            Ok(bytes) => Some(storage::provide(&url, Ok(bytes))),
            Err(e) => {
                failed = Some(format!("?doc={url}: {} — showing the default document", describe(&e)));
                None
            }
        },
        None => None,
    };
    let mut app = EditorApp::new(path, Recent::default());
    if let Some(why) = failed {
        app.session.status = Status::error(why);
    }
    let runner = eframe::WebRunner::new();
    runner
        .start(
            canvas,
            eframe::WebOptions::default(),
            Box::new(move |cc| {
                cc.egui_ctx.set_fonts(fonts());
                Ok(Box::new(app))
            }),
        )
        .await?;
    if let Some(loading) = document.get_element_by_id("loading") {
        loading.remove();
    }
    Ok(())
}

/// The bytes at `url` (an HTTP error is an error, not a document).
async fn fetch(window: &web_sys::Window, url: &str) -> Result<Vec<u8>, JsValue> {
    let response: web_sys::Response = JsFuture::from(window.fetch_with_str(url)).await?.dyn_into()?;
    if !response.ok() {
        return Err(format!("HTTP {} {}", response.status(), response.status_text()).into());
    }
    let buffer = JsFuture::from(response.array_buffer()?).await?;
    Ok(js_sys::Uint8Array::new(&buffer).to_vec())
}

fn describe(e: &JsValue) -> String {
    e.as_string().unwrap_or_else(|| js_sys::JSON::stringify(e).ok().and_then(|s| s.as_string()).unwrap_or_default())
}

/// Put `text` where the page shows its loading message (or in the body).
fn show_message(text: &str) {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else { return };
    let target = document.get_element_by_id("loading").or_else(|| document.body().map(Into::into));
    if let Some(t) = target {
        t.set_text_content(Some(text));
    }
}

/// Fair (and throw away) the first two segments of every faired curve of the document once, after the
/// first frame: the browser compiles a wasm function when it is first called, which would otherwise make the
/// first drag's re-fair stall for a visible moment.
fn warm_up(app: &EditorApp) {
    let mut doc = app.session.doc.document().clone();
    doc.surfaces.clear();
    for c in &mut doc.curves {
        c.segments.truncate(2);
        c.closed = false;
    }
    let mut ed = crate::session::EditorDocument::new(doc);
    for c in 0..ed.document().curves.len() {
        let _ = crate::curve::refair::refair_all(&mut ed, c);
    }
}

/// egui's default fonts less its monospace one (Hack): Ubuntu Light for both families, then egui's icons.
/// The editor writes no monospace text; what egui itself writes so is drawn in Ubuntu Light.
fn fonts() -> egui::FontDefinitions {
    use std::sync::Arc;
    let mut f = egui::FontDefinitions::empty();
    let icons = egui::FontData::from_static(epaint_default_fonts::EGUI_ICONS)
        .tweak(egui::FontTweak { scale: 0.90, ..Default::default() });
    f.font_data
        .insert("Ubuntu-Light".into(), Arc::new(egui::FontData::from_static(epaint_default_fonts::UBUNTU_LIGHT)));
    f.font_data.insert("egui-icons".into(), Arc::new(icons));
    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
        f.families.insert(family, vec!["Ubuntu-Light".into(), "egui-icons".into()]);
    }
    f
}

/// `window.ratbezBench(events)`: milliseconds per drag event of the native bench's workload.
fn install_bench(window: &web_sys::Window) -> Result<(), JsValue> {
    let bench = Closure::<dyn Fn(u32) -> f64>::new(workloads::drag_event_ms);
    js_sys::Reflect::set(window, &"ratbezBench".into(), &bench.into_js_value())?;
    Ok(())
}

/// Before each frame: read the files dropped on the page (asynchronously) and open the first one read.
pub fn before_frame(app: &mut EditorApp, ui: &egui::Ui) {
    for f in ui.input(|i| i.raw.dropped_files.clone()) {
        let ctx = ui.ctx().clone();
        wasm_bindgen_futures::spawn_local(async move {
            let name = f.path().to_string_lossy().into_owned();
            let read = f.bytes_async().await;
            DROPPED.with(|d| d.borrow_mut().push((name, read)));
            ctx.request_repaint();
        });
    }
    let arrived = DROPPED.with(|d| std::mem::take(&mut *d.borrow_mut()));
    // A file the browser could not read opens like any other and is refused with the reason.
    for (name, bytes) in arrived {
        app.push(ShellAction::Open(storage::provide(&name, bytes)));
    }
}

/// After each frame: warm the solver up after the first one; publish the state for tests when `?probe=1`
/// asked for it.
pub fn after_frame(app: &EditorApp) {
    if FRAMES.with(|f| f.replace(f.get() + 1)) == 1 {
        warm_up(app);
    }
    PROBE.with(|p| {
        let mut p = p.borrow_mut();
        if !p.on {
            return;
        }
        let now = web_sys::window().and_then(|w| w.performance()).map(|t| t.now());
        if p.first_frame_ms.is_none() {
            p.first_frame_ms = now;
        }
        let count = app.curves.last_refair.count;
        if count != p.refairs_seen {
            p.refairs_seen = count;
            let ms = app.curves.last_refair.time.as_secs_f64() * 1e3;
            p.refair_ms.push(ms);
        }
        let mut state = probe::state(app);
        state["firstFrameMs"] = p.first_frame_ms.into();
        state["refairMs"] = p.refair_ms.clone().into();
        let text = state.to_string();
        if text != p.last {
            if let Some(w) = web_sys::window() {
                let _ = js_sys::Reflect::set(&w, &"ratbezState".into(), &text.as_str().into());
            }
            p.last = text;
        }
    });
}
