// The 1D transfer function lookup of both GL renderers: the volume's physical value at
// `tex` (R32F, trilinear, clamp to edge) looked up in the 4096-entry (colour, tau) table.
// The table's entry i holds the value at u = i / (n - 1) of the window, so u maps to the
// texel centre (u (n - 1) + 0.5) / n; outside the window the ends clamp.
// The includer declares uVolume and uTransfer and defines INCISE_TRANSFER_MAP, the vec3
// (window low end, 1 / window width, table size) of its parameter block.
vec4 classifyValue(float value) {
  const float u = clamp((value - INCISE_TRANSFER_MAP.x) * INCISE_TRANSFER_MAP.y, 0.0, 1.0);
  const float n = INCISE_TRANSFER_MAP.z;
  return texture(uTransfer, (u * (n - 1.0) + 0.5) / n);
}
vec4 classify(vec3 tex) { return classifyValue(texture(uVolume, tex).r); }
