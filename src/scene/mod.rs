//! The CPU-side scene: meshes, material, light, camera and the seed preset.
//! Nothing here knows about wgpu.

pub mod camera;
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

/// A point light in world space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    /// Position in world space.
    pub position: Vec3,
    /// Intensity I_p, used for both the diffuse and the specular term.
    pub color: Vec3,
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
        }
    }

    /// A short description for the panel and logs.
    pub fn label(self) -> String {
        match self {
            ModelChoice::SeedTorus => "seed torus (16×25)".into(),
            ModelChoice::Sphere { segments } => format!("UV sphere ({segments})"),
            ModelChoice::Torus { segments } => format!("torus ({segments})"),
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
    /// The point light.
    pub light: PointLight,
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
            light: PointLight {
                position: Vec3::new(-20.0, 10.0, 10.0),
                color: Vec3::splat(0.7),
            },
            ambient: Vec3::splat(0.3),
            camera: Camera::seed(),
            shading: Shading::Phong,
        }
    }

    /// Replaces the model, keeping material, light and camera.
    pub fn set_model(&mut self, model: ModelChoice) {
        let mesh = model.build();
        self.flat_mesh = Arc::new(mesh.flattened());
        self.mesh = Arc::new(mesh);
        self.model = model;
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
        // The inverse transpose keeps normals perpendicular under non-uniform scale.
        let normal_from_local = Mat3::from_mat4(view_from_local).inverse().transpose();
        Transforms {
            clip_from_local,
            view_from_local,
            normal_from_local,
            light_pos_view: view_from_world.transform_point3(self.light.position),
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
            light_pos: self.light.position.as_dvec3(),
            light_color: self.light.color.as_dvec3(),
            eye: self.camera.eye.as_dvec3(),
        }
    }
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
    /// The light in view space.
    pub light_pos_view: Vec3,
}
