// Depth peeling (Everitt 2001): keep only fragments strictly behind the previous layer.
// Output 0: (window depth, signed object code) into the layer; output 1: the depth again,
// into the ping-pong texture the next pass compares against; output 2 (when attached):
// the triangle's unit normal in world space, from the derivatives of the world position
// (exact for a planar triangle; the sign is irrelevant, lighting is two-sided).
#include "common/units.glsl"
layout(binding = UNIT_PEEL_PREVIOUS) uniform sampler2D previousDepth;  // R32F, 0 before the first pass
uniform int firstPass;
uniform float objectCode;         // object index + 1
in vec3 worldPosition;
layout(location = 0) out vec2 layer;
layout(location = 1) out float depthOut;
layout(location = 2) out vec4 normalOut;
void main() {
  const float z = gl_FragCoord.z;
  if (firstPass == 0) {
    const float prev = texelFetch(previousDepth, ivec2(gl_FragCoord.xy), 0).r;
    // Fragments at the previous depth (the same surface again, or a shared edge) are gone.
    if (z <= prev) discard;
  }
  layer = vec2(z, gl_FrontFacing ? objectCode : -objectCode);
  depthOut = z;
  const vec3 n = cross(dFdx(worldPosition), dFdy(worldPosition));
  const float len = length(n);
  normalOut = vec4(len > 0.0 ? n / len : vec3(0.0, 0.0, 1.0), 0.0);
}
