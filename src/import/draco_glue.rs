//! `KHR_draco_mesh_compression` inside a file: which primitives are Draco,
//! their streams decoded once ([`super::draco`]) into the accessor caches.

use super::*;

/// One primitive's `KHR_draco_mesh_compression` object, checked.
pub(super) fn draco_primitive(
    mesh: usize,
    prim: usize,
    ext: &serde_json::Value,
    views: &[serde_json::Value],
) -> Result<super::draco::Primitive, Invalid> {
    let bad = |what: &str| {
        Invalid(format!(
            "mesh {mesh}, primitive {prim}: KHR_draco_mesh_compression {what}"
        ))
    };
    let view = ext
        .get("bufferView")
        .and_then(|v| v.as_u64())
        .ok_or_else(|| bad("has no bufferView"))?;
    let attributes = ext
        .get("attributes")
        .and_then(|a| a.as_object())
        .ok_or_else(|| bad("has no attributes"))?
        .iter()
        .map(|(name, id)| {
            let id = id.as_u64().and_then(|i| u32::try_from(i).ok());
            Ok((
                name.clone(),
                id.ok_or_else(|| bad(&format!("gives {name} no attribute id")))?,
            ))
        })
        .collect::<Result<_, Invalid>>()?;
    let view = usize::try_from(view).map_err(|_| bad("names no view"))?;
    let v = views
        .get(view)
        .ok_or_else(|| bad(&format!("names view {view}, which does not exist")))?;
    let num = |k: &str| v.get(k).and_then(|x| x.as_u64());
    let bytes = (
        num("buffer")
            .unwrap_or(u64::MAX)
            .try_into()
            .unwrap_or(usize::MAX),
        num("byteOffset").unwrap_or(0),
        num("byteLength").unwrap_or(0),
    );
    Ok(super::draco::Primitive {
        view,
        bytes,
        attributes,
    })
}

/// Decodes a `KHR_draco_mesh_compression` primitive's stream (once per
/// load) into the accessor caches, so the primitive then reads as any
/// other. The stream may hold no more points and triangles than the
/// primitive's accessors declare, which the budget counted.
pub(super) fn decode_draco(
    prim: &gltf::Primitive,
    mesh: usize,
    buffers: &[Bytes],
    decoded: &mut Decoded,
    invalid: &dyn Fn(String) -> LoadError,
) -> Result<(), LoadError> {
    use gltf::Semantic as S;
    let Some(d) = decoded.draco.get(&(mesh, prim.index())) else {
        return Ok(());
    };
    if !decoded.draco_done.insert((mesh, prim.index())) {
        return Ok(()); // Decoded for another instance of this mesh.
    }
    let (Some(position), Some(index)) = (prim.get(&S::Positions), prim.indices()) else {
        return Err(invalid(
            "a Draco primitive needs POSITION and indices accessors".into(),
        ));
    };
    if prim.mode() != gltf::mesh::Mode::Triangles {
        return Err(invalid(format!(
            "a Draco primitive must be TRIANGLES (Draco decodes a triangle list), not {:?}",
            prim.mode()
        )));
    }
    let (buffer, offset, length) = d.bytes;
    let bytes = buffers
        .get(buffer)
        .and_then(|b| {
            let start = usize::try_from(offset).ok()?;
            b.get(start..start.checked_add(usize::try_from(length).ok()?)?)
        })
        .ok_or_else(|| invalid(format!("buffer view {} lies outside its buffer", d.view)))?;
    let points = position.count();
    let mut wanted = Vec::new();
    let mut targets = Vec::new();
    for (semantic, accessor) in prim.attributes() {
        let Some(n) = draco_name(&semantic) else {
            continue;
        };
        // The accessor's shape, which the stream's attribute must match.
        let components = accessor.dimensions().multiplicity();
        if matches!(semantic, S::TexCoords(_)) && components != 2 {
            return Err(invalid(format!(
                "{n} accessor {} is {:?}; glTF requires VEC2",
                accessor.index(),
                accessor.dimensions()
            )));
        }
        if accessor.count() != points {
            return Err(invalid(format!(
                "{n} accessor {} has {} elements, but POSITION has {points}",
                accessor.index(),
                accessor.count()
            )));
        }
        if let Some((_, id)) = d.attributes.iter().find(|(a, _)| *a == n) {
            wanted.push((n, *id, components));
            targets.push((semantic, accessor.index(), components));
        }
    }
    let counts = (points as u64, index.count() as u64 / 3);
    let out = super::draco::decode(bytes, &wanted, counts, draco_bytes(prim, d))
        .map_err(|e| invalid(format!("KHR_draco_mesh_compression: {e}")))?;
    if out.indices.len() != index.count() {
        return Err(invalid(format!(
            "its Draco stream holds {} indices, but its indices accessor declares {}",
            out.indices.len(),
            index.count()
        )));
    }
    for ((semantic, accessor, components), (n, values)) in targets.into_iter().zip(out.attributes) {
        if values.iter().any(|v| !v.is_finite()) {
            return Err(invalid(format!("its Draco {n} holds NaN or Inf")));
        }
        // POSITION and NORMAL are Vec3 and TEXCOORD_n Vec2
        // (check_attribute_types), COLOR_0 Vec3 or Vec4 (alpha unused).
        match semantic {
            S::Positions | S::Normals => {
                let v = values.chunks_exact(3).map(Vec3::from_slice).collect();
                decoded.vec3.insert(accessor, Arc::new(v));
            }
            S::Colors(_) => {
                let v = values
                    .chunks_exact(components)
                    .map(Vec3::from_slice)
                    .collect();
                decoded.colors.insert(accessor, Arc::new(v));
            }
            _ => {
                let v = values
                    .chunks_exact(components)
                    .map(Vec2::from_slice)
                    .collect();
                decoded.vec2.insert(accessor, Arc::new(v));
            }
        }
    }
    decoded.indices.insert(index.index(), Arc::new(out.indices));
    Ok(())
}

/// The glTF attribute names phong-lab reads from a Draco stream.
pub(super) fn draco_name(s: &gltf::Semantic) -> Option<String> {
    use gltf::Semantic as S;
    match s {
        S::Positions => Some("POSITION".to_string()),
        S::Normals => Some("NORMAL".to_string()),
        S::Colors(0) => Some("COLOR_0".to_string()),
        S::TexCoords(n) => Some(format!("TEXCOORD_{n}")),
        _ => None,
    }
}

/// The bytes a Draco primitive's stream decodes to, as its accessors
/// declare them (every attribute the stream holds, in its declared type,
/// and the indices as u32): the ceiling given to the decoder, and what the
/// budget counts for the decoder's own copy.
pub(super) fn draco_bytes(prim: &gltf::Primitive, d: &super::draco::Primitive) -> u64 {
    let attributes: u64 = prim
        .attributes()
        .filter(|(s, _)| d.attributes.iter().any(|(n, _)| *n == s.to_string()))
        .map(|(_, a)| (a.count() as u64).saturating_mul(a.size() as u64))
        .fold(0, u64::saturating_add);
    let indices = prim.indices().map_or(0, |a| a.count() as u64 * 4);
    attributes.saturating_add(indices)
}
