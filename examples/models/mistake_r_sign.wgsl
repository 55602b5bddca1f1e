// One mistake: R = reflect(L, N), the light's direction reflected the wrong
// way round (without the seed's cancelling V). The highlight leaves the
// mirror point.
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
    let R = reflect(L, N);
    return light.color * (m.kd * n_dot_l + m.ks * pow(max(dot(R, V), 0.0), m.n));
}
