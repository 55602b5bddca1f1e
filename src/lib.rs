//! phong-lab: see, measure and test the Phong reflection model on the GPU.
//!
//! As a library, phong-lab draws a [`Scene`] (a mesh, its material, up to
//! three lights, a camera) with the Phong reflection model under Flat,
//! Gouraud or Phong interpolation, into a texture or a render pass of your
//! own wgpu device, and computes the same image in f64 to measure it
//! against. Add it without the viewer:
//!
//! ```toml
//! phong-lab = { version = "0.1", default-features = false }
//! ```
//!
//! and draw the seed scene into your own texture (the whole program is
//! `examples/embed_headless.rs`; it needs a GPU adapter, so it is a
//! compiled, not a run, doctest here, and `tests/it/embed.rs` runs it):
//!
//! ```no_run
//! use phong_lab::{Renderer, Scene, render::renderer::RenderTarget, wgpu};
//! # fn draw(device: &wgpu::Device, queue: &wgpu::Queue,
//! #         color: &wgpu::TextureView, depth: &wgpu::TextureView) -> Result<(), phong_lab::RenderError> {
//! // `color` is an Rgba8Unorm view and `depth` a Depth32Float view, both 640×480.
//! let mut renderer = Renderer::new(device);
//! let target = RenderTarget {
//!     color,
//!     format: wgpu::TextureFormat::Rgba8Unorm,
//!     depth,
//!     width: 640,
//!     height: 480,
//! };
//! renderer.render(device, queue, &Scene::seed(), &target)?;
//! # Ok(()) }
//! ```
//!
//! To draw inside a pass you began, after your own drawing, use
//! [`Renderer::prepare_frame`] and [`Renderer::draw_frame`] with a
//! [`HostPass`] (`examples/embed_pass.rs`); the f64 side is
//! [`reference`](mod@reference) and [`model`] (`examples/reference.rs`, no GPU).
//! [`wgpu`] and [`glam`] are re-exported, so that you use the versions
//! phong-lab was built with.
//!
//! # Features
//!
//! - none (`default-features = false`): [`scene`], [`import`] (glTF),
//!   [`model`] and [`reference`](mod@reference) (f64), [`metric`], [`render`].
//! - `bench`: the accuracy-versus-time sweep (`bench`).
//! - `viewer`: the egui viewer, desktop and web (`app`); brings `bench`.
//! - `cli` (the default): the command line and the `phong-lab` binary
//!   (`cli`); brings `viewer`.
//!
//! # Floors
//!
//! The modules stand in floors; each imports only from the floors below it
//! (`tests/it/layout.rs` checks this), bottom to top:
//!
//! 1. [`model`]: the reflection model in f64, the math every test trusts;
//!    [`metric`]: error metrics between images.
//! 2. [`scene`]: the one `Scene` (mesh, optional analytic surface, material,
//!    lights, camera), its limits, the seed, the hard cases, the state as a
//!    link and a preset.
//! 3. [`import`]: the glTF importer (what reads files), and the resolver
//!    that turns a state into a scene.
//! 4. [`reference`](mod@reference): the f64 reference images (mesh ray-cast, analytic surfaces).
//! 5. [`render`]: feature key → shader variant → pipeline → pass.
//! 6. `bench`: the accuracy-versus-time sweep and the variant comparison.
//! 7. `app`: the egui viewer, desktop and web.
//! 8. `cli`: the command line, used by nobody but `main.rs`.

#![warn(missing_docs)]

#[cfg(feature = "viewer")]
pub mod app;
#[cfg(feature = "bench")]
pub mod bench;
#[cfg(feature = "cli")]
pub mod cli;
pub mod import;
pub mod metric;
pub mod model;
pub mod reference;
pub mod render;
pub mod scene;

pub use glam;
pub use wgpu;

pub use import::LoadError;
pub use model::Lobe;
pub use render::{
    GpuContext, HostPass, HostPassError, OffscreenTarget, PreparedFrame, RenderError, Renderer,
};
pub use scene::{Scene, Shading};

/// The fuzz targets' body (`fuzz/`): bytes to scene, which must return, never
/// panic, within a load budget of `limit` bytes.
pub fn fuzz_gltf_bytes_within(data: &[u8], limit: u64) -> Result<scene::Scene, import::LoadError> {
    import::load_bytes_within(data, "fuzz input", import::Resources::None, None, limit)
        .map(scene::Scene::from_import)
}

/// [`fuzz_gltf_bytes_within`] under the desktop's own budget.
pub fn fuzz_gltf_bytes(data: &[u8]) -> Result<scene::Scene, import::LoadError> {
    fuzz_gltf_bytes_within(data, import::LOAD_BUDGET)
}
