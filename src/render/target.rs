//! Offscreen colour + depth targets and their readback.

use super::RenderError;

/// Depth format of every pass.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The format the display image is rendered in. Not sRGB: the model's
/// intensities are the display values, as on the original WebGL canvas.
pub const DISPLAY_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// A colour texture with its depth buffer, of one size.
pub struct OffscreenTarget {
    /// The colour texture (copy source, sampleable).
    pub color: wgpu::Texture,
    /// Its view.
    pub color_view: wgpu::TextureView,
    /// The depth buffer's view.
    pub depth_view: wgpu::TextureView,
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// The colour format.
    pub format: wgpu::TextureFormat,
}

/// Checks a target size against the device, naming the limit.
pub fn check_size(device: &wgpu::Device, width: u32, height: u32) -> Result<(), RenderError> {
    let max = device.limits().max_texture_dimension_2d;
    if width == 0 || height == 0 || width > max || height > max {
        return Err(RenderError::BadSize { width, height, max });
    }
    Ok(())
}

impl OffscreenTarget {
    /// Creates a target; fails with a clear error for sizes the device can't hold.
    pub fn new(
        device: &wgpu::Device,
        width: u32,
        height: u32,
        format: wgpu::TextureFormat,
    ) -> Result<Self, RenderError> {
        check_size(device, width, height)?;
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("OffscreenTarget::color"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let depth = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("OffscreenTarget::depth"),
            size,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        Ok(OffscreenTarget {
            color_view: color.create_view(&Default::default()),
            depth_view: depth.create_view(&Default::default()),
            color,
            width,
            height,
            format,
        })
    }

    /// Copies the colour texture into a new `MAP_READ` buffer, rows padded
    /// to wgpu's alignment: (buffer, submission, packed row bytes, padded row bytes).
    fn copy_out(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<(wgpu::Buffer, wgpu::SubmissionIndex, u32, u32), RenderError> {
        let bpp = self
            .format
            .block_copy_size(None)
            .ok_or_else(|| RenderError::Readback(format!("{:?} cannot be copied", self.format)))?;
        let row = self.width * bpp;
        // Buffer copies need rows aligned to 256 bytes.
        let padded =
            row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("OffscreenTarget::readback"),
            size: padded as u64 * self.height as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&Default::default());
        encoder.copy_texture_to_buffer(
            self.color.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(self.height),
                },
            },
            self.color.size(),
        );
        let index = queue.submit([encoder.finish()]);
        Ok((buffer, index, row, padded))
    }

    /// Copies the colour texture back to the CPU, rows tightly packed.
    pub fn read_bytes(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Vec<u8>, RenderError> {
        let (buffer, index, row, padded) = self.copy_out(device, queue)?;
        let data = super::readback::read_blocking(device, &buffer, Some(index))?;
        Ok(unpad(&data, row, padded, self.height))
    }

    /// Starts reading the colour texture back without waiting: the viewer
    /// collects it on a later frame ([`PendingRead::collect`]).
    pub fn start_read(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<PendingRead, RenderError> {
        let (buffer, _, row, padded) = self.copy_out(device, queue)?;
        let read = super::readback::AsyncRead::new(buffer);
        read.start();
        Ok(PendingRead {
            read,
            row,
            padded,
            width: self.width,
            height: self.height,
        })
    }

    /// Reads an `Rgba8Unorm` target as an image.
    pub fn read_rgba8(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<image::RgbaImage, RenderError> {
        if self.format != wgpu::TextureFormat::Rgba8Unorm {
            return Err(RenderError::Readback(format!(
                "expected Rgba8Unorm, the target is {:?}",
                self.format
            )));
        }
        let bytes = self.read_bytes(device, queue)?;
        image::RgbaImage::from_raw(self.width, self.height, bytes)
            .ok_or_else(|| RenderError::Readback("readback has the wrong length".into()))
    }

    /// Reads an `Rgba32Float` target as one `[r, g, b, a]` per pixel.
    pub fn read_rgba32f(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
    ) -> Result<Vec<[f32; 4]>, RenderError> {
        if self.format != wgpu::TextureFormat::Rgba32Float {
            return Err(RenderError::Readback(format!(
                "expected Rgba32Float, the target is {:?}",
                self.format
            )));
        }
        let bytes = self.read_bytes(device, queue)?;
        Ok(bytemuck::pod_collect_to_vec::<u8, [f32; 4]>(&bytes))
    }
}

/// Rows of `padded` bytes cut to their first `row` bytes.
fn unpad(data: &[u8], row: u32, padded: u32, height: u32) -> Vec<u8> {
    let mut out = Vec::with_capacity((row * height) as usize);
    for r in 0..height as usize {
        let start = r * padded as usize;
        out.extend_from_slice(&data[start..start + row as usize]);
    }
    out
}

/// A target's pixels on their way back ([`OffscreenTarget::start_read`]).
pub struct PendingRead {
    read: super::readback::AsyncRead,
    row: u32,
    padded: u32,
    /// The target's width.
    pub width: u32,
    /// The target's height.
    pub height: u32,
}

impl PendingRead {
    /// The pixels, rows tightly packed, once the copy has arrived; `None`
    /// until then. Never blocks.
    pub fn collect(&self, device: &wgpu::Device) -> Option<Result<Vec<u8>, RenderError>> {
        self.read
            .collect(device)
            .map(|r| r.map(|data| unpad(&data, self.row, self.padded, self.height)))
    }
}
