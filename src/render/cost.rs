//! What a frame of a scene costs the rasterizer, bounded on the CPU before
//! anything is submitted: a GPU pass can't be cancelled once submitted, and
//! on lavapipe `submit` itself doesn't return until the work is done.
//!
//! The cost is exact and deterministic: every triangle is visited once (no
//! sampling), and each is charged [`TRIANGLE_COST`] for its set-up plus an
//! upper bound on the pixel centres its part in front of the near plane
//! covers on screen ([`crate::reference::footprint`]). Coincident
//! triangles cost fill whether or not the depth test keeps them, so all of
//! them count, back faces too: the bound is conservative, never an estimate.
//!
//! The limit depends on the adapter's type, which a run can't change: a
//! software rasterizer fills 3·10⁷ to 1.5·10⁸ pixels a second on this
//! project's 2-core CI machine (lavapipe, measured in `docs/bounds.md`), a
//! GPU a hundred to a thousand times that.

use glam::DVec4;

use crate::reference::footprint::footprint;
use crate::scene::Scene;

/// What one triangle costs beyond its pixels, in pixels: vertex shading,
/// set-up and the partly covered 2×2 quads at its edges.
pub const TRIANGLE_COST: f64 = 4.0;

/// The most raster cost one frame may have on a GPU, in pixels: 2³², about
/// 2,000 full 1920×1080 screens of overdraw: a fraction of a second on a
/// discrete GPU, a few seconds on a low-end integrated one.
pub const GPU_FRAME_LIMIT: f64 = 4_294_967_296.0;

/// The most raster cost one frame may have on a software rasterizer
/// (lavapipe, SwiftShader, WARP): 2²⁸, about 130 screens of 1920×1080, or
/// about ten seconds at the fill rate measured here.
pub const CPU_FRAME_LIMIT: f64 = 268_435_456.0;

/// The frame limit for an adapter of `device_type`.
pub fn frame_limit(device_type: wgpu::DeviceType) -> f64 {
    match device_type {
        wgpu::DeviceType::Cpu => CPU_FRAME_LIMIT,
        _ => GPU_FRAME_LIMIT,
    }
}

/// A frame's raster cost: its triangles and the pixels they may fill.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameCost {
    /// Triangles submitted.
    pub triangles: u64,
    /// An upper bound on the pixel centres their visible parts cover.
    pub pixels: f64,
}

impl FrameCost {
    /// Pixels plus [`TRIANGLE_COST`] a triangle: what the limit is checked against.
    pub fn total(&self) -> f64 {
        self.pixels + TRIANGLE_COST * self.triangles as f64
    }
}

/// Triangles per chunk of the count: a fixed size, so that the sum's
/// order, and so its last bit, never depends on the threads that ran it.
const CHUNK: usize = 1 << 16;

/// The raster cost of one frame of `scene` at `width`×`height`. Natively
/// the chunks are counted on every core (an orbiting viewer counts a
/// 4-million-triangle mesh each frame); the sum is taken in chunk order.
pub fn frame_cost(scene: &Scene, width: u32, height: u32) -> FrameCost {
    let mesh = scene.mesh();
    let triangles = mesh.triangle_count();
    if triangles == 0 || width == 0 || height == 0 {
        return FrameCost::default();
    }
    let clip_from_local = scene
        .transforms(width as f32 / height as f32)
        .clip_from_local
        .as_dmat4();
    let corner =
        |i: u32| -> DVec4 { clip_from_local * mesh.positions[i as usize].as_dvec3().extend(1.0) };
    let chunk = |c: usize| -> f64 {
        (c * CHUNK..((c + 1) * CHUNK).min(triangles))
            .map(|t| {
                let clip = mesh.triangle(t).map(corner);
                footprint(&clip, width, height).map_or(0.0, |f| f.pixels)
            })
            .sum()
    };
    let sums = each_chunk(triangles.div_ceil(CHUNK), chunk);
    FrameCost {
        triangles: triangles as u64,
        pixels: sums.iter().sum(),
    }
}

/// `f` of each chunk index in `0..chunks`, in order: on worker threads
/// natively, in turn in the browser (one thread).
fn each_chunk(chunks: usize, f: impl Fn(usize) -> f64 + Sync) -> Vec<f64> {
    #[cfg(not(target_arch = "wasm32"))]
    if chunks > 1 {
        use std::sync::atomic::{AtomicUsize, Ordering};
        let workers = std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .min(chunks);
        let next = AtomicUsize::new(0);
        let mut sums = vec![0.0; chunks];
        let whole = std::thread::scope(|s| {
            let handles: Vec<_> = (0..workers)
                .map(|_| {
                    s.spawn(|| {
                        let mut mine = Vec::new();
                        loop {
                            let c = next.fetch_add(1, Ordering::Relaxed);
                            if c >= chunks {
                                return mine;
                            }
                            mine.push((c, f(c)));
                        }
                    })
                })
                .collect();
            let mut whole = true;
            for h in handles {
                match h.join() {
                    Ok(done) => done.into_iter().for_each(|(c, v)| sums[c] = v),
                    Err(_) => whole = false,
                }
            }
            whole
        });
        // A worker that panicked lost its chunks: never count them as 0.
        if whole {
            return sums;
        }
    }
    (0..chunks).map(f).collect()
}
