//! What the editor shows, as data: the page publishes it as `window.ratbezState` after each frame so a
//! browser test can check what it did (weights after a drag, the mode, the status) without reading
//! pixels, and can find a control point on the screen to drag it with the mouse.

use serde_json::{json, Value};

use super::{EditorApp, Mode};
use crate::session::Level;

/// The state of `app` after its last frame: the document's control points and weights, where each curve
/// control point is on the screen (egui points, which are CSS pixels of the page at zoom 1), the last
/// re-fair, and what the 3-D view drew.
pub fn state(app: &EditorApp) -> Value {
    let doc = app.session.doc.document();
    let view = app.curves.view;
    let curves: Vec<Value> = doc
        .curves
        .iter()
        .map(|c| {
            let segments: Vec<Value> = c
                .segments
                .iter()
                .map(|s| {
                    let screen: Vec<[f64; 2]> = match view {
                        Some(v) => s.points.iter().map(|p| v.to_screen(padded(p))).collect(),
                        None => Vec::new(),
                    };
                    json!({ "points": s.points, "weights": s.weights, "screen": screen })
                })
                .collect();
            json!({
                "name": c.name,
                "closed": c.closed,
                "fairing": c.fairing,
                "segments": segments,
            })
        })
        .collect();
    let last = &app.curves.last_refair;
    let surfaces = &app.surfaces;
    let triangles: usize = surfaces.view.cache.all().map(|m| m.triangles.len()).sum();
    json!({
        "mode": match app.mode { Mode::Curves => "curves", Mode::Surfaces => "surfaces" },
        "title": app.session.title(),
        "dirty": app.session.doc.dirty,
        "status": {
            "text": app.session.status.text,
            "level": match app.session.status.level { Level::Info => "info", Level::Warning => "warning", Level::Error => "error" },
        },
        "curves": curves,
        "surfaces": doc.surfaces.len(),
        "lastRefair": {
            "count": last.count,
            "ms": last.time.as_secs_f64() * 1e3,
            "segments": last.segments.len(),
            "ok": last.segments.iter().all(|r| r.ok()),
        },
        "surfaceView": {
            "triangles": triangles,
            "gpu": surfaces.gpu.is_some() && !surfaces.view.cpu_surface,
            "drawn": surfaces.painted.scene().is_some(),
        },
    })
}

fn padded(p: &[f64]) -> [f64; 3] {
    [p.first().copied().unwrap_or(0.0), p.get(1).copied().unwrap_or(0.0), p.get(2).copied().unwrap_or(0.0)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::app::headless::Headless;
    use crate::session::Recent;

    #[test]
    fn the_state_names_every_point_where_the_view_draws_it() {
        let mut app = EditorApp::new(None, Recent::default());
        let frames = Headless::new(1280.0, 800.0);
        frames.frame(&mut app);
        let s = state(&app);
        assert_eq!(s["mode"], "curves");
        assert_eq!(s["curves"][0]["fairing"]["criterion"], "stiffness");
        let doc = app.session.doc.document();
        let view = app.curves.view.expect("the first frame fits the view");
        for (c, cd) in doc.curves.iter().enumerate() {
            for (k, sd) in cd.segments.iter().enumerate() {
                let seg = &s["curves"][c]["segments"][k];
                assert_eq!(seg["weights"].as_array().unwrap().len(), sd.weights.len());
                for (i, p) in sd.points.iter().enumerate() {
                    let at = [seg["screen"][i][0].as_f64().unwrap(), seg["screen"][i][1].as_f64().unwrap()];
                    let back = view.to_model(at, padded(p));
                    for d in 0..p.len() {
                        assert!((back[d] - p[d]).abs() < 1e-9, "curve {c} segment {k} point {i}");
                    }
                }
            }
        }
        // Every point is inside the canvas (left of the side panel, below the menu bar).
        for seg in s["curves"][0]["segments"].as_array().unwrap() {
            for p in seg["screen"].as_array().unwrap() {
                let (x, y) = (p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
                assert!((0.0..1280.0 - 300.0).contains(&x) && (20.0..800.0).contains(&y), "{x}, {y}");
            }
        }
    }
}
