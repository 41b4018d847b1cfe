// The skin model (5.2) with the convex depth techniques: the first slice fragment of an
// interval that starts on the clip object's nearest front (probe) or back (cut) face is lit
// with that face's normal (slice/clip_face_normals.frag). Included by their clip_test
// snippets with INCISE_CLIP_SKIN.
#include "common/units.glsl"
layout(binding = UNIT_SLICE_FACE_DEPTH) uniform sampler2D uFaceDepth;    // DEPTH32F: window depth, 1 where no face
layout(binding = UNIT_SLICE_FACE_NORMALS) uniform sampler2D uFaceNormals;  // RGBA32F: unit face normal (world)
uniform int uSkin;  // 1: this sweep's intervals start on the faces
bool clipSkin(vec3 world, vec3 previousWorld, float previousDepth, out vec3 n) {
  n = vec3(0.0);
  if (uSkin == 0) return false;
  const ivec2 px = ivec2(gl_FragCoord.xy);
  const float zs = texelFetch(uFaceDepth, px, 0).r;
  if (!(zs > 0.0 && zs < 1.0) || !(previousDepth < zs && zs <= gl_FragCoord.z)) return false;
  n = texelFetch(uFaceNormals, px, 0).xyz;
  return true;
}
