// The Phong reflection model, written once and used by every interpolation scheme.
//
// Mirrors `src/model/mod.rs` (the f64 reference). Any change here must be made
// there too: the tests compare the two pixel by pixel.
//
//   I = Ia*ka + sum over lights of Ip * (kd * max(N.L, 0) + ks * max(R.V, 0)^n)
//   L = normalize(light - p), V = normalize(eye - p), R = reflect(-L, N)
//
// The specular factor comes from the key's lobe file (shaders/lobes/*.wgsl),
// through `specular_lobe`, which src/render/shader.rs writes: Phong's is
// max(R.V, 0)^n, Blinn-Phong's max(N.H, 0)^n, H = normalize(L + V).
//
// All vectors are in view space, where the eye sits at the origin.
//
// This file is specialized before compilation (src/render/shader.rs), with
// the features of its table (`FEATURES`). `#if NAME` / `#else` / `#endif`
// keep or drop the lines between them, so a term a scene does not use is
// absent from the compiled shader. `#when NAME` is a branch inside a
// function: the same in a specialized variant, and a runtime `if` on the
// uniforms in the "uber" variant, the benchmark's baseline, which keeps
// every `#if` that has a runtime test. POINT_LIGHT_COUNT and
// DIRECTIONAL_LIGHT_COUNT become literals (or uniform reads in the uber variant).
//
// Guards: WGSL lets an implementation assume that no NaN or Inf occurs, so a
// NaN produced first and "cleaned up" by max() afterwards is indeterminate.
// Every guard below therefore runs *before* the operation it protects.

// Keep in sync with `render::uniforms::GpuLight`.
struct Light {
    // Point light: xyz is the position in view space.
    // Directional light: xyz is the unit direction towards the light, in view space.
    vector: vec4<f32>,
    // rgb: Ip (colour times intensity), used for both diffuse and specular.
    color: vec4<f32>,
}

// Keep in sync with `render::uniforms::FrameUniforms`.
struct Frame {
    clip_from_local: mat4x4<f32>,
    view_from_local: mat4x4<f32>,
    // Inverse transpose of the upper 3x3 of view_from_local, computed on the CPU.
    normal_from_local: mat3x3<f32>,
    // rgb: Ia.
    ambient: vec4<f32>,
    ka: vec4<f32>,
    kd: vec4<f32>,
    ks: vec4<f32>,
    // x: the shininess exponent n; y, z: linear and quadratic attenuation.
    params: vec4<f32>,
    // x: point lights, y: directional lights (lights[x..x+y]), z: term flags
    // and the lobe's index from bit 4 (`FEATURES` and `LOBE_SHIFT` in
    // src/render/shader.rs; read by the uber variant only).
    counts: vec4<u32>,
    lights: array<Light, 16>,
    // The user's model's parameters (`@param`), in slot order.
    user: array<vec4<f32>, 2>,
    // x: the probe variant's slot to write (shaders/probe.wgsl); unused elsewhere.
    probe: vec4<u32>,
    // xy: the target's centre in pixels; zw: view-space x and y per pixel at
    // depth -1 (`FrameUniforms::unproject`; read by `view_position`).
    unproject: vec4<f32>,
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

#if SPECULAR
// max(x, 0)^n with the conventions of the reference, for the lobe files.
fn specular_power(r_dot_v: f32, n: f32) -> f32 {
    // Guard: dot products of unit vectors can round above 1; a base above 1
    // raised to n = 1e4 would blow up.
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
    // Guard: pow(0, n) is exp2(n * log2(0)) = exp2(-Inf) on many GPUs;
    // log2(0) must never be evaluated.
    if rv <= 0.0 {
        return 0.0;
    }
    return pow(rv, n);
}
#endif

#if ATTENUATION
// 1 / (1 + kl*d + kq*d^2), the classic OpenGL form with a constant term of 1.
fn attenuation(d: vec3<f32>) -> f32 {
    let m = max(max(abs(d.x), abs(d.y)), abs(d.z));
    // Guard (case: the light on the surface): distance 0 attenuates nothing.
    if !(m > 1e-30) {
        return 1.0;
    }
    // Scaled first, so the length itself cannot overflow.
    let dist = m * length(d / m);
    // Guard (case: a light 1e20 away): d^2 overflows f32 beyond ~1.8e19;
    // the limit of the expression there is 0 for any kq > 0 or kl > 0.
    if dist > 1e18 {
        return 0.0;
    }
    return 1.0 / (1.0 + frame.params.y * dist + frame.params.z * dist * dist);
}
#endif

#if PHYSICAL_FALLOFF
// three.js's point-light falloff: 1 / max(d^2, 0.01), windowed by
// saturate(1 - (d / cutoff)^4)^2 where the cutoff (frame.params.w) is > 0.
fn physical_falloff(d: vec3<f32>) -> f32 {
    let m = max(max(abs(d.x), abs(d.y)), abs(d.z));
    // Guard (case: the light on the surface): the floor of 0.01 holds.
    if !(m > 1e-30) {
        return 100.0;
    }
    let dist = m * length(d / m);
    // Guard (case: a light 1e20 away): d^2 overflows f32; the limit is 0.
    if dist > 1e18 {
        return 0.0;
    }
    let f = 1.0 / max(dist * dist, 0.01);
    // The cutoff's window, without a branch: a branch here made lavapipe's
    // vertex stage (Gouraud) about 40 ms a draw, whatever the mesh
    // (docs/accuracy.md). Guard: r is held at 2, past which the window is 0
    // anyway, so r^4 cannot overflow; a cutoff of 0 (none) selects 1.
    let cutoff = frame.params.w;
    let r = min(dist / max(cutoff, 1e-30), 2.0);
    let w = clamp(1.0 - r * r * r * r, 0.0, 1.0);
    return f * select(1.0, w * w, cutoff > 0.0);
}
#endif

#if FRESNEL
// Schlick's Fresnel with F90 = 1 on V.H, in three.js's fit:
// F0 + (1 - F0) * 2^((-5.55473 x - 6.98316) x), F0 = k_s.
fn fresnel_schlick(f0: vec3<f32>, v: vec3<f32>, l: vec3<f32>) -> vec3<f32> {
    let x = clamp(dot(v, safe_normalize(l + v)), 0.0, 1.0);
    let f = exp2((-5.55473 * x - 6.98316) * x);
    return f0 * (1.0 - f) + vec3<f32>(f);
}
#endif

// The model's value in two parts: what the tint (vertex colour, texel)
// multiplies, the k_a and k_d terms, and the specular term, which it does
// not. Gouraud interpolates them apart when a texture is sampled per fragment.
struct Shade {
    tinted: vec3<f32>,
    specular: vec3<f32>,
}

// Where the lit side begins: N·L above this. 0, except under Flat, whose
// normal comes from the position's derivatives and is known only to the
// rounding of positions over a pixel's step (fs_flat sets it, per fragment; your
// own model's light_term may read it too):
// a light that close to the face's horizon is taken as below it, so that
// the model's cut at N·L = 0 does not flicker with that rounding.
var<private> terminator: f32 = 0.0;

#if USER_MODEL
// light_term and phong_parts are the user's model's (src/render/shader.rs,
// USER_PARTS_WGSL): the lab's per-light model is not compiled beside it.
#else
// One light's diffuse and specular contribution. l is the unit direction
// towards the light (or zero), n the unit normal (or zero), v towards the eye.
fn light_term(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, radiance: vec3<f32>, tint: vec3<f32>) -> Shade {
    var s = Shade(vec3<f32>(0.0), vec3<f32>(0.0));
    let n_dot_l = dot(n, l);
    // No diffuse and no specular on the side facing away from the light.
    if n_dot_l > terminator {
#when DIFFUSE
        s.tinted = radiance * (frame.kd.rgb * tint * n_dot_l);
#endif
#when SPECULAR
#if FRESNEL
        let ks = fresnel_schlick(frame.ks.rgb, v, l);
#else
        let ks = frame.ks.rgb;
#endif
        s.specular = radiance * (ks * specular_lobe(n, v, l, n_dot_l, frame.params.x));
#endif
    }
    return s;
}

// The model at one surface point, in its two parts. p and n are in view
// space; n need not be unit length (it is normalized here, with the guard
// above). tint is the vertex colour (1 without vertex colours; the texel
// too, where it is known), multiplying k_a and k_d.
fn phong_parts(p: vec3<f32>, n_in: vec3<f32>, tint: vec3<f32>) -> Shade {
#if NO_RENORMALIZE
    // The teaching mistake: the interpolated normal used as it arrives.
    let n = n_in;
#else
    let n = safe_normalize(n_in);
#endif
    let v = safe_normalize(-p);
    var s = Shade(vec3<f32>(0.0), vec3<f32>(0.0));
#when AMBIENT
    s.tinted += frame.ambient.rgb * frame.ka.rgb * tint;
#endif
#if PROBE
    probe_point(n_in, n, v, tint, s.tinted);
#endif
#when POINT_LIGHTS
    for (var i = 0u; i < POINT_LIGHT_COUNT; i++) {
        let d = frame.lights[i].vector.xyz - p;
        var radiance = frame.lights[i].color.rgb;
#when ATTENUATION
        radiance *= attenuation(d);
#endif
#if PHYSICAL_FALLOFF
        radiance *= physical_falloff(d);
#endif
        let t = light_term(n, v, safe_normalize(d), radiance, tint);
#if PROBE
        probe_light(i, n, v, safe_normalize(d), radiance, t);
#endif
        s.tinted += t.tinted;
        s.specular += t.specular;
    }
#endif
#when DIRECTIONAL_LIGHTS
    for (var i = 0u; i < DIRECTIONAL_LIGHT_COUNT; i++) {
        let light = frame.lights[POINT_LIGHT_COUNT + i];
        let t = light_term(n, v, light.vector.xyz, light.color.rgb, tint);
#if PROBE
        probe_light(POINT_LIGHT_COUNT + i, n, v, light.vector.xyz, light.color.rgb, t);
#endif
        s.tinted += t.tinted;
        s.specular += t.specular;
    }
#endif
    return s;
}
#endif

// The model at one surface point: both parts summed.
fn phong_model(p: vec3<f32>, n_in: vec3<f32>, tint: vec3<f32>) -> vec3<f32> {
    let s = phong_parts(p, n_in, tint);
    return s.tinted + s.specular;
}

// Display value: the model's intensities, clamped, with no sRGB encoding
// (the original wrote them straight to a WebGL canvas). The UNCLAMPED variant
// writes the raw intensities to a float target, for the NaN/range checks.
fn display(c: vec3<f32>) -> vec4<f32> {
#if UNCLAMPED
    return vec4<f32>(c, 1.0);
#else
#if SRGB_OUTPUT
    return vec4<f32>(srgb_encode(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0))), 1.0);
#else
    return vec4<f32>(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
#endif
#endif
}

#if SRGB_OUTPUT
// The sRGB transfer function of linear values in [0, 1]. Guard: pow of 0
// is never evaluated (the linear segment covers c <= 0.0031308).
fn srgb_encode(c: vec3<f32>) -> vec3<f32> {
    let curve = 1.055 * pow(max(c, vec3<f32>(0.0031308)), vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(curve, 12.92 * c, c <= vec3<f32>(0.0031308));
}
#endif
