//! The model editor: your own model's WGSL typed in the panel, on the
//! desktop and in the browser, compiled a short moment after the last
//! keystroke (the app's `your_model::EDIT_PAUSE`). It starts from the
//! shipped textbook Phong.

use super::*;

/// The text the editor starts from: `examples/models/phong.wgsl`.
pub const START: &str = include_str!("../../../examples/models/phong.wgsl");

/// The collapsible "Your model (WGSL)" section.
pub(super) struct Editor;

impl Section for Editor {
    fn show(&self, ui: &mut Ui, p: &mut PanelCtx<'_>) {
        ui.separator();
        let section = egui::CollapsingHeader::new("Your model (WGSL)")
            .default_open(false)
            .show(ui, |ui| {
                ui.small("fn shade(p, n, eye, light, m) per light; docs/your-model.md");
                ui.horizontal(|ui| {
                    let open = ui.button("Open…");
                    track(ui, "Open model", open.rect);
                    p.actions.open_model_file |= open.clicked();
                    let save = ui.button("Save…");
                    track(ui, "Save model", save.rect);
                    p.actions.save_model_file |= save.clicked();
                });
                let r = ui.add(
                    egui::TextEdit::multiline(&mut p.view.model_text)
                        .code_editor()
                        .desired_rows(14)
                        .desired_width(f32::INFINITY),
                );
                p.actions.model_edited |= r.changed();
                track(ui, "model editor", r.rect);
                if let Some(e) = &p.readout.model_error {
                    ui.colored_label(egui::Color32::from_rgb(230, 80, 80), e);
                } else if p.readout.your_model.is_some() {
                    ui.small("compiled: pick \"your model\" under specular");
                }
            });
        track(ui, "Your model", section.header_response.rect);
    }
}
