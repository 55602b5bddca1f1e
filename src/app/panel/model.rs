//! The model picker, opening files, and the hard cases.

use super::*;

/// The model picker: the procedural models, then the viewer's list of files.
pub(super) fn model_picker(
    ui: &mut Ui,
    scene: &mut Scene,
    readout: &Readout,
    actions: &mut PanelActions,
) {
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

pub(super) fn open_row(ui: &mut Ui, view: &mut ViewOptions, actions: &mut PanelActions) {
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
        let label = ui.label("or a path");
        let field = ui
            .add(
                egui::TextEdit::singleline(&mut view.open_path)
                    .hint_text(".gltf / .glb")
                    .desired_width(120.0),
            )
            .labelled_by(label.id);
        let enter = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
        actions.open_path |= ui.button("Open").clicked() || enter;
    });
    #[cfg(target_arch = "wasm32")]
    let _ = view;
}

pub(super) fn model_section(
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

pub(super) fn cases_section(ui: &mut Ui, readout: &Readout, actions: &mut PanelActions) {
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

/// The model picker and opening files.
pub(super) struct Model;

impl Section for Model {
    fn show(&self, ui: &mut Ui, p: &mut PanelCtx<'_>) {
        model_section(ui, p.scene, p.view, p.readout, p.actions);
    }
}

/// "Reset to seed" and the hard cases.
pub(super) struct Cases;

impl Section for Cases {
    fn show(&self, ui: &mut Ui, p: &mut PanelCtx<'_>) {
        cases_section(ui, p.readout, p.actions);
    }
}
