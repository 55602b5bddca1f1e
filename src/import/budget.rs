//! The load budget: every byte a load will hold, counted from the JSON
//! before anything is allocated ([`plan`]), and spent as it is.

use super::*;

/// Bytes a load has committed to, against its limit.
pub(super) struct Budget {
    pub(super) limit: u64,
    pub(super) spent: u64,
}

impl Budget {
    pub(super) fn new(limit: u64) -> Self {
        Budget { limit, spent: 0 }
    }

    pub(super) fn left(&self) -> u64 {
        self.limit - self.spent
    }

    /// Commits `bytes` more, or says what would have gone past the limit.
    pub(super) fn spend(
        &mut self,
        bytes: u64,
        what: impl FnOnce() -> String,
    ) -> Result<(), Invalid> {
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

/// An accessor's element count and size, from the JSON's own 64-bit
/// numbers (the crate's `count()` is `usize`, 32 bits in the browser).
pub(super) fn element_count(doc: &gltf::Document, a: &gltf::Accessor) -> u64 {
    doc.as_json()
        .accessors
        .get(a.index())
        .map_or(0, |json| json.count.0)
}

/// Every primitive under `scene`'s nodes, instances included.
pub(super) fn scene_primitives<'a>(
    scene: &gltf::Scene<'a>,
) -> impl Iterator<Item = gltf::Primitive<'a>> {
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
pub(super) fn texture_set(prim: &gltf::Primitive) -> Option<u32> {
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
pub(super) fn plan(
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
    let mut morph_peak: u64 = 0;
    let mut stack: Vec<gltf::Node> = scene.nodes().collect();
    while let Some(node) = stack.pop() {
        stack.extend(node.children());
        let Some(mesh) = node.mesh() else { continue };
        let weights = super::morph::default_weights(&node, &mesh);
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
            // Morph targets at the default weights: their displacements,
            // decoded once, and one instance's morphed copy at a time.
            let targets = super::morph::weighted(&prim, &weights);
            let displacements = targets
                .iter()
                .flat_map(|(t, _)| super::morph::displacement_accessors(&prim, t));
            for a in used.into_iter().flatten().chain(displacements) {
                spend_decoded(doc, &a, &mut decoded, budget)?;
            }
            morph_peak = morph_peak.max(super::morph::morph_bytes(&prim, &weights, vertices));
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
    budget.spend(morph_peak, || {
        "the morphed copy of a primitive at its default weights".into()
    })
}

/// Counts accessor `a` decoded, once per load (`decoded` holds those
/// counted): as f32 ×3 (attributes, morph displacements), ×2 (texture
/// coordinates) or u32 (indices).
fn spend_decoded(
    doc: &gltf::Document,
    a: &gltf::Accessor,
    decoded: &mut HashSet<usize>,
    budget: &mut Budget,
) -> Result<(), Invalid> {
    if !decoded.insert(a.index()) {
        return Ok(());
    }
    let count = element_count(doc, a);
    let each = match a.dimensions() {
        gltf::accessor::Dimensions::Scalar => 4,
        gltf::accessor::Dimensions::Vec2 => 8,
        _ => 12,
    };
    budget.spend(count.saturating_mul(each), || {
        format!("accessor {} ({count} elements)", a.index())
    })
}
