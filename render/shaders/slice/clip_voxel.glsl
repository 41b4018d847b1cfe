// Volumetric clipping (section 4): a clip texture on its own grid, placed by a texture
// coordinate transform (any affine pose, no re-voxelization). Binary clip volumes are
// sampled nearest (1 inside); distance volumes trilinearly (signed mm, < 0 inside).
// Probe and cut differ by inversion.
#include "common/units.glsl"
layout(binding = UNIT_SLICE_CLIP0) uniform sampler3D uClipVolume;
uniform mat4 uWorldToClipTex;
uniform int uCut;
uniform int uBinary;
uniform float uFadeWidth;  // mm; 0: hard clip. Fading: smoothstep of the visible-side distance.
// Weight of the part kept by probe/cut at world; `removed` asks for the clipped-away part.
float voxelWeight(vec3 world, bool removed) {
  const vec3 tc = (uWorldToClipTex * vec4(world, 1.0)).xyz;
  const bool outsideGrid = any(lessThan(tc, vec3(0.0))) || any(greaterThan(tc, vec3(1.0)));
  const float v = texture(uClipVolume, tc).r;
  if (uBinary == 0 && uFadeWidth > 0.0 && !outsideGrid) {
    const float visible = smoothstep(-0.5 * uFadeWidth, 0.5 * uFadeWidth, uCut != 0 ? v : -v);
    return removed ? 1.0 - visible : visible;
  }
  const bool inside = !outsideGrid && (uBinary != 0 ? v > 0.5 : v < 0.0);
  return (inside != (uCut != 0)) != removed ? 1.0 : 0.0;
}
float clipWeight(vec3 world) { return voxelWeight(world, false); }
float removedWeight(vec3 world) { return voxelWeight(world, true); }
#if defined(INCISE_CLIP_IMPREGNATION) || defined(INCISE_CLIP_SKIN)
// The impregnation layer (5.2-5.4) of a distance clip volume: the signed distance (mm,
// < 0 inside) and its unit gradient, central differences of one clip voxel in texture
// space, then to world (grad_world = W^T grad_tex for tex = W world), as ray/clip_voxel.glsl.
uniform vec4 uClipTexel;  // xyz: 1 / dims of the clip texture, w: the pose's uniform scale (texture mm -> world mm)
float clipDistance(vec3 p) { return uClipTexel.w * texture(uClipVolume, (uWorldToClipTex * vec4(p, 1.0)).xyz).r; }
#include "common/clip_volume_normal.glsl"
vec3 clipDistanceNormal(vec3 p) {
  return clipVolumeNormal(uClipVolume, (uWorldToClipTex * vec4(p, 1.0)).xyz, uClipTexel.xyz, mat3(uWorldToClipTex));
}
#endif
#ifdef INCISE_CLIP_SKIN
// The skin model (5.2): the first slice fragment of an interval that starts on the clip
// surface - kept here, clipped at the previous slice's point of this pixel's ray, both in the
// volume - lit with the distance field's normal. A binary mask has no usable normal: no skin,
// as in the ray caster.
bool clipSkin(vec3 world, vec3 previousWorld, float previousDepth, out vec3 n) {
  n = vec3(0.0);
  if (uBinary != 0 || !(voxelWeight(previousWorld, false) < 0.5) || !(voxelWeight(world, false) >= 0.5)) return false;
  const vec3 tp = (slice.worldToTex * vec4(previousWorld, 1.0)).xyz;
  if (!insideVolume(tp)) return false;  // the interval starts at the volume's face
  n = clipDistanceNormal(world);
  return true;
}
#endif
