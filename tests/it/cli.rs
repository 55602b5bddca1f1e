//! `phong-lab render` end to end: good input writes a PNG; bad input fails
//! with a one-line error naming the flag, and never panics.

use std::process::Command;

use crate::common::phong_lab;

#[test]
fn render_writes_a_png_of_the_requested_size() {
    let dir = std::env::temp_dir().join(format!("phong-lab-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("seed.png");
    let o = phong_lab(&[
        "render",
        "--scene",
        "seed",
        "--shading",
        "gouraud",
        "--size",
        "320x200",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (320, 200));
    // The torus is there: the centre row crosses it, the corner is background.
    let rgb = img.to_rgb8();
    assert_eq!(rgb.get_pixel(0, 0).0, [0, 0, 0]);
    assert!(rgb.rows().nth(100).unwrap().any(|p| p[2] > 100));
}

#[test]
fn bad_flags_fail_with_a_message_naming_the_flag() {
    let cases: &[(&[&str], &str)] = &[
        (&["--scene", "teapot"], "--scene"),
        (&["--size", "640"], "--size"),
        (&["--size", "0x480"], "--size"),
        (&["--size", "100000x100000"], "--size"),
        (&["--size", "axb"], "--size"),
        (&["--ka", "nan,0,0"], "--ka"),
        (&["--kd", "inf,0,0"], "--kd"),
        (&["--ks", "-1,0,0"], "--ks"),
        (&["--ks", "1,1"], "--ks"),
        (&["--n", "nan"], "--n"),
        (&["--n", "-3"], "--n"),
        (&["--n", "1e9"], "--n"),
        (&["--ia", "0,0,inf"], "--ia"),
        (&["--light-pos", "nan,0,0"], "--light-pos"),
        (&["--light-color", "-0.5,0,0"], "--light-color"),
        (&["--segments", "1"], "--segments"),
        (&["--segments", "99999"], "--segments"),
        (&["--shading", "toon"], "--shading"),
        (&["--light-kind", "spot"], "--light-kind"),
        (
            &["--light-kind", "directional", "--light-pos", "0,0,0"],
            "--light-pos",
        ),
        (&["--point-light", "1,2"], "--point-light"),
        (&["--point-light", "0,0,nan"], "--point-light"),
        (&["--point-light", "1,2,3@-1,0,0"], "--point-light"),
        (&["--dir-light", "0,0,0"], "--dir-light"),
        (&["--dir-light", "1,1,inf"], "--dir-light"),
        (&["--attenuation", "1"], "--attenuation"),
        (&["--attenuation=-1,0"], "--attenuation"),
        (&["--attenuation", "nan,0"], "--attenuation"),
        (&["--scene", "missing.glb"], "--scene"),
        (
            &["--scene", "tests/gltf_invalid/nan_position.gltf"],
            "--scene",
        ),
        (
            &["--gltf-scene", "3", "--scene", "assets/Box.glb"],
            "--gltf-scene",
        ),
        (&["--out", "/tmp/a.png", "--out", "/tmp/b.png"], "--out"),
        // Negative values once got clap's "unexpected argument '-1'".
        (&["--size", "-1x480"], "--size"),
        (&["--size", "-640"], "--size"),
        (&["--segments", "-1"], "--segments"),
        (&["--attenuation", "-1,0"], "--attenuation"),
        (
            &["--gltf-scene", "-1", "--scene", "assets/Box.glb"],
            "--gltf-scene",
        ),
    ];
    for (args, flag) in cases {
        let mut all = vec!["render"];
        all.extend_from_slice(args);
        let o = phong_lab(&all);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
        let first = err.lines().next().unwrap_or_default();
        assert!(
            first.starts_with("error:") && first.contains(flag),
            "{args:?}: {first}"
        );
    }
}

#[test]
fn an_error_says_its_cause_once() {
    // The error types write their cause into their message and expose it as
    // the source too: printed as a chain, it came out twice.
    let o = phong_lab(&["render", "--scene", "tests/gltf_invalid/nan_position.gltf"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.matches("vertex 1 is NaN or Inf").count(), 1, "{err}");
    let o = phong_lab(&[
        "render",
        "--light-kind",
        "directional",
        "--light-pos",
        "0,0,0",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.matches("has no length").count(), 1, "{err}");
    // A cause that adds something still shows: the OS error under --out.
    let o = phong_lab(&["render", "--size", "8x8", "--out", "/nonexistent-dir/a.png"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--out") && err.contains("No such file"),
        "{err}"
    );
}

#[test]
fn a_negative_budget_names_its_flag() {
    let o = phong_lab(&["bench", "--budget", "-1"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("--budget"), "{err}");
}

#[test]
fn large_finite_light_directions_are_directions() {
    // Their squared length overflows f32; they were refused as "no length".
    let out = std::env::temp_dir().join(format!("phong-lab-dir-{}.png", std::process::id()));
    let o = phong_lab(&[
        "render",
        "--dir-light",
        "3e20,-1e20,2e20",
        "--light-kind",
        "directional",
        "--light-pos",
        "1e30,1e30,0",
        "--size",
        "64x48",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_file(out);
}

#[test]
fn sixteen_lights_render_and_seventeen_are_refused() {
    let dir = std::env::temp_dir().join(format!("phong-lab-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("lights.png");
    let out = out.to_str().unwrap();
    // The seed's light plus 15 more is 16, the maximum.
    let mut args = vec!["render", "--size", "64x48", "--out", out];
    args.extend(std::iter::repeat_n(["--point-light", "1,1,1"], 15).flatten());
    let o = phong_lab(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    args.extend(["--dir-light", "0,1,0"]);
    let o = phong_lab(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("17 lights"), "{err}");
}

#[test]
fn bench_and_shader_flags_are_checked() {
    for (args, flag) in [
        (&["bench", "--budget", "0"][..], "--budget"),
        (&["bench", "--budget", "nan"], "--budget"),
        (&["bench", "--budget", "300"], "--budget"),
        (&["bench", "--load", "missing.glb"], "missing.glb"),
        (&["shader", "--emit", "bogus"], "--emit"),
        (&["shader", "--ks", "inf,0,0"], "--ks"),
    ] {
        let o = phong_lab(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        let first = err.lines().next().unwrap_or_default();
        assert!(
            first.starts_with("error:") && first.contains(flag),
            "{args:?}: {first}"
        );
    }
}

#[test]
fn an_unwritable_output_path_is_an_error_not_a_panic() {
    let o = phong_lab(&["render", "--out", "/nonexistent-dir/x.png"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(err.contains("--out") && !err.contains("panicked"), "{err}");
}

#[test]
fn no_adapter_is_a_clear_error_naming_wgpu_backend() {
    // Metal does not exist on Linux (nor DX12), so no adapter can be found.
    let backend = if cfg!(target_os = "macos") {
        "dx12"
    } else {
        "metal"
    };
    let o = Command::new(env!("CARGO_BIN_EXE_phong-lab"))
        .args(["render", "--out", "/dev/null"])
        .env("WGPU_BACKEND", backend)
        .env("RUST_LOG", "off")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("WGPU_BACKEND") && err.contains("mesa-vulkan-drivers"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn shader_command_prints_the_specialized_variant() {
    let glsl = |extra: &[&str]| {
        let mut args = vec![
            "shader",
            "--scene",
            "seed",
            "--shading",
            "phong",
            "--emit",
            "glsl",
            "--stage",
            "fragment",
        ];
        args.extend_from_slice(extra);
        let o = phong_lab(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        String::from_utf8(o.stdout).unwrap()
    };
    let diffuse_only = glsl(&["--ks", "0,0,0"]);
    assert!(
        diffuse_only.contains("// key: phong 1p+0d [AD]"),
        "{diffuse_only}"
    );
    assert!(!diffuse_only.contains("pow("));
    let seed = glsl(&[]);
    assert!(seed.contains("[ADS]") && seed.contains("pow("));
    // --specular blinn: the key says so, and the variant has no reflect().
    let blinn = glsl(&["--specular", "blinn"]);
    assert!(blinn.contains("[ADS] blinn"), "{blinn}");
    assert!(!blinn.contains("reflect(") && seed.contains("reflect("));
    let o = phong_lab(&["render", "--specular", "cook-torrance"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("--specular"), "{err}");
    for emit in ["wgsl", "spirv-asm"] {
        let o = phong_lab(&["shader", "--emit", emit]);
        assert!(o.status.success());
        let text = String::from_utf8(o.stdout).unwrap();
        assert!(text.contains("fs_phong"), "{emit}");
    }
}

/// `shader --emit uniforms`: the uniform block the shader reads, as hex, for
/// the target's aspect; what tests/web/frame_compare.mjs uploads.
#[test]
fn shader_emits_the_uniform_block_for_the_target_s_aspect() {
    use phong_lab::render::uniforms::FrameUniforms;
    let block = |size: &str| {
        let o = phong_lab(&["shader", "--emit", "uniforms", "--size", size]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = String::from_utf8(o.stdout).unwrap();
        let hex: String = text.lines().filter(|l| !l.starts_with("//")).collect();
        (0..hex.len() / 2)
            .map(|i| u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).unwrap())
            .collect::<Vec<u8>>()
    };
    let scene = phong_lab::scene::Scene::seed();
    for (size, w, h) in [("640x480", 640, 480), ("800x400", 800, 400)] {
        let want = FrameUniforms::new(&scene, w, h);
        assert_eq!(block(size), bytemuck::bytes_of(&want), "{size}");
    }
    assert_ne!(
        block("640x480"),
        block("800x400"),
        "the aspect is in the projection"
    );
}

#[test]
fn bench_refuses_a_textured_scene_by_name() {
    // The f64 references do not sample textures: the bench says so and
    // names the way round (file colours off), instead of reporting errors
    // against an untextured reference.
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/gltf_textured/checker.glb"
    );
    let out = phong_lab(&["bench", "--quick", "--scene", scene]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        err.contains("does not sample textures") && err.contains("--no-vertex-colors"),
        "{err}"
    );
}

#[test]
fn a_file_s_load_notes_are_printed() {
    // Three materials, the third with a second texture that phong-lab
    // leaves out: `render` says so on stderr, as the panel does, and renders.
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/gltf_textured/three_materials.glb"
    );
    let out_png = std::env::temp_dir().join(format!("phong-lab-notes-{}.png", std::process::id()));
    let out = phong_lab(&[
        "render",
        "--scene",
        scene,
        "--size",
        "32x32",
        "--out",
        out_png.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    let _ = std::fs::remove_file(&out_png);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("note: ")
            && err.contains("three_materials.glb")
            && err.contains("1 primitive(s) use another"),
        "{err}"
    );
}
