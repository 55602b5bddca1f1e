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
/// on this project's 2-core CI machine fills 3·10⁷ to 1.5·10⁸ (`docs/bounds.md`).
const CPU_FILL: f64 = 3e7;
/// Nominal fill rate of a GPU, pixels a second: a mid-range GPU's order of
/// magnitude (an H100 fills more than ten times this; a low-end integrated
/// GPU may take ten times the nominal seconds).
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
    /// The costliest single reference's ray tests.
    pub worst_reference: u64,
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
        worst_reference: 0,
        software: device_type == wgpu::DeviceType::Cpu,
    };
    for &(width, height) in &config.resolutions {
        for base in &config.scenes {
            if base.surface().is_none() && !base.uses_texture() {
                let tests = raycast::ray_tests(base, width, height);
                work.ray_tests += tests;
                work.worst_reference = work.worst_reference.max(tests);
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

/// Refuses `work` past [`MAX_SECONDS`] unless `no_limit`, and, whatever
/// `no_limit` says, a frame past the adapter's frame limit or a reference
/// past [`raycast::MAX_RAY_TESTS`]: each by its own cause.
pub fn check(work: Work, device_type: wgpu::DeviceType, no_limit: bool) -> Result<(), BenchError> {
    let limit = cost::frame_limit(device_type);
    if work.worst_frame > limit {
        return Err(BenchError::FrameTooCostly {
            cost: work.worst_frame,
            limit,
        });
    }
    if work.worst_reference > raycast::MAX_RAY_TESTS {
        return Err(raycast::TooManyRayTests {
            tests: work.worst_reference,
        }
        .into());
    }
    if work.seconds() > MAX_SECONDS && !no_limit {
        return Err(BenchError::TooMuchWork(work));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn work(frames: u64, raster: f64, worst_frame: f64, worst_reference: u64) -> Work {
        Work {
            frames,
            raster,
            worst_frame,
            ray_tests: worst_reference,
            worst_reference,
            software: true,
        }
    }

    #[test]
    fn a_sweep_past_its_time_runs_only_with_no_limit() {
        let cpu = wgpu::DeviceType::Cpu;
        // 901 nominal seconds of raster at the software rate.
        let long = work(1000, CPU_FILL * (MAX_SECONDS + 1.0), 1e6, 0);
        assert!(matches!(
            check(long, cpu, false),
            Err(BenchError::TooMuchWork(_))
        ));
        assert!(check(long, cpu, true).is_ok());
        let short = work(1000, CPU_FILL * (MAX_SECONDS - 1.0), 1e6, 0);
        assert!(check(short, cpu, false).is_ok());
    }

    #[test]
    fn a_frame_or_a_reference_past_its_limit_is_refused_even_with_no_limit() {
        let cpu = wgpu::DeviceType::Cpu;
        let frame = work(1, 1.0, cost::CPU_FRAME_LIMIT * 1.01, 0);
        assert!(matches!(
            check(frame, cpu, true),
            Err(BenchError::FrameTooCostly { .. })
        ));
        // The same frame is fine on a GPU's limit.
        assert!(check(frame, wgpu::DeviceType::DiscreteGpu, true).is_ok());
        let reference = work(1, 1.0, 1.0, raycast::MAX_RAY_TESTS + 1);
        assert!(matches!(
            check(reference, cpu, true),
            Err(BenchError::RayCast(_))
        ));
    }
}
