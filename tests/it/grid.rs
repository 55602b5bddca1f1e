//! The grid of panes (`app/grid.rs`): each pane is the renderer's image of
//! its own settings at the pane's size, captioned with its error.

use crate::common;
use egui_kittest::kittest::Queryable as _;
use phong_lab::scene::Scene;

#[test]
fn a_four_pane_grid_shows_each_pane_s_own_render_and_its_error() {
    let mut h = common::viewer_on(Scene::seed());
    h.run_steps(2);
    h.get_by_label("Accuracy").click();
    h.run_steps(2);
    let four = phong_lab::app::panel::widget_rect(&h.ctx, "grid 4").expect("the grid's picker");
    common::click(&h, four.center());
    h.run_steps(2);
    // Until every pane's error has been read back and measured.
    let started = std::time::Instant::now();
    while (0..4).any(|i| h.state().pane_error_levels(i).is_none())
        && started.elapsed().as_secs() < 20
    {
        h.run_steps(1);
    }
    let errors: Vec<(f64, f64)> = (0..4)
        .map(|i| {
            h.state()
                .pane_error_levels(i)
                .expect("measured")
                .expect("the torus has a reference")
        })
        .collect();
    // Pane 1 is Phong, pane 4 Blinn-Phong: both near the reference; the
    // default panes 2 and 3 are Gouraud and Flat, whose p99 is higher.
    assert!(
        errors[0].1 < errors[1].1 && errors[0].1 < errors[2].1,
        "{errors:?}"
    );
    let image = h.render().expect("the harness renders");
    let rect = phong_lab::app::panel::widget_rect(&h.ctx, "viewport").expect("the viewport");
    let ppp = h.ctx.pixels_per_point();
    let (w, hgt) = ((rect.width() * ppp) as u32, (rect.height() * ppp) as u32);
    let (pw, ph) = (w / 2, hgt / 2);
    let ctx = common::gpu();
    for i in 0..4 {
        let scene = h.state().pane_scene(i).expect("a pane");
        let want = common::render_rgba8(ctx, &scene, pw, ph);
        let (x0, y0) = (
            (rect.min.x * ppp) as u32 + (i as u32 % 2) * pw,
            (rect.min.y * ppp) as u32 + (i as u32 / 2) * ph,
        );
        // Below the caption (two lines of 12-point text) and inside the pane's border.
        let mut differing = 0;
        let mut compared = 0;
        for y in 40..ph - 2 {
            for x in 2..pw - 2 {
                let (a, b) = (image.get_pixel(x0 + x, y0 + y).0, want.get_pixel(x, y).0);
                compared += 1;
                if (0..3).any(|k| a[k] != b[k]) {
                    differing += 1;
                }
            }
        }
        assert_eq!(
            differing,
            0,
            "pane {}: {differing} of {compared} pixels differ from its render",
            i + 1
        );
    }
    // "Measure this grid": every pane timed against the first.
    let measure =
        phong_lab::app::panel::widget_rect(&h.ctx, "Measure this grid").expect("the button");
    common::click(&h, measure.center());
    let started = std::time::Instant::now();
    while h.state().pane_times().is_none() && started.elapsed().as_secs() < 60 {
        h.run_steps(1);
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let times = h
        .state()
        .pane_times()
        .expect("timed within a minute")
        .expect("timed");
    assert_eq!(times.len(), 4);
    assert!(
        times.iter().all(|t| t.ms > 0.0 && t.ratio > 0.0) && times[0].ratio == 1.0,
        "{times:?}"
    );
    h.run_steps(1);
    let crop = image::imageops::crop_imm(
        &image,
        (rect.min.x * ppp) as u32,
        (rect.min.y * ppp) as u32,
        w,
        hgt,
    )
    .to_image();
    common::assert_snapshot("grid_4", &crop);
}

/// A link's `gr` opens the grid with its panes, and the viewer's link
/// carries the grid it shows; a bad pane is refused by name.
#[test]
fn a_link_carries_the_grid_s_panes() {
    use phong_lab::app::panel::grid::PaneConventions;
    let mut h = common::viewer_on(Scene::seed());
    h.run_steps(2);
    let panes = "phong:phong:scene;gouraud:blinn:seed;flat:phong:no-renormalize";
    h.state_mut().open_link(&format!("v1&gr={panes}"));
    h.run_steps(2);
    let pane = |i| h.state().pane_scene(i);
    let (b, c) = (pane(1).expect("pane 2"), pane(2).expect("pane 3"));
    assert!(pane(3).is_none(), "three panes");
    assert_eq!(b.material.specular, phong_lab::model::Lobe::Blinn);
    assert_eq!(b.shading, phong_lab::scene::Shading::Gouraud);
    assert!(c.conventions.no_renormalize);
    let link = h.state().link().to_string();
    assert!(link.contains(&format!("gr={panes}")), "{link}");
    let _ = PaneConventions::Scene;
    h.state_mut()
        .open_link("v1&gr=phong:phong:scene;nope:phong:scene;flat:phong:scene");
    h.run_steps(1);
    let note = h.state().link_note().unwrap_or_default().to_string();
    assert!(
        note.contains("no scheme 'nope'") && note.contains("grid left as it was"),
        "{note}"
    );
    assert!(
        h.state()
            .pane_scene(2)
            .is_some_and(|s| s.conventions.no_renormalize),
        "kept"
    );
}

/// Share with the grid on: the whole grid's image is its panes as painted,
/// each its own render; one pane's image is that pane alone, and its link
/// opens that pane's scene, with no grid, which renders to the same image.
#[test]
fn the_grid_and_each_pane_save_as_an_image_and_a_link() {
    let dir = common::scratch("grid", "share");
    let (whole, one) = (dir.join("grid.png"), dir.join("pane.png"));
    let mut h = common::viewer_on(Scene::seed());
    h.run_steps(2);
    let panes =
        "phong:phong:scene;gouraud:blinn:seed;flat:phong:no-renormalize;phong:phong:threejs";
    h.state_mut().open_link(&format!("v1&gr={panes}"));
    h.run_steps(3);
    h.get_by_label("Share").click();
    h.run_steps(2);
    let save = |h: &mut egui_kittest::Harness<'_, phong_lab::app::PhongApp>,
                path: &std::path::Path| {
        h.state_mut().view_mut().image_path = path.to_str().unwrap().to_string();
        h.run_steps(1);
        common::save_to_path(h, path)
    };
    let grid = save(&mut h, &whole);
    let (w, hgt) = grid.dimensions();
    let (pw, ph) = (w / 2, hgt / 2);
    assert!(
        pw > 100 && ph > 100 && w == 2 * pw && hgt == 2 * ph,
        "{w}x{hgt}"
    );
    let ctx = common::gpu();
    for i in 0..4u32 {
        let scene = h.state().pane_scene(i as usize).expect("a pane");
        let want = common::render_rgba8(ctx, &scene, pw, ph);
        let tile = image::imageops::crop_imm(&grid, (i % 2) * pw, (i / 2) * ph, pw, ph).to_image();
        assert!(
            tile == want,
            "pane {}'s tile differs from its render",
            i + 1
        );
    }
    // Pane 3 alone: its image, and its link.
    h.state_mut().view_mut().share_pane = Some(2);
    h.run_steps(1);
    let pane = save(&mut h, &one);
    let scene = h.state().pane_scene(2).expect("pane 3");
    assert!(
        pane == common::render_rgba8(ctx, &scene, pw, ph),
        "pane 3's image"
    );
    h.get_by_label("Copy link").click();
    h.run_steps(1);
    let link = h.state().share_link();
    let note = h.state().link_note().unwrap_or_default().to_string();
    assert!(note.contains(&link) && !link.contains("gr="), "{note}");
    let state = phong_lab::scene::link::decode(&link).expect("a link");
    let opened = phong_lab::import::resolve::resolve(&state, None, None)
        .expect("it resolves")
        .scene;
    assert!(opened.conventions.no_renormalize && opened.shading == phong_lab::scene::Shading::Flat);
    assert!(
        pane == common::render_rgba8(ctx, &opened, pw, ph),
        "the pane's link renders to the pane's image"
    );
}
