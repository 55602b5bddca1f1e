//! The pixel probe in the viewer: a click with the probe tool on (or
//! Alt+click) probes that pixel on the viewer's own device
//! (`Renderer::start_probe`, read back on a later frame, so the browser
//! works the same way), and the panel shows the report. The probed point's
//! N, V and each light's L and R (or H) are drawn as arrows projected from
//! 3D, so they stay on the point while you orbit. An edit other than the
//! camera probes the same pixel again.

use super::panel::probe::Vector;
use super::*;
use crate::bench::probe::Probe;
use crate::model::probe::Steps;
use crate::render::probe::PendingProbe;

/// What the probe holds between frames.
#[derive(Default)]
pub struct ProbeState {
    /// The pixel asked for, its image size and the split half it is in.
    asked: Option<Asked>,
    /// The probe under way.
    pending: Option<Pending>,
    /// The link of the scene last probed, its camera left out: an edit
    /// other than the camera probes again.
    probed: Option<String>,
}

/// A probe under way: the scene, size and pixel it was started for.
struct Pending {
    read: PendingProbe,
    scene: Scene,
    size: (u32, u32),
    pixel: (u32, u32),
}

#[derive(Clone, Copy)]
struct Asked {
    pixel: (u32, u32),
    half: usize,
}

impl PhongApp {
    /// A click on the viewport that asks for a probe: with the tool on, or with Alt held.
    pub(super) fn probe_input(
        &mut self,
        ui: &egui::Ui,
        response: &egui::Response,
        rect: egui::Rect,
    ) {
        let alt = ui.input(|i| i.modifiers.alt);
        let tool = self.view.probe_tool || self.view.highlight_tool || alt;
        if !(response.clicked() && tool) {
            return;
        }
        let Some(pos) = response.interact_pointer_pos() else {
            return;
        };
        let ppp = ui.ctx().pixels_per_point();
        let d = (pos - rect.min) * ppp;
        let half =
            usize::from(self.view.split && pos.x > rect.min.x + self.view.split_at * rect.width());
        let pixel = (d.x.max(0.0) as u32, d.y.max(0.0) as u32);
        if self.view.highlight_tool {
            self.highlight_at(pixel, half, rect, ppp);
        }
        self.probes.asked = Some(Asked { pixel, half });
        self.probes.probed = None;
    }

    /// "Highlight here": the chosen light moved so that the highlight sits at `pixel`.
    fn highlight_at(&mut self, pixel: (u32, u32), half: usize, rect: egui::Rect, ppp: f32) {
        let size = ((rect.width() * ppp) as u32, (rect.height() * ppp) as u32);
        let scene = self.probe_scene(half);
        let light = self.view.highlight_light;
        match crate::reference::highlight::highlight_here(&scene, size, pixel, light) {
            Ok(moved) => {
                self.scene.lights[light] = moved.lights[light];
                self.readout.error = None;
            }
            Err(e) => self.readout.error = Some(format!("highlight here: {e}")),
        }
    }

    /// The pixel the probe was last asked for.
    pub(super) fn probed_pixel(&self) -> Option<(u32, u32)> {
        self.probes.asked.map(|a| a.pixel)
    }

    /// Asks for a probe of `pixel` (a link's `pr`), as a click does.
    pub fn probe_pixel(&mut self, pixel: (u32, u32)) {
        self.probes.asked = Some(Asked { pixel, half: 0 });
        self.probes.probed = None;
    }

    /// The scene the probe reads: the half clicked in the split view.
    fn probe_scene(&self, half: usize) -> Scene {
        if self.view.split {
            self.view.halves[half.min(1)].apply(&self.scene)
        } else {
            self.scene.clone()
        }
    }

    /// Starts the probe asked for (or the same pixel again after an edit
    /// other than the camera), and takes in one that has arrived.
    pub(super) fn update_probe(
        &mut self,
        ctx: &egui::Context,
        rs: &egui_wgpu::RenderState,
        size: (u32, u32),
    ) {
        if let Some(p) = &self.probes.pending {
            match p.read.collect(&rs.device) {
                None => ctx.request_repaint(),
                Some(Ok(record)) => {
                    let report = crate::bench::probe::compare(&p.scene, p.size, p.pixel, &record);
                    self.readout.probe = Some(report);
                    self.probes.pending = None;
                }
                Some(Err(e)) => {
                    self.readout.error = Some(format!("probe: {e}"));
                    self.probes.pending = None;
                }
            }
        }
        self.readout.probing = self.probes.pending.is_some();
        let Some(asked) = self.probes.asked else {
            return;
        };
        // The scene's own link without its camera (or the probe's pixel), to tell an edit.
        let mut state = crate::scene::state::State::of(&self.scene);
        (state.eye, state.target, state.fov, state.clip) = (None, None, None, None);
        let now = crate::scene::link::encode(&state);
        let edited = self.probes.probed.as_ref().is_some_and(|link| *link != now);
        if self.probes.pending.is_some() || (self.probes.probed.is_some() && !edited) {
            return;
        }
        // Again after an edit: where the probed point is now, if it is in view.
        let rect =
            egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(size.0 as f32, size.1 as f32));
        let moved = self
            .readout
            .probe
            .as_ref()
            .filter(|_| edited)
            .and_then(|p| p.reference.as_ref())
            .and_then(|r| project(&self.scene, rect, r.steps.point))
            .filter(|at| rect.contains(*at))
            .map(|at| (at.x as u32, at.y as u32));
        let pixel = moved.unwrap_or(asked.pixel);
        let pixel = (pixel.0.min(size.0 - 1), pixel.1.min(size.1 - 1));
        self.probes.asked = Some(Asked { pixel, ..asked });
        let scene = self.probe_scene(asked.half);
        match self
            .renderer
            .start_probe(&rs.device, &rs.queue, &scene, size, pixel)
        {
            Ok(read) => {
                self.probes.pending = Some(Pending {
                    read,
                    scene,
                    size,
                    pixel,
                });
                self.probes.probed = Some(now);
                ctx.request_repaint();
            }
            Err(e) => {
                self.readout.error = Some(format!("probe: {e}"));
                self.probes.asked = None;
            }
        }
    }

    /// The probed point's vectors as arrows over `image_rect`.
    pub(super) fn paint_probe(&self, painter: &egui::Painter, image_rect: egui::Rect) {
        let (Some(report), true) = (&self.readout.probe, self.view.probe_arrows) else {
            return;
        };
        let Some(r) = &report.reference else { return };
        for (from, to, v) in arrows(&self.scene, &r.steps, image_rect) {
            let stroke = egui::Stroke::new(2.0, v.color());
            painter.arrow(from, to - from, stroke);
        }
        if let Some(at) = project(&self.scene, image_rect, r.steps.point) {
            painter.circle_stroke(at, 4.0, egui::Stroke::new(1.5, egui::Color32::WHITE));
        }
    }
}

/// Where world point `p` lands in `rect` under `scene`'s camera, if in front of it.
pub fn project(scene: &Scene, rect: egui::Rect, p: glam::DVec3) -> Option<egui::Pos2> {
    let aspect = rect.width() / rect.height();
    let clip_from_world = scene.camera.clip_from_view(aspect) * scene.camera.view_from_world();
    let c = clip_from_world.as_dmat4() * p.extend(1.0);
    if c.w <= 1e-9 {
        return None;
    }
    let (x, y) = (c.x / c.w, c.y / c.w);
    Some(egui::pos2(
        rect.min.x + ((x + 1.0) / 2.0) as f32 * rect.width(),
        rect.min.y + ((1.0 - y) / 2.0) as f32 * rect.height(),
    ))
}

/// Each arrow, (from, to, vector) in `rect`: N and V once, L and R (or H)
/// per light, from the f64 model's steps at the point (in every scheme:
/// under Gouraud the GPU's fragment has no vectors). Unit vectors are drawn
/// 0.4 of the view's half-height long at the point's distance, whatever the zoom.
pub fn arrows(scene: &Scene, s: &Steps, rect: egui::Rect) -> Vec<(egui::Pos2, egui::Pos2, Vector)> {
    let p = s.point;
    let distance = (scene.camera.eye.as_dvec3() - p).length();
    let half_height = (f64::from(scene.camera.fov_y_deg).to_radians() / 2.0).tan() * distance;
    let unit = 0.4 * half_height;
    let Some(from) = project(scene, rect, p) else {
        return Vec::new();
    };
    let mut vectors = vec![(s.normal, Vector::N), (s.v, Vector::V)];
    for l in &s.lights {
        vectors.push((l.l, Vector::L));
        vectors.push((l.lobe_vector, Vector::Lobe));
    }
    vectors
        .into_iter()
        .filter_map(|(d, v)| {
            (d.length() > 1e-9)
                .then(|| project(scene, rect, p + d.normalize() * unit))
                .flatten()
                .map(|to| (from, to, v))
        })
        .collect()
}

impl PhongApp {
    /// The probe's arrows in the main image's pixels, for a picture that
    /// asks for them (`ViewOptions::picture_arrows`); none otherwise.
    pub(super) fn picture_arrows(&self) -> Vec<super::picture::Arrow> {
        let (Some(main), true) = (
            &self.main,
            self.view.picture_arrows && self.view.probe_arrows,
        ) else {
            return Vec::new();
        };
        let Some(r) = self
            .readout
            .probe
            .as_ref()
            .and_then(|p| p.reference.as_ref())
        else {
            return Vec::new();
        };
        let size = egui::vec2(main.target.width as f32, main.target.height as f32);
        let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, size);
        arrows(&self.scene, &r.steps, rect)
            .into_iter()
            .map(|(a, b, v)| {
                let c = v.color();
                ([a.x, a.y], [b.x, b.y], [c.r(), c.g(), c.b()])
            })
            .collect()
    }
}

/// The report on screen, for the tests.
impl PhongApp {
    /// The last probe's report.
    pub fn probe_report(&self) -> Option<&Probe> {
        self.readout.probe.as_ref()
    }
}
