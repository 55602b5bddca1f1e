//! The eframe viewer: the panel, the 3D viewport and the orbit controls.
//!
//! The viewport renders through the same `Renderer` as the command line into
//! an `Rgba8Unorm` texture that egui shows 1:1 (nearest filtering, no
//! dithering), so the viewer shows exactly the pixels `render` writes.

pub mod accuracy;
pub mod bench_page;
pub mod gizmo;
mod grid;
pub mod input;
mod layers;
pub mod measure;
mod models;
pub mod panel;
pub mod picture;
pub mod probe;
mod recover;
mod share;
#[cfg(target_arch = "wasm32")]
pub mod web;
mod your_model;

use std::sync::Arc;

use web_time::Instant;

use eframe::egui_wgpu;

use crate::import;
use crate::metric::CoverageImage;
use crate::render::renderer::{PassOptions, RenderTarget};
use crate::render::shader::Program;
use crate::render::target::DISPLAY_FORMAT;
use crate::render::timer::GpuTimer;
use crate::render::{OffscreenTarget, RenderError, Renderer, context};
use crate::scene::{Camera, OrbitCamera, Scene, Shading, assets, hard_cases};
use panel::{HeatmapMode, Readout, ViewOptions};

/// An offscreen target shown by egui.
struct Viewport {
    target: OffscreenTarget,
    id: egui::TextureId,
}

impl Viewport {
    /// Makes `slot` hold a `width`×`height` viewport, re-registering the texture on resize.
    fn ensure(
        slot: &mut Option<Viewport>,
        rs: &egui_wgpu::RenderState,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        if slot
            .as_ref()
            .is_some_and(|v| v.target.width == width && v.target.height == height)
        {
            return Ok(());
        }
        let target = OffscreenTarget::new(&rs.device, width, height, DISPLAY_FORMAT)?;
        let mut egui_renderer = rs.renderer.write();
        let id = match slot {
            Some(v) => {
                egui_renderer.update_egui_texture_from_wgpu_texture(
                    &rs.device,
                    &target.color_view,
                    wgpu::FilterMode::Nearest,
                    v.id,
                );
                v.id
            }
            None => egui_renderer.register_native_texture(
                &rs.device,
                &target.color_view,
                wgpu::FilterMode::Nearest,
            ),
        };
        *slot = Some(Viewport { target, id });
        Ok(())
    }
}

/// What a file load gives.
type LoadResult = Result<import::Imported, import::LoadError>;

/// A model the picker lists after the built-in procedural ones.
enum ModelSource {
    /// GLB bytes compiled in.
    Builtin(&'static [u8]),
    /// A file opened this session, as loaded (before smoothing).
    Loaded(Box<import::Imported>),
}

/// The viewer's state.
pub struct PhongApp {
    models: Vec<(String, ModelSource)>,
    /// Which entry of `models` is shown, if one is.
    current_model: Option<usize>,
    scene: Scene,
    view: ViewOptions,
    orbit: OrbitCamera,
    renderer: Renderer,
    main: Option<Viewport>,
    second: Option<Viewport>,
    raw: Option<OffscreenTarget>,
    heat: Option<egui::TextureHandle>,
    overlay: Option<egui::TextureHandle>,
    /// The analytic reference and the uniforms, size and model it was computed for.
    reference: Option<(Vec<u8>, CoverageImage)>,
    timer: Option<GpuTimer>,
    /// Recent GPU times of the viewport pass in ms, oldest first.
    gpu_history: std::collections::VecDeque<f64>,
    readout: Readout,
    /// Where a double-click puts the camera: the scene's own framing.
    home: Camera,
    /// The key whose neighbours were last handed to `Renderer::prebuild`.
    prebuilt_for: Option<crate::render::PipelineKey>,
    /// "Measure this scene": asked for this frame, and the last one started.
    measure_requested: bool,
    measurement: Option<measure::Measurement>,
    /// A link or preset that names the user's file, waiting for it.
    pending_link: Option<crate::scene::state::State>,
    /// "Save image": asked for this frame, and the picture being read back.
    picture_requested: Option<picture::Destination>,
    picture: Option<picture::PictureRead>,
    /// The heat-map's and overlay's reads under way.
    layers: layers::Layers,
    /// The last heat-map and NaN overlay, as painted (for the picture).
    heat_image: Option<egui::ColorImage>,
    overlay_image: Option<egui::ColorImage>,
    /// The save dialog's answer, from its thread.
    #[cfg(not(target_arch = "wasm32"))]
    picture_note: Option<std::sync::mpsc::Receiver<String>>,
    /// The device's loss, once it happens; whether to start again on a new
    /// device then (the real viewer does; tests don't), and whether it has.
    lost: context::LostFlag,
    recover: bool,
    recovering: bool,
    /// Where each file opened from disk came from, by content hash (a
    /// restart after a lost device reopens the one on screen).
    #[cfg(not(target_arch = "wasm32"))]
    file_paths: std::collections::HashMap<u64, std::path::PathBuf>,
    /// When the model editor's text last changed, until it is compiled.
    editor_edit_at: Option<Instant>,
    /// The pixel probe's request, the probe under way, and what it probed.
    probes: probe::ProbeState,
    /// The light whose gizmo is being dragged.
    dragging_light: Option<usize>,
    /// The grid's panes and their errors.
    grid: grid::GridState,
    /// Your model's file, watched (`view --model`), and its path (the
    /// lost-device restart opens it again).
    #[cfg(not(target_arch = "wasm32"))]
    model_watch: Option<your_model::ModelWatch>,
    #[cfg(not(target_arch = "wasm32"))]
    model_path: Option<std::path::PathBuf>,
    /// Paths the native file dialog picked, from its thread; the model
    /// editor's save dialog's likewise.
    #[cfg(not(target_arch = "wasm32"))]
    dialog: Option<std::sync::mpsc::Receiver<std::path::PathBuf>>,
    #[cfg(not(target_arch = "wasm32"))]
    model_save: Option<std::sync::mpsc::Receiver<std::path::PathBuf>>,
    /// Files loading on worker threads: (name, where the result comes).
    #[cfg(not(target_arch = "wasm32"))]
    loading: Vec<(
        String,
        std::path::PathBuf,
        std::sync::mpsc::Receiver<LoadResult>,
    )>,
    /// The browser's picked and dropped files, and what the test reads.
    #[cfg(target_arch = "wasm32")]
    web: WebState,
}

impl PhongApp {
    /// Starts a new viewer on a new device with the same scene when the
    /// device is lost (the real viewer's policy; without it the app only
    /// says so, which is what the tests need).
    pub fn recovering_from_lost_devices(mut self) -> Self {
        self.recover = true;
        self
    }

    /// What the lost device said, if it was lost.
    pub fn device_lost(&self) -> Option<String> {
        self.lost_reason()
    }

    /// The scene on screen.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The scene's link fragment, as of the last frame.
    pub fn link(&self) -> &str {
        &self.readout.link
    }

    /// The error the panel shows, if any.
    pub fn error(&self) -> Option<&str> {
        self.readout.error.as_deref()
    }

    /// What the last link or preset said.
    pub fn link_note(&self) -> Option<&str> {
        self.readout.link_note.as_deref()
    }
}

/// The browser's side of the app state.
#[cfg(target_arch = "wasm32")]
#[derive(Default)]
struct WebState {
    picked: web::Picked,
    file_input: web::FileInput,
    address: web::Address,
    frames: u64,
    first_frame_ms: Option<f64>,
}

impl PhongApp {
    /// Creates the app on eframe's wgpu device.
    pub fn new(cc: &eframe::CreationContext<'_>, scene: Scene) -> anyhow::Result<Self> {
        let rs = cc
            .wgpu_render_state
            .as_ref()
            .ok_or_else(|| anyhow::anyhow!("eframe started without its wgpu renderer"))?;
        context::install_error_handler(&rs.device);
        // One look everywhere: dark, whatever the system says (the desktop
        // came up dark and the headless browser light; a black viewport
        // reads best beside a dark panel).
        cc.egui_ctx.set_theme(egui::Theme::Dark);
        let models = assets::BUILTIN
            .iter()
            .map(|(name, bytes)| (name.to_string(), ModelSource::Builtin(bytes)))
            .collect::<Vec<_>>();
        Ok(PhongApp {
            readout: Readout {
                adapter: context::adapter_label(&rs.adapter.get_info()),
                models: models.iter().map(|(n, _)| n.clone()).collect(),
                your_model: scene.user.clone(),
                ..Default::default()
            },
            models,
            current_model: None,
            view: ViewOptions::default(),
            orbit: OrbitCamera {
                camera: scene.camera,
            },
            renderer: {
                let mut r = Renderer::new(&rs.device);
                // A variant built ahead wakes the UI once, so the frame that
                // needs it finds it (and the variant list updates).
                let ctx = cc.egui_ctx.clone();
                r.set_wake(Arc::new(move || ctx.request_repaint()));
                r
            },
            main: None,
            second: None,
            raw: None,
            heat: None,
            overlay: None,
            reference: None,
            timer: GpuTimer::new(&rs.device, &rs.queue, 1),
            gpu_history: Default::default(),
            home: scene.camera,
            prebuilt_for: None,
            measure_requested: false,
            measurement: None,
            pending_link: None,
            picture_requested: None,
            picture: None,
            layers: Default::default(),
            heat_image: None,
            overlay_image: None,
            #[cfg(not(target_arch = "wasm32"))]
            picture_note: None,
            lost: {
                let ctx = cc.egui_ctx.clone();
                context::watch_lost(&rs.device, move || ctx.request_repaint())
            },
            recover: false,
            recovering: false,
            #[cfg(not(target_arch = "wasm32"))]
            file_paths: Default::default(),
            scene,
            #[cfg(not(target_arch = "wasm32"))]
            dialog: None,
            #[cfg(not(target_arch = "wasm32"))]
            model_save: None,
            editor_edit_at: None,
            probes: probe::ProbeState::default(),
            dragging_light: None,
            grid: grid::GridState::default(),
            #[cfg(not(target_arch = "wasm32"))]
            model_watch: None,
            #[cfg(not(target_arch = "wasm32"))]
            model_path: None,
            #[cfg(not(target_arch = "wasm32"))]
            loading: Vec::new(),
            #[cfg(target_arch = "wasm32")]
            web: WebState::default(),
        })
    }

    /// Renders `scene` into `target`, timing the pass when `timed`.
    fn draw(
        &mut self,
        rs: &egui_wgpu::RenderState,
        scene: &Scene,
        which: Which,
        timed: bool,
    ) -> Result<(), RenderError> {
        let target = match which {
            Which::Main => &self.main,
            Which::Second => &self.second,
        };
        let Some(v) = target else { return Ok(()) };
        let mut encoder = rs
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("PhongApp::viewport"),
            });
        let writes = if timed {
            self.timer.as_ref().and_then(|t| t.writes(0))
        } else {
            None
        };
        let used_timer = writes.is_some();
        let options = PassOptions {
            timestamp_writes: writes,
            ..Default::default()
        };
        // On error the encoder is dropped unsubmitted: the texture keeps the last good frame.
        self.renderer.encode(
            &rs.device,
            &rs.queue,
            &mut encoder,
            scene,
            &RenderTarget::from(&v.target),
            options,
        )?;
        if used_timer && let Some(t) = &mut self.timer {
            t.resolve(&mut encoder, 1);
        }
        rs.queue.submit([encoder.finish()]);
        if used_timer && let Some(t) = &self.timer {
            t.start_read();
        }
        Ok(())
    }

    /// Everything the viewport shows this frame.
    fn draw_all(
        &mut self,
        ctx: &egui::Context,
        rs: &egui_wgpu::RenderState,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        Viewport::ensure(&mut self.main, rs, width, height)?;
        if self.view.grid > 0 {
            // The grid replaces the single and split views (and their layers).
            return self.draw_grid(ctx, rs, width, height);
        }
        if self.view.split {
            Viewport::ensure(&mut self.second, rs, width, height)?;
            let [left, right] = self.view.halves.map(|h| h.apply(&self.scene));
            self.draw(rs, &left, Which::Main, true)?;
            self.draw(rs, &right, Which::Second, false)?;
        } else {
            let scene = self.scene.clone();
            self.draw(rs, &scene, Which::Main, true)?;
        }
        if let Some(ms) = self.timer.as_ref().and_then(|t| t.collect(&rs.device)) {
            self.gpu_history.extend(ms);
            while self.gpu_history.len() > accuracy::HISTORY {
                self.gpu_history.pop_front();
            }
            self.readout.gpu_ms = self.gpu_history.iter().copied().collect();
        }

        self.heatmap(ctx, rs, width, height)?;
        self.nan_overlay(ctx, rs, width, height)?;
        Ok(())
    }

    /// "auto": the cheapest scheme (and tessellation) within the budget,
    /// from "Measure this scene" of this very scene.
    fn auto(&mut self) {
        let size = self.viewport_size();
        let Some(m) = self
            .measurement
            .as_ref()
            .filter(|m| !m.running() && m.error.is_none())
        else {
            self.readout.auto_message = Some("auto: measure this scene first".into());
            return;
        };
        if !m.holds_for(&self.scene, size) {
            self.readout.auto_message = Some(
                "auto: the measurement was of another model, material, light or size; measure again"
                    .into(),
            );
            return;
        }
        let Some((shading, segments)) = m.pick(self.view.budget) else {
            let budget = self.view.budget;
            self.readout.auto_message =
                Some(format!("auto: nothing measured meets {budget} levels"));
            return;
        };
        let model = self.scene.model();
        let changed = match model.segments() {
            Some(_) => self.scene.set_model(model.with_segments(segments)),
            None => Ok(()),
        };
        self.readout.auto_message = Some(match changed {
            Ok(()) => {
                self.scene.shading = shading;
                match model.segments() {
                    Some(_) => format!("auto: {} with {segments} segments", shading.name()),
                    None => format!("auto: {}", shading.name()),
                }
            }
            Err(e) => format!("auto: {e}"),
        });
    }

    /// The main viewport's size in pixels (640×480 before the first frame).
    fn viewport_size(&self) -> (u32, u32) {
        self.main
            .as_ref()
            .map_or((640, 480), |v| (v.target.width, v.target.height))
    }
}

/// `scene` under another scheme (the split view's halves, the heat-map's Phong image).
fn with_shading(scene: &Scene, shading: Shading) -> Scene {
    let mut s = scene.clone();
    s.shading = shading;
    s
}

#[derive(Clone, Copy)]
enum Which {
    Main,
    Second,
}

fn set_texture(
    ctx: &egui::Context,
    slot: &mut Option<egui::TextureHandle>,
    name: &str,
    img: egui::ColorImage,
) {
    match slot {
        Some(t) => t.set(img, egui::TextureOptions::NEAREST),
        None => *slot = Some(ctx.load_texture(name, img, egui::TextureOptions::NEAREST)),
    }
}

impl PhongApp {
    /// Acts on what the panel asked for beyond its own edits.
    fn handle_actions(&mut self, ctx: &egui::Context, actions: panel::PanelActions) {
        if let Some(e) = &actions.error {
            self.readout.error = Some(e.to_string());
        }
        if actions.reset {
            self.load_scene(Scene::seed());
            self.readout.hard_case = None;
        }
        if let Some(i) = actions.hard_case {
            self.open_hard_case(i);
        }
        if actions.auto {
            self.auto();
        }
        self.measure_requested |= actions.measure;
        self.poll_editor(ctx, actions.model_edited);
        if let Some(i) = actions.open_model {
            self.current_model = Some(i);
            self.open_model(i);
        }
        if actions.smooth_changed
            && let Some(i) = self.current_model
        {
            // Keep the camera: only the normals change.
            let camera = self.orbit.camera;
            self.open_model(i);
            self.orbit.camera = camera;
            self.scene.camera = camera;
        }
        #[cfg(not(target_arch = "wasm32"))]
        if actions.open_path {
            let path = std::path::PathBuf::from(self.view.open_path.trim());
            self.open_file(ctx, &path);
        }
        if actions.open_dialog {
            self.open_dialog(ctx);
        }
        self.share_actions(ctx, &actions);
        self.grid.timing_requested |= actions.measure_grid;
        if actions.measure_grid {
            // Started on the next frame, which nothing else may ask for.
            ctx.request_repaint();
        }
        self.model_file_actions(ctx, &actions);
    }

    fn open_hard_case(&mut self, i: usize) {
        let Some(c) = hard_cases::all().into_iter().nth(i) else {
            return;
        };
        match (c.build)() {
            Ok(scene) => {
                self.load_scene(scene);
                self.readout.model_name = format!("hard case: {}", c.name);
                self.readout.hard_case = Some((c.name.to_string(), c.expect.to_string()));
            }
            Err(e) => self.readout.error = Some(e.to_string()),
        }
    }

    /// The viewport: orbit and divider input, the frame, and its picture.
    /// Returns where the picture was drawn.
    fn viewport(&mut self, ui: &mut egui::Ui, frame: &eframe::Frame) -> Option<egui::Rect> {
        let rect = ui.available_rect_before_wrap();
        let ppp = ui.ctx().pixels_per_point();
        let width = (rect.width() * ppp).floor() as u32;
        let height = (rect.height() * ppp).floor() as u32;
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        self.viewport_input(ui, &response, rect);
        self.probe_input(ui, &response, rect);
        // A minimized or 0×0 window has nothing to draw into: skip the frame.
        if width == 0 || height == 0 {
            return None;
        }
        let rs = frame.wgpu_render_state()?;
        if let Err(e) = self.draw_all(ui.ctx(), rs, width, height) {
            self.readout.error = Some(e.to_string());
        }
        self.update_probe(ui.ctx(), rs, (width, height));
        if let Some(destination) = self.picture_requested.take() {
            self.start_picture(rs, destination);
        }
        self.poll_picture(ui.ctx(), rs);
        #[cfg(not(target_arch = "wasm32"))]
        self.poll_picture_note();
        let image_rect =
            egui::Rect::from_min_size(rect.min, egui::vec2(width as f32, height as f32) / ppp);
        if self.view.grid > 0 {
            self.paint_grid(ui.painter(), image_rect);
        } else {
            self.paint(ui.painter(), image_rect);
        }
        self.paint_probe(ui.painter(), image_rect);
        self.paint_gizmos(ui.painter(), image_rect);
        // Where the picture is, for the tests and the browser's hook (as the panel's widgets).
        ui.ctx().data_mut(|d| {
            d.insert_temp(
                egui::Id::unique(("phong-lab widget", "viewport")),
                image_rect,
            )
        });
        Some(image_rect)
    }

    /// The divider takes its own drags; everything else orbits the camera.
    fn viewport_input(&mut self, ui: &egui::Ui, response: &egui::Response, rect: egui::Rect) {
        let divider_x = rect.min.x + self.view.split_at * rect.width();
        let divider =
            egui::Rect::from_x_y_ranges(divider_x - 4.0..=divider_x + 4.0, rect.y_range());
        let divider_response = self
            .view
            .split
            .then(|| ui.interact(divider, ui.scope_id().with("divider"), egui::Sense::drag()));
        if let Some(d) = &divider_response
            && d.dragged()
        {
            self.view.split_at =
                (self.view.split_at + d.drag_delta().x / rect.width()).clamp(0.0, 1.0);
        } else if !self.gizmo_drag(response, rect) {
            self.handle_orbit(ui, response);
        }
    }

    /// Paints this frame's images into `image_rect`: the heat-map, or the
    /// main view (with the split's right half), then the NaN overlay.
    fn paint(&self, painter: &egui::Painter, image_rect: egui::Rect) {
        let full = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        if let (HeatmapMode::VsPhong | HeatmapMode::VsReference, Some(h)) =
            (self.view.heatmap, &self.heat)
        {
            painter.image(h.id(), image_rect, full, egui::Color32::WHITE);
        } else if let Some(main) = &self.main {
            painter.image(main.id, image_rect, full, egui::Color32::WHITE);
            if self.view.split
                && let Some(second) = &self.second
            {
                paint_split(painter, image_rect, second.id, &self.view);
            }
        }
        if self.view.nan_overlay
            && let Some(o) = &self.overlay
        {
            painter.image(o.id(), image_rect, full, egui::Color32::WHITE);
        }
    }

    /// After the frame: the readout, and the variants to build ahead.
    fn after_frame(&mut self, frame: &eframe::Frame) {
        self.readout.triangles = self.scene.mesh().triangle_count();
        let key = self.renderer.pipeline_key(
            &self.scene,
            Program::Shaded(self.scene.shading),
            DISPLAY_FORMAT,
        );
        self.readout.key = key.features.describe();
        // Build the variants one panel edit away while the user looks at this
        // one, so that the edit finds its pipeline ready (no hitch).
        if self.prebuilt_for != Some(key)
            && let Some(rs) = frame.wgpu_render_state()
        {
            let ahead = crate::render::prefetch::neighbours(key, self.renderer.specialization());
            self.renderer.prebuild(&rs.device, &rs.queue, &ahead);
            self.prebuilt_for = Some(key);
        }
        if self.readout.variants.len() != self.renderer.variants().len() {
            self.readout.variants = self
                .renderer
                .variants()
                .iter()
                .map(|v| {
                    (
                        v.key.features.describe(),
                        v.created_in.as_secs_f32() * 1000.0,
                    )
                })
                .collect();
        }
    }
}

/// The split view's right half (the second image from `split_at` on), the
/// divider line and the two labels.
fn paint_split(
    painter: &egui::Painter,
    image_rect: egui::Rect,
    second: egui::TextureId,
    view: &panel::ViewOptions,
) {
    let s = view.split_at;
    let [left_label, right_label] = view.halves.map(|h| h.label());
    let right = egui::Rect::from_min_max(
        egui::pos2(image_rect.min.x + s * image_rect.width(), image_rect.min.y),
        image_rect.max,
    );
    let uv = egui::Rect::from_min_max(egui::pos2(s, 0.0), egui::pos2(1.0, 1.0));
    painter.image(second, right, uv, egui::Color32::WHITE);
    painter.vline(
        right.min.x,
        image_rect.y_range(),
        egui::Stroke::new(1.0, egui::Color32::WHITE),
    );
    painter.text(
        image_rect.min + egui::vec2(8.0, 8.0),
        egui::Align2::LEFT_TOP,
        left_label,
        egui::FontId::default(),
        egui::Color32::WHITE,
    );
    painter.text(
        egui::pos2(image_rect.max.x - 8.0, image_rect.min.y + 8.0),
        egui::Align2::RIGHT_TOP,
        right_label,
        egui::FontId::default(),
        egui::Color32::WHITE,
    );
}

impl eframe::App for PhongApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        if let Some(reason) = self.lost_reason() {
            self.lost_ui(ui, &reason);
            return;
        }
        let started = Instant::now();
        self.handle_files(ui.ctx());
        self.poll_your_model();
        self.update_measurement(&ui.ctx().clone(), frame);
        self.update_grid_timing(&ui.ctx().clone(), frame);
        let mut keys = panel::PanelActions::default();
        self.shortcuts(ui.ctx(), &mut keys);
        self.share_actions(ui.ctx(), &keys);
        egui::Panel::left("parameters")
            .resizable(false)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    let actions =
                        panel::panel_ui(ui, &mut self.scene, &mut self.view, &self.readout);
                    self.handle_actions(ui.ctx(), actions);
                });
            });
        #[allow(unused_variables)]
        let drawn = egui::CentralPanel::default()
            .frame(egui::Frame::NONE.fill(egui::Color32::BLACK))
            .show(ui, |ui| self.viewport(ui, frame))
            .inner;
        self.shortcuts_window(ui.ctx());
        self.update_link(ui.ctx());
        self.after_frame(frame);
        self.readout.frame_ms = started.elapsed().as_secs_f32() * 1000.0;
        #[cfg(target_arch = "wasm32")]
        {
            let open = panel::widget_rect(ui.ctx(), "Open file");
            web::place_file_input(&mut self.web.file_input, &self.web.picked, ui.ctx(), open);
            self.web.frames += 1;
            if drawn.is_some() && self.web.first_frame_ms.is_none() {
                self.web.first_frame_ms = Some(bench_page::now_ms());
            }
            web::publish(self, ui.ctx(), drawn);
        }
        // Reactive: a frame comes only with input, a finished load or build
        // (each wakes the UI once), or the GPU-time plot while it is shown,
        // which samples the frame it draws at a bounded rate.
        if let Some(interval) = repaint_interval(&self.view, self.timer.is_some()) {
            ui.ctx().request_repaint_after(interval);
        }
    }
}

/// How often the GPU-time plot samples a frame while the Accuracy section is open.
pub const PLOT_INTERVAL: std::time::Duration = std::time::Duration::from_millis(250);

/// The repaint the viewer asks for beyond input: the plot's, while it is
/// shown on an adapter that has timestamps; otherwise none.
pub fn repaint_interval(view: &ViewOptions, timestamps: bool) -> Option<std::time::Duration> {
    (view.accuracy_open && timestamps).then_some(PLOT_INTERVAL)
}

/// The device the viewer asks eframe for: eframe's own instance and adapter
/// choice (on the web: WebGPU where the browser gives an adapter, else
/// WebGL2), with the one device description the headless tools use too
/// ([`context::device_descriptor`]).
pub fn configure_wgpu(setup: &mut egui_wgpu::WgpuSetup) {
    let egui_wgpu::WgpuSetup::CreateNew(setup) = setup else {
        return;
    };
    setup.device_descriptor = Arc::new(context::device_descriptor);
}

/// Opens the desktop viewer on `scene`.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_native(
    scene: Scene,
    model: Option<std::path::PathBuf>,
    file_name: Option<String>,
) -> anyhow::Result<()> {
    let mut options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("phong-lab"),
        // Dithering would add noise to the displayed pixels; the viewer must
        // show exactly what `render` writes.
        dithering: false,
        ..Default::default()
    };
    configure_wgpu(&mut options.wgpu_options.wgpu_setup);
    eframe::run_native(
        "phong-lab",
        options,
        Box::new(move |cc| {
            let app = PhongApp::new(cc, scene)?
                .watching_model(model, &cc.egui_ctx)
                .with_model_name(file_name);
            Ok(Box::new(app.recovering_from_lost_devices()))
        }),
    )
    .map_err(|e| {
        anyhow::anyhow!(
            "could not start the viewer: {e}. Without a GPU on Linux, install Mesa's software Vulkan driver \
             (`apt-get install mesa-vulkan-drivers`); to choose a backend, set WGPU_BACKEND (e.g. vulkan or gl)"
        )
    })
}
