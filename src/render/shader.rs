//! The WGSL sources and their translation through naga.
//!
//! The reflection model (`shaders/lighting.wgsl`) is written once and
//! prepended to the interpolation entry points (`shaders/shading.wgsl`).

use crate::scene::Shading;

/// The reflection model.
pub const LIGHTING_WGSL: &str = include_str!("../../shaders/lighting.wgsl");
/// The interpolation schemes' entry points.
pub const SHADING_WGSL: &str = include_str!("../../shaders/shading.wgsl");

/// The complete module the pipelines are built from.
pub fn source() -> String {
    format!("{LIGHTING_WGSL}\n{SHADING_WGSL}")
}

/// Which entry points a pipeline uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Program {
    /// One of the interpolation schemes.
    Shaded(Shading),
    /// Constant colour with the Phong vertex stage: the benchmark's floor.
    Null,
}

impl Program {
    /// Every program, for validation.
    pub const ALL: [Program; 4] = [
        Program::Shaded(Shading::Flat),
        Program::Shaded(Shading::Gouraud),
        Program::Shaded(Shading::Phong),
        Program::Null,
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
            Program::Null => ("vs_phong", "fs_null"),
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
