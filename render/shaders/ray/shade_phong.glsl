// Fills hook `shade` in the ray caster's fast path: common/shade_phong.glsl with the per-ray
// constants of Blinn-Phong for the first light (its direction and half vector: the view
// direction is one per ray; scenes mostly have one headlight) computed once in shadeBeginRay
// (raycast.frag calls it when INCISE_SHADE_PER_RAY is defined), further lights per sample; the
// same arithmetic as optics::blinnPhong (common/optical_model.glsl, specularPower included),
// bit for bit.
#include "common/optical_model.glsl"
#define INCISE_SHADE_PER_RAY 1
vec3 gToLight0, gHalf0;
vec3 halfVector(vec3 toLight, vec3 toEye) {
  const vec3 hv = toLight + toEye;
  return hv / max(length(hv), 1.0e-30);
}
void shadeBeginRay(vec3 d) {
  gToLight0 = -shading.lightTravel[0].xyz;
  gHalf0 = halfVector(gToLight0, -d);
}
vec3 shadeSample(vec3 p, vec3 tex, vec3 colour, vec3 d, bool skin, vec3 clipNormal) {
  const vec3 toEye = -d;
  const vec3 g = volumeGradient(tex);
  const float len = length(g);
  const vec3 n = len > 0.0 ? g / len : vec3(0.0, 0.0, 1.0);
  const float confidence = gradientConfidence(len, shading.texel.w);
  const vec3 nn = dot(n, toEye) < 0.0 ? -n : n;
  vec3 lit = shading.material.x * colour;
  for (int i = 0; i < shading.info.x; ++i) {
    vec3 toLight = gToLight0, h = gHalf0;
    if (i > 0) {
      toLight = -shading.lightTravel[i].xyz;
      h = halfVector(toLight, toEye);
    }
    const float diff = max(0.0, dot(nn, toLight));
    const float spec = diff > 0.0 ? specularPower(max(0.0, dot(nn, h))) : 0.0;
    const float diffuse = confidence * diff + (1.0 - confidence);
    lit += shading.lightColour[i].rgb * (shading.material.y * diffuse * colour + shading.material.z * confidence * spec);
  }
  return clipSurfaceShade(p, colour, toEye, skin, clipNormal, lit);
}
