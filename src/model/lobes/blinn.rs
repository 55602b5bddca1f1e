//! Blinn-Phong's lobe: `max(N·H, 0)^n`, `H = normalize(L + V)`, with the
//! same n as Phong's (OpenGL's fixed pipeline; about 4n gives a highlight
//! like Phong's at n).
//!
//! Mirrors `shaders/lobes/blinn.wgsl`.

use glam::DVec3;

use crate::model::{safe_normalize, specular_power};

/// The panel's line under the picker.
pub const NOTE: &str = "same n, no conversion: about 4n gives a highlight like Phong's at n";

/// Where the normalization switch takes it.
pub const NORMALIZATION: super::Normalization = super::Normalization::Off(Some(super::Lobe::BlinnNormalized));

/// The cosine it raises to n (what the probe shows).
pub const COSINE: super::Cosine = super::Cosine::NormalHalf;

/// The WGSL mirror.
pub const WGSL: &str = include_str!("../../../shaders/lobes/blinn.wgsl");

/// The factor k_s·I_p multiplies, for unit `n`, `v`, `l` and N·L > 0.
/// L = −V has no half vector: `safe_normalize` gives zero, so N·H = 0 (no
/// highlight), as in the WGSL.
pub fn eval(n: DVec3, v: DVec3, l: DVec3, _n_dot_l: f64, shininess: f64) -> f64 {
    specular_power(n.dot(safe_normalize(l + v)), shininess)
}
