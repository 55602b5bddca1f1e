//! Phong's lobe: `max(R·V, 0)^n`, `R = reflect(−L, N)`.
//!
//! Mirrors `shaders/lobes/phong.wgsl`.

use glam::DVec3;

use crate::model::{reflect, specular_power};

/// The panel's line under the picker.
pub const NOTE: &str = "";

/// Where the normalization switch takes it.
pub const NORMALIZATION: super::Normalization = super::Normalization::Off(Some(super::Lobe::PhongNormalized));

/// The cosine it raises to n (what the probe shows).
pub const COSINE: super::Cosine = super::Cosine::ReflectView;

/// The WGSL mirror.
pub const WGSL: &str = include_str!("../../../shaders/lobes/phong.wgsl");

/// The factor k_s·I_p multiplies, for unit `n`, `v`, `l` and N·L > 0.
pub fn eval(n: DVec3, v: DVec3, l: DVec3, _n_dot_l: f64, shininess: f64) -> f64 {
    specular_power(reflect(-l, n).dot(v), shininess)
}
