// The near plane closes an interval (convex techniques, 3.2 - 3.5): where a pixel sees a
// back face but no front face, the front face lies before the near plane (the camera is
// inside the clip object, or the object crosses the near plane), so z_front = 0 there.
#include "common/units.glsl"
layout(binding = UNIT_SLICE_PASS0) uniform sampler2D uZFront;
layout(binding = UNIT_SLICE_PASS1) uniform sampler2D uZBack;
void main() {
  const ivec2 px = ivec2(gl_FragCoord.xy);
  const float f = texelFetch(uZFront, px, 0).r, b = texelFetch(uZBack, px, 0).r;
  gl_FragDepth = (f >= 1.0 && b < 1.0) ? 0.0 : f;
}
