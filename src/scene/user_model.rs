//! A user's own shading model: one WGSL file defining the whole per-light
//! model, validated by naga on its own (so that a line and column are the
//! file's), confined to its functions, and renamed for splicing into the
//! lab's shader (`render::shader::compose`), where it replaces the lab's model.
//!
//! The file defines
//!
//! ```wgsl
//! fn shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, m: Material) -> vec3<f32>
//! ```
//!
//! called once per light, per vertex under Gouraud and per fragment under
//! Phong and Flat, with the structs [`PRELUDE`] declares. The lab sums the
//! lights and adds I_a·k_a, unless the file also defines
//! `fn ambient(ia: vec3<f32>, m: Material) -> vec3<f32>`. Parameters are
//! declared in comments, `// @param NAME MIN MAX DEFAULT`, and read in the
//! file as private `f32` globals of that name. docs/your-model.md is the
//! student's page.

use std::fmt;
use std::sync::{Arc, Mutex};

use naga::{AddressSpace, Block, Statement};

use super::wgsl_text::{Refusal, check_text, declared, rename};

/// The largest file accepted.
pub const MAX_BYTES: usize = 64 << 10;
/// The most `@param`s one file may declare (two `vec4`s of uniforms).
pub const MAX_PARAMS: usize = 8;
pub use super::wgsl_text::PREFIX;

/// What the lab declares for the file, after its own text (so that the
/// file's lines keep their numbers). All vectors are in view space, where
/// the eye sits at the origin.
pub const PRELUDE: &str = "
// A point light's position, or a directional light's unit direction
// towards the light, in view space.
struct Light {
    vector: vec3<f32>,
    directional: bool,
    // I_p: the light's colour times its intensity (and its attenuation).
    color: vec3<f32>,
}

// k_a and k_d already multiplied by the vertex colour, where there is one.
struct Material {
    ka: vec3<f32>,
    kd: vec3<f32>,
    ks: vec3<f32>,
    n: f32,
}
";

/// Checks the file's `shade` against its documented signature.
const SHADE_CHECK: &str = "
fn lab_check_shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, m: Material) -> vec3<f32> {
    return shade(p, n, eye, light, m);
}
";

/// Checks an `ambient`, where the file defines one.
const AMBIENT_CHECK: &str = "
fn lab_check_ambient(ia: vec3<f32>, m: Material) -> vec3<f32> {
    return ambient(ia, m);
}
";

/// One `// @param NAME MIN MAX DEFAULT` line: a slider.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The name the file reads it by.
    pub name: String,
    /// Smallest value.
    pub min: f32,
    /// Largest value.
    pub max: f32,
    /// Its value until the user moves it.
    pub default: f32,
}

/// Why a model file was refused; where it has one, the line and column (1-based) in the file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct ModelError {
    /// The file's name.
    pub file: String,
    /// Line and column in the file.
    pub at: Option<(u32, u32)>,
    /// What is wrong.
    pub reason: String,
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.at {
            Some((line, col)) => write!(f, "{}:{line}:{col}: {}", self.file, self.reason),
            None => write!(f, "{}: {}", self.file, self.reason),
        }
    }
}

/// A validated model file, ready to splice.
#[derive(Debug, PartialEq)]
pub struct UserModel {
    /// The file's name, for messages and links.
    pub name: String,
    /// Its text as given.
    pub source: String,
    /// FNV-1a of the text: the model's identity in links and pipeline keys.
    pub hash: u64,
    /// Its sliders, in declaration order (slot i is uniform `user[i / 4][i % 4]`).
    pub params: Vec<Param>,
    /// The file defines its own `ambient`.
    pub has_ambient: bool,
    /// The text with every item renamed (`user_` + name) and the prelude,
    /// interned: what the shader splices, and the pipeline key's part.
    pub spliced: &'static str,
    /// `fn user_set_params()`: the uniforms `frame.user` copied into the
    /// file's parameters, interned likewise.
    pub setter: &'static str,
}

impl UserModel {
    /// Validates `source` (named `name` in messages) and prepares it for splicing.
    pub fn new(name: &str, source: &str) -> Result<Arc<UserModel>, ModelError> {
        let refuse = |at: Option<(u32, u32)>, reason: String| ModelError {
            file: crate::scene::quote::quote(name),
            at,
            reason,
        };
        if source.len() > MAX_BYTES {
            return Err(refuse(
                None,
                format!(
                    "{} bytes; a model file may hold at most {MAX_BYTES}",
                    source.len()
                ),
            ));
        }
        let params = parse_params(source).map_err(|(line, e)| refuse(Some((line, 1)), e))?;
        let items = check_module(source, &params, false).map_err(|(at, e)| refuse(at, e))?;
        let has_ambient = items.iter().any(|i| i == "ambient");
        check_module(source, &params, has_ambient).map_err(|(at, e)| refuse(at, e))?;
        let renamed = rename(source, &items);
        let spliced = intern(format!(
            "// The user's model ({}), every item renamed.\n{renamed}\n{}",
            crate::scene::quote::quote(name),
            rename(&prelude(&params), &items)
        ));
        let setter = intern(setter(&params));
        Ok(Arc::new(UserModel {
            setter,
            name: name.to_string(),
            source: source.to_string(),
            hash: fnv1a(source.as_bytes()),
            params,
            has_ambient,
            spliced,
        }))
    }

    /// Reads and validates the model file at `path`: at most [`MAX_BYTES`]
    /// (one byte more is read, to tell), as UTF-8; named by its file name.
    pub fn read(path: &std::path::Path) -> Result<Arc<UserModel>, ModelError> {
        use std::io::Read as _;
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let refuse = |reason: String| ModelError {
            file: crate::scene::quote::quote(&name),
            at: None,
            reason,
        };
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| f.take(MAX_BYTES as u64 + 1).read_to_end(&mut bytes))
            .map_err(|e| refuse(e.to_string()))?;
        let text = String::from_utf8(bytes).map_err(|_| refuse("not UTF-8 text".into()))?;
        UserModel::new(&name, &text)
    }

    /// A choice of this model with its parameters at their defaults.
    pub fn choice(self: &Arc<Self>) -> UserChoice {
        UserChoice {
            model: self.clone(),
            values: self.defaults(),
        }
    }

    /// The parameters' defaults, in slot order.
    pub fn defaults(&self) -> Vec<f32> {
        self.params.iter().map(|p| p.default).collect()
    }
}

/// A scene's user model and its parameters' values (slot order).
#[derive(Clone, Debug, PartialEq)]
pub struct UserChoice {
    /// The validated file.
    pub model: Arc<UserModel>,
    /// One value per `@param`.
    pub values: Vec<f32>,
}

/// `fn user_set_params()` for `params`: slot i is `frame.user[i / 4][i % 4]`.
fn setter(params: &[Param]) -> String {
    let mut out = String::from("fn user_set_params() {\n");
    for (i, p) in params.iter().enumerate() {
        let lane = ["x", "y", "z", "w"][i % 4];
        out.push_str(&format!(
            "    {PREFIX}{} = frame.user[{}].{lane};\n",
            p.name,
            i / 4
        ));
    }
    out.push_str("}\n");
    out
}

/// The prelude with the parameters' private globals.
fn prelude(params: &[Param]) -> String {
    let mut out = PRELUDE.to_string();
    for p in params {
        out.push_str(&format!("var<private> {}: f32;\n", p.name));
    }
    out
}

/// FNV-1a, 64 bits: a stable identity for a text (not a defence).
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// A text kept for the program's life, once per distinct text: pipeline
/// keys hold it, so that a key says which model it compiles.
fn intern(s: String) -> &'static str {
    static SEEN: Mutex<Vec<&'static str>> = Mutex::new(Vec::new());
    let mut seen = SEEN.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(old) = seen.iter().find(|old| **old == s) {
        return old;
    }
    let leaked: &'static str = Box::leak(s.into_boxed_str());
    seen.push(leaked);
    leaked
}

/// The `@param` lines; an error names its line.
fn parse_params(source: &str) -> Result<Vec<Param>, (u32, String)> {
    let mut out: Vec<Param> = Vec::new();
    for (i, line) in source.lines().enumerate() {
        let Some(rest) = line.trim_start().strip_prefix("//") else {
            continue;
        };
        let Some(rest) = rest.trim_start().strip_prefix("@param") else {
            continue;
        };
        let line_no = i as u32 + 1;
        let p = parse_param(rest).map_err(|e| (line_no, e.to_string()))?;
        if out.iter().any(|o| o.name == p.name) {
            return Err((line_no, format!("@param {} is declared twice", p.name)));
        }
        out.push(p);
        if out.len() > MAX_PARAMS {
            return Err((line_no, format!("at most {MAX_PARAMS} @params")));
        }
    }
    Ok(out)
}

/// What is wrong with one `// @param` line.
#[derive(Debug, thiserror::Error)]
enum ParamError {
    /// Not four words after `@param`.
    #[error("expected // @param NAME MIN MAX DEFAULT, e.g. // @param roughness 0.01 1 0.5")]
    Shape,
    /// A name WGSL can't read.
    #[error("@param name '{0}' is not an identifier")]
    Name(String),
    /// A bound or the default that is no finite number.
    #[error(
        "expected // @param NAME MIN MAX DEFAULT, e.g. // @param roughness 0.01 1 0.5: MIN, MAX and DEFAULT must be finite numbers"
    )]
    Number,
    /// Bounds out of order, or a default outside them.
    #[error("@param {0}: needs MIN < MAX and MIN ≤ DEFAULT ≤ MAX")]
    Range(String),
}

fn parse_param(rest: &str) -> Result<Param, ParamError> {
    let words: Vec<&str> = rest.split_whitespace().collect();
    let [name, min, max, default] = words[..] else {
        return Err(ParamError::Shape);
    };
    let ident = name.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !ident {
        return Err(ParamError::Name(crate::scene::quote::quote(name)));
    }
    let num = |t: &str| t.parse::<f32>().ok().filter(|v| v.is_finite());
    let (Some(min), Some(max), Some(default)) = (num(min), num(max), num(default)) else {
        return Err(ParamError::Number);
    };
    if !(min < max && (min..=max).contains(&default)) {
        return Err(ParamError::Range(name.to_string()));
    }
    Ok(Param {
        name: name.to_string(),
        min,
        max,
        default,
    })
}

/// Parses and validates the file with the prelude (and the signature
/// checks), refuses what leaves its functions, and returns the names of the
/// file's module-level items.
fn check_module(source: &str, params: &[Param], ambient: bool) -> Result<Vec<String>, Refusal> {
    let mut text = format!("{source}\n{}{SHADE_CHECK}", prelude(params));
    if ambient {
        text.push_str(AMBIENT_CHECK);
    }
    let at = |loc: Option<naga::SourceLocation>| -> Option<(u32, u32)> {
        loc.map(|l| (l.line_number, l.line_position))
    };
    let in_file =
        |pos: Option<(u32, u32)>| pos.filter(|(line, _)| *line as usize <= source.lines().count());
    let module = naga::front::wgsl::parse_str(&text).map_err(|e| {
        let pos = at(e.location(&text));
        (
            in_file(pos),
            signature_hint(pos.is_some() && in_file(pos).is_none(), e.message()),
        )
    })?;
    let mut validator = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    );
    validator.validate(&module).map_err(|e| {
        let pos = at(e.location(&text));
        let message = e.as_inner().to_string();
        (
            in_file(pos),
            signature_hint(pos.is_some() && in_file(pos).is_none(), &message),
        )
    })?;
    confine(&module, &text)?;
    check_text(source)?;
    Ok(items(&module, source))
}

/// A message from the lab's own checks, after the file: the signature is wrong.
fn signature_hint(in_prelude: bool, message: &str) -> String {
    if in_prelude {
        format!(
            "the file must define fn shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, \
             m: Material) -> vec3<f32> (and, if any, fn ambient(ia: vec3<f32>, m: Material) -> \
             vec3<f32>): {message}"
        )
    } else {
        message.to_string()
    }
}

/// Refuses globals other than private ones, entry points, overrides and loops.
fn confine(module: &naga::Module, text: &str) -> Result<(), Refusal> {
    let here = |span: naga::Span| {
        let l = span.location(text);
        Some((l.line_number, l.line_position))
    };
    for (h, g) in module.global_variables.iter() {
        if g.space != AddressSpace::Private {
            let span = module.global_variables.get_span(h);
            return Err((
                here(span),
                format!(
                    "global '{}' is in the {:?} address space: a model may only declare \
                     var<private> globals (no bindings, buffers or textures)",
                    g.name.as_deref().unwrap_or("?"),
                    g.space
                ),
            ));
        }
    }
    if let Some(ep) = module.entry_points.first() {
        return Err((
            None,
            format!("entry point '{}': a model declares functions only", ep.name),
        ));
    }
    if let Some((h, o)) = module.overrides.iter().next() {
        let span = module.overrides.get_span(h);
        let name = o.name.as_deref().unwrap_or("?");
        return Err((
            here(span),
            format!("override '{name}': a model may not declare overrides"),
        ));
    }
    for (_, f) in module.functions.iter() {
        if let Some(span) = find_loop(&f.body) {
            return Err((
                here(span),
                "a loop: a model may not loop (each light is one call; unroll what you need)"
                    .into(),
            ));
        }
    }
    for (h, t) in module.types.iter() {
        if let naga::TypeInner::Array { size, .. } = t.inner
            && !matches!(size, naga::ArraySize::Constant(n) if n.get() <= MAX_ARRAY)
        {
            let span = module.types.get_span(h);
            return Err((
                here(span),
                format!("an array of more than {MAX_ARRAY} elements"),
            ));
        }
    }
    let calls = expanded_calls(module);
    if calls > MAX_CALLS {
        return Err((
            None,
            format!(
                "its functions call each other {calls} times or more per light, past {MAX_CALLS}"
            ),
        ));
    }
    Ok(())
}

/// The most elements an array of the file may have.
pub const MAX_ARRAY: u32 = 1024;
/// The most function calls one light's `shade` may expand to, inlined.
pub const MAX_CALLS: u64 = 4096;

/// How many calls the costliest function expands to once every call is
/// inlined (WGSL has no recursion, so the call graph has no cycle; naga
/// orders each callee before its callers), saturating.
fn expanded_calls(module: &naga::Module) -> u64 {
    let mut cost: Vec<u64> = Vec::with_capacity(module.functions.len());
    for (_, f) in module.functions.iter() {
        let mut total: u64 = 1;
        each_call(&f.body, &mut |callee: naga::Handle<naga::Function>| {
            let c = cost.get(callee.index()).copied().unwrap_or(MAX_CALLS + 1);
            total = total.saturating_add(c);
        });
        cost.push(total);
    }
    cost.into_iter().max().unwrap_or(0)
}

fn each_call(block: &Block, f: &mut impl FnMut(naga::Handle<naga::Function>)) {
    for s in block.iter() {
        match s {
            Statement::Call { function, .. } => f(*function),
            Statement::Block(b) => each_call(b, f),
            Statement::If { accept, reject, .. } => {
                each_call(accept, f);
                each_call(reject, f);
            }
            Statement::Switch { cases, .. } => cases.iter().for_each(|c| each_call(&c.body, f)),
            Statement::Loop {
                body, continuing, ..
            } => {
                each_call(body, f);
                each_call(continuing, f);
            }
            _ => {}
        }
    }
}

/// The span of the first loop in `block`, nested blocks included.
fn find_loop(block: &Block) -> Option<naga::Span> {
    for (s, span) in block.span_iter() {
        let inner = match s {
            Statement::Loop { .. } => return Some(*span),
            Statement::Block(b) => find_loop(b),
            Statement::If { accept, reject, .. } => find_loop(accept).or_else(|| find_loop(reject)),
            Statement::Switch { cases, .. } => cases.iter().find_map(|c| find_loop(&c.body)),
            _ => None,
        };
        if inner.is_some() {
            return inner;
        }
    }
    None
}

/// The names of the module's items: functions, named types, constants and
/// globals, and every name declared at module level in `source` (naga
/// drops an abstract-typed `const PI = 3.14;` from its module).
fn items(module: &naga::Module, source: &str) -> Vec<String> {
    let mut out: Vec<String> = declared(source);
    let names = module
        .functions
        .iter()
        .filter_map(|(_, f)| f.name.clone())
        .chain(module.types.iter().filter_map(|(_, t)| t.name.clone()))
        .chain(module.constants.iter().filter_map(|(_, c)| c.name.clone()))
        .chain(
            module
                .global_variables
                .iter()
                .filter_map(|(_, g)| g.name.clone()),
        );
    for n in names {
        if !n.starts_with("lab_check_") && !out.contains(&n) {
            out.push(n);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const PHONG: &str = "
// @param boost 0 2 1
fn shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, m: Material) -> vec3<f32> {
    let nn = normalize(n);
    return m.kd * max(dot(nn, normalize(light.vector - p)), 0.0) * light.color * boost;
}
";

    #[test]
    fn a_model_validates_and_its_items_are_renamed() {
        let m = UserModel::new("phong.wgsl", PHONG).unwrap();
        assert_eq!(
            m.params,
            vec![Param {
                name: "boost".into(),
                min: 0.0,
                max: 2.0,
                default: 1.0
            }]
        );
        assert!(m.spliced.contains("fn user_shade("), "{}", m.spliced);
        assert!(m.spliced.contains("light: user_Light"), "{}", m.spliced);
        assert!(m.spliced.contains("* user_boost"), "{}", m.spliced);
        // Members keep their names, after a dot and in the struct.
        assert!(m.spliced.contains("m.kd") && m.spliced.contains("    kd: vec3<f32>"));
        assert!(!m.has_ambient);
        // The renamed text validates on its own.
        naga::front::wgsl::parse_str(m.spliced).unwrap();
    }

    fn refused(src: &str) -> ModelError {
        UserModel::new("bad.wgsl", src).unwrap_err()
    }

    #[test]
    fn each_way_out_of_the_function_is_refused_with_its_place() {
        let syntax = refused("fn shade(p: vec3<f32>) -> vec3<f32> {\n    return p +;\n}\n");
        assert_eq!(syntax.at.map(|a| a.0), Some(2), "{syntax}");
        let binding = refused(&format!(
            "@group(0) @binding(0) var<uniform> u: vec4<f32>;\n{PHONG}"
        ));
        assert_eq!(binding.at.map(|a| a.0), Some(1), "{binding}");
        assert!(binding.reason.contains("private"), "{binding}");
        let looped = PHONG.replace("let nn = normalize(n);", "var nn = n;\n    loop { break; }");
        let e = refused(&looped);
        assert!(
            e.reason.contains("loop") && e.at.map(|a| a.0) == Some(5),
            "{e}"
        );
        let big = format!("{PHONG}//{}\n", "x".repeat(MAX_BYTES));
        assert!(
            refused(&big).reason.contains("at most"),
            "{}",
            refused(&big)
        );
        let enable = refused(&format!("enable f16;\n{PHONG}"));
        assert_eq!(enable.at.map(|a| a.0), Some(1), "{enable}");
        let entry = refused(&format!(
            "{PHONG}\n@fragment fn fs() -> @location(0) vec4<f32> {{ return vec4<f32>(1.0); }}\n"
        ));
        assert!(entry.reason.contains("entry point"), "{entry}");
    }

    #[test]
    fn a_wrong_signature_names_the_signature() {
        let e = refused("fn shade(p: vec3<f32>) -> vec3<f32> {\n    return p;\n}\n");
        assert!(
            e.reason.contains("fn shade(p: vec3<f32>, n: vec3<f32>"),
            "{e}"
        );
        let e = refused("fn nothing() {}\n");
        assert!(e.reason.contains("must define fn shade"), "{e}");
    }

    #[test]
    fn renaming_keeps_literals_unicode_and_consts_whole() {
        // A parameter named e beside 1e-3 and 2u; a Unicode local; an
        // abstract const, which naga's module leaves out of its constants.
        let src = "// @param e 0 2 1\nconst PI = 3.14159;\n\
            fn shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, m: Material) -> vec3<f32> {\n\
            let θ = 1e-3 + f32(2u) * PI;\n    return m.kd * e * θ;\n}\n";
        let m = UserModel::new("lit.wgsl", src).unwrap();
        assert!(
            m.spliced.contains("1e-3 + f32(2u) * user_PI"),
            "{}",
            m.spliced
        );
        assert!(m.spliced.contains("let θ"), "{}", m.spliced);
        assert!(m.spliced.contains("m.kd * user_e"), "{}", m.spliced);
        naga::front::wgsl::parse_str(&format!(
            "{}\n{}",
            m.spliced,
            m.setter.replace("frame.user[0].x", "1.0")
        ))
        .unwrap();
    }

    #[test]
    fn reserved_names_directives_and_costly_files_are_refused() {
        let e = refused(&format!("{PHONG}\nfn user_helper() {{}}\n"));
        assert!(e.reason.contains("the lab's own"), "{e}");
        let e = refused(&format!("diagnostic(off, derivative_uniformity);\n{PHONG}"));
        assert!(
            e.reason.contains("directive") && e.at.map(|a| a.0) == Some(1),
            "{e}"
        );
        let e = refused(&format!("{PHONG}\nvar<private> big: array<f32, 100000>;\n"));
        assert!(e.reason.contains("array"), "{e}");
        // f0 calls nothing; each f_k calls f_(k-1) twice: 2^13 calls inlined.
        let mut chain = String::from("fn f0(x: f32) -> f32 { return x; }\n");
        for k in 1..14 {
            chain.push_str(&format!(
                "fn f{k}(x: f32) -> f32 {{ return f{}(x) + f{}(x + 1.0); }}\n",
                k - 1,
                k - 1
            ));
        }
        let e = refused(&format!("{chain}{PHONG}"));
        assert!(e.reason.contains("call each other"), "{e}");
    }

    #[test]
    fn params_are_checked_by_line() {
        let e = refused(&format!("// @param r 1 0 0.5\n{PHONG}"));
        assert_eq!(e.at, Some((1, 1)), "{e}");
        let e = refused(&format!("// @param 9x 0 1 0.5\n{PHONG}"));
        assert!(e.reason.contains("identifier"), "{e}");
    }
}
