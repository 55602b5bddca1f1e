//! The flags' value parsers: each checks its value against the scene's own
//! limits while parsing, so a bad value is a one-line error naming the flag.

use glam::Vec3;

use super::ValueError;
use crate::scene::limits;

fn parse_vec3(s: &str) -> Result<Vec3, ValueError> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(ValueError::Malformed(format!(
            "expected three comma-separated numbers, got {} value(s)",
            parts.len()
        )));
    }
    let mut v = [0.0f32; 3];
    for (slot, p) in v.iter_mut().zip(&parts) {
        let x: f32 = p
            .parse()
            .map_err(|_| ValueError::Malformed(format!("'{p}' is not a number")))?;
        if !x.is_finite() {
            return Err(ValueError::Malformed(format!("'{p}' is not finite")));
        }
        *slot = x;
    }
    Ok(Vec3::from_array(v))
}

/// r,g,b with each component finite and in `[0, limits::MAX_COEFFICIENT]`.
pub fn parse_coefficient(s: &str) -> Result<Vec3, ValueError> {
    limits::coefficient(parse_vec3(s)?).map_err(ValueError::from)
}

/// x,y,z with each component finite and at most `limits::MAX_COORDINATE` in magnitude.
pub fn parse_position(s: &str) -> Result<Vec3, ValueError> {
    limits::position(parse_vec3(s)?).map_err(ValueError::from)
}

/// A whole number of segments in `limits::MIN_SEGMENTS..=limits::MAX_SEGMENTS`.
pub fn parse_segments(s: &str) -> Result<u32, ValueError> {
    let n: u32 = s
        .trim()
        .parse()
        .map_err(|_| ValueError::Malformed(format!("'{s}' is not a whole number of segments")))?;
    limits::segments(n).map_err(ValueError::from)
}

/// `x,y,z[@r,g,b]`: a light's position or direction and its colour (default 0.7 grey).
pub fn parse_light(s: &str) -> Result<(Vec3, Vec3), ValueError> {
    let (v, c) = match s.split_once('@') {
        Some((v, c)) => (v, Some(c)),
        None => (s, None),
    };
    let v = parse_position(v)?;
    let c = c
        .map(parse_coefficient)
        .transpose()?
        .unwrap_or_else(crate::scene::seed::light_color);
    Ok((v, c))
}

/// kl,kq: two finite, non-negative attenuation coefficients.
pub fn parse_attenuation(s: &str) -> Result<[f32; 2], ValueError> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let [kl, kq] = parts.as_slice() else {
        return Err(ValueError::Malformed(format!(
            "expected two comma-separated numbers kl,kq, got {} value(s)",
            parts.len()
        )));
    };
    let mut out = [0.0f32; 2];
    for (slot, p) in out.iter_mut().zip([kl, kq]) {
        let x: f32 = p
            .parse()
            .map_err(|_| ValueError::Malformed(format!("'{p}' is not a number")))?;
        *slot = limits::scalar_coefficient(x).map_err(ValueError::from)?;
    }
    Ok(out)
}

/// A finite shininess in `[0, limits::MAX_SHININESS]`.
pub fn parse_shininess(s: &str) -> Result<f32, ValueError> {
    let n: f32 = s
        .trim()
        .parse()
        .map_err(|_| ValueError::Malformed(format!("'{s}' is not a number")))?;
    limits::shininess(n).map_err(ValueError::from)
}

/// WIDTHxHEIGHT with each side in `[1, limits::MAX_SIDE]`.
pub fn parse_size(s: &str) -> Result<(u32, u32), ValueError> {
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(|| {
        ValueError::Malformed(format!(
            "expected WIDTHxHEIGHT such as 640x480, got '{}'",
            crate::scene::quote::quote(s)
        ))
    })?;
    let side = |t: &str| -> Result<u32, ValueError> {
        let v: u32 = t
            .trim()
            .parse()
            .map_err(|_| ValueError::Malformed(format!("'{t}' is not a whole number")))?;
        limits::side(v).map_err(ValueError::from)
    };
    let (w, h) = (side(w)?, side(h)?);
    limits::image(w, h).map_err(ValueError::from)
}

/// X,Y: a pixel's column and row, whole numbers (checked against the image by the probe).
pub fn parse_pixel(s: &str) -> Result<(u32, u32), ValueError> {
    let bad = || {
        ValueError::Malformed(format!(
            "expected X,Y such as 320,240 (0,0 is the top left), got '{}'",
            crate::scene::quote::quote(s)
        ))
    };
    let (x, y) = s.split_once(',').ok_or_else(bad)?;
    let whole = |t: &str| t.trim().parse::<u32>().map_err(|_| bad());
    Ok((whole(x)?, whole(y)?))
}
