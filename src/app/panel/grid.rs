//! The grid: 3, 4 or 6 panes of the same scene and camera, each with its own
//! scheme, lobe and conventions (the two-way split is the 2-pane case, with
//! its divider). Each pane's caption holds its settings and its error
//! against the f64 reference, where the scene has one (`app/grid.rs`).

use super::*;
use crate::model::conventions::Conventions;

crate::named_enum! {
    /// The conventions a pane draws with.
    #[derive(Default)]
    pub enum PaneConventions: "pane conventions" {
        /// The panel's.
        #[default]
        Scene = ("scene", "the panel's conventions"),
        /// None: the seed's.
        Seed = ("seed", "the seed's (none)"),
        /// three.js's output: sRGB, Fresnel, its lobe.
        Threejs = ("threejs", "three.js: sRGB, Fresnel, its lobe"),
        /// The mistake: the interpolated normal not renormalized.
        NoRenormalize = ("no-renormalize", "mistake: not renormalized"),
        /// The mistake: normals by the model matrix.
        ModelMatrixNormals = ("model-matrix-normals", "mistake: model-matrix normals"),
    }
}

/// One pane's settings: the rest of the scene is the panel's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Pane {
    /// The interpolation scheme.
    pub shading: Shading,
    /// The specular lobe.
    pub specular: Lobe,
    /// The conventions.
    pub conventions: PaneConventions,
}

impl Pane {
    /// `scene` with this pane's settings.
    pub fn apply(self, scene: &Scene) -> Scene {
        let mut s = scene.clone();
        s.shading = self.shading;
        s.material.specular = self.specular;
        let c = &mut s.conventions;
        match self.conventions {
            PaneConventions::Scene => {}
            PaneConventions::Seed => *c = Conventions::default(),
            PaneConventions::Threejs => {
                // The panel's falloff stays: its lights are the panel's.
                *c = Conventions {
                    srgb_output: true,
                    fresnel: true,
                    physical_falloff: c.physical_falloff,
                    ..Conventions::default()
                };
                s.material.specular = Lobe::BlinnThreejs;
            }
            PaneConventions::NoRenormalize => c.no_renormalize = true,
            PaneConventions::ModelMatrixNormals => c.model_matrix_normals = true,
        }
        s
    }

    /// The caption's first line.
    pub fn label(self) -> String {
        let lobe = match self.conventions {
            PaneConventions::Threejs => Lobe::BlinnThreejs,
            _ => self.specular,
        };
        let mut out = format!("{}, {}", self.shading.title(), lobe.title());
        if self.conventions != PaneConventions::Scene {
            out.push_str(&format!("; {}", self.conventions.title()));
        }
        out
    }
}

/// The panes as a link's `gr` writes them: `scheme:lobe:conventions;…`.
pub fn encode(panes: &[Pane]) -> String {
    panes
        .iter()
        .map(|p| {
            format!(
                "{}:{}:{}",
                p.shading.name(),
                p.specular.name(),
                p.conventions.name()
            )
        })
        .collect::<Vec<_>>()
        .join(";")
}

/// Why a link's `gr` names no grid.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GridLinkError {
    /// A pane that is not three names.
    #[error("grid pane '{0}' is not scheme:lobe:conventions")]
    Shape(String),
    /// A name that names no value of its kind.
    #[error("grid pane '{pane}': no {what} '{name}'")]
    Name {
        /// The pane as written.
        pane: String,
        /// Which of its three names.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// Not 3, 4 or 6 panes.
    #[error("a grid of {0} panes: it has 3, 4 or 6")]
    Count(usize),
}

/// A link's `gr`: 3, 4 or 6 panes, each by its names.
pub fn decode(text: &str) -> Result<Vec<Pane>, GridLinkError> {
    let panes = text
        .split(';')
        .map(|p| {
            let parts: Vec<&str> = p.split(':').collect();
            let [s, l, c] = parts.as_slice() else {
                return Err(GridLinkError::Shape(p.to_string()));
            };
            let bad = |what, name: &str| GridLinkError::Name {
                pane: p.to_string(),
                what,
                name: name.to_string(),
            };
            Ok(Pane {
                shading: Shading::from_name(s).ok_or_else(|| bad("scheme", s))?,
                specular: Lobe::from_name(l).ok_or_else(|| bad("lobe", l))?,
                conventions: PaneConventions::from_name(c).ok_or_else(|| bad("conventions", c))?,
            })
        })
        .collect::<Result<Vec<_>, GridLinkError>>()?;
    if !LAYOUTS.iter().any(|(n, _)| *n == panes.len()) {
        return Err(GridLinkError::Count(panes.len()));
    }
    Ok(panes)
}

/// The most panes.
pub const MAX_PANES: usize = 6;

/// The grid's sizes: (panes, columns).
pub const LAYOUTS: [(usize, usize); 3] = [(3, 3), (4, 2), (6, 3)];

/// The default panes: the schemes, then the conventions that differ most.
pub fn default_panes() -> Vec<Pane> {
    let p = |shading, specular, conventions| Pane {
        shading,
        specular,
        conventions,
    };
    vec![
        p(Shading::Phong, Lobe::Phong, PaneConventions::Scene),
        p(Shading::Gouraud, Lobe::Phong, PaneConventions::Scene),
        p(Shading::Flat, Lobe::Phong, PaneConventions::Scene),
        p(Shading::Phong, Lobe::Blinn, PaneConventions::Scene),
        p(Shading::Phong, Lobe::Phong, PaneConventions::Threejs),
        p(Shading::Phong, Lobe::Phong, PaneConventions::NoRenormalize),
    ]
}

/// The grid's picker, under the split's.
pub(super) fn grid_ui(ui: &mut Ui, view: &mut ViewOptions, actions: &mut PanelActions) {
    ui.horizontal(|ui| {
        ui.label("grid");
        ui.selectable_value(&mut view.grid, 0, "off");
        for (n, _) in LAYOUTS {
            let r = ui.selectable_value(&mut view.grid, n, format!("{n}"));
            if n == 4 {
                track(ui, "grid 4", r.rect);
            }
        }
    });
    if view.grid == 0 {
        return;
    }
    let r = ui
        .button("Measure this grid")
        .on_hover_text(if cfg!(target_arch = "wasm32") {
            "each pane's frame time (with its read-back) against the first's, in rounds"
        } else {
            "each pane's GPU time against the first's, in the bench's interleaved rounds"
        });
    track(ui, "Measure this grid", r.rect);
    actions.measure_grid |= r.clicked();
    view.panes.resize(MAX_PANES, default_panes()[0]);
    for (i, pane) in view.panes.iter_mut().take(view.grid).enumerate() {
        ui.horizontal(|ui| {
            ui.label(format!("{}", i + 1));
            egui::ComboBox::new(("pane scheme", i), "")
                .selected_text(pane.shading.title())
                .show_ui(ui, |ui| {
                    for &s in Shading::ALL {
                        ui.selectable_value(&mut pane.shading, s, s.title());
                    }
                });
            egui::ComboBox::new(("pane lobe", i), "")
                .selected_text(pane.specular.title())
                .show_ui(ui, |ui| {
                    for &l in Lobe::ALL {
                        ui.selectable_value(&mut pane.specular, l, l.title());
                    }
                });
            egui::ComboBox::new(("pane conventions", i), "")
                .selected_text(pane.conventions.title())
                .show_ui(ui, |ui| {
                    for &c in PaneConventions::ALL {
                        ui.selectable_value(&mut pane.conventions, c, c.title());
                    }
                });
        });
    }
}
