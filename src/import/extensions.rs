//! The glTF extensions the loader knows: one entry each in [`EXTENSIONS`],
//! and the compression extensions' per-view plans.

use super::*;

/// One glTF extension the loader knows.
pub struct Extension {
    /// Its name, as files spell it.
    pub name: &'static str,
    /// Which loader phase reads it (a file of this folder).
    pub phase: &'static str,
    /// What phong-lab does with it.
    pub what: &'static str,
}

/// Every extension the loader honours, one entry each: a file may require
/// any of them, and one that requires anything else is refused by name.
/// Adding one is an entry here plus its phase's code.
pub const EXTENSIONS: &[Extension] = &[
    Extension {
        name: "EXT_meshopt_compression",
        phase: "buffers (meshopt)",
        what: "compressed buffer views, decoded by phong-lab's own meshopt decoder",
    },
    Extension {
        name: "KHR_draco_mesh_compression",
        phase: "draco_glue (draco)",
        what: "Draco-compressed primitives, decoded by draco-core under the accessors' limits",
    },
    Extension {
        name: "KHR_lights_punctual",
        phase: "materials",
        what: "point and directional lights (spot lights as point lights)",
    },
    Extension {
        name: "KHR_materials_specular",
        phase: "materials",
        what: "k_s from the specular factor times its colour",
    },
    Extension {
        name: "KHR_mesh_quantization",
        phase: "accessors",
        what: "integer positions, normals and texture coordinates, dequantized",
    },
    Extension {
        name: "KHR_texture_transform",
        phase: "texture",
        what: "the base-colour texture's offset, rotation and scale, applied per vertex",
    },
];

/// The names of [`EXTENSIONS`]: what a file may require.
pub const SUPPORTED_REQUIRED_EXTENSIONS: [&str; EXTENSIONS.len()] = {
    let mut names = [""; EXTENSIONS.len()];
    let mut i = 0;
    while i < EXTENSIONS.len() {
        names[i] = EXTENSIONS[i].name;
        i += 1;
    }
    names
};

pub(super) fn check_required_extensions(doc: &gltf::Document) -> Result<(), Invalid> {
    for ext in doc.extensions_required() {
        if !SUPPORTED_REQUIRED_EXTENSIONS.contains(&ext) {
            return Err(Invalid(format!(
                "requires extension {ext}, which phong-lab does not support (supported: {})",
                SUPPORTED_REQUIRED_EXTENSIONS.join(", ")
            )));
        }
    }
    Ok(())
}

/// A buffer view compressed with `EXT_meshopt_compression`: where its
/// compressed bytes are and how to decode them.
pub(super) struct Compressed {
    pub(super) view: usize,
    pub(super) buffer: usize,
    pub(super) offset: u64,
    pub(super) length: u64,
    pub(super) stride: u64,
    pub(super) count: u64,
    pub(super) mode: super::meshopt::Mode,
    pub(super) filter: super::meshopt::Filter,
}

/// The file's meshopt-compressed views, and the buffers that only hold
/// their decoded data (placeholders with no bytes of their own).
#[derive(Default)]
pub(super) struct Compression {
    pub(super) views: Vec<Compressed>,
    pub(super) placeholders: HashSet<usize>,
    /// `KHR_draco_mesh_compression` primitives, by (mesh, primitive).
    pub(super) draco: HashMap<(usize, usize), super::draco::Primitive>,
}

impl Compression {
    /// Read from the JSON, before the typed parse (gltf-json keeps unknown
    /// extensions only as raw values).
    pub(super) fn of(value: &serde_json::Value, glb: bool) -> Result<Self, Invalid> {
        const EXT: &str = "EXT_meshopt_compression";
        let list = |k: &str| {
            value
                .get(k)
                .and_then(|v| v.as_array())
                .cloned()
                .unwrap_or_default()
        };
        let buffers = list("buffers");
        let mut out = Compression::default();
        for (i, b) in buffers.iter().enumerate() {
            if b.pointer(&format!("/extensions/{EXT}/fallback"))
                .and_then(|f| f.as_bool())
                == Some(true)
            {
                out.placeholders.insert(i);
            }
        }
        for (i, v) in list("bufferViews").iter().enumerate() {
            let Some(ext) = v.pointer(&format!("/extensions/{EXT}")) else {
                continue;
            };
            let c = compressed(i, ext)?;
            let parent = v.get("buffer").and_then(|b| b.as_u64()).unwrap_or(0) as usize;
            // A parent with no bytes of its own (no URI, and not a GLB's
            // chunk 0) is filled by decoding.
            let has_bytes = buffers
                .get(parent)
                .is_some_and(|b| b.get("uri").is_some() || (glb && parent == 0));
            if !has_bytes {
                out.placeholders.insert(parent);
            }
            out.views.push(c);
        }
        for (m, mesh) in list("meshes").iter().enumerate() {
            let prims = mesh.get("primitives").and_then(|p| p.as_array());
            for (p, prim) in prims.into_iter().flatten().enumerate() {
                if let Some(ext) = prim.pointer("/extensions/KHR_draco_mesh_compression") {
                    let views = list("bufferViews");
                    out.draco
                        .insert((m, p), draco_primitive(m, p, ext, &views)?);
                }
            }
        }
        Ok(out)
    }
}

/// One view's `EXT_meshopt_compression` object, checked as the extension requires.
pub(super) fn compressed(view: usize, ext: &serde_json::Value) -> Result<Compressed, Invalid> {
    use super::meshopt::{Filter, Mode};
    let bad = |what: &str| {
        Invalid(format!(
            "buffer view {view}: EXT_meshopt_compression {what}"
        ))
    };
    let num = |k: &str| ext.get(k).and_then(|v| v.as_u64());
    let mode = match ext.get("mode").and_then(|m| m.as_str()) {
        Some("ATTRIBUTES") => Mode::Attributes,
        Some("TRIANGLES") => Mode::Triangles,
        Some("INDICES") => Mode::Indices,
        _ => return Err(bad("has no mode ATTRIBUTES, TRIANGLES or INDICES")),
    };
    let filter = match ext.get("filter").and_then(|m| m.as_str()) {
        None | Some("NONE") => Filter::None,
        Some("OCTAHEDRAL") => Filter::Octahedral,
        Some("QUATERNION") => Filter::Quaternion,
        Some("EXPONENTIAL") => Filter::Exponential,
        Some(_) => return Err(bad("has an unknown filter")),
    };
    Ok(Compressed {
        view,
        buffer: num("buffer").ok_or_else(|| bad("has no buffer"))? as usize,
        offset: num("byteOffset").unwrap_or(0),
        length: num("byteLength").ok_or_else(|| bad("has no byteLength"))?,
        stride: num("byteStride").ok_or_else(|| bad("has no byteStride"))?,
        count: num("count").ok_or_else(|| bad("has no count"))?,
        mode,
        filter,
    })
}
