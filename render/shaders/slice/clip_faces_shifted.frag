// Back faces of the clip geometry with their depth shifted by -z_front (3.3): the depth
// buffer then holds z_back - z_front where the clip object is.
#include "common/units.glsl"
layout(binding = UNIT_SLICE_CLIP0) uniform sampler2D uZFront;
void main() {
  const float zFront = texelFetch(uZFront, ivec2(gl_FragCoord.xy), 0).r;
  gl_FragDepth = clamp(gl_FragCoord.z - zFront, 0.0, 1.0);
}
