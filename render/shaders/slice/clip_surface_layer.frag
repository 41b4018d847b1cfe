// The surface model (paper 5.5) in the slice renderer: with multipass, before the slices of
// depth pair k (with the convex techniques, before the sweep whose interval starts on the
// clip object's nearest front or back face: INCISE_SLICE_FACE_SURFACE), the clip surface at
// the pair's start is drawn as a lit 2D layer of virtual thickness dx_srf (clipSurfaceLayer
// of common/clip_surface_layer.glsl: material from the volume and the transfer function
// there, Blinn-Phong with the mesh's face normal,
// alpha = 1 - exp(-tau h), h = min(dx_srf, len) with len the distance to the volume's exit and,
// with multipass, to the pair's end: the ray caster's convention, common/clip_surface_layer.glsl;
// the optional mark), blended with the same front-to-back
// "under" operator: volume and surface parts interleave in depth order. One fullscreen
// triangle; pixels whose pair starts at the near plane, is empty, or starts outside the
// volume draw nothing (there the reference's interval does not start on a clip surface).
#include "common/units.glsl"
#include "slice/slice_params.glsl"
#include "common/optical_model.glsl"
#include "common/clip_surface_layer.glsl"
#ifdef INCISE_SLICE_FACE_SURFACE
// The convex techniques (3.1-3.3, 3.5 probing): the interval starts on the nearest front
// (probe) or back (cut) face: its window depth and unit normal (slice/clip_face_normals.frag).
layout(binding = UNIT_SLICE_FACE_DEPTH) uniform sampler2D uFaceDepth;    // DEPTH32F: window depth, 1 where no face
layout(binding = UNIT_SLICE_FACE_NORMALS) uniform sampler2D uFaceNormals;  // RGBA32F: unit face normal (world)
#else
layout(binding = UNIT_SLICE_CLIP0) uniform sampler2DArray uIntervals;     // RGBA32F: (z_start, z_end, start layer or -1, 0) per pair
layout(binding = UNIT_SLICE_CLIP1) uniform sampler2DArray uLayerNormals;  // RGBA32F: unit face normal (world) per peeled layer
uniform int uInterval;                 // k
#endif
#ifdef INCISE_SLICE_LAYER_IN_SWEEP
// Multipass in one sweep (SliceLevers::surfaceInSweep): drawn with a slice's quad
// (slice/slice.vert) before that slice, once per pixel (a stencil bit per pair); the layer
// waits for the first slice whose fragment lies at or behind the pair's start. uFinal 1: after
// the last slice, every layer not drawn yet.
uniform int uFinal;
#endif
layout(location = 0) out vec4 outColour;

// The ray parameter (mm) from texture point `tex` to the volume's exit along dTex (per mm).
float volumeExit(vec3 tex, vec3 dTex) {
  float t = 3.0e38;
  for (int k = 0; k < 3; ++k) {
    if (dTex[k] > 0.0) t = min(t, (1.0 - tex[k]) / dTex[k]);
    if (dTex[k] < 0.0) t = min(t, (0.0 - tex[k]) / dTex[k]);
  }
  return max(t, 0.0);
}

void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
#ifdef INCISE_SLICE_FACE_SURFACE
  const vec4 iv = vec4(texelFetch(uFaceDepth, px, 0).r, 1.0, 0.0, 0.0);
#else
  const vec4 iv = texelFetch(uIntervals, ivec3(px, uInterval), 0);
#endif
  if (iv.z < 0.0 || !(iv.x > 0.0) || !(iv.x < 1.0)) discard;
#ifdef INCISE_SLICE_LAYER_IN_SWEEP
  if (uFinal == 0 && !(iv.x <= gl_FragCoord.z)) discard;  // the pair starts behind this slice
#endif
  const vec4 ndc = vec4(gl_FragCoord.xy / slice.viewport.xy * 2.0 - 1.0, iv.x * 2.0 - 1.0, 1.0);
  const vec4 h = slice.windowToWorld * ndc;
  const vec3 world = h.xyz / h.w;
  const vec3 tex = (slice.worldToTex * vec4(world, 1.0)).xyz;
  if (!insideVolume(tex)) discard;
  const vec3 d = sliceOrthographic() ? slice.forward.xyz : normalize(world - slice.eye.xyz);
#ifdef INCISE_SLICE_FACE_SURFACE
  const vec3 n = texelFetch(uFaceNormals, px, 0).xyz;
#else
  const vec3 n = texelFetch(uLayerNormals, ivec3(px, int(iv.z + 0.5)), 0).xyz;
#endif
  float len = volumeExit(tex, mat3(slice.worldToTex) * d);
  if (iv.y < 1.0) {  // the pair ends before the far plane (multipass)
    const vec4 e = slice.windowToWorld * vec4(ndc.xy, iv.y * 2.0 - 1.0, 1.0);
    len = min(len, length(e.xyz / e.w - world));
  }
  outColour = clipSurfaceLayer(tex, d, n, len);
}
