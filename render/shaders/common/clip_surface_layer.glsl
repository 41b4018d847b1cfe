// Fills hook `clip_surface` with the surface model (5.5): the clip surface is a lit 2D
// layer of virtual thickness dx_srf, alpha = 1 - exp(-tau(s_srf) dx_srf), lit with the clip
// normal (analytic shapes, the mesh's face normal for depth layers, the distance gradient
// for voxel clipping), composited in depth order before the interval's volume steps.
#include "common/optical_model.glsl"
vec3 clipSurfaceShade(vec3 p, vec3 colour, vec3 toEye, bool skin, vec3 clipNormal, vec3 volumeLit) { return volumeLit; }
// The layer of material s (classify's emission colour and extinction) with normal n seen along d.
// With the surface mark (Fig. 13b, optics::addSurfaceMark) a dark-gray surface lies under the
// layer: the whole clip surface shows, also where the volume there is transparent.
vec4 clipSurfaceLayerOf(vec4 s, vec3 d, vec3 n) {
  const float alpha = surfaceAlpha(s.a, shading.layer.x);
  vec4 layer = vec4(alpha * blinnPhong(s.rgb, n, -d, 1.0), alpha);
  if (shading.layer.w != 0.0) {
    const float markAlpha = 0.5, markGrey = 0.3;  // optics::kMarkAlpha, kMarkGrey
    layer += (1.0 - alpha) * markAlpha * vec4(vec3(markGrey), 1.0);
  }
  return layer;
}
vec4 clipSurfaceLayer(vec3 tex, vec3 d, vec3 n) { return clipSurfaceLayerOf(classify(tex), d, n); }
