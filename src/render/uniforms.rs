//! GPU-side structs: explicitly padded `#[repr(C)]` Pod types.
//!
//! Keep in sync with `struct Frame` in `shaders/lighting.wgsl`; the layout is
//! checked against naga's reflection of the WGSL in `tests/shaders.rs`.

use bytemuck::{Pod, Zeroable};

use crate::scene::Scene;

/// The per-frame uniform block (`Frame` in lighting.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable, PartialEq)]
pub struct FrameUniforms {
    /// Local to clip space, column-major.
    pub clip_from_local: [[f32; 4]; 4],
    /// Local to view space, column-major.
    pub view_from_local: [[f32; 4]; 4],
    /// Inverse transpose of view_from_local's 3×3; WGSL pads each column to 16 bytes.
    pub normal_from_local: [[f32; 4]; 3],
    /// xyz: the light in view space; w: padding.
    pub light_pos_view: [f32; 4],
    /// rgb: I_p; w: padding.
    pub light_color: [f32; 4],
    /// rgb: I_a; w: padding.
    pub ambient: [f32; 4],
    /// rgb: k_a; w: padding.
    pub ka: [f32; 4],
    /// rgb: k_d; w: padding.
    pub kd: [f32; 4],
    /// rgb: k_s; w: padding.
    pub ks: [f32; 4],
    /// x: shininess n; yzw: padding.
    pub params: [f32; 4],
}

impl FrameUniforms {
    /// The uniforms for `scene` drawn into a target of `aspect` (width / height).
    pub fn new(scene: &Scene, aspect: f32) -> Self {
        let t = scene.transforms(aspect);
        let m = &scene.material;
        let n = t.normal_from_local;
        FrameUniforms {
            clip_from_local: t.clip_from_local.to_cols_array_2d(),
            view_from_local: t.view_from_local.to_cols_array_2d(),
            normal_from_local: [
                n.x_axis.extend(0.0).to_array(),
                n.y_axis.extend(0.0).to_array(),
                n.z_axis.extend(0.0).to_array(),
            ],
            light_pos_view: t.light_pos_view.extend(1.0).to_array(),
            light_color: scene.light.color.extend(0.0).to_array(),
            ambient: scene.ambient.extend(0.0).to_array(),
            ka: m.ka.extend(0.0).to_array(),
            kd: m.kd.extend(0.0).to_array(),
            ks: m.ks.extend(0.0).to_array(),
            params: [m.shininess, 0.0, 0.0, 0.0],
        }
    }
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
