//! Hands and keyboards in the viewer (`app/input.rs`): the shortcuts, also
//! not while a text field has the keyboard, and touch as a touch screen
//! sends it: touch events, and pointer events for the first finger.

use crate::common;
use egui::{Event, Pos2, TouchDeviceId, TouchId, TouchPhase};
use egui_kittest::kittest::Queryable as _;
use phong_lab::app::input::SHORTCUTS;
use phong_lab::model::Lobe;
use phong_lab::scene::{Scene, Shading};

/// The middle of the viewport (the panel is on the left of the 1000-point window).
const MIDDLE: Pos2 = Pos2::new(650.0, 450.0);

#[test]
fn the_shortcuts_switch_what_they_say() {
    let mut h = common::viewer_on(Scene::seed());
    h.run();
    h.key_press(egui::Key::Num1);
    h.run_steps(8);
    assert_eq!(h.state().scene().shading, Shading::Flat);
    h.key_press(egui::Key::Num2);
    h.run_steps(8);
    assert_eq!(h.state().scene().shading, Shading::Gouraud);
    h.key_press(egui::Key::Num3);
    h.run_steps(8);
    assert_eq!(h.state().scene().shading, Shading::Phong);
    h.key_press(egui::Key::B);
    h.run_steps(8);
    assert_eq!(h.state().scene().material.specular, Lobe::Blinn);
    h.key_press(egui::Key::S);
    h.run_steps(8);
    assert!(h.state().view().split);
    h.key_press(egui::Key::H);
    h.run_steps(8);
    assert_ne!(
        h.state().view().heatmap,
        phong_lab::app::panel::HeatmapMode::Off
    );
    // ? shows the list, every shortcut in it by what it does.
    assert!(h.query_by_label("Keyboard shortcuts").is_none());
    h.key_press(egui::Key::Questionmark);
    h.run_steps(8);
    for s in SHORTCUTS {
        assert!(
            h.query_by_label(&s.action.describe()).is_some(),
            "the list lacks {:?}",
            s.action
        );
    }
}

#[test]
fn r_resets_the_camera_and_keys_with_ctrl_pass_through() {
    let mut h = common::viewer_on(Scene::seed());
    h.run();
    let home = h.state().scene().camera;
    h.drag_at(MIDDLE);
    h.run_steps(8);
    h.event(Event::PointerMoved(MIDDLE + egui::vec2(120.0, 40.0)));
    h.run_steps(8);
    h.drop_at(MIDDLE + egui::vec2(120.0, 40.0));
    h.run_steps(8);
    assert_ne!(h.state().scene().camera.eye, home.eye, "the drag orbits");
    // Ctrl+R is the browser's (reload): not a shortcut here.
    h.key_press_modifiers(egui::Modifiers::CTRL, egui::Key::R);
    h.run_steps(8);
    assert_ne!(h.state().scene().camera.eye, home.eye);
    h.key_press(egui::Key::R);
    h.run_steps(8);
    assert_eq!(h.state().scene().camera.eye, home.eye);
}

/// Typing a "2" into a text field types it: the scheme stays.
#[test]
fn no_shortcut_fires_while_a_text_field_has_the_keyboard() {
    let mut h = common::viewer_on(Scene::seed());
    h.run();
    let before = h.state().scene().shading;
    h.get_by_label("or a path").click();
    h.run_steps(8);
    h.event(Event::Text("2".into()));
    h.key_press(egui::Key::Num2);
    h.run_steps(8);
    assert_eq!(h.state().scene().shading, before);
    assert!(
        h.state().view().open_path.contains('2'),
        "{:?}",
        h.state().view().open_path
    );
}

fn touch(
    h: &egui_kittest::Harness<'_, phong_lab::app::PhongApp>,
    id: u64,
    phase: TouchPhase,
    pos: Pos2,
) {
    h.event(Event::Touch {
        device_id: TouchDeviceId(1),
        id: TouchId(id),
        phase,
        pos,
        force: None,
    });
}

/// The first finger is also the pointer, as a touch screen's platform sends it.
fn first_finger(
    h: &egui_kittest::Harness<'_, phong_lab::app::PhongApp>,
    phase: TouchPhase,
    pos: Pos2,
) {
    touch(h, 0, phase, pos);
    h.event(Event::PointerMoved(pos));
    if matches!(phase, TouchPhase::Start | TouchPhase::End) {
        h.event(Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed: phase == TouchPhase::Start,
            modifiers: egui::Modifiers::default(),
        });
    }
}

/// Two fingers in one event, as a touch screen sends a `touchmove`: both
/// touches, then the pointer, which follows the first, in one frame (the
/// harness gives each queued event a frame of its own, so they go straight
/// into the frame's input).
fn two_fingers(
    h: &mut egui_kittest::Harness<'_, phong_lab::app::PhongApp>,
    phase: TouchPhase,
    a: Pos2,
    b: Pos2,
) {
    let t = |id, pos| Event::Touch {
        device_id: TouchDeviceId(1),
        id: TouchId(id),
        phase,
        pos,
        force: None,
    };
    let events = &mut h.input_mut().events;
    events.extend([t(0, a), t(1, b), Event::PointerMoved(a)]);
    if matches!(phase, TouchPhase::Start | TouchPhase::End) {
        events.push(Event::PointerButton {
            pos: a,
            button: egui::PointerButton::Primary,
            pressed: phase == TouchPhase::Start,
            modifiers: egui::Modifiers::default(),
        });
    }
    h.step();
}

fn distance(s: &Scene) -> f32 {
    (s.camera.eye - s.camera.target).length()
}

#[test]
fn one_finger_orbits_two_pinch_and_pan_and_a_double_tap_resets() {
    // Frames 1/60 s apart, as a screen's: the harness's default quarter
    // second a frame would make a held finger a long press, and two taps too
    // slow for a double tap.
    let mut setup = egui_kittest::wgpu::default_wgpu_setup();
    phong_lab::app::configure_wgpu(&mut setup);
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::vec2(1000.0, 900.0))
        .with_step_dt(1.0 / 60.0)
        .wgpu_setup(setup)
        .build_eframe(|cc| {
            phong_lab::app::PhongApp::new(cc, Scene::seed()).expect("the app starts")
        });
    h.run();
    let home = h.state().scene().camera;
    // One finger: an orbit at the same distance.
    first_finger(&h, TouchPhase::Start, MIDDLE);
    h.step();
    for k in 1..=4 {
        first_finger(
            &h,
            TouchPhase::Move,
            MIDDLE + egui::vec2(30.0 * k as f32, 0.0),
        );
        h.step();
    }
    first_finger(&h, TouchPhase::End, MIDDLE + egui::vec2(120.0, 0.0));
    h.step();
    let orbited = h.state().scene().camera;
    assert_ne!(orbited.eye, home.eye, "one finger orbits");
    assert!((distance(h.state().scene()) - distance(&Scene::seed())).abs() < 1e-3);

    // Two fingers spreading apart about the middle: closer, no orbit, no pan.
    let (a, b) = (
        MIDDLE - egui::vec2(50.0, 0.0),
        MIDDLE + egui::vec2(50.0, 0.0),
    );
    two_fingers(&mut h, TouchPhase::Start, a, b);
    h.step();
    for k in 1..=5 {
        let d = egui::vec2(20.0 * k as f32, 0.0);
        two_fingers(&mut h, TouchPhase::Move, a - d, b + d);
        h.step();
    }
    let pinched = h.state().scene().camera;
    assert!(
        distance(h.state().scene()) < 0.8 * distance(&Scene::seed()),
        "the pinch zooms in"
    );
    assert!(
        (pinched.target - orbited.target).length() < 1e-3,
        "a pure pinch does not pan"
    );
    // The same two fingers dragged together: a pan (the target moves).
    let spread = egui::vec2(100.0, 0.0);
    for k in 1..=4 {
        let down = egui::vec2(0.0, 25.0 * k as f32);
        two_fingers(
            &mut h,
            TouchPhase::Move,
            a - spread + down,
            b + spread + down,
        );
        h.step();
    }
    two_fingers(&mut h, TouchPhase::End, a - spread, b + spread);
    h.step();
    assert!(
        (h.state().scene().camera.target - pinched.target).length() > 0.1,
        "two fingers pan"
    );

    // A double tap: back home.
    for _ in 0..2 {
        first_finger(&h, TouchPhase::Start, MIDDLE);
        first_finger(&h, TouchPhase::End, MIDDLE);
        h.step();
    }
    h.step();
    assert_eq!(
        h.state().scene().camera.eye,
        home.eye,
        "a double tap resets"
    );
}

/// What a desktop screen reader reads through AccessKit: every widget one
/// can act on in the panel, as the viewer starts, has a label that is not
/// empty (a slider's is its parameter's name, a text field's the label
/// beside it). The panel tests find widgets by these labels.
#[test]
fn every_widget_of_the_panel_has_a_label_a_screen_reader_reads() {
    use egui::accesskit::Role;
    use egui_kittest::kittest::NodeT as _;
    let mut h = common::viewer_on(Scene::seed());
    h.run();
    let acting = [
        Role::Button,
        Role::CheckBox,
        Role::Slider,
        Role::ComboBox,
        Role::TextInput,
        Role::MultilineTextInput,
        Role::SpinButton,
        Role::RadioButton,
        Role::Link,
    ];
    let mut seen = 0;
    let unlabelled: Vec<String> = h
        .root()
        .children_recursive()
        .filter(|n| acting.contains(&n.accesskit_node().role()))
        .inspect(|_| seen += 1)
        .filter(|n| {
            n.accesskit_node()
                .label()
                .is_none_or(|l| l.trim().is_empty())
        })
        .map(|n| {
            let a = n.accesskit_node();
            format!("{:?} (value {:?})", a.role(), a.value())
        })
        .collect();
    assert!(seen > 20, "only {seen} widgets in the tree");
    assert!(
        unlabelled.is_empty(),
        "{} unlabelled: {}",
        unlabelled.len(),
        unlabelled.join("; ")
    );
}

/// docs/viewer.md's table of keys holds every shortcut, by its key.
#[test]
fn the_viewer_docs_list_every_shortcut() {
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/viewer.md")).unwrap();
    let keys = &doc[doc.find("## Keys").expect("a Keys section")..];
    for s in SHORTCUTS {
        let label = phong_lab::app::input::key_label(s.key);
        assert!(
            keys.contains(&format!("`{label}`")),
            "docs/viewer.md's Keys lack `{label}`"
        );
    }
}
