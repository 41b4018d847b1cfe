// The impregnation layer (5.2-5.4) with the depth techniques (3.1-3.6): clip meshes have no
// distance field, so the layer's distance is measured from the clip surface this pixel's
// visible interval starts on (its window depth zs and unit face normal n, world), along the
// ray and projected on n: |(p - x0) . n| with x0 the ray's point at depth zs. Exact for a
// planar clip surface; the layer the ray sees beneath the surface facing it, as the ray
// caster (ray/clip_depth_layers.glsl) and the CPU reference (render/reference/layer_distance.h)
// measure it. An interval that starts at the near plane (zs <= 0: faces clamped there), on
// no face (zs >= 1), behind this fragment or outside the volume (the reference's interval
// starts at the volume's face there) has no layer. Returns the signed distance of the
// clip_test hook (the visible side's sign: > 0 outside for cut, < 0 inside for probe).
uniform float uLayerSide;  // +1 cut, -1 probe (the shading block's layer.z, declared after the clip_test hook)
float clipLayerDistance(float zs, vec3 n, vec3 p) {
  const float side = uLayerSide;
  if (!(zs > 0.0 && zs < 1.0) || !(zs <= gl_FragCoord.z)) return side * 3.0e38;
  const vec4 h = slice.windowToWorld * vec4(gl_FragCoord.xy / slice.viewport.xy * 2.0 - 1.0, zs * 2.0 - 1.0, 1.0);
  const vec3 x0 = h.xyz / h.w;
  if (!insideVolume((slice.worldToTex * vec4(x0, 1.0)).xyz)) return side * 3.0e38;
  return side * abs(dot(p - x0, n));
}
