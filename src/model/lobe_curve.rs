//! A lobe as a curve: its factor for outgoing directions in the plane of
//! L and N, what the probe's lobe plot draws. The points are the f64
//! lobe's own ([`super::Lobe::eval`]) at those directions.

use glam::DVec3;

use super::Lobe;

/// The plane of N and L: N, and the unit tangent towards L (any tangent
/// where L is along N).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LobePlane {
    /// The unit normal.
    pub n: DVec3,
    /// The unit tangent in the plane, on L's side.
    pub t: DVec3,
    /// The unit direction towards the light.
    pub l: DVec3,
}

impl LobePlane {
    /// The plane of unit `n` and `l`.
    pub fn new(n: DVec3, l: DVec3) -> Self {
        let n = n.normalize_or(DVec3::Z);
        let l = l.normalize_or(n);
        let t = (l - n * n.dot(l)).normalize_or(n.any_orthonormal_vector());
        LobePlane { n, t, l }
    }

    /// The seed's light at 45° over a flat surface: what the plot shows before a probe.
    pub fn seed_at_45() -> Self {
        let s = std::f64::consts::FRAC_1_SQRT_2;
        Self::new(DVec3::Z, DVec3::new(-s, 0.0, s))
    }

    /// The outgoing direction at `theta` radians from N, positive towards L.
    pub fn direction(&self, theta: f64) -> DVec3 {
        self.n * theta.cos() + self.t * theta.sin()
    }

    /// `v`'s angle from N in this plane (its out-of-plane part dropped).
    pub fn angle_of(&self, v: DVec3) -> f64 {
        v.dot(self.t).atan2(v.dot(self.n))
    }

    /// The lobe's factor (what k_s·I_p multiplies) at each angle: the
    /// f64 lobe with V the outgoing direction, 0 where N·L ≤ 0 (the gate).
    pub fn curve(&self, lobe: Lobe, shininess: f64, thetas: &[f64]) -> Vec<[f64; 2]> {
        let n_dot_l = self.n.dot(self.l);
        thetas
            .iter()
            .map(|&th| {
                let f = if n_dot_l > 0.0 {
                    lobe.eval(self.n, self.direction(th), self.l, n_dot_l, shininess)
                } else {
                    0.0
                };
                [th, f]
            })
            .collect()
    }
}

/// `count` angles evenly from −90° to 90°, in radians.
pub fn angles(count: usize) -> Vec<f64> {
    let half = std::f64::consts::FRAC_PI_2;
    (0..count)
        .map(|i| -half + 2.0 * half * i as f64 / (count.max(2) - 1) as f64)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against closed forms in the plane, independent of the lobe files.
    /// Angles are from N, positive towards L; L is at θ_L. R mirrors L to
    /// −θ_L, so R·ω = cos(θ + θ_L); H bisects L and ω, at (θ + θ_L)/2, so
    /// N·H = cos((θ + θ_L)/2).
    #[test]
    fn the_curve_is_each_lobe_s_closed_form_in_the_plane() {
        let theta_l = 30f64.to_radians();
        let p = LobePlane::new(DVec3::Z, DVec3::new(theta_l.sin(), 0.0, theta_l.cos()));
        let n = 16.0;
        let thetas = angles(91);
        let pow = |c: f64| c.max(0.0).powf(n);
        type Form<'a> = Box<dyn Fn(f64) -> f64 + 'a>;
        let cases: [(Lobe, Form); 4] = [
            (Lobe::Phong, Box::new(|th: f64| pow((th + theta_l).cos()))),
            (
                Lobe::Blinn,
                Box::new(|th: f64| pow(((th + theta_l) / 2.0).cos())),
            ),
            (
                Lobe::PhongNormalized,
                Box::new(|th: f64| (n + 2.0) / 2.0 * pow((th + theta_l).cos()) * theta_l.cos()),
            ),
            (
                Lobe::BlinnNormalized,
                Box::new(|th: f64| {
                    (n + 8.0) / 8.0 * pow(((th + theta_l) / 2.0).cos()) * theta_l.cos()
                }),
            ),
        ];
        for (lobe, f) in cases {
            for [th, got] in p.curve(lobe, n, &thetas) {
                // f64 through different paths (vectors against angles): 1e-12.
                assert!(
                    (got - f(th)).abs() < 1e-12,
                    "{lobe:?} at {}°: {got} vs {}",
                    th.to_degrees(),
                    f(th)
                );
            }
        }
    }

    #[test]
    fn phong_s_lobe_peaks_at_the_mirror_direction() {
        let p = LobePlane::seed_at_45();
        let curve = p.curve(Lobe::Phong, 16.0, &angles(181));
        let peak = curve
            .iter()
            .fold([0.0, f64::MIN], |a, c| if c[1] > a[1] { *c } else { a });
        // L is 45° on its side; R mirrors it to −45°.
        assert!((peak[0].to_degrees() + 45.0).abs() < 1.01, "{peak:?}");
        assert!((peak[1] - 1.0).abs() < 1e-9);
    }
}
