// Fills hook `clip_intervals` with ray-depth clipping (ClipTechnique::RayDepth, paper 3.6 in
// one pass): the clip meshes' peeled depth layers of this pixel (render/common/depth_layers.h)
// become t-intervals. Window depth -> eye depth through the camera's projection, then
// t = z_eye / dot(d, forward) (orthographic: t = z_eye from the eye plane). Insideness is a
// winding count per object as slice/multipass_pairs.frag counts it: w(near) = #back - #front over all
// layers, +1 at a front face, -1 at a back face; objects combine by union or intersection,
// probe keeps the inside, cut the outside; the near plane closes an interval. Layer
// normals (the mesh's face normal, world) light the clip surface.
#include "common/units.glsl"
layout(binding = UNIT_RAY_CLIP_LAYERS) uniform sampler2DArray uClipLayers;   // RG32F: window depth, signed object code
layout(binding = UNIT_RAY_CLIP_NORMALS) uniform sampler2DArray uClipNormals;  // RGBA32F: xyz unit face normal (world)
uniform ivec4 uDepthClip;  // x: layers, y: objects (1 .. MAX_DEPTH_OBJECTS), z: 1 intersection, w: 1 cut
uniform vec2 uDepthRange;  // camera near and far (mm)

float layerT(float depth, vec3 d) {
  const float n = uDepthRange.x, f = uDepthRange.y;
#ifdef INCISE_ORTHOGRAPHIC
  return n + depth * (f - n);  // Camera::eyeDepth; rays start on the eye plane along forward
#else
  return n * f / (f - depth * (f - n)) / dot(d, ray.forward.xyz);
#endif
}

bool depthInside(ivec4 w) {
  const bool intersection = uDepthClip.z != 0;
  bool acc = intersection;
  for (int k = 0; k < uDepthClip.y; ++k) acc = intersection ? (acc && w[k] != 0) : (acc || w[k] != 0);
  return acc;
}

int visibleIntervals(vec3 o, vec3 d, float a, float b, out vec2 iv[MAX_INTERVALS], out vec4 n0[MAX_INTERVALS]) {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  const bool cut = uDepthClip.w != 0;
  ivec4 w = ivec4(0);
  for (int i = 0; i < uDepthClip.x; ++i) {
    const float code = texelFetch(uClipLayers, ivec3(px, i), 0).g;
    const int k = int(abs(code) + 0.5) - 1;
    if (k < 0) break;
    w[k] += code < 0.0 ? 1 : -1;
  }
  bool visible = depthInside(w) != cut;  // at the near plane
  float start = a;
  vec4 startNormal = vec4(0.0);
  int m = 0;
  for (int i = 0; i < uDepthClip.x; ++i) {
    const vec2 layer = texelFetch(uClipLayers, ivec3(px, i), 0).rg;
    const int k = int(abs(layer.y) + 0.5) - 1;
    if (k < 0) break;
    const float t = layerT(layer.x, d);
    if (t >= b) break;
    w[k] += layer.y > 0.0 ? 1 : -1;
    const bool now = depthInside(w) != cut;
    if (t > a && now != visible) {
      if (now) {
        start = t;
        startNormal = vec4(texelFetch(uClipNormals, ivec3(px, i), 0).xyz, 1.0);
      } else if (t > start) {
        if (m < MAX_INTERVALS) {
          iv[m] = vec2(start, t);
          n0[m++] = startNormal;
        } else {
          intervalsDropped();
        }
      }
    }
    visible = now;
  }
  if (visible && b > start) {
    if (m < MAX_INTERVALS) {
      iv[m] = vec2(start, b);
      n0[m++] = startNormal;
    } else {
      intervalsDropped();
    }
  }
  return m;
}

#ifdef INCISE_CLIP_IMPREGNATION
// The layer is planar per interval (its entry's face normal): the impregnation snippet lights
// it once per interval, in the nest of raycast.frag (common/clip_surface_impregnation.glsl;
// not in the bricks' march, which does not call clipLayerBegin).
#if !defined(INCISE_BRICKS) && !defined(INCISE_NO_PLANAR_LAYER)
#define INCISE_CLIP_PLANAR_LAYER 1
#endif
// Clip meshes have no distance field here: the impregnation layer's distance is measured
// from the peeled boundary the ray entered the visible interval through (main sets
// gClipEntry per interval), along the ray and projected on that boundary's normal,
// |(p - entry) . n|: exact for a planar clip surface, the layer the ray sees beneath the
// surface facing it. The CPU reference computes the same (render/reference/layer_distance.h).
// Samples of an interval that starts at the volume's face or the near plane lie in no layer.
float clipDistance(vec3 p) {
  const float side = uDepthClip.w != 0 ? 1.0 : -1.0;  // the visible side's sign: outside for cut
  if (!(gClipEntry.w > 0.5)) return side * 3.0e38;
  return side * abs(dot(p - gClipEntry.xyz, gClipEntryNormal));
}
vec3 clipDistanceNormal(vec3 p) { return gClipEntryNormal; }
#endif
