// Mirror of render/optical_model.h (paper section 5) and the shading block of
// render/ray_renderer: std140 ShadingParams (ShadingParamsGpu, asserted there).
#include "common/units.glsl"
#include "common/step_alpha.glsl"
layout(std140, binding = BLOCK_SHADING) uniform ShadingParams {
  mat4 indexGradToWorld;  // grid direction * diag(1 / spacing): index-space derivative -> per mm
  vec4 texel;             // xyz: 1 / dims (one voxel in texture space), w: gradient epsilon (1e-3 window)
  vec4 material;          // ambient, diffuse, specular, shininess
  vec4 layer;             // x: thickness mm (impregnation; dx_srf), y: weight (0 step, 1 linear, 2 smooth),
                          // z: visible side (+1 cut, -1 probe), w: mark clip surface (1) or not (0)
  ivec4 info;             // x: light count
  vec4 lightTravel[MAX_LIGHTS];  // xyz: direction the light travels (headlights: the view forward)
  vec4 lightColour[MAX_LIGHTS];  // rgb
} shading;

// optics::gradientConfidence
float gradientConfidence(float gradientMagnitude, float epsilon) {
  return clamp(gradientMagnitude / epsilon, 0.0, 1.0);
}

// x^shininess for x in [0, 1], optics::blinnPhong's std::pow. A whole-number shininess in
// [1, 1024] (the default 32; a scene file's range) is raised by squaring, one step per bit,
// instead of pow(), which llvmpipe evaluates as exp2(s * log2(x)) (two polynomial
// approximations): shaded ray-caster frames 1.2-1.3x faster (docs/performance.md, "Lit
// samples"). The product is the exact power within a few float roundings (closer to the
// reference's double std::pow than exp2(log2()); 4e-7 in the images); a non-integer shininess
// keeps pow(). INCISE_NO_SPEC_SQUARING: pow() always.
float specularPower(float x) {
  const float s = shading.material.w;
#ifndef INCISE_NO_SPEC_SQUARING
  if (s >= 1.0 && s <= 1024.0 && floor(s) == s) {
    float r = 1.0, b = x;
    for (int e = int(s); e > 0; e >>= 1) {
      if ((e & 1) != 0) r *= b;
      b *= b;
    }
    return r;
  }
#endif
  return pow(x, s);
}

// optics::blinnPhong: two-sided, `n` unit (any orientation), `toEye` unit.
vec3 blinnPhong(vec3 colour, vec3 n, vec3 toEye, float confidence) {
  const vec3 nn = dot(n, toEye) < 0.0 ? -n : n;
  vec3 result = shading.material.x * colour;
  for (int i = 0; i < shading.info.x; ++i) {
    const vec3 toLight = -shading.lightTravel[i].xyz;
    const float diff = max(0.0, dot(nn, toLight));
    const vec3 hv = toLight + toEye;
    const vec3 h = hv / max(length(hv), 1.0e-30);
    const float spec = diff > 0.0 ? specularPower(max(0.0, dot(nn, h))) : 0.0;
    // Unlit fallback (confidence 0): as if the surface faced the light, without highlight.
    const float diffuse = confidence * diff + (1.0 - confidence);
    result += shading.lightColour[i].rgb * (shading.material.y * diffuse * colour + shading.material.z * confidence * spec);
  }
  return result;
}

// optics::layerWeight
float layerWeight(float d, float thickness) {
  const float x = d / thickness;
  if (x >= 1.0 || x < 0.0) return 0.0;
  const int f = int(shading.layer.y + 0.5);
  if (f == 0) return 1.0;
  if (f == 1) return 1.0 - x;
  const float y = 1.0 - x;
  return y * y * (3.0 - 2.0 * y);
}

// optics::surfaceAlpha
float surfaceAlpha(float tau, float dxSurface) { return stepAlpha(tau * dxSurface); }

// The extra ambient term on the clip surface (Fig. 13b), 0 unless marked.
vec3 clipSurfaceMark() { return vec3(0.25 * shading.material.x * shading.layer.w); }
