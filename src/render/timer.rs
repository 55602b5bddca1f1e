//! The one GPU pass timer (timestamp queries), shared by the viewer and the
//! bench. It times up to `capacity` passes per submission, each with a
//! timestamp at its start and end, and reads them back afterwards: blocking
//! ([`GpuTimer::read_blocking`]) or over later frames ([`GpuTimer::collect`]).

use super::RenderError;
use super::readback::{self, AsyncRead};

/// Timestamp queries for a batch of passes.
pub struct GpuTimer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: AsyncRead,
    capacity: u32,
    /// Passes resolved into the read buffer by the last `resolve`.
    resolved: u32,
    period_ns: f64,
}

impl GpuTimer {
    /// A timer for up to `capacity` passes a submission, or `None` where the
    /// device has no timestamp queries (or `capacity` is 0).
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue, capacity: u32) -> Option<Self> {
        if capacity == 0 || !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let size = 16 * u64::from(capacity);
        let buffer = |usage, label| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(GpuTimer {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("GpuTimer::set"),
                ty: wgpu::QueryType::Timestamp,
                count: 2 * capacity,
            }),
            resolve: buffer(
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                "GpuTimer::resolve",
            ),
            read: AsyncRead::new(buffer(
                wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                "GpuTimer::read",
            )),
            capacity,
            resolved: 0,
            period_ns: f64::from(queue.get_timestamp_period()),
        })
    }

    /// How many passes one submission can time.
    pub fn capacity(&self) -> u32 {
        self.capacity
    }

    /// Timestamp writes for pass `i` (below `capacity`) of this submission;
    /// `None` while an earlier read is still under way or `i` is out of range.
    pub fn writes(&self, i: u32) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        (i < self.capacity && self.read.is_idle()).then_some(wgpu::RenderPassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(2 * i),
            end_of_pass_write_index: Some(2 * i + 1),
        })
    }

    /// After the first `passes` passes were recorded with [`writes`](Self::writes):
    /// resolves their timestamps for reading.
    pub fn resolve(&mut self, encoder: &mut wgpu::CommandEncoder, passes: u32) {
        let passes = passes.min(self.capacity);
        if passes == 0 {
            return;
        }
        encoder.resolve_query_set(&self.set, 0..2 * passes, &self.resolve, 0);
        let bytes = 16 * u64::from(passes);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, self.read.buffer(), 0, bytes);
        self.resolved = passes;
    }

    fn durations_ms(&self, bytes: &[u8]) -> Vec<f64> {
        let ticks: Vec<u64> = bytemuck::pod_collect_to_vec(bytes);
        ticks
            .chunks_exact(2)
            .take(self.resolved as usize)
            .map(|t| t[1].saturating_sub(t[0]) as f64 * self.period_ns / 1e6)
            .collect()
    }

    /// Waits for `submission` and returns each resolved pass's GPU time in ms.
    pub fn read_blocking(
        &self,
        device: &wgpu::Device,
        submission: Option<wgpu::SubmissionIndex>,
    ) -> Result<Vec<f64>, RenderError> {
        let bytes = readback::read_blocking(device, self.read.buffer(), submission)?;
        Ok(self.durations_ms(&bytes))
    }

    /// After the submit: starts reading the resolved passes in the background.
    pub fn start_read(&self) {
        if self.resolved > 0 {
            self.read.start();
        }
    }

    /// The resolved passes' GPU times in ms, once the background read has
    /// finished (`None` before, or after a failed read). Never blocks.
    pub fn collect(&self, device: &wgpu::Device) -> Option<Vec<f64>> {
        match self.read.collect(device)? {
            Ok(bytes) => Some(self.durations_ms(&bytes)),
            Err(e) => {
                log::warn!("GPU timer: {e}");
                None
            }
        }
    }
}
