//! Operations on a loaded mesh.

use std::hash::Hash;

use super::*;

/// Welds vertices at equal positions and gives them area-weighted normals
/// (the panel's "smooth normals"). Colours of welded vertices are averaged.
///
/// In a textured mesh only vertices with equal texture coordinates too are
/// welded, so a UV seam keeps both its vertices and the texture does not
/// tear; the normal is still summed over every triangle at the position, so
/// the shading has no crease at the seam either.
///
/// Linear time (expected: hash tables with std's randomly keyed hasher, so
/// no file can choose colliding keys), and at most [`smooth_cost`] bytes.
pub fn smooth_normals(mesh: &Mesh) -> Mesh {
    let bits = |v: Vec3| v.to_array().map(f32::to_bits);
    let n = mesh.positions.len();
    // Each input vertex's output vertex, and each output vertex's first input.
    let (remap, first) = match &mesh.uvs {
        Some(uvs) => weld(n, |i| (bits(mesh.positions[i]), bits(uvs[i]))),
        None => weld(n, |i| bits(mesh.positions[i])),
    };
    // Each output vertex's position group: the vertices its normal sums over.
    let (group, groups) = match &mesh.uvs {
        Some(_) => {
            let (by_position, positions) = weld(n, |i| bits(mesh.positions[i]));
            let group: Vec<u32> = first.iter().map(|&i| by_position[i as usize]).collect();
            (group, positions.len())
        }
        None => ((0..first.len() as u32).collect(), first.len()),
    };
    let pick = |v: &[Vec3]| first.iter().map(|&i| v[i as usize]).collect::<Vec<_>>();
    let positions = pick(&mesh.positions);
    let indices: Vec<u32> = mesh.indices.iter().map(|&i| remap[i as usize]).collect();
    let mut normal_sums = vec![Vec3::ZERO; groups];
    for t in indices.chunks_exact(3) {
        let [pa, pb, pc] = [t[0], t[1], t[2]].map(|v| positions[v as usize]);
        // The cross product's length is twice the area: area weighting for free.
        let n = (pb - pa).cross(pc - pa);
        for &v in t {
            normal_sums[group[v as usize] as usize] += n;
        }
    }
    Mesh {
        normals: group
            .iter()
            .map(|&g| normal_sums[g as usize].normalize_or_zero())
            .collect(),
        colors: mesh
            .colors
            .as_ref()
            .map(|c| average(c, &remap, first.len())),
        uvs: mesh.uvs.as_deref().map(pick),
        texture: mesh.texture.clone(),
        positions,
        indices,
        double_sided_from: mesh.double_sided_from,
    }
}

/// Vertices `0..n` welded by `key`: each one's output vertex, and each
/// output vertex's first input (in input order). The table is sized for
/// `n` keys at once, so it never grows ([`smooth_cost`] counts it so).
fn weld<K: Hash + Eq>(n: usize, key: impl Fn(usize) -> K) -> (Vec<u32>, Vec<u32>) {
    let mut index_of: HashMap<K, u32> = HashMap::with_capacity(n);
    let mut first = Vec::with_capacity(n);
    let remap = (0..n)
        .map(|i| {
            *index_of.entry(key(i)).or_insert_with(|| {
                first.push(i as u32);
                (first.len() - 1) as u32
            })
        })
        .collect();
    (remap, first)
}

/// The mean of the values `remap` sends to each of `count` outputs.
fn average(values: &[Vec3], remap: &[u32], count: usize) -> Vec<Vec3> {
    let mut sums = vec![(Vec3::ZERO, 0.0f32); count];
    for (v, &j) in values.iter().zip(remap) {
        sums[j as usize].0 += *v;
        sums[j as usize].1 += 1.0;
    }
    sums.iter()
        .map(|(s, k)| if *k > 0.0 { *s / *k } else { Vec3::ONE })
        .collect()
}

/// Bytes of a std `HashMap` made `with_capacity(n)` of `entry`-byte
/// entries (hashbrown's layout): a power-of-two bucket count of at least
/// 8/7 the capacity, each bucket an entry and a control byte, and 16
/// control bytes more.
fn table_bytes(n: u64, entry: u64) -> u64 {
    let buckets = (n.saturating_mul(8) / 7 + 1).max(4).next_power_of_two();
    buckets.saturating_mul(entry + 1).saturating_add(16)
}

/// What [`smooth_normals`] allocates for `mesh`, from its counts alone (as
/// if every vertex stayed apart, which bounds every weld): one welding
/// table at a time (position keys, 12 bytes, or position and texture
/// coordinate keys, 24, each with a u32), its u32 maps (5 a vertex at
/// most), the colour sums (16), the normal sums (12), and the new mesh
/// (12 a vertex for each of position, normal, colour and texture
/// coordinate it has, and 4 an index).
pub fn smooth_cost(mesh: &Mesh) -> u64 {
    let n = mesh.positions.len() as u64;
    let key = if mesh.uvs.is_some() { 24 } else { 12 };
    let per_vertex = 5 * 4
        + 12
        + 24
        + if mesh.colors.is_some() { 16 + 12 } else { 0 }
        + if mesh.uvs.is_some() { 12 } else { 0 };
    table_bytes(n, key + 4)
        .saturating_add(n.saturating_mul(per_vertex))
        .saturating_add(mesh.indices.len() as u64 * 4)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two triangles sharing an edge, the second vertex list repeating the
    /// shared corners (as a file without indices has them).
    fn two_triangles() -> Mesh {
        let p = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
            Vec3::X,
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::Y,
        ];
        Mesh {
            positions: p.to_vec(),
            normals: vec![Vec3::Z; 6],
            colors: Some(vec![
                Vec3::ONE,
                Vec3::ZERO,
                Vec3::ONE,
                Vec3::ONE,
                Vec3::ONE,
                Vec3::ONE,
            ]),
            indices: (0..6).collect(),
            ..Mesh::default()
        }
    }

    #[test]
    fn shared_corners_weld_and_their_normal_sums_both_faces() {
        let s = smooth_normals(&two_triangles());
        assert_eq!(s.positions.len(), 4);
        assert_eq!(s.indices, [0, 1, 2, 1, 3, 2]);
        // Vertex 1 (+x) averages its colours 0 and 1.
        assert_eq!(s.colors.as_ref().map(|c| c[1]), Some(Vec3::splat(0.5)));
        // Corner 0 touches only the first face: its normal is +z.
        assert!((s.normals[0] - Vec3::Z).length() < 1e-6, "{}", s.normals[0]);
        // A shared corner's normal lies between the two faces' normals.
        let second = (Vec3::new(1.0, 1.0, 1.0) - Vec3::X)
            .cross(Vec3::Y - Vec3::X)
            .normalize();
        let shared = s.normals[1];
        assert!(shared.dot(Vec3::Z) > 0.0 && shared.dot(second) > 0.0);
        assert!(shared.dot(Vec3::Z) < 1.0 - 1e-3, "{shared}");
    }

    #[test]
    fn the_cost_bounds_what_smoothing_allocates_and_is_linear() {
        let mesh = two_triangles();
        // The new mesh alone: 4 vertices of position, normal and colour,
        // and 6 indices; the cost counts 6 vertices, which bounds it.
        assert!(smooth_cost(&mesh) >= 6 * 36 + 6 * 4);
        // Linear in the counts: ten times the vertices, at most ten times
        // the cost plus one table's rounding up to a power of two (×2).
        let big = |k: usize| Mesh {
            positions: vec![Vec3::ZERO; k],
            indices: vec![0; k],
            ..Mesh::default()
        };
        let (small, large) = (smooth_cost(&big(100_000)), smooth_cost(&big(1_000_000)));
        assert!(large <= 20 * small, "{small} → {large}");
        // hashbrown's buckets for 10⁶ entries: 2²¹ (10⁶ · 8/7 rounded up).
        assert_eq!(table_bytes(1_000_000, 16), (1 << 21) * 17 + 16);
    }
}
