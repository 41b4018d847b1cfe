// Single-pass convex cutting by the 1/z mapping (3.4). uZMidScale holds
// z_mid = (z_front + z_back) / 2 and z_scale = (z_back - z_front) / 2 per pixel (window
// depth). The depth is mapped by g(z) = 0.5 z_scale / (z - z_mid) + 0.5 and view-frustum
// clipping (0 <= g <= 1, done here explicitly) removes exactly z_front < z < z_back.
// Grazing rays (z_scale -> 0) and z == z_mid are guarded: no NaN, no division by zero.
#include "common/units.glsl"
layout(binding = UNIT_SLICE_CLIP0) uniform sampler2D uZMidScale;
float clipWeight(vec3 world) {
  const vec2 ms = texelFetch(uZMidScale, ivec2(gl_FragCoord.xy), 0).rg;
  const float denom = gl_FragCoord.z - ms.x;
  if (ms.y <= 0.0) {                       // no clip object here (or zero thickness)
    gl_FragDepth = gl_FragCoord.z;
    return 1.0;
  }
  if (denom == 0.0) return 0.0;          // the midpoint is inside: g -> +-infinity
  const float g = 0.5 * ms.y / denom + 0.5;
  if (!(g >= 0.0 && g <= 1.0)) return 0.0;
  gl_FragDepth = g;
  return 1.0;
}
// Depth-based tests see only this fragment's own pixel and depth: no exploded view.
float removedWeight(vec3 world) { return 0.0; }
#if defined(INCISE_CLIP_SKIN) || defined(INCISE_CLIP_IMPREGNATION)
#include "slice/clip_entry_faces.glsl"
#endif
