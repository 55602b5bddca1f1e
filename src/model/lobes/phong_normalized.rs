//! Energy-normalized Phong: `f_s = k_s·(n+2)/2π·max(R·V, 0)^n`, shown in the
//! seed's units as `π·f_s·I_p·max(N·L, 0)`, that is
//! `k_s·I_p·(n+2)/2·max(R·V, 0)^n·max(N·L, 0)` (docs/lobes.md).
//!
//! Mirrors `shaders/lobes/phong_normalized.wgsl`.

use glam::DVec3;

use crate::model::{reflect, specular_power};

/// The panel's line under the picker.
pub const NOTE: &str = "energy-normalized: (n+2)/2π, times N·L; albedo 1 at normal incidence";

/// Where the normalization switch takes it.
pub const NORMALIZATION: super::Normalization = super::Normalization::On(Some(super::Lobe::Phong));

/// The cosine it raises to n (what the probe shows).
pub const COSINE: super::Cosine = super::Cosine::ReflectView;

/// The WGSL mirror.
pub const WGSL: &str = include_str!("../../../shaders/lobes/phong_normalized.wgsl");

/// The factor k_s·I_p multiplies, for unit `n`, `v`, `l` and N·L > 0.
pub fn eval(n: DVec3, v: DVec3, l: DVec3, n_dot_l: f64, shininess: f64) -> f64 {
    (shininess + 2.0) * 0.5 * specular_power(reflect(-l, n).dot(v), shininess) * n_dot_l
}

#[cfg(test)]
mod tests {
    use super::super::{Lobe, at_the_mirror_60, directional_albedo};

    #[test]
    fn at_the_mirror_direction_it_is_the_constant_times_n_dot_l() {
        // By hand: (16+2)/2 = 9, R·V = 1, N·L = cos 60° = 0.5. 1e-12: f64 rounding of a
        // handful of operations on values near 1.
        let got = at_the_mirror_60(Lobe::PhongNormalized, 16.0);
        assert!((got - 9.0 * 0.5).abs() < 1e-12, "{got}");
    }

    #[test]
    fn its_directional_albedo_at_normal_incidence_is_one() {
        // Independent of the shader and of `eval`'s algebra: the hemisphere
        // integral of f_s·cos θ_o, which (n+2)/2π makes exactly 1. 1e-3 is
        // the bound; the rule's own error is below 1e-4
        // (the closed-form check in lobes/mod.rs).
        for n in [1.0, 4.0, 16.0, 64.0, 256.0] {
            let a = directional_albedo(Lobe::PhongNormalized, n);
            assert!((a - 1.0).abs() < 1e-3, "n = {n}: albedo {a}");
        }
    }
}
