//! GPU-side structs: explicitly padded `#[repr(C)]` Pod types.
//!
//! Keep in sync with `struct Frame` in `shaders/lighting.wgsl`; the layout is
//! checked against naga's reflection of the WGSL in `tests/shaders.rs`.

use bytemuck::{Pod, Zeroable};

use super::shader::{MAX_LIGHTS, Program};
use glam::Vec3;

use crate::scene::{LightKind, Scene};

/// One light (`Light` in lighting.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct GpuLight {
    /// xyz: position (point) or unit direction towards the light
    /// (directional), in view space; w: padding.
    pub vector: [f32; 4],
    /// rgb: I_p; w: padding.
    pub color: [f32; 4],
}

/// The per-frame uniform block (`Frame` in lighting.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct FrameUniforms {
    /// Local to clip space, column-major.
    pub clip_from_local: [[f32; 4]; 4],
    /// Local to view space, column-major.
    pub view_from_local: [[f32; 4]; 4],
    /// The normal matrix of view_from_local; WGSL pads each column to 16 bytes.
    pub normal_from_local: [[f32; 4]; 3],
    /// rgb: I_a; w: padding.
    pub ambient: [f32; 4],
    /// rgb: k_a; w: padding.
    pub ka: [f32; 4],
    /// rgb: k_d; w: padding.
    pub kd: [f32; 4],
    /// rgb: k_s; w: padding.
    pub ks: [f32; 4],
    /// x: shininess n; y, z: linear and quadratic attenuation; w: the
    /// physical falloff's cutoff distance.
    pub params: [f32; 4],
    /// x: point lights; y: directional lights; z: term flags
    /// (1 ambient, 2 diffuse, 4 specular, 8 attenuation, 16 Blinn-Phong); w: padding.
    pub counts: [u32; 4],
    /// Point lights first, then directional lights.
    pub lights: [GpuLight; MAX_LIGHTS],
    /// The user's model's parameters, in slot order (`@param`).
    pub user: [[f32; 4]; 2],
    /// x: the slot the probe variant writes (`render::probe`); 0 elsewhere.
    pub probe: [u32; 4],
    /// From a pixel to view space (`view_position` in shading.wgsl): xy the
    /// target's centre in pixels, zw the view-space x and y per pixel at
    /// depth −1 (`unproject`).
    pub unproject: [f32; 4],
}

impl FrameUniforms {
    /// The uniforms for `scene` drawn into a target of `width` × `height` pixels.
    /// Lights beyond `MAX_LIGHTS` are dropped (the scene's builders refuse them).
    pub fn new(scene: &Scene, width: u32, height: u32) -> Self {
        let aspect = width as f32 / height as f32;
        let t = scene.transforms(aspect);
        let m = &scene.material;
        let n = t.normal_from_local;
        let mut lights = [GpuLight::zeroed(); MAX_LIGHTS];
        let points = scene.lights.iter().filter(|l| l.kind == LightKind::Point);
        let directionals = scene
            .lights
            .iter()
            .filter(|l| l.kind == LightKind::Directional);
        let mut count = [0u32; 2];
        for (slot, light) in lights.iter_mut().zip(points.chain(directionals)) {
            let vector = match light.kind {
                LightKind::Point => {
                    count[0] += 1;
                    t.view_from_world.transform_point3(light.vector)
                }
                LightKind::Directional => {
                    count[1] += 1;
                    // Scaled by its largest component first, so that a large
                    // finite direction's squared length cannot overflow f32.
                    let largest = light.vector.abs().max_element();
                    let v = if largest > 0.0 {
                        light.vector / largest
                    } else {
                        Vec3::ZERO
                    };
                    t.view_from_world.transform_vector3(v).normalize_or_zero()
                }
            };
            *slot = GpuLight {
                vector: vector.extend(0.0).to_array(),
                color: light.radiance().extend(0.0).to_array(),
            };
        }
        let attenuation = scene.attenuation.coefficients();
        // The uber variant's runtime bits, from the feature table.
        let flags = super::key::feature_key(scene, Program::Shaded(scene.shading)).runtime_flags();
        FrameUniforms {
            clip_from_local: t.clip_from_local.to_cols_array_2d(),
            view_from_local: t.view_from_local.to_cols_array_2d(),
            normal_from_local: [
                n.x_axis.extend(0.0).to_array(),
                n.y_axis.extend(0.0).to_array(),
                n.z_axis.extend(0.0).to_array(),
            ],
            ambient: scene.ambient.extend(0.0).to_array(),
            ka: m.ka.extend(0.0).to_array(),
            kd: m.kd.extend(0.0).to_array(),
            ks: m.ks.extend(0.0).to_array(),
            params: {
                let [kl, kq] = attenuation.unwrap_or([0.0, 0.0]);
                // w: the physical falloff's cutoff distance (0: none).
                let cutoff = scene.conventions.physical_falloff.unwrap_or(0.0);
                [m.shininess, kl, kq, cutoff]
            },
            counts: [count[0], count[1], flags, 0],
            lights,
            user: user_params(scene),
            probe: view_output(scene),
            unproject: unproject(scene.camera.clip_from_view(aspect), width, height),
        }
    }
}

/// What takes a fragment's pixel centre (x, y) and its view-space depth z
/// back to its view-space position: x_v = −z·(x − cx)·sx and y_v =
/// −z·(y − cy)·sy, for the symmetric perspective projection the camera
/// makes (clip x = P00·x_v, clip y = P11·y_v, clip w = −z_v; framebuffer y
/// points down). x − cx is exact in f32 (half-integers well under 2²⁴), so
/// each coordinate is two roundings from its exact value.
fn unproject(clip_from_view: glam::Mat4, width: u32, height: u32) -> [f32; 4] {
    let (w, h) = (width as f32, height as f32);
    let (p00, p11) = (clip_from_view.x_axis.x, clip_from_view.y_axis.y);
    [w / 2.0, h / 2.0, 2.0 / (w * p00), -2.0 / (h * p11)]
}

/// What the probe variant returns for the scene's view (`shaders/probe.wgsl`'s
/// `probe_pixel`): [slot, mode, lane, 0]; mode 1 is a vector as colour,
/// 2 one lane as grey. Zero (the raw slot 0) for the model and its terms.
fn view_output(scene: &Scene) -> [u32; 4] {
    use crate::model::views::TermView;
    // The scene's first light's dot products: slot 8 + 6i + 2 (x N·L, y max(N·L, 0), z the cosine clamped).
    let dots =
        8 + 6 * if scene.lights.is_empty() {
            0
        } else {
            scene.shader_light_index(0) as u32
        } + 2;
    match scene.view {
        TermView::Normal => [2, 1, 0, 0],
        TermView::NDotL => [dots, 2, 1, 0],
        TermView::Cosine => [dots, 2, 2, 0],
        TermView::Model | TermView::Ambient | TermView::Diffuse | TermView::Specular => [0; 4],
    }
}

/// The user's model's parameter values, 8 slots (unused ones 0).
fn user_params(scene: &Scene) -> [[f32; 4]; 2] {
    let mut out = [[0.0; 4]; 2];
    if let Some(u) = &scene.user {
        for (i, v) in u.values.iter().take(8).enumerate() {
            out[i / 4][i % 4] = *v;
        }
    }
    out
}

/// One vertex as the pipelines read it (`VertexIn` in shading.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct Vertex {
    /// Position in local space (`@location(0)`).
    pub position: [f32; 3],
    /// Normal in local space (`@location(1)`).
    pub normal: [f32; 3],
}

impl Vertex {
    /// The vertex buffer layout matching `VertexIn`.
    pub const LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
        array_stride: std::mem::size_of::<Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3],
    };
}

/// The optional second vertex buffer: one colour per vertex (`@location(2)`).
pub const COLOR_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: 12,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![2 => Float32x3],
};

/// The optional third vertex buffer: texture coordinates (u, v, w) per
/// vertex (`@location(3)`), in slot 2 whether or not slot 1 holds colours.
pub const UV_LAYOUT: wgpu::VertexBufferLayout<'static> = wgpu::VertexBufferLayout {
    array_stride: 12,
    step_mode: wgpu::VertexStepMode::Vertex,
    attributes: &wgpu::vertex_attr_array![3 => Float32x3],
};

#[cfg(test)]
mod tests {
    use super::*;

    /// `view_position` in shading.wgsl, in f32 as the GPU computes it.
    fn rebuilt(u: [f32; 4], pixel: [f32; 2], z: f32) -> [f32; 3] {
        [
            -z * ((pixel[0] - u[0]) * u[2]),
            -z * ((pixel[1] - u[1]) * u[3]),
            z,
        ]
    }

    /// A view-space point's pixel and depth give it back: projected in f64
    /// through the seed's camera onto a pixel centre, rebuilt in f32 from
    /// `unproject`, it is within 4 ulps of its size (each coordinate is
    /// two f32 roundings, plus the rounding of the uniforms themselves).
    #[test]
    fn a_pixel_and_its_depth_rebuild_the_view_space_point() {
        let scene = Scene::seed();
        let (w, h) = (640u32, 480u32);
        let clip_from_view = scene.camera.clip_from_view(w as f32 / h as f32).as_dmat4();
        let u = unproject(scene.camera.clip_from_view(w as f32 / h as f32), w, h);
        for (px, py, z) in [
            (0.5, 0.5, -25.0),
            (320.5, 240.5, -12.0),
            (639.5, 100.5, -1e4),
            (17.5, 479.5, -0.3),
        ] {
            // The point seen at this pixel centre at depth z, exactly (f64).
            let ndc =
                glam::DVec2::new(2.0 * px / f64::from(w) - 1.0, 1.0 - 2.0 * py / f64::from(h));
            let p = glam::DVec3::new(
                -z * ndc.x / clip_from_view.x_axis.x,
                -z * ndc.y / clip_from_view.y_axis.y,
                z,
            );
            let got = rebuilt(u, [px as f32, py as f32], z as f32);
            for (g, want) in got.iter().zip(p.to_array()) {
                let ulp = f64::from(f32::EPSILON) * p.length();
                assert!(
                    (f64::from(*g) - want).abs() <= 4.0 * ulp,
                    "pixel ({px}, {py}) at z {z}: {g} against {want}"
                );
            }
        }
    }
}
