//! The importer floor: glTF 2.0 (`.gltf` with external or `data:` buffers,
//! and `.glb`), every node of a scene flattened into one world-space mesh.
//! What reads files is not the scene: this floor stands above `scene` and
//! makes its `Scene`s ([`Scene::from_import`]).
//!
//! Everything read from the file is checked before it is used, so a bad file
//! gives a [`LoadError`] naming the file and what is wrong, never a panic, an
//! unbounded allocation or a hang. The gltf crate panics on some invalid
//! files; that is contained too.
//!
//! The load runs in phases, one file each: the container and JSON checks
//! (`container`), the extensions (`extensions`: one entry each), the budget
//! (`budget`), buffers and confined reads (`buffers`, [`read`]), accessors
//! and quantization (`accessors`), [`meshopt`], Draco ([`draco`] and
//! `draco_glue`), textures (`texture`), materials and lights (`materials`),
//! flattening (`flatten`), and mesh operations (`mesh_ops`).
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

use crate::scene::{Framing, Light, LightKind, Mesh, Scene, seed};

mod accessors;
mod budget;
mod buffers;
mod container;
pub mod draco;
mod draco_glue;
mod extensions;
mod flatten;
mod materials;
mod mesh_ops;
pub mod meshopt;
mod morph;
pub mod read;
pub mod resolve;
mod texture;

use accessors::*;
use budget::*;
use buffers::*;
use container::*;
use draco_glue::*;
use extensions::*;
use flatten::*;
use materials::*;
use texture::*;

pub use extensions::{EXTENSIONS, Extension, SUPPORTED_REQUIRED_EXTENSIONS};
pub use mesh_ops::{smooth_cost, smooth_normals};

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

/// Text from a file, safe for a terminal: the one quoting helper every
/// message uses ([`crate::scene::quote`]), which writes control and bidi
/// characters as `\u{…}` and cuts a text past a message's length.
pub use crate::scene::quote::printable;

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
    /// What the file has that is not drawn (for [`Imported::notes`]).
    pub left_out: LeftOut,
    /// The bytes the load counted against [`LOAD_BUDGET`] before allocating.
    pub budgeted_bytes: u64,
    /// The budget the load was counted against ([`LOAD_BUDGET`], or the
    /// limit given to [`load_bytes_within`]): [`Imported::smooth`] counts
    /// against it too.
    pub budget_limit: u64,
    /// The file, as errors name it.
    pub name: String,
    /// The file, by size and content (what a link names it by).
    pub source: crate::scene::FileId,
}

/// What a file has that phong-lab draws without, counted for the notes.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LeftOut {
    /// Animations: none is played, the rest pose is drawn.
    pub animations: usize,
    /// Cameras: the view is framed on the model instead.
    pub cameras: usize,
    /// Instances of skinned meshes, drawn in their bind pose.
    pub skinned: usize,
    /// Primitive instances with morph targets, drawn at their default weights.
    pub morphed: usize,
}

impl LeftOut {
    /// One note per kind left out.
    fn notes(&self) -> impl Iterator<Item = String> {
        let LeftOut {
            animations,
            cameras,
            skinned,
            morphed,
        } = *self;
        [
            (animations > 0).then(|| {
                format!("{animations} animation(s) are not played: the rest pose is drawn")
            }),
            (cameras > 0).then(|| {
                format!("{cameras} camera(s) of the file are not used: the view is framed on the model")
            }),
            (skinned > 0).then(|| {
                format!(
                    "{skinned} skinned mesh instance(s) are drawn in their bind pose: the skin's joints are not applied, and the mesh's own node transform is ignored as glTF §3.7.3 says"
                )
            }),
            (morphed > 0).then(|| {
                format!(
                    "{morphed} primitive(s) with morph targets are drawn at their default weights only (morph animation is not played)"
                )
            }),
        ]
        .into_iter()
        .flatten()
    }
}

impl Imported {
    /// What the load left out or added, for the viewer to say (none if nothing).
    pub fn notes(&self) -> Option<String> {
        let mut notes: Vec<String> = self.left_out.notes().collect();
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
    /// noting it in `source`; refused, the mesh unchanged, where what that
    /// allocates ([`smooth_cost`]) would take the load past its budget.
    pub fn smooth(&mut self) -> Result<(), LoadError> {
        let mut budget = Budget {
            limit: self.budget_limit,
            spent: self.budgeted_bytes,
        };
        let vertices = self.mesh.positions.len();
        budget
            .spend(smooth_cost(&self.mesh), || {
                format!("smoothing its normals ({vertices} vertices welded)")
            })
            .map_err(|e| invalid_in(&self.name)(e.0))?;
        self.mesh = smooth_normals(&self.mesh);
        self.budgeted_bytes = budget.spent;
        self.source.smoothed = true;
        Ok(())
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
    let (mut gltf, compression, animations) = parse_document(bytes, file)?;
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
        gltf.blob.take(),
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
        left_out: LeftOut {
            animations,
            cameras: doc.cameras().count(),
            ..LeftOut::default()
        },
        budgeted_bytes: 0,
        budget_limit: limit,
        name: file.to_string(),
        source: crate::scene::FileId::of(bytes),
    };
    let (raw_lights, texture) = flatten(&scene, &buffers, file, &mut out, compression.draco)?;
    if out.mesh.indices.is_empty() {
        return Err(invalid(format!(
            "scene {} has no triangles ({} primitive(s) were points or lines)",
            scene.index(),
            out.skipped_primitives
        )));
    }
    // Refused here, naming the model's extent, not later as a camera or
    // light flag the user never gave (issue 24 item 17).
    crate::scene::Framing::of(out.mesh.bounds()).map_err(|e| invalid(e.to_string()))?;
    if let Some(index) = texture {
        out.mesh.texture =
            load_texture(doc, index, &buffers, file, &resources, &mut budget)?.map(Arc::new);
        out.texture_undecodable = out.mesh.texture.is_none().then_some(index);
    }
    out.budgeted_bytes = budget.spent;
    out.lights = scale_lights(raw_lights);
    Ok(out)
}

impl Scene {
    /// A scene around an imported glTF: the file's colours (k_a = k_d = 1
    /// times the vertex colours), its k_s if it has one, its lights, or one
    /// light placed relative to the bounds as the seed's is to the torus; the
    /// camera framed on the bounds.
    pub fn from_import(imported: Imported) -> Self {
        let mut s = Scene::seed();
        s.set_file_mesh(imported.mesh, imported.source);
        s.material.ka = Vec3::ONE;
        s.material.kd = Vec3::ONE;
        if let Some(ks) = imported.specular {
            s.material.ks = ks;
        }
        // load_inner refused bounds no camera can frame; an Imported built
        // by hand past them keeps the seed's camera and light.
        let framing = Framing::of(s.mesh().bounds()).ok();
        if let Some(f) = &framing {
            s.frame(f);
        }
        if !imported.lights.is_empty() {
            s.lights = imported.lights;
        } else if let Some(f) = &framing {
            // The seed's light sits where it does for the torus' outer radius.
            s.lights = vec![Light::point(f.light, seed::light_color())];
        }
        s
    }
}
