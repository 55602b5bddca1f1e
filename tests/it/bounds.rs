//! Issue 24's time and image bounds, each on a file the test builds: an
//! exact frame cost, a frame limit a software rasterizer can meet, a
//! ray-cast and a bench counted before they start, the render's image
//! memory, and cameras that can't go blank.

use std::time::{Duration, Instant};

use glam::{Mat4, Vec3};
use phong_lab::import::{self, Resources};
use phong_lab::reference::raycast;
use phong_lab::render::cost;
use phong_lab::render::{OffscreenTarget, RenderError, Renderer};
use phong_lab::scene::Scene;

use crate::common;

use crate::common::phong_lab;

fn scratch(name: &str) -> std::path::PathBuf {
    common::scratch("bounds", name)
}

/// A `.glb` of one non-indexed primitive of `triangles` (corner triples).
fn triangles_glb(triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut bin = Vec::with_capacity(triangles.len() * 36);
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for p in triangles.iter().flatten() {
        let v = Vec3::from_array(*p);
        (lo, hi) = (lo.min(v), hi.max(v));
        for c in p {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    common::positions_glb(&bin, lo.to_array(), hi.to_array())
}

fn scene_of(glb: &[u8]) -> Scene {
    let imported = import::load_bytes(glb, "bounds.glb", Resources::None, None).unwrap();
    Scene::from_import(imported)
}

/// The "CAM": an eye at z = 1 looking down −Z.
fn cam(scene: &mut Scene) {
    scene.camera.eye = Vec3::new(0.0, 0.0, 1.0);
    scene.camera.target = Vec3::new(0.0, 0.0, -1.0);
    scene.camera.near = 0.01;
    scene.camera.far = 100.0;
}

/// A triangle far larger than the view of [`cam`] at depth `z`, facing it.
fn screen_filling(z: f32) -> [[f32; 3]; 3] {
    [[-100.0, -100.0, z], [100.0, -100.0, z], [0.0, 100.0, z]]
}

/// `n` screen-filling layers, each nearer the eye than the last (so each
/// passes the depth test and is shaded).
fn layers(n: usize) -> Vec<[[f32; 3]; 3]> {
    (0..n)
        .map(|k| screen_filling(-0.5 + 0.4 * k as f32 / n as f32))
        .collect()
}

#[test]
fn the_frame_cost_counts_every_triangle_and_is_the_same_every_time() {
    // The file, scaled: a few screen-filling triangles among many
    // degenerate ones. A sample of 4,096 of them (the old estimate) saw
    // about 20 of the 1,000 and scaled what it saw.
    let degenerate = [[0.0, 0.0, 0.0], [1e-7, 0.0, 0.0], [0.0, 1e-7, 0.0]];
    let mut tris = vec![degenerate; 200_000];
    tris.extend((0..1000).map(|k| screen_filling(-0.5 + k as f32 * 1e-4)));
    let mut scene = scene_of(&triangles_glb(&tris));
    cam(&mut scene);
    let (w, h) = (640, 360);
    let first = cost::frame_cost(&scene, w, h);
    // Each screen-filling triangle covers every pixel centre, once; each
    // degenerate one A + P/2 + 1 with A = 0 and P about 10⁻⁴ px (10⁻⁷ of a
    // world unit a side), so at most 1.001.
    let screens = 1000.0 * f64::from(w * h);
    assert!(
        (screens..=screens + 200_000.0 * 1.001).contains(&first.pixels),
        "{first:?}"
    );
    assert_eq!(first.triangles, 201_000);
    for _ in 0..3 {
        assert_eq!(cost::frame_cost(&scene, w, h), first);
    }
}

#[test]
fn a_frame_past_the_limit_is_refused_every_time_and_one_under_drawn() {
    let ctx = common::gpu();
    let limit = Renderer::new(&ctx.device).frame_limit();
    let (w, h) = (160, 90);
    // Enough screen-filling layers for 1.05 times the limit, and 0.5 times.
    let over = (limit * 1.05 / f64::from(w * h)).ceil() as usize;
    let target = OffscreenTarget::new(&ctx.device, w, h, wgpu::TextureFormat::Rgba8Unorm).unwrap();
    let mut scene = scene_of(&triangles_glb(&layers(over)));
    cam(&mut scene);
    for _ in 0..3 {
        let result =
            Renderer::new(&ctx.device).render(&ctx.device, &ctx.queue, &scene, &(&target).into());
        assert!(
            matches!(result, Err(RenderError::TooMuchWork { .. })),
            "{result:?}"
        );
    }
    let mut under = scene_of(&triangles_glb(&layers(over / 2)));
    cam(&mut under);
    Renderer::new(&ctx.device)
        .render(&ctx.device, &ctx.queue, &under, &(&target).into())
        .unwrap();
}

#[test]
fn a_software_rasterizer_gets_a_frame_limit_it_can_meet() {
    let ctx = common::gpu();
    let limit = Renderer::new(&ctx.device).frame_limit();
    let kind = ctx.adapter.get_info().device_type;
    assert_eq!(limit, cost::frame_limit(kind));
    if kind == wgpu::DeviceType::Cpu {
        // 2,000 screen-filling layers at 1080p cost 4.15·10⁹ pixels: under
        // 2³², so once accepted, and about 140 s on lavapipe.
        assert_eq!(limit, cost::CPU_FRAME_LIMIT);
        let mut scene = scene_of(&triangles_glb(&layers(2000)));
        cam(&mut scene);
        let c = cost::frame_cost(&scene, 1920, 1080).total();
        assert!(c < cost::GPU_FRAME_LIMIT && c > limit, "{c:e}");
    }
}

#[test]
fn triangles_behind_the_eye_cost_the_ray_cast_nothing() {
    // 20,000 triangles behind the eye and one in front: the old ray-cast gave
    // each of the 20,000 the whole screen (2.9·10⁸ tests at 160×90, minutes
    // in a debug build).
    let mut tris = vec![[[-1.0, -1.0, 5.0], [1.0, -1.0, 5.0], [0.0, 1.0, 5.0]]; 20_000];
    tris.push([[-0.2, -0.2, -1.0], [0.2, -0.2, -1.0], [0.0, 0.2, -1.0]]);
    let mut scene = scene_of(&triangles_glb(&tris));
    cam(&mut scene);
    let (w, h) = (160, 90);
    let tests = raycast::ray_tests(&scene, w, h);
    // One per triangle, plus the front one's rectangle (at most the screen).
    assert!(tests <= 20_001 + u64::from(w * h), "{tests}");
    let hits = raycast::cast(&scene, w, h).unwrap();
    let hit = hits.hits.iter().flatten().count();
    assert!(hit > 0 && hits.hits.iter().flatten().all(|h| h.triangle == 20_000));
}

/// A one-pixel sliver across the screen's diagonal, indexed `copies` times.
fn slivers(copies: usize) -> Vec<[[f32; 3]; 3]> {
    vec![[[-2.0, -2.0, -1.0], [2.0, 2.0, -1.0], [2.0, 2.003, -1.0]]; copies]
}

#[test]
fn a_ray_cast_past_its_bound_is_refused_before_it_starts() {
    let mut scene = scene_of(&triangles_glb(&slivers(20_000)));
    cam(&mut scene);
    let started = Instant::now();
    let result = raycast::cast(&scene, 640, 360);
    let err = result.err().expect("refused");
    assert!(err.tests > raycast::MAX_RAY_TESTS, "{err}");
    // Counting is one pass over 20,000 triangles: well under a second even
    // in a debug build (10 s: a loaded CI machine).
    assert!(started.elapsed() < Duration::from_secs(10));
}

#[test]
fn the_bench_counts_its_work_and_refuses_before_it_starts() {
    let dir = scratch("bench");
    // Slivers: each frame is cheap to draw, the mesh reference is not.
    let path = dir.join("slivers.glb");
    std::fs::write(&path, triangles_glb(&slivers(20_000))).unwrap();
    // Layers: 3,000 screen-filling ones cost 2.6 frame limits of a software
    // rasterizer at the quick sweep's 640×360 (a GPU draws them).
    let layers_path = dir.join("layers.glb");
    std::fs::write(&layers_path, triangles_glb(&layers(3000))).unwrap();
    let out = dir.join("out");
    let mut files = vec![&path];
    if common::gpu().adapter.get_info().device_type == wgpu::DeviceType::Cpu {
        files.push(&layers_path);
    }
    for file in files {
        let started = Instant::now();
        let o = phong_lab(&[
            "bench",
            "--quick",
            "--scene",
            file.to_str().unwrap(),
            "--camera-eye",
            "0,0,1",
            "--camera-target",
            "0,0,-1",
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{err}");
        assert!(err.contains("refused before it starts"), "{err}");
        // The load, the count and the refusal: seconds in a debug build; the
        // old bench ray-cast or drew for minutes (60 s: a loaded CI machine).
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "{:?}",
            started.elapsed()
        );
    }
}

#[test]
fn an_image_past_its_memory_bound_is_refused_before_anything_is_allocated() {
    // 16,384² × 20 bytes = 5.4 GB: `render` once peaked at 5,255 MB here.
    let o = phong_lab(&["render", "--size", "16384x16384", "--out", "/dev/null"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("bytes"), "{err}");
    assert!(err.contains("16384x16384"), "{err}");
}

#[test]
fn every_axis_aligned_eye_sees_the_torus() {
    let ctx = common::gpu();
    for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
        for sign in [1.0, -1.0] {
            let mut s = Scene::seed();
            s.camera.eye = axis * 25.0 * sign;
            let covered = common::render_coverage(ctx, &s, 64, 48)
                .iter()
                .filter(|p| p.is_some())
                .count();
            // Edge-on along X and Y the tube (radius 3 at distance 25) still
            // spans many rows; the old +Y up made ±Y blank.
            assert!(covered > 100, "eye {}: {covered} pixels", s.camera.eye);
        }
    }
}

#[test]
fn an_eye_a_hair_from_its_target_still_looks() {
    // The seed's view from an eye 10⁻³⁰ from its target: the torus moved
    // 25 down −Z and the eye at the origin, which should see the seed's image.
    // Normalized in f32, 10⁻⁶⁰ underflowed to 0 and the image was empty.
    let ctx = common::gpu();
    let seed = Scene::seed();
    let mut s = Scene::seed();
    s.world_from_local = Mat4::from_translation(Vec3::new(0.0, 0.0, -25.0));
    s.camera.eye = Vec3::new(0.0, 0.0, 1e-30);
    s.camera.target = Vec3::ZERO;
    for l in &mut s.lights {
        l.vector -= Vec3::new(0.0, 0.0, 25.0);
    }
    let count = |s: &Scene| {
        common::render_coverage(ctx, s, 64, 48)
            .iter()
            .filter(|p| p.is_some())
            .count()
    };
    let (a, b) = (count(&seed), count(&s));
    // Same view up to rounding of the moved geometry: silhouette pixels only.
    assert!(a > 500 && a.abs_diff(b) < a / 50, "seed {a}, moved {b}");
}

#[test]
fn a_near_plane_past_depth_precision_is_refused_with_its_reason() {
    let state = phong_lab::scene::link::decode("v1&clip=1e-45,1000").unwrap();
    let err = state.scene(None).unwrap_err().to_string();
    assert!(err.contains("depth precision"), "{err}");
    // The seed's own planes (ratio 10⁴) and a ratio of exactly 10⁶ are fine.
    let ok = phong_lab::scene::link::decode("v1&clip=0.001,1000").unwrap();
    assert!(ok.scene(None).is_ok());
}
