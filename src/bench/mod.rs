//! Accuracy against time: `phong-lab bench`.
//!
//! Every configuration goes through the same `Renderer` as the viewer. GPU
//! time comes from timestamp queries; error comes from comparing the 8-bit
//! image with the f64 reference of the analytic surface.

pub mod analytic;
pub mod sweep;
pub mod timing;
pub mod variants;

use std::io::Write as _;

use crate::cli::BenchArgs;
use crate::render::GpuContext;

/// `phong-lab bench`: runs the sweep (or the variant comparison) and writes
/// the table to stdout, the CSV and plot to `--out`, the "auto" pick last.
pub fn run_cli(args: &BenchArgs) -> Result<(), String> {
    if let Some(path) = &args.load {
        return time_load(path);
    }
    // Cold pipeline creation means no driver shader cache (Mesa keeps one on disk).
    // SAFETY: set before any other thread exists or the driver is loaded.
    unsafe {
        std::env::set_var("MESA_SHADER_CACHE_DISABLE", "true");
        // NVIDIA's driver keeps its own on-disk cache.
        std::env::set_var("__GL_SHADER_DISK_CACHE", "0");
    }
    let ctx = GpuContext::headless().map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&args.out).map_err(|e| format!("--out {}: {e}", args.out.display()))?;
    let info = ctx.adapter.get_info();
    let header = format!(
        "phong-lab bench on {} ({:?}, driver {} {}), {}",
        info.name,
        info.backend,
        info.driver,
        info.driver_info,
        if ctx
            .device
            .features()
            .contains(wgpu::Features::TIMESTAMP_QUERY)
        {
            "GPU timestamps"
        } else {
            "no timestamp queries: CPU wall time of submit + wait"
        }
    );
    println!("{header}\n");
    if args.variants {
        return run_variants(&ctx, args);
    }
    let config = if args.quick {
        sweep::SweepConfig::quick(args.budget)
    } else {
        sweep::SweepConfig::full(args.budget)
    };
    let bar = indicatif::ProgressBar::new(config.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {elapsed} {msg}")
            .map_err(|e| e.to_string())?,
    );
    let rows = sweep::run(&ctx, &config, |msg| {
        bar.set_message(msg.to_string());
        bar.inc(1);
    })
    .map_err(|e| e.to_string())?;
    bar.finish_and_clear();
    println!("{}", sweep::markdown(&rows));
    let csv = args.out.join("accuracy.csv");
    std::fs::write(&csv, sweep::csv(&rows)).map_err(|e| format!("{}: {e}", csv.display()))?;
    let svg = args.out.join("accuracy.svg");
    sweep::plot(&rows, &svg).map_err(|e| format!("{}: {e}", svg.display()))?;
    println!("wrote {} and {}\n", csv.display(), svg.display());
    println!(
        "{}",
        sweep::picks_text(&sweep::auto_picks(&rows, args.budget), args.budget)
    );
    std::io::stdout().flush().map_err(|e| e.to_string())
}

fn run_variants(ctx: &GpuContext, args: &BenchArgs) -> Result<(), String> {
    let (sizes, frames, rounds): (&[(u32, u32)], usize, usize) = if args.quick {
        (&[(640, 360)], 5, 2)
    } else {
        (&[(1280, 720), (1920, 1080)], 15, 3)
    };
    let creation = variants::creation_times(ctx).map_err(|e| e.to_string())?;
    let hitches = variants::hitches(ctx, sizes[0], None).map_err(|e| e.to_string())?;
    // The viewer's way: neighbours built ahead, changes 300 ms apart (a hand
    // on the panel is slower than that).
    let ahead = variants::hitches(ctx, sizes[0], Some(std::time::Duration::from_millis(300)))
        .map_err(|e| e.to_string())?;
    let rows = variants::compare(ctx, sizes, frames, rounds, |m| eprintln!("  {m}"))
        .map_err(|e| e.to_string())?;
    let report = variants::report(&rows, &creation, &hitches, &ahead);
    println!("{report}");
    let path = args.out.join("variants.md");
    std::fs::write(&path, &report).map_err(|e| format!("{}: {e}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(())
}

/// CPU time of loading a glTF file: the median and spread of 21 loads after
/// one warm-up (which also brings the file into the page cache).
fn time_load(path: &std::path::Path) -> Result<(), String> {
    use crate::scene::{Scene, gltf_import};
    let once = || -> Result<(f64, usize), String> {
        let started = std::time::Instant::now();
        let imported = gltf_import::load_file(path, None).map_err(|e| e.to_string())?;
        let triangles = imported.mesh.triangle_count();
        let scene = Scene::from_import(imported);
        let ms = started.elapsed().as_secs_f64() * 1e3;
        drop(scene);
        Ok((ms, triangles))
    };
    once()?;
    let mut times = Vec::new();
    let mut triangles = 0;
    for _ in 0..21 {
        let (ms, t) = once()?;
        times.push(ms);
        triangles = t;
    }
    times.sort_by(f64::total_cmp);
    println!(
        "load {}: {triangles} triangles, median {:.2} ms (min {:.2}, max {:.2}) over 21 loads, {} build",
        path.display(),
        times[10],
        times[0],
        times[20],
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        }
    );
    Ok(())
}
