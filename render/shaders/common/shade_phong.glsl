// Fills hook `shade` with the optical model of paper 5.1 (render/optical_model.h): the
// sample's emission lit by Blinn-Phong with the normalized data gradient as normal, faded
// to the unlit colour where the gradient is below epsilon (no NaN, no flicker), then
// handed to the clip surface model (hook clip_surface).
#include "common/optical_model.glsl"
vec3 shadeSample(vec3 p, vec3 tex, vec3 colour, vec3 d, bool skin, vec3 clipNormal) {
  const vec3 toEye = -d;
  const vec3 g = volumeGradient(tex);
  const float len = length(g);
  const vec3 n = len > 0.0 ? g / len : vec3(0.0, 0.0, 1.0);
  const vec3 lit = blinnPhong(colour, n, toEye, gradientConfidence(len, shading.texel.w));
  return clipSurfaceShade(p, colour, toEye, skin, clipNormal, lit);
}
