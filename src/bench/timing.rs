//! GPU time per frame from timestamp queries around the render pass, with a
//! CPU wall-clock fallback, and shader invocation counts from
//! pipeline-statistics queries.

use std::time::Instant;

use crate::render::readback;
use crate::render::renderer::{PassOptions, RenderTarget};
use crate::render::timer::GpuTimer;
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

/// A resolve buffer and a buffer to read it back through, `count` u64s each.
fn query_buffers(ctx: &GpuContext, count: u64) -> (wgpu::Buffer, wgpu::Buffer) {
    let resolve = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("timing::resolve"),
        size: 8 * count,
        usage: wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let read = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("timing::read"),
        size: 8 * count,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    (resolve, read)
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
    let mut timer = GpuTimer::new(&ctx.device, &ctx.queue, 1);
    let mut samples = Vec::with_capacity(frames);
    for i in 0..warmup + frames {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        let options = PassOptions {
            null_fragment,
            timestamp_writes: timer.as_ref().and_then(|t| t.writes(0)),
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
        if let Some(t) = &mut timer {
            t.resolve(&mut encoder, 1);
        }
        let started = Instant::now();
        let index = ctx.queue.submit([encoder.finish()]);
        let ms = match &timer {
            Some(t) => t.read_blocking(&ctx.device, Some(index))?[0],
            None => {
                readback::wait(&ctx.device, Some(index))?;
                started.elapsed().as_secs_f64() * 1e3
            }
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
        source: if timer.is_some() {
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
    let (resolve, read) = query_buffers(ctx, 2);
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
    encoder.copy_buffer_to_buffer(&resolve, 0, &read, 0, 16);
    let index = ctx.queue.submit([encoder.finish()]);
    let v: Vec<u64> =
        bytemuck::pod_collect_to_vec(&readback::read_blocking(&ctx.device, &read, Some(index))?);
    // Results come in the order of the flag bits: vertex, then fragment.
    Ok(Some(Invocations {
        vertex: v[0],
        fragment: v[1],
    }))
}
