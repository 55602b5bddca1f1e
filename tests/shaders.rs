//! naga on every shader program: parse, validate, translate; and the uniform layout.

use std::mem::{offset_of, size_of};

use phong_lab::render::shader::{self, Program};
use phong_lab::render::uniforms::{FrameUniforms, Vertex};

#[test]
fn every_entry_point_validates_and_translates_to_spirv_and_glsl_es_300() {
    let v = shader::validate(&shader::source()).unwrap_or_else(|e| panic!("{e}"));
    let spirv = v.to_spirv().unwrap();
    // SPIR-V's magic number opens every module.
    assert_eq!(spirv[0], 0x0723_0203);
    for program in Program::ALL {
        let (vs, fs) = program.entry_points();
        for (entry, stage) in [
            (vs, naga::ShaderStage::Vertex),
            (fs, naga::ShaderStage::Fragment),
        ] {
            let glsl = v
                .to_glsl_es300(entry, stage)
                .unwrap_or_else(|e| panic!("{program:?}: {e}"));
            assert!(
                glsl.starts_with("#version 300 es"),
                "{entry}: {}",
                &glsl[..40]
            );
        }
    }
}

#[test]
fn frame_uniforms_match_the_wgsl_struct_layout() {
    let v = shader::validate(&shader::source()).unwrap();
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(v.module.to_ctx()).unwrap();
    let (handle, ty) = v
        .module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some("Frame"))
        .expect("struct Frame in lighting.wgsl");
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("Frame is not a struct")
    };
    assert_eq!(*span as usize, size_of::<FrameUniforms>(), "size of Frame");
    assert_eq!(layouter[handle].size as usize, size_of::<FrameUniforms>());
    let rust_offset = |name: &str| match name {
        "clip_from_local" => offset_of!(FrameUniforms, clip_from_local),
        "view_from_local" => offset_of!(FrameUniforms, view_from_local),
        "normal_from_local" => offset_of!(FrameUniforms, normal_from_local),
        "light_pos_view" => offset_of!(FrameUniforms, light_pos_view),
        "light_color" => offset_of!(FrameUniforms, light_color),
        "ambient" => offset_of!(FrameUniforms, ambient),
        "ka" => offset_of!(FrameUniforms, ka),
        "kd" => offset_of!(FrameUniforms, kd),
        "ks" => offset_of!(FrameUniforms, ks),
        "params" => offset_of!(FrameUniforms, params),
        other => panic!("WGSL field {other} has no Rust counterpart"),
    };
    for m in members {
        let name = m.name.as_deref().unwrap();
        assert_eq!(
            m.offset as usize,
            rust_offset(name),
            "offset of Frame.{name}"
        );
    }
    // Every Rust field has a WGSL one: 10 fields each.
    assert_eq!(members.len(), 10);
}

#[test]
fn vertex_layout_matches_vertex_in() {
    assert_eq!(size_of::<Vertex>(), 24);
    assert_eq!(Vertex::LAYOUT.array_stride, 24);
    assert_eq!(
        Vertex::LAYOUT.attributes[1].offset as usize,
        offset_of!(Vertex, normal)
    );
}
