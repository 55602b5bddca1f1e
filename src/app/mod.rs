//! The eframe viewer: the panel, the 3D viewport and the orbit controls.
//!
//! The viewport renders through the same `Renderer` as the command line into
//! an `Rgba8Unorm` texture that egui shows 1:1 (nearest filtering, no
//! dithering), so the viewer shows exactly the pixels `render` writes.

pub mod panel;

use std::time::Instant;

use eframe::egui_wgpu;

use crate::cli::SceneArgs;
use crate::render::renderer::{PassOptions, RenderTarget};
use crate::render::target::DISPLAY_FORMAT;
use crate::render::{OffscreenTarget, Renderer, context};
use crate::scene::{Camera, OrbitCamera, Scene};
use panel::{PanelState, Readout};

/// The viewer's state.
pub struct PhongApp {
    scene: Scene,
    panel: PanelState,
    orbit: OrbitCamera,
    renderer: Renderer,
    viewport: Option<(OffscreenTarget, egui::TextureId)>,
    readout: Readout,
}

impl PhongApp {
    /// Creates the app on eframe's wgpu device.
    pub fn new(cc: &eframe::CreationContext<'_>, scene: Scene) -> anyhow::Result<Self> {
        let rs = cc
            .wgpu_render_state
            .as_ref()
            .ok_or_else(|| anyhow::anyhow!("eframe started without its wgpu renderer"))?;
        context::install_error_handler(&rs.device);
        Ok(PhongApp {
            panel: PanelState::from_scene(&scene),
            orbit: OrbitCamera {
                camera: scene.camera,
            },
            renderer: Renderer::new(&rs.device),
            viewport: None,
            readout: Readout {
                adapter: context::adapter_label(&rs.adapter.get_info()),
                ..Default::default()
            },
            scene,
        })
    }

    /// Renders the scene at `width`×`height` into the viewport texture and
    /// returns its egui id; keeps the previous image on failure.
    fn draw_viewport(
        &mut self,
        rs: &egui_wgpu::RenderState,
        width: u32,
        height: u32,
    ) -> Option<egui::TextureId> {
        let resized = self
            .viewport
            .as_ref()
            .is_none_or(|(t, _)| t.width != width || t.height != height);
        if resized {
            match OffscreenTarget::new(&rs.device, width, height, DISPLAY_FORMAT) {
                Ok(target) => {
                    let mut egui_renderer = rs.renderer.write();
                    let id = match &self.viewport {
                        Some((_, id)) => {
                            egui_renderer.update_egui_texture_from_wgpu_texture(
                                &rs.device,
                                &target.color_view,
                                wgpu::FilterMode::Nearest,
                                *id,
                            );
                            *id
                        }
                        None => egui_renderer.register_native_texture(
                            &rs.device,
                            &target.color_view,
                            wgpu::FilterMode::Nearest,
                        ),
                    };
                    self.viewport = Some((target, id));
                }
                Err(e) => {
                    self.readout.error = Some(e.to_string());
                    return self.viewport.as_ref().map(|(_, id)| *id);
                }
            }
        }
        let (target, id) = self.viewport.as_ref()?;
        let mut encoder = rs
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("PhongApp::viewport"),
            });
        let result = self.renderer.encode(
            &rs.device,
            &rs.queue,
            &mut encoder,
            &self.scene,
            &RenderTarget::from(target),
            PassOptions::default(),
        );
        match result {
            Ok(()) => {
                rs.queue.submit([encoder.finish()]);
            }
            // The encoder is dropped unsubmitted: the texture keeps the last good frame.
            Err(e) => self.readout.error = Some(e.to_string()),
        }
        Some(*id)
    }

    fn handle_orbit(&mut self, ui: &egui::Ui, response: &egui::Response) {
        let h = response.rect.height();
        let delta = response.drag_delta();
        if response.dragged_by(egui::PointerButton::Primary) {
            self.orbit.rotate(delta.x, delta.y, h);
        } else if response.dragged_by(egui::PointerButton::Secondary)
            || response.dragged_by(egui::PointerButton::Middle)
        {
            self.orbit.pan(delta.x, delta.y, h);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                // One wheel notch is about 50 points of scroll.
                self.orbit.dolly(scroll / 50.0);
            }
        }
        if response.double_clicked() {
            self.orbit.camera = Camera::seed();
        }
        self.scene.camera = self.orbit.camera;
    }
}

impl eframe::App for PhongApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let started = Instant::now();
        egui::Panel::left("parameters")
            .resizable(false)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    let actions = panel::panel_ui(ui, &mut self.panel, &self.readout);
                    if actions.reset {
                        self.scene = Scene::seed();
                        self.orbit.camera = self.scene.camera;
                        self.panel = PanelState::from_scene(&self.scene);
                        self.readout.error = None;
                    }
                    self.panel.apply(&mut self.scene);
                });
            });
        egui::CentralPanel::default()
            .frame(egui::Frame::NONE.fill(egui::Color32::BLACK))
            .show(ui, |ui| {
                let rect = ui.available_rect_before_wrap();
                let ppp = ui.ctx().pixels_per_point();
                let width = (rect.width() * ppp).floor() as u32;
                let height = (rect.height() * ppp).floor() as u32;
                let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
                self.handle_orbit(ui, &response);
                // A minimized or 0×0 window has nothing to draw into: skip the frame.
                if width == 0 || height == 0 {
                    return;
                }
                let Some(rs) = frame.wgpu_render_state() else {
                    return;
                };
                if let Some(id) = self.draw_viewport(rs, width, height) {
                    let size = egui::vec2(width as f32, height as f32) / ppp;
                    let image_rect = egui::Rect::from_min_size(rect.min, size);
                    ui.painter().image(
                        id,
                        image_rect,
                        egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0)),
                        egui::Color32::WHITE,
                    );
                }
            });
        self.readout.triangles = self.scene.mesh.triangle_count();
        let key = self.renderer.pipeline_key(
            &self.scene,
            crate::render::shader::Program::Shaded(self.scene.shading),
            DISPLAY_FORMAT,
        );
        self.readout.key = key.features.describe();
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
        self.readout.frame_ms = started.elapsed().as_secs_f32() * 1000.0;
    }
}

/// Opens the desktop viewer, starting from `args`' scene (the seed if none).
pub fn run_native(args: Option<SceneArgs>) -> anyhow::Result<()> {
    let scene = match args {
        Some(a) => a.build().map_err(anyhow::Error::msg)?,
        None => Scene::seed(),
    };
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 800.0])
            .with_title("phong-lab"),
        // Dithering would add noise to the displayed pixels; the viewer must
        // show exactly what `render` writes.
        dithering: false,
        ..Default::default()
    };
    eframe::run_native(
        "phong-lab",
        options,
        Box::new(move |cc| Ok(Box::new(PhongApp::new(cc, scene)?))),
    )
    .map_err(|e| {
        anyhow::anyhow!(
            "could not start the viewer: {e}. Without a GPU on Linux, install Mesa's software Vulkan driver \
             (`apt-get install mesa-vulkan-drivers`); to choose a backend, set WGPU_BACKEND (e.g. vulkan or gl)"
        )
    })
}
