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
#if defined(INCISE_CLIP_SKIN) || defined(INCISE_CLIP_IMPREGNATION)
layout(binding = UNIT_SLICE_CLIP1) uniform sampler2DArray uLayerNormals;  // RGBA32F: unit face normal (world) per peeled layer
uniform int uEntrySurface;  // 1: the peeled layers' normals are bound
#endif
#ifdef INCISE_CLIP_SKIN
// The skin model (5.2): the first slice fragment of pair uInterval (one sweep per pair)
// lit with the normal of the peeled layer the pair starts on, if it starts on one.
bool clipSkin(vec3 world, vec3 previousWorld, float previousDepth, out vec3 n) {
  n = vec3(0.0);
  if (uEntrySurface == 0 || uInterval < 0) return false;
  const ivec2 px = ivec2(gl_FragCoord.xy);
  const vec4 iv = texelFetch(uIntervals, ivec3(px, uInterval), 0);
  if (iv.z < 0.0 || !(iv.x > 0.0 && iv.x < 1.0) || !(previousDepth < iv.x && iv.x <= gl_FragCoord.z)) return false;
  n = texelFetch(uLayerNormals, ivec3(px, int(iv.z + 0.5)), 0).xyz;
  return true;
}
#endif
#ifdef INCISE_CLIP_IMPREGNATION
// The impregnation layer (5.2-5.4): the distance along the ray to the peeled layer this
// fragment's pair starts on (slice/clip_layer_distance.glsl); with uInterval -1 (every pair in
// one sweep) the pair is looked up as clipWeight does. (1, 1, -1, 0): no pair, no layer.
vec4 pairOfFragment() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  if (uInterval >= 0) return texelFetch(uIntervals, ivec3(px, uInterval), 0);
  const float z = gl_FragCoord.z;
  for (int k = 0; k < uPairCount; ++k) {
    const vec4 iv = texelFetch(uIntervals, ivec3(px, k), 0);
    if (z < iv.x || iv.x >= 1.0) break;
    if (z <= iv.y) return iv;
  }
  return vec4(1.0, 1.0, -1.0, 0.0);
}
vec3 clipDistanceNormal(vec3 p) {
  const vec4 iv = pairOfFragment();
  return iv.z < 0.0 ? vec3(0.0, 0.0, 1.0) : texelFetch(uLayerNormals, ivec3(ivec2(gl_FragCoord.xy), int(iv.z + 0.5)), 0).xyz;
}
#include "slice/clip_layer_distance.glsl"
float clipDistance(vec3 p) {
  const vec4 iv = pairOfFragment();
  if (uEntrySurface == 0 || iv.z < 0.0) return uLayerSide * 3.0e38;
  return clipLayerDistance(iv.x, texelFetch(uLayerNormals, ivec3(ivec2(gl_FragCoord.xy), int(iv.z + 0.5)), 0).xyz, p);
}
#endif
