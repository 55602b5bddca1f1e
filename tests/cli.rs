//! `phong-lab render` end to end: good input writes a PNG; bad input fails
//! with a one-line error naming the flag, and never panics.

use std::process::Command;

fn phong_lab(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_phong-lab"))
        .args(args)
        .env("RUST_LOG", "off")
        .output()
        .expect("run phong-lab")
}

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
    for emit in ["wgsl", "spirv-asm"] {
        let o = phong_lab(&["shader", "--emit", emit]);
        assert!(o.status.success());
        let text = String::from_utf8(o.stdout).unwrap();
        assert!(text.contains("fs_phong"), "{emit}");
    }
}
