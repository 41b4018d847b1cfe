// Fills hook `clip_surface` with the impregnation layer (5.2-5.4): within the visible-side
// distance d < thickness of the clip surface the illumination is w(d) S_srf + (1 - w(d)) S_vol,
// S_srf lit by the clip distance gradient (clipDistanceNormal of the clip technique).
// Visibility is untouched.
#include "common/optical_model.glsl"
vec3 clipSurfaceShade(vec3 p, vec3 colour, vec3 toEye, bool skin, vec3 clipNormal, vec3 volumeLit) {
  const float dist = shading.layer.z * clipDistance(p);
  const float w = layerWeight(max(0.0, dist), shading.layer.x);
  if (!(w > 0.0)) return volumeLit;
  return w * blinnPhong(colour, clipDistanceNormal(p), toEye, 1.0) + (1.0 - w) * volumeLit;
}
vec4 clipSurfaceLayer(vec3 tex, vec3 d, vec3 n) { return vec4(0.0); }
