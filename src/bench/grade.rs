//! `phong-lab grade FILE.wgsl --against phong|blinn`: a user's model on the
//! seed and every hard case under each scheme, against the f64 reference of
//! a built-in model, with pass or fail from the bounds the built-in models'
//! own tests hold (docs/your-model.md lists which case decides).

use std::sync::Arc;

use serde::Serialize;

use crate::metric::{self, CoverageImage};
use crate::model::{Lobe, NormalHandling};
use crate::reference::raycast;
use crate::render::renderer::PassOptions;
use crate::render::{GpuContext, OffscreenTarget, RenderError, Renderer};
use crate::scene::user_model::UserModel;
use crate::scene::{Scene, SceneError, Shading, hard_cases};

/// The image every case is graded at.
pub const SIZE: (u32, u32) = (256, 192);

/// The seed's bounds, in 8-bit levels, as `tests/it/reference.rs` derives
/// them for the built-in models: f32 against f64 plus UNORM rounding keeps
/// a covered pixel of Phong or Gouraud within 0.6 levels, so at most 1.
pub const SEED_MEAN: f64 = 0.6;
/// p99 on the seed.
pub const SEED_P99: f64 = 1.0;
/// The largest error on the seed under Phong and Gouraud.
pub const SEED_MAX: f64 = 1.0;
/// Flat: pixels within rounding of an edge may take either face's normal;
/// at most this share of covered pixels may be more than 3 levels off.
pub const FLAT_EDGE_FRACTION: f64 = 0.002;
/// A hard case's raw intensities against the reference: p99 within 1e-3
/// (a quarter level; the hard cases' own RAW_TOLERANCE), or within the
/// built-in model's own p99 on that case plus this margin where the
/// built-in itself is further off (grazing, huge exponents).
pub const CASE_P99: f64 = 1e-3;
/// The margin over the built-in model's own error on a case.
pub const CASE_MARGIN: f64 = 1e-3;

/// The hard cases a 20-line textbook model has no guard for: reported, not
/// deciding, unless `--strict`.
pub const ROBUSTNESS: &[&str] = &[
    "shininess 0",
    "R·V rounds above 1",
    "light on the surface",
    "eye on the surface",
    "light 1e20 away",
    "light 1e20 away, attenuated",
    "zero-length normals",
    "tiny normals",
    "cancelling normals",
    "singular scale",
    "degenerate triangles",
    "huge coordinates",
    "tiny coordinates",
    "L = −V",
];

/// What can stop a grading run.
#[derive(Debug, thiserror::Error)]
pub enum GradeError {
    /// The GPU side.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// A case's scene.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A case's reference.
    #[error(transparent)]
    Reference(#[from] raycast::TooManyRayTests),
}

/// One case under one scheme.
#[derive(Clone, Debug, Serialize)]
pub struct CaseResult {
    /// "seed" or the hard case's name.
    pub case: String,
    /// The scheme's name.
    pub scheme: &'static str,
    /// Whether it decides the verdict.
    pub decides: bool,
    /// NaN or Inf pixels.
    pub non_finite: usize,
    /// Negative pixels.
    pub negative: usize,
    /// Mean, p99 and max error in 8-bit levels over pixels both cover.
    pub mean: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest.
    pub max: f64,
    /// The built-in model's own p99 on the case (levels).
    pub builtin_p99: f64,
    /// The case passed its bounds.
    pub pass: bool,
    /// The first pixel (x, y) over the bound, for a failure.
    pub first_bad_pixel: Option<(u32, u32)>,
}

/// The whole grade.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// The model file.
    pub file: String,
    /// The built-in model graded against.
    pub against: &'static str,
    /// Every case in every scheme.
    pub cases: Vec<CaseResult>,
    /// Every deciding case passed.
    pub pass: bool,
    /// Median GPU ms of the seed under Phong: the user's model, then the
    /// built-in (reported only, never part of the verdict).
    pub gpu_ms: Option<(f64, f64)>,
}

/// How a grade runs.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// The robustness cases decide too (`--strict`).
    pub strict: bool,
    /// Time the seed, the model against the built-in (reported only).
    pub time: bool,
}

/// Grades `model` against `against` on the GPU of `ctx`.
pub fn grade(
    ctx: &GpuContext,
    model: &Arc<UserModel>,
    against: Lobe,
    options: Options,
) -> Result<Report, GradeError> {
    let strict = options.strict;
    let mut g = Grader::new(ctx)?;
    let mut cases = Vec::new();
    for &shading in Shading::ALL {
        let mut seed = Scene::seed();
        seed.shading = shading;
        cases.push(g.seed(&seed, model, against)?);
    }
    for case in hard_cases::all() {
        let decides = strict || !ROBUSTNESS.contains(&case.name);
        for &shading in Shading::ALL {
            let mut scene = (case.build)()?;
            scene.shading = shading;
            cases.push(g.hard_case(case.name, &scene, model, against, decides)?);
        }
    }
    let pass = cases.iter().all(|c| c.pass || !c.decides);
    Ok(Report {
        file: model.name.clone(),
        against: against.name(),
        gpu_ms: options
            .time
            .then(|| g.timing(model, against).ok())
            .flatten(),
        cases,
        pass,
    })
}

/// The renderer and the two targets every case draws into.
struct Grader<'a> {
    ctx: &'a GpuContext,
    renderer: Renderer,
    display: OffscreenTarget,
    raw: OffscreenTarget,
}

fn with_model(scene: &Scene, model: Option<&Arc<UserModel>>, against: Lobe) -> Scene {
    let mut s = scene.clone();
    s.material.specular = against;
    s.user = model.map(|m| m.choice());
    s
}

impl<'a> Grader<'a> {
    fn new(ctx: &'a GpuContext) -> Result<Self, RenderError> {
        let (w, h) = SIZE;
        Ok(Grader {
            ctx,
            renderer: Renderer::new(&ctx.device),
            display: OffscreenTarget::new(&ctx.device, w, h, wgpu::TextureFormat::Rgba8Unorm)?,
            raw: OffscreenTarget::new(&ctx.device, w, h, wgpu::TextureFormat::Rgba32Float)?,
        })
    }

    /// The scene's raw intensities, unclamped.
    fn raw(&mut self, scene: &Scene) -> Result<Vec<[f32; 4]>, RenderError> {
        let options = PassOptions {
            raw_intensities: true,
            ..Default::default()
        };
        let (ctx, t) = (self.ctx, &self.raw);
        self.renderer
            .render_with(&ctx.device, &ctx.queue, scene, &t.into(), options)?;
        t.read_rgba32f(&ctx.device, &ctx.queue)
    }

    /// The display image, 8-bit.
    fn display(&mut self, scene: &Scene) -> Result<CoverageImage, RenderError> {
        let (ctx, t) = (self.ctx, &self.display);
        self.renderer
            .render(&ctx.device, &ctx.queue, scene, &t.into())?;
        Ok(metric::from_rgba8(&t.read_rgba8(&ctx.device, &ctx.queue)?))
    }

    /// The seed under the reference tests' bounds, on the 8-bit image.
    fn seed(
        &mut self,
        seed: &Scene,
        model: &Arc<UserModel>,
        against: Lobe,
    ) -> Result<CaseResult, GradeError> {
        let (w, _) = SIZE;
        let user = with_model(seed, Some(model), against);
        let builtin = with_model(seed, None, against);
        let reference = reference(&builtin, Some(display_of))?;
        let image = self.display(&user)?;
        let c = metric::compare(&image, &reference);
        let builtin_image = self.display(&builtin)?;
        let b = metric::compare(&builtin_image, &reference);
        let flat = seed.shading == Shading::Flat;
        // Each bound, or the built-in model's own value where this adapter
        // and size leave the built-in further off (the bounds were derived
        // at 640×480, where Flat's edge pixels are a smaller share).
        let share = |img: &CoverageImage, n: usize| {
            over(img, &reference, 3.0 / 255.0).len() as f64 / n.max(1) as f64
        };
        let bound_ok = if flat {
            share(&image, c.shading.count)
                <= FLAT_EDGE_FRACTION.max(share(&builtin_image, b.shading.count))
        } else {
            c.shading.max <= SEED_MAX.max(b.shading.max)
        };
        let pass = c.shading.mean <= SEED_MEAN.max(b.shading.mean)
            && c.shading.p99 <= SEED_P99.max(b.shading.p99)
            && bound_ok;
        let worst = if flat { 3.0 } else { SEED_MAX };
        let counts = self.range(&user)?;
        Ok(CaseResult {
            case: "seed".into(),
            scheme: seed.shading.name(),
            decides: true,
            non_finite: counts.0,
            negative: counts.1,
            mean: c.shading.mean,
            p99: c.shading.p99,
            max: c.shading.max,
            builtin_p99: b.shading.p99,
            pass: pass && counts == (0, 0),
            first_bad_pixel: (!pass || counts != (0, 0))
                .then(|| first_bad(&image, &reference, worst / 255.0, w)),
        })
    }

    /// NaN/Inf and negative pixels of the raw image.
    fn range(&mut self, scene: &Scene) -> Result<(usize, usize), RenderError> {
        let raw = self.raw(scene)?;
        let non_finite = raw
            .iter()
            .filter(|p| p.iter().any(|v| !v.is_finite()))
            .count();
        let negative = raw.iter().filter(|p| p.iter().any(|v| *v < 0.0)).count();
        Ok((non_finite, negative))
    }

    /// A hard case, on the raw intensities.
    fn hard_case(
        &mut self,
        name: &str,
        scene: &Scene,
        model: &Arc<UserModel>,
        against: Lobe,
        decides: bool,
    ) -> Result<CaseResult, GradeError> {
        let (w, _) = SIZE;
        let user = with_model(scene, Some(model), against);
        let builtin = with_model(scene, None, against);
        let reference = reference(&builtin, None)?;
        let raw = self.raw(&user)?;
        let non_finite = raw
            .iter()
            .filter(|p| p.iter().any(|v| !v.is_finite()))
            .count();
        let negative = raw.iter().filter(|p| p.iter().any(|v| *v < 0.0)).count();
        let image = metric::from_rgba32f(&raw);
        let c = metric::compare(&image, &reference);
        let b = metric::compare(&metric::from_rgba32f(&self.raw(&builtin)?), &reference);
        // Levels in compare(); the bound in intensity units.
        let bound = CASE_P99.max(b.shading.p99 / 255.0 + CASE_MARGIN);
        let pass = non_finite == 0 && negative == 0 && c.shading.p99 / 255.0 <= bound;
        Ok(CaseResult {
            case: name.to_string(),
            scheme: scene.shading.name(),
            decides,
            non_finite,
            negative,
            mean: c.shading.mean,
            p99: c.shading.p99,
            max: c.shading.max,
            builtin_p99: b.shading.p99,
            pass,
            first_bad_pixel: (!pass).then(|| first_bad(&image, &reference, bound, w)),
        })
    }

    /// Median GPU ms of the seed under Phong, the user's model and the
    /// built-in, interleaved as the bench times.
    fn timing(&mut self, model: &Arc<UserModel>, against: Lobe) -> Result<(f64, f64), RenderError> {
        use crate::bench::timing::{Config, Schedule, time_interleaved};
        let seed = Scene::seed();
        let (user, builtin) = (
            with_model(&seed, Some(model), against),
            with_model(&seed, None, against),
        );
        let configs = [
            Config {
                scene: &user,
                floor: false,
            },
            Config {
                scene: &builtin,
                floor: false,
            },
        ];
        let schedule = Schedule {
            passes: 4,
            rounds: 5,
            max_rounds: 5,
            budget_ms: f64::INFINITY,
            warmup_ms: 100.0,
            max_warmup_rounds: 5,
            max_warmup_ms: 1000.0,
        };
        let m = time_interleaved(
            self.ctx,
            &mut self.renderer,
            &self.display,
            &configs,
            schedule,
        )?;
        Ok((m.timings[0].median_ms, m.timings[1].median_ms))
    }
}

/// The f64 reference of `scene` under its own scheme: raw intensities, or
/// display values with `display`.
fn reference(
    scene: &Scene,
    display: Option<fn(glam::DVec3) -> glam::DVec3>,
) -> Result<CoverageImage, raycast::TooManyRayTests> {
    let (w, h) = SIZE;
    let hits = raycast::cast(scene, w, h)?;
    let i = hits.intensities(
        scene.shading,
        &scene.reference_material(),
        &scene.reference_lighting(),
        NormalHandling::Renormalize,
    );
    Ok(match display {
        Some(f) => i.into_iter().map(|c| c.map(f)).collect(),
        None => i,
    })
}

fn display_of(c: glam::DVec3) -> glam::DVec3 {
    crate::model::display(c)
}

/// Indices of pixels both cover whose error passes `bound` (or is not finite).
fn over(image: &CoverageImage, reference: &CoverageImage, bound: f64) -> Vec<usize> {
    (0..image.len())
        .filter(|&i| match (image[i], reference[i]) {
            (Some(a), Some(b)) => {
                let e = (a - b).abs().max_element();
                e.is_nan() || e > bound
            }
            _ => false,
        })
        .collect()
}

/// Where a failed case goes wrong: the first pixel (row-major) over `bound`
/// or not finite, else (a failure of the mean) the worst pixel.
fn first_bad(image: &CoverageImage, reference: &CoverageImage, bound: f64, w: u32) -> (u32, u32) {
    let at = |i: usize| (i as u32 % w, i as u32 / w);
    if let Some(&i) = over(image, reference, bound).first() {
        return at(i);
    }
    let error = |i: usize| match (image[i], reference[i]) {
        (Some(a), Some(b)) => (a - b).abs().max_element(),
        _ => 0.0,
    };
    at((0..image.len())
        .max_by(|&a, &b| error(a).total_cmp(&error(b)))
        .unwrap_or(0))
}

impl Report {
    /// The report as a table: one line a case and scheme, then the verdict.
    pub fn text(&self) -> String {
        let mut out = format!("grade {} against {}\n\n", self.file, self.against);
        out.push_str("case                           scheme   decides  mean   p99    max  (built-in p99)  NaN/Inf  <0   result\n");
        for c in &self.cases {
            let result = match (c.pass, c.first_bad_pixel) {
                (true, _) => "pass".to_string(),
                (false, Some((x, y))) => format!("FAIL at pixel ({x}, {y})"),
                (false, None) => "FAIL".to_string(),
            };
            let decides = if c.decides { "yes" } else { "warn" };
            out.push_str(&format!(
                "{:<30} {:<8} {:<8} {:>5.2} {:>5.2} {:>6.2}  ({:>5.2})        {:>7}  {:>3}  {}\n",
                c.case,
                c.scheme,
                decides,
                c.mean,
                c.p99,
                c.max,
                c.builtin_p99,
                c.non_finite,
                c.negative,
                result
            ));
        }
        if let Some((user, builtin)) = self.gpu_ms {
            out.push_str(&format!(
                "\nGPU time, the seed under Phong: {user:.4} ms, the built-in {builtin:.4} ms ({:.2}×; reported only)\n",
                user / builtin
            ));
        }
        let failed: Vec<String> = self
            .cases
            .iter()
            .filter(|c| c.decides && !c.pass)
            .map(|c| format!("{} ({})", c.case, c.scheme))
            .collect();
        out.push_str(&if failed.is_empty() {
            "\nPASS\n".to_string()
        } else {
            format!("\nFAIL: {}\n", failed.join(", "))
        });
        out
    }
}
