// The Phong reflection model, written once and used by every interpolation scheme.
//
// Mirrors `src/model/mod.rs` (the f64 reference). Any change here must be made
// there too: the tests compare the two pixel by pixel.
//
//   I = Ia*ka + Ip * (kd * max(N.L, 0) + ks * max(R.V, 0)^n)
//   L = normalize(light - p), V = normalize(eye - p), R = reflect(-L, N)
//
// All vectors are in view space, where the eye sits at the origin.
//
// Guards: WGSL lets an implementation assume that no NaN or Inf occurs, so a
// NaN produced first and "cleaned up" by max() afterwards is indeterminate.
// Every guard below therefore runs *before* the operation it protects.

// Keep in sync with `render::uniforms::FrameUniforms`.
struct Frame {
    clip_from_local: mat4x4<f32>,
    view_from_local: mat4x4<f32>,
    // Inverse transpose of the upper 3x3 of view_from_local, computed on the CPU.
    normal_from_local: mat3x3<f32>,
    // xyz: the light's position in view space.
    light_pos_view: vec4<f32>,
    // rgb: Ip, used for both the diffuse and the specular term.
    light_color: vec4<f32>,
    // rgb: Ia.
    ambient: vec4<f32>,
    ka: vec4<f32>,
    kd: vec4<f32>,
    ks: vec4<f32>,
    // x: the shininess exponent n.
    params: vec4<f32>,
}

@group(0) @binding(0) var<uniform> frame: Frame;

// Normalizes v, returning the zero vector for a zero-length v.
//
// The vector is first divided by its largest component, so that dot(v, v)
// never overflows (case: a light 1e20 units away, where d*d is Inf in f32)
// nor underflows (case: scenes at 1e-6 scale). The check for zero comes before
// the division (cases: the light on the surface, the eye on the surface,
// zero-length vertex normals, normals that cancel across a triangle).
fn safe_normalize(v: vec3<f32>) -> vec3<f32> {
    let m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    // Guard: m is 0 (or a denormal that would make 1/m overflow) -> no direction.
    if !(m > 1e-30) {
        return vec3<f32>(0.0);
    }
    let s = v / m;
    // dot(s, s) lies in [1, 3] here, so inverseSqrt is always finite.
    return s * inverseSqrt(dot(s, s));
}

// max(R.V, 0)^n with the conventions of the reference.
fn specular_power(r_dot_v: f32, n: f32) -> f32 {
    // Guard: dot products of unit vectors can round above 1; pow of a base
    // above 1 with n = 1e4 would blow up.
    let rv = min(r_dot_v, 1.0);
    // Guard: the lobe does not extend behind the reflection direction, and
    // pow(0, 0) is undefined, so R.V < 0 gives no specular for every n.
    if rv < 0.0 {
        return 0.0;
    }
    // Guard (case: shininess 0): x^0 = 1 for every x >= 0 by convention;
    // pow(0, 0) must never be evaluated.
    if n <= 0.0 {
        return 1.0;
    }
    // Guard: pow(0, n) is evaluated as exp2(n * log2(0)) = exp2(-Inf) on
    // many GPUs; log2(0) must never be evaluated.
    if rv <= 0.0 {
        return 0.0;
    }
    return exp2(n * log2(rv));
}

// The model at one surface point. p and n are in view space; n need not be
// unit length (it is normalized here, with the guard above).
fn phong_model(p: vec3<f32>, n_in: vec3<f32>) -> vec3<f32> {
    let n = safe_normalize(n_in);
    let l = safe_normalize(frame.light_pos_view.xyz - p);
    let v = safe_normalize(-p);
    let ambient = frame.ambient.rgb * frame.ka.rgb;
    let n_dot_l = dot(n, l);
    // No diffuse and no specular on the side facing away from the light.
    if !(n_dot_l > 0.0) {
        return ambient;
    }
    let r = reflect(-l, n);
    let spec = specular_power(dot(r, v), frame.params.x);
    return ambient + frame.light_color.rgb * (frame.kd.rgb * n_dot_l + frame.ks.rgb * spec);
}

// Display value: the model's intensities, clamped, with no sRGB encoding
// (the original wrote them straight to a WebGL canvas).
fn display(c: vec3<f32>) -> vec4<f32> {
    return vec4<f32>(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
}
