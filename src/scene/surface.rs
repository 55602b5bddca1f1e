//! Analytic surfaces: the exact shapes the procedural meshes approximate, in
//! f64. Whoever builds a scene's mesh says which surface (if any) it stands for.

use glam::{DVec2, DVec3};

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
    /// Signed distance (for the torus, exact; for the ellipsoid, not a true distance).
    pub fn distance(&self, p: DVec3) -> f64 {
        match *self {
            Surface::Sphere { radius } => p.length() - radius,
            Surface::Torus { radius, tube } => {
                DVec2::new(p.truncate().length() - radius, p.z).length() - tube
            }
            // Not a true distance; the ellipsoid is intersected in closed form instead.
            Surface::Ellipsoid { radii } => (p / radii).length() - 1.0,
        }
    }

    /// The outward unit normal at a point on the surface.
    pub fn normal(&self, p: DVec3) -> DVec3 {
        match *self {
            Surface::Sphere { .. } => p.normalize(),
            Surface::Ellipsoid { radii } => (p / (radii * radii)).normalize(),
            Surface::Torus { radius, .. } => {
                let ring = p.truncate().normalize_or_zero() * radius;
                (p - ring.extend(0.0)).normalize()
            }
        }
    }

    /// The radius of a sphere at the origin that holds the surface.
    pub fn bounding_radius(&self) -> f64 {
        match *self {
            Surface::Sphere { radius } => radius,
            Surface::Torus { radius, tube } => radius + tube,
            Surface::Ellipsoid { radii } => radii.max_element(),
        }
    }

    /// First hit of the ray o + t·d (d unit length): exact for the sphere,
    /// sphere tracing on the exact distance function for the torus.
    pub fn intersect(&self, o: DVec3, d: DVec3) -> Option<DVec3> {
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
