#!/usr/bin/env bash
# Plants one WGSL mutation at a time and checks that the rendering tests fail
# for each; restores the shaders after every run (and on exit). Prints
# tried / caught / missed, and fails if any mutation was missed or no longer
# applies to the shader. Slow (each mutation rebuilds the crate and runs the
# GPU tests): about 1-2 minutes a mutation on 2 cores.
#   scripts/mutate_wgsl.sh            every mutation below
#   scripts/mutate_wgsl.sh --check    only check that each one still applies
#                                     (seconds; the test suite runs this, so
#                                     the list cannot rot unseen)
set -uo pipefail
cd "$(dirname "$0")/.."

check_only=0
case "${1:-}" in
  --check) check_only=1 ;;
  "") ;;
  *) echo "usage: scripts/mutate_wgsl.sh [--check]" >&2; exit 2 ;;
esac

# The rendering areas of the one test binary (tests/it).
tests=(--test it -- reference:: expectations:: lights:: hard_cases:: gltf_transforms:: snapshots::)

# file|sed expression|what it plants
mutations=(
  'shaders/lighting.wgsl|s/s.tinted += frame.ambient.rgb \* frame.ka.rgb \* tint;/s.tinted += frame.ambient.rgb * frame.kd.rgb * tint;/|ambient term times k_d instead of k_a'
  'shaders/lighting.wgsl|s/return pow(rv, n);/return pow(rv, n + 1.0);/|exponent n + 1'
  'shaders/lobes/phong.wgsl|s/dot(reflect(-l, n), v)/dot(reflect(l, n), v)/|reflection vector flipped'
  'shaders/lobes/blinn.wgsl|s/dot(n, safe_normalize(l + v))/dot(n, safe_normalize(l - v))/|Blinn-Phong half vector from L − V'
  'shaders/lobes/blinn.wgsl|s/dot(n, safe_normalize(l + v))/dot(n, l + v)/|Blinn-Phong half vector not normalized'
  'shaders/lobes/blinn.wgsl|s/dot(n, safe_normalize(l + v))/dot(reflect(-l, n), v)/|Blinn-Phong computing Phong'"'"'s R.V'
  'shaders/lighting.wgsl|s/let v = safe_normalize(-p);/let v = safe_normalize(p);/|view vector flipped'
  'shaders/lighting.wgsl|s/if n_dot_l > terminator {/if n_dot_l > -1.0 {/|the N.L gate removed'
  'shaders/lighting.wgsl|s/(frame.kd.rgb \* tint \* n_dot_l)/(frame.kd.rgb * tint)/|diffuse without N.L'
  'shaders/lighting.wgsl|s/let rv = min(r_dot_v, 1.0);/let rv = r_dot_v;/|R.V not clamped to 1'
  'shaders/lighting.wgsl|s/clamp(c, vec3<f32>(0.0), vec3<f32>(1.0))/clamp(c, vec3<f32>(0.0), vec3<f32>(0.99))/|display clamped to 0.99'
  'shaders/lighting.wgsl|s/let n = safe_normalize(n_in);/let n = n_in;/|normal not renormalized'
  'shaders/lighting.wgsl|s/let d = frame.lights\[i\].vector.xyz - p;/let d = p - frame.lights[i].vector.xyz;/|point light direction flipped'
  'shaders/lighting.wgsl|s/let ks = frame.ks.rgb;/let ks = frame.kd.rgb;/|specular times k_d'
  'shaders/shading.wgsl|s/out.normal_depth = vec4<f32>(safe_normalize(view_normal(v.normal)), depth);/out.normal_depth = vec4<f32>(view_normal(v.normal), depth);/|no unit normal per vertex'
  'shaders/shading.wgsl|s/return vec3<f32>(-z \* ((pixel - u.xy) \* u.zw), z);/return vec3<f32>(z * ((pixel - u.xy) * u.zw), z);/|Phong position rebuilt mirrored through the eye'
  'shaders/shading.wgsl|s/return vec3<f32>(-z \* ((pixel - u.xy) \* u.zw), z);/return vec3<f32>(-z * ((pixel - u.xy + 0.5) * u.zw), z);/|Phong position rebuilt half a pixel off'
  'shaders/shading.wgsl|s/let toward_eye = safe_normalize(cross(dy, dx));/let toward_eye = safe_normalize(cross(dx, dy));/|Flat face normal facing away from the eye'
  'shaders/shading.wgsl|s/terminator = face_normal_rounding(in.view_pos, dx, dy);/terminator = 0.0;/|Flat lit to N.L = 0 despite its normal'"'"'s rounding'
)

# The full run edits the shaders and puts them back; --check never touches
# them (not even their mtimes, which would make cargo rebuild the crate).
if [ "$check_only" = 0 ]; then
  backup=$(mktemp -d)
  cp -rp shaders "$backup/"
  restore() { cp -rp "$backup/shaders/." shaders/; }
  trap 'restore; rm -rf "$backup"' EXIT
fi

tried=0 caught=0 missed=()
for m in "${mutations[@]}"; do
  IFS='|' read -r file expr what <<<"$m"
  # Whether it applies, on a copy: --check never writes the shaders.
  if sed "$expr" "$file" | cmp -s - "$file"; then
    echo "!! the mutation did not apply (the shader changed?): $what" >&2
    missed+=("$what (did not apply)")
    continue
  fi
  tried=$((tried + 1))
  if [ "$check_only" = 1 ]; then
    continue
  fi
  restore
  sed -i "$expr" "$file"
  echo "==> $what"
  if cargo test -q "${tests[@]}" >/tmp/mutate_wgsl.log 2>&1; then
    echo "   MISSED: the suite passed"
    missed+=("$what")
  else
    caught=$((caught + 1))
    echo "   caught: $(grep -m1 -E '^test .* FAILED|panicked at' /tmp/mutate_wgsl.log | cut -c1-120)"
  fi
done
[ "$check_only" = 1 ] || restore
echo
if [ "$check_only" = 1 ]; then
  echo "WGSL mutations: ${#mutations[@]} listed, $tried apply, ${#missed[@]} do not"
else
  echo "WGSL mutations: tried $tried, caught $caught, missed ${#missed[@]}"
fi
for w in "${missed[@]}"; do echo "  missed: $w"; done
[ ${#missed[@]} -eq 0 ]
