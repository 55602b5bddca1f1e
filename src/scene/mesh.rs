//! Triangle meshes and the procedural models.

use glam::Vec3;
use std::f32::consts::{PI, TAU};
use std::sync::Arc;

use super::texture::Texture;

/// An indexed triangle mesh with one normal per vertex. Front faces wind
/// counter-clockwise, as in three.js and glTF.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals, one per position. Not necessarily unit length.
    pub normals: Vec<Vec3>,
    /// Optional per-vertex colours (glTF `COLOR_0`), multiplying k_a and k_d.
    pub colors: Option<Vec<Vec3>>,
    /// Optional per-vertex texture coordinates (u, v, w) for [`Mesh::texture`]:
    /// `KHR_texture_transform` already applied, and w = 1 where the vertex's
    /// material samples the texture, 0 where it does not (a primitive of
    /// another material), so the fragment takes `mix(1, texel, w)`.
    pub uvs: Option<Vec<Vec3>>,
    /// The base-colour texture the coordinates address.
    pub texture: Option<Arc<Texture>>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
    /// The first of the triangles whose material is double-sided (glTF's
    /// `doubleSided`): they are kept last, so that they draw as one range
    /// with culling off. `None`: every triangle is single-sided.
    pub double_sided_from: Option<usize>,
}

impl Mesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The triangle where the double-sided ones begin (the triangle count
    /// when there are none): triangles below it cull their back faces.
    pub fn double_sided_start(&self) -> usize {
        self.double_sided_from
            .unwrap_or(usize::MAX)
            .min(self.triangle_count())
    }

    /// The vertices of triangle `t`.
    pub fn triangle(&self, t: usize) -> [u32; 3] {
        [
            self.indices[3 * t],
            self.indices[3 * t + 1],
            self.indices[3 * t + 2],
        ]
    }

    /// three.js `TorusGeometry(radius, tube, radial_segments, tubular_segments)`
    /// with the full arc: the same vertices, normals and index order.
    ///
    /// The ring lies in the XY plane; normals point away from the tube's centre circle.
    pub fn torus(radius: f32, tube: f32, radial_segments: u32, tubular_segments: u32) -> Mesh {
        let mut mesh = Mesh::default();
        for j in 0..=radial_segments {
            for i in 0..=tubular_segments {
                let u = i as f32 / tubular_segments as f32 * TAU;
                let v = j as f32 / radial_segments as f32 * TAU;
                let p = Vec3::new(
                    (radius + tube * v.cos()) * u.cos(),
                    (radius + tube * v.cos()) * u.sin(),
                    tube * v.sin(),
                );
                let centre = Vec3::new(radius * u.cos(), radius * u.sin(), 0.0);
                mesh.positions.push(p);
                mesh.normals.push((p - centre).normalize());
            }
        }
        let row = tubular_segments + 1;
        for j in 1..=radial_segments {
            for i in 1..=tubular_segments {
                let a = row * j + i - 1;
                let b = row * (j - 1) + i - 1;
                let c = row * (j - 1) + i;
                let d = row * j + i;
                mesh.indices.extend_from_slice(&[a, b, d, b, c, d]);
            }
        }
        mesh
    }

    /// three.js `SphereGeometry(radius, width_segments, height_segments)`: a UV
    /// sphere with the poles on ±Y and no degenerate pole triangles.
    pub fn uv_sphere(radius: f32, width_segments: u32, height_segments: u32) -> Mesh {
        let mut mesh = Mesh::default();
        let mut grid = Vec::new();
        for iy in 0..=height_segments {
            let v = iy as f32 / height_segments as f32;
            let mut row = Vec::new();
            for ix in 0..=width_segments {
                let u = ix as f32 / width_segments as f32;
                let n = Vec3::new(
                    -(u * TAU).cos() * (v * PI).sin(),
                    (v * PI).cos(),
                    (u * TAU).sin() * (v * PI).sin(),
                );
                row.push(mesh.positions.len() as u32);
                mesh.positions.push(n * radius);
                mesh.normals.push(n);
            }
            grid.push(row);
        }
        for iy in 0..height_segments as usize {
            for ix in 0..width_segments as usize {
                let a = grid[iy][ix + 1];
                let b = grid[iy][ix];
                let c = grid[iy + 1][ix];
                let d = grid[iy + 1][ix + 1];
                if iy != 0 {
                    mesh.indices.extend_from_slice(&[a, b, d]);
                }
                if iy != height_segments as usize - 1 {
                    mesh.indices.extend_from_slice(&[b, c, d]);
                }
            }
        }
        mesh
    }

    /// A square in the XY plane, side `size`, centred on the origin, facing +Z,
    /// with `segments` × `segments` quads.
    pub fn plane(size: f32, segments: u32) -> Mesh {
        let mut mesh = Mesh::default();
        let n = segments.max(1);
        for j in 0..=n {
            for i in 0..=n {
                let (u, v) = (i as f32 / n as f32 - 0.5, j as f32 / n as f32 - 0.5);
                mesh.positions.push(Vec3::new(u * size, v * size, 0.0));
                mesh.normals.push(Vec3::Z);
            }
        }
        for j in 0..n {
            for i in 0..n {
                let a = j * (n + 1) + i;
                let (b, c, d) = (a + 1, a + n + 2, a + n + 1);
                mesh.indices.extend_from_slice(&[a, b, c, a, c, d]);
            }
        }
        mesh
    }

    /// The same triangles, unindexed, each vertex carrying its triangle's
    /// geometric normal: the input of flat shading.
    pub fn flattened(&self) -> Mesh {
        let mut out = Mesh {
            colors: self.colors.as_ref().map(|_| Vec::new()),
            uvs: self.uvs.as_ref().map(|_| Vec::new()),
            texture: self.texture.clone(),
            double_sided_from: self.double_sided_from,
            ..Mesh::default()
        };
        for t in 0..self.triangle_count() {
            let tri = self.triangle(t);
            if let (Some(src), Some(dst)) = (&self.colors, &mut out.colors) {
                dst.extend(tri.map(|i| src[i as usize]));
            }
            if let (Some(src), Some(dst)) = (&self.uvs, &mut out.uvs) {
                dst.extend(tri.map(|i| src[i as usize]));
            }
            let [a, b, c] = tri.map(|i| self.positions[i as usize]);
            // A zero-area triangle gets a zero normal; the shader's guard treats
            // it as "no direction" (ambient only) instead of dividing by zero.
            let n = (b - a).cross(c - a).normalize_or_zero();
            for p in [a, b, c] {
                out.indices.push(out.positions.len() as u32);
                out.positions.push(p);
                out.normals.push(n);
            }
        }
        out
    }

    /// Whether the mesh can be textured: it has a texture and a coordinate per vertex.
    pub fn is_textured(&self) -> bool {
        self.texture.is_some()
            && self
                .uvs
                .as_ref()
                .is_some_and(|u| u.len() == self.positions.len())
    }

    /// Axis-aligned bounds (min, max); `None` for an empty mesh.
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let first = *self.positions.first()?;
        Some(
            self.positions
                .iter()
                .fold((first, first), |(lo, hi), &p| (lo.min(p), hi.max(p))),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_torus_matches_three_js_counts_and_layout() {
        use crate::scene::seed;
        let m = Mesh::torus(
            seed::TORUS_RADIUS,
            seed::TORUS_TUBE,
            seed::TORUS_RADIAL,
            seed::TORUS_TUBULAR,
        );
        // three.js: (radial+1)(tubular+1) vertices, 2·radial·tubular triangles.
        assert_eq!(m.positions.len(), 17 * 26);
        assert_eq!(m.triangle_count(), 16 * 25 * 2);
        // The first vertex is at u = v = 0: (radius + tube, 0, 0), normal +X.
        assert!((m.positions[0] - Vec3::new(13.0, 0.0, 0.0)).length() < 1e-5);
        assert!((m.normals[0] - Vec3::X).length() < 1e-6);
        // three.js's first face is (a, b, d) with a = 26, b = 0, d = 27.
        assert_eq!(&m.indices[..6], &[26, 0, 27, 0, 1, 27]);
        // Counter-clockwise front faces: the geometric normal agrees with the vertex normals.
        for t in 0..m.triangle_count() {
            let [a, b, c] = m.triangle(t).map(|i| i as usize);
            let g = (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
            assert!(
                g.dot(m.normals[a] + m.normals[b] + m.normals[c]) > 0.0,
                "triangle {t}"
            );
        }
    }

    #[test]
    fn uv_sphere_winds_outwards_and_skips_pole_slivers() {
        let m = Mesh::uv_sphere(1.0, 8, 4);
        assert_eq!(m.triangle_count(), 8 * 4 * 2 - 2 * 8);
        for t in 0..m.triangle_count() {
            let [a, b, c] = m.triangle(t).map(|i| i as usize);
            let g = (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
            assert!(g.length() > 0.0, "degenerate triangle {t}");
            assert!(
                g.dot(m.positions[a] + m.positions[b] + m.positions[c]) > 0.0,
                "triangle {t}"
            );
        }
    }
}
