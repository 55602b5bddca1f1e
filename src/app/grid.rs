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
}

/// A pane's error against the f64 reference, (mean, p99) in levels, or why there is none.
pub type PaneError = Result<(f64, f64), String>;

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
                    .map_err(|e| e.to_string())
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
                format!("{}. {label}\n{error}", i + 1),
                egui::FontId::proportional(12.0),
                egui::Color32::WHITE,
            );
        }
    }

    /// Pane `i`'s error against the f64 reference, once measured.
    pub fn pane_error_levels(&self, i: usize) -> Option<PaneError> {
        self.grid.errors.get(i)?.as_ref().map(|(_, e)| e.clone())
    }
}

/// The error of a pane's read-back pixels against the analytic f64 reference.
fn error_of(scene: &Scene, w: u32, h: u32, bytes: Vec<u8>) -> PaneError {
    let image = image::RgbaImage::from_raw(w, h, bytes).ok_or("a read of the wrong size")?;
    let reference =
        crate::reference::analytic::reference_image(scene, w, h).map_err(|e| e.to_string())?;
    let e = crate::metric::compare(&crate::metric::from_rgba8(&image), &reference).shading;
    Ok((e.mean, e.p99))
}
