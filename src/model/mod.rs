//! The Phong reflection model on the CPU, in f64: the reference every test trusts.
//!
//! Mirrors `shaders/lighting.wgsl`, guard for guard. Any change here must be
//! made there too.
//!
//! `I = Ia·ka + Ip·(kd·max(N·L, 0) + ks·max(R·V, 0)^n)`, with
//! `L = normalize(light − p)`, `V = normalize(eye − p)`, `R = reflect(−L, N)`;
//! under Blinn-Phong the specular cosine is `N·H`, `H = normalize(L + V)`,
//! with the same n.

use glam::DVec3;

pub mod conventions;
pub mod lobe_curve;
pub mod lobes;
pub mod names;
pub mod probe;
pub mod views;

pub use lobes::Lobe;
pub use names::Named;

/// Reflection coefficients and the shininess exponent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Material {
    /// Ambient reflectance k_a.
    pub ka: DVec3,
    /// Diffuse reflectance k_d.
    pub kd: DVec3,
    /// Specular reflectance k_s.
    pub ks: DVec3,
    /// Shininess exponent n.
    pub shininess: f64,
    /// The specular lobe.
    pub specular: Lobe,
}

/// A light as the reference sees it, in the same space as the surface point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RefLight {
    /// A point light at a position.
    Point {
        /// Position.
        position: DVec3,
        /// I_p: colour times intensity.
        color: DVec3,
    },
    /// A light at infinity.
    Directional {
        /// Unit direction towards the light.
        direction: DVec3,
        /// I_p: colour times intensity.
        color: DVec3,
    },
}

/// Which terms of the model are evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Terms {
    /// I_a·k_a.
    pub ambient: bool,
    /// k_d·max(N·L, 0).
    pub diffuse: bool,
    /// k_s·max(R·V, 0)^n.
    pub specular: bool,
}

impl Terms {
    /// All three terms.
    pub const ALL: Terms = Terms {
        ambient: true,
        diffuse: true,
        specular: true,
    };

    /// Each term's letter, in the order they are written ("ADS").
    pub const LETTERS: [char; 3] = ['A', 'D', 'S'];

    /// The terms' switches, in [`Terms::LETTERS`]' order.
    fn switches(self) -> [bool; 3] {
        [self.ambient, self.diffuse, self.specular]
    }

    /// The switched-on terms as letters: "ADS", "AD", "" …
    pub fn letters(self) -> String {
        Self::LETTERS
            .into_iter()
            .zip(self.switches())
            .filter_map(|(c, on)| on.then_some(c))
            .collect()
    }

    /// The terms named by `text`: any of the letters A, D and S, each at
    /// most once, in any order; `None` for anything else (a repeated
    /// letter included).
    pub fn from_letters(text: &str) -> Option<Terms> {
        let mut on = [false; 3];
        for c in text.chars() {
            let i = Self::LETTERS.iter().position(|&l| l == c)?;
            if std::mem::replace(&mut on[i], true) {
                return None;
            }
        }
        let [ambient, diffuse, specular] = on;
        Some(Terms {
            ambient,
            diffuse,
            specular,
        })
    }
}

/// The lights, the ambient term and the eye, in the surface point's space.
#[derive(Clone, Debug, PartialEq)]
pub struct Lighting {
    /// Ambient intensity I_a.
    pub ambient: DVec3,
    /// The lights.
    pub lights: Vec<RefLight>,
    /// Eye position.
    pub eye: DVec3,
    /// Linear and quadratic distance attenuation of point lights, or `None`.
    pub attenuation: Option<[f64; 2]>,
    /// The terms evaluated.
    pub terms: Terms,
    /// The engine conventions switched on (Fresnel, physical falloff, the
    /// output's encoding; the mistakes are not the reference's).
    pub conventions: conventions::Conventions,
}

impl Lighting {
    /// The display value of an intensity: clamped, and encoded as the output is.
    pub fn display(&self, c: DVec3) -> DVec3 {
        conventions::display(c, &self.conventions)
    }

    /// A point light's falloff for the vector `d` from the surface to it.
    pub fn falloff(&self, d: DVec3) -> f64 {
        match (self.conventions.physical_falloff, self.attenuation) {
            (Some(cutoff), _) => conventions::physical_falloff(d.length(), f64::from(cutoff)),
            (None, Some(k)) => attenuation(d, k),
            (None, None) => 1.0,
        }
    }
}

/// Normalizes `v`, returning zero for a zero-length `v` (see `safe_normalize` in the WGSL).
// The negated comparison is deliberate: it also takes the NaN path, as in the WGSL.
#[allow(clippy::neg_cmp_op_on_partial_ord)]
pub fn safe_normalize(v: DVec3) -> DVec3 {
    let m = v.abs().max_element();
    // Same threshold as the WGSL, so both agree on what "no direction" means.
    if !(m > 1e-30) {
        return DVec3::ZERO;
    }
    let s = v / m;
    s / s.length()
}

/// `max(R·V, 0)^n` with the conventions of the WGSL `specular_power`.
pub fn specular_power(r_dot_v: f64, n: f64) -> f64 {
    let rv = r_dot_v.min(1.0);
    if rv < 0.0 {
        return 0.0;
    }
    if n <= 0.0 {
        return 1.0;
    }
    if rv <= 0.0 {
        return 0.0;
    }
    rv.powf(n)
}

/// `reflect(i, n) = i − 2·(n·i)·n`, as WGSL defines it (n need not be unit length).
pub fn reflect(i: DVec3, n: DVec3) -> DVec3 {
    i - 2.0 * n.dot(i) * n
}

/// How the normal is treated before the model runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NormalHandling {
    /// Normalize the normal (what the shaders do).
    Renormalize,
    /// Use the normal as given: the original's bug with interpolated normals.
    AsIs,
}

/// `1 / (1 + kl·d + kq·d²)` for the vector `d` from the surface to a point light
/// (see `attenuation` in the WGSL).
pub fn attenuation(d: DVec3, k: [f64; 2]) -> f64 {
    let dist = d.length();
    // The WGSL's guard: beyond 1e18 (where f32 d² overflows) the limit is 0.
    if dist > 1e18 {
        return 0.0;
    }
    1.0 / (1.0 + k[0] * dist + k[1] * dist * dist)
}

/// The model at surface point `p` with normal `n` and vertex colour `tint`, unclamped.
pub fn phong_tinted(
    p: DVec3,
    n: DVec3,
    tint: DVec3,
    m: &Material,
    l: &Lighting,
    nh: NormalHandling,
) -> DVec3 {
    let n = match nh {
        NormalHandling::Renormalize => safe_normalize(n),
        NormalHandling::AsIs => n,
    };
    let v = safe_normalize(l.eye - p);
    let mut c = DVec3::ZERO;
    if l.terms.ambient {
        c += l.ambient * m.ka * tint;
    }
    for light in &l.lights {
        let (dir, radiance) = match *light {
            RefLight::Point { position, color } => {
                let d = position - p;
                (safe_normalize(d), color * l.falloff(d))
            }
            RefLight::Directional { direction, color } => (direction, color),
        };
        c += radiance * light_term(n, v, dir, tint, m, l);
    }
    c
}

/// One light's diffuse and specular factor (see `light_term` in the WGSL).
// The positive comparison is deliberate: a NaN N·L contributes nothing, as in the WGSL.
fn light_term(n: DVec3, v: DVec3, dir: DVec3, tint: DVec3, m: &Material, l: &Lighting) -> DVec3 {
    let n_dot_l = n.dot(dir);
    let mut c = DVec3::ZERO;
    if n_dot_l > 0.0 {
        if l.terms.diffuse {
            c += m.kd * tint * n_dot_l;
        }
        if l.terms.specular {
            c += specular_color(m, l, v, dir) * m.specular.eval(n, v, dir, n_dot_l, m.shininess);
        }
    }
    c
}

/// What multiplies the lobe: k_s, or Schlick's Fresnel on it (F0 = k_s, on V·H).
pub fn specular_color(m: &Material, l: &Lighting, v: DVec3, dir: DVec3) -> DVec3 {
    if l.conventions.fresnel {
        conventions::schlick(m.ks, v.dot(safe_normalize(dir + v)))
    } else {
        m.ks
    }
}

/// The model with no vertex colour.
pub fn phong(p: DVec3, n: DVec3, m: &Material, l: &Lighting, nh: NormalHandling) -> DVec3 {
    phong_tinted(p, n, DVec3::ONE, m, l, nh)
}

/// The display value of an intensity: clamped to [0, 1], no sRGB encoding.
pub fn display(c: DVec3) -> DVec3 {
    c.clamp(DVec3::ZERO, DVec3::ONE)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn setup() -> (Material, Lighting) {
        (
            Material {
                ka: DVec3::splat(0.0),
                kd: DVec3::splat(1.0),
                ks: DVec3::splat(1.0),
                shininess: 16.0,
                specular: Lobe::Phong,
            },
            Lighting {
                ambient: DVec3::ZERO,
                lights: vec![RefLight::Point {
                    position: DVec3::new(0.0, 0.0, 10.0),
                    color: DVec3::ONE,
                }],
                eye: DVec3::new(0.0, 0.0, 10.0),
                attenuation: None,
                terms: Terms::ALL,
                conventions: conventions::Conventions::default(),
            },
        )
    }

    #[test]
    fn specular_power_is_the_plain_power_on_known_values() {
        assert_eq!(specular_power(0.5, 3.0), 0.125);
        assert_eq!(specular_power(0.25, 0.5), 0.5);
        assert_eq!(specular_power(1.0, 10_000.0), 1.0);
        // Rounded above 1 is 1; below 0, nothing; n = 0 is 1 wherever R·V ≥ 0.
        assert_eq!(specular_power(1.0 + 1e-12, 16.0), 1.0);
        assert_eq!(specular_power(-0.1, 16.0), 0.0);
        assert_eq!(specular_power(0.3, 0.0), 1.0);
    }

    #[test]
    fn a_tilted_light_gives_ks_cos_to_the_n() {
        // Eye on the normal, light 20° off it: R·V = cos 20°, N·L = cos 20°.
        let (mut m, mut l) = setup();
        m.kd = DVec3::ZERO;
        m.shininess = 8.0;
        let a = 20f64.to_radians();
        l.lights = vec![RefLight::Directional {
            direction: DVec3::new(a.sin(), 0.0, a.cos()),
            color: DVec3::ONE,
        }];
        let c = phong(DVec3::ZERO, DVec3::Z, &m, &l, NormalHandling::Renormalize);
        let expected = a.cos().powi(8);
        assert!((c.x - expected).abs() < 1e-12, "{} vs {expected}", c.x);
    }

    #[test]
    fn head_on_light_gives_full_diffuse_and_specular() {
        let (m, l) = setup();
        let c = phong(DVec3::ZERO, DVec3::Z, &m, &l, NormalHandling::Renormalize);
        // N·L = 1 and R·V = 1 exactly, so kd + ks = 2 in every channel.
        assert!((c - DVec3::splat(2.0)).abs().max_element() < 1e-12, "{c}");
    }

    #[test]
    fn reflection_vector_has_the_right_sign() {
        // Light up and to the left, eye at the mirror position: R = reflect(-L, N)
        // must point at the eye, so R·V = 1 and the highlight is full.
        let (m, mut l) = setup();
        l.lights[0] = RefLight::Point {
            position: DVec3::new(-5.0, 0.0, 5.0),
            color: DVec3::ONE,
        };
        l.eye = DVec3::new(5.0, 0.0, 5.0);
        let m = Material {
            kd: DVec3::ZERO,
            ..m
        };
        let c = phong(DVec3::ZERO, DVec3::Z, &m, &l, NormalHandling::Renormalize);
        assert!((c.x - 1.0).abs() < 1e-12, "{c}");
        // The eye on the light's side sees no highlight at n = 16.
        l.eye = DVec3::new(-5.0, 0.0, 5.0);
        let c = phong(DVec3::ZERO, DVec3::Z, &m, &l, NormalHandling::Renormalize);
        assert!(c.x < 1e-6, "{c}");
    }

    #[test]
    fn guards_handle_degenerate_vectors() {
        assert_eq!(safe_normalize(DVec3::ZERO), DVec3::ZERO);
        let far = safe_normalize(DVec3::new(1e300, 1e300, 0.0));
        assert!((far.length() - 1.0).abs() < 1e-12);
        assert_eq!(specular_power(-0.5, 0.0), 0.0);
        assert_eq!(specular_power(0.0, 0.0), 1.0);
        assert_eq!(specular_power(0.0, 16.0), 0.0);
        assert_eq!(specular_power(1.0 + 1e-7, 1e4), 1.0);
    }

    #[test]
    fn attenuation_is_one_over_one_plus_kl_d_plus_kq_d_squared() {
        // d = (3, 4, 0): distance 5; 1 / (1 + 0.1·5 + 0.01·25) = 1 / 1.75.
        let a = attenuation(DVec3::new(3.0, 4.0, 0.0), [0.1, 0.01]);
        assert!((a - 1.0 / 1.75).abs() < 1e-12, "{a}");
        assert_eq!(attenuation(DVec3::ZERO, [0.1, 0.01]), 1.0);
        assert_eq!(attenuation(DVec3::new(0.0, 2.0, 0.0), [0.0, 0.0]), 1.0);
        // The WGSL's guard: past 1e18 the limit, 0; at 1e18 still the formula.
        assert_eq!(attenuation(DVec3::new(2e18, 0.0, 0.0), [0.0, 0.0]), 0.0);
        assert_eq!(attenuation(DVec3::new(1e18, 0.0, 0.0), [0.0, 0.0]), 1.0);
    }

    #[test]
    fn safe_normalize_treats_1e_minus_30_and_below_as_no_direction() {
        // The threshold the WGSL uses: at or below it, no direction.
        assert_eq!(safe_normalize(DVec3::new(1e-30, 0.0, 0.0)), DVec3::ZERO);
        assert_eq!(safe_normalize(DVec3::new(2e-30, 0.0, 0.0)), DVec3::X);
    }

    #[test]
    fn the_vertex_tint_scales_ambient_and_diffuse_but_not_specular() {
        // Head on (N·L = R·V = 1): c = I_a·k_a·t + k_d·t + k_s, per channel.
        let (mut m, mut l) = setup();
        m.ka = DVec3::splat(0.4);
        l.ambient = DVec3::splat(0.5);
        let tint = DVec3::new(0.5, 1.0, 0.25);
        let c = phong_tinted(
            DVec3::ZERO,
            DVec3::Z,
            tint,
            &m,
            &l,
            NormalHandling::Renormalize,
        );
        let expected = DVec3::splat(0.5 * 0.4) * tint + tint + DVec3::ONE;
        assert!(
            (c - expected).abs().max_element() < 1e-12,
            "{c} vs {expected}"
        );
    }

    #[test]
    fn blinn_phong_raises_the_half_vector_cosine() {
        // Eye on the normal, light 40° off it: H lies 20° off N, so
        // N·H = cos 20° (Phong's R·V would be cos 40°).
        let (mut m, mut l) = setup();
        m.kd = DVec3::ZERO;
        m.shininess = 8.0;
        m.specular = Lobe::Blinn;
        let a = 40f64.to_radians();
        l.lights = vec![RefLight::Directional {
            direction: DVec3::new(a.sin(), 0.0, a.cos()),
            color: DVec3::ONE,
        }];
        let c = phong(DVec3::ZERO, DVec3::Z, &m, &l, NormalHandling::Renormalize);
        let expected = (a / 2.0).cos().powi(8);
        assert!((c.x - expected).abs() < 1e-12, "{} vs {expected}", c.x);
        m.specular = Lobe::Phong;
        let c = phong(DVec3::ZERO, DVec3::Z, &m, &l, NormalHandling::Renormalize);
        assert!((c.x - a.cos().powi(8)).abs() < 1e-12, "{}", c.x);
    }

    #[test]
    fn term_letters_round_trip_and_refuse_repeats() {
        for bits in 0..8u8 {
            let t = Terms {
                ambient: bits & 1 != 0,
                diffuse: bits & 2 != 0,
                specular: bits & 4 != 0,
            };
            assert_eq!(Terms::from_letters(&t.letters()), Some(t), "{bits}");
        }
        assert_eq!(
            Terms::from_letters("SA").map(Terms::letters).as_deref(),
            Some("AS")
        );
        for bad in ["AAA", "AA", "ADSA", "X", "ads", "A D"] {
            assert_eq!(Terms::from_letters(bad), None, "{bad}");
        }
    }

    #[test]
    fn blinn_phong_has_no_half_vector_when_the_light_faces_the_eye() {
        // L = −V: L + V is zero, so N·H is 0, not NaN, for every n.
        let n = DVec3::new(0.0, 0.6, 0.8);
        let l = DVec3::new(0.0, 0.0, 1.0);
        let n_dot_l = n.dot(l);
        // N·H = 0: x^0 = 1 by convention, and 0^16 = 0, never a NaN.
        assert_eq!(Lobe::Blinn.eval(n, -l, l, n_dot_l, 0.0), 1.0);
        assert_eq!(Lobe::Blinn.eval(n, -l, l, n_dot_l, 16.0), 0.0);
    }
}
