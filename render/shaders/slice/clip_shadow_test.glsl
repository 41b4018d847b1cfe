// Convex clipping by the shadow test (3.5): the front and back faces' depths are depth
// textures compared by shadow samplers with the camera as the "light"; the result goes to
// alpha and an alpha test (here: discard below 0.5) removes the clipped fragments.
#include "common/units.glsl"
layout(binding = UNIT_SLICE_CLIP0) uniform sampler2DShadow uShadowFront;  // compare LEQUAL: 1 where fragment z <= z_front
layout(binding = UNIT_SLICE_CLIP1) uniform sampler2DShadow uShadowBack;   // compare LEQUAL: 1 where fragment z <= z_back
uniform int uCut;
float clipWeight(vec3 world) {
  const vec2 uv = gl_FragCoord.xy / vec2(textureSize(uShadowFront, 0));
  const float inFront = texture(uShadowFront, vec3(uv, gl_FragCoord.z));
  const float beforeBack = texture(uShadowBack, vec3(uv, gl_FragCoord.z));
  const float probeAlpha = (1.0 - inFront) * beforeBack;
  const float alpha = uCut != 0 ? 1.0 - probeAlpha : probeAlpha;
  return alpha >= 0.5 ? 1.0 : 0.0;
}
// Depth-based tests see only this fragment's own pixel and depth: no exploded view.
float removedWeight(vec3 world) { return 0.0; }
#if defined(INCISE_CLIP_SKIN) || defined(INCISE_CLIP_IMPREGNATION)
#include "slice/clip_entry_faces.glsl"
#endif
