// Fills hook `shade` in the ray caster's fast path: common/shade_phong.glsl with the per-ray
// constants of Blinn-Phong for the first light (its direction and half vector: the view
// direction is one per ray; scenes mostly have one headlight) computed once in shadeBeginRay
// (raycast.frag calls it when INCISE_SHADE_PER_RAY is defined), further lights per sample; the
// arithmetic of optics::blinnPhong (common/optical_model.glsl) but for the specular power:
//
// Integer shininess (the default 32; a scene file's 1..1024 when whole) is raised by squaring,
// one multiplication per bit (at most 11 squarings), instead of pow(), which llvmpipe
// evaluates as exp2(s * log2(x)) (two polynomial approximations): the shaded frame 1.1-1.2x
// faster (docs/performance.md, "Lit samples"). The product differs from the exact power by a
// few float roundings (relative 1e-6 for 32), closer to the reference's double std::pow than
// exp2(log2()) is; a non-integer shininess keeps pow(). INCISE_NO_SPEC_SQUARING: pow() always.
#include "common/optical_model.glsl"
#define INCISE_SHADE_PER_RAY 1
vec3 gToLight0, gHalf0;
int gShininess;  // the shininess when it is a whole number in [1, 1024], else 0 (pow)
vec3 halfVector(vec3 toLight, vec3 toEye) {
  const vec3 hv = toLight + toEye;
  return hv / max(length(hv), 1.0e-30);
}
void shadeBeginRay(vec3 d) {
  gToLight0 = -shading.lightTravel[0].xyz;
  gHalf0 = halfVector(gToLight0, -d);
  const float s = shading.material.w;
  gShininess = s >= 1.0 && s <= 1024.0 && floor(s) == s ? int(s) : 0;
}
// x^shininess, x in [0, 1].
float specularPower(float x) {
#ifndef INCISE_NO_SPEC_SQUARING
  if (gShininess > 0) {
    float r = 1.0, b = x;
    for (int e = gShininess; e > 0; e >>= 1) {
      if ((e & 1) != 0) r *= b;
      b *= b;
    }
    return r;
  }
#endif
  return pow(x, shading.material.w);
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
