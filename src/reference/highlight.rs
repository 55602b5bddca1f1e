//! "Highlight here": the light moved so that the mirror direction at a
//! surface point is the eye's, `L = reflect(−V, N)`. The point and its
//! normal are the f64 ray-cast's at the clicked pixel (the scheme's
//! normal: the face normal under Flat, the interpolated one otherwise); a
//! point light keeps its distance from the point, a directional light takes
//! the direction.

use glam::DVec3;

use super::raycast;
use crate::scene::{LightKind, Scene, Shading};

/// Why the highlight could not be placed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum HighlightError {
    /// The pixel shows no surface.
    #[error("pixel {0},{1} shows no surface: click on the model")]
    NoSurface(u32, u32),
    /// The scene has no such light.
    #[error("there is no light {0}: the scene has {1}")]
    NoLight(usize, usize),
    /// The surface faces away from the eye (N·V ≤ 0): no mirror direction reaches it.
    #[error("the surface at pixel {0},{1} faces away from the eye")]
    FacesAway(u32, u32),
    /// The moved light is outside the scene's limits.
    #[error("the light would move outside the limits: {0}")]
    Limits(#[from] crate::scene::SceneError),
}

/// `scene` with light `light` moved so that the highlight sits at pixel
/// `pixel` of the image at `size`.
pub fn highlight_here(
    scene: &Scene,
    size: (u32, u32),
    pixel: (u32, u32),
    light: usize,
) -> Result<Scene, HighlightError> {
    let count = scene.lights.len();
    if light >= count {
        return Err(HighlightError::NoLight(light, count));
    }
    let s = raycast::cast_pixel(scene, size.0, size.1, pixel.0, pixel.1)
        .ok_or(HighlightError::NoSurface(pixel.0, pixel.1))?;
    let n = match scene.shading {
        Shading::Flat => s.face_normal,
        Shading::Gouraud | Shading::Phong => s.normal,
    }
    .normalize_or_zero();
    let v = (scene.camera.eye.as_dvec3() - s.position).normalize_or_zero();
    let n_dot_v = n.dot(v);
    if n_dot_v <= 0.0 {
        return Err(HighlightError::FacesAway(pixel.0, pixel.1));
    }
    // reflect(−V, N) = 2(N·V)N − V: the direction whose mirror image is V.
    let l: DVec3 = 2.0 * n_dot_v * n - v;
    let mut out = scene.clone();
    let target = &mut out.lights[light];
    target.vector = match target.kind {
        LightKind::Point => {
            let distance = (target.vector.as_dvec3() - s.position).length();
            (s.position + l * distance).as_vec3()
        }
        LightKind::Directional => l.as_vec3(),
    };
    out.validate()?;
    Ok(out)
}
