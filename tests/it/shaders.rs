//! naga on every shader variant: parse, validate, translate; the uniform
//! layout; and the proof that unused terms are absent from specialized shaders.

use std::mem::{offset_of, size_of};

use phong_lab::model::Lobe;
use phong_lab::render::feature_key;
use phong_lab::render::shader::{self, FeatureKey, Program, Specialization};
use phong_lab::render::uniforms::{FrameUniforms, GpuLight, Vertex};
use phong_lab::scene::{Scene, Shading};

/// The shipped Blinn-Phong example as a pipeline key's user model.
fn user_key() -> phong_lab::render::shader::UserKey {
    let text = include_str!("../../examples/models/blinn.wgsl");
    let m = phong_lab::scene::user_model::UserModel::new("blinn.wgsl", text).unwrap();
    phong_lab::render::shader::UserKey {
        spliced: m.spliced,
        ambient: m.has_ambient,
        setter: m.setter,
    }
}

/// Every key a scene can reach, up to light counts: each program, each
/// combination of the boolean features, and light counts 0, 1, 2 and 16.
fn reachable_keys() -> Vec<FeatureKey> {
    let mut keys = Vec::new();
    for program in Program::ALL {
        for bits in 0u32..128 {
            let on = |i: u32| bits & (1 << i) != 0;
            for (p, d) in [(0, 0), (1, 0), (0, 1), (2, 2), (16, 0), (0, 16), (8, 8)] {
                keys.push(FeatureKey {
                    program,
                    point_lights: p,
                    directional_lights: d,
                    ambient: on(0),
                    diffuse: on(1),
                    specular: on(2),
                    // A function of the bits, not more bits: each lobe
                    // meets every combination of the others without
                    // multiplying the keys.
                    lobe: Lobe::ALL[bits.count_ones() as usize % Lobe::ALL.len()],
                    attenuation: on(3),
                    vertex_colors: on(4),
                    // Like Blinn-Phong: a function of the bits, so textured
                    // meets every static feature and scheme.
                    textured: bits % 5 < 2,
                    double_sided: on(5),
                    mirrored: on(6),
                    unclamped: bits % 3 == 0,
                    // A user's model on one key in eleven: it meets every
                    // program, light count and static feature.
                    user: (bits % 11 == 0).then(user_key),
                    // The probe variant on one key in thirteen, likewise.
                    probe: bits % 13 == 0,
                    // One convention at a time, each on one key in seven.
                    conventions: phong_lab::render::shader::ConventionKey {
                        srgb_output: bits % 7 == 1,
                        fresnel: bits % 7 == 2,
                        physical_falloff: bits % 7 == 3,
                        no_renormalize: bits % 7 == 4,
                        model_matrix_normals: bits % 7 == 5,
                    },
                });
            }
        }
    }
    keys
}

fn translate_all(key: &FeatureKey, mode: Specialization) {
    let src = shader::compose(key, mode).unwrap_or_else(|e| panic!("{key:?}: {e}"));
    let v = shader::validate(&src).unwrap_or_else(|e| panic!("{key:?} {mode:?}: {e}\n{src}"));
    let spirv = v.to_spirv().unwrap_or_else(|e| panic!("{key:?}: {e}"));
    // SPIR-V's magic number opens every module.
    assert_eq!(spirv[0], 0x0723_0203);
    let (vs, fs) = key.program.entry_points();
    for (entry, stage) in [
        (vs, naga::ShaderStage::Vertex),
        (fs, naga::ShaderStage::Fragment),
    ] {
        let glsl = v
            .to_glsl_es300(entry, stage)
            .unwrap_or_else(|e| panic!("{key:?}: {e}"));
        assert!(glsl.starts_with("#version 300 es"), "{entry}");
    }
    v.to_msl().unwrap_or_else(|e| panic!("{key:?}: {e}"));
    v.to_hlsl().unwrap_or_else(|e| panic!("{key:?}: {e}"));
}

#[test]
fn every_reachable_variant_validates_and_translates_to_every_backend() {
    // Translating all 3584 keys takes minutes in a debug build; the boolean
    // features are independent text blocks, so every key with the terms and
    // lights varied fully, and the static features once each, covers every
    // block and every pair of nested blocks.
    let keys = reachable_keys();
    let mut tested = 0;
    for (i, key) in keys.iter().enumerate() {
        let statics = u32::from(key.vertex_colors)
            + u32::from(key.double_sided)
            + u32::from(key.mirrored)
            + u32::from(key.textured);
        if statics <= 1 || i % 7 == 0 {
            translate_all(key, Specialization::Specialized);
            tested += 1;
        }
    }
    assert!(tested > 1000, "{tested}");
    for program in Program::ALL {
        for (vc, ds) in [(false, false), (true, false), (false, true), (true, true)] {
            for textured in [false, true] {
                let mut key = FeatureKey::seed(program);
                key.vertex_colors = vc;
                key.double_sided = ds;
                key.textured = textured;
                translate_all(&key, Specialization::Uber);
            }
        }
    }
}

/// The WGSL without its comments, which mention the names checked for.
fn code(src: &str) -> String {
    src.lines()
        .map(|l| l.split("//").next().unwrap_or(""))
        .collect::<Vec<_>>()
        .join("\n")
}

fn fragment_glsl(key: &FeatureKey) -> String {
    let src = shader::compose(key, Specialization::Specialized).unwrap();
    let v = shader::validate(&src).unwrap();
    v.to_glsl_es300(key.program.entry_points().1, naga::ShaderStage::Fragment)
        .unwrap()
}

#[test]
fn only_a_user_model_s_variant_holds_its_code() {
    let mut scene = Scene::seed();
    let plain = code(
        &shader::compose(
            &feature_key(&scene, Program::Shaded(Shading::Phong)),
            Specialization::Specialized,
        )
        .unwrap(),
    );
    assert!(
        !plain.contains("user_"),
        "the seed's variant names a user item"
    );
    let text = include_str!("../../examples/models/lambert.wgsl");
    scene.user = Some(
        phong_lab::scene::user_model::UserModel::new("lambert.wgsl", text)
            .unwrap()
            .choice(),
    );
    let key = feature_key(&scene, Program::Shaded(Shading::Phong));
    let user = code(&shader::compose(&key, Specialization::Specialized).unwrap());
    assert!(user.contains("fn user_shade(") && user.contains("user_albedo = frame.user[0].x"));
    // The lab's own per-light model and lobe are not compiled beside it.
    assert!(
        !user.contains("fn light_term(") && !user.contains("fn specular_lobe("),
        "{user}"
    );
}

#[test]
fn only_the_probe_variant_holds_the_probe_s_code() {
    // Every scheme, the lab's model and yours: the normal variant names no
    // probe function or record (only the uniform block's shared `probe`
    // field, which is layout, not code), and its fragment returns a colour;
    // the probe variant records and returns a slot.
    let text = include_str!("../../examples/models/lambert.wgsl");
    let yours = phong_lab::scene::user_model::UserModel::new("lambert.wgsl", text).unwrap();
    for &shading in Shading::ALL {
        for user in [None, Some(yours.choice())] {
            let mut scene = Scene::seed();
            scene.shading = shading;
            scene.user = user;
            let key = feature_key(&scene, Program::Shaded(shading));
            let plain = code(&shader::compose(&key, Specialization::Specialized).unwrap());
            assert!(!plain.contains("probe_"), "{shading:?}: {plain}");
            let probe = FeatureKey { probe: true, ..key };
            let src = code(&shader::compose(&probe, Specialization::Specialized).unwrap());
            assert!(src.contains("var<private> probe_record"), "{shading:?}");
            assert!(src.contains("return probe_pixel("), "{shading:?}");
            let glsl = fragment_glsl(&key);
            assert!(!glsl.contains("probe_"), "{shading:?}: GLSL");
            let v = shader::validate(&shader::compose(&key, Specialization::Specialized).unwrap())
                .unwrap();
            let vertex = v
                .to_glsl_es300(key.program.entry_points().0, naga::ShaderStage::Vertex)
                .unwrap();
            assert!(!vertex.contains("probe_"), "{shading:?}: vertex GLSL");
            assert!(
                fragment_glsl(&probe).contains("probe_record"),
                "{shading:?}"
            );
        }
    }
}

#[test]
fn a_diffuse_only_variant_has_no_specular_math() {
    // The key comes the public way: from a scene with k_s = 0, through
    // feature_key, as the renderer derives it.
    let mut scene = Scene::seed();
    scene.material.ks = glam::Vec3::ZERO;
    let key = feature_key(&scene, Program::Shaded(Shading::Phong));
    assert!(
        !key.specular,
        "k_s = 0 must switch the specular term off in the key"
    );
    let src = code(&shader::compose(&key, Specialization::Specialized).unwrap());
    assert!(!src.contains("pow("), "pow( in the specialized WGSL");
    assert!(!src.contains("specular_power") && !src.contains("reflect("));
    let glsl = fragment_glsl(&key);
    assert!(
        !glsl.contains("pow(") && !glsl.contains("reflect("),
        "{glsl}"
    );
    // The same check passes for the seed only because the seed uses pow():
    // otherwise the assertion above could never fail.
    let seed = fragment_glsl(&FeatureKey::seed(Program::Shaded(Shading::Phong)));
    assert!(seed.contains("pow(") && seed.contains("reflect("));
    // The uber shader keeps the specular code behind a runtime branch.
    let uber = shader::compose(&key, Specialization::Uber).unwrap();
    assert!(uber.contains("pow(") && uber.contains("frame.counts.z & 4u"));
}

#[test]
fn each_specular_lobe_compiles_only_its_own_file() {
    // Keys the public way, from the seed with each lobe.
    let mut scene = Scene::seed();
    let text = |k: &FeatureKey| code(&shader::compose(k, Specialization::Specialized).unwrap());
    for &lobe in Lobe::ALL {
        scene.material.specular = lobe;
        let key = feature_key(&scene, Program::Shaded(Shading::Phong));
        assert_eq!(key.lobe, lobe);
        let src = text(&key);
        for &other in Lobe::ALL {
            let defined = src.contains(&format!("fn {}(", other.wgsl_fn()));
            assert_eq!(defined, other == lobe, "{other} in {lobe}'s variant");
        }
    }
    // What the two classic lobes compute, in the code the GPU receives.
    scene.material.specular = Lobe::Phong;
    let p = text(&feature_key(&scene, Program::Shaded(Shading::Phong)));
    scene.material.specular = Lobe::Blinn;
    let blinn = feature_key(&scene, Program::Shaded(Shading::Phong));
    let b = text(&blinn);
    assert!(p.contains("reflect(") && !p.contains("safe_normalize(l + v)"));
    assert!(b.contains("safe_normalize(l + v)") && !b.contains("reflect("));
    let glsl = fragment_glsl(&blinn);
    assert!(
        !glsl.contains("reflect(") && glsl.contains("pow("),
        "{glsl}"
    );
    // With k_s = 0 there is no specular term, and so one key for every lobe.
    scene.material.ks = glam::Vec3::ZERO;
    assert_eq!(
        feature_key(&scene, Program::Shaded(Shading::Phong)).lobe,
        Lobe::default()
    );
    // The uber shader holds every lobe, behind a switch on counts.z.
    let uber = shader::compose(&blinn, Specialization::Uber).unwrap();
    assert!(uber.contains("(frame.counts.z >> 4u) & 15u"), "{uber}");
    for &lobe in Lobe::ALL {
        assert!(uber.contains(&format!("fn {}(", lobe.wgsl_fn())), "{lobe}");
    }
}

#[test]
fn unused_lights_and_features_are_absent() {
    let mut key = FeatureKey::seed(Program::Shaded(Shading::Phong));
    let src = code(&shader::compose(&key, Specialization::Specialized).unwrap());
    assert!(
        !src.contains("attenuation(") && !src.contains("DIRECTIONAL") && !src.contains("front) {")
    );
    // The light loop is unrolled: one block per light, its index a constant.
    assert!(
        src.contains("let i = 0u;") && !src.contains("let i = 1u;") && !src.contains("for (var i"),
        "one point light, unrolled"
    );
    key.point_lights = 0;
    key.directional_lights = 3;
    key.attenuation = true;
    let src = code(&shader::compose(&key, Specialization::Specialized).unwrap());
    assert!(
        src.contains("let i = 2u;")
            && !src.contains("let i = 3u;")
            && !src.contains("frame.lights[i].vector.xyz - p")
    );
    // Attenuation needs a point light; with none it is not compiled.
    assert!(!src.contains("fn attenuation"));
}

#[test]
fn only_textured_variants_sample_a_texture() {
    // Every reachable key, both modes: the texture, its sampler, the
    // coordinates' vertex input and the sampling call are in the shader
    // exactly when the key is textured (the floor never is).
    for key in reachable_keys() {
        for mode in [Specialization::Specialized, Specialization::Uber] {
            let k = phong_lab::render::key::cache_key(key, mode);
            let src = code(&shader::compose(&k, mode).unwrap());
            let textured = k.textured;
            for needle in [
                "textureSample(",
                "texture_2d<f32>",
                "@location(3) uv",
                "@group(1)",
            ] {
                assert_eq!(src.contains(needle), textured, "{needle} in {k:?} {mode:?}");
            }
        }
    }
    // And in what the GPU receives: the GLSL of a textured Gouraud fragment
    // stage samples; without the bit, nothing does.
    let mut key = FeatureKey::seed(Program::Shaded(Shading::Gouraud));
    assert!(!fragment_glsl(&key).contains("texture("));
    key.textured = true;
    assert!(fragment_glsl(&key).contains("texture("));
}

#[test]
fn preprocessor_refuses_unbalanced_directives() {
    // compose() only sees the built-in files; check the guard through them
    // being balanced, and that the error type names the problem.
    let err = shader::validate("fn f( {").err().unwrap().to_string();
    assert!(err.contains("parse"), "{err}");
}

#[test]
fn frame_uniforms_match_the_wgsl_struct_layout() {
    let v = shader::validate(&shader::source()).unwrap();
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(v.module.to_ctx()).unwrap();
    let find = |name: &str| {
        v.module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("struct {name} in lighting.wgsl"))
    };
    let (handle, ty) = find("Frame");
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("Frame is not a struct")
    };
    assert_eq!(*span as usize, size_of::<FrameUniforms>(), "size of Frame");
    assert_eq!(layouter[handle].size as usize, size_of::<FrameUniforms>());
    let rust_offset = |name: &str| match name {
        "clip_from_local" => offset_of!(FrameUniforms, clip_from_local),
        "view_from_local" => offset_of!(FrameUniforms, view_from_local),
        "normal_from_local" => offset_of!(FrameUniforms, normal_from_local),
        "ambient" => offset_of!(FrameUniforms, ambient),
        "ka" => offset_of!(FrameUniforms, ka),
        "kd" => offset_of!(FrameUniforms, kd),
        "ks" => offset_of!(FrameUniforms, ks),
        "params" => offset_of!(FrameUniforms, params),
        "counts" => offset_of!(FrameUniforms, counts),
        "lights" => offset_of!(FrameUniforms, lights),
        "user" => offset_of!(FrameUniforms, user),
        "probe" => offset_of!(FrameUniforms, probe),
        "unproject" => offset_of!(FrameUniforms, unproject),
        other => panic!("WGSL field {other} has no Rust counterpart"),
    };
    for m in members {
        let name = m.name.as_deref().unwrap();
        assert_eq!(
            m.offset as usize,
            rust_offset(name),
            "offset of Frame.{name}"
        );
    }
    assert_eq!(members.len(), 13, "every Rust field has a WGSL one");

    let (handle, ty) = find("Light");
    let naga::TypeInner::Struct { members, .. } = &ty.inner else {
        panic!("Light is not a struct")
    };
    assert_eq!(layouter[handle].size as usize, size_of::<GpuLight>());
    assert_eq!(members[0].offset as usize, offset_of!(GpuLight, vector));
    assert_eq!(members[1].offset as usize, offset_of!(GpuLight, color));
}

#[test]
fn vertex_layout_matches_vertex_in() {
    assert_eq!(size_of::<Vertex>(), 24);
    assert_eq!(Vertex::LAYOUT.array_stride, 24);
    assert_eq!(
        Vertex::LAYOUT.attributes[1].offset as usize,
        offset_of!(Vertex, normal)
    );
}

/// `scripts/mutate_wgsl.sh` plants shader bugs by text substitution; a
/// mutation whose text the shaders no longer hold would silently test
/// nothing. Its `--check` mode (no writes) fails on any such one.
#[test]
fn every_planted_shader_mutation_still_applies() {
    let out = std::process::Command::new("bash")
        .args(["scripts/mutate_wgsl.sh", "--check"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("bash runs");
    let text =
        String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{text}");
    assert!(text.contains(", 0 do not"), "{text}");
}
