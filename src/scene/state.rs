//! The whole scene as a link and as a preset: one [`State`], two codecs.
//!
//! A link is a URL fragment, `v1&sh=gouraud&n=128&m=sphere:8`: every value
//! that differs from the seed's, each float in the shortest form that reads
//! back to the same bits, so that a round trip is exact. A preset is the
//! same `State` as JSON. A file can't travel in either: the state names a
//! built-in model, or says "your file" with its size and content hash, and
//! whoever opens it supplies the file and is told whether it matches.

use std::sync::Arc;

use glam::{Mat4, Vec3};
use serde::{Deserialize, Serialize};

pub use super::file_id::FileId;
use super::limits::LimitError;
use super::quote::{self, Quoted};
use super::user_model::{UserChoice, UserModel};
use super::{
    Attenuation, Camera, Light, LightKind, ModelChoice, Scene, SceneError, Shading, assets, limits,
};
use crate::model::{Lobe, Terms};

/// The link and preset format's version; a link of another is refused.
pub const VERSION: u32 = 1;

/// The built-in models' ids, hashed once.
fn builtin_ids() -> &'static [FileId] {
    static IDS: std::sync::OnceLock<Vec<FileId>> = std::sync::OnceLock::new();
    IDS.get_or_init(|| assets::BUILTIN.iter().map(|(_, b)| FileId::of(b)).collect())
}

/// The seed scene, built once: what a state is the difference from.
fn seed() -> &'static Scene {
    static SEED: std::sync::OnceLock<Scene> = std::sync::OnceLock::new();
    SEED.get_or_init(Scene::seed)
}

/// Which model a state shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", tag = "kind")]
pub enum ModelRef {
    /// The seed torus.
    Seed,
    /// The UV sphere at a tessellation.
    Sphere {
        /// Segments.
        segments: u32,
    },
    /// The torus at a tessellation.
    Torus {
        /// Segments.
        segments: u32,
    },
    /// One of the built-in models, by its index in [`assets::BUILTIN`].
    Asset {
        /// Its index.
        index: usize,
        /// Smoothed on load.
        #[serde(default)]
        smoothed: bool,
    },
    /// A file the user opened: it must be given again.
    File(FileId),
    /// A mesh built by hand or edited (a hard case): no link can carry it.
    Edited,
}

impl ModelRef {
    /// The model `scene` shows.
    pub fn of(scene: &Scene) -> Self {
        match (scene.model(), scene.file()) {
            (ModelChoice::SeedTorus, _) => ModelRef::Seed,
            (ModelChoice::Sphere { segments }, _) => ModelRef::Sphere { segments },
            (ModelChoice::Torus { segments }, _) => ModelRef::Torus { segments },
            (ModelChoice::Imported, Some(id)) => builtin_ids()
                .iter()
                .position(|b| b.same_file(id))
                .map_or(ModelRef::File(id), |index| ModelRef::Asset {
                    index,
                    smoothed: id.smoothed,
                }),
            (ModelChoice::Imported, None) => ModelRef::Edited,
        }
    }

    /// The procedural model it names, if it names one.
    pub fn procedural(self) -> Option<ModelChoice> {
        match self {
            ModelRef::Seed => Some(ModelChoice::SeedTorus),
            ModelRef::Sphere { segments } => Some(ModelChoice::Sphere { segments }),
            ModelRef::Torus { segments } => Some(ModelChoice::Torus { segments }),
            _ => None,
        }
    }

    /// How the panel and the command line describe it.
    pub fn describe(self) -> String {
        match self {
            ModelRef::Seed => "the seed torus".into(),
            ModelRef::Sphere { segments } => format!("the UV sphere at {segments} segments"),
            ModelRef::Torus { segments } => format!("the torus at {segments} segments"),
            ModelRef::Asset { index, .. } => assets::BUILTIN
                .get(index)
                .map_or_else(|| format!("built-in model {index}"), |(n, _)| (*n).into()),
            ModelRef::File(id) => format!(
                "your file ({} bytes, content hash {:016x})",
                id.bytes, id.hash
            ),
            ModelRef::Edited => "an edited mesh (a hard case), which no link can carry".into(),
        }
    }
}

/// One light, as a state holds it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LightState {
    /// Point or directional.
    pub directional: bool,
    /// Position, or direction towards the light.
    pub vector: [f32; 3],
    /// Colour.
    pub color: [f32; 3],
    /// Intensity.
    pub intensity: f32,
}

impl From<&Light> for LightState {
    fn from(l: &Light) -> Self {
        LightState {
            directional: l.kind == LightKind::Directional,
            vector: l.vector.to_array(),
            color: l.color.to_array(),
            intensity: l.intensity,
        }
    }
}

impl From<LightState> for Light {
    fn from(l: LightState) -> Self {
        Light {
            kind: if l.directional {
                LightKind::Directional
            } else {
                LightKind::Point
            },
            vector: Vec3::from_array(l.vector),
            color: Vec3::from_array(l.color),
            intensity: l.intensity,
        }
    }
}

/// Where a state was read from: what its errors call it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Origin {
    /// A link (`--link`, a page's address), or a scene's own state, which
    /// is written as one.
    #[default]
    Link,
    /// A preset file (JSON).
    Preset,
}

impl Origin {
    /// A value's name as this origin spells it: the link's key or the
    /// preset's field.
    fn key(self, link: &str, preset: &str) -> Quoted {
        Quoted::new(match self {
            Origin::Link => link,
            Origin::Preset => preset,
        })
    }
}

impl std::fmt::Display for Origin {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Origin::Link => "the link",
            Origin::Preset => "the preset",
        })
    }
}

/// The floats as a link writes them: each in Rust's shortest form that
/// reads back to the same bits, comma-separated. Messages show a value the
/// user gave this way, as they wrote it.
pub(crate) fn floats(v: &[f32]) -> String {
    v.iter().map(f32::to_string).collect::<Vec<_>>().join(",")
}

/// Everything the panel sets, each value present only where it differs
/// from the seed's.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct State {
    /// Where the state was read from, for its errors' words; never written,
    /// and no preset may set it.
    #[serde(skip)]
    pub origin: Origin,
    /// The format's version ([`VERSION`]).
    pub version: u32,
    /// The model (absent: the seed torus).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<ModelRef>,
    /// Flat, Gouraud or Phong.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shading: Option<Shading>,
    /// The specular lobe.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub specular: Option<Lobe>,
    /// k_a.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ka: Option<[f32; 3]>,
    /// k_d.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kd: Option<[f32; 3]>,
    /// k_s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ks: Option<[f32; 3]>,
    /// n.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub n: Option<f32>,
    /// I_a.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ia: Option<[f32; 3]>,
    /// The term switches, as letters: "ADS" is all three.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub terms: Option<String>,
    /// The lights.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lights: Option<Vec<LightState>>,
    /// (k_l, k_q).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub attenuation: Option<[f32; 2]>,
    /// Back faces lit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub double_sided: Option<bool>,
    /// A file's vertex colours used.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertex_colors: Option<bool>,
    /// The camera's eye.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub eye: Option<[f32; 3]>,
    /// The point the camera looks at.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target: Option<[f32; 3]>,
    /// The vertical field of view in degrees.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fov: Option<f32>,
    /// The near and far planes.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clip: Option<[f32; 2]>,
    /// The object transform, column-major (hard cases set one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transform: Option<[f32; 16]>,
    /// Your own model (`--model`, the editor), by name and text, with its
    /// parameters' values: whoever opens the state supplies the file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub user: Option<UserRef>,
    /// What the image shows (absent: the model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub view: Option<crate::model::views::TermView>,
    /// The viewer's probed pixel (x, y from the top left), which it probes
    /// again on opening; the scene itself ignores it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub probe: Option<[u32; 2]>,
    /// Output encoded to sRGB.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub srgb: Option<bool>,
    /// Schlick's Fresnel on k_s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fresnel: Option<bool>,
    /// Physical point-light falloff, with this cutoff distance (0: none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub physical_falloff: Option<f32>,
    /// The mistake: the interpolated normal not renormalized.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub no_renormalize: Option<bool>,
    /// The mistake: normals by the model matrix.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model_matrix_normals: Option<bool>,
    /// The viewer's grid: each pane `scheme:lobe:conventions`, `;` between
    /// panes (the viewer reads it; the scene ignores it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub grid: Option<String>,
}

/// Your model as a state names it: the file can't travel, so its name, its
/// size and the hash of its text do, with the values of its `@param`s.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UserRef {
    /// The file's name, as a label: [`UserRef::LABEL_CHARS`] only.
    pub name: String,
    /// The text's length in bytes.
    pub bytes: u64,
    /// FNV-1a (64-bit) of the text ([`UserModel::hash`]).
    pub hash: u64,
    /// One value per `@param`, in declaration order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub params: Vec<f32>,
}

impl UserRef {
    /// What a name may hold: it sits in a link between `:` and `&`.
    pub const LABEL_CHARS: &str = "letters, digits, '.', '_' and '-'";
    /// The longest name kept.
    pub const MAX_LABEL: usize = 64;

    /// The reference to `choice`: its name made a label (other characters
    /// become `_`, cut at [`UserRef::MAX_LABEL`]).
    pub fn of(choice: &UserChoice) -> Self {
        let m = &choice.model;
        UserRef {
            name: m
                .name
                .chars()
                .take(Self::MAX_LABEL)
                .map(|c| if Self::label_char(c) { c } else { '_' })
                .collect(),
            bytes: m.source.len() as u64,
            hash: m.hash,
            params: choice.values.clone(),
        }
    }

    fn label_char(c: char) -> bool {
        c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-')
    }

    /// Whether `name` is a label this reference can carry.
    pub fn is_label(name: &str) -> bool {
        !name.is_empty() && name.len() <= Self::MAX_LABEL && name.chars().all(Self::label_char)
    }

    /// Whether `model` is the file this names (same length and hash).
    pub fn names(&self, model: &UserModel) -> bool {
        (self.bytes, self.hash) == (model.source.len() as u64, model.hash)
    }

    /// How messages name it: `your model 'phong.wgsl' (612 bytes, hash …)`.
    pub fn describe(&self) -> String {
        format!(
            "your model '{}' ({} bytes, hash {:016x})",
            self.name, self.bytes, self.hash
        )
    }
}

impl State {
    /// `model` with this state's parameter values where it has one for
    /// each of the model's `@param`s; the defaults where the count differs
    /// (another file). A value outside its slider's range is refused.
    pub fn user_choice(
        &self,
        r: &UserRef,
        model: &Arc<UserModel>,
    ) -> Result<UserChoice, StateError> {
        let mut choice = model.choice();
        if r.params.len() != model.params.len() {
            return Ok(choice);
        }
        for (v, p) in r.params.iter().zip(&model.params) {
            if !(p.min..=p.max).contains(v) {
                let value = format!("{}={v}", p.name);
                return Err(self.bad(("um", "user.params"), &value, "within that @param's range"));
            }
        }
        choice.values.clone_from(&r.params);
        Ok(choice)
    }
}

/// Why a link or preset can't be used. Each names what is wrong, and says
/// "the link" or "the preset" as it came from one. Every text of the
/// user's it shows is [`Quoted`] (escaped and cut) when the error is made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum StateError {
    /// Not a link of this format.
    #[error("the link does not start with a version (v{VERSION}&…): '{0}'")]
    NoVersion(Quoted),
    /// Another version of the format.
    #[error("{origin} is of version {found}; this phong-lab reads version {VERSION}")]
    Version {
        /// A link or a preset.
        origin: Origin,
        /// The version found.
        found: Quoted,
    },
    /// A key this version doesn't have.
    #[error("the link has an unknown key '{0}'")]
    UnknownKey(Quoted),
    /// A key given twice.
    #[error("the link gives '{0}' twice")]
    Repeated(Quoted),
    /// A value that doesn't parse or can't be used.
    #[error("{origin}'s '{key}' is '{value}', not {expected}")]
    BadValue {
        /// A link or a preset.
        origin: Origin,
        /// The link's key or the preset's field.
        key: Quoted,
        /// The value, as written.
        value: Quoted,
        /// What it should be.
        expected: &'static str,
    },
    /// A name that names no value.
    #[error("the link's '{key}' is '{value}', not a {what}: expected {expected}")]
    BadName {
        /// The key.
        key: Quoted,
        /// The value.
        value: Quoted,
        /// What it should name.
        what: &'static str,
        /// The names there are.
        expected: String,
    },
    /// A preset file that isn't one: the JSON parser's message, which
    /// quotes the file's keys and values.
    #[error("not a phong-lab preset: {0}")]
    Json(Quoted),
    /// A value outside the scene's limits.
    #[error("{origin}'s scene: {error}")]
    Scene {
        /// A link or a preset.
        origin: Origin,
        /// What is outside which limit.
        #[source]
        error: SceneError,
    },
    /// A camera that can't look.
    #[error("{origin}'s camera: {error}")]
    Camera {
        /// A link or a preset.
        origin: Origin,
        /// What is wrong with it.
        #[source]
        error: LimitError,
    },
}

/// `a` if it differs (bit for bit) from `seed`.
fn differs<T: PartialEq + Copy>(a: T, seed: T) -> Option<T> {
    (a != seed).then_some(a)
}

impl State {
    /// The state of `scene`: its values that differ from the seed's.
    pub fn of(scene: &Scene) -> Self {
        let seed = seed();
        let (m, sm) = (&scene.material, &seed.material);
        let bits3 = |v: Vec3| v.to_array().map(f32::to_bits);
        let v3 = |a: Vec3, b: Vec3| (bits3(a) != bits3(b)).then(|| a.to_array());
        let lights: Vec<LightState> = scene.lights.iter().map(LightState::from).collect();
        let seed_lights: Vec<LightState> = seed.lights.iter().map(LightState::from).collect();
        let model = ModelRef::of(scene);
        let (c, sc) = (&scene.camera, &seed.camera);
        State {
            origin: Origin::Link,
            version: VERSION,
            model: differs(model, ModelRef::Seed),
            shading: differs(scene.shading, seed.shading),
            specular: differs(m.specular, sm.specular),
            ka: v3(m.ka, sm.ka),
            kd: v3(m.kd, sm.kd),
            ks: v3(m.ks, sm.ks),
            n: (m.shininess.to_bits() != sm.shininess.to_bits()).then_some(m.shininess),
            ia: v3(scene.ambient, seed.ambient),
            terms: differs(scene.terms, seed.terms).map(Terms::letters),
            lights: (lights != seed_lights).then_some(lights),
            attenuation: scene.attenuation.coefficients(),
            double_sided: differs(scene.double_sided, seed.double_sided),
            vertex_colors: differs(scene.vertex_colors, seed.vertex_colors),
            eye: v3(c.eye, sc.eye),
            target: v3(c.target, sc.target),
            fov: (c.fov_y_deg.to_bits() != sc.fov_y_deg.to_bits()).then_some(c.fov_y_deg),
            clip: ((c.near, c.far) != (sc.near, sc.far)).then_some([c.near, c.far]),
            transform: (scene.world_from_local != Mat4::IDENTITY)
                .then(|| scene.world_from_local.to_cols_array()),
            user: scene.user.as_ref().map(UserRef::of),
            view: differs(scene.view, crate::model::views::TermView::Model),
            probe: None,
            srgb: scene.conventions.srgb_output.then_some(true),
            fresnel: scene.conventions.fresnel.then_some(true),
            physical_falloff: scene.conventions.physical_falloff,
            no_renormalize: scene.conventions.no_renormalize.then_some(true),
            model_matrix_normals: scene.conventions.model_matrix_normals.then_some(true),
            grid: None,
        }
    }

    /// The model this state shows.
    pub fn model(&self) -> ModelRef {
        self.model.unwrap_or(ModelRef::Seed)
    }

    /// Applies every value but the model to `scene` (which holds the model's
    /// mesh already), then checks the result against the limits.
    pub fn apply(&self, scene: &mut Scene) -> Result<(), StateError> {
        let seed = seed();
        let v = |o: Option<[f32; 3]>, d: Vec3| o.map_or(d, Vec3::from_array);
        scene.shading = self.shading.unwrap_or(seed.shading);
        let m = &mut scene.material;
        m.specular = self.specular.unwrap_or(seed.material.specular);
        m.ka = v(self.ka, seed.material.ka);
        m.kd = v(self.kd, seed.material.kd);
        m.ks = v(self.ks, seed.material.ks);
        m.shininess = self.n.unwrap_or(seed.material.shininess);
        scene.ambient = v(self.ia, seed.ambient);
        scene.terms = match &self.terms {
            Some(t) => self.parse_terms(t)?,
            None => seed.terms,
        };
        scene.lights = match &self.lights {
            Some(l) => l.iter().copied().map(Light::from).collect(),
            None => seed.lights.clone(),
        };
        scene.attenuation = self
            .attenuation
            .map_or(Attenuation::Off, Attenuation::from_coefficients);
        scene.double_sided = self.double_sided.unwrap_or(seed.double_sided);
        scene.vertex_colors = self.vertex_colors.unwrap_or(seed.vertex_colors);
        scene.view = self.view.unwrap_or_default();
        scene.conventions = crate::model::conventions::Conventions {
            srgb_output: self.srgb.unwrap_or(false),
            fresnel: self.fresnel.unwrap_or(false),
            physical_falloff: self.physical_falloff,
            no_renormalize: self.no_renormalize.unwrap_or(false),
            model_matrix_normals: self.model_matrix_normals.unwrap_or(false),
        };
        if let Some(c) = self
            .physical_falloff
            .filter(|c| !(c.is_finite() && *c >= 0.0))
        {
            return Err(self.bad(
                ("pf", "physical_falloff"),
                &c.to_string(),
                "a cutoff distance of 0 or more",
            ));
        }
        scene.camera = self.camera(seed.camera)?;
        scene.world_from_local = self
            .transform
            .map_or(Mat4::IDENTITY, |t| Mat4::from_cols_array(&t));
        if !scene.world_from_local.is_finite() {
            let t = self.transform.unwrap_or_default();
            return Err(self.bad(("xf", "transform"), &floats(&t), "16 finite numbers"));
        }
        scene.validate().map_err(|e| self.scene_error(e))
    }

    /// A value this state holds that can't be used, named as its origin
    /// names it (`(link key, preset field)`).
    fn bad(&self, (link, preset): (&str, &str), value: &str, expected: &'static str) -> StateError {
        StateError::BadValue {
            origin: self.origin,
            key: self.origin.key(link, preset),
            value: value.into(),
            expected,
        }
    }

    /// A scene value outside its limit, from this state's origin.
    fn scene_error(&self, error: SceneError) -> StateError {
        StateError::Scene {
            origin: self.origin,
            error,
        }
    }

    /// "ADS" → all three terms; any subset of those letters, each once.
    fn parse_terms(&self, t: &str) -> Result<Terms, StateError> {
        Terms::from_letters(t).ok_or_else(|| self.bad(("t", "terms"), t, TERMS_EXPECTED))
    }

    /// The camera: the state's values over `seed`'s, checked.
    fn camera(&self, seed: Camera) -> Result<Camera, StateError> {
        let [near, far] = self.clip.unwrap_or([seed.near, seed.far]);
        let c = Camera {
            eye: self.eye.map_or(seed.eye, Vec3::from_array),
            target: self.target.map_or(seed.target, Vec3::from_array),
            fov_y_deg: self.fov.unwrap_or(seed.fov_y_deg),
            near,
            far,
        };
        limits::camera(&c).map_err(|error| StateError::Camera {
            origin: self.origin,
            error,
        })?;
        Ok(c)
    }

    /// The scene this state describes around a procedural model, or with
    /// `mesh` (a built-in model's or the user's file, already loaded).
    pub fn scene(&self, mesh: Option<Scene>) -> Result<Scene, StateError> {
        let mut scene = match (self.model().procedural(), mesh) {
            (Some(model), _) => Scene::with_model(model).map_err(|e| self.scene_error(e))?,
            (None, Some(s)) => s,
            (None, None) => Scene::seed(),
        };
        self.apply(&mut scene)?;
        Ok(scene)
    }

    /// As a preset file: pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// From a preset file. The parser's message quotes the file's own keys
    /// and values, so it is quoted whole, at a message's length.
    pub fn from_json(text: &str) -> Result<Self, StateError> {
        let mut s: State = serde_json::from_str(text).map_err(|e| {
            StateError::Json(Quoted::within(&e.to_string(), quote::MAX_MESSAGE_CHARS))
        })?;
        s.origin = Origin::Preset;
        if let Some(u) = s.user.as_ref().filter(|u| !UserRef::is_label(&u.name)) {
            return Err(s.bad(("um", "user.name"), &u.name, UserRef::LABEL_CHARS));
        }
        if s.version != VERSION {
            return Err(StateError::Version {
                origin: Origin::Preset,
                found: s.version.to_string().as_str().into(),
            });
        }
        Ok(s)
    }
}

/// What a term switch's value must be, in every message that refuses one.
pub const TERMS_EXPECTED: &str = "a subset of the letters A, D, S, each once";

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::quote::MAX_MESSAGE_CHARS;

    /// The message of the preset `json`'s refusal, by the parser or by the
    /// scene it makes.
    fn refusal(json: &str) -> String {
        match State::from_json(json).and_then(|s| s.scene(None)) {
            Ok(_) => panic!("{json:.60} was accepted"),
            Err(e) => e.to_string(),
        }
    }

    #[test]
    fn a_preset_s_errors_say_the_preset_and_its_values_as_written() {
        // Issue 24 item 18: these said "the link's …", and the transform
        // came out as Rust's debug text, `Some([inf, 0.0, …])`.
        let identity_but_inf = "[1e300,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1]";
        let cases = [
            (
                format!(r#"{{"version": 1, "transform": {identity_but_inf}}}"#),
                "the preset's 'transform' is 'inf,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1', not 16 finite",
            ),
            (
                r#"{"version": 1, "terms": "\u001b[2JAD"}"#.into(),
                "the preset's 'terms' is '\\u{1b}[2JAD', not a subset",
            ),
            (
                r#"{"version": 1, "fov": 0}"#.into(),
                "the preset's camera: ",
            ),
            (
                r#"{"version": 1, "ka": [-1, 0, 0]}"#.into(),
                "the preset's scene: k_a",
            ),
            (r#"{"version": 2}"#.into(), "the preset is of version 2"),
        ];
        for (json, want) in &cases {
            let err = refusal(json);
            assert!(err.contains(want), "{json}: {err}");
            assert!(
                !err.contains("link") && !err.contains("Some("),
                "{json}: {err}"
            );
        }
        // A state that came from no preset (a link's, a scene's) says the link.
        let state = State {
            version: VERSION,
            fov: Some(0.0),
            ..State::default()
        };
        let err = state.scene(None).unwrap_err().to_string();
        assert!(err.starts_with("the link's camera: "), "{err}");
    }

    #[test]
    fn a_preset_parser_s_message_is_quoted() {
        // Issue 24 items 15 and 16: the JSON parser's message, which names
        // an unknown key, was passed through raw and whole.
        let err = refusal(r#"{"version": 1, "\u001b[2J\u001b]0;owned\u0007": 1}"#);
        assert!(!err.chars().any(char::is_control), "{err:?}");
        assert!(err.contains("\\u{1b}[2J\\u{1b}]0;owned\\u{7}"), "{err}");
        let long = format!(r#"{{"version": 1, "{}": 1}}"#, "x".repeat(100_000));
        let err = refusal(&long);
        // The message at its cut, the cut's note (23) and the prefix (24).
        assert!(
            err.chars().count() <= MAX_MESSAGE_CHARS + 23 + 24,
            "{} characters",
            err.chars().count()
        );
    }
}
