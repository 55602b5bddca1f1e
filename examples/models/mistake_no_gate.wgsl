// One mistake: the specular term without the N·L > 0 gate, so a light
// behind the surface can still put a highlight on it.
fn shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, m: Material) -> vec3<f32> {
    let N = normalize(n);
    var L = light.vector;
    if !light.directional {
        L = normalize(light.vector - p);
    }
    let V = normalize(eye - p);
    let R = reflect(-L, N);
    let diffuse = m.kd * max(dot(N, L), 0.0);
    return light.color * (diffuse + m.ks * pow(max(dot(R, V), 0.0), m.n));
}
