// z_mid and z_scale of the 1/z mapping (3.4) from the front and back faces' depths:
// z_mid = (z_front + z_back) / 2, z_scale = (z_back - z_front) / 2 (window depth).
#include "common/units.glsl"
layout(binding = UNIT_SLICE_CLIP0) uniform sampler2D uZFront;
layout(binding = UNIT_SLICE_CLIP1) uniform sampler2D uZBack;
layout(location = 0) out vec2 outMidScale;
void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  const float f = texelFetch(uZFront, px, 0).r, b = texelFetch(uZBack, px, 0).r;
  outMidScale = b > f ? vec2(0.5 * (f + b), 0.5 * (b - f)) : vec2(1.0, 0.0);
}
