//! The integration tests: one binary, one module per area, so that wgpu,
//! eframe and egui_kittest link once (docs/testing.md has the times).
//! Areas share one adapter and, for offscreen rendering, one `Renderer`
//! behind a mutex that recovers from a panicking test (`common`).

mod common;

mod bench;
mod bounds;
mod builders;
mod cli;
mod conventions;
mod embed;
mod exact;
mod expectations;
mod gltf;
mod gltf_transforms;
mod grade;
mod grid;
mod hard_cases;
mod hostile;
mod idle;
mod import_bounds;
mod input;
mod layout;
mod lights;
mod link;
mod lost;
mod messages;
mod panel;
mod probe;
mod reference;
mod shaders;
mod share;
mod snapshots;
mod textures;
mod your_model;
