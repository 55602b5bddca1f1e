//! What a frame of a scene costs the rasterizer, estimated on the CPU before
//! anything is submitted: a GPU pass can't be cancelled once submitted, and
//! on lavapipe `submit` itself doesn't return until the work is done.
//!
//! The cost is the rasterized area: the sum over triangles of the part of
//! each one in front of the eye and inside the target, in pixels (clipped as
//! the rasterizer clips). Coincident triangles cost fill whether or not the
//! depth test keeps them, so all of them count, back faces too. It is estimated from a pseudo-random sample of up to
//! [`SAMPLES`] triangles, scaled to the whole mesh.

use glam::{DVec2, DVec4};

use crate::scene::Scene;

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
        .clip_from_local
        .as_dmat4();
    let (w, h) = (f64::from(width), f64::from(height));
    let samples = triangles.min(SAMPLES);
    // xorshift from a per-process random seed: spread over the mesh, and no
    // fixed set of sampled triangles a file could be made around.
    let mut state = random_seed() | 1;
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
        let clip = mesh
            .triangle(t)
            .map(|i| clip_from_local * mesh.positions[i as usize].as_dvec3().extend(1.0));
        area += visible_area(&clip, w, h);
    }
    area * triangles as f64 / samples as f64
}

/// The area in pixels of a clip-space triangle's part in front of the eye
/// and inside the `w`×`h` viewport: clipped against w > 0 in homogeneous
/// space, projected, then clipped to the viewport's rectangle.
fn visible_area(clip: &[DVec4; 3], w: f64, h: f64) -> f64 {
    // Just in front of the eye: the near plane is further out still.
    const EPS: f64 = 1e-9;
    let mut front: Vec<DVec4> = Vec::with_capacity(4);
    for k in 0..3 {
        let (a, b) = (clip[k], clip[(k + 1) % 3]);
        if a.w > EPS {
            front.push(a);
        }
        if (a.w > EPS) != (b.w > EPS) {
            let t = (EPS - a.w) / (b.w - a.w);
            front.push(a + (b - a) * t);
        }
    }
    let mut poly: Vec<DVec2> = front
        .iter()
        .map(|c| DVec2::new((c.x / c.w + 1.0) * 0.5 * w, (c.y / c.w + 1.0) * 0.5 * h))
        .collect();
    // Sutherland–Hodgman against the four sides of [0, w] × [0, h].
    for (axis, bound, keep_below) in [(0, 0.0, false), (0, w, true), (1, 0.0, false), (1, h, true)]
    {
        let inside = |p: DVec2| {
            if keep_below {
                p[axis] <= bound
            } else {
                p[axis] >= bound
            }
        };
        let mut next = Vec::with_capacity(poly.len() + 2);
        for k in 0..poly.len() {
            let (a, b) = (poly[k], poly[(k + 1) % poly.len()]);
            if inside(a) {
                next.push(a);
            }
            if inside(a) != inside(b) {
                let t = (bound - a[axis]) / (b[axis] - a[axis]);
                next.push(a + (b - a) * t);
            }
        }
        poly = next;
        if poly.len() < 3 {
            return 0.0;
        }
    }
    let twice: f64 = (0..poly.len())
        .map(|k| poly[k].perp_dot(poly[(k + 1) % poly.len()]))
        .sum();
    (twice * 0.5).abs()
}

/// A seed that differs from process to process (std's hasher keys are random).
fn random_seed() -> u64 {
    use std::hash::{BuildHasher as _, Hasher as _};
    let mut h = std::collections::hash_map::RandomState::new().build_hasher();
    h.write_u64(0x5EED);
    h.finish()
}
