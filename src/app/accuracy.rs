//! The viewer's "Accuracy" tools: live GPU time, the difference heat-map, the
//! NaN / out-of-range overlay, and the "auto" pick from the bench's CSV.

use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

use glam::DVec3;

use crate::bench::sweep;

/// Non-blocking GPU timing of the viewport pass: timestamps are resolved into
/// a buffer that is mapped asynchronously and read on a later frame.
pub struct PassTimer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    period_ns: f64,
    /// 0: free, 1: mapping in flight, 2: mapped and ready.
    state: Arc<AtomicU8>,
    /// Recent GPU times in ms, oldest first.
    pub history: std::collections::VecDeque<f64>,
}

/// How many frames the frame-time plot shows.
pub const HISTORY: usize = 240;

impl PassTimer {
    /// A timer, or `None` where the device has no timestamp queries.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<Self> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let buffer = |usage, label| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(PassTimer {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("PassTimer::set"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolve: buffer(
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
                "PassTimer::resolve",
            ),
            readback: buffer(
                wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                "PassTimer::readback",
            ),
            period_ns: queue.get_timestamp_period() as f64,
            state: Arc::new(AtomicU8::new(0)),
            history: Default::default(),
        })
    }

    /// Timestamp writes for this frame's pass, if the readback buffer is free.
    pub fn writes(&self) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        (self.state.load(Ordering::Acquire) == 0).then_some(wgpu::RenderPassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        })
    }

    /// After the pass: resolve and copy (only if `writes` was used this frame).
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.set, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, 16);
    }

    /// After submitting a frame that used `writes`: start the map.
    pub fn start_map(&self) {
        self.state.store(1, Ordering::Release);
        let state = self.state.clone();
        self.readback
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| {
                // On failure, free the buffer for the next frame instead of waiting forever.
                state.store(if r.is_ok() { 2 } else { 0 }, Ordering::Release);
            });
    }

    /// Collects a finished measurement, if any.
    pub fn collect(&mut self, device: &wgpu::Device) {
        let _ = device.poll(wgpu::PollType::Poll);
        if self.state.load(Ordering::Acquire) != 2 {
            return;
        }
        if let Ok(data) = self.readback.slice(..).get_mapped_range() {
            let t: Vec<u64> = bytemuck::pod_collect_to_vec(&data);
            let ms = t[1].saturating_sub(t[0]) as f64 * self.period_ns / 1e6;
            self.history.push_back(ms);
            while self.history.len() > HISTORY {
                self.history.pop_front();
            }
        }
        self.readback.unmap();
        self.state.store(0, Ordering::Release);
    }
}

/// Per-pixel error of `image` against `reference` as an RGBA heat-map
/// (black at 0, red at 8 levels, yellow at 16 and beyond), with the mean and
/// max error in levels over pixels both cover. Pixels covered by one image
/// only (geometric error) are shown in cyan.
pub fn heatmap(
    image: &[Option<DVec3>],
    reference: &[Option<DVec3>],
    width: usize,
) -> (egui::ColorImage, f64, f64) {
    let mut pixels = Vec::with_capacity(image.len());
    let (mut sum, mut max, mut n) = (0.0, 0.0f64, 0usize);
    for (a, b) in image.iter().zip(reference) {
        pixels.push(match (a, b) {
            (Some(a), Some(b)) => {
                let e = (*a - *b).abs().max_element() * 255.0;
                sum += e;
                max = max.max(e);
                n += 1;
                let t = (e / 16.0).min(1.0);
                let r = (t * 2.0).min(1.0);
                let g = (t * 2.0 - 1.0).max(0.0);
                egui::Color32::from_rgb((r * 255.0) as u8, (g * 255.0) as u8, 0)
            }
            (None, None) => egui::Color32::BLACK,
            _ => egui::Color32::from_rgb(0, 200, 255),
        });
    }
    let height = image.len() / width.max(1);
    let img = egui::ColorImage::new([width, height], pixels);
    (img, if n > 0 { sum / n as f64 } else { 0.0 }, max)
}

/// Magenta where a raw intensity is NaN, infinite or negative; transparent elsewhere.
pub fn nan_overlay(raw: &[[f32; 4]], width: usize) -> (egui::ColorImage, usize) {
    let mut bad = 0;
    let pixels = raw
        .iter()
        .map(|p| {
            let wrong = p[3] > 0.5 && p[..3].iter().any(|v| !v.is_finite() || *v < 0.0);
            if wrong {
                bad += 1;
                egui::Color32::from_rgb(255, 0, 255)
            } else {
                egui::Color32::TRANSPARENT
            }
        })
        .collect();
    let height = raw.len() / width.max(1);
    (egui::ColorImage::new([width, height], pixels), bad)
}

/// The bench's choice for a model kind, shininess and resolution, read from
/// its CSV: (scheme, segments), or an explanation of why there is none.
pub fn auto_pick(
    csv: &str,
    model: &str,
    shininess: f32,
    size: (u32, u32),
    budget: f64,
) -> Result<(String, u32), String> {
    let rows = sweep::parse_csv(csv)?;
    let candidates: Vec<&sweep::Row> = rows
        .iter()
        .filter(|r| r.model == model && r.error.is_some())
        .collect();
    if candidates.is_empty() {
        return Err(format!("the bench's CSV has no {model} rows"));
    }
    // The swept resolution and shininess nearest the viewer's.
    let nearest_res = candidates
        .iter()
        .map(|r| (r.width, r.height))
        .min_by_key(|(w, h)| (*w as i64 * *h as i64 - size.0 as i64 * size.1 as i64).abs())
        .expect("non-empty");
    let nearest_n = candidates
        .iter()
        .map(|r| r.shininess)
        .min_by(|a, b| {
            (a.ln() - shininess.max(0.01).ln())
                .abs()
                .total_cmp(&(b.ln() - shininess.max(0.01).ln()).abs())
        })
        .expect("non-empty");
    let pick = sweep::auto_picks(&rows, budget)
        .into_iter()
        .find(|p| p.model == model && p.resolution == nearest_res && p.shininess == nearest_n)
        .and_then(|p| p.row)
        .ok_or_else(|| {
            format!("nothing the bench swept meets {budget} levels for {model} at n = {nearest_n}")
        })?;
    Ok((pick.scheme.to_string(), pick.segments))
}
