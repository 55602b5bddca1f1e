//! The scene's own sections: interpolation, material, lights.

use super::*;

pub(super) fn shading_section(ui: &mut Ui, scene: &mut Scene) {
    ui.separator();
    ui.label("Interpolation");
    ui.horizontal(|ui| {
        for &s in Shading::ALL {
            let name = s.title();
            let r = ui.selectable_value(&mut scene.shading, s, name);
            track(ui, name, r.rect);
        }
    });
    let r = egui::ComboBox::from_label("shows")
        .selected_text(scene.view.title())
        .show_ui(ui, |ui| {
            for &v in crate::model::views::TermView::ALL {
                ui.selectable_value(&mut scene.view, v, v.title());
            }
        });
    track(ui, "view", r.response.rect);
    r.response.on_hover_text(
        "a term alone (the term switches), or a quantity as colour: the normal in view \
         space, N·L or the lobe's cosine of the first light; quantities are per fragment \
         (under Gouraud too)",
    );
}

pub(super) fn material_section(ui: &mut Ui, scene: &mut Scene, yours: Option<&UserChoice>) {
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
    model_picker(ui, scene, yours);
    ui.horizontal(|ui| {
        ui.checkbox(&mut scene.terms.ambient, "ambient");
        ui.checkbox(&mut scene.terms.diffuse, "diffuse");
        ui.checkbox(&mut scene.terms.specular, "specular");
    });
    ui.checkbox(&mut scene.double_sided, "all double-sided")
        .on_hover_text(
            "On: every face is lit from both sides. Off: back faces are culled, \
             except where a file's material says doubleSided.",
        );
}

/// The model: a built-in lobe (every registered one), or your own model
/// where one is loaded, with its `@param` sliders.
fn model_picker(ui: &mut Ui, scene: &mut Scene, yours: Option<&UserChoice>) {
    let label = |u: &UserChoice| format!("your model ({})", u.model.name);
    let selected = scene
        .user
        .as_ref()
        .map_or_else(|| scene.material.specular.title().to_string(), label);
    egui::ComboBox::from_label("specular")
        .selected_text(selected)
        .show_ui(ui, |ui| {
            for &m in Lobe::ALL {
                let on = scene.user.is_none() && scene.material.specular == m;
                let r = ui.selectable_label(on, m.title());
                if r.clicked() {
                    scene.material.specular = m;
                    scene.user = None;
                }
                track(ui, m.title(), r.rect);
            }
            if let Some(y) = yours {
                let on = scene
                    .user
                    .as_ref()
                    .is_some_and(|u| u.model.hash == y.model.hash);
                if ui.selectable_label(on, label(y)).clicked() {
                    scene.user = Some(y.clone());
                }
            }
        });
    match &mut scene.user {
        Some(u) => {
            for (p, v) in u.model.params.iter().zip(&mut u.values) {
                ui.add(egui::Slider::new(v, p.min..=p.max).text(&p.name));
            }
            // What the heat-map's f64 reference (and the split's built-in
            // half) is: the lobe your model is compared with.
            egui::ComboBox::from_label("compared with")
                .selected_text(scene.material.specular.title())
                .show_ui(ui, |ui| {
                    for &m in Lobe::ALL {
                        ui.selectable_value(&mut scene.material.specular, m, m.title());
                    }
                });
        }
        None => {
            normalization_switch(ui, &mut scene.material.specular);
            if !scene.material.specular.note().is_empty() {
                ui.small(scene.material.specular.note());
            }
        }
    }
}

/// The normalization switch: the lobe's other form (`Lobe::normalized`),
/// greyed out where it has none.
fn normalization_switch(ui: &mut Ui, lobe: &mut Lobe) {
    let mut on = lobe.is_normalized();
    let other = lobe.normalized(!on);
    let r = ui
        .add_enabled(
            other.is_some(),
            egui::Checkbox::new(&mut on, "energy-normalized"),
        )
        .on_hover_text("the same lobe with its normalization constant and N·L, or without")
        .on_disabled_hover_text("this lobe has no other form");
    if r.changed()
        && let Some(l) = other
    {
        *lobe = l;
    }
}

/// One light's kind, colour and vector; returns whether "remove" was clicked.
pub(super) fn light_row(ui: &mut Ui, i: usize, light: &mut Light) -> bool {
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

pub(super) fn lights_section(ui: &mut Ui, scene: &mut Scene) {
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

pub(super) fn attenuation_row(ui: &mut Ui, attenuation: &mut Attenuation) {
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

/// Flat, Gouraud or Phong.
pub(super) struct Interpolation;

impl Section for Interpolation {
    fn show(&self, ui: &mut Ui, p: &mut PanelCtx<'_>) {
        shading_section(ui, p.scene);
    }
}

/// k_a, k_d, k_s, n, the lobe, the term switches.
pub(super) struct Material;

impl Section for Material {
    fn show(&self, ui: &mut Ui, p: &mut PanelCtx<'_>) {
        material_section(ui, p.scene, p.readout.your_model.as_ref());
    }
}

/// I_a, the lights, attenuation.
pub(super) struct Lights;

impl Section for Lights {
    fn show(&self, ui: &mut Ui, p: &mut PanelCtx<'_>) {
        lights_section(ui, p.scene);
    }
}
