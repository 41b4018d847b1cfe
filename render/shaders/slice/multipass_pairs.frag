// Builds the k-th visible depth pair of each pixel from the peeled depth structure
// (render/common/depth_layers.h): per clip object a winding count, w(near) = #back - #front over
// all its layers, +1 at a front face, -1 at a back face; inside = union or intersection of
// (w != 0) over objects; visible = inside (probe) or not inside (cut). The near plane
// (window depth 0) closes the first interval. Output: (z_start, z_end, start layer, 0), the
// start layer the index of the peeled layer the pair starts on (its normal lights the clip
// surface, paper 5.5) or -1 at the near plane; (1, 1, -1, 0) if none.
#include "common/units.glsl"
layout(binding = UNIT_SLICE_CLIP0) uniform sampler2DArray uLayers;  // RG32F: window depth, signed object code
uniform int uLayerCount;
uniform int uObjects;            // 1 .. 4
uniform int uIntersection;
uniform int uCut;
uniform int uInterval;           // k
layout(location = 0) out vec4 outInterval;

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
  outInterval = vec4(1.0, 1.0, -1.0, 0.0);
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
      if (found == uInterval) {
        outInterval = vec4(start, layer.x, startLayer, 0.0);
        return;
      }
      ++found;
    }
    visible = now;
  }
  if (visible && found == uInterval) outInterval = vec4(start, 1.0, startLayer, 0.0);
}
