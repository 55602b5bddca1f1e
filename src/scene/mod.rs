//! The CPU-side scene: meshes, material, light, camera and the seed preset.
//! Nothing here knows about wgpu.

pub mod assets;
pub mod camera;
pub mod gltf_import;
pub mod hard_cases;
pub mod mesh;

pub use camera::{Camera, OrbitCamera};
pub use mesh::Mesh;

use glam::{Mat3, Mat4, Vec3};
use std::sync::Arc;

use crate::model;

/// How the reflection model is interpolated across a triangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Shading {
    /// One normal per triangle, the model per fragment.
    Flat,
    /// The model per vertex, the colour interpolated.
    Gouraud,
    /// Normal and position interpolated, the normal renormalized, the model per fragment.
    #[default]
    Phong,
}

impl Shading {
    /// Every scheme, in the order the panel lists them.
    pub const ALL: [Shading; 3] = [Shading::Flat, Shading::Gouraud, Shading::Phong];

    /// The lower-case name used on the command line and in file names.
    pub fn name(self) -> &'static str {
        match self {
            Shading::Flat => "flat",
            Shading::Gouraud => "gouraud",
            Shading::Phong => "phong",
        }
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
}

/// What kind of light a [`Light`] is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LightKind {
    /// Light from a point, in all directions.
    Point,
    /// Light from infinitely far away, from one direction.
    Directional,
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

/// Which built-in model a scene shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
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
    /// A mesh loaded from a file (or built by hand): kept as it is.
    Imported,
}

/// Largest segment count a procedural model accepts (2048² quads is ~8M triangles).
pub const MAX_SEGMENTS: u32 = 2048;
/// Smallest segment count that still closes a surface.
pub const MIN_SEGMENTS: u32 = 3;

impl ModelChoice {
    /// Builds the mesh. `segments` must lie in `MIN_SEGMENTS..=MAX_SEGMENTS`
    /// (the CLI and panel enforce it); it is clamped here as a last resort.
    pub fn build(self) -> Mesh {
        match self {
            ModelChoice::SeedTorus => Mesh::torus(10.0, 3.0, 16, 25),
            ModelChoice::Sphere { segments } => {
                let s = segments.clamp(MIN_SEGMENTS, MAX_SEGMENTS);
                Mesh::uv_sphere(10.0, s, (s / 2).max(2))
            }
            ModelChoice::Torus { segments } => {
                let s = segments.clamp(MIN_SEGMENTS, MAX_SEGMENTS);
                // The seed's aspect: 16 radial segments for 25 tubular ones.
                let radial = ((s as f32) * 16.0 / 25.0).round().max(3.0) as u32;
                Mesh::torus(10.0, 3.0, radial, s)
            }
            // There is nothing to rebuild from: `Scene::set_model` keeps the mesh.
            ModelChoice::Imported => Mesh::default(),
        }
    }

    /// A short description for the panel and logs.
    pub fn label(self) -> String {
        match self {
            ModelChoice::SeedTorus => "seed torus (16×25)".into(),
            ModelChoice::Sphere { segments } => format!("UV sphere ({segments})"),
            ModelChoice::Torus { segments } => format!("torus ({segments})"),
            ModelChoice::Imported => "imported mesh".into(),
        }
    }
}

/// Everything one frame draws. CPU only.
#[derive(Clone, Debug)]
pub struct Scene {
    /// The mesh with smooth (per-vertex) normals.
    pub mesh: Arc<Mesh>,
    /// The same surface with one normal per triangle, for flat shading.
    pub flat_mesh: Arc<Mesh>,
    /// Which model `mesh` was built from.
    pub model: ModelChoice,
    /// Object to world transform.
    pub world_from_local: Mat4,
    /// Reflection coefficients.
    pub material: Material,
    /// The lights; at most `render::shader::MAX_LIGHTS`.
    pub lights: Vec<Light>,
    /// Linear and quadratic attenuation of point lights, `1/(1 + kl·d + kq·d²)`;
    /// (0, 0), the seed's, is off.
    pub attenuation: [f32; 2],
    /// Which terms are switched on (a term with zero coefficients is off too).
    pub terms: model::Terms,
    /// Light back faces (normal negated) instead of culling them.
    pub double_sided: bool,
    /// Use the mesh's vertex colours (if it has any); off, only k_a and k_d colour it.
    pub vertex_colors: bool,
    /// Ambient intensity I_a.
    pub ambient: Vec3,
    /// The camera.
    pub camera: Camera,
    /// Interpolation scheme.
    pub shading: Shading,
}

impl Scene {
    /// The seed scene: the three.js assignment, rebuilt.
    pub fn seed() -> Self {
        Self::with_model(ModelChoice::SeedTorus)
    }

    /// The seed's material, light and camera around another model.
    pub fn with_model(model: ModelChoice) -> Self {
        let mesh = model.build();
        let flat_mesh = Arc::new(mesh.flattened());
        Scene {
            mesh: Arc::new(mesh),
            flat_mesh,
            model,
            world_from_local: Mat4::IDENTITY,
            material: Material {
                ka: Vec3::new(0.25, 0.25, 0.85),
                kd: Vec3::new(0.25, 0.25, 0.85),
                ks: Vec3::ONE,
                shininess: 16.0,
            },
            lights: vec![Light::point(Vec3::new(-20.0, 10.0, 10.0), Vec3::splat(0.7))],
            attenuation: [0.0, 0.0],
            terms: model::Terms::ALL,
            double_sided: false,
            vertex_colors: true,
            ambient: Vec3::splat(0.3),
            camera: Camera::seed(),
            shading: Shading::Phong,
        }
    }

    /// Replaces the model, keeping material, light and camera. `Imported`
    /// keeps the current mesh.
    pub fn set_model(&mut self, model: ModelChoice) {
        if model == ModelChoice::Imported {
            self.model = model;
            return;
        }
        let mesh = model.build();
        self.flat_mesh = Arc::new(mesh.flattened());
        self.mesh = Arc::new(mesh);
        self.model = model;
    }

    /// A scene around an imported glTF: the file's colours (k_a = k_d = 1
    /// times the vertex colours), its k_s if it has one, its lights, or one
    /// light placed relative to the bounds as the seed's is to the torus; the
    /// camera framed on the bounds.
    pub fn from_import(imported: gltf_import::Imported) -> Self {
        let mut s = Scene::seed();
        s.mesh = Arc::new(imported.mesh);
        s.flat_mesh = Arc::new(Mesh::default());
        s.model = ModelChoice::Imported;
        s.material.ka = Vec3::ONE;
        s.material.kd = Vec3::ONE;
        if let Some(ks) = imported.specular {
            s.material.ks = ks;
        }
        let (centre, radius) = s.mesh.bounds().map_or((Vec3::ZERO, 1.0), |(lo, hi)| {
            ((lo + hi) * 0.5, ((hi - lo).length() * 0.5).max(1e-6))
        });
        s.frame(centre, radius);
        s.lights = if imported.lights.is_empty() {
            // The seed's light sits at (−20, 10, 10) for a torus of outer radius 13.
            vec![Light::point(
                centre + Vec3::new(-20.0, 10.0, 10.0) / 13.0 * radius,
                Vec3::splat(0.7),
            )]
        } else {
            imported.lights
        };
        s
    }

    /// Points the camera at a sphere (centre, radius) so it fills the view as the seed torus does.
    pub fn frame(&mut self, centre: Vec3, radius: f32) {
        // The seed torus (outer radius 13) is seen from 25 units: keep that ratio.
        let distance = radius * 25.0 / 13.0;
        self.camera.target = centre;
        self.camera.eye = centre + Vec3::Z * distance;
        self.camera.near = distance * 0.004;
        self.camera.far = distance * 40.0;
    }

    /// Whether vertex colours take part: the mesh has them and they are switched on.
    pub fn uses_vertex_colors(&self) -> bool {
        self.vertex_colors && self.mesh.colors.is_some()
    }

    /// The mesh the current scheme draws.
    pub fn active_mesh(&self) -> &Arc<Mesh> {
        match self.shading {
            Shading::Flat => &self.flat_mesh,
            _ => &self.mesh,
        }
    }

    /// The transforms the GPU needs for a target of `aspect` (width / height).
    pub fn transforms(&self, aspect: f32) -> Transforms {
        let view_from_world = self.camera.view_from_world();
        let view_from_local = view_from_world * self.world_from_local;
        let clip_from_local = self.camera.clip_from_view(aspect) * view_from_local;
        // The inverse transpose keeps normals perpendicular under non-uniform
        // scale. For a singular transform (a zero scale axis) there is no
        // inverse; the cofactor matrix (det · inverse transpose) is defined
        // everywhere and points the same way, and the shader renormalizes.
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
        model::Terms {
            ambient: self.terms.ambient && (self.ambient * m.ka).max_element() > 0.0,
            diffuse: self.terms.diffuse && m.kd.max_element() > 0.0,
            specular: self.terms.specular && m.ks.max_element() > 0.0,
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
            attenuation: self.attenuation.map(f64::from),
            terms: self.active_terms(),
        }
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
    /// Inverse transpose of view_from_local's 3×3.
    pub normal_from_local: Mat3,
    /// World to view, for the lights.
    pub view_from_world: Mat4,
}
