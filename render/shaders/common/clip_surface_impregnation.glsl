// Fills hook `clip_surface` with the impregnation layer (5.2-5.4): within the visible-side
// distance d < thickness of the clip surface the illumination is w(d) S_srf + (1 - w(d)) S_vol,
// S_srf lit by the clip distance gradient (clipDistanceNormal of the clip technique).
// Visibility is untouched.
#include "common/optical_model.glsl"
#ifdef INCISE_CLIP_PLANAR_LAYER
// The clip technique's layer is planar per visible interval (ray-depth: the peeled boundary the
// ray entered through, ray/clip_depth_layers.glsl): its normal is one per interval, the view
// direction one per ray, so blinnPhong's per-light factors (diffuse and specular, confidence
// 1) are computed once per interval by clipLayerBegin (raycast.frag calls it as the interval
// starts) and each sample of the layer only scales its colour: the same arithmetic as
// blinnPhong. llvmpipe runs every branch of an `if`, so the layer's lighting ran on every
// lit sample, in the layer or not. INCISE_NO_PLANAR_LAYER lights each sample again.
float gLayerDiffuse[MAX_LIGHTS], gLayerSpecular[MAX_LIGHTS];  // material.y x diff, material.z x spec
void clipLayerBegin(vec3 toEye) {
  const vec3 n = gClipEntryNormal;
  const vec3 nn = dot(n, toEye) < 0.0 ? -n : n;
  for (int i = 0; i < MAX_LIGHTS; ++i) {  // constant bound: unrolled, the arrays stay registers
    const vec3 toLight = -shading.lightTravel[i].xyz;
    const float diff = max(0.0, dot(nn, toLight));
    const vec3 hv = toLight + toEye;
    const vec3 h = hv / max(length(hv), 1.0e-30);
    const float spec = diff > 0.0 ? specularPower(max(0.0, dot(nn, h))) : 0.0;
    gLayerDiffuse[i] = shading.material.y * diff;
    gLayerSpecular[i] = shading.material.z * spec;
  }
}
vec3 layerLit(vec3 colour) {
  vec3 result = shading.material.x * colour;
  for (int i = 0; i < MAX_LIGHTS; ++i)
    if (i < shading.info.x) result += shading.lightColour[i].rgb * (gLayerDiffuse[i] * colour + gLayerSpecular[i]);
  return result;
}
// The layer's steps first (session 6): the layer is the start of the interval, |(p - entry) . n|
// < thickness with p - entry = (t - ta) d, and a step s samples at t - ta >= s dx, so from
// clipLayerSteps on every sample lies beyond it (w = 0, clipSurfaceShade is volumeLit). The
// march (raycast.frag's nest) takes those steps first with gLayerSteps true, then the rest with
// it false: there the layer's code folds away (llvmpipe runs every branch of an `if`, so it ran
// on every lit step). The reach has a margin of 1% of the thickness and 1e-4 mm per mm of the
// entry's distance from the origin, far above the float rounding of p and the entry, so the
// samples past it compute w = 0 in the layer's own arithmetic too: every pixel as before.
// INCISE_NO_LAYER_SPLIT marches the interval in one loop again.
#ifndef INCISE_NO_LAYER_SPLIT
#define INCISE_CLIP_LAYER_SPLIT 1
bool gLayerSteps = true;
int clipLayerSteps(vec3 d, float dx, int n) {
  if (!(gClipEntry.w > 0.5)) return 0;  // the interval starts at the volume's face or the near plane: no layer
  const float dn = abs(dot(d, gClipEntryNormal));
  const float reach = 1.01 * shading.layer.x + 1.0e-4 * (1.0 + length(gClipEntry.xyz));
  return int(min(ceil(reach / max(dn * dx, 1.0e-30)), float(n)));
}
#endif
#endif
vec3 clipSurfaceShade(vec3 p, vec3 colour, vec3 toEye, bool skin, vec3 clipNormal, vec3 volumeLit) {
#ifdef INCISE_CLIP_LAYER_SPLIT
  if (!gLayerSteps) return volumeLit;
#endif
  const float dist = shading.layer.z * clipDistance(p);
  const float w = layerWeight(max(0.0, dist), shading.layer.x);
  if (!(w > 0.0)) return volumeLit;
#ifdef INCISE_CLIP_PLANAR_LAYER
  return w * layerLit(colour) + (1.0 - w) * volumeLit;
#else
  return w * blinnPhong(colour, clipDistanceNormal(p), toEye, 1.0) + (1.0 - w) * volumeLit;
#endif
}
vec4 clipSurfaceLayer(vec3 tex, vec3 d, vec3 n, float len) { return vec4(0.0); }
