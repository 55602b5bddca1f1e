// The seed's fragment shader as the course assignment wrote it, in WGSL.
// Two sign errors that cancel: R = reflect(L, N) instead of reflect(-L, N),
// and V = normalize(p) instead of normalize(eye - p), so R·V comes out
// right. One that doesn't: the interpolated normal is never renormalized,
// which darkens the middle of every triangle under Phong interpolation.
fn shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, m: Material) -> vec3<f32> {
    let N = n;
    var L = light.vector;
    if !light.directional {
        L = normalize(light.vector - p);
    }
    let V = normalize(p);
    let n_dot_l = dot(N, L);
    if n_dot_l <= 0.0 {
        return vec3<f32>(0.0);
    }
    let R = reflect(L, N);
    return light.color * (m.kd * n_dot_l + m.ks * pow(max(dot(R, V), 0.0), m.n));
}
