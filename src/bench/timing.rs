//! GPU time per frame from timestamp queries around the render pass, with a
//! CPU wall-clock fallback, and shader invocation counts from
//! pipeline-statistics queries.

use std::time::Instant;

use crate::render::readback;
use crate::render::renderer::{PassOptions, RenderTarget, UNIFORM_SLOTS};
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

/// Pass times, in milliseconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    /// Median of every timed pass.
    pub median_ms: f64,
    /// 10th percentile of every timed pass.
    pub p10_ms: f64,
    /// 90th percentile of every timed pass.
    pub p90_ms: f64,
    /// p90 / p10 of the per-round medians: how far the rounds disagree.
    pub round_spread: f64,
    /// Passes timed (after warm-up).
    pub frames: usize,
    /// How they were measured.
    pub source: TimeSource,
}

/// Most p90/p10 of a configuration's round medians for its row to count as
/// stable: 10%, the agreement the bench's targets ask of two runs.
pub const UNSTABLE_SPREAD: f64 = 1.10;

/// Whether a p90/p10 spread is past [`UNSTABLE_SPREAD`]; NaN (no rounds, or
/// a timer that read zero) counts as past it.
pub fn too_spread(spread: f64) -> bool {
    use std::cmp::Ordering::{Equal, Less};
    !matches!(spread.partial_cmp(&UNSTABLE_SPREAD), Some(Less | Equal))
}

impl Timing {
    /// Whether the rounds disagree by more than [`UNSTABLE_SPREAD`].
    pub fn unstable(&self) -> bool {
        too_spread(self.round_spread)
    }

    fn from_samples(samples: &[f64], round_medians: &[f64], source: TimeSource) -> Self {
        let sorted = sorted(samples);
        let rounds = sorted_positive(round_medians);
        Timing {
            median_ms: percentile(&sorted, 0.5),
            p10_ms: percentile(&sorted, 0.1),
            p90_ms: percentile(&sorted, 0.9),
            round_spread: percentile(&rounds, 0.9) / percentile(&rounds, 0.1),
            frames: samples.len(),
            source,
        }
    }
}

/// Shader invocations of one frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Invocations {
    /// Vertex shader invocations.
    pub vertex: u64,
    /// Fragment shader invocations.
    pub fragment: u64,
}

fn sorted(v: &[f64]) -> Vec<f64> {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s
}

/// Round medians, sorted; any round at zero or below (a timer that rounds a
/// tiny pass to nothing) makes the spread NaN, that is unstable: such a row
/// is quantization, not a time.
fn sorted_positive(v: &[f64]) -> Vec<f64> {
    if v.is_empty() || v.iter().any(|x| x.is_nan() || *x <= 0.0) {
        return vec![f64::NAN];
    }
    sorted(v)
}

/// The `q` quantile of sorted samples, interpolated between the two nearest
/// ranks (so the median of an even count is the mean of the middle two).
fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let at = q.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let (lo, hi) = (at.floor() as usize, at.ceil() as usize);
    sorted[lo] + (sorted[hi] - sorted[lo]) * (at - lo as f64)
}

/// How configurations are timed against each other.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Schedule {
    /// Passes of each configuration in one round.
    pub passes: usize,
    /// Timed rounds, at least.
    pub rounds: usize,
    /// Timed rounds at most: past `rounds`, rounds go on until every row's
    /// ratio to its floor is known within [`super::converge::TARGET`]
    /// (`converge.rs`), this many rounds, or `budget_ms`. Equal to `rounds`,
    /// the count is fixed.
    pub max_rounds: usize,
    /// Wall time the timed rounds may take before the rounds stop short of
    /// converging (each geometry's own budget in a sweep).
    pub budget_ms: f64,
    /// Warm-up: at least this much wall time of untimed rounds...
    pub warmup_ms: f64,
    /// ...and until two rounds in a row agree within [`SETTLED`], but at
    /// most this many rounds...
    pub max_warmup_rounds: usize,
    /// ...or this much wall time (a software rasterizer's rounds of a
    /// 4-million-triangle mesh take seconds each and may never agree).
    pub max_warmup_ms: f64,
}

/// Two consecutive warm-up rounds whose total GPU times agree within 5%
/// count as settled (a clock still ramping up moves them more than that).
pub const SETTLED: f64 = 0.05;

/// The order of configurations within round `round`: `passes` sweeps, each
/// of every configuration once, each sweep in its own order (a fixed
/// pseudo-random permutation of round and sweep), so that clock and thermal
/// drift reach every configuration alike and none always runs first or
/// after the same neighbour (a buffer switch, say). The same arguments give
/// the same order.
pub fn round_order(configs: usize, passes: usize, round: usize) -> Vec<usize> {
    (0..passes)
        .flat_map(|sweep| permutation(configs, (round * passes + sweep) as u64))
        .collect()
}

/// A Fisher–Yates shuffle of `0..n` driven by a SplitMix64 stream from `seed`.
fn permutation(n: usize, seed: u64) -> Vec<usize> {
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0xD1B5_4A32_D192_ED03;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let mut p: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        p.swap(i, (next() % (i as u64 + 1)) as usize);
    }
    p
}

/// One configuration to time: a scene, drawn with its scheme or its floor.
#[derive(Clone, Copy)]
pub struct Config<'a> {
    /// What to draw.
    pub scene: &'a Scene,
    /// Draw the scheme's floor instead.
    pub floor: bool,
}

/// Records one round: every pass of `order`, each with its config's
/// uniform slot and, with a timer, a timestamp pair.
fn record_round(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    target: &OffscreenTarget,
    configs: &[Config],
    order: &[usize],
    timer: Option<&mut GpuTimer>,
) -> Result<wgpu::CommandEncoder, RenderError> {
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    for (i, &c) in order.iter().enumerate() {
        let options = PassOptions {
            floor: configs[c].floor,
            slot: c as u32,
            timestamp_writes: timer.as_ref().and_then(|t| t.writes(i as u32)),
            ..Default::default()
        };
        let rt = RenderTarget::from(target);
        renderer.encode(
            &ctx.device,
            &ctx.queue,
            &mut encoder,
            configs[c].scene,
            &rt,
            options,
        )?;
    }
    if let Some(t) = timer {
        t.resolve(&mut encoder, order.len() as u32);
    }
    Ok(encoder)
}

/// Each configuration's pass times, in one round's order.
type RoundTimes = Vec<Vec<f64>>;

fn by_config(configs: usize, order: &[usize], ms: &[f64]) -> RoundTimes {
    let mut out = vec![Vec::new(); configs];
    for (&c, &t) in order.iter().zip(ms) {
        out[c].push(t);
    }
    out
}

/// Times `configs` against each other in interleaved rounds (see
/// [`round_order`]): one [`Timing`] per configuration, and its round medians.
///
/// With timestamps, every round is one submission of back-to-back passes
/// with a timestamp pair each, and the next round is submitted before the
/// last one's timestamps are read, so the GPU is not left idle between
/// them. Without, each configuration's passes of a round are one
/// submission timed on the CPU with one wait at its end.
pub fn time_interleaved(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    target: &OffscreenTarget,
    configs: &[Config],
    schedule: Schedule,
) -> Result<Measured, RenderError> {
    if configs.len() > UNIFORM_SLOTS as usize {
        return Err(RenderError::NoSuchSlot {
            slot: configs.len() as u32 - 1,
            slots: UNIFORM_SLOTS,
        });
    }
    let passes = configs.len() * schedule.passes;
    if schedule.passes == 0 || passes > MAX_PASSES_PER_ROUND as usize {
        return Err(RenderError::TooManyPasses {
            passes: passes as u64,
            max: MAX_PASSES_PER_ROUND,
        });
    }
    let timers = [0, 1].map(|_| GpuTimer::new(&ctx.device, &ctx.queue, passes as u32));
    let mut stop = Stop::new(configs, schedule);
    let (rounds, source) = match timers {
        [Some(a), Some(b)] => (
            gpu_rounds(ctx, renderer, target, configs, schedule, [a, b], &mut stop)?,
            TimeSource::GpuTimestamps,
        ),
        _ => (
            cpu_rounds(ctx, renderer, target, configs, schedule, &mut stop)?,
            TimeSource::CpuWall,
        ),
    };
    let mut m = summarize(configs.len(), &rounds, source);
    m.converged = stop.converged;
    Ok(m)
}

/// When the timed rounds stop: after `rounds` of them, once every row's
/// ratio to its floor (each floor is the one of the row's scheme) has
/// converged, or `max_rounds`, or the budget.
struct Stop {
    pairs: Vec<(usize, usize)>,
    schedule: Schedule,
    started: Option<Instant>,
    converged: bool,
    done: bool,
}

impl Stop {
    fn new(configs: &[Config], schedule: Schedule) -> Self {
        let floor_of = |c: &Config| {
            configs
                .iter()
                .position(|f| f.floor && f.scene.shading == c.scene.shading)
        };
        let pairs = configs
            .iter()
            .enumerate()
            .filter(|(_, c)| !c.floor)
            .filter_map(|(i, c)| floor_of(c).map(|f| (i, f)))
            .collect();
        Stop {
            pairs,
            schedule,
            started: None,
            converged: false,
            done: false,
        }
    }

    /// After a round is timed: whether to stop.
    fn after(&mut self, timed: &[RoundTimes]) -> bool {
        let started = *self.started.get_or_insert_with(Instant::now);
        let n = timed.len();
        if n >= self.schedule.rounds {
            let medians: Vec<Vec<f64>> = (0..timed[0].len())
                .map(|c| {
                    timed
                        .iter()
                        .map(|r| percentile(&sorted(&r[c]), 0.5))
                        .collect()
                })
                .collect();
            self.converged = super::converge::converged(&medians, &self.pairs);
            let spent = started.elapsed().as_secs_f64() * 1e3;
            self.done = self.converged
                || n >= self.schedule.max_rounds.max(self.schedule.rounds)
                || spent >= self.schedule.budget_ms;
        }
        self.done
    }
}

/// Most passes one round may hold: a timestamp pair each, and a query set
/// holds at most 4,096 queries (wgpu's `QUERY_SET_MAX_QUERIES`).
pub const MAX_PASSES_PER_ROUND: u32 = 2048;

/// Per configuration: every timed pass, and each round's median.
fn summarize(configs: usize, rounds: &[RoundTimes], source: TimeSource) -> Measured {
    let round_medians: Vec<Vec<f64>> = (0..configs)
        .map(|c| {
            rounds
                .iter()
                .map(|r| percentile(&sorted(&r[c]), 0.5))
                .collect()
        })
        .collect();
    let timings = (0..configs)
        .map(|c| {
            let samples: Vec<f64> = rounds.iter().flat_map(|r| r[c].iter().copied()).collect();
            Timing::from_samples(&samples, &round_medians[c], source)
        })
        .collect();
    Measured {
        timings,
        round_medians,
        converged: false,
    }
}

/// What [`time_interleaved`] measured: one [`Timing`] per configuration,
/// and each configuration's median in each timed round.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    /// Per configuration, in the order given.
    pub timings: Vec<Timing>,
    /// Per configuration, its median in each round.
    pub round_medians: Vec<Vec<f64>>,
    /// Whether every row's ratio to its floor converged within
    /// [`super::converge::TARGET`] before the rounds stopped.
    pub converged: bool,
}

/// p90/p10 of a row's per-round ratio to its floor (each round's median over
/// the floor's median in the same round): how far the ratio, not the time,
/// moves from round to round. NaN where a round has no positive time.
pub fn ratio_spread(row: &[f64], floor: &[f64]) -> f64 {
    let ratios: Vec<f64> = row.iter().zip(floor).map(|(r, f)| r / f).collect();
    let s = sorted_positive(&ratios);
    if ratios.iter().any(|x| !x.is_finite()) {
        return f64::NAN;
    }
    percentile(&s, 0.9) / percentile(&s, 0.1)
}

/// Warm-up's state: untimed rounds until the times settle.
struct WarmUp {
    started: Instant,
    rounds: usize,
    last_total: f64,
    done: bool,
}

impl WarmUp {
    fn new(schedule: Schedule) -> Self {
        WarmUp {
            started: Instant::now(),
            rounds: 0,
            last_total: 0.0,
            done: schedule.max_warmup_rounds == 0,
        }
    }

    /// After a warm-up round whose passes took `total` ms in all: done once
    /// [`Schedule::warmup_ms`] has passed and two rounds in a row agree
    /// within [`SETTLED`], or after [`Schedule::max_warmup_rounds`] or
    /// [`Schedule::max_warmup_ms`].
    fn update(&mut self, total: f64, schedule: Schedule) {
        self.rounds += 1;
        let elapsed = self.started.elapsed().as_secs_f64() * 1e3;
        let before = self.last_total;
        let agree = before > 0.0 && ((total - before) / before).abs() <= SETTLED;
        self.done = self.rounds >= schedule.max_warmup_rounds
            || elapsed >= schedule.max_warmup_ms
            || (elapsed >= schedule.warmup_ms && agree);
        self.last_total = total;
    }
}

/// The timestamp path: each round one submission, two in flight, over two
/// timers. A round that finishes after warm-up has settled is timed.
fn gpu_rounds(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    target: &OffscreenTarget,
    configs: &[Config],
    schedule: Schedule,
    mut timers: [GpuTimer; 2],
    stop: &mut Stop,
) -> Result<Vec<RoundTimes>, RenderError> {
    let mut warm = WarmUp::new(schedule);
    let mut timed = Vec::with_capacity(schedule.rounds);
    let mut pending = std::collections::VecDeque::new();
    let mut round = 0;
    let most = schedule.max_rounds.max(schedule.rounds);
    loop {
        let wanted = !warm.done || (!stop.done && timed.len() + pending.len() < most);
        if wanted && pending.len() < 2 {
            let order = round_order(configs.len(), schedule.passes, round);
            let slot = round % 2;
            let timer = Some(&mut timers[slot]);
            let encoder = record_round(ctx, renderer, target, configs, &order, timer)?;
            pending.push_back((slot, order, ctx.queue.submit([encoder.finish()])));
            round += 1;
            continue;
        }
        let Some((slot, order, index)) = pending.pop_front() else {
            break;
        };
        let ms = timers[slot].read_blocking(&ctx.device, Some(index))?;
        if warm.done {
            if !stop.done {
                timed.push(by_config(configs.len(), &order, &ms));
                stop.after(&timed);
            }
        } else {
            warm.update(ms.iter().sum(), schedule);
        }
    }
    Ok(timed)
}

/// The fallback without timestamps: per round and configuration, its passes
/// in one submission, timed on the CPU from submit to the one wait at its
/// end, divided by the passes, configurations in each round's own order.
fn cpu_rounds(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    target: &OffscreenTarget,
    configs: &[Config],
    schedule: Schedule,
    stop: &mut Stop,
) -> Result<Vec<RoundTimes>, RenderError> {
    let mut warm = WarmUp::new(schedule);
    let mut timed = Vec::with_capacity(schedule.rounds);
    let mut round = 0;
    while !stop.done {
        let mut times = vec![Vec::new(); configs.len()];
        for c in round_order(configs.len(), 1, round) {
            let order = vec![c; schedule.passes];
            let encoder = record_round(ctx, renderer, target, configs, &order, None)?;
            let started = Instant::now();
            readback::wait(&ctx.device, Some(ctx.queue.submit([encoder.finish()])))?;
            times[c].push(started.elapsed().as_secs_f64() * 1e3 / schedule.passes as f64);
        }
        if warm.done {
            timed.push(times);
            stop.after(&timed);
        } else {
            warm.update(times.iter().flatten().sum(), schedule);
        }
        round += 1;
    }
    Ok(timed)
}

/// `frames` frames of `scene` alone, one pass a submission with two in
/// flight, after at most `warmup` untimed ones (fewer once two agree): the
/// variant comparison's way, which times one renderer at a time.
pub fn time_frames(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &Scene,
    target: &OffscreenTarget,
    warmup: usize,
    frames: usize,
) -> Result<Timing, RenderError> {
    let config = [Config {
        scene,
        floor: false,
    }];
    let schedule = Schedule {
        passes: 1,
        rounds: frames,
        max_rounds: frames,
        budget_ms: f64::INFINITY,
        warmup_ms: 0.0,
        max_warmup_rounds: warmup,
        max_warmup_ms: f64::INFINITY,
    };
    Ok(time_interleaved(ctx, renderer, target, &config, schedule)?.timings[0])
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

/// Vertex and fragment shader invocations of one frame of `scene` (or of
/// its floor), where the adapter supports pipeline-statistics queries.
pub fn invocations(
    ctx: &GpuContext,
    renderer: &mut Renderer,
    scene: &Scene,
    target: &OffscreenTarget,
    floor: bool,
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
        floor,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_sweep_of_a_round_holds_every_config_once() {
        for round in 0..20 {
            let order = round_order(15, 4, round);
            assert_eq!(order.len(), 60);
            for sweep in order.chunks(15) {
                let mut seen = sweep.to_vec();
                seen.sort_unstable();
                assert_eq!(seen, (0..15).collect::<Vec<_>>(), "round {round}");
            }
        }
        assert_eq!(
            round_order(15, 4, 7),
            round_order(15, 4, 7),
            "deterministic"
        );
    }

    #[test]
    fn no_config_always_leads_or_always_follows_the_same_neighbour() {
        // The bench's 15 configurations over its 9 rounds of 4 sweeps.
        let (configs, passes, rounds) = (15, 4, 9);
        let mut leads = vec![0; configs];
        let mut before: Vec<std::collections::HashSet<usize>> = vec![Default::default(); configs];
        for round in 0..rounds {
            let order = round_order(configs, passes, round);
            leads[order[0]] += 1;
            for w in order.windows(2) {
                before[w[1]].insert(w[0]);
            }
        }
        assert!(
            leads.iter().all(|&n| n <= 3),
            "one config leads too often: {leads:?}"
        );
        // Each follows many different neighbours, not one (a plain rotation gives 1 or 2).
        for (c, b) in before.iter().enumerate() {
            assert!(b.len() >= 8, "config {c} follows only {b:?}");
        }
    }

    #[test]
    fn a_ratio_can_be_steady_while_the_clock_drifts() {
        // Both the row and its floor slow down by 40% in the later rounds.
        let floor = [1.0, 1.0, 1.4, 1.4, 1.0];
        let row = [2.0, 2.02, 2.8, 2.78, 1.99];
        assert!(ratio_spread(&row, &floor) < 1.02);
        assert!(ratio_spread(&[1.0, 2.0], &[1.0, 1.0]) > 1.5);
        assert!(ratio_spread(&[1.0, 1.0], &[0.0, 1.0]).is_nan());
    }

    #[test]
    fn the_median_of_an_even_count_is_the_mean_of_the_middle_two() {
        assert_eq!(percentile(&[1.0, 2.0, 3.0, 10.0], 0.5), 2.5);
        assert_eq!(percentile(&[1.0, 3.0], 0.5), 2.0);
        assert_eq!(percentile(&[4.0], 0.9), 4.0);
        assert!(percentile(&[], 0.5).is_nan());
    }

    #[test]
    fn no_configs_give_an_empty_round() {
        assert!(round_order(0, 5, 3).is_empty());
    }

    #[test]
    fn a_row_whose_rounds_disagree_by_more_than_ten_percent_is_unstable() {
        let samples = [1.0; 8];
        let steady = Timing::from_samples(&samples, &[1.0, 1.02, 0.99, 1.05], TimeSource::CpuWall);
        assert!(!steady.unstable(), "{steady:?}");
        let drifting = Timing::from_samples(&samples, &[1.0, 1.0, 1.3, 1.3], TimeSource::CpuWall);
        assert!(drifting.unstable(), "{drifting:?}");
        let empty = Timing::from_samples(&[], &[], TimeSource::CpuWall);
        assert!(empty.unstable(), "no rounds is no result: {empty:?}");
        let quantized =
            Timing::from_samples(&samples, &[0.0, 0.0, 0.0, 0.001], TimeSource::CpuWall);
        assert!(
            quantized.unstable(),
            "rounds at zero are quantization: {quantized:?}"
        );
    }

    #[test]
    fn warm_up_ends_when_two_rounds_agree_after_its_minimum_time() {
        let schedule = Schedule {
            passes: 1,
            rounds: 1,
            max_rounds: 1,
            budget_ms: f64::INFINITY,
            warmup_ms: 0.0,
            max_warmup_rounds: 100,
            max_warmup_ms: f64::INFINITY,
        };
        let mut w = WarmUp::new(schedule);
        for total in [10.0, 6.0, 4.0, 3.0] {
            w.update(total, schedule);
            assert!(!w.done, "still ramping at {total}");
        }
        w.update(3.05, schedule);
        assert!(w.done);
        let capped = Schedule {
            max_warmup_rounds: 2,
            ..schedule
        };
        let mut w = WarmUp::new(capped);
        w.update(10.0, capped);
        w.update(5.0, capped);
        assert!(w.done, "the cap ends warm-up");
        let timed_out = Schedule {
            max_warmup_ms: 0.0,
            ..schedule
        };
        let mut w = WarmUp::new(timed_out);
        w.update(10.0, timed_out);
        assert!(w.done, "the time cap ends warm-up");
    }
}
