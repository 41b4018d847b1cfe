// Volumetric clipping (section 4): a clip texture on its own grid, placed by a texture
// coordinate transform (any affine pose, no re-voxelization). Binary clip volumes are
// sampled nearest (1 inside); distance volumes trilinearly (signed mm, < 0 inside).
// Probe and cut differ by inversion.
uniform sampler3D uClipVolume;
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
