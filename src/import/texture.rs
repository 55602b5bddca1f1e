//! The base-colour texture: its image decoded within the budget, its
//! sampler, and `TEXCOORD_n` with `KHR_texture_transform` applied.

use super::*;

/// The model's base-colour texture `index`, its image read (from a view, a
/// `data:` URI or a file beside the model) and decoded within the budget.
/// None if the texture has no `source`: its image is then given only by an
/// extension (KHR_texture_basisu, EXT_texture_webp) that phong-lab does not
/// decode, and which the file uses without requiring it.
pub(super) fn load_texture(
    doc: &gltf::Document,
    index: usize,
    buffers: &[Bytes],
    file: &str,
    resources: &Resources,
    budget: &mut Budget,
) -> Result<Option<crate::scene::texture::Texture>, LoadError> {
    let invalid = invalid_in(file);
    let texture = doc
        .textures()
        .nth(index)
        .ok_or_else(|| invalid(format!("texture {index} does not exist")))?;
    let Some(image) = texture.source() else {
        return Ok(None);
    };
    let what = format!("texture {index}, image {}", image.index());
    // From the JSON: the crate's `Image::source` unwraps a missing
    // `mimeType` or `uri` (the bytes fuzzer found it); the format is
    // sniffed from the bytes anyway.
    let json = doc
        .as_json()
        .images
        .get(image.index())
        .ok_or_else(|| invalid(format!("{what} does not exist")))?;
    let owned: Bytes;
    let bytes: &[u8] = match (&json.buffer_view, &json.uri) {
        (Some(view), _) => doc
            .views()
            .nth(view.value())
            .and_then(|v| {
                let b = buffers.get(v.buffer().index())?;
                b.get(v.offset()..v.offset().checked_add(v.length())?)
            })
            .ok_or_else(|| invalid(format!("{what}: its view lies outside its buffer")))?,
        (None, Some(uri)) => {
            owned = match uri.strip_prefix("data:") {
                Some(rest) => Arc::new(data_uri(rest, &what, budget).map_err(|e| invalid(e.0))?),
                None => external(uri, &what, file, resources, budget)?,
            };
            &owned
        }
        (None, None) => {
            return Err(invalid(format!(
                "{what} has neither a bufferView nor a uri"
            )));
        }
    };
    let sampling = sampling_of(&texture.sampler());
    // What the decoder may hold besides the pixels (metadata among it), first:
    // the pixels' own cost is checked against what is left after it.
    budget
        .spend(crate::scene::texture::DECODER_MARGIN, || {
            format!("{what}'s decoder (its metadata and buffers)")
        })
        .map_err(|e| invalid(e.0))?;
    let t = crate::scene::texture::decode(bytes, sampling, budget.left())
        .map_err(|e| invalid(format!("{what}: {e}")))?;
    let (w, h) = t.size();
    budget
        .spend(crate::scene::texture::decode_cost(w, h), || what.clone())
        .map_err(|e| invalid(e.0))?;
    Ok(Some(t))
}

/// A glTF sampler as phong-lab applies it; the defaults are glTF's.
pub(super) fn sampling_of(s: &gltf::texture::Sampler) -> crate::scene::texture::Sampling {
    use crate::scene::texture::{Filter as F, Sampling, Wrap};
    use gltf::texture::{MagFilter as Mag, MinFilter as Min, WrappingMode as W};
    let wrap = |w| match w {
        W::ClampToEdge => Wrap::ClampToEdge,
        W::MirroredRepeat => Wrap::MirroredRepeat,
        W::Repeat => Wrap::Repeat,
    };
    let d = Sampling::default();
    let mag = match s.mag_filter() {
        Some(Mag::Nearest) => F::Nearest,
        Some(Mag::Linear) => F::Linear,
        None => d.mag,
    };
    let (min, mipmaps) = match s.min_filter() {
        None => (d.min, d.mipmaps),
        Some(Min::Nearest) => (F::Nearest, None),
        Some(Min::Linear) => (F::Linear, None),
        Some(Min::NearestMipmapNearest) => (F::Nearest, Some(F::Nearest)),
        Some(Min::LinearMipmapNearest) => (F::Linear, Some(F::Nearest)),
        Some(Min::NearestMipmapLinear) => (F::Nearest, Some(F::Linear)),
        Some(Min::LinearMipmapLinear) => (F::Linear, Some(F::Linear)),
    };
    Sampling {
        wrap_u: wrap(s.wrap_s()),
        wrap_v: wrap(s.wrap_t()),
        mag,
        min,
        mipmaps,
    }
}

/// The primitive's texture coordinates for the model's one base-colour
/// texture: (u, v, 1) per vertex with `KHR_texture_transform` applied. None
/// if its material has no base-colour texture, or another one than the
/// model's (counted in `ignored`).
pub(super) fn texture_coordinates(
    prim: &gltf::Primitive,
    buffers: &[Bytes],
    decoded: &mut Decoded,
    (count, ignored): (usize, &mut usize),
    invalid: &dyn Fn(String) -> LoadError,
) -> Result<Option<Vec<Vec3>>, LoadError> {
    let Some(info) = prim
        .material()
        .pbr_metallic_roughness()
        .base_color_texture()
    else {
        return Ok(None);
    };
    let index = info.texture().index();
    if *decoded.texture.get_or_insert(index) != index {
        *ignored += 1;
        return Ok(None);
    }
    let transform = info.texture_transform();
    let set = texture_set(prim).unwrap_or(0);
    let Some(a) = prim.get(&gltf::Semantic::TexCoords(set)) else {
        return Err(invalid(format!(
            "its material's baseColorTexture reads TEXCOORD_{set}, which the primitive does not have"
        )));
    };
    let raw = cached(&mut decoded.vec2, a.index(), || read_vec2(&a, buffers)).ok_or_else(|| {
        invalid(format!(
            "TEXCOORD_{set} accessor {} can't be read",
            a.index()
        ))
    })?;
    if raw.len() != count {
        return Err(invalid(format!(
            "TEXCOORD_{set} accessor {} has {} elements, but POSITION has {count}",
            a.index(),
            raw.len()
        )));
    }
    let (offset, rotation, scale) = transform.map_or((Vec2::ZERO, 0.0, Vec2::ONE), |t| {
        (
            Vec2::from_array(t.offset()),
            t.rotation(),
            Vec2::from_array(t.scale()),
        )
    });
    let uvs: Vec<Vec3> = raw
        .iter()
        .map(|&uv| crate::scene::texture::transform_uv(uv, offset, rotation, scale).extend(1.0))
        .collect();
    if let Some(k) = uvs.iter().position(|uv| !uv.is_finite()) {
        return Err(invalid(format!(
            "TEXCOORD_{set} accessor {}: element {k} is NaN or Inf (after KHR_texture_transform)",
            a.index()
        )));
    }
    Ok(Some(uvs))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::texture::{Filter as F, Sampling, Wrap};

    /// The sampling of a document whose only sampler is `sampler`.
    fn sampling(sampler: serde_json::Value) -> Sampling {
        let json = serde_json::json!({"asset": {"version": "2.0"}, "samplers": [sampler]});
        let root: gltf::json::Root = serde_json::from_value(json).unwrap();
        let doc = gltf::Document::from_json_without_validation(root);
        sampling_of(&doc.samplers().next().unwrap())
    }

    #[test]
    fn each_min_filter_maps_to_its_filter_and_mip_filter() {
        // glTF 2.0 §5.26 (the GL enums): NEAREST and LINEAR sample level 0
        // only (no mip filter); X_MIPMAP_Y filters X within a level and Y
        // between levels.
        for (min, filter, mipmaps) in [
            (9728, F::Nearest, None),
            (9729, F::Linear, None),
            (9984, F::Nearest, Some(F::Nearest)),
            (9985, F::Linear, Some(F::Nearest)),
            (9986, F::Nearest, Some(F::Linear)),
            (9987, F::Linear, Some(F::Linear)),
        ] {
            let s = sampling(serde_json::json!({"minFilter": min}));
            assert_eq!((s.min, s.mipmaps), (filter, mipmaps), "minFilter {min}");
            // The magnification filter is its own (the default here).
            assert_eq!(s.mag, F::Linear, "minFilter {min}");
        }
        let s = sampling(serde_json::json!({"magFilter": 9728, "wrapS": 33071, "wrapT": 33648}));
        assert_eq!(
            (s.mag, s.wrap_u, s.wrap_v),
            (F::Nearest, Wrap::ClampToEdge, Wrap::MirroredRepeat)
        );
        // No minFilter: glTF leaves it to the implementation; trilinear here.
        assert_eq!(sampling(serde_json::json!({})), Sampling::default());
    }
}
