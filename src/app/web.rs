//! The viewer's browser half: eframe's web runner, the file picker, and the
//! state the browser test reads.
//!
//! Everything else (panel, renderer, loader) is the desktop's code. What the
//! browser can't do is named in the panel: it has no blocking GPU read-back,
//! so the heat-map and the NaN overlay read back asynchronously (`layers.rs`).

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
                    let mut app = PhongApp::new(cc, Scene::seed())?.recovering_from_lost_devices();
                    if let Some(fragment) = page_fragment() {
                        app.open_link(&fragment);
                    }
                    Ok(Box::new(app))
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
pub fn open_file_dialog(picked: &Picked, ctx: &egui::Context, accept: &str) {
    if let Some(input) = file_input(picked, ctx, accept) {
        input.click();
    }
}

/// A new `<input type=file>` taking `accept`, whose picked files go to
/// `picked` (the input and its closure live as long as the page).
fn file_input(
    picked: &Picked,
    ctx: &egui::Context,
    accept: &str,
) -> Option<web_sys::HtmlInputElement> {
    let document = web_sys::window().and_then(|w| w.document())?;
    let input = document
        .create_element("input")
        .ok()?
        .unchecked_into::<web_sys::HtmlInputElement>();
    input.set_type("file");
    input.set_accept(accept);
    let on_change = read_on_change(&input, picked, ctx);
    input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
    on_change.forget();
    Some(input)
}

/// The closure that reads the files `input` was given into `picked` and
/// wakes the UI; the input is emptied after, so picking the same file
/// again is a change too.
fn read_on_change(
    input: &web_sys::HtmlInputElement,
    picked: &Picked,
    ctx: &egui::Context,
) -> Closure<dyn FnMut()> {
    let picked = picked.clone();
    let ctx = ctx.clone();
    let target = input.clone();
    Closure::<dyn FnMut()>::new(move || {
        let Some(files) = target.files() else { return };
        for i in 0..files.length() {
            let Some(file) = files.get(i) else { continue };
            let picked = picked.clone();
            let ctx = ctx.clone();
            wasm_bindgen_futures::spawn_local(async move {
                let name = file.name();
                // Refused before it is copied into the page's linear memory.
                let limit = crate::import::MAX_FILE_BYTES_WEB;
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
        // The files are held above; emptied, the same file picked again is a change.
        target.set_value("");
    })
}

/// The page's own file input, laid transparently over the panel's "Open
/// file…" button, so that the user's click lands on the input itself.
///
/// Why: the button used to call `click()` on a detached input from inside
/// eframe's frame callback (a `requestAnimationFrame` after the pointer
/// event), not inside the user's click, and a file chooser needs the
/// click's transient user activation. A click on a real input in the page
/// opens its chooser by the browser's own rules, whatever the frame timing.
///
/// The "second pick needs a second click" that the browser test saw had
/// another cause, in the test harness (docs/web.md, "Open file… and the
/// second pick").
#[derive(Default)]
pub struct FileInput {
    input: Option<web_sys::HtmlInputElement>,
    placed: Option<egui::Rect>,
}

/// Puts the page's file input over `rect` (the button, in CSS pixels of the
/// canvas), creating it the first time; hides it while the button isn't drawn.
pub fn place_file_input(
    slot: &mut FileInput,
    picked: &Picked,
    ctx: &egui::Context,
    rect: Option<egui::Rect>,
) {
    if slot.placed == rect && slot.input.is_some() {
        return;
    }
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    if slot.input.is_none() {
        let Some(input) = file_input(picked, ctx, ".glb,.gltf,.json") else {
            return;
        };
        input.set_title("Open a .glb or .gltf file (or a .json preset)");
        if let Some(body) = document.body() {
            let _ = body.append_child(&input);
        }
        slot.input = Some(input);
    }
    let Some(input) = &slot.input else { return };
    let (left, top) = document
        .get_element_by_id(CANVAS_ID)
        .map(|c| {
            let r = c.get_bounding_client_rect();
            (r.left(), r.top())
        })
        .unwrap_or((0.0, 0.0));
    let style = match rect {
        Some(r) => format!(
            "position:fixed;left:{}px;top:{}px;width:{}px;height:{}px;opacity:0;cursor:pointer;margin:0;padding:0;z-index:10",
            left + f64::from(r.min.x),
            top + f64::from(r.min.y),
            r.width(),
            r.height()
        ),
        None => "display:none".into(),
    };
    let _ = input.set_attribute("style", &style);
    slot.placed = rect;
}

/// What the browser test reads each frame from `window.phongLab`: the
/// backend, the viewport's rectangle in CSS pixels, the frame count, the
/// time of the first drawn frame since navigation start, the grid's pane
/// times once measured, and the rectangles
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
    set("specular", app.scene.material.specular.name().into());
    set("split", JsValue::from_bool(app.view.split));
    set(
        "shortcutsShown",
        JsValue::from_bool(app.view.shortcuts_shown),
    );
    let camera = js_sys::Array::new();
    let c = &app.scene.camera;
    for v in c.eye.to_array().into_iter().chain(c.target.to_array()) {
        camera.push(&JsValue::from_f64(f64::from(v)));
    }
    set("camera", camera.into());
    set("key", app.readout.key.clone().into());
    set("link", app.readout.link.clone().into());
    if let Some((mean, max)) = app.readout.heat {
        let a = js_sys::Array::new();
        a.push(&JsValue::from_f64(mean));
        a.push(&JsValue::from_f64(max));
        set("heat", a.into());
    }
    let (heat_pending, nan_pending) = app.layers.pending();
    set("nanOn", JsValue::from_bool(app.view.nan_overlay));
    set("heatPending", JsValue::from_bool(heat_pending));
    set("nanPending", JsValue::from_bool(nan_pending));
    if let Some(n) = app.readout.nan_pixels {
        set("nanPixels", JsValue::from_f64(n as f64));
    }
    set(
        "message",
        app.readout
            .auto_message
            .clone()
            .map_or(JsValue::NULL, JsValue::from),
    );
    set(
        "linkNote",
        app.readout
            .link_note
            .clone()
            .map_or(JsValue::NULL, JsValue::from),
    );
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
    set(
        "modelError",
        app.readout
            .model_error
            .clone()
            .map_or(JsValue::NULL, JsValue::from),
    );
    if let Some(v) = viewport {
        set("viewport", rect(v));
    }
    // "Measure this grid": each pane's time (ms), or why not.
    match app.pane_times() {
        Some(Ok(times)) => {
            let a = js_sys::Array::new();
            for t in times {
                a.push(&JsValue::from_f64(t.ms));
            }
            set("paneTimes", a.into());
        }
        Some(Err(e)) => set("paneTimesError", e.to_string().into()),
        None => set(
            "paneTimesRunning",
            JsValue::from_bool(app.grid_timing_running()),
        ),
    }
    // The probe's report, as `phong-lab probe --json` writes it.
    if let Some(p) = app.probe_report() {
        set("probe", serde_json::to_string(p).unwrap_or_default().into());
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

/// The page address's fragment, without `#`, if it has one.
fn page_fragment() -> Option<String> {
    let hash = web_sys::window()?.location().hash().ok()?;
    let fragment = hash.trim_start_matches('#');
    (!fragment.is_empty()).then(|| fragment.to_string())
}

/// The page's address (origin and path, no query) with `link` as its fragment.
pub fn page_address(link: &str) -> String {
    let base = web_sys::window()
        .map(|w| w.location())
        .and_then(|l| Some(format!("{}{}", l.origin().ok()?, l.pathname().ok()?)))
        .unwrap_or_default();
    format!("{base}#{link}")
}

/// The fragment last written to the address bar, and when.
#[derive(Default)]
pub struct Address {
    written: String,
    at_ms: f64,
}

/// Least time between two address updates: browsers limit how often
/// `history.replaceState` may be called (Safari: 100 calls in 30 s).
const ADDRESS_INTERVAL_MS: f64 = 350.0;

/// Keeps the address bar's fragment at `link` without a history entry per
/// change: `replaceState`, at most every [`ADDRESS_INTERVAL_MS`]; a change
/// within that wakes the UI once more to write it.
pub fn keep_address(address: &mut Address, link: &str, ctx: &egui::Context) {
    if address.written == link {
        return;
    }
    let now = super::bench_page::now_ms();
    let wait = address.at_ms + ADDRESS_INTERVAL_MS - now;
    if wait > 0.0 {
        ctx.request_repaint_after(std::time::Duration::from_millis(wait.ceil() as u64));
        return;
    }
    let Some(history) = web_sys::window().and_then(|w| w.history().ok()) else {
        return;
    };
    let url = format!("#{link}");
    if history
        .replace_state_with_url(&JsValue::NULL, "", Some(&url))
        .is_ok()
    {
        address.written = link.to_string();
        address.at_ms = now;
    }
}

/// Why the browser did not offer a download.
#[derive(Debug, thiserror::Error)]
pub enum DownloadError {
    /// The page has no document (a worker, or a closed window).
    #[error("no document")]
    NoDocument,
    /// A DOM call failed, with the browser's own value.
    #[error("the browser refused the download: {0}")]
    Refused(String),
}

/// Offers `bytes` as a download named `name`.
pub fn download(name: &str, mime: &str, bytes: &[u8]) -> Result<(), DownloadError> {
    let fail = |e: JsValue| DownloadError::Refused(format!("{e:?}"));
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or(DownloadError::NoDocument)?;
    let array = js_sys::Array::new();
    array.push(&js_sys::Uint8Array::from(bytes));
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob =
        web_sys::Blob::new_with_u8_array_sequence_and_options(&array, &options).map_err(fail)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob).map_err(fail)?;
    let anchor = document
        .create_element("a")
        .map_err(fail)?
        .unchecked_into::<web_sys::HtmlAnchorElement>();
    anchor.set_href(&url);
    anchor.set_download(name);
    anchor.click();
    let _ = web_sys::Url::revoke_object_url(&url);
    Ok(())
}
