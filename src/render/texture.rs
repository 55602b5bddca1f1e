//! The base-colour texture on the GPU: its mip chain in an sRGB format (so
//! the sampler filters linear values) and its sampler, bound as group 1.

use crate::scene::texture::{Filter, Sampling, Texture, Wrap};

/// The layout of group 1: the texture at binding 0, its sampler at 1.
pub fn bind_group_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("texture::bind_group_layout"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
        ],
    })
}

/// Uploads `t` and makes its bind group. Levels larger than the device's
/// largest texture side are left off: the first level that fits is the base.
pub fn bind_group(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    layout: &wgpu::BindGroupLayout,
    t: &Texture,
) -> wgpu::BindGroup {
    let max = device.limits().max_texture_dimension_2d;
    let levels: Vec<_> = t
        .levels()
        .filter(|((w, h), _)| *w <= max && *h <= max)
        .collect();
    let ((width, height), _) = levels.first().copied().unwrap_or(((1, 1), &[]));
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("texture::base_color"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: levels.len().max(1) as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba8UnormSrgb,
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    for (level, ((w, h), bytes)) in levels.iter().enumerate() {
        queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &texture,
                mip_level: level as u32,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(4 * w),
                rows_per_image: Some(*h),
            },
            wgpu::Extent3d {
                width: *w,
                height: *h,
                depth_or_array_layers: 1,
            },
        );
    }
    let view = texture.create_view(&Default::default());
    let sampler = device.create_sampler(&sampler_descriptor(t.sampling));
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("texture::bind_group"),
        layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(&view),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::Sampler(&sampler),
            },
        ],
    })
}

/// The glTF sampler in wgpu's terms. Without mipmapping, the level of detail
/// is clamped to the base level.
fn sampler_descriptor(s: Sampling) -> wgpu::SamplerDescriptor<'static> {
    let address = |w| match w {
        Wrap::Repeat => wgpu::AddressMode::Repeat,
        Wrap::MirroredRepeat => wgpu::AddressMode::MirrorRepeat,
        Wrap::ClampToEdge => wgpu::AddressMode::ClampToEdge,
    };
    let filter = |f| match f {
        Filter::Nearest => wgpu::FilterMode::Nearest,
        Filter::Linear => wgpu::FilterMode::Linear,
    };
    let (mipmap_filter, lod_max_clamp) = match s.mipmaps {
        Some(Filter::Nearest) => (wgpu::MipmapFilterMode::Nearest, 32.0),
        Some(Filter::Linear) => (wgpu::MipmapFilterMode::Linear, 32.0),
        None => (wgpu::MipmapFilterMode::Nearest, 0.0),
    };
    wgpu::SamplerDescriptor {
        label: Some("texture::sampler"),
        address_mode_u: address(s.wrap_u),
        address_mode_v: address(s.wrap_v),
        mag_filter: filter(s.mag),
        min_filter: filter(s.min),
        mipmap_filter,
        lod_max_clamp,
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_mipmapping_no_mip_level_is_ever_sampled() {
        for min in [Filter::Nearest, Filter::Linear] {
            let d = sampler_descriptor(Sampling {
                min,
                mipmaps: None,
                ..Sampling::default()
            });
            // The level of detail clamped to the base level: whatever the
            // mip filter, levels 1… are out of reach.
            assert_eq!((d.lod_min_clamp, d.lod_max_clamp), (0.0, 0.0));
        }
    }

    #[test]
    fn each_mip_filter_reaches_the_mip_levels_with_its_own_mode() {
        for (mip, mode) in [
            (Filter::Nearest, wgpu::MipmapFilterMode::Nearest),
            (Filter::Linear, wgpu::MipmapFilterMode::Linear),
        ] {
            let d = sampler_descriptor(Sampling {
                min: Filter::Linear,
                mipmaps: Some(mip),
                ..Sampling::default()
            });
            assert_eq!(d.mipmap_filter, mode);
            // 32 covers every level a 2³²-texel side could have.
            assert!(d.lod_max_clamp >= 32.0, "{:?}", d.lod_max_clamp);
            assert_eq!(d.min_filter, wgpu::FilterMode::Linear);
        }
    }
}
