// Blinn-Phong: the half vector's cosine, with the same exponent n, as the
// built-in "blinn" computes it.
fn shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, m: Material) -> vec3<f32> {
    let N = normalize(n);
    var L = light.vector;
    if !light.directional {
        L = normalize(light.vector - p);
    }
    let V = normalize(eye - p);
    let n_dot_l = dot(N, L);
    if n_dot_l <= 0.0 {
        return vec3<f32>(0.0);
    }
    let H = normalize(L + V);
    let n_dot_h = max(dot(N, H), 0.0);
    return light.color * (m.kd * n_dot_l + m.ks * pow(n_dot_h, m.n));
}
