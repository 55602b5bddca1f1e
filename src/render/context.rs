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

    /// Opens a device on `adapter` with the optional features the tools use
    /// (timestamps, pipeline statistics) where the adapter has them.
    pub fn from_adapter(adapter: wgpu::Adapter) -> Result<Self, RenderError> {
        let wanted = wgpu::Features::TIMESTAMP_QUERY
            | wgpu::Features::TIMESTAMP_QUERY_INSIDE_ENCODERS
            | wgpu::Features::PIPELINE_STATISTICS_QUERY
            | wgpu::Features::FLOAT32_FILTERABLE;
        let (device, queue) =
            pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
                label: Some("GpuContext::device"),
                required_features: adapter.features() & wanted,
                // The adapter's own limits: large tessellations need big buffers.
                required_limits: adapter.limits(),
                ..Default::default()
            }))?;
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

/// "name (backend)" for an adapter's info.
pub fn adapter_label(info: &wgpu::AdapterInfo) -> String {
    format!("{} ({:?})", info.name, info.backend)
}

/// wgpu panics on an uncaptured error by default. Log it instead: the call
/// sites that can fail use error scopes and report the error themselves.
pub fn install_error_handler(device: &wgpu::Device) {
    device.on_uncaptured_error(Arc::new(|e| log::error!("uncaptured wgpu error: {e}")));
}
