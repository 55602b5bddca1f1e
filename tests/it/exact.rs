//! The exact check for work that must not move a pixel (issue "Flat should
//! be the cheapest scheme": packing varyings, moving work between stages).
//! The snapshots allow 1% of pixels off by 3 levels; this compares bit for
//! bit. It is a tool, not a gate, so it is ignored in the suite:
//!
//! ```sh
//! PHONG_LAB_EXACT_DIR=/tmp/exact cargo test --test it exact -- --ignored --nocapture   # before
//! # … the change …
//! PHONG_LAB_EXACT_DIR=/tmp/exact cargo test --test it exact -- --ignored --nocapture   # after
//! ```
//!
//! The first run writes the raw (unclamped f32) frame of the seed and of
//! every hard case in every scheme; a later run compares against them and
//! prints, per image, how many pixels moved, by how much in raw intensity
//! and in 8-bit levels.

use crate::common;
use phong_lab::scene::{Scene, Shading, hard_cases};

const SIZE: (u32, u32) = (320, 240);

#[test]
#[ignore = "a tool: run with PHONG_LAB_EXACT_DIR before and after a change"]
fn exact_frames_before_and_after() {
    let Some(dir) = std::env::var_os("PHONG_LAB_EXACT_DIR").map(std::path::PathBuf::from) else {
        panic!("set PHONG_LAB_EXACT_DIR to a folder");
    };
    std::fs::create_dir_all(&dir).unwrap();
    let mut scenes = vec![("seed".to_string(), Scene::seed())];
    for c in hard_cases::all() {
        scenes.push((c.name.replace(' ', "_"), (c.build)().unwrap()));
    }
    let (mut moved_images, mut total) = (0, 0);
    for (name, scene) in scenes {
        for &shading in Shading::ALL {
            let mut s = scene.clone();
            s.shading = shading;
            let frame = common::render_raw_f32(common::gpu(), &s, SIZE.0, SIZE.1);
            let bytes: Vec<u8> = frame
                .iter()
                .flatten()
                .flat_map(|v| v.to_le_bytes())
                .collect();
            let path = dir.join(format!("{name}-{}.f32", shading.name()));
            total += 1;
            let Ok(before) = std::fs::read(&path) else {
                std::fs::write(&path, &bytes).unwrap();
                continue;
            };
            let before: Vec<f32> = before
                .chunks(4)
                .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
                .collect();
            let after: Vec<f32> = frame.iter().flatten().copied().collect();
            let (mut pixels, mut worst, mut levels) = (0, 0f32, 0u8);
            for (a, b) in after.chunks(4).zip(before.chunks(4)) {
                if a.iter().zip(b).any(|(x, y)| x.to_bits() != y.to_bits()) {
                    pixels += 1;
                    for (x, y) in a.iter().zip(b).take(3) {
                        worst = worst.max((x - y).abs());
                        let l = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
                        levels = levels.max(l(*x).abs_diff(l(*y)));
                    }
                }
            }
            if pixels > 0 {
                moved_images += 1;
                eprintln!(
                    "{name} {}: {pixels} pixels moved, at most {worst:.2e} raw, {levels} levels",
                    shading.name()
                );
            }
        }
    }
    eprintln!("exact check: {moved_images} of {total} frames moved");
}
