//! The f64 reference of the *analytic* surface (the exact sphere or torus the
//! meshes approximate), ray-cast per pixel centre: what every tessellation and
//! scheme is measured against in the benchmark.

use glam::{DMat3, DVec3, DVec4};

use crate::metric::CoverageImage;
use crate::model::{self, NormalHandling};
use crate::scene::{Scene, Surface};

/// Per pixel: the analytic surface point and its exact normal.
pub struct AnalyticHits {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major from the top.
    pub hits: Vec<Option<(DVec3, DVec3)>>,
}

/// Why a scene has no analytic reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum Unavailable {
    /// The mesh stands for no exact surface (a file, a plane, an edited mesh).
    #[error("this mesh stands for no analytic surface (only the procedural sphere and torus do)")]
    NoSurface,
    /// The object transform has no inverse (a zero scale axis).
    #[error("the object transform is singular, so the analytic surface has no inverse image")]
    SingularTransform,
    /// The scene samples a texture, which the f64 references do not.
    #[error(
        "the f64 reference does not sample textures; switch file colours off (--no-vertex-colors) to compare the shading"
    )]
    Textured,
}

/// Ray-casts `surface`, placed by the scene's object transform, through each
/// pixel centre of `scene`'s camera. The ray is intersected in the surface's
/// own space; the hit and its normal (through the cofactor matrix, then
/// normalized) come back in world space.
pub fn cast(
    surface: Surface,
    scene: &Scene,
    width: u32,
    height: u32,
) -> Result<AnalyticHits, Unavailable> {
    let world_from_local = scene.world_from_local.as_dmat4();
    let m3 = DMat3::from_mat4(world_from_local);
    let det = m3.determinant();
    if det == 0.0 || !det.is_finite() {
        return Err(Unavailable::SingularTransform);
    }
    let local_from_world = world_from_local.inverse();
    let normal_from_local = m3.inverse().transpose();
    let aspect = width as f32 / height as f32;
    let world_from_clip = (scene.camera.clip_from_view(aspect) * scene.camera.view_from_world())
        .as_dmat4()
        .inverse();
    let eye = scene.camera.eye.as_dvec3();
    let eye_local = local_from_world.transform_point3(eye);
    let mut hits = Vec::with_capacity((width * height) as usize);
    for py in 0..height {
        for px in 0..width {
            let ndc_x = (px as f64 + 0.5) / width as f64 * 2.0 - 1.0;
            let ndc_y = 1.0 - (py as f64 + 0.5) / height as f64 * 2.0;
            let far: DVec4 = world_from_clip * DVec4::new(ndc_x, ndc_y, 1.0, 1.0);
            let d = local_from_world
                .transform_vector3(far.truncate() / far.w - eye)
                .normalize();
            hits.push(surface.intersect(eye_local, d).map(|p| {
                let n = (normal_from_local * surface.normal(p)).normalize();
                (world_from_local.transform_point3(p), n)
            }));
        }
    }
    Ok(AnalyticHits {
        width,
        height,
        hits,
    })
}

/// The scene's analytic reference image at this size: its surface ray-cast
/// and shaded in f64, or why there is none.
pub fn reference_image(
    scene: &Scene,
    width: u32,
    height: u32,
) -> Result<CoverageImage, Unavailable> {
    let surface = scene.surface().ok_or(Unavailable::NoSurface)?;
    Ok(cast(surface, scene, width, height)?.shade(scene))
}

impl AnalyticHits {
    /// The reference display colours of the scene's material and lighting,
    /// or of the quantity its view shows.
    pub fn shade(&self, scene: &Scene) -> CoverageImage {
        let (m, l) = (scene.reference_material(), scene.reference_lighting());
        let view_from_world = glam::DMat3::from_mat4(scene.camera.view_from_world().as_dmat4());
        let quantity = |p: DVec3, n: DVec3| {
            let s = model::probe::steps(p, n, DVec3::ONE, &m, &l, NormalHandling::Renormalize);
            scene.view.of_steps(&s, view_from_world)
        };
        self.hits
            .iter()
            .map(|h| {
                h.map(|(p, n)| match scene.view.quantity() {
                    true => quantity(p, n).unwrap_or_default(),
                    false => l.display(model::phong(p, n, &m, &l, NormalHandling::Renormalize)),
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torus_march_lands_on_the_surface_with_outward_normals() {
        let s = crate::scene::ModelChoice::SeedTorus.surface().unwrap();
        let o = DVec3::new(0.0, 0.0, 25.0);
        // Straight down onto the tube's top at x = 10.
        let d = (DVec3::new(10.0, 0.0, 3.0) - o).normalize();
        let p = s.intersect(o, d).expect("hit");
        assert!((p - DVec3::new(10.0, 0.0, 3.0)).length() < 1e-6, "{p}");
        assert!((s.normal(p) - DVec3::Z).length() < 1e-6);
        // Through the hole: no hit.
        assert!(s.intersect(o, DVec3::NEG_Z).is_none());
    }
}
