// One fragment of one view-aligned slice: classify the volume, opacity-correct for the
// slice distance along this pixel's ray, output premultiplied colour for front-to-back
// "under" blending (dst += (1 - dst.a) src). The clipping test of the technique fills
// hook clip_test; fixed-function depth tests of the technique run after it.
uniform sampler3D uVolume;     // physical values, R32F
uniform sampler1D uTransfer;   // rgb: colour, a: tau per mm (4096 entries)
uniform mat4 worldToTex;
uniform vec3 transferMap;      // window low, 1 / window, table size
uniform vec3 eye;
uniform vec3 forward;
uniform float dx;              // slice distance along the view direction (mm)
uniform int orthographic;
uniform int uExplode;          // exploded view: also draw the clipped-away part ...
uniform vec3 uExplodeOffset;   // ... displaced by this offset (mm)
in vec3 worldPos;
layout(location = 0) out vec4 outColour;

// HOOK: clip_test - defines `float clipWeight(vec3 world)`: 0 clips this fragment away, 1 keeps it, values between fade its extinction (continuous clip volumes); and `float removedWeight(vec3 world)`: the weight of the clipped-away part at world, for exploded views (0 where a technique cannot tell). A technique that shifts or maps the fragment depth writes gl_FragDepth in clipWeight, on every path that returns a non-zero weight.

bool insideVolume(vec3 tex) { return all(greaterThanEqual(tex, vec3(0.0))) && all(lessThanEqual(tex, vec3(1.0))); }

vec4 classify(vec3 tex) {
  const float value = texture(uVolume, tex).r;
  const float u = clamp((value - transferMap.x) * transferMap.y, 0.0, 1.0);
  return texture(uTransfer, (u * (transferMap.z - 1.0) + 0.5) / transferMap.z);
}

void main() {
  const vec3 tex = (worldToTex * vec4(worldPos, 1.0)).xyz;
  float w = insideVolume(tex) ? clipWeight(worldPos) : 0.0;
  // The clipped-away part, displaced: sampled where it came from.
  float wRemoved = 0.0;
  vec3 texRemoved = tex;
  if (uExplode != 0) {
    const vec3 source = worldPos - uExplodeOffset;
    texRemoved = (worldToTex * vec4(source, 1.0)).xyz;
    if (insideVolume(texRemoved)) wRemoved = removedWeight(source);
  }
  if (!(w > 0.0) && !(wRemoved > 0.0)) discard;
  const vec4 a = w > 0.0 ? classify(tex) : vec4(0.0);
  const vec4 b = wRemoved > 0.0 ? classify(texRemoved) : vec4(0.0);
  // Overlapping media add their extinctions; the colour is weighted by extinction.
  const float tau = a.a * w + b.a * wRemoved;
  const vec3 colour = tau > 0.0 ? (a.rgb * a.a * w + b.rgb * b.a * wRemoved) / tau : vec3(0.0);
  // The slice distance along this ray: dx / cos(angle to the view axis).
  const float ds = orthographic != 0 ? dx : dx / dot(normalize(worldPos - eye), forward);
  const float alpha = 1.0 - exp(-tau * ds);
  outColour = vec4(colour * alpha, alpha);
}
