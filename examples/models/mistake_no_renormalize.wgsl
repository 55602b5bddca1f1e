// One mistake: the interpolated normal used as it arrives, never made unit
// length again. Under Phong interpolation it is shorter than 1 inside each
// triangle, so the light dims there; Gouraud and Flat hand it over unit.
fn shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, m: Material) -> vec3<f32> {
    let N = n;
    var L = light.vector;
    if !light.directional {
        L = normalize(light.vector - p);
    }
    let V = normalize(eye - p);
    let n_dot_l = dot(N, L);
    if n_dot_l <= 0.0 {
        return vec3<f32>(0.0);
    }
    let R = reflect(-L, N);
    return light.color * (m.kd * n_dot_l + m.ks * pow(max(dot(R, V), 0.0), m.n));
}
