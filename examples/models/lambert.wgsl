// Lambert: diffuse only, no highlight. A model with a parameter: `albedo`
// scales k_d (a slider in the panel, --param albedo=0.5 on the command line).
// @param albedo 0 2 1
fn shade(p: vec3<f32>, n: vec3<f32>, eye: vec3<f32>, light: Light, m: Material) -> vec3<f32> {
    let N = normalize(n);
    var L = light.vector;
    if !light.directional {
        L = normalize(light.vector - p);
    }
    return light.color * m.kd * albedo * max(dot(N, L), 0.0);
}
