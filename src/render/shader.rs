//! The WGSL sources and their translation through naga.
//!
//! The reflection model (`shaders/lighting.wgsl`) is written once and
//! prepended to the interpolation entry points (`shaders/shading.wgsl`).

use crate::scene::Shading;

/// The reflection model.
pub const LIGHTING_WGSL: &str = include_str!("../../shaders/lighting.wgsl");
/// The interpolation schemes' entry points.
pub const SHADING_WGSL: &str = include_str!("../../shaders/shading.wgsl");

/// The most lights one scene can have (the size of `Frame.lights`).
pub use crate::scene::MAX_LIGHTS;

/// Everything a frame needs compiled: one pipeline per distinct key.
///
/// Derived from the scene by `Renderer::feature_key`; terms a scene does not
/// use are switched off here and so are absent from its shader.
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
    /// The specular term is Blinn-Phong's N·H, not Phong's R·V.
    pub blinn: bool,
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
            blinn: false,
            attenuation: false,
            vertex_colors: false,
            textured: false,
            double_sided: false,
            mirrored: false,
            unclamped: false,
        }
    }

    /// The `#if` names this key defines.
    pub fn defines(&self) -> Vec<&'static str> {
        [
            (self.point_lights > 0, "POINT_LIGHTS"),
            (self.directional_lights > 0, "DIRECTIONAL_LIGHTS"),
            (self.ambient, "AMBIENT"),
            (self.diffuse, "DIFFUSE"),
            (self.specular, "SPECULAR"),
            (self.specular && self.blinn, "BLINN"),
            (self.attenuation && self.point_lights > 0, "ATTENUATION"),
            (self.vertex_colors, "VERTEX_COLORS"),
            (self.textured, "TEXTURED"),
            (self.double_sided, "DOUBLE_SIDED"),
            (self.unclamped, "UNCLAMPED"),
        ]
        .into_iter()
        .filter_map(|(on, name)| on.then_some(name))
        .collect()
    }

    /// A one-line description, e.g. for the variant inspector.
    pub fn describe(&self) -> String {
        let scheme = match self.program {
            Program::Shaded(s) => s.name(),
            Program::Floor => "floor",
        };
        let terms: String = [
            (self.ambient, 'A'),
            (self.diffuse, 'D'),
            (self.specular, 'S'),
        ]
        .into_iter()
        .filter_map(|(on, t)| on.then_some(t))
        .collect();
        let extra: String = [
            (self.specular && self.blinn, " blinn"),
            (self.attenuation, " atten"),
            (self.vertex_colors, " vcol"),
            (self.textured, " tex"),
            (self.double_sided, " 2-sided"),
            (self.mirrored, " mirrored"),
            (self.unclamped, " raw"),
        ]
        .into_iter()
        .filter_map(|(on, t)| on.then_some(t))
        .collect();
        format!(
            "{scheme} {}p+{}d [{terms}]{extra}",
            self.point_lights, self.directional_lights
        )
    }
}

/// How the `#if` directives are resolved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Specialization {
    /// Text level: unused code is removed.
    Specialized,
    /// One shader for every lighting configuration: the directives inside
    /// functions become runtime branches on the uniforms. The benchmark's
    /// baseline; scheme, vertex colours and double-sidedness stay static.
    Uber,
}

/// Names the uber variant turns into runtime branches, with their conditions.
fn runtime_condition(name: &str) -> Option<&'static str> {
    Some(match name {
        "AMBIENT" => "(frame.counts.z & 1u) != 0u",
        "DIFFUSE" => "(frame.counts.z & 2u) != 0u",
        "SPECULAR" => "(frame.counts.z & 4u) != 0u",
        "ATTENUATION" => "(frame.counts.z & 8u) != 0u",
        "BLINN" => "(frame.counts.z & 16u) != 0u",
        "POINT_LIGHTS" => "frame.counts.x > 0u",
        "DIRECTIONAL_LIGHTS" => "frame.counts.y > 0u",
        _ => return None,
    })
}

/// The WGSL for `key`: lighting.wgsl and shading.wgsl, specialized.
pub fn compose(key: &FeatureKey, mode: Specialization) -> Result<String, ShaderError> {
    let raw = format!("{LIGHTING_WGSL}\n{SHADING_WGSL}");
    let defines = key.defines();
    let text = preprocess(&raw, |name| defines.contains(&name), mode)?;
    let (points, directionals) = match mode {
        Specialization::Specialized => (
            format!("{}u", key.point_lights),
            format!("{}u", key.directional_lights),
        ),
        Specialization::Uber => ("frame.counts.x".to_string(), "frame.counts.y".to_string()),
    };
    Ok(text
        .replace("POINT_LIGHT_COUNT", &points)
        .replace("DIRECTIONAL_LIGHT_COUNT", &directionals))
}

/// The seed scene's module, specialized: what most tests and tools validate.
pub fn source() -> String {
    compose(
        &FeatureKey::seed(Program::Shaded(Shading::Phong)),
        Specialization::Specialized,
    )
    .expect("the built-in shader's directives are balanced (tested)")
}

struct Block {
    /// Lines of this block are emitted.
    active: bool,
    /// The enclosing block was active.
    parent_active: bool,
    /// The condition held.
    condition: bool,
    /// The block became a runtime `if`.
    runtime: bool,
    /// An `#else` was seen.
    in_else: bool,
}

/// Resolves `#if NAME`, `#else` and `#endif` lines (nesting allowed).
fn preprocess(
    src: &str,
    defined: impl Fn(&str) -> bool,
    mode: Specialization,
) -> Result<String, ShaderError> {
    let mut out = String::with_capacity(src.len());
    let mut stack: Vec<Block> = Vec::new();
    let mut depth: i32 = 0;
    let bad = |line: usize, msg: &str| ShaderError::Parse(format!("line {}: {msg}", line + 1));
    for (i, line) in src.lines().enumerate() {
        let t = line.trim();
        let active = stack.last().is_none_or(|f| f.active);
        if let Some(name) = t.strip_prefix("#if ") {
            let name = name.trim();
            let runtime = mode == Specialization::Uber && depth > 0 && active;
            match (runtime, runtime_condition(name)) {
                (true, Some(cond)) => {
                    out.push_str(&format!("if {cond} {{\n"));
                    stack.push(Block {
                        active,
                        parent_active: active,
                        condition: true,
                        runtime: true,
                        in_else: false,
                    });
                }
                _ => {
                    // The uber variant compiles every lighting feature in at the top level.
                    let condition = defined(name)
                        || (mode == Specialization::Uber && runtime_condition(name).is_some());
                    stack.push(Block {
                        active: active && condition,
                        parent_active: active,
                        condition,
                        runtime: false,
                        in_else: false,
                    });
                }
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
                out.push_str("} else {\n");
            } else {
                f.active = f.parent_active && !f.condition;
            }
        } else if t == "#endif" {
            let f = stack.pop().ok_or_else(|| bad(i, "#endif without #if"))?;
            if f.runtime {
                out.push_str("}\n");
            }
        } else if t.starts_with('#') {
            return Err(bad(i, &format!("unknown directive {t}")));
        } else if active {
            let code = line.split("//").next().unwrap_or("");
            depth += code.matches('{').count() as i32 - code.matches('}').count() as i32;
            out.push_str(line);
            out.push('\n');
        }
    }
    if !stack.is_empty() {
        return Err(ShaderError::Parse("#if without #endif".into()));
    }
    Ok(out)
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
            // Flat shading runs the per-fragment model on a mesh whose
            // vertices carry their face's normal.
            Program::Shaded(Shading::Flat) | Program::Shaded(Shading::Phong) => {
                ("vs_phong", "fs_phong")
            }
            Program::Shaded(Shading::Gouraud) => ("vs_gouraud", "fs_gouraud"),
            Program::Floor => ("vs_floor", "fs_floor"),
        }
    }
}

/// A parse or validation failure, with naga's own message.
#[derive(Debug, thiserror::Error)]
pub enum ShaderError {
    /// The WGSL does not parse.
    #[error("WGSL parse error:\n{0}")]
    Parse(String),
    /// The module does not validate.
    #[error("WGSL validation error:\n{0}")]
    Validate(String),
    /// A backend could not translate it.
    #[error("{backend} translation of {entry} failed: {message}")]
    Translate {
        /// The backend (spirv, glsl, ...).
        backend: &'static str,
        /// The entry point.
        entry: String,
        /// naga's message.
        message: String,
    },
}

/// A parsed and validated module.
pub struct Validated {
    /// The naga IR.
    pub module: naga::Module,
    /// Its validation info.
    pub info: naga::valid::ModuleInfo,
}

/// Parses and validates WGSL with every capability a backend might need.
pub fn validate(src: &str) -> Result<Validated, ShaderError> {
    let module =
        naga::front::wgsl::parse_str(src).map_err(|e| ShaderError::Parse(e.emit_to_string(src)))?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .map_err(|e| ShaderError::Validate(e.emit_to_string(src)))?;
    Ok(Validated { module, info })
}

impl Validated {
    /// SPIR-V words for the whole module.
    pub fn to_spirv(&self) -> Result<Vec<u32>, ShaderError> {
        naga::back::spv::write_vec(
            &self.module,
            &self.info,
            &naga::back::spv::Options::default(),
            None,
        )
        .map_err(|e| ShaderError::Translate {
            backend: "spirv",
            entry: "*".into(),
            message: e.to_string(),
        })
    }

    /// Metal Shading Language for the whole module.
    pub fn to_msl(&self) -> Result<String, ShaderError> {
        let options = naga::back::msl::Options {
            lang_version: (2, 0),
            ..Default::default()
        };
        naga::back::msl::write_string(
            &self.module,
            &self.info,
            &options,
            &naga::back::msl::PipelineOptions::default(),
        )
        .map(|(s, _)| s)
        .map_err(|e| ShaderError::Translate {
            backend: "msl",
            entry: "*".into(),
            message: e.to_string(),
        })
    }

    /// HLSL (shader model 5.1) for the whole module.
    pub fn to_hlsl(&self) -> Result<String, ShaderError> {
        let options = naga::back::hlsl::Options::default();
        let mut out = String::new();
        let pipeline_options = naga::back::hlsl::PipelineOptions::default();
        let mut writer = naga::back::hlsl::Writer::new(&mut out, &options, &pipeline_options);
        writer
            .write(&self.module, &self.info, None)
            .map_err(|e| ShaderError::Translate {
                backend: "hlsl",
                entry: "*".into(),
                message: e.to_string(),
            })?;
        Ok(out)
    }

    /// GLSL ES 3.00 (the WebGL2 dialect) for one entry point.
    pub fn to_glsl_es300(
        &self,
        entry: &str,
        stage: naga::ShaderStage,
    ) -> Result<String, ShaderError> {
        let err = |message: String| ShaderError::Translate {
            backend: "glsl",
            entry: entry.to_string(),
            message,
        };
        let options = naga::back::glsl::Options {
            version: naga::back::glsl::Version::Embedded {
                version: 300,
                is_webgl: true,
            },
            ..Default::default()
        };
        let pipeline_options = naga::back::glsl::PipelineOptions {
            shader_stage: stage,
            entry_point: entry.to_string(),
            multiview: None,
        };
        let mut out = String::new();
        let mut writer = naga::back::glsl::Writer::new(
            &mut out,
            &self.module,
            &self.info,
            &options,
            &pipeline_options,
            naga::proc::BoundsCheckPolicies::default(),
        )
        .map_err(|e| err(e.to_string()))?;
        writer.write().map_err(|e| err(e.to_string()))?;
        Ok(out)
    }
}
