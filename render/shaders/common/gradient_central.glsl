// Fills hook `gradient` on the fly, exactly as VolumeData::gradient: central differences
// of one voxel in index space (texture steps of 1 / dims; clamp to edge equals the
// reference's index clamping), then d/dworld = direction * (d/dindex / spacing).
#include "common/optical_model.glsl"
vec3 volumeGradient(vec3 tex) {
#ifdef INCISE_BRICKS
  const vec3 h = uBrickTexel;  // the ray caster drawing a brick: one voxel of its texture
#else
  const vec3 h = shading.texel.xyz;
#endif
  const vec3 gi = 0.5 * vec3(texture(uVolume, tex + vec3(h.x, 0.0, 0.0)).r - texture(uVolume, tex - vec3(h.x, 0.0, 0.0)).r,
                             texture(uVolume, tex + vec3(0.0, h.y, 0.0)).r - texture(uVolume, tex - vec3(0.0, h.y, 0.0)).r,
                             texture(uVolume, tex + vec3(0.0, 0.0, h.z)).r - texture(uVolume, tex - vec3(0.0, 0.0, h.z)).r);
  return mat3(shading.indexGradToWorld) * gi;
}
