//! The browser's bench mode: the page opened with
//! `?bench=1&w=640&h=480&frames=200#v1&sh=gouraud&…` renders the scene of
//! that link fragment (the seed without one) `frames` times offscreen
//! through the `Renderer`, on eframe's own device (WebGL2 needs the canvas
//! to get one), then sets `document.title` to `DONE {json}`; a bad query
//! sets `ERROR message`. The older `?bench=seed&shading=phong&segments=N`
//! is a shorthand, turned into the same state.
//!
//! Each frame finishes before the next starts: a one-pixel read-back is
//! awaited after each, as a WebGL page would call `readPixels`. A map
//! resolves only after control returns to the event loop, so the loop is
//! asynchronous and yields with a `MessageChannel` post (not `setTimeout`,
//! which clamps to 4 ms). What it measures is frame latency including that
//! read-back, as a peer's synchronous `readPixels` loop does.
//!
//! The query parser is plain Rust, tested natively; the loop is the browser's.

use crate::scene::quote::Quoted;
use crate::scene::state::{ModelRef, State, StateError, VERSION};
use crate::scene::{Shading, limits, link};

/// What the bench page renders.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchRequest {
    /// The scene, as a link holds it ([`crate::import::resolve::resolve`] makes it).
    pub state: State,
    /// Target width.
    pub width: u32,
    /// Target height.
    pub height: u32,
    /// Timed frames.
    pub frames: u32,
}

/// The largest side the bench page renders: what WebGL2 guarantees at least
/// (its MAX_TEXTURE_SIZE is 4096 or more on every implementation wgpu runs on).
pub const MAX_SIDE: u32 = 4096;

/// Most frames one page load times: 100,000 (over a minute even for a
/// one-pixel frame; more is a typo).
pub const MAX_FRAMES: u32 = 100_000;

/// A query the bench page refuses, naming the key.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum QueryError {
    /// A key the page does not know.
    #[error(
        "unknown query key '{0}' (the bench page takes bench, shading, w, h, frames, segments)"
    )]
    UnknownKey(Quoted),
    /// The link fragment does not read.
    #[error("the page's link: {0}")]
    Link(#[from] StateError),
    /// The scene given twice: as a shorthand key and as a link.
    #[error("?{0}= sets the scene, and so does the link: give one (?bench=1 with a link)")]
    Both(&'static str),
    /// A value outside what its key takes.
    #[error("?{key}={value}: {expected}")]
    BadValue {
        /// The key.
        key: &'static str,
        /// The value given, quoted.
        value: Quoted,
        /// What it takes.
        expected: String,
    },
}

fn bad(key: &'static str, value: &str, expected: impl Into<String>) -> QueryError {
    QueryError::BadValue {
        key,
        value: Quoted::new(value),
        expected: expected.into(),
    }
}

fn number(key: &'static str, value: &str, max: u32) -> Result<u32, QueryError> {
    match value.parse::<u32>() {
        Ok(v) if (1..=max).contains(&v) => Ok(v),
        _ => Err(bad(
            key,
            value,
            format!("expected a whole number from 1 to {max}"),
        )),
    }
}

/// The bench request in a page's query string (`?a=b&c=d`, with or without
/// the `?`) and its address's fragment (the link, with or without its `#`,
/// or empty); `None` when the query has no `bench` key (the ordinary viewer).
pub fn parse(query: &str, fragment: &str) -> Option<Result<BenchRequest, QueryError>> {
    let pairs: Vec<(&str, &str)> = query
        .trim_start_matches('?')
        .split('&')
        .filter(|p| !p.is_empty())
        .map(|p| p.split_once('=').unwrap_or((p, "")))
        .collect();
    pairs
        .iter()
        .any(|(k, _)| *k == "bench")
        .then(|| request(&pairs, fragment.trim_start_matches('#')))
}

/// The shorthand's scene: `bench=seed|sphere|torus`, `shading`, `segments`.
struct Shorthand {
    model: Option<&'static str>,
    shading: Option<Shading>,
    segments: Option<u32>,
}

impl Shorthand {
    /// The state it stands for, over the seed.
    fn state(&self) -> Result<State, QueryError> {
        let segments = self.segments.unwrap_or(64);
        let model = match (self.model, self.segments) {
            (Some("sphere"), _) => Some(ModelRef::Sphere { segments }),
            (Some("torus"), _) => Some(ModelRef::Torus { segments }),
            (_, Some(n)) => {
                return Err(bad(
                    "segments",
                    &n.to_string(),
                    "only bench=sphere and bench=torus have segments",
                ));
            }
            _ => None,
        };
        Ok(State {
            version: VERSION,
            model,
            shading: self.shading,
            ..State::default()
        })
    }
}

fn request(pairs: &[(&str, &str)], fragment: &str) -> Result<BenchRequest, QueryError> {
    let (mut width, mut height, mut frames) = (640, 480, 200);
    let mut short = Shorthand {
        model: None,
        shading: None,
        segments: None,
    };
    for &(key, value) in pairs {
        match key {
            "bench" => {
                short.model = match value {
                    "1" => None,
                    "seed" => Some("seed"),
                    "sphere" => Some("sphere"),
                    "torus" => Some("torus"),
                    _ => {
                        return Err(bad(
                            "bench",
                            value,
                            "expected 1 (the link's scene), seed, sphere or torus",
                        ));
                    }
                }
            }
            "shading" => {
                short.shading = Some(Shading::from_name(value).ok_or_else(|| {
                    bad(
                        "shading",
                        value,
                        format!("expected {}", Shading::expected()),
                    )
                })?);
            }
            "w" => width = number("w", value, MAX_SIDE)?,
            "h" => height = number("h", value, MAX_SIDE)?,
            "frames" => frames = number("frames", value, MAX_FRAMES)?,
            "segments" => {
                let n = number("segments", value, limits::MAX_SEGMENTS)?;
                limits::segments(n).map_err(|e| bad("segments", value, e.to_string()))?;
                short.segments = Some(n);
            }
            other => return Err(QueryError::UnknownKey(Quoted::new(other))),
        }
    }
    let given = [
        ("bench", short.model.is_some()),
        ("shading", short.shading.is_some()),
        ("segments", short.segments.is_some()),
    ]
    .into_iter()
    .find_map(|(key, set)| set.then_some(key));
    let state = match (fragment.is_empty(), given) {
        (true, _) => short.state()?,
        (false, None) => link::decode(fragment)?,
        (false, Some(key)) => return Err(QueryError::Both(key)),
    };
    Ok(BenchRequest {
        state,
        width,
        height,
        frames,
    })
}

/// The page's result, as the JSON after `DONE `.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchResult {
    /// Wall time of all timed frames over their count, in ms.
    pub ms_per_frame: f64,
    /// The median frame's wall time, in ms.
    pub median_ms: f64,
    /// Frames timed.
    pub frames: u32,
    /// The adapter and backend.
    pub backend: String,
    /// The model's name.
    pub scene: &'static str,
    /// The scheme.
    pub shading: &'static str,
    /// Target width.
    pub width: u32,
    /// Target height.
    pub height: u32,
    /// What the wall time is.
    pub method: &'static str,
    /// Median GPU time of the render pass from timestamp queries, where the
    /// browser gives them (WebGPU's `timestamp-query`), else null.
    pub gpu_ms_median: Option<f64>,
    /// Frames whose timestamps were read (a frame whose timestamp read was
    /// still under way when it started goes untimed on the GPU).
    pub gpu_samples: usize,
    /// What to know about those timestamps.
    pub timestamp_note: &'static str,
}

impl BenchResult {
    /// The JSON the page puts after `DONE `.
    pub fn to_json(&self) -> String {
        serde_json::json!({
            "ms_per_frame": self.ms_per_frame,
            "median_ms": self.median_ms,
            "frames": self.frames,
            "backend": self.backend,
            "scene": self.scene,
            "shading": self.shading,
            "width": self.width,
            "height": self.height,
            "method": self.method,
            "gpu_ms_median": self.gpu_ms_median,
            "gpu_samples": self.gpu_samples,
            "timestamp_note": self.timestamp_note,
        })
        .to_string()
    }
}

/// Said in every result.
pub const METHOD: &str = "frame latency: render pass plus an awaited 1-pixel read-back per frame, \
                          like a WebGL page's readPixels loop";

/// Said with the GPU times.
pub const TIMESTAMP_NOTE: &str =
    "Chromium quantizes WebGPU timestamps (to 100 us without developer flags)";

#[cfg(target_arch = "wasm32")]
pub use web::{now_ms, start};

#[cfg(target_arch = "wasm32")]
mod web {
    use wasm_bindgen::JsCast as _;
    use wasm_bindgen::prelude::*;

    use super::{BenchRequest, BenchResult, METHOD, TIMESTAMP_NOTE};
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
    enum PageError {
        /// The query or its link.
        #[error(transparent)]
        Query(#[from] super::QueryError),
        /// The link's scene can't be made.
        #[error("the page's scene: {0}")]
        Resolve(#[from] ResolveError),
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

    fn median(v: &mut [f64]) -> Option<f64> {
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).copied()
    }

    /// What one frame needs: the scene, its renderer and target, the
    /// one-pixel read-back, the timer, and the channel to yield through.
    struct Frame {
        scene: Scene,
        renderer: Renderer,
        target: OffscreenTarget,
        pixel: AsyncRead,
        timer: Option<GpuTimer>,
        channel: web_sys::MessageChannel,
    }

    impl Frame {
        fn new(
            device: &wgpu::Device,
            queue: &wgpu::Queue,
            r: &BenchRequest,
        ) -> Result<Self, PageError> {
            let scene = resolve(&r.state, None, None)?.scene;
            Ok(Frame {
                scene,
                renderer: Renderer::new(device),
                target: OffscreenTarget::new(device, r.width, r.height, DISPLAY_FORMAT)?,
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

        /// Records the pass (timed where the timer is free) and the copy of
        /// one pixel, and submits them.
        fn submit(
            &mut self,
            device: &wgpu::Device,
            queue: &wgpu::Queue,
        ) -> Result<(), RenderError> {
            let mut encoder = device.create_command_encoder(&Default::default());
            let options = PassOptions {
                timestamp_writes: self.timer.as_ref().and_then(|t| t.writes(0)),
                ..Default::default()
            };
            let timed = options.timestamp_writes.is_some();
            let target = RenderTarget::from(&self.target);
            self.renderer
                .encode(device, queue, &mut encoder, &self.scene, &target, options)?;
            if timed && let Some(t) = &mut self.timer {
                t.resolve(&mut encoder, 1);
            }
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
            queue.submit([encoder.finish()]);
            if timed && let Some(t) = &self.timer {
                t.start_read();
            }
            self.pixel.start();
            Ok(())
        }

        /// One frame, waited for: its wall time, and its GPU time where read.
        async fn run(
            &mut self,
            device: &wgpu::Device,
            queue: &wgpu::Queue,
        ) -> Result<(f64, Option<f64>), RenderError> {
            let started = now_ms();
            self.submit(device, queue)?;
            loop {
                if let Some(r) = self.pixel.collect(device) {
                    r?;
                    break;
                }
                yield_now(&self.channel).await;
            }
            let ms = now_ms() - started;
            // The timestamps were mapped beside the pixel: taken if there.
            let gpu = self.timer.as_ref().and_then(|t| t.collect(device));
            Ok((ms, gpu.and_then(|v| v.first().copied())))
        }
    }

    async fn run(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        backend: String,
        r: BenchRequest,
    ) -> Result<BenchResult, PageError> {
        let mut frame = Frame::new(device, queue, &r)?;
        for _ in 0..WARMUP {
            frame.run(device, queue).await?;
        }
        let (mut wall, mut gpu) = (Vec::new(), Vec::new());
        let started = now_ms();
        for _ in 0..r.frames {
            let (ms, pass) = frame.run(device, queue).await?;
            wall.push(ms);
            gpu.extend(pass);
        }
        let total = now_ms() - started;
        Ok(BenchResult {
            ms_per_frame: total / f64::from(r.frames),
            median_ms: median(&mut wall).unwrap_or(f64::NAN),
            frames: r.frames,
            backend,
            scene: frame.scene.model().name(),
            shading: frame.scene.shading.name(),
            width: r.width,
            height: r.height,
            method: METHOD,
            gpu_samples: gpu.len(),
            gpu_ms_median: median(&mut gpu),
            timestamp_note: TIMESTAMP_NOTE,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::resolve::resolve;

    #[test]
    fn no_bench_key_is_the_ordinary_viewer() {
        assert_eq!(parse("", ""), None);
        assert_eq!(parse("?x=1", "#v1&n=3"), None);
    }

    #[test]
    fn the_shorthand_is_the_state_of_the_same_link() {
        let r = parse("?bench=seed&shading=gouraud&w=640&h=480&frames=200", "")
            .unwrap()
            .unwrap();
        let same = parse("?bench=1&w=640&h=480&frames=200", "#v1&sh=gouraud")
            .unwrap()
            .unwrap();
        assert_eq!((r.width, r.height, r.frames), (640, 480, 200));
        let scene = |r: &BenchRequest| resolve(&r.state, None, None).unwrap().scene;
        let link_of = |r: &BenchRequest| link::encode(&State::of(&scene(r)));
        assert_eq!(link_of(&r), link_of(&same));
        assert_eq!(scene(&r).shading, Shading::Gouraud);
        let s = parse("bench=sphere&segments=128&shading=flat", "")
            .unwrap()
            .unwrap();
        assert_eq!(s.state.model, Some(ModelRef::Sphere { segments: 128 }));
        assert_eq!(s.state.shading, Some(Shading::Flat));
        // Without a link or a shorthand: the seed.
        let seed = parse("bench=1", "").unwrap().unwrap();
        assert_eq!(seed.state.model(), ModelRef::Seed);
    }

    #[test]
    fn a_link_carries_every_scene_value() {
        let r = parse("bench=1&frames=10", "v1&m=torus:12&sp=blinn&n=64")
            .unwrap()
            .unwrap();
        let scene = resolve(&r.state, None, None).unwrap().scene;
        assert_eq!(scene.material.shininess, 64.0);
        assert_eq!(scene.material.specular, crate::model::Lobe::Blinn);
    }

    #[test]
    fn the_result_is_json_with_the_fields_the_page_promises() {
        let r = BenchResult {
            ms_per_frame: 1.5,
            median_ms: 1.25,
            frames: 200,
            backend: "SwiftShader (Gl)".into(),
            scene: "seed",
            shading: "phong",
            width: 640,
            height: 480,
            method: METHOD,
            gpu_ms_median: None,
            gpu_samples: 0,
            timestamp_note: TIMESTAMP_NOTE,
        };
        let v: serde_json::Value = serde_json::from_str(&r.to_json()).unwrap();
        assert_eq!(v["ms_per_frame"], 1.5);
        assert_eq!(v["backend"], "SwiftShader (Gl)");
        assert!(v["gpu_ms_median"].is_null());
    }

    #[test]
    fn bad_queries_name_their_key() {
        for (query, key) in [
            ("?bench=teapot", "bench"),
            ("?bench=seed&shading=blinn", "shading"),
            ("?bench=seed&w=0", "w"),
            ("?bench=seed&h=99999", "h"),
            ("?bench=seed&frames=-3", "frames"),
            ("?bench=seed&frames=1e9", "frames"),
            ("?bench=seed&segments=64", "segments"),
            ("?bench=torus&segments=2", "segments"),
        ] {
            let e = parse(query, "").unwrap().unwrap_err();
            assert!(
                e.to_string().starts_with(&format!("?{key}=")),
                "{query}: {e}"
            );
        }
        let e = parse("?bench=seed&frame=10", "").unwrap().unwrap_err();
        assert_eq!(e, QueryError::UnknownKey(Quoted::new("frame")));
        let e = parse("?bench=seed", "#v1&n=3").unwrap().unwrap_err();
        assert_eq!(e, QueryError::Both("bench"));
        let e = parse("?bench=1&shading=flat", "#v1&n=3")
            .unwrap()
            .unwrap_err();
        assert!(e.to_string().starts_with("?shading= sets the scene"), "{e}");
        let e = parse("?bench=1", "#v9&n=3").unwrap().unwrap_err();
        assert!(e.to_string().contains("version 9"), "{e}");
    }
}
