//! The viewer's browser half: eframe's web runner, the file picker, and the
//! state the browser test reads.
//!
//! Everything else (panel, renderer, loader) is the desktop's code. What the
//! browser can't do is named in the panel: it has no blocking GPU read-back,
//! so the heat-map and the NaN overlay stay desktop-only.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsCast as _;
use wasm_bindgen::prelude::*;

use super::PhongApp;
use crate::scene::Scene;

/// The id of the canvas in `index.html`.
const CANVAS_ID: &str = "phong_lab_canvas";

/// Why the browser gave no bytes for a file: its own message.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct ReadFailed(pub String);

/// Files the picker has read, waiting for the next frame: (name, bytes or error).
pub type Picked = Rc<RefCell<Vec<(String, Result<Vec<u8>, ReadFailed>)>>>;

/// Starts the viewer on the page's canvas.
pub fn start() {
    // Warnings and errors go to the browser console, which the test reads.
    let _ = eframe::WebLogger::init(log::LevelFilter::Warn);
    let mut options = eframe::WebOptions {
        // Dithering would add noise; the canvas shows exactly what `render` writes.
        dithering: false,
        ..Default::default()
    };
    super::configure_wgpu(&mut options.wgpu_options.wgpu_setup);
    wasm_bindgen_futures::spawn_local(async move {
        let Some(document) = web_sys::window().and_then(|w| w.document()) else {
            return;
        };
        let Some(canvas) = document
            .get_element_by_id(CANVAS_ID)
            .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
        else {
            log::error!("index.html has no <canvas id=\"{CANVAS_ID}\">");
            return;
        };
        let result = eframe::WebRunner::new()
            .start(
                canvas,
                options,
                Box::new(|cc| {
                    // `?bench=...`: the bench mode runs beside the viewer.
                    super::bench_page::start(cc);
                    Ok(Box::new(PhongApp::new(cc, Scene::seed())?))
                }),
            )
            .await;
        let status = document.get_element_by_id("status");
        match result {
            Ok(()) => {
                if let Some(s) = status {
                    s.remove();
                }
            }
            Err(e) => {
                let message = format!("phong-lab could not start: {e:?}");
                log::error!("{message}");
                if let Some(s) = status {
                    s.set_text_content(Some(&message));
                }
            }
        }
    });
}

/// Opens the browser's file dialog; the chosen files arrive in `picked`,
/// and a repaint is requested so an idle viewer loads them at once.
pub fn open_file_dialog(picked: &Picked, ctx: &egui::Context) {
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let Ok(input) = document
        .create_element("input")
        .map(|e| e.unchecked_into::<web_sys::HtmlInputElement>())
    else {
        return;
    };
    input.set_type("file");
    input.set_accept(".glb,.gltf");
    let picked = picked.clone();
    let ctx = ctx.clone();
    let target = input.clone();
    let on_change = Closure::<dyn FnMut()>::new(move || {
        let Some(files) = target.files() else { return };
        for i in 0..files.length() {
            let Some(file) = files.get(i) else { continue };
            let picked = picked.clone();
            let ctx = ctx.clone();
            wasm_bindgen_futures::spawn_local(async move {
                let name = file.name();
                // Refused before it is copied into the page's linear memory.
                let limit = crate::scene::gltf_import::MAX_FILE_BYTES_WEB;
                if file.size() > limit as f64 {
                    let e = format!(
                        "{name}: {} bytes is more than the {limit} a page can load",
                        file.size()
                    );
                    picked.borrow_mut().push((name, Err(ReadFailed(e))));
                    ctx.request_repaint();
                    return;
                }
                let bytes = wasm_bindgen_futures::JsFuture::from(file.array_buffer())
                    .await
                    .map(|buffer| js_sys::Uint8Array::new(&buffer).to_vec())
                    .map_err(|e| {
                        ReadFailed(format!(
                            "{name}: the browser could not read the file: {e:?}"
                        ))
                    });
                picked.borrow_mut().push((name, bytes));
                ctx.request_repaint();
            });
        }
    });
    input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
    // The input lives as long as the page: one small closure per dialog.
    on_change.forget();
    input.click();
}

/// What the browser test reads each frame from `window.phongLab`: the
/// backend, the viewport's rectangle in CSS pixels, the frame count, the
/// time of the first drawn frame since navigation start, and the rectangles
/// of the widgets it clicks and drags.
pub fn publish(app: &PhongApp, ctx: &egui::Context, viewport: Option<egui::Rect>) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let hook = js_sys::Object::new();
    let set = |k: &str, v: JsValue| {
        let _ = js_sys::Reflect::set(&hook, &k.into(), &v);
    };
    let rect = |r: egui::Rect| {
        let a = js_sys::Array::new();
        for v in [r.min.x, r.min.y, r.width(), r.height()] {
            a.push(&JsValue::from_f64(f64::from(v)));
        }
        JsValue::from(a)
    };
    set("backend", app.readout.adapter.clone().into());
    set("frames", JsValue::from_f64(app.web.frames as f64));
    if let Some(t) = app.web.first_frame_ms {
        set("firstFrameMs", JsValue::from_f64(t));
    }
    set(
        "pixelsPerPoint",
        JsValue::from_f64(f64::from(ctx.pixels_per_point())),
    );
    set("shading", app.scene.shading.name().into());
    set("ks", JsValue::from_f64(f64::from(app.scene.material.ks.x)));
    set(
        "triangles",
        JsValue::from_f64(app.scene.mesh().triangle_count() as f64),
    );
    set(
        "error",
        app.readout
            .error
            .clone()
            .map_or(JsValue::NULL, JsValue::from),
    );
    if let Some(v) = viewport {
        set("viewport", rect(v));
    }
    let widgets = js_sys::Object::new();
    for name in super::panel::TRACKED_WIDGETS {
        if let Some(r) = super::panel::widget_rect(ctx, name) {
            let _ = js_sys::Reflect::set(&widgets, &(*name).into(), &rect(r));
        }
    }
    set("widgets", widgets.into());
    let _ = js_sys::Reflect::set(&window, &"phongLab".into(), &hook);
}

/// Milliseconds since navigation start.
pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}
