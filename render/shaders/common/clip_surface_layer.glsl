// Fills hook `clip_surface` with the surface model (5.5): the clip surface is a lit 2D
// layer of virtual thickness dx_srf, alpha = 1 - exp(-tau(s_srf) h), lit with the clip
// normal (analytic shapes, the mesh's face normal for depth layers, the distance gradient
// for voxel clipping), composited in depth order before the interval's volume steps.
// h = min(dx_srf, len), len the visible interval's length along the ray behind the surface
// (optics::surfaceLayerThickness): the layer is no thicker than the material it stands for,
// so a sliver of the clip object (a ray grazing its silhouette, where rasterized depth layers
// and exact ray-mesh hits may disagree on whether the ray enters at all) draws a layer that
// vanishes with its length instead of a full one (docs/conventions.md).
#include "common/optical_model.glsl"
vec3 clipSurfaceShade(vec3 p, vec3 colour, vec3 toEye, bool skin, vec3 clipNormal, vec3 volumeLit) { return volumeLit; }
// The layer of material s (classify's emission colour and extinction) with normal n seen along d.
// With the surface mark (Fig. 13b, optics::addSurfaceMark) a dark-gray surface lies under the
// layer: the whole clip surface shows, also where the volume there is transparent.
// `len`: the visible interval's length behind the surface (mm); the mark's alpha is scaled by
// h / dx_srf as the layer's thickness is.
vec4 clipSurfaceLayerOf(vec4 s, vec3 d, vec3 n, float len) {
  const float h = min(shading.layer.x, max(len, 0.0));
  const float alpha = surfaceAlpha(s.a, h);
  vec4 layer = vec4(alpha * blinnPhong(s.rgb, n, -d, 1.0), alpha);
  if (shading.layer.w != 0.0) {
    const float markAlpha = 0.5, markGrey = 0.3;  // optics::kMarkAlpha, kMarkGrey
    layer += (1.0 - alpha) * (markAlpha * (h / shading.layer.x)) * vec4(vec3(markGrey), 1.0);
  }
  return layer;
}
vec4 clipSurfaceLayer(vec3 tex, vec3 d, vec3 n, float len) { return clipSurfaceLayerOf(classify(tex), d, n, len); }
