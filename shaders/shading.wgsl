// The three interpolation schemes, each a vertex and fragment entry point
// around `phong_model` (lighting.wgsl, which is prepended to this file).
//
// Mirrors the schemes in `src/model/raycast.rs`.
// VERTEX_COLORS, TEXTURED and DOUBLE_SIDED are always resolved at the text level.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
#if VERTEX_COLORS
    @location(2) color: vec3<f32>,
#endif
#if TEXTURED
    // (u, v, w): w = 1 where the vertex's material samples the texture, 0 where not.
    @location(3) uv: vec3<f32>,
#endif
}

// A vertex normal in view space: by the normal matrix (the inverse
// transpose), or, as the teaching mistake, by the model-view matrix itself.
fn view_normal(n: vec3<f32>) -> vec3<f32> {
#if MODEL_MATRIX_NORMALS
    return (frame.view_from_local * vec4<f32>(n, 0.0)).xyz;
#else
    return frame.normal_from_local * n;
#endif
}

fn vertex_tint(v: VertexIn) -> vec3<f32> {
#if VERTEX_COLORS
    return v.color;
#else
    return vec3<f32>(1.0);
#endif
}

#if TEXTURED
@group(1) @binding(0) var base_color_texture: texture_2d<f32>;
@group(1) @binding(1) var base_color_sampler: sampler;

// The base-colour texel at uvw.xy in linear light (the texture's sRGB format
// decodes it before filtering), or 1 where w = 0. Sampled in uniform control
// flow, before any branch, as implicit-derivative sampling requires.
fn texel(uvw: vec3<f32>) -> vec3<f32> {
    let t = textureSample(base_color_texture, base_color_sampler, uvw.xy).rgb;
    return mix(vec3<f32>(1.0), t, uvw.z);
}
#endif

// Gouraud: the model runs per vertex and the colour is interpolated. With a
// texture, the tinted part and the specular part are interpolated apart and
// the texel multiplies the first per fragment: the model is linear in the
// tint, so this is the model with the texel as tint, interpolated as Gouraud
// interpolates everything else.
struct GouraudOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec3<f32>,
#if PROBE
    // The probe's surface point (the colour is interpolated; nothing else is).
    @location(5) view_pos: vec3<f32>,
#endif
#if DOUBLE_SIDED
    // Two-sided lighting: the back face's colour, with the normal negated.
    @location(1) back_color: vec3<f32>,
#endif
#if TEXTURED
    @location(2) specular: vec3<f32>,
    @location(3) uv: vec3<f32>,
#if DOUBLE_SIDED
    @location(4) back_specular: vec3<f32>,
#endif
#endif
}

@vertex
fn vs_gouraud(v: VertexIn) -> GouraudOut {
    let p = (frame.view_from_local * vec4<f32>(v.position, 1.0)).xyz;
    let n = view_normal(v.normal);
    var out: GouraudOut;
    out.clip = frame.clip_from_local * vec4<f32>(v.position, 1.0);
#if PROBE
    out.view_pos = p;
#endif
    // Unclamped: the clamp happens per fragment, as a WebGL framebuffer
    // clamps gl_FragColor, so interpolation sees the model's intensities.
#if TEXTURED
    let front = phong_parts(p, n, vertex_tint(v));
    out.color = front.tinted;
    out.specular = front.specular;
    out.uv = v.uv;
#if DOUBLE_SIDED
    let back = phong_parts(p, -n, vertex_tint(v));
    out.back_color = back.tinted;
    out.back_specular = back.specular;
#endif
#else
    out.color = phong_model(p, n, vertex_tint(v));
#if DOUBLE_SIDED
    out.back_color = phong_model(p, -n, vertex_tint(v));
#endif
#endif
    return out;
}

@fragment
fn fs_gouraud(in: GouraudOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let c = gouraud_color(in, front);
#if PROBE
    return probe_pixel(in.view_pos, c);
#else
    return display(c);
#endif
}

// The fragment's interpolated colour (front or back), the texel applied.
fn gouraud_color(in: GouraudOut, front: bool) -> vec3<f32> {
#if TEXTURED
    let t = texel(in.uv);
#if DOUBLE_SIDED
    if !front {
        return in.back_color * t + in.back_specular;
    }
#endif
    return in.color * t + in.specular;
#else
#if DOUBLE_SIDED
    if !front {
        return in.back_color;
    }
#endif
    return in.color;
#endif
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
#if TEXTURED
    @location(3) uv: vec3<f32>,
#endif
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
    out.view_normal = safe_normalize(view_normal(v.normal));
    out.tint = vertex_tint(v);
#if TEXTURED
    out.uv = v.uv;
#endif
    return out;
}

@fragment
fn fs_phong(in: PhongOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    var tint = in.tint;
#if TEXTURED
    tint *= texel(in.uv);
#endif
    var n = in.view_normal;
#if DOUBLE_SIDED
    if !front {
        n = -n;
    }
#endif
#if PROBE
    return probe_pixel(in.view_pos, phong_model(in.view_pos, n, tint));
#else
    return display(phong_model(in.view_pos, n, tint));
#endif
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
