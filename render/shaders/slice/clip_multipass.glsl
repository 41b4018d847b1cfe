// Multipass concave clipping (3.6): sweep k keeps the k-th visible depth pair of this
// pixel (window depths, from the peeled depth structure), a local probe against two
// boundaries. Pairs are processed in compositing order, front to back.
#include "common/units.glsl"
layout(binding = UNIT_SLICE_CLIP0) uniform sampler2DArray uIntervals;  // RGBA32F: (z_start, z_end, start layer, 0) per pair, (1, 1, -1, 0) when empty
uniform int uInterval;
float clipWeight(vec3 world) {
  const vec2 iv = texelFetch(uIntervals, ivec3(ivec2(gl_FragCoord.xy), uInterval), 0).rg;
  return gl_FragCoord.z >= iv.x && gl_FragCoord.z <= iv.y ? 1.0 : 0.0;
}
// Depth-based tests see only this fragment's own pixel and depth: no exploded view.
float removedWeight(vec3 world) { return 0.0; }
