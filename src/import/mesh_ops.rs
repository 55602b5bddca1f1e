//! Operations on a loaded mesh.

use super::*;

/// Welds vertices at equal positions and gives them area-weighted normals
/// (the panel's "smooth normals"). Colours of welded vertices are averaged.
///
/// In a textured mesh only vertices with equal texture coordinates too are
/// welded, so a UV seam keeps both its vertices and the texture does not
/// tear; the normal is still summed over every triangle at the position, so
/// the shading has no crease at the seam either.
pub fn smooth_normals(mesh: &Mesh) -> Mesh {
    type Bits = [u32; 3];
    let bits = |v: Vec3| v.to_array().map(f32::to_bits);
    let uv_of = |i: usize| mesh.uvs.as_ref().map_or([0; 3], |u| bits(u[i]));
    let mut vertex_of: HashMap<(Bits, Bits), u32> = HashMap::new();
    let mut group_of: HashMap<Bits, u32> = HashMap::new();
    let mut out = Mesh {
        colors: mesh.colors.as_ref().map(|_| Vec::new()),
        uvs: mesh.uvs.as_ref().map(|_| Vec::new()),
        texture: mesh.texture.clone(),
        ..Mesh::default()
    };
    let mut group = Vec::new(); // Per output vertex: its position's group.
    let mut color_sums: Vec<(Vec3, f32)> = Vec::new();
    let mut remap = Vec::with_capacity(mesh.positions.len());
    for (i, p) in mesh.positions.iter().enumerate() {
        let groups = group_of.len() as u32;
        let g = *group_of.entry(bits(*p)).or_insert(groups);
        let j = *vertex_of.entry((bits(*p), uv_of(i))).or_insert_with(|| {
            out.positions.push(*p);
            if let (Some(src), Some(dst)) = (&mesh.uvs, &mut out.uvs) {
                dst.push(src[i]);
            }
            group.push(g);
            color_sums.push((Vec3::ZERO, 0.0));
            (out.positions.len() - 1) as u32
        });
        if let Some(c) = &mesh.colors {
            color_sums[j as usize].0 += c[i];
            color_sums[j as usize].1 += 1.0;
        }
        remap.push(j);
    }
    let mut normal_sums = vec![Vec3::ZERO; group_of.len()];
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [
            remap[t[0] as usize],
            remap[t[1] as usize],
            remap[t[2] as usize],
        ];
        let [pa, pb, pc] = [a, b, c].map(|v| out.positions[v as usize]);
        // The cross product's length is twice the area: area weighting for free.
        let n = (pb - pa).cross(pc - pa);
        for v in [a, b, c] {
            normal_sums[group[v as usize] as usize] += n;
        }
        out.indices.extend_from_slice(&[a, b, c]);
    }
    out.normals = group
        .iter()
        .map(|&g| normal_sums[g as usize].normalize_or_zero())
        .collect();
    if let Some(colors) = &mut out.colors {
        colors.extend(
            color_sums
                .iter()
                .map(|(s, k)| if *k > 0.0 { *s / *k } else { Vec3::ONE }),
        );
    }
    out
}
