// The probe variant (feature PROBE): one pixel's intermediates, as this
// shader computes them, for the pixel probe (src/render/probe.rs reads them).
//
// The fragment records each step into `probe_record` and returns the slot
// `frame.probe.x` names instead of its colour; the probe draws the frame
// once per slot into a float target, scissored to the probed pixel. Slots
// (one vec4 each; keep in sync with `render::probe::Slot`):
//
//   0  the surface point p (view space), w = 1: the pixel was covered
//   1  the normal as it arrived, w = its length
//   2  N, the normal the model used
//   3  V
//   4  the ambient term
//   5  the sum, unclamped
//   6  the sum clamped to [0, 1] (and sRGB-encoded where the output is):
//      what an 8-bit target stores, rounded
//   7  the tint (vertex colour, texel) that multiplies k_a and k_d
//   8 + 6i + 0  light i: L, w = 1
//            1  R or H (the lobe's vector), w = R.V or N.H before clamping
//            2  x = N.L, y = max(N.L, 0), z = the cosine clamped to [0, 1], w = the cosine^n
//            3  the diffuse term
//            4  the specular term
//            5  I_p after attenuation
//
// Under Gouraud the model runs per vertex: only slots 0, 5 and 6 are the
// fragment's (the rest are zero), and the probe takes the vertices' steps
// from the f64 model. No normal variant carries any of this (a naga check).

var<private> probe_record: array<vec4<f32>, PROBE_SLOTS>;

// The point's steps before the lights: the normal, V, the tint, the ambient term.
fn probe_point(n_in: vec3<f32>, n: vec3<f32>, v: vec3<f32>, tint: vec3<f32>, ambient: vec3<f32>) {
    // The length scaled as safe_normalize scales it, so that it cannot overflow.
    let m = max(max(abs(n_in.x), abs(n_in.y)), abs(n_in.z));
    var len = 0.0;
    if m > 1e-30 {
        len = m * length(n_in / m);
    }
    probe_record[1] = vec4<f32>(n_in, len);
    probe_record[2] = vec4<f32>(n, 0.0);
    probe_record[3] = vec4<f32>(v, 0.0);
    probe_record[4] = vec4<f32>(ambient, 0.0);
    probe_record[7] = vec4<f32>(tint, 0.0);
}

// Light i's steps; t is what light_term returned for it.
fn probe_light(i: u32, n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, radiance: vec3<f32>, t: Shade) {
    let base = 8u + 6u * i;
    let n_dot_l = dot(n, l);
    let r = probe_lobe_vector(n, v, l);
    let c = probe_lobe_cosine(n, v, r);
#if SPECULAR
    let power = specular_power(c, frame.params.x);
#else
    let power = 0.0;
#endif
    probe_record[base] = vec4<f32>(l, 1.0);
    probe_record[base + 1u] = vec4<f32>(r, c);
    probe_record[base + 2u] = vec4<f32>(n_dot_l, max(n_dot_l, 0.0), clamp(c, 0.0, 1.0), power);
    probe_record[base + 3u] = vec4<f32>(t.tinted, 0.0);
    probe_record[base + 4u] = vec4<f32>(t.specular, 0.0);
    probe_record[base + 5u] = vec4<f32>(radiance, 0.0);
}

// The fragment's point and colour recorded, and the slot asked for returned.
fn probe_pixel(p: vec3<f32>, c: vec3<f32>) -> vec4<f32> {
    probe_record[0] = vec4<f32>(p, 1.0);
    probe_record[5] = vec4<f32>(c, 0.0);
#if SRGB_OUTPUT
    probe_record[6] = vec4<f32>(srgb_encode(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0))), 0.0);
#else
    probe_record[6] = vec4<f32>(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0)), 0.0);
#endif
    let r = probe_record[min(frame.probe.x, PROBE_SLOTS - 1u)];
    // frame.probe.y: 0 the slot as it is (the probe's passes), 1 a vector
    // as colour, 2 one lane (frame.probe.z) as grey (the term views).
    switch frame.probe.y {
        case 1u: {
            return vec4<f32>(r.xyz * 0.5 + 0.5, 1.0);
        }
        case 2u: {
            return vec4<f32>(vec3<f32>(r[min(frame.probe.z, 3u)]), 1.0);
        }
        default: {
            return r;
        }
    }
}

// Your model's light i: its direction, radiance and what `shade` returned
// (recorded as the specular term; its own steps are its own).
fn probe_user_light(i: u32, l: vec3<f32>, radiance: vec3<f32>, c: vec3<f32>) {
    let base = 8u + 6u * i;
    probe_record[base] = vec4<f32>(l, 1.0);
    probe_record[base + 4u] = vec4<f32>(c, 0.0);
    probe_record[base + 5u] = vec4<f32>(radiance, 0.0);
}
