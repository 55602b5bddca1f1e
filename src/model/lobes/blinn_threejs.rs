//! three.js `MeshPhongMaterial`'s lobe, as three 0.187's `BRDF_BlinnPhong`
//! writes it: `f_s = F·G·D`, `G = 1/4`, `D = (n/2 + 1)/π·max(N·H, 0)^n`, so
//! `f_s = F·(n+2)/8π·max(N·H, 0)^n`, times the irradiance `N·L·I`. In the
//! seed's units (`π·f_s·I_p·N·L`, docs/lobes.md) that is
//! `(n+2)/8·max(N·H, 0)^n·N·L`; F is the Fresnel switch's
//! (`model::conventions`). Its own normalization: neither the seed's nor
//! Akenine-Möller's (n+8)/8π.
//!
//! Mirrors `shaders/lobes/blinn_threejs.wgsl`.

use glam::DVec3;

use crate::model::{safe_normalize, specular_power};

/// The panel's line under the picker.
pub const NOTE: &str = "three.js's MeshPhongMaterial: (n+2)/8π·(N·H)^n times N·L; pair it with Fresnel";

/// Normalized, its own way (three.js has no unnormalized form of it).
pub const NORMALIZATION: super::Normalization = super::Normalization::On(None);

/// The cosine it raises to n (what the probe shows).
pub const COSINE: super::Cosine = super::Cosine::NormalHalf;

/// The WGSL mirror.
pub const WGSL: &str = include_str!("../../../shaders/lobes/blinn_threejs.wgsl");

/// The factor k_s·I_p multiplies, for unit `n`, `v`, `l` and N·L > 0.
pub fn eval(n: DVec3, v: DVec3, l: DVec3, n_dot_l: f64, shininess: f64) -> f64 {
    (shininess + 2.0) * 0.125 * specular_power(n.dot(safe_normalize(l + v)), shininess) * n_dot_l
}

#[cfg(test)]
mod tests {
    use super::super::{Lobe, at_the_mirror_60};

    #[test]
    fn at_the_mirror_direction_it_is_three_js_s_constant_times_n_dot_l() {
        // By hand: (16+2)/8 = 2.25, N·H = 1, N·L = cos 60° = 0.5. 1e-12: f64
        // rounding of a handful of operations on values near 1.
        let got = at_the_mirror_60(Lobe::BlinnThreejs, 16.0);
        assert!((got - 2.25 * 0.5).abs() < 1e-12, "{got}");
    }
}
