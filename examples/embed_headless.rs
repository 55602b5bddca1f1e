//! Your own wgpu device renders the seed through phong-lab's renderer into
//! your own texture, and writes it as a PNG.
//!
//! ```text
//! cargo run --example embed_headless -- seed.png
//! ```
//!
//! The PNG is byte for byte what `phong-lab render --out seed.png` writes
//! (640×480, the seed scene); `tests/it/embed.rs` runs this file and checks.

use phong_lab::render::renderer::RenderTarget;
use phong_lab::render::target::DEPTH_FORMAT;
use phong_lab::{Renderer, Scene, wgpu};

/// The image's size: `phong-lab render`'s default.
pub const SIZE: (u32, u32) = (640, 480);

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "seed.png".into());
    let image = render_seed()?;
    image.save(&out)?;
    eprintln!("wrote {out} ({}x{})", SIZE.0, SIZE.1);
    Ok(())
}

/// The seed, drawn on a device of your own, read back as RGB.
pub fn render_seed() -> Result<image::RgbImage, Box<dyn std::error::Error>> {
    // Your device: phong-lab asks for no feature and no limit beyond the defaults.
    // Vulkan, Metal or DX12 unless WGPU_BACKEND says otherwise: the adapter
    // `phong-lab render` picks first.
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    if wgpu::Backends::from_env().is_none() {
        desc.backends = wgpu::Backends::PRIMARY;
    }
    let instance = wgpu::Instance::new(desc);
    let adapter = pollster::block_on(instance.request_adapter(&Default::default()))?;
    let (device, queue) = pollster::block_on(adapter.request_device(&Default::default()))?;

    // Your textures: a non-sRGB colour target and a Depth32Float depth buffer.
    let (width, height) = SIZE;
    let texture = |format, usage| {
        device.create_texture(&wgpu::TextureDescriptor {
            label: None,
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage,
            view_formats: &[],
        })
    };
    let color = texture(
        wgpu::TextureFormat::Rgba8Unorm,
        wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
    );
    let depth = texture(DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT);
    let (color_view, depth_view) = (
        color.create_view(&Default::default()),
        depth.create_view(&Default::default()),
    );

    // phong-lab's part: one renderer, one scene, one call.
    let mut renderer = Renderer::new(&device);
    let target = RenderTarget {
        color: &color_view,
        format: wgpu::TextureFormat::Rgba8Unorm,
        depth: &depth_view,
        width,
        height,
    };
    renderer.render(&device, &queue, &Scene::seed(), &target)?;

    // Back to the CPU: rows padded to 256 bytes, as copies need.
    let row = (4 * width).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT)
        * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: None,
        size: u64::from(row * height),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        color.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(row),
                rows_per_image: None,
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    queue.submit([encoder.finish()]);
    buffer.slice(..).map_async(wgpu::MapMode::Read, |_| {});
    device.poll(wgpu::PollType::wait_indefinitely())?;
    let bytes = buffer.slice(..).get_mapped_range()?;
    let mut rgb = image::RgbImage::new(width, height);
    for (y, line) in bytes.chunks(row as usize).enumerate() {
        for x in 0..width as usize {
            let p = &line[4 * x..4 * x + 3];
            rgb.put_pixel(x as u32, y as u32, image::Rgb([p[0], p[1], p[2]]));
        }
    }
    Ok(rgb)
}
