//! The conventions engines differ by, each a switch: the output encoding,
//! Fresnel on k_s, physical light falloff, and two classic mistakes kept
//! for teaching. Each is one feature of the shader key (compiled in only
//! when on, `render/shader.rs`) and mirrored here in f64; the mistakes are
//! measured against the correct f64 model, which is the point of them.
//!
//! As read from three.js 0.187's shader chunks (`common`, `bsdfs`,
//! `lights_pars_begin`, `lights_phong_pars_fragment`), vendored in
//! `tests/web/node_modules/three`: docs/conventions.md.

use glam::DVec3;

/// The switches.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Conventions {
    /// Linear values encoded to sRGB on output (three.js's default); off,
    /// the model's values are written as they are (the seed).
    pub srgb_output: bool,
    /// Schlick's Fresnel on k_s (F0 = k_s), on V·H, in three.js's
    /// spherical-Gaussian fit [`schlick`].
    pub fresnel: bool,
    /// Physical point-light falloff `1/max(d², 0.01)`, windowed by the
    /// cutoff distance (0: none), three.js's rule [`physical_falloff`]; it
    /// replaces the classic attenuation.
    pub physical_falloff: Option<f32>,
    /// A mistake: the interpolated normal not renormalized (the seed's bug).
    pub no_renormalize: bool,
    /// A mistake: normals transformed by the model matrix instead of its
    /// inverse transpose (wrong under a non-uniform scale).
    pub model_matrix_normals: bool,
}

/// Schlick's Fresnel with F90 = 1, as three.js fits it:
/// `F0 + (1 − F0)·2^((−5.55473·x − 6.98316)·x)`, x = V·H clamped to [0, 1].
pub fn schlick(f0: DVec3, v_dot_h: f64) -> DVec3 {
    let x = v_dot_h.clamp(0.0, 1.0);
    let f = ((-5.55473 * x - 6.98316) * x).exp2();
    f0 * (1.0 - f) + DVec3::splat(f)
}

/// three.js's point-light falloff at distance `d`: `1/max(d², 0.01)`, times
/// `saturate(1 − (d/cutoff)⁴)²` where `cutoff > 0`.
pub fn physical_falloff(d: f64, cutoff: f64) -> f64 {
    // The WGSL's guard: beyond 1e18 (where f32 d² overflows) the limit is 0.
    if d > 1e18 {
        return 0.0;
    }
    let mut f = 1.0 / (d * d).max(0.01);
    if cutoff > 0.0 {
        let w = (1.0 - (d / cutoff).powi(4)).clamp(0.0, 1.0);
        f *= w * w;
    }
    f
}

/// The sRGB transfer function of one linear value in [0, 1].
pub fn srgb_encode(c: f64) -> f64 {
    let c = c.clamp(0.0, 1.0);
    if c <= 0.0031308 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The display value of an intensity under these conventions: clamped to
/// [0, 1], then sRGB-encoded where the output is.
pub fn display(c: DVec3, conventions: &Conventions) -> DVec3 {
    let c = c.clamp(DVec3::ZERO, DVec3::ONE);
    if conventions.srgb_output {
        DVec3::new(srgb_encode(c.x), srgb_encode(c.y), srgb_encode(c.z))
    } else {
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schlick_is_f0_at_normal_incidence_and_tends_to_1_at_grazing() {
        let f0 = DVec3::new(0.04, 0.5, 1.0);
        // The fit at x = 1 is 2^(−12.53789) = 1.68e-4 of (1 − F0) above F0.
        let at_normal = schlick(f0, 1.0);
        assert!((at_normal - f0).abs().max_element() < 2e-4, "{at_normal}");
        assert_eq!(schlick(f0, 0.0), DVec3::ONE);
        assert!(schlick(f0, 0.01).min_element() > 0.9);
    }

    #[test]
    fn the_physical_falloff_at_two_known_distances() {
        assert_eq!(physical_falloff(2.0, 0.0), 0.25);
        assert_eq!(physical_falloff(4.0, 0.0), 1.0 / 16.0);
        // Within 0.1 of the light the floor of 0.01 holds it at 100.
        assert_eq!(physical_falloff(0.05, 0.0), 100.0);
        // The cutoff's window: (1 − (2/4)⁴)² = (15/16)² at d = 2, 0 past it.
        assert_eq!(physical_falloff(2.0, 4.0), 0.25 * (15.0f64 / 16.0).powi(2));
        assert_eq!(physical_falloff(5.0, 4.0), 0.0);
    }

    #[test]
    fn srgb_encodes_known_values() {
        assert_eq!(srgb_encode(0.0), 0.0);
        assert!((srgb_encode(1.0) - 1.0).abs() < 1e-15);
        // 0.5 linear is 0.735357 encoded: 187.5 of 255, 188 as a unorm rounds.
        assert!((srgb_encode(0.5) - 0.735_356_983).abs() < 1e-8);
        assert!((srgb_encode(0.002) - 0.02584).abs() < 1e-12);
    }
}

crate::named_enum! {
    /// A named set of conventions: what `bench --conventions` sweeps and
    /// the CSV's `conventions` column names.
    pub enum ConventionSet: "conventions" {
        /// None: the seed's.
        Seed = ("seed", "the seed's (none)"),
        /// sRGB output alone.
        Srgb = ("srgb", "sRGB output"),
        /// Schlick's Fresnel alone.
        Fresnel = ("fresnel", "Fresnel"),
        /// Physical 1/d² falloff alone (no cutoff).
        Physical = ("physical", "physical 1/d² falloff"),
        /// The mistake: no renormalization.
        NoRenormalize = ("no-renormalize", "mistake: not renormalized"),
        /// The mistake: model-matrix normals.
        ModelMatrixNormals = ("model-matrix-normals", "mistake: model-matrix normals"),
        /// three.js's: sRGB, Fresnel and physical falloff together.
        Threejs = ("threejs", "three.js's (sRGB, Fresnel, 1/d²)"),
    }
}

impl ConventionSet {
    /// The switches this set turns on.
    pub fn conventions(self) -> Conventions {
        let none = Conventions::default();
        match self {
            ConventionSet::Seed => none,
            ConventionSet::Srgb => Conventions {
                srgb_output: true,
                ..none
            },
            ConventionSet::Fresnel => Conventions {
                fresnel: true,
                ..none
            },
            ConventionSet::Physical => Conventions {
                physical_falloff: Some(0.0),
                ..none
            },
            ConventionSet::NoRenormalize => Conventions {
                no_renormalize: true,
                ..none
            },
            ConventionSet::ModelMatrixNormals => Conventions {
                model_matrix_normals: true,
                ..none
            },
            ConventionSet::Threejs => Conventions {
                srgb_output: true,
                fresnel: true,
                physical_falloff: Some(0.0),
                ..none
            },
        }
    }

    /// The set that is exactly `c`, if one is.
    pub fn of(c: Conventions) -> Option<Self> {
        Self::ALL.iter().copied().find(|s| s.conventions() == c)
    }
}
