//! The ratbez editor window: `ratbez-editor [FILE.json]` opens the file, or the default document (the thesis'
//! degree-4 example and a composite curve). Everything but the window lives in the `ratbez_editor` library.
//! Built for wasm32 it is the web page's entry point instead (`web/build.sh`).

/// mimalloc, not glibc's allocator: each frame egui's tessellator copies the canvas's mesh into a fresh
/// buffer and frees it, and glibc serves that from fresh pages whose faults cost a large part of a frame;
/// mimalloc keeps the freed pages (docs/performance.md, "editor frame").
#[cfg(not(target_arch = "wasm32"))]
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    use ratbez_editor::session::Recent;
    use ratbez_editor::EditorApp;

    let path = std::env::args_os().nth(1).map(std::path::PathBuf::from);
    let options = eframe::NativeOptions {
        viewport: eframe::egui::ViewportBuilder::default().with_inner_size([1280.0, 800.0]).with_drag_and_drop(true),
        ..Default::default()
    };
    let recent = Recent::load(Recent::default_store());
    eframe::run_native("ratbez", options, Box::new(move |_cc| Ok(Box::new(EditorApp::new(path, recent)))))
}

#[cfg(target_arch = "wasm32")]
fn main() {
    wasm_bindgen_futures::spawn_local(ratbez_editor::web::start());
}
