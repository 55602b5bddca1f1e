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

// Flat: one normal per triangle, its geometric normal, on the same indexed
// mesh Gouraud and Phong draw (no flattened copy). Within a triangle the
// interpolated view-space position lies in the triangle's plane, so the
// cross product of its screen-space derivatives is the plane's normal, in
// the helper invocations of the 2x2 quad too (they evaluate the same
// triangle), as three.js's normal_fragment_begin does for flatShading.
// WebGPU's framebuffer y points down, so cross(dpdy, dpdx) faces the eye
// for any triangle seen; wgpu's GL backend draws upside down into a flipped
// framebuffer, so its dFdy has the same sense. The winding's normal is that
// on a front face and its opposite on a back face (front_facing).
struct FlatOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) view_pos: vec3<f32>,
#if VERTEX_COLORS
    // Only with vertex colours: a constant 1 is no varying (each one costs
    // the rasterizer per triangle; see docs/accuracy.md, "Where the time goes").
    @location(2) tint: vec3<f32>,
#endif
#if TEXTURED
    @location(3) uv: vec3<f32>,
#endif
#if MODEL_MATRIX_NORMALS
    // The mistake needs the face's normal in the mesh's own space.
    @location(4) local_pos: vec3<f32>,
#endif
}

@vertex
fn vs_flat(v: VertexIn) -> FlatOut {
    var out: FlatOut;
    out.clip = frame.clip_from_local * vec4<f32>(v.position, 1.0);
    out.view_pos = (frame.view_from_local * vec4<f32>(v.position, 1.0)).xyz;
#if VERTEX_COLORS
    out.tint = v.color;
#endif
#if TEXTURED
    out.uv = v.uv;
#endif
#if MODEL_MATRIX_NORMALS
    out.local_pos = v.position;
#endif
    return out;
}

// How far the face normal's direction can be off: each derivative is the
// difference of two interpolated positions, each within about 2 ulps
// (2^-23 relative each) of |p|, so the angle is off by at most that over
// each step's length, summed. At the seed's 640x480 this is about 3e-4;
// measured errors are 10 to 30 times smaller (docs/accuracy.md, "Flat from
// derivatives").
fn face_normal_rounding(p: vec3<f32>, dx: vec3<f32>, dy: vec3<f32>) -> f32 {
    let e = 4.0 * 1.2e-7 * sqrt(dot(p, p));
    let steps = inverseSqrt(max(dot(dx, dx), 1e-30)) + inverseSqrt(max(dot(dy, dy), 1e-30));
    return min(e * steps, 1.0);
}

// The face's normal towards the eye (before any branch: derivatives need
// uniform control flow); sets the terminator to its rounding. Not unit
// length: phong_model normalizes it, as it does Phong's interpolated one
// (under the no-renormalization mistake it does not, so it is normalized
// here: a face normal is unit length in any case).
fn face_normal(in: FlatOut) -> vec3<f32> {
    let dx = dpdx(in.view_pos);
    let dy = dpdy(in.view_pos);
    terminator = face_normal_rounding(in.view_pos, dx, dy);
#if USER_MODEL
    // Your model is handed a unit face normal, as it was before derivatives.
    let toward_eye = safe_normalize(cross(dy, dx));
#else
#if NO_RENORMALIZE
    let toward_eye = safe_normalize(cross(dy, dx));
#else
    let toward_eye = cross(dy, dx);
#endif
#endif
#if MODEL_MATRIX_NORMALS
    // The mistake: the face's normal in the mesh's space taken to view space
    // by the model-view matrix instead of its inverse transpose, kept on the
    // eye's side as the correct one is.
    let local = cross(dpdy(in.local_pos), dpdx(in.local_pos));
    let wrong = safe_normalize((frame.view_from_local * vec4<f32>(local, 0.0)).xyz);
    return select(-wrong, wrong, dot(wrong, toward_eye) >= 0.0);
#else
    return toward_eye;
#endif
}

@fragment
fn fs_flat(in: FlatOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let toward_eye = face_normal(in);
#if VERTEX_COLORS
    var tint = in.tint;
#else
    var tint = vec3<f32>(1.0);
#endif
#if TEXTURED
    tint *= texel(in.uv);
#endif
    // The winding's normal; a double-sided back face is lit with it negated.
    var n = select(-toward_eye, toward_eye, front);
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

// Phong: the normal is interpolated (perspective-correct), and the model
// runs per fragment on the renormalized normal (inside phong_model). The
// position is not a varying of its own: the view-space depth rides in the
// normal's fourth lane (perspective-correct, so exact for a linear z), and
// the pixel gives the rest (`view_position`). One vec4 instead of two vec3s:
// on fine meshes the vertex stage's output is what Phong pays for (on the
// H100, 1.125 -> 1.081 its floor on the 512-segment torus; docs/accuracy.md,
// "One varying for Phong").
struct PhongOut {
    @builtin(position) clip: vec4<f32>,
    // xyz: the view-space normal; w: the view-space depth.
    @location(0) normal_depth: vec4<f32>,
#if VERTEX_COLORS
    @location(2) tint: vec3<f32>,
#endif
#if TEXTURED
    @location(3) uv: vec3<f32>,
#endif
}

@vertex
fn vs_phong(v: VertexIn) -> PhongOut {
    var out: PhongOut;
    out.clip = frame.clip_from_local * vec4<f32>(v.position, 1.0);
    let depth = (frame.view_from_local * vec4<f32>(v.position, 1.0)).z;
    // A unit normal per vertex after the normal matrix, as three.js and the
    // Khronos viewer do: under a non-uniform scale the transformed normals'
    // lengths differ from vertex to vertex, and interpolating them unequal
    // would weight the fragment's normal towards the longer ones. Guarded:
    // zero-length and cancelling normals are hard cases.
    out.normal_depth = vec4<f32>(safe_normalize(view_normal(v.normal)), depth);
#if VERTEX_COLORS
    out.tint = v.color;
#endif
#if TEXTURED
    out.uv = v.uv;
#endif
    return out;
}

@fragment
fn fs_phong(in: PhongOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
#if VERTEX_COLORS
    var tint = in.tint;
#else
    var tint = vec3<f32>(1.0);
#endif
#if TEXTURED
    tint *= texel(in.uv);
#endif
    var n = in.normal_depth.xyz;
#if DOUBLE_SIDED
    if !front {
        n = -n;
    }
#endif
    let p = view_position(in.clip.xy, in.normal_depth.w);
#if PROBE
    return probe_pixel(p, phong_model(p, n, tint));
#else
    return display(phong_model(p, n, tint));
#endif
}

// The view-space point seen at framebuffer pixel centre `pixel` at view
// depth z (negative in front of the eye): x and y scale with -z from the
// target's centre (`FrameUniforms::unproject`). Two roundings a coordinate,
// where interpolating the position took the rasterizer's barycentrics and
// three products; the same on every backend (WGSL's pixel centres, y down;
// wgpu's GL backend flips both clip and framebuffer, so they agree).
fn view_position(pixel: vec2<f32>, z: f32) -> vec3<f32> {
    let u = frame.unproject;
    return vec3<f32>(-z * ((pixel - u.xy) * u.zw), z);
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
