//! Base-colour textures: decoded once on load (PNG or JPEG), kept in sRGB
//! as the file has them, with the mip chain made here in linear light.
//!
//! The GPU samples them through an sRGB format, so filtering happens on
//! linear values and the model receives linear texels (docs/gltf.md,
//! "Textures").

use glam::Vec2;

/// Largest texture side accepted on load (WebGPU's default limit; a device
/// with a lower limit is given the first mip level that fits).
pub const MAX_TEXTURE_SIDE: u32 = 8192;

/// How texture coordinates outside [0, 1] wrap (glTF sampler `wrapS`/`wrapT`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// 10497, the default.
    Repeat,
    /// 33648.
    MirroredRepeat,
    /// 33071.
    ClampToEdge,
}

/// Nearest or linear, for magnification, minification and between mip levels.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Filter {
    /// The nearest texel (level).
    Nearest,
    /// Weighted between texels (levels).
    Linear,
}

/// A glTF sampler, as the GPU will apply it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Sampling {
    /// Along u (`wrapS`).
    pub wrap_u: Wrap,
    /// Along v (`wrapT`).
    pub wrap_v: Wrap,
    /// Magnification filter.
    pub mag: Filter,
    /// Minification filter within a level.
    pub min: Filter,
    /// Between mip levels; `None` samples level 0 only (minFilter NEAREST or LINEAR).
    pub mipmaps: Option<Filter>,
}

impl Default for Sampling {
    /// glTF §5.26: without a sampler, repeat wrapping and "auto" filtering,
    /// here trilinear.
    fn default() -> Self {
        Sampling {
            wrap_u: Wrap::Repeat,
            wrap_v: Wrap::Repeat,
            mag: Filter::Linear,
            min: Filter::Linear,
            mipmaps: Some(Filter::Linear),
        }
    }
}

/// An RGBA8 texture in sRGB with its whole mip chain (alpha is kept but
/// not used: phong-lab draws opaque surfaces).
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    width: u32,
    height: u32,
    /// Level 0 first; level k is max(1, width >> k) × max(1, height >> k).
    levels: Vec<Vec<u8>>,
    /// How it is sampled.
    pub sampling: Sampling,
}

/// Why an image could not become a texture.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TextureError {
    /// Neither PNG nor JPEG.
    #[error("its data is {0}, not PNG or JPEG (the formats phong-lab decodes)")]
    Format(String),
    /// A side over [`MAX_TEXTURE_SIDE`].
    #[error(
        "it is {width}×{height}, larger than the {MAX_TEXTURE_SIDE}×{MAX_TEXTURE_SIDE} accepted"
    )]
    TooLarge {
        /// As its header says.
        width: u32,
        /// As its header says.
        height: u32,
    },
    /// Decoded, it would take the load past its budget.
    #[error(
        "decoded with its mip levels, on the CPU and the GPU, it needs {needed} bytes, more than the {left} left in the load's budget"
    )]
    Budget {
        /// Bytes the decoded image and its mip chain need ([`decode_cost`]).
        needed: u64,
        /// Bytes left.
        left: u64,
    },
    /// The decoder refused it.
    #[error("it could not be decoded ({0})")]
    Decode(String),
}

/// Bytes of an RGBA8 mip chain on a `width` × `height` base.
pub fn chain_bytes(width: u32, height: u32) -> u64 {
    level_sizes(width, height)
        .map(|(w, h)| w as u64 * h as u64 * 4)
        .sum()
}

/// The size of every level, from the base down to 1×1.
fn level_sizes(width: u32, height: u32) -> impl Iterator<Item = (u32, u32)> {
    let levels = 32 - width.max(height).max(1).leading_zeros();
    (0..levels).map(move |k| ((width >> k).max(1), (height >> k).max(1)))
}

/// What a `width` × `height` image costs the load: the decoder's own
/// buffer (at most 8 bytes a pixel, a 16-bit RGBA PNG) and its RGBA8 copy
/// (4) while both are alive, then the mip chain kept on the CPU and its copy
/// on the GPU. What the decoder may hold besides the pixels its header
/// accounts for is [`DECODER_MARGIN`], counted apart.
pub fn decode_cost(width: u32, height: u32) -> u64 {
    width as u64 * height as u64 * 12 + 2 * chain_bytes(width, height)
}

/// What a decoder may allocate besides the pixels its header accounts for:
/// the PNG decoder's line and chunk buffers and every chunk of metadata (an
/// `iCCP` profile inflated, text, EXIF) together. Its row buffers are a few
/// rows of at most 64 KiB at 8192 16-bit RGBA texels, far under this; a
/// profile that inflates past it is skipped by the decoder, unallocated
/// (real ones are a few KiB to a few hundred), and other metadata past it
/// refuses the image.
pub const DECODER_MARGIN: u64 = 4 << 20;

/// Decodes a PNG or JPEG into a texture with its mip chain, refusing it
/// before decoding if it is too large or would cost more than `budget` bytes
/// ([`decode_cost`]). The decoder may allocate the pixels its header gives
/// and at most [`DECODER_MARGIN`] besides.
pub fn decode(bytes: &[u8], sampling: Sampling, budget: u64) -> Result<Texture, TextureError> {
    use image::{ImageFormat, ImageReader};
    let format = ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| TextureError::Decode(e.to_string()))?
        .format();
    let png = match format {
        Some(ImageFormat::Png) => true,
        Some(ImageFormat::Jpeg) => false,
        Some(other) => return Err(TextureError::Format(format!("{other:?}"))),
        None => return Err(TextureError::Format("of no format it recognizes".into())),
    };
    let (width, height) = if png {
        png_size(bytes).ok_or_else(|| TextureError::Decode("it has no PNG header".into()))?
    } else {
        jpeg_size(bytes)?
    };
    if width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE || width == 0 || height == 0 {
        return Err(TextureError::TooLarge { width, height });
    }
    let needed = decode_cost(width, height);
    if needed > budget {
        return Err(TextureError::Budget {
            needed,
            left: budget,
        });
    }
    let image = if png {
        decode_png(bytes)?
    } else {
        decode_jpeg(bytes, width, height)?
    };
    let rgba = image.into_rgba8();
    if rgba.dimensions() != (width, height) {
        return Err(TextureError::Decode(format!(
            "it decoded to {}×{}, not the {width}×{height} of its header",
            rgba.width(),
            rgba.height()
        )));
    }
    Ok(Texture::from_rgba8(
        width,
        height,
        rgba.into_raw(),
        sampling,
    ))
}

/// A PNG's size from its IHDR, the chunk the format puts first, read from
/// the bytes themselves: no decoder runs (one would read every chunk before
/// the image data, metadata included, to give it).
fn png_size(bytes: &[u8]) -> Option<(u32, u32)> {
    let be = |at: usize| Some(u32::from_be_bytes(bytes.get(at..at + 4)?.try_into().ok()?));
    (bytes.get(12..16)? == b"IHDR").then_some(())?;
    Some((be(16)?, be(20)?))
}

/// A JPEG's size from its headers (their segments are at most 64 KiB each
/// and stored, not compressed: they are bounded by the file's own bytes).
fn jpeg_size(bytes: &[u8]) -> Result<(u32, u32), TextureError> {
    image::ImageReader::with_format(std::io::Cursor::new(bytes), image::ImageFormat::Jpeg)
        .into_dimensions()
        .map_err(|e| TextureError::Decode(e.to_string()))
}

/// The decoder's limits: sides up to [`MAX_TEXTURE_SIDE`] and at most
/// `max_alloc` bytes.
fn limits(max_alloc: u64) -> image::Limits {
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(MAX_TEXTURE_SIDE);
    limits.max_image_height = Some(MAX_TEXTURE_SIDE);
    limits.max_alloc = Some(max_alloc);
    limits
}

/// A PNG decoded with its metadata and buffers limited to
/// [`DECODER_MARGIN`]: the decoder is made here, not by `ImageReader`, which
/// would give its PNG decoder the pixels' allowance too, so that an `iCCP`
/// profile could take as much again as the image. The pixel buffer itself
/// is the header's `width · height · channels · bytes`, which the caller
/// checked against the budget.
fn decode_png(bytes: &[u8]) -> Result<image::DynamicImage, TextureError> {
    let decoder = image::codecs::png::PngDecoder::with_limits(
        std::io::Cursor::new(bytes),
        limits(DECODER_MARGIN),
    )
    .map_err(|e| TextureError::Decode(e.to_string()))?;
    image::DynamicImage::from_decoder(decoder).map_err(|e| TextureError::Decode(e.to_string()))
}

/// A JPEG decoded within its pixels (4 bytes a pixel at most: the decoder
/// gives 8-bit grey, RGB or CMYK) plus [`DECODER_MARGIN`].
fn decode_jpeg(bytes: &[u8], width: u32, height: u32) -> Result<image::DynamicImage, TextureError> {
    let pixels = width as u64 * height as u64 * 4;
    let mut r =
        image::ImageReader::with_format(std::io::Cursor::new(bytes), image::ImageFormat::Jpeg);
    r.limits(limits(pixels + DECODER_MARGIN));
    r.decode().map_err(|e| TextureError::Decode(e.to_string()))
}

impl Texture {
    /// A texture from sRGB-encoded RGBA8 texels, row by row from the top
    /// (glTF's UV origin is the image's top-left corner). Its mip chain is
    /// made here. `pixels` must hold width × height × 4 bytes.
    pub fn from_rgba8(width: u32, height: u32, mut pixels: Vec<u8>, sampling: Sampling) -> Self {
        // Short or long input is padded or cut, never read past.
        pixels.resize(width as usize * height as usize * 4, 0);
        let linear: [f32; 256] = std::array::from_fn(|c| to_linear(c as u8));
        let mut levels = vec![pixels];
        let sizes: Vec<_> = level_sizes(width, height).collect();
        for pair in sizes.windows(2) {
            let above = levels.last().map_or(&[][..], |l| l);
            let below = downsample(above, pair[0], pair[1], &linear);
            levels.push(below);
        }
        Texture {
            width,
            height,
            levels,
            sampling,
        }
    }

    /// Level 0's size.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    /// Every level, from level 0, with its size.
    pub fn levels(&self) -> impl Iterator<Item = ((u32, u32), &[u8])> {
        level_sizes(self.width, self.height).zip(self.levels.iter().map(|l| &l[..]))
    }

    /// Level 0's texel at (x, y), in linear light (alpha dropped).
    pub fn texel(&self, x: u32, y: u32) -> glam::Vec3 {
        let i = 4 * (y as usize * self.width as usize + x as usize);
        let p = &self.levels[0][i..i + 3];
        glam::Vec3::new(to_linear(p[0]), to_linear(p[1]), to_linear(p[2]))
    }
}

/// One level down: each texel the mean of (up to) 2×2 texels above it,
/// averaged in linear light (`linear`: the decoding of each byte) and
/// stored in sRGB again.
fn downsample(
    src: &[u8],
    (w, h): (u32, u32),
    (w2, h2): (u32, u32),
    linear: &[f32; 256],
) -> Vec<u8> {
    let mut out = Vec::with_capacity(w2 as usize * h2 as usize * 4);
    for y in 0..h2 {
        for x in 0..w2 {
            let xs = [(2 * x).min(w - 1), (2 * x + 1).min(w - 1)];
            let ys = [(2 * y).min(h - 1), (2 * y + 1).min(h - 1)];
            let mut sum = [0.0f32; 4];
            for &sy in &ys {
                for &sx in &xs {
                    let i = 4 * (sy as usize * w as usize + sx as usize);
                    let texel = &src[i..i + 4];
                    for (s, &c) in sum.iter_mut().zip(&texel[..3]) {
                        *s += linear[c as usize];
                    }
                    sum[3] += texel[3] as f32 / 255.0;
                }
            }
            out.extend(sum[..3].iter().map(|s| to_srgb8(s / 4.0)));
            out.push((sum[3] / 4.0 * 255.0).round() as u8);
        }
    }
    out
}

/// The sRGB transfer function's inverse (IEC 61966-2-1), for one 8-bit value.
pub fn to_linear(c: u8) -> f32 {
    let c = c as f32 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear light in [0, 1] to an 8-bit sRGB value, rounded.
pub fn to_srgb8(l: f32) -> u8 {
    let l = l.clamp(0.0, 1.0);
    let c = if l <= 0.003_130_8 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    };
    (c * 255.0).round() as u8
}

/// `KHR_texture_transform` on one coordinate: scale, then rotate by
/// `rotation` radians, then offset. The rotation is the one the extension's
/// examples and the Khronos sample viewer apply (u' = cos·u + sin·v,
/// v' = −sin·u + cos·v); read column-major, the GLSL in its text would turn
/// the other way and contradict its own example (tested).
pub fn transform_uv(uv: Vec2, offset: Vec2, rotation: f32, scale: Vec2) -> Vec2 {
    let s = uv * scale;
    let (sin, cos) = rotation.sin_cos();
    Vec2::new(cos * s.x + sin * s.y, -sin * s.x + cos * s.y) + offset
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mip_chain_goes_down_to_one_texel_and_averages_in_linear_light() {
        // Black and white columns: the mean in linear light is 0.5, which
        // sRGB stores as 188, not the 128 a mean of the stored bytes gives.
        let mut px = Vec::new();
        for _ in 0..4 {
            for x in 0..4 {
                let v = if x % 2 == 0 { 0 } else { 255 };
                px.extend([v, v, v, 255]);
            }
        }
        let t = Texture::from_rgba8(4, 4, px, Sampling::default());
        let sizes: Vec<_> = t.levels().map(|(s, l)| (s, l.len())).collect();
        assert_eq!(sizes, vec![((4, 4), 64), ((2, 2), 16), ((1, 1), 4)]);
        let last = t
            .levels()
            .last()
            .map(|(_, l)| l.to_vec())
            .unwrap_or_default();
        assert_eq!(&last[..3], &[188, 188, 188]);
        assert_eq!(chain_bytes(4, 4), 84);
        // A non-square, odd base: 5×3 → 2×1 → 1×1.
        assert_eq!(
            level_sizes(5, 3).collect::<Vec<_>>(),
            vec![(5, 3), (2, 1), (1, 1)]
        );
    }

    #[test]
    fn srgb_round_trips_every_byte() {
        for c in 0..=255u8 {
            assert_eq!(to_srgb8(to_linear(c)), c, "{c}");
        }
    }

    #[test]
    fn the_texture_transform_follows_the_extensions_example() {
        // KHR_texture_transform's example: offset (0, 1), rotation π/2,
        // scale 0.5 "utilizes only the lower left quadrant of the source
        // image, rotated clockwise 90°": the unit square lands on
        // u ∈ [0, 0.5], v ∈ [0.5, 1] (v grows downwards).
        let f = |u, v| {
            transform_uv(
                Vec2::new(u, v),
                Vec2::new(0.0, 1.0),
                std::f32::consts::FRAC_PI_2,
                Vec2::splat(0.5),
            )
        };
        for (uv, want) in [
            ((0.0, 0.0), (0.0, 1.0)),
            ((1.0, 0.0), (0.0, 0.5)),
            ((0.0, 1.0), (0.5, 1.0)),
            ((1.0, 1.0), (0.5, 0.5)),
        ] {
            let got = f(uv.0, uv.1);
            assert!(
                (got - Vec2::new(want.0, want.1)).length() < 1e-6,
                "{uv:?} → {got}"
            );
        }
        // The second example, offset (0, 1) and scale (1, −1), flips v.
        let flip = transform_uv(Vec2::new(0.25, 0.25), Vec2::Y, 0.0, Vec2::new(1.0, -1.0));
        assert!((flip - Vec2::new(0.25, 0.75)).length() < 1e-6);
    }
}
