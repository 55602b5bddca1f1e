//! Your own model in the viewer: the picker's entry and its sliders, a
//! reload with a broken file keeping the last good model, and the file
//! watch reloading after a save.

use std::sync::Arc;
use std::time::{Duration, Instant};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;
use phong_lab::app::PhongApp;
use phong_lab::app::panel::{Readout, ViewOptions, panel_ui};
use phong_lab::scene::Scene;
use phong_lab::scene::user_model::UserModel;

fn example(name: &str) -> Arc<UserModel> {
    let path = format!("{}/examples/models/{name}", env!("CARGO_MANIFEST_DIR"));
    UserModel::read(std::path::Path::new(&path)).unwrap()
}

#[test]
fn the_picker_offers_your_model_and_its_sliders() {
    let readout = Readout {
        your_model: Some(example("lambert.wgsl").choice()),
        ..Default::default()
    };
    let mut h = Harness::builder().build_ui_state(
        move |ui, scene: &mut Scene| {
            panel_ui(ui, scene, &mut ViewOptions::default(), &readout);
        },
        Scene::seed(),
    );
    h.run();
    assert!(h.state().user.is_none());
    h.get_by_value("Phong (R·V)").click();
    h.run();
    h.get_by_label("your model (lambert.wgsl)").click();
    h.run();
    assert_eq!(
        h.state().user.as_ref().map(|u| u.model.name.as_str()),
        Some("lambert.wgsl")
    );
    // Its @param is a slider of its own.
    assert!(h.query_all_by_label_contains("albedo").next().is_some());
    // A built-in lobe takes the model's place again.
    h.get_by_value("your model (lambert.wgsl)").click();
    h.run();
    h.get_by_label("Blinn-Phong (N·H)").click();
    h.run();
    assert!(h.state().user.is_none());
}

use crate::common::viewer_on;

#[test]
fn a_broken_reload_keeps_the_last_good_model_and_says_where() {
    let mut scene = Scene::seed();
    scene.user = Some(example("phong.wgsl").choice());
    let mut h = viewer_on(scene);
    h.run_steps(2);
    let broken = UserModel::new(
        "phong.wgsl",
        "fn shade(p: vec3<f32>) -> vec3<f32> {\n    return p +;\n}\n",
    );
    h.state_mut().reload_your_model(broken);
    h.run_steps(2);
    let user = h.state().scene().user.clone().expect("still your model");
    assert_eq!(user.model.hash, example("phong.wgsl").hash);
    assert!(
        h.query_by_label_contains("phong.wgsl:2:").is_some(),
        "the error with its line"
    );
    // A good reload replaces it.
    h.state_mut().reload_your_model(Ok(example("blinn.wgsl")));
    h.run_steps(2);
    let user = h.state().scene().user.clone().unwrap();
    assert_eq!(user.model.hash, example("blinn.wgsl").hash);
}

#[test]
fn the_file_watch_reloads_after_a_save() {
    let dir = std::env::temp_dir().join(format!("phong-lab-watch-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("mine.wgsl");
    let phong = std::fs::read_to_string(format!(
        "{}/examples/models/phong.wgsl",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    std::fs::write(&path, &phong).unwrap();
    let mut scene = Scene::seed();
    scene.user = Some(UserModel::read(&path).unwrap().choice());
    let watched = path.clone();
    let mut setup = egui_kittest::wgpu::default_wgpu_setup();
    phong_lab::app::configure_wgpu(&mut setup);
    let mut h = Harness::builder()
        .with_size(egui::vec2(1000.0, 900.0))
        .wgpu_setup(setup)
        .build_eframe(move |cc| {
            PhongApp::new(cc, scene)
                .expect("the app starts")
                .watching_model(Some(watched), &cc.egui_ctx)
        });
    h.run_steps(2);
    // An editor's save: a new file renamed over the old one; then a save in
    // place (truncate and write). Another file of the folder changes nothing.
    let by_rename = phong.replace("m.kd * n_dot_l", "m.kd * n_dot_l * 0.5");
    std::fs::write(dir.join("mine.wgsl.tmp"), &by_rename).unwrap();
    std::fs::rename(dir.join("mine.wgsl.tmp"), &path).unwrap();
    let shown = |h: &Harness<'_, PhongApp>| h.state().scene().user.as_ref().map(|u| u.model.hash);
    let wait_for = |h: &mut Harness<'_, PhongApp>, text: &str| {
        let want = phong_lab::scene::user_model::fnv1a(text.as_bytes());
        let started = Instant::now();
        // Debounced 100 ms: well within a second, 3 s on a loaded CI machine.
        while started.elapsed() < Duration::from_secs(3) && shown(h) != Some(want) {
            h.run_steps(1);
            std::thread::sleep(Duration::from_millis(20));
        }
        (shown(h) == Some(want), started.elapsed())
    };
    let (renamed, after) = wait_for(&mut h, &by_rename);
    let in_place = phong.replace("m.kd * n_dot_l", "m.kd * n_dot_l * 0.25");
    std::fs::write(&path, &in_place).unwrap();
    let (written, after_write) = wait_for(&mut h, &in_place);
    std::fs::write(dir.join("other.wgsl"), "not a model").unwrap();
    std::thread::sleep(Duration::from_millis(300));
    h.run_steps(2);
    let error = h.state().error().map(str::to_string);
    let _ = std::fs::remove_dir_all(&dir);
    assert!(renamed, "a save by rename not reloaded within {after:?}");
    assert!(
        written,
        "a save in place not reloaded within {after_write:?}"
    );
    assert_eq!(error, None, "another file of the folder was read");
}

#[test]
fn a_split_half_can_show_the_built_in_beside_your_model() {
    use phong_lab::app::panel::Half;
    use phong_lab::model::Lobe;
    use phong_lab::scene::Shading;
    let mut scene = Scene::seed();
    scene.user = Some(example("lambert.wgsl").choice());
    let half = |builtin| Half {
        shading: Shading::Phong,
        specular: Lobe::Blinn,
        builtin,
    };
    assert!(half(false).apply(&scene).user.is_some(), "your model");
    let b = half(true).apply(&scene);
    assert!(
        b.user.is_none() && b.material.specular == Lobe::Blinn,
        "the built-in"
    );
    assert!(half(true).label().contains("(built-in)"));
}

#[test]
fn your_model_is_compared_with_the_lobe_picked_under_it() {
    let readout = Readout {
        your_model: Some(example("lambert.wgsl").choice()),
        ..Default::default()
    };
    let mut scene = Scene::seed();
    scene.user = readout.your_model.clone();
    let mut h = Harness::builder().build_ui_state(
        move |ui, scene: &mut Scene| {
            panel_ui(ui, scene, &mut ViewOptions::default(), &readout);
        },
        scene,
    );
    h.run();
    h.get_by_value("Phong (R·V)").click();
    h.run();
    h.get_by_label("Blinn-Phong (N·H)").click();
    h.run();
    // The reference lobe changed; your model stayed on screen.
    assert_eq!(h.state().material.specular, phong_lab::model::Lobe::Blinn);
    assert!(h.state().user.is_some());
}

#[test]
fn the_editor_compiles_after_a_pause_and_a_broken_line_keeps_the_last_good_model() {
    let mut h = viewer_on(Scene::seed());
    h.run_steps(2);
    let phong = phong_lab::app::panel::editor::START;
    let wait = |h: &mut Harness<'static, PhongApp>, done: &dyn Fn(&PhongApp) -> bool| {
        // The pause is 400 ms; 3 s for a loaded CI machine.
        let started = Instant::now();
        while started.elapsed() < Duration::from_secs(3) && !done(h.state()) {
            h.run_steps(1);
            std::thread::sleep(Duration::from_millis(20));
        }
    };
    h.state_mut().edit_model_text(phong);
    wait(&mut h, &|a| a.scene().user.is_some());
    let good = phong_lab::scene::user_model::fnv1a(phong.as_bytes());
    assert_eq!(
        h.state().scene().user.as_ref().map(|u| u.model.hash),
        Some(good)
    );
    // A broken line: the error names the editor's line, the model stays.
    let broken = phong.replacen("let N = normalize(n);", "let N = normalize(n) +;", 1);
    h.state_mut().edit_model_text(&broken);
    wait(&mut h, &|a| a.model_error().is_some());
    let e = h.state().model_error().unwrap_or("").to_string();
    assert!(e.contains("editor.wgsl:5:"), "{e}");
    assert_eq!(
        h.state().scene().user.as_ref().map(|u| u.model.hash),
        Some(good)
    );
    // Fixed: compiled again, the error gone.
    h.state_mut().edit_model_text(phong);
    wait(&mut h, &|a| a.model_error().is_none());
    assert!(h.state().model_error().is_none());
}

/// `phong-lab link`'s output for `args`, trimmed; stderr kept for warnings.
fn link_of(args: &[&str]) -> (String, String) {
    let out = crate::common::phong_lab(&[&["link"], args].concat());
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "link {args:?}: {stderr}");
    (
        String::from_utf8_lossy(&out.stdout).trim().to_string(),
        stderr,
    )
}

#[test]
fn a_link_names_your_model_by_name_and_hash_and_carries_its_parameters() {
    let path = "examples/models/lambert.wgsl";
    let text = std::fs::read_to_string(path).unwrap();
    let model = example("lambert.wgsl");
    let (link, _) = link_of(&["--model", path, "--param", "albedo=0.25"]);
    let wanted = format!("um=lambert.wgsl:{}:{:016x}:0.25", text.len(), model.hash);
    assert!(link.ends_with(&wanted), "{link}");

    // The link with the same file gives the same link back, parameter kept.
    let (again, stderr) = link_of(&["--link", &link, "--model", path]);
    assert_eq!(again, link);
    assert!(!stderr.contains("warning"), "{stderr}");
    // --param still wins over the link's value.
    let (moved, _) = link_of(&["--link", &link, "--model", path, "--param", "albedo=2"]);
    assert!(moved.ends_with(":2"), "{moved}");

    // Without the file, the link is refused, naming the flag that gives it.
    let out = crate::common::phong_lab(&["render", "--link", &link, "--out", "/dev/null"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("your model 'lambert.wgsl'") && stderr.contains("--model FILE"),
        "{stderr}"
    );
    // Another file is used, with a warning naming both; its parameters
    // differ in number, so it gets its own defaults.
    let (other, stderr) = link_of(&["--link", &link, "--model", "examples/models/phong.wgsl"]);
    assert!(
        stderr.contains("is not the model --link was made with"),
        "{stderr}"
    );
    assert!(other.contains("um=phong.wgsl:"), "{other}");

    // A value outside the slider's range is refused by name.
    let bad = link.replace(":0.25", ":7");
    let out = crate::common::phong_lab(&["link", "--link", &bad, "--model", path]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("albedo=7"), "{stderr}");
}

#[test]
fn a_preset_names_your_model_too() {
    let path = "examples/models/lambert.wgsl";
    let (json, _) = link_of(&["--model", path, "--param", "albedo=0.5", "--json"]);
    let dir = crate::common::scratch("your_model", "preset");
    let preset = dir.join("p.json");
    std::fs::write(&preset, &json).unwrap();
    let preset = preset.to_str().unwrap();
    let (again, _) = link_of(&["--preset", preset, "--model", path, "--json"]);
    assert_eq!(again, json);
    assert!(json.contains("\"name\": \"lambert.wgsl\""), "{json}");
    // A name that could not sit in a link is refused.
    std::fs::write(dir.join("q.json"), json.replace("lambert.wgsl", "a&b")).unwrap();
    let q = dir.join("q.json");
    let out = crate::common::phong_lab(&["link", "--preset", q.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("user.name") && stderr.contains("'a&b'"),
        "{stderr}"
    );
}

/// A file dropped on the window, as the desktop delivers one.
#[derive(Debug)]
struct Dropped(std::path::PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &std::path::Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

#[test]
fn a_model_file_dropped_on_the_viewer_is_shown_put_in_the_editor_and_watched() {
    let dir = crate::common::scratch("your_model", "dropped");
    let path = dir.join("lambert.wgsl");
    let text = std::fs::read_to_string("examples/models/lambert.wgsl").unwrap();
    std::fs::write(&path, &text).unwrap();
    let mut h = viewer_on(Scene::seed());
    h.run_steps(2);
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(path.clone())));
    h.run_steps(2);
    let shown = h
        .state()
        .scene()
        .user
        .as_ref()
        .map(|u| u.model.name.clone());
    assert_eq!(
        shown.as_deref(),
        Some("lambert.wgsl"),
        "{:?}",
        h.state().error()
    );
    assert_eq!(h.state().model_text(), text);
    // It is watched from then on, as `view --model` watches.
    let edited = text.replace("@param albedo 0 2 1", "@param albedo 0 2 0.5");
    std::fs::write(&path, &edited).unwrap();
    let want = phong_lab::scene::user_model::fnv1a(edited.as_bytes());
    let started = Instant::now();
    while started.elapsed() < Duration::from_secs(3)
        && h.state().scene().user.as_ref().map(|u| u.model.hash) != Some(want)
    {
        h.run_steps(1);
        std::thread::sleep(Duration::from_millis(20));
    }
    let got = h.state().scene().user.as_ref().map(|u| u.model.hash);
    // A broken file dropped keeps the model on screen and says where.
    let broken = dir.join("broken.wgsl");
    std::fs::write(&broken, "fn shade( {").unwrap();
    h.input_mut().dropped_files.push(Arc::new(Dropped(broken)));
    h.run_steps(2);
    let error = h.state().error().map(str::to_string);
    let still = h.state().scene().user.as_ref().map(|u| u.model.hash);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(got, Some(want), "the dropped file is not watched");
    assert_eq!(still, Some(want));
    assert!(
        error
            .as_deref()
            .is_some_and(|e| e.contains("broken.wgsl:1:")),
        "{error:?}"
    );
}
