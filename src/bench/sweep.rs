//! The accuracy-versus-time sweep: schemes × tessellation × shininess × resolution.

use std::collections::HashMap;
use std::fmt::Write as _;

use crate::metric::{self, Comparison};
use crate::render::target::DISPLAY_FORMAT;
use crate::render::{GpuContext, OffscreenTarget, Renderer};
use crate::scene::{ModelChoice, Scene, Shading};

use super::timing::{self, Config, Invocations, Schedule, Timing, UNSTABLE_SPREAD};
use super::{BenchError, converge};
use crate::model::conventions::ConventionSet;
use crate::model::{Lobe, NormalHandling};
use crate::reference::{analytic, raycast};
use crate::scene::SceneError;

/// What to sweep.
#[derive(Clone, Debug)]
pub struct SweepConfig {
    /// The scenes, each with its material, lights and camera. A sphere or a
    /// torus is tessellated at each of `segments`; the seed and a file's
    /// mesh are measured as they are.
    pub scenes: Vec<Scene>,
    /// Schemes.
    pub schemes: Vec<Shading>,
    /// Segment counts (for the sphere and the torus).
    pub segments: Vec<u32>,
    /// Shininess exponents.
    pub shininess: Vec<f32>,
    /// Specular models, each at every shininess.
    pub specular: Vec<Lobe>,
    /// Whether a scene's own model is measured (`true`: your model where
    /// the scene has one) and the built-in lobe in its place (`false`).
    /// Without your model, `false` is the same as `true`.
    pub yours: Vec<bool>,
    /// The conventions each point is drawn with (`None`: the scene's own).
    pub conventions: Vec<Option<ConventionSet>>,
    /// Resolutions.
    pub resolutions: Vec<(u32, u32)>,
    /// How the configurations of one geometry are timed against each other.
    pub schedule: Schedule,
    /// The error budget in 8-bit levels, for the "auto" pick.
    pub budget: f64,
    /// Run past [`super::work::MAX_SECONDS`] (`--no-limit`).
    pub no_limit: bool,
}

/// What a row measured: a scheme, or a scheme's floor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scheme {
    /// The floor of a scheme: its vertex and index buffers (the same
    /// indexed ones for every scheme) and depth state, through the position-only
    /// vertex stage and the constant fragment stage.
    Floor(Shading),
    /// One of the interpolation schemes.
    Shaded(Shading),
}

impl Scheme {
    /// The name in tables and the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Floor(Shading::Flat) => "floor-flat",
            Scheme::Floor(Shading::Gouraud) => "floor-gouraud",
            Scheme::Floor(Shading::Phong) => "floor-phong",
            Scheme::Shaded(s) => s.name(),
        }
    }

    /// The scheme named `name` (as written by [`Scheme::name`]).
    pub fn from_name(name: &str) -> Option<Scheme> {
        Shading::ALL
            .iter()
            .copied()
            .flat_map(|s| [Scheme::Floor(s), Scheme::Shaded(s)])
            .find(|s| s.name() == name)
    }

    /// The interpolation scheme, of a row or of its floor.
    pub fn shading(self) -> Shading {
        match self {
            Scheme::Floor(s) | Scheme::Shaded(s) => s,
        }
    }
}

/// What a row's error is measured against.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reference {
    /// The exact surface the mesh approximates (sphere, torus), ray-cast per
    /// pixel and shaded in f64.
    Analytic,
    /// The mesh itself, ray-cast per pixel and shaded in f64 with its
    /// interpolated, renormalized normal: Phong's way. Against it Flat and
    /// Gouraud show the interpolation error they add; Phong's error is only
    /// quantization and f32, by construction.
    Mesh,
}

impl Reference {
    /// The name in the CSV.
    pub fn name(self) -> &'static str {
        match self {
            Reference::Analytic => "analytic-surface",
            Reference::Mesh => "mesh-f64-phong",
        }
    }
}

/// The sphere and the torus with the seed's material, lights and camera.
fn procedural_scenes() -> Result<Vec<Scene>, SceneError> {
    [
        ModelChoice::Sphere { segments: 64 },
        ModelChoice::Torus { segments: 64 },
    ]
    .into_iter()
    .map(Scene::with_model)
    .collect()
}

impl SweepConfig {
    /// The full sweep of the sphere and the torus.
    pub fn full(budget: f64) -> Result<Self, SceneError> {
        Ok(SweepConfig {
            scenes: procedural_scenes()?,
            schemes: Shading::ALL.to_vec(),
            segments: vec![8, 16, 32, 64, 128, 512, 2048],
            shininess: vec![4.0, 16.0, 128.0, 1024.0],
            specular: Lobe::ALL.to_vec(),
            yours: vec![true],
            conventions: vec![None],
            resolutions: vec![(1280, 720), (1920, 1080)],
            // 9 rounds at least (the H100's converge there: its ratios
            // move by 0.01%), more where a ratio is not yet known within
            // 5%, up to 30 rounds or 20 s of timed rounds a geometry.
            schedule: Schedule {
                passes: 4,
                rounds: 9,
                max_rounds: 30,
                budget_ms: 20_000.0,
                warmup_ms: 300.0,
                max_warmup_rounds: 50,
                max_warmup_ms: 3000.0,
            },
            budget,
            no_limit: false,
        })
    }

    /// A short sweep: about a minute on lavapipe.
    pub fn quick(budget: f64) -> Result<Self, SceneError> {
        Ok(SweepConfig {
            scenes: procedural_scenes()?,
            schemes: Shading::ALL.to_vec(),
            segments: vec![8, 32, 128],
            shininess: vec![16.0, 128.0],
            specular: vec![Lobe::Phong],
            yours: vec![true],
            conventions: vec![None],
            resolutions: vec![(640, 360)],
            // 6 rounds at least (the fewest with a 95% interval for a
            // median), more until every ratio is known within 5%, up to 400
            // rounds or 10 s of timed rounds a geometry (converge.rs).
            schedule: Schedule {
                passes: 2,
                rounds: 6,
                max_rounds: 400,
                budget_ms: 10_000.0,
                warmup_ms: 0.0,
                max_warmup_rounds: 3,
                max_warmup_ms: 1000.0,
            },
            budget,
            no_limit: false,
        })
    }

    /// The same sweep of one scene instead (a tessellation sweep only if it
    /// is a sphere or a torus).
    pub fn of_scene(mut self, scene: Scene) -> Self {
        self.scenes = vec![scene];
        self
    }

    /// The geometries of one scene: one per segment count for a sphere or
    /// torus, the scene as it is otherwise.
    fn geometries(&self, scene: &Scene) -> usize {
        match scene.model().segments() {
            Some(_) => self.segments.len(),
            None => 1,
        }
    }

    /// Every point of the material axes (each lobe at each shininess): what
    /// each scheme is measured at, and what the references are shaded at.
    pub fn materials(&self) -> Vec<MaterialPoint> {
        let mut points = Vec::new();
        for &conventions in &self.conventions {
            for &yours in &self.yours {
                for &specular in &self.specular {
                    for &shininess in &self.shininess {
                        points.push(MaterialPoint {
                            specular,
                            shininess,
                            yours,
                            conventions,
                        });
                    }
                }
            }
        }
        points
    }

    /// Rows measured: per geometry and size, each scheme's floor and each
    /// scheme at each material point.
    pub fn len(&self) -> usize {
        let per = self.schemes.len() * (self.materials().len() + 1);
        let geometries: usize = self.scenes.iter().map(|s| self.geometries(s)).sum();
        geometries * self.resolutions.len() * per
    }

    /// Whether there is nothing to measure.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One measured configuration.
#[derive(Clone, Debug)]
pub struct Row {
    /// The scheme, or a floor.
    pub scheme: Scheme,
    /// The model, with its tessellation.
    pub model: ModelChoice,
    /// Segment count (0 for the seed and files).
    pub segments: u32,
    /// Triangles drawn.
    pub triangles: usize,
    /// Shininess (NaN for a floor, whose colour is constant).
    pub shininess: f32,
    /// The specular model (a floor's is its scene's, and means nothing).
    pub specular: Lobe,
    /// Your model's file name where the row drew yours (its error is
    /// against `specular`'s f64 model).
    pub user_model: Option<String>,
    /// The named conventions the row drew with (none: the seed's, or a
    /// combination no set names).
    pub conventions: Option<ConventionSet>,
    /// Target width.
    pub width: u32,
    /// Target height.
    pub height: u32,
    /// Pass time.
    pub timing: Timing,
    /// The floor of this row's scheme, same geometry and size, timed in the
    /// same rounds.
    pub floor: Timing,
    /// p90/p10 of this row's per-round ratio to its floor (1 for a floor).
    pub ratio_spread: f64,
    /// The 95% interval of the median of its per-round ratios to its floor
    /// (`converge.rs`); `None` for a floor, or with too few rounds.
    pub ratio_interval: Option<(f64, f64)>,
    /// Shader invocations, where supported.
    pub invocations: Option<Invocations>,
    /// What the error is measured against.
    pub reference: Reference,
    /// Error against the reference (None for a floor).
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

/// How far under its floor a row may come before it is a measurement bug,
/// beyond both spreads: 1%, the resolution the ratios are quoted to.
pub const FLOOR_RESOLUTION: f64 = 0.01;

/// Most unstable rows, as a share of all, for a run to count as a result.
pub const MAX_UNSTABLE_SHARE: f64 = 0.05;

impl Row {
    /// Time as a ratio to the row's floor.
    pub fn ratio(&self) -> f64 {
        self.timing.median_ms / self.floor.median_ms
    }

    /// Whether the row's ratio interval lies within ±[`converge::TARGET`]
    /// of its ratio (floors always have converged: their ratio is 1).
    pub fn ratio_converged(&self) -> bool {
        match (self.scheme, self.ratio_interval) {
            (Scheme::Floor(_), _) => true,
            (_, None) => false,
            (_, Some((lo, hi))) => {
                let r = self.ratio();
                hi / r - 1.0 <= converge::TARGET && 1.0 - lo / r <= converge::TARGET
            }
        }
    }

    /// Whether the row's ratio to its floor moves by more than
    /// [`UNSTABLE_SPREAD`] from round to round.
    pub fn ratio_unstable(&self) -> bool {
        timing::too_spread(self.ratio_spread)
    }

    /// Whether the row is faster than its floor by more than both spreads
    /// (its p90 under the floor's p10) and by more than the 1% the ratios
    /// are quoted to: that is a measurement bug. (On the H100 a row and its
    /// floor can both have spreads of a few 0.01%, and a Gouraud pass that
    /// costs what its floor costs came out 0.01% under it.)
    pub fn below_floor(&self) -> bool {
        matches!(self.scheme, Scheme::Shaded(_))
            && self.timing.p90_ms < self.floor.p10_ms * (1.0 - FLOOR_RESOLUTION)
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

/// One point of the sweep's material axes. A new material axis is a field
/// here, its values in [`SweepConfig`], a line in [`SweepConfig::materials`],
/// `MaterialPoint::apply` and `MaterialPoint::of`, and its CSV column
/// (`bench/csv.rs`); the cases, the references and the rows follow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialPoint {
    /// The specular lobe.
    pub specular: Lobe,
    /// The shininess exponent.
    pub shininess: f32,
    /// The scene's own model (yours, where it has one), or the built-in lobe.
    pub yours: bool,
    /// The conventions (`None`: the scene's own).
    pub conventions: Option<ConventionSet>,
}

impl MaterialPoint {
    /// `scene` at this point.
    fn apply(self, scene: &mut Scene) {
        scene.material.specular = self.specular;
        scene.material.shininess = self.shininess;
        if !self.yours {
            scene.user = None;
        }
        if let Some(c) = self.conventions {
            scene.conventions = c.conventions();
        }
    }

    /// The point `scene` is at.
    fn of(scene: &Scene) -> Self {
        MaterialPoint {
            specular: scene.material.specular,
            shininess: scene.material.shininess,
            yours: scene.user.is_some(),
            conventions: ConventionSet::of(scene.conventions),
        }
    }
}

/// A reference image's key: the lobe, the shininess by its bits, and the
/// conventions that change the model (not the mistakes, which are measured
/// against the correct model). Your model is compared with the f64 model
/// of the lobe picked under it, so its reference is the built-in's.
fn key_of(scene: &Scene) -> MaterialKey {
    let c = scene.conventions;
    let cutoff = c.physical_falloff.map(f32::to_bits);
    (
        scene.material.specular,
        scene.material.shininess.to_bits(),
        (c.srgb_output, c.fresnel, cutoff),
    )
}

/// A reference image's key ([`key_of`]).
type MaterialKey = (Lobe, u32, (bool, bool, Option<u32>));

/// The references of one scene at one size, one image per material point.
struct References {
    kind: Reference,
    images: HashMap<MaterialKey, metric::CoverageImage>,
    pixels: usize,
}

impl References {
    /// The analytic surface's where the scene has one (the same for every
    /// tessellation), else the mesh's own.
    fn new(
        scene: &Scene,
        config: &SweepConfig,
        width: u32,
        height: u32,
    ) -> Result<Self, BenchError> {
        let lobes: Vec<(MaterialKey, Scene)> = config
            .materials()
            .into_iter()
            .map(|m| {
                let mut s = scene.clone();
                m.apply(&mut s);
                (key_of(&s), s)
            })
            .collect();
        let mut seen = std::collections::HashSet::new();
        let lobes: Vec<(MaterialKey, Scene)> =
            lobes.into_iter().filter(|(k, _)| seen.insert(*k)).collect();
        if scene.uses_texture() {
            return Err(analytic::Unavailable::Textured.into());
        }
        let (kind, images): (Reference, HashMap<MaterialKey, metric::CoverageImage>) =
            match scene.surface() {
                Some(surface) => {
                    let hits = analytic::cast(surface, scene, width, height)?;
                    let images = lobes.iter().map(|(k, s)| (*k, hits.shade(s)));
                    (Reference::Analytic, images.collect())
                }
                None => {
                    let hits = raycast::cast(scene, width, height)?;
                    let shade = |s: &Scene| {
                        let (m, l) = (s.reference_material(), s.reference_lighting());
                        hits.shade(Shading::Phong, &m, &l, NormalHandling::Renormalize)
                    };
                    let images = lobes.iter().map(|(k, s)| (*k, shade(s)));
                    (Reference::Mesh, images.collect())
                }
            };
        let pixels = images
            .values()
            .next()
            .map_or(0, |i| i.iter().filter(|p| p.is_some()).count());
        Ok(References {
            kind,
            images,
            pixels,
        })
    }
}

/// Where one geometry is measured: the GPU, the renderer and the target.
struct Bench<'a> {
    ctx: &'a GpuContext,
    renderer: Renderer,
    target: OffscreenTarget,
    config: &'a SweepConfig,
}

/// One configuration of a geometry: its scene and whether it is the floor.
struct Case {
    scheme: Scheme,
    scene: Scene,
}

impl Case {
    fn is_floor(&self) -> bool {
        matches!(self.scheme, Scheme::Floor(_))
    }
}

impl Bench<'_> {
    /// Each scheme's floor, then the scheme at each material point, for one
    /// geometry.
    fn cases(&self, scene: &Scene) -> Vec<Case> {
        let materials = self.config.materials();
        let mut cases = Vec::new();
        for &shading in &self.config.schemes {
            let mut s = scene.clone();
            s.shading = shading;
            cases.push(Case {
                scheme: Scheme::Floor(shading),
                scene: s.clone(),
            });
            for m in &materials {
                // From the geometry's scene each time: a point without your
                // model must not take it from the next.
                let mut t = s.clone();
                m.apply(&mut t);
                cases.push(Case {
                    scheme: Scheme::Shaded(shading),
                    scene: t,
                });
            }
        }
        cases
    }

    /// Every case of one geometry, timed against each other in interleaved rounds.
    fn geometry(&mut self, scene: &Scene, references: &References) -> Result<Vec<Row>, BenchError> {
        let cases = self.cases(scene);
        let configs: Vec<Config> = cases
            .iter()
            .map(|c| Config {
                scene: &c.scene,
                floor: c.is_floor(),
            })
            .collect();
        let measured = timing::time_interleaved(
            self.ctx,
            &mut self.renderer,
            &self.target,
            &configs,
            self.config.schedule,
        )?;
        let floor_of = |shading: Shading| {
            cases
                .iter()
                .position(|c| c.scheme == Scheme::Floor(shading))
        };
        (0..cases.len())
            .map(|i| {
                let f = floor_of(cases[i].scheme.shading()).unwrap_or(i);
                let (medians, floors) = (&measured.round_medians[i], &measured.round_medians[f]);
                let spread = timing::ratio_spread(medians, floors);
                let (timing, floor) = (measured.timings[i], measured.timings[f]);
                let mut row = self.row(scene, &cases[i], timing, floor, references)?;
                row.ratio_spread = spread;
                row.ratio_interval = (i != f)
                    .then(|| converge::median_interval(&converge::ratios(medians, floors)))
                    .flatten();
                Ok(row)
            })
            .collect()
    }

    /// One case's row: its times, its invocations and, for a scheme, its
    /// image's error against the reference.
    fn row(
        &mut self,
        scene: &Scene,
        case: &Case,
        timing: Timing,
        floor: Timing,
        references: &References,
    ) -> Result<Row, BenchError> {
        let s = &case.scene;
        let model = scene.model();
        let mut r = Row {
            scheme: case.scheme,
            model,
            segments: model.segments().unwrap_or(0),
            triangles: scene.mesh().triangle_count(),
            shininess: f32::NAN,
            specular: s.material.specular,
            user_model: None,
            conventions: None,
            width: self.target.width,
            height: self.target.height,
            timing,
            floor,
            ratio_spread: f64::NAN,
            ratio_interval: None,
            invocations: timing::invocations(
                self.ctx,
                &mut self.renderer,
                s,
                &self.target,
                case.is_floor(),
            )?,
            reference: references.kind,
            error: None,
            reference_pixels: references.pixels,
            highlight_peak_error: f64::NAN,
        };
        if let Scheme::Shaded(_) = case.scheme {
            let point = MaterialPoint::of(s);
            let image = self.image(s)?;
            let reference = &references.images[&key_of(s)];
            r.shininess = point.shininess;
            r.user_model = s.user.as_ref().map(|u| u.model.name.clone());
            r.conventions = point.conventions;
            r.error = Some(metric::compare(&image, reference));
            r.highlight_peak_error = (peak(&image) - peak(reference)).abs();
        }
        Ok(r)
    }

    fn image(&mut self, scene: &Scene) -> Result<metric::CoverageImage, BenchError> {
        let (ctx, target) = (self.ctx, &self.target);
        self.renderer
            .render(&ctx.device, &ctx.queue, scene, &target.into())?;
        Ok(metric::from_rgba8(
            &target.read_rgba8(&ctx.device, &ctx.queue)?,
        ))
    }
}

/// "sphere 64", "seed" or "file".
fn describe(model: ModelChoice) -> String {
    match model.segments() {
        Some(s) => format!("{} {s}", model.name()),
        None => model.name().to_string(),
    }
}

/// The scene at each tessellation the sweep asks for.
pub(super) fn tessellations(scene: &Scene, config: &SweepConfig) -> Result<Vec<Scene>, SceneError> {
    let model = scene.model();
    if model.segments().is_none() {
        return Ok(vec![scene.clone()]);
    }
    config
        .segments
        .iter()
        .map(|&n| {
            let mut s = scene.clone();
            s.set_model(model.with_segments(n))?;
            Ok(s)
        })
        .collect()
}

/// Runs the sweep, unbounded ([`super::work::run`] counts it first), calling `progress` per geometry.
pub fn run(
    ctx: &GpuContext,
    config: &SweepConfig,
    mut progress: impl FnMut(&str, usize),
) -> Result<Vec<Row>, BenchError> {
    let mut rows = Vec::new();
    let mut renderer = Renderer::new(&ctx.device);
    for &(width, height) in &config.resolutions {
        let target = OffscreenTarget::new(&ctx.device, width, height, DISPLAY_FORMAT)?;
        let mut bench = Bench {
            ctx,
            renderer,
            target,
            config,
        };
        for base in &config.scenes {
            let references = References::new(base, config, width, height)?;
            for scene in tessellations(base, config)? {
                let geometry = bench.geometry(&scene, &references)?;
                progress(
                    &format!("{} {width}x{height}", describe(scene.model())),
                    geometry.len(),
                );
                rows.extend(geometry);
            }
        }
        renderer = bench.renderer;
    }
    Ok(rows)
}

/// What the end of a run says about its own measurement: how many rows are
/// unstable (and whether that is too many for a result), and which rows came
/// in under their floor.
pub fn verdict(rows: &[Row]) -> String {
    let unstable = rows.iter().filter(|r| r.timing.unstable()).count();
    let share = unstable as f64 / rows.len().max(1) as f64;
    let ratios = rows.iter().filter(|r| r.ratio_unstable()).count();
    let open = rows.iter().filter(|r| !r.ratio_converged()).count();
    let mut out = format!(
        "{unstable} of {} rows unstable (round medians' p90/p10 > {UNSTABLE_SPREAD}); \
         {ratios} with a ratio to the floor that moves that much from round to round; \
         {open} whose ratio's 95% interval did not come within ±{:.0}% before the rounds' \
         budget ran out (CSV: ratio_ci_low, ratio_ci_high, ratio_converged).\n",
        rows.len(),
        converge::TARGET * 100.0
    );
    if share > MAX_UNSTABLE_SHARE {
        let _ = writeln!(
            out,
            "NOT A RESULT: {:.1}% of the rows are unstable, more than {:.0}%; rerun on a quieter machine.",
            share * 100.0,
            MAX_UNSTABLE_SHARE * 100.0
        );
    }
    let below: Vec<&Row> = rows.iter().filter(|r| r.below_floor()).collect();
    if below.is_empty() {
        out.push_str("No row is under its floor.\n");
    }
    for r in below {
        let _ = writeln!(
            out,
            "MEASUREMENT BUG: {} {} {} n={} {}x{} takes {:.4} ms (p90), under its floor's p10 {:.4} ms",
            describe(r.model),
            r.scheme.name(),
            r.specular.name(),
            r.shininess,
            r.width,
            r.height,
            r.timing.p90_ms,
            r.floor.p10_ms
        );
    }
    out
}

/// The markdown table; an unstable row's time is marked with "!".
pub fn markdown(rows: &[Row]) -> String {
    let mut out = String::from(
        "| model | res | segs | tris | scheme | specular | conventions | n | GPU ms (p10–p90) | × floor | shade mean | p99 | max | geom px | highlight |\n\
         |---|---|---:|---:|---|---|---|---:|---:|---:|---:|---:|---:|---:|---|\n",
    );
    for r in rows {
        let (mean, p99, max, geom, hl, n, spec) = match r.error {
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
                r.specular.name(),
            ),
            None => Default::default(),
        };
        let mark = if r.timing.unstable() { "!" } else { "" };
        let _ = writeln!(
            out,
            "| {} | {}×{} | {} | {} | {} | {spec} | {} | {} | {:.4}{mark} ({:.4}–{:.4}) | {:.2} | {mean} | {p99} | {max} | {geom} | {hl} |",
            r.model.name(),
            r.width,
            r.height,
            r.segments,
            r.triangles,
            r.scheme.name(),
            r.conventions.map_or("", |c| c.name()),
            n,
            r.timing.median_ms,
            r.timing.p10_ms,
            r.timing.p90_ms,
            r.ratio()
        );
    }
    out
}
