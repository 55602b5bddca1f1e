//! "Measure this scene": the bench's short sweep of the scene on screen, on
//! a worker thread with its own `Renderer` on the viewer's device, so the UI
//! stays responsive while it runs (on 2-core lavapipe the GPU is the CPU, so
//! frames slow down, but none blocks on the sweep). The result is what the
//! "auto" button picks from. With your model on screen it is measured
//! beside the built-in lobe it is compared with (`SweepConfig::yours`), and
//! the panel plots both.

use crate::bench::BenchError;
use crate::bench::sweep::{Row, SweepConfig};
use crate::render::GpuContext;
use crate::scene::{Scene, SceneError, Shading};

/// Why "Measure this scene" gave no result.
#[derive(Debug, thiserror::Error)]
pub enum MeasureError {
    /// The sweep's own scenes are outside the limits (a bug: they are tested).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The sweep stopped.
    #[error(transparent)]
    Bench(#[from] BenchError),
    /// The browser page has one thread, and the sweep's reads block.
    #[error("not in the browser: the page has no worker threads (use the bench page, docs/web.md)")]
    NoThreads,
    /// The worker thread did not start.
    #[error("could not start the measurement thread: {0}")]
    Spawn(std::io::Error),
    /// The worker thread ended without a result.
    #[error("the measurement thread stopped")]
    Stopped,
}

/// What the worker sends back (the browser has no worker).
#[cfg_attr(target_arch = "wasm32", allow(dead_code))]
enum Message {
    /// Rows done so far, of all.
    Progress(usize, usize),
    /// The rows, or why the sweep stopped.
    Done(Result<Vec<Row>, MeasureError>),
}

/// A measurement: running, or its result.
pub struct Measurement {
    /// What was measured ("Sphere at 800×600"), for the plot's label.
    pub label: String,
    /// What the result holds for: the model kind, the material and the size.
    measured: Fingerprint,
    /// (done, total) rows while running.
    pub progress: Option<(usize, usize)>,
    /// The rows, once done.
    pub rows: Vec<Row>,
    /// Why it stopped, if it failed.
    pub error: Option<String>,
    receiver: Option<std::sync::mpsc::Receiver<Message>>,
}

/// What a measurement's pick depends on: the model kind (not its
/// tessellation, which the sweep varies), the material, the lights and the
/// target size. The camera may move: it changes the error little and the
/// pick less.
#[derive(Clone, Debug, PartialEq)]
struct Fingerprint {
    model: &'static str,
    material: crate::scene::Material,
    lights: Vec<crate::scene::Light>,
    size: (u32, u32),
    /// Your model's hash, where the scene has one.
    user: Option<u64>,
}

impl Fingerprint {
    fn of(scene: &Scene, size: (u32, u32)) -> Self {
        Fingerprint {
            model: scene.model().name(),
            material: scene.material,
            lights: scene.lights.clone(),
            size,
            user: scene.user.as_ref().map(|u| u.model.hash),
        }
    }
}

/// The sweep "Measure this scene" runs: the quick sweep's schedule and
/// tessellations plus the one on screen, at the viewport's size, at the
/// scene's own shininess and specular model.
pub fn config(scene: &Scene, size: (u32, u32), budget: f64) -> Result<SweepConfig, SceneError> {
    let mut c = SweepConfig::quick(budget)?.of_scene(scene.clone());
    c.resolutions = vec![size];
    c.shininess = vec![scene.material.shininess];
    c.specular = vec![scene.material.specular];
    // Your model beside the built-in lobe it is compared with.
    if scene.user.is_some() {
        c.yours = vec![true, false];
    }
    if let Some(n) = scene.model().segments() {
        c.segments.push(n);
        c.segments.sort_unstable();
        c.segments.dedup();
    }
    Ok(c)
}

impl Measurement {
    /// Starts the sweep of `scene` at `size` on `gpu`'s device; `wake` is
    /// called after each step so that the UI redraws only when there is news.
    pub fn start(
        gpu: GpuContext,
        scene: &Scene,
        size: (u32, u32),
        budget: f64,
        wake: impl Fn() + Send + 'static,
    ) -> Self {
        let label = format!("{} at {}×{}", scene.model().title(), size.0, size.1);
        #[cfg(target_arch = "wasm32")]
        {
            // The page has one thread, and the sweep's reads block.
            let _ = (gpu, budget, wake);
            let mut m = Measurement {
                label,
                measured: Fingerprint::of(scene, size),
                progress: None,
                rows: Vec::new(),
                error: None,
                receiver: None,
            };
            m.finish(Err(MeasureError::NoThreads));
            m
        }
        #[cfg(not(target_arch = "wasm32"))]
        {
            Self::spawn(gpu, scene, size, budget, wake, label)
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn spawn(
        gpu: GpuContext,
        scene: &Scene,
        size: (u32, u32),
        budget: f64,
        wake: impl Fn() + Send + 'static,
        label: String,
    ) -> Self {
        let (tx, rx) = std::sync::mpsc::channel();
        let config = config(scene, size, budget);
        let spawned = std::thread::Builder::new()
            .name("measure".into())
            .spawn(move || {
                let result = config.map_err(MeasureError::from).and_then(|config| {
                    let total = config.len();
                    let mut done = 0;
                    Ok(crate::bench::work::run(&gpu, &config, |_, rows| {
                        done += rows;
                        let _ = tx.send(Message::Progress(done, total));
                        wake();
                    })?)
                });
                let _ = tx.send(Message::Done(result));
                wake();
            });
        let mut m = Measurement {
            label,
            measured: Fingerprint::of(scene, size),
            progress: Some((0, 0)),
            rows: Vec::new(),
            error: None,
            receiver: Some(rx),
        };
        if let Err(e) = spawned {
            m.finish(Err(MeasureError::Spawn(e)));
        }
        m
    }

    fn finish(&mut self, result: Result<Vec<Row>, MeasureError>) {
        self.progress = None;
        self.receiver = None;
        match result {
            Ok(rows) => self.rows = rows,
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Takes what the worker sent since the last call. Never blocks.
    pub fn poll(&mut self) {
        let Some(rx) = &self.receiver else { return };
        let mut done = None;
        while let Ok(m) = rx.try_recv() {
            match m {
                Message::Progress(d, t) => self.progress = Some((d, t)),
                Message::Done(r) => done = Some(r),
            }
        }
        if let Some(r) = done {
            self.finish(r);
        } else if matches!(
            rx.try_recv(),
            Err(std::sync::mpsc::TryRecvError::Disconnected)
        ) {
            self.finish(Err(MeasureError::Stopped));
        }
    }

    /// Whether the sweep is still running.
    pub fn running(&self) -> bool {
        self.receiver.is_some()
    }

    /// Whether the result holds for `scene` at `size` (the same model kind,
    /// material, lights and size as measured).
    pub fn holds_for(&self, scene: &Scene, size: (u32, u32)) -> bool {
        self.measured == Fingerprint::of(scene, size)
    }

    /// The cheapest measured (scheme, segments) whose error meets `budget`.
    pub fn pick(&self, budget: f64) -> Option<(Shading, u32)> {
        let picks = crate::bench::picks::auto_picks(&self.rows, budget);
        let row = picks.into_iter().find_map(|p| p.row)?;
        Some((row.scheme.shading(), row.segments))
    }
}

impl super::PhongApp {
    /// Starts a requested measurement on the viewer's device, and takes in
    /// what a running one has sent.
    pub(super) fn update_measurement(&mut self, ctx: &egui::Context, frame: &eframe::Frame) {
        if std::mem::take(&mut self.measure_requested)
            && let Some(rs) = frame.wgpu_render_state()
        {
            let gpu = crate::render::GpuContext {
                adapter: rs.adapter.clone(),
                device: rs.device.clone(),
                queue: rs.queue.clone(),
            };
            let size = self.viewport_size();
            let wake = ctx.clone();
            self.measurement = Some(Measurement::start(
                gpu,
                &self.scene,
                size,
                self.view.budget,
                move || wake.request_repaint(),
            ));
        }
        let Some(m) = &mut self.measurement else {
            return;
        };
        m.poll();
        self.readout.measure = Some(measure_readout(m, &self.scene));
    }
}

/// The panel's view of a measurement: the shaded rows as plot points, the
/// frontier, the setting on screen marked.
fn measure_readout(m: &Measurement, scene: &Scene) -> super::panel::MeasureReadout {
    let shaded: Vec<&crate::bench::sweep::Row> =
        m.rows.iter().filter(|r| r.error.is_some()).collect();
    let segments = scene.model().segments().unwrap_or(0);
    super::panel::MeasureReadout {
        label: m.label.clone(),
        progress: m.progress,
        points: shaded
            .iter()
            .map(|r| super::panel::MeasurePoint {
                shading: r.scheme.shading(),
                segments: r.segments,
                ms: r.timing.median_ms,
                p99: r.error.map_or(f64::NAN, |e| e.shading.p99),
                yours: r.user_model.is_some(),
                current: r.scheme.shading() == scene.shading
                    && r.segments == segments
                    && r.user_model.is_some() == scene.user.is_some(),
            })
            .collect(),
        frontier: crate::bench::picks::frontier(&shaded),
        error: m.error.clone(),
    }
}
