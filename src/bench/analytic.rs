//! The f64 reference of the *analytic* surface (the exact sphere or torus the
//! meshes approximate), ray-cast per pixel centre: what every tessellation and
//! scheme is measured against in the benchmark.

use glam::{DVec2, DVec3, DVec4};

use crate::metric::CoverageImage;
use crate::model::{self, NormalHandling};
use crate::scene::{ModelChoice, Scene};

/// An analytic surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// A sphere at the origin.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// An axis-aligned ellipsoid at the origin (a sphere under non-uniform scale).
    Ellipsoid {
        /// Semi-axes.
        radii: DVec3,
    },
    /// A torus around the Z axis (the ring in the XY plane, as three.js builds it).
    Torus {
        /// Ring radius.
        radius: f64,
        /// Tube radius.
        tube: f64,
    },
}

impl Surface {
    /// The surface a built-in model approximates (all of them have radius 10);
    /// `None` for an imported mesh.
    pub fn of(model: ModelChoice) -> Option<Surface> {
        match model {
            ModelChoice::Sphere { .. } => Some(Surface::Sphere { radius: 10.0 }),
            ModelChoice::SeedTorus | ModelChoice::Torus { .. } => Some(Surface::Torus {
                radius: 10.0,
                tube: 3.0,
            }),
            ModelChoice::Imported => None,
        }
    }

    fn distance(&self, p: DVec3) -> f64 {
        match *self {
            Surface::Sphere { radius } => p.length() - radius,
            Surface::Torus { radius, tube } => {
                DVec2::new(p.truncate().length() - radius, p.z).length() - tube
            }
            // Not a true distance; the ellipsoid is intersected in closed form instead.
            Surface::Ellipsoid { radii } => (p / radii).length() - 1.0,
        }
    }

    fn normal(&self, p: DVec3) -> DVec3 {
        match *self {
            Surface::Sphere { .. } => p.normalize(),
            Surface::Ellipsoid { radii } => (p / (radii * radii)).normalize(),
            Surface::Torus { radius, .. } => {
                let ring = p.truncate().normalize_or_zero() * radius;
                (p - ring.extend(0.0)).normalize()
            }
        }
    }

    fn bounding_radius(&self) -> f64 {
        match *self {
            Surface::Sphere { radius } => radius,
            Surface::Torus { radius, tube } => radius + tube,
            Surface::Ellipsoid { radii } => radii.max_element(),
        }
    }

    /// First hit of the ray o + t·d (d unit length): exact for the sphere,
    /// sphere tracing on the exact distance function for the torus.
    fn intersect(&self, o: DVec3, d: DVec3) -> Option<DVec3> {
        if let Surface::Ellipsoid { radii } = *self {
            // In the space where the ellipsoid is the unit sphere.
            let (o2, d2) = (o / radii, d / radii);
            let (a, b, c) = (d2.dot(d2), o2.dot(d2), o2.dot(o2) - 1.0);
            let disc = b * b - a * c;
            if disc < 0.0 {
                return None;
            }
            let t = (-b - disc.sqrt()) / a;
            return (t > 0.0).then(|| o + d * t);
        }
        // Both surfaces lie inside their bounding sphere: start the march there.
        let b = o.dot(d);
        let r = self.bounding_radius();
        let disc = b * b - (o.length_squared() - r * r);
        if disc < 0.0 {
            return None;
        }
        let (t0, t1) = (-b - disc.sqrt(), -b + disc.sqrt());
        if let Surface::Sphere { .. } = self {
            return (t0 > 0.0).then(|| o + d * t0);
        }
        let mut t = t0.max(0.0);
        for _ in 0..1000 {
            let p = o + d * t;
            let dist = self.distance(p);
            // 1e-9 of the scene's size: far below a pixel's footprint.
            if dist < 1e-9 {
                return Some(p);
            }
            t += dist;
            if t > t1 {
                return None;
            }
        }
        None
    }
}

/// Per pixel: the analytic surface point and its exact normal.
pub struct AnalyticHits {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major from the top.
    pub hits: Vec<Option<(DVec3, DVec3)>>,
}

/// Ray-casts `surface` through each pixel centre of `scene`'s camera (the
/// object transform is taken to be the identity, as in the benchmark scenes).
pub fn cast(surface: Surface, scene: &Scene, width: u32, height: u32) -> AnalyticHits {
    let aspect = width as f32 / height as f32;
    let world_from_clip = (scene.camera.clip_from_view(aspect) * scene.camera.view_from_world())
        .as_dmat4()
        .inverse();
    let eye = scene.camera.eye.as_dvec3();
    let mut hits = Vec::with_capacity((width * height) as usize);
    for py in 0..height {
        for px in 0..width {
            let ndc_x = (px as f64 + 0.5) / width as f64 * 2.0 - 1.0;
            let ndc_y = 1.0 - (py as f64 + 0.5) / height as f64 * 2.0;
            let far: DVec4 = world_from_clip * DVec4::new(ndc_x, ndc_y, 1.0, 1.0);
            let d = (far.truncate() / far.w - eye).normalize();
            hits.push(surface.intersect(eye, d).map(|p| (p, surface.normal(p))));
        }
    }
    AnalyticHits {
        width,
        height,
        hits,
    }
}

impl AnalyticHits {
    /// The reference display colours of the scene's material and lighting.
    pub fn shade(&self, scene: &Scene) -> CoverageImage {
        let (m, l) = (scene.reference_material(), scene.reference_lighting());
        self.hits
            .iter()
            .map(|h| {
                h.map(|(p, n)| {
                    model::display(model::phong(p, n, &m, &l, NormalHandling::Renormalize))
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torus_march_lands_on_the_surface_with_outward_normals() {
        let s = Surface::of(ModelChoice::SeedTorus).unwrap();
        let o = DVec3::new(0.0, 0.0, 25.0);
        // Straight down onto the tube's top at x = 10.
        let d = (DVec3::new(10.0, 0.0, 3.0) - o).normalize();
        let p = s.intersect(o, d).expect("hit");
        assert!((p - DVec3::new(10.0, 0.0, 3.0)).length() < 1e-6, "{p}");
        assert!((s.normal(p) - DVec3::Z).length() < 1e-6);
        // Through the hole: no hit.
        assert!(s.intersect(o, DVec3::NEG_Z).is_none());
    }
}
