//! The browser's bench mode: the page opened with
//! `?bench=1&w=640&h=480&frames=200#v1&sh=gouraud&…` renders the scene of
//! that link fragment (the seed without one) `frames` times offscreen
//! through the `Renderer`, on eframe's own device (WebGL2 needs the canvas
//! to get one), then sets `document.title` to `DONE {json}`; a bad query
//! sets `ERROR message`. The older `?bench=seed&shading=phong&segments=N`
//! is a shorthand, turned into the same state.
//!
//! By default (`readback=frame`) each frame finishes before the next
//! starts: a one-pixel read-back is awaited after each, as a WebGL page
//! would call `readPixels`. A map resolves only after control returns to
//! the event loop, so the loop is asynchronous and yields with a
//! `MessageChannel` post (not `setTimeout`, which clamps to 4 ms). That
//! measures frame latency including the read-back. `readback=end` measures
//! throughput: every frame submitted, the event loop run between frames
//! (a yield, no wait for the GPU), then one awaited read-back, the wall
//! time over the frames. `pass=floor` draws the
//! scheme's floor (positions only) and `pass=empty` a pass that only
//! clears, to see the per-fragment work and the per-frame overhead apart.
//!
//! A link with a grid (`gr=`) times each pane against the others: rounds
//! in turn, pane by pane, and each pane's median frame time and ratio to
//! pane 1 (the viewer's "Measure this grid" in the browser runs the same).
//!
//! The query parser is plain Rust, tested natively; the loop is the browser's
//! (`bench_page/web.rs`).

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
    /// How frames are waited for.
    pub readback: Readback,
    /// What each frame draws.
    pub pass: PagePass,
}

crate::named_enum! {
    /// How the bench page waits for its frames (`readback=`).
    #[derive(Default)]
    pub enum Readback: "read-back" {
        /// Each frame's 1-pixel read-back awaited before the next: latency.
        #[default]
        Frame = ("frame", "frame latency: render pass plus an awaited 1-pixel read-back per frame, like a WebGL page's readPixels loop"),
        /// Every frame submitted back to back, then one awaited read-back: throughput.
        End = ("end", "throughput: every frame submitted, the page's event loop run between frames without waiting for the GPU, then one awaited 1-pixel read-back; wall time over the frames"),
    }
}

crate::named_enum! {
    /// What each of the bench page's frames draws (`pass=`).
    #[derive(Default)]
    pub enum PagePass: "pass" {
        /// The scene.
        #[default]
        Scene = ("scene", "the scene"),
        /// The scheme's floor: the same mesh, positions only, a constant colour.
        Floor = ("floor", "the scheme's floor"),
        /// A pass that only clears its target: the per-frame overhead.
        Empty = ("empty", "an empty pass"),
    }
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
        "unknown query key '{0}' (the bench page takes bench, shading, w, h, frames, segments, readback, pass)"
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
    let (mut readback, mut pass) = (Readback::Frame, PagePass::Scene);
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
            "readback" => {
                readback = Readback::from_name(value).ok_or_else(|| {
                    bad(
                        "readback",
                        value,
                        format!("expected {}", Readback::expected()),
                    )
                })?;
            }
            "pass" => {
                pass = PagePass::from_name(value).ok_or_else(|| {
                    bad("pass", value, format!("expected {}", PagePass::expected()))
                })?;
            }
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
        readback,
        pass,
    })
}

/// The page's result, as the JSON after `DONE `.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchResult {
    /// Wall time of all timed frames over their count, in ms.
    pub ms_per_frame: f64,
    /// The median frame's wall time, in ms.
    pub median_ms: f64,
    /// Frames timed (with a grid, each pane's: whole rounds, [`pane_rounds`]).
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
    /// What the wall time is (the read-back mode's title).
    pub method: &'static str,
    /// The read-back mode's name.
    pub readback: &'static str,
    /// What each frame drew.
    pub pass: &'static str,
    /// With a grid, each pane's times (pane 1 first); else empty.
    pub panes: Vec<PaneTime>,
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
            "readback": self.readback,
            "pass": self.pass,
            "panes": self.panes.iter().map(PaneTime::to_json).collect::<Vec<_>>(),
        })
        .to_string()
    }
}

/// One grid pane's time on the bench page.
#[derive(Clone, Debug, PartialEq)]
pub struct PaneTime {
    /// The pane's settings, as its caption's first line.
    pub label: String,
    /// Its median frame time over the rounds, in ms.
    pub median_ms: f64,
    /// The median over the rounds of its frame time over pane 1's in the same round.
    pub ratio: f64,
}

impl PaneTime {
    fn to_json(&self) -> serde_json::Value {
        serde_json::json!({"label": self.label, "median_ms": self.median_ms, "ratio": self.ratio})
    }
}

/// Each pane's median and median ratio to pane 1 from per-round times
/// (`rounds[r][p]`: round r, pane p): the bench's interleaved rule, where
/// a ratio is taken within a round, so a drift between rounds cancels.
pub fn pane_medians(rounds: &[Vec<f64>]) -> Vec<(f64, f64)> {
    let panes = rounds.first().map_or(0, Vec::len);
    (0..panes)
        .map(|p| {
            let mut times: Vec<f64> = rounds.iter().map(|r| r[p]).collect();
            let mut ratios: Vec<f64> = rounds.iter().map(|r| r[p] / r[0]).collect();
            (median(&mut times), median(&mut ratios))
        })
        .collect()
}

/// A grid's rounds: each pane in turn this many times at most, so that a
/// drift over the run cancels in the ratios.
pub const PANE_ROUNDS: u32 = 10;

/// How `frames` frames a pane are timed: (rounds, frames a round); each
/// pane is timed rounds × frames a round, which is `frames` rounded down
/// to whole rounds (and at least one frame).
pub fn pane_rounds(frames: u32) -> (u32, u32) {
    let rounds = PANE_ROUNDS.min(frames).max(1);
    (rounds, (frames / rounds).max(1))
}

/// The median (the upper of the two middle values), NaN for none.
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

/// Said with the GPU times.
pub const TIMESTAMP_NOTE: &str =
    "Chromium quantizes WebGPU timestamps (to 100 us without developer flags)";

#[cfg(target_arch = "wasm32")]
mod web;
#[cfg(target_arch = "wasm32")]
pub use web::{now_ms, start, time_panes};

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
            method: Readback::Frame.title(),
            readback: "frame",
            pass: "scene",
            panes: vec![PaneTime {
                label: "Phong".into(),
                median_ms: 1.0,
                ratio: 1.0,
            }],
            gpu_ms_median: None,
            gpu_samples: 0,
            timestamp_note: TIMESTAMP_NOTE,
        };
        let v: serde_json::Value = serde_json::from_str(&r.to_json()).unwrap();
        assert_eq!(v["ms_per_frame"], 1.5);
        assert_eq!(v["backend"], "SwiftShader (Gl)");
        assert!(v["gpu_ms_median"].is_null());
        assert_eq!(v["panes"][0]["ratio"], 1.0);
        assert_eq!(v["readback"], "frame");
    }

    #[test]
    fn the_modes_are_read_by_name() {
        let r = parse("bench=seed&readback=end&pass=floor", "")
            .unwrap()
            .unwrap();
        assert_eq!((r.readback, r.pass), (Readback::End, PagePass::Floor));
        let r = parse("bench=seed", "").unwrap().unwrap();
        assert_eq!((r.readback, r.pass), (Readback::Frame, PagePass::Scene));
        for (query, key) in [
            ("bench=1&readback=later", "readback"),
            ("bench=1&pass=none", "pass"),
        ] {
            let e = parse(query, "").unwrap().unwrap_err();
            assert!(e.to_string().starts_with(&format!("?{key}=")), "{e}");
        }
    }

    #[test]
    fn a_grid_s_frames_are_whole_rounds() {
        assert_eq!(pane_rounds(30), (10, 3));
        assert_eq!(pane_rounds(15), (10, 1), "15 frames: 10 are timed");
        assert_eq!(pane_rounds(4), (4, 1));
        assert_eq!(pane_rounds(200), (10, 20));
    }

    #[test]
    fn a_pane_s_ratio_is_taken_within_each_round() {
        // Pane 2 is twice pane 1 in every round, while both drift by 10×
        // from round to round: its ratio is exactly 2, its median time the middle round's.
        let rounds = vec![vec![1.0, 2.0], vec![10.0, 20.0], vec![100.0, 200.0]];
        assert_eq!(pane_medians(&rounds), vec![(10.0, 1.0), (20.0, 2.0)]);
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
