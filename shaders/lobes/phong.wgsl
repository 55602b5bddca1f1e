// Phong's lobe: max(R.V, 0)^n, R = reflect(-L, N).
//
// Mirrors `src/model/lobes/phong.rs`. A lobe file defines one function,
// `lobe_<file name>`, returning the factor that k_s * I_p multiplies, for
// unit n, v, l (or zero) and n_dot_l = N.L > 0; `specular_power` and
// `safe_normalize` come from lighting.wgsl.
fn lobe_phong(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, n_dot_l: f32, shininess: f32) -> f32 {
    return specular_power(dot(reflect(-l, n), v), shininess);
}
