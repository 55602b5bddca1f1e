//! The side panel: every parameter of the scene, edited in place.
//!
//! The panel holds no copy of the scene: each widget edits the [`Scene`]
//! directly, within the bounds in [`crate::scene::limits`], and an edit that
//! leaves the scene invalid (a typed "nan", say) is undone. Kept apart from
//! the viewport so it can be tested headless on its own.

use egui::Ui;
use glam::Vec3;

use crate::model::Lobe;
use crate::scene::limits::{MAX_COEFFICIENT, MAX_LIGHTS, MAX_SHININESS, MIN_SEGMENTS};
use crate::scene::{
    Attenuation, Light, LightKind, ModelChoice, Scene, SceneError, Shading, hard_cases, seed,
};

/// The tessellation a procedural model gets when picked from the seed or a file.
pub const DEFAULT_SEGMENTS: u32 = 64;
/// The segment slider's top: finer tessellations come from `--segments`.
pub const SLIDER_SEGMENTS: u32 = 512;
/// The attenuation switched on from the panel: gentle at the seed's distances.
pub const DEFAULT_ATTENUATION: Attenuation = Attenuation::Distance {
    linear: 0.0,
    quadratic: 0.002,
};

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

/// One half of the split view: a scheme and a specular model; the rest of
/// the scene is the panel's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Half {
    /// The interpolation scheme.
    pub shading: Shading,
    /// The specular model.
    pub specular: Lobe,
}

impl Half {
    /// `scene` with this half's scheme and specular model.
    pub fn apply(self, scene: &Scene) -> Scene {
        let mut s = scene.clone();
        s.shading = self.shading;
        s.material.specular = self.specular;
        s
    }

    /// The label painted on the half: "Gouraud", or "Gouraud, Blinn-Phong
    /// (N·H)" for a lobe other than the default.
    pub fn label(self) -> String {
        let scheme = self.shading.title();
        if self.specular == Lobe::default() {
            scheme.to_string()
        } else {
            format!("{scheme}, {}", self.specular.title())
        }
    }
}

/// How the viewport shows the scene; not part of the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct ViewOptions {
    /// Two settings side by side: `halves[0]` left, `halves[1]` right.
    pub split: bool,
    /// What each half shows; Gouraud | Phong by default.
    pub halves: [Half; 2],
    /// Where the divider sits, as a fraction of the width.
    pub split_at: f32,
    /// The difference heat-map.
    pub heatmap: HeatmapMode,
    /// Paint NaN, Inf and negative raw intensities magenta.
    pub nan_overlay: bool,
    /// Error budget for the "auto" button, in 8-bit levels.
    pub budget: f64,
    /// The path typed into the "Open" field.
    pub open_path: String,
    /// Weld and smooth imported meshes.
    pub smooth_normals: bool,
    /// Whether the Accuracy section was open on the last frame (its plot
    /// needs frames; nothing else does).
    pub accuracy_open: bool,
    /// The preset file's path (desktop).
    pub preset_path: String,
    /// The picture's path (desktop; the dialog's fallback).
    pub image_path: String,
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions {
            split: false,
            halves: [
                Half {
                    shading: Shading::Gouraud,
                    specular: Lobe::Phong,
                },
                Half {
                    shading: Shading::Phong,
                    specular: Lobe::Phong,
                },
            ],
            split_at: 0.5,
            heatmap: HeatmapMode::Off,
            nan_overlay: false,
            budget: 2.0,
            open_path: String::new(),
            smooth_normals: false,
            accuracy_open: false,
            preset_path: "phong-lab-preset.json".into(),
            image_path: "phong-lab.png".into(),
        }
    }
}

/// What the panel asks of the viewer beyond parameter edits.
#[derive(Clone, Debug, Default, PartialEq)]
#[allow(clippy::struct_excessive_bools)]
pub struct PanelActions {
    /// A model change the scene refused.
    pub error: Option<SceneError>,
    /// "Reset to seed" was clicked.
    pub reset: bool,
    /// A hard case was picked (its index in `hard_cases::all()`).
    pub hard_case: Option<usize>,
    /// "auto" was clicked.
    pub auto: bool,
    /// "Measure this scene" was clicked.
    pub measure: bool,
    /// A model of the viewer's list was picked (index into `Readout::models`).
    pub open_model: Option<usize>,
    /// "Open" was clicked for `ViewOptions::open_path`.
    pub open_path: bool,
    /// The smooth-normals toggle changed.
    pub smooth_changed: bool,
    /// "Open file…" was clicked: the system's (or the browser's) file dialog.
    pub open_dialog: bool,
    /// "Copy link" was clicked.
    pub copy_link: bool,
    /// "Save preset" was clicked (to `ViewOptions::preset_path` on the desktop).
    pub save_preset: bool,
    /// "Open preset" was clicked.
    pub open_preset: bool,
    /// "Save image…" was clicked (the dialog; the browser's download).
    pub save_image: bool,
    /// "Save to path" was clicked (`ViewOptions::image_path`).
    pub save_image_to_path: bool,
}

/// One measured configuration, for the plot.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasurePoint {
    /// Its scheme.
    pub shading: Shading,
    /// Its tessellation (0 for the seed and files).
    pub segments: u32,
    /// GPU time per pass, median, in ms.
    pub ms: f64,
    /// Shading error p99 in levels.
    pub p99: f64,
    /// Whether it is the setting on screen.
    pub current: bool,
}

/// What "Measure this scene" shows.
#[derive(Clone, Debug, Default)]
pub struct MeasureReadout {
    /// What was measured ("Sphere at 800×600").
    pub label: String,
    /// (done, total) rows while running.
    pub progress: Option<(usize, usize)>,
    /// The measured configurations.
    pub points: Vec<MeasurePoint>,
    /// Indices into `points` of the frontier, fastest first.
    pub frontier: Vec<usize>,
    /// Why it stopped, if it failed.
    pub error: Option<String>,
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
    /// "Measure this scene": progress, then the result.
    pub measure: Option<MeasureReadout>,
    /// The loaded hard case's name and expectation.
    pub hard_case: Option<(String, String)>,
    /// Models the picker lists after the built-ins (shipped assets, opened files).
    pub models: Vec<String>,
    /// The name of the current imported model.
    pub model_name: String,
    /// What the model's load left out or added (`Imported::notes`).
    pub load_note: Option<String>,
    /// Files loading in the background.
    pub loading: Vec<String>,
    /// The scene's link fragment (without `#`).
    pub link: String,
    /// What the last link or preset said (a file it needs, whether the one
    /// given matches, why it was refused).
    pub link_note: Option<String>,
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
    "Accuracy",
    "vs Phong",
    "NaN overlay",
];

fn track(ui: &Ui, name: &str, rect: egui::Rect) {
    ui.ctx()
        .data_mut(|d| d.insert_temp(egui::Id::unique(("phong-lab widget", name)), rect));
}

/// Where `name` (one of [`TRACKED_WIDGETS`]) was drawn last frame, in points.
pub fn widget_rect(ctx: &egui::Context, name: &str) -> Option<egui::Rect> {
    ctx.data(|d| d.get_temp(egui::Id::unique(("phong-lab widget", name))))
}

/// A coefficient split into a colour in [0, 1] and a scalar: what the panel
/// shows for k_a, k_d, k_s, I_a and I_p.
fn split(v: Vec3) -> ([f32; 3], f32) {
    let m = v.max_element();
    if m <= 1.0 {
        (v.to_array(), 1.0)
    } else {
        ((v / m).to_array(), m)
    }
}

/// Edits a coefficient in place as a colour swatch and a scalar (0 to
/// `MAX_COEFFICIENT`). The split is presentation only: it is remembered
/// while the value is the one this widget wrote, so a drag on the scalar
/// doesn't re-split under the pointer.
fn coefficient(ui: &mut Ui, label: &str, v: &mut Vec3) {
    let id = ui.scope_id().with(("coefficient", label));
    let remembered: Option<(Vec3, [f32; 3], f32)> = ui.data(|d| d.get_temp(id));
    let (mut color, mut scale) = match remembered {
        Some((written, c, s)) if written == *v => (c, s),
        _ => split(*v),
    };
    ui.horizontal(|ui| {
        ui.label(label);
        // The model's values are display values (no sRGB encoding), while
        // egui's picker edits linear RGB: convert so the swatch shows the
        // colour the renderer draws, and write back only on an edit.
        let mut linear = color.map(linear_from_display);
        let picked = ui.color_edit_button_rgb(&mut linear).changed();
        if picked {
            color = linear.map(display_from_linear);
        }
        let scaled = ui.add(
            egui::DragValue::new(&mut scale)
                .speed(0.01)
                .range(0.0..=MAX_COEFFICIENT)
                .prefix("× "),
        );
        track(ui, &format!("{label} scale"), scaled.rect);
        if picked || scaled.changed() {
            *v = Vec3::from_array(color) * scale;
        }
    });
    ui.data_mut(|d| d.insert_temp(id, (*v, color, scale)));
}

fn shading_section(ui: &mut Ui, scene: &mut Scene) {
    ui.separator();
    ui.label("Interpolation");
    ui.horizontal(|ui| {
        for &s in Shading::ALL {
            let name = s.title();
            let r = ui.selectable_value(&mut scene.shading, s, name);
            track(ui, name, r.rect);
        }
    });
}

fn material_section(ui: &mut Ui, scene: &mut Scene) {
    ui.separator();
    ui.label("Material");
    let m = &mut scene.material;
    coefficient(ui, "k_a", &mut m.ka);
    coefficient(ui, "k_d", &mut m.kd);
    coefficient(ui, "k_s", &mut m.ks);
    ui.horizontal(|ui| {
        ui.add(
            egui::Slider::new(&mut m.shininess, 0.0..=MAX_SHININESS)
                .logarithmic(true)
                .smallest_positive(0.1)
                .show_value(false)
                .text("n"),
        );
        ui.add(
            egui::DragValue::new(&mut m.shininess)
                .range(0.0..=MAX_SHININESS)
                .speed(0.1)
                .prefix("n = "),
        );
    });
    specular_picker(ui, &mut m.specular);
    ui.horizontal(|ui| {
        ui.checkbox(&mut scene.terms.ambient, "ambient");
        ui.checkbox(&mut scene.terms.diffuse, "diffuse");
        ui.checkbox(&mut scene.terms.specular, "specular");
    });
    ui.checkbox(&mut scene.double_sided, "double-sided");
}

/// The specular lobe (every registered one), with the lobe's own note.
fn specular_picker(ui: &mut Ui, specular: &mut Lobe) {
    egui::ComboBox::from_label("specular")
        .selected_text(specular.title())
        .show_ui(ui, |ui| {
            for &m in Lobe::ALL {
                let r = ui.selectable_value(specular, m, m.title());
                track(ui, m.title(), r.rect);
            }
        });
    if !specular.note().is_empty() {
        ui.small(specular.note());
    }
}

/// One light's kind, colour and vector; returns whether "remove" was clicked.
fn light_row(ui: &mut Ui, i: usize, light: &mut Light) -> bool {
    let mut remove = false;
    ui.push_id(i, |ui| {
        ui.horizontal(|ui| {
            egui::ComboBox::from_label(format!("light {i}"))
                .selected_text(light.kind.name())
                .show_ui(ui, |ui| {
                    for &k in LightKind::ALL {
                        ui.selectable_value(&mut light.kind, k, k.name());
                    }
                });
            remove = ui.small_button("remove").clicked();
        });
        let mut radiance = light.radiance();
        coefficient(ui, "I_p", &mut radiance);
        if radiance != light.radiance() {
            light.color = radiance;
            light.intensity = 1.0;
        }
        ui.horizontal(|ui| {
            let label = ui.label(match light.kind {
                LightKind::Point => "position",
                LightKind::Directional => "towards",
            });
            for v in light.vector.as_mut() {
                ui.add(egui::DragValue::new(v).speed(0.1))
                    .labelled_by(label.id);
            }
        });
    });
    remove
}

fn lights_section(ui: &mut Ui, scene: &mut Scene) {
    ui.separator();
    ui.label("Lights");
    coefficient(ui, "I_a", &mut scene.ambient);
    let mut remove = None;
    for (i, light) in scene.lights.iter_mut().enumerate() {
        if light_row(ui, i, light) {
            remove = Some(i);
        }
    }
    if let Some(i) = remove {
        scene.lights.remove(i);
    }
    ui.horizontal(|ui| {
        let room = scene.lights.len() < MAX_LIGHTS;
        let grey = seed::light_color();
        if ui.add_enabled(room, egui::Button::new("+ point")).clicked() {
            scene
                .lights
                .push(Light::point(Vec3::new(20.0, 10.0, 10.0), grey));
        }
        if ui
            .add_enabled(room, egui::Button::new("+ directional"))
            .clicked()
        {
            scene
                .lights
                .push(Light::directional(Vec3::new(0.0, 1.0, 1.0), grey));
        }
    });
    attenuation_row(ui, &mut scene.attenuation);
}

fn attenuation_row(ui: &mut Ui, attenuation: &mut Attenuation) {
    ui.horizontal(|ui| {
        let mut on = attenuation.coefficients().is_some();
        if ui.checkbox(&mut on, "attenuation").changed() {
            *attenuation = if on {
                DEFAULT_ATTENUATION
            } else {
                Attenuation::Off
            };
        }
        if let Attenuation::Distance { linear, quadratic } = attenuation {
            ui.add(
                egui::DragValue::new(linear)
                    .speed(0.001)
                    .range(0.0..=MAX_COEFFICIENT)
                    .prefix("kl "),
            );
            ui.add(
                egui::DragValue::new(quadratic)
                    .speed(0.0001)
                    .range(0.0..=MAX_COEFFICIENT)
                    .prefix("kq "),
            );
        }
    });
}

/// The model picker: the procedural models, then the viewer's list of files.
fn model_picker(ui: &mut Ui, scene: &mut Scene, readout: &Readout, actions: &mut PanelActions) {
    let current = scene.model();
    let segments = current.segments().unwrap_or(DEFAULT_SEGMENTS);
    // A file opened from the command line has no list name yet: say what it is.
    let shown = match current {
        ModelChoice::Imported if !readout.model_name.is_empty() => readout.model_name.as_str(),
        other => other.title(),
    };
    let mut picked = None;
    egui::ComboBox::from_label("model")
        .selected_text(shown)
        .show_ui(ui, |ui| {
            for m in [
                ModelChoice::SeedTorus,
                ModelChoice::Sphere { segments },
                ModelChoice::Torus { segments },
            ] {
                let same_kind = std::mem::discriminant(&m) == std::mem::discriminant(&current);
                if ui.selectable_label(same_kind, m.title()).clicked() && !same_kind {
                    picked = Some(m);
                }
            }
            for (i, name) in readout.models.iter().enumerate() {
                if ui.selectable_label(false, name).clicked() {
                    actions.open_model = Some(i);
                }
            }
        });
    if let Some(m) = picked {
        actions.error = scene.set_model(m).err();
    }
    // What the file's load left out or added (a hard case is a scene of its own).
    if current == ModelChoice::Imported
        && readout.hard_case.is_none()
        && let Some(note) = &readout.load_note
    {
        ui.small(note);
    }
}

fn open_row(ui: &mut Ui, view: &mut ViewOptions, actions: &mut PanelActions) {
    ui.horizontal(|ui| {
        let open = ui.button("Open file…");
        track(ui, "Open file", open.rect);
        actions.open_dialog |= open.clicked();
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
        actions.open_path |= ui.button("Open").clicked() || enter;
    });
    #[cfg(target_arch = "wasm32")]
    let _ = view;
}

fn model_section(
    ui: &mut Ui,
    scene: &mut Scene,
    view: &mut ViewOptions,
    readout: &Readout,
    actions: &mut PanelActions,
) {
    ui.separator();
    ui.label("Model");
    model_picker(ui, scene, readout, actions);
    open_row(ui, view, actions);
    // A plain label, not a spinner: a spinner repaints every frame, and the
    // worker wakes the UI once when the load is done.
    for name in &readout.loading {
        ui.label(format!("loading {name}…"));
    }
    let model = scene.model();
    if model == ModelChoice::Imported {
        ui.horizontal(|ui| {
            actions.smooth_changed |= ui
                .checkbox(&mut view.smooth_normals, "smooth normals")
                .changed();
            ui.checkbox(&mut scene.vertex_colors, "file colours");
        });
    }
    if let Some(mut segments) = model.segments() {
        // A finer tessellation from the command line stays on the slider.
        let top = SLIDER_SEGMENTS.max(segments);
        let slid = ui.add(
            egui::Slider::new(&mut segments, MIN_SEGMENTS..=top)
                .logarithmic(true)
                .text("segments"),
        );
        if slid.changed() {
            actions.error = scene.set_model(model.with_segments(segments)).err();
        }
    }
}

fn cases_section(ui: &mut Ui, readout: &Readout, actions: &mut PanelActions) {
    ui.separator();
    ui.horizontal(|ui| {
        actions.reset |= ui.button("Reset to seed").clicked();
        egui::ComboBox::from_label("hard cases")
            .selected_text(readout.hard_case.as_ref().map_or("…", |(n, _)| n.as_str()))
            .show_ui(ui, |ui| {
                for (i, c) in hard_cases::all().iter().enumerate() {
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
}

fn gpu_time_plot(ui: &mut Ui, readout: &Readout) {
    if readout.gpu_ms.is_empty() {
        ui.label("GPU time: no timestamp queries on this adapter");
        return;
    }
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

/// One half's scheme and specular model.
fn half_picker(ui: &mut Ui, i: usize, side: &str, half: &mut Half) {
    ui.horizontal(|ui| {
        ui.label(side);
        egui::ComboBox::from_id_salt(("half scheme", i))
            .selected_text(half.shading.title())
            .show_ui(ui, |ui| {
                for &s in Shading::ALL {
                    ui.selectable_value(&mut half.shading, s, s.title());
                }
            });
        egui::ComboBox::from_id_salt(("half specular", i))
            .selected_text(half.specular.title())
            .show_ui(ui, |ui| {
                for &m in Lobe::ALL {
                    ui.selectable_value(&mut half.specular, m, m.title());
                }
            });
    });
}

fn accuracy_body(
    ui: &mut Ui,
    view: &mut ViewOptions,
    readout: &Readout,
    actions: &mut PanelActions,
) {
    gpu_time_plot(ui, readout);
    let [left, right] = view.halves;
    ui.checkbox(
        &mut view.split,
        format!(
            "split: {} | {} (drag the divider)",
            left.label(),
            right.label()
        ),
    );
    if view.split {
        for (i, (half, side)) in view.halves.iter_mut().zip(["left", "right"]).enumerate() {
            half_picker(ui, i, side, half);
        }
    }
    ui.horizontal(|ui| {
        ui.label("heat-map");
        ui.selectable_value(&mut view.heatmap, HeatmapMode::Off, "off");
        let r = ui.selectable_value(&mut view.heatmap, HeatmapMode::VsPhong, "vs Phong");
        track(ui, "vs Phong", r.rect);
        ui.selectable_value(&mut view.heatmap, HeatmapMode::VsReference, "vs f64");
    });
    if let Some((mean, max)) = readout.heat {
        ui.label(format!(
            "error: mean {mean:.2}, max {max:.1} levels (16+ = yellow, cyan = coverage)"
        ));
    }
    let r = ui.checkbox(&mut view.nan_overlay, "NaN / out-of-range overlay");
    track(ui, "NaN overlay", r.rect);
    if let Some(n) = readout.nan_pixels {
        ui.label(format!("{n} pixels NaN, Inf or negative"));
    }
    measure_ui(ui, readout, actions);
    ui.horizontal(|ui| {
        actions.auto |= ui
            .button("auto")
            .on_hover_text("the measured cheapest scheme and tessellation within the budget")
            .clicked();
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
}

/// The "Measure this scene" button, its progress and its plot.
fn measure_ui(ui: &mut Ui, readout: &Readout, actions: &mut PanelActions) {
    let running = readout
        .measure
        .as_ref()
        .is_some_and(|m| m.progress.is_some());
    actions.measure |= ui
        .add_enabled(!running, egui::Button::new("Measure this scene"))
        .on_hover_text("GPU time and error against the f64 reference of every scheme (and tessellation) of this scene, at this size")
        .clicked();
    let Some(m) = &readout.measure else { return };
    if let Some((done, total)) = m.progress {
        let f = if total == 0 {
            0.0
        } else {
            done as f32 / total as f32
        };
        ui.add(egui::ProgressBar::new(f).text(format!("{done}/{total} rows")));
        return;
    }
    if let Some(e) = &m.error {
        ui.colored_label(egui::Color32::from_rgb(255, 90, 90), e);
        return;
    }
    ui.label(format!("{}: p99 error against GPU ms", m.label));
    measure_plot(ui, m);
}

fn measure_plot(ui: &mut Ui, m: &MeasureReadout) {
    use egui_plot::{Line, Plot, PlotPoints, Points};
    // Log axes by hand: log10 of both; 0.1 levels stands in for 0.
    let xy = |p: &MeasurePoint| [p.ms.max(1e-6).log10(), p.p99.max(0.1).log10()];
    Plot::new("measure")
        .height(160.0)
        .x_axis_label("log10 GPU ms")
        .y_axis_label("log10 p99 levels")
        .legend(egui_plot::Legend::default())
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
        .show(ui, |plot| {
            for &shading in Shading::ALL {
                let pts: Vec<[f64; 2]> = m
                    .points
                    .iter()
                    .filter(|p| p.shading == shading)
                    .map(xy)
                    .collect();
                plot.points(Points::new(shading.name(), PlotPoints::from(pts)).radius(3.0));
            }
            let front: Vec<[f64; 2]> = m.frontier.iter().map(|&i| xy(&m.points[i])).collect();
            plot.line(Line::new("frontier", PlotPoints::from(front)));
            let current: Vec<[f64; 2]> = m.points.iter().filter(|p| p.current).map(xy).collect();
            plot.points(
                Points::new("on screen", PlotPoints::from(current))
                    .radius(6.0)
                    .filled(false),
            );
        });
}

fn status_section(ui: &mut Ui, readout: &Readout) {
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
}

/// Draws the panel's contents into `ui`, editing `scene` in place. An edit
/// that leaves a valid scene invalid (egui's number fields accept typed
/// text such as "nan" or "1e40") is undone: the scene keeps its last valid
/// state, and the limits it is checked against are [`Scene::validate`]'s.
pub fn panel_ui(
    ui: &mut Ui,
    scene: &mut Scene,
    view: &mut ViewOptions,
    readout: &Readout,
) -> PanelActions {
    let previous = scene.clone();
    let mut actions = PanelActions::default();
    ui.heading("phong-lab");
    shading_section(ui, scene);
    material_section(ui, scene);
    lights_section(ui, scene);
    model_section(ui, scene, view, readout, &mut actions);
    cases_section(ui, readout, &mut actions);
    let accuracy = egui::CollapsingHeader::new("Accuracy")
        .show(ui, |ui| accuracy_body(ui, view, readout, &mut actions));
    track(ui, "Accuracy", accuracy.header_response.rect);
    view.accuracy_open = accuracy.body_returned.is_some();
    share_section(ui, view, readout, &mut actions);
    status_section(ui, readout);
    keep_valid(scene, previous);
    actions
}

/// The link of the whole state, and presets.
fn share_section(
    ui: &mut Ui,
    view: &mut ViewOptions,
    readout: &Readout,
    actions: &mut PanelActions,
) {
    egui::CollapsingHeader::new("Share").show(ui, |ui| {
        ui.horizontal(|ui| {
            actions.copy_link |= ui
                .button("Copy link")
                .on_hover_text("the whole scene as a link: scheme, material, lights, model, camera")
                .clicked();
            let shown: String = readout.link.chars().take(28).collect();
            let more = if readout.link.chars().count() > 28 {
                "…"
            } else {
                ""
            };
            ui.monospace(format!("#{shown}{more}"))
                .on_hover_text(&readout.link);
        });
        if let Some(note) = &readout.link_note {
            ui.label(note);
        }
        ui.horizontal(|ui| {
            if !cfg!(target_arch = "wasm32") {
                ui.add(egui::TextEdit::singleline(&mut view.preset_path).desired_width(150.0));
            }
            actions.save_preset |= ui.button("Save preset").clicked();
            actions.open_preset |= ui.button("Open preset").clicked();
        });
        ui.horizontal(|ui| {
            actions.save_image |= ui
                .button("Save image…")
                .on_hover_text("what the viewport shows, at its own pixels, as a PNG")
                .clicked();
            if !cfg!(target_arch = "wasm32") {
                ui.add(egui::TextEdit::singleline(&mut view.image_path).desired_width(110.0));
                actions.save_image_to_path |= ui.button("Save to path").clicked();
            }
        });
        if view.split || view.heatmap != HeatmapMode::Off || view.nan_overlay {
            ui.small("the image is the composite on screen (split halves, heat-map, overlay), without the labels");
        }
    });
}

/// Undoes this frame's edits if they left a valid scene invalid. (A scene
/// that came in invalid is left to the caller, so the panel never fights it.)
pub fn keep_valid(scene: &mut Scene, previous: Scene) {
    if scene.validate().is_err() && previous.validate().is_ok() {
        *scene = previous;
    }
}
