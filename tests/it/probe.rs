//! The pixel probe (`bench::probe`, `render::probe`): the GPU's steps at one
//! pixel beside the f64 model's, against independent expectations and the
//! rendered frame.

use crate::common;
use phong_lab::bench::probe::{Probe, probe};
use phong_lab::render::Renderer;
use phong_lab::scene::{Scene, Shading, hard_cases};

const SIZE: (u32, u32) = (640, 480);

fn probe_of(scene: &Scene, pixel: (u32, u32)) -> Probe {
    let ctx = common::gpu();
    let mut r = Renderer::new(&ctx.device);
    probe(ctx, &mut r, scene, SIZE, pixel).unwrap()
}

/// A plane whose normal is +z, lit by a directional light 30° above its
/// horizon: N·L = sin 30° = 1/2, whatever the model does. The light's
/// vector is f32 (each component rounded, 6e-8 relative), and the GPU's
/// dot product of two f32 unit vectors adds a few ulps: 1e-6 covers both.
#[test]
fn n_dot_l_on_a_plane_at_a_known_angle_is_its_cosine() {
    for &shading in Shading::ALL {
        let mut scene = hard_cases::grazing(30.0);
        scene.shading = shading;
        let p = probe_of(&scene, (SIZE.0 / 2, SIZE.1 / 2));
        let r = p.reference.as_ref().expect("the plane fills the centre");
        let want = 0.5;
        assert!(
            (r.steps.lights[0].n_dot_l - want).abs() < 1e-6,
            "{shading:?}: f64 {r:?}"
        );
        let g = p.gpu.as_ref().expect("the GPU drew the centre");
        // Flat's normal comes from the position's derivatives: within the
        // rounding bound its shader states (`face_normal_rounding`: 4 ulps
        // of |p| over each pixel step, about 3e-4 at 640x480 and fov 75°),
        // measured here at 9e-6.
        let tolerance = if shading == Shading::Flat { 3e-4 } else { 1e-6 };
        // Under Gouraud the fragment interpolates colours: its N·L is the vertices'.
        if shading != Shading::Gouraud {
            assert!(
                (g.lights[0].n_dot_l[0] - want).abs() < tolerance,
                "{shading:?}: GPU {g:?}"
            );
            assert!((g.lights[0].n_dot_l[1] - want).abs() < tolerance);
        }
    }
}

/// Pixels of the seed the torus covers, away from its silhouette (a
/// silhouette pixel may be covered by the GPU and missed by the f64 ray, or
/// the reverse): every 5×5 neighbourhood covered, on a coarse grid, 8 of them.
fn seed_pixels() -> Vec<(u32, u32)> {
    let image = common::render_rgba8(common::gpu(), &Scene::seed(), SIZE.0, SIZE.1);
    let covered = |x: u32, y: u32| image.get_pixel(x, y).0[3] == 255;
    let mut out = Vec::new();
    for y in (20..SIZE.1 - 20).step_by(41) {
        for x in (20..SIZE.0 - 20).step_by(53) {
            if (x - 2..=x + 2).all(|a| (y - 2..=y + 2).all(|b| covered(a, b))) {
                out.push((x, y));
            }
        }
    }
    assert!(out.len() >= 8, "{out:?}");
    out.into_iter().step_by(3).take(8).collect()
}

/// The probe's 8-bit value is what the frame wrote at that pixel, on
/// lavapipe exactly (the probe draws the same triangles with the same
/// rasterization, scissored to the pixel), and within 1 level of the f64
/// model (the seed's bound).
#[test]
fn the_probe_s_8_bit_value_is_the_rendered_pixel_in_every_scheme() {
    let ctx = common::gpu();
    for &shading in Shading::ALL {
        let mut scene = Scene::seed();
        scene.shading = shading;
        let image = common::render_rgba8(ctx, &scene, SIZE.0, SIZE.1);
        for (x, y) in seed_pixels() {
            let p = probe_of(&scene, (x, y));
            let g = p
                .gpu
                .as_ref()
                .unwrap_or_else(|| panic!("{shading:?} {x},{y}: not covered"));
            let px = image.get_pixel(x, y).0;
            assert_eq!(g.levels, [px[0], px[1], px[2]], "{shading:?} at {x},{y}");
            let r = p.reference.as_ref().unwrap();
            for k in 0..3 {
                let d = (g.levels[k] as i32 - r.levels[k] as i32).abs();
                assert!(
                    d <= 1,
                    "{shading:?} at {x},{y}: GPU {:?}, f64 {:?}",
                    g.levels,
                    r.levels
                );
            }
        }
    }
}

/// Under Gouraud, the vertices' colours weighted by the pixel's
/// barycentrics give the pixel: within 1 level of what the GPU wrote (the
/// GPU interpolates f32 colours perspective-correctly, the weights are the
/// f64 ray's).
#[test]
fn gouraud_s_barycentrics_reproduce_the_pixel_from_its_vertex_colours() {
    let ctx = common::gpu();
    let mut scene = Scene::seed();
    scene.shading = Shading::Gouraud;
    let image = common::render_rgba8(ctx, &scene, SIZE.0, SIZE.1);
    for (x, y) in seed_pixels() {
        let p = probe_of(&scene, (x, y));
        let vs = p.vertices.as_ref().expect("Gouraud reports the triangle");
        let weights: f64 = vs.iter().map(|v| v.weight).sum();
        assert!(
            (weights - 1.0).abs() < 1e-9,
            "barycentrics sum to {weights}"
        );
        let px = image.get_pixel(x, y).0;
        for (k, &written) in px.iter().take(3).enumerate() {
            let c: f64 = vs.iter().map(|v| v.color[k] * v.weight).sum();
            let level = (c.clamp(0.0, 1.0) * 255.0).round() as i32;
            assert!(
                (level - written as i32).abs() <= 1,
                "{x},{y}: {level} vs {written}"
            );
        }
    }
}

/// Every step the GPU records agrees with the f64 model's on the seed
/// under Phong: vectors within 1e-5 (f32 arithmetic on view-space values of
/// magnitude ~25, turned back to world space), terms within half a level.
#[test]
fn the_gpu_s_steps_match_the_f64_model_s_on_the_seed() {
    let mut scene = Scene::seed();
    scene.shading = Shading::Phong;
    for (x, y) in seed_pixels() {
        let p = probe_of(&scene, (x, y));
        let (g, r) = (p.gpu.unwrap(), p.reference.unwrap());
        let close = |a: [f64; 3], b: glam::DVec3, tol: f64, what: &str| {
            let d = (glam::DVec3::from_array(a) - b).abs().max_element();
            assert!(d < tol, "{x},{y} {what}: {a:?} vs {b}");
        };
        let s = &r.steps;
        close(g.normal, s.normal, 1e-5, "N");
        close(g.v, s.v, 1e-5, "V");
        let (gl, sl) = (&g.lights[0], &s.lights[0]);
        close(gl.l, sl.l, 1e-5, "L");
        close(gl.lobe_vector, sl.lobe_vector, 1e-5, "R");
        close(gl.diffuse, sl.diffuse, 0.5 / 255.0, "diffuse");
        close(gl.specular, sl.specular, 0.5 / 255.0, "specular");
        assert!((gl.n_dot_l[0] - sl.n_dot_l).abs() < 1e-5, "{x},{y} N·L");
        assert!((gl.cosine[0] - sl.cosine).abs() < 1e-5, "{x},{y} R·V");
    }
}

#[test]
fn a_pixel_outside_the_image_or_uncovered_says_so() {
    let out = common::phong_lab(&["probe", "--pixel", "640,10"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("pixel 640,10 is outside the 640x480 image"),
        "{stderr}"
    );
    let out = common::phong_lab(&["probe", "--pixel", "3;4"]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("expected X,Y"));
    // The torus's hole: nothing there, on the GPU or in f64.
    let out = common::phong_lab(&["probe", "--pixel", "320,240"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("no surface at this pixel"));
}

#[test]
fn the_json_report_has_both_sides() {
    let out = common::phong_lab(&[
        "probe",
        "--pixel",
        "250,150",
        "--json",
        "--shading",
        "gouraud",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["shading"], "gouraud");
    assert_eq!(v["cosine"], "R·V");
    assert_eq!(v["gpu"]["levels"], v["reference"]["levels"], "{v}");
    assert_eq!(v["vertices"].as_array().map(Vec::len), Some(3));
    assert!(v["reference"]["steps"]["lights"][0]["n_dot_l"].is_array());
}

/// A click in the viewer with the probe tool on probes that pixel on the
/// viewer's device: the report is `bench::probe`'s for the same scene, size
/// and pixel, and the arrows are painted in their colours towards where the
/// vectors point.
#[test]
fn a_click_with_the_probe_tool_probes_the_pixel_and_draws_the_vectors() {
    use egui_kittest::kittest::Queryable as _;
    let mut h = common::viewer_on(Scene::seed());
    h.run_steps(2);
    h.get_by_label("Probe").click();
    h.run_steps(1);
    h.get_by_label("probe tool: click a pixel").click();
    h.run_steps(2);
    let rect = phong_lab::app::panel::widget_rect(&h.ctx, "viewport").expect("the viewport");
    // On the torus's left arm, left of the hole.
    let pos = rect.center() - egui::vec2(rect.width() * 0.27, 0.0);
    common::click(&h, pos);
    let started = std::time::Instant::now();
    while h.state().probe_report().is_none() && started.elapsed().as_secs() < 10 {
        h.run_steps(1);
    }
    let report = h
        .state()
        .probe_report()
        .expect("a report within 10 s")
        .clone();
    let ppp = h.ctx.pixels_per_point();
    let size = ((rect.width() * ppp) as u32, (rect.height() * ppp) as u32);
    let pixel = (
        ((pos.x - rect.min.x) * ppp) as u32,
        ((pos.y - rect.min.y) * ppp) as u32,
    );
    assert_eq!(
        (report.pixel, report.size),
        ([pixel.0, pixel.1], [size.0, size.1])
    );
    let again = probe_of_size(&Scene::seed(), size, pixel);
    let (g, want) = (
        report.gpu.as_ref().expect("covered"),
        again.gpu.as_ref().unwrap(),
    );
    assert_eq!(g.levels, want.levels);
    assert!(report.rows().iter().any(|r| r.name == "  N·L -> clamped"));

    h.run_steps(2);
    let image = h.render().expect("the harness renders");
    let steps = &report.reference.as_ref().expect("f64 steps").steps;
    let arrows = phong_lab::app::probe::arrows(h.state().scene(), steps, rect);
    assert_eq!(arrows.len(), 4, "N, V, L and R");
    let mut checked = 0;
    for (from, to, v) in arrows {
        // 80% along the shaft, in the image's pixels: that colour within 2
        // px. An arrow seen end-on (V points at the eye) or leaving the
        // viewport has no shaft to look at there.
        let at = from + (to - from) * 0.8;
        if (to - from).length() < 20.0 || !rect.shrink(3.0).contains(at) {
            continue;
        }
        let at = at * ppp;
        let c = v.color();
        let found = (-2..=2).any(|dx: i32| {
            (-2..=2).any(|dy: i32| {
                let (x, y) = ((at.x as i32 + dx) as u32, (at.y as i32 + dy) as u32);
                let p = image
                    .get_pixel(x.min(image.width() - 1), y.min(image.height() - 1))
                    .0;
                (0..3).all(|k| (p[k] as i32 - [c.r(), c.g(), c.b()][k] as i32).abs() < 40)
            })
        });
        assert!(found, "{v:?}'s arrow is not at {at:?}");
        checked += 1;
    }
    assert!(checked >= 2, "only {checked} arrows could be looked at");
}

fn probe_of_size(scene: &Scene, size: (u32, u32), pixel: (u32, u32)) -> Probe {
    let ctx = common::gpu();
    let mut r = Renderer::new(&ctx.device);
    probe(ctx, &mut r, scene, size, pixel).unwrap()
}

/// The brightest pixel of the specular term alone (the unclamped float
/// read-back), ties broken by distance to `near`.
fn specular_peak(scene: &Scene, near: (u32, u32)) -> (u32, u32) {
    let mut s = scene.clone();
    s.terms = phong_lab::model::Terms {
        ambient: false,
        diffuse: false,
        specular: true,
    };
    let raw = common::render_raw_f32(common::gpu(), &s, SIZE.0, SIZE.1);
    let d2 = |x: u32, y: u32| (x as i64 - near.0 as i64).pow(2) + (y as i64 - near.1 as i64).pow(2);
    let mut best = (near, f32::NEG_INFINITY);
    for (i, p) in raw.iter().enumerate() {
        let (x, y) = ((i as u32) % SIZE.0, (i as u32) / SIZE.0);
        let v = p[0] + p[1] + p[2];
        let closer = v == best.1 && d2(x, y) < d2(best.0.0, best.0.1);
        if p[3] > 0.0 && (v > best.1 || closer) {
            best = ((x, y), v);
        }
    }
    best.0
}

/// After "highlight here" on a sphere, Phong's specular peak is within a
/// pixel of the click (the mirror direction at the clicked point is V, so
/// R·V = 1 there and below 1 around it); Blinn-Phong's is reported.
#[test]
fn highlight_here_puts_phong_s_specular_peak_under_the_click() {
    use phong_lab::reference::highlight::highlight_here;
    let sphere = Scene::with_model(phong_lab::scene::ModelChoice::Sphere { segments: 64 }).unwrap();
    for (click, lobe) in [
        ((250, 200), phong_lab::model::Lobe::Phong),
        ((400, 300), phong_lab::model::Lobe::Phong),
        ((250, 200), phong_lab::model::Lobe::Blinn),
    ] {
        let mut scene = sphere.clone();
        scene.material.specular = lobe;
        let moved = highlight_here(&scene, SIZE, click, 0).unwrap();
        assert_ne!(
            moved.lights[0].vector, scene.lights[0].vector,
            "the light moved"
        );
        let peak = specular_peak(&moved, click);
        let off = (peak.0.abs_diff(click.0), peak.1.abs_diff(click.1));
        println!("{lobe:?}: clicked {click:?}, specular peak at {peak:?}");
        if lobe == phong_lab::model::Lobe::Phong {
            assert!(
                off.0 <= 1 && off.1 <= 1,
                "{lobe:?}: peak {peak:?}, clicked {click:?}"
            );
        }
    }
    // Off the model: said so.
    let e = highlight_here(&sphere, SIZE, (2, 2), 0).unwrap_err();
    assert!(e.to_string().contains("shows no surface"), "{e}");
}

/// The quantity views show, pixel by pixel, the f64 model's quantity at the
/// surface the pixel sees (the probe's reference steps), within 1 level:
/// the normal in view space as colour, N·L and the lobe's cosine as grey.
#[test]
fn each_quantity_view_shows_the_f64_quantity_at_the_pixel() {
    use phong_lab::model::views::TermView;
    let ctx = common::gpu();
    let pixels = seed_pixels();
    for &shading in &[Shading::Phong, Shading::Flat] {
        for view in [TermView::Normal, TermView::NDotL, TermView::Cosine] {
            let mut scene = Scene::seed();
            scene.shading = shading;
            scene.view = view;
            let image = common::render_rgba8(ctx, &scene, SIZE.0, SIZE.1);
            let view_from_world = glam::DMat3::from_mat4(scene.camera.view_from_world().as_dmat4());
            for &(x, y) in &pixels {
                let p = probe_of(&scene, (x, y));
                let steps = &p.reference.as_ref().unwrap().steps;
                let want = view.of_steps(steps, view_from_world).unwrap();
                let px = image.get_pixel(x, y).0;
                for k in 0..3 {
                    let level = (want[k].clamp(0.0, 1.0) * 255.0).round() as i32;
                    assert!(
                        (level - px[k] as i32).abs() <= 1,
                        "{shading:?} {view:?} at {x},{y}: {px:?} vs {want}"
                    );
                }
            }
        }
    }
}

/// Ambient only, diffuse only and specular only add up to the model, where
/// the model's sum is not clamped: each is the model with the other terms
/// switched off, through the term switches.
#[test]
fn the_three_term_views_add_up_to_the_model() {
    use phong_lab::model::views::TermView;
    let ctx = common::gpu();
    let with = |view| {
        let mut s = Scene::seed();
        s.view = view;
        common::render_raw_f32(ctx, &s, SIZE.0, SIZE.1)
    };
    let (all, a, d, s) = (
        with(TermView::Model),
        with(TermView::Ambient),
        with(TermView::Diffuse),
        with(TermView::Specular),
    );
    let mut compared = 0;
    for i in 0..all.len() {
        if all[i][3] == 0.0 {
            continue;
        }
        for k in 0..3 {
            let sum = a[i][k] + d[i][k] + s[i][k];
            // f32 sums in another order: 1e-5 of the unclamped intensities.
            assert!(
                (sum - all[i][k]).abs() < 1e-5,
                "pixel {i}: {sum} vs {}",
                all[i][k]
            );
        }
        compared += 1;
    }
    assert!(compared > 10_000, "{compared}");
    assert!(
        s.iter().any(|p| p[0] > 0.5),
        "specular only has a highlight"
    );
    assert!(
        a.iter().all(|p| p[3] == 0.0 || (p[2] - 0.255).abs() < 1e-6),
        "ambient is I_a·k_a"
    );
}

/// A link's `pr` probes that pixel when the viewer opens it, `tv` sets the
/// view, and the viewer's link carries both.
#[test]
fn a_link_carries_the_probed_pixel_and_the_view() {
    let mut h = common::viewer_on(Scene::seed());
    h.run_steps(2);
    h.state_mut().open_link("v1&tv=normal&pr=160,450");
    let started = std::time::Instant::now();
    while h.state().probe_report().is_none() && started.elapsed().as_secs() < 10 {
        h.run_steps(1);
    }
    let report = h.state().probe_report().expect("probed").clone();
    assert_eq!(report.pixel, [160, 450]);
    assert!(report.gpu.is_some(), "{:?}", report.missing());
    assert_eq!(
        h.state().scene().view,
        phong_lab::model::views::TermView::Normal
    );
    // The probe reads the model's steps whatever the view shows.
    assert!(report.rows().iter().any(|r| r.name == "ambient I_a·k_a"));
    h.run_steps(1);
    let link = h.state().link().to_string();
    assert!(
        link.contains("tv=normal") && link.contains("pr=160,450"),
        "{link}"
    );
    let bad = phong_lab::scene::link::decode("v1&pr=1.5,2").unwrap_err();
    assert!(bad.to_string().contains("whole numbers"), "{bad}");
}

/// Drags light 0's gizmo by (60, −30) points in the viewer: the scene
/// before and after, where the gizmo was drawn, and the links.
fn drag_gizmo(scene: Scene) -> (Scene, Scene, egui::Pos2, egui::Pos2, String, String) {
    let mut h = common::viewer_on(scene);
    h.run_steps(2);
    let before = h.state().scene().clone();
    let link_before = h.state().link().to_string();
    let rect = phong_lab::app::panel::widget_rect(&h.ctx, "viewport").expect("the viewport");
    let from = phong_lab::app::gizmo::gizmo_at(&before, rect, 0).expect("the gizmo is in view");
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::default(),
    };
    h.event(egui::Event::PointerMoved(from));
    h.event(button(from, true));
    h.run_steps(1);
    let mut at = from;
    for _ in 0..6 {
        at += egui::vec2(10.0, -5.0);
        h.event(egui::Event::PointerMoved(at));
        h.run_steps(1);
    }
    h.event(button(at, false));
    h.run_steps(2);
    let after = h.state().scene().clone();
    let to = phong_lab::app::gizmo::gizmo_at(&after, rect, 0).expect("still in view");
    (
        before,
        after,
        from,
        to,
        link_before,
        h.state().link().to_string(),
    )
}

/// A drag that starts on a light's gizmo moves the light, not the camera:
/// a point light about the target at its distance, a directional light's
/// direction on its sphere; the link follows.
#[test]
fn dragging_a_gizmo_moves_its_light_and_not_the_camera() {
    let mut seed = Scene::seed();
    seed.lights[0].vector = glam::Vec3::new(6.0, 4.0, 8.0);
    let (before, after, from, to, link0, link1) = drag_gizmo(seed);
    let (a, b) = (before.lights[0].vector, after.lights[0].vector);
    assert!((a - b).length() > 1.0, "the point light moved: {a} -> {b}");
    // It followed the pointer, right and up, and the link with it.
    assert!(
        to.x > from.x + 10.0 && to.y < from.y - 5.0,
        "{from:?} -> {to:?}"
    );
    assert_ne!(link0, link1);
    let t = before.camera.target;
    assert!(
        ((a - t).length() - (b - t).length()).abs() < 1e-4,
        "its distance from the target"
    );
    assert_eq!(before.camera, after.camera, "the camera did not orbit");

    // The plane's light is straight above, its gizmo at the top edge: it
    // follows the pointer to the right (up is off the view there).
    let (before, after, from, to, _, _) = drag_gizmo(hard_cases::plane_scene());
    assert!(to.x > from.x + 10.0, "{from:?} -> {to:?}");
    let (a, b) = (before.lights[0].vector, after.lights[0].vector);
    assert!(a.angle_between(b) > 0.1, "the direction turned: {a} -> {b}");
    assert!((a.length() - b.length()).abs() < 1e-5);
    assert_eq!(before.camera, after.camera);
}

/// In a term view the probe reads the steps of the term shown, so its
/// 8-bit value is the pixel on screen; with the specular term off the
/// probe still records the scene's own lobe's vector (H for Blinn-Phong).
#[test]
fn the_probe_follows_the_term_view_and_the_scene_s_lobe() {
    use phong_lab::model::views::TermView;
    let ctx = common::gpu();
    let mut scene = Scene::seed();
    scene.view = TermView::Diffuse;
    let image = common::render_rgba8(ctx, &scene, SIZE.0, SIZE.1);
    let mut blinn = Scene::seed();
    blinn.material.specular = phong_lab::model::Lobe::Blinn;
    blinn.material.ks = glam::Vec3::ZERO;
    for (x, y) in seed_pixels() {
        let p = probe_of(&scene, (x, y));
        let px = image.get_pixel(x, y).0;
        assert_eq!(
            p.gpu.as_ref().unwrap().levels,
            [px[0], px[1], px[2]],
            "{x},{y}"
        );
        let b = probe_of(&blinn, (x, y));
        let (g, r) = (
            &b.gpu.unwrap().lights[0],
            &b.reference.unwrap().steps.lights[0],
        );
        let d = (glam::DVec3::from_array(g.lobe_vector) - r.lobe_vector)
            .abs()
            .max_element();
        assert!(
            d < 1e-5,
            "{x},{y}: H {:?} vs {}",
            g.lobe_vector,
            r.lobe_vector
        );
        assert_eq!(
            (g.power, r.power),
            (0.0, 0.0),
            "no specular term, no cosine^n"
        );
    }
}

/// "Highlight here" in the viewer: with the panel's switch on, a click
/// moves the chosen light as `highlight_here` places it.
#[test]
fn highlight_here_in_the_viewer_moves_the_light() {
    use egui_kittest::kittest::Queryable as _;
    let sphere = Scene::with_model(phong_lab::scene::ModelChoice::Sphere { segments: 64 }).unwrap();
    let mut h = common::viewer_on(sphere.clone());
    h.run_steps(2);
    h.get_by_label("Probe").click();
    h.run_steps(1);
    h.get_by_label("highlight here: a click moves").click();
    h.run_steps(2);
    let rect = phong_lab::app::panel::widget_rect(&h.ctx, "viewport").expect("the viewport");
    let pos = rect.center() + egui::vec2(rect.height() * 0.1, -rect.height() * 0.1);
    common::click(&h, pos);
    h.run_steps(2);
    let ppp = h.ctx.pixels_per_point();
    let size = ((rect.width() * ppp) as u32, (rect.height() * ppp) as u32);
    let pixel = (
        ((pos.x - rect.min.x) * ppp) as u32,
        ((pos.y - rect.min.y) * ppp) as u32,
    );
    let want = phong_lab::reference::highlight::highlight_here(&sphere, size, pixel, 0).unwrap();
    let got = h.state().scene().lights[0].vector;
    let why = (
        h.state().error().map(str::to_string),
        h.state().probe_report().is_some(),
    );
    assert!(
        (got - want.lights[0].vector).length() < 1e-4,
        "{got} vs {} ({why:?})",
        want.lights[0].vector
    );
    assert_ne!(got, sphere.lights[0].vector);
}
