//! The "auto" picks and the frontier of a sweep's rows: what to choose
//! for an error budget, and which rows no other beats on both time and error.

use std::fmt::Write as _;

use super::sweep::{GEOMETRIC_BUDGET, Row};
use crate::model::Lobe;

/// One "auto" pick: the cheapest configuration meeting the budget.
#[derive(Clone, Debug)]
pub struct Pick {
    /// Model name.
    pub model: &'static str,
    /// Resolution.
    pub resolution: (u32, u32),
    /// Shininess.
    pub shininess: f32,
    /// The specular model.
    pub specular: Lobe,
    /// The pick (None if nothing meets the budget).
    pub row: Option<Row>,
    /// The cheapest shaded configuration of all for this model and size.
    pub cheapest: Row,
}

/// For each model, resolution and shininess: the cheapest scheme and
/// tessellation whose error meets `budget`, and the cheapest of all.
pub fn auto_picks(rows: &[Row], budget: f64) -> Vec<Pick> {
    let mut picks = Vec::new();
    let mut seen = Vec::new();
    for r in rows.iter().filter(|r| r.error.is_some()) {
        let key = (
            r.model.name(),
            r.width,
            r.height,
            r.specular,
            r.shininess.to_bits(),
        );
        if seen.contains(&key) {
            continue;
        }
        seen.push(key);
        let group: Vec<&Row> = rows
            .iter()
            .filter(|o| {
                o.error.is_some()
                    && o.model.name() == r.model.name()
                    && o.specular == r.specular
                    && (o.width, o.height) == (r.width, r.height)
            })
            .collect();
        let by_time = |a: &&&Row, b: &&&Row| a.timing.median_ms.total_cmp(&b.timing.median_ms);
        // The group holds at least `r` itself.
        let Some(cheapest) = group.iter().min_by(by_time).map(|c| (*c).clone()) else {
            continue;
        };
        let row = group
            .iter()
            .filter(|o| o.shininess == r.shininess && o.meets(budget))
            .min_by(by_time)
            .map(|r| (*r).clone());
        picks.push(Pick {
            model: r.model.name(),
            resolution: (r.width, r.height),
            shininess: r.shininess,
            specular: r.specular,
            row,
            cheapest,
        });
    }
    picks
}

/// The picks as text, printed last.
pub fn picks_text(picks: &[Pick], budget: f64) -> String {
    let mut out = format!(
        "Auto pick: the cheapest setting with shading p99 ≤ {budget} levels ({budget}/255) and coverage \
         differing on ≤ {:.1}% of pixels\n",
        GEOMETRIC_BUDGET * 100.0
    );
    for p in picks {
        let (w, h) = p.resolution;
        match &p.row {
            Some(r) => {
                let _ = writeln!(
                    out,
                    "  {} {w}×{h} {} n={}: {} with {} segments, {:.3} ms ({:.2}× the cheapest setting, {} {} segs, {:.3} ms)",
                    p.model,
                    p.specular.name(),
                    p.shininess,
                    r.scheme.name(),
                    r.segments,
                    r.timing.median_ms,
                    r.timing.median_ms / p.cheapest.timing.median_ms,
                    p.cheapest.scheme.name(),
                    p.cheapest.segments,
                    p.cheapest.timing.median_ms
                );
            }
            None => {
                let _ = writeln!(
                    out,
                    "  {} {w}×{h} {} n={}: nothing swept meets the budget",
                    p.model,
                    p.specular.name(),
                    p.shininess
                );
            }
        }
    }
    out
}

/// The configurations no other beats in both time and shading p99.
pub fn frontier(rows: &[&Row]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..rows.len()).collect();
    idx.sort_by(|&a, &b| {
        rows[a]
            .timing
            .median_ms
            .total_cmp(&rows[b].timing.median_ms)
    });
    let mut best = f64::INFINITY;
    let mut out = Vec::new();
    for i in idx {
        let e = rows[i].error.map_or(f64::INFINITY, |e| e.shading.p99);
        if e < best {
            best = e;
            out.push(i);
        }
    }
    out
}
