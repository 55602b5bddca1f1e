//! phong-lab draws inside a render pass the host began, after the host drew
//! something of its own (a gradient behind the scene), on the host's device.
//!
//! ```text
//! cargo run --example embed_pass -- pass.png
//! ```
//!
//! The pass must fit phong-lab's pipelines: a non-sRGB colour attachment, a
//! `Depth32Float` depth attachment cleared to 1.0, one sample
//! (`phong_lab::render::host`); `prepare_frame` names what does not fit.
//! `tests/it/embed.rs` runs this file and checks both parts of the image.

use phong_lab::render::target::DEPTH_FORMAT;
use phong_lab::{HostPass, Renderer, Scene, wgpu};

/// The image's size.
pub const SIZE: (u32, u32) = (640, 480);
/// The colour format of the host's target.
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The host's own drawing: a full-screen triangle, dark blue at the top to
/// grey at the bottom, behind everything (it neither tests nor writes depth).
const BACKGROUND: &str = r"
struct Out { @builtin(position) pos: vec4<f32>, @location(0) t: f32 }
@vertex fn vs(@builtin(vertex_index) i: u32) -> Out {
    let xy = vec2<f32>(f32(i & 1u) * 4.0 - 1.0, f32(i >> 1u) * 4.0 - 1.0);
    return Out(vec4<f32>(xy, 1.0, 1.0), xy.y * 0.5 + 0.5);
}
@fragment fn fs(in: Out) -> @location(0) vec4<f32> {
    return vec4<f32>(mix(vec3<f32>(0.3), vec3<f32>(0.05, 0.05, 0.2), in.t), 1.0);
}";

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "pass.png".into());
    draw(&Scene::seed())?.save(&out)?;
    eprintln!("wrote {out} ({}x{})", SIZE.0, SIZE.1);
    Ok(())
}

/// The host's frame: its background, then `scene` by phong-lab, in one pass.
pub fn draw(scene: &Scene) -> Result<image::RgbaImage, Box<dyn std::error::Error>> {
    // Vulkan, Metal or DX12 unless WGPU_BACKEND says otherwise: the adapter
    // `phong-lab render` picks first.
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    if wgpu::Backends::from_env().is_none() {
        desc.backends = wgpu::Backends::PRIMARY;
    }
    let instance = wgpu::Instance::new(desc);
    let adapter = pollster::block_on(instance.request_adapter(&Default::default()))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&Default::default()))?;
    let (width, height) = SIZE;
    let target = phong_lab::OffscreenTarget::new(&device, width, height, FORMAT)?;
    let background = background_pipeline(&device);

    // Before the pass: phong-lab checks the pass, builds its pipelines and
    // writes its uniforms.
    let mut renderer = Renderer::new(&device);
    let host = HostPass {
        format: FORMAT,
        depth_format: Some(DEPTH_FORMAT),
        sample_count: 1,
        width,
        height,
    };
    let frame = renderer.prepare_frame(&device, &queue, scene, &host, 0)?;

    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("the host's pass"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &target.color_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: &target.depth_view,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Store,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        // The host's drawing first,
        pass.set_pipeline(&background);
        pass.draw(0..3, 0..1);
        // then phong-lab's, into the same pass.
        renderer.draw_frame(&mut pass, &frame)?;
    }
    queue.submit([encoder.finish()]);
    Ok(target.read_rgba8(&device, &queue)?)
}

fn background_pipeline(device: &wgpu::Device) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("background"),
        source: wgpu::ShaderSource::Wgsl(BACKGROUND.into()),
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("background"),
        layout: None,
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(FORMAT.into())],
        }),
        primitive: Default::default(),
        // The pass has phong-lab's depth attachment, so the pipeline names
        // its format; the background neither tests nor writes it.
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(false),
            depth_compare: Some(wgpu::CompareFunction::Always),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    })
}
