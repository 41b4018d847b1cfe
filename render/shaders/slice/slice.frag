// One fragment of one view-aligned slice: classify the volume, shade it (lit variants),
// opacity-correct for the slice distance along this pixel's ray, output premultiplied
// colour for front-to-back "under" blending (dst += (1 - dst.a) src). The clipping test
// of the technique fills hook clip_test; fixed-function depth tests of the technique run
// after it. Shading is the ray caster's optical model (common/optical_model.glsl through the
// gradient / clip_surface / shade snippets); unlit variants fill those hooks with the
// *_none snippets and fetch no gradient.
#include "slice/slice_params.glsl"
#include "common/step_alpha.glsl"
in vec3 worldPos;
layout(location = 0) out vec4 outColour;

// Empty-space skipping: xyz bricks per unit of texture space (volume dims / brick size), w
// 1 to skip. A fragment whose samples lie in bricks that no transfer function of the frame
// makes visible, or whose extinction is zero, adds exactly nothing under "under" blending
// (dst += (1 - dst.a) 0): it is discarded before classification or shading.
layout(binding = UNIT_OCCUPANCY) uniform sampler3D uOccupancy;
uniform vec4 uBricks;
bool brickEmpty(vec3 tex) {
  const ivec3 n = textureSize(uOccupancy, 0);
  const ivec3 b = clamp(ivec3(floor(tex * uBricks.xyz)), ivec3(0), n - 1);
  return texelFetch(uOccupancy, b, 0).r == 0.0;
}

#ifdef INCISE_CLIP_SKIN
// The skin model (5.2): the clip_test snippet defines `bool clipSkin(vec3 world, vec3
// previousWorld, float previousDepth, out vec3 n)`: whether this fragment is the first of an
// interval that starts on a clip surface (previousWorld / previousDepth: the previous
// slice's point of this pixel's ray and its window depth), and that surface's unit normal.
uniform float zEye;
float sliceWindowDepth(float ze) {
  const vec4 c = slice.projection * vec4(0.0, 0.0, -ze, 1.0);
  return 0.5 * c.z / c.w + 0.5;
}
#endif

#ifdef INCISE_GRADIENT_OPACITY
uniform float uOpacityPerGradient;  // scale / window: extinction x clamp(|grad| x this, 0, 1)
#endif

// HOOK: clip_test - defines `float clipWeight(vec3 world)`: 0 clips this fragment away, 1 keeps it, values between fade its extinction (continuous clip volumes); and `float removedWeight(vec3 world)`: the weight of the clipped-away part at world, for exploded views (0 where a technique cannot tell). A technique that shifts or maps the fragment depth writes gl_FragDepth in clipWeight, on every path that returns a non-zero weight. With INCISE_CLIP_IMPREGNATION it also defines `float clipDistance(vec3 p)` (signed mm, < 0 inside) and `vec3 clipDistanceNormal(vec3 p)` (its unit gradient); with INCISE_CLIP_SKIN `bool clipSkin(vec3 world, vec3 previousWorld, float previousDepth, out vec3 n)` (below).

// HOOK: gradient - defines `vec3 volumeGradient(vec3 tex)`: the data gradient in world units (value per mm) at texture coordinate tex, as VolumeData::gradient. Only lit variants call it.

// HOOK: clip_surface - defines `vec3 clipSurfaceShade(vec3 p, vec3 colour, vec3 toEye, bool skin, vec3 clipNormal, vec3 volumeLit)` and `vec4 clipSurfaceLayer(vec3 tex, vec3 d, vec3 n, float len)` as in ray/raycast.frag; the slices use only the first (the surface model's layer is drawn by slice/clip_surface_layer.frag).

// HOOK: shade - defines `vec3 shadeSample(vec3 p, vec3 tex, vec3 colour, vec3 d, bool skin, vec3 clipNormal)`: the colour of the volume sample at world p / texture tex with unlit emission `colour` seen along d; unlit variants return `colour`.

void main() {
  const vec3 tex = (slice.worldToTex * vec4(worldPos, 1.0)).xyz;
  float w = insideVolume(tex) ? clipWeight(worldPos) : 0.0;
  // The clipped-away part, displaced: sampled where it came from.
  float wRemoved = 0.0;
  vec3 texRemoved = tex;
  const vec3 source = worldPos - slice.explode.xyz;
  if (slice.explode.w != 0.0) {
    texRemoved = (slice.worldToTex * vec4(source, 1.0)).xyz;
    if (insideVolume(texRemoved)) wRemoved = removedWeight(source);
  }
  if (!(w > 0.0) && !(wRemoved > 0.0)) discard;
  const bool skip = uBricks.w != 0.0;
  if (skip && (!(w > 0.0) || brickEmpty(tex)) && (!(wRemoved > 0.0) || brickEmpty(texRemoved))) discard;
  // This pixel's ray direction: toward the slice point (perspective) or the view axis.
  const vec3 d = sliceOrthographic() ? slice.forward.xyz : normalize(worldPos - slice.eye.xyz);
  // The slice distance along this ray: dx / cos(angle to the view axis).
  const float dx = slice.forward.w;
  const float ds = sliceOrthographic() ? dx : dx / dot(d, slice.forward.xyz);
  vec4 a = w > 0.0 ? classify(tex) : vec4(0.0);
  vec4 b = wRemoved > 0.0 ? classify(texRemoved) : vec4(0.0);
#ifdef INCISE_GRADIENT_OPACITY
  if (w > 0.0) a.a *= clamp(length(volumeGradient(tex)) * uOpacityPerGradient, 0.0, 1.0);
  if (wRemoved > 0.0) b.a *= clamp(length(volumeGradient(texRemoved)) * uOpacityPerGradient, 0.0, 1.0);
#endif
  if (skip && !(a.a * w + b.a * wRemoved > 0.0)) discard;
  bool skin = false;
  vec3 skinNormal = vec3(0.0);
#ifdef INCISE_CLIP_SKIN
  if (w > 0.0) skin = clipSkin(worldPos, worldPos - d * ds, sliceWindowDepth(zEye - dx), skinNormal);
#endif
  const vec3 ca = w > 0.0 ? shadeSample(worldPos, tex, a.rgb, d, skin, skinNormal) : vec3(0.0);
  const vec3 cb = wRemoved > 0.0 ? shadeSample(source, texRemoved, b.rgb, d, false, vec3(0.0)) : vec3(0.0);
  // Overlapping media add their extinctions; the colour is weighted by extinction.
  const float tau = a.a * w + b.a * wRemoved;
  const vec3 colour = tau > 0.0 ? (ca * a.a * w + cb * b.a * wRemoved) / tau : vec3(0.0);
  const float alpha = stepAlpha(tau * ds);
  outColour = vec4(colour * alpha, alpha);
}
