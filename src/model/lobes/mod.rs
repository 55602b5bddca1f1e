//! The specular lobes: the registry. Each lobe is one WGSL file under
//! `shaders/lobes/` and its f64 mirror beside this file; one line of
//! `lobes!` below adds it to the feature key, the uber shader's runtime
//! switch, the panel, the command line (`--specular`), links and presets,
//! the bench's sweep and CSV, and the hard cases, all under the name given
//! here.
//!
//! A lobe returns the factor that k_s·I_p multiplies, in the seed's units:
//! the seed's diffuse term k_d·I_p·max(N·L, 0) is π times the radiance of
//! a Lambert BRDF k_d/π, so a BRDF lobe f_s is shown as π·f_s·max(N·L, 0)
//! (docs/lobes.md).

use glam::DVec3;

/// Declares the lobes, each `Variant = ("name", "title", module)`: the
/// module is `src/model/lobes/<module>.rs`, whose `WGSL` defines
/// `lobe_<module>` in `shaders/lobes/<module>.wgsl`.
macro_rules! lobes {
    ($( $(#[$meta:meta])* $variant:ident = ($name:literal, $title:literal, $module:ident) ),+ $(,)?) => {
        $(mod $module;)+

        crate::named_enum! {
            /// Which specular lobe the model uses (one file each, registered
            /// in `src/model/lobes/mod.rs`).
            #[derive(Default)]
            pub enum Lobe: "specular lobe" {
                $( $(#[$meta])* $variant = ($name, $title) ),+
            }
        }

        impl Lobe {
            /// The factor k_s·I_p multiplies, for unit `n`, `v`, `l` (or
            /// zero) and `n_dot_l` = N·L > 0.
            pub fn eval(self, n: DVec3, v: DVec3, l: DVec3, n_dot_l: f64, shininess: f64) -> f64 {
                match self { $(Lobe::$variant => $module::eval(n, v, l, n_dot_l, shininess),)+ }
            }

            /// Its WGSL file, which defines [`Lobe::wgsl_fn`].
            pub fn wgsl(self) -> &'static str {
                match self { $(Lobe::$variant => $module::WGSL,)+ }
            }

            /// A line the panel shows under the picker ("" for none).
            pub fn note(self) -> &'static str {
                match self { $(Lobe::$variant => $module::NOTE,)+ }
            }

            /// The cosine it raises to n: R·V or N·H.
            pub fn cosine(self) -> Cosine {
                match self { $(Lobe::$variant => $module::COSINE,)+ }
            }

            /// Whether it is energy-normalized, and its other form.
            pub fn normalization(self) -> Normalization {
                match self { $(Lobe::$variant => $module::NORMALIZATION,)+ }
            }

            /// The name of the WGSL function its file defines.
            pub fn wgsl_fn(self) -> &'static str {
                match self { $(Lobe::$variant => concat!("lobe_", stringify!($module)),)+ }
            }
        }
    };
}

lobes! {
    /// Phong: `max(R·V, 0)^n` (the seed's).
    #[default]
    Phong = ("phong", "Phong (R·V)", phong),
    /// Blinn-Phong: `max(N·H, 0)^n`, the same n.
    Blinn = ("blinn", "Blinn-Phong (N·H)", blinn),
    /// Energy-normalized Phong: `(n+2)/2·max(R·V, 0)^n·N·L`.
    PhongNormalized = ("phong-normalized", "Phong, normalized", phong_normalized),
    /// Normalized Blinn-Phong: `(n+8)/8·max(N·H, 0)^n·N·L`.
    BlinnNormalized = ("blinn-normalized", "Blinn-Phong, normalized", blinn_normalized),
    /// three.js `MeshPhongMaterial`'s: `(n+2)/8·max(N·H, 0)^n·N·L` (its own normalization).
    BlinnThreejs = ("blinn-threejs", "Blinn-Phong, three.js", blinn_threejs),
}

/// A lobe on the normalization switch: on or off, and the lobe with the
/// same cosine and exponent that the switch turns it into, where there is
/// one. Each lobe file declares its own (`NORMALIZATION`): the switch is a
/// choice of lobe file, so a variant holds only the form it draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Normalization {
    /// Not energy-normalized; its normalized form, if any.
    Off(Option<Lobe>),
    /// Energy-normalized; its unnormalized form, if any.
    On(Option<Lobe>),
}

impl Lobe {
    /// Whether the lobe is energy-normalized.
    pub fn is_normalized(self) -> bool {
        matches!(self.normalization(), Normalization::On(_))
    }

    /// This lobe with normalization `on`: itself where it already is, its
    /// other form where it has one, else `None` (the switch is off limits).
    pub fn normalized(self, on: bool) -> Option<Lobe> {
        match (self.normalization(), on) {
            (Normalization::On(_), true) | (Normalization::Off(_), false) => Some(self),
            (Normalization::On(other), false) | (Normalization::Off(other), true) => other,
        }
    }
}

/// The cosine a lobe raises to n, and the vector it is taken with: what
/// the probe shows beside the lobe's factor. Each lobe file declares its
/// own (`COSINE`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cosine {
    /// R·V, `R = reflect(−L, N)` (Phong's).
    ReflectView,
    /// N·H, `H = normalize(L + V)` (Blinn-Phong's).
    NormalHalf,
}

impl Cosine {
    /// The vector's name: "R" or "H".
    pub fn vector_name(self) -> &'static str {
        match self {
            Cosine::ReflectView => "R",
            Cosine::NormalHalf => "H",
        }
    }

    /// The cosine's name: "R·V" or "N·H".
    pub fn name(self) -> &'static str {
        match self {
            Cosine::ReflectView => "R·V",
            Cosine::NormalHalf => "N·H",
        }
    }

    /// R or H for unit `n`, `v`, `l` (H is zero for L = −V, as in the lobe files).
    pub fn vector(self, n: DVec3, v: DVec3, l: DVec3) -> DVec3 {
        match self {
            Cosine::ReflectView => super::reflect(-l, n),
            Cosine::NormalHalf => super::safe_normalize(l + v),
        }
    }

    /// R·V or N·H, given [`Cosine::vector`]'s `r`.
    pub fn value(self, n: DVec3, v: DVec3, r: DVec3) -> f64 {
        match self {
            Cosine::ReflectView => r.dot(v),
            Cosine::NormalHalf => n.dot(r),
        }
    }

    /// The WGSL of the same two, for the probe variant:
    /// `probe_lobe_vector(n, v, l)` and `probe_lobe_cosine(n, v, r)`.
    pub fn wgsl(self) -> &'static str {
        match self {
            Cosine::ReflectView => {
                "fn probe_lobe_vector(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>) -> vec3<f32> {\n    return reflect(-l, n);\n}\nfn probe_lobe_cosine(n: vec3<f32>, v: vec3<f32>, r: vec3<f32>) -> f32 {\n    return dot(r, v);\n}\n"
            }
            Cosine::NormalHalf => {
                "fn probe_lobe_vector(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>) -> vec3<f32> {\n    return safe_normalize(l + v);\n}\nfn probe_lobe_cosine(n: vec3<f32>, v: vec3<f32>, r: vec3<f32>) -> f32 {\n    return dot(n, r);\n}\n"
            }
        }
    }
}

/// The most lobes the uber shader's runtime switch holds (four bits of
/// `Frame.counts.z`).
pub const MAX_LOBES: usize = 16;

/// The lobe's directional albedo ∫ f_s·cos θ_o dω_o at normal incidence
/// (L = N), by the midpoint rule over the hemisphere: what an
/// energy-normalized lobe holds at 1. `eval` is π·f_s·N·L / k_s, and N·L
/// = 1 here, so f_s = eval / π.
#[cfg(test)]
pub(crate) fn directional_albedo(lobe: Lobe, shininess: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, PI};
    // 4,000 polar steps resolve cos^(n+1) down to a width of π/2 / 4000 ≈
    // 4e-4 rad; the lobes at n ≤ 256 are wider than 0.06 rad, so the rule's
    // error is far below the 1e-3 the tests ask for.
    let (steps_theta, steps_phi) = (4000, 16);
    let (n, l) = (DVec3::Z, DVec3::Z);
    let (dt, dp) = (FRAC_PI_2 / steps_theta as f64, 2.0 * PI / steps_phi as f64);
    let mut sum = 0.0;
    for i in 0..steps_theta {
        let theta = (i as f64 + 0.5) * dt;
        for j in 0..steps_phi {
            let phi = (j as f64 + 0.5) * dp;
            let v = DVec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            let f_s = lobe.eval(n, v, l, 1.0, shininess) / PI;
            sum += f_s * theta.cos() * theta.sin() * dt * dp;
        }
    }
    sum
}

/// The lobe's value with the light 60° off the normal (N·L = 0.5) and the
/// eye at its mirror direction (R·V = N·H = 1): what a hand calculation of
/// a lobe's constant checks.
#[cfg(test)]
pub(crate) fn at_the_mirror_60(lobe: Lobe, shininess: f64) -> f64 {
    let n = DVec3::Z;
    let l = DVec3::new(0.75f64.sqrt(), 0.0, 0.5);
    let v = DVec3::new(-l.x, 0.0, l.z);
    lobe.eval(n, v, l, n.dot(l), shininess)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_normalization_switch_pairs_lobes_both_ways_with_the_same_cosine() {
        for &lobe in Lobe::ALL {
            for on in [false, true] {
                let Some(other) = lobe.normalized(on) else {
                    continue;
                };
                assert_eq!(other.is_normalized(), on, "{lobe:?} → {other:?}");
                assert_eq!(other.cosine(), lobe.cosine(), "{lobe:?} → {other:?}");
                assert_eq!(
                    other.normalized(lobe.is_normalized()),
                    Some(lobe),
                    "{lobe:?} → {other:?} → back"
                );
            }
        }
        // The two classic lobes each have a normalized form; three.js's has no plain one.
        assert_eq!(Lobe::Phong.normalized(true), Some(Lobe::PhongNormalized));
        assert_eq!(Lobe::Blinn.normalized(true), Some(Lobe::BlinnNormalized));
        assert_eq!(Lobe::BlinnThreejs.normalized(false), None);
    }

    #[test]
    fn the_albedo_rule_is_exact_on_a_closed_form() {
        // Plain Phong's lobe at normal incidence: f_s = cos^n θ / π, whose
        // albedo is 2/(n+2) in closed form (∫ cos^(n+1) θ sin θ dθ over
        // [0, π/2] is 1/(n+2)). Checks the rule itself, not a lobe.
        for n in [1.0, 16.0, 64.0] {
            let a = directional_albedo(Lobe::Phong, n);
            assert!((a - 2.0 / (n + 2.0)).abs() < 1e-4, "n = {n}: {a}");
        }
    }

    #[test]
    fn every_lobe_file_defines_its_function_and_fits_the_switch() {
        assert!(Lobe::ALL.len() <= MAX_LOBES);
        for &lobe in Lobe::ALL {
            let signature = format!("fn {}(", lobe.wgsl_fn());
            assert!(
                lobe.wgsl().contains(&signature),
                "{signature} in {lobe}'s file"
            );
        }
    }
}
