//! The accuracy-versus-time sweep: schemes × tessellation × shininess × resolution.

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::metric::{self, Comparison};
use crate::render::target::DISPLAY_FORMAT;
use crate::render::{GpuContext, OffscreenTarget, RenderError, Renderer};
use crate::scene::{ModelChoice, Scene, Shading};

use super::analytic::{self, Surface};
use super::timing::{self, Invocations, Timing};

/// What to sweep.
#[derive(Clone, Debug)]
pub struct SweepConfig {
    /// Schemes.
    pub schemes: Vec<Shading>,
    /// Models: sphere and torus kinds (their segment counts are replaced by `segments`).
    pub models: Vec<ModelKind>,
    /// Segment counts.
    pub segments: Vec<u32>,
    /// Shininess exponents.
    pub shininess: Vec<f32>,
    /// Resolutions.
    pub resolutions: Vec<(u32, u32)>,
    /// Untimed frames before measuring.
    pub warmup: usize,
    /// Timed frames.
    pub frames: usize,
    /// The error budget in 8-bit levels, for the "auto" pick.
    pub budget: f64,
}

/// The procedural model kinds the sweep tessellates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// UV sphere.
    Sphere,
    /// Torus.
    Torus,
}

impl ModelKind {
    /// The name in tables.
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Sphere => "sphere",
            ModelKind::Torus => "torus",
        }
    }

    fn choice(self, segments: u32) -> ModelChoice {
        match self {
            ModelKind::Sphere => ModelChoice::Sphere { segments },
            ModelKind::Torus => ModelChoice::Torus { segments },
        }
    }
}

impl SweepConfig {
    /// The full sweep.
    pub fn full(budget: f64) -> Self {
        SweepConfig {
            schemes: Shading::ALL.to_vec(),
            models: vec![ModelKind::Sphere, ModelKind::Torus],
            segments: vec![8, 16, 32, 64, 128, 512, 2048],
            shininess: vec![4.0, 16.0, 128.0, 1024.0],
            resolutions: vec![(1280, 720), (1920, 1080)],
            warmup: 3,
            frames: 15,
            budget,
        }
    }

    /// A short sweep: under a minute on lavapipe.
    pub fn quick(budget: f64) -> Self {
        SweepConfig {
            schemes: Shading::ALL.to_vec(),
            models: vec![ModelKind::Sphere, ModelKind::Torus],
            segments: vec![8, 32, 128],
            shininess: vec![16.0, 128.0],
            resolutions: vec![(640, 360)],
            warmup: 1,
            frames: 5,
            budget,
        }
    }

    /// Configurations measured (including the null rows).
    pub fn len(&self) -> usize {
        self.models.len()
            * self.segments.len()
            * self.resolutions.len()
            * (self.schemes.len() * self.shininess.len() + 1)
    }

    /// Whether there is nothing to measure.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One measured configuration.
#[derive(Clone, Debug)]
pub struct Row {
    /// "flat", "gouraud", "phong" or "null".
    pub scheme: &'static str,
    /// "sphere" or "torus".
    pub model: &'static str,
    /// Segment count.
    pub segments: u32,
    /// Triangles drawn.
    pub triangles: usize,
    /// Shininess (NaN for the null row, whose colour is constant).
    pub shininess: f32,
    /// Target width.
    pub width: u32,
    /// Target height.
    pub height: u32,
    /// Frame time.
    pub timing: Timing,
    /// The null row's median for the same geometry and size.
    pub null_ms: f64,
    /// Shader invocations, where supported.
    pub invocations: Option<Invocations>,
    /// Error against the analytic reference (None for the null row).
    pub error: Option<Comparison>,
    /// Covered pixels in the reference.
    pub reference_pixels: usize,
    /// |peak of the image − peak of the reference| in levels.
    pub highlight_peak_error: f64,
}

/// Levels within which the image's brightest pixel must match the
/// reference's for the specular highlight to count as captured.
pub const HIGHLIGHT_TOLERANCE: f64 = 8.0;

/// Most pixels whose coverage differs, as a fraction of the reference's
/// covered pixels, for a configuration to meet the budget: 0.5% (a
/// well-tessellated torus at 1280×720 differs on ~0.1%).
pub const GEOMETRIC_BUDGET: f64 = 0.005;

impl Row {
    /// Time as a ratio to the null row.
    pub fn ratio(&self) -> f64 {
        self.timing.median_ms / self.null_ms
    }

    /// Whether the highlight's peak is within `HIGHLIGHT_TOLERANCE` levels.
    pub fn highlight_captured(&self) -> bool {
        self.highlight_peak_error <= HIGHLIGHT_TOLERANCE
    }

    /// Fraction of the reference's pixels whose coverage differs.
    pub fn geometric_fraction(&self) -> f64 {
        self.error.map_or(0.0, |e| {
            e.geometric_pixels() as f64 / self.reference_pixels.max(1) as f64
        })
    }

    /// Shading p99 within the budget, geometry within `GEOMETRIC_BUDGET`.
    pub fn meets(&self, budget: f64) -> bool {
        self.error.is_some_and(|e| {
            e.shading.p99 <= budget && self.geometric_fraction() <= GEOMETRIC_BUDGET
        })
    }
}

fn peak(image: &metric::CoverageImage) -> f64 {
    image
        .iter()
        .flatten()
        .map(|c| c.max_element() * 255.0)
        .fold(0.0, f64::max)
}

/// Runs the sweep, calling `progress` after each configuration.
pub fn run(
    ctx: &GpuContext,
    config: &SweepConfig,
    mut progress: impl FnMut(&str),
) -> Result<Vec<Row>, RenderError> {
    let mut rows = Vec::new();
    let mut renderer = Renderer::new(&ctx.device);
    for &(width, height) in &config.resolutions {
        let target = OffscreenTarget::new(&ctx.device, width, height, DISPLAY_FORMAT)?;
        for &kind in &config.models {
            let base = Scene::with_model(kind.choice(config.segments[0]));
            let surface = match kind {
                ModelKind::Sphere => Surface::Sphere { radius: 10.0 },
                ModelKind::Torus => Surface::Torus {
                    radius: 10.0,
                    tube: 3.0,
                },
            };
            let reference_hits = analytic::cast(surface, &base, width, height);
            let mut references: HashMap<u32, metric::CoverageImage> = HashMap::new();
            for &n in &config.shininess {
                let mut s = base.clone();
                s.material.shininess = n;
                references.insert(n.to_bits(), reference_hits.shade(&s));
            }
            let reference_pixels = reference_hits.hits.iter().filter(|h| h.is_some()).count();
            for &segments in &config.segments {
                let mut scene = Scene::with_model(kind.choice(segments));
                let triangles = scene.mesh.triangle_count();
                let null = timing::time_frames(
                    ctx,
                    &mut renderer,
                    &scene,
                    &target,
                    true,
                    config.warmup,
                    config.frames,
                )?;
                rows.push(Row {
                    scheme: "null",
                    model: kind.name(),
                    segments,
                    triangles,
                    shininess: f32::NAN,
                    width,
                    height,
                    timing: null,
                    null_ms: null.median_ms,
                    invocations: None,
                    error: None,
                    reference_pixels,
                    highlight_peak_error: f64::NAN,
                });
                progress(&format!("{} {segments} null {width}x{height}", kind.name()));
                for &shading in &config.schemes {
                    scene.shading = shading;
                    for &n in &config.shininess {
                        scene.material.shininess = n;
                        let t = timing::time_frames(
                            ctx,
                            &mut renderer,
                            &scene,
                            &target,
                            false,
                            config.warmup,
                            config.frames,
                        )?;
                        let invocations = timing::invocations(ctx, &mut renderer, &scene, &target)?;
                        renderer.render(&ctx.device, &ctx.queue, &scene, &(&target).into())?;
                        let image =
                            metric::from_rgba8(&target.read_rgba8(&ctx.device, &ctx.queue)?);
                        let reference = &references[&n.to_bits()];
                        rows.push(Row {
                            scheme: shading.name(),
                            model: kind.name(),
                            segments,
                            triangles,
                            shininess: n,
                            width,
                            height,
                            timing: t,
                            null_ms: null.median_ms,
                            invocations,
                            error: Some(metric::compare(&image, reference)),
                            reference_pixels,
                            highlight_peak_error: (peak(&image) - peak(reference)).abs(),
                        });
                        progress(&format!(
                            "{} {segments} {} n={n} {width}x{height}",
                            kind.name(),
                            shading.name()
                        ));
                    }
                }
            }
        }
    }
    Ok(rows)
}

/// The CSV: one row per configuration, explicit column names.
pub fn csv(rows: &[Row]) -> String {
    let mut out = String::from(
        "scheme,model,segments,triangles,shininess,width,height,gpu_ms_median,gpu_ms_p10,gpu_ms_p90,\
         time_source,null_ms,ratio_to_null,shading_pixels,shading_mean_levels,shading_p99_levels,\
         shading_max_levels,geometric_pixels,geometric_fraction,highlight_peak_error_levels,\
         highlight_captured,vertex_invocations,fragment_invocations\n",
    );
    for r in rows {
        let e = r.error.unwrap_or_default();
        let (vi, fi) = r.invocations.map_or((String::new(), String::new()), |i| {
            (i.vertex.to_string(), i.fragment.to_string())
        });
        let opt = |present: bool, v: String| if present { v } else { String::new() };
        let has = r.error.is_some();
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{:.5},{:.5},{:.5},{},{:.5},{:.4},{},{},{},{},{},{},{},{},{vi},{fi}",
            r.scheme,
            r.model,
            r.segments,
            r.triangles,
            opt(has, format!("{}", r.shininess)),
            r.width,
            r.height,
            r.timing.median_ms,
            r.timing.p10_ms,
            r.timing.p90_ms,
            r.timing.source.name(),
            r.null_ms,
            r.ratio(),
            opt(has, e.shading.count.to_string()),
            opt(has, format!("{:.4}", e.shading.mean)),
            opt(has, format!("{:.3}", e.shading.p99)),
            opt(has, format!("{:.3}", e.shading.max)),
            opt(has, e.geometric_pixels().to_string()),
            opt(has, format!("{:.5}", r.geometric_fraction())),
            opt(has, format!("{:.2}", r.highlight_peak_error)),
            opt(has, r.highlight_captured().to_string()),
        );
    }
    out
}

/// The markdown table.
pub fn markdown(rows: &[Row]) -> String {
    let mut out = String::from(
        "| model | res | segs | tris | scheme | n | GPU ms (p10–p90) | × null | shade mean | p99 | max | geom px | highlight |\n\
         |---|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---|\n",
    );
    for r in rows {
        let (mean, p99, max, geom, hl, n) = match r.error {
            Some(e) => (
                format!("{:.2}", e.shading.mean),
                format!("{:.1}", e.shading.p99),
                format!("{:.0}", e.shading.max),
                e.geometric_pixels().to_string(),
                if r.highlight_captured() {
                    "yes".to_string()
                } else {
                    format!("no ({:.0})", r.highlight_peak_error)
                },
                format!("{}", r.shininess),
            ),
            None => Default::default(),
        };
        let _ = writeln!(
            out,
            "| {} | {}×{} | {} | {} | {} | {} | {:.3} ({:.3}–{:.3}) | {:.2} | {mean} | {p99} | {max} | {geom} | {hl} |",
            r.model,
            r.width,
            r.height,
            r.segments,
            r.triangles,
            r.scheme,
            n,
            r.timing.median_ms,
            r.timing.p10_ms,
            r.timing.p90_ms,
            r.ratio()
        );
    }
    out
}

/// One "auto" pick: the cheapest configuration meeting the budget.
#[derive(Clone, Debug)]
pub struct Pick {
    /// Model name.
    pub model: &'static str,
    /// Resolution.
    pub resolution: (u32, u32),
    /// Shininess.
    pub shininess: f32,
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
        let key = (r.model, r.width, r.height, r.shininess.to_bits());
        if seen.contains(&key) {
            continue;
        }
        seen.push(key);
        let group: Vec<&Row> = rows
            .iter()
            .filter(|o| {
                o.error.is_some()
                    && o.model == r.model
                    && (o.width, o.height) == (r.width, r.height)
            })
            .collect();
        let by_time = |a: &&&Row, b: &&&Row| a.timing.median_ms.total_cmp(&b.timing.median_ms);
        let cheapest = (*group.iter().min_by(by_time).expect("non-empty")).clone();
        let row = group
            .iter()
            .filter(|o| o.shininess == r.shininess && o.meets(budget))
            .min_by(by_time)
            .map(|r| (*r).clone());
        picks.push(Pick {
            model: r.model,
            resolution: (r.width, r.height),
            shininess: r.shininess,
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
                    "  {} {w}×{h} n={}: {} with {} segments, {:.3} ms ({:.2}× the cheapest setting, {} {} segs, {:.3} ms)",
                    p.model,
                    p.shininess,
                    r.scheme,
                    r.segments,
                    r.timing.median_ms,
                    r.timing.median_ms / p.cheapest.timing.median_ms,
                    p.cheapest.scheme,
                    p.cheapest.segments,
                    p.cheapest.timing.median_ms
                );
            }
            None => {
                let _ = writeln!(
                    out,
                    "  {} {w}×{h} n={}: nothing swept meets the budget",
                    p.model, p.shininess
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

/// Error against time as an SVG, one panel per model at the largest
/// resolution swept, with the frontier (no other point is both faster and
/// more accurate) drawn as a line. Both axes are logarithmic.
pub fn plot(rows: &[Row], path: &Path) -> Result<(), String> {
    use plotters::prelude::*;
    let largest = rows.iter().map(|r| r.width * r.height).max().unwrap_or(0);
    let mut models: Vec<&'static str> = rows.iter().map(|r| r.model).collect();
    models.dedup();
    models.sort();
    models.dedup();
    let root = SVGBackend::new(path, (560 * models.len().max(1) as u32, 460)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let panels = root.split_evenly((1, models.len().max(1)));
    for (panel, model) in panels.iter().zip(&models) {
        let pts: Vec<&Row> = rows
            .iter()
            .filter(|r| r.model == *model && r.width * r.height == largest && r.error.is_some())
            .collect();
        let Some(r0) = pts.first() else { continue };
        let xmin = pts
            .iter()
            .map(|r| r.timing.median_ms)
            .fold(f64::INFINITY, f64::min)
            * 0.8;
        let xmax = pts.iter().map(|r| r.timing.median_ms).fold(0.0, f64::max) * 1.25;
        // Error axis is log scale; 0.1 levels stands in for 0.
        let y = |r: &Row| r.error.map_or(0.1, |e| e.shading.p99.max(0.1));
        let ymax = pts.iter().map(|r| y(r)).fold(1.0, f64::max) * 2.0;
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!("{model} at {}x{}", r0.width, r0.height),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(56)
            .build_cartesian_2d((xmin..xmax).log_scale(), (0.1..ymax).log_scale())
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_desc("GPU time per frame, median (ms)")
            .y_desc("shading error p99 (8-bit levels)")
            .draw()
            .map_err(|e| e.to_string())?;
        for (scheme, color) in [
            ("flat", RGBColor(200, 60, 40)),
            ("gouraud", RGBColor(40, 120, 200)),
            ("phong", RGBColor(30, 150, 60)),
        ] {
            chart
                .draw_series(
                    pts.iter()
                        .filter(|r| r.scheme == scheme)
                        .map(|r| Circle::new((r.timing.median_ms, y(r)), 4, color.filled())),
                )
                .map_err(|e| e.to_string())?
                .label(scheme)
                .legend(move |(x, yy)| Circle::new((x, yy), 4, color.filled()));
        }
        let front: Vec<(f64, f64)> = frontier(&pts)
            .into_iter()
            .map(|i| (pts[i].timing.median_ms, y(pts[i])))
            .collect();
        chart
            .draw_series(LineSeries::new(front, BLACK.stroke_width(1)))
            .map_err(|e| e.to_string())?
            .label("frontier")
            .legend(|(x, yy)| PathElement::new(vec![(x - 8, yy), (x + 8, yy)], BLACK));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

fn static_name(s: &str, known: &[&'static str]) -> Result<&'static str, String> {
    known
        .iter()
        .find(|k| **k == s)
        .copied()
        .ok_or_else(|| format!("unknown value '{s}' (expected one of {})", known.join(", ")))
}

/// Reads a CSV written by [`csv`] back into rows (for the viewer's "auto" button).
pub fn parse_csv(text: &str) -> Result<Vec<Row>, String> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().ok_or("the CSV is empty")?.split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("the CSV has no column {name}"))
    };
    let c = |name: &str| col(name);
    let (scheme, model, segments, triangles, shininess, width, height) = (
        c("scheme")?,
        c("model")?,
        c("segments")?,
        c("triangles")?,
        c("shininess")?,
        c("width")?,
        c("height")?,
    );
    let (median, p10, p90, source, null) = (
        c("gpu_ms_median")?,
        c("gpu_ms_p10")?,
        c("gpu_ms_p90")?,
        c("time_source")?,
        c("null_ms")?,
    );
    let (count, mean, p99, max, geom, peak) = (
        c("shading_pixels")?,
        c("shading_mean_levels")?,
        c("shading_p99_levels")?,
        c("shading_max_levels")?,
        c("geometric_pixels")?,
        c("highlight_peak_error_levels")?,
    );
    let mut rows = Vec::new();
    for (i, line) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let at = |k: usize| f.get(k).copied().unwrap_or("");
        let num = |k: usize| -> Result<f64, String> {
            at(k).parse::<f64>().map_err(|_| {
                format!(
                    "line {}: column {} is '{}', not a number",
                    i + 2,
                    header[k],
                    at(k)
                )
            })
        };
        let scheme_name = static_name(at(scheme), &["flat", "gouraud", "phong", "null"])?;
        let error = if scheme_name == "null" {
            None
        } else {
            Some(Comparison {
                shading: metric::ErrorStats {
                    count: num(count)? as usize,
                    mean: num(mean)?,
                    p99: num(p99)?,
                    max: num(max)?,
                },
                only_in_image: num(geom)? as usize,
                only_in_reference: 0,
            })
        };
        rows.push(Row {
            scheme: scheme_name,
            model: static_name(at(model), &["sphere", "torus"])?,
            segments: num(segments)? as u32,
            triangles: num(triangles)? as usize,
            shininess: if error.is_some() {
                num(shininess)? as f32
            } else {
                f32::NAN
            },
            width: num(width)? as u32,
            height: num(height)? as u32,
            timing: Timing {
                median_ms: num(median)?,
                p10_ms: num(p10)?,
                p90_ms: num(p90)?,
                frames: 0,
                source: if at(source) == "cpu-wall" {
                    timing::TimeSource::CpuWall
                } else {
                    timing::TimeSource::GpuTimestamps
                },
            },
            null_ms: num(null)?,
            invocations: None,
            error,
            // Recovered so that geometric_fraction() reads as written.
            reference_pixels: 0,
            highlight_peak_error: if error.is_some() {
                num(peak)?
            } else {
                f64::NAN
            },
        });
    }
    // reference_pixels is not in the CSV; recover it from the written fraction.
    let fraction = c("geometric_fraction")?;
    for (row, line) in rows.iter_mut().zip(text.lines().skip(1)) {
        let f: Vec<&str> = line.split(',').collect();
        if let (Some(e), Ok(frac)) = (row.error, f.get(fraction).unwrap_or(&"").parse::<f64>()) {
            row.reference_pixels = if frac > 0.0 {
                (e.geometric_pixels() as f64 / frac).round() as usize
            } else {
                e.shading.count
            };
        }
    }
    Ok(rows)
}
