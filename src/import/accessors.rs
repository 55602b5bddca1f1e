//! Accessors and their views checked against their buffers, then read,
//! with `KHR_mesh_quantization`'s integer types dequantized.

use super::*;

/// Every buffer view lies inside its buffer, and every accessor (and sparse
/// part) inside its view: then reading can never overrun.
pub(super) fn check_views_and_accessors(
    doc: &gltf::Document,
    buffers: &[Bytes],
    file: &str,
) -> Result<(), LoadError> {
    let invalid = invalid_in(file);
    for v in doc.views() {
        let len = buffers[v.buffer().index()].len();
        let end = v.offset().checked_add(v.length());
        if end.is_none_or(|e| e > len) {
            return Err(invalid(format!(
                "buffer view {} (offset {}, length {}) overruns buffer {} of {len} bytes",
                v.index(),
                v.offset(),
                v.length(),
                v.buffer().index()
            )));
        }
    }
    let fits = |view: &gltf::buffer::View, offset: usize, count: usize, elem: usize| -> bool {
        if count == 0 {
            return offset <= view.length();
        }
        let stride = view.stride().unwrap_or(elem);
        stride
            .checked_mul(count - 1)
            .and_then(|x| x.checked_add(offset))
            .and_then(|x| x.checked_add(elem))
            .is_some_and(|end| end <= view.length())
    };
    for a in doc.accessors() {
        // glTF requires count ≥ 1 (and sparse.count ≥ 1); gltf 1.4.1's
        // readers compute `count - 1` unchecked, which panics in a build
        // with overflow checks (the bytes fuzzer found it).
        if a.count() == 0 || a.sparse().is_some_and(|s| s.count() == 0) {
            return Err(invalid(format!(
                "accessor {} has a count of 0 (or a sparse count of 0); glTF requires at least 1",
                a.index()
            )));
        }
        // Elements may not overlap: the gltf crate asserts each one's bytes
        // fit in its stride (a stride of 11 for a 12-byte Vec3 panicked in
        // the fuzzer).
        if let Some(view) = a.view()
            && let Some(stride) = view.stride()
            && stride < a.size()
        {
            return Err(invalid(format!(
                "buffer view {} has byteStride {stride}, less than the {} bytes of accessor {}'s elements",
                view.index(),
                a.size(),
                a.index()
            )));
        }
        if let Some(view) = a.view()
            && !fits(&view, a.offset(), a.count(), a.size())
        {
            return Err(invalid(format!(
                "accessor {} ({} elements of {} bytes at offset {}) overruns buffer view {} of {} bytes",
                a.index(),
                a.count(),
                a.size(),
                a.offset(),
                view.index(),
                view.length()
            )));
        }
        if let Some(sparse) = a.sparse() {
            let n = sparse.count();
            if n > a.count() {
                return Err(invalid(format!(
                    "accessor {}: {n} sparse values for {} elements",
                    a.index(),
                    a.count()
                )));
            }
            let iv = sparse.indices().view();
            let isize = sparse.indices().index_type().size();
            if !fits(&iv, sparse.indices().offset(), n, isize) {
                return Err(invalid(format!(
                    "accessor {}: its sparse indices overrun buffer view {}",
                    a.index(),
                    iv.index()
                )));
            }
            let vv = sparse.values().view();
            if !fits(&vv, sparse.values().offset(), n, a.size()) {
                return Err(invalid(format!(
                    "accessor {}: its sparse values overrun buffer view {}",
                    a.index(),
                    vv.index()
                )));
            }
        }
    }
    Ok(())
}

/// The component types and shapes the readers handle: the gltf crate
/// reaches `unreachable!()` on others (found by the fuzzer), so they are
/// refused here with what was expected.
pub(super) fn check_attribute_types(prim: &gltf::Primitive) -> Result<(), Invalid> {
    use gltf::accessor::{DataType as T, Dimensions as D};
    let describe = |a: &gltf::Accessor| {
        format!(
            "accessor {} is {:?} {:?}",
            a.index(),
            a.data_type(),
            a.dimensions()
        )
    };
    // KHR_mesh_quantization: positions in bytes or shorts, normalized or
    // not; normals in normalized signed bytes or shorts.
    if let Some(a) = prim.get(&gltf::Semantic::Positions)
        && !(a.dimensions() == D::Vec3
            && matches!(a.data_type(), T::F32 | T::I8 | T::U8 | T::I16 | T::U16))
    {
        return Err(Invalid(format!(
            "POSITION {}; expected a Vec3 of F32, or of I8, U8, I16 or U16 (KHR_mesh_quantization)",
            describe(&a)
        )));
    }
    if let Some(a) = prim.get(&gltf::Semantic::Normals)
        && !(a.dimensions() == D::Vec3
            && (a.data_type() == T::F32
                || (a.normalized() && matches!(a.data_type(), T::I8 | T::I16))))
    {
        return Err(Invalid(format!(
            "NORMAL {}; expected a Vec3 of F32, or of normalized I8 or I16 (KHR_mesh_quantization)",
            describe(&a)
        )));
    }
    if let Some(a) = prim.get(&gltf::Semantic::Colors(0))
        && !(matches!(a.data_type(), T::U8 | T::U16 | T::F32)
            && matches!(a.dimensions(), D::Vec3 | D::Vec4))
    {
        return Err(Invalid(format!(
            "COLOR_0 {}; expected U8, U16 or F32 in Vec3 or Vec4",
            describe(&a)
        )));
    }
    // The texture coordinates phong-lab reads: Vec2 of F32, or of bytes or
    // shorts (KHR_mesh_quantization). The crate's reader asserts the size
    // (the bytes fuzzer found a Vec3 there).
    if let Some(set) = texture_set(prim)
        && let Some(a) = prim.get(&gltf::Semantic::TexCoords(set))
        && !(a.dimensions() == D::Vec2
            && matches!(a.data_type(), T::F32 | T::I8 | T::U8 | T::I16 | T::U16))
    {
        return Err(Invalid(format!(
            "TEXCOORD_{set} {}; expected a Vec2 of F32, or of I8, U8, I16 or U16 (KHR_mesh_quantization)",
            describe(&a)
        )));
    }
    if let Some(a) = prim.indices()
        && !(matches!(a.data_type(), T::U8 | T::U16 | T::U32) && a.dimensions() == D::Scalar)
    {
        return Err(Invalid(format!(
            "indices {}; expected U8, U16 or U32 Scalar",
            describe(&a)
        )));
    }
    Ok(())
}

/// Where a primitive is drawn: its node's world transform, and the indices
/// that name it in errors.
pub(super) struct Placement {
    pub(super) world: Mat4,
    pub(super) node: usize,
    pub(super) mesh: usize,
    /// The mesh's default morph weights here ([`super::morph::default_weights`]).
    pub(super) weights: Vec<f32>,
}

/// One primitive's attributes, read and checked; shared with every other
/// primitive (or instance) that uses the same accessors.
pub(super) struct Attributes {
    pub(super) positions: Arc<Vec<Vec3>>,
    pub(super) normals: Option<Arc<Vec<Vec3>>>,
    pub(super) colors: Option<Arc<Vec<Vec3>>>,
    pub(super) indices: Arc<Vec<u32>>,
}

/// Accessors decoded so far, by index: each is read once per load, however
/// many primitives or instances use it (the budget counts it once).
#[derive(Default)]
pub(super) struct Decoded {
    pub(super) vec2: HashMap<usize, Arc<Vec<Vec2>>>,
    /// The model's one base-colour texture: the first one a primitive uses.
    pub(super) texture: Option<usize>,
    /// Draco primitives by (mesh, primitive); decoding one fills the
    /// caches above under its accessors' indices.
    pub(super) draco: HashMap<(usize, usize), super::draco::Primitive>,
    /// The Draco primitives decoded so far (once each, however many instances).
    pub(super) draco_done: HashSet<(usize, usize)>,
    pub(super) vec3: HashMap<usize, Arc<Vec<Vec3>>>,
    pub(super) colors: HashMap<usize, Arc<Vec<Vec3>>>,
    pub(super) indices: HashMap<usize, Arc<Vec<u32>>>,
}

/// `read` once for accessor `index`, then from `cache`.
pub(super) fn cached<T>(
    cache: &mut HashMap<usize, Arc<Vec<T>>>,
    index: usize,
    read: impl FnOnce() -> Option<Vec<T>>,
) -> Option<Arc<Vec<T>>> {
    if let Some(v) = cache.get(&index) {
        return Some(v.clone());
    }
    let v = Arc::new(read()?);
    cache.insert(index, v.clone());
    Some(v)
}

/// Reads a primitive's POSITION, NORMAL, COLOR_0 and indices (each accessor
/// once per load), checking that every position is finite, the counts agree
/// and every index is in range.
pub(super) fn read_attributes(
    prim: &gltf::Primitive,
    buffers: &[Bytes],
    decoded: &mut Decoded,
    invalid: &dyn Fn(String) -> LoadError,
) -> Result<Attributes, LoadError> {
    let reader = prim.reader(|b| buffers.get(b.index()).map(|v| &v[..]));
    let accessor = |s: gltf::Semantic| prim.get(&s).map_or(0, |a| a.index());
    let no_position = || invalid("has no POSITION attribute, which glTF requires".into());
    let pos_index = prim
        .get(&gltf::Semantic::Positions)
        .ok_or_else(no_position)?
        .index();
    let fresh = !decoded.vec3.contains_key(&pos_index);
    let position = prim
        .get(&gltf::Semantic::Positions)
        .ok_or_else(no_position)?;
    let positions = cached(&mut decoded.vec3, pos_index, || {
        read_vec3(&position, buffers)
    })
    .ok_or_else(no_position)?;
    let count = positions.len();
    // Checked once, when decoded (a NaN refuses the whole load).
    if fresh && let Some(i) = positions.iter().position(|p| !p.is_finite()) {
        return Err(invalid(format!(
            "POSITION accessor {pos_index}: vertex {i} is NaN or Inf"
        )));
    }
    let check_count = |name: &str, n: usize, acc: usize| {
        if n == count {
            Ok(())
        } else {
            Err(invalid(format!(
                "{name} accessor {acc} has {n} elements, but POSITION has {count}"
            )))
        }
    };
    let normals = match prim.get(&gltf::Semantic::Normals) {
        Some(a) => cached(&mut decoded.vec3, a.index(), || read_vec3(&a, buffers)),
        None => None,
    };
    if let Some(n) = &normals {
        check_count("NORMAL", n.len(), accessor(gltf::Semantic::Normals))?;
    }
    let colors = match prim.get(&gltf::Semantic::Colors(0)) {
        Some(a) => cached(&mut decoded.colors, a.index(), || {
            Some(
                reader
                    .read_colors(0)?
                    .into_rgb_f32()
                    .map(Vec3::from_array)
                    .collect(),
            )
        }),
        None => None,
    };
    if let Some(c) = &colors {
        check_count("COLOR_0", c.len(), accessor(gltf::Semantic::Colors(0)))?;
    }
    let indices = match prim.indices() {
        Some(a) => cached(&mut decoded.indices, a.index(), || {
            Some(reader.read_indices()?.into_u32().collect())
        })
        .unwrap_or_default(),
        None => Arc::new((0..count as u32).collect()),
    };
    // In range of this primitive's POSITION: checked per primitive, as the
    // same indices may serve positions of another length.
    if let Some((k, &i)) = indices
        .iter()
        .enumerate()
        .find(|(_, i)| **i as usize >= count)
    {
        let acc = prim.indices().map_or(0, |a| a.index());
        return Err(invalid(format!(
            "index accessor {acc}: element {k} is {i}, but there are only {count} vertices"
        )));
    }
    Ok(Attributes {
        positions,
        normals,
        colors,
        indices,
    })
}

/// A quantized component as a float: normalized integers map to [0, 1]
/// (unsigned) or [−1, 1] (signed, the most negative value clamped to −1),
/// as glTF 2.0 §3.11 and `KHR_mesh_quantization` define; others as they are.
pub(super) fn dequantize(c: f32, max: f32, normalized: bool) -> f32 {
    if normalized { (c / max).max(-1.0) } else { c }
}

/// Reads a Vec3 accessor as f32 vectors (see [`read_floats`]).
pub(super) fn read_vec3(a: &gltf::Accessor, buffers: &[Bytes]) -> Option<Vec<Vec3>> {
    Some(
        read_floats::<3>(a, buffers)?
            .into_iter()
            .map(Vec3::from_array)
            .collect(),
    )
}

/// Reads a Vec2 accessor (texture coordinates) as f32 vectors (see [`read_floats`]).
pub(super) fn read_vec2(a: &gltf::Accessor, buffers: &[Bytes]) -> Option<Vec<Vec2>> {
    Some(
        read_floats::<2>(a, buffers)?
            .into_iter()
            .map(Vec2::from_array)
            .collect(),
    )
}

/// Reads an accessor of N-component vectors as f32s, whatever its
/// component type (`KHR_mesh_quantization`'s bytes and shorts, normalized
/// or not, or floats), with its sparse values; one without `bufferView` or
/// `sparse` is all zeros, as the spec says. None if its data can't be
/// reached (its views were checked before, so that is a malformed file).
pub(super) fn read_floats<const N: usize>(
    a: &gltf::Accessor,
    buffers: &[Bytes],
) -> Option<Vec<[f32; N]>>
where
    [f32; N]: gltf::accessor::Item,
    [i8; N]: gltf::accessor::Item,
    [u8; N]: gltf::accessor::Item,
    [i16; N]: gltf::accessor::Item,
    [u16; N]: gltf::accessor::Item,
{
    use gltf::accessor::{DataType as T, Iter};
    if a.view().is_none() && a.sparse().is_none() {
        return Some(vec![[0.0; N]; a.count()]);
    }
    let get = |b: gltf::Buffer| buffers.get(b.index()).map(|v| &v[..]);
    let normalized = a.normalized();
    macro_rules! quantized {
        ($t:ty, $max:expr) => {
            Iter::<[$t; N]>::new(a.clone(), get)?
                .map(|v| v.map(|c| dequantize(c as f32, $max, normalized)))
                .collect()
        };
    }
    Some(match a.data_type() {
        T::F32 => Iter::<[f32; N]>::new(a.clone(), get)?.collect(),
        T::I8 => quantized!(i8, 127.0),
        T::U8 => quantized!(u8, 255.0),
        T::I16 => quantized!(i16, 32767.0),
        T::U16 => quantized!(u16, 65535.0),
        T::U32 => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One-element VEC3 accessors over `data`: (component type, normalized,
    /// byte offset) each.
    fn document(kinds: &[(u32, bool, usize)], len: usize) -> gltf::Document {
        let views: Vec<_> = kinds
            .iter()
            .map(|&(_, _, at)| serde_json::json!({"buffer": 0, "byteOffset": at, "byteLength": 6}))
            .collect();
        let accessors: Vec<_> = kinds
            .iter()
            .enumerate()
            .map(|(i, &(t, normalized, _))| {
                serde_json::json!({"bufferView": i, "componentType": t, "normalized": normalized,
                    "count": 1, "type": "VEC3"})
            })
            .collect();
        let json = serde_json::json!({"asset": {"version": "2.0"},
            "buffers": [{"byteLength": len}], "bufferViews": views, "accessors": accessors});
        let root: gltf::json::Root = serde_json::from_value(json).unwrap();
        gltf::Document::from_json_without_validation(root)
    }

    #[test]
    fn normalized_integers_read_their_end_points_exactly() {
        // glTF 2.0 §3.11: a normalized signed c reads max(c / (2ⁿ⁻¹ − 1), −1),
        // an unsigned one c / (2ⁿ − 1). So ±32767 and ±127 are exactly ±1,
        // and −32768 and −128 clamp to −1 (dividing by 2ⁿ⁻¹ instead, or not
        // clamping, misses by 3·10⁻⁵ or more: exact equality catches both).
        let mut data = Vec::new();
        for c in [32767i16, -32767, -32768] {
            data.extend(c.to_le_bytes());
        }
        data.extend([127u8, (-127i8) as u8, (-128i8) as u8, 0]);
        data.extend([0xff, 0xff, 0, 0, 0, 0]);
        const I16: u32 = 5122;
        const I8: u32 = 5120;
        const U16: u32 = 5123;
        let doc = document(
            &[
                (I16, true, 0),
                (I8, true, 6),
                (U16, true, 10),
                (I16, false, 0),
            ],
            data.len(),
        );
        let buffers: Vec<Bytes> = vec![Arc::new(data)];
        let read = |i: usize| {
            let a = doc.accessors().nth(i).unwrap();
            read_vec3(&a, &buffers).unwrap()[0]
        };
        assert_eq!(read(0), Vec3::new(1.0, -1.0, -1.0));
        assert_eq!(read(1), Vec3::new(1.0, -1.0, -1.0));
        assert_eq!(read(2), Vec3::new(1.0, 0.0, 0.0));
        // Not normalized: the integers as they are.
        assert_eq!(read(3), Vec3::new(32767.0, -32767.0, -32768.0));
    }
}
