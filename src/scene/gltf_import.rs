//! glTF 2.0 import (`.gltf` with external or `data:` buffers, and `.glb`):
//! every node of a scene, flattened into one world-space mesh.
//!
//! Everything read from the file is checked before it is used, so a bad file
//! gives a [`LoadError`] naming the file and what is wrong, never a panic, an
//! unbounded allocation or a hang. The gltf crate panics on some invalid
//! files; that is contained too.
//!
//! Materials: each primitive's `baseColorFactor` times its `COLOR_0` becomes
//! the vertex colour, which multiplies k_a and k_d (both set to 1 on load, so
//! the file's colours show; the panel can change or switch them off).
//! `KHR_materials_specular` (factor × colour) of the first material that has
//! it sets k_s. `KHR_lights_punctual` lights become scene lights.

use std::collections::{HashMap, HashSet};
use std::path::Path;
use std::sync::Arc;

use base64::Engine as _;
use glam::{Mat3, Mat4, Vec2, Vec3};

use super::{Light, LightKind, Mesh, read};

/// Extensions a file may require that phong-lab honours (or may ignore safely).
pub const SUPPORTED_REQUIRED_EXTENSIONS: &[&str] = &[
    "EXT_meshopt_compression",
    "KHR_draco_mesh_compression",
    "KHR_lights_punctual",
    "KHR_materials_specular",
    "KHR_mesh_quantization",
    "KHR_texture_transform",
];

/// Largest file or external buffer read (bytes).
pub const MAX_FILE_BYTES: u64 = 1 << 30;
/// Largest file the browser reads into the page (its 4 GiB of linear memory
/// hold the file, the load's budget and everything else).
pub const MAX_FILE_BYTES_WEB: u64 = 256 << 20;
/// Largest triangle count accepted after triangulation.
pub const MAX_TRIANGLES: usize = 20_000_000;
/// Largest node count accepted.
pub const MAX_NODES: usize = 1_000_000;
/// Largest JSON part accepted (a `.gltf`, or a `.glb`'s JSON chunk). Parsing
/// builds objects many times the text's size before any count can be
/// checked, so the text itself is bounded: a million-node chain is 20 MB.
pub const MAX_JSON_BYTES: usize = 64 << 20;

/// The most bytes one load may hold: the file's buffers, the decoded
/// attributes, the flattened mesh, and the GPU's copies of it (smooth and,
/// for Flat shading, flattened). Counted from the file's JSON before anything
/// is allocated. The browser's whole page lives in 4 GiB of linear memory,
/// the file's own bytes included, so it gets less.
pub const LOAD_BUDGET: u64 = if cfg!(target_arch = "wasm32") {
    768 << 20
} else {
    3 << 30
};

/// Bytes a load has committed to, against its limit.
struct Budget {
    limit: u64,
    spent: u64,
}

impl Budget {
    fn new(limit: u64) -> Self {
        Budget { limit, spent: 0 }
    }

    fn left(&self) -> u64 {
        self.limit - self.spent
    }

    /// Commits `bytes` more, or says what would have gone past the limit.
    fn spend(&mut self, bytes: u64, what: impl FnOnce() -> String) -> Result<(), Invalid> {
        match self.spent.checked_add(bytes) {
            Some(total) if total <= self.limit => {
                self.spent = total;
                Ok(())
            }
            _ => Err(Invalid(format!(
                "{} needs {bytes} bytes, which takes the load past its {}-byte budget",
                what(),
                self.limit
            ))),
        }
    }
}

/// Text from a file, safe for a terminal: control characters (escape
/// sequences among them) are written as `\u{…}`.
pub fn printable(s: &str) -> String {
    s.chars()
        .flat_map(|c| {
            if c.is_control() {
                c.escape_unicode().collect::<Vec<_>>()
            } else {
                vec![c]
            }
        })
        .collect()
}

/// Makes [`LoadError::Invalid`]s about `file`.
fn invalid_in(file: &str) -> impl Fn(String) -> LoadError + '_ {
    move |reason| LoadError::Invalid {
        file: file.to_string(),
        reason,
    }
}

/// What is wrong with a file's content, before the file's name is attached
/// (it becomes [`LoadError::Invalid`]).
#[derive(Debug)]
struct Invalid(String);

/// Why a file could not be loaded. Every message names the file.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file (or a buffer beside it) could not be read.
    #[error(
        "{}: cannot read {}: {}",
        printable(file),
        printable(what),
        printable(reason)
    )]
    Io {
        /// The glTF file.
        file: String,
        /// What was being read.
        what: String,
        /// The OS error.
        reason: String,
    },
    /// The gltf crate rejected the file (JSON, GLB container, indices).
    #[error(
        "{}: not a valid glTF 2.0 file: {}",
        printable(file),
        printable(reason)
    )]
    Parse {
        /// The glTF file.
        file: String,
        /// The parser's message.
        reason: String,
    },
    /// The file parses but its content is invalid or unsupported.
    #[error("{}: {}", printable(file), printable(reason))]
    Invalid {
        /// The glTF file.
        file: String,
        /// What is wrong, naming the accessor, node or index.
        reason: String,
    },
}

/// What a glTF file contributes to a scene.
#[derive(Clone, Debug)]
pub struct Imported {
    /// Every triangle of the scene in world space; colours from the materials.
    pub mesh: Mesh,
    /// k_s from `KHR_materials_specular`, if any material has it.
    pub specular: Option<Vec3>,
    /// Lights from `KHR_lights_punctual` (intensities scaled, see [`load_bytes`]).
    pub lights: Vec<Light>,
    /// Primitives skipped because their mode is points or lines.
    pub skipped_primitives: usize,
    /// Whether any primitive lacked normals (and got flat ones).
    pub flat_normals_added: bool,
    /// Primitives drawn without their base-colour texture because it is
    /// not the model's one texture (the first one met; docs/gltf.md).
    pub textures_ignored: usize,
    /// The base-colour texture that is drawn as white because no image of
    /// it is PNG or JPEG (its only image is in an extension's format).
    pub texture_undecodable: Option<usize>,
    /// The bytes the load counted against [`LOAD_BUDGET`] before allocating.
    pub budgeted_bytes: u64,
    /// The file, by size and content (what a link names it by).
    pub source: super::FileId,
}

impl Imported {
    /// What the load left out or added, for the viewer to say (none if nothing).
    pub fn notes(&self) -> Option<String> {
        let mut notes = Vec::new();
        if self.skipped_primitives > 0 {
            notes.push(format!(
                "{} primitive(s) of points or lines are not drawn",
                self.skipped_primitives
            ));
        }
        if self.flat_normals_added {
            notes.push("primitives without normals got flat ones (glTF §3.7.2.1)".into());
        }
        if self.textures_ignored > 0 {
            notes.push(format!(
                "{} primitive(s) use another base-colour texture than the first one and show their base colour only (one texture per model)",
                self.textures_ignored
            ));
        }
        if let Some(t) = self.texture_undecodable {
            notes.push(format!(
                "texture {t} has no PNG or JPEG image (only KHR_texture_basisu or EXT_texture_webp, which phong-lab does not decode), so it shows as white"
            ));
        }
        (!notes.is_empty()).then(|| notes.join("; "))
    }

    /// Welds the mesh and gives it smooth normals ([`smooth_normals`]),
    /// noting it in `source`.
    pub fn smooth(&mut self) {
        self.mesh = smooth_normals(&self.mesh);
        self.source.smoothed = true;
    }
}

/// Where external buffers are looked up.
pub enum Resources<'a> {
    /// Beside the file on disk.
    Dir(&'a Path),
    /// None: only GLB blobs and `data:` URIs (the browser's file picker).
    None,
}

/// Loads a `.gltf` or `.glb` file from disk, resolving external buffers
/// beside it (and only there). The file the user names may be a symlink to a
/// regular file; it is read only if it is a regular file, and at most
/// [`MAX_FILE_BYTES`] of it.
pub fn load_file(path: &Path, scene_index: Option<usize>) -> Result<Imported, LoadError> {
    let file = path.display().to_string();
    let bytes = read::read_regular(path, MAX_FILE_BYTES).map_err(|e| LoadError::Io {
        file: file.clone(),
        what: "the file".into(),
        reason: e.to_string(),
    })?;
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    load_bytes(&bytes, &file, Resources::Dir(dir), scene_index)
}

/// Loads glTF bytes. `file` names the source in errors; `scene_index`
/// picks a scene (default: the file's default scene, else the first).
///
/// glTF light intensities are photometric (candela, lux); they are scaled so
/// the brightest light has I_p = 0.7, the seed's, keeping their ratios.
pub fn load_bytes(
    bytes: &[u8],
    file: &str,
    resources: Resources,
    scene_index: Option<usize>,
) -> Result<Imported, LoadError> {
    load_bytes_within(bytes, file, resources, scene_index, LOAD_BUDGET)
}

/// [`load_bytes`] with a budget of `limit` bytes instead of [`LOAD_BUDGET`]:
/// the structured fuzz target loads under a small one, so that any
/// allocation past it shows as a bug.
pub fn load_bytes_within(
    bytes: &[u8],
    file: &str,
    resources: Resources,
    scene_index: Option<usize>,
    limit: u64,
) -> Result<Imported, LoadError> {
    // The gltf crate panics on some malformed input; turn that into an error.
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        load_inner(bytes, file, resources, scene_index, limit)
    }));
    match result {
        Ok(r) => r,
        Err(panic) => {
            let msg = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown".into());
            Err(LoadError::Invalid {
                file: file.to_string(),
                reason: format!("the glTF parser failed on this file ({msg})"),
            })
        }
    }
}

fn load_inner(
    bytes: &[u8],
    file: &str,
    resources: Resources,
    scene_index: Option<usize>,
    limit: u64,
) -> Result<Imported, LoadError> {
    let invalid = invalid_in(file);
    if let Some(json) = json_text(bytes)
        && json.len() > MAX_JSON_BYTES
    {
        return Err(invalid(format!(
            "its JSON is {} bytes, more than the {MAX_JSON_BYTES} accepted",
            json.len()
        )));
    }
    let (gltf, compression) = parse_document(bytes, file)?;
    let doc = &gltf.document;
    check_required_extensions(doc).map_err(|e| invalid(e.0))?;
    let parent = check_hierarchy(doc).map_err(|e| invalid(e.0))?;
    let scene = pick_scene(doc, scene_index, &parent).map_err(|e| invalid(e.0))?;
    // Everything the load will hold, from the JSON's own 64-bit numbers,
    // before a byte of it is allocated.
    let mut budget = Budget::new(limit);
    plan(doc, &scene, &compression.draco, &mut budget).map_err(|e| invalid(e.0))?;
    let buffers = load_buffers(
        doc,
        gltf.blob.as_deref(),
        file,
        &resources,
        &mut budget,
        &compression,
    )?;
    check_views_and_accessors(doc, &buffers, file)?;
    let mut out = Imported {
        mesh: Mesh {
            colors: Some(Vec::new()),
            ..Mesh::default()
        },
        specular: None,
        lights: Vec::new(),
        skipped_primitives: 0,
        flat_normals_added: false,
        textures_ignored: 0,
        texture_undecodable: None,
        budgeted_bytes: 0,
        source: super::FileId::of(bytes),
    };
    let (raw_lights, texture) = flatten(&scene, &buffers, file, &mut out, compression.draco)?;
    if out.mesh.indices.is_empty() {
        return Err(invalid(format!(
            "scene {} has no triangles ({} primitive(s) were points or lines)",
            scene.index(),
            out.skipped_primitives
        )));
    }
    if let Some(index) = texture {
        out.mesh.texture =
            load_texture(doc, index, &buffers, file, &resources, &mut budget)?.map(Arc::new);
        out.texture_undecodable = out.mesh.texture.is_none().then_some(index);
    }
    out.budgeted_bytes = budget.spent;
    out.lights = scale_lights(raw_lights);
    Ok(out)
}

/// The model's base-colour texture `index`, its image read (from a view, a
/// `data:` URI or a file beside the model) and decoded within the budget.
/// None if the texture has no `source`: its image is then given only by an
/// extension (KHR_texture_basisu, EXT_texture_webp) that phong-lab does not
/// decode, and which the file uses without requiring it.
fn load_texture(
    doc: &gltf::Document,
    index: usize,
    buffers: &[Bytes],
    file: &str,
    resources: &Resources,
    budget: &mut Budget,
) -> Result<Option<super::texture::Texture>, LoadError> {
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
                Some(rest) => Arc::from(data_uri(rest, &what, budget).map_err(|e| invalid(e.0))?),
                None => external(uri, &what, file, resources, budget, &mut HashMap::new())?,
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
    let t = super::texture::decode(bytes, sampling, budget.left())
        .map_err(|e| invalid(format!("{what}: {e}")))?;
    let (w, h) = t.size();
    budget
        .spend(super::texture::decode_cost(w, h), || what.clone())
        .map_err(|e| invalid(e.0))?;
    Ok(Some(t))
}

/// A glTF sampler as phong-lab applies it; the defaults are glTF's.
fn sampling_of(s: &gltf::texture::Sampler) -> super::texture::Sampling {
    use super::texture::{Filter as F, Sampling, Wrap};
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

/// The JSON text of a `.gltf`, or of a `.glb`'s JSON chunk.
fn json_text(bytes: &[u8]) -> Option<&[u8]> {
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
const INDEX_PROPERTIES: &[&str] = &[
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
fn check_raw_indices(value: &serde_json::Value) -> Result<(), Invalid> {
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

/// An accessor's element count and size, from the JSON's own 64-bit
/// numbers (the crate's `count()` is `usize`, 32 bits in the browser).
fn element_count(doc: &gltf::Document, a: &gltf::Accessor) -> u64 {
    doc.as_json()
        .accessors
        .get(a.index())
        .map_or(0, |json| json.count.0)
}

/// Every primitive under `scene`'s nodes, instances included.
fn scene_primitives<'a>(scene: &gltf::Scene<'a>) -> impl Iterator<Item = gltf::Primitive<'a>> {
    let mut stack: Vec<gltf::Node<'a>> = scene.nodes().collect();
    std::iter::from_fn(move || {
        let node = stack.pop()?;
        stack.extend(node.children());
        Some(node)
    })
    .flat_map(|n| n.mesh().into_iter().flat_map(|m| m.primitives()))
}

/// The texture coordinate set a primitive's base-colour texture reads,
/// if its material has one (`KHR_texture_transform` may override it).
fn texture_set(prim: &gltf::Primitive) -> Option<u32> {
    let info = prim
        .material()
        .pbr_metallic_roughness()
        .base_color_texture()?;
    Some(
        info.texture_transform()
            .and_then(|t| t.tex_coord())
            .unwrap_or(info.tex_coord()),
    )
}

/// Budgets what flattening `scene` will produce, before anything is read:
/// each accessor a primitive uses, decoded once; and per instance (a mesh
/// under many nodes counts each time) the flattened vertices and indices,
/// on the CPU and twice on the GPU (smooth, and flattened for Flat).
fn plan(
    doc: &gltf::Document,
    scene: &gltf::Scene,
    draco: &HashMap<(usize, usize), super::draco::Primitive>,
    budget: &mut Budget,
) -> Result<(), Invalid> {
    let mut decoded: HashSet<usize> = HashSet::new();
    let mut draco_counted: HashSet<(usize, usize)> = HashSet::new();
    let mut triangles: u64 = 0;
    // One textured primitive gives every vertex of the mesh coordinates.
    let textured = scene_primitives(scene).any(|p| texture_set(&p).is_some());
    let mut stack: Vec<gltf::Node> = scene.nodes().collect();
    while let Some(node) = stack.pop() {
        stack.extend(node.children());
        let Some(mesh) = node.mesh() else { continue };
        for prim in mesh.primitives() {
            let Some(position) = prim.get(&gltf::Semantic::Positions) else {
                continue; // Refused with its name when it is read.
            };
            let vertices = element_count(doc, &position);
            let index_count = prim.indices().map_or(vertices, |a| element_count(doc, &a));
            use gltf::mesh::Mode;
            let tris = match prim.mode() {
                Mode::Triangles => index_count / 3,
                Mode::TriangleStrip | Mode::TriangleFan => index_count.saturating_sub(2),
                _ => continue,
            };
            triangles = triangles.saturating_add(tris);
            if triangles > MAX_TRIANGLES as u64 {
                return Err(Invalid(format!(
                    "the scene has more than {MAX_TRIANGLES} triangles (mesh {} under node {})",
                    mesh.index(),
                    node.index()
                )));
            }
            let texcoords =
                texture_set(&prim).and_then(|set| prim.get(&gltf::Semantic::TexCoords(set)));
            let used = [
                Some(position),
                prim.get(&gltf::Semantic::Normals),
                prim.get(&gltf::Semantic::Colors(0)),
                texcoords.clone(),
                prim.indices(),
            ];
            for a in used.into_iter().flatten() {
                if decoded.insert(a.index()) {
                    let count = element_count(doc, &a);
                    // Decoded as f32 ×3 (attributes), ×2 (texture
                    // coordinates) or u32 (indices).
                    let each = match a.dimensions() {
                        gltf::accessor::Dimensions::Scalar => 4,
                        gltf::accessor::Dimensions::Vec2 => 8,
                        _ => 12,
                    };
                    budget.spend(count.saturating_mul(each), || {
                        format!("accessor {} ({count} elements)", a.index())
                    })?;
                }
            }
            // A Draco stream: the decoder's own copy of what it decodes.
            if let Some(d) = draco.get(&(mesh.index(), prim.index()))
                && draco_counted.insert((mesh.index(), prim.index()))
            {
                let bytes = draco_bytes(&prim, d);
                budget.spend(bytes, || {
                    format!(
                        "mesh {}, primitive {}'s Draco stream",
                        mesh.index(),
                        prim.index()
                    )
                })?;
            }
            // Flattened: 36 bytes a vertex (position, normal, colour), 48
            // with texture coordinates, and 12 a triangle.
            let vertex_bytes = if textured { 48 } else { 36 };
            let out_vertices = if prim.get(&gltf::Semantic::Normals).is_some() {
                vertices
            } else {
                tris.saturating_mul(3)
            };
            let mesh_bytes = out_vertices
                .saturating_mul(vertex_bytes)
                .saturating_add(tris.saturating_mul(12));
            let flat_bytes = tris.saturating_mul(3 * vertex_bytes + 12);
            let total = mesh_bytes.saturating_mul(2).saturating_add(flat_bytes);
            budget.spend(total, || {
                format!(
                    "mesh {} under node {} ({tris} triangles)",
                    mesh.index(),
                    node.index()
                )
            })?;
        }
    }
    Ok(())
}

/// Writes every integral number as an integer (outside `extras`): the
/// spec's JSON numbers are numbers, so `"count": 3.0` is the integer 3, but
/// gltf-json's serde types refuse it. Non-integral numbers stay (1.5 is not
/// an index, and serde says so); floats fields read integers alike.
fn integral_floats_to_integers(value: &mut serde_json::Value) {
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
/// gltf-json's types do not).
fn normalize(value: &mut serde_json::Value) {
    integral_floats_to_integers(value);
    if let Some(root) = value.as_object_mut() {
        root.remove("animations");
    }
}

/// What gltf-json's validation reports that the glTF 2.0 spec allows, or
/// that phong-lab checks itself: an accessor with neither `bufferView` nor
/// `sparse` is all zeros (read as such by [`read_vec3`]); a required
/// extension the crate doesn't know is phong-lab's to judge
/// ([`check_required_extensions`] names it, or reads it).
fn spec_allows(path: &gltf::json::Path, error: &gltf::json::validation::Error) -> bool {
    use gltf::json::validation::Error as E;
    let p = path.as_str();
    let zeros =
        matches!(error, E::Missing) && p.starts_with("accessors[") && p.ends_with("].bufferView");
    let extension = matches!(error, E::Unsupported) && p.starts_with("extensionsRequired[");
    zeros || extension
}

/// gltf-json's validation, less what the spec allows ([`spec_allows`]).
fn validate(json: &gltf::json::Root) -> Result<(), Invalid> {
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
type Chunks<'a> = (std::borrow::Cow<'a, [u8]>, Option<Vec<u8>>);

/// A GLB container that does not read.
#[derive(Debug, thiserror::Error)]
enum ContainerError {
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
fn container(bytes: &[u8]) -> Result<Chunks<'_>, ContainerError> {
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
/// rules less what the spec allows.
fn parse_document(bytes: &[u8], file: &str) -> Result<(gltf::Gltf, Compression), LoadError> {
    let parse = |reason: String| LoadError::Parse {
        file: file.to_string(),
        reason,
    };
    let invalid = invalid_in(file);
    let (text, blob) = container(bytes).map_err(|e| parse(e.to_string()))?;
    let mut value: serde_json::Value =
        serde_json::from_slice(&text).map_err(|e| parse(format!("JSON error: {e}")))?;
    drop(text);
    normalize(&mut value);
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
    Ok((gltf, compression))
}

/// A buffer view compressed with `EXT_meshopt_compression`: where its
/// compressed bytes are and how to decode them.
struct Compressed {
    view: usize,
    buffer: usize,
    offset: u64,
    length: u64,
    stride: u64,
    count: u64,
    mode: super::meshopt::Mode,
    filter: super::meshopt::Filter,
}

/// The file's meshopt-compressed views, and the buffers that only hold
/// their decoded data (placeholders with no bytes of their own).
#[derive(Default)]
struct Compression {
    views: Vec<Compressed>,
    placeholders: HashSet<usize>,
    /// `KHR_draco_mesh_compression` primitives, by (mesh, primitive).
    draco: HashMap<(usize, usize), super::draco::Primitive>,
}

impl Compression {
    /// Read from the JSON, before the typed parse (gltf-json keeps unknown
    /// extensions only as raw values).
    fn of(value: &serde_json::Value, glb: bool) -> Result<Self, Invalid> {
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

/// One primitive's `KHR_draco_mesh_compression` object, checked.
fn draco_primitive(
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

/// One view's `EXT_meshopt_compression` object, checked as the extension requires.
fn compressed(view: usize, ext: &serde_json::Value) -> Result<Compressed, Invalid> {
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

fn check_required_extensions(doc: &gltf::Document) -> Result<(), Invalid> {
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

/// Checks that the nodes form a forest (each node has at most one parent,
/// no cycle) in time linear in nodes and child links; returns each node's parent.
fn check_hierarchy(doc: &gltf::Document) -> Result<Vec<Option<usize>>, Invalid> {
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

/// The scene `scene_index` names (else the default scene, else the first),
/// whose listed roots really are roots.
fn pick_scene<'a>(
    doc: &'a gltf::Document,
    scene_index: Option<usize>,
    parent: &[Option<usize>],
) -> Result<gltf::Scene<'a>, Invalid> {
    let scene = match scene_index {
        Some(i) => doc.scenes().nth(i).ok_or_else(|| {
            Invalid(format!(
                "--gltf-scene {i}: the file has {} scene(s)",
                doc.scenes().count()
            ))
        })?,
        None => doc
            .default_scene()
            .or_else(|| doc.scenes().next())
            .ok_or_else(|| Invalid("the file has no scene".to_string()))?,
    };
    let mut roots = HashSet::new();
    for root in scene.nodes() {
        if !roots.insert(root.index()) {
            return Err(Invalid(format!(
                "scene {} lists node {} as a root twice",
                scene.index(),
                root.index()
            )));
        }
        if let Some(p) = parent[root.index()] {
            return Err(Invalid(format!(
                "scene {} lists node {} as a root, but node {p} is its parent",
                scene.index(),
                root.index()
            )));
        }
    }
    Ok(scene)
}

/// A light as the file gives it: kind, vector, colour, photometric intensity.
type RawLight = (LightKind, Vec3, Vec3, f32);

/// Walks the scene's nodes without recursion, adding each primitive in
/// world space to `out`; returns the lights met on the way, and the
/// base-colour texture the mesh's coordinates address.
fn flatten(
    scene: &gltf::Scene,
    buffers: &[Bytes],
    file: &str,
    out: &mut Imported,
    draco: HashMap<(usize, usize), super::draco::Primitive>,
) -> Result<(Vec<RawLight>, Option<usize>), LoadError> {
    let invalid = invalid_in(file);
    let mut raw_lights = Vec::new();
    let mut decoded = Decoded {
        draco,
        ..Decoded::default()
    };
    // (node, parent's world transform).
    let mut stack: Vec<(gltf::Node, Mat4)> = scene.nodes().map(|n| (n, Mat4::IDENTITY)).collect();
    while let Some((node, parent_world)) = stack.pop() {
        let local = Mat4::from_cols_array_2d(&node.transform().matrix());
        if !local.is_finite() {
            return Err(invalid(format!(
                "node {}: its transform contains NaN or Inf",
                node.index()
            )));
        }
        let world = parent_world * local;
        if !world.is_finite() {
            return Err(invalid(format!(
                "node {}: its world transform overflows",
                node.index()
            )));
        }
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                let at = Placement {
                    world,
                    node: node.index(),
                    mesh: mesh.index(),
                };
                add_primitive(out, &prim, buffers, &mut decoded, &at, file)?;
                out.specular = out.specular.or_else(|| specular_of(&prim));
            }
        }
        if let Some(light) = node.light() {
            raw_lights.extend(raw_light(&light, world));
        }
        for c in node.children() {
            stack.push((c, world));
        }
    }
    Ok((raw_lights, decoded.texture))
}

/// k_s from a primitive's `KHR_materials_specular` (factor × colour), if usable.
fn specular_of(prim: &gltf::Primitive) -> Option<Vec3> {
    let s = prim.material().specular()?;
    let c = Vec3::from_array(s.specular_color_factor()) * s.specular_factor();
    (c.is_finite() && c.min_element() >= 0.0).then_some(c)
}

/// A `KHR_lights_punctual` light placed by its node's world transform.
fn raw_light(light: &gltf::khr_lights_punctual::Light, world: Mat4) -> Option<RawLight> {
    let color = Vec3::from_array(light.color());
    let intensity = light.intensity();
    if !(color.is_finite() && intensity.is_finite() && intensity >= 0.0) {
        return None;
    }
    Some(match light.kind() {
        gltf::khr_lights_punctual::Kind::Directional => {
            // A directional light shines along its node's −Z: towards it is +Z.
            // Under a zero scale it has no direction and lights nothing: dropped.
            let towards = world.transform_vector3(Vec3::Z).normalize_or_zero();
            if towards == Vec3::ZERO {
                return None;
            }
            (LightKind::Directional, towards, color, intensity)
        }
        // Spot lights are treated as point lights (no cone in the model).
        _ => (
            LightKind::Point,
            world.transform_point3(Vec3::ZERO),
            color,
            intensity,
        ),
    })
}

/// The file's lights with intensities scaled so the brightest has the
/// seed's I_p, keeping their ratios; at most `MAX_LIGHTS`.
fn scale_lights(raw: Vec<RawLight>) -> Vec<Light> {
    let brightest = raw.iter().map(|l| l.3).fold(0.0f32, f32::max);
    raw.into_iter()
        .take(super::MAX_LIGHTS)
        .map(|(kind, vector, color, intensity)| Light {
            kind,
            vector,
            color,
            intensity: if brightest > 0.0 {
                super::seed::LIGHT_INTENSITY * intensity / brightest
            } else {
                0.0
            },
        })
        .collect()
}

/// Every primitive's attribute (and morph target) accessor index names an
/// accessor that exists.
fn check_attribute_indices(json: &gltf::json::Root) -> Result<(), Invalid> {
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

/// One buffer's bytes. Buffers that name the same source share them: the
/// GLB chunk is never copied, and an external file is read once.
type Bytes = Arc<[u8]>;

/// The buffers' bytes, each source read once and every byte counted against
/// the load's budget before it is read or decoded.
fn load_buffers(
    doc: &gltf::Document,
    blob: Option<&[u8]>,
    file: &str,
    resources: &Resources,
    budget: &mut Budget,
    compression: &Compression,
) -> Result<Vec<Bytes>, LoadError> {
    let invalid = invalid_in(file);
    let blob: Option<Bytes> = blob.map(Arc::from);
    if let Some(b) = &blob {
        budget
            .spend(b.len() as u64, || "the GLB binary chunk".into())
            .map_err(|e| invalid(e.0))?;
    }
    let mut files: HashMap<std::path::PathBuf, Bytes> = HashMap::new();
    let mut out = Vec::new();
    let mut placeholders: Vec<(usize, Vec<u8>)> = Vec::new();
    for b in doc.buffers() {
        if compression.placeholders.contains(&b.index()) {
            // Zeros until the compressed views are decoded into it.
            let len = b.length() as u64;
            budget
                .spend(len, || {
                    format!(
                        "buffer {} (decoded from EXT_meshopt_compression)",
                        b.index()
                    )
                })
                .map_err(|e| invalid(e.0))?;
            placeholders.push((b.index(), vec![0; len as usize]));
            out.push(Bytes::from(Vec::new()));
            continue;
        }
        let data = match b.source() {
            gltf::buffer::Source::Bin => blob.clone().ok_or_else(|| {
                invalid(format!(
                    "buffer {} refers to the GLB binary chunk, but there is none",
                    b.index()
                ))
            })?,
            gltf::buffer::Source::Uri(uri) => match uri.strip_prefix("data:") {
                Some(rest) => Arc::from(
                    data_uri(rest, &format!("buffer {}", b.index()), budget)
                        .map_err(|e| invalid(e.0))?,
                ),
                None => external(
                    uri,
                    &format!("buffer {}", b.index()),
                    file,
                    resources,
                    budget,
                    &mut files,
                )?,
            },
        };
        if (data.len() as u64) < b.length() as u64 {
            return Err(invalid(format!(
                "buffer {} declares {} bytes but holds {}",
                b.index(),
                b.length(),
                data.len()
            )));
        }
        out.push(data);
    }
    for c in &compression.views {
        decode_view(doc, c, &out, &mut placeholders).map_err(|e| invalid(e.0))?;
    }
    for (i, data) in placeholders {
        out[i] = Bytes::from(data);
    }
    Ok(out)
}

/// Decodes one compressed view into its placeholder parent (a view whose
/// parent has bytes of its own is read from those, as any loader would).
fn decode_view(
    doc: &gltf::Document,
    c: &Compressed,
    buffers: &[Bytes],
    placeholders: &mut [(usize, Vec<u8>)],
) -> Result<(), Invalid> {
    let at = |what: String| {
        Invalid(format!(
            "buffer view {}: EXT_meshopt_compression {what}",
            c.view
        ))
    };
    let view = doc
        .views()
        .nth(c.view)
        .ok_or_else(|| at("names no view".into()))?;
    let Some((_, parent)) = placeholders
        .iter_mut()
        .find(|(i, _)| *i == view.buffer().index())
    else {
        return Ok(());
    };
    if c.count.checked_mul(c.stride) != Some(view.length() as u64) {
        return Err(at(format!(
            "holds {} × {} bytes, but the view is {} bytes",
            c.count,
            c.stride,
            view.length()
        )));
    }
    let source = buffers
        .get(c.buffer)
        .and_then(|b| {
            let start = usize::try_from(c.offset).ok()?;
            b.get(start..start.checked_add(usize::try_from(c.length).ok()?)?)
        })
        .ok_or_else(|| {
            at(format!(
                "reads bytes {}+{} of buffer {}, which it does not hold",
                c.offset, c.length, c.buffer
            ))
        })?;
    let end = view.offset().checked_add(view.length());
    let target = end
        .and_then(|end| parent.get_mut(view.offset()..end))
        .ok_or_else(|| at(format!("writes past buffer {}", view.buffer().index())))?;
    super::meshopt::decode(
        c.mode,
        c.filter,
        c.count as usize,
        c.stride as usize,
        source,
        target,
    )
    .map_err(|e| at(e.0))
}

/// A `data:` URI's payload, decoded after its decoded size is budgeted.
/// `what` names its owner in errors ("buffer 2", "image 0").
fn data_uri(rest: &str, what: &str, budget: &mut Budget) -> Result<Vec<u8>, Invalid> {
    let (meta, payload) = rest
        .split_once(',')
        .ok_or_else(|| Invalid(format!("{what}: data URI has no ',' before its payload")))?;
    if !meta.ends_with(";base64") {
        return Err(Invalid(format!(
            "{what}: data URI is not base64 (\"data:{}…\"); only base64 is supported",
            printable(&meta.chars().take(40).collect::<String>())
        )));
    }
    budget.spend(payload.len() as u64 / 4 * 3, || {
        format!("{what}'s data URI")
    })?;
    base64::engine::general_purpose::STANDARD
        .decode(payload)
        .map_err(|e| Invalid(format!("{what}: data URI is not valid base64: {e}")))
}

/// An external buffer or image (`what`): confined to the model's folder, a
/// regular file, read once however many buffers name it, within the budget.
fn external(
    uri: &str,
    what: &str,
    file: &str,
    resources: &Resources,
    budget: &mut Budget,
    files: &mut HashMap<std::path::PathBuf, Bytes>,
) -> Result<Bytes, LoadError> {
    let Resources::Dir(dir) = resources else {
        return Err(LoadError::Invalid {
            file: file.to_string(),
            reason: format!(
                "{what} is the external file {}; load a .glb or a .gltf with embedded data instead",
                printable(uri)
            ),
        });
    };
    let io = |reason: String| LoadError::Io {
        file: file.to_string(),
        what: format!("{what} ({})", printable(uri)),
        reason,
    };
    let path = read::confined(dir, uri).map_err(|e| io(e.to_string()))?;
    if let Some(bytes) = files.get(&path) {
        return Ok(bytes.clone());
    }
    let limit = MAX_FILE_BYTES.min(budget.left());
    let bytes: Bytes = match read::read_regular(&path, limit) {
        Err(read::ReadError::TooLarge(_)) if limit < MAX_FILE_BYTES => {
            return Err(io(format!(
                "it would take the load past its {}-byte budget",
                budget.limit
            )));
        }
        other => Arc::from(other.map_err(|e| io(e.to_string()))?),
    };
    budget
        .spend(bytes.len() as u64, || what.to_string())
        .map_err(|e| io(e.0))?;
    files.insert(path, bytes.clone());
    Ok(bytes)
}

/// Every buffer view lies inside its buffer, and every accessor (and sparse
/// part) inside its view: then reading can never overrun.
fn check_views_and_accessors(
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
fn check_attribute_types(prim: &gltf::Primitive) -> Result<(), Invalid> {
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
struct Placement {
    world: Mat4,
    node: usize,
    mesh: usize,
}

/// One primitive's attributes, read and checked; shared with every other
/// primitive (or instance) that uses the same accessors.
struct Attributes {
    positions: Arc<Vec<Vec3>>,
    normals: Option<Arc<Vec<Vec3>>>,
    colors: Option<Arc<Vec<Vec3>>>,
    indices: Arc<Vec<u32>>,
}

/// Accessors decoded so far, by index: each is read once per load, however
/// many primitives or instances use it (the budget counts it once).
#[derive(Default)]
struct Decoded {
    vec2: HashMap<usize, Arc<Vec<Vec2>>>,
    /// The model's one base-colour texture: the first one a primitive uses.
    texture: Option<usize>,
    /// Draco primitives by (mesh, primitive); decoding one fills the
    /// caches above under its accessors' indices.
    draco: HashMap<(usize, usize), super::draco::Primitive>,
    /// The Draco primitives decoded so far (once each, however many instances).
    draco_done: HashSet<(usize, usize)>,
    vec3: HashMap<usize, Arc<Vec<Vec3>>>,
    colors: HashMap<usize, Arc<Vec<Vec3>>>,
    indices: HashMap<usize, Arc<Vec<u32>>>,
}

/// `read` once for accessor `index`, then from `cache`.
fn cached<T>(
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
fn read_attributes(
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
fn dequantize(c: f32, max: f32, normalized: bool) -> f32 {
    if normalized { (c / max).max(-1.0) } else { c }
}

/// Reads a Vec3 accessor as f32 vectors (see [`read_floats`]).
fn read_vec3(a: &gltf::Accessor, buffers: &[Bytes]) -> Option<Vec<Vec3>> {
    Some(
        read_floats::<3>(a, buffers)?
            .into_iter()
            .map(Vec3::from_array)
            .collect(),
    )
}

/// Reads a Vec2 accessor (texture coordinates) as f32 vectors (see [`read_floats`]).
fn read_vec2(a: &gltf::Accessor, buffers: &[Bytes]) -> Option<Vec<Vec2>> {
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
fn read_floats<const N: usize>(a: &gltf::Accessor, buffers: &[Bytes]) -> Option<Vec<[f32; N]>>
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

/// The primitive's texture coordinates for the model's one base-colour
/// texture: (u, v, 1) per vertex with `KHR_texture_transform` applied. None
/// if its material has no base-colour texture, or another one than the
/// model's (counted in `ignored`).
fn texture_coordinates(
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
        .map(|&uv| super::texture::transform_uv(uv, offset, rotation, scale).extend(1.0))
        .collect();
    if let Some(k) = uvs.iter().position(|uv| !uv.is_finite()) {
        return Err(invalid(format!(
            "TEXCOORD_{set} accessor {}: element {k} is NaN or Inf (after KHR_texture_transform)",
            a.index()
        )));
    }
    Ok(Some(uvs))
}

/// The primitive's base colour factor (non-negative; white if unusable).
fn base_color(prim: &gltf::Primitive) -> Vec3 {
    let base = Vec3::from_slice(&prim.material().pbr_metallic_roughness().base_color_factor()[..3]);
    if base.is_finite() {
        base.max(Vec3::ZERO)
    } else {
        Vec3::ONE
    }
}

fn add_primitive(
    out: &mut Imported,
    prim: &gltf::Primitive,
    buffers: &[Bytes],
    decoded: &mut Decoded,
    at: &Placement,
    file: &str,
) -> Result<(), LoadError> {
    let here = format!(
        "node {}, mesh {}, primitive {}",
        at.node,
        at.mesh,
        prim.index()
    );
    let invalid = |reason: String| LoadError::Invalid {
        file: file.to_string(),
        reason: format!("{here}: {reason}"),
    };
    use gltf::mesh::Mode;
    let mode = prim.mode();
    if !matches!(
        mode,
        Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan
    ) {
        out.skipped_primitives += 1;
        return Ok(());
    }
    check_attribute_types(prim).map_err(|e| invalid(e.0))?;
    decode_draco(prim, at.mesh, buffers, decoded, &invalid)?;
    let a = read_attributes(prim, buffers, decoded, &invalid)?;
    let triangles = triangulate(mode, &a.indices);
    if out.mesh.triangle_count() + triangles.len() > MAX_TRIANGLES {
        return Err(invalid(format!(
            "the scene has more than {MAX_TRIANGLES} triangles"
        )));
    }
    let uvs = texture_coordinates(
        prim,
        buffers,
        decoded,
        (a.positions.len(), &mut out.textures_ignored),
        &invalid,
    )?;
    let uv = |i: usize| uvs.as_ref().map_or(Vec3::ZERO, |u| u[i]);
    let base = base_color(prim);
    let tint = |i: usize| base * a.colors.as_ref().map_or(Vec3::ONE, |c| c[i]);
    // A vertex in world space; only the vertices this instance emits are
    // transformed (a primitive without normals emits just its triangles').
    let overflow = || invalid("a vertex's world position overflows f32".into());
    let world = |i: usize| {
        let p = at.world.transform_point3(a.positions[i]);
        if p.is_finite() {
            Ok(p)
        } else {
            Err(overflow())
        }
    };
    // A mirroring transform turns counter-clockwise into clockwise: swap to keep front faces.
    let mirrored = Mat3::from_mat4(at.world).determinant() < 0.0;
    let wind = |[a, b, c]: [u32; 3]| if mirrored { [a, c, b] } else { [a, b, c] };
    let m = &mut out.mesh;
    if uvs.is_some() && m.uvs.is_none() {
        // The vertices before this primitive sample no texture: w = 0.
        m.uvs = Some(vec![Vec3::ZERO; m.positions.len()]);
    }
    match &a.normals {
        Some(normals) => {
            let normal_matrix = super::normal_matrix(Mat3::from_mat4(at.world));
            let start = m.positions.len() as u32;
            for (i, n) in normals.iter().enumerate() {
                m.positions.push(world(i)?);
                // A unit normal per vertex after the normal matrix, so the
                // render doesn't depend on where a transform lives (docs/gltf.md).
                // A zero or non-finite one is kept as zero: the shader's guard handles it.
                let n = (normal_matrix * *n).normalize_or_zero();
                m.normals.push(if n.is_finite() { n } else { Vec3::ZERO });
                m.colors.get_or_insert_with(Vec::new).push(tint(i));
                if let Some(u) = &mut m.uvs {
                    u.push(uv(i));
                }
            }
            for t in triangles {
                m.indices.extend(wind(t).map(|i| start + i));
            }
        }
        None => {
            // glTF §3.7.2.1: without normals, flat normals.
            out.flat_normals_added = true;
            for t in triangles {
                let t = wind(t);
                let [pa, pb, pc] = [
                    world(t[0] as usize)?,
                    world(t[1] as usize)?,
                    world(t[2] as usize)?,
                ];
                let n = (pb - pa).cross(pc - pa).normalize_or_zero();
                for (i, p) in t.into_iter().zip([pa, pb, pc]) {
                    m.indices.push(m.positions.len() as u32);
                    m.positions.push(p);
                    m.normals.push(n);
                    m.colors.get_or_insert_with(Vec::new).push(tint(i as usize));
                    if let Some(u) = &mut m.uvs {
                        u.push(uv(i as usize));
                    }
                }
            }
        }
    }
    Ok(())
}

/// Decodes a `KHR_draco_mesh_compression` primitive's stream (once per
/// load) into the accessor caches, so the primitive then reads as any
/// other. The stream may hold no more points and triangles than the
/// primitive's accessors declare, which the budget counted.
fn decode_draco(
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
        let Some((n, components)) = draco_name(&semantic) else {
            continue;
        };
        if accessor.count() != points {
            return Err(invalid(format!(
                "{n} accessor {} has {} elements, but POSITION has {points}",
                accessor.index(),
                accessor.count()
            )));
        }
        if let Some((_, id)) = d.attributes.iter().find(|(a, _)| *a == n) {
            wanted.push((n, *id, components));
            targets.push((semantic, accessor.index()));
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
    for ((semantic, accessor), (n, values)) in targets.into_iter().zip(out.attributes) {
        if values.iter().any(|v| !v.is_finite()) {
            return Err(invalid(format!("its Draco {n} holds NaN or Inf")));
        }
        match semantic {
            S::Positions | S::Normals => {
                let v = values.chunks_exact(3).map(Vec3::from_slice).collect();
                decoded.vec3.insert(accessor, Arc::new(v));
            }
            S::Colors(_) => {
                let v = values.chunks_exact(4).map(Vec3::from_slice).collect();
                decoded.colors.insert(accessor, Arc::new(v));
            }
            _ => {
                let v = values.chunks_exact(2).map(Vec2::from_slice).collect();
                decoded.vec2.insert(accessor, Arc::new(v));
            }
        }
    }
    decoded.indices.insert(index.index(), Arc::new(out.indices));
    Ok(())
}

/// The glTF attribute names phong-lab reads from a Draco stream, with the
/// components it reads of each.
fn draco_name(s: &gltf::Semantic) -> Option<(String, usize)> {
    use gltf::Semantic as S;
    match s {
        S::Positions => Some(("POSITION".to_string(), 3)),
        S::Normals => Some(("NORMAL".to_string(), 3)),
        S::Colors(0) => Some(("COLOR_0".to_string(), 4)),
        S::TexCoords(n) => Some((format!("TEXCOORD_{n}"), 2)),
        _ => None,
    }
}

/// The bytes a Draco primitive's stream decodes to, as its accessors
/// declare them (every attribute the stream holds, in its declared type,
/// and the indices as u32): the ceiling given to the decoder, and what the
/// budget counts for the decoder's own copy.
fn draco_bytes(prim: &gltf::Primitive, d: &super::draco::Primitive) -> u64 {
    let attributes: u64 = prim
        .attributes()
        .filter(|(s, _)| d.attributes.iter().any(|(n, _)| *n == s.to_string()))
        .map(|(_, a)| (a.count() as u64).saturating_mul(a.size() as u64))
        .fold(0, u64::saturating_add);
    let indices = prim.indices().map_or(0, |a| a.count() as u64 * 4);
    attributes.saturating_add(indices)
}

/// Triangle lists from the three triangle modes.
fn triangulate(mode: gltf::mesh::Mode, ix: &[u32]) -> Vec<[u32; 3]> {
    use gltf::mesh::Mode;
    match mode {
        Mode::TriangleStrip => (2..ix.len())
            .map(|i| {
                // Every other triangle of a strip is reversed to keep the winding.
                if i % 2 == 0 {
                    [ix[i - 2], ix[i - 1], ix[i]]
                } else {
                    [ix[i - 1], ix[i - 2], ix[i]]
                }
            })
            .collect(),
        Mode::TriangleFan => (2..ix.len()).map(|i| [ix[0], ix[i - 1], ix[i]]).collect(),
        _ => ix.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
    }
}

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
