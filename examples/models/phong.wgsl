// Phong, the textbook model: what phong-lab's built-in "phong" computes.
// Called once per light; the lab adds I_a·k_a. All vectors in view space.
fn shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, m: Material) -> vec3<f32> {
    // The interpolated normal arrives as it is: make it unit length.
    let N = normalize(n);
    var L = light.vector;
    if !light.directional {
        L = normalize(light.vector - p);
    }
    let V = normalize(eye - p);
    let n_dot_l = dot(N, L);
    // No diffuse and no specular on the side facing away from the light.
    if n_dot_l <= 0.0 {
        return vec3<f32>(0.0);
    }
    let R = reflect(-L, N);
    let r_dot_v = max(dot(R, V), 0.0);
    return light.color * (m.kd * n_dot_l + m.ks * pow(r_dot_v, m.n));
}
