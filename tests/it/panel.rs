//! The side panel rendered headless (egui_kittest on wgpu) and driven by real
//! clicks. The panel edits the `Scene` itself: there is no second copy.

use egui_kittest::Harness;
use egui_kittest::kittest::{NodeT as _, Queryable};
use glam::Vec3;
use phong_lab::app::panel::{Readout, ViewOptions, keep_valid, panel_ui};
use phong_lab::model::Lobe;
use phong_lab::scene::{ModelChoice, Scene, Shading, hard_cases, limits};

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

fn harness(scene: Scene) -> Harness<'static, Scene> {
    Harness::builder().build_ui_state(
        |ui, scene: &mut Scene| {
            panel_ui(ui, scene, &mut ViewOptions::default(), &readout());
        },
        scene,
    )
}

#[test]
fn panel_matches_its_snapshot() {
    let mut harness = Harness::builder()
        .with_size(egui::vec2(340.0, 700.0))
        .wgpu()
        .build_ui_state(
            |ui, scene: &mut Scene| {
                panel_ui(ui, scene, &mut ViewOptions::default(), &readout());
            },
            Scene::seed(),
        );
    harness.run();
    // kittest's own comparison; a missing reference fails, UPDATE_SNAPSHOTS=1 writes it.
    harness.snapshot("panel");
}

#[test]
fn clicking_a_scheme_changes_the_scene() {
    let mut harness = harness(Scene::seed());
    harness.run();
    assert_eq!(harness.state().shading, Shading::Phong);
    harness.get_by_label("Gouraud").click();
    harness.run();
    assert_eq!(harness.state().shading, Shading::Gouraud);
}

#[test]
fn clicking_blinn_phong_switches_the_specular_model_and_shows_the_note() {
    let mut harness = harness(Scene::seed());
    harness.run();
    assert_eq!(harness.state().material.specular, Lobe::Phong);
    assert!(harness.query_by_label_contains("about 4n").is_none());
    // The picker is a combo box of every registered lobe: open it, pick one.
    assert!(
        harness.query_by_label("Blinn-Phong (N·H)").is_none(),
        "closed"
    );
    harness.get_by_value("Phong (R·V)").click();
    harness.run();
    harness.get_by_label("Blinn-Phong (N·H)").click();
    harness.run();
    assert_eq!(harness.state().material.specular, Lobe::Blinn);
    assert!(harness.query_by_label_contains("about 4n").is_some());
}

/// The normalization switch turns a lobe into its other form and back, and
/// is greyed out on three.js's lobe, which has no plain form.
#[test]
fn the_normalization_switch_picks_the_lobe_s_other_form() {
    let mut harness = harness(Scene::seed());
    harness.run();
    harness.get_by_label("energy-normalized").click();
    harness.run();
    assert_eq!(harness.state().material.specular, Lobe::PhongNormalized);
    harness.get_by_label("energy-normalized").click();
    harness.run();
    assert_eq!(harness.state().material.specular, Lobe::Phong);
    let disabled = |h: &Harness<'_, Scene>| {
        h.get_by_label("energy-normalized")
            .accesskit_node()
            .is_disabled()
    };
    assert!(!disabled(&harness), "enabled on Phong");
    harness.state_mut().material.specular = Lobe::BlinnThreejs;
    harness.run();
    assert!(disabled(&harness), "three.js's lobe has no plain form");
}

/// Regression: `view --ka 50,0,0` showed k_a = 10 on the first frame, because
/// the panel's own copy capped coefficients at 10 and wrote them back.
#[test]
fn values_the_command_line_accepts_pass_through_the_panel_unchanged() {
    let mut scene = Scene::seed();
    scene.material.ka = Vec3::new(50.0, 0.0, 0.0);
    scene.material.ks = Vec3::splat(limits::MAX_COEFFICIENT);
    scene.material.shininess = limits::MAX_SHININESS;
    scene.ambient = Vec3::new(0.0, 0.0, 700.0);
    scene.lights[0].color = Vec3::splat(999.0);
    let before = scene.clone();
    let mut harness = harness(scene);
    for _ in 0..3 {
        harness.run();
    }
    let after = harness.state();
    assert_eq!(after.material, before.material);
    assert_eq!(after.ambient, before.ambient);
    assert_eq!(after.lights, before.lights);
}

#[test]
fn an_invalid_edit_is_undone_and_the_scene_stays_valid() {
    // What a typed "nan" or "1e40" in a number field would leave behind.
    for edit in [
        |s: &mut Scene| s.material.shininess = f32::NAN,
        |s: &mut Scene| s.material.kd.y = 2.0e3,
        |s: &mut Scene| s.lights[0].vector.x = f32::NEG_INFINITY,
    ] {
        let previous = Scene::seed();
        let mut scene = previous.clone();
        edit(&mut scene);
        assert!(scene.validate().is_err());
        keep_valid(&mut scene, previous);
        assert!(scene.validate().is_ok(), "{:?}", scene.validate());
        assert_eq!(scene.material, Scene::seed().material);
        assert_eq!(scene.lights, Scene::seed().lights);
    }
}

/// Regression: a hard case on a plane kept `Scene::model` = seed torus, so
/// "vs f64" compared the plane with the analytic torus.
#[test]
fn a_plane_hard_case_has_no_analytic_surface() {
    let plane = hard_cases::plane_scene();
    assert_eq!(plane.model(), ModelChoice::Imported);
    assert_eq!(plane.surface(), None);
    let err = phong_lab::reference::analytic::reference_image(&plane, 32, 24).unwrap_err();
    assert_eq!(err, phong_lab::reference::analytic::Unavailable::NoSurface);
    // Every case built on an edited mesh says the same; the untouched
    // procedural ones keep their surface.
    for c in hard_cases::all() {
        let s = (c.build)().unwrap();
        let procedural = s.model() != ModelChoice::Imported;
        assert_eq!(s.surface().is_some(), procedural, "{}", c.name);
    }
}
