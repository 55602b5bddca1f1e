// One mistake: N·L not clamped at zero and no gate at all, so the side away
// from the light goes negative: a light behind subtracts from the ambient.
fn shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, m: Material) -> vec3<f32> {
    let N = normalize(n);
    var L = light.vector;
    if !light.directional {
        L = normalize(light.vector - p);
    }
    let V = normalize(eye - p);
    let R = reflect(-L, N);
    return light.color * (m.kd * dot(N, L) + m.ks * pow(max(dot(R, V), 0.0), m.n));
}
