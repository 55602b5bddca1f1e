//! Normalized Blinn-Phong (Akenine-Möller et al., *Real-Time Rendering*):
//! `f_s = k_s·(n+8)/8π·max(N·H, 0)^n`, shown in the seed's units as
//! `π·f_s·I_p·max(N·L, 0)`, that is `k_s·I_p·(n+8)/8·max(N·H, 0)^n·max(N·L, 0)`
//! (docs/lobes.md). (n+8)/8π is an approximation: the albedo is reported,
//! not held to 1.
//!
//! Mirrors `shaders/lobes/blinn_normalized.wgsl`.

use glam::DVec3;

use crate::model::{safe_normalize, specular_power};

/// The panel's line under the picker.
pub const NOTE: &str = "normalized: (n+8)/8π, times N·L (an approximation: albedo near 1)";

/// Where the normalization switch takes it.
pub const NORMALIZATION: super::Normalization = super::Normalization::On(Some(super::Lobe::Blinn));

/// The cosine it raises to n (what the probe shows).
pub const COSINE: super::Cosine = super::Cosine::NormalHalf;

/// The WGSL mirror.
pub const WGSL: &str = include_str!("../../../shaders/lobes/blinn_normalized.wgsl");

/// The factor k_s·I_p multiplies, for unit `n`, `v`, `l` and N·L > 0.
pub fn eval(n: DVec3, v: DVec3, l: DVec3, n_dot_l: f64, shininess: f64) -> f64 {
    (shininess + 8.0) * 0.125 * specular_power(n.dot(safe_normalize(l + v)), shininess) * n_dot_l
}

#[cfg(test)]
mod tests {
    use super::super::{Lobe, at_the_mirror_60, directional_albedo};

    #[test]
    fn at_the_mirror_direction_it_is_the_constant_times_n_dot_l() {
        // By hand: (16+8)/8 = 3, N·H = 1, N·L = cos 60° = 0.5. 1e-12: f64 rounding of a
        // handful of operations on values near 1.
        let got = at_the_mirror_60(Lobe::BlinnNormalized, 16.0);
        assert!((got - 3.0 * 0.5).abs() < 1e-12, "{got}");
    }

    #[test]
    fn its_directional_albedo_is_reported_and_near_one() {
        // (n+8)/8π approximates the normalization: report the albedo at
        // normal incidence (docs/lobes.md lists these). The same integral
        // in closed form, (n+8)/4·∫cos^n(θ/2)·cos θ·sin θ dθ, is 1.024 at
        // n = 1, 1.067 at n = 16 and 1.008 at n = 256; hold it only to
        // within 10% of 1, which a wrong constant (8π for 8, (n+2) for
        // (n+8)) breaks. N·L is 1 at normal incidence: the GPU-against-f64
        // tests, run for every lobe, see the rest.
        for n in [1.0, 4.0, 16.0, 64.0, 256.0] {
            let a = directional_albedo(Lobe::BlinnNormalized, n);
            eprintln!("normalized Blinn-Phong, n = {n}: directional albedo {a:.4}");
            assert!((0.9..1.1).contains(&a), "n = {n}: albedo {a}");
        }
    }
}
