//! `phong-lab bench --quick` end to end: a well-formed CSV, a plot, the
//! "auto" pick printed last; the floor draws what its scheme draws; passes
//! in one submission keep their own uniforms. Checks, not timings.

use crate::common;

use std::process::Command;

use phong_lab::bench::sweep::SweepConfig;
use phong_lab::bench::timing;
use phong_lab::model::Lobe;
use phong_lab::render::renderer::{PassOptions, RenderTarget, UNIFORM_SLOTS, slot_offset};
use phong_lab::render::target::DISPLAY_FORMAT;
use phong_lab::render::{OffscreenTarget, RenderError, Renderer};
use phong_lab::scene::{ModelChoice, Scene, Shading};

/// Runs `phong-lab bench --quick ARGS --out DIR` into a fresh folder named
/// after `name`; returns the folder, the CSV and stdout. Fails on an error exit.
fn quick_bench(name: &str, args: &[&str]) -> (std::path::PathBuf, String, String) {
    let dir = std::env::temp_dir().join(format!("phong-lab-{name}-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_phong-lab"))
        .args(["bench", "--quick"])
        .args(args)
        .args(["--out", dir.to_str().unwrap()])
        .env("RUST_LOG", "off")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{}\n{stdout}",
        String::from_utf8_lossy(&o.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("accuracy.csv")).unwrap();
    (dir, csv, stdout)
}

#[test]
fn quick_bench_writes_a_well_formed_csv_and_plot() {
    let (dir, csv, stdout) = quick_bench("bench", &[]);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for col in [
        "scheme",
        "segments",
        "shininess",
        "width",
        "height",
        "gpu_ms_median",
        "round_spread",
        "unstable",
        "floor_ms",
        "ratio_to_floor",
        "ratio_spread",
        "ratio_unstable",
        "below_floor",
        "reference",
        "shading_mean_levels",
        "shading_p99_levels",
        "shading_max_levels",
        "geometric_pixels",
        "highlight_captured",
    ] {
        assert!(header.contains(&col), "missing column {col}");
    }
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // The quick sweep: 2 models × 3 tessellations × 1 size × 3 schemes × (2 n + floor).
    assert_eq!(rows.len(), 2 * 3 * 3 * 3);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for r in &rows {
        assert_eq!(r.len(), header.len(), "{r:?}");
        let ms: f64 = r[col("gpu_ms_median")].parse().unwrap();
        assert!(ms.is_finite() && ms > 0.0, "{r:?}");
        assert_eq!(r[col("reference")], "analytic-surface", "{r:?}");
        let ratio: f64 = r[col("ratio_to_floor")].parse().unwrap();
        assert!(ratio.is_finite() && ratio > 0.0, "{r:?}");
        if r[col("scheme")].starts_with("floor-") {
            assert_eq!(ratio, 1.0, "a floor is its own floor: {r:?}");
        } else {
            let p99: f64 = r[col("shading_p99_levels")].parse().unwrap();
            assert!((0.0..=255.0).contains(&p99), "{r:?}");
        }
    }
    // Finer meshes are more accurate: Phong's error falls from 8 to 128 segments.
    let p99 = |segs: &str| -> f64 {
        rows.iter()
            .find(|r| {
                r[col("scheme")] == "phong"
                    && r[col("model")] == "sphere"
                    && r[col("segments")] == segs
            })
            .map(|r| r[col("shading_p99_levels")].parse().unwrap())
            .unwrap()
    };
    assert!(
        p99("128") < p99("8") / 10.0,
        "{} vs {}",
        p99("128"),
        p99("8")
    );
    let svg = std::fs::read_to_string(dir.join("accuracy.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("frontier"));
    let last = stdout
        .trim_end()
        .lines()
        .rev()
        .take(5)
        .collect::<Vec<_>>()
        .join("\n");
    assert!(
        stdout.contains("Auto pick") && last.contains("segments"),
        "{last}"
    );
}

/// `bench --quick --scene FILE` on a shipped model: one geometry, every
/// scheme's floor and rows, measured against the mesh's own f64 reference.
#[test]
fn quick_bench_of_a_file_measures_against_the_mesh_reference() {
    let model = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/spot.glb");
    let (_, csv, stdout) = quick_bench("bench-file", &["--scene", model, "--n", "32"]);
    let rows = phong_lab::bench::csv::parse(&csv).unwrap();
    // One mesh × 1 size × 3 schemes × (the one n given + floor).
    assert_eq!(rows.len(), 3 * 2, "{csv}");
    for r in &rows {
        assert_eq!(r.model, ModelChoice::Imported);
        assert_eq!(r.reference, phong_lab::bench::sweep::Reference::Mesh);
        if let Some(e) = r.error {
            assert_eq!(r.shininess, 32.0);
            // Phong against the mesh's own Phong reference is quantization
            // and f32 alone: the seed's bound (tests/reference.rs) holds.
            if r.scheme.shading() == Shading::Phong {
                assert!(e.shading.p99 <= 1.0, "{r:?}");
            }
        }
    }
    assert!(stdout.contains("rows unstable"), "{stdout}");
    // --specular blinn: the rows are Blinn-Phong's, each against the f64
    // reference of the same model (Phong's image against Phong's N·H
    // reference would be off by tens of levels at the highlight).
    let (_, csv, _) = quick_bench(
        "bench-blinn",
        &["--scene", model, "--n", "32", "--specular", "blinn"],
    );
    let rows = phong_lab::bench::csv::parse(&csv).unwrap();
    assert_eq!(rows.len(), 3 * 2, "{csv}");
    for r in rows.iter().filter(|r| r.error.is_some()) {
        assert_eq!(r.specular, Lobe::Blinn, "{r:?}");
        if r.scheme.shading() == Shading::Phong {
            assert!(r.error.unwrap().shading.p99 <= 1.0, "{r:?}");
        }
    }
}

/// The full sweep has every lobe as one more dimension; the quick sweep
/// CI runs does not (it stays as short as it was).
#[test]
fn the_full_sweep_crosses_every_lobe_and_the_quick_one_does_not() {
    let full = SweepConfig::full(2.0).unwrap();
    let quick = SweepConfig::quick(2.0).unwrap();
    assert_eq!(full.specular, Lobe::ALL.to_vec());
    assert_eq!(quick.specular, vec![Lobe::Phong]);
    // Per geometry and size: 3 floors + 3 schemes × each lobe × 4 n.
    assert_eq!(full.len(), 2 * 7 * 2 * (3 + 3 * Lobe::ALL.len() * 4));
    assert_eq!(quick.len(), 2 * 3 * 3 * 3);
}

/// The floor draws what its scheme draws: the same vertex and fragment
/// invocations (pipeline-statistics queries); and Flat draws the indexed
/// buffers Gouraud and Phong draw (no flattened copy), so its floor is
/// theirs, invocation for invocation.
#[test]
fn each_floor_runs_as_many_invocations_as_its_scheme() {
    let ctx = common::gpu();
    let mut renderer = Renderer::new(&ctx.device);
    let target = OffscreenTarget::new(&ctx.device, 320, 240, DISPLAY_FORMAT).unwrap();
    let mut scene = Scene::with_model(ModelChoice::Torus { segments: 24 }).unwrap();
    let mut floors = Vec::new();
    for &shading in Shading::ALL {
        scene.shading = shading;
        let mut count = |floor| {
            timing::invocations(ctx, &mut renderer, &scene, &target, floor)
                .unwrap()
                .expect("lavapipe has pipeline-statistics queries")
        };
        let (drawn, floor) = (count(false), count(true));
        assert_eq!(drawn, floor, "{shading:?}");
        assert!(
            drawn.fragment > 1000,
            "the torus covers the target: {drawn:?}"
        );
        floors.push(floor);
    }
    assert!(
        floors.iter().all(|f| *f == floors[0]),
        "the three schemes' floors differ: {floors:?}"
    );
}

/// Two passes with different scenes in one submission, each in its own
/// uniform slot, draw what each draws alone: a shared slot would give both
/// the later write.
#[test]
fn passes_in_one_submission_keep_their_own_uniforms() {
    let ctx = common::gpu();
    let mut renderer = Renderer::new(&ctx.device);
    let mut a = Scene::seed();
    let mut b = Scene::seed();
    a.material.kd = glam::Vec3::new(0.9, 0.1, 0.1);
    b.material.kd = glam::Vec3::new(0.1, 0.9, 0.1);
    b.shading = Shading::Gouraud;
    let targets =
        [0, 1].map(|_| OffscreenTarget::new(&ctx.device, 160, 120, DISPLAY_FORMAT).unwrap());
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    for (slot, (scene, target)) in [&a, &b].into_iter().zip(&targets).enumerate() {
        let options = PassOptions {
            slot: slot as u32,
            ..Default::default()
        };
        renderer
            .encode(
                &ctx.device,
                &ctx.queue,
                &mut encoder,
                scene,
                &RenderTarget::from(target),
                options,
            )
            .unwrap();
    }
    ctx.queue.submit([encoder.finish()]);
    for (scene, target) in [&a, &b].into_iter().zip(&targets) {
        let together = target.read_rgba8(&ctx.device, &ctx.queue).unwrap();
        let alone = common::render_rgba8(ctx, scene, 160, 120);
        assert!(together == alone, "a pass saw another pass's uniforms");
    }
}

#[test]
fn a_slot_past_the_last_is_an_error_not_a_wild_write() {
    let ctx = common::gpu();
    let mut renderer = Renderer::new(&ctx.device);
    let target = OffscreenTarget::new(&ctx.device, 8, 8, DISPLAY_FORMAT).unwrap();
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    let options = PassOptions {
        slot: UNIFORM_SLOTS,
        ..Default::default()
    };
    let e = renderer
        .encode(
            &ctx.device,
            &ctx.queue,
            &mut encoder,
            &Scene::seed(),
            &RenderTarget::from(&target),
            options,
        )
        .unwrap_err();
    assert!(matches!(e, RenderError::NoSuchSlot { .. }), "{e}");
}

#[test]
fn uniform_slots_sit_on_the_alignment() {
    // A 752-byte block under a 256-byte alignment takes 768 bytes a slot.
    assert_eq!(slot_offset(0, 752, 256), 0);
    assert_eq!(slot_offset(1, 752, 256), 768);
    assert_eq!(slot_offset(3, 768, 256), 3 * 768);
    assert_eq!(slot_offset(2, 1, 64), 128);
}

/// "Measure this scene" (the viewer's worker-thread sweep) holds for the
/// scene it measured and not for another: the camera may move, but another
/// material, light or size asks for a new measurement.
#[test]
fn a_measurement_holds_for_its_own_scene_only() {
    use phong_lab::app::measure::Measurement;
    let ctx = common::gpu();
    let gpu = phong_lab::render::GpuContext {
        adapter: ctx.adapter.clone(),
        device: ctx.device.clone(),
        queue: ctx.queue.clone(),
    };
    let scene = Scene::seed();
    let mut m = Measurement::start(gpu, &scene, (64, 48), 2.0, || {});
    for _ in 0..600 {
        m.poll();
        if !m.running() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert!(!m.running() && m.error.is_none(), "{:?}", m.error);
    // One geometry × 3 schemes × (the scene's shininess + floor).
    assert_eq!(m.rows.len(), 6);
    assert!(m.holds_for(&scene, (64, 48)));
    let mut moved = scene.clone();
    moved.camera.eye.x += 1.0;
    assert!(m.holds_for(&moved, (64, 48)), "the camera may move");
    let mut other = scene.clone();
    other.material.kd = glam::Vec3::new(0.9, 0.1, 0.1);
    assert!(!m.holds_for(&other, (64, 48)), "another material");
    let mut lit = scene.clone();
    lit.lights[0].vector.x += 5.0;
    assert!(!m.holds_for(&lit, (64, 48)), "another light");
    assert!(!m.holds_for(&scene, (65, 48)), "another size");
}

/// `scripts/accuracy_tables.py --agree` keys rows by the CSV's
/// configuration columns (`bench::csv::COLUMNS`, before `FIRST_MEASURE`):
/// two rows that differ only in their lobe stay two rows. (Keyed by a
/// hand-written list, as it was, Phong's and Blinn-Phong's rows collided.)
#[test]
fn the_tables_script_keys_rows_by_every_configuration_column() {
    use phong_lab::bench::csv::COLUMNS;
    let header: Vec<&str> = COLUMNS.iter().map(|c| c.name).collect();
    let line = |lobe: &str| -> String {
        let cell = |name: &str| match name {
            "scheme" => "phong".to_string(),
            "model" => "sphere".into(),
            "specular" => lobe.into(),
            "unstable" | "ratio_unstable" => "false".into(),
            _ => "1".into(),
        };
        header.iter().map(|n| cell(n)).collect::<Vec<_>>().join(",")
    };
    let text = format!(
        "{}\n{}\n{}\n",
        header.join(","),
        line("phong"),
        line("blinn")
    );
    let path = std::env::temp_dir().join(format!("phong-lab-two-lobes-{}.csv", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let out = Command::new("python3")
        .arg(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scripts/accuracy_tables.py"
        ))
        .args(["--agree".as_ref(), path.as_os_str(), path.as_os_str()])
        .output()
        .expect("python3 runs (scripts/test.sh installs it)");
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{said}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(said.starts_with("2 rows stable in both runs"), "{said}");
}

/// "Measure this scene" with your model measures it beside the built-in
/// lobe it is compared with, in the same interleaved rounds, both against
/// the same f64 reference: `blinn.wgsl` is the built-in Blinn-Phong, so
/// the two agree in error (1 level: the bound `grade` holds it to).
#[test]
fn a_measurement_of_your_model_has_the_built_in_beside_it() {
    use phong_lab::app::measure::Measurement;
    let ctx = common::gpu();
    let gpu = phong_lab::render::GpuContext {
        adapter: ctx.adapter.clone(),
        device: ctx.device.clone(),
        queue: ctx.queue.clone(),
    };
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/models/blinn.wgsl");
    let model = phong_lab::scene::user_model::UserModel::read(std::path::Path::new(path)).unwrap();
    let mut scene = Scene::seed();
    scene.material.specular = phong_lab::model::Lobe::Blinn;
    scene.user = Some(model.choice());
    let mut m = Measurement::start(gpu, &scene, (64, 48), 2.0, || {});
    for _ in 0..1200 {
        m.poll();
        if !m.running() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    assert!(!m.running() && m.error.is_none(), "{:?}", m.error);
    // 3 floors, 3 schemes with your model, 3 with the built-in.
    assert_eq!(m.rows.len(), 9);
    for &shading in Shading::ALL {
        let of = |yours: bool| {
            m.rows
                .iter()
                .find(|r| {
                    r.error.is_some()
                        && r.scheme.shading() == shading
                        && r.user_model.is_some() == yours
                })
                .unwrap_or_else(|| panic!("{shading:?} yours={yours}: no row"))
        };
        let (yours, builtin) = (of(true), of(false));
        assert_eq!(yours.user_model.as_deref(), Some("blinn.wgsl"));
        assert!(yours.timing.median_ms > 0.0 && builtin.timing.median_ms > 0.0);
        let (a, b) = (
            yours.error.unwrap().shading.p99,
            builtin.error.unwrap().shading.p99,
        );
        assert!(
            (a - b).abs() <= 1.0,
            "{shading:?}: p99 {a} (yours) vs {b} (built-in)"
        );
    }
    let mut without = scene.clone();
    without.user = None;
    assert!(!m.holds_for(&without, (64, 48)), "without your model");
}

/// The conventions are one more axis of the sweep: each row names its set,
/// each is measured against the f64 model of its own conventions (sRGB
/// within the seed's bound), and the mistakes against the correct model
/// (no renormalization's p99 above the seed's).
#[test]
fn the_conventions_are_an_axis_of_the_sweep() {
    use phong_lab::model::conventions::ConventionSet;
    let mut config = SweepConfig::quick(2.0).unwrap();
    config = config.of_scene(Scene::with_model(ModelChoice::Sphere { segments: 16 }).unwrap());
    config.segments = vec![16];
    config.shininess = vec![16.0];
    config.resolutions = vec![(96, 72)];
    config.conventions = [
        ConventionSet::Seed,
        ConventionSet::Srgb,
        ConventionSet::NoRenormalize,
    ]
    .map(Some)
    .to_vec();
    let rows = phong_lab::bench::work::run(common::gpu(), &config, |_, _| {}).unwrap();
    // 3 floors, then 3 schemes × 3 sets.
    assert_eq!(rows.len(), 3 + 9);
    let p99 = |set: ConventionSet, shading: Shading| {
        let r = rows
            .iter()
            .find(|r| {
                r.error.is_some() && r.conventions == Some(set) && r.scheme.shading() == shading
            })
            .unwrap_or_else(|| panic!("no {set:?} {shading:?} row"));
        r.error.unwrap().shading.p99
    };
    // The 16-segment sphere against the analytic sphere: Phong's tessellation
    // error, the same with sRGB output (its reference encodes too) within the
    // curve's stretch near black, and far more without renormalization.
    let (seed, srgb, wrong) = (
        p99(ConventionSet::Seed, Shading::Phong),
        p99(ConventionSet::Srgb, Shading::Phong),
        p99(ConventionSet::NoRenormalize, Shading::Phong),
    );
    assert!(srgb < 3.0 * seed.max(1.0), "sRGB {srgb} vs seed {seed}");
    assert!(
        wrong > seed + 2.0,
        "no renormalization {wrong} vs seed {seed}"
    );
    let csv = phong_lab::bench::csv::write(&rows);
    assert!(csv.lines().next().unwrap().contains("conventions"));
    assert!(csv.contains(",no-renormalize,"), "{csv}");
}
