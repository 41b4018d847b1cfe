// Multipass concave clipping (3.6): sweep k keeps the k-th visible depth pair of this
// pixel (window depths, from the peeled depth structure), a local probe against two
// boundaries. Pairs are processed in compositing order, front to back. With uInterval -1
// one sweep keeps every pair: a pixel's pairs are disjoint and sorted, so its fragments
// blend in the same order as with one sweep per pair.
#include "common/units.glsl"
layout(binding = UNIT_SLICE_CLIP0) uniform sampler2DArray uIntervals;  // RGBA32F: (z_start, z_end, start layer, 0) per pair, (1, 1, -1, 0) when empty
uniform int uInterval;   // k, or -1: every pair
uniform int uPairCount;  // pairs in uIntervals
float clipWeight(vec3 world) {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  const float z = gl_FragCoord.z;
  if (uInterval >= 0) {
    const vec2 iv = texelFetch(uIntervals, ivec3(px, uInterval), 0).rg;
    return z >= iv.x && z <= iv.y ? 1.0 : 0.0;
  }
  for (int k = 0; k < uPairCount; ++k) {
    const vec2 iv = texelFetch(uIntervals, ivec3(px, k), 0).rg;
    if (z < iv.x || iv.x >= 1.0) return 0.0;  // before this pair (and every later one), or no more pairs
    if (z <= iv.y) return 1.0;
  }
  return 0.0;
}
// Depth-based tests see only this fragment's own pixel and depth: no exploded view.
float removedWeight(vec3 world) { return 0.0; }
#ifdef INCISE_CLIP_SKIN
// The skin model (5.2): the first slice fragment of pair uInterval (one sweep per pair)
// lit with the normal of the peeled layer the pair starts on, if it starts on one.
layout(binding = UNIT_SLICE_CLIP1) uniform sampler2DArray uLayerNormals;  // RGBA32F: unit face normal (world) per peeled layer
uniform int uSkin;
bool clipSkin(vec3 world, vec3 previousWorld, float previousDepth, out vec3 n) {
  n = vec3(0.0);
  if (uSkin == 0 || uInterval < 0) return false;
  const ivec2 px = ivec2(gl_FragCoord.xy);
  const vec4 iv = texelFetch(uIntervals, ivec3(px, uInterval), 0);
  if (iv.z < 0.0 || !(iv.x > 0.0 && iv.x < 1.0) || !(previousDepth < iv.x && iv.x <= gl_FragCoord.z)) return false;
  n = texelFetch(uLayerNormals, ivec3(px, int(iv.z + 0.5)), 0).xyz;
  return true;
}
#endif
