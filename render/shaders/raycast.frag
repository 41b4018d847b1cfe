// The GL ray caster: one ray per pixel, emission-absorption front to back, premultiplied,
// exactly the scheme of render/ray_integration.h (and the CPU reference). Variants differ
// only in the #define block (render/features.cpp) and in the snippets filling the hooks
// below; program.cpp refuses to build with a hook left unfilled.
#include "ray_params.glsl"

layout(binding = 0) uniform sampler3D uVolume;    // physical values, R32F
layout(binding = 1) uniform sampler1D uTransfer;  // rgb: emission colour, a: extinction tau (1/mm)
layout(location = 0) out vec4 outColour;

#ifndef MAX_INTERVALS
#error "MAX_INTERVALS comes from the variant's #define block (render/features.cpp)"
#endif

// HOOK: classify - defines `vec4 classify(vec3 tex)`: emission colour (rgb) and extinction tau per mm (a) of the volume at texture coordinate tex.

// HOOK: clip_intervals - defines `int visibleIntervals(vec3 o, vec3 d, float a, float b, out vec2 iv[MAX_INTERVALS])`: the sorted, disjoint, non-empty parts of [a, b] to integrate along the world ray o + t d (|d| = 1, t in mm), in iv[0 .. count-1]; returns count (0 .. MAX_INTERVALS). Probe/cut and union/intersection are the snippet's business.

// The ray through this pixel's centre and the t where integration may start: the near
// plane for both projections, as the CPU reference does.
void primaryRay(out vec3 o, out vec3 d, out float tStart) {
  const vec2 ndc = 2.0 * gl_FragCoord.xy / ray.viewport.xy - 1.0;  // GL rows run bottom-up
#ifdef INCISE_ORTHOGRAPHIC
  const float h = 0.5 * ray.projection.z;
  o = ray.eye.xyz + ndc.x * h * ray.projection.y * ray.right.xyz + ndc.y * h * ray.up.xyz;
  d = ray.forward.xyz;
  tStart = ray.projection.w;  // the near plane, as rasterized clip geometry sees it
#else
  const float t = ray.projection.x;
  o = ray.eye.xyz;
  d = normalize(ray.forward.xyz + ndc.x * t * ray.projection.y * ray.right.xyz + ndc.y * t * ray.up.xyz);
  tStart = ray.projection.w / dot(d, ray.forward.xyz);
#endif
}

// The ray's interval in the volume's extent, the unit cube of texture space (voxel cells,
// index in [-0.5, dim - 0.5]). The map is affine, so t is the same in both spaces.
bool volumeInterval(vec3 oTex, vec3 dTex, out float t0, out float t1) {
  t0 = -3.0e38;
  t1 = 3.0e38;
  for (int k = 0; k < 3; ++k) {
    if (dTex[k] == 0.0) {
      if (oTex[k] < 0.0 || oTex[k] > 1.0) return false;
      continue;
    }
    float ta = (0.0 - oTex[k]) / dTex[k], tb = (1.0 - oTex[k]) / dTex[k];
    t0 = max(t0, min(ta, tb));
    t1 = min(t1, max(ta, tb));
  }
  return t1 > t0;
}

void main() {
  vec3 o, d;
  float tStart;
  primaryRay(o, d, tStart);
  const vec3 oTex = (ray.worldToTex * vec4(o, 1.0)).xyz;
  const vec3 dTex = mat3(ray.worldToTex) * d;
  const float dx = ray.viewport.z;
  vec3 colour = vec3(0.0);
  float T = 1.0;
  float a, b;
  if (volumeInterval(oTex, dTex, a, b)) {
    a = max(a, tStart);
    if (b > a) {
      vec2 iv[MAX_INTERVALS];
      const int count = visibleIntervals(o, d, a, b, iv);
      bool go = true;
      for (int i = 0; i < count && go; ++i) {
        // Copied out of the array: indexing it per step is slow on SIMD rasterizers (llvmpipe).
        const float ta = iv[i].x, tb = iv[i].y;
        const float len = tb - ta;
        if (!(len > 0.0)) continue;
        // ceil(len / dx) steps, the last one shortened; the epsilon keeps an exact multiple
        // from adding an empty step (float: 1e-5 where the double reference uses 1e-9).
        const int n = max(1, int(ceil(len / dx - 1.0e-5)));
        for (int s = 0; s < n; ++s) {
          const float t0 = ta + float(s) * dx;
          const float ds = (s == n - 1) ? (tb - t0) : dx;
          const vec4 cs = classify(oTex + (t0 + 0.5 * ds) * dTex);
          const float alpha = 1.0 - exp(-cs.a * ds);
          colour += T * alpha * cs.rgb;
          T *= 1.0 - alpha;
          if (!(T > ray.viewport.w)) {  // early ray termination, as the reference tests it
            go = false;
            break;
          }
        }
      }
    }
  }
  outColour = vec4(colour + T * ray.background.rgb, 1.0);
}
