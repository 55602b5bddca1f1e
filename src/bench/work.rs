//! What a whole sweep will cost, counted before it starts: every frame it
//! draws (at its exact raster cost, [`crate::render::cost`]) and every ray
//! test of its f64 references ([`raycast::ray_tests`]). The count is exact
//! for a given configuration; the seconds it is shown as come from fixed
//! nominal rates per adapter type, so the verdict never depends on load.

use std::fmt;

use super::BenchError;
use super::sweep::{self, Row, SweepConfig, tessellations};
use crate::reference::raycast;
use crate::render::{GpuContext, cost};

/// The most nominal time a sweep may take unless `--no-limit`: 15 minutes.
pub const MAX_SECONDS: f64 = 900.0;

/// Nominal fill rate of a software rasterizer, pixels a second: lavapipe
/// on this project's 2-core CI machine fills about 3·10⁷ (`docs/limits.md`).
const CPU_FILL: f64 = 3e7;
/// Nominal fill rate of a GPU, pixels a second: a low-end integrated GPU's
/// order of magnitude (an H100 fills more than ten times this).
const GPU_FILL: f64 = 1e10;
/// Nominal ray–triangle tests a second of the f64 reference (one core).
const RAY_TESTS: f64 = 5e7;

/// The work of one sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Work {
    /// Frames drawn, warm-up rounds at their most.
    pub frames: u64,
    /// Their raster cost, in pixels ([`cost::FrameCost::total`]).
    pub raster: f64,
    /// The costliest single frame.
    pub worst_frame: f64,
    /// Ray–triangle tests of the mesh references.
    pub ray_tests: u64,
    /// Whether the adapter is a software rasterizer.
    pub software: bool,
}

impl Work {
    /// The nominal seconds: raster at the adapter type's fill rate, ray tests at one core's rate.
    pub fn seconds(&self) -> f64 {
        let fill = if self.software { CPU_FILL } else { GPU_FILL };
        self.raster / fill + self.ray_tests as f64 / RAY_TESTS
    }
}

impl fmt::Display for Work {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} frames, {:.3e} pixels of raster (the costliest frame {:.3e}) and {:.3e} ray tests: \
             about {:.0} s at the nominal rates of a {} (the limit is {MAX_SECONDS:.0} s)",
            self.frames,
            self.raster,
            self.worst_frame,
            self.ray_tests as f64,
            self.seconds(),
            if self.software {
                "software rasterizer"
            } else {
                "GPU"
            },
        )
    }
}

/// Counts the work of `config` on an adapter of `device_type`.
pub fn estimate(config: &SweepConfig, device_type: wgpu::DeviceType) -> Result<Work, BenchError> {
    let s = config.schedule;
    let cases = (config.schemes.len() * (config.materials().len() + 1)) as u64;
    // Each case: its passes in every round, warm-up at its most, then the
    // pipeline-statistics frame and the image read back for the error.
    let frames_per_case = (s.passes * (s.rounds + s.max_warmup_rounds)) as u64 + 2;
    let mut work = Work {
        frames: 0,
        raster: 0.0,
        worst_frame: 0.0,
        ray_tests: 0,
        software: device_type == wgpu::DeviceType::Cpu,
    };
    for &(width, height) in &config.resolutions {
        for base in &config.scenes {
            if base.surface().is_none() && !base.uses_texture() {
                work.ray_tests += raycast::ray_tests(base, width, height);
            }
            for scene in tessellations(base, config)? {
                let frame = cost::frame_cost(&scene, width, height).total();
                work.frames += cases * frames_per_case;
                work.raster += frame * (cases * frames_per_case) as f64;
                work.worst_frame = work.worst_frame.max(frame);
            }
        }
    }
    Ok(work)
}

/// Counts the sweep's work, refuses it past its limits ([`check`]), then
/// runs it ([`sweep::run`]).
pub fn run(
    ctx: &GpuContext,
    config: &SweepConfig,
    progress: impl FnMut(&str, usize),
) -> Result<Vec<Row>, BenchError> {
    let device_type = ctx.adapter.get_info().device_type;
    check(estimate(config, device_type)?, device_type, config.no_limit)?;
    sweep::run(ctx, config, progress)
}

/// Refuses `work` past [`MAX_SECONDS`], or with a frame past the adapter's
/// frame limit, unless `no_limit`.
pub fn check(work: Work, device_type: wgpu::DeviceType, no_limit: bool) -> Result<(), BenchError> {
    let too_long = work.seconds() > MAX_SECONDS && !no_limit;
    if too_long || work.worst_frame > cost::frame_limit(device_type) {
        return Err(BenchError::TooMuchWork(work));
    }
    Ok(())
}
