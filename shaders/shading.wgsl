// The three interpolation schemes, each a vertex and fragment entry point
// around `phong_model` (lighting.wgsl, which is prepended to this file).
//
// Mirrors the schemes in `src/model/raycast.rs`.
// VERTEX_COLORS and DOUBLE_SIDED are always resolved at the text level.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
#if VERTEX_COLORS
    @location(2) color: vec3<f32>,
#endif
}

fn vertex_tint(v: VertexIn) -> vec3<f32> {
#if VERTEX_COLORS
    return v.color;
#else
    return vec3<f32>(1.0);
#endif
}

// Gouraud: the model runs per vertex and the colour is interpolated.
struct GouraudOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
#if DOUBLE_SIDED
    // Two-sided lighting: the back face's colour, with the normal negated.
    @location(1) back_color: vec3<f32>,
#endif
}

@vertex
fn vs_gouraud(v: VertexIn) -> GouraudOut {
    let p = (frame.view_from_local * vec4<f32>(v.position, 1.0)).xyz;
    let n = frame.normal_from_local * v.normal;
    var out: GouraudOut;
    out.clip = frame.clip_from_local * vec4<f32>(v.position, 1.0);
    // Unclamped: the clamp happens per fragment, as a WebGL framebuffer
    // clamps gl_FragColor, so interpolation sees the model's intensities.
    out.color = phong_model(p, n, vertex_tint(v));
#if DOUBLE_SIDED
    out.back_color = phong_model(p, -n, vertex_tint(v));
#endif
    return out;
}

@fragment
fn fs_gouraud(in: GouraudOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
#if DOUBLE_SIDED
    if !front {
        return display(in.back_color);
    }
#endif
    return display(in.color);
}

// Phong: position and normal are interpolated (perspective-correct), and the
// model runs per fragment on the renormalized normal (inside phong_model).
// Flat uses the same stages on a mesh whose vertices carry their face's
// normal, so the normal is constant over each triangle.
struct PhongOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) view_pos: vec3<f32>,
    @location(1) view_normal: vec3<f32>,
    @location(2) tint: vec3<f32>,
}

@vertex
fn vs_phong(v: VertexIn) -> PhongOut {
    var out: PhongOut;
    out.clip = frame.clip_from_local * vec4<f32>(v.position, 1.0);
    out.view_pos = (frame.view_from_local * vec4<f32>(v.position, 1.0)).xyz;
    // A unit normal per vertex after the normal matrix, as three.js and the
    // Khronos viewer do: under a non-uniform scale the transformed normals'
    // lengths differ from vertex to vertex, and interpolating them unequal
    // would weight the fragment's normal towards the longer ones. Guarded:
    // zero-length and cancelling normals are hard cases.
    out.view_normal = safe_normalize(frame.normal_from_local * v.normal);
    out.tint = vertex_tint(v);
    return out;
}

@fragment
fn fs_phong(in: PhongOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    var n = in.view_normal;
#if DOUBLE_SIDED
    if !front {
        n = -n;
    }
#endif
    return display(phong_model(in.view_pos, n, in.tint));
}

// The benchmark's floor: the least a rasterizer can do with the scheme's own
// vertex and index buffers and depth state. The vertex stage reads the
// position alone and writes nothing but the clip position; the fragment stage
// writes a constant. Every row of the bench is given as a ratio to it.
struct FloorIn {
    @location(0) position: vec3<f32>,
}

@vertex
fn vs_floor(v: FloorIn) -> @builtin(position) vec4<f32> {
    return frame.clip_from_local * vec4<f32>(v.position, 1.0);
}

@fragment
fn fs_floor() -> @location(0) vec4<f32> {
    return vec4<f32>(0.5, 0.5, 0.5, 1.0);
}
