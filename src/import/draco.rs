//! `KHR_draco_mesh_compression`: one primitive's Draco stream decoded with
//! the `draco-core` crate, under limits taken from the primitive's own
//! accessors (which the load's budget has already counted).

use draco_core::{DataType, DecodeLimits, DecoderBuffer, MeshDecoder};

/// A primitive's extension object: the view holding the stream, and the
/// Draco attribute id of each glTF attribute it holds.
#[derive(Clone, Debug, PartialEq)]
pub struct Primitive {
    /// The buffer view of the compressed stream.
    pub view: usize,
    /// That view's buffer, byte offset and length, as the JSON gives them.
    pub bytes: (usize, u64, u64),
    /// (glTF attribute name, Draco unique id).
    pub attributes: Vec<(String, u32)>,
}

/// What the stream decodes to.
#[derive(Debug, Default)]
pub struct Decoded {
    /// Points (vertices).
    pub points: usize,
    /// Three point indices per triangle.
    pub indices: Vec<u32>,
    /// Per glTF attribute name: `components` f32s per point, normalized
    /// integers mapped to [0, 1] or [−1, 1] as glTF reads them.
    pub attributes: Vec<(String, Vec<f32>)>,
}

/// Why a stream could not be decoded.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct DracoError(pub String);

/// Decodes `bytes`, refusing a stream of more than `triangles` triangles
/// before it allocates them, one whose attribute values would take more
/// than `max_bytes` (the accessors' declared sizes, which the load's budget
/// counted), and one that decodes to other counts than `points` and
/// `triangles` before anything is read out of it. `wanted` gives each
/// attribute's name, id and components: its accessor's, which the stream's
/// attribute must have too (a 2-component POSITION is refused, never
/// padded with z = 0).
pub fn decode(
    bytes: &[u8],
    wanted: &[(String, u32, usize)],
    (points, triangles): (u64, u64),
    max_bytes: u64,
) -> Result<Decoded, DracoError> {
    // draco-core checks the face count and the decoded bytes of a mesh
    // stream; its point limit applies to point clouds only.
    let limits = DecodeLimits::default()
        .with_max_points(points)
        .with_max_faces(triangles)
        .with_max_decoded_bytes(max_bytes);
    let mut buffer = DecoderBuffer::new(bytes).with_limits(limits);
    let mut mesh = draco_core::Mesh::new();
    MeshDecoder::new()
        .decode(&mut buffer, &mut mesh)
        .map_err(|e| DracoError(format!("the Draco stream does not decode ({e})")))?;
    let n = mesh.num_points();
    if n as u64 != points || mesh.num_faces() as u64 != triangles {
        return Err(DracoError(format!(
            "the Draco stream holds {n} points and {} triangles, but the accessors declare {points} and {triangles}",
            mesh.num_faces()
        )));
    }
    let mut out = Decoded {
        points: n,
        indices: Vec::with_capacity(mesh.num_faces() * 3),
        attributes: Vec::new(),
    };
    for face in mesh.faces() {
        for p in face {
            if p.0 as usize >= n {
                return Err(DracoError(format!(
                    "a triangle names point {}, but the stream has {n}",
                    p.0
                )));
            }
            out.indices.push(p.0);
        }
    }
    for (name, id, components) in wanted {
        let a = mesh.attribute_by_unique_id(*id).ok_or_else(|| {
            DracoError(format!(
                "{name} names Draco attribute {id}, which the stream lacks"
            ))
        })?;
        if usize::from(a.num_components()) != *components {
            return Err(DracoError(format!(
                "{name} is Draco attribute {id} of {} component(s), but its accessor has {components}",
                a.num_components()
            )));
        }
        let mut values = a.read_f32s(n, *components);
        if a.normalized() {
            let max = match a.data_type() {
                DataType::Uint8 => 255.0,
                DataType::Int8 => 127.0,
                DataType::Uint16 => 65535.0,
                DataType::Int16 => 32767.0,
                _ => 1.0,
            };
            values.iter_mut().for_each(|v| *v = (*v / max).max(-1.0));
        }
        out.attributes.push((name.clone(), values));
    }
    Ok(out)
}
