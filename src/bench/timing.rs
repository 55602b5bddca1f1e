//! GPU time per frame from timestamp queries around the render pass, with a
//! CPU wall-clock fallback, and shader invocation counts from
//! pipeline-statistics queries.

use std::time::Instant;

use crate::render::renderer::{PassOptions, RenderTarget};
use crate::render::{GpuContext, OffscreenTarget, RenderError, Renderer};
use crate::scene::Scene;

/// Where a time came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeSource {
    /// Timestamp queries at the start and end of the render pass.
    GpuTimestamps,
    /// CPU wall time of submit plus wait: includes driver overhead. Used
    /// where timestamps are missing (WebGL2, some drivers).
    CpuWall,
}

impl TimeSource {
    /// Short name for tables.
    pub fn name(self) -> &'static str {
        match self {
            TimeSource::GpuTimestamps => "gpu-timestamps",
            TimeSource::CpuWall => "cpu-wall",
        }
    }
}

/// Frame times, in milliseconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    /// Median.
    pub median_ms: f64,
    /// 10th percentile.
    pub p10_ms: f64,
    /// 90th percentile.
    pub p90_ms: f64,
    /// Frames measured (after warm-up).
    pub frames: usize,
    /// How they were measured.
    pub source: TimeSource,
}

/// Shader invocations of one frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Invocations {
    /// Vertex shader invocations.
    pub vertex: u64,
    /// Fragment shader invocations.
    pub fragment: u64,
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    let i = ((q * (sorted.len() - 1) as f64).round() as usize).min(sorted.len() - 1);
    sorted[i]
}

/// Reads a small buffer back, waiting for the GPU.
fn read_u64s(ctx: &GpuContext, buffer: &wgpu::Buffer) -> Result<Vec<u64>, RenderError> {
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    ctx.device
        .poll(wgpu::PollType::Wait {
            submission_index: None,
            timeout: Some(std::time::Duration::from_secs(120)),
        })
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    rx.recv()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let values = {
        let data = slice
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        bytemuck::pod_collect_to_vec::<u8, u64>(&data)
    };
    buffer.unmap();
    Ok(values)
}

fn query_buffers(ctx: &GpuContext, count: u64) -> (wgpu::Buffer, wgpu::Buffer) {
    let resolve = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("timing::resolve"),
        size: 8 * count,
        usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let readback = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("timing::readback"),
        size: 8 * count,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    (resolve, readback)
}

/// Times `frames` frames of `scene` after `warmup` untimed ones. Each frame
/// is waited for before the next, so frames never overlap.
pub fn time_frames(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &Scene,
    target: &OffscreenTarget,
    null_fragment: bool,
    warmup: usize,
    frames: usize,
) -> Result<Timing, RenderError> {
    let timestamps = ctx
        .device
        .features()
        .contains(wgpu::Features::TIMESTAMP_QUERY);
    let query = timestamps.then(|| {
        ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("timing::timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        })
    });
    let (resolve, readback) = query_buffers(ctx, 2);
    let period = ctx.queue.get_timestamp_period() as f64;
    let mut samples = Vec::with_capacity(frames);
    for i in 0..warmup + frames {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let options = PassOptions {
            null_fragment,
            timestamp_writes: query.as_ref().map(|q| wgpu::RenderPassTimestampWrites {
                query_set: q,
                beginning_of_pass_write_index: Some(0),
                end_of_pass_write_index: Some(1),
            }),
            statistics: None,
            raw_intensities: false,
        };
        renderer.encode(
            &ctx.device,
            &ctx.queue,
            &mut encoder,
            scene,
            &RenderTarget::from(target),
            options,
        )?;
        if let Some(q) = &query {
            encoder.resolve_query_set(q, 0..2, &resolve, 0);
            encoder.copy_buffer_to_buffer(&resolve, 0, &readback, 0, 16);
        }
        let started = Instant::now();
        ctx.queue.submit([encoder.finish()]);
        let ms = if query.is_some() {
            let t = read_u64s(ctx, &readback)?;
            t[1].saturating_sub(t[0]) as f64 * period / 1e6
        } else {
            ctx.device
                .poll(wgpu::PollType::Wait {
                    submission_index: None,
                    timeout: Some(std::time::Duration::from_secs(120)),
                })
                .map_err(|e| RenderError::Readback(e.to_string()))?;
            started.elapsed().as_secs_f64() * 1e3
        };
        if i >= warmup {
            samples.push(ms);
        }
    }
    samples.sort_by(f64::total_cmp);
    Ok(Timing {
        median_ms: percentile(&samples, 0.5),
        p10_ms: percentile(&samples, 0.1),
        p90_ms: percentile(&samples, 0.9),
        frames,
        source: if query.is_some() {
            TimeSource::GpuTimestamps
        } else {
            TimeSource::CpuWall
        },
    })
}

/// Vertex and fragment shader invocations of one frame, where the adapter
/// supports pipeline-statistics queries.
pub fn invocations(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &Scene,
    target: &OffscreenTarget,
) -> Result<Option<Invocations>, RenderError> {
    if !ctx
        .device
        .features()
        .contains(wgpu::Features::PIPELINE_STATISTICS_QUERY)
    {
        return Ok(None);
    }
    let set = ctx.device.create_query_set(&wgpu::QuerySetDescriptor {
        label: Some("timing::statistics"),
        ty: wgpu::QueryType::PipelineStatistics(
            wgpu::PipelineStatisticsTypes::VERTEX_SHADER_INVOCATIONS
                | wgpu::PipelineStatisticsTypes::FRAGMENT_SHADER_INVOCATIONS,
        ),
        count: 1,
    });
    let (resolve, readback) = query_buffers(ctx, 2);
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let options = PassOptions {
        statistics: Some((&set, 0)),
        ..Default::default()
    };
    renderer.encode(
        &ctx.device,
        &ctx.queue,
        &mut encoder,
        scene,
        &RenderTarget::from(target),
        options,
    )?;
    encoder.resolve_query_set(&set, 0..1, &resolve, 0);
    encoder.copy_buffer_to_buffer(&resolve, 0, &readback, 0, 16);
    ctx.queue.submit([encoder.finish()]);
    let v = read_u64s(ctx, &readback)?;
    // Results come in the order of the flag bits: vertex, then fragment.
    Ok(Some(Invocations {
        vertex: v[0],
        fragment: v[1],
    }))
}
