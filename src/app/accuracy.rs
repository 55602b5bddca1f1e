//! The viewer's "Accuracy" tools: live GPU time, the difference heat-map, the
//! NaN / out-of-range overlay. ("Measure this scene" and the "auto" pick
//! from it are in `measure.rs`.)

use glam::DVec3;

/// How many frames the frame-time plot shows.
pub const HISTORY: usize = 240;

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
