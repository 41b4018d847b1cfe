// Depth layers in one draw, the resolve (render/common/depth_layers.h): one fullscreen pass
// that turns each pixel's fragment list (depth_fragments.frag) into the peel's layers.
// Layer i is the smallest (window depth, key) after layer i - 1, found with the peel's own
// comparisons (depth_peel.frag), so coincident fragments order by key as they peel.
// Written: layers 0 .. min(n, maxLayers) - 1 with (depth, signed object code) and, with
// normals, the fragment's normal; (1, 0) in the layers the previous build wrote here and
// this one does not (all other layers are (1, 0) already). Per row, for the build to read
// back: the pixels past the cap whose next fragment is before the far plane (what the peel's
// cap-hit pass counts). It runs on the rectangle of the pixels with a fragment now or in the
// previous build (scissor).
#include "common/units.glsl"
layout(binding = IMAGE_PEEL_COUNT, r32ui) uniform uimage2D fragmentCount;  // n; rewritten to the layers written
layout(binding = IMAGE_PEEL_WRITTEN, r32ui) uniform readonly uimage2D writtenBefore;  // the previous build's
layout(binding = IMAGE_PEEL_FRAGMENTS, rgba32f) uniform readonly image2DArray fragments;
layout(binding = IMAGE_PEEL_FRAGMENT_NORMALS, rgba32f) uniform readonly image2DArray fragmentNormals;
layout(binding = IMAGE_PEEL_LAYERS, rg32f) uniform writeonly image2DArray layers;
layout(binding = IMAGE_PEEL_LAYER_NORMALS, rgba32f) uniform writeonly image2DArray layerNormals;
layout(binding = IMAGE_PEEL_STATS, r32ui) uniform uimage2D stats;  // (3, y): cap-hit pixels of row y (and (0, y))
uniform int slots;
uniform int maxLayers;
uniform int withNormals;
uniform int previousValid;  // 0: writtenBefore is unknown (layers were cleared whole)
void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  const uint n = imageLoad(fragmentCount, px).r;
  const int before = previousValid != 0 ? int(imageLoad(writtenBefore, px).r) : 0;
#ifndef INCISE_PEEL_ROW_STATS
  // The lean draw: (0, y) the longest list of row y, read back after this pass. A pixel whose list
  // overflowed resolves nothing; the build then draws and resolves again with more slots.
  if (n > imageLoad(stats, ivec2(0, px.y)).r) imageAtomicMax(stats, ivec2(0, px.y), n);
  if (n > uint(slots)) return;
#else
  if (n > uint(slots)) return;  // not reached: the build drew again with more slots before resolving
#endif
  const int m = int(n);
  const int keep = min(m, maxLayers);
  const int select = m > maxLayers ? maxLayers + 1 : m;
  vec2 prev = vec2(0.0);
  for (int i = 0; i < select; ++i) {
    int best = -1;
    vec4 b = vec4(0.0);
    for (int j = 0; j < m; ++j) {
      const vec4 f = imageLoad(fragments, ivec3(px, j));
      // Peeled already (depth_peel.frag's discard).
      if (i > 0 && (f.x < prev.x || (f.x == prev.x && f.y <= prev.y))) continue;
      if (best < 0 || f.x < b.x || (f.x == b.x && f.y < b.y)) {
        best = j;
        b = f;
      }
    }
    prev = b.xy;
    if (i == maxLayers) {
      if (b.x < 1.0) imageAtomicAdd(stats, ivec2(3, px.y), 1u);  // the peel's cap-hit pass sees it
      break;
    }
    imageStore(layers, ivec3(px, i), vec4(b.x, b.z, 0.0, 0.0));
    if (withNormals != 0) imageStore(layerNormals, ivec3(px, i), imageLoad(fragmentNormals, ivec3(px, best)));
  }
  for (int i = keep; i < before; ++i) imageStore(layers, ivec3(px, i), vec4(1.0, 0.0, 0.0, 0.0));
  imageStore(fragmentCount, px, uvec4(uint(keep)));
}
