//! The Conventions section: what engines mean by "Phong", one switch each
//! (`model::conventions`), the two classic mistakes labelled as such, and
//! the shipped presets that set them the way an engine does
//! (`scene::presets`).

use super::*;

/// The collapsible "Conventions" section.
pub(super) struct ConventionsSection;

impl Section for ConventionsSection {
    fn show(&self, ui: &mut Ui, p: &mut PanelCtx<'_>) {
        ui.separator();
        let section = egui::CollapsingHeader::new("Conventions")
            .default_open(false)
            .show(ui, |ui| body(ui, p));
        track(ui, "Conventions", section.header_response.rect);
    }
}

fn body(ui: &mut Ui, p: &mut PanelCtx<'_>) {
    let presets = crate::scene::presets::PRESETS;
    egui::ComboBox::from_label("engine preset")
        .selected_text("pick one…")
        .show_ui(ui, |ui| {
            for (i, preset) in presets.iter().enumerate() {
                if ui.selectable_label(false, preset.title).clicked() {
                    p.actions.shipped_preset = Some(i);
                }
            }
        });
    let c = &mut p.scene.conventions;
    ui.checkbox(
        &mut c.srgb_output,
        "sRGB output (linear values encoded; three.js's default)",
    );
    ui.checkbox(
        &mut c.fresnel,
        "Fresnel: Schlick on k_s, on V·H (three.js's fit)",
    );
    let mut physical = c.physical_falloff.is_some();
    ui.horizontal(|ui| {
        ui.checkbox(&mut physical, "physical falloff 1/d², cutoff");
        let mut cutoff = c.physical_falloff.unwrap_or(0.0);
        ui.add_enabled(
            physical,
            egui::DragValue::new(&mut cutoff)
                .range(0.0..=1e6)
                .speed(0.5),
        )
        .on_hover_text("three.js's PointLight.distance: 0 is none");
        c.physical_falloff = physical.then_some(cutoff);
    });
    ui.small("Classic mistakes, for teaching (measured against the correct model):");
    ui.checkbox(
        &mut c.no_renormalize,
        "mistake: the interpolated normal not renormalized",
    );
    ui.checkbox(
        &mut c.model_matrix_normals,
        "mistake: normals by the model matrix, not its inverse transpose",
    );
}
