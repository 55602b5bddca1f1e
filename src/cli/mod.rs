//! The command line: `phong-lab [view]` opens the viewer, `phong-lab render` writes a PNG.
//!
//! Every flag is checked while parsing against the scene's own limits
//! ([`crate::scene::limits`]), so a bad value gives a one-line error naming
//! the flag and a non-zero exit, never a panic. This is the top floor: no
//! other module imports it.

use std::path::PathBuf;

mod grade;
mod probe;
mod state;
mod values;

pub use grade::{GradeArgs, grade_text, read_model};
pub use probe::{ProbeArgs, probe_text};
pub use state::{LinkArgs, link_text};

pub use values::{
    parse_attenuation, parse_coefficient, parse_light, parse_position, parse_segments,
    parse_shininess, parse_size,
};

use clap::{Args, Parser, Subcommand, ValueEnum};
use glam::Vec3;

use crate::bench::BenchOptions;
use crate::import;
use crate::import::resolve::{GivenFile, ResolveError, resolve};
use crate::model::{Lobe, Terms};
use crate::render::shader::ShaderError;
use crate::scene::limits::{self, LimitError};
use crate::scene::state::{LightState, State, StateError};
use crate::scene::{Field, Light, LightKind, ModelChoice, Scene, SceneError, Shading};

/// A command line that names something phong-lab can't do.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The file given to `--scene` or as FILE.
    #[error("--scene: {0}")]
    Load(#[from] import::LoadError),
    /// A value outside the scene's limits, named by its flag.
    #[error("{flag}: {source}")]
    Scene {
        /// The flag that set it.
        flag: &'static str,
        /// What is wrong.
        source: SceneError,
    },
    /// A file's own values (its material or lights) are outside the limits.
    #[error("--scene {file}: the file's {source}")]
    FileValues {
        /// The file.
        file: String,
        /// What is out of range.
        source: SceneError,
    },
    /// FILE is not a scene phong-lab reads.
    #[error("FILE: {0}")]
    File(String),
    /// The `--model` file was refused.
    #[error("--model {0}")]
    Model(#[from] crate::scene::user_model::ModelError),
    /// `grade`'s folder can't be listed.
    #[error("{}: {source}", path.display())]
    ModelFolder {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// Grading failed on the GPU side.
    #[error("grade: {0}")]
    Grade(#[from] crate::bench::grade::GradeError),
    /// The probe's passes failed or were refused (--pixel outside the image, too costly).
    #[error("probe: {0}")]
    Probe(#[from] crate::render::RenderError),
    /// A `--param` that the model doesn't declare, or out of its range.
    #[error("--param {0}")]
    Param(String),
    /// `phong-lab shader` could not compose, validate or translate.
    #[error(transparent)]
    Shader(#[from] ShaderError),
    /// The SPIR-V disassembler refused the module.
    #[error("SPIR-V disassembly failed: {0}")]
    Disassembly(String),
    /// `--link` or `--preset` can't be used.
    #[error("{flag}: {source}")]
    State {
        /// --link or --preset.
        flag: &'static str,
        /// What is wrong.
        source: StateError,
    },
    /// A link or preset names a model the command line can't supply.
    #[error("{flag}: {reason}")]
    StateModel {
        /// --link or --preset.
        flag: &'static str,
        /// What is missing.
        reason: String,
    },
    /// The preset file can't be read.
    #[error("--preset {path}: {reason}")]
    PresetFile {
        /// The file.
        path: String,
        /// The OS error.
        reason: String,
    },
}

/// A flag's value that can't be read or is outside its limit.
#[derive(Debug, thiserror::Error)]
pub enum ValueError {
    /// Not the shape the flag takes (not a number, the wrong count, …).
    #[error("{0}")]
    Malformed(String),
    /// Outside the scene's limits.
    #[error(transparent)]
    Limit(#[from] LimitError),
}

/// The flag that sets a scene value.
fn flag_of(field: Field) -> &'static str {
    match field {
        Field::Ka => "--ka",
        Field::Kd => "--kd",
        Field::Ks => "--ks",
        Field::Shininess => "--n",
        Field::Ambient => "--ia",
        Field::Lights => "--point-light/--dir-light",
        Field::LightVector(0) => "--light-pos",
        Field::LightColor(0) => "--light-color",
        Field::LightVector(_) | Field::LightColor(_) => "--point-light/--dir-light",
        Field::Attenuation => "--attenuation",
        Field::Segments => "--segments",
        Field::Camera => "--camera-eye/--camera-target/--fov",
    }
}

impl From<SceneError> for CliError {
    fn from(source: SceneError) -> Self {
        CliError::Scene {
            flag: flag_of(source.field),
            source,
        }
    }
}

/// See, measure and test the Phong reflection model on the GPU.
#[derive(Parser, Debug)]
#[command(name = "phong-lab", version, about, long_about = None)]
pub struct Cli {
    /// What to do; with none, the viewer opens.
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Open the desktop viewer (the default), starting from the given scene or file.
    View(ViewArgs),
    /// Render a scene offscreen to an 8-bit PNG; needs no window or display.
    Render(RenderArgs),
    /// Print the shader specialized for a scene, and the feature key it derived.
    Shader(ShaderArgs),
    /// Measure GPU time and error against the f64 reference across schemes,
    /// tessellation, shininess and resolution.
    Bench(BenchArgs),
    /// Print the link fragment of a scene (for `#…` after the web page's
    /// address, or `--link` on render and view).
    Link(LinkArgs),
    /// Grade your own model file against a built-in model on the seed and
    /// every hard case; exit status 0 only if it passes.
    Grade(GradeArgs),
    /// Show one pixel's computation step by step: the GPU's values beside
    /// the f64 model's.
    Probe(ProbeArgs),
}

/// `phong-lab bench`'s flags.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Folder for the CSV and the plot (created if missing).
    #[arg(long, value_name = "DIR", default_value = "bench-out")]
    pub out: PathBuf,
    /// A short sweep (under a minute on lavapipe).
    #[arg(long)]
    pub quick: bool,
    /// Error budget for the "auto" pick, in 8-bit levels ("2" or "2/255").
    #[arg(long, value_name = "LEVELS", default_value = "2/255", value_parser = parse_budget, allow_hyphen_values = true)]
    pub budget: f64,
    /// Compare specialized pipelines with the uber-shader instead of sweeping.
    #[arg(long)]
    pub variants: bool,
    /// Time loading this glTF file on the CPU (parse, validate, flatten) instead of sweeping.
    #[arg(long, value_name = "FILE")]
    pub load: Option<PathBuf>,
    /// Run a sweep whose counted work is past the limit (15 nominal minutes;
    /// the count is printed first). A single frame past the adapter's frame
    /// limit is refused even so.
    #[arg(long)]
    pub no_limit: bool,
    /// Sweep these named conventions (comma-separated: seed, srgb, fresnel,
    /// physical, no-renormalize, model-matrix-normals, threejs) as one more axis.
    #[arg(long, value_enum, value_delimiter = ',')]
    pub conventions: Vec<crate::model::conventions::ConventionSet>,
    /// The scene to sweep and its parameters (as for `render`). Without
    /// --scene the bench sweeps the sphere and the torus with the seed's
    /// material and lights, and the other scene flags are not used; --shading
    /// is never used (every scheme is swept); --n sweeps that one shininess.
    #[command(flatten)]
    pub scene: SceneArgs,
}

impl BenchArgs {
    /// What the bench runs, with the scene built from the flags when
    /// `--scene` was given (`explicit`).
    pub fn options(&self, explicit: bool) -> Result<BenchOptions, CliError> {
        Ok(BenchOptions {
            out: self.out.clone(),
            quick: self.quick,
            budget: self.budget,
            variants: self.variants,
            load: self.load.clone(),
            scene: if explicit {
                Some(self.scene.build()?)
            } else {
                None
            },
            shininess: self.scene.n,
            specular: self.scene.specular,
            conventions: self.conventions.clone(),
            no_limit: self.no_limit,
        })
    }
}

/// An error budget in 8-bit levels: "2", "2.5" or "2/255"; finite, in (0, 255].
pub fn parse_budget(s: &str) -> Result<f64, ValueError> {
    let t = s.trim();
    let v: f64 = match t.strip_suffix("/255") {
        Some(n) => n.trim().parse(),
        None => t.parse(),
    }
    .map_err(|_| {
        ValueError::Malformed(format!(
            "'{s}' is not a number of levels such as 2 or 2/255"
        ))
    })?;
    if !v.is_finite() || v <= 0.0 || v > 255.0 {
        return Err(ValueError::Malformed(format!(
            "must be more than 0 and at most 255 levels, got '{}'",
            crate::scene::quote::quote(s)
        )));
    }
    Ok(v)
}

/// `phong-lab shader`'s flags.
#[derive(Args, Debug)]
pub struct ShaderArgs {
    /// The scene and its parameters.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// The language to print.
    #[arg(long, value_enum, default_value_t = Emit::Wgsl)]
    pub emit: Emit,
    /// Which stage (GLSL is one entry point per stage; WGSL and SPIR-V hold both).
    #[arg(long, value_enum, default_value_t = StageArg::Both)]
    pub stage: StageArg,
    /// Print the uber-shader (runtime branches) instead of the specialized one.
    #[arg(long)]
    pub uber: bool,
    /// The target's size, for `--emit uniforms` (the projection's aspect).
    #[arg(long, value_name = "WxH", default_value = "640x480", value_parser = parse_size)]
    pub size: (u32, u32),
}

/// Output languages of `phong-lab shader`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Emit {
    /// The specialized WGSL that wgpu compiles.
    Wgsl,
    /// GLSL ES 3.00, as the WebGL2 backend receives it.
    Glsl,
    /// SPIR-V, disassembled.
    SpirvAsm,
    /// The frame's uniform block (`Frame`, std140 as the shader reads it)
    /// for a target of `--size`, as hex: what a plain WebGL2 page needs to
    /// run the GLSL (tests/web/frame_compare.mjs).
    Uniforms,
}

/// Shader stages, as a flag value.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum StageArg {
    /// The vertex stage.
    Vertex,
    /// The fragment stage.
    Fragment,
    /// Both stages.
    Both,
}

/// `phong-lab shader`: the specialized shader of a scene, as text.
pub fn shader_text(args: &ShaderArgs) -> Result<String, CliError> {
    use crate::render::feature_key;
    use crate::render::shader::{self, Program, Specialization};
    use rspirv::binary::Disassemble as _;
    let scene = args.scene.build()?;
    let key = feature_key(&scene, Program::Shaded(scene.shading));
    let mode = if args.uber {
        Specialization::Uber
    } else {
        Specialization::Specialized
    };
    let src = shader::compose(&key, mode)?;
    let v = shader::validate(&src)?;
    let (vs, fs) = key.program.entry_points();
    let mut out = format!(
        "// phong-lab shader: {mode:?} variant\n// key: {}\n// defines: {}\n// entry points: {vs}, {fs}\n",
        key.describe(),
        key.defines().join(" ")
    );
    match args.emit {
        Emit::Wgsl => out.push_str(&src),
        Emit::Glsl => {
            let stages = match args.stage {
                StageArg::Vertex => vec![(vs, naga::ShaderStage::Vertex)],
                StageArg::Fragment => vec![(fs, naga::ShaderStage::Fragment)],
                StageArg::Both => vec![
                    (vs, naga::ShaderStage::Vertex),
                    (fs, naga::ShaderStage::Fragment),
                ],
            };
            for (entry, stage) in stages {
                out.push_str(&format!("// ---- {entry} ({stage:?}) ----\n"));
                out.push_str(&v.to_glsl_es300(entry, stage)?);
            }
        }
        Emit::Uniforms => {
            let (w, h) = args.size;
            let u = crate::render::uniforms::FrameUniforms::new(&scene, w, h);
            for b in bytemuck::bytes_of(&u) {
                out.push_str(&format!("{b:02x}"));
            }
            out.push('\n');
        }
        Emit::SpirvAsm => {
            let words = v.to_spirv()?;
            let module =
                rspirv::dr::load_words(&words).map_err(|e| CliError::Disassembly(e.to_string()))?;
            out.push_str(&module.disassemble());
            out.push('\n');
        }
    }
    Ok(out)
}

/// Where a scene comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SceneName {
    /// A built-in model, named as `ModelChoice::name` spells it (a procedural
    /// one's tessellation comes from --segments).
    Model(ModelChoice),
    /// A glTF 2.0 file (.gltf or .glb).
    File(PathBuf),
}

/// `seed`, `sphere`, `torus`, or a path ending in .gltf or .glb.
pub fn parse_scene(s: &str) -> Result<SceneName, ValueError> {
    let builtin = [
        ModelChoice::SeedTorus,
        ModelChoice::Sphere { segments: 0 },
        ModelChoice::Torus { segments: 0 },
    ];
    match builtin.into_iter().find(|m| m.name() == s) {
        Some(m) => Ok(SceneName::Model(m)),
        None => {
            let lower = s.to_ascii_lowercase();
            if lower.ends_with(".gltf") || lower.ends_with(".glb") {
                Ok(SceneName::File(PathBuf::from(s)))
            } else {
                Err(ValueError::Malformed(format!(
                    "expected seed, sphere, torus or a .gltf/.glb file, got '{}'",
                    crate::scene::quote::quote(s)
                )))
            }
        }
    }
}

/// A scene and every panel parameter. Unset flags keep the seed's values.
#[derive(Args, Debug, Clone)]
pub struct SceneArgs {
    /// The model: seed, sphere, torus, or a .gltf/.glb file.
    #[arg(long, value_name = "SCENE", default_value = "seed", value_parser = parse_scene)]
    pub scene: SceneName,
    /// Which scene of a glTF file (default: its default scene).
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub gltf_scene: Option<usize>,
    /// Weld a glTF mesh's vertices and give them area-weighted normals.
    #[arg(long)]
    pub smooth_normals: bool,
    /// Tessellation of the procedural models (sphere, torus), 3 to 2048.
    #[arg(long, default_value_t = 64, value_parser = parse_segments, allow_hyphen_values = true)]
    pub segments: u32,
    /// Your own shading model: a WGSL file defining `fn shade` (docs/your-model.md).
    #[arg(long, value_name = "FILE.wgsl")]
    pub model: Option<PathBuf>,
    /// A value for one of the model's `@param`s, as NAME=VALUE (repeatable).
    #[arg(long, value_name = "NAME=VALUE", requires = "model")]
    pub param: Vec<String>,
    /// The interpolation scheme.
    #[arg(long, value_enum, default_value_t = Shading::Phong)]
    pub shading: Shading,
    /// The specular lobe (docs/lobes.md): phong, max(R·V, 0)^n, the seed's;
    /// blinn, max(N·H, 0)^n with the same n (about 4n gives a highlight like
    /// Phong's at n); and their normalized forms. Default: phong. `bench`
    /// sweeps every lobe unless it is given.
    #[arg(long, value_enum)]
    pub specular: Option<Lobe>,
    /// What the image shows: the model, one term alone, or a quantity as
    /// colour (the normal in view space; N·L or R·V/N·H of the first light as grey).
    #[arg(long, value_enum)]
    pub view: Option<crate::model::views::TermView>,
    /// Encode the output to sRGB (three.js's default); the seed writes the
    /// model's values as they are.
    #[arg(long)]
    pub srgb: bool,
    /// Schlick's Fresnel on k_s (F0 = k_s, on V·H, three.js's fit).
    #[arg(long)]
    pub fresnel: bool,
    /// Physical point-light falloff 1/max(d², 0.01), windowed by CUTOFF (0: none),
    /// in place of --attenuation (three.js's rule).
    #[arg(long, value_name = "CUTOFF")]
    pub physical_falloff: Option<f32>,
    /// The teaching mistake: the interpolated normal not renormalized.
    #[arg(long)]
    pub mistake_no_renormalize: bool,
    /// The teaching mistake: normals by the model matrix, not its inverse transpose.
    #[arg(long)]
    pub mistake_model_matrix_normals: bool,
    /// Ambient reflectance k_a, as r,g,b (each 0 to 1000) [seed: 0.25,0.25,0.85].
    #[arg(long, value_name = "R,G,B", value_parser = parse_coefficient, allow_hyphen_values = true)]
    pub ka: Option<Vec3>,
    /// Diffuse reflectance k_d, as r,g,b [seed: 0.25,0.25,0.85].
    #[arg(long, value_name = "R,G,B", value_parser = parse_coefficient, allow_hyphen_values = true)]
    pub kd: Option<Vec3>,
    /// Specular reflectance k_s, as r,g,b [seed: 1,1,1].
    #[arg(long, value_name = "R,G,B", value_parser = parse_coefficient, allow_hyphen_values = true)]
    pub ks: Option<Vec3>,
    /// Shininess exponent n, 0 to 10000 [seed: 16].
    #[arg(long, value_name = "N", value_parser = parse_shininess, allow_hyphen_values = true)]
    pub n: Option<f32>,
    /// Ambient intensity I_a, as r,g,b [seed: 0.3,0.3,0.3].
    #[arg(long, value_name = "R,G,B", value_parser = parse_coefficient, allow_hyphen_values = true)]
    pub ia: Option<Vec3>,
    /// Light position in world space, as x,y,z [seed: -20,10,10].
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_position, allow_hyphen_values = true)]
    pub light_pos: Option<Vec3>,
    /// Light intensity I_p (diffuse and specular), as r,g,b [seed: 0.7,0.7,0.7].
    #[arg(long, value_name = "R,G,B", value_parser = parse_coefficient, allow_hyphen_values = true)]
    pub light_color: Option<Vec3>,
    /// The first light's kind; for a directional light --light-pos is the direction towards it.
    #[arg(long, value_enum, default_value_t = LightKind::Point)]
    pub light_kind: LightKind,
    /// Add a point light at x,y,z (optionally @r,g,b); repeatable, 16 lights in all.
    #[arg(long, value_name = "X,Y,Z[@R,G,B]", value_parser = parse_light, allow_hyphen_values = true)]
    pub point_light: Vec<(Vec3, Vec3)>,
    /// Add a directional light from direction x,y,z (optionally @r,g,b); repeatable.
    #[arg(long, value_name = "X,Y,Z[@R,G,B]", value_parser = parse_light, allow_hyphen_values = true)]
    pub dir_light: Vec<(Vec3, Vec3)>,
    /// Distance attenuation of point lights, 1/(1 + kl·d + kq·d²), as kl,kq [seed: off].
    #[arg(long, value_name = "KL,KQ", value_parser = parse_attenuation, allow_hyphen_values = true)]
    pub attenuation: Option<[f32; 2]>,
    /// Switch the ambient term off.
    #[arg(long)]
    pub no_ambient: bool,
    /// Switch the diffuse term off.
    #[arg(long)]
    pub no_diffuse: bool,
    /// Switch the specular term off.
    #[arg(long)]
    pub no_specular: bool,
    /// Light every back face (with the normal negated) instead of culling it;
    /// without it a file's doubleSided materials are still double-sided.
    #[arg(long)]
    pub double_sided: bool,
    /// Ignore a glTF file's vertex colours (the panel's "file colours" off).
    #[arg(long)]
    pub no_vertex_colors: bool,
    /// The camera's eye, as x,y,z [seed: 0,0,25; a file: framed on its bounds].
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_position, allow_hyphen_values = true)]
    pub camera_eye: Option<Vec3>,
    /// The point the camera looks at, as x,y,z [seed: 0,0,0].
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_position, allow_hyphen_values = true)]
    pub camera_target: Option<Vec3>,
    /// The vertical field of view in degrees, 1 to 179 [seed: 75].
    #[arg(long, value_name = "DEG", allow_hyphen_values = true)]
    pub fov: Option<f32>,
    /// The whole scene from a link fragment (`phong-lab link` prints one;
    /// the web page's address ends in one). Takes no other scene flag but
    /// --scene FILE, which supplies a file the link names.
    #[arg(long, value_name = "FRAGMENT", conflicts_with_all = STATE_CONFLICTS, allow_hyphen_values = true)]
    pub link: Option<String>,
    /// The whole scene from a preset file (JSON, saved by the panel or
    /// `phong-lab link --json`), or a shipped one by name: seed, threejs, babylon
    /// (assets/presets/). Takes no other scene flag but --scene FILE.
    #[arg(long, value_name = "FILE", conflicts_with_all = STATE_CONFLICTS, conflicts_with = "link")]
    pub preset: Option<PathBuf>,
}

/// The scene flags a link or preset replaces (all but --scene, which
/// supplies the file a link names, and --gltf-scene/--smooth-normals, which
/// the link holds too: they come from it).
const STATE_CONFLICTS: [&str; 30] = [
    "view",
    "srgb",
    "fresnel",
    "physical_falloff",
    "mistake_no_renormalize",
    "mistake_model_matrix_normals",
    "gltf_scene",
    "smooth_normals",
    "segments",
    "shading",
    "specular",
    "ka",
    "kd",
    "ks",
    "n",
    "ia",
    "light_pos",
    "light_color",
    "light_kind",
    "point_light",
    "dir_light",
    "attenuation",
    "no_ambient",
    "no_diffuse",
    "no_specular",
    "double_sided",
    "no_vertex_colors",
    "camera_eye",
    "camera_target",
    "fov",
];

/// `phong-lab view`'s arguments.
#[derive(Args, Debug, Clone)]
pub struct ViewArgs {
    /// A .gltf or .glb file to open (the same as --scene FILE).
    #[arg(value_name = "FILE")]
    pub file: Option<PathBuf>,
    /// The scene and its parameters.
    #[command(flatten)]
    pub scene: SceneArgs,
}

impl ViewArgs {
    /// The scene arguments, with FILE taking the place of --scene.
    pub fn scene_args(&self) -> Result<SceneArgs, CliError> {
        let mut a = self.scene.clone();
        if let Some(f) = &self.file {
            a.scene =
                parse_scene(&f.to_string_lossy()).map_err(|e| CliError::File(e.to_string()))?;
        }
        Ok(a)
    }
}

/// `phong-lab render`'s flags.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The scene and its parameters.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Image size as WIDTHxHEIGHT, each side 1 to 16384, and at most 2 GiB of image
    /// memory (20 bytes a pixel: 10000x10000 fits, 16384x16384 does not).
    #[arg(long, value_name = "WxH", default_value = "640x480", value_parser = parse_size, allow_hyphen_values = true)]
    pub size: (u32, u32),
    /// The PNG to write.
    #[arg(long, value_name = "FILE", default_value = "phong-lab.png")]
    pub out: PathBuf,
}

impl SceneArgs {
    /// The scene these flags describe, or an error naming the flag at fault.
    /// The flags are an overlay on a [`State`] (the model's own, or the
    /// one --link or --preset gives), and the one resolver makes the scene.
    pub fn build(&self) -> Result<Scene, CliError> {
        let model = self.model.as_deref().map(grade::read_model).transpose()?;
        let mut scene = if let Some((flag, state)) = self.state()? {
            self.scene_of_state(flag, &state, model.as_ref())?
        } else {
            let (mut state, file) = self.base()?;
            self.overlay(&mut state)?;
            resolve(&state, file, None)
                .map(|r| r.scene)
                .map_err(|e| self.flag_error_of(e))?
        };
        if let Some(m) = model {
            // The state's values for this model, else its defaults; then --param.
            let mut choice = match scene.user.take() {
                Some(c) if std::sync::Arc::ptr_eq(&c.model, &m) => c,
                _ => m.choice(),
            };
            self.set_params(&mut choice)?;
            scene.user = Some(choice);
        }
        Ok(scene)
    }

    /// The flags over `state`: each one given sets its value.
    fn overlay(&self, state: &mut State) -> Result<(), CliError> {
        state.shading = Some(self.shading);
        state.specular = self.specular.or(state.specular);
        state.view = self.view.or(state.view);
        let on = |flag: bool, old: Option<bool>| if flag { Some(true) } else { old };
        state.srgb = on(self.srgb, state.srgb);
        state.fresnel = on(self.fresnel, state.fresnel);
        state.physical_falloff = self.physical_falloff.or(state.physical_falloff);
        state.no_renormalize = on(self.mistake_no_renormalize, state.no_renormalize);
        state.model_matrix_normals = on(
            self.mistake_model_matrix_normals,
            state.model_matrix_normals,
        );
        let v3 = |v: Option<Vec3>, old: Option<[f32; 3]>| v.map(|v| v.to_array()).or(old);
        state.ka = v3(self.ka, state.ka);
        state.kd = v3(self.kd, state.kd);
        state.ks = v3(self.ks, state.ks);
        state.ia = v3(self.ia, state.ia);
        state.n = self.n.or(state.n);
        state.lights = Some(self.lights(state)?);
        state.attenuation = self.attenuation.or(state.attenuation);
        let terms = Terms {
            ambient: !self.no_ambient,
            diffuse: !self.no_diffuse,
            specular: !self.no_specular,
        };
        state.terms = Some(terms.letters());
        state.double_sided = Some(self.double_sided);
        state.vertex_colors = Some(!self.no_vertex_colors);
        state.eye = v3(self.camera_eye, state.eye);
        state.target = v3(self.camera_target, state.target);
        state.fov = self.fov.or(state.fov);
        Ok(())
    }

    /// A resolver's refusal, named by the flag that set the value.
    fn flag_error_of(&self, e: ResolveError) -> CliError {
        match e {
            ResolveError::State(StateError::Scene { error, .. }) => error.into(),
            ResolveError::State(StateError::Camera { error: source, .. }) => CliError::Scene {
                flag: "--camera-eye/--camera-target/--fov",
                source: SceneError {
                    field: Field::Camera,
                    source,
                },
            },
            ResolveError::Load(e) => CliError::Load(e),
            other => CliError::StateModel {
                flag: "--scene",
                reason: other.to_string(),
            },
        }
    }

    /// The model's state (the seed's values, or the file's own), and the
    /// file as loaded where the model is one.
    fn base(&self) -> Result<(State, Option<GivenFile>), CliError> {
        let model = match &self.scene {
            SceneName::Model(m) => m.with_segments(self.segments),
            SceneName::File(path) => {
                let mut imported = import::load_file(path, self.gltf_scene)?;
                if self.smooth_normals {
                    imported.smooth()?;
                }
                say_notes(path, &imported);
                let scene = Scene::from_import(imported);
                scene.validate().map_err(|source| CliError::FileValues {
                    file: import::printable(&path.display().to_string()),
                    source,
                })?;
                return Ok((State::of(&scene), Some(GivenFile::Scene(scene))));
            }
        };
        Ok((State::of(&Scene::with_model(model)?), None))
    }

    /// The state's lights (the seed's without any), the first one as
    /// --light-pos, --light-color and --light-kind say, then the added ones.
    fn lights(&self, state: &State) -> Result<Vec<LightState>, CliError> {
        let mut lights = state
            .lights
            .clone()
            .unwrap_or_else(|| Scene::seed().lights.iter().map(LightState::from).collect());
        let count = lights.len() + self.point_light.len() + self.dir_light.len();
        limits::light_count(count)
            .map_err(|e| flag_error("--point-light/--dir-light", Field::Lights, e))?;
        if let Some(first) = lights.first_mut() {
            let mut light = Light::from(*first);
            light.vector = self.light_pos.unwrap_or(light.vector);
            if let Some(c) = self.light_color {
                light.color = c;
                light.intensity = 1.0;
            }
            // Point (the default) keeps a file's own kind.
            if self.light_kind == LightKind::Directional {
                light.kind = LightKind::Directional;
            }
            *first = LightState::from(&light);
        }
        for &(p, c) in &self.point_light {
            lights.push(LightState::from(&Light::point(p, c)));
        }
        for &(d, c) in &self.dir_light {
            let d =
                limits::direction(d).map_err(|e| flag_error("--dir-light", Field::Lights, e))?;
            lights.push(LightState::from(&Light::directional(d, c)));
        }
        Ok(lights)
    }
}

fn flag_error(flag: &'static str, field: Field, source: LimitError) -> CliError {
    CliError::Scene {
        flag,
        source: SceneError { field, source },
    }
}

/// Prints what a file's load left out or added (`Imported::notes`: a
/// texture left out, primitives of points or lines, flat normals added) on
/// stderr, as the panel shows it for files opened in the viewer.
fn say_notes(path: &std::path::Path, imported: &import::Imported) {
    if let Some(note) = imported.notes() {
        eprintln!(
            "note: {}: {note}",
            import::printable(&path.display().to_string())
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parsers_accept_good_and_refuse_bad_values() {
        assert_eq!(parse_size("640x480").ok(), Some((640, 480)));
        assert!(parse_size("0x480").is_err());
        assert!(parse_size("100000x100000").is_err());
        assert!(parse_size("640").is_err());
        assert_eq!(
            parse_coefficient("1, 0.5,0").ok(),
            Some(Vec3::new(1.0, 0.5, 0.0))
        );
        for bad in [
            "nan,0,0", "inf,0,0", "-1,0,0", "1,2", "1,2,3,4", "a,b,c", "1e9,0,0",
        ] {
            assert!(parse_coefficient(bad).is_err(), "{bad}");
        }
        assert_eq!(
            parse_position("-20,10,10").ok(),
            Some(Vec3::new(-20.0, 10.0, 10.0))
        );
        assert!(parse_position("1e38,0,0").is_err());
        for bad in ["nan", "inf", "-1", "10001", "x"] {
            assert!(parse_shininess(bad).is_err(), "{bad}");
        }
    }
}
