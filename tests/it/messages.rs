//! Messages that quote a link, a preset or a file (issue 24, items 13 and
//! 15 to 18), through the command line: each says what is wrong on one
//! line, without a control character, within a bounded length, and blames
//! only what the user gave. `phong-lab link` builds the scene as `render`
//! does and draws nothing, so these need no adapter.

use glam::{DVec3, Vec3};
use phong_lab::scene::Framing;
use phong_lab::scene::quote::MAX_VALUE_CHARS;
use serde_json::json;

use crate::common;

use crate::common::phong_lab;

/// A fresh folder under the system's temporary folder.
fn scratch(name: &str) -> std::path::PathBuf {
    common::scratch("messages", name)
}

/// What phong-lab wrote on stderr for `args`, which must fail without a panic.
fn refusal(args: &[&str]) -> String {
    let shown: String = args.join(" ").chars().take(100).collect();
    let o = phong_lab(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!o.status.success(), "{shown}: succeeded");
    assert!(!err.contains("panicked"), "{shown}: {err}");
    err
}

/// Whether `err` is one line with no control character in it: a raw LF or
/// CR in a quoted value would break it into two.
fn one_clean_line(err: &str) -> bool {
    let line = err.strip_suffix('\n').unwrap_or(err);
    !line.chars().any(char::is_control)
}

/// The longest refusal of a link, in characters: two quoted texts (key and
/// value) of at most `MAX_VALUE_CHARS` each plus the cut's note ("… (100000
/// bytes in all)", 23), at most 200 of fixed wording (the model's list of
/// forms is the longest, about 130 with its frame), and "error: --link: ".
const MAX_LINK_REFUSAL_CHARS: usize = 2 * (MAX_VALUE_CHARS + 23) + 200 + 15;

#[test]
fn the_issue_s_links_are_refused_on_one_clean_bounded_line() {
    // Items 15 and 16: clear screen, an OSC title-set and BEL reached the
    // terminal raw, and a 100 KB value was echoed whole.
    let long = "x".repeat(100_000);
    let links = [
        "v1&%1b[2J%1b]0;owned%07=1".to_string(),
        "v1&sh=%1b[31mred%1b[0m".to_string(),
        "v1&n=1%0d%0aerror: forged".to_string(),
        format!("v1&n={long}"),
        format!("v1&{long}=1"),
    ];
    for link in &links {
        let err = refusal(&["link", "--link", link.as_str()]);
        let shown: String = link.chars().take(40).collect();
        assert!(one_clean_line(&err), "{shown}: {err:?}");
        assert!(err.starts_with("error: --link: "), "{shown}: {err}");
        assert!(
            err.trim_end().chars().count() <= MAX_LINK_REFUSAL_CHARS,
            "{shown}: {} characters",
            err.chars().count()
        );
    }
}

#[test]
fn a_segment_count_past_u32_is_refused_not_wrapped() {
    // Item 13: `as u32` made sphere:4294967304 (2³² + 8) the 8-segment
    // sphere, and `link` printed `v1&m=sphere:8`.
    let err = refusal(&["link", "--link", "v1&m=sphere:4294967304"]);
    assert!(err.contains("4294967304 is outside 3..=2048"), "{err}");
}

#[test]
fn a_preset_s_errors_are_quoted_and_say_the_preset() {
    let dir = scratch("preset");
    let write = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    // Item 15: the JSON parser's message named the unknown key raw.
    let escapes = write(
        "escapes.json",
        r#"{"version": 1, "\u001b[2J\u001b]0;owned\u0007": 1}"#,
    );
    let err = refusal(&["link", "--preset", escapes.as_str()]);
    assert!(one_clean_line(&err), "{err:?}");
    assert!(err.contains("\\u{1b}[2J\\u{1b}]0;owned\\u{7}"), "{err}");
    // Item 18: "the link's 'xf' is 'Some([inf, 0.0, …])'".
    let inf = write(
        "inf.json",
        r#"{"version": 1, "transform": [1e300,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]}"#,
    );
    let err = refusal(&["link", "--preset", inf.as_str()]);
    assert!(
        err.contains("the preset's 'transform' is 'inf,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1'"),
        "{err}"
    );
    assert!(!err.contains("the link") && !err.contains("Some("), "{err}");
}

/// A `.glb` of one triangle spanning ±`s` in x and y (no normals, no
/// indices), with a point light at (0, 0, `s`) if `light`.
fn triangle_glb(s: f32, light: bool) -> Vec<u8> {
    let mut bin = Vec::new();
    for p in [[-s, -s, 0.0], [s, -s, 0.0], [0.0, s, 0.0]] {
        for c in p {
            bin.extend_from_slice(&c.to_le_bytes());
        }
    }
    let mut doc = json!({
        "asset": {"version": "2.0"},
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": [{"buffer": 0, "byteLength": bin.len()}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3,
            "type": "VEC3", "min": [-s, -s, 0.0], "max": [s, s, 0.0]}],
    });
    if light {
        doc["extensionsUsed"] = json!(["KHR_lights_punctual"]);
        doc["extensions"] = json!({"KHR_lights_punctual": {"lights": [{"type": "point"}]}});
        doc["nodes"] = json!([{"mesh": 0},
            {"translation": [0.0, 0.0, s], "extensions": {"KHR_lights_punctual": {"light": 0}}}]);
        doc["scenes"] = json!([{"nodes": [0, 1]}]);
    }
    common::glb(&serde_json::to_vec(&doc).unwrap(), &bin)
}

#[test]
fn a_huge_model_is_framed_in_f64_or_refused_by_its_extent() {
    // Item 17: at ±1e20, (hi − lo)² overflowed f32 and the NaN camera was
    // blamed on "--camera-eye/--camera-target/--fov" (a file with a light)
    // or on "the file's light 0's position" (a file without).
    let dir = scratch("huge");
    fn blames_a_flag(err: &str) -> bool {
        err.contains("--camera") || err.contains("light 0")
    }
    for light in [false, true] {
        let path = dir.join(format!("e20-{light}.glb"));
        std::fs::write(&path, triangle_glb(1e20, light)).unwrap();
        let o = phong_lab(&["link", "--scene", path.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(
            o.status.success() && !blames_a_flag(&err),
            "light {light}: {err}"
        );
    }
    // At ±1e30 the eye would stand 2.7e30 out, past MAX_COORDINATE (1e30):
    // refused, naming the model's extent and no flag.
    let path = dir.join("e30.glb");
    std::fs::write(&path, triangle_glb(1e30, false)).unwrap();
    let err = refusal(&["link", "--scene", path.to_str().unwrap()]);
    assert!(
        err.contains("the model's extent (-1e30,-1e30,0e0 to 1e30,1e30,0e0)"),
        "{err}"
    );
    assert!(!blames_a_flag(&err), "{err}");
}

#[test]
fn the_framing_keeps_the_seed_s_proportions() {
    // Worked out apart from the code: the seed sees its torus (outer radius
    // 10 + 3 = 13) from 25 on +Z, with near 0.004 and far 40 times that
    // distance, and its light at (−20, 10, 10); a box is seen the same way,
    // scaled by its half-diagonal over 13. The result rounds once from f64
    // to f32 (6e-8 relative), so 1e-6 is a margin and still catches any
    // change of proportion.
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs().max(1e-30);
    let close3 = |a: Vec3, b: DVec3| (0..3).all(|i| close(f64::from(a[i]), b[i]));
    for (lo, hi) in [
        (Vec3::new(-1.0, -2.0, -3.0), Vec3::new(4.0, 5.0, 6.0)),
        (Vec3::new(-1e20, -1e20, 0.0), Vec3::new(1e20, 1e20, 0.0)),
    ] {
        let f = Framing::of(Some((lo, hi))).unwrap();
        let (lo, hi) = (lo.as_dvec3(), hi.as_dvec3());
        let centre = (lo + hi) / 2.0;
        let d = hi - lo;
        let scale = (d.x * d.x + d.y * d.y + d.z * d.z).sqrt() / 2.0 / 13.0;
        assert!(close3(f.target, centre), "{f:?}");
        assert!(
            close3(f.eye, centre + DVec3::new(0.0, 0.0, 25.0 * scale)),
            "{f:?}"
        );
        assert!(close(f64::from(f.near), 0.004 * 25.0 * scale), "{f:?}");
        assert!(close(f64::from(f.far), 40.0 * 25.0 * scale), "{f:?}");
        let light = centre + DVec3::new(-20.0, 10.0, 10.0) * scale;
        assert!(close3(f.light, light), "{f:?}");
    }
}
