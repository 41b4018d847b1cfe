// The surface model (paper 5.5) in the slice renderer's multipass technique: before the
// slices of depth pair k, the clip surface at the pair's start is drawn as a lit 2D layer
// of virtual thickness dx_srf (clipSurfaceLayer of common/clip_surface_layer.glsl: material from
// the volume and the transfer function there, Blinn-Phong with the mesh's face normal,
// alpha = 1 - exp(-tau dx_srf), the optional mark), blended with the same front-to-back
// "under" operator: volume and surface parts interleave in depth order. One fullscreen
// triangle; pixels whose pair starts at the near plane, is empty, or starts outside the
// volume draw nothing (there the reference's interval does not start on a clip surface).
#include "common/units.glsl"
#include "slice/classify_tf.glsl"
#include "common/optical_model.glsl"
#include "common/clip_surface_layer.glsl"
layout(binding = UNIT_SLICE_CLIP0) uniform sampler2DArray uIntervals;     // RGBA32F: (z_start, z_end, start layer or -1, 0) per pair
layout(binding = UNIT_SLICE_CLIP1) uniform sampler2DArray uLayerNormals;  // RGBA32F: unit face normal (world) per peeled layer
uniform int uInterval;                 // k
uniform mat4 windowToWorld;            // inverse(projection * view) after window -> NDC
uniform vec2 viewport;                 // width, height (pixels)
uniform mat4 worldToTex;
uniform vec3 eye;
uniform vec3 forward;
uniform int orthographic;
layout(location = 0) out vec4 outColour;

void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  const vec4 iv = texelFetch(uIntervals, ivec3(px, uInterval), 0);
  if (iv.z < 0.0 || !(iv.x > 0.0) || !(iv.x < 1.0)) discard;
  const vec4 ndc = vec4(gl_FragCoord.xy / viewport * 2.0 - 1.0, iv.x * 2.0 - 1.0, 1.0);
  const vec4 h = windowToWorld * ndc;
  const vec3 world = h.xyz / h.w;
  const vec3 tex = (worldToTex * vec4(world, 1.0)).xyz;
  if (!insideVolume(tex)) discard;
  const vec3 d = orthographic != 0 ? forward : normalize(world - eye);
  const vec3 n = texelFetch(uLayerNormals, ivec3(px, int(iv.z + 0.5)), 0).xyz;
  outColour = clipSurfaceLayer(tex, d, n);
}
