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
in vec3 worldPos;
layout(location = 0) out vec4 outColour;

// HOOK: clip_test - defines `bool clipKeep(vec3 world)`: false clips this fragment away; a technique that shifts or maps the fragment depth writes gl_FragDepth there (on every path that returns true).

void main() {
  const vec3 tex = (worldToTex * vec4(worldPos, 1.0)).xyz;
  if (any(lessThan(tex, vec3(0.0))) || any(greaterThan(tex, vec3(1.0)))) discard;
  if (!clipKeep(worldPos)) discard;
  const float value = texture(uVolume, tex).r;
  const float u = clamp((value - transferMap.x) * transferMap.y, 0.0, 1.0);
  const vec4 ct = texture(uTransfer, (u * (transferMap.z - 1.0) + 0.5) / transferMap.z);
  // The slice distance along this ray: dx / cos(angle to the view axis).
  const float ds = orthographic != 0 ? dx : dx / dot(normalize(worldPos - eye), forward);
  const float alpha = 1.0 - exp(-ct.a * ds);
  outColour = vec4(ct.rgb * alpha, alpha);
}
