//! The side panel rendered headless (egui_kittest on wgpu) and driven by real clicks.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use phong_lab::app::panel::{PanelState, Readout, panel_ui};
use phong_lab::scene::{Scene, Shading};

fn readout() -> Readout {
    Readout {
        frame_ms: 1.25,
        triangles: 800,
        adapter: "test adapter (Vulkan)".into(),
        error: None,
        key: "phong 1p+0d [ADS]".into(),
        variants: vec![("phong 1p+0d [ADS]".into(), 12.5)],
        ..Default::default()
    }
}

#[test]
fn panel_matches_its_snapshot() {
    let mut harness = Harness::builder()
        .with_size(egui::vec2(340.0, 700.0))
        .wgpu()
        .build_ui_state(
            |ui, state: &mut PanelState| {
                panel_ui(
                    ui,
                    state,
                    &mut phong_lab::app::panel::ViewOptions::default(),
                    &readout(),
                );
            },
            PanelState::from_scene(&Scene::seed()),
        );
    harness.run();
    // kittest's own comparison; a missing reference fails, UPDATE_SNAPSHOTS=1 writes it.
    harness.snapshot("panel");
}

#[test]
fn clicking_a_scheme_changes_the_scene() {
    let mut harness = Harness::builder().build_ui_state(
        |ui, state: &mut PanelState| {
            panel_ui(
                ui,
                state,
                &mut phong_lab::app::panel::ViewOptions::default(),
                &readout(),
            );
        },
        PanelState::from_scene(&Scene::seed()),
    );
    harness.run();
    assert_eq!(harness.state().shading, Shading::Phong);
    harness.get_by_label("Gouraud").click();
    harness.run();
    assert_eq!(harness.state().shading, Shading::Gouraud);
    let mut scene = Scene::seed();
    harness.state().apply(&mut scene);
    assert_eq!(scene.shading, Shading::Gouraud);
}

#[test]
fn sanitize_refuses_non_finite_and_clamps_absurd_values() {
    let seed = PanelState::from_scene(&Scene::seed());
    let mut s = seed.clone();
    s.shininess = f32::NAN;
    s.ka.scale = f32::INFINITY;
    s.kd.color[0] = -3.0;
    s.lights[0].vector[1] = f32::NEG_INFINITY;
    s.segments = 0;
    s.sanitize(&seed);
    assert_eq!(s.shininess, seed.shininess);
    assert_eq!(s.ka.scale, seed.ka.scale);
    assert_eq!(s.kd.color[0], 0.0);
    assert_eq!(s.lights[0].vector[1], seed.lights[0].vector[1]);
    assert_eq!(s.segments, phong_lab::scene::MIN_SEGMENTS);
    s.shininess = 1e9;
    s.sanitize(&seed);
    assert_eq!(s.shininess, phong_lab::cli::MAX_SHININESS);
}
