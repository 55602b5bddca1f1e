//! Every node of the scene flattened into one world-space mesh.

use super::*;

/// The scene `scene_index` names (else the default scene, else the first),
/// whose listed roots really are roots.
pub(super) fn pick_scene<'a>(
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

/// Walks the scene's nodes without recursion, adding each primitive in
/// world space to `out`; returns the lights met on the way, and the
/// base-colour texture the mesh's coordinates address.
pub(super) fn flatten(
    scene: &gltf::Scene,
    buffers: &[Bytes],
    file: &str,
    out: &mut Imported,
    draco: HashMap<(usize, usize), super::draco::Primitive>,
) -> Result<(Vec<RawLight>, Option<usize>), LoadError> {
    let mut raw_lights = Vec::new();
    let mut decoded = Decoded {
        draco,
        ..Decoded::default()
    };
    // Single-sided primitives first, then double-sided ones, so that each
    // kind is one range of triangles (`Mesh::double_sided_from`).
    for double_sided in [false, true] {
        let start = out.mesh.triangle_count();
        let pass = Pass {
            double_sided,
            first: !double_sided,
        };
        walk(
            scene,
            buffers,
            out,
            &mut decoded,
            &mut raw_lights,
            pass,
            file,
        )?;
        if double_sided && out.mesh.triangle_count() > start {
            out.mesh.double_sided_from = Some(start);
        }
    }
    Ok((raw_lights, decoded.texture))
}

/// Which primitives one walk over the nodes adds.
#[derive(Clone, Copy)]
struct Pass {
    /// Those whose material is double-sided, or the others.
    double_sided: bool,
    /// The first walk: it collects the lights and counts what is left out.
    first: bool,
}

/// One walk over the scene's nodes without recursion, adding the primitives
/// `pass` selects in world space to `out`.
fn walk(
    scene: &gltf::Scene,
    buffers: &[Bytes],
    out: &mut Imported,
    decoded: &mut Decoded,
    raw_lights: &mut Vec<RawLight>,
    pass: Pass,
    file: &str,
) -> Result<(), LoadError> {
    let invalid = invalid_in(file);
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
            let at = Placement {
                world: mesh_world(&node, world, out, pass.first),
                node: node.index(),
                mesh: mesh.index(),
                weights: super::morph::default_weights(&node, &mesh),
            };
            let chosen = mesh
                .primitives()
                .filter(|p| p.material().double_sided() == pass.double_sided);
            for prim in chosen {
                add_primitive(out, &prim, buffers, decoded, &at, file)?;
                out.specular = out.specular.or_else(|| specular_of(&prim));
            }
        }
        if pass.first
            && let Some(light) = node.light()
        {
            raw_lights.extend(raw_light(&light, world));
        }
        for c in node.children() {
            stack.push((c, world));
        }
    }
    Ok(())
}

/// Where `node`'s mesh is drawn: at the node's `world` transform, except a
/// skinned mesh. glTF 2.0 §3.7.3 applies only the joints' transforms to
/// one, ignoring its node's; phong-lab does not apply the joints, so it
/// draws the bind pose, the positions as the file gives them (noted).
fn mesh_world(node: &gltf::Node, world: Mat4, out: &mut Imported, count: bool) -> Mat4 {
    if node.skin().is_none() {
        return world;
    }
    if count {
        out.left_out.skinned += 1;
    }
    Mat4::IDENTITY
}

pub(super) fn add_primitive(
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
    if prim.morph_targets().next().is_some() {
        out.left_out.morphed += 1;
    }
    let a = super::morph::morph(prim, a, &at.weights, buffers, decoded, &invalid)?;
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
            let normal_matrix = crate::scene::normal_matrix(Mat3::from_mat4(at.world));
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

/// Triangle lists from the three triangle modes.
pub(super) fn triangulate(mode: gltf::mesh::Mode, ix: &[u32]) -> Vec<[u32; 3]> {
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
