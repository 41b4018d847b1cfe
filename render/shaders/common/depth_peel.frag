// Depth peeling (Everitt 2001), ordered by (window depth, key): the key numbers every
// triangle of every clip mesh (primitiveBase + gl_PrimitiveID + 1, exact in float below
// 2^24), so coincident fragments - coincident faces of two objects, a face touching
// another, faces clamped to depth 0 or 1 by depth clamping - peel as separate layers and
// every crossing counts in the winding (issue 11). A layer takes two passes:
//   keyPass 0: the nearest depth among the fragments after the previous layer (depth test),
//              written to output 0 (the `nearest` texture);
//   keyPass 1: among the fragments at that depth, the smallest key (depth test on
//              gl_FragDepth = key / 2^24 in a second depth buffer) writes the layer.
// Output 0: (window depth, signed object code) into the layer; output 1: (depth, key) into
// the ping-pong texture the next layer compares against; output 2 (when attached): the
// triangle's unit normal in world space, from the derivatives of the world position (exact
// for a planar triangle; the sign is irrelevant, lighting is two-sided).
#include "common/units.glsl"
layout(binding = UNIT_PEEL_PREVIOUS) uniform sampler2D previousDepth;  // RG32F: depth, key of the previous layer
layout(binding = UNIT_PEEL_NEAREST) uniform sampler2D nearestDepth;    // R32F: this layer's depth (key pass)
uniform int firstPass;
uniform int keyPass;
uniform float objectCode;         // object index + 1
uniform float primitiveBase;      // triangles of the meshes drawn before this one
in vec3 worldPosition;
layout(location = 0) out vec2 layer;
layout(location = 1) out vec2 depthOut;
layout(location = 2) out vec4 normalOut;
void main() {
  // Depth clamping clamps before the depth test, not necessarily gl_FragCoord.z: clamp here so
  // every comparison sees the depth the depth test sees.
  const float z = clamp(gl_FragCoord.z, 0.0, 1.0);
  const float key = primitiveBase + float(gl_PrimitiveID) + 1.0;
  const ivec2 px = ivec2(gl_FragCoord.xy);
  if (firstPass == 0) {
    const vec2 prev = texelFetch(previousDepth, px, 0).rg;
    // Peeled already: before the previous layer, or at its depth with a key not after its key.
    if (z < prev.x || (z == prev.x && key <= prev.y)) discard;
  }
  if (keyPass == 0) {
    gl_FragDepth = z;
    layer = vec2(z, 0.0);
    return;
  }
  if (z != texelFetch(nearestDepth, px, 0).r) discard;
  gl_FragDepth = key * (1.0 / 16777216.0);
  layer = vec2(z, gl_FrontFacing ? objectCode : -objectCode);
  depthOut = vec2(z, key);
  const vec3 n = cross(dFdx(worldPosition), dFdy(worldPosition));
  const float len = length(n);
  normalOut = vec4(len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0), 0.0);
}
