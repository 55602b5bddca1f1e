//! The seed scene in each scheme, against committed references.

use crate::common;

use phong_lab::scene::{Scene, Shading};

#[test]
fn seed_scene_in_each_scheme_matches_its_snapshot() {
    let ctx = common::gpu();
    for &shading in Shading::ALL {
        let mut scene = Scene::seed();
        scene.shading = shading;
        let image = common::render_rgba8(ctx, &scene, 640, 480);
        common::assert_snapshot(&format!("seed_{}", shading.name()), &image);
    }
}
