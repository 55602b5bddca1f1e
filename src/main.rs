//! phong-lab's entry point: the only native/web fork, and command-line dispatch.

#[cfg(not(target_arch = "wasm32"))]
use std::process::ExitCode;

#[cfg(not(target_arch = "wasm32"))]
use anyhow::Context as _;
#[cfg(not(target_arch = "wasm32"))]
use clap::{CommandFactory as _, FromArgMatches as _};
#[cfg(not(target_arch = "wasm32"))]
use phong_lab::cli::{Cli, Command, RenderArgs, SceneArgs};
#[cfg(not(target_arch = "wasm32"))]
use phong_lab::render::{GpuContext, OffscreenTarget, Renderer, target::DISPLAY_FORMAT};

/// The browser: the viewer on the page's canvas (`index.html`).
#[cfg(target_arch = "wasm32")]
fn main() {
    phong_lab::app::web::start();
}

/// The desktop: the viewer, or a subcommand.
#[cfg(not(target_arch = "wasm32"))]
fn main() -> ExitCode {
    env_logger::Builder::from_env(env_logger::Env::default().default_filter_or("warn")).init();
    let matches = Cli::command().get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    // `bench` sweeps the sphere and the torus unless --scene names a scene.
    let bench_scene = matches.subcommand_matches("bench").is_some_and(|m| {
        ["scene", "link", "preset"]
            .iter()
            .any(|id| m.value_source(id) == Some(clap::parser::ValueSource::CommandLine))
    });
    let result = match cli.command {
        None => phong_lab::app::run_native(phong_lab::scene::Scene::seed(), None, None),
        Some(Command::View(args)) => view(&args),
        Some(Command::Render(args)) => render(&args),
        Some(Command::Bench(args)) => bench(&args, bench_scene),
        Some(Command::Shader(args)) => phong_lab::cli::shader_text(&args)
            .map(|text| print!("{text}"))
            .map_err(anyhow::Error::from),
        Some(Command::Link(args)) => phong_lab::cli::link_text(&args)
            .map(|text| print!("{text}"))
            .map_err(anyhow::Error::from),
        Some(Command::Probe(args)) => GpuContext::headless()
            .map_err(anyhow::Error::from)
            .and_then(|ctx| Ok(phong_lab::cli::probe_text(&ctx, &args)?))
            .map(|text| print!("{text}")),
        Some(Command::Grade(args)) => match grade(&args) {
            Ok(true) => Ok(()),
            Ok(false) => return ExitCode::FAILURE,
            Err(e) => Err(e),
        },
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", report(&e));
            ExitCode::FAILURE
        }
    }
}

/// An error and its causes on one line. phong-lab's error types write their
/// cause into their own message (and also expose it as the source), so a
/// cause whose text the line already holds is not repeated; a cause that
/// adds something (an OS error under a context) is appended.
#[cfg(not(target_arch = "wasm32"))]
fn report(e: &anyhow::Error) -> String {
    let mut line = e.to_string();
    for cause in e.chain().skip(1) {
        let text = cause.to_string();
        if !line.contains(&text) {
            line.push_str(": ");
            line.push_str(&text);
        }
    }
    line
}

/// `phong-lab view`: the viewer on the flags' scene.
#[cfg(not(target_arch = "wasm32"))]
fn view(args: &phong_lab::cli::ViewArgs) -> anyhow::Result<()> {
    let scene_args = args.scene_args()?;
    let scene = scene_args.build()?;
    // Your model's file is watched and reloaded on save; a file given is
    // named in the model picker by its file name.
    let file_name = match &scene_args.scene {
        phong_lab::cli::SceneName::File(p) => {
            p.file_name().map(|n| n.to_string_lossy().into_owned())
        }
        phong_lab::cli::SceneName::Model(_) => None,
    };
    phong_lab::app::run_native(scene, scene_args.model.clone(), file_name)
}

/// `phong-lab bench`, with the drivers' on-disk shader caches off so that
/// pipeline creation is timed cold.
#[cfg(not(target_arch = "wasm32"))]
fn bench(args: &phong_lab::cli::BenchArgs, explicit_scene: bool) -> anyhow::Result<()> {
    // SAFETY: set at the edge, before any other thread exists or a driver is loaded.
    unsafe {
        // Mesa keeps a shader cache on disk.
        std::env::set_var("MESA_SHADER_CACHE_DISABLE", "true");
        // NVIDIA's driver keeps its own.
        std::env::set_var("__GL_SHADER_DISK_CACHE", "0");
    }
    Ok(phong_lab::bench::run_cli(&args.options(explicit_scene)?)?)
}

/// `phong-lab grade`: the report on stdout (text or JSON); whether every file passed.
#[cfg(not(target_arch = "wasm32"))]
fn grade(args: &phong_lab::cli::GradeArgs) -> anyhow::Result<bool> {
    let ctx = GpuContext::headless()?;
    let (out, pass) = phong_lab::cli::grade_text(&ctx, args)?;
    print!("{out}");
    Ok(pass)
}

/// `phong-lab render`: the scene through the shared renderer, to a PNG.
#[cfg(not(target_arch = "wasm32"))]
fn render(args: &RenderArgs) -> anyhow::Result<()> {
    let scene = SceneArgs::build(&args.scene)?;
    let ctx = GpuContext::headless()?;
    let (width, height) = args.size;
    let target = OffscreenTarget::new(&ctx.device, width, height, DISPLAY_FORMAT)?;
    let mut renderer = Renderer::new(&ctx.device);
    renderer.render(&ctx.device, &ctx.queue, &scene, &(&target).into())?;
    let image = target.read_rgba8(&ctx.device, &ctx.queue)?;
    image::DynamicImage::ImageRgba8(image)
        .to_rgb8()
        .save(&args.out)
        .with_context(|| format!("could not write --out {}", args.out.display()))?;
    eprintln!(
        "wrote {} ({width}x{height}, {} shading, {} triangles, {})",
        args.out.display(),
        scene.shading.name(),
        scene.mesh().triangle_count(),
        ctx.adapter_label()
    );
    Ok(())
}
