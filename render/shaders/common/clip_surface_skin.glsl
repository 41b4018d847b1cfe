// Fills hook `clip_surface` with the skin model (5.2): the first step of an interval that
// starts on a clip surface is lit with the clip normal; its weight is one step, so the
// effect vanishes as dx -> 0.
#include "common/optical_model.glsl"
vec3 clipSurfaceShade(vec3 p, vec3 colour, vec3 toEye, bool skin, vec3 clipNormal, vec3 volumeLit) {
  return skin ? blinnPhong(colour, clipNormal, toEye, 1.0) + clipSurfaceMark() : volumeLit;
}
vec4 clipSurfaceLayer(vec3 tex, vec3 d, vec3 n, float len) { return vec4(0.0); }
