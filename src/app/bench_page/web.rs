//! The bench page's loop in the browser ([`super`] says what it measures):
//! one renderer, target and one-pixel read-back for every frame, the
//! scene's or each grid pane's, waited for through the event loop.

use wasm_bindgen::JsCast as _;
use wasm_bindgen::prelude::*;

use super::{
    BenchRequest, BenchResult, PagePass, PaneTime, Readback, TIMESTAMP_NOTE, median, pane_medians,
};
use crate::app::panel::grid::{GridLinkError, decode};
use crate::import::resolve::{ResolveError, resolve};
use crate::render::RenderError;
use crate::render::readback::AsyncRead;
use crate::render::renderer::{PassOptions, RenderTarget};
use crate::render::target::DISPLAY_FORMAT;
use crate::render::timer::GpuTimer;
use crate::render::{OffscreenTarget, Renderer};
use crate::scene::Scene;

/// Why the bench page gave no result (its title says `ERROR` and this).
#[derive(Debug, thiserror::Error)]
pub enum PageError {
    /// The query or its link.
    #[error(transparent)]
    Query(#[from] super::QueryError),
    /// The link's scene can't be made.
    #[error("the page's scene: {0}")]
    Resolve(#[from] ResolveError),
    /// The link's grid does not read.
    #[error("the page's grid: {0}")]
    Grid(#[from] GridLinkError),
    /// The GPU side failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// The browser refused a call, with its own value.
    #[error("the browser: {0}")]
    Browser(String),
}

/// Milliseconds since navigation start.
pub fn now_ms() -> f64 {
    web_sys::window()
        .and_then(|w| w.performance())
        .map_or(0.0, |p| p.now())
}

/// Untimed frames first: pipeline creation and the driver's first-use costs.
const WARMUP: u32 = 10;

/// Reads the page's query; in bench mode, starts the loop on eframe's
/// device and reports into `document.title`.
pub fn start(cc: &eframe::CreationContext<'_>) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let query = window.location().search().unwrap_or_default();
    let fragment = window.location().hash().unwrap_or_default();
    let Some(request) = super::parse(&query, &fragment) else {
        return;
    };
    let Some(rs) = cc.wgpu_render_state.as_ref() else {
        return title("ERROR eframe started without its wgpu renderer");
    };
    let (device, queue) = (rs.device.clone(), rs.queue.clone());
    let backend = crate::render::context::adapter_label(&rs.adapter.get_info());
    wasm_bindgen_futures::spawn_local(async move {
        let outcome = match request {
            Ok(r) => run(&device, &queue, backend, r).await,
            Err(e) => Err(e.into()),
        };
        match outcome {
            Ok(result) => title(&format!("DONE {}", result.to_json())),
            Err(e) => {
                log::error!("bench page: {e}");
                title(&format!("ERROR {e}"));
            }
        }
    });
}

fn title(text: &str) {
    if let Some(d) = web_sys::window().and_then(|w| w.document()) {
        d.set_title(text);
    }
}

/// How long a wait polls without sleeping: a frame done by then is timed
/// to the event loop's grain, a longer one to a timer's (1 ms, 4 ms once
/// timers nest five deep).
const SPIN_MS: f64 = 0.5;

/// Sleeps about `ms` milliseconds on a browser timer (at once where the
/// page has no window, which a bench page always has).
async fn sleep_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _reject| {
        let slept = web_sys::window().and_then(|w| {
            w.set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms)
                .ok()
        });
        if slept.is_none() {
            let _ = resolve.call0(&JsValue::NULL);
        }
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

/// Returns to the event loop once, through a `MessageChannel` post.
async fn yield_now(channel: &web_sys::MessageChannel) {
    let promise = js_sys::Promise::new(&mut |resolve, _reject| {
        let on_message = Closure::once_into_js(move || {
            let _ = resolve.call0(&JsValue::NULL);
        });
        channel
            .port1()
            .set_onmessage(Some(on_message.unchecked_ref()));
        let _ = channel.port2().post_message(&JsValue::NULL);
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

/// What every frame uses: the renderer, its target, the one-pixel
/// read-back, the timer, and the channel to yield through.
struct Bench {
    renderer: Renderer,
    target: OffscreenTarget,
    pixel: AsyncRead,
    timer: Option<GpuTimer>,
    channel: web_sys::MessageChannel,
}

impl Bench {
    fn new(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        (width, height): (u32, u32),
    ) -> Result<Self, PageError> {
        Ok(Bench {
            renderer: Renderer::new(device),
            target: OffscreenTarget::new(device, width, height, DISPLAY_FORMAT)?,
            pixel: AsyncRead::new(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("bench page pixel"),
                size: u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            })),
            timer: GpuTimer::new(device, queue, 1),
            channel: web_sys::MessageChannel::new()
                .map_err(|e| PageError::Browser(format!("{e:?}")))?,
        })
    }

    /// Records one frame of `pass` (timed where `read` and the timer is
    /// free), with the copy of one pixel where `read`, and submits it.
    fn submit(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        pass: PagePass,
        read: bool,
    ) -> Result<(), RenderError> {
        let mut encoder = device.create_command_encoder(&Default::default());
        let timestamp_writes = match (read, &self.timer) {
            (true, Some(t)) => t.writes(0),
            _ => None,
        };
        let timed = timestamp_writes.is_some();
        match pass {
            PagePass::Empty => {
                let t = &self.target;
                drop(crate::render::pass::begin(
                    &mut encoder,
                    &t.color_view,
                    &t.depth_view,
                    timestamp_writes,
                ));
            }
            PagePass::Scene | PagePass::Floor => {
                let options = PassOptions {
                    timestamp_writes,
                    floor: pass == PagePass::Floor,
                    ..Default::default()
                };
                let target = RenderTarget::from(&self.target);
                self.renderer
                    .encode(device, queue, &mut encoder, scene, &target, options)?;
            }
        }
        if timed && let Some(t) = &mut self.timer {
            t.resolve(&mut encoder, 1);
        }
        if read {
            self.copy_pixel(&mut encoder);
        }
        queue.submit([encoder.finish()]);
        if timed && let Some(t) = &self.timer {
            t.start_read();
        }
        if read {
            self.pixel.start();
        }
        Ok(())
    }

    fn copy_pixel(&self, encoder: &mut wgpu::CommandEncoder) {
        let one = wgpu::Extent3d {
            width: 1,
            height: 1,
            depth_or_array_layers: 1,
        };
        let layout = wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: None,
            rows_per_image: None,
        };
        let dst = wgpu::TexelCopyBufferInfo {
            buffer: self.pixel.buffer(),
            layout,
        };
        encoder.copy_texture_to_buffer(self.target.color.as_image_copy(), dst, one);
    }

    /// Waits, through the event loop, for the pixel read started last:
    /// polling at once for the first `SPIN_MS`, then once a timer tick, so
    /// the page's thread sleeps while the GPU works. A loop of `yield_now`s
    /// alone kept a core busy for the whole wait: on a 2-core machine, one
    /// of the two SwiftShader draws with (docs/web.md, "The page's own
    /// thread"). The timers nest, so after five 1 ms sleeps they are
    /// clamped to 4 ms: a long wait (throughput's one read-back after every
    /// frame) polls less often. Timers set from a message task instead
    /// (never nested) woke the page three times a frame, not once, for no
    /// gain that showed through the run-to-run spread. The GPU's fences are
    /// polled at each `collect`.
    async fn wait(&mut self, device: &wgpu::Device) -> Result<(), RenderError> {
        let started = now_ms();
        loop {
            if let Some(r) = self.pixel.collect(device) {
                return r.map(|_| ());
            }
            if now_ms() - started < SPIN_MS {
                yield_now(&self.channel).await;
            } else {
                sleep_ms(1).await;
            }
        }
    }

    /// One frame, waited for: its wall time, and its GPU time where read.
    async fn latency(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        pass: PagePass,
    ) -> Result<(f64, Option<f64>), RenderError> {
        let started = now_ms();
        self.submit(device, queue, scene, pass, true)?;
        self.wait(device).await?;
        let ms = now_ms() - started;
        // The timestamps were mapped beside the pixel: taken if there.
        let gpu = self.timer.as_ref().and_then(|t| t.collect(device));
        Ok((ms, gpu.and_then(|v| v.first().copied())))
    }

    /// `n` frames submitted one after the other, the last with the
    /// read-back, waited for once: the wall time over `n`. Between frames
    /// the loop returns to the event loop without waiting for the GPU, as a
    /// page's frame loop does.
    async fn throughput(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        scene: &Scene,
        pass: PagePass,
        n: u32,
    ) -> Result<f64, RenderError> {
        let started = now_ms();
        for i in 0..n {
            self.submit(device, queue, scene, pass, i + 1 == n)?;
            if i + 1 < n {
                yield_now(&self.channel).await;
            }
        }
        self.wait(device).await?;
        let _ = self.timer.as_ref().and_then(|t| t.collect(device));
        Ok((now_ms() - started) / f64::from(n.max(1)))
    }

    /// One measurement of `n` frames of `scene` in `mode`: latency's median, or throughput.
    async fn measure(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        (scene, pass): (&Scene, PagePass),
        mode: Readback,
        n: u32,
    ) -> Result<f64, RenderError> {
        match mode {
            Readback::End => self.throughput(device, queue, scene, pass, n).await,
            Readback::Frame => {
                let mut wall = Vec::new();
                for _ in 0..n {
                    wall.push(self.latency(device, queue, scene, pass).await?.0);
                }
                Ok(median(&mut wall))
            }
        }
    }
}

/// Each scene timed against the others: `warmup` untimed frames each,
/// then `frames` frames each in rounds pane by pane; each pane's median
/// frame time and median ratio to the first.
async fn rounds_of(
    bench: &mut Bench,
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    scenes: &[Scene],
    (warmup, frames, mode, pass): (u32, u32, Readback, PagePass),
) -> Result<Vec<(f64, f64)>, RenderError> {
    for scene in scenes {
        bench
            .measure(device, queue, (scene, pass), mode, warmup)
            .await?;
    }
    let (rounds, per_round) = super::pane_rounds(frames);
    let mut times = Vec::new();
    for _ in 0..rounds {
        let mut round = Vec::new();
        for scene in scenes {
            round.push(
                bench
                    .measure(device, queue, (scene, pass), mode, per_round)
                    .await?,
            );
        }
        times.push(round);
    }
    Ok(pane_medians(&times))
}

/// "Measure this grid" in the browser: `scenes` at `size`, each pane's
/// median frame latency (wall time with the awaited read-back) in ms, timed
/// in rounds against the others on the viewer's own device, after
/// `warmup` untimed frames each, and its median ratio to pane 1 within a round.
pub async fn time_panes(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    scenes: &[Scene],
    size: (u32, u32),
    (warmup, frames): (u32, u32),
) -> Result<Vec<(f64, f64)>, PageError> {
    let mut bench = Bench::new(device, queue, size)?;
    let how = (warmup, frames, Readback::Frame, PagePass::Scene);
    Ok(rounds_of(&mut bench, device, queue, scenes, how).await?)
}

/// The request's scene, and with a grid each pane's label and scene.
fn scenes_of(r: &BenchRequest) -> Result<(Scene, Vec<(String, Scene)>), PageError> {
    let scene = resolve(&r.state, None, None)?.scene;
    let panes = match r.state.grid.as_deref() {
        Some(g) => decode(g)?
            .into_iter()
            .map(|p| (p.label(), p.apply(&scene)))
            .collect(),
        None => Vec::new(),
    };
    Ok((scene, panes))
}

async fn run(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    backend: String,
    r: BenchRequest,
) -> Result<BenchResult, PageError> {
    let (scene, panes) = scenes_of(&r)?;
    let mut bench = Bench::new(device, queue, (r.width, r.height))?;
    let mut result = BenchResult {
        ms_per_frame: f64::NAN,
        median_ms: f64::NAN,
        frames: r.frames,
        backend,
        scene: scene.model().name(),
        shading: scene.shading.name(),
        width: r.width,
        height: r.height,
        method: r.readback.title(),
        readback: r.readback.name(),
        pass: r.pass.name(),
        panes: Vec::new(),
        gpu_samples: 0,
        gpu_ms_median: None,
        timestamp_note: TIMESTAMP_NOTE,
    };
    if !panes.is_empty() {
        let scenes: Vec<Scene> = panes.iter().map(|(_, s)| s.clone()).collect();
        let how = (WARMUP, r.frames, r.readback, r.pass);
        let got = rounds_of(&mut bench, device, queue, &scenes, how).await?;
        result.panes = panes
            .into_iter()
            .zip(got)
            .map(|((label, _), (median_ms, ratio))| PaneTime {
                label,
                median_ms,
                ratio,
            })
            .collect();
        result.median_ms = result.panes[0].median_ms;
        result.ms_per_frame = result.median_ms;
        let (rounds, per_round) = super::pane_rounds(r.frames);
        result.frames = rounds * per_round;
        return Ok(result);
    }
    let what = (&scene, r.pass);
    bench
        .measure(device, queue, what, r.readback, WARMUP)
        .await?;
    if r.readback == Readback::End {
        let ms = bench
            .measure(device, queue, what, r.readback, r.frames)
            .await?;
        (result.ms_per_frame, result.median_ms) = (ms, ms);
        return Ok(result);
    }
    let (mut wall, mut gpu) = (Vec::new(), Vec::new());
    let started = now_ms();
    for _ in 0..r.frames {
        let (ms, pass) = bench.latency(device, queue, &scene, r.pass).await?;
        wall.push(ms);
        gpu.extend(pass);
    }
    result.ms_per_frame = (now_ms() - started) / f64::from(r.frames);
    result.median_ms = median(&mut wall);
    result.gpu_samples = gpu.len();
    result.gpu_ms_median = (!gpu.is_empty()).then(|| median(&mut gpu));
    Ok(result)
}
