//! Feature-key derivation: what a scene needs compiled, derived from the
//! scene alone. Scene → feature key is the first step of the one path to a
//! frame (key → pipeline → pass).

use super::shader::{ConventionKey, FeatureKey, MAX_LIGHTS, Program, Specialization, UserKey};
use crate::model::Lobe;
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
    // A quantity is read per fragment, from the probe variant's record:
    // under Gouraud too (whose fragment has only its colour).
    let quantity = scene.view.quantity();
    let program = match program {
        Program::Shaded(crate::scene::Shading::Gouraud) if quantity => {
            Program::Shaded(crate::scene::Shading::Phong)
        }
        p => p,
    };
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
    // A user's model is the whole per-light model: no lab diffuse or lobe.
    let user = scene.user.as_ref().map(|u| UserKey {
        spliced: u.model.spliced,
        ambient: u.model.has_ambient,
        setter: u.model.setter,
    });
    let lab = user.is_none();
    FeatureKey {
        program,
        point_lights,
        directional_lights,
        ambient: terms.ambient,
        diffuse: terms.diffuse && lab,
        specular: terms.specular && lab,
        // Without a specular term no lobe is compiled: one key for all
        // (but the quantity views show the lobe's own cosine).
        lobe: if (terms.specular && lab) || quantity {
            scene.material.specular
        } else {
            Lobe::default()
        },
        // Physical falloff replaces the classic attenuation.
        attenuation: scene.attenuation.coefficients().is_some()
            && point_lights > 0
            && scene.conventions.physical_falloff.is_none(),
        vertex_colors: scene.uses_vertex_colors(),
        textured: scene.uses_texture(),
        double_sided: scene.double_sided,
        mirrored: scene.mirrored(),
        unclamped: false,
        user,
        probe: quantity,
        conventions: {
            let c = scene.conventions;
            ConventionKey {
                srgb_output: c.srgb_output,
                fresnel: c.fresnel && terms.specular && lab,
                physical_falloff: c.physical_falloff.is_some() && point_lights > 0,
                no_renormalize: c.no_renormalize,
                model_matrix_normals: c.model_matrix_normals,
            }
        },
    }
}

/// The key under which a pipeline is cached: features a variant ignores
/// are normalized away, so that, e.g., every lighting setup shares the one uber pipeline.
pub fn cache_key(mut k: FeatureKey, mode: Specialization) -> FeatureKey {
    if !k.specular && !k.probe {
        // No specular term, no lobe: one key for every lobe, as feature_key
        // makes it (the probe variant records the lobe's cosine either way).
        k.lobe = Lobe::default();
    }
    if k.program == Program::Floor {
        // The floor reads positions alone: no colour buffer or texture either.
        k.vertex_colors = false;
        k.textured = false;
        k.user = None;
    }
    if k.program == Program::Floor || mode == Specialization::Uber {
        k.point_lights = 0;
        k.directional_lights = 0;
        k.ambient = false;
        k.diffuse = false;
        k.specular = false;
        k.lobe = Lobe::default();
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Attenuation, Light};
    use glam::Vec3;

    fn with_lights(points: usize, directionals: usize) -> Scene {
        let mut s = Scene::seed();
        s.lights = (0..points)
            .map(|_| Light::point(Vec3::X, Vec3::ONE))
            .collect();
        s.lights
            .extend((0..directionals).map(|_| Light::directional(Vec3::Y, Vec3::ONE)));
        s
    }

    fn key(s: &Scene) -> FeatureKey {
        feature_key(s, Program::Shaded(s.shading))
    }

    #[test]
    fn light_counts_are_per_kind_and_point_lights_come_first_under_the_cap() {
        let k = key(&with_lights(2, 1));
        assert_eq!((k.point_lights, k.directional_lights), (2, 1));
        // 12 point lights leave room for 4 of 6 directional ones (16 in all).
        let k = key(&with_lights(12, 6));
        assert_eq!((k.point_lights, k.directional_lights), (12, 4));
    }

    #[test]
    fn attenuation_is_compiled_in_only_when_on_and_a_point_light_exists() {
        let mut s = with_lights(1, 0);
        assert!(!key(&s).attenuation, "off");
        s.attenuation = Attenuation::from_coefficients([0.01, 0.001]);
        assert!(key(&s).attenuation, "on, with a point light");
        let mut d = with_lights(0, 1);
        d.attenuation = s.attenuation;
        assert!(!key(&d).attenuation, "on, but only a directional light");
    }

    #[test]
    fn the_cache_key_keeps_what_a_variant_compiles_and_drops_the_rest() {
        let mut k = key(&with_lights(2, 1));
        k.vertex_colors = true;
        let spec = cache_key(k, Specialization::Specialized);
        assert_eq!(spec, k, "a specialized scheme keeps every feature");
        // Without a specular term the lobe is not compiled: one key for all
        // lobes, as feature_key makes it (the build-ahead's k_s-off key).
        let off = |lobe| FeatureKey {
            specular: false,
            lobe,
            ..k
        };
        assert_eq!(
            cache_key(off(Lobe::Blinn), Specialization::Specialized),
            cache_key(off(Lobe::Phong), Specialization::Specialized)
        );
        let uber = cache_key(k, Specialization::Uber);
        assert_eq!(
            (uber.point_lights, uber.specular, uber.vertex_colors),
            (0, false, true)
        );
        let floor = cache_key(
            FeatureKey {
                program: Program::Floor,
                ..k
            },
            Specialization::Specialized,
        );
        assert_eq!(
            (floor.point_lights, floor.diffuse, floor.vertex_colors),
            (0, false, false)
        );
    }
}
