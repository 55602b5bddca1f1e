//! The side panel: every parameter of the scene, edited in place.
//!
//! The panel holds no copy of the scene: each widget edits the [`Scene`]
//! directly, within the bounds in [`crate::scene::limits`], and an edit that
//! leaves the scene invalid (a typed "nan", say) is undone. Kept apart from
//! the viewport so it can be tested headless on its own.

mod accuracy;
mod conventions;
pub mod editor;
pub mod grid;
mod lobe;
mod model;
pub mod probe;
mod scene;
mod share;
mod status;

use egui::Ui;
use glam::Vec3;

use crate::model::Lobe;
use crate::scene::limits::{MAX_COEFFICIENT, MAX_LIGHTS, MAX_SHININESS, MIN_SEGMENTS};
use crate::scene::user_model::UserChoice;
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
    /// Show the built-in lobe even where the scene draws your own model
    /// (the split "your model | built-in").
    pub builtin: bool,
}

impl Half {
    /// `scene` with this half's scheme and specular model.
    pub fn apply(self, scene: &Scene) -> Scene {
        let mut s = scene.clone();
        s.shading = self.shading;
        s.material.specular = self.specular;
        if self.builtin {
            s.user = None;
        }
        s
    }

    /// The label painted on the half: "Gouraud", or "Gouraud, Blinn-Phong
    /// (N·H)" for a lobe other than the default.
    pub fn label(self) -> String {
        let scheme = self.shading.title();
        if self.builtin {
            format!("{scheme}, {} (built-in)", self.specular.title())
        } else if self.specular == Lobe::default() {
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
    /// The model editor's text (`editor`).
    pub model_text: String,
    /// Whether the Accuracy section was open on the last frame (its plot
    /// needs frames; nothing else does).
    pub accuracy_open: bool,
    /// The preset file's path (desktop).
    pub preset_path: String,
    /// The picture's path (desktop; the dialog's fallback).
    pub image_path: String,
    /// The probe tool: a click on the viewport probes that pixel (Alt+click does anyway).
    pub probe_tool: bool,
    /// The probe's arrows drawn in the viewport.
    pub probe_arrows: bool,
    /// "Highlight here": a click on the viewport moves light `highlight_light`
    /// so that the highlight sits under the click.
    pub highlight_tool: bool,
    /// Which light "highlight here" moves.
    pub highlight_light: usize,
    /// The lobe plot's curves switched on (`lobe::curve_count` of them).
    pub lobe_shown: Vec<bool>,
    /// The lobe plot against the angle on a log scale.
    pub lobe_log: bool,
    /// The lights' gizmos drawn in the viewport, and dragged there.
    pub light_gizmos: bool,
    /// Saved images include the probe's arrows.
    pub picture_arrows: bool,
    /// The grid: 0 off, else 3, 4 or 6 panes (`grid::LAYOUTS`).
    pub grid: usize,
    /// Each pane's settings (`grid::MAX_PANES`; the first `grid` are shown).
    pub panes: Vec<grid::Pane>,
    /// With the grid on, what Share's link and image are of: `None` the
    /// whole grid, else that pane alone.
    pub share_pane: Option<usize>,
    /// The keyboard shortcuts' list is shown (`?`).
    pub shortcuts_shown: bool,
}

impl ViewOptions {
    /// The pane Share's link and image are of: `None` with the grid off or
    /// with the whole grid picked.
    pub fn shared_pane(&self) -> Option<usize> {
        self.share_pane.filter(|&i| i < self.grid)
    }
}

impl Default for ViewOptions {
    fn default() -> Self {
        ViewOptions {
            split: false,
            halves: [
                Half {
                    shading: Shading::Gouraud,
                    specular: Lobe::Phong,
                    builtin: false,
                },
                Half {
                    shading: Shading::Phong,
                    specular: Lobe::Phong,
                    builtin: false,
                },
            ],
            split_at: 0.5,
            heatmap: HeatmapMode::Off,
            nan_overlay: false,
            budget: 2.0,
            open_path: String::new(),
            smooth_normals: false,
            model_text: editor::START.to_string(),
            accuracy_open: false,
            preset_path: "phong-lab-preset.json".into(),
            image_path: "phong-lab.png".into(),
            probe_tool: false,
            probe_arrows: true,
            highlight_tool: false,
            highlight_light: 0,
            // Phong and Blinn-Phong at n, and Blinn-Phong at 4n.
            lobe_shown: (0..lobe::curve_count())
                .map(|i| i < 2 || i == lobe::curve_count() - 1)
                .collect(),
            lobe_log: false,
            shortcuts_shown: false,
            light_gizmos: true,
            picture_arrows: false,
            grid: 0,
            panes: grid::default_panes(),
            share_pane: None,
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
    /// The model editor's text changed.
    pub model_edited: bool,
    /// The editor's "Open…": a model file, shown, and watched on the desktop.
    pub open_model_file: bool,
    /// The editor's "Save…": its text to a file (a download in the browser).
    pub save_model_file: bool,
    /// A shipped engine preset was picked (its index in `scene::presets::PRESETS`).
    pub shipped_preset: Option<usize>,
    /// "Measure this grid" was clicked.
    pub measure_grid: bool,
}

/// One measured configuration, for the plot.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasurePoint {
    /// Its scheme.
    pub shading: Shading,
    /// Its tessellation (0 for the seed and files).
    pub segments: u32,
    /// Drawn with your model (else the built-in lobe).
    pub yours: bool,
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
    /// Your own model as last loaded (`view --model`, the editor), which
    /// the specular picker offers beside the built-in lobes.
    pub your_model: Option<crate::scene::user_model::UserChoice>,
    /// Why the editor's last text did not compile (file:line:col: …).
    pub model_error: Option<String>,
    /// The last probe's report, and whether a newer one is on its way.
    pub probe: Option<crate::bench::probe::Probe>,
    /// A probe is under way.
    pub probing: bool,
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
    "Your model",
    "model editor",
    "grid 4",
    "Measure this grid",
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
    help_row(ui, view);
    let mut p = PanelCtx {
        scene,
        view,
        readout,
        actions: &mut actions,
    };
    for section in SECTIONS {
        section.show(ui, &mut p);
    }
    keep_valid(scene, previous);
    actions
}

/// The title, and beside it the shortcuts' list (for touch screens too), and in the
/// browser the site's docs and egui's speech of what has focus (the web has
/// no AccessKit: docs/viewer.md, "Accessibility").
fn help_row(ui: &mut Ui, view: &mut ViewOptions) {
    ui.horizontal(|ui| {
        ui.heading("phong-lab");
        if ui
            .small_button("Keyboard shortcuts (?)")
            .on_hover_text("every key the viewer answers to")
            .clicked()
        {
            view.shortcuts_shown = !view.shortcuts_shown;
        }
    });
    #[cfg(target_arch = "wasm32")]
    ui.horizontal(|ui| {
        {
            // The site's docs, relative to the page (scripts/site.sh puts the
            // viewer in app/ beside docs/).
            ui.add(
                egui::Hyperlink::from_label_and_url("Docs", "../docs/index.html")
                    .open_in_new_tab(true),
            );
            let mut speak = ui.ctx().options(|o| o.screen_reader);
            if ui
                .checkbox(&mut speak, "Speak")
                .on_hover_text("read out each widget as it gets focus or is clicked")
                .changed()
            {
                ui.ctx().options_mut(|o| o.screen_reader = speak);
            }
        }
    });
}

/// What a panel section reads and edits: the scene in place, the view
/// options, the read-only facts, and the actions it asks of the viewer.
pub struct PanelCtx<'a> {
    /// The one scene.
    pub scene: &'a mut Scene,
    /// How the viewport shows it.
    pub view: &'a mut ViewOptions,
    /// Facts to display.
    pub readout: &'a Readout,
    /// Requests beyond parameter edits.
    pub actions: &'a mut PanelActions,
}

/// One section of the side panel. Adding one is a file beside this one and
/// a line in [`SECTIONS`].
pub trait Section: Sync {
    /// Draws the section.
    fn show(&self, ui: &mut Ui, p: &mut PanelCtx<'_>);
}

/// The sections, top to bottom: the panel's one registry.
pub const SECTIONS: &[&dyn Section] = &[
    &scene::Interpolation,
    &scene::Material,
    &scene::Lights,
    &model::Model,
    &model::Cases,
    &editor::Editor,
    &conventions::ConventionsSection,
    &probe::ProbeSection,
    &accuracy::Accuracy,
    &share::Share,
    &status::Status,
];

/// Undoes this frame's edits if they left a valid scene invalid. (A scene
/// that came in invalid is left to the caller, so the panel never fights it.)
pub fn keep_valid(scene: &mut Scene, previous: Scene) {
    if scene.validate().is_err() && previous.validate().is_ok() {
        *scene = previous;
    }
}
