// The model at one surface point with the user's `shade` per light: what
// lighting.wgsl's `phong_parts` is without one (src/render/shader.rs splices
// it in, USER_AMBIENT replaced by the file's `ambient` or I_a*k_a).
// Everything lands in the untinted part: k_a and k_d already carry the
// vertex colour.
fn phong_parts(p: vec3<f32>, n_in: vec3<f32>, tint: vec3<f32>) -> Shade {
    user_set_params();
    let m = user_Material(frame.ka.rgb * tint, frame.kd.rgb * tint, frame.ks.rgb, frame.params.x);
    var s = Shade(vec3<f32>(0.0), vec3<f32>(0.0));
#when AMBIENT
    s.specular += USER_AMBIENT;
#endif
#if PROBE
    probe_point(n_in, vec3<f32>(0.0), safe_normalize(-p), tint, s.specular);
#endif
#when POINT_LIGHTS
    for (var i = 0u; i < POINT_LIGHT_COUNT; i++) {
        var radiance = frame.lights[i].color.rgb;
#when ATTENUATION
        radiance *= attenuation(frame.lights[i].vector.xyz - p);
#endif
#if PHYSICAL_FALLOFF
        radiance *= physical_falloff(frame.lights[i].vector.xyz - p);
#endif
        let light = user_Light(frame.lights[i].vector.xyz, false, radiance);
        let c = user_shade(p, n_in, vec3<f32>(0.0), light, m);
#if PROBE
        probe_user_light(i, safe_normalize(frame.lights[i].vector.xyz - p), radiance, c);
#endif
        s.specular += c;
    }
#endif
#when DIRECTIONAL_LIGHTS
    for (var i = 0u; i < DIRECTIONAL_LIGHT_COUNT; i++) {
        let l = frame.lights[POINT_LIGHT_COUNT + i];
        let c = user_shade(p, n_in, vec3<f32>(0.0), user_Light(l.vector.xyz, true, l.color.rgb), m);
#if PROBE
        probe_user_light(POINT_LIGHT_COUNT + i, l.vector.xyz, l.color.rgb, c);
#endif
        s.specular += c;
    }
#endif
    return s;
}
