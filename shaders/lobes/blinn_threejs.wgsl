// three.js MeshPhongMaterial's lobe (three 0.187, bsdfs: BRDF_BlinnPhong):
// f_s = F * G * D with G = 1/4 and D = (n/2 + 1)/pi * max(N.H, 0)^n, so
// f_s = F * (n+2)/(8 pi) * max(N.H, 0)^n; three.js multiplies by the
// irradiance N.L * I. In the seed's units (pi * f_s * I_p * N.L, docs/lobes.md)
// the factor is (n+2)/8 * max(N.H, 0)^n * N.L; F is the FRESNEL switch's.
//
// Mirrors `src/model/lobes/blinn_threejs.rs`; the contract is in lobes/phong.wgsl.
fn lobe_blinn_threejs(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, n_dot_l: f32, shininess: f32) -> f32 {
    // Guard: L = -V has no half vector; safe_normalize gives zero (see blinn.wgsl).
    return (shininess + 2.0) * 0.125 * specular_power(dot(n, safe_normalize(l + v)), shininess) * n_dot_l;
}
