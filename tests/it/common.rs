//! Shared test helpers: one device and one renderer per test binary,
//! offscreen rendering, snapshots.
#![allow(dead_code)]

use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

use phong_lab::metric::{self, CoverageImage};
use phong_lab::render::renderer::PassOptions;
use phong_lab::render::{GpuContext, OffscreenTarget, Renderer};
use phong_lab::scene::Scene;

static GPU: OnceLock<GpuContext> = OnceLock::new();
static RENDERER: OnceLock<Mutex<Renderer>> = OnceLock::new();

/// Runs the phong-lab binary with `args` to its end (logging off).
pub fn phong_lab(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_phong-lab"))
        .args(args)
        .env("RUST_LOG", "off")
        .output()
        .expect("run phong-lab")
}

/// A fresh, empty folder for one test: `area` (its module) and `name`
/// keep tests apart, the process id keeps runs apart.
pub fn scratch(area: &str, name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("phong-lab-{area}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Clicks Share's "Save to path" (the section open, the path in its field)
/// and returns the picture once written, within 4 s.
pub fn save_to_path(
    h: &mut egui_kittest::Harness<'_, phong_lab::app::PhongApp>,
    path: &std::path::Path,
) -> image::RgbaImage {
    use egui_kittest::kittest::Queryable as _;
    h.get_by_label("Save to path").click();
    for _ in 0..200 {
        h.run_steps(1);
        if path.exists() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}; {:?}", path.display(), h.state().link_note()))
        .to_rgba8()
}

/// A primary click at `pos` (points), as a real one arrives: move, press, release.
pub fn click(h: &egui_kittest::Harness<'_, phong_lab::app::PhongApp>, pos: egui::Pos2) {
    let button = |pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::default(),
    };
    h.event(egui::Event::PointerMoved(pos));
    h.event(button(true));
    h.event(button(false));
}

/// The viewer started on `scene`, as `phong-lab view` starts it.
pub fn viewer_on(scene: Scene) -> egui_kittest::Harness<'static, phong_lab::app::PhongApp> {
    let mut setup = egui_kittest::wgpu::default_wgpu_setup();
    phong_lab::app::configure_wgpu(&mut setup);
    egui_kittest::Harness::builder()
        .with_size(egui::vec2(1000.0, 900.0))
        .wgpu_setup(setup)
        .build_eframe(move |cc| phong_lab::app::PhongApp::new(cc, scene).expect("the app starts"))
}

/// A `.glb` of one non-indexed primitive whose positions are `bin` (f32
/// triples) within `min`..`max`.
pub fn positions_glb(bin: &[u8], min: [f32; 3], max: [f32; 3]) -> Vec<u8> {
    let json = serde_json::json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": [{"buffer": 0, "byteLength": bin.len()}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": bin.len() / 12,
            "type": "VEC3", "min": min, "max": max}],
    });
    glb(&serde_json::to_vec(&json).unwrap(), bin)
}

/// The test binary's one adapter and device. Tests render on whatever
/// `WGPU_BACKEND` selects; CI has only lavapipe. (`scripts/test.sh` gives
/// Mesa a private `XDG_RUNTIME_DIR`; the tests don't touch the environment.)
pub fn gpu() -> &'static GpuContext {
    GPU.get_or_init(|| {
        GpuContext::headless().expect("a GPU adapter (install mesa-vulkan-drivers for lavapipe)")
    })
}

/// Renders `scene` into a new `format` target through the shared renderer
/// (its pipeline cache is shared by every test in the binary), with
/// `raw_intensities` choosing the unclamped variant.
pub fn render(
    ctx: &GpuContext,
    scene: &Scene,
    (width, height): (u32, u32),
    format: wgpu::TextureFormat,
    raw_intensities: bool,
) -> OffscreenTarget {
    let target = OffscreenTarget::new(&ctx.device, width, height, format).unwrap();
    let options = PassOptions {
        raw_intensities,
        ..Default::default()
    };
    let draw = |r: &mut Renderer| {
        r.render_with(&ctx.device, &ctx.queue, scene, &(&target).into(), options)
            .unwrap()
    };
    if std::ptr::eq(ctx, gpu()) {
        let shared = RENDERER.get_or_init(|| Mutex::new(Renderer::new(&gpu().device)));
        // A test that panicked while holding the lock leaves a usable cache.
        draw(&mut shared.lock().unwrap_or_else(|e| e.into_inner()));
    } else {
        draw(&mut Renderer::new(&ctx.device));
    }
    target
}

/// Renders `scene` into an RGBA8 target: the display image.
pub fn render_rgba8(ctx: &GpuContext, scene: &Scene, width: u32, height: u32) -> image::RgbaImage {
    let t = render(
        ctx,
        scene,
        (width, height),
        wgpu::TextureFormat::Rgba8Unorm,
        false,
    );
    t.read_rgba8(&ctx.device, &ctx.queue).unwrap()
}

/// Renders `scene` into an `Rgba32Float` target: the shader's output before
/// quantization (clamped, or raw and unclamped with `raw`).
pub fn render_f32(
    ctx: &GpuContext,
    scene: &Scene,
    width: u32,
    height: u32,
    raw: bool,
) -> Vec<[f32; 4]> {
    let t = render(
        ctx,
        scene,
        (width, height),
        wgpu::TextureFormat::Rgba32Float,
        raw,
    );
    t.read_rgba32f(&ctx.device, &ctx.queue).unwrap()
}

/// Renders `scene`'s raw intensities, unclamped (the UNCLAMPED variant): what
/// the hard cases and the NaN checks read.
pub fn render_raw_f32(ctx: &GpuContext, scene: &Scene, width: u32, height: u32) -> Vec<[f32; 4]> {
    render_f32(ctx, scene, width, height, true)
}

/// The f64 reference image of `scene` under its own scheme: its triangles
/// ray-cast per pixel centre, shaded with renormalized normals, as display
/// values.
pub fn reference(scene: &Scene, width: u32, height: u32) -> CoverageImage {
    phong_lab::reference::raycast::cast(scene, width, height)
        .unwrap()
        .shade(
            scene.shading,
            &scene.reference_material(),
            &scene.reference_lighting(),
            phong_lab::model::NormalHandling::Renormalize,
        )
}

/// Renders and converts to a coverage image.
pub fn render_coverage(ctx: &GpuContext, scene: &Scene, width: u32, height: u32) -> CoverageImage {
    metric::from_rgba32f(&render_f32(ctx, scene, width, height, false))
}

fn snapshot_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/snapshots")
}

/// Compares `image` with `tests/snapshots/{name}.png`.
///
/// A missing reference fails unless `UPDATE_SNAPSHOTS=1`, which (re)writes it.
/// On failure, `{name}.new.png` and `{name}.diff.png` (gitignored) are written
/// beside the reference.
///
/// Tolerance: a pixel "differs" when a channel is off by more than 3 levels.
/// The f32 model on different GPUs and drivers agrees to about 1 level (UNORM
/// rounding plus exp2/log2 error, measured at ≤ 1 level between lavapipe and
/// the f64 reference in `tests/reference.rs`), so 3 is a margin of 2. Pixels
/// on the silhouette can flip whole when rasterizers break edge ties
/// differently: the seed torus's outlines are about 0.5% of a 640×480 image,
/// so at most 1% of pixels may differ.
pub fn assert_snapshot(name: &str, image: &image::RgbaImage) {
    let path = snapshot_dir().join(format!("{name}.png"));
    let update = std::env::var("UPDATE_SNAPSHOTS").is_ok_and(|v| v == "1");
    let rgb = image::DynamicImage::ImageRgba8(image.clone()).to_rgb8();
    if update {
        rgb.save(&path).unwrap();
        eprintln!("updated {}", path.display());
        return;
    }
    let Ok(reference) = image::open(&path) else {
        let new = snapshot_dir().join(format!("{name}.new.png"));
        rgb.save(&new).unwrap();
        panic!(
            "missing snapshot {}; wrote {}. Look at it, then run: UPDATE_SNAPSHOTS=1 cargo test",
            path.display(),
            new.display()
        );
    };
    let reference = reference.to_rgb8();
    assert_eq!(
        reference.dimensions(),
        rgb.dimensions(),
        "{name}: size differs from the reference"
    );
    let mut diff = image::RgbImage::new(rgb.width(), rgb.height());
    let mut differing = 0usize;
    let mut changed = 0usize;
    let mut worst = 0u8;
    // Covered: drawn in the new image (alpha), or not background in the reference.
    let covered = image
        .pixels()
        .zip(reference.pixels())
        .filter(|(a, b)| a[3] > 127 || b.0 != [0, 0, 0])
        .count();
    for ((a, b), d) in rgb.pixels().zip(reference.pixels()).zip(diff.pixels_mut()) {
        let e = (0..3).map(|i| a[i].abs_diff(b[i])).max().unwrap();
        worst = worst.max(e);
        changed += usize::from(e > 0);
        if e > 3 {
            differing += 1;
            *d = image::Rgb([255, 0, 255]);
        } else {
            *d = image::Rgb([e * 60, e * 60, e * 60]);
        }
    }
    assert!(
        covered > 0,
        "{name}: nothing covered in the image or the reference"
    );
    // What moved at all, for the log (`--nocapture`): the rule below allows 1%.
    eprintln!(
        "{name}: {changed} of {covered} covered pixels differ at all, {differing} by more than 3 levels (worst {worst})"
    );
    if differing * 100 > covered {
        rgb.save(snapshot_dir().join(format!("{name}.new.png")))
            .unwrap();
        diff.save(snapshot_dir().join(format!("{name}.diff.png")))
            .unwrap();
        panic!(
            "{name}: {differing} of {covered} covered pixels differ by more than 3 levels (worst {worst}); \
             wrote {name}.new.png and {name}.diff.png in tests/snapshots. If the change is intended, \
             run: UPDATE_SNAPSHOTS=1 cargo test"
        );
    }
}

/// A GLB of `json` and `bin`, each chunk padded to 4 bytes (JSON with
/// spaces, BIN with zeros) as the container requires.
pub fn glb(json: &[u8], bin: &[u8]) -> Vec<u8> {
    let pad = |v: &mut Vec<u8>, with: u8| {
        while !v.len().is_multiple_of(4) {
            v.push(with);
        }
    };
    let (mut j, mut b) = (json.to_vec(), bin.to_vec());
    pad(&mut j, b' ');
    pad(&mut b, 0);
    let total = 12 + 8 + j.len() + 8 + b.len();
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(j.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&j);
    out.extend_from_slice(&(b.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&b);
    out
}

/// A GLB's JSON and BIN chunks (a well-formed GLB's: this is for tests).
pub fn glb_chunks(bytes: &[u8]) -> (&[u8], &[u8]) {
    let u32_at = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap()) as usize;
    let json_len = u32_at(12);
    let json = &bytes[20..20 + json_len];
    let bin_at = 20 + json_len;
    (json, &bytes[bin_at + 8..bin_at + 8 + u32_at(bin_at)])
}

/// The environment variable that turns [`rss_probe`] on: the JSON list of
/// `phong-lab`'s arguments, and optionally an address-space limit.
#[cfg(target_os = "linux")]
const PROBE_ARGS: &str = "PHONG_LAB_RSS_PROBE_ARGS";
#[cfg(target_os = "linux")]
const PROBE_LIMIT: &str = "PHONG_LAB_RSS_PROBE_LIMIT";
#[cfg(target_os = "linux")]
const PROBE_MARK: &str = "rss-probe:";

/// Runs `phong-lab args` to its end (under `RLIMIT_AS` of `address_limit`
/// bytes if given) and returns its exit code (-1 if a signal ended it), its
/// stderr and its peak resident memory in bytes.
///
/// A child's `ru_maxrss` starts at its parent's high-water mark (Linux
/// carries it over `fork` and `exec`), and this test binary's mark is
/// whatever its other tests once held: a child spawned here once measured
/// exactly this process's 231 MB. So the child is spawned from a fresh copy
/// of this binary running only [`rss_probe`], whose own mark is a few MB,
/// below any render's.
#[cfg(target_os = "linux")]
pub fn run_with_peak(args: &[&std::ffi::OsStr], address_limit: Option<u64>) -> (i32, String, u64) {
    let list: Vec<String> = args
        .iter()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let mut c = std::process::Command::new(std::env::current_exe().unwrap());
    c.args([
        "--exact",
        "common::rss_probe",
        "--nocapture",
        "--test-threads",
        "1",
    ])
    .env(PROBE_ARGS, serde_json::to_string(&list).unwrap());
    if let Some(limit) = address_limit {
        c.env(PROBE_LIMIT, limit.to_string());
    }
    let out = c.output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    let line = stdout
        .lines()
        .find_map(|l| l.split_once(PROBE_MARK).map(|(_, rest)| rest))
        .unwrap_or_else(|| panic!("no probe result: {stdout}"));
    let mut fields = line.split_whitespace().map(|f| f.parse::<i64>().unwrap());
    let (code, peak) = (fields.next().unwrap(), fields.next().unwrap());
    (
        code as i32,
        String::from_utf8_lossy(&out.stderr).into_owned(),
        peak as u64,
    )
}

/// Not a test: [`run_with_peak`]'s measuring process, idle unless its
/// environment variable is set. It runs `phong-lab`, waits for it with
/// `wait4` (which std does not expose) to read its `ru_maxrss`, forwards its
/// stderr and prints "rss-probe: CODE PEAK_BYTES".
#[cfg(target_os = "linux")]
#[test]
#[allow(clippy::zombie_processes)]
fn rss_probe() {
    use std::io::{Read as _, Write as _};
    let Ok(args) = std::env::var(PROBE_ARGS) else {
        return;
    };
    let args: Vec<String> = serde_json::from_str(&args).unwrap();
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_phong-lab"));
    c.args(&args)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped());
    if let Ok(limit) = std::env::var(PROBE_LIMIT) {
        let limit: u64 = limit.parse().unwrap();
        // SAFETY: setrlimit is async-signal-safe; it runs in the child before exec.
        unsafe {
            use std::os::unix::process::CommandExt as _;
            c.pre_exec(move || {
                let r = libc::rlimit {
                    rlim_cur: limit,
                    rlim_max: limit,
                };
                if libc::setrlimit(libc::RLIMIT_AS, &r) == 0 {
                    Ok(())
                } else {
                    Err(std::io::Error::last_os_error())
                }
            });
        }
    }
    let mut child = c.spawn().unwrap();
    let mut err = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut err)
        .unwrap();
    let (mut status, mut usage) = (0, unsafe { std::mem::zeroed::<libc::rusage>() });
    loop {
        // SAFETY: the child's own pid, not yet waited for; both out-pointers are valid.
        let pid = unsafe { libc::wait4(child.id() as i32, &mut status, 0, &mut usage) };
        if pid == child.id() as i32 {
            break;
        }
        let e = std::io::Error::last_os_error();
        assert_eq!(e.kind(), std::io::ErrorKind::Interrupted, "wait4: {e}");
    }
    let code = if libc::WIFEXITED(status) {
        libc::WEXITSTATUS(status)
    } else {
        -1
    };
    eprint!("{err}");
    // The kernel reports KiB.
    println!("{PROBE_MARK} {code} {}", usage.ru_maxrss as u64 * 1024);
    std::io::stdout().flush().unwrap();
}
