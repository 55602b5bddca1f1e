//! `phong-lab bench --variants`: specialized pipelines against one uber-shader
//! with runtime branches, and what specialization costs (creation, hitches).

use std::fmt::Write as _;
use std::time::Instant;

use glam::Vec3;

use crate::render::PipelineKey;
use crate::render::shader::{Program, Specialization};
use crate::render::target::DISPLAY_FORMAT;
use crate::render::{GpuContext, OffscreenTarget, Renderer};
use crate::scene::{Attenuation, Light, ModelChoice, Scene, SceneError, Shading};

use super::{BenchError, timing};

/// The scenes compared.
pub fn scenes() -> Result<Vec<(&'static str, Scene)>, SceneError> {
    let mut base = Scene::with_model(ModelChoice::Torus { segments: 128 })?;
    base.shading = Shading::Phong;
    let mut diffuse = base.clone();
    diffuse.material.ks = Vec3::ZERO;
    let one = base.clone();
    let mut sixteen = base;
    sixteen.lights.clear();
    for i in 0..16 {
        let a = i as f32 / 16.0 * std::f32::consts::TAU;
        let c = Vec3::splat(0.7 / 8.0);
        sixteen.lights.push(if i % 2 == 0 {
            Light::point(Vec3::new(30.0 * a.cos(), 30.0 * a.sin(), 15.0), c)
        } else {
            Light::directional(Vec3::new(a.cos(), a.sin(), 0.7), c)
        });
    }
    Ok(vec![
        ("diffuse-only", diffuse),
        ("one light", one),
        ("16 lights", sixteen),
    ])
}

/// One scene's comparison.
#[derive(Clone, Debug)]
pub struct VariantRow {
    /// Scene name.
    pub scene: &'static str,
    /// Resolution.
    pub size: (u32, u32),
    /// Specialized median ms.
    pub specialized_ms: f64,
    /// Uber median ms.
    pub uber_ms: f64,
}

/// Runs the comparison: both renderers timed alternately in `rounds` rounds,
/// the median of each taken over all rounds' frames.
pub fn compare(
    ctx: &GpuContext,
    sizes: &[(u32, u32)],
    frames: usize,
    rounds: usize,
    mut progress: impl FnMut(&str),
) -> Result<Vec<VariantRow>, BenchError> {
    let mut out = Vec::new();
    let mut spec = Renderer::new(&ctx.device);
    let mut uber = Renderer::with_specialization(&ctx.device, Specialization::Uber);
    for &(w, h) in sizes {
        let target = OffscreenTarget::new(&ctx.device, w, h, DISPLAY_FORMAT)?;
        for (name, scene) in scenes()? {
            let (mut a, mut b) = (Vec::new(), Vec::new());
            for _ in 0..rounds {
                a.push(timing::time_frames(ctx, &mut spec, &scene, &target, 2, frames)?.median_ms);
                b.push(timing::time_frames(ctx, &mut uber, &scene, &target, 2, frames)?.median_ms);
            }
            a.sort_by(f64::total_cmp);
            b.sort_by(f64::total_cmp);
            out.push(VariantRow {
                scene: name,
                size: (w, h),
                specialized_ms: a[a.len() / 2],
                uber_ms: b[b.len() / 2],
            });
            progress(&format!("{name} {w}x{h}"));
        }
    }
    Ok(out)
}

/// Cold creation time of each scene's specialized pipeline and of the uber
/// pipeline, each in a fresh renderer.
pub fn creation_times(ctx: &GpuContext) -> Result<Vec<(String, f64)>, BenchError> {
    let mut out = Vec::new();
    for (name, scene) in scenes()? {
        for mode in [Specialization::Specialized, Specialization::Uber] {
            let mut r = Renderer::with_specialization(&ctx.device, mode);
            let key: PipelineKey =
                r.pipeline_key(&scene, Program::Shaded(scene.shading), DISPLAY_FORMAT);
            r.ensure_pipeline(&ctx.device, key)?;
            let ms = r.variants()[0].created_in.as_secs_f64() * 1e3;
            let wanted = crate::render::feature_key(&scene, Program::Shaded(scene.shading));
            out.push((
                format!("{name}, {mode:?} (scene key {})", wanted.describe()),
                ms,
            ));
        }
    }
    Ok(out)
}

/// Frame wall times (encode, submit, wait) through a sequence of panel
/// changes, each needing a new variant: the worst is the hitch a user feels.
///
/// With `lookahead` the renderer builds each frame's neighbours
/// (`render::prefetch`) on worker threads, as the viewer does, and the
/// changes come that far apart (a hand on the panel); without it every
/// variant is built on the frame that needs it.
pub fn hitches(
    ctx: &GpuContext,
    size: (u32, u32),
    lookahead: Option<std::time::Duration>,
) -> Result<Vec<(String, f64)>, BenchError> {
    let target = OffscreenTarget::new(&ctx.device, size.0, size.1, DISPLAY_FORMAT)?;
    let mut r = Renderer::new(&ctx.device);
    let mut scene = Scene::seed();
    type Change = (&'static str, fn(&mut Scene));
    let changes: [Change; 7] = [
        ("seed (first frame)", |_| {}),
        ("k_s = 0", |s| s.material.ks = Vec3::ZERO),
        ("k_s = 1", |s| s.material.ks = Vec3::ONE),
        ("Gouraud", |s| s.shading = Shading::Gouraud),
        ("Flat", |s| s.shading = Shading::Flat),
        ("+ point light", |s| {
            s.lights
                .push(Light::point(Vec3::new(20.0, 0.0, 20.0), Vec3::splat(0.3)))
        }),
        ("attenuation on", |s| {
            s.attenuation = Attenuation::Distance {
                linear: 0.0,
                quadratic: 0.001,
            }
        }),
    ];
    let mut out = Vec::new();
    for (name, change) in changes {
        change(&mut scene);
        let started = Instant::now();
        r.render(&ctx.device, &ctx.queue, &scene, &(&target).into())?;
        crate::render::readback::wait(&ctx.device, None)?;
        out.push((name.to_string(), started.elapsed().as_secs_f64() * 1e3));
        if let Some(pause) = lookahead {
            let key = r.pipeline_key(&scene, Program::Shaded(scene.shading), DISPLAY_FORMAT);
            let ahead = crate::render::prefetch::neighbours(key, r.specialization());
            r.prebuild(&ctx.device, &ctx.queue, &ahead);
            std::thread::sleep(pause);
        }
    }
    Ok(out)
}

/// The report as markdown.
pub fn report(
    rows: &[VariantRow],
    creation: &[(String, f64)],
    hitches: &[(String, f64)],
    ahead: &[(String, f64)],
) -> String {
    let mut s = String::from(
        "| scene | size | specialized ms | uber ms | specialized / uber |\n|---|---|---:|---:|---:|\n",
    );
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {}×{} | {:.4} | {:.4} | {:.3} |",
            r.scene,
            r.size.0,
            r.size.1,
            r.specialized_ms,
            r.uber_ms,
            r.specialized_ms / r.uber_ms
        );
    }
    s.push_str(
        "\nPipeline creation, cold (shader cache disabled):\n\n| variant | ms |\n|---|---:|\n",
    );
    for (name, ms) in creation {
        let _ = writeln!(s, "| {name} | {ms:.1} |");
    }
    s.push_str(
        "\nFrame wall time (encode, submit, wait) through panel changes that each need a new \
         variant: built on the frame that needs it, and built ahead as the viewer does \
         (neighbours on worker threads, changes 300 ms apart):\n\n\
         | change | on demand, frame ms | built ahead, frame ms |\n|---|---:|---:|\n",
    );
    for ((name, ms), (_, ahead_ms)) in hitches.iter().zip(ahead) {
        let _ = writeln!(s, "| {name} | {ms:.1} | {ahead_ms:.1} |");
    }
    let worst = |h: &[(String, f64)]| h.iter().map(|h| h.1).fold(0.0, f64::max);
    // The first frame builds the first variant and uploads the mesh: no
    // lookahead can help it, so it is reported apart.
    let worst_change = |h: &[(String, f64)]| h.iter().skip(1).map(|h| h.1).fold(0.0, f64::max);
    let _ = writeln!(
        s,
        "\nWorst frame: {:.1} ms on demand, {:.1} ms built ahead; worst panel change: {:.1} ms on demand, {:.1} ms built ahead",
        worst(hitches),
        worst(ahead),
        worst_change(hitches),
        worst_change(ahead)
    );
    s
}
