//! naga's checks of a composed module: parsing and validation with every
//! capability a backend might need, and the translations the tests and
//! `phong-lab shader` print (SPIR-V, GLSL ES 3.0, MSL, HLSL).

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
