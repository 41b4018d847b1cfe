// Builds the k-th visible depth pair of each pixel from the peeled depth structure
// (render/common/depth_layers.h): per clip object a winding count, w(near) = #back - #front over
// all its layers, +1 at a front face, -1 at a back face; inside = union or intersection of
// (w != 0) over objects; visible = inside (probe) or not inside (cut). The near plane
// (window depth 0) closes the first interval. Output: (z_start, z_end, start layer, 0), the
// start layer the index of the peeled layer the pair starts on (its normal lights the clip
// surface, paper 5.5) or -1 at the near plane; (1, 1, -1, 0) if none.
// INCISE_PAIRS_AT_ONCE (a speed lever, SliceLevers::pairsAtOnce): pairs uFirstPair ..
// uFirstPair + 7 in one pass into colour attachments 0..7, each by the same expressions as the
// pass of one pair (the walk over the layers is the same; only its outputs are kept).
#include "common/units.glsl"
layout(binding = UNIT_SLICE_CLIP0) uniform sampler2DArray uLayers;  // RG32F: window depth, signed object code
uniform int uLayerCount;
uniform int uObjects;            // 1 .. 4
uniform int uIntersection;
uniform int uCut;
#ifdef INCISE_PAIRS_AT_ONCE
uniform int uFirstPair;  // the pair of attachment 0
layout(location = 0) out vec4 outPair0;
layout(location = 1) out vec4 outPair1;
layout(location = 2) out vec4 outPair2;
layout(location = 3) out vec4 outPair3;
layout(location = 4) out vec4 outPair4;
layout(location = 5) out vec4 outPair5;
layout(location = 6) out vec4 outPair6;
layout(location = 7) out vec4 outPair7;
vec4 pairs[8];
void keep(int found, vec4 pair) {
  const int i = found - uFirstPair;
  if (i >= 0 && i < 8) pairs[i] = pair;
}
#else
uniform int uInterval;           // k
layout(location = 0) out vec4 outInterval;
#endif

bool insideOf(ivec4 w, int objects, bool intersection) {
  bool acc = intersection;
  for (int o = 0; o < objects; ++o) acc = intersection ? (acc && w[o] != 0) : (acc || w[o] != 0);
  return acc;
}

void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  ivec4 w = ivec4(0);
  for (int i = 0; i < uLayerCount; ++i) {
    const float code = texelFetch(uLayers, ivec3(px, i), 0).g;
    const int o = int(abs(code) + 0.5) - 1;
    if (o >= 0) w[o] += code < 0.0 ? 1 : -1;
  }
  bool visible = insideOf(w, uObjects, uIntersection != 0) != (uCut != 0);
  float start = 0.0, startLayer = -1.0;
  int found = 0;
#ifdef INCISE_PAIRS_AT_ONCE
  for (int i = 0; i < 8; ++i) pairs[i] = vec4(1.0, 1.0, -1.0, 0.0);
#else
  outInterval = vec4(1.0, 1.0, -1.0, 0.0);
#endif
  for (int i = 0; i < uLayerCount; ++i) {
    const vec2 layer = texelFetch(uLayers, ivec3(px, i), 0).rg;
    const int o = int(abs(layer.y) + 0.5) - 1;
    if (o < 0) break;
    w[o] += layer.y > 0.0 ? 1 : -1;
    const bool now = insideOf(w, uObjects, uIntersection != 0) != (uCut != 0);
    if (now && !visible) {
      start = layer.x;
      startLayer = float(i);
    }
    if (!now && visible) {
#ifdef INCISE_PAIRS_AT_ONCE
      keep(found, vec4(start, layer.x, startLayer, 0.0));
#else
      if (found == uInterval) {
        outInterval = vec4(start, layer.x, startLayer, 0.0);
        return;
      }
#endif
      ++found;
    }
    visible = now;
  }
#ifdef INCISE_PAIRS_AT_ONCE
  if (visible) keep(found, vec4(start, 1.0, startLayer, 0.0));
  outPair0 = pairs[0];
  outPair1 = pairs[1];
  outPair2 = pairs[2];
  outPair3 = pairs[3];
  outPair4 = pairs[4];
  outPair5 = pairs[5];
  outPair6 = pairs[6];
  outPair7 = pairs[7];
#else
  if (visible && found == uInterval) outInterval = vec4(start, 1.0, startLayer, 0.0);
#endif
}
