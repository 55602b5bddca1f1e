//! A headless wgpu device for the command line, the tests and the benchmark.

use std::sync::Arc;

use super::RenderError;

/// An adapter, its device and queue.
pub struct GpuContext {
    /// The adapter in use.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

impl GpuContext {
    /// Opens the default adapter (honouring `WGPU_BACKEND` and
    /// `WGPU_ADAPTER_NAME`) with no surface, for offscreen rendering.
    pub fn headless() -> Result<Self, RenderError> {
        // Without WGPU_BACKEND, try the primary backends (Vulkan, Metal, DX12)
        // before GL: probing EGL where it has no driver only prints noise.
        let candidates = match wgpu::Backends::from_env() {
            Some(b) => vec![b],
            None => vec![wgpu::Backends::PRIMARY, wgpu::Backends::GL],
        };
        let mut last_error = String::from("no backend enabled");
        for backends in candidates {
            let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
            desc.backends = backends;
            let instance = wgpu::Instance::new(desc);
            match pollster::block_on(
                instance.request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::from_env()
                        .unwrap_or(wgpu::PowerPreference::HighPerformance),
                    force_fallback_adapter: false,
                    compatible_surface: None,
                    apply_limit_buckets: false,
                }),
            ) {
                Ok(adapter) => return Self::from_adapter(adapter),
                Err(e) => last_error = e.to_string(),
            }
        }
        Err(RenderError::NoAdapter(last_error))
    }

    /// Opens a device on `adapter` as [`device_descriptor`] describes it.
    pub fn from_adapter(adapter: wgpu::Adapter) -> Result<Self, RenderError> {
        let (device, queue) =
            pollster::block_on(adapter.request_device(&device_descriptor(&adapter)))?;
        install_error_handler(&device);
        Ok(GpuContext {
            adapter,
            device,
            queue,
        })
    }

    /// "name (backend)" of the adapter, for logs and the panel.
    pub fn adapter_label(&self) -> String {
        adapter_label(&self.adapter.get_info())
    }
}

/// The optional features phong-lab uses where the adapter has them:
/// timestamps (the GPU timer), pipeline statistics (the bench's invocation
/// counts) and filterable float textures.
pub const WANTED_FEATURES: wgpu::Features = wgpu::Features::TIMESTAMP_QUERY
    .union(wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS)
    .union(wgpu::Features::PIPELINE_STATISTICS_QUERY)
    .union(wgpu::Features::FLOAT32_FILTERABLE);

/// The one device phong-lab asks for, on any adapter, for the command line,
/// the tests, the bench and the viewer (which hands it to eframe, natively
/// and on the web): [`WANTED_FEATURES`] where the adapter has them, and the
/// adapter's own limits (large tessellations need big buffers; render
/// targets are checked against the texture limit by name).
pub fn device_descriptor(adapter: &wgpu::Adapter) -> wgpu::DeviceDescriptor<'static> {
    wgpu::DeviceDescriptor {
        label: Some("phong-lab device"),
        required_features: adapter.features() & WANTED_FEATURES,
        required_limits: adapter.limits(),
        ..Default::default()
    }
}

/// "name (backend)" for an adapter's info.
pub fn adapter_label(info: &wgpu::AdapterInfo) -> String {
    format!("{} ({:?})", info.name, info.backend)
}

/// wgpu panics on an uncaptured error by default. Log it instead: the call
/// sites that can fail use error scopes and report the error themselves.
pub fn install_error_handler(device: &wgpu::Device) {
    device.on_uncaptured_error(Arc::new(|e| log::error!("uncaptured wgpu error: {e}")));
}

/// What a lost device said, once it is lost: set by wgpu's device-lost
/// callback, read by the viewer each frame.
pub type LostFlag = Arc<std::sync::Mutex<Option<String>>>;

/// Watches `device` for loss (a driver reset, the browser's GPU watchdog):
/// the returned flag holds the reason once it happens, and `wake` is called
/// so that an idle viewer draws the message at once.
pub fn watch_lost(device: &wgpu::Device, wake: impl Fn() + Send + 'static) -> LostFlag {
    let flag: LostFlag = Arc::default();
    let set = flag.clone();
    device.set_device_lost_callback(move |reason, message| {
        if let Ok(mut lost) = set.lock() {
            *lost = Some(format!("{reason:?}: {message}"));
        }
        wake();
    });
    flag
}
