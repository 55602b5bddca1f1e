//! Everything that talks to wgpu: the device, the pipelines, the render
//! targets and readback. The renderer never knows where it draws: the viewer,
//! the command line, the tests and the benchmark all hand it a texture view.

pub mod cache;
pub mod context;
pub mod cost;
pub mod host;
pub mod key;
pub mod pass;
pub mod prefetch;
pub mod probe;
pub mod readback;
pub mod renderer;
pub mod shader;
pub mod target;
pub mod texture;
pub mod timer;
pub mod uniforms;
pub mod validate;

pub use context::GpuContext;
pub use host::{HostPass, HostPassError, PreparedFrame};
pub use key::{PipelineKey, feature_key};
pub use renderer::Renderer;
pub use target::OffscreenTarget;

/// What can go wrong on the GPU side.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No adapter could be found.
    #[error(
        "no GPU adapter found ({0}). On Linux without a GPU, install Mesa's software Vulkan driver \
         (`apt-get install mesa-vulkan-drivers`); to choose a backend, set WGPU_BACKEND \
         (e.g. WGPU_BACKEND=vulkan or WGPU_BACKEND=gl)"
    )]
    NoAdapter(String),
    /// The adapter refused to create a device.
    #[error("the GPU adapter refused to create a device: {0}")]
    RequestDevice(#[from] wgpu::RequestDeviceError),
    /// A render target size the device cannot hold.
    #[error("render size {width}x{height} is invalid: each side must be between 1 and {max}")]
    BadSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The device's largest 2D texture side.
        max: u32,
    },
    /// A mesh whose vertex or index buffer exceeds the device's buffer limit.
    #[error("the mesh needs a {needed}-byte buffer but this device allows at most {max} bytes")]
    MeshTooLarge {
        /// Bytes needed.
        needed: u64,
        /// The device's max_buffer_size.
        max: u64,
    },
    /// A pass asked for a uniform slot the renderer doesn't have.
    #[error("uniform slot {slot} does not exist: the renderer has {slots}")]
    NoSuchSlot {
        /// The slot asked for.
        slot: u32,
        /// How many there are.
        slots: u32,
    },
    /// A timed round with more passes than one query set can time (or none).
    #[error("a timed round of {passes} passes: it must hold 1 to {max}")]
    TooManyPasses {
        /// Passes asked for.
        passes: u64,
        /// The most one round holds.
        max: u32,
    },
    /// Reading the image back failed.
    #[error("reading the rendered image back failed: {0}")]
    Readback(String),
    /// The device reported a validation or out-of-memory error.
    #[error("the GPU reported an error: {0}")]
    Gpu(String),
    /// A shader variant could not be composed or compiled.
    #[error("shader error: {0}")]
    Shader(#[from] shader::ShaderError),
    /// A frame that would take the rasterizer too long.
    #[error(
        "this frame would cost the rasterizer {:.3e} pixels ({} triangles filling at most \
         {:.3e} pixels, counted exactly before drawing), more than the {limit:.3e} a frame \
         may cost on this adapter; refused before drawing",
        cost.total(), cost.triangles, cost.pixels
    )]
    TooMuchWork {
        /// The frame's cost.
        cost: cost::FrameCost,
        /// The adapter's limit ([`cost::frame_limit`]).
        limit: f64,
    },
    /// A probe of a pixel outside the image.
    #[error("pixel {x},{y} is outside the {width}x{height} image (0,0 is the top left)")]
    ProbeOutside {
        /// The pixel's column.
        x: u32,
        /// Its row.
        y: u32,
        /// The image's width.
        width: u32,
        /// Its height.
        height: u32,
    },
    /// A host's pass that phong-lab's pipelines do not fit.
    #[error("{0}")]
    HostPass(#[from] host::HostPassError),
    /// A wait for the GPU ran past its bound.
    #[error("the GPU did not finish within {0:?}")]
    Timeout(std::time::Duration),
}
