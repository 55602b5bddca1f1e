//! The examples a wgpu program embeds phong-lab by, run here: their own
//! code, included from `examples/`, on the tests' adapter.

use crate::common;
use phong_lab::Scene;

#[path = "../../examples/embed_headless.rs"]
#[allow(dead_code)]
mod embed_headless;
#[path = "../../examples/embed_pass.rs"]
#[allow(dead_code)]
mod embed_pass;

/// Your own device and texture give exactly `phong-lab render`'s PNG: the
/// same renderer, scene and adapter, so no level may differ.
#[test]
fn the_headless_example_writes_what_render_writes() {
    let mine = embed_headless::render_seed().unwrap();
    let out = common::scratch("embed", "headless").join("render.png");
    let run = common::phong_lab(&["render", "--out", out.to_str().unwrap()]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let theirs = image::open(&out).unwrap().to_rgb8();
    assert_eq!(mine.dimensions(), theirs.dimensions());
    let differ = mine
        .pixels()
        .zip(theirs.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(differ, 0, "{differ} pixels differ from `phong-lab render`");
}

/// In the host's pass, after the host's own drawing: where phong-lab covers
/// a pixel it is exactly phong-lab's own frame of the seed; elsewhere the
/// host's gradient shows (so phong-lab neither cleared nor covered it).
#[test]
fn the_pass_example_draws_over_the_host_s_drawing() {
    let (w, h) = embed_pass::SIZE;
    let hosted = embed_pass::draw(&Scene::seed()).unwrap();
    let own = common::render_rgba8(common::gpu(), &Scene::seed(), w, h);
    let mut covered = 0;
    for (a, b) in hosted.pixels().zip(own.pixels()) {
        if b[3] > 127 {
            covered += 1;
            assert_eq!(
                a.0[..3],
                b.0[..3],
                "a covered pixel differs from phong-lab's frame"
            );
        }
    }
    assert!(covered > 10_000, "the torus covers only {covered} pixels");
    // The gradient: dark blue at the top row, grey at the bottom (an 8-bit
    // unorm rounds 0.05·255 = 12.75 and 0.2·255 = 51 to within a level).
    let near = |p: &image::Rgba<u8>, want: [u8; 3]| {
        p.0[..3].iter().zip(want).all(|(&g, w)| g.abs_diff(w) <= 1)
    };
    assert!(
        near(hosted.get_pixel(0, 0), [13, 13, 51]),
        "{:?}",
        hosted.get_pixel(0, 0)
    );
    assert!(
        near(hosted.get_pixel(0, h - 1), [76, 76, 76]),
        "{:?}",
        hosted.get_pixel(0, h - 1)
    );
}

/// A pass phong-lab's pipelines do not fit is refused by name before
/// anything is drawn: here, one without a depth attachment.
#[test]
fn a_pass_without_depth_is_refused_by_name() {
    let ctx = common::gpu();
    let mut r = phong_lab::Renderer::new(&ctx.device);
    let host = phong_lab::HostPass {
        format: phong_lab::wgpu::TextureFormat::Rgba8Unorm,
        depth_format: None,
        sample_count: 1,
        width: 64,
        height: 64,
    };
    let e = r
        .prepare_frame(&ctx.device, &ctx.queue, &Scene::seed(), &host, 0)
        .err()
        .unwrap();
    assert!(
        e.to_string().contains("Depth32Float depth attachment"),
        "{e}"
    );
}
