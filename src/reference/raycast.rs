//! The f64 reference image: the scene's own triangles ray-cast per pixel centre,
//! then shaded with the reference model under each interpolation scheme.
//!
//! Mirrors the schemes in `shaders/shading.wgsl`. The ray's hit gives
//! barycentrics in world space, which are exactly the perspective-correct
//! barycentrics the rasterizer interpolates with.

use glam::{DMat3, DMat4, DVec3, DVec4};

use super::footprint::footprint;
use crate::model::{Lighting, Material, NormalHandling, phong_tinted};
use crate::scene::{Scene, Shading};

/// Where a pixel's centre ray first meets a front-facing triangle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Triangle index.
    pub triangle: u32,
    /// Barycentric weights of the triangle's three vertices.
    pub bary: DVec3,
    /// Ray parameter (distance along the unnormalized ray), for depth order.
    pub t: f64,
    /// The triangle is seen from behind (only kept for double-sided scenes).
    pub back: bool,
}

/// The triangles of a scene in world space and f64.
pub struct WorldMesh {
    positions: Vec<DVec3>,
    normals: Vec<DVec3>,
    colors: Option<Vec<DVec3>>,
    indices: Vec<u32>,
    /// +1, or −1 when the transform mirrors (front faces then wind clockwise).
    winding: f64,
    /// The first triangle of the file's double-sided materials (`Mesh::double_sided_start`).
    double_sided_from: usize,
}

impl WorldMesh {
    /// Transforms the scene's smooth mesh to world space. Normals go through
    /// the normal matrix (the sign-corrected cofactor matrix, which points as
    /// the inverse transpose does) and are then made unit per vertex, as the
    /// Phong vertex stage does; the scheme interpolates those.
    pub fn from_scene(scene: &Scene) -> Self {
        let m = scene.world_from_local.as_dmat4();
        let m3 = DMat3::from_mat4(m);
        // As `scene::normal_matrix`: the cofactor matrix, sign-corrected.
        let sign = if m3.determinant() < 0.0 { -1.0 } else { 1.0 };
        let nm = DMat3::from_cols(
            m3.y_axis.cross(m3.z_axis),
            m3.z_axis.cross(m3.x_axis),
            m3.x_axis.cross(m3.y_axis),
        ) * sign;
        WorldMesh {
            positions: scene
                .mesh()
                .positions
                .iter()
                .map(|p| m.transform_point3(p.as_dvec3()))
                .collect(),
            // Unit per vertex after the normal matrix, as the Phong vertex stage does.
            normals: scene
                .mesh()
                .normals
                .iter()
                .map(|n| crate::model::safe_normalize(nm * n.as_dvec3()))
                .collect(),
            colors: scene
                .mesh()
                .colors
                .as_ref()
                .filter(|_| scene.vertex_colors)
                .map(|c| c.iter().map(|c| c.as_dvec3()).collect()),
            indices: scene.mesh().indices.clone(),
            winding: sign,
            double_sided_from: scene.mesh().double_sided_start(),
        }
    }

    fn tri(&self, t: u32) -> [usize; 3] {
        let i = 3 * t as usize;
        [
            self.indices[i] as usize,
            self.indices[i + 1] as usize,
            self.indices[i + 2] as usize,
        ]
    }
}

/// The hit per pixel of a `width`×`height` image, row-major from the top.
pub struct HitBuffer {
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// One entry per pixel; `None` where the ray hits nothing.
    pub hits: Vec<Option<Hit>>,
    mesh: WorldMesh,
}

/// The most ray–triangle tests one ray-cast may make: 2²⁸, a few seconds of
/// one core in a release build (one test is a few dozen f64 operations).
/// The seed at 1920×1080 makes about 3·10⁶; a file of screen-sized triangles
/// is far above.
pub const MAX_RAY_TESTS: u64 = 1 << 28;

/// A ray-cast refused before it starts.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error(
    "the f64 reference would make {tests} ray–triangle tests (each front-of-eye triangle's \
     on-screen rectangle, in pixels), more than the {MAX_RAY_TESTS} one reference may; \
     refused before it starts"
)]
pub struct TooManyRayTests {
    /// The tests the cast would make.
    pub tests: u64,
}

/// Each triangle's clip-space corners under the scene's camera at `aspect`.
fn clip_corners(mesh: &WorldMesh, clip_from_world: &DMat4, t: u32) -> [DVec4; 3] {
    mesh.tri(t)
        .map(|i| *clip_from_world * mesh.positions[i].extend(1.0))
}

fn clip_from_world(scene: &Scene, width: u32, height: u32) -> DMat4 {
    let aspect = width as f32 / height as f32;
    (scene.camera.clip_from_view(aspect) * scene.camera.view_from_world()).as_dmat4()
}

/// The ray–triangle tests [`cast`] would make: one per triangle, plus each
/// front-of-eye triangle's on-screen rectangle. Linear in the triangles.
pub fn ray_tests(scene: &Scene, width: u32, height: u32) -> u64 {
    let mesh = WorldMesh::from_scene(scene);
    tests_of(&mesh, &clip_from_world(scene, width, height), width, height)
}

fn tests_of(mesh: &WorldMesh, clip_from_world: &DMat4, width: u32, height: u32) -> u64 {
    (0..(mesh.indices.len() / 3) as u32)
        .map(|t| {
            let clip = clip_corners(mesh, clip_from_world, t);
            1 + footprint(&clip, width, height).map_or(0, |f| f.rect_pixels())
        })
        .sum()
}

/// Ray-casts every pixel centre of the scene at the given size, culling back
/// faces as the GPU pipeline does. Refused before it starts past
/// [`MAX_RAY_TESTS`].
pub fn cast(scene: &Scene, width: u32, height: u32) -> Result<HitBuffer, TooManyRayTests> {
    let mesh = WorldMesh::from_scene(scene);
    let clip_from_world = clip_from_world(scene, width, height);
    let tests = tests_of(&mesh, &clip_from_world, width, height);
    if tests > MAX_RAY_TESTS {
        return Err(TooManyRayTests { tests });
    }
    let window = Window {
        x: 0,
        y: 0,
        width: width as usize,
        height: height as usize,
    };
    Ok(cast_window(scene, mesh, width, height, window))
}

/// The surface pixel (`x`, `y`) of a `width`×`height` image sees, if any:
/// [`cast`] of that one pixel (the probe's). One test per triangle at most,
/// so never refused.
pub fn cast_pixel(scene: &Scene, width: u32, height: u32, x: u32, y: u32) -> Option<SurfacePoint> {
    if x >= width || y >= height {
        return None;
    }
    let window = Window {
        x: x as usize,
        y: y as usize,
        width: 1,
        height: 1,
    };
    cast_window(scene, WorldMesh::from_scene(scene), width, height, window).surface(0)
}

/// The pixels of the image a cast covers: its hits are this window's, row-major.
#[derive(Clone, Copy)]
struct Window {
    x: usize,
    y: usize,
    width: usize,
    height: usize,
}

fn cast_window(scene: &Scene, mesh: WorldMesh, width: u32, height: u32, win: Window) -> HitBuffer {
    let clip_from_world = clip_from_world(scene, width, height);
    let world_from_clip = clip_from_world.inverse();
    let eye = scene.camera.eye.as_dvec3();
    let mut hits: Vec<Option<Hit>> = vec![None; win.width * win.height];
    let ray_dir = |px: usize, py: usize| -> DVec3 {
        let ndc_x = (px as f64 + 0.5) / width as f64 * 2.0 - 1.0;
        let ndc_y = 1.0 - (py as f64 + 0.5) / height as f64 * 2.0;
        let far = world_from_clip * DVec4::new(ndc_x, ndc_y, 1.0, 1.0);
        far.truncate() / far.w - eye
    };
    for t in 0..(mesh.indices.len() / 3) as u32 {
        let [ia, ib, ic] = mesh.tri(t);
        let (a, b, c) = (mesh.positions[ia], mesh.positions[ib], mesh.positions[ic]);
        let (e1, e2) = (b - a, c - a);
        // Counter-clockwise front faces (clockwise when mirrored); a face seen
        // edge-on or from behind is culled unless the scene, or the file's
        // material of its triangle, is double-sided.
        let back = e1.cross(e2).dot(eye - a) * mesh.winding <= 0.0;
        let two_sided = scene.double_sided || t as usize >= mesh.double_sided_from;
        if back && !two_sided {
            continue;
        }
        let Some(f) = footprint(&clip_corners(&mesh, &clip_from_world, t), width, height) else {
            continue;
        };
        let (x0, x1) = (f.x0.max(win.x), f.x1.min(win.x + win.width - 1));
        let (y0, y1) = (f.y0.max(win.y), f.y1.min(win.y + win.height - 1));
        for py in y0..=y1 {
            for px in x0..=x1 {
                let Some((tt, u, v)) = intersect(eye, ray_dir(px, py), a, e1, e2) else {
                    continue;
                };
                let slot = &mut hits[(py - win.y) * win.width + (px - win.x)];
                if slot.is_none_or(|old| tt < old.t) {
                    *slot = Some(Hit {
                        triangle: t,
                        bary: DVec3::new(1.0 - u - v, u, v),
                        t: tt,
                        back,
                    });
                }
            }
        }
    }
    HitBuffer {
        width: win.width as u32,
        height: win.height as u32,
        hits,
        mesh,
    }
}

/// Möller–Trumbore: (t, u, v) of the ray o + t·d against triangle (a, a+e1, a+e2).
fn intersect(o: DVec3, d: DVec3, a: DVec3, e1: DVec3, e2: DVec3) -> Option<(f64, f64, f64)> {
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > 0.0).then_some((t, u, v))
}

/// The surface a pixel sees, in world space. For a back face of a
/// double-sided scene the normals are already negated.
#[derive(Clone, Copy, Debug)]
pub struct SurfacePoint {
    /// The hit point (the interpolated position).
    pub position: DVec3,
    /// The interpolated vertex normal, not renormalized.
    pub normal: DVec3,
    /// The triangle's geometric unit normal, on the side of the front face.
    pub face_normal: DVec3,
    /// The triangle's vertex positions and normals.
    pub vertices: [(DVec3, DVec3); 3],
    /// The vertex colours (1 without vertex colours).
    pub vertex_tints: [DVec3; 3],
    /// The interpolated vertex colour.
    pub tint: DVec3,
    /// Barycentric weights of the vertices.
    pub bary: DVec3,
}

impl HitBuffer {
    /// The surface seen by pixel `index` (row-major), if any.
    pub fn surface(&self, index: usize) -> Option<SurfacePoint> {
        let hit = self.hits.get(index).copied().flatten()?;
        let m = &self.mesh;
        let idx = m.tri(hit.triangle);
        let b = hit.bary;
        let side = if hit.back { -1.0 } else { 1.0 };
        let vertices = idx.map(|i| (m.positions[i], m.normals[i] * side));
        let vertex_tints = idx.map(|i| m.colors.as_ref().map_or(DVec3::ONE, |c| c[i]));
        let [(pa, na), (pb, nb), (pc, nc)] = vertices;
        Some(SurfacePoint {
            position: pa * b.x + pb * b.y + pc * b.z,
            normal: na * b.x + nb * b.y + nc * b.z,
            face_normal: (pb - pa).cross(pc - pa).normalize_or_zero() * m.winding * side,
            vertices,
            vertex_tints,
            tint: vertex_tints[0] * b.x + vertex_tints[1] * b.y + vertex_tints[2] * b.z,
            bary: b,
        })
    }

    /// The reference colour (unclamped) of every pixel under `shading`,
    /// `None` where nothing is hit.
    pub fn intensities(
        &self,
        shading: Shading,
        material: &Material,
        lighting: &Lighting,
        normals: NormalHandling,
    ) -> Vec<Option<DVec3>> {
        (0..self.hits.len())
            .map(|i| {
                let s = self.surface(i)?;
                Some(match shading {
                    Shading::Phong => {
                        phong_tinted(s.position, s.normal, s.tint, material, lighting, normals)
                    }
                    Shading::Flat => phong_tinted(
                        s.position,
                        s.face_normal,
                        s.tint,
                        material,
                        lighting,
                        normals,
                    ),
                    Shading::Gouraud => {
                        let at = |k: usize| {
                            let (p, n) = s.vertices[k];
                            phong_tinted(p, n, s.vertex_tints[k], material, lighting, normals)
                        };
                        at(0) * s.bary.x + at(1) * s.bary.y + at(2) * s.bary.z
                    }
                })
            })
            .collect()
    }

    /// The reference display colour (each channel in [0, 1]) of every pixel
    /// under `shading`, `None` where nothing is hit.
    pub fn shade(
        &self,
        shading: Shading,
        material: &Material,
        lighting: &Lighting,
        normals: NormalHandling,
    ) -> Vec<Option<DVec3>> {
        self.intensities(shading, material, lighting, normals)
            .into_iter()
            .map(|c| c.map(|c| lighting.display(c)))
            .collect()
    }
}
