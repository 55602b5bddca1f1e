//! The viewer's "Accuracy" tools: live GPU time, the difference heat-map, the
//! NaN / out-of-range overlay, and the "auto" pick from the bench's CSV.

use glam::DVec3;

use crate::bench::sweep;
use crate::scene::{ModelChoice, Shading};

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

/// Why the "auto" button has no pick.
#[derive(Debug, thiserror::Error)]
pub enum AutoError {
    /// The bench's CSV could not be read.
    #[error("{}: {source}; run `phong-lab bench` first", path.display())]
    Read {
        /// The CSV's path.
        path: std::path::PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The CSV is malformed.
    #[error("the bench's CSV: {0}")]
    Csv(#[from] sweep::CsvError),
    /// The CSV has no rows of this model.
    #[error("the bench's CSV has no {0} rows")]
    NoRows(&'static str),
    /// Nothing swept meets the budget.
    #[error("nothing the bench swept meets {budget} levels for {model} at n = {shininess}")]
    NothingMeets {
        /// The model's name.
        model: &'static str,
        /// The budget in levels.
        budget: f64,
        /// The shininess the pick was made for.
        shininess: f32,
    },
}

/// The bench's choice for a model kind, shininess and resolution, read from
/// its CSV at `path`: (scheme, segments), or why there is none.
pub fn auto_pick(
    path: &std::path::Path,
    model: ModelChoice,
    shininess: f32,
    size: (u32, u32),
    budget: f64,
) -> Result<(Shading, u32), AutoError> {
    let csv = std::fs::read_to_string(path).map_err(|source| AutoError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let rows = sweep::parse_csv(&csv)?;
    let name = model.name();
    let candidates: Vec<&sweep::Row> = rows
        .iter()
        .filter(|r| r.model.name() == name && r.error.is_some())
        .collect();
    // The swept resolution and shininess nearest the viewer's.
    let area = |(w, h): (u32, u32)| i64::from(w) * i64::from(h);
    let Some(nearest_res) = candidates
        .iter()
        .map(|r| (r.width, r.height))
        .min_by_key(|&res| (area(res) - area(size)).abs())
    else {
        return Err(AutoError::NoRows(name));
    };
    let log_distance = |n: f32| (n.max(0.01).ln() - shininess.max(0.01).ln()).abs();
    let nearest_n = candidates
        .iter()
        .map(|r| r.shininess)
        .min_by(|a, b| log_distance(*a).total_cmp(&log_distance(*b)))
        .unwrap_or(shininess);
    let pick = sweep::auto_picks(&rows, budget)
        .into_iter()
        .find(|p| p.model == name && p.resolution == nearest_res && p.shininess == nearest_n)
        .and_then(|p| p.row);
    match pick {
        Some(sweep::Row {
            scheme: sweep::Scheme::Shaded(shading),
            segments,
            ..
        }) => Ok((shading, segments)),
        _ => Err(AutoError::NothingMeets {
            model: name,
            budget,
            shininess: nearest_n,
        }),
    }
}
