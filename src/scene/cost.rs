//! What a frame of a scene costs the rasterizer, estimated on the CPU before
//! anything is submitted: a GPU pass can't be cancelled once submitted, and
//! on lavapipe `submit` itself doesn't return until the work is done.
//!
//! The cost is the rasterized area: the sum over triangles of each one's
//! projected area in pixels (clamped to the target; a triangle crossing the
//! eye plane counts as the whole target). Coincident triangles cost fill
//! whether or not the depth test keeps them, so all of them count, back faces
//! too. It is estimated from a pseudo-random sample of up to
//! [`SAMPLES`] triangles, scaled to the whole mesh.

use glam::Vec4Swizzles as _;

use super::Scene;

/// Triangles sampled per estimate: a few hundred microseconds of CPU.
pub const SAMPLES: usize = 4096;

/// The estimated rasterized area of one frame of `scene` at `width`×`height`, in pixels.
pub fn raster_area(scene: &Scene, width: u32, height: u32) -> f64 {
    let mesh = scene.mesh();
    let triangles = mesh.triangle_count();
    if triangles == 0 || width == 0 || height == 0 {
        return 0.0;
    }
    let clip_from_local = scene
        .transforms(width as f32 / height as f32)
        .clip_from_local;
    let screen = f64::from(width) * f64::from(height);
    let to_pixels = |v: glam::Vec3| -> Option<glam::DVec2> {
        let c = clip_from_local * v.extend(1.0);
        (c.w > 1e-6).then(|| {
            let ndc = c.xy().as_dvec2() / f64::from(c.w);
            glam::DVec2::new(
                ndc.x * 0.5 * f64::from(width),
                ndc.y * 0.5 * f64::from(height),
            )
        })
    };
    let samples = triangles.min(SAMPLES);
    // xorshift: spread over the mesh, so no fixed stride can be aimed at.
    let mut state = (triangles as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut area = 0.0;
    for i in 0..samples {
        let t = if samples == triangles {
            i
        } else {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state % triangles as u64) as usize
        };
        let [a, b, c] = mesh.triangle(t).map(|i| mesh.positions[i as usize]);
        area += match (to_pixels(a), to_pixels(b), to_pixels(c)) {
            (Some(a), Some(b), Some(c)) => ((b - a).perp_dot(c - a).abs() * 0.5).min(screen),
            // Crossing the eye plane: as large as the target can be.
            _ => screen,
        };
    }
    area * triangles as f64 / samples as f64
}
