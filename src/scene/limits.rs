//! The limits every scene value is checked against, defined once.
//!
//! The command line's parsers, the panel's widgets and [`Scene::validate`]
//! all use these bounds, so that whatever the command line accepts the panel
//! can show and keep, and the other way round.
//!
//! [`Scene::validate`]: super::Scene::validate

use glam::Vec3;

/// Largest coefficient or intensity accepted. Larger values only saturate the
/// image further; they are refused so that a typo (1e9 for 1.9) is noticed.
pub const MAX_COEFFICIENT: f32 = 1000.0;
/// Largest shininess exponent.
pub const MAX_SHININESS: f32 = 10_000.0;
/// Largest light coordinate magnitude: far beyond where d² overflows f32
/// (1.8e19), which the shader guards against, but finite.
pub const MAX_COORDINATE: f32 = 1e30;
/// Largest image side `render` accepts (the device's limit may be lower).
pub const MAX_SIDE: u32 = 16_384;
/// Bytes a rendered pixel holds on its way to a PNG, at the peak: the colour
/// target and the depth buffer (4 each, host memory on a software
/// rasterizer), and the readback's mapped buffer, its copy and the unpadded
/// image (4 each, held at once in `OffscreenTarget::read_bytes`); the RGB
/// copy for the PNG (3) comes after the mapped buffer is gone.
pub const IMAGE_BYTES_PER_PIXEL: u64 = 20;
/// The most bytes a rendered image may hold ([`IMAGE_BYTES_PER_PIXEL`]
/// each): 2 GiB, so 10,000×10,000 (2.0 GB) is accepted and 16,384×16,384
/// (5.4 GB) refused before anything is allocated.
pub const MAX_IMAGE_BYTES: u64 = 2 << 30;
/// Largest segment count a procedural model accepts (2048² quads is ~8M triangles).
pub const MAX_SEGMENTS: u32 = 2048;
/// Smallest segment count that still closes a surface.
pub const MIN_SEGMENTS: u32 = 3;
/// Most lights a scene holds (the shader's light array has this many slots).
pub const MAX_LIGHTS: usize = 16;

/// A value outside its limit.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LimitError {
    /// NaN or infinite.
    #[error("{value} is not finite")]
    NotFinite {
        /// The value, as written.
        value: String,
    },
    /// Below zero where only non-negative values make sense.
    #[error("{value} is negative; components must not be negative")]
    Negative {
        /// The value, as written.
        value: String,
    },
    /// Above the largest accepted value.
    #[error("{value} is more than {max}, the largest accepted")]
    TooLarge {
        /// The value, as written.
        value: String,
        /// The limit.
        max: String,
    },
    /// Outside a closed range.
    #[error("{value} is outside {min}..={max}")]
    OutOfRange {
        /// The value, as written.
        value: String,
        /// Smallest accepted.
        min: String,
        /// Largest accepted.
        max: String,
    },
    /// A direction whose length is zero (or not representable).
    #[error("the direction {value} has no length; give the direction towards the light")]
    NoDirection {
        /// The vector, as written.
        value: String,
    },
    /// An image whose pixels would hold more than [`MAX_IMAGE_BYTES`].
    #[error(
        "{width}x{height} would hold {bytes} bytes on its way to the file \
         ({IMAGE_BYTES_PER_PIXEL} a pixel), more than the {MAX_IMAGE_BYTES} accepted"
    )]
    ImageTooLarge {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
        /// Bytes it would hold.
        bytes: u64,
    },
    /// More lights than the shader holds.
    #[error("{count} lights in all, at most {MAX_LIGHTS} are supported")]
    TooManyLights {
        /// How many were asked for.
        count: usize,
    },
}

fn finite(x: f32) -> Result<f32, LimitError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(LimitError::NotFinite {
            value: x.to_string(),
        })
    }
}

/// A coefficient or intensity (k_a, k_d, k_s, I_a, I_p, attenuation):
/// each component finite and in `[0, MAX_COEFFICIENT]`.
pub fn coefficient(v: Vec3) -> Result<Vec3, LimitError> {
    for x in v.to_array() {
        scalar_coefficient(x)?;
    }
    Ok(v)
}

/// One component of a coefficient: finite and in `[0, MAX_COEFFICIENT]`.
pub fn scalar_coefficient(x: f32) -> Result<f32, LimitError> {
    let x = finite(x)?;
    if x < 0.0 {
        return Err(LimitError::Negative {
            value: x.to_string(),
        });
    }
    if x > MAX_COEFFICIENT {
        return Err(LimitError::TooLarge {
            value: x.to_string(),
            max: MAX_COEFFICIENT.to_string(),
        });
    }
    Ok(x)
}

/// The shininess n: finite and in `[0, MAX_SHININESS]`.
pub fn shininess(n: f32) -> Result<f32, LimitError> {
    let n = finite(n)?;
    if !(0.0..=MAX_SHININESS).contains(&n) {
        return Err(LimitError::OutOfRange {
            value: n.to_string(),
            min: "0".into(),
            max: MAX_SHININESS.to_string(),
        });
    }
    Ok(n)
}

/// A light position: each coordinate finite and at most `MAX_COORDINATE` in magnitude.
pub fn position(v: Vec3) -> Result<Vec3, LimitError> {
    for x in v.to_array() {
        if finite(x)?.abs() > MAX_COORDINATE {
            return Err(LimitError::TooLarge {
                value: x.to_string(),
                max: format!("{MAX_COORDINATE:e} in magnitude"),
            });
        }
    }
    Ok(v)
}

/// `v` as the command line and links write it: x,y,z.
pub fn xyz(v: Vec3) -> String {
    format!("{},{},{}", v.x, v.y, v.z)
}

/// A light direction: a position with a usable length. Large finite vectors
/// are fine: the length is taken after scaling by the largest component, so
/// that its square cannot overflow f32.
pub fn direction(v: Vec3) -> Result<Vec3, LimitError> {
    let v = position(v)?;
    let largest = v.abs().max_element();
    let usable = largest > 0.0 && (v / largest).length_squared() > 0.0;
    if usable {
        Ok(v)
    } else {
        Err(LimitError::NoDirection { value: xyz(v) })
    }
}

/// The most far/near ratio accepted: 10⁶. The depth buffer holds
/// 1 − near/z in f32 (about 6·10⁻⁸ apart near 1), so at the far plane two
/// surfaces 6% of the distance apart still sort; a denormal near plane
/// (`clip=1e-45,1000`) puts every depth at 1 and lost half the torus.
pub const MAX_DEPTH_RATIO: f32 = 1e6;

/// Widest and narrowest vertical field of view accepted, in degrees.
pub const FOV_RANGE: (f32, f32) = (1.0, 179.0);

/// A camera that can look: eye and target positions (finite, within
/// `MAX_COORDINATE`), apart; a field of view in [`FOV_RANGE`]; 0 < near < far.
pub fn camera(c: &super::Camera) -> Result<(), LimitError> {
    position(c.eye)?;
    position(c.target)?;
    if direction(c.eye - c.target).is_err() {
        return Err(LimitError::OutOfRange {
            value: format!("eye {} at target {}", xyz(c.eye), xyz(c.target)),
            min: "an eye apart".into(),
            max: "from its target".into(),
        });
    }
    let (lo, hi) = FOV_RANGE;
    if !(lo..=hi).contains(&finite(c.fov_y_deg)?) {
        return Err(LimitError::OutOfRange {
            value: format!("fov {}", c.fov_y_deg),
            min: lo.to_string(),
            max: hi.to_string(),
        });
    }
    if !(finite(c.near)? > 0.0 && finite(c.far)? > c.near) {
        return Err(LimitError::OutOfRange {
            value: format!("near {} and far {}", c.near, c.far),
            min: "0 < near".into(),
            max: "near < far".into(),
        });
    }
    if c.far / c.near > MAX_DEPTH_RATIO {
        return Err(LimitError::OutOfRange {
            value: format!("near {} and far {}", c.near, c.far),
            min: "far/near ≤ 1e6 (depth precision)".into(),
            max: format!("near ≥ far/1e6 = {}", c.far / MAX_DEPTH_RATIO),
        });
    }
    Ok(())
}

/// A procedural model's segment count: in `MIN_SEGMENTS..=MAX_SEGMENTS`.
pub fn segments(s: u32) -> Result<u32, LimitError> {
    if (MIN_SEGMENTS..=MAX_SEGMENTS).contains(&s) {
        Ok(s)
    } else {
        Err(LimitError::OutOfRange {
            value: s.to_string(),
            min: MIN_SEGMENTS.to_string(),
            max: MAX_SEGMENTS.to_string(),
        })
    }
}

/// An image side: in `1..=MAX_SIDE`.
pub fn side(s: u32) -> Result<u32, LimitError> {
    if (1..=MAX_SIDE).contains(&s) {
        Ok(s)
    } else {
        Err(LimitError::OutOfRange {
            value: s.to_string(),
            min: "1".into(),
            max: MAX_SIDE.to_string(),
        })
    }
}

/// An image size: each side in `1..=MAX_SIDE`, and its pixels within
/// [`MAX_IMAGE_BYTES`].
pub fn image(width: u32, height: u32) -> Result<(u32, u32), LimitError> {
    side(width)?;
    side(height)?;
    let bytes = u64::from(width) * u64::from(height) * IMAGE_BYTES_PER_PIXEL;
    if bytes > MAX_IMAGE_BYTES {
        return Err(LimitError::ImageTooLarge {
            width,
            height,
            bytes,
        });
    }
    Ok((width, height))
}

/// A light count: at most `MAX_LIGHTS`.
pub fn light_count(count: usize) -> Result<usize, LimitError> {
    if count <= MAX_LIGHTS {
        Ok(count)
    } else {
        Err(LimitError::TooManyLights { count })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_limit_accepts_its_bounds_and_refuses_past_them() {
        assert!(coefficient(Vec3::splat(MAX_COEFFICIENT)).is_ok());
        assert!(coefficient(Vec3::new(0.0, MAX_COEFFICIENT * 1.01, 0.0)).is_err());
        assert!(coefficient(Vec3::new(-0.1, 0.0, 0.0)).is_err());
        assert!(coefficient(Vec3::new(f32::NAN, 0.0, 0.0)).is_err());
        assert!(shininess(MAX_SHININESS).is_ok() && shininess(MAX_SHININESS + 1.0).is_err());
        assert!(segments(MIN_SEGMENTS).is_ok() && segments(MIN_SEGMENTS - 1).is_err());
        assert!(segments(MAX_SEGMENTS).is_ok() && segments(MAX_SEGMENTS + 1).is_err());
        assert!(light_count(MAX_LIGHTS).is_ok() && light_count(MAX_LIGHTS + 1).is_err());
        assert!(side(MAX_SIDE).is_ok() && side(0).is_err());
        assert!(image(10_000, 10_000).is_ok());
        // 16,384² × 20 bytes = 5.4 GB; `render` peaked at 5,255 MB before the limit.
        assert!(matches!(
            image(MAX_SIDE, MAX_SIDE),
            Err(LimitError::ImageTooLarge { .. })
        ));
        assert!(image(MAX_SIDE, 1).is_ok() && image(0, 1).is_err());
    }

    #[test]
    fn large_finite_directions_have_a_length() {
        // Their squared length overflows f32; the direction is still fine.
        assert!(direction(Vec3::new(3e20, -1e20, 2e20)).is_ok());
        assert!(direction(Vec3::new(1e-30, 0.0, 0.0)).is_ok());
        assert!(direction(Vec3::ZERO).is_err());
    }
}
