//! The status lines at the bottom: frame time, the adapter, the variants.

use super::*;

pub(super) fn status_section(ui: &mut Ui, readout: &Readout) {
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

/// The status lines.
pub(super) struct Status;

impl Section for Status {
    fn show(&self, ui: &mut Ui, p: &mut PanelCtx<'_>) {
        status_section(ui, p.readout);
    }
}
