// The three interpolation schemes, each a vertex and fragment entry point
// around `phong_model` (lighting.wgsl, which is prepended to this file).
//
// Mirrors the schemes in `src/model/raycast.rs`.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
}

// Gouraud: the model runs per vertex and the colour is interpolated.
struct GouraudOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
}

@vertex
fn vs_gouraud(v: VertexIn) -> GouraudOut {
    let p = (frame.view_from_local * vec4<f32>(v.position, 1.0)).xyz;
    let n = frame.normal_from_local * v.normal;
    var out: GouraudOut;
    out.clip = frame.clip_from_local * vec4<f32>(v.position, 1.0);
    // Unclamped: the clamp happens per fragment, as a WebGL framebuffer
    // clamps gl_FragColor, so interpolation sees the model's intensities.
    out.color = phong_model(p, n);
    return out;
}

@fragment
fn fs_gouraud(in: GouraudOut) -> @location(0) vec4<f32> {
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
}

@vertex
fn vs_phong(v: VertexIn) -> PhongOut {
    var out: PhongOut;
    out.clip = frame.clip_from_local * vec4<f32>(v.position, 1.0);
    out.view_pos = (frame.view_from_local * vec4<f32>(v.position, 1.0)).xyz;
    out.view_normal = frame.normal_from_local * v.normal;
    return out;
}

@fragment
fn fs_phong(in: PhongOut) -> @location(0) vec4<f32> {
    return display(phong_model(in.view_pos, in.view_normal));
}

// A constant colour: the cheapest fragment work with the same geometry and
// depth state, used as the benchmark's "null" row.
@fragment
fn fs_null(in: PhongOut) -> @location(0) vec4<f32> {
    return vec4<f32>(frame.kd.rgb, 1.0);
}
