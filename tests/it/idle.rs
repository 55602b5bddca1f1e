//! Idle means idle: the whole app (egui_kittest's eframe harness, with its
//! wgpu renderer on lavapipe) asks for no repaint when nothing happens, and
//! for one at the plot's bounded interval while the Accuracy section is open.
//! These are the requested repaint delays, not measured rates.

use std::time::Duration;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use phong_lab::app::{PLOT_INTERVAL, PhongApp};
use phong_lab::scene::Scene;

/// The whole viewer on the seed, on its own device description (timestamps
/// where the adapter has them), in a 1000×700 window.
fn viewer() -> Harness<'static, PhongApp> {
    let mut setup = egui_kittest::wgpu::default_wgpu_setup();
    phong_lab::app::configure_wgpu(&mut setup);
    Harness::builder()
        .with_size(egui::vec2(1000.0, 700.0))
        .wgpu_setup(setup)
        .build_eframe(|cc| PhongApp::new(cc, Scene::seed()).expect("the app starts"))
}

fn repaint_delay(harness: &Harness<'_, PhongApp>) -> Duration {
    harness.output().viewport_output[&egui::ViewportId::ROOT].repaint_delay
}

/// Steps until the app has asked for no immediate repaint on several
/// frames in a row: the variants built ahead on worker threads each wake it
/// once when they finish, and then it must settle.
fn settle(harness: &mut Harness<'_, PhongApp>) -> Duration {
    let mut quiet = 0;
    for _ in 0..200 {
        harness.step();
        let delay = repaint_delay(harness);
        quiet = if delay.is_zero() { 0 } else { quiet + 1 };
        if quiet >= 5 {
            return delay;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    panic!(
        "the app never stopped asking for immediate repaints: {:?}",
        harness.ctx.repaint_causes()
    );
}

#[test]
fn an_untouched_viewer_asks_for_no_repaint_and_the_open_plot_for_a_bounded_one() {
    let mut harness = viewer();
    let idle = settle(&mut harness);
    assert_eq!(
        idle,
        Duration::MAX,
        "nothing pending, yet a repaint in {idle:?}"
    );

    harness.get_by_label("Accuracy").click_accesskit();
    let open = settle(&mut harness);
    // The plot needs frames only where the adapter has timestamps; lavapipe has them.
    // The interval itself, not a loop: the delay egui reports is what is
    // left of it, so it lies between half of it and all of it.
    assert!(
        open <= PLOT_INTERVAL && open >= PLOT_INTERVAL / 2,
        "with the plot shown, the next frame should come in about {PLOT_INTERVAL:?}, not {open:?}"
    );

    harness.get_by_label("Accuracy").click_accesskit();
    let closed = settle(&mut harness);
    assert_eq!(
        closed,
        Duration::MAX,
        "closing the section must stop the repaints"
    );
}

/// "Measure this scene" runs on a worker thread: frames keep coming while it
/// runs (the progress bar is drawn part-way), it ends with a plot, and
/// "auto" then picks from it.
#[test]
fn measure_this_scene_runs_beside_the_ui_and_auto_picks_from_it() {
    let mut harness = viewer();
    settle(&mut harness);
    harness.get_by_label("Accuracy").click_accesskit();
    settle(&mut harness);
    // Below the panel's fold: clicked through accesskit, as a screen reader would.
    harness.get_by_label("Measure this scene").click_accesskit();
    let mut saw_progress = false;
    let mut done = false;
    for _ in 0..1200 {
        harness.step();
        if harness.query_by_label_contains("rows").is_some() {
            saw_progress = true;
        }
        if harness
            .query_by_label_contains("p99 error against GPU ms")
            .is_some()
        {
            done = true;
            break;
        }
        assert!(
            harness.query_by_label_contains("stopped").is_none(),
            "the measurement failed"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    assert!(done, "the measurement never finished");
    assert!(saw_progress, "no frame was drawn while the measurement ran");
    harness.get_by_label("auto").click_accesskit();
    harness.step();
    harness.step();
    assert!(
        harness.query_by_label_contains("auto: ").is_some(),
        "auto said nothing after a measurement"
    );
    assert!(
        harness
            .query_by_label_contains("measure this scene first")
            .is_none()
    );
}

/// The heat-map and the NaN overlay read back asynchronously: they arrive
/// a few frames after they are switched on, and once they have, the app is
/// as idle as with the section open (no read restarts until the scene changes).
#[test]
fn the_heat_map_and_the_overlay_arrive_without_blocking_and_the_app_then_waits() {
    let mut harness = viewer();
    settle(&mut harness);
    harness.get_by_label("Gouraud").click();
    harness.get_by_label("Accuracy").click_accesskit();
    settle(&mut harness);
    harness
        .get_by_label("NaN / out-of-range overlay")
        .click_accesskit();
    // The overlay first: the heat-map's readout, once shown, moves the
    // checkbox down within the frame of a click.
    harness.step();
    harness.get_by_label("vs Phong").click_accesskit();
    let mut arrived = false;
    for _ in 0..200 {
        harness.step();
        if harness.query_by_label_contains("error: mean").is_some()
            && harness
                .query_by_label_contains("pixels NaN, Inf or negative")
                .is_some()
        {
            arrived = true;
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(
        arrived,
        "the heat-map's and the overlay's readouts never came"
    );
    // Gouraud against Phong differs: the heat-map has something to show.
    let label = harness
        .query_by_label_contains("error: mean")
        .map(|n| format!("{n:?}"))
        .unwrap_or_default();
    assert!(!label.contains("error: mean 0.00, max 0.0"), "{label}");
    assert!(harness.query_by_label_contains("0 pixels NaN").is_some());
    let waiting = settle(&mut harness);
    assert!(
        waiting >= PLOT_INTERVAL / 2,
        "with both layers shown and nothing changing, the app should wait, not poll: {waiting:?}"
    );
}
