// The slice renderer's classification, shared by slice/slice.frag and slice/clip_surface_layer.frag: the
// volume's physical value at `tex` (R32F, trilinear) looked up in the transfer table
// (rgb: colour, a: tau per mm; entry i at u = i / (n - 1) of the window, ends clamp).
#include "common/units.glsl"
layout(binding = UNIT_VOLUME) uniform sampler3D uVolume;     // physical values, R32F
layout(binding = UNIT_TRANSFER) uniform sampler1D uTransfer;   // rgb: colour, a: tau per mm (4096 entries)
uniform vec3 transferMap;      // window low, 1 / window, table size

bool insideVolume(vec3 tex) { return all(greaterThanEqual(tex, vec3(0.0))) && all(lessThanEqual(tex, vec3(1.0))); }

vec4 classify(vec3 tex) {
  const float value = texture(uVolume, tex).r;
  const float u = clamp((value - transferMap.x) * transferMap.y, 0.0, 1.0);
  return texture(uTransfer, (u * (transferMap.z - 1.0) + 0.5) / transferMap.z);
}
