// Blinn-Phong's lobe: max(N.H, 0)^n, H = normalize(L + V), with the same n
// as Phong's (no hidden exponent conversion).
//
// Mirrors `src/model/lobes/blinn.rs`; the contract is in lobes/phong.wgsl.
fn lobe_blinn(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, n_dot_l: f32, shininess: f32) -> f32 {
    // Guard (case: L = -V, the light straight behind the point as the eye
    // sees it): L + V is zero and H has no direction; safe_normalize gives
    // the zero vector, so N.H = 0, never a NaN from normalize(0).
    return specular_power(dot(n, safe_normalize(l + v)), shininess);
}
