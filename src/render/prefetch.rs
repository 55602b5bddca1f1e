//! Which pipelines are built ahead of a key: the keys one panel edit away.
//! It lives beside the pipeline cache it fills (`Renderer::prebuild`); the
//! viewer and the bench's hitch measurement both call it.

use super::PipelineKey;
use super::shader::{FeatureKey, MAX_LIGHTS, Program, Specialization};
use crate::model::Lobe;
use crate::scene::Shading;

/// The keys one panel edit away from `key`: k_s switched on or off, the
/// other specular lobes, the two other schemes, one point light more, attenuation switched. The viewer
/// builds these ahead so that such an edit finds its pipeline ready.
pub fn neighbours(key: PipelineKey, mode: Specialization) -> Vec<PipelineKey> {
    let f = key.features;
    let Program::Shaded(shading) = f.program else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut push = |g: FeatureKey| {
        let k = PipelineKey::new(g, mode, key.format);
        if k != key && !out.contains(&k) {
            out.push(k);
        }
    };
    push(FeatureKey {
        specular: !f.specular,
        ..f
    });
    if f.specular {
        for &lobe in Lobe::ALL {
            push(FeatureKey { lobe, ..f });
        }
    }
    for &s in Shading::ALL {
        if s != shading {
            push(FeatureKey {
                program: Program::Shaded(s),
                ..f
            });
        }
    }
    if usize::from(f.point_lights) + usize::from(f.directional_lights) < MAX_LIGHTS {
        push(FeatureKey {
            point_lights: f.point_lights + 1,
            ..f
        });
    }
    if f.point_lights > 0 {
        push(FeatureKey {
            attenuation: !f.attenuation,
            ..f
        });
    }
    out
}
