//! A lost GPU device gives a message and no panic: the whole app on its own
//! device, which the test destroys (wgpu reports that as a loss, as it does
//! a driver reset). The relaunch itself is the real viewer's policy
//! (`recovering_from_lost_devices`) and is not run here; its command line is
//! unit-tested in `src/app/recover.rs`.

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use phong_lab::app::PhongApp;
use phong_lab::scene::Scene;

#[test]
fn a_lost_device_shows_a_message_and_the_app_lives_on() {
    let mut setup = egui_kittest::wgpu::default_wgpu_setup();
    phong_lab::app::configure_wgpu(&mut setup);
    let rs = egui_kittest::wgpu::create_render_state(
        setup,
        eframe::egui_wgpu::RendererOptions::PREDICTABLE,
    );
    let device = rs.device.clone();
    let mut h = Harness::builder()
        .with_size(egui::vec2(800.0, 600.0))
        .renderer(egui_kittest::wgpu::WgpuTestRenderer::from_render_state(rs))
        .build_eframe(|cc| PhongApp::new(cc, Scene::seed()).expect("the app starts"));
    h.run_steps(3);
    assert!(h.state().device_lost().is_none());
    device.destroy();
    // wgpu reports the loss from its next poll, once the queue is empty.
    let _ = device.poll(wgpu::PollType::Wait {
        submission_index: None,
        timeout: Some(std::time::Duration::from_secs(10)),
    });
    h.run_steps(3);
    let reason = h.state().device_lost().expect("the loss is reported");
    assert!(!reason.is_empty());
    assert!(h.query_by_label("The GPU device was lost").is_some());
    // The message names the scene's link, which a restart opens.
    assert!(h.query_by_label_contains("#v1").is_some());
}
