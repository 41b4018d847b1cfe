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
    const float spec = diff > 0.0 ? pow(max(0.0, dot(nn, h)), shading.material.w) : 0.0;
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
#endif
vec3 clipSurfaceShade(vec3 p, vec3 colour, vec3 toEye, bool skin, vec3 clipNormal, vec3 volumeLit) {
  const float dist = shading.layer.z * clipDistance(p);
  const float w = layerWeight(max(0.0, dist), shading.layer.x);
  if (!(w > 0.0)) return volumeLit;
#ifdef INCISE_CLIP_PLANAR_LAYER
  return w * layerLit(colour) + (1.0 - w) * volumeLit;
#else
  return w * blinnPhong(colour, clipDistanceNormal(p), toEye, 1.0) + (1.0 - w) * volumeLit;
#endif
}
vec4 clipSurfaceLayer(vec3 tex, vec3 d, vec3 n) { return vec4(0.0); }
