// Volumetric clipping (section 4): a clip texture on its own grid, placed by a texture
// coordinate transform (any affine pose, no re-voxelization). Binary clip volumes are
// sampled nearest (1 inside); distance volumes trilinearly (signed mm, < 0 inside).
// Probe and cut differ by inversion.
uniform sampler3D uClipVolume;
uniform mat4 uWorldToClipTex;
uniform int uCut;
uniform int uBinary;
bool clipKeep(vec3 world) {
  const vec3 tc = (uWorldToClipTex * vec4(world, 1.0)).xyz;
  const bool outsideGrid = any(lessThan(tc, vec3(0.0))) || any(greaterThan(tc, vec3(1.0)));
  const float v = texture(uClipVolume, tc).r;
  const bool inside = !outsideGrid && (uBinary != 0 ? v > 0.5 : v < 0.0);
  return inside != (uCut != 0);
}
