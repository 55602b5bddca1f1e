// The seed's Phong and Gouraud in GLSL ES 3.0, written by hand (docs/web.md,
// "The browser frame against three.js"): what frame_compare.mjs's plain
// page and gl_habits.mjs's 'hand' variant run beside naga's GLSL. Written
// against phong-lab's own uniform block (std140, the layout of `Frame` in
// shaders/lighting.wgsl), without the guards, the light loop or the helpers
// naga keeps.
const BLOCK = `layout(std140) uniform Frame {
  mat4 clip_from_local; mat4 view_from_local; mat3 normal_from_local;
  vec4 ambient; vec4 ka; vec4 kd; vec4 ks; vec4 params; uvec4 counts;
  vec4 lights[32]; vec4 user[2]; uvec4 probe;
};`;
const HAND_MODEL = `
vec3 shade(vec3 p, vec3 N) {
  vec3 L = normalize(lights[0].xyz - p);
  vec3 V = normalize(-p);
  float nl = dot(N, L);
  vec3 c = ambient.rgb * ka.rgb;
  if (nl > 0.0) {
    vec3 R = reflect(-L, N);
    c += lights[1].rgb * (kd.rgb * nl + ks.rgb * pow(max(dot(R, V), 0.0), params.x));
  }
  return clamp(c, 0.0, 1.0);
}`;
const Z_REMAP = 'gl_Position.z = gl_Position.z * 2.0 - gl_Position.w;';
export const HAND = {
  phong: {
    vertex: `#version 300 es
${BLOCK}
layout(location = 0) in vec3 position; layout(location = 1) in vec3 normal;
out vec3 vPos; out vec3 vNormal;
void main() { vPos = (view_from_local * vec4(position, 1.0)).xyz; vNormal = normal_from_local * normal;
  gl_Position = clip_from_local * vec4(position, 1.0); ${Z_REMAP} }`,
    fragment: `#version 300 es
precision highp float;
precision highp int;
${BLOCK}
in vec3 vPos; in vec3 vNormal; out vec4 color; ${HAND_MODEL}
void main() { color = vec4(shade(vPos, normalize(vNormal)), 1.0); }`,
  },
  gouraud: {
    vertex: `#version 300 es
${BLOCK}
layout(location = 0) in vec3 position; layout(location = 1) in vec3 normal;
out vec3 vColor; ${HAND_MODEL}
void main() { vec3 p = (view_from_local * vec4(position, 1.0)).xyz;
  vColor = shade(p, normalize(normal_from_local * normal));
  gl_Position = clip_from_local * vec4(position, 1.0); ${Z_REMAP} }`,
    fragment: `#version 300 es
precision highp float;
precision highp int;
in vec3 vColor; out vec4 color; void main() { color = vec4(vColor, 1.0); }`,
  },
};
