// Energy-normalized Phong: the BRDF f_s = k_s * (n+2)/(2 pi) * max(R.V, 0)^n,
// shown in the seed's units as pi * f_s * I_p * max(N.L, 0) (docs/lobes.md):
// (n+2)/2 * max(R.V, 0)^n * N.L. Its directional albedo at normal incidence
// is exactly 1.
//
// Mirrors `src/model/lobes/phong_normalized.rs`; the contract is in lobes/phong.wgsl.
fn lobe_phong_normalized(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, n_dot_l: f32, shininess: f32) -> f32 {
    // Finite for every n the limits allow (n <= 1e4: the factor is <= 5001).
    return (shininess + 2.0) * 0.5 * specular_power(dot(reflect(-l, n), v), shininess) * n_dot_l;
}
