//! The grid in the viewport: 3, 4 or 6 panes of the scene, each drawn by
//! the one renderer into its own texture at the pane's size with its own
//! settings (`panel::grid::Pane`), and captioned with those settings and
//! the pane's error against the f64 reference. The error is read back
//! asynchronously, as the heat-map is, and computed against the analytic
//! surface where the scene has one (the mistakes against the correct model).

use super::*;
use crate::render::target::PendingRead;

/// Each pane's texture and the state of its error.
#[derive(Default)]
pub(super) struct GridState {
    views: Vec<Option<Viewport>>,
    /// The read under way and the key of the image it reads.
    reads: Vec<Option<(Vec<u8>, PendingRead)>>,
    /// The key of the image the error is of, and the error.
    errors: Vec<Option<(Vec<u8>, PaneError)>>,
    /// "Measure this grid", running or done.
    timing: Option<GridTiming>,
    /// "Measure this grid" was clicked, to start on the next frame.
    pub(super) timing_requested: bool,
}

/// A pane's error against the f64 reference, (mean, p99) in levels, or why there is none.
pub type PaneError = Result<(f64, f64), NoPaneError>;

/// Why a pane has no error against the f64 reference.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NoPaneError {
    /// The scene has no analytic surface (a file, a plane, an edited mesh).
    #[error(transparent)]
    NoReference(#[from] crate::reference::analytic::Unavailable),
    /// The pane's pixels did not come back.
    #[error("its pixels did not come back: {0}")]
    Readback(String),
}

/// Why "Measure this grid" gave no times.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum GridTimingError {
    /// The worker thread did not start, or stopped without a result.
    #[error("the measurement thread did not start or stopped")]
    Stopped,
    /// The timing itself failed on the GPU (a frame refused, a lost device).
    #[error("{0}")]
    Render(String),
}

/// One pane's time from "Measure this grid".
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaneTiming {
    /// Its median time, in ms: GPU time on the desktop, frame time with the
    /// read-back in the browser.
    pub ms: f64,
    /// Its time over pane 1's: of the medians on the desktop (the bench's
    /// interleaved rule), the median of each round's ratio in the browser.
    pub ratio: f64,
}

/// Each pane's time, or why not.
pub type GridTimes = Result<Vec<PaneTiming>, GridTimingError>;

/// Columns and rows of `n` panes.
fn layout(n: usize) -> Option<(usize, usize)> {
    panel::grid::LAYOUTS
        .iter()
        .find(|(panes, _)| *panes == n)
        .map(|&(panes, cols)| (cols, panes.div_ceil(cols)))
}

impl PhongApp {
    /// The panes' size in pixels for a `width`×`height` viewport, where the grid is on.
    pub(super) fn pane_size(&self, width: u32, height: u32) -> Option<(u32, u32)> {
        let (cols, rows) = layout(self.view.grid)?;
        Some(((width / cols as u32).max(1), (height / rows as u32).max(1)))
    }

    /// Pane `i`'s scene.
    pub fn pane_scene(&self, i: usize) -> Option<Scene> {
        (i < self.view.grid).then(|| self.view.panes.get(i).map(|p| p.apply(&self.scene)))?
    }

    /// Draws every pane, and starts or collects their errors.
    pub(super) fn draw_grid(
        &mut self,
        ctx: &egui::Context,
        rs: &egui_wgpu::RenderState,
        width: u32,
        height: u32,
    ) -> Result<(), RenderError> {
        let Some((pw, ph)) = self.pane_size(width, height) else {
            return Ok(());
        };
        let n = self.view.grid;
        let g = &mut self.grid;
        g.views.resize_with(n, || None);
        g.reads.resize_with(n, || None);
        g.errors.resize_with(n, || None);
        for i in 0..n {
            let Some(scene) = self.pane_scene(i) else {
                continue;
            };
            Viewport::ensure(&mut self.grid.views[i], rs, pw, ph)?;
            let Some(v) = &self.grid.views[i] else {
                continue;
            };
            let mut encoder = rs.device.create_command_encoder(&Default::default());
            let target = RenderTarget::from(&v.target);
            self.renderer.encode(
                &rs.device,
                &rs.queue,
                &mut encoder,
                &scene,
                &target,
                PassOptions::default(),
            )?;
            rs.queue.submit([encoder.finish()]);
            self.pane_error(ctx, rs, i, &scene, (pw, ph))?;
        }
        Ok(())
    }

    /// Starts pane `i`'s read when its image is new; computes its error once read.
    fn pane_error(
        &mut self,
        ctx: &egui::Context,
        rs: &egui_wgpu::RenderState,
        i: usize,
        scene: &Scene,
        (w, h): (u32, u32),
    ) -> Result<(), RenderError> {
        let key = layers::scene_key(scene, w, h, 100 + i as u8);
        let g = &mut self.grid;
        let known = g.errors[i].as_ref().is_some_and(|(k, _)| *k == key);
        let reading = g.reads[i].as_ref().is_some_and(|(k, _)| *k == key);
        if !known
            && !reading
            && let Some(v) = &g.views[i]
        {
            g.reads[i] = Some((key.clone(), v.target.start_read(&rs.device, &rs.queue)?));
        }
        let Some((k, read)) = &g.reads[i] else {
            return Ok(());
        };
        match read.collect(&rs.device) {
            None => ctx.request_repaint(),
            Some(bytes) => {
                let error = bytes
                    .map_err(|e| NoPaneError::Readback(e.to_string()))
                    .and_then(|b| error_of(scene, w, h, b));
                g.errors[i] = Some((k.clone(), error));
                g.reads[i] = None;
            }
        }
        Ok(())
    }

    /// The panes and their captions over `rect`.
    pub(super) fn paint_grid(&self, painter: &egui::Painter, rect: egui::Rect) {
        let Some((cols, rows)) = layout(self.view.grid) else {
            return;
        };
        let cell = egui::vec2(rect.width() / cols as f32, rect.height() / rows as f32);
        let full = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        for i in 0..self.view.grid {
            let at = rect.min + egui::vec2((i % cols) as f32 * cell.x, (i / cols) as f32 * cell.y);
            let pane = egui::Rect::from_min_size(at, cell);
            if let Some(Some(v)) = self.grid.views.get(i) {
                let size = egui::vec2(v.target.width as f32, v.target.height as f32)
                    / painter.ctx().pixels_per_point();
                painter.image(
                    v.id,
                    egui::Rect::from_min_size(at, size),
                    full,
                    egui::Color32::WHITE,
                );
            }
            painter.rect_stroke(
                pane,
                0.0,
                egui::Stroke::new(1.0, egui::Color32::DARK_GRAY),
                egui::StrokeKind::Inside,
            );
            let error = match self.grid.errors.get(i).and_then(|e| e.as_ref()) {
                Some((_, Ok((mean, p99)))) => format!("f64: mean {mean:.2}, p99 {p99:.1} levels"),
                Some((_, Err(why))) => format!("no f64 error: {why}"),
                None => "f64: measuring…".into(),
            };
            let label = self
                .view
                .panes
                .get(i)
                .map(|p| p.label())
                .unwrap_or_default();
            painter.text(
                at + egui::vec2(6.0, 4.0),
                egui::Align2::LEFT_TOP,
                format!("{}. {label}\n{error}{}", i + 1, self.pane_time_caption(i)),
                egui::FontId::proportional(12.0),
                egui::Color32::WHITE,
            );
        }
    }

    /// Starts reading back pane `only`'s texture, or every pane's, each
    /// with its corner in a picture of the panes as painted; `None` before
    /// the grid has drawn.
    pub(super) fn start_pane_reads(
        &self,
        rs: &egui_wgpu::RenderState,
        only: Option<usize>,
    ) -> Result<Option<picture::TilesRead>, RenderError> {
        let Some((cols, rows)) = layout(self.view.grid) else {
            return Ok(None);
        };
        let shown: Vec<usize> = match only {
            Some(i) => vec![i],
            None => (0..self.view.grid).collect(),
        };
        let mut tiles = Vec::new();
        let mut size = (0, 0);
        for (k, &i) in shown.iter().enumerate() {
            let Some(Some(v)) = self.grid.views.get(i) else {
                return Ok(None);
            };
            let (pw, ph) = (v.target.width, v.target.height);
            let at = match only {
                Some(_) => (0, 0),
                None => ((k % cols) as u32 * pw, (k / cols) as u32 * ph),
            };
            size = match only {
                Some(_) => (pw, ph),
                None => (cols as u32 * pw, rows as u32 * ph),
            };
            tiles.push((v.target.start_read(&rs.device, &rs.queue)?, at));
        }
        Ok(Some(picture::TilesRead::new(tiles, size)))
    }

    /// Pane `i`'s error against the f64 reference, once measured.
    pub fn pane_error_levels(&self, i: usize) -> Option<PaneError> {
        self.grid.errors.get(i)?.as_ref().map(|(_, e)| e.clone())
    }
}

/// The error of a pane's read-back pixels against the analytic f64 reference.
fn error_of(scene: &Scene, w: u32, h: u32, bytes: Vec<u8>) -> PaneError {
    let image = image::RgbaImage::from_raw(w, h, bytes)
        .ok_or_else(|| NoPaneError::Readback("a read of the wrong size".into()))?;
    let reference = crate::reference::analytic::reference_image(scene, w, h)?;
    let e = crate::metric::compare(&crate::metric::from_rgba8(&image), &reference).shading;
    Ok((e.mean, e.p99))
}

/// "Measure this grid": every pane timed against the others in rounds. On
/// the desktop, GPU time in the bench's interleaved rounds on a worker
/// thread with its own renderer on the viewer's device; in the browser,
/// whose page has one thread, the bench page's frame latency (wall time
/// with an awaited read-back, `bench_page::time_panes`) on the event loop.
pub(super) struct GridTiming {
    rx: Option<std::sync::mpsc::Receiver<GridTimes>>,
    /// Each pane's median GPU time (ms), once measured, or why not.
    pub result: Option<GridTimes>,
}

impl PhongApp {
    /// Whether "Measure this grid" is under way.
    pub fn grid_timing_running(&self) -> bool {
        self.grid
            .timing
            .as_ref()
            .is_some_and(|t| t.result.is_none())
    }
}

/// The rounds a grid is timed in: short, as "Measure this scene"'s.
#[cfg(not(target_arch = "wasm32"))]
const GRID_SCHEDULE: crate::bench::timing::Schedule = crate::bench::timing::Schedule {
    passes: 4,
    rounds: 5,
    max_rounds: 5,
    budget_ms: f64::INFINITY,
    warmup_ms: 100.0,
    max_warmup_rounds: 10,
    max_warmup_ms: 2000.0,
};

impl PhongApp {
    /// Starts "Measure this grid".
    fn measure_grid(&mut self, ctx: &egui::Context, frame: &eframe::Frame) {
        let Some(rs) = frame.wgpu_render_state() else {
            return;
        };
        let (w, h) = self.viewport_size();
        let Some((pw, ph)) = self.pane_size(w, h) else {
            return;
        };
        let scenes: Vec<Scene> = (0..self.view.grid)
            .filter_map(|i| self.pane_scene(i))
            .collect();
        let gpu = crate::render::GpuContext {
            adapter: rs.adapter.clone(),
            device: rs.device.clone(),
            queue: rs.queue.clone(),
        };
        self.grid.timing = Some(start_timing(gpu, scenes, (pw, ph), ctx.clone()));
    }

    /// Starts a requested timing, and takes in one that has arrived.
    /// A click while one runs is ignored: a second loop would share the
    /// device and the event loop with the first, and skew both.
    pub(super) fn update_grid_timing(&mut self, ctx: &egui::Context, frame: &eframe::Frame) {
        if std::mem::take(&mut self.grid.timing_requested) && !self.grid_timing_running() {
            self.measure_grid(ctx, frame);
        }
        self.poll_grid_timing();
    }

    /// Takes the grid's timing in once it has arrived.
    fn poll_grid_timing(&mut self) {
        let Some(t) = &mut self.grid.timing else {
            return;
        };
        let Some(rx) = &t.rx else { return };
        let got = match rx.try_recv() {
            Ok(r) => r,
            Err(std::sync::mpsc::TryRecvError::Empty) => return,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => Err(GridTimingError::Stopped),
        };
        t.result = Some(got);
        t.rx = None;
    }

    /// The caption's timing line for pane `i`, once the grid is measured.
    fn pane_time_caption(&self, i: usize) -> String {
        let timed = if cfg!(target_arch = "wasm32") {
            "frame (wall, with read-back)"
        } else {
            "GPU"
        };
        match self.pane_times() {
            Some(Ok(t)) if t.len() > i => {
                format!("\n{timed} {:.2}× pane 1 ({:.3} ms)", t[i].ratio, t[i].ms)
            }
            Some(Err(why)) if i == 0 => format!("\nnot timed: {why}"),
            _ => String::new(),
        }
    }

    /// Each pane's GPU time relative to the first, once measured.
    pub fn pane_times(&self) -> Option<GridTimes> {
        self.grid.timing.as_ref()?.result.clone()
    }
}

/// Times `scenes` at `size` on a worker thread; `wake` is asked to repaint when done.
#[cfg(not(target_arch = "wasm32"))]
fn start_timing(
    gpu: crate::render::GpuContext,
    scenes: Vec<Scene>,
    (pw, ph): (u32, u32),
    wake: egui::Context,
) -> GridTiming {
    let (tx, rx) = std::sync::mpsc::channel();
    let run = move || {
        let measured = (|| {
            let mut renderer = Renderer::new(&gpu.device);
            let target = OffscreenTarget::new(&gpu.device, pw, ph, DISPLAY_FORMAT)?;
            let configs: Vec<_> = scenes
                .iter()
                .map(|scene| crate::bench::timing::Config {
                    scene,
                    floor: false,
                })
                .collect();
            crate::bench::timing::time_interleaved(
                &gpu,
                &mut renderer,
                &target,
                &configs,
                GRID_SCHEDULE,
            )
        })();
        let _ = tx.send(
            measured
                .map(|m| {
                    let first = m.timings.first().map_or(f64::NAN, |t| t.median_ms);
                    m.timings
                        .iter()
                        .map(|t| PaneTiming {
                            ms: t.median_ms,
                            ratio: t.median_ms / first,
                        })
                        .collect()
                })
                .map_err(|e| GridTimingError::Render(e.to_string())),
        );
        wake.request_repaint();
    };
    // A thread that does not start drops the sender: the poll says so.
    let _ = std::thread::Builder::new()
        .name("measure grid".into())
        .spawn(run);
    GridTiming {
        rx: Some(rx),
        result: None,
    }
}

/// Untimed frames per pane (the pipeline is built on the first), then
/// timed frames per pane: 10 rounds of 3 (odd, so that a round's median is
/// a frame's). Software WebGPU takes 0.4 to 1 s a frame with its
/// read-back, so this is about a minute there for 3 panes.
#[cfg(target_arch = "wasm32")]
const BROWSER_FRAMES: (u32, u32) = (3, 30);

/// Times `scenes` at `size` on the page's event loop, as the bench page does.
#[cfg(target_arch = "wasm32")]
fn start_timing(
    gpu: crate::render::GpuContext,
    scenes: Vec<Scene>,
    size: (u32, u32),
    wake: egui::Context,
) -> GridTiming {
    let (tx, rx) = std::sync::mpsc::channel();
    wasm_bindgen_futures::spawn_local(async move {
        let got = crate::app::bench_page::time_panes(
            &gpu.device,
            &gpu.queue,
            &scenes,
            size,
            BROWSER_FRAMES,
        )
        .await
        .map(|panes| {
            panes
                .into_iter()
                .map(|(ms, ratio)| PaneTiming { ms, ratio })
                .collect()
        })
        .map_err(|e| GridTimingError::Render(e.to_string()));
        let _ = tx.send(got);
        wake.request_repaint();
    });
    GridTiming {
        rx: Some(rx),
        result: None,
    }
}
