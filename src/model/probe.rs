//! The model at one surface point, step by step: what the pixel probe shows
//! beside the GPU's own values. Every step is the f64 model's own
//! ([`phong_tinted`](super::phong_tinted) and its lobe), recorded as it is
//! taken, and summed in the WGSL's order (the tinted part, then the
//! specular part); a test holds the sum to `phong_tinted` within rounding.

use glam::DVec3;

use super::{
    Lighting, Material, NormalHandling, RefLight, safe_normalize, specular_color, specular_power,
};

/// One light's steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSteps {
    /// L: the unit direction towards the light.
    pub l: DVec3,
    /// I_p after attenuation.
    pub radiance: DVec3,
    /// The attenuation factor (1 without attenuation and for a directional light).
    pub attenuation: f64,
    /// R or H, by the lobe's [`Cosine`](super::lobes::Cosine).
    pub lobe_vector: DVec3,
    /// N·L, before clamping.
    pub n_dot_l: f64,
    /// R·V or N·H, before clamping.
    pub cosine: f64,
    /// The cosine raised to n (`specular_power`: clamped to [0, 1] first);
    /// 0 without a specular term.
    pub power: f64,
    /// The lobe's factor (0 where N·L ≤ 0, which gates the specular term).
    pub lobe: f64,
    /// I_p·k_d·tint·max(N·L, 0).
    pub diffuse: DVec3,
    /// I_p·k_s·lobe.
    pub specular: DVec3,
}

/// The model at one point, step by step.
#[derive(Clone, Debug, PartialEq)]
pub struct Steps {
    /// The surface point.
    pub point: DVec3,
    /// The normal as it arrived (interpolated, not renormalized).
    pub normal_in: DVec3,
    /// The normal the model used (renormalized, or as it arrived).
    pub normal: DVec3,
    /// V: the unit direction towards the eye.
    pub v: DVec3,
    /// The vertex colour (or texel) that multiplies k_a and k_d.
    pub tint: DVec3,
    /// I_a·k_a·tint.
    pub ambient: DVec3,
    /// Each light's steps, in the scene's order.
    pub lights: Vec<LightSteps>,
    /// The sum, unclamped.
    pub sum: DVec3,
    /// The sum clamped to [0, 1]: the display value.
    pub display: DVec3,
}

impl Steps {
    /// The 8-bit value written: the display value rounded, as a unorm target stores it.
    pub fn levels(&self) -> [u8; 3] {
        levels(self.display)
    }
}

/// An intensity in [0, 1] as the 8-bit level a unorm target stores.
pub fn levels(c: DVec3) -> [u8; 3] {
    (c.clamp(DVec3::ZERO, DVec3::ONE) * 255.0)
        .round()
        .to_array()
        .map(|v| v as u8)
}

/// The model's steps at `p` with normal `n_in` and tint `tint`.
pub fn steps(
    p: DVec3,
    n_in: DVec3,
    tint: DVec3,
    m: &Material,
    l: &Lighting,
    nh: NormalHandling,
) -> Steps {
    let n = match nh {
        NormalHandling::Renormalize => safe_normalize(n_in),
        NormalHandling::AsIs => n_in,
    };
    let v = safe_normalize(l.eye - p);
    let ambient = if l.terms.ambient {
        l.ambient * m.ka * tint
    } else {
        DVec3::ZERO
    };
    let lights: Vec<LightSteps> = l
        .lights
        .iter()
        .map(|light| light_steps(*light, p, n, v, tint, m, l))
        .collect();
    // Summed as lighting.wgsl's phong_parts sums: the tinted part (ambient,
    // then each diffuse), the specular part, then the two.
    let tinted = lights.iter().fold(ambient, |a, s| a + s.diffuse);
    let specular = lights.iter().fold(DVec3::ZERO, |a, s| a + s.specular);
    let sum = tinted + specular;
    Steps {
        point: p,
        normal_in: n_in,
        normal: n,
        v,
        tint,
        ambient,
        lights,
        sum,
        display: l.display(sum),
    }
}

fn light_steps(
    light: RefLight,
    p: DVec3,
    n: DVec3,
    v: DVec3,
    tint: DVec3,
    m: &Material,
    l: &Lighting,
) -> LightSteps {
    let (dir, color, a) = match light {
        RefLight::Point { position, color } => {
            let d = position - p;
            (safe_normalize(d), color, l.falloff(d))
        }
        RefLight::Directional { direction, color } => (direction, color, 1.0),
    };
    let radiance = color * a;
    let cosine = m.specular.cosine();
    let r = cosine.vector(n, v, dir);
    let c = cosine.value(n, v, r);
    let n_dot_l = n.dot(dir);
    // phong_tinted's light_term: radiance · (k_d·tint·N·L + k_s·lobe), gated by N·L > 0.
    let lit = n_dot_l > 0.0;
    let lobe = if lit && l.terms.specular {
        m.specular.eval(n, v, dir, n_dot_l, m.shininess)
    } else {
        0.0
    };
    let diffuse = if lit && l.terms.diffuse {
        radiance * (m.kd * tint * n_dot_l)
    } else {
        DVec3::ZERO
    };
    LightSteps {
        l: dir,
        radiance,
        attenuation: a,
        lobe_vector: r,
        n_dot_l,
        cosine: c,
        // As the GPU records it: only where a specular term is compiled.
        power: if l.terms.specular {
            specular_power(c, m.shininess)
        } else {
            0.0
        },
        lobe,
        diffuse,
        specular: radiance * (specular_color(m, l, v, dir) * lobe),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Lobe, Terms, phong_tinted};

    #[test]
    fn the_steps_sum_to_the_model_within_rounding() {
        // The model sums radiance·(diffuse + specular) per light; the steps
        // multiply each part by the radiance first, which rounds differently
        // in the last bits: 1e-12 relative covers it at these magnitudes.
        let seed = std::cell::Cell::new(7u64);
        let rnd = || {
            let s = seed
                .get()
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            seed.set(s);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for lobe in Lobe::ALL.iter().copied() {
            for _ in 0..200 {
                let v3 = || DVec3::new(rnd(), rnd(), rnd());
                let m = Material {
                    ka: v3().abs(),
                    kd: v3().abs(),
                    ks: v3().abs(),
                    shininess: 1.0 + 100.0 * rnd().abs(),
                    specular: lobe,
                };
                let l = Lighting {
                    ambient: v3().abs(),
                    lights: vec![
                        RefLight::Point {
                            position: v3() * 10.0,
                            color: v3().abs(),
                        },
                        RefLight::Directional {
                            direction: safe_normalize(v3()),
                            color: v3().abs(),
                        },
                    ],
                    eye: v3() * 20.0,
                    attenuation: Some([0.01, 0.001]),
                    terms: Terms::ALL,
                    conventions: Default::default(),
                };
                let (p, n, tint) = (v3(), v3(), v3().abs());
                let s = steps(p, n, tint, &m, &l, NormalHandling::Renormalize);
                let want = phong_tinted(p, n, tint, &m, &l, NormalHandling::Renormalize);
                let err = (s.sum - want).abs().max_element();
                assert!(
                    err <= 1e-12 * want.abs().max_element().max(1.0),
                    "{lobe:?}: {s:?} vs {want}"
                );
            }
        }
    }

    #[test]
    fn a_light_behind_the_surface_gives_neither_diffuse_nor_specular() {
        let m = Material {
            ka: DVec3::ONE,
            kd: DVec3::ONE,
            ks: DVec3::ONE,
            shininess: 16.0,
            specular: Lobe::Phong,
        };
        let l = Lighting {
            ambient: DVec3::splat(0.3),
            lights: vec![RefLight::Directional {
                direction: -DVec3::Z,
                color: DVec3::ONE,
            }],
            eye: DVec3::Z * 5.0,
            attenuation: None,
            terms: Terms::ALL,
            conventions: Default::default(),
        };
        let s = steps(
            DVec3::ZERO,
            DVec3::Z,
            DVec3::ONE,
            &m,
            &l,
            NormalHandling::Renormalize,
        );
        assert_eq!(s.lights[0].n_dot_l, -1.0);
        assert_eq!(
            (s.lights[0].diffuse, s.lights[0].specular),
            (DVec3::ZERO, DVec3::ZERO)
        );
        assert_eq!(s.sum, DVec3::splat(0.3));
        assert_eq!(s.levels(), [77, 77, 77]);
    }
}
