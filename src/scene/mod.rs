//! The CPU-side scene: one mesh with an optional analytic surface, material,
//! lights and camera. Nothing here knows about wgpu. The [`Scene`] is the
//! only copy of the state: the panel, the command line, the bench and the
//! tests all edit or read it directly.

pub mod assets;
pub mod camera;
pub mod file_id;
pub mod hard_cases;
pub mod limits;
pub mod link;
pub mod mesh;
pub mod presets;
pub mod quote;
pub mod seed;
pub mod state;
pub mod surface;
pub mod texture;
pub mod user_model;
mod wgsl_text;

pub use camera::{Camera, OrbitCamera};
pub use file_id::FileId;
pub use limits::{LimitError, MAX_LIGHTS, MAX_SEGMENTS, MIN_SEGMENTS};
pub use mesh::Mesh;
pub use surface::Surface;

use glam::{Mat3, Mat4, Vec3};
use std::sync::Arc;

use crate::model;
pub use crate::model::names::Named;

crate::named_enum! {
    /// How the reflection model is interpolated across a triangle.
    #[derive(Default)]
    pub enum Shading: "scheme" {
        /// One normal per triangle, the model per fragment.
        Flat = ("flat", "Flat"),
        /// The model per vertex, the colour interpolated.
        Gouraud = ("gouraud", "Gouraud"),
        /// Normal and position interpolated, the normal renormalized, the model per fragment.
        #[default]
        Phong = ("phong", "Phong"),
    }
}

/// Reflection coefficients, as the GPU receives them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Ambient reflectance k_a.
    pub ka: Vec3,
    /// Diffuse reflectance k_d.
    pub kd: Vec3,
    /// Specular reflectance k_s.
    pub ks: Vec3,
    /// Shininess exponent n.
    pub shininess: f32,
    /// Which cosine the specular lobe is raised on (Phong's R·V or Blinn's N·H).
    pub specular: model::Lobe,
}

crate::named_enum! {
    /// What kind of light a [`Light`] is.
    pub enum LightKind: "light kind" {
        /// Light from a point, in all directions.
        Point = ("point", "Point"),
        /// Light from infinitely far away, from one direction.
        Directional = ("directional", "Directional"),
    }
}

/// A light in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Light {
    /// Point or directional.
    pub kind: LightKind,
    /// Point: the position. Directional: the direction *towards* the light
    /// (normalized when used; a zero vector lights nothing).
    pub vector: Vec3,
    /// Colour; times `intensity` it is I_p, used for diffuse and specular.
    pub color: Vec3,
    /// Scalar intensity.
    pub intensity: f32,
}

impl Light {
    /// A point light of intensity 1.
    pub fn point(position: Vec3, color: Vec3) -> Self {
        Light {
            kind: LightKind::Point,
            vector: position,
            color,
            intensity: 1.0,
        }
    }

    /// A directional light of intensity 1, shining from `towards_light`.
    pub fn directional(towards_light: Vec3, color: Vec3) -> Self {
        Light {
            kind: LightKind::Directional,
            vector: towards_light,
            color,
            intensity: 1.0,
        }
    }

    /// I_p.
    pub fn radiance(&self) -> Vec3 {
        self.color * self.intensity
    }
}

/// Distance attenuation of point lights.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Attenuation {
    /// No attenuation, as in the seed.
    #[default]
    Off,
    /// `1/(1 + linear·d + quadratic·d²)`.
    Distance {
        /// kl.
        linear: f32,
        /// kq.
        quadratic: f32,
    },
}

impl Attenuation {
    /// From (kl, kq); (0, 0) is off.
    pub fn from_coefficients([linear, quadratic]: [f32; 2]) -> Self {
        if linear == 0.0 && quadratic == 0.0 {
            Attenuation::Off
        } else {
            Attenuation::Distance { linear, quadratic }
        }
    }

    /// (kl, kq), or `None` when off.
    pub fn coefficients(self) -> Option<[f32; 2]> {
        match self {
            Attenuation::Off => None,
            Attenuation::Distance { linear, quadratic } => Some([linear, quadratic]),
        }
    }
}

/// Which model a scene shows: the one name for it everywhere (the panel's
/// picker, `--scene`, the bench's rows).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelChoice {
    /// three.js `TorusGeometry(10, 3, 16, 25)`.
    SeedTorus,
    /// A UV sphere of radius 10 with `segments` × `segments/2` quads.
    Sphere {
        /// Segments around the equator.
        segments: u32,
    },
    /// A torus like the seed's with `segments` tubular and `segments`·16/25 radial segments.
    Torus {
        /// Tubular segments (around the ring).
        segments: u32,
    },
    /// A mesh from a file or built by hand: kept as it is.
    Imported,
}

impl ModelChoice {
    /// The name on the command line and in the bench's tables.
    pub fn name(self) -> &'static str {
        match self {
            ModelChoice::SeedTorus => "seed",
            ModelChoice::Sphere { .. } => "sphere",
            ModelChoice::Torus { .. } => "torus",
            ModelChoice::Imported => "file",
        }
    }

    /// The name the panel's picker shows.
    pub fn title(self) -> &'static str {
        match self {
            ModelChoice::SeedTorus => "Seed torus",
            ModelChoice::Sphere { .. } => "UV sphere",
            ModelChoice::Torus { .. } => "Torus",
            ModelChoice::Imported => "Imported mesh",
        }
    }

    /// The tessellation of a procedural model.
    pub fn segments(self) -> Option<u32> {
        match self {
            ModelChoice::Sphere { segments } | ModelChoice::Torus { segments } => Some(segments),
            ModelChoice::SeedTorus | ModelChoice::Imported => None,
        }
    }

    /// The same kind with another tessellation (the seed and imported meshes have none).
    pub fn with_segments(self, segments: u32) -> Self {
        match self {
            ModelChoice::Sphere { .. } => ModelChoice::Sphere { segments },
            ModelChoice::Torus { .. } => ModelChoice::Torus { segments },
            other => other,
        }
    }

    /// The exact surface the model's mesh approximates.
    pub fn surface(self) -> Option<Surface> {
        let torus = Surface::Torus {
            radius: seed::TORUS_RADIUS.into(),
            tube: seed::TORUS_TUBE.into(),
        };
        match self {
            ModelChoice::Sphere { .. } => Some(Surface::Sphere {
                radius: seed::SPHERE_RADIUS.into(),
            }),
            ModelChoice::SeedTorus | ModelChoice::Torus { .. } => Some(torus),
            ModelChoice::Imported => None,
        }
    }

    /// Builds the mesh; the segment count is checked against its limits here, once.
    /// `Imported` has nothing to build from and gives an empty mesh.
    fn build(self) -> Result<Mesh, SceneError> {
        let checked = |s| limits::segments(s).map_err(|e| SceneError::new(Field::Segments, e));
        Ok(match self {
            ModelChoice::SeedTorus => Mesh::torus(
                seed::TORUS_RADIUS,
                seed::TORUS_TUBE,
                seed::TORUS_RADIAL,
                seed::TORUS_TUBULAR,
            ),
            ModelChoice::Sphere { segments } => {
                let s = checked(segments)?;
                Mesh::uv_sphere(seed::SPHERE_RADIUS, s, (s / 2).max(2))
            }
            ModelChoice::Torus { segments } => {
                let s = checked(segments)?;
                // The seed's aspect: 16 radial segments for 25 tubular ones.
                let radial = (s as f32 * seed::TORUS_RADIAL as f32 / seed::TORUS_TUBULAR as f32)
                    .round()
                    .max(3.0) as u32;
                Mesh::torus(seed::TORUS_RADIUS, seed::TORUS_TUBE, radial, s)
            }
            ModelChoice::Imported => Mesh::default(),
        })
    }
}

/// Which scene value a [`SceneError`] is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    /// k_a.
    Ka,
    /// k_d.
    Kd,
    /// k_s.
    Ks,
    /// The shininess n.
    Shininess,
    /// I_a.
    Ambient,
    /// The number of lights.
    Lights,
    /// Light `i`'s position or direction.
    LightVector(usize),
    /// Light `i`'s colour times intensity (I_p).
    LightColor(usize),
    /// The attenuation coefficients.
    Attenuation,
    /// A procedural model's tessellation.
    Segments,
    /// The camera.
    Camera,
}

impl std::fmt::Display for Field {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Field::Ka => write!(f, "k_a"),
            Field::Kd => write!(f, "k_d"),
            Field::Ks => write!(f, "k_s"),
            Field::Shininess => write!(f, "the shininess n"),
            Field::Ambient => write!(f, "I_a"),
            Field::Lights => write!(f, "the lights"),
            Field::LightVector(i) => write!(f, "light {i}'s position or direction"),
            Field::LightColor(i) => write!(f, "light {i}'s intensity"),
            Field::Attenuation => write!(f, "the attenuation"),
            Field::Segments => write!(f, "the segment count"),
            Field::Camera => write!(f, "the camera"),
        }
    }
}

/// A scene value outside its limit.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field}: {source}")]
pub struct SceneError {
    /// Which value.
    pub field: Field,
    /// What is wrong with it.
    #[source]
    pub source: LimitError,
}

impl SceneError {
    fn new(field: Field, source: LimitError) -> Self {
        SceneError { field, source }
    }
}

/// Everything one frame draws. CPU only.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The mesh (smooth, per-vertex normals; Flat shading takes face normals from it).
    mesh: Arc<Mesh>,
    /// The exact surface the mesh stands for, set by whoever built the mesh.
    surface: Option<Surface>,
    /// Which model `mesh` was built from.
    model: ModelChoice,
    /// The file the mesh was loaded from, as it was loaded (none for
    /// procedural and edited meshes).
    file: Option<FileId>,
    /// Object to world transform.
    pub world_from_local: Mat4,
    /// Reflection coefficients.
    pub material: Material,
    /// The lights; at most [`MAX_LIGHTS`].
    pub lights: Vec<Light>,
    /// Distance attenuation of point lights; off in the seed.
    pub attenuation: Attenuation,
    /// Which terms are switched on (a term with zero coefficients is off too).
    pub terms: model::Terms,
    /// Light back faces (normal negated) instead of culling them.
    pub double_sided: bool,
    /// Use the file's colours: the mesh's vertex colours and base-colour
    /// texture (if it has them); off, only k_a and k_d colour it.
    pub vertex_colors: bool,
    /// Ambient intensity I_a.
    pub ambient: Vec3,
    /// The camera.
    pub camera: Camera,
    /// Interpolation scheme.
    pub shading: Shading,
    /// The user's own model, which replaces the lab's per-light model
    /// (`user_model`); `None`: the lab's, with `material.specular`'s lobe.
    pub user: Option<user_model::UserChoice>,
    /// What the image shows: the model, a term alone, or a quantity as colour.
    pub view: model::views::TermView,
    /// Engine conventions and teaching mistakes, each a switch.
    pub conventions: model::conventions::Conventions,
}

impl Scene {
    /// The seed scene: the three.js assignment, rebuilt.
    pub fn seed() -> Self {
        let mesh = ModelChoice::SeedTorus.build().unwrap_or_default();
        Scene {
            mesh: Arc::new(mesh),
            surface: ModelChoice::SeedTorus.surface(),
            model: ModelChoice::SeedTorus,
            file: None,
            world_from_local: Mat4::IDENTITY,
            material: Material {
                ka: seed::ALBEDO,
                kd: seed::ALBEDO,
                ks: seed::SPECULAR,
                shininess: seed::SHININESS,
                specular: model::Lobe::Phong,
            },
            lights: vec![Light::point(seed::LIGHT_POSITION, seed::light_color())],
            attenuation: Attenuation::Off,
            terms: model::Terms::ALL,
            double_sided: false,
            vertex_colors: true,
            ambient: Vec3::splat(seed::AMBIENT_INTENSITY),
            camera: Camera::seed(),
            shading: Shading::Phong,
            user: None,
            view: model::views::TermView::Model,
            conventions: model::conventions::Conventions::default(),
        }
    }

    /// The seed's material, light and camera around another model.
    pub fn with_model(model: ModelChoice) -> Result<Self, SceneError> {
        let mut s = Scene::seed();
        s.set_model(model)?;
        Ok(s)
    }

    /// Replaces the model, keeping material, light and camera; its mesh and
    /// surface come with it. `Imported` keeps the current mesh and has no surface.
    pub fn set_model(&mut self, model: ModelChoice) -> Result<(), SceneError> {
        if model == ModelChoice::Imported {
            self.model = model;
            self.surface = None;
            return Ok(());
        }
        self.mesh = Arc::new(model.build()?);
        self.surface = model.surface();
        self.model = model;
        self.file = None;
        Ok(())
    }

    /// Replaces the mesh with one built by hand or loaded, standing for
    /// `surface` (none for files, planes and edited meshes).
    pub fn set_mesh(&mut self, mesh: Mesh, surface: Option<Surface>) {
        self.mesh = Arc::new(mesh);
        self.surface = surface;
        self.model = ModelChoice::Imported;
        self.file = None;
    }

    /// Replaces the mesh with one loaded from `file` (the importer's way in).
    pub fn set_file_mesh(&mut self, mesh: Mesh, file: FileId) {
        self.set_mesh(mesh, None);
        self.file = Some(file);
    }

    /// The file the mesh was loaded from, if it was loaded and not edited since.
    pub fn file(&self) -> Option<FileId> {
        self.file
    }

    /// The mesh.
    pub fn mesh(&self) -> &Arc<Mesh> {
        &self.mesh
    }

    /// The exact surface the mesh stands for, if any.
    pub fn surface(&self) -> Option<Surface> {
        self.surface
    }

    /// Which model the mesh was built from.
    pub fn model(&self) -> ModelChoice {
        self.model
    }

    /// Checks every value against [`limits`]: the one gate the command line,
    /// the panel and the loaders go through.
    pub fn validate(&self) -> Result<(), SceneError> {
        let m = &self.material;
        let at = |field| move |e| SceneError::new(field, e);
        limits::coefficient(m.ka).map_err(at(Field::Ka))?;
        limits::coefficient(m.kd).map_err(at(Field::Kd))?;
        limits::coefficient(m.ks).map_err(at(Field::Ks))?;
        limits::shininess(m.shininess).map_err(at(Field::Shininess))?;
        limits::coefficient(self.ambient).map_err(at(Field::Ambient))?;
        limits::light_count(self.lights.len()).map_err(at(Field::Lights))?;
        for (i, l) in self.lights.iter().enumerate() {
            match l.kind {
                LightKind::Point => limits::position(l.vector),
                LightKind::Directional => limits::direction(l.vector),
            }
            .map_err(at(Field::LightVector(i)))?;
            limits::coefficient(l.radiance()).map_err(at(Field::LightColor(i)))?;
        }
        if let Some([kl, kq]) = self.attenuation.coefficients() {
            limits::coefficient(Vec3::new(kl, kq, 0.0)).map_err(at(Field::Attenuation))?;
        }
        if let Some(s) = self.model.segments() {
            limits::segments(s).map_err(at(Field::Segments))?;
        }
        Ok(())
    }

    /// Points the camera as `framing` says, keeping its field of view.
    pub fn frame(&mut self, framing: &Framing) {
        self.camera = framing.camera(self.camera);
    }

    /// Whether vertex colours take part: the mesh has them and they are switched on.
    pub fn uses_vertex_colors(&self) -> bool {
        self.vertex_colors && self.mesh.colors.is_some()
    }

    /// Whether the base-colour texture takes part: the mesh has one and
    /// file colours are switched on (the same switch as vertex colours).
    pub fn uses_texture(&self) -> bool {
        self.vertex_colors && self.mesh.is_textured()
    }

    /// The transforms the GPU needs for a target of `aspect` (width / height).
    pub fn transforms(&self, aspect: f32) -> Transforms {
        let view_from_world = self.camera.view_from_world();
        let view_from_local = view_from_world * self.world_from_local;
        let clip_from_local = self.camera.clip_from_view(aspect) * view_from_local;
        // Normals need the inverse transpose to stay perpendicular under
        // non-uniform scale. A singular transform (a zero scale axis) has no
        // inverse, so this is the cofactor matrix (det · inverse transpose),
        // defined everywhere and pointing the same way; the shader renormalizes.
        let normal_from_local = normal_matrix(Mat3::from_mat4(view_from_local));
        Transforms {
            clip_from_local,
            view_from_local,
            normal_from_local,
            view_from_world,
        }
    }

    /// Whether the object transform mirrors (negative determinant), which
    /// turns counter-clockwise front faces clockwise on screen.
    pub fn mirrored(&self) -> bool {
        Mat3::from_mat4(self.world_from_local).determinant() < 0.0
    }

    /// Whether each term is on: switched on, and with a non-zero coefficient.
    pub fn active_terms(&self) -> model::Terms {
        let m = &self.material;
        let view = self.view.terms();
        model::Terms {
            ambient: self.terms.ambient
                && view.ambient
                && (self.ambient * m.ka).max_element() > 0.0,
            diffuse: self.terms.diffuse && view.diffuse && m.kd.max_element() > 0.0,
            specular: self.terms.specular && view.specular && m.ks.max_element() > 0.0,
        }
    }

    /// Scene light `j`'s index in the shader's order: point lights, then directional.
    pub fn shader_light_index(&self, j: usize) -> usize {
        let before = |k: LightKind| self.lights[..j].iter().filter(|l| l.kind == k).count();
        match self.lights[j].kind {
            LightKind::Point => before(LightKind::Point),
            LightKind::Directional => {
                self.lights
                    .iter()
                    .filter(|l| l.kind == LightKind::Point)
                    .count()
                    + before(LightKind::Directional)
            }
        }
    }

    /// The material in f64, for the reference.
    pub fn reference_material(&self) -> model::Material {
        let m = &self.material;
        model::Material {
            ka: m.ka.as_dvec3(),
            kd: m.kd.as_dvec3(),
            ks: m.ks.as_dvec3(),
            shininess: m.shininess as f64,
            specular: m.specular,
        }
    }

    /// The lighting in world space and f64, for the reference.
    pub fn reference_lighting(&self) -> model::Lighting {
        model::Lighting {
            ambient: self.ambient.as_dvec3(),
            lights: self
                .lights
                .iter()
                .map(|l| match l.kind {
                    LightKind::Point => model::RefLight::Point {
                        position: l.vector.as_dvec3(),
                        color: l.radiance().as_dvec3(),
                    },
                    LightKind::Directional => model::RefLight::Directional {
                        direction: model::safe_normalize(l.vector.as_dvec3()),
                        color: l.radiance().as_dvec3(),
                    },
                })
                .collect(),
            eye: self.camera.eye.as_dvec3(),
            attenuation: self.attenuation.coefficients().map(|k| k.map(f64::from)),
            terms: self.active_terms(),
            // The mistakes are measured against the correct model.
            conventions: model::conventions::Conventions {
                no_renormalize: false,
                model_matrix_normals: false,
                ..self.conventions
            },
        }
    }
}

/// Where a model's bounds put the camera and the seed's light: as the seed
/// places them for its torus, scaled to the bounds' sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Framing {
    /// The point looked at: the bounds' centre.
    pub target: Vec3,
    /// The eye, on +Z from the target.
    pub eye: Vec3,
    /// The near plane.
    pub near: f32,
    /// The far plane.
    pub far: f32,
    /// Where the seed's light goes, for a model that brings none.
    pub light: Vec3,
}

/// A model's bounds that no f32 camera within [`limits`] can frame.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the model's extent ({lo} to {hi}) is too large or too far out to frame: {what}: {error}")]
pub struct FrameError {
    /// The bounds' low corner, x,y,z.
    pub lo: String,
    /// The bounds' high corner.
    pub hi: String,
    /// What falls outside the limits: the camera's eye or target, the light.
    pub what: &'static str,
    /// How (boxed: the error stays small on the happy path).
    #[source]
    pub error: Box<LimitError>,
}

impl Framing {
    /// The framing of `bounds` (a mesh's (lo, hi); `None`, an empty mesh's:
    /// a unit sphere at the origin). Computed in f64, where the box of two
    /// f32 corners can't overflow (in f32, (hi − lo)² did past 1.8·10¹⁹, and
    /// the NaN camera was blamed on camera flags never given); refused,
    /// naming the extent, where the result is no camera and light that
    /// [`limits`] accept.
    pub fn of(bounds: Option<(Vec3, Vec3)>) -> Result<Self, FrameError> {
        let (centre, radius) = bounds.map_or((glam::DVec3::ZERO, 1.0), |(lo, hi)| {
            let (lo, hi) = (lo.as_dvec3(), hi.as_dvec3());
            ((lo + hi) * 0.5, ((hi - lo).length() * 0.5).max(1e-6))
        });
        // The seed torus is seen from its eye's distance: keep that ratio.
        let scale = radius / f64::from(seed::OUTER_RADIUS);
        let distance = scale * seed::EYE.as_dvec3().length();
        let refuse = move |what| {
            move |error| {
                let corner = |v: Vec3| format!("{:e},{:e},{:e}", v.x, v.y, v.z);
                let (lo, hi) = bounds.map_or(("none".into(), "none".into()), |(lo, hi)| {
                    (corner(lo), corner(hi))
                });
                FrameError {
                    lo,
                    hi,
                    what,
                    error: Box::new(error),
                }
            }
        };
        let framing = Framing {
            target: point(centre).map_err(refuse("the camera's target"))?,
            eye: point(centre + glam::DVec3::Z * distance).map_err(refuse("the camera's eye"))?,
            near: (distance * 0.004) as f32,
            far: (distance * 40.0) as f32,
            light: point(centre + seed::LIGHT_POSITION.as_dvec3() * scale)
                .map_err(refuse("the seed's light"))?,
        };
        limits::camera(&framing.camera(Camera::seed())).map_err(refuse("the camera"))?;
        Ok(framing)
    }

    /// `base` (its field of view) pointed as this framing says.
    pub fn camera(&self, base: Camera) -> Camera {
        Camera {
            eye: self.eye,
            target: self.target,
            near: self.near,
            far: self.far,
            ..base
        }
    }
}

/// `v` as an f32 point, where each coordinate is within
/// [`limits::MAX_COORDINATE`] (NaN is not).
fn point(v: glam::DVec3) -> Result<Vec3, LimitError> {
    let max = f64::from(limits::MAX_COORDINATE);
    match v
        .to_array()
        .into_iter()
        .find(|x| x.is_nan() || x.abs() > max)
    {
        None => Ok(v.as_vec3()),
        Some(x) => Err(LimitError::TooLarge {
            value: format!("{x:.3e}"),
            max: format!("{:e} in magnitude", limits::MAX_COORDINATE),
        }),
    }
}

/// The normal matrix of `m`: its cofactor matrix, which is `det(m)·inverse(m)ᵀ`,
/// times the sign of the determinant (so mirrored normals still point out),
/// divided by its largest entry (so scenes at 1e-6 or 1e6 scale keep normals
/// of reasonable length). Only the direction matters: the shaders renormalize.
pub fn normal_matrix(m: Mat3) -> Mat3 {
    let sign = if m.determinant() < 0.0 { -1.0 } else { 1.0 };
    let c = cofactor(m) * sign;
    let largest = c.to_cols_array().iter().fold(0.0f32, |a, v| a.max(v.abs()));
    if largest > 0.0 && largest.is_finite() {
        c * (1.0 / largest)
    } else {
        c
    }
}

/// The cofactor matrix of `m`: `det(m) · inverse(m)ᵀ` where the inverse
/// exists, and still defined (and finite) where it does not.
pub fn cofactor(m: Mat3) -> Mat3 {
    let (a, b, c) = (m.x_axis, m.y_axis, m.z_axis);
    Mat3::from_cols(b.cross(c), c.cross(a), a.cross(b))
}

/// The per-frame transforms derived from a scene.
#[derive(Clone, Copy, Debug)]
pub struct Transforms {
    /// Local to clip space.
    pub clip_from_local: Mat4,
    /// Local to view space.
    pub view_from_local: Mat4,
    /// The normal matrix of view_from_local's 3×3 (see [`normal_matrix`]):
    /// the sign-corrected cofactor matrix, scaled, not the inverse transpose itself.
    pub normal_from_local: Mat3,
    /// World to view, for the lights.
    pub view_from_world: Mat4,
}
