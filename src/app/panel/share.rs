//! The Share section: the link, presets, pictures.

use super::*;

/// The link of the whole state, and presets.
pub(super) fn share_section(
    ui: &mut Ui,
    view: &mut ViewOptions,
    readout: &Readout,
    actions: &mut PanelActions,
) {
    egui::CollapsingHeader::new("Share").show(ui, |ui| {
        if view.grid > 0 {
            share_pane_ui(ui, view);
        }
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

/// With the grid on: whether the link and the image are of the whole grid or of one pane.
fn share_pane_ui(ui: &mut Ui, view: &mut ViewOptions) {
    view.share_pane = view.shared_pane();
    let title = |p: Option<usize>| match p {
        None => "the whole grid".to_string(),
        Some(i) => format!("pane {} alone", i + 1),
    };
    ui.horizontal(|ui| {
        ui.label("link and image of");
        egui::ComboBox::new("share pane", "")
            .selected_text(title(view.share_pane))
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut view.share_pane, None, title(None));
                for i in 0..view.grid {
                    ui.selectable_value(&mut view.share_pane, Some(i), title(Some(i)));
                }
            });
    });
}

/// Links, presets and pictures.
pub(super) struct Share;

impl Section for Share {
    fn show(&self, ui: &mut Ui, p: &mut PanelCtx<'_>) {
        share_section(ui, p.view, p.readout, p.actions);
    }
}
