//! Morph targets at their default weights (glTF 2.0 §3.7.2.2): the shape a
//! file shows unanimated is its base plus each target's displacements
//! times its weight, the node's own `weights` overriding the mesh's.
//! Animations are not played, so these weights are the only ones applied.

use super::*;

/// The default weights of `node`'s mesh: the node's `weights`, else the
/// mesh's, else none (every weight 0).
pub(super) fn default_weights(node: &gltf::Node, mesh: &gltf::Mesh) -> Vec<f32> {
    node.weights()
        .or(mesh.weights())
        .unwrap_or_default()
        .to_vec()
}

/// The morph targets of `prim` with a nonzero weight in `weights`, each
/// with its weight (a target past the weights' end weighs 0).
pub(super) fn weighted<'a>(
    prim: &gltf::Primitive<'a>,
    weights: &[f32],
) -> Vec<(gltf::mesh::MorphTarget<'a>, f32)> {
    prim.morph_targets()
        .zip(weights.iter().copied())
        .filter(|(_, w)| *w != 0.0)
        .collect()
}

/// The displacement accessors a weighted target is read for: its
/// positions, and its normals where the primitive has normals.
pub(super) fn displacement_accessors<'a>(
    prim: &gltf::Primitive<'a>,
    target: &gltf::mesh::MorphTarget<'a>,
) -> Vec<gltf::Accessor<'a>> {
    let normals = prim.get(&gltf::Semantic::Normals).and(target.normals());
    target.positions().into_iter().chain(normals).collect()
}

/// A displacement accessor as the readers take it: Vec3 of floats, or of
/// bytes or shorts (`KHR_mesh_quantization`); the gltf crate would reach
/// `unreachable!()` or assert on another shape.
fn check_displacement(a: &gltf::Accessor) -> Result<(), Invalid> {
    use gltf::accessor::{DataType as T, Dimensions as D};
    if a.dimensions() == D::Vec3 && a.data_type() != T::U32 {
        return Ok(());
    }
    Err(Invalid(format!(
        "morph target accessor {} is {:?} {:?}; expected a Vec3 of F32, or of I8, U8, I16 or U16",
        a.index(),
        a.data_type(),
        a.dimensions()
    )))
}

/// What applying the default weights to one instance of `prim` holds
/// while it is drawn: a morphed copy of its positions, and of its normals
/// if it has them (12 bytes a vertex each). None if no target is weighted.
pub(super) fn morph_bytes(prim: &gltf::Primitive, weights: &[f32], vertices: u64) -> u64 {
    if weighted(prim, weights).is_empty() {
        return 0;
    }
    let copies = 1 + u64::from(prim.get(&gltf::Semantic::Normals).is_some());
    vertices.saturating_mul(12 * copies)
}

/// `a` at its default shape: each weighted target's displacements added to
/// the positions and normals (each target accessor decoded once per load,
/// as the plan counts it). The result is this instance's own copy.
pub(super) fn morph(
    prim: &gltf::Primitive,
    mut a: Attributes,
    weights: &[f32],
    buffers: &[Bytes],
    decoded: &mut Decoded,
    invalid: &dyn Fn(String) -> LoadError,
) -> Result<Attributes, LoadError> {
    let targets = weighted(prim, weights);
    if targets.is_empty() {
        return Ok(a);
    }
    let mut positions = a.positions.to_vec();
    let mut normals = a.normals.as_ref().map(|n| n.to_vec());
    for (target, w) in &targets {
        if let Some(d) = target.positions() {
            let d = displacements(&d, positions.len(), buffers, decoded, invalid)?;
            add_scaled(&mut positions, &d, *w);
        }
        if let (Some(d), Some(n)) = (target.normals(), normals.as_mut()) {
            let d = displacements(&d, n.len(), buffers, decoded, invalid)?;
            add_scaled(n, &d, *w);
        }
    }
    if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        return Err(invalid(format!(
            "vertex {i} is NaN or Inf at the default morph weights {}",
            weights
                .iter()
                .map(f32::to_string)
                .collect::<Vec<_>>()
                .join(",")
        )));
    }
    a.positions = Arc::new(positions);
    a.normals = normals.map(Arc::new);
    Ok(a)
}

fn add_scaled(values: &mut [Vec3], displacements: &[Vec3], weight: f32) {
    for (v, d) in values.iter_mut().zip(displacements) {
        *v += *d * weight;
    }
}

/// A target's displacement accessor `a`, read once per load, with one
/// element per vertex (`count`).
fn displacements(
    a: &gltf::Accessor,
    count: usize,
    buffers: &[Bytes],
    decoded: &mut Decoded,
    invalid: &dyn Fn(String) -> LoadError,
) -> Result<Arc<Vec<Vec3>>, LoadError> {
    check_displacement(a).map_err(|e| invalid(e.0))?;
    let d = cached(&mut decoded.vec3, a.index(), || read_vec3(a, buffers))
        .ok_or_else(|| invalid(format!("morph target accessor {} can't be read", a.index())))?;
    if d.len() != count {
        return Err(invalid(format!(
            "morph target accessor {} has {} elements, but POSITION has {count}",
            a.index(),
            d.len()
        )));
    }
    if let Some(i) = d.iter().position(|v| !v.is_finite()) {
        return Err(invalid(format!(
            "morph target accessor {}: element {i} is NaN or Inf",
            a.index()
        )));
    }
    Ok(d)
}
