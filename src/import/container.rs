//! The container and the JSON, checked before the typed parse: the GLB
//! header, raw indices (gltf-json truncates them to u32), the spec's
//! rules less what the spec allows, the node hierarchy.

use super::*;

/// The JSON text of a `.gltf`, or of a `.glb`'s JSON chunk.
pub(super) fn json_text(bytes: &[u8]) -> Option<&[u8]> {
    if bytes.starts_with(b"glTF") {
        // Header (12 bytes), then the first chunk: length, type "JSON", data.
        let len = u32::from_le_bytes(bytes.get(12..16)?.try_into().ok()?) as usize;
        (bytes.get(16..20)? == b"JSON").then(|| bytes.get(20..20usize.checked_add(len)?))?
    } else {
        Some(bytes)
    }
}

/// The properties whose integers are indices (of glTF 2.0 and the
/// extensions phong-lab reads); every key inside `attributes` and a morph
/// target is an accessor index too.
pub(super) const INDEX_PROPERTIES: &[&str] = &[
    "buffer",
    "bufferView",
    "camera",
    "children",
    "index",
    "indices",
    "input",
    "joints",
    "light",
    "material",
    "mesh",
    "node",
    "nodes",
    "output",
    "sampler",
    "scene",
    "skeleton",
    "skin",
    "source",
    "texture",
];

/// Every integer in the JSON that is an index fits in u32. gltf-json reads
/// indices with `as u32`, so 2³² would silently become index 0. `extras`
/// (the application's own data) is not looked into.
pub(super) fn check_raw_indices(value: &serde_json::Value) -> Result<(), Invalid> {
    // Iterative, so deep nesting can't overflow the stack. Each entry: the
    // value, and whether its integers are indices.
    let mut stack: Vec<(&str, bool, &serde_json::Value)> = vec![("", false, value)];
    while let Some((key, is_index, v)) = stack.pop() {
        match v {
            serde_json::Value::Number(n)
                if is_index && n.as_u64().is_some_and(|i| i > u64::from(u32::MAX)) =>
            {
                return Err(Invalid(format!(
                    "property \"{}\" is {n}, larger than any index can be (2³² − 1)",
                    printable(key)
                )));
            }
            serde_json::Value::Array(items) => {
                stack.extend(items.iter().map(|i| (key, is_index || key == "targets", i)));
            }
            serde_json::Value::Object(map) => {
                let inside_attributes = key == "attributes" || key == "targets";
                stack.extend(
                    map.iter()
                        .filter(|(k, _)| k.as_str() != "extras")
                        .map(|(k, v)| {
                            let k = k.as_str();
                            (k, inside_attributes || INDEX_PROPERTIES.contains(&k), v)
                        }),
                );
            }
            _ => {}
        }
    }
    Ok(())
}

/// Writes every integral number as an integer (outside `extras`): the
/// spec's JSON numbers are numbers, so `"count": 3.0` is the integer 3, but
/// gltf-json's serde types refuse it. Non-integral numbers stay (1.5 is not
/// an index, and serde says so); floats fields read integers alike.
pub(super) fn integral_floats_to_integers(value: &mut serde_json::Value) {
    // 2⁵³: beyond it an f64 holds only integers, and its exact value may
    // not be what the file wrote.
    const EXACT: f64 = 9_007_199_254_740_992.0;
    let mut stack = vec![value];
    while let Some(v) = stack.pop() {
        match v {
            serde_json::Value::Number(n) => {
                if let Some(f) = n
                    .as_f64()
                    .filter(|f| n.is_f64() && f.fract() == 0.0 && f.abs() <= EXACT)
                {
                    *n = if f < 0.0 {
                        (f as i64).into()
                    } else {
                        (f as u64).into()
                    };
                }
            }
            serde_json::Value::Array(items) => stack.extend(items.iter_mut()),
            serde_json::Value::Object(map) => stack.extend(
                map.iter_mut()
                    .filter(|(k, _)| k.as_str() != "extras")
                    .map(|(_, v)| v),
            ),
            _ => {}
        }
    }
}

/// The JSON as the spec reads it, in the form gltf-json's types accept:
/// integral numbers as integers, and no animations (phong-lab draws the
/// rest pose; a channel may lack its `node`, which the spec allows and
/// gltf-json's types do not). Returns how many animations were removed,
/// for the load's notes.
pub(super) fn normalize(value: &mut serde_json::Value) -> usize {
    integral_floats_to_integers(value);
    let removed = value
        .as_object_mut()
        .and_then(|root| root.remove("animations"));
    removed
        .as_ref()
        .and_then(|a| a.as_array())
        .map_or(0, Vec::len)
}

/// What gltf-json's validation reports that the glTF 2.0 spec allows, or
/// that phong-lab checks itself: an accessor with neither `bufferView` nor
/// `sparse` is all zeros (read as such by [`read_vec3`]); a required
/// extension the crate doesn't know is phong-lab's to judge
/// ([`check_required_extensions`] names it, or reads it).
pub(super) fn spec_allows(path: &gltf::json::Path, error: &gltf::json::validation::Error) -> bool {
    use gltf::json::validation::Error as E;
    let p = path.as_str();
    let zeros =
        matches!(error, E::Missing) && p.starts_with("accessors[") && p.ends_with("].bufferView");
    let extension = matches!(error, E::Unsupported) && p.starts_with("extensionsRequired[");
    zeros || extension
}

/// gltf-json's validation, less what the spec allows ([`spec_allows`]).
pub(super) fn validate(json: &gltf::json::Root) -> Result<(), Invalid> {
    use gltf::json::validation::Validate;
    let mut first = None;
    json.validate(json, gltf::json::Path::new, &mut |path, error| {
        let path = path();
        if first.is_none() && !spec_allows(&path, &error) {
            first = Some(format!("{path}: {error}"));
        }
    });
    first.map_or(Ok(()), |e| {
        Err(Invalid(format!("not a valid glTF 2.0 file: {e}")))
    })
}

/// A file's JSON text and its GLB binary chunk, if any.
pub(super) type Chunks<'a> = (std::borrow::Cow<'a, [u8]>, Option<Vec<u8>>);

/// A GLB container that does not read.
#[derive(Debug, thiserror::Error)]
pub(super) enum ContainerError {
    /// The header's total length is under the header's own size.
    #[error(
        "the GLB header declares a total length of {0} bytes, less than its own 12-byte header"
    )]
    ShortHeader(u32),
    /// The gltf crate's GLB reader refused it.
    #[error("{0}")]
    Glb(#[from] gltf::Error),
}

/// The JSON and the binary chunk, of a `.glb` or a `.gltf`.
pub(super) fn container(bytes: &[u8]) -> Result<Chunks<'_>, ContainerError> {
    if bytes.starts_with(b"glTF") {
        // gltf 1.4.1 subtracts the header's 12 bytes from the declared
        // length unchecked (binary.rs:252), which overflows, and panics in a
        // build with overflow checks, when the length is under 12 (the
        // fuzzer found it): refuse that here.
        let declared = bytes
            .get(8..12)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        if declared.is_none_or(|n| n < 12) {
            return Err(ContainerError::ShortHeader(declared.unwrap_or(0)));
        }
        let glb = gltf::Glb::from_slice(bytes)?;
        Ok((glb.json, glb.bin.map(|b| b.into_owned())))
    } else {
        Ok((std::borrow::Cow::Borrowed(bytes), None))
    }
}

/// Parses the JSON (and GLB container), normalizes it ([`normalize`]),
/// runs phong-lab's own checks, then validates it with the gltf crate's
/// rules less what the spec allows. Also returns how many animations the
/// file has (they are not played, and not in the document).
pub(super) fn parse_document(
    bytes: &[u8],
    file: &str,
) -> Result<(gltf::Gltf, Compression, usize), LoadError> {
    let parse = |reason: String| LoadError::Parse {
        file: file.to_string(),
        reason,
    };
    let invalid = invalid_in(file);
    let (text, blob) = container(bytes).map_err(|e| parse(e.to_string()))?;
    let mut value: serde_json::Value =
        serde_json::from_slice(&text).map_err(|e| parse(format!("JSON error: {e}")))?;
    drop(text);
    let animations = normalize(&mut value);
    check_raw_indices(&value).map_err(|e| invalid(e.0))?;
    let compression =
        Compression::of(&value, bytes.starts_with(b"glTF")).map_err(|e| invalid(e.0))?;
    let json: gltf::json::Root = serde_path_to_error::deserialize(value)
        .map_err(|e| parse(format!("{}: {}", e.path(), e.inner())))?;
    // gltf-json's validation indexes a primitive's POSITION accessor without
    // a bounds check (gltf-json 1.4.1, mesh.rs:151) and panics on a dangling
    // index, which the fuzzer found; and in the browser's build (panic =
    // abort) no panic can be caught. So check those indices first.
    check_attribute_indices(&json).map_err(|Invalid(reason)| LoadError::Invalid {
        file: file.to_string(),
        reason,
    })?;
    validate(&json).map_err(|e| invalid(e.0))?;
    let gltf = gltf::Gltf {
        document: gltf::Document::from_json_without_validation(json),
        blob,
    };
    Ok((gltf, compression, animations))
}

/// Checks that the nodes form a forest (each node has at most one parent,
/// no cycle) in time linear in nodes and child links; returns each node's parent.
pub(super) fn check_hierarchy(doc: &gltf::Document) -> Result<Vec<Option<usize>>, Invalid> {
    let count = doc.nodes().len();
    if count > MAX_NODES {
        return Err(Invalid(format!(
            "{count} nodes is more than the {MAX_NODES} supported"
        )));
    }
    let mut parent: Vec<Option<usize>> = vec![None; count];
    for n in doc.nodes() {
        for c in n.children() {
            if let Some(p) = parent[c.index()] {
                return Err(Invalid(format!(
                    "node {} has two parents (nodes {p} and {}); glTF requires a tree",
                    c.index(),
                    n.index()
                )));
            }
            parent[c.index()] = Some(n.index());
        }
    }
    // With one parent each, a cycle is a walk up that meets itself. Each
    // node is walked over once: a walk stops at a node already known to
    // reach a root.
    const UNSEEN: u32 = u32::MAX;
    let mut walk_of = vec![UNSEEN; count];
    let mut reaches_root = vec![false; count];
    let mut path = Vec::new();
    for start in 0..count {
        let mut at = start;
        path.clear();
        loop {
            if reaches_root[at] {
                break;
            }
            if walk_of[at] == start as u32 {
                return Err(Invalid(format!(
                    "node {at} is its own ancestor (a cycle in the node hierarchy)"
                )));
            }
            walk_of[at] = start as u32;
            path.push(at);
            match parent[at] {
                Some(p) => at = p,
                None => break,
            }
        }
        for &n in &path {
            reaches_root[n] = true;
        }
    }
    Ok(parent)
}

/// Every primitive's attribute (and morph target) accessor index names an
/// accessor that exists.
pub(super) fn check_attribute_indices(json: &gltf::json::Root) -> Result<(), Invalid> {
    let n = json.accessors.len();
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let targets = prim.targets.iter().flatten().flat_map(|t| {
                [&t.positions, &t.normals, &t.tangents]
                    .into_iter()
                    .flatten()
                    .map(|i| ("a morph target", i.value()))
            });
            for (semantic, i) in &prim.attributes {
                let i = i.value();
                if i >= n {
                    let name = match semantic {
                        gltf::json::validation::Checked::Valid(s) => s.to_string(),
                        gltf::json::validation::Checked::Invalid => "an unknown attribute".into(),
                    };
                    return Err(Invalid(format!(
                        "mesh {m}, primitive {p}: {name} refers to accessor {i}, but there are only {n} accessors"
                    )));
                }
            }
            for (what, i) in targets {
                if i >= n {
                    return Err(Invalid(format!(
                        "mesh {m}, primitive {p}: {what} refers to accessor {i}, but there are only {n} accessors"
                    )));
                }
            }
        }
    }
    Ok(())
}
