// Single-pass convex probing by depth shift (3.3). uZFront holds the front faces' window
// depth. Every depth is shifted by -z_front; the back faces were rendered with the same
// shift, so the depth buffer holds z_back - z_front and the depth test (LEQUAL) keeps
// z <= z_back. The view-frustum depth clipping of the shifted depth, 0 <= z - z_front <= 1,
// is done here explicitly: gl_FragDepth is clamped, not clipped, in a modern pipeline.
#include "common/units.glsl"
layout(binding = UNIT_SLICE_CLIP0) uniform sampler2D uZFront;
float clipWeight(vec3 world) {
  const float zFront = texelFetch(uZFront, ivec2(gl_FragCoord.xy), 0).r;
  const float shifted = gl_FragCoord.z - zFront;
  if (shifted < 0.0 || shifted > 1.0) return 0.0;
  gl_FragDepth = shifted;
  return 1.0;
}
// Depth-based tests see only this fragment's own pixel and depth: no exploded view.
float removedWeight(vec3 world) { return 0.0; }
#if defined(INCISE_CLIP_SKIN) || defined(INCISE_CLIP_IMPREGNATION)
#include "slice/clip_entry_faces.glsl"
#endif
