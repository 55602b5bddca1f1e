//! What the image shows: the model, one of its terms alone, or one of the
//! quantities it is made of, as colour. One name per view, for the panel,
//! `--view`, links and presets. The terms go through the term switches;
//! the quantities through the probe variant's record (`shaders/probe.wgsl`)
//! on the GPU and [`TermView::of_steps`] in f64.

use glam::{DMat3, DVec3};

use super::Terms;
use super::probe::Steps;

crate::named_enum! {
    /// What the image shows.
    #[derive(Default)]
    pub enum TermView: "view" {
        /// The model: every term switched on.
        #[default]
        Model = ("model", "the model"),
        /// I_a·k_a alone.
        Ambient = ("ambient", "ambient only"),
        /// The diffuse term alone.
        Diffuse = ("diffuse", "diffuse only"),
        /// The specular term alone.
        Specular = ("specular", "specular only"),
        /// The normal as colour, in view space (x right, y up, z towards you): 0.5·N + 0.5.
        Normal = ("normal", "normal as colour"),
        /// max(N·L, 0) of the first light, as grey.
        NDotL = ("n-dot-l", "N·L as grey"),
        /// The lobe's cosine, R·V or N·H, clamped to [0, 1], of the first light, as grey.
        Cosine = ("cosine", "R·V or N·H as grey"),
    }
}

impl TermView {
    /// The terms this view lets through (all of them for the model and the quantities).
    pub fn terms(self) -> Terms {
        let only = |ambient, diffuse, specular| Terms {
            ambient,
            diffuse,
            specular,
        };
        match self {
            TermView::Ambient => only(true, false, false),
            TermView::Diffuse => only(false, true, false),
            TermView::Specular => only(false, false, true),
            _ => Terms::ALL,
        }
    }

    /// Whether it shows a quantity rather than the model's value.
    pub fn quantity(self) -> bool {
        matches!(self, TermView::Normal | TermView::NDotL | TermView::Cosine)
    }

    /// The quantity at a point with these steps (the first light's, where
    /// it takes a light), or `None` for the model and its terms.
    /// `view_from_world` turns the normal into view space.
    pub fn of_steps(self, s: &Steps, view_from_world: DMat3) -> Option<DVec3> {
        let first = s.lights.first();
        match self {
            TermView::Normal => Some((view_from_world * s.normal) * 0.5 + 0.5),
            TermView::NDotL => Some(DVec3::splat(first.map_or(0.0, |l| l.n_dot_l.max(0.0)))),
            TermView::Cosine => Some(DVec3::splat(
                first.map_or(0.0, |l| l.cosine.clamp(0.0, 1.0)),
            )),
            _ => None,
        }
    }
}
