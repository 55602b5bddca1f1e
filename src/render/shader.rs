//! The WGSL sources and their translation through naga.
//!
//! The reflection model (`shaders/lighting.wgsl`) is written once and
//! prepended to the interpolation entry points (`shaders/shading.wgsl`).

use crate::model::Lobe;
use crate::scene::Shading;

/// The reflection model.
pub const LIGHTING_WGSL: &str = include_str!("../../shaders/lighting.wgsl");
/// The interpolation schemes' entry points.
pub const SHADING_WGSL: &str = include_str!("../../shaders/shading.wgsl");
/// The probe variant's slots (`shaders/probe.wgsl`): 8 for the point,
/// 6 for each light.
pub const PROBE_SLOTS: u32 = 8 + 6 * MAX_LIGHTS as u32;
/// The probe variant's recording (feature PROBE).
pub const PROBE_WGSL: &str = include_str!("../../shaders/probe.wgsl");

/// The most lights one scene can have (the size of `Frame.lights`).
pub use super::validate::{ShaderError, Validated, validate};
pub use crate::scene::MAX_LIGHTS;

/// Everything a frame needs compiled: one pipeline per distinct key.
///
/// Derived from the scene by `Renderer::feature_key`; terms a scene does not
/// use are switched off here and so are absent from its shader. Each `bool`
/// is one row of [`FEATURES`], which says what it compiles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FeatureKey {
    /// The entry points.
    pub program: Program,
    /// Number of point lights.
    pub point_lights: u8,
    /// Number of directional lights.
    pub directional_lights: u8,
    /// The ambient term.
    pub ambient: bool,
    /// The diffuse term.
    pub diffuse: bool,
    /// The specular term.
    pub specular: bool,
    /// The specular lobe compiled in (the default one where `specular` is off).
    pub lobe: Lobe,
    /// Distance attenuation of point lights.
    pub attenuation: bool,
    /// Per-vertex colours multiply k_a and k_d.
    pub vertex_colors: bool,
    /// The base-colour texture's texel multiplies k_a and k_d (Gouraud:
    /// per fragment, on the interpolated ambient and diffuse sum).
    pub textured: bool,
    /// No culling; back faces are lit with the normal negated.
    pub double_sided: bool,
    /// The object transform mirrors (negative determinant): front faces wind clockwise.
    pub mirrored: bool,
    /// Write the raw intensities, unclamped (for float targets and the NaN checks).
    pub unclamped: bool,
    /// The user's own model in place of the lab's (`scene::user_model`).
    pub user: Option<UserKey>,
    /// The probe variant: the fragment returns one of its intermediates
    /// (`shaders/probe.wgsl`, `render::probe`), not its colour.
    pub probe: bool,
    /// The engine conventions and teaching mistakes (`model::conventions`).
    pub conventions: ConventionKey,
}

/// Which conventions a variant compiles in, one feature each.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct ConventionKey {
    /// Linear values encoded to sRGB on output.
    pub srgb_output: bool,
    /// Schlick's Fresnel on k_s.
    pub fresnel: bool,
    /// Physical point-light falloff in place of the classic attenuation.
    pub physical_falloff: bool,
    /// The mistake: the interpolated normal not renormalized.
    pub no_renormalize: bool,
    /// The mistake: normals by the model matrix, not its inverse transpose.
    pub model_matrix_normals: bool,
}

/// What a pipeline needs of a user's model: its spliced text (interned,
/// so the key stays `Copy`), whether it has its own ambient, its parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct UserKey {
    /// The renamed file and its prelude ([`crate::scene::user_model::UserModel::spliced`]).
    pub spliced: &'static str,
    /// The file defines `ambient`.
    pub ambient: bool,
    /// `fn user_set_params()`, which copies the sliders' uniforms into the
    /// file's parameters ([`crate::scene::user_model::UserModel::setter`]).
    pub setter: &'static str,
}

/// How the uber variant treats a feature.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Runtime {
    /// Resolved at the text level in every variant (the uber variant
    /// included): it changes inputs, outputs or bindings.
    Static,
    /// A bit of `Frame.counts.z`, which the uber variant tests at run time.
    Bit(u32),
    /// A condition on the uniforms, tested at run time by the uber variant.
    Condition(&'static str),
}

/// One compile-time feature: its WGSL name, how the uber variant treats it,
/// its mark in [`FeatureKey::describe`], and the key field that switches it.
pub struct Feature {
    /// The name `#if` and `#when` test in the WGSL.
    pub define: &'static str,
    /// Static, or the uber variant's runtime test.
    pub runtime: Runtime,
    /// Its mark in the one-line description ("A", " atten", …; "" for none).
    pub mark: &'static str,
    /// Whether `key` compiles it.
    pub on: fn(&FeatureKey) -> bool,
}

/// Every feature, in the order [`FeatureKey::describe`] writes them: the
/// one table the defines, the uber variant's runtime bits and conditions,
/// and the description come from. The lobe is not a row: it is a choice,
/// not a switch (see [`LOBE_SHIFT`]).
pub const FEATURES: &[Feature] = &[
    Feature {
        define: "POINT_LIGHTS",
        runtime: Runtime::Condition("frame.counts.x > 0u"),
        mark: "",
        on: |k| k.point_lights > 0,
    },
    Feature {
        define: "DIRECTIONAL_LIGHTS",
        runtime: Runtime::Condition("frame.counts.y > 0u"),
        mark: "",
        on: |k| k.directional_lights > 0,
    },
    Feature {
        define: "AMBIENT",
        runtime: Runtime::Bit(1),
        mark: "A",
        on: |k| k.ambient,
    },
    Feature {
        define: "DIFFUSE",
        runtime: Runtime::Bit(2),
        mark: "D",
        on: |k| k.diffuse,
    },
    Feature {
        define: "SPECULAR",
        runtime: Runtime::Bit(4),
        mark: "S",
        on: |k| k.specular,
    },
    Feature {
        define: "ATTENUATION",
        runtime: Runtime::Bit(8),
        mark: " atten",
        on: |k| k.attenuation && k.point_lights > 0,
    },
    Feature {
        define: "VERTEX_COLORS",
        runtime: Runtime::Static,
        mark: " vcol",
        on: |k| k.vertex_colors,
    },
    Feature {
        define: "TEXTURED",
        runtime: Runtime::Static,
        mark: " tex",
        on: |k| k.textured,
    },
    Feature {
        define: "DOUBLE_SIDED",
        runtime: Runtime::Static,
        mark: " 2-sided",
        on: |k| k.double_sided,
    },
    Feature {
        define: "USER_MODEL",
        runtime: Runtime::Static,
        mark: " user",
        on: |k| k.user.is_some(),
    },
    // No WGSL tests it: the pipeline's front face does.
    Feature {
        define: "MIRRORED",
        runtime: Runtime::Static,
        mark: " mirrored",
        on: |k| k.mirrored,
    },
    Feature {
        define: "UNCLAMPED",
        runtime: Runtime::Static,
        mark: " raw",
        on: |k| k.unclamped,
    },
    Feature {
        define: "PROBE",
        runtime: Runtime::Static,
        mark: " probe",
        on: |k| k.probe,
    },
    Feature {
        define: "SRGB_OUTPUT",
        runtime: Runtime::Static,
        mark: " srgb",
        on: |k| k.conventions.srgb_output,
    },
    Feature {
        define: "FRESNEL",
        runtime: Runtime::Static,
        mark: " fresnel",
        // The key has it only with a specular term (feature_key); the uber
        // variant, whose key clears the terms, keeps it.
        on: |k| k.conventions.fresnel,
    },
    Feature {
        define: "PHYSICAL_FALLOFF",
        runtime: Runtime::Static,
        mark: " 1/d²",
        // Only with point lights (feature_key); kept by the uber variant.
        on: |k| k.conventions.physical_falloff,
    },
    Feature {
        define: "NO_RENORMALIZE",
        runtime: Runtime::Static,
        mark: " mistake:no-renormalize",
        on: |k| k.conventions.no_renormalize,
    },
    Feature {
        define: "MODEL_MATRIX_NORMALS",
        runtime: Runtime::Static,
        mark: " mistake:model-matrix-normals",
        on: |k| k.conventions.model_matrix_normals,
    },
];

/// The lobe's index in [`Lobe::ALL`] sits in `Frame.counts.z` from this
/// bit up (four bits: [`crate::model::lobes::MAX_LOBES`]), for the uber
/// variant's switch.
pub const LOBE_SHIFT: u32 = 4;

impl Feature {
    /// The WGSL condition the uber variant tests, if it tests one.
    fn condition(&self) -> Option<String> {
        match self.runtime {
            Runtime::Static => None,
            Runtime::Bit(b) => Some(format!("(frame.counts.z & {b}u) != 0u")),
            Runtime::Condition(c) => Some(c.to_string()),
        }
    }
}

/// The table's row named `define`.
fn feature(define: &str) -> Option<&'static Feature> {
    FEATURES.iter().find(|f| f.define == define)
}

impl FeatureKey {
    /// The key for the seed scene's features under `program`.
    pub fn seed(program: Program) -> Self {
        FeatureKey {
            program,
            point_lights: 1,
            directional_lights: 0,
            ambient: true,
            diffuse: true,
            specular: true,
            lobe: Lobe::Phong,
            attenuation: false,
            vertex_colors: false,
            textured: false,
            double_sided: false,
            mirrored: false,
            unclamped: false,
            user: None,
            probe: false,
            conventions: ConventionKey::default(),
        }
    }

    /// The `#if` names this key defines.
    pub fn defines(&self) -> Vec<&'static str> {
        FEATURES
            .iter()
            .filter(|f| (f.on)(self))
            .map(|f| f.define)
            .collect()
    }

    /// `Frame.counts.z` for this key: the runtime bits of the features it
    /// switches on, and its lobe's index.
    pub fn runtime_flags(&self) -> u32 {
        let bits = FEATURES
            .iter()
            .filter(|f| (f.on)(self))
            .filter_map(|f| match f.runtime {
                Runtime::Bit(b) => Some(b),
                _ => None,
            })
            .fold(0, |a, b| a | b);
        bits | (self.lobe_index() << LOBE_SHIFT)
    }

    /// The lobe's index in [`Lobe::ALL`].
    fn lobe_index(&self) -> u32 {
        Lobe::ALL.iter().position(|&l| l == self.lobe).unwrap_or(0) as u32
    }

    /// A one-line description, e.g. for the variant inspector:
    /// `"phong 1p+0d [ADS] blinn atten"`.
    pub fn describe(&self) -> String {
        let scheme = match self.program {
            Program::Shaded(s) => s.name(),
            Program::Floor => "floor",
        };
        let marks = |short: bool| -> String {
            FEATURES
                .iter()
                .filter(|f| (f.on)(self) && (f.mark.len() == 1) == short)
                .map(|f| f.mark)
                .collect()
        };
        let lobe = if self.specular && self.lobe != Lobe::default() {
            format!(" {}", self.lobe.name())
        } else {
            String::new()
        };
        format!(
            "{scheme} {}p+{}d [{}]{lobe}{}",
            self.point_lights,
            self.directional_lights,
            marks(true),
            marks(false),
        )
    }
}

/// How the `#if` and `#when` directives are resolved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Specialization {
    /// Text level: unused code is removed.
    Specialized,
    /// One shader for every lighting configuration: `#when` blocks become
    /// runtime branches on the uniforms, and every lobe is compiled in
    /// behind a switch. The benchmark's baseline; scheme, vertex colours
    /// and double-sidedness stay static.
    Uber,
}

/// The signature every lobe's WGSL function has (`shaders/lobes/phong.wgsl`).
const LOBE_PARAMS: &str = "n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, n_dot_l: f32, shininess: f32";

/// The lobe files `key` needs and the `specular_lobe` function that calls
/// them: the key's one lobe, or, in the uber variant, every lobe behind a
/// switch on `Frame.counts.z`.
fn lobe_source(key: &FeatureKey, mode: Specialization) -> String {
    let call = |l: Lobe| format!("{}(n, v, l, n_dot_l, shininess)", l.wgsl_fn());
    let mut out = String::new();
    match mode {
        Specialization::Specialized if key.specular => {
            out.push_str(key.lobe.wgsl());
            out.push_str(&format!(
                "\nfn specular_lobe({LOBE_PARAMS}) -> f32 {{\n    return {};\n}}\n",
                call(key.lobe)
            ));
        }
        Specialization::Specialized => {}
        Specialization::Uber => {
            let mut arms = String::new();
            for (i, &l) in Lobe::ALL.iter().enumerate() {
                out.push_str(l.wgsl());
                out.push('\n');
                arms.push_str(&format!("        case {i}u: {{ c = {}; }}\n", call(l)));
            }
            out.push_str(&format!(
                "fn specular_lobe({LOBE_PARAMS}) -> f32 {{\n    var c = 0.0;\n    switch (frame.counts.z >> {LOBE_SHIFT}u) & 15u {{\n{arms}        default: {{}}\n    }}\n    return c;\n}}\n"
            ));
        }
    }
    out
}

/// The user's model spliced in, and the `phong_parts` that calls it per light.
fn user_source(user: &UserKey) -> String {
    let ambient = if user.ambient {
        "user_ambient(frame.ambient.rgb, m)"
    } else {
        "frame.ambient.rgb * m.ka"
    };
    format!(
        "{}\n{}\n{}",
        user.spliced,
        user.setter,
        USER_PARTS_WGSL.replace("USER_AMBIENT", ambient)
    )
}

/// The model at one surface point with the user's `shade` per light
/// (`shaders/user_parts.wgsl`; `USER_AMBIENT` is replaced).
const USER_PARTS_WGSL: &str = include_str!("../../shaders/user_parts.wgsl");

/// Validates `model` spliced into the lab's shader, in every scheme with a
/// point and a directional light (what naga checks only from a reachable
/// entry point: a derivative in Gouraud's vertex stage, say). The file was
/// validated on its own first ([`crate::scene::user_model::UserModel::new`]).
pub fn check_user(
    model: &crate::scene::user_model::UserModel,
) -> Result<(), crate::scene::user_model::ModelError> {
    let user = UserKey {
        spliced: model.spliced,
        ambient: model.has_ambient,
        setter: model.setter,
    };
    for &shading in Shading::ALL {
        let mut key = FeatureKey::seed(Program::Shaded(shading));
        key.directional_lights = 1;
        key.diffuse = false;
        key.specular = false;
        key.user = Some(user);
        let fail = |e: ShaderError| crate::scene::user_model::ModelError {
            file: crate::scene::quote::quote(&model.name),
            at: None,
            reason: format!("in the lab's shader under {}: {e}", shading.name()),
        };
        let src = compose(&key, Specialization::Specialized).map_err(fail)?;
        validate(&src).map_err(fail)?;
    }
    Ok(())
}

/// The WGSL for `key`: lighting.wgsl, its lobe files (or the user's model)
/// and shading.wgsl, specialized.
pub fn compose(key: &FeatureKey, mode: Specialization) -> Result<String, ShaderError> {
    let model = match &key.user {
        Some(user) => user_source(user),
        None => lobe_source(key, mode),
    };
    let probe = if key.probe {
        format!("{PROBE_WGSL}\n{}", key.lobe.cosine().wgsl())
    } else {
        String::new()
    };
    let raw = format!("{LIGHTING_WGSL}\n{model}\n{SHADING_WGSL}\n{probe}");
    let defines = key.defines();
    let text = preprocess(&raw, |name| defines.contains(&name), mode)?;
    let (text, points, directionals) = match mode {
        Specialization::Specialized => (
            unroll(
                &unroll(&text, "POINT_LIGHT_COUNT", key.point_lights),
                "DIRECTIONAL_LIGHT_COUNT",
                key.directional_lights,
            ),
            format!("{}u", key.point_lights),
            format!("{}u", key.directional_lights),
        ),
        Specialization::Uber => (
            text,
            "frame.counts.x".to_string(),
            "frame.counts.y".to_string(),
        ),
    };
    Ok(text
        .replace("POINT_LIGHT_COUNT", &points)
        .replace("DIRECTIONAL_LIGHT_COUNT", &directionals)
        .replace("PROBE_SLOTS", &format!("{}u", PROBE_SLOTS)))
}

/// Unrolls each light loop over `count_name`, whose count the specialized
/// variant knows: the loop
///
/// ```text
///     for (var i = 0u; i < POINT_LIGHT_COUNT; i++) {
///         BODY
///     }
/// ```
///
/// becomes `count` blocks `{ let i = 0u; BODY }`, `{ let i = 1u; BODY }`, …:
/// the same operations in the same order, with every light's index a
/// constant. A loop whose header is not alone on its line, or whose closing
/// brace is not at the header's indentation, is left as it is (unit tests
/// hold every loop of the shipped shaders to that shape). Software
/// rasterizers pay for a loop they cannot unroll: SwiftShader ran the
/// seed's Phong fragment shader in about 1.3 times the unrolled time
/// (10.4 against 7.9 ms a frame, docs/web.md).
fn unroll(text: &str, count_name: &str, count: u8) -> String {
    let header = format!("for (var i = 0u; i < {count_name}; i++) {{");
    let lines: Vec<&str> = text.lines().collect();
    let mut out = String::with_capacity(text.len());
    let mut at = 0;
    while at < lines.len() {
        let line = lines[at];
        let indent = &line[..line.len() - line.trim_start().len()];
        let close = format!("{indent}}}");
        let end = (line.trim() == header)
            .then(|| (at + 1..lines.len()).find(|&j| lines[j] == close))
            .flatten();
        let Some(end) = end else {
            out.push_str(line);
            out.push('\n');
            at += 1;
            continue;
        };
        for k in 0..count {
            out.push_str(&format!("{indent}{{\n{indent}    let i = {k}u;\n"));
            for body in &lines[at + 1..end] {
                out.push_str(body);
                out.push('\n');
            }
            out.push_str(&close);
            out.push('\n');
        }
        at = end + 1;
    }
    out
}

/// The seed scene's module, specialized: what most tests and tools validate.
pub fn source() -> String {
    compose(
        &FeatureKey::seed(Program::Shaded(Shading::Phong)),
        Specialization::Specialized,
    )
    .expect("the built-in shader's directives are balanced (tested)")
}

/// One open `#if` or `#when` block.
struct Block {
    /// Lines of this block are emitted.
    active: bool,
    /// The enclosing block was active.
    parent_active: bool,
    /// The condition held (text-level blocks).
    condition: bool,
    /// The block became a runtime `if` (a `#when` in the uber variant).
    runtime: bool,
    /// An `#else` was seen.
    in_else: bool,
}

/// Resolves the directives, each with one meaning:
///
/// - `#if NAME`: text level. Kept where the key defines NAME; the uber
///   variant also keeps every feature with a runtime test, so that its
///   `#when` branches have the code they call.
/// - `#when NAME`: a branch inside a function body, on a feature with a
///   runtime test ([`FEATURES`]). Text level in a specialized variant; an
///   `if` on the uniforms in the uber variant.
/// - `#else`, `#endif`: close either.
fn preprocess(
    src: &str,
    defined: impl Fn(&str) -> bool,
    mode: Specialization,
) -> Result<String, ShaderError> {
    let mut out = String::with_capacity(src.len());
    let mut stack: Vec<Block> = Vec::new();
    let bad = |line: usize, msg: &str| ShaderError::Parse(format!("line {}: {msg}", line + 1));
    let uber = mode == Specialization::Uber;
    for (i, line) in src.lines().enumerate() {
        let t = line.trim();
        let active = stack.last().is_none_or(|f| f.active);
        if let Some(name) = t.strip_prefix("#if ") {
            let name = name.trim();
            let row = feature(name).ok_or_else(|| bad(i, &format!("unknown feature {name}")))?;
            let condition = defined(name) || (uber && row.condition().is_some());
            stack.push(Block::text(active, condition));
        } else if let Some(name) = t.strip_prefix("#when ") {
            let name = name.trim();
            let cond = feature(name)
                .ok_or_else(|| bad(i, &format!("unknown feature {name}")))?
                .condition()
                .ok_or_else(|| {
                    bad(
                        i,
                        &format!("{name} is static: #when needs a runtime test; use #if"),
                    )
                })?;
            if uber {
                if active {
                    out.push_str(&format!("if {cond} {{\n"));
                }
                stack.push(Block::branch(active));
            } else {
                stack.push(Block::text(active, defined(name)));
            }
        } else if t == "#else" {
            let f = stack
                .last_mut()
                .ok_or_else(|| bad(i, "#else without #if"))?;
            if f.in_else {
                return Err(bad(i, "two #else in one #if"));
            }
            f.in_else = true;
            if f.runtime {
                if f.parent_active {
                    out.push_str("} else {\n");
                }
            } else {
                f.active = f.parent_active && !f.condition;
            }
        } else if t == "#endif" {
            let f = stack.pop().ok_or_else(|| bad(i, "#endif without #if"))?;
            if f.runtime && f.parent_active {
                out.push_str("}\n");
            }
        } else if t.starts_with('#') {
            return Err(bad(i, &format!("unknown directive {t}")));
        } else if active {
            out.push_str(line);
            out.push('\n');
        }
    }
    if !stack.is_empty() {
        return Err(ShaderError::Parse("#if without #endif".into()));
    }
    Ok(out)
}

impl Block {
    /// A text-level block under a parent that is (or is not) active.
    fn text(parent_active: bool, condition: bool) -> Self {
        Block {
            active: parent_active && condition,
            parent_active,
            condition,
            runtime: false,
            in_else: false,
        }
    }

    /// A runtime branch: both arms are emitted where the parent is.
    fn branch(parent_active: bool) -> Self {
        Block {
            active: parent_active,
            parent_active,
            condition: true,
            runtime: true,
            in_else: false,
        }
    }
}

/// Which entry points a pipeline uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Program {
    /// One of the interpolation schemes.
    Shaded(Shading),
    /// The benchmark's floor: a position-only vertex stage and a constant
    /// colour, on the same buffers and depth state as the scheme it is the
    /// floor of.
    Floor,
}

impl Program {
    /// Every program, for validation.
    pub const ALL: [Program; 4] = [
        Program::Shaded(Shading::Flat),
        Program::Shaded(Shading::Gouraud),
        Program::Shaded(Shading::Phong),
        Program::Floor,
    ];

    /// (vertex, fragment) entry point names.
    pub fn entry_points(self) -> (&'static str, &'static str) {
        match self {
            // Flat: the face's normal from the position's derivatives.
            Program::Shaded(Shading::Flat) => ("vs_flat", "fs_flat"),
            Program::Shaded(Shading::Phong) => ("vs_phong", "fs_phong"),
            Program::Shaded(Shading::Gouraud) => ("vs_gouraud", "fs_gouraud"),
            Program::Floor => ("vs_floor", "fs_floor"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(src: &str, defined: &[&str], mode: Specialization) -> Result<String, ShaderError> {
        preprocess(src, |n| defined.contains(&n), mode)
    }

    const BRANCH: &str = "fn f() {\n#when DIFFUSE\na();\n#else\nb();\n#endif\n}\n";

    #[test]
    fn when_is_text_level_when_specialized_and_a_branch_in_the_uber_variant() {
        let on = run(BRANCH, &["DIFFUSE"], Specialization::Specialized).unwrap();
        assert_eq!(on, "fn f() {\na();\n}\n");
        let off = run(BRANCH, &[], Specialization::Specialized).unwrap();
        assert_eq!(off, "fn f() {\nb();\n}\n");
        let uber = run(BRANCH, &[], Specialization::Uber).unwrap();
        assert_eq!(
            uber,
            "fn f() {\nif (frame.counts.z & 2u) != 0u {\na();\n} else {\nb();\n}\n}\n"
        );
    }

    #[test]
    fn if_is_text_level_in_every_variant() {
        // A static feature stays a text-level choice in the uber variant;
        // a runtime one is kept there (its branches need the code).
        let src = "#if TEXTURED\nt\n#endif\n#if SPECULAR\ns\n#endif\n";
        assert_eq!(run(src, &[], Specialization::Uber).unwrap(), "s\n");
        assert_eq!(
            run(src, &["TEXTURED"], Specialization::Specialized).unwrap(),
            "t\n"
        );
        // Nesting means the same at every depth.
        let nested = "fn f() {\n#if TEXTURED\n#when AMBIENT\na();\n#endif\n#endif\n}\n";
        assert_eq!(
            run(nested, &["TEXTURED"], Specialization::Uber).unwrap(),
            "fn f() {\nif (frame.counts.z & 1u) != 0u {\na();\n}\n}\n"
        );
        assert_eq!(
            run(nested, &[], Specialization::Uber).unwrap(),
            "fn f() {\n}\n"
        );
    }

    #[test]
    fn a_light_loop_unrolls_into_one_block_per_light_with_a_constant_index() {
        let src = "fn f() {\n    for (var i = 0u; i < POINT_LIGHT_COUNT; i++) {\n        a(i);\n    }\n    b();\n}\n";
        assert_eq!(
            unroll(src, "POINT_LIGHT_COUNT", 2),
            "fn f() {\n    {\n        let i = 0u;\n        a(i);\n    }\n    {\n        let i = 1u;\n        a(i);\n    }\n    b();\n}\n"
        );
        assert_eq!(
            unroll(src, "POINT_LIGHT_COUNT", 0),
            "fn f() {\n    b();\n}\n"
        );
        // Another count's loop, and a loop without its closing brace, stay.
        assert_eq!(unroll(src, "DIRECTIONAL_LIGHT_COUNT", 2), src);
        let open = "    for (var i = 0u; i < POINT_LIGHT_COUNT; i++) {\n  }\n";
        assert_eq!(unroll(open, "POINT_LIGHT_COUNT", 3), open);
    }

    #[test]
    fn every_shipped_light_loop_unrolls_and_the_variant_validates() {
        let model = crate::scene::user_model::UserModel::new(
            "phong.wgsl",
            include_str!("../../examples/models/phong.wgsl"),
        )
        .expect("the shipped model reads");
        let user = UserKey {
            spliced: model.spliced,
            ambient: model.has_ambient,
            setter: model.setter,
        };
        for (points, directionals) in [(1, 0), (0, 2), (3, 2)] {
            for program in [Shading::Flat, Shading::Gouraud, Shading::Phong].map(Program::Shaded) {
                for yours in [false, true] {
                    let mut key = FeatureKey::seed(program);
                    key.point_lights = points;
                    key.directional_lights = directionals;
                    key.user = yours.then_some(user);
                    let text = compose(&key, Specialization::Specialized).unwrap();
                    assert!(!text.contains("for (var i"), "{key:?}: a loop left");
                    let lets = text.matches("let i = ").count();
                    assert_eq!(lets, usize::from(points + directionals), "{key:?}");
                    validate(&text).unwrap_or_else(|e| panic!("{key:?}: {e}"));
                }
            }
        }
    }

    #[test]
    fn directives_that_mean_nothing_are_refused_by_name() {
        for (src, needle) in [
            ("#when TEXTURED\n#endif\n", "TEXTURED is static"),
            ("#if BLUE\n#endif\n", "unknown feature BLUE"),
            ("#when BLUE\n#endif\n", "unknown feature BLUE"),
            ("#endif\n", "#endif without #if"),
            ("#if AMBIENT\n", "#if without #endif"),
            ("#if AMBIENT\n#else\n#else\n#endif\n", "two #else"),
            ("#ifdef AMBIENT\n", "unknown directive"),
        ] {
            for mode in [Specialization::Specialized, Specialization::Uber] {
                let err = run(src, &[], mode).unwrap_err().to_string();
                assert!(err.contains(needle), "{src:?} {mode:?}: {err}");
            }
        }
    }

    #[test]
    fn the_runtime_flags_are_the_tables_bits_and_the_lobe_index() {
        let mut k = FeatureKey::seed(Program::Shaded(Shading::Phong));
        assert_eq!(k.runtime_flags(), 1 | 2 | 4);
        k.attenuation = true;
        k.lobe = Lobe::Blinn;
        assert_eq!(k.runtime_flags(), 1 | 2 | 4 | 8 | (1 << LOBE_SHIFT));
        assert_eq!(k.describe(), "phong 1p+0d [ADS] blinn atten");
    }
}
