//! phong-lab: see, measure and test the Phong reflection model on the GPU.
//!
//! - [`model`]: the reflection model in f64, the reference every test trusts.
//! - [`scene`]: meshes, material, light and camera, with no GPU types.
//! - [`render`]: the one wgpu renderer every front end draws through.
//! - [`app`]: the egui viewer.
//! - [`cli`]: the command line (`render`, and the viewer's flags).

pub mod app;
pub mod bench;
pub mod cli;
pub mod metric;
pub mod model;
pub mod render;
pub mod scene;

/// The fuzz target's body (`fuzz/`): bytes to scene, which must return, never panic.
pub fn fuzz_gltf_bytes(data: &[u8]) -> Result<scene::Scene, scene::gltf_import::LoadError> {
    scene::gltf_import::load_bytes(
        data,
        "fuzz input",
        scene::gltf_import::Resources::None,
        None,
    )
    .map(scene::Scene::from_import)
}
