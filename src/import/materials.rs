//! Materials and lights: base colour, `KHR_materials_specular`'s k_s,
//! `KHR_lights_punctual` lights in world space.

use super::*;

/// k_s from a primitive's `KHR_materials_specular` (factor × colour), if usable.
pub(super) fn specular_of(prim: &gltf::Primitive) -> Option<Vec3> {
    let s = prim.material().specular()?;
    let c = Vec3::from_array(s.specular_color_factor()) * s.specular_factor();
    (c.is_finite() && c.min_element() >= 0.0).then_some(c)
}

/// A light as the file gives it: kind, vector, colour, photometric intensity.
pub(super) type RawLight = (LightKind, Vec3, Vec3, f32);

/// A `KHR_lights_punctual` light placed by its node's world transform.
pub(super) fn raw_light(light: &gltf::khr_lights_punctual::Light, world: Mat4) -> Option<RawLight> {
    let color = Vec3::from_array(light.color());
    let intensity = light.intensity();
    if !(color.is_finite() && intensity.is_finite() && intensity >= 0.0) {
        return None;
    }
    Some(match light.kind() {
        gltf::khr_lights_punctual::Kind::Directional => {
            // A directional light shines along its node's −Z: towards it is +Z.
            // Under a zero scale it has no direction and lights nothing: dropped.
            let towards = world.transform_vector3(Vec3::Z).normalize_or_zero();
            if towards == Vec3::ZERO {
                return None;
            }
            (LightKind::Directional, towards, color, intensity)
        }
        // Spot lights are treated as point lights (no cone in the model).
        _ => (
            LightKind::Point,
            world.transform_point3(Vec3::ZERO),
            color,
            intensity,
        ),
    })
}

/// The file's lights with intensities scaled so the brightest has the
/// seed's I_p, keeping their ratios; at most `MAX_LIGHTS`.
pub(super) fn scale_lights(raw: Vec<RawLight>) -> Vec<Light> {
    let brightest = raw.iter().map(|l| l.3).fold(0.0f32, f32::max);
    raw.into_iter()
        .take(crate::scene::MAX_LIGHTS)
        .map(|(kind, vector, color, intensity)| Light {
            kind,
            vector,
            color,
            intensity: if brightest > 0.0 {
                crate::scene::seed::LIGHT_INTENSITY * intensity / brightest
            } else {
                0.0
            },
        })
        .collect()
}

/// The primitive's base colour factor (non-negative; white if unusable).
pub(super) fn base_color(prim: &gltf::Primitive) -> Vec3 {
    let base = Vec3::from_slice(&prim.material().pbr_metallic_roughness().base_color_factor()[..3]);
    if base.is_finite() {
        base.max(Vec3::ZERO)
    } else {
        Vec3::ONE
    }
}
