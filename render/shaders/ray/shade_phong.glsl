// Fills hook `shade` in the ray caster's fast path: common/shade_phong.glsl with the per-ray
// constants of Blinn-Phong for the first light (its direction, half vector and colour: the
// view direction is one per ray; scenes mostly have one headlight) computed once in
// shadeBeginRay (raycast.frag calls it when INCISE_SHADE_PER_RAY is defined); the same
// arithmetic as optics::blinnPhong (common/optical_model.glsl, specularPower included), bit
// for bit.
//
// One light or none (no INCISE_SHADING_LIGHTS in the variant): lit without a loop, the
// specular power by the same squarings unrolled (specularPowerFlat). llvmpipe runs the body of
// a loop at least once for the whole SIMD group, even with no iteration to make, and a loop
// in the sample loop costs it more than its arithmetic: this path took 1.1-1.4x off shaded
// frames (docs/performance.md, "Lit frames (session 6)"). More lights: the loop over them.
// INCISE_NO_FLAT_LIGHT: the loop for one light too (the program before the lever).
#include "common/optical_model.glsl"
#define INCISE_SHADE_PER_RAY 1
#if !defined(INCISE_SHADING_LIGHTS) && !defined(INCISE_NO_FLAT_LIGHT)
#define INCISE_FLAT_LIGHT 1
#endif
vec3 gToLight0, gHalf0, gLightColour0;
vec3 halfVector(vec3 toLight, vec3 toEye) {
  const vec3 hv = toLight + toEye;
  return hv / max(length(hv), 1.0e-30);
}
#ifdef INCISE_FLAT_LIGHT
// specularPower without its loop: the same squarings of x in the same order, each bit of the
// shininess selected (r * b where the loop multiplies, r where it skips), so the same float
// result bit for bit; a non-integer shininess keeps pow().
float specularPowerFlat(float x) {
  const float s = shading.material.w;
#ifndef INCISE_NO_SPEC_SQUARING
  if (s >= 1.0 && s <= 1024.0 && floor(s) == s) {
    const int e = int(s);
    float r = 1.0, b = x;
#define INCISE_SQUARE_STEP(j) \
  r = ((e >> j) & 1) != 0 ? r * b : r; \
  b *= b;
    INCISE_SQUARE_STEP(0) INCISE_SQUARE_STEP(1) INCISE_SQUARE_STEP(2) INCISE_SQUARE_STEP(3)
    INCISE_SQUARE_STEP(4) INCISE_SQUARE_STEP(5) INCISE_SQUARE_STEP(6) INCISE_SQUARE_STEP(7)
    INCISE_SQUARE_STEP(8) INCISE_SQUARE_STEP(9)
#undef INCISE_SQUARE_STEP
    return ((e >> 10) & 1) != 0 ? r * b : r;
  }
#endif
  return pow(x, s);
}
#endif
void shadeBeginRay(vec3 d) {
  gToLight0 = -shading.lightTravel[0].xyz;
  gHalf0 = halfVector(gToLight0, -d);
  // No light: the flat path adds colour 0 times a finite term, i.e. nothing.
  gLightColour0 = shading.info.x > 0 ? shading.lightColour[0].rgb : vec3(0.0);
}
vec3 shadeSample(vec3 p, vec3 tex, vec3 colour, vec3 d, bool skin, vec3 clipNormal) {
  const vec3 toEye = -d;
  const vec3 g = volumeGradient(tex);
  const float len = length(g);
  const vec3 n = len > 0.0 ? g / len : vec3(0.0, 0.0, 1.0);
  const float confidence = gradientConfidence(len, shading.texel.w);
  const vec3 nn = dot(n, toEye) < 0.0 ? -n : n;
  vec3 lit = shading.material.x * colour;
#ifdef INCISE_FLAT_LIGHT
  const float diff = max(0.0, dot(nn, gToLight0));
  const float spec = diff > 0.0 ? specularPowerFlat(max(0.0, dot(nn, gHalf0))) : 0.0;
  const float diffuse = confidence * diff + (1.0 - confidence);
  lit += gLightColour0 * (shading.material.y * diffuse * colour + shading.material.z * confidence * spec);
#else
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
#endif
  return clipSurfaceShade(p, colour, toEye, skin, clipNormal, lit);
}
