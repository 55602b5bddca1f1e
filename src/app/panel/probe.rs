//! The Probe section: the probe tool's switch, and the probed pixel's
//! steps, the GPU's beside the f64 model's (`bench::probe::Probe::rows`,
//! the same rows `phong-lab probe` prints). The vectors' colours are
//! declared here once, for the rows and the viewport's arrows.

use super::*;

/// A vector the probe shows, with its colour in the rows and the arrows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Vector {
    /// The normal used.
    N,
    /// Towards a light.
    L,
    /// Towards the eye.
    V,
    /// R or H, the lobe's vector.
    Lobe,
}

impl Vector {
    /// Every vector, in the order they are drawn.
    pub const ALL: [Vector; 4] = [Vector::N, Vector::L, Vector::V, Vector::Lobe];

    /// Its colour.
    pub fn color(self) -> egui::Color32 {
        match self {
            Vector::N => egui::Color32::from_rgb(80, 220, 120),
            Vector::L => egui::Color32::from_rgb(255, 210, 60),
            Vector::V => egui::Color32::from_rgb(80, 200, 255),
            Vector::Lobe => egui::Color32::from_rgb(255, 90, 220),
        }
    }

    /// The vector a row of the report names, if it names one.
    fn of_row(name: &str) -> Option<Vector> {
        match name.trim() {
            "N (renormalized)" => Some(Vector::N),
            "L" => Some(Vector::L),
            "V" => Some(Vector::V),
            "R" | "H" => Some(Vector::Lobe),
            _ => None,
        }
    }
}

/// The collapsible "Probe" section.
pub(super) struct ProbeSection;

impl Section for ProbeSection {
    fn show(&self, ui: &mut Ui, p: &mut PanelCtx<'_>) {
        ui.separator();
        let section = egui::CollapsingHeader::new("Probe")
            .default_open(false)
            .show(ui, |ui| {
                body(ui, p);
                ui.separator();
                super::lobe::lobe_plot(ui, p);
            });
        track(ui, "Probe", section.header_response.rect);
    }
}

fn body(ui: &mut Ui, p: &mut PanelCtx<'_>) {
    let tool = ui.checkbox(&mut p.view.probe_tool, "probe tool: click a pixel");
    track(ui, "probe tool", tool.rect);
    ui.small("(or Alt+click with it off; dragging still orbits)");
    ui.checkbox(
        &mut p.view.probe_arrows,
        "draw N, L, V and R/H at the point",
    );
    ui.checkbox(&mut p.view.picture_arrows, "...and in saved images");
    let g = ui.checkbox(
        &mut p.view.light_gizmos,
        "light gizmos: drag a light in the viewport",
    );
    track(ui, "light gizmos", g.rect);
    ui.horizontal(|ui| {
        let h = ui.checkbox(&mut p.view.highlight_tool, "highlight here: a click moves");
        track(ui, "highlight here", h.rect);
        let lights = p.scene.lights.len().max(1);
        p.view.highlight_light = p.view.highlight_light.min(lights - 1);
        egui::ComboBox::new("highlight light", "light")
            .selected_text(format!("{}", p.view.highlight_light + 1))
            .show_ui(ui, |ui| {
                for i in 0..lights {
                    ui.selectable_value(&mut p.view.highlight_light, i, format!("{}", i + 1));
                }
            });
    });
    if p.readout.probing {
        ui.small("probing…");
    }
    let Some(probe) = &p.readout.probe else {
        ui.small("no pixel probed yet");
        return;
    };
    ui.add(egui::Label::new(probe.heading()).wrap());
    if let Some(why) = probe.missing() {
        ui.label(why);
        return;
    }
    // A step, then its GPU and f64 values under it: narrow enough for the panel.
    for r in probe.rows() {
        let name = egui::RichText::new(&r.name).strong();
        match Vector::of_row(&r.name) {
            Some(v) => ui.label(name.color(v.color())),
            None => ui.label(name),
        };
        if r.gpu.is_empty() {
            continue;
        }
        let mono = |t: String| egui::RichText::new(t).monospace().small();
        ui.label(mono(format!("  GPU {}", r.gpu)));
        ui.label(mono(format!("  f64 {}", r.reference)));
        ui.label(mono(format!("  difference {}", r.diff)));
    }
    for n in probe.notes() {
        ui.add(egui::Label::new(egui::RichText::new(n).small()).wrap());
    }
}
