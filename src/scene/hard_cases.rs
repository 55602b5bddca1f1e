//! The hard cases: small scenes where the model's arithmetic is most likely
//! to break, each with its expected behaviour in one line.
//!
//! `tests/hard_cases.rs` renders every case in every scheme into a float
//! target and asserts the expectation; the viewer lists them under "Hard cases".

use glam::{Mat4, Vec3};

use super::{Attenuation, Camera, Light, Mesh, ModelChoice, Scene, SceneError, seed};

/// A named hard case.
pub struct HardCase {
    /// Short name (also the test's and the panel's).
    pub name: &'static str,
    /// The expected behaviour, in one line.
    pub expect: &'static str,
    /// Builds the scene.
    pub build: fn() -> Result<Scene, SceneError>,
}

fn sphere(segments: u32) -> Result<Scene, SceneError> {
    Scene::with_model(ModelChoice::Sphere { segments })
}

/// The scene around an edited mesh, which stands for no analytic surface.
fn with_mesh(mut scene: Scene, mesh: Mesh) -> Scene {
    scene.set_mesh(mesh, None);
    scene
}

/// A plane seen from (0, −10, 10) looking at its centre, lit from straight above.
pub fn plane_scene() -> Scene {
    let mut s = with_mesh(Scene::seed(), Mesh::plane(20.0, 8));
    s.camera = Camera {
        eye: Vec3::new(0.0, -10.0, 10.0),
        ..Camera::seed()
    };
    s.lights = vec![Light::directional(Vec3::Z, seed::light_color())];
    s
}

/// A plane lit by a directional light `elevation_deg` above its horizon
/// (negative: below), from the side away from the eye.
pub fn grazing(elevation_deg: f32) -> Scene {
    let mut s = plane_scene();
    let e = elevation_deg.to_radians();
    s.lights = vec![Light::directional(
        Vec3::new(0.0, e.cos(), e.sin()),
        seed::light_color(),
    )];
    s
}

/// Scales the whole seed-like scene (geometry, camera, light) by `k`.
pub fn scaled_scene(k: f32) -> Result<Scene, SceneError> {
    let mut s = sphere(64)?;
    s.world_from_local = Mat4::from_scale(Vec3::splat(k));
    s.camera.eye *= k;
    s.camera.near *= k;
    s.camera.far *= k;
    for l in &mut s.lights {
        l.vector *= k;
    }
    Ok(s)
}

/// Every hard case.
pub fn all() -> Vec<HardCase> {
    vec![
        HardCase {
            name: "shininess 0",
            expect: "specular = k_s·I_p wherever N·L > 0 and R·V ≥ 0; pow(0, 0) is never evaluated",
            build: || {
                let mut s = sphere(64)?;
                s.material.shininess = 0.0;
                Ok(s)
            },
        },
        HardCase {
            name: "shininess 1",
            expect: "matches the f64 reference",
            build: || {
                let mut s = sphere(64)?;
                s.material.shininess = 1.0;
                Ok(s)
            },
        },
        HardCase {
            name: "shininess 10000",
            expect: "matches the f64 reference within f32 pow's error; a pin-point highlight, never Inf",
            build: || {
                let mut s = sphere(256)?;
                s.material.shininess = 10_000.0;
                Ok(s)
            },
        },
        HardCase {
            name: "R·V rounds above 1",
            expect: "eye and light on the normal at the sphere's pole: the peak is exactly k_s·I_p, never more",
            build: || {
                let mut s = sphere(256)?;
                s.lights[0].vector = s.camera.eye;
                s.material.shininess = 10_000.0;
                Ok(s)
            },
        },
        HardCase {
            name: "light behind",
            expect: "N·L ≤ 0 everywhere visible: ambient only, no specular on the dark side",
            build: || {
                let mut s = sphere(64)?;
                s.lights[0].vector = Vec3::new(0.0, 0.0, -60.0);
                Ok(s)
            },
        },
        HardCase {
            name: "back faces",
            expect: "double-sided plane seen from behind a light above it: the back face gets no diffuse or specular",
            build: || {
                let mut s = plane_scene();
                s.double_sided = true;
                s.camera.eye = Vec3::new(0.0, -10.0, -10.0);
                Ok(s)
            },
        },
        HardCase {
            name: "grazing light",
            expect: "a light 0.1° above the horizon: barely lit, continuous with the sweep through 0° (see tests)",
            build: || Ok(grazing(0.1)),
        },
        HardCase {
            name: "light on the surface",
            expect: "a point light exactly at a vertex of the torus's inner ring: L = 0 there, no NaN; across the hole is lit",
            build: || {
                let mut s = Scene::seed();
                // The inner-equator vertex on +X (j = 8 of 16 radial segments, i = 0), taken exactly.
                let on_surface = s.mesh().positions[8 * 26];
                s.lights[0].vector = on_surface;
                Ok(s)
            },
        },
        HardCase {
            name: "eye on the surface",
            expect: "the eye exactly at a vertex of the sphere, looking in (double-sided): V = 0 there, no NaN",
            build: || {
                let mut s = sphere(32)?;
                // The vertex nearest +Z, taken exactly.
                let eye = s
                    .mesh()
                    .positions
                    .iter()
                    .copied()
                    .fold(Vec3::ZERO, |a, p| if p.z > a.z { p } else { a });
                s.camera = Camera {
                    eye,
                    target: Vec3::ZERO,
                    ..Camera::seed()
                };
                s.double_sided = true;
                s.lights = vec![Light::point(Vec3::ZERO, seed::light_color())];
                Ok(s)
            },
        },
        HardCase {
            name: "light 1e20 away",
            expect: "d² overflows f32: lights as a directional light from that direction, no NaN",
            build: || {
                let mut s = sphere(64)?;
                s.lights[0].vector = Vec3::new(-2.0, 1.0, 1.0) * 1e20;
                Ok(s)
            },
        },
        HardCase {
            name: "light 1e20 away, attenuated",
            expect: "attenuation's limit at infinity: ambient only, no NaN",
            build: || {
                let mut s = sphere(64)?;
                s.lights[0].vector = Vec3::new(-2.0, 1.0, 1.0) * 1e20;
                s.attenuation = Attenuation::Distance {
                    linear: 0.0,
                    quadratic: 0.01,
                };
                Ok(s)
            },
        },
        HardCase {
            name: "zero-length normals",
            expect: "no normal, no direction: ambient only in Gouraud and Phong (Flat uses the face's own normal)",
            build: || {
                let s = sphere(32)?;
                let mut m = (**s.mesh()).clone();
                m.normals.iter_mut().for_each(|n| *n = Vec3::ZERO);
                Ok(with_mesh(s, m))
            },
        },
        HardCase {
            name: "tiny normals",
            expect: "normals 10⁻²⁵ long still have a direction: lit as unit normals (their square would underflow f32)",
            build: || {
                let s = sphere(32)?;
                let mut m = (**s.mesh()).clone();
                m.normals.iter_mut().for_each(|n| *n *= 1e-25);
                Ok(with_mesh(s, m))
            },
        },
        HardCase {
            name: "cancelling normals",
            expect: "vertex normals alternate +z and −z: the interpolated normal passes through 0; no NaN",
            build: || {
                let s = plane_scene();
                let mut m = (**s.mesh()).clone();
                for (i, n) in m.normals.iter_mut().enumerate() {
                    *n = if i % 2 == 0 { Vec3::Z } else { -Vec3::Z };
                }
                let mut s = with_mesh(s, m);
                s.lights = vec![Light::point(Vec3::new(3.0, 2.0, 6.0), seed::light_color())];
                Ok(s)
            },
        },
        HardCase {
            name: "non-unit normals",
            expect: "normals √3 long light exactly as unit normals (renormalized)",
            build: || {
                let s = sphere(64)?;
                let mut m = (**s.mesh()).clone();
                m.normals.iter_mut().for_each(|n| *n *= 3f32.sqrt());
                Ok(with_mesh(s, m))
            },
        },
        HardCase {
            name: "non-uniform scale",
            expect: "a sphere scaled (2,1,1) lights like the analytic ellipsoid",
            build: || {
                let mut s = sphere(256)?;
                s.world_from_local = Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0));
                s.camera.eye = Vec3::new(0.0, 0.0, 45.0);
                Ok(s)
            },
        },
        HardCase {
            name: "mirrored",
            expect: "scale (−1,1,1): front faces are still the ones drawn and lit",
            build: || {
                let mut s = sphere(64)?;
                s.world_from_local = Mat4::from_scale(Vec3::new(-1.0, 1.0, 1.0));
                Ok(s)
            },
        },
        HardCase {
            name: "singular scale",
            expect: "scale (1,1,0) flattens the sphere to a disc: no NaN, lit with the disc's normal",
            build: || {
                let mut s = sphere(64)?;
                s.world_from_local = Mat4::from_scale(Vec3::new(1.0, 1.0, 0.0));
                s.double_sided = true;
                Ok(s)
            },
        },
        HardCase {
            name: "degenerate triangles",
            expect: "zero-area triangles (repeated vertices) add nothing and produce no NaN",
            build: || {
                let s = sphere(32)?;
                let mut m = (**s.mesh()).clone();
                let t = m.triangle_count() as u32;
                for i in 0..t {
                    let a = m.indices[(3 * i) as usize];
                    let b = m.indices[(3 * i + 1) as usize];
                    m.indices.extend_from_slice(&[a, a, b, b, b, b]);
                }
                Ok(with_mesh(s, m))
            },
        },
        HardCase {
            name: "huge coordinates",
            expect: "the scene at 1e6 scale renders as at unit scale",
            build: || scaled_scene(1e6),
        },
        HardCase {
            name: "tiny coordinates",
            expect: "the scene at 1e-6 scale renders as at unit scale",
            build: || scaled_scene(1e-6),
        },
        HardCase {
            name: "k above 1",
            expect: "k_a = k_d = k_s = 5: the display saturates at 1 and never wraps",
            build: || {
                let mut s = sphere(64)?;
                s.material.ka = Vec3::splat(5.0);
                s.material.kd = Vec3::splat(5.0);
                s.material.ks = Vec3::splat(5.0);
                Ok(s)
            },
        },
        HardCase {
            name: "L = −V",
            expect: "Blinn-Phong with the light straight behind the point as the eye sees it \
                     (normals turned to face the light): L + V = 0 has no half vector; N·H is 0, \
                     never NaN, and Phong's R·V is −1",
            build: || {
                let mut s = with_mesh(Scene::seed(), Mesh::plane(20.0, 8));
                let mut m = (**s.mesh()).clone();
                m.normals.iter_mut().for_each(|n| *n = -Vec3::Z);
                s = with_mesh(s, m);
                // The seed's eye at (0, 0, 25) looks down −z at the plane's
                // centre vertex: there V = +z and L = −z exactly.
                s.lights = vec![Light::directional(-Vec3::Z, seed::light_color())];
                s.material.specular = crate::model::Lobe::Blinn;
                Ok(s)
            },
        },
        HardCase {
            name: "Gouraud convexity",
            expect: "Gouraud: each pixel lies within its triangle's vertex intensities",
            build: || sphere(12),
        },
    ]
}
