//! phong-lab: see, measure and test the Phong reflection model on the GPU.
//!
//! The modules stand in floors; each imports only from the floors below it
//! (`tests/layout.rs` checks this), bottom to top:
//!
//! 1. [`model`]: the reflection model in f64, the math every test trusts;
//!    [`metric`]: error metrics between images.
//! 2. [`scene`]: the one `Scene` (mesh, optional analytic surface, material,
//!    lights, camera), its limits, the seed, the hard cases, the state as a
//!    link and a preset.
//! 3. [`import`]: the glTF importer (what reads files), and the resolver
//!    that turns a state into a scene.
//! 4. [`reference`]: the f64 reference images (mesh ray-cast, analytic surfaces).
//! 5. [`render`]: feature key → shader variant → pipeline → pass.
//! 6. [`bench`]: the accuracy-versus-time sweep and the variant comparison.
//! 7. [`app`]: the egui viewer, desktop and web.
//! 8. [`cli`]: the command line, used by nobody but `main.rs`.

pub mod app;
pub mod bench;
pub mod cli;
pub mod import;
pub mod metric;
pub mod model;
pub mod reference;
pub mod render;
pub mod scene;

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
