//! The side panel: every parameter of the scene, edited in place.
//!
//! Kept apart from the viewport so it can be tested headless on its own.

use egui::Ui;
use glam::Vec3;

use crate::cli::{MAX_COEFFICIENT, MAX_COORDINATE, MAX_SHININESS};
use crate::model::Terms;
use crate::render::shader::MAX_LIGHTS;
use crate::scene::{Light, LightKind, MAX_SEGMENTS, MIN_SEGMENTS, ModelChoice, Scene, Shading};

/// A colour and a scalar: what the panel edits for each coefficient.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScaledColor {
    /// Colour, each channel in [0, 1].
    pub color: [f32; 3],
    /// Scalar multiplier, in [0, 10].
    pub scale: f32,
}

/// Largest scalar on a coefficient's colour.
pub const MAX_SCALE: f32 = 10.0;

impl ScaledColor {
    /// Splits a coefficient into a colour with its largest channel at 1 (or
    /// the value itself when it is already within [0, 1]) and a scalar.
    pub fn from_vec3(v: Vec3) -> Self {
        let m = v.max_element();
        if m <= 1.0 {
            ScaledColor {
                color: v.to_array(),
                scale: 1.0,
            }
        } else {
            ScaledColor {
                color: (v / m).to_array(),
                scale: m.min(MAX_SCALE),
            }
        }
    }

    /// The coefficient.
    pub fn value(&self) -> Vec3 {
        Vec3::from_array(self.color) * self.scale
    }
}

/// One light as the panel edits it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightState {
    /// Point or directional.
    pub kind: LightKind,
    /// Position, or direction towards the light.
    pub vector: [f32; 3],
    /// Colour and intensity.
    pub color: ScaledColor,
}

/// Which kind of model the picker has selected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelKind {
    /// The seed torus.
    Seed,
    /// The UV sphere.
    Sphere,
    /// The tessellated torus.
    Torus,
    /// The scene's own mesh (a file or a hard case): kept as it is.
    Imported,
}

/// The panel's own state: what it edits, in the form it edits it.
#[derive(Clone, Debug, PartialEq)]
pub struct PanelState {
    /// Interpolation scheme.
    pub shading: Shading,
    /// k_a.
    pub ka: ScaledColor,
    /// k_d.
    pub kd: ScaledColor,
    /// k_s.
    pub ks: ScaledColor,
    /// Shininess n.
    pub shininess: f32,
    /// I_a.
    pub ambient: ScaledColor,
    /// The lights.
    pub lights: Vec<LightState>,
    /// Distance attenuation on.
    pub attenuation_on: bool,
    /// Linear and quadratic attenuation coefficients.
    pub attenuation: [f32; 2],
    /// Term switches.
    pub terms: Terms,
    /// Light back faces instead of culling them.
    pub double_sided: bool,
    /// Use the file's vertex colours.
    pub vertex_colors: bool,
    /// The model kind.
    pub model: ModelKind,
    /// Tessellation for the procedural models.
    pub segments: u32,
}

impl PanelState {
    /// The panel's view of a scene.
    pub fn from_scene(scene: &Scene) -> Self {
        let (model, segments) = match scene.model {
            ModelChoice::SeedTorus => (ModelKind::Seed, 64),
            ModelChoice::Sphere { segments } => (ModelKind::Sphere, segments),
            ModelChoice::Torus { segments } => (ModelKind::Torus, segments),
            ModelChoice::Imported => (ModelKind::Imported, 64),
        };
        PanelState {
            shading: scene.shading,
            ka: ScaledColor::from_vec3(scene.material.ka),
            kd: ScaledColor::from_vec3(scene.material.kd),
            ks: ScaledColor::from_vec3(scene.material.ks),
            shininess: scene.material.shininess,
            ambient: ScaledColor::from_vec3(scene.ambient),
            lights: scene
                .lights
                .iter()
                .map(|l| LightState {
                    kind: l.kind,
                    vector: l.vector.to_array(),
                    color: ScaledColor::from_vec3(l.radiance()),
                })
                .collect(),
            attenuation_on: scene.attenuation != [0.0, 0.0],
            attenuation: if scene.attenuation == [0.0, 0.0] {
                // A gentle default for when the user switches it on.
                [0.0, 0.002]
            } else {
                scene.attenuation
            },
            terms: scene.terms,
            double_sided: scene.double_sided,
            vertex_colors: scene.vertex_colors,
            model,
            segments,
        }
    }

    /// The model this state selects.
    pub fn model_choice(&self) -> ModelChoice {
        match self.model {
            ModelKind::Seed => ModelChoice::SeedTorus,
            ModelKind::Sphere => ModelChoice::Sphere {
                segments: self.segments,
            },
            ModelKind::Torus => ModelChoice::Torus {
                segments: self.segments,
            },
            ModelKind::Imported => ModelChoice::Imported,
        }
    }

    /// Replaces any non-finite or out-of-range value with `previous`'s (or
    /// clamps it), so the scene never receives a value the CLI would refuse.
    /// egui's number fields accept typed text such as "nan" or "1e40".
    pub fn sanitize(&mut self, previous: &PanelState) {
        fn fix(x: &mut f32, prev: f32, lo: f32, hi: f32) {
            if !x.is_finite() {
                *x = prev;
            }
            *x = x.clamp(lo, hi);
        }
        let fallback = LightState {
            kind: LightKind::Point,
            vector: [0.0; 3],
            color: ScaledColor::from_vec3(Vec3::splat(0.7)),
        };
        self.lights.truncate(MAX_LIGHTS);
        let previous_lights =
            (0..self.lights.len()).map(|i| previous.lights.get(i).copied().unwrap_or(fallback));
        let previous_lights: Vec<LightState> = previous_lights.collect();
        for (l, p) in self.lights.iter_mut().zip(&previous_lights) {
            for i in 0..3 {
                fix(
                    &mut l.vector[i],
                    p.vector[i],
                    -MAX_COORDINATE,
                    MAX_COORDINATE,
                );
            }
        }
        for i in 0..2 {
            fix(
                &mut self.attenuation[i],
                previous.attenuation[i],
                0.0,
                MAX_COEFFICIENT,
            );
        }
        let mut colors: Vec<(&mut ScaledColor, &ScaledColor)> = vec![
            (&mut self.ka, &previous.ka),
            (&mut self.kd, &previous.kd),
            (&mut self.ks, &previous.ks),
            (&mut self.ambient, &previous.ambient),
        ];
        colors.extend(
            self.lights
                .iter_mut()
                .zip(&previous_lights)
                .map(|(l, p)| (&mut l.color, &p.color)),
        );
        for (c, p) in colors {
            for i in 0..3 {
                fix(&mut c.color[i], p.color[i], 0.0, 1.0);
            }
            fix(&mut c.scale, p.scale, 0.0, MAX_SCALE.min(MAX_COEFFICIENT));
        }
        fix(&mut self.shininess, previous.shininess, 0.0, MAX_SHININESS);
        self.segments = self.segments.clamp(MIN_SEGMENTS, MAX_SEGMENTS);
    }

    /// Writes the state into the scene, rebuilding the mesh only when the model changed.
    pub fn apply(&self, scene: &mut Scene) {
        scene.shading = self.shading;
        scene.material.ka = self.ka.value();
        scene.material.kd = self.kd.value();
        scene.material.ks = self.ks.value();
        scene.material.shininess = self.shininess;
        scene.ambient = self.ambient.value();
        scene.lights = self
            .lights
            .iter()
            .map(|l| Light {
                kind: l.kind,
                vector: Vec3::from_array(l.vector),
                color: l.color.value(),
                intensity: 1.0,
            })
            .collect();
        scene.attenuation = if self.attenuation_on {
            self.attenuation
        } else {
            [0.0, 0.0]
        };
        scene.terms = self.terms;
        scene.double_sided = self.double_sided;
        scene.vertex_colors = self.vertex_colors;
        let model = self.model_choice();
        if model != scene.model {
            scene.set_model(model);
        }
    }
}

/// What the heat-map compares the current image with.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum HeatmapMode {
    /// No heat-map.
    #[default]
    Off,
    /// The Phong image of the same scene.
    VsPhong,
    /// The f64 reference of the analytic surface (sphere and torus models).
    VsReference,
}

/// How the viewport shows the scene; not part of the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewOptions {
    /// Gouraud on the left, Phong on the right.
    pub split: bool,
    /// Where the divider sits, as a fraction of the width.
    pub split_at: f32,
    /// The difference heat-map.
    pub heatmap: HeatmapMode,
    /// Paint NaN, Inf and negative raw intensities magenta.
    pub nan_overlay: bool,
    /// Error budget for the "auto" button, in 8-bit levels.
    pub budget: f64,
    /// The bench CSV the "auto" button reads.
    pub bench_csv: String,
    /// The path typed into the "Open" field.
    pub open_path: String,
    /// Weld and smooth imported meshes.
    pub smooth_normals: bool,
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions {
            split: false,
            split_at: 0.5,
            heatmap: HeatmapMode::Off,
            nan_overlay: false,
            budget: 2.0,
            bench_csv: "bench-out/accuracy.csv".into(),
            open_path: String::new(),
            smooth_normals: false,
        }
    }
}

/// What the panel asks of the viewer beyond parameter edits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[allow(clippy::struct_excessive_bools)]
pub struct PanelActions {
    /// "Reset to seed" was clicked.
    pub reset: bool,
    /// A hard case was picked (its index in `hard_cases::all()`).
    pub hard_case: Option<usize>,
    /// "auto" was clicked.
    pub auto: bool,
    /// A model of the viewer's list was picked (index into `Readout::models`).
    pub open_model: Option<usize>,
    /// "Open" was clicked for `ViewOptions::open_path`.
    pub open_path: bool,
    /// The smooth-normals toggle changed.
    pub smooth_changed: bool,
    /// "Open file…" was clicked: the system's (or the browser's) file dialog.
    pub open_dialog: bool,
}

/// Read-only facts the panel displays.
#[derive(Clone, Debug, Default)]
pub struct Readout {
    /// CPU time of the last frame in milliseconds.
    pub frame_ms: f32,
    /// Triangles drawn.
    pub triangles: usize,
    /// Adapter name and backend.
    pub adapter: String,
    /// The last error, shown in red.
    pub error: Option<String>,
    /// The feature key of the current frame.
    pub key: String,
    /// Pipelines built so far: description and cold creation time in ms.
    pub variants: Vec<(String, f32)>,
    /// Recent GPU times of the viewport pass in ms (empty without timestamps).
    pub gpu_ms: Vec<f64>,
    /// The heat-map's mean and max error in levels.
    pub heat: Option<(f64, f64)>,
    /// Pixels the NaN overlay flags.
    pub nan_pixels: Option<usize>,
    /// The last message of the "auto" button.
    pub auto_message: Option<String>,
    /// The loaded hard case's name and expectation.
    pub hard_case: Option<(String, String)>,
    /// Models the picker lists after the built-ins (shipped assets, opened files).
    pub models: Vec<String>,
    /// The name of the current imported model.
    pub model_name: String,
}

/// sRGB decoding of a display value in [0, 1].
fn linear_from_display(v: f32) -> f32 {
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

/// sRGB encoding of a linear value in [0, 1].
fn display_from_linear(v: f32) -> f32 {
    if v <= 0.0031308 {
        v * 12.92
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Widgets whose rectangles the panel records each frame, for the browser
/// test's real clicks and drags (`window.phongLab.widgets`).
pub const TRACKED_WIDGETS: &[&str] = &[
    "Flat",
    "Gouraud",
    "Phong",
    "k_a scale",
    "k_d scale",
    "k_s scale",
    "Open file",
];

fn track(ui: &Ui, name: &str, rect: egui::Rect) {
    ui.ctx()
        .data_mut(|d| d.insert_temp(egui::Id::unique(("phong-lab widget", name)), rect));
}

/// Where `name` (one of [`TRACKED_WIDGETS`]) was drawn last frame, in points.
pub fn widget_rect(ctx: &egui::Context, name: &str) -> Option<egui::Rect> {
    ctx.data(|d| d.get_temp(egui::Id::unique(("phong-lab widget", name))))
}

fn scaled_color(ui: &mut Ui, label: &str, c: &mut ScaledColor) {
    ui.horizontal(|ui| {
        ui.label(label);
        // The model's values are display values (no sRGB encoding), while
        // egui's picker edits linear RGB: convert so the swatch shows the
        // colour the renderer draws, and write back only on an edit.
        let mut linear = c.color.map(linear_from_display);
        if ui.color_edit_button_rgb(&mut linear).changed() {
            c.color = linear.map(display_from_linear);
        }
        let scale = ui.add(
            egui::DragValue::new(&mut c.scale)
                .speed(0.01)
                .range(0.0..=MAX_SCALE)
                .prefix("× "),
        );
        track(ui, &format!("{label} scale"), scale.rect);
    });
}

/// Draws the panel's contents into `ui`.
pub fn panel_ui(
    ui: &mut Ui,
    state: &mut PanelState,
    view: &mut ViewOptions,
    readout: &Readout,
) -> PanelActions {
    let previous = state.clone();
    let mut actions = PanelActions::default();
    ui.heading("phong-lab");

    ui.separator();
    ui.label("Interpolation");
    ui.horizontal(|ui| {
        for s in Shading::ALL {
            let name = match s {
                Shading::Flat => "Flat",
                Shading::Gouraud => "Gouraud",
                Shading::Phong => "Phong",
            };
            let r = ui.selectable_value(&mut state.shading, s, name);
            track(ui, name, r.rect);
        }
    });

    ui.separator();
    ui.label("Material");
    scaled_color(ui, "k_a", &mut state.ka);
    scaled_color(ui, "k_d", &mut state.kd);
    scaled_color(ui, "k_s", &mut state.ks);
    ui.horizontal(|ui| {
        ui.add(
            egui::Slider::new(&mut state.shininess, 0.0..=MAX_SHININESS)
                .logarithmic(true)
                .smallest_positive(0.1)
                .show_value(false)
                .text("n"),
        );
        ui.add(
            egui::DragValue::new(&mut state.shininess)
                .range(0.0..=MAX_SHININESS)
                .speed(0.1)
                .prefix("n = "),
        );
    });

    ui.horizontal(|ui| {
        ui.checkbox(&mut state.terms.ambient, "ambient");
        ui.checkbox(&mut state.terms.diffuse, "diffuse");
        ui.checkbox(&mut state.terms.specular, "specular");
    });
    ui.checkbox(&mut state.double_sided, "double-sided");

    ui.separator();
    ui.label("Lights");
    scaled_color(ui, "I_a", &mut state.ambient);
    let mut remove = None;
    for (i, light) in state.lights.iter_mut().enumerate() {
        ui.push_id(i, |ui| {
            ui.horizontal(|ui| {
                egui::ComboBox::from_label(format!("light {i}"))
                    .selected_text(match light.kind {
                        LightKind::Point => "point",
                        LightKind::Directional => "directional",
                    })
                    .show_ui(ui, |ui| {
                        ui.selectable_value(&mut light.kind, LightKind::Point, "point");
                        ui.selectable_value(&mut light.kind, LightKind::Directional, "directional");
                    });
                if ui.small_button("remove").clicked() {
                    remove = Some(i);
                }
            });
            scaled_color(ui, "I_p", &mut light.color);
            ui.horizontal(|ui| {
                let label = ui.label(match light.kind {
                    LightKind::Point => "position",
                    LightKind::Directional => "towards",
                });
                for v in &mut light.vector {
                    ui.add(egui::DragValue::new(v).speed(0.1))
                        .labelled_by(label.id);
                }
            });
        });
    }
    if let Some(i) = remove {
        state.lights.remove(i);
    }
    ui.horizontal(|ui| {
        let room = state.lights.len() < MAX_LIGHTS;
        let grey = ScaledColor::from_vec3(Vec3::splat(0.7));
        if ui.add_enabled(room, egui::Button::new("+ point")).clicked() {
            state.lights.push(LightState {
                kind: LightKind::Point,
                vector: [20.0, 10.0, 10.0],
                color: grey,
            });
        }
        if ui
            .add_enabled(room, egui::Button::new("+ directional"))
            .clicked()
        {
            state.lights.push(LightState {
                kind: LightKind::Directional,
                vector: [0.0, 1.0, 1.0],
                color: grey,
            });
        }
    });
    ui.horizontal(|ui| {
        ui.checkbox(&mut state.attenuation_on, "attenuation");
        if state.attenuation_on {
            ui.add(
                egui::DragValue::new(&mut state.attenuation[0])
                    .speed(0.001)
                    .prefix("kl "),
            );
            ui.add(
                egui::DragValue::new(&mut state.attenuation[1])
                    .speed(0.0001)
                    .prefix("kq "),
            );
        }
    });

    ui.separator();
    ui.label("Model");
    egui::ComboBox::from_label("model")
        .selected_text(match state.model {
            ModelKind::Seed => "Seed torus",
            ModelKind::Sphere => "UV sphere",
            ModelKind::Torus => "Torus",
            ModelKind::Imported => readout.model_name.as_str(),
        })
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut state.model, ModelKind::Seed, "Seed torus");
            ui.selectable_value(&mut state.model, ModelKind::Sphere, "UV sphere");
            ui.selectable_value(&mut state.model, ModelKind::Torus, "Torus");
            for (i, name) in readout.models.iter().enumerate() {
                if ui.selectable_label(false, name).clicked() {
                    actions.open_model = Some(i);
                }
            }
        });
    ui.horizontal(|ui| {
        let open = ui.button("Open file…");
        track(ui, "Open file", open.rect);
        if open.clicked() {
            actions.open_dialog = true;
        }
        if cfg!(target_arch = "wasm32") {
            ui.label("or drop a .glb / .gltf on the page");
        } else {
            ui.label("or drop a .glb / .gltf on the window");
        }
    });
    #[cfg(not(target_arch = "wasm32"))]
    ui.horizontal(|ui| {
        let field = ui.add(
            egui::TextEdit::singleline(&mut view.open_path)
                .hint_text("or a path to .gltf / .glb")
                .desired_width(150.0),
        );
        let enter = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        if ui.button("Open").clicked() || enter {
            actions.open_path = true;
        }
    });
    if state.model == ModelKind::Imported {
        ui.horizontal(|ui| {
            if ui
                .checkbox(&mut view.smooth_normals, "smooth normals")
                .changed()
            {
                actions.smooth_changed = true;
            }
            ui.checkbox(&mut state.vertex_colors, "file colours");
        });
    }
    if matches!(state.model, ModelKind::Sphere | ModelKind::Torus) {
        ui.add(
            egui::Slider::new(&mut state.segments, MIN_SEGMENTS..=512)
                .logarithmic(true)
                .text("segments"),
        );
    }

    ui.separator();
    ui.horizontal(|ui| {
        if ui.button("Reset to seed").clicked() {
            actions.reset = true;
        }
        egui::ComboBox::from_label("hard cases")
            .selected_text(readout.hard_case.as_ref().map_or("…", |(n, _)| n.as_str()))
            .show_ui(ui, |ui| {
                for (i, c) in crate::scene::hard_cases::all().iter().enumerate() {
                    if ui
                        .selectable_label(false, c.name)
                        .on_hover_text(c.expect)
                        .clicked()
                    {
                        actions.hard_case = Some(i);
                    }
                }
            });
    });
    if let Some((_, expect)) = &readout.hard_case {
        ui.label(format!("expected: {expect}"));
    }

    egui::CollapsingHeader::new("Accuracy").show(ui, |ui| {
        if readout.gpu_ms.is_empty() {
            ui.label("GPU time: no timestamp queries on this adapter");
        } else {
            let last = readout.gpu_ms.last().copied().unwrap_or_default();
            ui.label(format!("GPU time: {last:.3} ms (pass, timestamps)"));
            let points: Vec<[f64; 2]> = readout
                .gpu_ms
                .iter()
                .enumerate()
                .map(|(i, v)| [i as f64, *v])
                .collect();
            egui_plot::Plot::new("gpu_ms")
                .height(70.0)
                .include_y(0.0)
                .show_axes([false, true])
                .allow_drag(false)
                .allow_zoom(false)
                .allow_scroll(false)
                .show(ui, |p| p.line(egui_plot::Line::new("GPU ms", points)));
        }
        ui.checkbox(&mut view.split, "split: Gouraud | Phong (drag the divider)");
        ui.horizontal(|ui| {
            ui.label("heat-map");
            ui.selectable_value(&mut view.heatmap, HeatmapMode::Off, "off");
            ui.selectable_value(&mut view.heatmap, HeatmapMode::VsPhong, "vs Phong");
            ui.selectable_value(&mut view.heatmap, HeatmapMode::VsReference, "vs f64");
        });
        if let Some((mean, max)) = readout.heat {
            ui.label(format!(
                "error: mean {mean:.2}, max {max:.1} levels (16+ = yellow, cyan = coverage)"
            ));
        }
        ui.checkbox(&mut view.nan_overlay, "NaN / out-of-range overlay");
        if let Some(n) = readout.nan_pixels {
            ui.label(format!("{n} pixels NaN, Inf or negative"));
        }
        ui.horizontal(|ui| {
            if ui
                .button("auto")
                .on_hover_text("the bench's cheapest scheme and tessellation for the budget")
                .clicked()
            {
                actions.auto = true;
            }
            ui.add(
                egui::DragValue::new(&mut view.budget)
                    .range(0.1..=64.0)
                    .speed(0.1)
                    .prefix("budget "),
            );
        });
        if let Some(m) = &readout.auto_message {
            ui.label(m);
        }
    });

    ui.separator();
    ui.label(format!("frame: {:.2} ms (CPU)", readout.frame_ms));
    ui.label(format!("triangles: {}", readout.triangles));
    ui.label(format!("adapter: {}", readout.adapter));
    egui::CollapsingHeader::new("Shader variants").show(ui, |ui| {
        ui.label(format!("current: {}", readout.key));
        for (name, ms) in &readout.variants {
            ui.label(format!("{name}: {ms:.1} ms"));
        }
    });
    if let Some(e) = &readout.error {
        ui.colored_label(egui::Color32::from_rgb(255, 90, 90), e);
    }

    state.sanitize(&previous);
    actions
}
