//! Feature-key derivation: what a scene needs compiled, derived from the
//! scene alone. Scene → feature key is the first step of the one path to a
//! frame (key → pipeline → pass).

use super::shader::{FeatureKey, MAX_LIGHTS, Program, Specialization};
use crate::scene::{LightKind, Scene};

/// What a pipeline is built for: the scene's features and the target format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// What the shader computes.
    pub features: FeatureKey,
    /// The colour target's format.
    pub format: wgpu::TextureFormat,
}

/// The feature key a scene needs under `program`.
pub fn feature_key(scene: &Scene, program: Program) -> FeatureKey {
    let terms = scene.active_terms();
    let count = |kind| {
        scene
            .lights
            .iter()
            .filter(|l| l.kind == kind)
            .count()
            .min(MAX_LIGHTS) as u8
    };
    let point_lights = count(LightKind::Point);
    let directional_lights = count(LightKind::Directional).min(MAX_LIGHTS as u8 - point_lights);
    FeatureKey {
        program,
        point_lights,
        directional_lights,
        ambient: terms.ambient,
        diffuse: terms.diffuse,
        specular: terms.specular,
        attenuation: scene.attenuation.coefficients().is_some() && point_lights > 0,
        vertex_colors: scene.uses_vertex_colors(),
        double_sided: scene.double_sided,
        mirrored: scene.mirrored(),
        unclamped: false,
    }
}

/// The key under which a pipeline is cached: features a variant ignores
/// are normalized away, so that, e.g., every lighting setup shares the one uber pipeline.
pub fn cache_key(mut k: FeatureKey, mode: Specialization) -> FeatureKey {
    if k.program == Program::Floor {
        // The floor reads positions alone: no colour buffer either.
        k.vertex_colors = false;
    }
    if k.program == Program::Floor || mode == Specialization::Uber {
        k.point_lights = 0;
        k.directional_lights = 0;
        k.ambient = false;
        k.diffuse = false;
        k.specular = false;
        k.attenuation = false;
    }
    k
}

impl PipelineKey {
    /// The key for `features` under `mode` and a target of `format`, with the
    /// features that variant ignores normalized away.
    pub fn new(features: FeatureKey, mode: Specialization, format: wgpu::TextureFormat) -> Self {
        PipelineKey {
            features: cache_key(features, mode),
            format,
        }
    }

    /// The key `scene` needs under `program`, `mode` and `format`.
    pub fn of_scene(
        scene: &Scene,
        program: Program,
        mode: Specialization,
        format: wgpu::TextureFormat,
    ) -> Self {
        Self::new(feature_key(scene, program), mode, format)
    }
}
