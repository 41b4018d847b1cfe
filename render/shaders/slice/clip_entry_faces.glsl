// The clip surface models with the convex depth techniques (3.1-3.5): the interval a pixel
// sees starts on the clip object's nearest front (probe) or back (cut) face, whose window
// depth and unit normal (world) FacePass::surface drew (slice/clip_face_normals.frag).
// Included by their clip_test snippets with INCISE_CLIP_SKIN or INCISE_CLIP_IMPREGNATION.
#include "common/units.glsl"
layout(binding = UNIT_SLICE_FACE_DEPTH) uniform sampler2D uFaceDepth;  // DEPTH32F: window depth, 1 where no face
layout(binding = UNIT_SLICE_FACE_NORMALS) uniform sampler2D uFaceNormals;  // RGBA32F: unit face normal (world)
uniform int uEntrySurface;  // 1: this sweep's intervals start on the faces
#ifdef INCISE_CLIP_SKIN
// The skin model (5.2): the first slice fragment of that interval is lit with the face's normal.
bool clipSkin(vec3 world, vec3 previousWorld, float previousDepth, out vec3 n) {
  n = vec3(0.0);
  if (uEntrySurface == 0) return false;
  const ivec2 px = ivec2(gl_FragCoord.xy);
  const float zs = texelFetch(uFaceDepth, px, 0).r;
  if (!(zs > 0.0 && zs < 1.0) || !(previousDepth < zs && zs <= gl_FragCoord.z)) return false;
  n = texelFetch(uFaceNormals, px, 0).xyz;
  return true;
}
#endif
#ifdef INCISE_CLIP_IMPREGNATION
// The impregnation layer (5.2-5.4): the distance to that face along the ray (slice/clip_layer_distance.glsl).
vec3 clipDistanceNormal(vec3 p) { return texelFetch(uFaceNormals, ivec2(gl_FragCoord.xy), 0).xyz; }
#include "slice/clip_layer_distance.glsl"
float clipDistance(vec3 p) {
  if (uEntrySurface == 0) return uLayerSide * 3.0e38;
  return clipLayerDistance(texelFetch(uFaceDepth, ivec2(gl_FragCoord.xy), 0).r, clipDistanceNormal(p), p);
}
#endif
