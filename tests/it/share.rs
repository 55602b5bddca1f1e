//! The viewer's links and presets, in the whole app (egui_kittest's eframe
//! harness on lavapipe): a link opens its scene, a bad one says why and
//! shows the seed, a link of the user's file waits for that file and says
//! whether the one opened matches, and a saved preset opens to the same state.

use crate::common;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use phong_lab::app::PhongApp;
use phong_lab::import;
use phong_lab::scene::state::FileId;
use phong_lab::scene::{ModelChoice, Scene, Shading};

fn viewer() -> Harness<'static, PhongApp> {
    viewer_on(Scene::seed())
}

use crate::common::viewer_on;

#[test]
fn a_link_opens_its_scene_and_the_panel_shows_its_fragment() {
    let mut h = viewer();
    h.state_mut().open_link("#v1&m=sphere:8&sh=gouraud&n=128");
    h.run_steps(3);
    let s = h.state().scene();
    assert_eq!(s.model(), ModelChoice::Sphere { segments: 8 });
    assert_eq!((s.shading, s.material.shininess), (Shading::Gouraud, 128.0));
    assert_eq!(h.state().link(), "v1&m=sphere:8&sh=gouraud&n=128");
    // A built-in model by its index: loaded, with the link's values over it.
    h.state_mut().open_link("v1&m=asset:1&sh=flat");
    h.run_steps(3);
    let s = h.state().scene();
    assert_eq!(s.shading, Shading::Flat);
    let spot = phong_lab::scene::assets::BUILTIN[1].1;
    assert!(s.file().is_some_and(|f| f.same_file(FileId::of(spot))));
}

#[test]
fn a_bad_link_says_why_and_shows_the_seed() {
    let mut h = viewer();
    h.state_mut().open_link("v1&m=torus:12");
    h.run_steps(2);
    h.state_mut().open_link("v7&n=3");
    h.run_steps(2);
    let note = h.state().link_note().unwrap_or_default().to_string();
    assert!(
        note.contains("version 7") && note.contains("showing the seed"),
        "{note}"
    );
    assert_eq!(h.state().scene().model(), ModelChoice::SeedTorus);
    h.state_mut().open_link("v1&n=99999");
    h.run_steps(2);
    let note = h.state().link_note().unwrap_or_default().to_string();
    assert!(
        note.contains("shininess") && note.contains("showing the seed"),
        "{note}"
    );
}

/// Types `path` into the panel's path field and clicks "Open", then steps
/// until the worker thread's load has arrived.
fn open_path(h: &mut Harness<'_, PhongApp>, path: &str) {
    h.get_by_role(egui::accesskit::Role::TextInput).click();
    h.run_steps(1);
    h.get_by_role(egui::accesskit::Role::TextInput)
        .type_text(path);
    h.run_steps(2);
    h.get_by_label("Open").click();
    for _ in 0..100 {
        h.run_steps(1);
        std::thread::sleep(std::time::Duration::from_millis(20));
        if h.state().scene().file().is_some() {
            return;
        }
    }
    panic!("{path} did not load");
}

#[test]
fn a_link_of_the_users_file_waits_for_it_and_says_whether_it_matches() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/gltf_real");
    let right = format!("{dir}/spot.quantize.glb");
    let id = import::load_file(std::path::Path::new(&right), None)
        .unwrap()
        .source;
    let link = format!("v1&m=file:{}:{:016x}&n=64", id.bytes, id.hash);
    for (file, verdict) in [
        (right.clone(), "is the link's file"),
        (
            format!("{dir}/suzanne.gltfpack.glb"),
            "is not the file the link was made with",
        ),
    ] {
        let mut h = viewer();
        h.state_mut().open_link(&link);
        h.run_steps(2);
        let note = h.state().link_note().unwrap_or_default().to_string();
        assert!(note.contains("open that file"), "{note}");
        open_path(&mut h, &file);
        let note = h.state().link_note().unwrap_or_default().to_string();
        assert!(note.contains(verdict), "{file}: {note}");
        // The link's values are applied to the file that was opened.
        assert_eq!(h.state().scene().material.shininess, 64.0, "{file}");
    }
}

#[test]
fn a_saved_preset_opens_to_the_same_state() {
    let path = std::env::temp_dir().join(format!("phong-lab-preset-{}.json", std::process::id()));
    let mut h = viewer();
    h.state_mut()
        .open_link("v1&m=torus:20&sh=flat&sp=blinn&ka=0.1,0.2,0.3&eye=1,2,30");
    h.run_steps(2);
    let saved = h.state().link().to_string();
    h.get_by_label("Share").click();
    h.run_steps(2);
    // The panel's text fields in order: the model's path, the preset's, the picture's.
    let field = || egui::accesskit::Role::TextInput;
    h.query_all_by_role(field()).nth(1).unwrap().click();
    h.run_steps(1);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.query_all_by_role(field())
        .last()
        .unwrap()
        .type_text(path.to_str().unwrap());
    h.run_steps(2);
    h.get_by_label("Save preset").click();
    h.run_steps(2);
    let json = std::fs::read_to_string(&path).expect("the preset was written");
    assert!(json.contains("\"blinn\""), "{json}");
    h.state_mut().open_link("v1");
    h.run_steps(2);
    assert_eq!(h.state().link(), "v1");
    h.get_by_label("Open preset").click();
    h.run_steps(3);
    assert_eq!(h.state().link(), saved, "{:?}", h.state().link_note());
    let _ = std::fs::remove_file(&path);
}

#[test]
fn save_image_writes_what_the_viewport_shows_at_its_own_pixels() {
    let path = std::env::temp_dir().join(format!("phong-lab-picture-{}.png", std::process::id()));
    let _ = std::fs::remove_file(&path);
    let mut h = viewer();
    h.run_steps(2);
    h.get_by_label("Share").click();
    h.run_steps(2);
    let field = || egui::accesskit::Role::TextInput;
    h.query_all_by_role(field()).nth(2).unwrap().click();
    h.run_steps(1);
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.query_all_by_role(field())
        .nth(2)
        .unwrap()
        .type_text(path.to_str().unwrap());
    h.run_steps(2);
    let saved = common::save_to_path(&mut h, &path);
    // The viewport's own pixels: the same as rendering the scene at that size.
    let (w, hgt) = saved.dimensions();
    assert!(w > 300 && hgt > 300, "{w}x{hgt}");
    let ctx = common::gpu();
    let expected = common::render_rgba8(ctx, h.state().scene(), w, hgt);
    assert!(
        saved == expected,
        "the saved picture differs from the render at {w}x{hgt}"
    );
    let _ = std::fs::remove_file(&path);
}

/// A link naming the file on screen applies to it at once, even when the
/// file came from the command line (`view FILE`), which puts it in no list.
#[test]
fn a_link_of_the_file_on_screen_applies_without_asking_for_it() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/gltf_real/spot.quantize.glb"
    );
    let imported = import::load_file(std::path::Path::new(path), None).unwrap();
    let id = imported.source;
    let mut h = viewer_on(Scene::from_import(imported));
    h.run_steps(2);
    let link = format!("v1&m=file:{}:{:016x}&n=64", id.bytes, id.hash);
    h.state_mut().open_link(&link);
    h.run_steps(2);
    let note = h.state().link_note().unwrap_or_default().to_string();
    assert!(!note.contains("open that file"), "{note}");
    assert_eq!(h.state().scene().material.shininess, 64.0, "{note}");
    assert!(h.state().scene().file().is_some_and(|f| f.same_file(id)));
}

/// `view FILE` names the file in the model picker, not "Imported mesh".
#[test]
fn a_file_given_on_the_command_line_is_named_in_the_picker() {
    use egui_kittest::kittest::Queryable as _;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/gltf_real/spot.quantize.glb"
    );
    let scene = Scene::from_import(import::load_file(std::path::Path::new(path), None).unwrap());
    let mut setup = egui_kittest::wgpu::default_wgpu_setup();
    phong_lab::app::configure_wgpu(&mut setup);
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(1000.0, 900.0))
        .wgpu_setup(setup)
        .build_eframe(move |cc| {
            phong_lab::app::PhongApp::new(cc, scene)
                .expect("the app starts")
                .with_model_name(Some("spot.quantize.glb".into()))
        });
    h.run_steps(2);
    // The picker's shown value (its accessible value; its label is "model").
    assert!(
        h.query_by_value("spot.quantize.glb").is_some(),
        "the picker names the file"
    );
    assert!(h.query_by_value("Imported mesh").is_none());
}
