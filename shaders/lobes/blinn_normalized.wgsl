// Normalized Blinn-Phong (Akenine-Moller et al., Real-Time Rendering):
// f_s = k_s * (n+8)/(8 pi) * max(N.H, 0)^n, shown in the seed's units as
// pi * f_s * I_p * max(N.L, 0) (docs/lobes.md): (n+8)/8 * max(N.H, 0)^n * N.L.
// (n+8)/8pi is an approximation: its albedo is near 1, not 1.
//
// Mirrors `src/model/lobes/blinn_normalized.rs`; the contract is in lobes/phong.wgsl.
fn lobe_blinn_normalized(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, n_dot_l: f32, shininess: f32) -> f32 {
    // Guard: L = -V has no half vector; safe_normalize gives zero (see blinn.wgsl).
    // Finite for every n the limits allow (n <= 1e4: the factor is <= 1251).
    return (shininess + 8.0) * 0.125 * specular_power(dot(n, safe_normalize(l + v)), shininess) * n_dot_l;
}
