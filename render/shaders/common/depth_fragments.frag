// Depth layers in one draw (render/common/depth_layers.h, session 6): every fragment of
// every clip mesh is kept, in the order the rasterizer delivers it, in a per-pixel list;
// depth_resolve.frag then sorts each list by (window depth, key) into the layers the peel
// (depth_peel.frag) writes. A fragment's depth, key, code and normal are computed exactly as
// the peel computes them (same vertex stage, same expressions), so the layers are the same
// bit for bit.
#include "common/units.glsl"
layout(binding = IMAGE_PEEL_COUNT, r32ui) uniform coherent uimage2D fragmentCount;  // fragments so far, per pixel
layout(binding = IMAGE_PEEL_FRAGMENTS, rgba32f) uniform writeonly image2DArray fragments;  // (depth, key, code, 0)
layout(binding = IMAGE_PEEL_FRAGMENT_NORMALS, rgba32f) uniform writeonly image2DArray fragmentNormals;
// The lean draw (session 7, the default): a fragment only counts and stores itself; the build takes
// the rectangle from the meshes' projected vertices and the longest list from the resolve, read back
// once after it. INCISE_PEEL_ROW_STATS (DepthLayers::setLeanDraw(false), session 6): per row y, for
// the build to read back before the resolve: (0, y) the longest list, (1, y) width - the first x and
// (2, y) 1 + the last x with a fragment (0: none), so the resolve runs on that rectangle only.
#ifdef INCISE_PEEL_ROW_STATS
layout(binding = IMAGE_PEEL_STATS, r32ui) uniform uimage2D stats;
#endif
uniform int width;
uniform int slots;             // layers of `fragments`: a pixel with more keeps none (the build grows them)
uniform int withNormals;
uniform float objectCode;      // object index + 1
uniform float primitiveBase;   // triangles of the meshes drawn before this one
#ifndef INCISE_PEEL_NO_NORMALS
in vec3 worldPosition;
#endif
void main() {
  const float z = clamp(gl_FragCoord.z, 0.0, 1.0);  // as the peel: what its depth test sees
  const float key = primitiveBase + float(gl_PrimitiveID) + 1.0;
  const ivec2 px = ivec2(gl_FragCoord.xy);
#ifndef INCISE_PEEL_NO_NORMALS
  const vec3 n = cross(dFdx(worldPosition), dFdy(worldPosition));
  const float len = length(n);
  const vec4 normal = vec4(len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0), 0.0);
#endif
  const uint slot = imageAtomicAdd(fragmentCount, px, 1u);
#ifdef INCISE_PEEL_ROW_STATS
  if (slot == 0u) {  // once per pixel
    imageAtomicMax(stats, ivec2(1, px.y), uint(width - px.x));
    imageAtomicMax(stats, ivec2(2, px.y), uint(px.x + 1));
  }
  if (slot + 1u > imageLoad(stats, ivec2(0, px.y)).r) imageAtomicMax(stats, ivec2(0, px.y), slot + 1u);
#endif
  if (slot >= uint(slots)) return;
  imageStore(fragments, ivec3(px, int(slot)), vec4(z, key, gl_FrontFacing ? objectCode : -objectCode, 0.0));
#ifndef INCISE_PEEL_NO_NORMALS
  if (withNormals != 0) imageStore(fragmentNormals, ivec3(px, int(slot)), normal);
#endif
}
