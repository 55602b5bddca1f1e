//! The whole state in a link and in a preset: exact round trips, compact
//! fragments, clear errors for bad ones, and the command line's `link`,
//! `--link`, `--preset` and camera flags.

use glam::{Mat4, Vec3};
use phong_lab::import::{self, Resources};
use phong_lab::model::{Lobe, Terms};
use phong_lab::scene::link::{decode, encode};
use phong_lab::scene::state::{ModelRef, State, StateError};
use phong_lab::scene::{Attenuation, Light, ModelChoice, Scene, Shading, assets};

use crate::common::phong_lab;

/// Every value of the panel changed, to floats that have no short decimal.
fn everything_changed() -> Scene {
    let mut s = Scene::with_model(ModelChoice::Torus { segments: 37 }).unwrap();
    s.shading = Shading::Flat;
    let m = &mut s.material;
    m.specular = Lobe::Blinn;
    m.ka = Vec3::new(0.1, 1.0 / 3.0, 7e-8);
    // 0.3 one ulp up, and the float just under 1000.
    m.kd = Vec3::new(
        0.2,
        f32::from_bits(0.3f32.to_bits() + 1),
        f32::from_bits(1000f32.to_bits() - 1),
    );
    m.ks = Vec3::new(f32::MIN_POSITIVE, 0.5, 2.0 / 3.0);
    m.shininess = 127.77777;
    s.ambient = Vec3::new(0.0, 0.123_456_79, 1.0);
    s.terms = Terms {
        ambient: false,
        diffuse: true,
        specular: true,
    };
    s.lights = vec![
        Light::point(Vec3::new(-20.5, 1e-3, 1e30), Vec3::new(0.7, 0.1, 0.0)),
        Light::directional(Vec3::new(0.0, -1.0, 1e-20), Vec3::ONE),
    ];
    s.lights[1].intensity = 0.333_333_34;
    s.attenuation = Attenuation::from_coefficients([0.01, 1e-5]);
    s.double_sided = true;
    s.vertex_colors = false;
    s.camera.eye = Vec3::new(3.3, -4.4, 25.000002);
    s.camera.target = Vec3::new(0.1, 0.2, -0.3);
    s.camera.fov_y_deg = 33.3;
    s.camera.near = 0.015;
    s.camera.far = 777.0;
    s.world_from_local = Mat4::from_scale(Vec3::new(-1.0, 0.5, 2.0));
    s
}

#[test]
fn a_link_round_trips_every_value_bit_for_bit() {
    let scene = everything_changed();
    let fragment = encode(&State::of(&scene));
    let back = decode(&fragment).unwrap().scene(None).unwrap();
    // Every value the state holds, compared bit for bit through the state.
    assert_eq!(State::of(&back), State::of(&scene), "{fragment}");
    let bits = |v: Vec3| v.to_array().map(f32::to_bits);
    assert_eq!(bits(back.material.kd), bits(scene.material.kd));
    assert_eq!(
        back.material.shininess.to_bits(),
        scene.material.shininess.to_bits()
    );
    assert_eq!(back.lights, scene.lights);
    assert_eq!(back.camera, scene.camera);
    assert_eq!(back.world_from_local, scene.world_from_local);
    assert_eq!(back.model(), ModelChoice::Torus { segments: 37 });
    // And through the preset, the same.
    let json = State::of(&scene).to_json();
    let from_json = State::from_json(&json).unwrap().scene(None).unwrap();
    assert_eq!(State::of(&from_json), State::of(&scene), "{json}");
}

#[test]
fn defaults_are_left_out_and_the_issue_s_example_is_short() {
    assert_eq!(encode(&State::of(&Scene::seed())), "v1");
    // "Gouraud, 8 segments, n = 128": only those three values.
    let mut s = Scene::with_model(ModelChoice::Sphere { segments: 8 }).unwrap();
    s.shading = Shading::Gouraud;
    s.material.shininess = 128.0;
    assert_eq!(encode(&State::of(&s)), "v1&m=sphere:8&sh=gouraud&n=128");
    // Values are not rounded to be short: 0.1 stays 0.1, 1/3 its 9 digits.
    let mut s = Scene::seed();
    s.material.ka = Vec3::new(0.1, 1.0 / 3.0, 0.85);
    assert_eq!(encode(&State::of(&s)), "v1&ka=0.1,0.33333334,0.85");
}

#[test]
fn bad_links_say_what_is_wrong_and_never_panic() {
    let cases: &[(&str, &str)] = &[
        ("", "does not start with a version"),
        ("sh=flat", "does not start with a version"),
        ("v2&sh=flat", "version 2"),
        ("v1&zz=1", "unknown key 'zz'"),
        ("v1&n=abc", "'n' is 'abc', not a number"),
        ("v1&n=1&n=2", "gives 'n' twice"),
        ("v1&ka=1,2", "three numbers"),
        ("v1&sh=cel", "flat, gouraud or phong"),
        ("v1&m=cube", "sphere:N"),
        ("v1&t=ADX", "letters A, D, S"),
        ("v1&l=q:1,2,3:1,1,1", "p|d:"),
        ("v1&ds=yes", "0 or 1"),
    ];
    for (link, want) in cases {
        let err = decode(link)
            .err()
            .unwrap_or_else(|| panic!("{link} decoded"))
            .to_string();
        assert!(err.contains(want), "{link}: expected '{want}', got '{err}'");
    }
    // Values that parse but are outside the scene's limits, named.
    let cases: &[(&str, &str)] = &[
        ("v1&n=NaN", "shininess"),
        ("v1&n=20000", "shininess"),
        ("v1&ka=-1,0,0", "k_a"),
        ("v1&m=sphere:1", "segment"),
        ("v1&fov=0", "camera"),
        ("v1&eye=0,0,0&tgt=0,0,0", "camera"),
        ("v1&clip=10,1", "camera"),
        ("v1&xf=1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,inf", "xf"),
    ];
    for (link, want) in cases {
        let err = decode(link)
            .and_then(|s| s.scene(None))
            .err()
            .unwrap_or_else(|| panic!("{link} was accepted"))
            .to_string();
        assert!(err.contains(want), "{link}: expected '{want}', got '{err}'");
    }
    // Mangled links of every kind: each decodes or fails, none panics.
    let good = encode(&State::of(&everything_changed()));
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    for _ in 0..2000 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let mut b = good.clone().into_bytes();
        let i = state as usize % b.len();
        match state % 3 {
            0 => b.truncate(i),
            1 => b[i] = b"&=:;,.-e0x%v"[(state >> 20) as usize % 12],
            _ => {
                b.remove(i);
            }
        }
        let text = String::from_utf8_lossy(&b);
        let _ = decode(&text).and_then(|s| s.scene(None));
    }
}

#[test]
fn a_link_names_a_built_in_model_or_the_user_s_file_by_size_and_hash() {
    let (_, spot) = assets::BUILTIN[1];
    let imported = import::load_bytes(spot, "spot", Resources::None, None).unwrap();
    let scene = Scene::from_import(imported);
    assert_eq!(
        ModelRef::of(&scene),
        ModelRef::Asset {
            index: 1,
            smoothed: false
        }
    );
    // A file that is not a built-in one: by its size and content.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/gltf_real/spot.quantize.glb"
    );
    let imported = import::load_file(std::path::Path::new(path), None).unwrap();
    let id = imported.source;
    let scene = Scene::from_import(imported);
    assert_eq!(ModelRef::of(&scene), ModelRef::File(id));
    let fragment = encode(&State::of(&scene));
    assert!(
        fragment.contains(&format!("m=file:{}:{:016x}", id.bytes, id.hash)),
        "{fragment}"
    );
    // An edited mesh can't travel.
    let mut edited = scene.clone();
    edited.set_mesh(scene.mesh().as_ref().clone(), None);
    assert_eq!(ModelRef::of(&edited), ModelRef::Edited);
    assert!(matches!(
        decode("v1&m=file:12:zz"),
        Err(StateError::BadValue { .. })
    ));
}

#[test]
fn the_command_line_prints_a_link_and_renders_from_it() {
    let o = phong_lab(&[
        "link",
        "--scene",
        "sphere",
        "--segments",
        "8",
        "--shading",
        "gouraud",
        "--n",
        "128",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let fragment = String::from_utf8(o.stdout).unwrap().trim().to_string();
    assert_eq!(fragment, "v1&m=sphere:8&sh=gouraud&n=128");
    // render --link and the same scene by flags give the same pixels.
    let dir = std::env::temp_dir().join(format!("phong-lab-link-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b) = (dir.join("link.png"), dir.join("flags.png"));
    let size = ["--size", "96x64"];
    let o = phong_lab(
        &[
            &["render", "--link", &fragment, "--out", a.to_str().unwrap()][..],
            &size,
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let flags = [
        "render",
        "--scene",
        "sphere",
        "--segments",
        "8",
        "--shading",
        "gouraud",
        "--n",
        "128",
    ];
    let o = phong_lab(&[&flags[..], &["--out", b.to_str().unwrap()], &size].concat());
    assert!(o.status.success());
    assert_eq!(
        image::open(&a).unwrap().to_rgba8(),
        image::open(&b).unwrap().to_rgba8()
    );
    // A preset of the same scene renders the same too.
    let o = phong_lab(&["link", "--json", "--link", &fragment]);
    let preset = dir.join("preset.json");
    std::fs::write(&preset, &o.stdout).unwrap();
    let c = dir.join("preset.png");
    let o = phong_lab(
        &[
            &[
                "render",
                "--preset",
                preset.to_str().unwrap(),
                "--out",
                c.to_str().unwrap(),
            ][..],
            &size,
        ]
        .concat(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        image::open(&a).unwrap().to_rgba8(),
        image::open(&c).unwrap().to_rgba8()
    );
    // The camera flags are part of the state.
    let o = phong_lab(&["link", "--camera-eye", "0,5,25", "--fov", "40"]);
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        "v1&eye=0,5,25&fov=40"
    );
}

#[test]
fn the_command_line_refuses_bad_links_and_mixing_with_flags() {
    for (args, want) in [
        (
            &["render", "--link", "v9&n=1"][..],
            "--link: the link is of version 9",
        ),
        (
            &["render", "--link", "v1&n=1", "--n", "2"][..],
            "cannot be used with",
        ),
        (&["render", "--fov", "0"][..], "--fov"),
        (
            &["render", "--link", "v1&m=file:10:ab"][..],
            "give that file with --scene FILE",
        ),
        (
            &["render", "--preset", "/nonexistent/p.json"][..],
            "--preset /nonexistent/p.json",
        ),
    ] {
        let o = phong_lab(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(want), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    // A link of a file given another file: it renders, with a warning.
    let spot = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/spot.glb");
    let out = std::env::temp_dir().join(format!("phong-lab-link-w-{}.png", std::process::id()));
    let o = phong_lab(&[
        "render",
        "--link",
        "v1&m=file:10:ab",
        "--scene",
        spot,
        "--size",
        "32x32",
        "--out",
        out.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success() && err.contains("is not the file the link was made with"),
        "{err}"
    );
}

/// `render --link "$(phong-lab link FLAGS)"` gives bit for bit the pixels of
/// `render FLAGS`, for flag sets that together cover every parameter.
#[test]
fn a_link_renders_exactly_as_the_flags_it_was_made_from() {
    let spot = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/spot.glb");
    let sets: &[&[&str]] = &[
        &[
            "--scene",
            "torus",
            "--segments",
            "20",
            "--shading",
            "flat",
            "--specular",
            "blinn",
        ],
        &[
            "--ka",
            "0.1,0.2,0.3",
            "--kd",
            "0.4,0.5,0.6",
            "--ks",
            "0.7,0.8,0.9",
            "--n",
            "33.3",
            "--ia",
            "0.05,0.1,0.2",
        ],
        &[
            "--light-pos",
            "5,6,7",
            "--light-color",
            "0.9,0.1,0.5",
            "--point-light",
            "1,2,3@0.2,0.2,0.2",
            "--dir-light",
            "0,1,1",
            "--attenuation",
            "0.01,0.001",
        ],
        &[
            "--no-ambient",
            "--no-specular",
            "--double-sided",
            "--light-kind",
            "directional",
            "--shading",
            "gouraud",
        ],
        &[
            "--camera-eye",
            "3,4,20",
            "--camera-target",
            "1,0,0",
            "--fov",
            "50",
            "--no-diffuse",
        ],
        &[
            "--scene",
            spot,
            "--no-vertex-colors",
            "--smooth-normals",
            "--shading",
            "gouraud",
        ],
    ];
    let dir = std::env::temp_dir().join(format!("phong-lab-linkset-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (i, flags) in sets.iter().enumerate() {
        let o = phong_lab(&[&["link"][..], flags].concat());
        assert!(
            o.status.success(),
            "{flags:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let link = String::from_utf8(o.stdout).unwrap().trim().to_string();
        let (a, b) = (
            dir.join(format!("{i}-link.png")),
            dir.join(format!("{i}-flags.png")),
        );
        let render = |args: &[&str], out: &std::path::Path| {
            let o = phong_lab(
                &[
                    &["render", "--size", "80x60", "--out", out.to_str().unwrap()][..],
                    args,
                ]
                .concat(),
            );
            assert!(
                o.status.success(),
                "{args:?}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            image::open(out).unwrap().to_rgba8()
        };
        let from_link = render(&["--link", &link], &a);
        let from_flags = render(flags, &b);
        assert!(
            from_link == from_flags,
            "{flags:?} → {link}: the pixels differ"
        );
    }
}

/// Every link today's main wrote still reads back the same scene. The links
/// in `data/links_7bd114b.json` were made with `phong-lab link` built from
/// 7bd114b (the last commit before the `State` hub), each with that build's
/// preset of it (`link --link L --json`) and its re-encoding (the same link:
/// they are written as that build writes them). Pinned: the state reads
/// back to the very same preset, and the scene it resolves to writes the
/// very same link.
#[test]
fn links_written_before_the_state_hub_read_back_the_same_scene() {
    use phong_lab::import::resolve::{GivenFile, resolve};
    let pins: serde_json::Value =
        serde_json::from_str(include_str!("data/links_7bd114b.json")).unwrap();
    let links = pins["links"].as_array().unwrap();
    assert!(links.len() >= 20, "the pinned set is whole");
    let file = || {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/gltf_real/spot.quantize.glb"
        );
        GivenFile::Loaded(import::load_file(std::path::Path::new(path), None).unwrap())
    };
    for pin in links {
        let link = pin["link"].as_str().unwrap();
        let state = decode(link).unwrap_or_else(|e| panic!("{link}: {e}"));
        let preset: serde_json::Value = serde_json::from_str(&state.to_json()).unwrap();
        assert_eq!(preset, pin["preset"], "{link}: the state");
        let given = matches!(state.model(), ModelRef::File(_)).then(file);
        let scene = resolve(&state, given, None)
            .unwrap_or_else(|e| panic!("{link}: {e}"))
            .scene;
        assert_eq!(encode(&State::of(&scene)), link, "the scene of {link}");
    }
}
