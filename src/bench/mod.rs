//! Accuracy against time: `phong-lab bench`.
//!
//! Every configuration goes through the same `Renderer` as the viewer. GPU
//! time comes from timestamp queries; error comes from comparing the 8-bit
//! image with the f64 reference of the analytic surface.

pub mod converge;
pub mod csv;
pub mod grade;
pub mod picks;
pub mod plot;
pub mod probe;
pub mod sweep;
pub mod timing;
pub mod variants;
pub mod work;

use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::import;
use crate::render::{GpuContext, RenderError};
use crate::scene::{Scene, SceneError};

/// What `phong-lab bench` runs.
#[derive(Clone, Debug)]
pub struct BenchOptions {
    /// Folder for the CSV and the plot (created if missing).
    pub out: PathBuf,
    /// The short sweep.
    pub quick: bool,
    /// Error budget for the "auto" pick, in 8-bit levels.
    pub budget: f64,
    /// Compare specialized pipelines with the uber-shader instead of sweeping.
    pub variants: bool,
    /// Time loading this glTF file instead of sweeping.
    pub load: Option<PathBuf>,
    /// Sweep this scene (with its material, lights and camera) instead of
    /// the sphere and the torus.
    pub scene: Option<Scene>,
    /// Sweep this one shininess instead of the sweep's list.
    pub shininess: Option<f32>,
    /// Sweep this one specular model instead of the sweep's list.
    pub specular: Option<crate::model::Lobe>,
    /// Sweep these conventions (each named set) instead of the scene's own.
    pub conventions: Vec<crate::model::conventions::ConventionSet>,
    /// Run a sweep past [`work::MAX_SECONDS`] of nominal work.
    pub no_limit: bool,
}

/// What can stop a bench run.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// The GPU side failed.
    #[error(transparent)]
    Render(#[from] RenderError),
    /// A scene the sweep asked for is outside the limits.
    #[error("a swept scene: {0}")]
    Scene(#[from] SceneError),
    /// The analytic reference can't be made for a swept scene.
    #[error("the reference: {0}")]
    Reference(#[from] crate::reference::analytic::Unavailable),
    /// The file given to `--load`.
    #[error(transparent)]
    Load(#[from] import::LoadError),
    /// Writing an output file (or the folder, or stdout).
    #[error("{}: {source}", path.display())]
    Io {
        /// Where.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Drawing the SVG plot.
    #[error("the plot {}: {reason}", path.display())]
    Plot {
        /// Where.
        path: PathBuf,
        /// The plotting library's message.
        reason: String,
    },
    /// A sweep counted past its time limit before it starts.
    #[error("the sweep would take {0}; refused before it starts (--no-limit runs it anyway)")]
    TooMuchWork(work::Work),
    /// A swept frame past the adapter's frame limit, counted before the sweep starts.
    #[error(
        "one of the sweep's frames would cost the rasterizer {cost:.3e} pixels, more than the \
         {limit:.3e} a frame may cost on this adapter; refused before it starts"
    )]
    FrameTooCostly {
        /// The costliest frame.
        cost: f64,
        /// The adapter's frame limit.
        limit: f64,
    },
    /// A mesh reference past its ray-test limit.
    #[error("the reference: {0}")]
    RayCast(#[from] crate::reference::raycast::TooManyRayTests),
    /// The progress bar's template (a programming error, reported, not panicked on).
    #[error("the progress bar: {0}")]
    Progress(#[from] indicatif::style::TemplateError),
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> BenchError + '_ {
    move |source| BenchError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// `phong-lab bench`: runs the sweep (or the variant comparison) and writes
/// the table to stdout, the CSV and plot to `--out`, the "auto" pick last.
/// For cold pipeline-creation times the caller (`main.rs`) switches the
/// drivers' on-disk shader caches off before any device exists.
pub fn run_cli(args: &BenchOptions) -> Result<(), BenchError> {
    if let Some(path) = &args.load {
        return time_load(path);
    }
    let ctx = GpuContext::headless()?;
    std::fs::create_dir_all(&args.out).map_err(io(&args.out))?;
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
    let config = sweep_config(args)?;
    let work = work::estimate(&config, info.device_type)?;
    println!("work: {work}\n");
    work::check(work, info.device_type, config.no_limit)?;
    let bar = indicatif::ProgressBar::new(config.len() as u64);
    bar.set_style(indicatif::ProgressStyle::with_template(
        "{bar:40} {pos}/{len} {elapsed} {msg}",
    )?);
    let rows = sweep::run(&ctx, &config, |msg, rows| {
        bar.set_message(msg.to_string());
        bar.inc(rows as u64);
    })?;
    bar.finish_and_clear();
    println!("{}", sweep::markdown(&rows));
    let csv = args.out.join("accuracy.csv");
    std::fs::write(&csv, csv::write(&rows)).map_err(io(&csv))?;
    let svg = args.out.join("accuracy.svg");
    plot::plot(&rows, &svg)?;
    println!("wrote {} and {}\n", csv.display(), svg.display());
    println!(
        "{}",
        picks::picks_text(&picks::auto_picks(&rows, args.budget), args.budget)
    );
    println!("{}", sweep::verdict(&rows));
    std::io::stdout().flush().map_err(io(Path::new("stdout")))
}

/// The sweep `args` ask for: full or quick, of the sphere and torus or of one scene.
fn sweep_config(args: &BenchOptions) -> Result<sweep::SweepConfig, BenchError> {
    let mut config = if args.quick {
        sweep::SweepConfig::quick(args.budget)?
    } else {
        sweep::SweepConfig::full(args.budget)?
    };
    if let Some(scene) = &args.scene {
        config = config.of_scene(scene.clone());
    }
    if let Some(n) = args.shininess {
        config.shininess = vec![n];
    }
    if !args.conventions.is_empty() {
        config.conventions = args.conventions.iter().map(|&c| Some(c)).collect();
    }
    if let Some(m) = args.specular {
        config.specular = vec![m];
    }
    config.no_limit = args.no_limit;
    Ok(config)
}

fn run_variants(ctx: &GpuContext, args: &BenchOptions) -> Result<(), BenchError> {
    let (sizes, frames, rounds): (&[(u32, u32)], usize, usize) = if args.quick {
        (&[(640, 360)], 5, 2)
    } else {
        (&[(1280, 720), (1920, 1080)], 15, 3)
    };
    let creation = variants::creation_times(ctx)?;
    let hitches = variants::hitches(ctx, sizes[0], None)?;
    // The viewer's way: neighbours built ahead, changes 300 ms apart (a hand
    // on the panel is slower than that).
    let pause = std::time::Duration::from_millis(300);
    let ahead = variants::hitches(ctx, sizes[0], Some(pause))?;
    let rows = variants::compare(ctx, sizes, frames, rounds, |m| eprintln!("  {m}"))?;
    let report = variants::report(&rows, &creation, &hitches, &ahead);
    println!("{report}");
    let path = args.out.join("variants.md");
    std::fs::write(&path, &report).map_err(io(&path))?;
    println!("wrote {}", path.display());
    Ok(())
}

/// The most wall time `bench --load` spends on its timed loads: 30 s, after
/// which it reports the loads it made (at least [`MIN_LOADS`]).
const LOAD_DEADLINE: std::time::Duration = std::time::Duration::from_secs(30);
/// The timed loads `bench --load` makes when each is quick.
const MAX_LOADS: usize = 21;
/// The timed loads `bench --load` makes however slow each is: the whole run
/// is then at most the deadline plus one load (each bounded by the load budget).
const MIN_LOADS: usize = 1;

/// Runs `load` ([`MIN_LOADS`] to [`MAX_LOADS`] times) until `deadline`
/// has passed since `started`; the milliseconds each took.
fn timed_loads(
    started: std::time::Instant,
    deadline: std::time::Duration,
    mut load: impl FnMut() -> Result<f64, BenchError>,
) -> Result<Vec<f64>, BenchError> {
    let mut times = Vec::new();
    while times.len() < MAX_LOADS && (times.len() < MIN_LOADS || started.elapsed() < deadline) {
        times.push(load()?);
    }
    Ok(times)
}

/// CPU time of loading a glTF file: the median and spread of up to 21 loads
/// after one warm-up (which also brings the file into the page cache),
/// fewer where the warm-up and they would run past [`LOAD_DEADLINE`].
fn time_load(path: &Path) -> Result<(), BenchError> {
    use crate::scene::Scene;
    let once = || -> Result<(f64, usize), BenchError> {
        let started = std::time::Instant::now();
        let imported = import::load_file(path, None)?;
        let triangles = imported.mesh.triangle_count();
        let scene = Scene::from_import(imported);
        let ms = started.elapsed().as_secs_f64() * 1e3;
        drop(scene);
        Ok((ms, triangles))
    };
    let started = std::time::Instant::now();
    once()?;
    let mut triangles = 0;
    let mut times = timed_loads(started, LOAD_DEADLINE, || {
        let (ms, t) = once()?;
        triangles = t;
        Ok(ms)
    })?;
    times.sort_by(f64::total_cmp);
    println!(
        "load {}: {triangles} triangles, median {:.2} ms (min {:.2}, max {:.2}) over {} loads{}, {} build",
        path.display(),
        times[times.len() / 2],
        times[0],
        times[times.len() - 1],
        times.len(),
        if times.len() < MAX_LOADS {
            format!(" (stopped at the {} s limit)", LOAD_DEADLINE.as_secs())
        } else {
            String::new()
        },
        if cfg!(debug_assertions) {
            "debug"
        } else {
            "release"
        }
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::{Duration, Instant};

    #[test]
    fn bench_load_stops_at_its_deadline_and_makes_one_load_at_least() {
        // Loads of 20 ms against a 50 ms deadline: 3 of them (the third
        // starts at 40 ms), never the 21.
        let slow = || {
            std::thread::sleep(Duration::from_millis(20));
            Ok(20.0)
        };
        let n = timed_loads(Instant::now(), Duration::from_millis(50), slow)
            .unwrap()
            .len();
        assert!((2..=4).contains(&n), "{n}");
        // A deadline already past: the one load every report needs.
        let past = timed_loads(Instant::now(), Duration::ZERO, || Ok(1.0)).unwrap();
        assert_eq!(past.len(), MIN_LOADS);
        // Quick loads: all 21.
        assert_eq!(
            timed_loads(Instant::now(), LOAD_DEADLINE, || Ok(0.0))
                .unwrap()
                .len(),
            MAX_LOADS
        );
    }
}
